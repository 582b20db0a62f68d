//! Out-of-line functions: a call whose full inlining would exceed the inline budget becomes a
//! call of a separate Cranelift function of the same module (piglit's inline-explosion tests).
//!
//! ABI: `(env, frame) -> aborted`. The caller builds a frame in a stack slot: the execution and
//! discard masks, the loop-iteration count, every private global, the value arguments, the
//! pointees of pointer arguments (copied in and back) and room for the result; each scalar
//! component takes one 16-byte vector per quad, so derivatives inside the callee see whole
//! quads. The callee loads the frame into its own variables, runs the function body under the
//! caller's mask (returns, discards and loops exactly as when inlined) and writes back the
//! discard mask, the count, the globals, the pointees and the result. A loop-budget abort in the
//! callee stores the abort code and returns 1; the caller then aborts too.

use cranelift_codegen::ir::types::I64;
use cranelift_codegen::ir::{InstBuilder, MemFlagsData, StackSlotData, StackSlotKind, Value};
use cranelift_frontend::FunctionBuilder;
use cranelift_module::{Linkage, Module as _};
use naga::{Handle, TypeInner};

use super::{Arg, Cached, Comp, Frame, Gen, Outlined, Outlines, Place, Root, Target, Val};
use crate::JitError;
use crate::env;
use crate::layout::{self, Kind};

/// Byte offsets of a frame (see the module docs).
struct FrameLayout {
    exec: u32,
    dead: u32,
    count: u32,
    globals: Vec<(Handle<naga::GlobalVariable>, u32, Vec<Kind>)>,
    /// Per argument: offset and kinds of the value (pointee for pointers); `None` for images.
    args: Vec<Option<(u32, Vec<Kind>)>>,
    result: Option<(u32, Vec<Kind>)>,
    size: u32,
}

fn pointee(m: &naga::Module, ty: &TypeInner) -> Option<TypeInner> {
    match *ty {
        TypeInner::Pointer { base, .. } => Some(m.types[base].inner.clone()),
        TypeInner::ValuePointer {
            size: Some(size),
            scalar,
            ..
        } => Some(TypeInner::Vector { size, scalar }),
        TypeInner::ValuePointer {
            size: None, scalar, ..
        } => Some(TypeInner::Scalar(scalar)),
        _ => None,
    }
}

impl<'a> Gen<'a, '_> {
    fn frame_layout(&self, fun: &naga::Function) -> Result<FrameLayout, JitError> {
        let v = 16 * self.q as u32;
        let mut off = 3 * v.max(16);
        let (exec, dead, count) = (0, v, 2 * v);
        let mut globals = Vec::new();
        for (h, gv) in self.m.global_variables.iter() {
            if gv.space == naga::AddressSpace::Private {
                let kinds = layout::flat_kinds(self.m, &self.m.types[gv.ty].inner)?;
                let n = kinds.len() as u32;
                globals.push((h, off, kinds));
                off += n * v;
            }
        }
        let mut args = Vec::new();
        for a in &fun.arguments {
            let ty = &self.m.types[a.ty].inner;
            let inner = match ty {
                TypeInner::Image { .. } | TypeInner::Sampler { .. } => None,
                _ => Some(pointee(self.m, ty).unwrap_or_else(|| ty.clone())),
            };
            args.push(match inner {
                Some(t) => {
                    let kinds = layout::flat_kinds(self.m, &t)?;
                    let n = kinds.len() as u32;
                    let here = off;
                    off += n * v;
                    Some((here, kinds))
                }
                None => None,
            });
        }
        let result = match &fun.result {
            Some(r) => {
                let kinds = layout::flat_kinds(self.m, &self.m.types[r.ty].inner)?;
                let here = off;
                off += kinds.len() as u32 * v;
                Some((here, kinds))
            }
            None => None,
        };
        Ok(FrameLayout {
            exec,
            dead,
            count,
            globals,
            args,
            result,
            size: off.max(16),
        })
    }

    /// Calls made when `f` is inlined completely (saturating).
    pub(super) fn call_weight(&mut self, f: Handle<naga::Function>) -> usize {
        if let Some(&w) = self.ol.weights.get(&f) {
            return w;
        }
        let mut calls = Vec::new();
        collect_calls(&self.m.functions[f].body, &mut calls);
        let mut w = 0usize;
        for c in calls {
            w = w.saturating_add(1).saturating_add(self.call_weight(c));
        }
        self.ol.weights.insert(f, w);
        w
    }

    fn store_comps(&mut self, base: Value, off: u32, v: &Val) {
        let flags = MemFlagsData::trusted();
        for (i, c) in v.0.iter().enumerate() {
            for q in 0..self.q {
                let o = off + 16 * (i * self.q + q) as u32;
                self.b.ins().store(flags, c.q[q], base, o as i32);
            }
        }
    }

    fn load_comps(&mut self, base: Value, off: u32, kinds: &[Kind]) -> Val {
        let flags = MemFlagsData::trusted();
        Val(kinds
            .iter()
            .enumerate()
            .map(|(i, &k)| Comp {
                kind: k,
                q: (0..self.q)
                    .map(|q| {
                        let o = off + 16 * (i * self.q + q) as u32;
                        self.b.ins().load(Self::vty(k), flags, base, o as i32)
                    })
                    .collect(),
            })
            .collect())
    }

    fn set_val(&mut self, set: usize) -> Val {
        let n = self.vars[set].len();
        self.load_vars(set, 0, n, &[])
    }

    fn def_set(&mut self, set: usize, v: &Val) {
        for (i, c) in v.0.iter().enumerate() {
            let (_, vars) = self.vars[set][i].clone();
            for q in 0..self.q {
                self.b.def_var(vars[q], c.q[q]);
            }
        }
    }

    fn masks_to(&mut self, base: Value, off: u32, vars: &[cranelift_frontend::Variable]) {
        for (q, &var) in vars.iter().enumerate() {
            let v = self.b.use_var(var);
            self.b.ins().store(
                MemFlagsData::trusted(),
                v,
                base,
                (off + 16 * q as u32) as i32,
            );
        }
    }

    fn masks_from(&mut self, base: Value, off: u32, vars: &[cranelift_frontend::Variable]) {
        for (q, &var) in vars.iter().enumerate() {
            let v = self.b.ins().load(
                Self::vty(Kind::B),
                MemFlagsData::trusted(),
                base,
                (off + 16 * q as u32) as i32,
            );
            self.b.def_var(var, v);
        }
    }

    /// Call `function` out of line with the already evaluated `args`.
    pub(super) fn call_outlined(
        &mut self,
        fr: &mut Frame<'a>,
        function: Handle<naga::Function>,
        args: Vec<Arg>,
        result: Option<Handle<naga::Expression>>,
    ) -> Result<(), JitError> {
        let callee = &self.m.functions[function];
        let images: Vec<Option<Handle<naga::GlobalVariable>>> = args
            .iter()
            .map(|a| match a {
                Arg::Global(g) => Some(*g),
                _ => None,
            })
            .collect();
        let key = (function, images.clone());
        let id = match self.ol.ids.get(&key) {
            Some(&id) => id,
            None => {
                let sig = super::outlined_signature(self.ptr, self.call_conv);
                let n = self.ol.pending.len();
                let id = self
                    .ol
                    .jm
                    .declare_function(&format!("outlined{n}"), Linkage::Local, &sig)
                    .map_err(|e| JitError::Codegen(e.to_string()))?;
                self.ol.ids.insert(key, id);
                self.ol.pending.push(Outlined {
                    id,
                    fun: function,
                    images,
                });
                id
            }
        };
        let fref = self.ol.jm.declare_func_in_func(id, self.b.func);
        let lay = self.frame_layout(callee)?;
        let slot = self.b.create_sized_stack_slot(StackSlotData::new(
            StackSlotKind::ExplicitSlot,
            lay.size,
            4,
        ));
        let base = self.b.ins().stack_addr(self.ptr, slot, 0);
        let saved = self.exec_vals();
        let saved_full = self.full;
        let exec = self.exec.clone();
        let dead = self.dead.clone();
        self.masks_to(base, lay.exec, &exec);
        self.masks_to(base, lay.dead, &dead);
        let n = self.b.use_var(self.loop_count);
        self.b
            .ins()
            .store(MemFlagsData::trusted(), n, base, lay.count as i32);
        for (h, off, _) in &lay.globals {
            let set = *self
                .globals
                .get(h)
                .ok_or_else(|| JitError::internal("private global"))?;
            let v = self.set_val(set);
            self.store_comps(base, *off, &v);
        }
        for (a, slot) in args.iter().zip(&lay.args) {
            match (a, slot) {
                (Arg::Val(v), Some((off, _))) => self.store_comps(base, *off, v),
                (Arg::Place(p), Some((off, _))) => {
                    let v = self.load_place(p)?;
                    self.store_comps(base, *off, &v);
                }
                (Arg::Global(_), None) => {}
                _ => return Err(JitError::internal("out-of-line argument shape")),
            }
        }
        let call = self.b.ins().call(fref, &[self.env, base]);
        let aborted = self.b.inst_results(call)[0];
        let ok = self.b.create_block();
        self.b.ins().brif(aborted, self.abort_block, &[], ok, &[]);
        self.b.switch_to_block(ok);
        self.masks_from(base, lay.dead, &dead);
        let n = self
            .b
            .ins()
            .load(I64, MemFlagsData::trusted(), base, lay.count as i32);
        self.b.def_var(self.loop_count, n);
        for (h, off, kinds) in &lay.globals {
            let set = self.globals[h];
            let v = self.load_comps(base, *off, kinds);
            self.def_set(set, &v);
        }
        // Pointees come back under the caller's mask (the callee only changed active lanes).
        for (a, slot) in args.iter().zip(&lay.args) {
            if let (Arg::Place(p), Some((off, kinds))) = (a, slot) {
                let v = self.load_comps(base, *off, kinds);
                self.store_place(p, &v)?;
            }
        }
        if let (Some(r), Some((off, kinds))) = (result, &lay.result) {
            let v = self.load_comps(base, *off, kinds);
            fr.cache[r.index()] = Some(Cached::Val(v));
        }
        self.restore_exec_after_call(&saved);
        self.full = saved_full && !self.info[function].may_kill;
        Ok(())
    }
}

fn collect_calls(blk: &naga::Block, out: &mut Vec<Handle<naga::Function>>) {
    for st in blk.iter() {
        match st {
            naga::Statement::Call { function, .. } => out.push(*function),
            naga::Statement::Block(b) => collect_calls(b, out),
            naga::Statement::If { accept, reject, .. } => {
                collect_calls(accept, out);
                collect_calls(reject, out);
            }
            naga::Statement::Loop {
                body, continuing, ..
            } => {
                collect_calls(body, out);
                collect_calls(continuing, out);
            }
            naga::Statement::Switch { cases, .. } => {
                for c in cases {
                    collect_calls(&c.body, out);
                }
            }
            _ => {}
        }
    }
}

/// Define the body of the out-of-line function `which` in the function `b` builds (signature
/// [`super::outlined_signature`]). Returns the uniform-arena bytes it reads.
pub(crate) fn translate_outlined(
    t: &Target<'_>,
    b: FunctionBuilder<'_>,
    ol: &mut Outlines,
    which: &Outlined,
) -> Result<u32, JitError> {
    let (mut g, params) = super::start(t, b, ol)?;
    let frame = params[1];
    let callee = &t.m.functions[which.fun];
    let lay = g.frame_layout(callee)?;
    let exec = g.exec.clone();
    let dead = g.dead.clone();
    g.masks_from(frame, lay.exec, &exec);
    g.masks_from(frame, lay.dead, &dead);
    g.full = false;
    let n =
        g.b.ins()
            .load(I64, MemFlagsData::trusted(), frame, lay.count as i32);
    g.b.def_var(g.loop_count, n);
    for (h, off, kinds) in &lay.globals {
        let v = g.load_comps(frame, *off, kinds);
        let set = g.new_var_set(kinds, Some(&v), false)?;
        g.globals.insert(*h, set);
    }
    let mut args = Vec::new();
    let mut pointee_sets = Vec::new();
    for (i, (a, slot)) in callee.arguments.iter().zip(&lay.args).enumerate() {
        let ty = &t.m.types[a.ty].inner;
        match (slot, pointee(t.m, ty)) {
            (Some((off, kinds)), Some(pt)) => {
                let v = g.load_comps(frame, *off, kinds);
                let set = g.new_var_set(kinds, Some(&v), false)?;
                pointee_sets.push((set, *off));
                args.push(Arg::Place(Place {
                    root: Root::Vars(set),
                    base: 0,
                    dyns: Vec::new(),
                    ty: pt,
                }));
            }
            (Some((off, kinds)), None) => {
                let v = g.load_comps(frame, *off, kinds);
                args.push(Arg::Val(v));
            }
            (None, _) => {
                let img = which
                    .images
                    .get(i)
                    .copied()
                    .flatten()
                    .ok_or_else(|| JitError::internal("out-of-line image argument"))?;
                args.push(Arg::Global(img));
            }
        }
    }
    let uni = g.analysis(callee, vec![false; callee.arguments.len()], true);
    let finfo = &t.info[which.fun];
    let mut fr = g.new_frame(callee, finfo, args, false, uni)?;
    g.block(&mut fr, &callee.body)?;
    g.b.ins().jump(g.exit_block, &[]);

    g.b.switch_to_block(g.exit_block);
    g.masks_to(frame, lay.dead, &dead);
    let n = g.b.use_var(g.loop_count);
    g.b.ins()
        .store(MemFlagsData::trusted(), n, frame, lay.count as i32);
    for (h, off, _) in &lay.globals {
        let set = g.globals[h];
        let v = g.set_val(set);
        g.store_comps(frame, *off, &v);
    }
    for (set, off) in pointee_sets {
        let v = g.set_val(set);
        g.store_comps(frame, off, &v);
    }
    if let (Some(set), Some((off, _))) = (fr.ret_set, &lay.result) {
        let v = g.set_val(set);
        g.store_comps(frame, *off, &v);
    }
    let z = g.b.ins().iconst(cranelift_codegen::ir::types::I32, 0);
    g.b.ins().return_(&[z]);

    g.b.switch_to_block(g.abort_block);
    let code = g.b.ins().iconst(
        cranelift_codegen::ir::types::I32,
        env::ABORT_LOOP_BUDGET as i64,
    );
    g.b.ins()
        .store(MemFlagsData::trusted(), code, g.env, env::OFF_ABORT);
    let one = g.b.ins().iconst(cranelift_codegen::ir::types::I32, 1);
    g.b.ins().return_(&[one]);

    g.b.seal_all_blocks();
    let bytes = g.arena_bytes;
    g.b.finalize(t.frontend);
    Ok(bytes)
}
