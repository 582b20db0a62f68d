//! vitrail-jit: the Cranelift back end. It sits beside `vitrail-interp` behind the kernel
//! contract (`vitrail-kernel`): it takes a validated naga module from `vitrail-glsl` and returns
//! `VertexKernel`/`FragmentKernel` objects that `vitrail-raster` calls on SoA lane batches.
//!
//! Shape of the generated code (notes `naga-cranelift.md` §3.4): one native function per stage;
//! user functions inlined up to a budget, the rest as out-of-line functions of the same module;
//! every varying GLSL scalar is one `f32x4` per 2x2 quad, `Q` quads per call (a large stage:
//! one quad, called once per live quad of the batch, see `narrow_or_wide`; its fragment
//! kernel compiles the whole-batch code once hot, `HOT_BATCHES`), uniform values
//! scalars; uniform control flow as plain branches, divergent control flow under execution masks; sin/cos/exp/log/pow inline as polynomials, the
//! other transcendental functions and texture sampling in Rust helpers ([`env`]). The machine code lives in one `JITModule` per kernel object and is
//! freed when the last `Arc` to the kernel drops (program deleted or relinked).
#![allow(
    unsafe_code,
    reason = "calling JIT-compiled code and helper callbacks; each block has a SAFETY line"
)]

mod codegen;
mod env;
mod layout;

use std::sync::Arc;

use cranelift_codegen::settings::{self, Configurable};
use cranelift_frontend::{FunctionBuilder, FunctionBuilderContext};
use cranelift_jit::{JITBuilder, JITModule};
use cranelift_module::{Linkage, Module as _};
use naga::ShaderStage;
use vitrail_kernel::texture::TexClass;
use vitrail_kernel::{BindingMap, FragmentKernel, KernelEnv, KernelError, StageIo, VertexKernel};

use crate::env::{ABORT_HELPER_PANIC, ABORT_LOOP_BUDGET, ABORT_NONE, ABORT_POW_EXPONENT, JitEnv};

/// Batch shapes of the generated kernels.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct JitOptions {
    /// Fragment quads per call: 1, 2 or 4 (more quads = more independent work per instruction
    /// stream, and more register pressure).
    pub quads: usize,
    /// Vertex lanes per call, a multiple of 4 (at most 64).
    pub lanes: usize,
}

impl Default for JitOptions {
    fn default() -> Self {
        JitOptions {
            quads: 2,
            lanes: 16,
        }
    }
}

/// One texture binding's state baked into a specialised kernel: the sampler uniform's unit
/// number and the class of the texture bound there for the sampler's kind.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct SpecTexture {
    /// The sampler's binding (`BindingMap` key).
    pub binding: u32,
    /// The texture unit the sampler reads, in place of the uniform's value.
    pub unit: u32,
    /// What the specialised lookup may assume about the texture (checked at run time; a
    /// class that no longer holds takes the general path, with the same results).
    pub class: TexClass,
}

/// The GL state a specialised kernel bakes in (the key of a program's variant cache). Bindings
/// not listed read their unit from the uniform arena, as the generic kernel does.
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct Specialisation {
    pub textures: Vec<SpecTexture>,
}

/// Why a stage could not be compiled. The GL layer falls back to the interpreter and shows the
/// message as a warning.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum JitError {
    /// A construct this back end does not compile yet (named in the message).
    #[error("the JIT does not support {0}")]
    Unsupported(String),
    /// An inconsistency in the input module or in this crate.
    #[error("internal JIT error: {0}")]
    Internal(String),
    /// Cranelift refused the generated function or the target.
    #[error("Cranelift error: {0}")]
    Codegen(String),
    /// `JitOptions` out of range.
    #[error("invalid JIT options: {0}")]
    Options(String),
}

impl JitError {
    pub(crate) fn unsupported(what: impl Into<String>) -> JitError {
        JitError::Unsupported(what.into())
    }
    pub(crate) fn internal(what: impl Into<String>) -> JitError {
        JitError::Internal(what.into())
    }
}

type KernelFn = unsafe extern "C" fn(*mut JitEnv, *const f32, *mut f32, u32) -> u32;

/// Finalised machine code and the module that owns it.
struct Code {
    module: Option<JITModule>,
    f: KernelFn,
}

// SAFETY: after `finalize_definitions` the code is immutable; `Code` only calls it and frees the
// module on drop, which needs `&mut self` and so no other thread can be using it.
unsafe impl Send for Code {}
// SAFETY: see above: shared use is calling read-only code with per-call state.
unsafe impl Sync for Code {}

impl Drop for Code {
    fn drop(&mut self) {
        if let Some(m) = self.module.take() {
            // SAFETY: the only function pointer into this module is `self.f`, dropped with us.
            unsafe { m.free_memory() };
        }
    }
}

struct Compiled {
    code: Code,
    /// The largest baked texture unit number: a call with fewer units is refused.
    max_unit: Option<u32>,
    desc: codegen::StageDesc,
    clif: String,
    /// Cranelift's machine code listing (VCode after register allocation), when asked for.
    asm: String,
    /// The code assumes ordinary uniform `pow` exponents (`codegen::Target::pow_fast`) and
    /// may stop a batch with `ABORT_POW_EXPONENT`.
    pow_checked: bool,
}

/// Which listing a compile keeps for the `vitrail check --dump` options (none for kernels).
#[derive(Clone, Copy, PartialEq, Eq)]
enum Listing {
    None,
    Clif,
    Asm,
}

/// The batch shape of the code `compile` makes: `q` quads (vertex: `4 q` lanes) per call, in
/// buffers whose rows hold `lanes` lanes (a batch of several groups: `run_groups`).
#[derive(Clone, Copy)]
struct Shape {
    q: usize,
    lanes: usize,
    /// Give up (`Ok(None)`) when the translated stage has fewer CLIF instructions than this:
    /// a probe of the narrow shape that keeps it only for large shaders (`narrow_or_wide`).
    min_insts: usize,
    /// `codegen::Target::pow_fast`.
    pow_fast: bool,
}

/// Compiles one stage (`None`: smaller than `shape.min_insts`, not compiled).
fn compile(
    module: &naga::Module,
    info: &naga::valid::ModuleInfo,
    bindings: &BindingMap,
    spec: &Specialisation,
    stage: ShaderStage,
    shape: Shape,
    listing: Listing,
) -> Result<Option<Compiled>, JitError> {
    let Shape { q, lanes, .. } = shape;
    let want_asm = listing == Listing::Asm;
    let cg = |e: &dyn std::fmt::Display| JitError::Codegen(e.to_string());
    let mut flags = settings::builder();
    flags.set("opt_level", "speed").map_err(|e| cg(&e))?;
    // Cranelift's IR verifier is a third of a kernel's compile time: it runs in debug builds
    // (every test), where a codegen bug shows as an error and the interpreter takes over,
    // and not in release builds, where compile time is what a new shader pair waits for.
    let verify = if cfg!(debug_assertions) {
        "true"
    } else {
        "false"
    };
    flags.set("enable_verifier", verify).map_err(|e| cg(&e))?;
    flags.set("is_pic", "false").map_err(|e| cg(&e))?;
    let isa = cranelift_native::builder()
        .map_err(|e| JitError::Codegen(e.to_string()))?
        .finish(settings::Flags::new(flags))
        .map_err(|e| cg(&e))?;
    let ptr = isa.pointer_type();
    let call_conv = isa.default_call_conv();
    let frontend = isa.frontend_config();
    let fma = native_fma(&*isa);
    let preserve_all = isa.name() == "x64";
    let jm = JITModule::new(JITBuilder::with_isa(
        isa,
        cranelift_module::default_libcall_names(),
    ));
    let mut ol = codegen::Outlines::new(jm)?.with_preserve_all(preserve_all);
    let mut ctx = ol.jm.make_context();
    ctx.func.signature = codegen::kernel_signature(ptr, call_conv);
    let id = ol
        .jm
        .declare_function("kernel", Linkage::Local, &ctx.func.signature)
        .map_err(|e| cg(&e))?;
    let mut fctx = FunctionBuilderContext::new();
    let t = codegen::Target {
        m: module,
        info,
        bindings,
        spec: &spec.textures,
        stage,
        q,
        lanes,
        ptr,
        call_conv,
        frontend,
        fma,
        pow_fast: shape.pow_fast,
    };
    let b = FunctionBuilder::new(&mut ctx.func, &mut fctx);
    let mut desc = codegen::translate(&t, b, &mut ol)?;
    if ctx.func.dfg.num_insts() < shape.min_insts {
        return Ok(None);
    }
    // The CLIF text only for `dump_clif`: printing it costs a tenth of a compile.
    let mut clif = if listing == Listing::Clif {
        ctx.func.display().to_string()
    } else {
        String::new()
    };
    let mut asm = String::new();
    ctx.set_disasm(want_asm);
    ol.jm
        .define_function(id, &mut ctx)
        .map_err(|e| JitError::Codegen(format!("{e:?}")))?;
    take_asm(&ctx, "kernel", &mut asm);
    // Out-of-line functions, including those their bodies request.
    let mut next = 0;
    while next < ol.pending.len() {
        let which = ol.pending[next].clone();
        next += 1;
        ol.jm.clear_context(&mut ctx);
        ctx.func.signature = codegen::outlined_signature(ptr, call_conv);
        let b = FunctionBuilder::new(&mut ctx.func, &mut fctx);
        let bytes = codegen::translate_outlined(&t, b, &mut ol, &which)?;
        desc.arena_bytes = desc.arena_bytes.max(bytes);
        if !clif.is_empty() {
            clif.push('\n');
            clif.push_str(&ctx.func.display().to_string());
        }
        ctx.set_disasm(want_asm);
        ol.jm
            .define_function(which.id, &mut ctx)
            .map_err(|e| JitError::Codegen(format!("{e:?}")))?;
        take_asm(&ctx, &format!("{}", which.id), &mut asm);
    }
    ol.define_trampolines(&mut ctx, &mut fctx, ptr, call_conv, frontend)?;
    ol.define_pool()?;
    let pow_checked = ol.pow_checked;
    let mut jm = ol.jm;
    jm.finalize_definitions().map_err(|e| cg(&e))?;
    let p = jm.get_finalized_function(id);
    // SAFETY: `p` is the finalised code of a function with signature `kernel_signature`, which
    // matches `KernelFn` under the platform's default calling convention.
    let f: KernelFn = unsafe { std::mem::transmute::<*const u8, KernelFn>(p) };
    Ok(Some(Compiled {
        code: Code {
            module: Some(jm),
            f,
        },
        max_unit: spec.textures.iter().map(|t| t.unit).max(),
        desc,
        clif,
        asm,
        pow_checked,
    }))
}

/// Fewest CLIF instructions (of the entry function, one group of 4 lanes) for which a stage
/// is compiled for one group of 4 lanes and run once per group of the batch, instead of for
/// the whole batch. Code for 4 lanes is a quarter of the code for 16: a quarter of the
/// compile time, what a new shader pair waits for (Phong: 8.8 M instructions for its fragment
/// stage instead of 22.6 M), and fewer spills; the batch (checks, environment, the
/// rasterizer's bookkeeping) is still shared by all of its lanes. What it costs is one call
/// per group and the uniform loads of each call: noticeable for small shaders only (trivial
/// full-screen shader +9 % instructions per frame with one quad per call), which compile
/// fast at any width.
const NARROW_MIN_INSTS: usize = 150;

/// Compiles `stage` for groups of 4 lanes when it is large (`NARROW_MIN_INSTS`), else for
/// `wide` quads (vertex: `4 wide` lanes) per call, in batches of `4 wide` lanes: the code and
/// its group size in quads.
fn narrow_or_wide(
    module: &naga::Module,
    info: &naga::valid::ModuleInfo,
    bindings: &BindingMap,
    spec: &Specialisation,
    stage: ShaderStage,
    wide: usize,
    listing: Listing,
    pow_fast: bool,
) -> Result<(Compiled, usize), JitError> {
    let lanes = 4 * wide;
    if wide > 1 {
        let narrow = Shape {
            q: 1,
            lanes,
            min_insts: NARROW_MIN_INSTS,
            pow_fast,
        };
        if let Some(c) = compile(module, info, bindings, spec, stage, narrow, listing)? {
            return Ok((c, 1));
        }
    }
    let shape = Shape {
        q: wide,
        lanes,
        min_insts: 0,
        pow_fast,
    };
    let c = compile(module, info, bindings, spec, stage, shape, listing)?
        .ok_or_else(|| JitError::internal("no code for a stage without a size limit"))?;
    Ok((c, wide))
}

/// Whether `isa` lowers CLIF `fma` on `f32x4` to one instruction (x64: `vfmadd*` with AVX and
/// FMA; otherwise Cranelift would call `fmaf` once per lane).
fn native_fma(isa: &dyn cranelift_codegen::isa::TargetIsa) -> bool {
    if isa.name() != "x64" {
        return false;
    }
    let flag = |name: &str| {
        isa.isa_flags()
            .iter()
            .any(|v| v.name == name && v.as_bool() == Some(true))
    };
    flag("has_avx") && flag("has_fma")
}

/// Appends the listing of the function just compiled in `ctx` (if disassembly was on).
fn take_asm(ctx: &cranelift_codegen::Context, name: &str, out: &mut String) {
    if let Some(v) = ctx.compiled_code().and_then(|c| c.vcode.as_ref()) {
        out.push_str(&format!("; ---- {name} ----\n{v}\n"));
    }
}

/// Checks the buffers and the environment of a batch of `lanes` lanes (`Compiled` code runs on
/// groups of them) and makes the environment block the code reads.
#[inline]
fn prepare(
    c: &Compiled,
    env: &KernelEnv<'_>,
    inputs: &[f32],
    outputs: &[f32],
    lanes: usize,
) -> Result<JitEnv, KernelError> {
    let need_in = c.desc.io.inputs.len() * 4 * lanes;
    let need_out = c.desc.io.outputs.len() * 4 * lanes;
    let units_ok = c.max_unit.is_none_or(|u| (u as usize) < env.units.len());
    if inputs.len() < need_in
        || outputs.len() < need_out
        || env.uniforms.len() < c.desc.arena_bytes as usize
        || !units_ok
    {
        return Err(bad_batch(c, env, inputs.len(), outputs.len(), lanes));
    }
    Ok(JitEnv::new(env))
}

/// What `prepare` found wrong (out of line: the checks pass on every call but a bug's).
#[cold]
#[inline(never)]
fn bad_batch(
    c: &Compiled,
    env: &KernelEnv<'_>,
    have_in: usize,
    have_out: usize,
    lanes: usize,
) -> KernelError {
    let need_in = c.desc.io.inputs.len() * 4 * lanes;
    let need_out = c.desc.io.outputs.len() * 4 * lanes;
    let msg = if have_in < need_in {
        format!("input buffer has {have_in} floats, the kernel needs {need_in}")
    } else if have_out < need_out {
        format!("output buffer has {have_out} floats, the kernel needs {need_out}")
    } else if env.uniforms.len() < c.desc.arena_bytes as usize {
        format!(
            "uniform arena is {} bytes, the program reads {}",
            env.uniforms.len(),
            c.desc.arena_bytes
        )
    } else {
        format!(
            "the kernel samples texture unit {}, the draw has {} units",
            c.max_unit.unwrap_or(0),
            env.units.len()
        )
    };
    KernelError::Internal(msg)
}

/// Runs the code of `c` on the group of lanes that starts at lane `first` of the batch (the
/// code was compiled for the batch's row width, see `compile`): the lanes of `live` (relative
/// to the group) that survive. A stop (`je.abort`) is for the caller to check.
#[inline(always)]
fn call_group(
    c: &Compiled,
    je: &mut JitEnv,
    inputs: &[f32],
    outputs: &mut [f32],
    first: usize,
    live: u32,
) -> u32 {
    // SAFETY: `prepare` checked that both buffers hold every row of the batch; the code reads
    // and writes lanes `first..first + group` of each row, inside the batch (callers pass
    // groups that tile it). `je` outlives the call and points into the `KernelEnv`'s slices,
    // borrowed for its duration; helpers never unwind.
    let r = unsafe {
        (c.code.f)(
            je,
            inputs.as_ptr().wrapping_add(first),
            outputs.as_mut_ptr().wrapping_add(first),
            live,
        )
    };
    r & live
}

/// The batch's result once its groups have run: an error if one of them stopped, `None` if
/// the batch is to be run again on the general code (`ABORT_POW_EXPONENT`).
#[inline(always)]
fn finish(je: &JitEnv, r: u32) -> Result<Option<u32>, KernelError> {
    match je.abort {
        ABORT_NONE => Ok(Some(r)),
        ABORT_POW_EXPONENT => Ok(None),
        ABORT_LOOP_BUDGET => Err(KernelError::LoopBudget),
        ABORT_HELPER_PANIC => Err(KernelError::Internal("texture sampling panicked".into())),
        other => Err(KernelError::Internal(format!("unknown abort code {other}"))),
    }
}

/// The source of a kernel whose code assumes ordinary uniform `pow` exponents
/// (`codegen::Target::pow_fast`): the same kernel without the assumption, compiled for the
/// first batch that breaks it (a uniform exponent of 0, ±∞ or NaN), runs such batches.
struct General<K> {
    module: naga::Module,
    info: naga::valid::ModuleInfo,
    bindings: BindingMap,
    spec: Specialisation,
    opts: JitOptions,
    kernel: std::sync::OnceLock<Result<K, KernelError>>,
    /// A batch broke the assumption: from then on every batch goes straight to the general
    /// code (a program whose exponent is 0, GL's default shininess, would otherwise run each
    /// batch twice).
    used: std::sync::atomic::AtomicBool,
}

impl<K> General<K> {
    fn new(
        module: &naga::Module,
        info: &naga::valid::ModuleInfo,
        bindings: &BindingMap,
        spec: &Specialisation,
        opts: &JitOptions,
    ) -> Box<General<K>> {
        Box::new(General {
            module: module.clone(),
            info: info.clone(),
            bindings: bindings.clone(),
            spec: spec.clone(),
            opts: *opts,
            kernel: std::sync::OnceLock::new(),
            used: std::sync::atomic::AtomicBool::new(false),
        })
    }

    /// Whether batches go straight to the general code (`used`).
    #[inline(always)]
    fn in_use(general: &Option<Box<General<K>>>) -> bool {
        general
            .as_ref()
            .is_some_and(|g| g.used.load(std::sync::atomic::Ordering::Relaxed))
    }

    /// The general kernel, compiled by `build` on first use.
    fn get(
        general: &Option<Box<General<K>>>,
        build: impl FnOnce(&General<K>) -> Result<K, JitError>,
    ) -> Result<&K, KernelError> {
        let g = general.as_ref().ok_or_else(|| {
            KernelError::Internal("a pow exponent stop from a kernel without general code".into())
        })?;
        g.used.store(true, std::sync::atomic::Ordering::Relaxed);
        g.kernel
            .get_or_init(|| {
                build(g).map_err(|e| KernelError::Internal(format!("general pow code: {e}")))
            })
            .as_ref()
            .map_err(Clone::clone)
    }
}

struct JitVertex {
    c: Compiled,
    lanes: usize,
    /// Lanes per call of `c`.
    group: usize,
    /// With narrow code (`group` < `lanes`): the source, and the wide code once hot (for
    /// full batches).
    tier: Option<Box<Tier>>,
    /// When the code checks uniform `pow` exponents: the kernel for the batches that fail.
    general: Option<Box<General<JitVertex>>>,
}

impl JitVertex {
    /// The batch again on the general code (see `JitFragment::rerun`).
    #[cold]
    #[inline(never)]
    fn rerun(
        &self,
        env: &KernelEnv<'_>,
        inputs: &[f32],
        outputs: &mut [f32],
        count: usize,
    ) -> Result<(), KernelError> {
        let k = General::get(&self.general, |g| {
            build_vertex(&g.module, &g.info, &g.bindings, &g.opts, false)
        })?;
        k.run(env, inputs, outputs, count)
    }
}

impl VertexKernel for JitVertex {
    fn io(&self) -> &StageIo {
        &self.c.desc.io
    }
    fn lanes(&self) -> usize {
        self.lanes
    }
    fn run(
        &self,
        env: &KernelEnv<'_>,
        inputs: &[f32],
        outputs: &mut [f32],
        count: usize,
    ) -> Result<(), KernelError> {
        if count > self.lanes {
            return Err(KernelError::Internal(format!(
                "{count} vertices for a {}-lane kernel",
                self.lanes
            )));
        }
        if General::in_use(&self.general) {
            return self.rerun(env, inputs, outputs, count);
        }
        if let Some(w) = self.tier.as_ref().and_then(|t| t.wide(self.lanes / 4))
            && count == self.lanes
        {
            let mut je = prepare(w, env, inputs, outputs, self.lanes)?;
            call_group(w, &mut je, inputs, outputs, 0, u32::MAX);
            if finish(&je, 0)?.is_none() {
                return self.rerun(env, inputs, outputs, count);
            }
            return Ok(());
        }
        let mut je = prepare(&self.c, env, inputs, outputs, self.lanes)?;
        // Groups past `count` hold no vertex: their outputs are unspecified. A group that
        // stops leaves `je.abort` set; the next ones may run, their outputs are unspecified
        // after an error anyway.
        let mut first = 0;
        while first < count {
            call_group(&self.c, &mut je, inputs, outputs, first, u32::MAX);
            first += self.group;
        }
        if finish(&je, 0)?.is_none() {
            return self.rerun(env, inputs, outputs, count);
        }
        Ok(())
    }
}

/// Batches a kernel of narrow code runs before it compiles its wide code: 32 768
/// batches, half a million fragments, two frames of a 512x512 scene at about 40 %
/// coverage. A shader pair's first frames (what a new program waits for: its compile and
/// first draw) run on the narrow code, a quarter of the compile; a program that keeps
/// drawing that much also gets the code that shades all quads of a batch in one call, for
/// the batches whose quads are all live (Phong 20k: the narrow code alone costs 1.6 % more
/// instructions per frame, with the switch a frame costs what it did with the whole-batch
/// code only), compiled once, by the thread that reaches the count. Batches with dead quads
/// keep the narrow code, which skips them (Phong 1M, tiny triangles, 2.4 live quads per
/// batch: 38 % fewer kernel instructions than the whole-batch code). Vertex kernels count
/// batches too and run full batches on the wide code once hot (Phong 1M: 44.5 instructions
/// per vertex on 4-lane code, 38.9 on 16-lane code).
const HOT_BATCHES: u32 = 1 << 15;

/// What a kernel of narrow code needs to compile its wide code when it is hot.
struct Tier {
    stage: ShaderStage,
    module: naga::Module,
    info: naga::valid::ModuleInfo,
    bindings: BindingMap,
    spec: Specialisation,
    pow_fast: bool,
    batches: std::sync::atomic::AtomicU32,
    /// The wide code (`None`: it failed to compile; the narrow code keeps running).
    wide: std::sync::OnceLock<Option<Compiled>>,
}

impl Tier {
    fn new(
        stage: ShaderStage,
        module: &naga::Module,
        info: &naga::valid::ModuleInfo,
        bindings: &BindingMap,
        spec: &Specialisation,
        pow_fast: bool,
    ) -> Box<Tier> {
        Box::new(Tier {
            stage,
            module: module.clone(),
            info: info.clone(),
            bindings: bindings.clone(),
            spec: spec.clone(),
            pow_fast,
            batches: std::sync::atomic::AtomicU32::new(0),
            wide: std::sync::OnceLock::new(),
        })
    }

    /// The wide code once hot (compiled by the caller that makes it hot, `q` quads or
    /// `4 q` vertex lanes); `None` before, and when it failed to compile.
    #[inline(always)]
    fn wide(&self, q: usize) -> Option<&Compiled> {
        if let Some(w) = self.wide.get() {
            return w.as_ref();
        }
        if self
            .batches
            .fetch_add(1, std::sync::atomic::Ordering::Relaxed)
            == HOT_BATCHES
        {
            // Other threads keep running the narrow code meanwhile (`get` does not wait).
            self.wide.get_or_init(|| self.compile_wide(q));
        }
        None
    }

    fn compile_wide(&self, quads: usize) -> Option<Compiled> {
        let shape = Shape {
            q: quads,
            lanes: 4 * quads,
            min_insts: 0,
            pow_fast: self.pow_fast,
        };
        compile(
            &self.module,
            &self.info,
            &self.bindings,
            &self.spec,
            self.stage,
            shape,
            Listing::None,
        )
        .ok()
        .flatten()
    }
}

struct JitFragment {
    c: Compiled,
    quads: usize,
    /// The stage reads its quad's other lanes (`FragmentKernel::needs_quads`).
    needs_quads: bool,
    /// With narrow code (one quad per call of `c`): the source, and the wide code once hot.
    tier: Option<Box<Tier>>,
    /// When the code checks uniform `pow` exponents: the kernel for the batches that fail.
    general: Option<Box<General<JitFragment>>>,
}

impl JitFragment {
    /// One call of `c`, compiled for whole batches (`None`: see `finish`).
    #[inline(always)]
    fn run_wide(
        c: &Compiled,
        env: &KernelEnv<'_>,
        inputs: &[f32],
        outputs: &mut [f32],
        lanes: usize,
        live: u32,
    ) -> Result<Option<u32>, KernelError> {
        let mut je = prepare(c, env, inputs, outputs, lanes)?;
        let r = call_group(c, &mut je, inputs, outputs, 0, live);
        finish(&je, r)
    }

    /// The batch again on the general code (out of line: after a uniform `pow` exponent of
    /// 0, ±∞ or NaN only; then every batch, `General::used`).
    #[cold]
    #[inline(never)]
    fn rerun(
        &self,
        env: &KernelEnv<'_>,
        inputs: &[f32],
        outputs: &mut [f32],
        live: u32,
    ) -> Result<u32, KernelError> {
        let k = General::get(&self.general, |g| {
            build_fragment(&g.module, &g.info, &g.bindings, &g.opts, &g.spec, false)
        })?;
        k.run(env, inputs, outputs, live)
    }

    /// The batch on the code of this kernel (`None`: see `finish`).
    #[inline(always)]
    fn run_code(
        &self,
        env: &KernelEnv<'_>,
        inputs: &[f32],
        outputs: &mut [f32],
        live: u32,
    ) -> Result<Option<u32>, KernelError> {
        let lanes = 4 * self.quads;
        let Some(t) = &self.tier else {
            return Self::run_wide(&self.c, env, inputs, outputs, lanes, live);
        };
        if let Some(w) = t.wide(self.quads) {
            // The whole-batch code computes every quad: for batches with a live lane in each
            // (most of a large triangle's), else one call per live quad.
            let quads = live | (live >> 1) | (live >> 2) | (live >> 3);
            let each = 0x1111 & ((1u32 << lanes) - 1);
            if quads & each == each {
                return Self::run_wide(w, env, inputs, outputs, lanes, live);
            }
        }
        let mut je = prepare(&self.c, env, inputs, outputs, lanes)?;
        // One call per quad with a live lane (a quad without one writes nothing the caller
        // reads), found from the mask's lowest set bit; `lanes` ≤ 16.
        let mut rest = live & ((1u32 << lanes) - 1);
        let mut out = 0;
        while rest != 0 {
            let first = rest.trailing_zeros() & !3;
            let sub = (rest >> first) & 0xf;
            rest &= !(0xf << first);
            out |= call_group(&self.c, &mut je, inputs, outputs, first as usize, sub) << first;
        }
        finish(&je, out)
    }
}

impl FragmentKernel for JitFragment {
    fn io(&self) -> &StageIo {
        &self.c.desc.io
    }
    fn quads(&self) -> usize {
        self.quads
    }
    fn may_discard(&self) -> bool {
        self.c.desc.may_discard
    }
    fn writes_depth(&self) -> bool {
        self.c.desc.writes_depth
    }
    fn needs_quads(&self) -> bool {
        self.needs_quads
    }
    fn run(
        &self,
        env: &KernelEnv<'_>,
        inputs: &[f32],
        outputs: &mut [f32],
        live: u32,
    ) -> Result<u32, KernelError> {
        if General::in_use(&self.general) {
            return self.rerun(env, inputs, outputs, live);
        }
        match self.run_code(env, inputs, outputs, live)? {
            Some(r) => Ok(r),
            None => self.rerun(env, inputs, outputs, live),
        }
    }
}

fn check_quads(q: usize) -> Result<usize, JitError> {
    if matches!(q, 1 | 2 | 4) {
        Ok(q)
    } else {
        Err(JitError::Options(format!(
            "quads = {q}, expected 1, 2 or 4"
        )))
    }
}

fn check_lanes(l: usize) -> Result<usize, JitError> {
    if l > 0 && l.is_multiple_of(4) && l <= 64 {
        Ok(l / 4)
    } else {
        Err(JitError::Options(format!(
            "lanes = {l}, expected a multiple of 4 up to 64"
        )))
    }
}

/// Compile the module's vertex entry point.
pub fn vertex_kernel(
    module: &naga::Module,
    info: &naga::valid::ModuleInfo,
    bindings: &BindingMap,
    opts: &JitOptions,
) -> Result<Arc<dyn VertexKernel>, JitError> {
    Ok(Arc::new(build_vertex(module, info, bindings, opts, true)?))
}

/// The vertex kernel, its code assuming ordinary uniform `pow` exponents if `pow_fast`.
fn build_vertex(
    module: &naga::Module,
    info: &naga::valid::ModuleInfo,
    bindings: &BindingMap,
    opts: &JitOptions,
    pow_fast: bool,
) -> Result<JitVertex, JitError> {
    let q = check_lanes(opts.lanes)?;
    let spec = Specialisation::default();
    let (c, group) = narrow_or_wide(
        module,
        info,
        bindings,
        &spec,
        ShaderStage::Vertex,
        q,
        Listing::None,
        pow_fast,
    )?;
    let tier = (group < q)
        .then(|| Tier::new(ShaderStage::Vertex, module, info, bindings, &spec, pow_fast));
    let general = c
        .pow_checked
        .then(|| General::new(module, info, bindings, &spec, opts));
    Ok(JitVertex {
        c,
        lanes: opts.lanes,
        group: 4 * group,
        tier,
        general,
    })
}

/// Compile the module's fragment entry point.
pub fn fragment_kernel(
    module: &naga::Module,
    info: &naga::valid::ModuleInfo,
    bindings: &BindingMap,
    opts: &JitOptions,
) -> Result<Arc<dyn FragmentKernel>, JitError> {
    fragment_kernel_specialised(module, info, bindings, opts, &Specialisation::default())
}

/// Compile the module's fragment entry point with the texture state of `spec` baked in: each
/// listed sampler calls the sampling entry of its unit and texture class directly. The kernel
/// is correct only for draws whose sampler uniforms hold the listed units (the texture class
/// is only an assumption, checked per lookup); with an empty `spec` it is the generic kernel.
pub fn fragment_kernel_specialised(
    module: &naga::Module,
    info: &naga::valid::ModuleInfo,
    bindings: &BindingMap,
    opts: &JitOptions,
    spec: &Specialisation,
) -> Result<Arc<dyn FragmentKernel>, JitError> {
    Ok(Arc::new(build_fragment(
        module, info, bindings, opts, spec, true,
    )?))
}

/// The fragment kernel, its code assuming ordinary uniform `pow` exponents if `pow_fast`.
fn build_fragment(
    module: &naga::Module,
    info: &naga::valid::ModuleInfo,
    bindings: &BindingMap,
    opts: &JitOptions,
    spec: &Specialisation,
    pow_fast: bool,
) -> Result<JitFragment, JitError> {
    let q = check_quads(opts.quads)?;
    let (c, group) = narrow_or_wide(
        module,
        info,
        bindings,
        spec,
        ShaderStage::Fragment,
        q,
        Listing::None,
        pow_fast,
    )?;
    let tier = (group < q).then(|| {
        Tier::new(
            ShaderStage::Fragment,
            module,
            info,
            bindings,
            spec,
            pow_fast,
        )
    });
    let general = c
        .pow_checked
        .then(|| General::new(module, info, bindings, spec, opts));
    Ok(JitFragment {
        c,
        quads: q,
        needs_quads: vitrail_kernel::needs_helper_lanes(module),
        tier,
        general,
    })
}

/// The CLIF text (before Cranelift's optimisation passes) of the module's first entry point,
/// for `vitrail check --dump clif`.
pub fn dump_clif(
    module: &naga::Module,
    info: &naga::valid::ModuleInfo,
    bindings: &BindingMap,
    opts: &JitOptions,
) -> Result<String, JitError> {
    Ok(dump(module, info, bindings, opts, Listing::Clif)?.clif)
}

/// The machine code Cranelift emits for the module's first entry point (its VCode listing after
/// register allocation, kernel first, then out-of-line functions), for `vitrail check --dump
/// asm`: what to read when counting a kernel's instructions.
pub fn dump_asm(
    module: &naga::Module,
    info: &naga::valid::ModuleInfo,
    bindings: &BindingMap,
    opts: &JitOptions,
) -> Result<String, JitError> {
    Ok(dump(module, info, bindings, opts, Listing::Asm)?.asm)
}

fn dump(
    module: &naga::Module,
    info: &naga::valid::ModuleInfo,
    bindings: &BindingMap,
    opts: &JitOptions,
    listing: Listing,
) -> Result<Compiled, JitError> {
    let ep = module
        .entry_points
        .first()
        .ok_or_else(|| JitError::unsupported("a module without entry point"))?;
    // The code the kernels run (for one group of lanes of a batch, if the stage is large).
    let q = match ep.stage {
        ShaderStage::Vertex => check_lanes(opts.lanes)?,
        _ => check_quads(opts.quads)?,
    };
    let (c, _) = narrow_or_wide(
        module,
        info,
        bindings,
        &Specialisation::default(),
        ep.stage,
        q,
        listing,
        true,
    )?;
    Ok(c)
}
