//! Big draws go through the pipelined passes (pass k rasterized while pass k + 1 is set up) on
//! the renderer's persistent pool: the result must not depend on the thread count, the pass
//! size, the tile size, or on the buffers a renderer keeps from earlier draws.

mod common;

use common::*;
use vitrail_kernel::IoKind;
use vitrail_raster::{
    Blend, BlendFactor, CompareFunc, DrawStats, Framebuffer, PrimitiveMode, RasterState, Renderer,
};

const W: u32 = 181;
const H: u32 = 143;

/// A strip-like indexed mesh of small triangles all over the frame (some crossing the near
/// plane, some NaN), blended so any reordering shows.
fn mesh(seed: u64, n_verts: usize) -> (Vec<[f32; 4]>, Vec<u32>) {
    let mut rng = Lcg(seed);
    let mut attribs = Vec::with_capacity(n_verts * 2);
    // A random walk keeps neighbouring vertices close (small triangles, as in a dense mesh).
    let (mut px, mut py) = (0.0f32, 0.0f32);
    for i in 0..n_verts {
        px = (px + rng.range(-0.12, 0.12)).clamp(-1.05, 1.05);
        py = (py + rng.range(-0.12, 0.12)).clamp(-1.05, 1.05);
        let w = rng.range(0.6, 2.0);
        let z = if i % 97 == 0 {
            -1.5
        } else {
            rng.range(-0.9, 0.9)
        };
        let x = if i % 1013 == 0 { f32::NAN } else { px };
        attribs.push([x * w, py * w, z * w, w]);
        attribs.push([rng.next_f32(), rng.next_f32(), rng.next_f32(), 0.6]);
    }
    let mut indices = Vec::new();
    for k in 0..n_verts - 2 {
        // Neighbouring vertices, plus some out-of-range indices (those triangles are skipped).
        let far = if k % 501 == 0 { n_verts as u32 + 7 } else { 0 };
        indices.extend([k as u32, k as u32 + 1 + far, k as u32 + 2]);
        // Keep triangles small: reuse the previous vertex's neighbourhood.
        if k % 3 == 0 {
            indices.extend([k as u32 + 2, k as u32 + 1, k as u32]);
        }
    }
    (attribs, indices)
}

fn render(r: &Renderer, frames: usize) -> (Framebuffer, DrawStats) {
    let prog = program_with(
        &[IoKind::Position, IoKind::Location(0)],
        &[IoKind::Location(0), IoKind::FragCoord],
        4,
        2,
        false,
        false,
        |i| {
            Some([
                i[0][0],
                i[0][1],
                (i[0][2] + i[1][0] / 300.0).fract(),
                i[0][3],
            ])
        },
    );
    let st = RasterState {
        depth_test: true,
        depth_func: CompareFunc::LessEqual,
        blend: Some(Blend {
            src_rgb: BlendFactor::SrcAlpha,
            dst_rgb: BlendFactor::OneMinusSrcAlpha,
            src_alpha: BlendFactor::One,
            dst_alpha: BlendFactor::OneMinusSrcAlpha,
            ..Blend::default()
        }),
        ..state(W, H)
    };
    let st2 = RasterState {
        depth_write: false,
        depth_func: CompareFunc::Always,
        ..st.clone()
    };
    let mut fb = Framebuffer::new(W, H);
    let mut total = DrawStats::default();
    for f in 0..frames {
        fb.clear_color([0.1, 0.2, 0.3, 1.0], [true; 4], None);
        fb.clear_depth(1.0, None);
        // Differently sized draws one after the other reuse (and must not be confused by) the
        // renderer's buffers.
        let (big, big_ix) = mesh(7 + f as u64 % 2, 6000);
        let (small, small_ix) = mesh(11, 40);
        total += draw(
            r,
            &mut fb,
            &prog,
            &st,
            PrimitiveMode::Triangles,
            &big,
            Some(&big_ix),
        );
        total += draw(
            r,
            &mut fb,
            &prog,
            &st2,
            PrimitiveMode::Triangles,
            &small,
            Some(&small_ix),
        );
        total += draw(
            r,
            &mut fb,
            &prog,
            &st2,
            PrimitiveMode::TriangleStrip,
            &big[..4000],
            None,
        );
    }
    (fb, total)
}

#[test]
fn identical_for_any_threads_pass_size_and_tile_size() {
    let (reference, ref_stats) = render(&Renderer::new(1), 2);
    assert!(ref_stats.primitives_out > 10_000, "{ref_stats:?}");
    let mut colors = reference.color.clone();
    colors.sort();
    colors.dedup();
    assert!(colors.len() > 1000, "{}", colors.len());
    for (threads, pass, tile) in [
        (1, 97, 64),
        (2, 1 << 15, 64),
        (2, 300, 64),
        (2, 5000, 16),
        (3, 1, 32),
        (3, 4099, 64),
        (4, 2048, 8),
        (5, 777, 128),
    ] {
        let r = Renderer::new(threads)
            .with_tile_size(tile)
            .with_pass_size(pass);
        let (fb, stats) = render(&r, 2);
        assert_eq!(
            stats, ref_stats,
            "{threads} threads, pass {pass}, tile {tile}"
        );
        assert!(
            fb == reference,
            "{threads} threads, pass {pass}, tile {tile}: image differs"
        );
    }
}

#[test]
fn clones_share_the_pool_and_draw_concurrently() {
    let r = Renderer::new(2).with_pass_size(1000);
    let (reference, _) = render(&Renderer::new(1), 1);
    let clones: Vec<Renderer> = (0..3).map(|_| r.clone()).collect();
    std::thread::scope(|s| {
        let hs: Vec<_> = clones.iter().map(|c| s.spawn(|| render(c, 1).0)).collect();
        for h in hs {
            assert!(h.join().unwrap() == reference);
        }
    });
    assert_eq!(r.threads(), 2);
    drop(clones);
    assert!(render(&r, 1).0 == reference);
}
