//! Rasterizer throughput with near-free kernels (SoA copies), to see the rasterizer's own cost:
//! `cargo run --release -p vitrail-raster --example raster_bench [threads] [frames]`.
//! Prints the best frame of each scene. Scenes: a full-screen quad (fill rate) and a 20k-triangle sphere with depth test.
//! Knobs: `QUADS=n` fragment batch width (default 4), `NODEPTH=1` sphere without depth test,
//! `ONLY=quad,sphere,big` scenes to run.

use std::sync::Arc;
use std::time::Instant;

use vitrail_kernel::{
    FragmentKernel, IoKind, IoSlot, KernelEnv, KernelError, LegacyState, ProgramKernels, StageIo,
    VertexKernel,
};
use vitrail_raster::{
    CompareFunc, DrawCall, Framebuffer, PrimitiveMode, RasterState, Rect, Renderer,
};

struct CopyVs(StageIo, usize);
impl VertexKernel for CopyVs {
    fn io(&self) -> &StageIo {
        &self.0
    }
    fn lanes(&self) -> usize {
        self.1
    }
    fn run(
        &self,
        _: &KernelEnv<'_>,
        i: &[f32],
        o: &mut [f32],
        _: usize,
    ) -> Result<(), KernelError> {
        o.copy_from_slice(&i[..o.len()]);
        Ok(())
    }
}

struct CopyFs(StageIo, usize);
impl FragmentKernel for CopyFs {
    fn io(&self) -> &StageIo {
        &self.0
    }
    fn quads(&self) -> usize {
        self.1
    }
    fn may_discard(&self) -> bool {
        false
    }
    fn writes_depth(&self) -> bool {
        false
    }
    fn run(
        &self,
        _: &KernelEnv<'_>,
        i: &[f32],
        o: &mut [f32],
        live: u32,
    ) -> Result<u32, KernelError> {
        o.copy_from_slice(&i[..o.len()]);
        Ok(live)
    }
}

fn slot(kind: IoKind) -> IoSlot {
    IoSlot {
        kind,
        components: 4,
    }
}

fn sphere(stacks: usize, slices: usize) -> (Vec<[f32; 4]>, Vec<u32>) {
    let mut attribs = Vec::new();
    for i in 0..=stacks {
        let phi = std::f32::consts::PI * i as f32 / stacks as f32;
        for j in 0..=slices {
            let th = std::f32::consts::TAU * j as f32 / slices as f32;
            let (x, y, z) = (phi.sin() * th.cos(), phi.cos(), phi.sin() * th.sin());
            attribs.push([x * 0.9, y * 0.9, z * 0.5, 1.0]);
            attribs.push([x * 0.5 + 0.5, y * 0.5 + 0.5, z * 0.5 + 0.5, 1.0]);
        }
    }
    let mut ix = Vec::new();
    for i in 0..stacks as u32 {
        for j in 0..slices as u32 {
            let a = i * (slices as u32 + 1) + j;
            let b = a + slices as u32 + 1;
            ix.extend_from_slice(&[a, b, a + 1, a + 1, b, b + 1]);
        }
    }
    (attribs, ix)
}

/// 1 if scene `name` is selected by `ONLY` (unset: all scenes), else 0.
fn runs(name: &str) -> usize {
    usize::from(std::env::var("ONLY").map_or(true, |o| o.split(',').any(|n| n == name)))
}

fn main() {
    let threads: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(2);
    let (w, h) = (1024u32, 768u32);
    let vs_io = StageIo {
        inputs: vec![slot(IoKind::Location(0)), slot(IoKind::Location(3))],
        outputs: vec![slot(IoKind::Position), slot(IoKind::Location(0))],
    };
    let fs_io = StageIo {
        inputs: vec![slot(IoKind::Location(0))],
        outputs: vec![slot(IoKind::Location(0))],
    };
    let kernels = ProgramKernels {
        vertex: Arc::new(CopyVs(vs_io, 8)),
        fragment: Arc::new(CopyFs(
            fs_io,
            std::env::var("QUADS")
                .ok()
                .and_then(|s| s.parse().ok())
                .unwrap_or(4),
        )),
    };
    let legacy = LegacyState::default();
    let env = KernelEnv {
        legacy: &legacy,
        uniforms: &[],
        units: &[],
        loop_budget: 1 << 20,
    };
    let renderer = Renderer::new(threads);
    let mut fb = Framebuffer::new(w, h);

    let quad: Vec<[f32; 4]> = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
        .iter()
        .flat_map(|&(x, y)| [[x, y, 0.0, 1.0], [x * 0.5 + 0.5, y * 0.5 + 0.5, 0.5, 1.0]])
        .collect();
    let st = RasterState {
        viewport: Rect::new(0, 0, w, h),
        ..RasterState::default()
    };
    let call = DrawCall {
        mode: PrimitiveMode::Quads,
        attribs: &quad,
        vertex_count: 4,
        indices: None,
        index_range: None,
        kernels: &kernels,
        env,
        state: &st,
    };
    let frames = std::env::args()
        .nth(2)
        .and_then(|s| s.parse().ok())
        .unwrap_or(20);
    let t = Instant::now();
    for _ in 0..frames * runs("quad") {
        renderer.draw(&mut fb, &call).unwrap();
    }
    let dt = t.elapsed().as_secs_f64() / frames as f64;
    println!(
        "full-screen quad: {:.2} ms/frame, {:.1} Mpix/s ({threads} threads)",
        dt * 1e3,
        (w * h) as f64 / dt / 1e6
    );

    let (attribs, ix) = sphere(100, 100);
    let st = RasterState {
        depth_test: true,
        depth_func: CompareFunc::Less,
        ..st
    };
    let call = DrawCall {
        mode: PrimitiveMode::Triangles,
        attribs: &attribs,
        vertex_count: attribs.len() / 2,
        indices: Some(&ix),
        index_range: None,
        kernels: &kernels,
        env,
        state: &st,
    };
    let mut stats = Default::default();
    let mut dt = f64::MAX;
    for _ in 0..frames * runs("sphere") {
        fb.clear_depth(1.0, None);
        let t = Instant::now();
        stats = renderer.draw(&mut fb, &call).unwrap();
        dt = dt.min(t.elapsed().as_secs_f64());
    }
    println!(
        "sphere {} triangles: {:.2} ms/frame {stats:?}",
        ix.len() / 3,
        dt * 1e3
    );

    // Vertex/setup bound: a 1M-triangle sphere.
    let (attribs, ix) = sphere(500, 1000);
    let call = DrawCall {
        attribs: &attribs,
        vertex_count: attribs.len() / 2,
        indices: Some(&ix),
        index_range: None,
        ..call
    };
    let mut dt = f64::MAX;
    for _ in 0..frames.min(5) * runs("big") {
        fb.clear_depth(1.0, None);
        let t = Instant::now();
        stats = renderer.draw(&mut fb, &call).unwrap();
        dt = dt.min(t.elapsed().as_secs_f64());
    }
    println!(
        "sphere {} triangles: {:.2} ms/frame {stats:?}",
        ix.len() / 3,
        dt * 1e3
    );
}
