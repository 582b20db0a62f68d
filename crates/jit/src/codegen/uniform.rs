//! Uniformity analysis of one function instance (after the inlining decision: the arguments'
//! uniformity comes from the call site).
//!
//! An expression is *uniform* when it depends only on constants, uniform memory (the legacy
//! state block and user uniforms), uniform arguments and uniform locals; such a value is equal
//! on every lane of every quad of the batch. A local is uniform when its initialiser and every
//! value stored into it are uniform and every store happens under uniform control flow (no
//! enclosing divergent `if`, `switch` or loop), through a pointer without dynamic index, and it
//! is never passed by pointer to a call.
//!
//! Control flow: an `if` with a uniform condition is a plain branch; a loop is a plain loop when
//! its `break_if` is uniform, its `break`s and `continue`s sit under uniform `if`s only (not in a
//! `switch`, not under a divergent `if`), and it contains no `discard`, `return` or call that
//! may discard. Loops make locals stored inside them varying only when they are divergent, so the
//! analysis iterates to a fixed point (every flag only goes from uniform to varying).
//!
//! Fragment shaders that take derivatives (or implicit-LOD texture samples) observe the values
//! of inactive lanes of a quad: there, stores after a `discard`/`return` and stores in a
//! function entered under divergent control count as divergent, so that inactive lanes keep the
//! values the masked code (and the interpreter) gives them.

use std::collections::HashSet;

use naga::{Block, Expression as E, Function, Handle, Module, Statement};

/// What the code generator needs from the analysis of one function instance.
#[derive(Debug, Default)]
pub(crate) struct Uniformity {
    /// Per expression: the value (or, for pointers, the place and its indices) is uniform.
    pub(crate) exprs: Vec<bool>,
    /// Per local variable: kept as scalar values.
    pub(crate) locals: Vec<bool>,
    /// `If` and `Loop` statements (by address) compiled as plain branches / plain loops.
    pub(crate) plain: HashSet<usize>,
    /// `Call` statements (by address) reached under divergent control.
    pub(crate) divergent_calls: HashSet<usize>,
}

impl Uniformity {
    pub(crate) fn is_plain(&self, st: &Statement) -> bool {
        self.plain.contains(&key(st))
    }
    pub(crate) fn uniform(&self, h: Handle<naga::Expression>) -> bool {
        self.exprs.get(h.index()).copied().unwrap_or(false)
    }
}

pub(crate) fn key(st: &Statement) -> usize {
    st as *const Statement as usize
}

/// Whether the module's fragment code can observe inactive lanes (derivatives, implicit LOD).
pub(crate) fn derivative_sensitive(m: &Module, entry: &Function) -> bool {
    let uses = |f: &Function| {
        f.expressions.iter().any(|(_, e)| match e {
            E::Derivative { .. } => true,
            E::ImageSample { level, .. } => {
                matches!(level, naga::SampleLevel::Auto | naga::SampleLevel::Bias(_))
            }
            _ => false,
        })
    };
    uses(entry) || m.functions.iter().any(|(_, f)| uses(f))
}

#[derive(Clone, Copy)]
struct Cx {
    /// Under divergent control relative to the function's entry.
    div: bool,
    /// Under divergent control relative to the innermost loop (its breaks would diverge).
    loop_div: bool,
    /// Inside a `switch` within the innermost loop (`break` targets the switch, `continue`
    /// the loop through a mask).
    in_switch: bool,
}

struct Walk<'a> {
    m: &'a Module,
    info: &'a naga::valid::ModuleInfo,
    fun: &'a Function,
    deriv: bool,
    u: Uniformity,
    /// Loops found divergent so far (by address); monotone across passes.
    divergent_loops: HashSet<usize>,
    /// Per loop being walked: whether it can still be plain.
    loop_ok: Vec<bool>,
    sticky: bool,
    changed: bool,
}

/// Analyse `fun`. `args[i]`: value argument i is uniform. `entered_divergent`: the call site
/// is under divergent control. `deriv`: see [`derivative_sensitive`].
pub(crate) fn analyse(
    m: &Module,
    info: &naga::valid::ModuleInfo,
    fun: &Function,
    args: &[bool],
    entered_divergent: bool,
    deriv: bool,
) -> Uniformity {
    let mut w = Walk {
        m,
        info,
        fun,
        deriv,
        u: Uniformity {
            exprs: vec![false; fun.expressions.len()],
            locals: vec![true; fun.local_variables.len()],
            ..Uniformity::default()
        },
        divergent_loops: HashSet::new(),
        loop_ok: Vec::new(),
        sticky: false,
        changed: true,
    };
    // Locals passed by pointer to a call are varying (the callee may store anything).
    w.pointer_args(&fun.body);
    let start = Cx {
        div: entered_divergent && deriv,
        loop_div: false,
        in_switch: false,
    };
    // Every pass only turns flags from uniform to varying: at most one pass per flag.
    while w.changed {
        w.changed = false;
        w.exprs(args);
        for (i, (_, lv)) in fun.local_variables.iter().enumerate() {
            if let Some(init) = lv.init
                && !w.u.exprs[init.index()]
                && w.u.locals[i]
            {
                w.u.locals[i] = false;
                w.changed = true;
            }
        }
        w.u.plain.clear();
        w.u.divergent_calls.clear();
        w.sticky = false;
        w.block(&fun.body, start);
    }
    w.u
}

impl Walk<'_> {
    fn pointer_args(&mut self, blk: &Block) {
        for st in blk.iter() {
            match st {
                Statement::Call { arguments, .. } => {
                    for &a in arguments {
                        if let Some(l) = self.root_local(a) {
                            self.u.locals[l] = false;
                        }
                    }
                }
                Statement::Block(b) => self.pointer_args(b),
                Statement::If { accept, reject, .. } => {
                    self.pointer_args(accept);
                    self.pointer_args(reject);
                }
                Statement::Loop {
                    body, continuing, ..
                } => {
                    self.pointer_args(body);
                    self.pointer_args(continuing);
                }
                Statement::Switch { cases, .. } => {
                    for c in cases {
                        self.pointer_args(&c.body);
                    }
                }
                _ => {}
            }
        }
    }

    /// The local a pointer expression is rooted at, if any.
    fn root_local(&self, mut h: Handle<naga::Expression>) -> Option<usize> {
        loop {
            match self.fun.expressions[h] {
                E::LocalVariable(l) => return Some(l.index()),
                E::AccessIndex { base, .. } | E::Access { base, .. } => h = base,
                _ => return None,
            }
        }
    }

    fn has_dynamic_index(&self, mut h: Handle<naga::Expression>) -> bool {
        loop {
            match self.fun.expressions[h] {
                E::Access { .. } => return true,
                E::AccessIndex { base, .. } => h = base,
                _ => return false,
            }
        }
    }

    fn exprs(&mut self, args: &[bool]) {
        let fun = self.fun;
        for (h, e) in fun.expressions.iter() {
            let i = h.index();
            let get = |x: Handle<naga::Expression>, ex: &[bool]| x.index() < i && ex[x.index()];
            let ex = &self.u.exprs;
            let u = match *e {
                E::Literal(_) | E::Constant(_) | E::ZeroValue(_) | E::Override(_) => true,
                E::Compose { ref components, .. } => components.iter().all(|&c| get(c, ex)),
                E::Splat { value, .. } => get(value, ex),
                E::Swizzle { vector, .. } => get(vector, ex),
                E::AccessIndex { base, .. } => get(base, ex),
                E::Access { base, index } => get(base, ex) && get(index, ex),
                E::FunctionArgument(a) => {
                    let ty = &self.m.types[fun.arguments[a as usize].ty].inner;
                    !matches!(
                        ty,
                        naga::TypeInner::Pointer { .. } | naga::TypeInner::ValuePointer { .. }
                    ) && args.get(a as usize).copied().unwrap_or(false)
                }
                E::GlobalVariable(g) => {
                    self.m.global_variables[g].space == naga::AddressSpace::Uniform
                }
                E::LocalVariable(l) => self.u.locals[l.index()],
                E::Load { pointer } => get(pointer, ex),
                E::Unary { expr, .. } => get(expr, ex),
                E::Binary { left, right, .. } => get(left, ex) && get(right, ex),
                E::Select {
                    condition,
                    accept,
                    reject,
                } => get(condition, ex) && get(accept, ex) && get(reject, ex),
                E::Relational { argument, .. } => get(argument, ex),
                E::Math {
                    arg,
                    arg1,
                    arg2,
                    arg3,
                    ..
                } => get(arg, ex) && [arg1, arg2, arg3].into_iter().flatten().all(|a| get(a, ex)),
                E::As { expr, .. } => get(expr, ex),
                _ => false,
            };
            self.u.exprs[i] = u;
        }
    }

    fn e(&self, h: Handle<naga::Expression>) -> bool {
        self.u.exprs[h.index()]
    }

    fn set_varying(&mut self, l: usize) {
        if self.u.locals[l] {
            self.u.locals[l] = false;
            self.changed = true;
        }
    }

    fn break_out(&mut self) {
        if let Some(ok) = self.loop_ok.last_mut() {
            *ok = false;
        }
    }

    fn block(&mut self, blk: &Block, cx: Cx) {
        for st in blk.iter() {
            self.stmt(st, cx);
        }
    }

    fn stmt(&mut self, st: &Statement, cx: Cx) {
        match st {
            Statement::Block(b) => self.block(b, cx),
            Statement::If {
                condition,
                accept,
                reject,
            } => {
                let inner = if self.e(*condition) {
                    self.u.plain.insert(key(st));
                    cx
                } else {
                    Cx {
                        div: true,
                        loop_div: true,
                        ..cx
                    }
                };
                self.block(accept, inner);
                self.block(reject, inner);
            }
            Statement::Switch { cases, .. } => {
                let inner = Cx {
                    div: true,
                    loop_div: true,
                    in_switch: true,
                };
                for c in cases {
                    self.block(&c.body, inner);
                }
            }
            Statement::Loop {
                body,
                continuing,
                break_if,
            } => {
                let k = key(st);
                let plain = !self.divergent_loops.contains(&k)
                    && break_if.is_none_or(|c| self.e(c))
                    && !self.leaves_function(body)
                    && !self.leaves_function(continuing);
                let inner = if plain {
                    Cx {
                        div: cx.div,
                        loop_div: false,
                        in_switch: false,
                    }
                } else {
                    Cx {
                        div: true,
                        loop_div: true,
                        in_switch: false,
                    }
                };
                self.loop_ok.push(plain);
                self.block(body, inner);
                self.block(continuing, inner);
                let ok = self.loop_ok.pop().unwrap_or(false);
                if ok {
                    self.u.plain.insert(k);
                } else if self.divergent_loops.insert(k) {
                    self.changed = true;
                }
            }
            Statement::Break if !cx.in_switch && cx.loop_div => self.break_out(),
            Statement::Continue if cx.in_switch || cx.loop_div => self.break_out(),
            Statement::Kill | Statement::Return { .. } if self.deriv => self.sticky = true,
            Statement::Store { pointer, value } => {
                if let Some(l) = self.root_local(*pointer)
                    && (cx.div
                        || self.sticky
                        || !self.e(*value)
                        || self.has_dynamic_index(*pointer))
                {
                    self.set_varying(l);
                }
            }
            Statement::Call { function, .. } => {
                if cx.div || self.sticky {
                    self.u.divergent_calls.insert(key(st));
                }
                if self.deriv && self.info[*function].may_kill {
                    self.sticky = true;
                }
            }
            _ => {}
        }
    }

    /// `discard`, `return` or a call that may discard anywhere inside.
    fn leaves_function(&self, blk: &Block) -> bool {
        blk.iter().any(|st| match st {
            Statement::Kill | Statement::Return { .. } => true,
            Statement::Call { function, .. } => self.info[*function].may_kill,
            Statement::Block(b) => self.leaves_function(b),
            Statement::If { accept, reject, .. } => {
                self.leaves_function(accept) || self.leaves_function(reject)
            }
            Statement::Loop {
                body, continuing, ..
            } => self.leaves_function(body) || self.leaves_function(continuing),
            Statement::Switch { cases, .. } => cases.iter().any(|c| self.leaves_function(&c.body)),
            _ => false,
        })
    }
}
