//! naga IR → one Cranelift function per stage: the entry wrapper with user functions inlined (up
//! to `INLINE_BUDGET` call sites per function, then out of line: `outline`), every value
//! scalarised into per-quad lane vectors (uniform values into scalars: `uniform`), divergent
//! control flow under execution masks (notes §3.4).
//!
//! Values are lists of scalar components ([`Val`]); each component is `Q` vectors (one per quad:
//! `f32x4` for floats, `i32x4` for ints and boolean masks). Locals and private globals live in
//! cranelift-frontend `Variable`s, one per component per quad, so the SSA builder makes the phis
//! and a masked store is one `bitselect`. Uniforms are read from memory at offsets known at
//! compile time (plus clamped dynamic indices).

#![allow(
    clippy::needless_range_loop,
    reason = "per-quad loops index several parallel per-quad vectors at once"
)]

mod explog;
mod expr;
mod io;
mod math;
mod outline;
pub(crate) use outline::translate_outlined;
mod place;
mod stmt;
pub(crate) mod uniform;

use std::collections::HashMap;
use std::rc::Rc;

use cranelift_codegen::ir::condcodes::FloatCC;
use cranelift_codegen::ir::types::{F32, F32X4, I8X16, I32, I32X4, I64};
use cranelift_codegen::ir::{
    AbiParam, Block, Endianness, FuncRef, GlobalValueData, InstBuilder, MemFlagsData, SigRef,
    Signature, StackSlot, StackSlotData, StackSlotKind, Type, Value,
};
use cranelift_codegen::isa::CallConv;
use cranelift_frontend::{FunctionBuilder, Variable};
use cranelift_module::{DataDescription, DataId, FuncId, Linkage, Module as _};
use naga::{Handle, Module, ShaderStage, TypeInner};
use vitrail_kernel::{BindingMap, StageIo};

use crate::JitError;
use crate::env;
use crate::layout::{self, Kind, Rule};

/// Most inlined call sites in one Cranelift function; a call whose complete inlining would go
/// past it is made out of line (piglit's inline-explosion tests).
const INLINE_BUDGET: usize = 256;

/// One scalar component for all quads of the batch.
#[derive(Clone, Debug)]
pub(crate) struct Comp {
    pub(crate) kind: Kind,
    pub(crate) q: Vec<Value>,
}

/// A flattened value (see `layout`).
#[derive(Clone, Debug)]
pub(crate) struct Val(pub(crate) Vec<Comp>);

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum MemBase {
    Legacy,
    Arena,
}

#[derive(Clone, Copy, Debug)]
enum Root {
    /// A variable set (local or private global).
    Vars(usize),
    /// Uniform memory.
    Mem(MemBase, Rule),
}

/// A dynamic index: per-quad `i32x4` index, stride (components or bytes), element count.
#[derive(Clone, Debug)]
struct Dyn {
    idx: Vec<Value>,
    stride: u32,
    count: u32,
}

/// A resolved pointer expression: base offset (components for variables, bytes for memory)
/// plus clamped dynamic indices, and the pointee type.
#[derive(Clone, Debug)]
struct Place {
    root: Root,
    base: u32,
    dyns: Vec<Dyn>,
    ty: TypeInner,
}

#[derive(Clone, Debug)]
enum Cached {
    Val(Val),
    Place(Place),
}

/// What a function argument is bound to in an inlined frame.
#[derive(Clone, Debug)]
enum Arg {
    Val(Val),
    Place(Place),
    Global(Handle<naga::GlobalVariable>),
}

struct LoopCtx {
    /// Masks of lanes that left by `break` / `continue` (empty for a plain loop).
    brk: Vec<Variable>,
    cont: Vec<Variable>,
    /// A plain (uniform) loop: the blocks `break` and `continue` jump to.
    plain: Option<(Block, Block)>,
}

/// One inlined function instance.
struct Frame<'a> {
    fun: &'a naga::Function,
    finfo: &'a naga::valid::FunctionInfo,
    cache: Vec<Option<Cached>>,
    locals: Vec<usize>,
    args: Vec<Arg>,
    ret_set: Option<usize>,
    ret_mask: Option<Vec<Variable>>,
    loops: Vec<LoopCtx>,
    is_entry: bool,
    /// Uniformity of this instance's expressions, locals and control flow.
    uni: Rc<uniform::Uniformity>,
}

/// What code generation learned about the stage's interface.
#[derive(Clone, Debug)]
pub(crate) struct StageDesc {
    pub(crate) io: StageIo,
    pub(crate) may_discard: bool,
    pub(crate) writes_depth: bool,
    /// Bytes of the uniform arena the code reads (checked against `KernelEnv::uniforms`).
    pub(crate) arena_bytes: u32,
}

/// The kernel's signature: `(env, inputs, outputs, live) -> surviving lanes`.
pub(crate) fn kernel_signature(ptr: Type, call_conv: CallConv) -> Signature {
    let mut sig = Signature::new(call_conv);
    sig.params.extend([
        AbiParam::new(ptr),
        AbiParam::new(ptr),
        AbiParam::new(ptr),
        AbiParam::new(I32),
    ]);
    sig.returns.push(AbiParam::new(I32));
    sig
}

pub(crate) struct Gen<'a, 'b> {
    m: &'a Module,
    info: &'a naga::valid::ModuleInfo,
    bindings: &'a BindingMap,
    /// Texture bindings whose unit and texture class are baked in (`crate::Specialisation`).
    spec: &'a [crate::SpecTexture],
    stage: ShaderStage,
    b: FunctionBuilder<'b>,
    ptr: Type,
    q: usize,
    lanes: usize,
    env: Value,
    outputs: Value,
    legacy_ptr: Value,
    arena_ptr: Value,
    budget: Value,
    loop_count: Variable,
    exec: Vec<Variable>,
    dead: Vec<Variable>,
    /// Known at compile time that every lane is active (stores need no mask).
    full: bool,
    vars: Vec<Vec<(Kind, Vec<Variable>)>>,
    globals: HashMap<Handle<naga::GlobalVariable>, usize>,
    abort_block: Block,
    exit_block: Block,
    scratch: StackSlot,
    math_sig: SigRef,
    sample_sig: SigRef,
    inlined: usize,
    desc: StageDesc,
    arena_bytes: u32,
    /// Splatted vector -> the scalar it was splatted from (uniform values).
    scal: HashMap<Value, Value>,
    /// Per variable set: uniform (one scalar `Variable` per component instead of one per quad).
    uni_sets: Vec<bool>,
    /// Fragment code observes inactive lanes (see `uniform::derivative_sensitive`).
    deriv: bool,
    /// Memoised analyses: (function address, uniform value arguments, entered divergent).
    uni_cache: HashMap<(usize, Vec<bool>, bool), Rc<uniform::Uniformity>>,
    /// Out-of-line functions of this kernel (and the module that will hold them).
    ol: &'b mut Outlines,
    call_conv: CallConv,
    /// The ISA has fused multiply-add (`fma` lowers to one `vfmadd`): inline math uses it.
    fma: bool,
    /// Address of this kernel's constant pool (`Outlines::pool`), defined in the entry block.
    kbase: Value,
    /// The pool address loaded in each block of this function so far (`block_kbase`).
    kblocks: HashMap<Block, Value>,
    /// This function's reference to the math helper's preserve-all trampoline, once used.
    math_fref: Option<FuncRef>,
    /// Scalar masks made from an `i8` comparison: (comparison, negated) (`brif_mask`).
    cond_of: HashMap<Value, (Value, bool)>,
    /// `Target::pow_fast`.
    pow_fast: bool,
}

/// An out-of-line function: the callee and the globals bound to its image arguments.
type OutlineKey = (
    Handle<naga::Function>,
    Vec<Option<Handle<naga::GlobalVariable>>>,
);

/// Out-of-line functions requested so far (shared by every function of one kernel object).
pub(crate) struct Outlines {
    pub(crate) jm: cranelift_jit::JITModule,
    /// Functions to define, in request order: id, callee, images bound to its image arguments.
    pub(crate) pending: Vec<Outlined>,
    ids: HashMap<OutlineKey, FuncId>,
    /// Calls made by fully inlining a function (saturating), memoised.
    weights: HashMap<Handle<naga::Function>, usize>,
    /// The constant pool's data object and contents: one splatted 32-bit constant per 16-byte
    /// slot (`Gen::k_const`), shared by every function of the kernel, defined by `define_pool`.
    pub(crate) pool_id: DataId,
    pub(crate) pool: Vec<PoolEntry>,
    /// `math_helper` behind a `preserve_all` trampoline (`Gen::math_trampoline`), if used.
    math_pa: Option<FuncId>,
    /// The ISA supports the `preserve_all` calling convention for the trampoline (x64).
    preserve_all: bool,
    /// Some function checks a uniform `pow` exponent (`Target::pow_fast`): its batches may
    /// stop with `ABORT_POW_EXPONENT`.
    pub(crate) pow_checked: bool,
}

/// A 16-byte slot of the constant pool.
#[derive(Clone, Copy, Debug)]
pub(crate) enum PoolEntry {
    /// A 32-bit constant in all four lanes.
    Splat(u32),
    /// The pool's own address (then 8 zero bytes).
    SelfAddress,
}

#[derive(Clone, Debug)]
pub(crate) struct Outlined {
    pub(crate) id: FuncId,
    pub(crate) fun: Handle<naga::Function>,
    pub(crate) images: Vec<Option<Handle<naga::GlobalVariable>>>,
}

impl Outlines {
    pub(crate) fn new(mut jm: cranelift_jit::JITModule) -> Result<Outlines, JitError> {
        let pool_id = jm
            .declare_anonymous_data(false, false)
            .map_err(|e| JitError::Codegen(e.to_string()))?;
        Ok(Outlines {
            jm,
            pending: Vec::new(),
            ids: HashMap::new(),
            weights: HashMap::new(),
            pool_id,
            pool: Vec::new(),
            math_pa: None,
            preserve_all: false,
            pow_checked: false,
        })
    }

    /// Allow `preserve_all` trampolines (the ISA implements the calling convention).
    pub(crate) fn with_preserve_all(mut self, yes: bool) -> Outlines {
        self.preserve_all = yes;
        self
    }

    /// Define the math helper's trampoline if a function called it: a `preserve_all` function
    /// (it saves every register it clobbers, including those the helper call clobbers) whose
    /// body calls `env::math_helper` under the platform convention.
    pub(crate) fn define_trampolines(
        &mut self,
        ctx: &mut cranelift_codegen::Context,
        fctx: &mut cranelift_frontend::FunctionBuilderContext,
        ptr: Type,
        call_conv: CallConv,
        frontend: cranelift_codegen::isa::TargetFrontendConfig,
    ) -> Result<(), JitError> {
        let Some(id) = self.math_pa else {
            return Ok(());
        };
        self.jm.clear_context(ctx);
        ctx.func.signature = math_signature(ptr, CallConv::PreserveAll);
        let mut b = FunctionBuilder::new(&mut ctx.func, fctx);
        let entry = b.create_block();
        b.append_block_params_for_function_params(entry);
        b.switch_to_block(entry);
        let params = b.block_params(entry).to_vec();
        let sig = b.import_signature(math_signature(ptr, call_conv));
        let f = b
            .ins()
            .iconst(ptr, env::math_helper as *const () as usize as i64);
        b.ins().call_indirect(sig, f, &params);
        b.ins().return_(&[]);
        b.seal_all_blocks();
        b.finalize(frontend);
        self.jm
            .define_function(id, ctx)
            .map_err(|e| JitError::Codegen(format!("{e:?}")))
    }

    /// Define the constant pool's contents (after every function of the kernel is translated).
    pub(crate) fn define_pool(&mut self) -> Result<(), JitError> {
        let mut d = DataDescription::new();
        let me = self.jm.declare_data_in_data(self.pool_id, &mut d);
        let mut bytes = Vec::with_capacity(16 * self.pool.len().max(1));
        for &e in &self.pool {
            match e {
                PoolEntry::Splat(k) => {
                    for _ in 0..4 {
                        bytes.extend_from_slice(&k.to_le_bytes());
                    }
                }
                PoolEntry::SelfAddress => {
                    d.write_data_addr(bytes.len() as u32, me, 0);
                    bytes.extend_from_slice(&[0; 16]);
                }
            }
        }
        // Never empty (a zero-size object has no address to point at).
        bytes.resize(bytes.len().max(16), 0);
        d.define(bytes.into_boxed_slice());
        d.set_align(16);
        self.jm
            .define_data(self.pool_id, &d)
            .map_err(|e| JitError::Codegen(e.to_string()))
    }
}

/// `math_helper(op, a, b, out, n)`.
fn math_signature(ptr: Type, call_conv: CallConv) -> Signature {
    let mut math = Signature::new(call_conv);
    math.params.extend([
        AbiParam::new(I32),
        AbiParam::new(ptr),
        AbiParam::new(ptr),
        AbiParam::new(ptr),
        AbiParam::new(I32),
    ]);
    math
}

/// Whether the host (the JIT's target) has SSE4.1's `blendvps`.
fn has_blendv() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("sse4.1")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// The signature of an out-of-line function: `(env, frame) -> aborted`.
pub(crate) fn outlined_signature(ptr: Type, call_conv: CallConv) -> Signature {
    let mut sig = Signature::new(call_conv);
    sig.params.extend([AbiParam::new(ptr), AbiParam::new(ptr)]);
    sig.returns.push(AbiParam::new(I32));
    sig
}

fn find_entry(m: &Module, stage: ShaderStage) -> Result<(usize, &naga::EntryPoint), JitError> {
    m.entry_points
        .iter()
        .enumerate()
        .find(|(_, e)| e.stage == stage)
        .ok_or_else(|| JitError::unsupported(format!("no {stage:?} entry point")))
}

/// Everything one Cranelift function of a kernel shares.
pub(crate) struct Target<'a> {
    pub(crate) m: &'a Module,
    pub(crate) info: &'a naga::valid::ModuleInfo,
    pub(crate) bindings: &'a BindingMap,
    pub(crate) spec: &'a [crate::SpecTexture],
    pub(crate) stage: ShaderStage,
    pub(crate) q: usize,
    /// Lanes per row of the SoA input and output buffers (at least `4 * q`): a kernel may
    /// process the first `4 * q` lanes of a wider batch, called once per group of lanes.
    pub(crate) lanes: usize,
    pub(crate) ptr: Type,
    pub(crate) call_conv: CallConv,
    pub(crate) frontend: cranelift_codegen::isa::TargetFrontendConfig,
    /// The ISA has a native fused multiply-add (`fma` is one instruction, not a libcall).
    pub(crate) fma: bool,
    /// `pow` with a uniform exponent may assume 0 < |y| < ∞, checked once per call: otherwise
    /// the call sets `ABORT_POW_EXPONENT` (and computes unspecified values) for the caller to
    /// run the batch on code compiled without the assumption (`explog::pow_uniform`).
    pub(crate) pow_fast: bool,
}

/// Open the entry block of the function `b` builds and set up the per-function state. The
/// first parameter of the function must be the `JitEnv` pointer.
fn start<'a, 'b>(
    t: &Target<'a>,
    mut b: FunctionBuilder<'b>,
    ol: &'b mut Outlines,
) -> Result<(Gen<'a, 'b>, Vec<Value>), JitError> {
    let (ep_index, ep) = find_entry(t.m, t.stage)?;
    let (ptr, q, call_conv) = (t.ptr, t.q, t.call_conv);
    let entry = b.create_block();
    b.append_block_params_for_function_params(entry);
    b.switch_to_block(entry);
    let params = b.block_params(entry).to_vec();
    let flags = MemFlagsData::trusted();
    let legacy_ptr = b.ins().load(ptr, flags, params[0], env::OFF_LEGACY);
    let arena_ptr = b.ins().load(ptr, flags, params[0], env::OFF_UNIFORMS);
    let budget = b.ins().load(I64, flags, params[0], env::OFF_LOOP_BUDGET);
    // The constant pool's address: an absolute relocation (not PC-relative: the JIT may place
    // data and code far apart). Pure, so the egraph keeps one copy (or drops it if unused).
    let pool_gv = ol.jm.declare_data_in_func(ol.pool_id, b.func);
    if let GlobalValueData::Symbol { colocated, .. } = &mut b.func.global_values[pool_gv] {
        *colocated = false;
    }
    let kbase = b.ins().symbol_value(ptr, pool_gv);
    let loop_count = b.declare_var(I64);
    let zero64 = b.ins().iconst(I64, 0);
    b.def_var(loop_count, zero64);
    let math_sig = b.import_signature(math_signature(ptr, call_conv));
    let mut sample = Signature::new(call_conv);
    sample.params.extend([
        AbiParam::new(ptr),
        AbiParam::new(I32),
        AbiParam::new(I32),
        AbiParam::new(I32),
        AbiParam::new(ptr),
    ]);
    let sample_sig = b.import_signature(sample);
    let scratch_bytes = (48 * q as u32).max(env::SB_FLOATS * 4);
    let scratch = b.create_sized_stack_slot(StackSlotData::new(
        StackSlotKind::ExplicitSlot,
        scratch_bytes,
        4,
    ));
    let abort_block = b.create_block();
    let exit_block = b.create_block();
    let mut g = Gen {
        m: t.m,
        info: t.info,
        bindings: t.bindings,
        spec: t.spec,
        stage: t.stage,
        b,
        ptr,
        q,
        lanes: t.lanes,
        env: params[0],
        outputs: params[params.len().min(3) - 1],
        legacy_ptr,
        arena_ptr,
        budget,
        loop_count,
        exec: Vec::new(),
        dead: Vec::new(),
        full: true,
        vars: Vec::new(),
        globals: HashMap::new(),
        abort_block,
        exit_block,
        scratch,
        math_sig,
        sample_sig,
        inlined: 0,
        scal: HashMap::new(),
        uni_sets: Vec::new(),
        deriv: t.stage == ShaderStage::Fragment && uniform::derivative_sensitive(t.m, &ep.function),
        uni_cache: HashMap::new(),
        ol,
        call_conv,
        fma: t.fma,
        kbase,
        kblocks: HashMap::new(),
        math_fref: None,
        cond_of: HashMap::new(),
        pow_fast: t.pow_fast,
        desc: StageDesc {
            io: StageIo::default(),
            may_discard: t.info.get_entry_point(ep_index).may_kill,
            writes_depth: false,
            arena_bytes: 0,
        },
        arena_bytes: 0,
    };
    let ones = g.mask_const(true);
    let zeros = g.mask_const(false);
    for _ in 0..q {
        let e = g.b.declare_var(I32X4);
        g.b.def_var(e, ones);
        g.exec.push(e);
        let d = g.b.declare_var(I32X4);
        g.b.def_var(d, zeros);
        g.dead.push(d);
    }
    Ok((g, params))
}

/// Translate the module's entry point for `t.stage` into the function `b` builds.
pub(crate) fn translate(
    t: &Target<'_>,
    b: FunctionBuilder<'_>,
    ol: &mut Outlines,
) -> Result<StageDesc, JitError> {
    let (ep_index, ep) = find_entry(t.m, t.stage)?;
    let (mut g, params) = start(t, b, ol)?;
    g.init_private_globals()?;
    let args = g.load_inputs(&ep.function, params[1])?;
    g.plan_outputs(&ep.function)?;
    let uni = g.analysis(
        &ep.function,
        vec![false; ep.function.arguments.len()],
        false,
    );
    let mut fr = g.new_frame(
        &ep.function,
        t.info.get_entry_point(ep_index),
        args,
        true,
        uni,
    )?;
    g.block(&mut fr, &ep.function.body)?;
    // A wrapper always ends in `Return`; reaching here means it had none.
    g.b.ins().jump(g.exit_block, &[]);

    // Exit: surviving lanes = live & !dead.
    g.b.switch_to_block(g.exit_block);
    let mut bits = g.b.ins().iconst(I32, 0);
    for q in 0..g.q {
        let dead = g.b.use_var(g.dead[q]);
        let alive = g.b.ins().bnot(dead);
        let hb = g.b.ins().vhigh_bits(I32, alive);
        let sh = g.b.ins().iconst(I32, 4 * q as i64);
        let hb = g.b.ins().ishl(hb, sh);
        bits = g.b.ins().bor(bits, hb);
    }
    let live = params[3];
    let ret = g.b.ins().band(bits, live);
    g.b.ins().return_(&[ret]);

    g.b.switch_to_block(g.abort_block);
    let code = g.b.ins().iconst(I32, env::ABORT_LOOP_BUDGET as i64);
    g.b.ins()
        .store(MemFlagsData::trusted(), code, g.env, env::OFF_ABORT);
    let z = g.b.ins().iconst(I32, 0);
    g.b.ins().return_(&[z]);

    g.b.seal_all_blocks();
    let mut desc = g.desc.clone();
    desc.arena_bytes = g.arena_bytes;
    g.b.finalize(t.frontend);
    Ok(desc)
}

impl<'a> Gen<'a, '_> {
    // ---- small value helpers -------------------------------------------------------------

    fn vty(kind: Kind) -> Type {
        if kind == Kind::F { F32X4 } else { I32X4 }
    }

    /// Scalar type of a uniform component (booleans are `i32` masks, 0 or -1).
    fn sty(kind: Kind) -> Type {
        if kind == Kind::F { F32 } else { I32 }
    }

    /// Splat a uniform scalar and remember where it came from.
    pub(crate) fn uni_splat(&mut self, kind: Kind, s: Value) -> Value {
        let v = self.b.ins().splat(Self::vty(kind), s);
        self.scal.insert(v, s);
        v
    }

    fn uni_comp(&mut self, kind: Kind, s: Value) -> Comp {
        let v = self.uni_splat(kind, s);
        Comp {
            kind,
            q: vec![v; self.q],
        }
    }

    /// The scalar of a component known to be a splat of one (same vector for every quad).
    pub(crate) fn scalar_of(&self, c: &Comp) -> Option<Value> {
        let v = c.q[0];
        if c.q.iter().any(|&x| x != v) {
            return None;
        }
        self.scal.get(&v).copied()
    }

    /// The scalar of a component the analysis proved uniform (lane 0 if it is not a splat).
    pub(crate) fn force_scalar(&mut self, c: &Comp) -> Value {
        match self.scalar_of(c) {
            Some(s) => s,
            None => self.b.ins().extractlane(c.q[0], 0),
        }
    }

    /// `i8` comparison result -> `i32` mask (0 or -1).
    fn scalar_mask(&mut self, c: Value) -> Value {
        let w = self.b.ins().uextend(I32, c);
        let m = self.b.ins().ineg(w);
        self.cond_of.insert(m, (c, false));
        m
    }

    /// The logical not of a scalar mask (`bnot`), remembering the comparison it came from.
    fn scalar_not(&mut self, m: Value) -> Value {
        let r = self.b.ins().bnot(m);
        if let Some(&(c, neg)) = self.cond_of.get(&m) {
            self.cond_of.insert(r, (c, !neg));
        }
        r
    }

    /// `brif` on a uniform scalar mask: on the `i8` comparison it was made from when known
    /// (`cmp; jcc` instead of materialising the mask, inverting it and testing it).
    fn brif_mask(&mut self, m: Value, yes: Block, no: Block) {
        let c = match self.cond_of.get(&m) {
            Some(&(c, false)) => c,
            Some(&(c, true)) => self.complement(c).unwrap_or(m),
            None => m,
        };
        self.b.ins().brif(c, yes, &[], no, &[]);
    }

    /// The comparison that is true exactly when comparison `c` is false (same operands).
    fn complement(&mut self, c: Value) -> Option<Value> {
        use cranelift_codegen::ir::condcodes::CondCode as _;
        use cranelift_codegen::ir::{InstructionData, ValueDef};
        let ValueDef::Result(inst, 0) = self.b.func.dfg.value_def(c) else {
            return None;
        };
        match self.b.func.dfg.insts[inst] {
            InstructionData::IntCompare { cond, args, .. } => {
                Some(self.b.ins().icmp(cond.complement(), args[0], args[1]))
            }
            InstructionData::FloatCompare { cond, args, .. } => {
                Some(self.b.ins().fcmp(cond.complement(), args[0], args[1]))
            }
            _ => None,
        }
    }

    fn mask_const(&mut self, v: bool) -> Value {
        let s = self.b.ins().iconst(I32, if v { -1 } else { 0 });
        self.uni_splat(Kind::B, s)
    }

    fn f_const(&mut self, x: f32) -> Value {
        let s = self.b.ins().f32const(x);
        self.uni_splat(Kind::F, s)
    }

    fn i_const(&mut self, x: i32) -> Value {
        let s = self.b.ins().iconst(I32, x as i64);
        self.uni_splat(Kind::I, s)
    }

    /// A splatted 32-bit constant of vector type `ty` for the internals of inline math, as a
    /// load from the kernel's constant pool instead of a `vconst`. Cranelift hoists a `vconst`
    /// out of loops and, with the dozen a sin/cos needs, regalloc spills them and reloads each
    /// one from the stack before its use. Here every use gets its own pool slot, loaded
    /// (`readonly`, movable: the egraph places it right before its one user) from a base
    /// address loaded in the current block (`block_kbase`), so nothing hoists it; the x64 back
    /// end then folds the single-use load into its user as a memory operand
    /// (`vfmadd213ps k(%r), …`): no register, no extra instruction.
    fn k_const(&mut self, ty: Type, bits: u32) -> Value {
        let Some(kb) = self.block_kbase() else {
            return self.k_vconst(ty, bits);
        };
        let slot = self.ol.pool.len();
        self.ol.pool.push(PoolEntry::Splat(bits));
        let flags = MemFlagsData::trusted().with_readonly().with_can_move();
        self.b.ins().load(ty, flags, kb, 16 * slot as i32)
    }

    /// The constant pool's address as loaded in the current block (once per block): a plain
    /// load of a pool slot that holds the pool's own address, one slot per block so that no
    /// two of these loads are merged (a merge would hoist every constant load out of loops).
    fn block_kbase(&mut self) -> Option<Value> {
        const MAX_SLOTS: usize = 1 << 20;
        let blk = self.b.current_block()?;
        if let Some(&kb) = self.kblocks.get(&blk) {
            return Some(kb);
        }
        if self.ol.pool.len() >= MAX_SLOTS {
            return None;
        }
        let slot = self.ol.pool.len();
        self.ol.pool.push(PoolEntry::SelfAddress);
        let kb = self.b.ins().load(
            self.ptr,
            MemFlagsData::trusted(),
            self.kbase,
            16 * slot as i32,
        );
        self.kblocks.insert(blk, kb);
        Some(kb)
    }

    fn k_vconst(&mut self, ty: Type, bits: u32) -> Value {
        let v = self.i_const(bits as i32);
        self.bitcast(ty, v)
    }

    /// `-x`: a sign flip, as `fneg` (which x64 lowers to three instructions, making the sign
    /// mask each time) for scalars, as an `xor` with the pool's sign mask for vectors.
    fn fneg_v(&mut self, x: Value) -> Value {
        if self.b.func.dfg.value_type(x) != F32X4 {
            return self.b.ins().fneg(x);
        }
        let m = self.kf(-0.0);
        self.b.ins().bxor(x, m)
    }

    /// `f32x4` splat of `x` from the constant pool (`k_const`).
    fn kf(&mut self, x: f32) -> Value {
        self.k_const(F32X4, x.to_bits())
    }

    /// `i32x4` splat of `x` from the constant pool (`k_const`).
    fn ki(&mut self, x: i32) -> Value {
        self.k_const(I32X4, x as u32)
    }

    /// `a · b + c` for the internals of inline math: one rounding (`fma`) when the ISA has a
    /// native fused multiply-add, else `fmul` then `fadd`. Never for arithmetic the shader
    /// wrote (the interpreter does not fuse it, and both executors must agree bit for bit).
    /// Put a `k_const` in `b` (or `c`): the load then folds into the instruction.
    fn mad(&mut self, a: Value, b: Value, c: Value) -> Value {
        if self.fma {
            self.b.ins().fma(a, b, c)
        } else {
            let t = self.b.ins().fmul(a, b);
            self.b.ins().fadd(t, c)
        }
    }

    fn comp_const(&mut self, kind: Kind, bits: u32) -> Comp {
        let v = match kind {
            Kind::F => self.f_const(f32::from_bits(bits)),
            Kind::B => self.mask_const(bits != 0),
            Kind::I | Kind::U => self.i_const(bits as i32),
        };
        Comp {
            kind,
            q: vec![v; self.q],
        }
    }

    fn bitcast(&mut self, ty: Type, v: Value) -> Value {
        if self.b.func.dfg.value_type(v) == ty {
            return v;
        }
        let flags = MemFlagsData::new().with_endianness(Endianness::Little);
        self.b.ins().bitcast(ty, flags, v)
    }

    /// `mask ? a : b` per lane; `mask` is an `i32x4` lane mask. Every mask here is canonical
    /// (each lane 0 or -1: comparisons and their logical combinations), so on x86 with SSE4.1 a
    /// sign-bit lane select (`blendvps`, one instruction) gives the same bits as the bit select
    /// (and/andn/or, three).
    fn blend(&mut self, mask: Value, a: Value, b: Value) -> Value {
        let ty = self.b.func.dfg.value_type(a);
        if has_blendv() {
            let ai = self.bitcast(I32X4, a);
            let bi = self.bitcast(I32X4, b);
            let r = self.b.ins().blendv(mask, ai, bi);
            return self.bitcast(ty, r);
        }
        let m = self.bitcast(ty, mask);
        self.b.ins().bitselect(m, a, b)
    }

    /// `x < y ? x : y` per lane (`y` where either is NaN, and for two zeros): one `minps` on
    /// x64. The back end matches only this bit select of the comparison (as `blend` it would be
    /// the compare and a `blendvps`); elsewhere it is the bit select `blend` makes without
    /// `blendv`. Same bits as `blend(fcmp lt x y, x, y)`.
    fn pick_min(&mut self, x: Value, y: Value) -> Value {
        let ty = self.b.func.dfg.value_type(x);
        let c = self.b.ins().fcmp(FloatCC::LessThan, x, y);
        let m = self.bitcast(ty, c);
        self.b.ins().bitselect(m, x, y)
    }

    /// `y < x ? x : y` per lane (`y` where either is NaN, and for two zeros): one `maxps` on
    /// x64 (see `pick_min`).
    fn pick_max(&mut self, x: Value, y: Value) -> Value {
        let ty = self.b.func.dfg.value_type(x);
        let c = self.b.ins().fcmp(FloatCC::LessThan, y, x);
        let m = self.bitcast(ty, c);
        self.b.ins().bitselect(m, x, y)
    }

    /// A call of `env::math_helper` that clobbers no register (the `preserve_all` trampoline):
    /// values live across a cold helper call (the sin/cos slow path in a loop) may then stay
    /// in registers instead of being spilled around the whole loop. `None` where the ISA has
    /// no such convention (call the helper directly).
    fn math_trampoline(&mut self) -> Option<FuncRef> {
        if let Some(f) = self.math_fref {
            return Some(f);
        }
        if !self.ol.preserve_all {
            return None;
        }
        let id = match self.ol.math_pa {
            Some(id) => id,
            None => {
                let sig = math_signature(self.ptr, CallConv::PreserveAll);
                let id = self
                    .ol
                    .jm
                    .declare_function("math_preserve_all", Linkage::Local, &sig)
                    .ok()?;
                self.ol.math_pa = Some(id);
                id
            }
        };
        let f = self.ol.jm.declare_func_in_func(id, self.b.func);
        self.math_fref = Some(f);
        Some(f)
    }

    /// `a` where the sign bit of `mask`'s lane is set, else `b` (`mask` is an `i32x4` whose
    /// other bits are arbitrary): `blendvps` reads only that bit; elsewhere spread it first.
    fn blend_sign(&mut self, mask: Value, a: Value, b: Value) -> Value {
        if has_blendv() {
            return self.blend(mask, a, b);
        }
        let s31 = self.b.ins().iconst(I32, 31);
        let m = self.b.ins().sshr(mask, s31);
        self.blend(m, a, b)
    }

    fn any_lane(&mut self, masks: &[Value]) -> Value {
        let mut acc = masks[0];
        for &m in &masks[1..] {
            acc = self.b.ins().bor(acc, m);
        }
        self.b.ins().vany_true(acc)
    }

    fn exec_vals(&mut self) -> Vec<Value> {
        (0..self.q).map(|q| self.b.use_var(self.exec[q])).collect()
    }

    fn set_exec(&mut self, vals: &[Value]) {
        for (q, &v) in vals.iter().enumerate() {
            self.b.def_var(self.exec[q], v);
        }
    }

    fn new_mask_vars(&mut self) -> Vec<Variable> {
        let z = self.mask_const(false);
        (0..self.q)
            .map(|_| {
                let v = self.b.declare_var(I32X4);
                self.b.def_var(v, z);
                v
            })
            .collect()
    }

    /// `vars |= exec; exec = 0` (break, continue, return, discard).
    fn retire_exec(&mut self, vars: &[Variable]) {
        let z = self.mask_const(false);
        for q in 0..self.q {
            let e = self.b.use_var(self.exec[q]);
            let old = self.b.use_var(vars[q]);
            let n = self.b.ins().bor(old, e);
            self.b.def_var(vars[q], n);
            self.b.def_var(self.exec[q], z);
        }
        self.full = false;
    }

    /// `exec = saved & !(dead | ret | brk | cont)` for the current frame's scopes.
    fn restore_exec(&mut self, fr: &Frame<'_>, saved: &[Value], with_loop: bool) {
        for (q, &s) in saved.iter().enumerate() {
            let mut removed = self.b.use_var(self.dead[q]);
            if let Some(r) = &fr.ret_mask {
                let r = self.b.use_var(r[q]);
                removed = self.b.ins().bor(removed, r);
            }
            if with_loop
                && let Some(l) = fr.loops.last()
                && l.plain.is_none()
            {
                let br = self.b.use_var(l.brk[q]);
                let co = self.b.use_var(l.cont[q]);
                removed = self.b.ins().bor(removed, br);
                removed = self.b.ins().bor(removed, co);
            }
            let e = self.b.ins().band_not(s, removed);
            self.b.def_var(self.exec[q], e);
        }
    }

    /// After an inlined call: lanes that returned are active again, discarded ones are not.
    fn restore_exec_after_call(&mut self, saved: &[Value]) {
        for (q, &s) in saved.iter().enumerate() {
            let d = self.b.use_var(self.dead[q]);
            let e = self.b.ins().band_not(s, d);
            self.b.def_var(self.exec[q], e);
        }
    }

    fn new_var_set(
        &mut self,
        kinds: &[Kind],
        init: Option<&Val>,
        uniform: bool,
    ) -> Result<usize, JitError> {
        let mut set = Vec::with_capacity(kinds.len());
        for (i, &k) in kinds.iter().enumerate() {
            let comp = match init {
                Some(v) => {
                    v.0.get(i)
                        .cloned()
                        .ok_or_else(|| JitError::internal("initialiser shape"))?
                }
                None => self.comp_const(k, 0),
            };
            if uniform {
                let s = self.force_scalar(&comp);
                let var = self.b.declare_var(Self::sty(k));
                self.b.def_var(var, s);
                set.push((k, vec![var]));
                continue;
            }
            let vars = comp
                .q
                .iter()
                .map(|&val| {
                    let var = self.b.declare_var(Self::vty(k));
                    self.b.def_var(var, val);
                    var
                })
                .collect();
            set.push((k, vars));
        }
        self.vars.push(set);
        self.uni_sets.push(uniform);
        Ok(self.vars.len() - 1)
    }

    fn init_private_globals(&mut self) -> Result<(), JitError> {
        for (h, gv) in self.m.global_variables.iter() {
            if gv.space != naga::AddressSpace::Private {
                continue;
            }
            let kinds = layout::flat_kinds(self.m, &self.m.types[gv.ty].inner)?;
            let init = match gv.init {
                Some(e) => Some(self.const_expr(e)?),
                None => None,
            };
            let set = self.new_var_set(&kinds, init.as_ref(), false)?;
            self.globals.insert(h, set);
        }
        Ok(())
    }

    fn new_frame(
        &mut self,
        fun: &'a naga::Function,
        finfo: &'a naga::valid::FunctionInfo,
        args: Vec<Arg>,
        is_entry: bool,
        uni: Rc<uniform::Uniformity>,
    ) -> Result<Frame<'a>, JitError> {
        let mut fr = Frame {
            fun,
            finfo,
            cache: vec![None; fun.expressions.len()],
            locals: Vec::new(),
            args,
            ret_set: None,
            ret_mask: None,
            loops: Vec::new(),
            is_entry,
            uni,
        };
        for (li, (_, lv)) in fun.local_variables.iter().enumerate() {
            let kinds = layout::flat_kinds(self.m, &self.m.types[lv.ty].inner)?;
            let init = match lv.init {
                Some(e) => Some(self.eval(&mut fr, e)?),
                None => None,
            };
            let uniform = fr.uni.locals.get(li).copied().unwrap_or(false);
            let set = self.new_var_set(&kinds, init.as_ref(), uniform)?;
            fr.locals.push(set);
        }
        if !is_entry {
            if let Some(res) = &fun.result {
                let kinds = layout::flat_kinds(self.m, &self.m.types[res.ty].inner)?;
                fr.ret_set = Some(self.new_var_set(&kinds, None, false)?);
            }
            fr.ret_mask = Some(self.new_mask_vars());
        }
        Ok(fr)
    }

    /// The (memoised) uniformity analysis of `fun` for these argument flags.
    fn analysis(
        &mut self,
        fun: &naga::Function,
        args: Vec<bool>,
        entered_divergent: bool,
    ) -> Rc<uniform::Uniformity> {
        let k = (
            fun as *const naga::Function as usize,
            args,
            entered_divergent,
        );
        if let Some(u) = self.uni_cache.get(&k) {
            return u.clone();
        }
        let u = Rc::new(uniform::analyse(
            self.m,
            self.info,
            fun,
            &k.1,
            entered_divergent,
            self.deriv,
        ));
        self.uni_cache.insert(k, u.clone());
        u
    }

    /// Byte-shuffle a lane vector by a 4-lane pattern (derivatives).
    fn shuffle_lanes(&mut self, v: Value, pat: [u8; 4]) -> Value {
        let ty = self.b.func.dfg.value_type(v);
        let bytes: Vec<u8> = pat
            .iter()
            .flat_map(|&l| (0..4).map(move |i| l * 4 + i))
            .collect();
        let imm = self.b.func.dfg.immediates.push(bytes.as_slice().into());
        let x = self.bitcast(I8X16, v);
        let s = self.b.ins().shuffle(x, x, imm);
        self.bitcast(ty, s)
    }
}
