//! Kernel build: from a naga module to a [`Program`] — where every expression value, local,
//! private global and uniform scalar lives, and which slots the entry point reads and writes.
//!
//! Nothing here runs per lane; every unsupported IR shape is rejected now as an
//! [`InterpError`], so execution never meets a construct it cannot handle.

use naga::{
    AddressSpace, Binding, BuiltIn, Expression as E, Function, Handle, Module, ShaderStage,
    Statement as S, TypeInner,
};
use vitrail_kernel::{BindingMap, BindingTarget, IoKind, IoSlot, SamplerKind, StageIo};

use crate::InterpError;
use crate::layout::{self, Kind, Shape, UniformRule};

/// One flat scalar for the 4 lanes of a group (bit patterns: f32, i32, u32, bool as 0/1).
pub(crate) type L = [u32; 4];

/// What a pointer points into.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Root {
    /// The mutable memory of privates and locals; `off` are absolute flat indices.
    Mem,
    /// A uniform global (index into [`Program::uniforms`]); `off` index its offset table.
    Uniform(u32),
}

/// A pointer value for the 4 lanes (dynamic indices may differ per lane).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Place {
    pub(crate) root: Root,
    pub(crate) off: [u32; 4],
}

impl Place {
    pub(crate) const NULL: Place = Place {
        root: Root::Mem,
        off: [0; 4],
    };
}

/// Where an expression's value lives and the facts its evaluation needs.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ExprPlan {
    /// First flat scalar in the register file.
    pub(crate) reg: u32,
    /// Flat size of the value (0 for pointers).
    pub(crate) size: u32,
    pub(crate) shape: Shape,
    pub(crate) ptr: bool,
    /// `AccessIndex`: flat offset of the part; `Access`: element size.
    pub(crate) a: u32,
    /// `AccessIndex`: flat size of the part; `Access`: element count.
    pub(crate) b: u32,
}

pub(crate) struct LocalPlan {
    pub(crate) mem: u32,
    pub(crate) size: u32,
    /// Flat initial value; empty means zero.
    pub(crate) init: Vec<u32>,
}

pub(crate) struct FnPlan {
    pub(crate) name: String,
    pub(crate) exprs: Vec<ExprPlan>,
    pub(crate) ptr_base: usize,
    pub(crate) locals: Vec<LocalPlan>,
    /// Register and flat size of the return value.
    pub(crate) result: Option<(u32, u32)>,
    /// For each argument, the `FunctionArgument(i)` expressions that read it.
    pub(crate) arg_exprs: Vec<Vec<u32>>,
    /// Expressions an `Emit` need not evaluate (see [`crate::uses`]).
    pub(crate) skip: Vec<bool>,
    /// Lane-invariant expressions, evaluated once per uniform state.
    pub(crate) hoist: Vec<Handle<naga::Expression>>,
}

pub(crate) struct UniformPlan {
    pub(crate) legacy: bool,
    /// Byte offset of each flat scalar in the legacy block or the arena.
    pub(crate) offsets: Vec<u32>,
}

/// An input slot: copy `comps` components of slot `slot` into argument `arg`.
pub(crate) struct InPlan {
    pub(crate) arg: usize,
    pub(crate) comps: usize,
    pub(crate) kind: Kind,
}

/// An output slot: `comps` components at flat offset `flat` of the entry point's result.
pub(crate) struct OutPlan {
    pub(crate) flat: usize,
    pub(crate) comps: usize,
    pub(crate) kind: Kind,
}

pub(crate) struct Program {
    /// The module's functions (by handle index), then the entry point's.
    pub(crate) funcs: Vec<Function>,
    pub(crate) stage: ShaderStage,
    /// One plan per module function (by handle index), then the entry point's.
    pub(crate) fns: Vec<FnPlan>,
    pub(crate) regs_init: Vec<L>,
    pub(crate) ptrs_init: Vec<Place>,
    pub(crate) mem_size: usize,
    /// Private globals occupy `mem[..privates_size]` (locals follow, set at each call).
    pub(crate) privates_size: usize,
    /// The uniform words (legacy block?, byte offset) the hoisted expressions read: when
    /// none of them changed since the last call, the hoisted values are still valid.
    pub(crate) watch: Vec<(bool, u32)>,
    pub(crate) privates_init: Vec<(u32, Vec<u32>)>,
    pub(crate) uniforms: Vec<Option<UniformPlan>>,
    /// Per global: the texture half of a sampler, `(unit_offset, kind)`.
    pub(crate) textures: Vec<Option<(u32, SamplerKind)>>,
    pub(crate) io: StageIo,
    pub(crate) inputs: Vec<InPlan>,
    pub(crate) outputs: Vec<OutPlan>,
    pub(crate) may_discard: bool,
    pub(crate) writes_depth: bool,
}

impl Program {
    pub(crate) fn entry_fn(&self) -> usize {
        self.fns.len() - 1
    }
    pub(crate) fn function(&self, id: usize) -> &Function {
        &self.funcs[id]
    }
}

/// The pointee of a pointer type, as a type.
pub(crate) fn pointee(module: &Module, inner: &TypeInner) -> Option<TypeInner> {
    match *inner {
        TypeInner::Pointer { base, .. } => Some(module.types[base].inner.clone()),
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

pub(crate) fn build(
    module: &Module,
    info: &naga::valid::ModuleInfo,
    bindings: &BindingMap,
    stage: ShaderStage,
) -> Result<Program, InterpError> {
    let entry_index = module
        .entry_points
        .iter()
        .position(|ep| ep.stage == stage)
        .ok_or_else(|| InterpError::new(format!("no {stage:?} entry point in the module")))?;
    let ep = &module.entry_points[entry_index];
    let nfn = module.functions.len();

    // Reachability and recursion (naga's validator already refuses recursion; an executor
    // that inlines or recurses must not trust that blindly).
    let mut reach = vec![false; nfn];
    let mut state = vec![0u8; nfn + 1];
    visit_calls(module, &ep.function, &mut reach, &mut state)?;

    // Globals: privates get memory, uniforms an offset table, textures their unit offset.
    let mut mem_size = 0usize;
    let mut global_mem = vec![0u32; module.global_variables.len()];
    let mut privates_init = Vec::new();
    let mut uniforms = Vec::new();
    let mut textures = Vec::new();
    for (h, g) in module.global_variables.iter() {
        let mut uplan = None;
        let mut tex = None;
        match g.space {
            AddressSpace::Private | AddressSpace::WorkGroup => {
                global_mem[h.index()] = mem_size as u32;
                if let Some(init) = g.init {
                    let mut v = Vec::new();
                    layout::const_eval(module, init, &mut v)?;
                    privates_init.push((mem_size as u32, v));
                }
                mem_size += layout::flat(&module.types, g.ty)?;
            }
            AddressSpace::Uniform | AddressSpace::Handle => {
                let name = g.name.as_deref().unwrap_or("?");
                let binding = g.binding.as_ref().map(|b| b.binding);
                let target = binding.and_then(|b| bindings.get(b));
                match (g.space, target) {
                    (AddressSpace::Uniform, Some(BindingTarget::Legacy)) => {
                        let mut offsets = Vec::new();
                        let inner = &module.types[g.ty].inner;
                        layout::uniform_offsets(
                            &module.types,
                            inner,
                            UniformRule::Ir,
                            0,
                            &mut offsets,
                        )?;
                        uplan = Some(UniformPlan {
                            legacy: true,
                            offsets,
                        });
                    }
                    (AddressSpace::Uniform, Some(BindingTarget::Arena { offset })) => {
                        let mut offsets = Vec::new();
                        let inner = &module.types[g.ty].inner;
                        layout::uniform_offsets(
                            &module.types,
                            inner,
                            UniformRule::Std140,
                            offset,
                            &mut offsets,
                        )?;
                        uplan = Some(UniformPlan {
                            legacy: false,
                            offsets,
                        });
                    }
                    (AddressSpace::Handle, Some(BindingTarget::Texture { unit_offset, kind })) => {
                        tex = Some((unit_offset, kind));
                    }
                    (AddressSpace::Handle, Some(BindingTarget::Sampler)) => {}
                    (_, t) => {
                        // Only an error if the entry point actually uses it.
                        if !info.get_entry_point(entry_index)[h].is_empty() {
                            return Err(InterpError::new(format!(
                                "global `{name}` (binding {binding:?}) has no usable binding target ({t:?})"
                            )));
                        }
                    }
                }
            }
            other => {
                if !info.get_entry_point(entry_index)[h].is_empty() {
                    return Err(InterpError::new(format!(
                        "global in address space {other:?}"
                    )));
                }
            }
        }
        uniforms.push(uplan);
        textures.push(tex);
    }

    let privates_size = mem_size;
    let mut regs_init: Vec<L> = Vec::new();
    let mut ptrs_init: Vec<Place> = Vec::new();
    let mut fns = Vec::with_capacity(nfn + 1);
    let mut ctx = PlanCtx {
        module,
        global_mem: &global_mem,
        regs: &mut regs_init,
        ptrs: &mut ptrs_init,
        mem_size: &mut mem_size,
    };
    for (h, f) in module.functions.iter() {
        if reach[h.index()] {
            fns.push(ctx.plan_fn(f, &info[h])?);
        } else {
            fns.push(FnPlan {
                name: f.name.clone().unwrap_or_default(),
                exprs: Vec::new(),
                ptr_base: 0,
                locals: Vec::new(),
                result: None,
                arg_exprs: Vec::new(),
                skip: Vec::new(),
                hoist: Vec::new(),
            });
        }
    }
    fns.push(ctx.plan_fn(&ep.function, info.get_entry_point(entry_index))?);

    let watch = watch_list(module, &ep.function, &fns, &ptrs_init, &uniforms);
    let (io, inputs, outputs) = plan_io(module, &ep.function, stage)?;
    let writes_depth = io.output(IoKind::FragDepth).is_some();
    let may_discard = info.get_entry_point(entry_index).may_kill
        || module
            .functions
            .iter()
            .any(|(h, f)| reach[h.index()] && has_kill(&f.body))
        || has_kill(&ep.function.body);

    Ok(Program {
        funcs: module
            .functions
            .iter()
            .map(|(_, f)| f.clone())
            .chain(std::iter::once(ep.function.clone()))
            .collect(),
        stage,
        fns,
        regs_init,
        ptrs_init,
        mem_size,
        privates_size,
        watch,
        privates_init,
        uniforms,
        textures,
        io,
        inputs,
        outputs,
        may_discard,
        writes_depth,
    })
}

fn watch_list(
    module: &Module,
    entry: &Function,
    fns: &[FnPlan],
    ptrs: &[Place],
    uniforms: &[Option<UniformPlan>],
) -> Vec<(bool, u32)> {
    let mut watch = Vec::new();
    for (fid, fp) in fns.iter().enumerate() {
        let f = module.functions.iter().nth(fid).map_or(entry, |(_, f)| f);
        for &h in &fp.hoist {
            let E::Load { pointer } = f.expressions[h] else {
                continue;
            };
            let pl = ptrs[fp.ptr_base + pointer.index()];
            let Root::Uniform(g) = pl.root else { continue };
            let Some(up) = uniforms.get(g as usize).and_then(|u| u.as_ref()) else {
                continue;
            };
            for k in 0..fp.exprs[h.index()].size {
                if let Some(&b) = up.offsets.get((pl.off[0] + k) as usize) {
                    watch.push((up.legacy, b));
                }
            }
        }
    }
    watch.sort_unstable();
    watch.dedup();
    watch
}

/// The variant name of an IR node (`ImageStore`, `Atomic`, …) for error messages.
fn variant_name(x: &impl std::fmt::Debug) -> String {
    let s = format!("{x:?}");
    s.split([' ', '(', '{']).next().unwrap_or("?").to_string()
}

fn has_kill(block: &naga::Block) -> bool {
    block.iter().any(|s| match s {
        S::Kill => true,
        S::Block(b) => has_kill(b),
        S::If { accept, reject, .. } => has_kill(accept) || has_kill(reject),
        S::Switch { cases, .. } => cases.iter().any(|c| has_kill(&c.body)),
        S::Loop {
            body, continuing, ..
        } => has_kill(body) || has_kill(continuing),
        _ => false,
    })
}

/// Depth-first walk of the call graph from `f`; `state`: 0 unvisited, 1 on stack, 2 done.
fn visit_calls(
    module: &Module,
    f: &Function,
    reach: &mut [bool],
    state: &mut [u8],
) -> Result<(), InterpError> {
    let mut callees = Vec::new();
    collect_calls(&f.body, &mut callees)?;
    for c in callees {
        let i = c.index();
        let name = module.functions[c].name.as_deref().unwrap_or("?");
        match state[i] {
            1 => {
                return Err(InterpError::new(format!(
                    "recursive call of function `{name}`"
                )));
            }
            2 => continue,
            _ => {}
        }
        state[i] = 1;
        reach[i] = true;
        visit_calls(module, &module.functions[c], reach, state)?;
        state[i] = 2;
    }
    Ok(())
}

/// Collect callees and reject statements the interpreter does not execute.
fn collect_calls(block: &naga::Block, out: &mut Vec<Handle<Function>>) -> Result<(), InterpError> {
    for s in block.iter() {
        match s {
            S::Call { function, .. } => out.push(*function),
            S::Block(b) => collect_calls(b, out)?,
            S::If { accept, reject, .. } => {
                collect_calls(accept, out)?;
                collect_calls(reject, out)?;
            }
            S::Switch { cases, .. } => {
                for c in cases {
                    collect_calls(&c.body, out)?;
                }
            }
            S::Loop {
                body, continuing, ..
            } => {
                collect_calls(body, out)?;
                collect_calls(continuing, out)?;
            }
            S::Emit(_) | S::Break | S::Continue | S::Return { .. } | S::Kill | S::Store { .. } => {}
            // Barriers order memory between invocations; a lockstep interpreter has nothing to do.
            S::ControlBarrier(_) | S::MemoryBarrier(_) => {}
            other => {
                return Err(InterpError::new(format!(
                    "statement {}",
                    variant_name(other)
                )));
            }
        }
    }
    Ok(())
}

struct PlanCtx<'a> {
    module: &'a Module,
    global_mem: &'a [u32],
    regs: &'a mut Vec<L>,
    ptrs: &'a mut Vec<Place>,
    mem_size: &'a mut usize,
}

impl PlanCtx<'_> {
    fn plan_fn(
        &mut self,
        f: &Function,
        fi: &naga::valid::FunctionInfo,
    ) -> Result<FnPlan, InterpError> {
        let module = self.module;
        let types = &module.types;
        let name = f.name.clone().unwrap_or_else(|| "main".into());
        let ctx_err =
            |e: InterpError| InterpError::new(format!("in function `{name}`: {}", e.message));

        let mut locals = Vec::new();
        for (_, lv) in f.local_variables.iter() {
            let size = layout::flat(types, lv.ty).map_err(ctx_err)? as u32;
            let mut init = Vec::new();
            if let Some(h) = lv.init {
                // Local initialisers are constant expressions of the function's arena.
                const_eval_local(module, f, h, &mut init).map_err(ctx_err)?;
            }
            locals.push(LocalPlan {
                mem: *self.mem_size as u32,
                size,
                init,
            });
            *self.mem_size += size as usize;
        }

        let ptr_base = self.ptrs.len();
        let mut exprs = Vec::with_capacity(f.expressions.len());
        let mut arg_exprs = vec![Vec::new(); f.arguments.len()];
        for (h, e) in f.expressions.iter() {
            let inner = fi[h].ty.inner_with(types);
            let ptr = matches!(
                inner,
                TypeInner::Pointer { .. } | TypeInner::ValuePointer { .. }
            );
            let size = layout::flat_inner(types, inner).map_err(ctx_err)? as u32;
            let shape = layout::shape_of(inner).map_err(ctx_err)?;
            let reg = self.regs.len() as u32;
            self.regs
                .extend(std::iter::repeat_n([0u32; 4], size as usize));
            self.ptrs.push(Place::NULL);
            let mut p = ExprPlan {
                reg,
                size,
                shape,
                ptr,
                a: 0,
                b: 0,
            };
            let base_inner = |b: Handle<naga::Expression>| -> Result<TypeInner, InterpError> {
                let bi = fi[b].ty.inner_with(types);
                Ok(pointee(module, bi).unwrap_or_else(|| bi.clone()))
            };
            match *e {
                E::Literal(ref lit) => {
                    self.regs[reg as usize] = [layout::literal_bits(lit).map_err(ctx_err)?; 4];
                }
                E::Constant(c) => {
                    let mut v = Vec::new();
                    layout::const_eval(module, module.constants[c].init, &mut v)
                        .map_err(ctx_err)?;
                    self.fill(reg, &v);
                }
                E::ZeroValue(_) => {}
                E::GlobalVariable(g) => {
                    let gv = &module.global_variables[g];
                    let slot = &mut self.ptrs[ptr_base + h.index()];
                    match gv.space {
                        AddressSpace::Handle => self.regs[reg as usize] = [g.index() as u32; 4],
                        AddressSpace::Uniform => {
                            *slot = Place {
                                root: Root::Uniform(g.index() as u32),
                                off: [0; 4],
                            };
                        }
                        _ => {
                            *slot = Place {
                                root: Root::Mem,
                                off: [self.global_mem[g.index()]; 4],
                            }
                        }
                    }
                }
                E::LocalVariable(l) => {
                    self.ptrs[ptr_base + h.index()] = Place {
                        root: Root::Mem,
                        off: [locals[l.index()].mem; 4],
                    };
                }
                E::FunctionArgument(i) => {
                    let list = arg_exprs
                        .get_mut(i as usize)
                        .ok_or_else(|| InterpError::new("function argument index out of range"))?;
                    list.push(h.index() as u32);
                }
                E::AccessIndex { base, index } => {
                    let bi = base_inner(base)?;
                    let (off, sz) = layout::part(types, &bi, index).map_err(ctx_err)?;
                    p.a = off as u32;
                    p.b = sz as u32;
                }
                E::Access { base, .. } => {
                    let bi = base_inner(base)?;
                    let (es, n) = layout::elements(types, &bi).map_err(ctx_err)?;
                    p.a = es as u32;
                    p.b = n as u32;
                }
                E::ImageSample {
                    ref level,
                    offset,
                    gather,
                    ..
                } => {
                    if offset.is_some() || gather.is_some() {
                        return Err(ctx_err(InterpError::new("texture offsets and gathers")));
                    }
                    if let naga::SampleLevel::Gradient { .. } = level {
                        return Err(ctx_err(InterpError::new(
                            "texture lookups with explicit gradients",
                        )));
                    }
                }
                E::Compose { .. }
                | E::Splat { .. }
                | E::Swizzle { .. }
                | E::Load { .. }
                | E::Unary { .. }
                | E::Binary { .. }
                | E::Select { .. }
                | E::Derivative { .. }
                | E::Relational { .. }
                | E::As { .. }
                | E::Bitcast { .. }
                | E::CallResult(_)
                | E::ImageQuery { .. } => {}
                E::Math { fun, .. } => crate::math::check(fun).map_err(ctx_err)?,
                ref other => {
                    return Err(ctx_err(InterpError::new(format!(
                        "expression {}",
                        variant_name(other)
                    ))));
                }
            }
            exprs.push(p);
        }
        let result = match &f.result {
            Some(r) => {
                let size = layout::flat(types, r.ty).map_err(ctx_err)?;
                let reg = self.regs.len() as u32;
                self.regs.extend(std::iter::repeat_n([0u32; 4], size));
                Some((reg, size as u32))
            }
            None => None,
        };
        let crate::uses::Pruned { skip, hoist } =
            crate::uses::prune(f, &exprs, &mut self.ptrs[ptr_base..]);
        Ok(FnPlan {
            name,
            skip,
            hoist,
            exprs,
            ptr_base,
            locals,
            result,
            arg_exprs,
        })
    }

    fn fill(&mut self, reg: u32, v: &[u32]) {
        for (k, &x) in v.iter().enumerate() {
            if let Some(r) = self.regs.get_mut(reg as usize + k) {
                *r = [x; 4];
            }
        }
    }
}

/// A local initialiser lives in the function's own expression arena (constant expressions).
fn const_eval_local(
    module: &Module,
    f: &Function,
    h: Handle<naga::Expression>,
    out: &mut Vec<u32>,
) -> Result<(), InterpError> {
    match f.expressions[h] {
        E::Literal(ref lit) => out.push(layout::literal_bits(lit)?),
        E::Constant(c) => layout::const_eval(module, module.constants[c].init, out)?,
        E::ZeroValue(ty) => out.extend(std::iter::repeat_n(0, layout::flat(&module.types, ty)?)),
        E::Compose { ref components, .. } => {
            for &c in components {
                const_eval_local(module, f, c, out)?;
            }
        }
        E::Splat { size, value } => {
            let start = out.len();
            const_eval_local(module, f, value, out)?;
            let v = out[start..].to_vec();
            for _ in 1..size as usize {
                out.extend_from_slice(&v);
            }
        }
        ref other => return Err(InterpError::new(format!("local initialiser {other:?}"))),
    }
    Ok(())
}

fn io_kind(binding: &Binding, stage: ShaderStage, input: bool) -> Result<IoKind, InterpError> {
    Ok(match *binding {
        Binding::Location { location, .. } => IoKind::Location(location),
        Binding::BuiltIn(b) => match (b, stage, input) {
            (BuiltIn::Position { .. }, ShaderStage::Vertex, false) => IoKind::Position,
            (BuiltIn::Position { .. }, ShaderStage::Fragment, true) => IoKind::FragCoord,
            (BuiltIn::PointSize, ShaderStage::Vertex, false) => IoKind::PointSize,
            (BuiltIn::FrontFacing, ShaderStage::Fragment, true) => IoKind::FrontFacing,
            (BuiltIn::PointCoord, ShaderStage::Fragment, true) => IoKind::PointCoord,
            (BuiltIn::FragDepth, ShaderStage::Fragment, false) => IoKind::FragDepth,
            (other, _, _) => {
                let dir = if input { "input" } else { "output" };
                return Err(InterpError::new(format!(
                    "built-in {other:?} as a {stage:?} {dir}"
                )));
            }
        },
    })
}

fn io_shape(
    module: &Module,
    ty: Handle<naga::Type>,
    what: &str,
) -> Result<(usize, Kind), InterpError> {
    let inner = &module.types[ty].inner;
    let shape = layout::shape_of(inner)?;
    let comps = layout::flat_inner(&module.types, inner)?;
    if shape.kind == Kind::Other || shape.is_matrix() || comps == 0 || comps > 4 {
        return Err(InterpError::new(format!(
            "{what} of type {inner:?} (the interface carries scalars and vectors)"
        )));
    }
    Ok((comps, shape.kind))
}

#[allow(clippy::type_complexity, reason = "one internal call site")]
fn plan_io(
    module: &Module,
    f: &Function,
    stage: ShaderStage,
) -> Result<(StageIo, Vec<InPlan>, Vec<OutPlan>), InterpError> {
    let mut io = StageIo::default();
    let mut inputs = Vec::new();
    let mut outputs = Vec::new();
    for (i, arg) in f.arguments.iter().enumerate() {
        let name = arg.name.as_deref().unwrap_or("?");
        let binding = arg.binding.as_ref().ok_or_else(|| {
            InterpError::new(format!("entry point argument `{name}` without a binding"))
        })?;
        let kind = io_kind(binding, stage, true)?;
        let (comps, k) = io_shape(module, arg.ty, &format!("input `{name}`"))?;
        io.inputs.push(IoSlot {
            kind,
            components: comps as u8,
        });
        inputs.push(InPlan {
            arg: i,
            comps,
            kind: k,
        });
    }
    if let Some(r) = &f.result {
        match (&r.binding, &module.types[r.ty].inner) {
            (Some(b), _) => {
                let kind = io_kind(b, stage, false)?;
                let (comps, k) = io_shape(module, r.ty, "entry point result")?;
                io.outputs.push(IoSlot {
                    kind,
                    components: comps as u8,
                });
                outputs.push(OutPlan {
                    flat: 0,
                    comps,
                    kind: k,
                });
            }
            (None, TypeInner::Struct { members, .. }) => {
                let mut flat = 0;
                for m in members {
                    let name = m.name.as_deref().unwrap_or("?");
                    let b = m.binding.as_ref().ok_or_else(|| {
                        InterpError::new(format!("output member `{name}` without a binding"))
                    })?;
                    let kind = io_kind(b, stage, false)?;
                    let (comps, k) = io_shape(module, m.ty, &format!("output `{name}`"))?;
                    io.outputs.push(IoSlot {
                        kind,
                        components: comps as u8,
                    });
                    outputs.push(OutPlan {
                        flat,
                        comps,
                        kind: k,
                    });
                    flat += comps;
                }
            }
            (None, other) => {
                return Err(InterpError::new(format!(
                    "entry point result of type {other:?} without a binding"
                )));
            }
        }
    }
    Ok((io, inputs, outputs))
}
