//! Packed batches: a fragment kernel that reads no other lane of its quad
//! (`FragmentKernel::needs_quads` false) may get covered fragments side by side instead of whole
//! quads. The images must be the same bits, and on a mesh of pixel-sized triangles the kernel
//! must be called fewer times.

mod common;

use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use common::*;
use vitrail_kernel::{FragmentKernel, IoKind, KernelEnv, KernelError, ProgramKernels, StageIo};
use vitrail_raster::{
    Blend, BlendFactor, CompareFunc, Framebuffer, PrimitiveMode, RasterState, Renderer,
};

/// Delegates to a kernel, counts its calls, and says whether it needs quads.
struct Counted {
    inner: Arc<dyn FragmentKernel>,
    needs_quads: bool,
    calls: AtomicUsize,
}

impl FragmentKernel for Counted {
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
        self.calls.fetch_add(1, Ordering::Relaxed);
        self.inner.run(env, inputs, outputs, live)
    }
}

/// `base` with its fragment kernel counted, needing quads unless `packable`.
fn counted(base: &ProgramKernels, packable: bool) -> (ProgramKernels, Arc<Counted>) {
    let fs = Arc::new(Counted {
        inner: base.fragment.clone(),
        needs_quads: !packable,
        calls: AtomicUsize::new(0),
    });
    let prog = ProgramKernels {
        vertex: base.vertex.clone(),
        fragment: fs.clone(),
    };
    (prog, fs)
}

const W: u32 = 96;
const H: u32 = 80;

/// Triangles about a pixel big (most quads one quarter covered), some bigger, lines and points.
fn scene() -> (Vec<[f32; 4]>, Vec<[f32; 4]>) {
    let mut rng = Lcg(0xfac3);
    let mut tris = Vec::new();
    for i in 0..6000 {
        let size = if i % 300 == 0 { 0.5 } else { 0.03 };
        let (cx, cy) = (rng.range(-1.0, 1.0), rng.range(-1.0, 1.0));
        for _ in 0..3 {
            let w = rng.range(0.8, 2.0);
            let p = [
                (cx + rng.range(-size, size)) * w,
                (cy + rng.range(-size, size)) * w,
                rng.range(-0.9, 0.9) * w,
                w,
            ];
            tris.push(p);
            tris.push([
                rng.next_f32(),
                rng.next_f32(),
                rng.next_f32(),
                rng.range(0.3, 1.0),
            ]);
        }
    }
    let mut others = Vec::new();
    for _ in 0..120 {
        let p = [
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(-0.5, 0.5),
            1.0,
        ];
        others.push(p);
        others.push([rng.next_f32(), rng.next_f32(), rng.next_f32(), 1.0]);
    }
    (tris, others)
}

/// The frame and the fragment kernel's call count.
fn render(
    threads: usize,
    tile: u32,
    quads: usize,
    packable: bool,
    discard: bool,
) -> (Framebuffer, usize) {
    let base = program_with(
        &[IoKind::Position, IoKind::Location(0)],
        &[IoKind::Location(0), IoKind::FragCoord, IoKind::FrontFacing],
        4,
        quads,
        discard,
        false,
        move |i| {
            if discard && i[0][1] < 0.2 {
                return None;
            }
            Some([
                i[0][0],
                (i[0][1] + i[1][0] / 97.0 + i[1][1] / 89.0).fract(),
                (i[1][2] + i[1][3] * 0.25 + i[2][0] * 0.5).fract(),
                i[0][3],
            ])
        },
    );
    let (prog, fs) = counted(&base, packable);
    let (tris, others) = scene();
    let r = Renderer::new(threads).with_tile_size(tile);
    let st = RasterState {
        depth_test: true,
        depth_func: CompareFunc::Less,
        point_size: 3.0,
        line_width: 2.0,
        ..state(W, H)
    };
    let mut fb = Framebuffer::new(W, H);
    fb.clear_color([0.0, 0.0, 0.0, 1.0], [true; 4], None);
    draw(
        &r,
        &mut fb,
        &prog,
        &st,
        PrimitiveMode::Triangles,
        &tris,
        None,
    );
    // Blended over the first pass, without depth writes: order-dependent, not the plain path.
    let blended = RasterState {
        depth_write: false,
        depth_func: CompareFunc::LessEqual,
        blend: Some(Blend {
            src_rgb: BlendFactor::SrcAlpha,
            dst_rgb: BlendFactor::OneMinusSrcAlpha,
            src_alpha: BlendFactor::One,
            dst_alpha: BlendFactor::OneMinusSrcAlpha,
            ..Blend::default()
        }),
        ..st.clone()
    };
    draw(
        &r,
        &mut fb,
        &prog,
        &blended,
        PrimitiveMode::Triangles,
        &tris[..3000],
        None,
    );
    draw(&r, &mut fb, &prog, &st, PrimitiveMode::Lines, &others, None);
    draw(
        &r,
        &mut fb,
        &prog,
        &st,
        PrimitiveMode::Points,
        &others,
        None,
    );
    (fb, fs.calls.load(Ordering::Relaxed))
}

#[test]
fn packed_batches_give_the_same_bits_in_fewer_calls() {
    for discard in [false, true] {
        let (reference, _) = render(1, 64, 4, false, discard);
        let mut colors = reference.color.clone();
        colors.sort();
        colors.dedup();
        assert!(
            colors.len() > 500,
            "a trivial frame: {} colours",
            colors.len()
        );
        for (threads, tile, quads) in [(1, 16, 4), (2, 64, 4), (2, 16, 2), (3, 32, 1), (1, 64, 8)] {
            let (fb, calls) = render(threads, tile, quads, true, discard);
            assert!(
                fb == reference,
                "packed, {threads} threads, tile {tile}, {quads} quads, discard {discard}: \
                 the frame differs"
            );
            if (threads, tile, quads) == (1, 16, 4) {
                let (_, quad_calls) = render(1, 16, 4, false, discard);
                assert!(
                    calls * 4 < quad_calls * 3,
                    "packing did not happen: {calls} calls against {quad_calls} for quads"
                );
            }
        }
    }
}

/// Layers of big triangles drawn back to front (each passes the depth test where it lies over
/// the previous ones), then a few in front of everything and some behind: with a packable
/// kernel and plain fragment operations, hidden-surface removal shades each pixel's last
/// passing fragment only. Same bits as shading every passing fragment, as many fragments
/// written, far fewer shaded.
#[test]
fn hidden_surface_removal_shades_only_the_visible_fragments() {
    let mut rng = Lcg(0x51de);
    let mut tris = Vec::new();
    for layer in 0..40 {
        let z = 0.9 - layer as f32 * 0.04;
        for _ in 0..3 {
            let w = rng.range(0.7, 1.6);
            tris.push([rng.range(-1.6, 1.6) * w, rng.range(-1.6, 1.6) * w, z * w, w]);
            tris.push([
                rng.next_f32(),
                rng.next_f32(),
                rng.next_f32(),
                rng.range(0.3, 1.0),
            ]);
        }
    }
    let render = |threads: usize, tile: u32, packable: bool| {
        let base = program_with(
            &[IoKind::Position, IoKind::Location(0)],
            &[IoKind::Location(0), IoKind::FragCoord],
            4,
            4,
            false,
            false,
            |i| Some([i[0][0], i[0][1], (i[0][2] + i[1][2]).fract(), i[0][3]]),
        );
        let (prog, _) = counted(&base, packable);
        let st = RasterState {
            depth_test: true,
            depth_func: CompareFunc::Less,
            ..state(W, H)
        };
        let mut fb = Framebuffer::new(W, H);
        fb.clear_color([0.0, 0.0, 0.0, 1.0], [true; 4], None);
        let r = Renderer::new(threads).with_tile_size(tile);
        let s = draw(
            &r,
            &mut fb,
            &prog,
            &st,
            PrimitiveMode::Triangles,
            &tris,
            None,
        );
        (fb, s)
    };
    let (reference, all) = render(1, 32, false);
    let covered = reference
        .color
        .iter()
        .filter(|p| p[..3] != [0, 0, 0])
        .count() as u64;
    assert!(
        all.fragments_shaded > 5 * covered,
        "too little overdraw: {} fragments shaded for {covered} pixels",
        all.fragments_shaded
    );
    for (threads, tile) in [(1, 32), (2, 16), (3, 64)] {
        let (fb, s) = render(threads, tile, true);
        assert!(
            fb == reference,
            "{threads} threads, tile {tile}: the frame differs"
        );
        assert_eq!(s.fragments_written, all.fragments_written);
        // Each pixel's winner once (removal stays on with this much overdraw).
        assert!(
            s.fragments_shaded * 3 < all.fragments_shaded,
            "{threads} threads, tile {tile}: {} fragments shaded against {}",
            s.fragments_shaded,
            all.fragments_shaded
        );
    }
}
