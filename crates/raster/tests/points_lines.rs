//! Point (GL 2.1 §3.3) and line (§3.4) rasterization: exact pixel sets, gl_PointCoord,
//! varying interpolation along lines, polygon mode.

mod common;

use common::*;
use vitrail_kernel::IoKind;
use vitrail_raster::{Framebuffer, PolygonMode, PrimitiveMode, Renderer, float_to_unorm8};

const W: u32 = 16;
const H: u32 = 16;
const HIT: [f32; 4] = [1.0 / 255.0, 0.0, 0.0, 0.0];

fn hits(st: &vitrail_raster::RasterState, mode: PrimitiveMode, pts: &[(f32, f32)]) -> Framebuffer {
    let pos: Vec<_> = pts.iter().map(|&(x, y)| win(x, y, W, H)).collect();
    let mut fb = Framebuffer::new(W, H);
    draw(
        &Renderer::new(1),
        &mut fb,
        &const_program(HIT),
        &additive(st.clone()),
        mode,
        &pos,
        None,
    );
    fb
}

fn covered(fb: &Framebuffer) -> Vec<(u32, u32)> {
    let mut v = Vec::new();
    for y in 0..fb.height {
        for x in 0..fb.width {
            let r = fb.color_at(x, y).unwrap()[0];
            assert!(r <= 1, "({x}, {y}) hit {r} times\n{}", picture(fb));
            if r == 1 {
                v.push((x, y));
            }
        }
    }
    v
}

fn square(x0: u32, y0: u32, n: u32) -> Vec<(u32, u32)> {
    (y0..y0 + n)
        .flat_map(|y| (x0..x0 + n).map(move |x| (x, y)))
        .collect()
}

#[test]
fn points_cover_the_gl_square() {
    let mut st = state(W, H);
    assert_eq!(
        covered(&hits(&st, PrimitiveMode::Points, &[(2.3, 4.7)])),
        vec![(2, 4)]
    );
    // Odd size 3: centred on the pixel holding the vertex.
    st.point_size = 3.0;
    assert_eq!(
        covered(&hits(&st, PrimitiveMode::Points, &[(5.9, 5.1)])),
        square(4, 4, 3)
    );
    // Even size 2: centred on the nearest pixel corner (5, 5) → pixels 4..=5.
    st.point_size = 2.0;
    assert_eq!(
        covered(&hits(&st, PrimitiveMode::Points, &[(5.2, 4.8)])),
        square(4, 4, 2)
    );
    // Sizes round to the nearest integer: 3.6 → 4, centred on corner (8, 8).
    st.point_size = 3.6;
    assert_eq!(
        covered(&hits(&st, PrimitiveMode::Points, &[(8.4, 7.6)])),
        square(6, 6, 4)
    );
    // A point whose centre is outside the view volume is clipped whole (GL 2.1 §2.12); one
    // inside near the edge keeps its pixels that are inside the framebuffer.
    st.point_size = 4.0;
    assert_eq!(
        covered(&hits(&st, PrimitiveMode::Points, &[(-0.5, 8.0)])),
        vec![]
    );
    // Size 4 at (0.5, 1.0): pixels -1..=2 on both axes, of which 0..=2 exist.
    assert_eq!(
        covered(&hits(&st, PrimitiveMode::Points, &[(0.5, 1.0)])),
        square(0, 0, 3)
    );
}

#[test]
fn program_point_size_and_point_coord() {
    let prog = program(
        &[IoKind::Position, IoKind::PointSize],
        &[IoKind::PointCoord],
        |i| Some([i[0][0], i[0][1], 0.0, 1.0]),
    );
    let a = [win(8.0, 8.0, W, H), [4.0, 0.0, 0.0, 0.0]];
    let mut st = state(W, H);
    st.program_point_size = true;
    let mut fb = Framebuffer::new(W, H);
    draw(
        &Renderer::new(1),
        &mut fb,
        &prog,
        &st,
        PrimitiveMode::Points,
        &a,
        None,
    );
    for y in 0..H {
        for x in 0..W {
            let px = fb.color_at(x, y).unwrap();
            if !(6..10).contains(&x) || !(6..10).contains(&y) {
                assert_eq!(px, [0; 4], "({x}, {y})");
                continue;
            }
            // s = 1/2 + (x + 1/2 - 8) / 4, t = 1/2 - (y + 1/2 - 8) / 4.
            let s = 0.5 + (x as f32 + 0.5 - 8.0) / 4.0;
            let t = 0.5 - (y as f32 + 0.5 - 8.0) / 4.0;
            assert_eq!(
                px,
                [float_to_unorm8(s), float_to_unorm8(t), 0, 255],
                "({x}, {y})"
            );
        }
    }
    // Without PROGRAM_POINT_SIZE the state's size (1) wins.
    st.program_point_size = false;
    let mut fb = Framebuffer::new(W, H);
    draw(
        &Renderer::new(1),
        &mut fb,
        &prog,
        &st,
        PrimitiveMode::Points,
        &a,
        None,
    );
    assert_eq!(fb.color.iter().filter(|p| p[3] != 0).count(), 1);
}

#[test]
fn lines_leave_out_their_last_pixel() {
    let st = state(W, H);
    let row = |y: u32, xs: std::ops::Range<u32>| xs.map(|x| (x, y)).collect::<Vec<_>>();
    assert_eq!(
        covered(&hits(&st, PrimitiveMode::Lines, &[(0.5, 2.5), (6.5, 2.5)])),
        row(2, 0..6)
    );
    // Backwards: the first endpoint's pixel is in, the last one's out.
    assert_eq!(
        covered(&hits(&st, PrimitiveMode::Lines, &[(6.5, 2.5), (0.5, 2.5)])),
        row(2, 1..7)
    );
    // Diagonal (x-major on the tie |dx| = |dy|).
    assert_eq!(
        covered(&hits(&st, PrimitiveMode::Lines, &[(0.5, 0.5), (5.5, 5.5)])),
        (0..5).map(|k| (k, k)).collect::<Vec<_>>()
    );
    // Y-major: x = floor(2.5 + (y + 0.5 - 0.5) / 6) for rows 0..=5.
    assert_eq!(
        covered(&hits(&st, PrimitiveMode::Lines, &[(2.5, 0.5), (3.5, 6.5)])),
        vec![(2, 0), (2, 1), (2, 2), (3, 3), (3, 4), (3, 5)]
    );
}

#[test]
fn line_loop_hits_each_pixel_once() {
    let st = state(W, H);
    let pts = [(2.5, 2.5), (12.5, 2.5), (12.5, 10.5), (2.5, 10.5)];
    let c = covered(&hits(&st, PrimitiveMode::LineLoop, &pts));
    // The perimeter of the 10 x 8 rectangle of pixel centres, each corner once.
    assert_eq!(c.len(), 2 * (10 + 8));
    let strip = covered(&hits(&st, PrimitiveMode::LineStrip, &pts));
    assert_eq!(strip.len(), 10 + 8 + 10);
}

#[test]
fn wide_lines_cover_width_pixels_per_column() {
    let mut st = state(W, H);
    st.line_width = 3.0;
    let c = covered(&hits(&st, PrimitiveMode::Lines, &[(0.5, 2.5), (6.5, 2.5)]));
    let want: Vec<_> = (1..4).flat_map(|y| (0..6).map(move |x| (x, y))).collect();
    assert_eq!(c, want);
    // Width 2 on a vertical line at x = 8.0: columns 7 and 8.
    st.line_width = 2.0;
    let c = covered(&hits(&st, PrimitiveMode::Lines, &[(8.0, 1.5), (8.0, 4.5)]));
    assert_eq!(c, vec![(7, 1), (8, 1), (7, 2), (8, 2), (7, 3), (8, 3)]);
}

#[test]
fn line_varyings_interpolate_along_the_line() {
    // Length 13: x * 255 / 13 is never a rounding tie.
    let a = [
        win(0.5, 3.5, W, H),
        [0.0, 0.0, 0.0, 1.0],
        win(13.5, 3.5, W, H),
        [1.0, 0.0, 0.0, 1.0],
    ];
    let mut fb = Framebuffer::new(W, H);
    draw(
        &Renderer::new(1),
        &mut fb,
        &color_program(),
        &state(W, H),
        PrimitiveMode::Lines,
        &a,
        None,
    );
    for x in 0..13 {
        // t = (x + 0.5 - 0.5) / 13 (w = 1, so no perspective weighting).
        assert_eq!(
            fb.color_at(x, 3).unwrap()[0],
            float_to_unorm8(x as f32 / 13.0),
            "x = {x}"
        );
    }
    assert_eq!(fb.color_at(13, 3).unwrap(), [0; 4]);
}

#[test]
fn polygon_mode_line_and_point_draw_boundaries_only() {
    let mut st = state(W, H);
    // A quad drawn as lines: its 4 boundary edges, not the split diagonal.
    st.polygon_mode = (PolygonMode::Line, PolygonMode::Line);
    let quad = [(2.5, 2.5), (12.5, 2.5), (12.5, 10.5), (2.5, 10.5)];
    assert_eq!(
        covered(&hits(&st, PrimitiveMode::Quads, &quad)).len(),
        2 * (10 + 8)
    );
    st.polygon_mode = (PolygonMode::Point, PolygonMode::Point);
    assert_eq!(
        covered(&hits(&st, PrimitiveMode::Quads, &quad)),
        vec![(2, 2), (12, 2), (2, 10), (12, 10)]
    );
    // Back faces filled, front faces as points: the quad is counter-clockwise (front).
    st.polygon_mode = (PolygonMode::Point, PolygonMode::Fill);
    assert_eq!(covered(&hits(&st, PrimitiveMode::Quads, &quad)).len(), 4);
}

#[test]
fn lines_and_points_are_clipped_in_clip_space() {
    // A line from z = -3 to z = 1 (w = 1) across the viewport: the part with z < -1 (the first
    // half of the way, window x < 8) is clipped by the near plane.
    let mut a = win(0.0, 5.5, W, H);
    a[2] = -3.0;
    let mut b = win(16.0, 5.5, W, H);
    b[2] = 1.0;
    let mut fb = Framebuffer::new(W, H);
    let st = additive(state(W, H));
    draw(
        &Renderer::new(1),
        &mut fb,
        &const_program(HIT),
        &st,
        PrimitiveMode::Lines,
        &[a, b],
        None,
    );
    let c = covered(&fb);
    // Clipped start at x = 8.0: columns with centres in [8, 16).
    assert_eq!(c, (8..16).map(|x| (x, 5)).collect::<Vec<_>>());

    // User clip plane on points: keep clip-vertex x >= 0.
    let prog = program(&[IoKind::Position, IoKind::Location(5)], &[], |_| {
        Some([HIT[0], 0.0, 0.0, 0.0])
    });
    let pts = [
        win(3.5, 3.5, W, H),
        [-1.0, 0.0, 0.0, 1.0],
        win(9.5, 3.5, W, H),
        [1.0, 0.0, 0.0, 1.0],
    ];
    let mut legacy = *legacy();
    legacy.clip_plane[0] = [1.0, 0.0, 0.0, 0.0];
    let st = vitrail_raster::RasterState {
        clip_planes: 1,
        ..additive(state(W, H))
    };
    let mut fb = Framebuffer::new(W, H);
    let call = vitrail_raster::DrawCall {
        mode: PrimitiveMode::Points,
        attribs: &pts,
        vertex_count: 2,
        indices: None,
        index_range: None,
        kernels: &prog,
        env: vitrail_kernel::KernelEnv {
            legacy: &legacy,
            ..env()
        },
        state: &st,
    };
    Renderer::new(1).draw(&mut fb, &call).unwrap();
    assert_eq!(covered(&fb), vec![(9, 3)]);
}
