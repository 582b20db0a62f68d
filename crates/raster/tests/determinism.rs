//! The same frame rendered with 1, 2 and 4 threads, several tile sizes and fragment batch
//! widths must be byte-identical (colour and depth).

mod common;

use common::*;
use vitrail_kernel::IoKind;
use vitrail_raster::{
    Blend, BlendFactor, CompareFunc, Framebuffer, PrimitiveMode, RasterState, Renderer,
};

const W: u32 = 203;
const H: u32 = 157;

/// Many random overlapping triangles (some crossing the near plane, some far outside), plus
/// lines and points, with alpha blending and a depth test.
type Attribs = Vec<[f32; 4]>;

fn scene() -> (Attribs, Attribs, Attribs) {
    let mut rng = Lcg(0x5eed);
    let vertex = |rng: &mut Lcg, spread: f32| {
        let w = rng.range(0.5, 3.0);
        let pos = [
            rng.range(-spread, spread) * w,
            rng.range(-spread, spread) * w,
            rng.range(-1.3, 1.1) * w,
            w,
        ];
        let color = [
            rng.next_f32(),
            rng.next_f32(),
            rng.next_f32(),
            rng.range(0.2, 0.9),
        ];
        [pos, color]
    };
    let mut tris = Vec::new();
    for i in 0..600 {
        let spread = if i % 50 == 0 { 40.0 } else { 1.2 };
        let c = [rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)];
        for _ in 0..3 {
            let [mut p, col] = vertex(&mut rng, spread);
            // Keep most triangles small-to-medium around a centre.
            if spread < 2.0 {
                p[0] = (c[0] + p[0] / p[3] * 0.4) * p[3];
                p[1] = (c[1] + p[1] / p[3] * 0.4) * p[3];
            }
            tris.push(p);
            tris.push(col);
        }
    }
    let mut lines = Vec::new();
    for _ in 0..200 {
        lines.extend(vertex(&mut rng, 1.3));
    }
    let mut points = Vec::new();
    for _ in 0..200 {
        points.extend(vertex(&mut rng, 1.1));
    }
    (tris, lines, points)
}

fn render(r: &Renderer, fs_quads: usize, vs_lanes: usize) -> Framebuffer {
    render_with(r, fs_quads, vs_lanes, false)
}

/// `discard`: the shader may discard (drops fragments whose green input is < 0.1), which
/// also moves the depth test after shading.
fn render_with(r: &Renderer, fs_quads: usize, vs_lanes: usize, discard: bool) -> Framebuffer {
    let (tris, lines, points) = scene();
    let prog = program_with(
        &[IoKind::Position, IoKind::Location(0)],
        &[IoKind::Location(0), IoKind::FragCoord],
        vs_lanes,
        fs_quads,
        discard,
        false,
        move |i| {
            if discard && i[0][1] < 0.1 {
                return None;
            }
            Some([
                i[0][0],
                i[0][1],
                (i[0][2] + i[1][0] / 400.0).fract(),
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
        line_width: 2.0,
        point_size: 3.0,
        ..state(W, H)
    };
    let mut fb = Framebuffer::new(W, H);
    fb.clear_color([0.1, 0.2, 0.3, 1.0], [true; 4], None);
    let s1 = draw(
        r,
        &mut fb,
        &prog,
        &st,
        PrimitiveMode::Triangles,
        &tris,
        None,
    );
    // The same triangles again without depth writes, over themselves (order-dependent blend).
    let st2 = RasterState {
        depth_write: false,
        depth_func: CompareFunc::Always,
        ..st.clone()
    };
    draw(
        r,
        &mut fb,
        &prog,
        &st2,
        PrimitiveMode::TriangleStrip,
        &tris[..600],
        None,
    );
    draw(r, &mut fb, &prog, &st, PrimitiveMode::Lines, &lines, None);
    draw(r, &mut fb, &prog, &st, PrimitiveMode::Points, &points, None);
    assert!(s1.fragments_written > 10_000, "{s1:?}");
    fb
}

#[test]
fn identical_for_any_threads_tile_size_and_batch_width() {
    let reference = render(&Renderer::new(1).with_tile_size(64), 2, 4);
    let configs = [
        (2, 64, 2, 4),
        (4, 64, 2, 4),
        (1, 16, 2, 4),
        (2, 16, 1, 8),
        (4, 16, 4, 1),
        (3, 128, 8, 16),
    ];
    for (threads, tile, quads, lanes) in configs {
        let fb = render(&Renderer::new(threads).with_tile_size(tile), quads, lanes);
        let diff = fb
            .color
            .iter()
            .zip(&reference.color)
            .filter(|(a, b)| a != b)
            .count();
        assert_eq!(
            diff, 0,
            "{threads} threads, tile {tile}, {quads} quads, {lanes} lanes: {diff} pixels differ"
        );
        assert!(
            fb.depth
                .iter()
                .zip(&reference.depth)
                .all(|(a, b)| a.to_bits() == b.to_bits()),
            "depth differs with {threads} threads, tile {tile}"
        );
    }
    // The discard / late depth test path, across the same configurations.
    let reference_discard = render_with(&Renderer::new(1), 2, 4, true);
    assert!(
        reference_discard.color != reference.color,
        "discard changed nothing"
    );
    for (threads, tile, quads, lanes) in configs {
        let fb = render_with(
            &Renderer::new(threads).with_tile_size(tile),
            quads,
            lanes,
            true,
        );
        assert!(
            fb == reference_discard,
            "discard: {threads} threads, tile {tile}, {quads} quads"
        );
    }
    // The frame is not trivial: many distinct colours.
    let mut colors = reference.color.clone();
    colors.sort();
    colors.dedup();
    assert!(colors.len() > 1000, "{}", colors.len());
}

#[test]
fn identical_with_parallel_setup_of_a_large_mesh() {
    // 40,000 small triangles (more than one 32k-primitive pass, several setup threads), some
    // crossing the near plane, blended so any reordering would show.
    let mut rng = Lcg(99);
    let mut attribs = Vec::new();
    for _ in 0..40_000 {
        let c = [rng.range(-1.1, 1.1), rng.range(-1.1, 1.1)];
        let z = rng.range(-1.2, 1.0);
        for _ in 0..3 {
            let w = rng.range(0.8, 1.5);
            attribs.push([
                (c[0] + rng.range(-0.03, 0.03)) * w,
                (c[1] + rng.range(-0.03, 0.03)) * w,
                (z + rng.range(-0.3, 0.3)) * w,
                w,
            ]);
            attribs.push([rng.next_f32(), rng.next_f32(), rng.next_f32(), 0.5]);
        }
    }
    let prog = program(
        &[IoKind::Position, IoKind::Location(0)],
        &[IoKind::Location(0)],
        |i| Some(i[0]),
    );
    let st = RasterState {
        blend: Some(Blend {
            src_rgb: BlendFactor::SrcAlpha,
            dst_rgb: BlendFactor::OneMinusSrcAlpha,
            ..Blend::default()
        }),
        ..state(W, H)
    };
    let render = |threads: usize, tile: u32| {
        let mut fb = Framebuffer::new(W, H);
        let s = draw(
            &Renderer::new(threads).with_tile_size(tile),
            &mut fb,
            &prog,
            &st,
            PrimitiveMode::Triangles,
            &attribs,
            None,
        );
        (fb, s)
    };
    let (reference, s1) = render(1, 64);
    // Setup shares are cut from the 40,000 assembled triangles; those covering no pixel
    // centre (about a third of these small ones) are dropped there.
    assert!(
        s1.primitives_in == 40_000 && s1.primitives_out > 20_000 && s1.fragments_written > 50_000,
        "{s1:?}"
    );
    for (threads, tile) in [(2, 64), (4, 32), (3, 16)] {
        let (fb, s) = render(threads, tile);
        assert_eq!(s, s1, "{threads} threads");
        assert!(
            fb.color == reference.color,
            "{threads} threads, tile {tile}: colours differ"
        );
    }
}
