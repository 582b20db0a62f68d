//! Statements: SIMT execution of 4 lanes in lockstep under an execution mask.
//!
//! A block runs with the mask of lanes still executing it and returns the mask of lanes that
//! reach its end. A divergent `if` runs both arms under complementary masks; a loop iterates
//! while any lane is left in it; `break`/`continue` move lanes to the innermost target's masks;
//! `return` and `discard` drop lanes for the rest of the function (`discard` for the rest of the
//! invocation, GLSL 1.10 §6.4). Expressions are evaluated for all 4 lanes (they have no side
//! effects), stores only for active ones, so inactive lanes still give derivatives a value.

use naga::{Block, Statement as S};
use vitrail_kernel::{KernelEnv, KernelError};

use crate::plan::{L, Place, Program, Root};

/// Deeper call chains than this are refused (GLSL has no recursion, so only an
/// absurd chain of distinct functions could get here).
const MAX_CALL_DEPTH: u32 = 64;

/// Reusable per-thread buffers of one kernel (kept in the kernel's pool between calls).
pub(crate) struct Scratch {
    pub(crate) regs: Vec<L>,
    pub(crate) ptrs: Vec<Place>,
    pub(crate) mem: Vec<L>,
    pub(crate) active: Vec<bool>,
    /// The break/continue target stack (kept to avoid an allocation per call).
    targets: Vec<Target>,
    /// The watched uniform words ([`Program::watch`]) the hoisted values were computed from.
    seen: Option<Vec<u32>>,
}

impl Scratch {
    pub(crate) fn new(p: &Program) -> Scratch {
        Scratch {
            regs: p.regs_init.clone(),
            ptrs: p.ptrs_init.clone(),
            mem: vec![[0; 4]; p.mem_size],
            active: vec![false; p.fns.len()],
            targets: Vec::with_capacity(8),
            seen: None,
        }
    }

    pub(crate) fn forget(&mut self) {
        self.seen = None;
    }

    /// Whether the hoisted values are stale for `env` (and remember `env`'s data if so).
    pub(crate) fn stale(&mut self, p: &Program, env: &KernelEnv<'_>) -> bool {
        let legacy = env.legacy.as_bytes();
        // Read as `Load` does: a word past the end of the data is 0.
        let read = |&(is_legacy, b): &(bool, u32)| {
            let bytes = if is_legacy { legacy } else { env.uniforms };
            bytes
                .get(b as usize..b as usize + 4)
                .map_or(0, |s| u32::from_le_bytes([s[0], s[1], s[2], s[3]]))
        };
        if let Some(seen) = &self.seen
            && seen.len() == p.watch.len()
            && seen.iter().zip(&p.watch).all(|(x, w)| *x == read(w))
        {
            return false;
        }
        self.seen = Some(p.watch.iter().map(read).collect());
        true
    }
}

#[derive(Clone, Copy)]
struct Target {
    brk: u8,
    cont: u8,
    switch: bool,
}

pub(crate) struct Exec<'a> {
    pub(crate) p: &'a Program,
    pub(crate) env: KernelEnv<'a>,
    pub(crate) regs: &'a mut [L],
    pub(crate) ptrs: &'a mut [Place],
    pub(crate) mem: &'a mut [L],
    active: &'a mut [bool],
    /// Lanes that executed `discard`.
    pub(crate) killed: u8,
    iters: u64,
    depth: u32,
    targets: &'a mut Vec<Target>,
}

impl<'a> Exec<'a> {
    pub(crate) fn new(p: &'a Program, env: KernelEnv<'a>, s: &'a mut Scratch) -> Exec<'a> {
        Exec {
            p,
            env,
            regs: &mut s.regs,
            ptrs: &mut s.ptrs,
            mem: &mut s.mem,
            active: &mut s.active,
            killed: 0,
            iters: 0,
            depth: 0,
            targets: &mut s.targets,
        }
    }

    /// Start a new invocation group: privates back to their initial values (GLSL 1.10 §4.3:
    /// globals without initialiser are undefined; zero is a deterministic choice).
    pub(crate) fn reset(&mut self) {
        self.mem[..self.p.privates_size].fill([0; 4]);
        for (off, v) in &self.p.privates_init {
            for (k, &x) in v.iter().enumerate() {
                if let Some(m) = self.mem.get_mut(*off as usize + k) {
                    *m = [x; 4];
                }
            }
        }
        self.killed = 0;
        self.iters = 0;
        self.targets.clear();
    }

    /// Evaluate every function's lane-invariant expressions (uniform data changed).
    pub(crate) fn hoist(&mut self) -> Result<(), KernelError> {
        let p = self.p;
        for (fid, plan) in p.fns.iter().enumerate() {
            for &h in &plan.hoist {
                self.eval(fid, h)?;
            }
        }
        Ok(())
    }

    /// Run function `fid` (its arguments already bound) for the lanes in `mask`.
    pub(crate) fn run_fn(&mut self, fid: usize, mask: u8) -> Result<(), KernelError> {
        let p = self.p;
        let plan = &p.fns[fid];
        if self.depth >= MAX_CALL_DEPTH {
            return Err(KernelError::Unsupported(format!(
                "call depth over {MAX_CALL_DEPTH}"
            )));
        }
        if self.active[fid] {
            return Err(KernelError::Unsupported(format!(
                "recursive call of `{}`",
                plan.name
            )));
        }
        for lp in &plan.locals {
            for k in 0..lp.size as usize {
                let v = lp.init.get(k).copied().unwrap_or(0);
                self.mem[lp.mem as usize + k] = [v; 4];
            }
        }
        self.active[fid] = true;
        self.depth += 1;
        let base = self.targets.len();
        let r = self.block(fid, &p.function(fid).body, mask);
        self.targets.truncate(base);
        self.depth -= 1;
        self.active[fid] = false;
        r.map(|_| ())
    }

    fn lanes_true(&self, reg: u32) -> u8 {
        let v = self.regs[reg as usize];
        (0..4).fold(0, |m, l| m | (((v[l] != 0) as u8) << l))
    }

    fn store(&mut self, place: Place, src: u32, size: u32, mask: u8) -> Result<(), KernelError> {
        if place.root != Root::Mem {
            return Err(KernelError::Internal("store into a uniform".into()));
        }
        for k in 0..size as usize {
            let v = self.regs[src as usize + k];
            for l in 0..4 {
                if mask & (1 << l) != 0 {
                    let at = place.off[l] as usize + k;
                    let m = self
                        .mem
                        .get_mut(at)
                        .ok_or_else(|| KernelError::Internal("store out of memory".into()))?;
                    m[l] = v[l];
                }
            }
        }
        Ok(())
    }

    fn copy_masked(&mut self, dst: u32, src: u32, size: u32, mask: u8) {
        for k in 0..size as usize {
            let v = self.regs[src as usize + k];
            let d = &mut self.regs[dst as usize + k];
            for l in 0..4 {
                if mask & (1 << l) != 0 {
                    d[l] = v[l];
                }
            }
        }
    }

    fn tick(&mut self) -> Result<(), KernelError> {
        self.iters += 1;
        if self.iters > self.env.loop_budget {
            return Err(KernelError::LoopBudget);
        }
        Ok(())
    }

    pub(crate) fn block(
        &mut self,
        fid: usize,
        block: &'a Block,
        mut mask: u8,
    ) -> Result<u8, KernelError> {
        let p = self.p;
        let plan = &p.fns[fid];
        for stmt in block.iter() {
            if mask == 0 {
                return Ok(0);
            }
            match *stmt {
                S::Emit(ref range) => {
                    for h in range.clone() {
                        if !plan.skip[h.index()] {
                            self.eval(fid, h)?;
                        }
                    }
                }
                S::Block(ref b) => mask = self.block(fid, b, mask)?,
                S::If {
                    condition,
                    ref accept,
                    ref reject,
                } => {
                    let c = self.lanes_true(plan.exprs[condition.index()].reg);
                    let (t, f) = (mask & c, mask & !c);
                    let mut out = 0;
                    if t != 0 {
                        out |= self.block(fid, accept, t)?;
                    }
                    if f != 0 {
                        out |= self.block(fid, reject, f)?;
                    }
                    mask = out;
                }
                S::Switch {
                    selector,
                    ref cases,
                } => {
                    let sel = self.regs[plan.exprs[selector.index()].reg as usize];
                    let matches =
                        |v: u32| (0..4).fold(0u8, |m, l| m | (((sel[l] == v) as u8) << l));
                    let mut any = 0u8;
                    for c in cases {
                        match c.value {
                            naga::SwitchValue::I32(v) => any |= matches(v as u32),
                            naga::SwitchValue::U32(v) => any |= matches(v),
                            naga::SwitchValue::Default => {}
                        }
                    }
                    self.targets.push(Target {
                        brk: 0,
                        cont: 0,
                        switch: true,
                    });
                    let mut carry = 0u8;
                    let mut done = mask & !any;
                    let has_default = cases.iter().any(|c| c.value == naga::SwitchValue::Default);
                    if has_default {
                        done = 0;
                    }
                    for c in cases {
                        let m = match c.value {
                            naga::SwitchValue::I32(v) => matches(v as u32),
                            naga::SwitchValue::U32(v) => matches(v),
                            naga::SwitchValue::Default => !any,
                        };
                        let enter = (mask & m) | carry;
                        let out = if enter != 0 {
                            self.block(fid, &c.body, enter)?
                        } else {
                            0
                        };
                        if c.fall_through {
                            carry = out;
                        } else {
                            done |= out;
                            carry = 0;
                        }
                    }
                    let t = self.targets.pop().unwrap_or(Target {
                        brk: 0,
                        cont: 0,
                        switch: true,
                    });
                    // `continue` inside a switch belongs to the enclosing loop.
                    if t.cont != 0
                        && let Some(outer) = self.targets.iter_mut().rev().find(|t| !t.switch)
                    {
                        outer.cont |= t.cont;
                    }
                    mask = done | carry | t.brk;
                }
                S::Loop {
                    ref body,
                    ref continuing,
                    break_if,
                } => {
                    let mut live = mask;
                    let mut exited = 0u8;
                    while live != 0 {
                        self.tick()?;
                        self.targets.push(Target {
                            brk: 0,
                            cont: 0,
                            switch: false,
                        });
                        let after = self.block(fid, body, live)?;
                        let t = self.targets.pop().unwrap_or(Target {
                            brk: 0,
                            cont: 0,
                            switch: false,
                        });
                        exited |= t.brk;
                        let cont = after | t.cont;
                        live = if cont != 0 {
                            self.block(fid, continuing, cont)?
                        } else {
                            0
                        };
                        if let Some(b) = break_if {
                            let c = self.lanes_true(plan.exprs[b.index()].reg) & live;
                            exited |= c;
                            live &= !c;
                        }
                    }
                    mask = exited;
                }
                S::Break => {
                    if let Some(t) = self.targets.last_mut() {
                        t.brk |= mask;
                    }
                    return Ok(0);
                }
                S::Continue => {
                    if let Some(t) = self.targets.iter_mut().rev().find(|t| !t.switch) {
                        t.cont |= mask;
                    } else if let Some(t) = self.targets.last_mut() {
                        t.cont |= mask;
                    }
                    return Ok(0);
                }
                S::Return { value } => {
                    if let (Some(v), Some((dst, size))) = (value, plan.result) {
                        let src = plan.exprs[v.index()].reg;
                        self.copy_masked(dst, src, size, mask);
                    }
                    return Ok(0);
                }
                S::Kill => {
                    self.killed |= mask;
                    return Ok(0);
                }
                S::Store { pointer, value } => {
                    let place = self.ptrs[plan.ptr_base + pointer.index()];
                    let v = plan.exprs[value.index()];
                    self.store(place, v.reg, v.size, mask)?;
                }
                S::Call {
                    function,
                    ref arguments,
                    result,
                } => {
                    let cid = function.index();
                    let callee = &p.fns[cid];
                    for (i, a) in arguments.iter().enumerate() {
                        let ap = plan.exprs[a.index()];
                        let Some(list) = callee.arg_exprs.get(i) else {
                            continue;
                        };
                        for &e in list {
                            let dst = callee.exprs[e as usize];
                            if ap.ptr {
                                self.ptrs[callee.ptr_base + e as usize] =
                                    self.ptrs[plan.ptr_base + a.index()];
                            } else {
                                let n = ap.size.min(dst.size) as usize;
                                let (s, d) = (ap.reg as usize, dst.reg as usize);
                                self.regs.copy_within(s..s + n, d);
                            }
                        }
                    }
                    self.run_fn(cid, mask)?;
                    if let (Some(r), Some((src, size))) = (result, callee.result) {
                        let dst = plan.exprs[r.index()].reg;
                        self.copy_masked(dst, src, size, mask);
                    }
                    mask &= !self.killed;
                }
                S::ControlBarrier(_) | S::MemoryBarrier(_) => {}
                _ => return Err(KernelError::Unsupported("statement kind".into())),
            }
        }
        Ok(mask)
    }
}
