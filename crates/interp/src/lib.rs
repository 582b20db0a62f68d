//! vitrail-interp: the reference executor. It runs validated naga IR (from `vitrail-glsl`)
//! directly — no lowering of its own, so it can check the JIT — behind the kernel traits of
//! `vitrail-kernel` that the rasterizer calls.
//!
//! Lanes run 4 at a time in lockstep (a fragment quad, or 4 vertices) with execution masks,
//! so derivatives read the neighbouring lanes of the quad. The modules follow the work:
//!
//! * `plan` (kernel build): every expression gets fixed registers, every local and private
//!   a fixed memory slot (no recursion, so one frame per function), every uniform an offset
//!   table (`layout`: the legacy block by the IR's std140 offsets, the arena by
//!   `ARENA_LAYOUT`), the entry point its `StageIo`; unsupported IR is an [`InterpError`] here.
//! * `uses`: unused expressions are skipped, fixed pointer chains resolved, and
//!   uniform-only expressions hoisted (re-evaluated only when the words they read change).
//! * `exec` (statements, masks, calls, loop budget), `eval` (expressions), `math`
//!   (built-ins, scalar math from `vitrail_kernel::math` via `fmath`), `sample` (textures
//!   through `vitrail_kernel::texture::sample_quad`).

#![allow(
    clippy::needless_range_loop,
    reason = "loops over the 4 lanes index several arrays in step"
)]

mod eval;
mod exec;
mod fmath;
mod layout;
mod math;
mod plan;
mod sample;
mod uses;

use std::sync::{Arc, Mutex};

use naga::ShaderStage;
use vitrail_kernel::{
    BindingMap, FragmentKernel, KernelEnv, KernelError, StageIo, VertexKernel, soa_index,
};

use crate::exec::{Exec, Scratch};
use crate::layout::Kind;
use crate::plan::Program;

/// Why a kernel could not be built; the message names the IR construct.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct InterpError {
    pub message: String,
}

impl InterpError {
    pub(crate) fn new(message: impl Into<String>) -> InterpError {
        InterpError {
            message: message.into(),
        }
    }
}

impl std::fmt::Display for InterpError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "interpreter cannot run this shader: {}", self.message)
    }
}

impl std::error::Error for InterpError {}

/// Batch shape of the kernels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct InterpOptions {
    /// Vertex batch width (vertices per call).
    pub lanes: usize,
    /// Fragment quads per call.
    pub quads: usize,
}

impl Default for InterpOptions {
    fn default() -> Self {
        InterpOptions {
            lanes: 16,
            quads: 1,
        }
    }
}

/// Build the vertex kernel of `module` (its `Vertex` entry point).
pub fn vertex_kernel(
    module: &naga::Module,
    info: &naga::valid::ModuleInfo,
    bindings: &BindingMap,
    opts: &InterpOptions,
) -> Result<Arc<dyn VertexKernel>, InterpError> {
    if opts.lanes == 0 {
        return Err(InterpError::new("a vertex batch of 0 lanes"));
    }
    let prog = plan::build(module, info, bindings, ShaderStage::Vertex)?;
    Ok(Arc::new(Kernel {
        prog,
        width: opts.lanes,
        needs_quads: false,
        pool: Mutex::new(Vec::new()),
    }))
}

/// Build the fragment kernel of `module` (its `Fragment` entry point).
pub fn fragment_kernel(
    module: &naga::Module,
    info: &naga::valid::ModuleInfo,
    bindings: &BindingMap,
    opts: &InterpOptions,
) -> Result<Arc<dyn FragmentKernel>, InterpError> {
    if opts.quads == 0 || opts.quads > 8 {
        return Err(InterpError::new(format!(
            "{} quads per call (the live mask holds 1 to 8 quads)",
            opts.quads
        )));
    }
    let prog = plan::build(module, info, bindings, ShaderStage::Fragment)?;
    Ok(Arc::new(Kernel {
        prog,
        width: opts.quads * 4,
        needs_quads: vitrail_kernel::needs_helper_lanes(module),
        pool: Mutex::new(Vec::new()),
    }))
}

struct Kernel {
    prog: Program,
    /// Lanes per call.
    width: usize,
    /// A fragment stage that reads its quad's other lanes (`FragmentKernel::needs_quads`).
    needs_quads: bool,
    /// Scratch buffers reused across calls (one per concurrent caller).
    pool: Mutex<Vec<Scratch>>,
}

fn from_f32(kind: Kind, x: f32) -> u32 {
    match kind {
        Kind::I => x as i32 as u32,
        Kind::U => x as u32,
        Kind::B => (x != 0.0) as u32,
        _ => x.to_bits(),
    }
}

fn to_f32(kind: Kind, x: u32) -> f32 {
    match kind {
        Kind::I => x as i32 as f32,
        Kind::U => x as f32,
        Kind::B => (x != 0) as u32 as f32,
        _ => f32::from_bits(x),
    }
}

impl Kernel {
    fn take(&self) -> Scratch {
        let s = self.pool.lock().unwrap_or_else(|e| e.into_inner()).pop();
        s.unwrap_or_else(|| Scratch::new(&self.prog))
    }
    fn give(&self, s: Scratch) {
        self.pool.lock().unwrap_or_else(|e| e.into_inner()).push(s);
    }

    fn check_buffers(&self, inputs: &[f32], outputs: &[f32]) -> Result<(), KernelError> {
        let io = &self.prog.io;
        let (ni, no) = (
            io.inputs.len() * 4 * self.width,
            io.outputs.len() * 4 * self.width,
        );
        if inputs.len() < ni || outputs.len() < no {
            return Err(KernelError::Internal(format!(
                "batch buffers too small: {} inputs / {} outputs for {ni} / {no}",
                inputs.len(),
                outputs.len()
            )));
        }
        Ok(())
    }

    /// Run one group of 4 lanes starting at lane `first`; `mask` = lanes to execute,
    /// `store` = lanes whose outputs are written. Returns the lanes that were not discarded.
    fn group(
        &self,
        ex: &mut Exec<'_>,
        inputs: &[f32],
        outputs: &mut [f32],
        first: usize,
        mask: u8,
        store: u8,
    ) -> Result<u8, KernelError> {
        let p = &self.prog;
        let w = self.width;
        let entry = p.entry_fn();
        let ep = &p.fns[entry];
        ex.reset();
        for (slot, inp) in p.inputs.iter().enumerate() {
            for k in 0..inp.comps {
                let mut v = [0u32; 4];
                for (l, x) in v.iter_mut().enumerate() {
                    if first + l < w {
                        *x = from_f32(inp.kind, inputs[soa_index(slot, k, first + l, w)]);
                    }
                }
                for &e in &ep.arg_exprs[inp.arg] {
                    ex.regs[ep.exprs[e as usize].reg as usize + k] = v;
                }
            }
        }
        ex.run_fn(entry, mask)?;
        if let Some((res, _)) = ep.result {
            for (slot, out) in p.outputs.iter().enumerate() {
                for k in 0..out.comps {
                    let v = ex.regs[res as usize + out.flat + k];
                    for (l, &x) in v.iter().enumerate() {
                        if store & (1 << l) != 0 && first + l < w {
                            outputs[soa_index(slot, k, first + l, w)] = to_f32(out.kind, x);
                        }
                    }
                }
            }
        }
        Ok(mask & !ex.killed)
    }
}

impl VertexKernel for Kernel {
    fn io(&self) -> &StageIo {
        &self.prog.io
    }
    fn lanes(&self) -> usize {
        self.width
    }
    fn run(
        &self,
        env: &KernelEnv<'_>,
        inputs: &[f32],
        outputs: &mut [f32],
        count: usize,
    ) -> Result<(), KernelError> {
        if count > self.width {
            return Err(KernelError::Internal(format!(
                "{count} vertices for a batch of {}",
                self.width
            )));
        }
        self.check_buffers(inputs, outputs)?;
        let mut s = self.take();
        let stale = s.stale(&self.prog, env);
        let mut ex = Exec::new(&self.prog, *env, &mut s);
        let mut r = if stale { ex.hoist() } else { Ok(()) };
        for first in (0..count).step_by(4) {
            if r.is_err() {
                break;
            }
            let n = (count - first).min(4);
            let mask = ((1u32 << n) - 1) as u8;
            if let Err(e) = self.group(&mut ex, inputs, outputs, first, mask, mask) {
                r = Err(e);
                break;
            }
        }
        if r.is_err() {
            // A failed call may leave hoisted values half evaluated.
            s.forget();
        }
        self.give(s);
        r
    }
}

impl FragmentKernel for Kernel {
    fn io(&self) -> &StageIo {
        &self.prog.io
    }
    fn quads(&self) -> usize {
        self.width / 4
    }
    fn may_discard(&self) -> bool {
        self.prog.may_discard
    }
    fn writes_depth(&self) -> bool {
        self.prog.writes_depth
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
        self.check_buffers(inputs, outputs)?;
        let mut s = self.take();
        let stale = s.stale(&self.prog, env);
        let mut ex = Exec::new(&self.prog, *env, &mut s);
        let mut r = if stale {
            ex.hoist().map(|_| 0u32)
        } else {
            Ok(0u32)
        };
        let mut survive = 0u32;
        for q in 0..self.width / 4 {
            if r.is_err() {
                break;
            }
            let lv = ((live >> (4 * q)) & 0xF) as u8;
            if lv == 0 {
                continue;
            }
            // Helper lanes run too (derivatives need them); only covered lanes are stored.
            match self.group(&mut ex, inputs, outputs, 4 * q, 0xF, lv) {
                Ok(m) => survive |= ((m & lv) as u32) << (4 * q),
                Err(e) => {
                    r = Err(e);
                    break;
                }
            }
        }
        if r.is_err() {
            // A failed call may leave hoisted values half evaluated.
            s.forget();
        }
        self.give(s);
        r.map(|_| survive)
    }
}
