//! Test support: parse GLSL 4.50 with naga, compile with the JIT, run SoA batches.
#![allow(dead_code, reason = "each test file uses a different subset")]

use std::sync::Arc;

use vitrail_jit::JitOptions;
use vitrail_kernel::{
    BindingMap, FragmentKernel, IoKind, KernelEnv, LegacyState, StageIo, VertexKernel, soa_index,
};

pub(crate) fn parse(
    src: &str,
    stage: naga::ShaderStage,
) -> (naga::Module, naga::valid::ModuleInfo) {
    let mut fe = naga::front::glsl::Frontend::default();
    let module = fe
        .parse(&naga::front::glsl::Options::from(stage), src)
        .unwrap_or_else(|e| panic!("parse error: {}", e.emit_to_string(src)));
    let info = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all() - naga::valid::ValidationFlags::STRUCT_LAYOUTS,
        naga::valid::Capabilities::all(),
    )
    .validate(&module)
    .unwrap_or_else(|e| panic!("validation error: {e:?}"));
    (module, info)
}

pub(crate) fn fs(src: &str, bindings: &BindingMap, quads: usize) -> Arc<dyn FragmentKernel> {
    let (m, i) = parse(src, naga::ShaderStage::Fragment);
    vitrail_jit::fragment_kernel(&m, &i, bindings, &JitOptions { quads, lanes: 16 })
        .expect("JIT compile")
}

pub(crate) fn vs(src: &str, bindings: &BindingMap, lanes: usize) -> Arc<dyn VertexKernel> {
    let (m, i) = parse(src, naga::ShaderStage::Vertex);
    vitrail_jit::vertex_kernel(&m, &i, bindings, &JitOptions { quads: 2, lanes })
        .expect("JIT compile")
}

/// Fill an SoA input buffer: `f(kind, component, lane)`.
pub(crate) fn inputs(
    io: &StageIo,
    lanes: usize,
    f: impl Fn(IoKind, usize, usize) -> f32,
) -> Vec<f32> {
    let mut buf = vec![0.0; io.inputs.len() * 4 * lanes];
    for (s, slot) in io.inputs.iter().enumerate() {
        for c in 0..4 {
            for l in 0..lanes {
                buf[soa_index(s, c, l, lanes)] = f(slot.kind, c, l);
            }
        }
    }
    buf
}

pub(crate) fn output(
    io: &StageIo,
    buf: &[f32],
    kind: IoKind,
    c: usize,
    lane: usize,
    lanes: usize,
) -> f32 {
    let s = io.output(kind).expect("output slot");
    buf[soa_index(s, c, lane, lanes)]
}

pub(crate) struct Env {
    pub(crate) legacy: LegacyState,
    pub(crate) uniforms: Vec<u8>,
    pub(crate) units: Vec<vitrail_kernel::TextureUnit>,
    pub(crate) budget: u64,
}

impl Env {
    pub(crate) fn new(uniforms: Vec<u8>) -> Env {
        Env {
            legacy: LegacyState::default(),
            uniforms,
            units: Vec::new(),
            budget: vitrail_kernel::DEFAULT_LOOP_BUDGET,
        }
    }
    pub(crate) fn kernel_env(&self) -> KernelEnv<'_> {
        KernelEnv {
            legacy: &self.legacy,
            uniforms: &self.uniforms,
            units: &self.units,
            loop_budget: self.budget,
        }
    }
}

/// Little-endian byte image of f32 values placed at byte offsets.
pub(crate) fn arena(size: usize, vals: &[(usize, f32)]) -> Vec<u8> {
    let mut b = vec![0u8; size];
    for &(off, v) in vals {
        b[off..off + 4].copy_from_slice(&v.to_le_bytes());
    }
    b
}

/// Deterministic pseudo-random floats in [lo, hi).
pub(crate) struct Rng(pub(crate) u64);

impl Rng {
    pub(crate) fn next_f32(&mut self, lo: f32, hi: f32) -> f32 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let u = (self.0 >> 40) as f32 / (1u64 << 24) as f32;
        lo + (hi - lo) * u
    }
}

pub(crate) fn close(a: f32, b: f32, tol: f32) -> bool {
    (a - b).abs() <= tol * (1.0 + b.abs())
}
