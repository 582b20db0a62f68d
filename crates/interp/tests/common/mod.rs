//! Test harness: GLSL 4.50 (the dialect the front end lowers to) → naga → kernels, and a way
//! to feed lanes by interface kind rather than by slot number.
#![allow(
    dead_code,
    reason = "each test file uses a different part of the harness"
)]
#![allow(
    unreachable_pub,
    reason = "a test-support module shared by several test crates"
)]

use std::sync::Arc;

use naga::ShaderStage;
use vitrail_interp::{InterpOptions, fragment_kernel, vertex_kernel};
use vitrail_kernel::{
    BindingMap, BindingTarget, DEFAULT_LOOP_BUDGET, FragmentKernel, IoKind, KernelEnv, KernelError,
    LegacyState, TextureUnit, VertexKernel, soa_index,
};

pub fn module(src: &str, stage: ShaderStage) -> (naga::Module, naga::valid::ModuleInfo) {
    let mut fe = naga::front::glsl::Frontend::default();
    let m = fe
        .parse(&naga::front::glsl::Options::from(stage), src)
        .unwrap_or_else(|e| panic!("parse error: {e:?}\n{src}"));
    let flags = naga::valid::ValidationFlags::all() - naga::valid::ValidationFlags::STRUCT_LAYOUTS;
    let info = naga::valid::Validator::new(flags, naga::valid::Capabilities::all())
        .validate(&m)
        .unwrap_or_else(|e| panic!("validation error: {e:?}\n{src}"));
    (m, info)
}

/// Binding map with the given arena uniforms (`binding → offset`).
pub fn arena(entries: &[(u32, u32)]) -> BindingMap {
    let mut map = BindingMap {
        entries: vec![(0, BindingTarget::Legacy)],
    };
    for &(b, offset) in entries {
        map.entries.push((b, BindingTarget::Arena { offset }));
    }
    map
}

pub fn vs(src: &str, bindings: &BindingMap) -> Arc<dyn VertexKernel> {
    let (m, info) = module(src, ShaderStage::Vertex);
    vertex_kernel(&m, &info, bindings, &InterpOptions::default()).unwrap_or_else(|e| panic!("{e}"))
}

pub fn fs(src: &str, bindings: &BindingMap) -> Arc<dyn FragmentKernel> {
    let (m, info) = module(src, ShaderStage::Fragment);
    fragment_kernel(&m, &info, bindings, &InterpOptions::default())
        .unwrap_or_else(|e| panic!("{e}"))
}

/// Uniform data and textures a test run reads.
pub struct Env {
    pub legacy: Box<LegacyState>,
    pub uniforms: Vec<u8>,
    pub units: Vec<TextureUnit>,
    pub loop_budget: u64,
}

impl Default for Env {
    fn default() -> Self {
        Env {
            legacy: Box::default(),
            uniforms: vec![0; 256],
            units: Vec::new(),
            loop_budget: DEFAULT_LOOP_BUDGET,
        }
    }
}

impl Env {
    pub fn put_f32(&mut self, offset: usize, v: &[f32]) {
        for (i, x) in v.iter().enumerate() {
            let o = offset + 4 * i;
            self.uniforms[o..o + 4].copy_from_slice(&x.to_le_bytes());
        }
    }
    pub fn put_i32(&mut self, offset: usize, v: i32) {
        self.uniforms[offset..offset + 4].copy_from_slice(&v.to_le_bytes());
    }
    pub fn kenv(&self) -> KernelEnv<'_> {
        KernelEnv {
            legacy: &self.legacy,
            uniforms: &self.uniforms,
            units: &self.units,
            loop_budget: self.loop_budget,
        }
    }
}

/// Per-lane outputs by kind.
pub struct Outputs {
    pub kinds: Vec<IoKind>,
    /// `values[slot][lane]`.
    pub values: Vec<Vec<[f32; 4]>>,
}

impl Outputs {
    pub fn get(&self, kind: IoKind) -> &[[f32; 4]] {
        let i = self
            .kinds
            .iter()
            .position(|k| *k == kind)
            .unwrap_or_else(|| panic!("no output {kind:?}"));
        &self.values[i]
    }
}

fn scatter(kinds: &[IoKind], inputs: &[(IoKind, Vec<[f32; 4]>)], lanes: usize) -> Vec<f32> {
    let mut buf = vec![0f32; kinds.len() * 4 * lanes];
    for (kind, vals) in inputs {
        let Some(slot) = kinds.iter().position(|k| k == kind) else {
            continue;
        };
        for (l, v) in vals.iter().enumerate().take(lanes) {
            for c in 0..4 {
                buf[soa_index(slot, c, l, lanes)] = v[c];
            }
        }
    }
    buf
}

fn gather(kinds: &[IoKind], buf: &[f32], lanes: usize) -> Outputs {
    let values = (0..kinds.len())
        .map(|s| {
            (0..lanes)
                .map(|l| [0, 1, 2, 3].map(|c| buf[soa_index(s, c, l, lanes)]))
                .collect()
        })
        .collect();
    Outputs {
        kinds: kinds.to_vec(),
        values,
    }
}

/// Run `count` vertices; `inputs` give per-lane values by kind.
pub fn run_vs(
    k: &dyn VertexKernel,
    env: &Env,
    inputs: &[(IoKind, Vec<[f32; 4]>)],
    count: usize,
) -> Result<Outputs, KernelError> {
    let lanes = k.lanes();
    let ik: Vec<IoKind> = k.io().inputs.iter().map(|s| s.kind).collect();
    let ok: Vec<IoKind> = k.io().outputs.iter().map(|s| s.kind).collect();
    let inb = scatter(&ik, inputs, lanes);
    let mut outb = vec![f32::NAN; ok.len() * 4 * lanes];
    k.run(&env.kenv(), &inb, &mut outb, count)?;
    Ok(gather(&ok, &outb, lanes))
}

/// Run one batch of fragments (`live` mask); returns outputs and surviving lanes.
pub fn run_fs(
    k: &dyn FragmentKernel,
    env: &Env,
    inputs: &[(IoKind, Vec<[f32; 4]>)],
    live: u32,
) -> Result<(Outputs, u32), KernelError> {
    let lanes = 4 * k.quads();
    let ik: Vec<IoKind> = k.io().inputs.iter().map(|s| s.kind).collect();
    let ok: Vec<IoKind> = k.io().outputs.iter().map(|s| s.kind).collect();
    let inb = scatter(&ik, inputs, lanes);
    let mut outb = vec![f32::NAN; ok.len() * 4 * lanes];
    let survive = k.run(&env.kenv(), &inb, &mut outb, live)?;
    Ok((gather(&ok, &outb, lanes), survive))
}

/// FragCoord-like values of the quad at window (x0, y0): lane i is (x0 + (i&1), y0 + (i>>1)).
pub fn quad_coords(x0: f32, y0: f32) -> Vec<[f32; 4]> {
    (0..4)
        .map(|i| {
            [
                x0 + (i & 1) as f32 + 0.5,
                y0 + (i >> 1) as f32 + 0.5,
                0.5,
                1.0,
            ]
        })
        .collect()
}

pub fn assert_close(got: f32, want: f64, tol: f64, what: &str) {
    let err = (got as f64 - want).abs();
    assert!(
        err <= tol,
        "{what}: got {got}, want {want} (error {err:e} > tolerance {tol:e})"
    );
}

/// Deterministic inputs in [lo, hi] (a small LCG, so tests need no RNG crate).
pub struct Lcg(pub u64);

impl Lcg {
    pub fn next(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let u = (self.0 >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }
}
