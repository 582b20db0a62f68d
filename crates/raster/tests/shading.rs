//! Interpolation and per-fragment state: perspective-correct varyings against a hand formula,
//! flat shading's provoking vertex, gl_FragCoord, gl_FrontFacing and culling, two-sided
//! colours, depth test and polygon offset, alpha test / discard, user clip planes, blending.

mod common;

use common::*;
use vitrail_kernel::IoKind;
use vitrail_raster::{
    Blend, BlendFactor, CompareFunc, Face, Framebuffer, FrontFace, PrimitiveMode, Renderer,
    float_to_unorm8,
};

const W: u32 = 32;
const H: u32 = 32;

fn render(
    prog: &vitrail_kernel::ProgramKernels,
    st: &vitrail_raster::RasterState,
    mode: PrimitiveMode,
    a: &[[f32; 4]],
) -> Framebuffer {
    let mut fb = Framebuffer::new(W, H);
    draw(&Renderer::new(1), &mut fb, prog, st, mode, a, None);
    fb
}

#[test]
fn varyings_are_perspective_correct() {
    // Clip positions with w = 1, 2, 4 (window positions chosen, then scaled by w) and
    // colours red, green, blue.
    let win_pos = [(3.0f64, 2.0f64), (29.0, 6.0), (10.0, 30.0)];
    let ws = [1.0f64, 2.0, 4.0];
    let colors = [
        [1.0, 0.0, 0.0, 1.0],
        [0.0, 1.0, 0.0, 1.0],
        [0.0, 0.0, 1.0, 1.0],
    ];
    let mut attribs = Vec::new();
    for i in 0..3 {
        let p = win(win_pos[i].0 as f32, win_pos[i].1 as f32, W, H);
        let w = ws[i] as f32;
        attribs.push([p[0] * w, p[1] * w, 0.0, w]);
        attribs.push(colors[i]);
    }
    let fb = render(
        &color_program(),
        &state(W, H),
        PrimitiveMode::Triangles,
        &attribs,
    );
    let (mut checked, mut differs_from_affine) = (0, 0);
    for y in 0..H {
        for x in 0..W {
            let px = fb.color_at(x, y).unwrap();
            if px[3] == 0 {
                continue;
            }
            // GL 2.1 eq. 3.9: f = Σ (a_i / w_i) f_i / Σ (a_i / w_i), a_i screen barycentrics.
            let (cx, cy) = (x as f64 + 0.5, y as f64 + 0.5);
            let p = win_pos;
            let area = |a: (f64, f64), b: (f64, f64), c: (f64, f64)| {
                (b.0 - a.0) * (c.1 - a.1) - (c.0 - a.0) * (b.1 - a.1)
            };
            let total = area(p[0], p[1], p[2]);
            let a = [
                area((cx, cy), p[1], p[2]) / total,
                area(p[0], (cx, cy), p[2]) / total,
                area(p[0], p[1], (cx, cy)) / total,
            ];
            let q: Vec<f64> = (0..3).map(|i| a[i] / ws[i]).collect();
            let s: f64 = q.iter().sum();
            for c in 0..3 {
                let want = q[c] / s * 255.0;
                let affine = a[c] * 255.0;
                assert!(
                    (px[c] as f64 - want).abs() <= 0.51,
                    "({x}, {y}) ch {c}: {} vs {want}",
                    px[c]
                );
                if (want - affine).abs() > 3.0 {
                    differs_from_affine += 1;
                }
            }
            checked += 1;
        }
    }
    assert!(
        checked > 250 && differs_from_affine > 100,
        "{checked} {differs_from_affine}"
    );
}

fn tri_colors(n: usize) -> Vec<[f32; 4]> {
    let palette = [
        [1.0, 0.0, 0.0, 1.0],
        [0.0, 1.0, 0.0, 1.0],
        [0.0, 0.0, 1.0, 1.0],
        [1.0, 1.0, 0.0, 1.0],
        [0.0, 1.0, 1.0, 1.0],
    ];
    palette[..n].to_vec()
}

fn with_colors(pos: &[(f32, f32)], colors: &[[f32; 4]]) -> Vec<[f32; 4]> {
    pos.iter()
        .zip(colors)
        .flat_map(|(&(x, y), &c)| [win(x, y, W, H), c])
        .collect()
}

/// The set of distinct colours in the framebuffer (ignoring the cleared background).
fn distinct(fb: &Framebuffer) -> Vec<[u8; 4]> {
    let mut v: Vec<[u8; 4]> = fb.color.iter().copied().filter(|p| p[3] != 0).collect();
    v.sort();
    v.dedup();
    v
}

#[test]
fn flat_shading_uses_the_provoking_vertex() {
    let mut st = state(W, H);
    st.flat_shading = true;
    let prog = color_program();
    // Triangles: the last vertex (GL 2.1 table 2.12).
    let pos = [(1.0, 1.0), (31.0, 1.0), (1.0, 31.0)];
    let fb = render(
        &prog,
        &st,
        PrimitiveMode::Triangles,
        &with_colors(&pos, &tri_colors(3)),
    );
    assert_eq!(distinct(&fb), vec![[0, 0, 255, 255]]);
    // Quads: the last vertex of each quad, for both of its triangles.
    let pos = [(1.0, 1.0), (31.0, 1.0), (31.0, 31.0), (1.0, 31.0)];
    let fb = render(
        &prog,
        &st,
        PrimitiveMode::Quads,
        &with_colors(&pos, &tri_colors(4)),
    );
    assert_eq!(distinct(&fb), vec![[255, 255, 0, 255]]);
    // Polygon: the first vertex.
    let fb = render(
        &prog,
        &st,
        PrimitiveMode::Polygon,
        &with_colors(&pos, &tri_colors(4)),
    );
    assert_eq!(distinct(&fb), vec![[255, 0, 0, 255]]);
    // Triangle strip: vertex k + 2 for triangle k.
    let pos = [(1.0, 1.0), (1.0, 31.0), (16.0, 1.0), (16.0, 31.0)];
    let fb = render(
        &prog,
        &st,
        PrimitiveMode::TriangleStrip,
        &with_colors(&pos, &tri_colors(4)),
    );
    assert_eq!(distinct(&fb), vec![[0, 0, 255, 255], [255, 255, 0, 255]]);
    // Smooth: many colours.
    st.flat_shading = false;
    let fb = render(
        &prog,
        &st,
        PrimitiveMode::Polygon,
        &with_colors(&pos, &tri_colors(4)),
    );
    assert!(distinct(&fb).len() > 50);
}

#[test]
fn frag_coord_is_pixel_centre_depth_and_inverse_w() {
    let prog = program(&[IoKind::Position], &[IoKind::FragCoord], |i| {
        let f = i[0];
        Some([f[0] / 64.0, f[1] / 64.0, f[2], f[3]])
    });
    // Full-viewport quad at z_ndc = 0.5 (window z 0.75), all w = 2.
    let pos: Vec<[f32; 4]> = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
        .iter()
        .map(|&(x, y)| [x * 2.0, y * 2.0, 0.5 * 2.0, 2.0])
        .collect();
    let fb = render(&prog, &state(W, H), PrimitiveMode::Quads, &pos);
    for y in 0..H {
        for x in 0..W {
            let want = [
                float_to_unorm8((x as f32 + 0.5) / 64.0),
                float_to_unorm8((y as f32 + 0.5) / 64.0),
                191, // 0.75 * 255 = 191.25
                128, // 1/w = 0.5
            ];
            assert_eq!(fb.color_at(x, y).unwrap(), want, "({x}, {y})");
        }
    }
}

#[test]
fn culling_and_front_facing_for_both_windings() {
    let prog = program(&[IoKind::Position], &[IoKind::FrontFacing], |i| {
        Some([i[0][0], 0.0, 0.0, 1.0])
    });
    // Left half: counter-clockwise; right half: clockwise.
    let pos: Vec<[f32; 4]> = [
        (0.0, 0.0),
        (16.0, 0.0),
        (0.0, 32.0),
        (16.0, 0.0),
        (32.0, 32.0),
        (32.0, 0.0),
    ]
    .iter()
    .map(|&(x, y)| win(x, y, W, H))
    .collect();
    let probe = |fb: &Framebuffer| (fb.color_at(2, 2).unwrap(), fb.color_at(29, 10).unwrap());
    let drawn_front = [255, 0, 0, 255];
    let drawn_back = [0, 0, 0, 255];
    let none = [0, 0, 0, 0];
    let cases = [
        (None, FrontFace::Ccw, (drawn_front, drawn_back)),
        (None, FrontFace::Cw, (drawn_back, drawn_front)),
        (Some(Face::Back), FrontFace::Ccw, (drawn_front, none)),
        (Some(Face::Front), FrontFace::Ccw, (none, drawn_back)),
        (Some(Face::Back), FrontFace::Cw, (none, drawn_front)),
        (Some(Face::FrontAndBack), FrontFace::Ccw, (none, none)),
    ];
    for (cull, ff, want) in cases {
        let mut st = state(W, H);
        st.cull = cull;
        st.front_face = ff;
        let fb = render(&prog, &st, PrimitiveMode::Triangles, &pos);
        assert_eq!(probe(&fb), want, "cull {cull:?} front {ff:?}");
    }
}

#[test]
fn two_sided_colours_follow_facing() {
    let prog = program(
        &[IoKind::Position, IoKind::Location(0), IoKind::Location(1)],
        &[IoKind::Location(0)],
        |i| Some(i[0]),
    );
    let front = [1.0, 0.0, 0.0, 1.0];
    let back = [0.0, 0.0, 1.0, 1.0];
    // A clockwise (back-facing) triangle.
    let tri: Vec<[f32; 4]> = [(1.0, 1.0), (1.0, 31.0), (31.0, 1.0)]
        .iter()
        .flat_map(|&(x, y)| [win(x, y, W, H), front, back])
        .collect();
    let mut st = state(W, H);
    let fb = render(&prog, &st, PrimitiveMode::Triangles, &tri);
    assert_eq!(distinct(&fb), vec![[255, 0, 0, 255]]);
    st.two_side = true;
    let fb = render(&prog, &st, PrimitiveMode::Triangles, &tri);
    assert_eq!(distinct(&fb), vec![[0, 0, 255, 255]]);
}

fn full_quad(z: f32, color: [f32; 4]) -> Vec<[f32; 4]> {
    [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
        .iter()
        .flat_map(|&(x, y)| [[x, y, z, 1.0], color])
        .collect()
}

#[test]
fn depth_test_keeps_the_nearest_in_any_order() {
    let red = full_quad(0.2, [1.0, 0.0, 0.0, 1.0]);
    let green = full_quad(-0.2, [0.0, 1.0, 0.0, 1.0]);
    let mut st = state(W, H);
    st.depth_test = true;
    st.depth_func = CompareFunc::Less;
    // Early-Z (plain shader) and late-Z (a shader that may discard) must agree.
    let early = color_program();
    let late = program_with(
        &[IoKind::Position, IoKind::Location(0)],
        &[IoKind::Location(0)],
        4,
        2,
        true,
        false,
        |i| Some(i[0]),
    );
    for prog in [&early, &late] {
        for order in [[&red, &green], [&green, &red]] {
            let mut fb = Framebuffer::new(W, H);
            for a in order {
                draw(
                    &Renderer::new(1),
                    &mut fb,
                    prog,
                    &st,
                    PrimitiveMode::Quads,
                    a,
                    None,
                );
            }
            assert_eq!(distinct(&fb), vec![[0, 255, 0, 255]]);
            // z_w = 0.5 * z_ndc + 0.5 (GL 2.1 §2.11.1 with the default depth range).
            assert!(fb.depth.iter().all(|&d| d == 0.4), "{:?}", &fb.depth[..4]);
        }
    }
    // No depth writes with the mask off; the depth buffer is untouched with the test off.
    for (test, write) in [(true, false), (false, true)] {
        st.depth_test = test;
        st.depth_write = write;
        let mut fb = Framebuffer::new(W, H);
        draw(
            &Renderer::new(1),
            &mut fb,
            &early,
            &st,
            PrimitiveMode::Quads,
            &red,
            None,
        );
        assert!(fb.depth.iter().all(|&d| d == 1.0));
        assert_eq!(distinct(&fb), vec![[255, 0, 0, 255]]);
    }
}

#[test]
fn depth_range_and_polygon_offset() {
    let mut st = state(W, H);
    st.depth_test = true;
    st.depth_func = CompareFunc::Always;
    st.depth_range = (0.25, 0.75);
    let mut fb = Framebuffer::new(W, H);
    draw(
        &Renderer::new(1),
        &mut fb,
        &color_program(),
        &st,
        PrimitiveMode::Quads,
        &full_quad(0.0, [1.0; 4]),
        None,
    );
    assert!(fb.depth.iter().all(|&d| d == 0.5));
    // units: r = 2^-24 per unit; factor times the max depth slope (0 here).
    st.depth_range = (0.0, 1.0);
    st.polygon_offset = Some((3.0, 64.0));
    draw(
        &Renderer::new(1),
        &mut fb,
        &color_program(),
        &st,
        PrimitiveMode::Quads,
        &full_quad(0.0, [1.0; 4]),
        None,
    );
    assert!(
        fb.depth.iter().all(|&d| d == 0.5 + 64.0 / (1 << 24) as f32),
        "{}",
        fb.depth[0]
    );
    // A slanted quad: z_w goes from 0 to 1 across 32 pixels, slope 1/32; factor 2 adds 1/16.
    let slant: Vec<[f32; 4]> = [
        (-1.0, -1.0, -1.0),
        (1.0, -1.0, 1.0),
        (1.0, 1.0, 1.0),
        (-1.0, 1.0, -1.0),
    ]
    .iter()
    .flat_map(|&(x, y, z)| [[x, y, z, 1.0], [1.0; 4]])
    .collect();
    st.polygon_offset = Some((2.0, 0.0));
    draw(
        &Renderer::new(1),
        &mut fb,
        &color_program(),
        &st,
        PrimitiveMode::Quads,
        &slant,
        None,
    );
    let d = fb.depth_at(10, 5).unwrap();
    assert!((d - (10.5 / 32.0 + 1.0 / 16.0)).abs() < 1e-5, "{d}");
    // Depth clamps to [0, 1] after the offset.
    assert_eq!(fb.depth_at(31, 5), Some(1.0));
}

#[test]
fn alpha_test_and_discard() {
    // Alpha = x / 32 across the viewport; alpha test GREATER 0.5 keeps x >= 16.
    let ramp: Vec<[f32; 4]> = [
        (-1.0, -1.0, 0.0),
        (1.0, -1.0, 1.0),
        (1.0, 1.0, 1.0),
        (-1.0, 1.0, 0.0),
    ]
    .iter()
    .flat_map(|&(x, y, a)| [[x, y, 0.0, 1.0], [1.0, 1.0, 1.0, a]])
    .collect();
    let mut st = state(W, H);
    st.alpha_test = Some((CompareFunc::Greater, 0.5));
    let fb = render(&color_program(), &st, PrimitiveMode::Quads, &ramp);
    for x in 0..W {
        assert_eq!(fb.color_at(x, 3).unwrap()[0] == 255, x >= 16, "x = {x}");
    }
    // A discarding shader: keep pixels whose red input > 0.5 (same split).
    let prog = program_with(
        &[IoKind::Position, IoKind::Location(0)],
        &[IoKind::Location(0)],
        4,
        1,
        true,
        false,
        |i| (i[0][3] > 0.5).then_some([0.0, 1.0, 0.0, 1.0]),
    );
    let fb = render(&prog, &state(W, H), PrimitiveMode::Quads, &ramp);
    for x in 0..W {
        assert_eq!(fb.color_at(x, 3).unwrap()[1] == 255, x >= 16, "x = {x}");
    }
}

#[test]
fn frag_depth_replaces_interpolated_depth() {
    // The mock writes gl_FragDepth = its input 0's z component (a varying = 0.9 here).
    let prog = program_with(
        &[IoKind::Position, IoKind::Location(0)],
        &[IoKind::Location(0)],
        4,
        2,
        false,
        true,
        |i| Some(i[0]),
    );
    let mut st = state(W, H);
    st.depth_test = true;
    let fb = render(
        &prog,
        &st,
        PrimitiveMode::Quads,
        &full_quad(-0.5, [1.0, 1.0, 0.9, 1.0]),
    );
    assert!(fb.depth.iter().all(|&d| d == 0.9), "{}", fb.depth[0]);
}

#[test]
fn user_clip_plane_against_clip_vertex() {
    // gl_ClipVertex (location 5) = (window x - 12, 0, 0, 1); plane (1, 0, 0, 0) keeps x >= 12.
    let prog = program(&[IoKind::Position, IoKind::Location(5)], &[], |_| {
        Some([1.0; 4])
    });
    let mut a = Vec::new();
    for &(x, y) in &[(0.0f32, 0.0f32), (32.0, 0.0), (32.0, 32.0), (0.0, 32.0)] {
        a.push(win(x, y, W, H));
        a.push([x - 12.0, 0.0, 0.0, 1.0]);
    }
    let mut legacy = *legacy();
    legacy.clip_plane[2] = [1.0, 0.0, 0.0, 0.0];
    let mut st = state(W, H);
    st.clip_planes = 1 << 2;
    let mut fb = Framebuffer::new(W, H);
    let call = vitrail_raster::DrawCall {
        mode: PrimitiveMode::Quads,
        attribs: &a,
        vertex_count: 4,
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
    for x in 0..W {
        // The clip edge x_w = 12 passes through no pixel centre.
        assert_eq!(fb.color_at(x, 7).unwrap()[0] == 255, x >= 12, "x = {x}");
    }
}

#[test]
fn blending_through_the_pipeline() {
    let mut st = state(W, H);
    st.blend = Some(Blend {
        src_rgb: BlendFactor::ConstantAlpha,
        dst_rgb: BlendFactor::OneMinusConstantAlpha,
        src_alpha: BlendFactor::Zero,
        dst_alpha: BlendFactor::One,
        color: [0.0, 0.0, 0.0, 0.25],
        ..Blend::default()
    });
    let mut fb = Framebuffer::new(W, H);
    fb.clear_color([0.0, 0.0, 1.0, 0.5], [true; 4], None);
    draw(
        &Renderer::new(1),
        &mut fb,
        &color_program(),
        &st,
        PrimitiveMode::Quads,
        &full_quad(0.0, [1.0, 0.0, 0.0, 1.0]),
        None,
    );
    // r: 0.25 * 255 = 63.75 → 64; b: 0.75 * 255 = 191.25 → 191; a: dst 128 kept.
    assert_eq!(distinct(&fb), vec![[64, 0, 191, 128]]);
    // Colour mask: only green may change.
    st.blend = None;
    st.color_mask = [false, true, false, false];
    draw(
        &Renderer::new(1),
        &mut fb,
        &color_program(),
        &st,
        PrimitiveMode::Quads,
        &full_quad(0.0, [1.0, 1.0, 1.0, 1.0]),
        None,
    );
    assert_eq!(distinct(&fb), vec![[64, 255, 191, 128]]);
}

#[test]
fn vertex_colours_are_clamped_before_interpolation() {
    // GL 2.1 §2.14.6: colours 2.0 and -1.0 clamp to 1 and 0 at the vertices, so the whole
    // triangle is exactly (255, 0, ...) instead of an interpolated overshoot.
    let pos = [(1.0, 1.0), (31.0, 1.0), (1.0, 31.0)];
    let colors = [
        [2.0, -1.0, 0.0, 1.0],
        [1.0, -5.0, 0.0, 1.0],
        [9.0, 0.0, 0.0, 1.0],
    ];
    let fb = render(
        &color_program(),
        &state(W, H),
        PrimitiveMode::Triangles,
        &with_colors(&pos, &colors),
    );
    assert_eq!(distinct(&fb), vec![[255, 0, 0, 255]]);
}
