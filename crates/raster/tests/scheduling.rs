//! The draw's work items (set-up shares and bands of each pass) run as soon as what they read
//! is ready: a failing or panicking fragment kernel in a late pass must stop the draw with an
//! error (no worker left waiting), and the renderer must draw correctly afterwards.

mod common;

use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use common::*;
use vitrail_kernel::{FragmentKernel, KernelEnv, KernelError, ProgramKernels, StageIo};
use vitrail_raster::{DrawCall, Framebuffer, PrimitiveMode, Renderer};

const W: u32 = 96;
const H: u32 = 80;

/// How the wrapped kernel misbehaves once it has been called `after` times.
#[derive(Clone, Copy)]
enum Fault {
    Error,
    Panic,
}

struct Faulty {
    inner: Arc<dyn FragmentKernel>,
    calls: AtomicUsize,
    after: usize,
    fault: Fault,
}

impl FragmentKernel for Faulty {
    fn io(&self) -> &StageIo {
        self.inner.io()
    }
    fn quads(&self) -> usize {
        self.inner.quads()
    }
    fn may_discard(&self) -> bool {
        self.inner.may_discard()
    }
    fn writes_depth(&self) -> bool {
        self.inner.writes_depth()
    }
    fn run(
        &self,
        env: &KernelEnv<'_>,
        inputs: &[f32],
        outputs: &mut [f32],
        live: u32,
    ) -> Result<u32, KernelError> {
        if self.calls.fetch_add(1, Ordering::Relaxed) >= self.after {
            match self.fault {
                Fault::Error => return Err(KernelError::LoopBudget),
                Fault::Panic => panic!("faulty fragment kernel"),
            }
        }
        self.inner.run(env, inputs, outputs, live)
    }
}

/// Many small triangles over the whole frame, in horizontal rows (so each pass covers a few
/// bands), two vertices per row step: (position, colour).
fn rows_mesh() -> (Vec<[f32; 4]>, Vec<u32>) {
    let (nx, ny) = (60u32, 50u32);
    let mut attribs = Vec::new();
    for j in 0..=ny {
        for i in 0..=nx {
            let (x, y) = (i as f32 / nx as f32, j as f32 / ny as f32);
            attribs.push([x * 2.0 - 1.0, y * 2.0 - 1.0, 0.0, 1.0]);
            attribs.push([x, y, 0.5, 1.0]);
        }
    }
    let mut indices = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            let a = j * (nx + 1) + i;
            let (b, c, d) = (a + 1, a + nx + 1, a + nx + 2);
            indices.extend([a, b, d, a, d, c]);
        }
    }
    (attribs, indices)
}

fn draw_with(
    r: &Renderer,
    fb: &mut Framebuffer,
    prog: &ProgramKernels,
    attribs: &[[f32; 4]],
    indices: &[u32],
) -> Result<(), KernelError> {
    let st = state(W, H);
    let call = DrawCall {
        mode: PrimitiveMode::Triangles,
        attribs,
        vertex_count: attribs.len() / 2,
        indices: Some(indices),
        index_range: None,
        kernels: prog,
        env: env(),
        state: &st,
    };
    r.draw(fb, &call).map(|_| ())
}

#[test]
fn a_fault_in_a_late_pass_stops_the_draw_and_the_renderer_recovers() {
    let good = color_program();
    let (attribs, indices) = rows_mesh();
    let mut reference = Framebuffer::new(W, H);
    draw_with(&Renderer::new(1), &mut reference, &good, &attribs, &indices).expect("draw");
    assert!(reference.color.iter().any(|p| p[0] > 100));
    for fault in [Fault::Error, Fault::Panic] {
        for threads in [1, 2, 3, 4] {
            // Small passes: dozens of them, several in flight at once.
            let r = Renderer::new(threads)
                .with_tile_size(16)
                .with_pass_size(200);
            for after in [0, 30, 300] {
                let bad = ProgramKernels {
                    vertex: good.vertex.clone(),
                    fragment: Arc::new(Faulty {
                        inner: good.fragment.clone(),
                        calls: AtomicUsize::new(0),
                        after,
                        fault,
                    }),
                };
                let mut fb = Framebuffer::new(W, H);
                let got = draw_with(&r, &mut fb, &bad, &attribs, &indices);
                match fault {
                    Fault::Error => assert_eq!(got, Err(KernelError::LoopBudget), "{threads}"),
                    Fault::Panic => {
                        assert!(matches!(got, Err(KernelError::Internal(_))), "{threads}")
                    }
                }
            }
            // The same renderer (its pool and kept buffers) still draws the right picture.
            let mut fb = Framebuffer::new(W, H);
            draw_with(&r, &mut fb, &good, &attribs, &indices).expect("draw");
            assert!(fb.color == reference.color, "{threads} threads");
        }
    }
}
