//! Exact coverage: shared edges, the tie rule, clipping, degenerate/huge/NaN triangles.
//! Additive blending of 1/255 per fragment turns the red channel into a hit counter.

mod common;

use common::*;
use vitrail_raster::{Framebuffer, PrimitiveMode, Renderer};

const HIT: [f32; 4] = [1.0 / 255.0, 0.0, 0.0, 0.0];

fn count_hits(
    w: u32,
    h: u32,
    mode: PrimitiveMode,
    pos: &[[f32; 4]],
    indices: Option<&[u32]>,
) -> Framebuffer {
    let mut fb = Framebuffer::new(w, h);
    let st = additive(state(w, h));
    draw(
        &Renderer::new(1),
        &mut fb,
        &const_program(HIT),
        &st,
        mode,
        pos,
        indices,
    );
    fb
}

#[test]
fn jittered_grid_hits_every_pixel_exactly_once() {
    // A 9x7 grid of vertices with sub-pixel jitter, outer ring pushed outside the viewport,
    // two triangles per cell with alternating diagonals.
    let (w, h) = (61u32, 47u32);
    let (nx, ny) = (9usize, 7usize);
    let mut rng = Lcg(7);
    let mut pos = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            let border = i == 0 || j == 0 || i == nx - 1 || j == ny - 1;
            let jx = if border { 0.0 } else { rng.range(-2.3, 2.3) };
            let jy = if border { 0.0 } else { rng.range(-2.3, 2.3) };
            let x = -3.0 + (w as f32 + 6.0) * i as f32 / (nx - 1) as f32 + jx;
            let y = -3.0 + (h as f32 + 6.0) * j as f32 / (ny - 1) as f32 + jy;
            pos.push(win(x, y, w, h));
        }
    }
    let mut ix = Vec::new();
    for j in 0..ny - 1 {
        for i in 0..nx - 1 {
            let a = (j * nx + i) as u32;
            let (b, c, d) = (a + 1, a + nx as u32, a + nx as u32 + 1);
            if (i + j) % 2 == 0 {
                ix.extend_from_slice(&[a, b, d, a, d, c]);
            } else {
                ix.extend_from_slice(&[a, b, c, b, d, c]);
            }
        }
    }
    let fb = count_hits(w, h, PrimitiveMode::Triangles, &pos, Some(&ix));
    assert!(reds(&fb).iter().all(|&r| r == 1), "{}", picture(&fb));
}

#[test]
fn tiny_triangles_without_a_pixel_centre_are_dropped_in_setup() {
    let (w, h) = (16u32, 16u32);
    let pos = [
        // Its bounding box holds the centre (10.5, 10.5), the triangle does not: at y = 10.5
        // it spans x in (10.6, 10.725).
        win(10.2, 10.0, w, h),
        win(10.45, 10.0, w, h),
        win(11.0, 11.0, w, h),
        // Same box, but it spans x in (10.25, 10.6) at y = 10.5: exactly that pixel.
        win(10.2, 10.0, w, h),
        win(10.9, 10.0, w, h),
        win(10.3, 11.0, w, h),
    ];
    let mut fb = Framebuffer::new(w, h);
    let s = draw(
        &Renderer::new(1),
        &mut fb,
        &const_program(HIT),
        &additive(state(w, h)),
        PrimitiveMode::Triangles,
        &pos,
        None,
    );
    assert_eq!((s.primitives_in, s.primitives_out), (2, 1));
    assert_eq!((s.fragments_shaded, s.fragments_written), (1, 1));
    let hits = reds(&fb);
    assert_eq!(hits[10 * w as usize + 10], 1, "{}", picture(&fb));
    assert_eq!(hits.iter().map(|&r| r as u32).sum::<u32>(), 1);
}

#[test]
fn many_small_triangles_over_several_passes_hit_every_pixel_once() {
    // 1.5 x 1.25 pixel cells over 240 x 150 pixels: 38,400 triangles, more than one setup pass
    // (32,768 primitives), with edges at all sorts of sub-pixel offsets.
    let (w, h) = (240u32, 150u32);
    let (nx, ny) = (160usize, 120usize);
    let mut pos = Vec::new();
    for j in 0..=ny {
        for i in 0..=nx {
            pos.push(win(i as f32 * 1.5, j as f32 * 1.25, w, h));
        }
    }
    let mut ix = Vec::new();
    for j in 0..ny as u32 {
        for i in 0..nx as u32 {
            let a = j * (nx as u32 + 1) + i;
            let c = a + nx as u32 + 1;
            ix.extend_from_slice(&[a, a + 1, c + 1, a, c + 1, c]);
        }
    }
    let mut fb = Framebuffer::new(w, h);
    let st = additive(state(w, h));
    let s = draw(
        &Renderer::new(2).with_tile_size(32),
        &mut fb,
        &const_program(HIT),
        &st,
        PrimitiveMode::Triangles,
        &pos,
        Some(&ix),
    );
    // 7,200 of the 0.94-pixel triangles contain no pixel centre: setup drops them.
    assert_eq!((s.primitives_in, s.primitives_out), (38_400, 31_200));
    assert_eq!(s.fragments_written, (w * h) as u64);
    assert!(reds(&fb).iter().all(|&r| r == 1), "{}", picture(&fb));
}

#[test]
fn fan_through_pixel_centres_hits_every_pixel_exactly_once() {
    // Centre on a pixel centre and spokes through pixel centres and corners: many exact ties.
    let (w, h) = (40u32, 40u32);
    let mut pos = vec![win(20.5, 20.5, w, h)];
    let n = 36;
    for k in 0..=n {
        let a = k as f32 / n as f32 * std::f32::consts::TAU;
        // Radius 40 leaves the viewport; snap to a half-pixel grid for ties.
        let (x, y) = ((20.5 + 40.0 * a.cos()) * 2.0, (20.5 + 40.0 * a.sin()) * 2.0);
        pos.push(win(x.round() / 2.0, y.round() / 2.0, w, h));
    }
    let fb = count_hits(w, h, PrimitiveMode::TriangleFan, &pos, None);
    assert!(reds(&fb).iter().all(|&r| r == 1), "{}", picture(&fb));
}

#[test]
fn tie_rule_left_and_bottom_edges_are_inside() {
    // A rectangle whose edges run exactly through pixel centres: x = 2.5 and 5.5, y = 1.5 and
    // 4.5. Left (x = 2.5) and bottom (y = 1.5) edges own their centres, right and top do not:
    // pixels x 2..=4, y 1..=3. Both windings and both diagonals must give the same set.
    let (w, h) = (8u32, 8u32);
    let (x0, x1, y0, y1) = (2.5, 5.5, 1.5, 4.5);
    let quads = [
        [(x0, y0), (x1, y0), (x1, y1), (x0, y1)],
        [(x0, y0), (x0, y1), (x1, y1), (x1, y0)],
        [(x1, y0), (x1, y1), (x0, y1), (x0, y0)],
    ];
    for q in quads {
        let pos: Vec<_> = q.iter().map(|&(x, y)| win(x, y, w, h)).collect();
        let fb = count_hits(w, h, PrimitiveMode::Quads, &pos, None);
        for y in 0..h {
            for x in 0..w {
                let want = u8::from((2..=4).contains(&x) && (1..=3).contains(&y));
                assert_eq!(
                    fb.color_at(x, y).unwrap()[0],
                    want,
                    "pixel ({x}, {y}) of {q:?}\n{}",
                    picture(&fb)
                );
            }
        }
    }
}

#[test]
fn tie_rule_on_a_single_triangle_vertex_and_diagonal() {
    // Right triangle (1.5, 1.5), (5.5, 1.5), (1.5, 5.5): bottom and left edges through centres
    // are inside; the hypotenuse x + y = 7 passes through centres (x + 0.5) + (y + 0.5) = 7,
    // i.e. x + y = 6: it is a right/top edge, so those are outside. Covered: x >= 1, y >= 1,
    // x + y <= 5.
    let (w, h) = (8u32, 8u32);
    let pos = [
        win(1.5, 1.5, w, h),
        win(5.5, 1.5, w, h),
        win(1.5, 5.5, w, h),
    ];
    let fb = count_hits(w, h, PrimitiveMode::Triangles, &pos, None);
    for y in 0..h {
        for x in 0..w {
            let want = u8::from(x >= 1 && y >= 1 && x + y <= 5);
            assert_eq!(
                fb.color_at(x, y).unwrap()[0],
                want,
                "pixel ({x}, {y})\n{}",
                picture(&fb)
            );
        }
    }
}

/// Whether the centre of pixel (x, y) is strictly inside the 2D triangle (f64 reference).
fn inside_f64(t: [(f64, f64); 3], px: f64, py: f64) -> Option<bool> {
    let e = |a: (f64, f64), b: (f64, f64)| (b.0 - a.0) * (py - a.1) - (b.1 - a.1) * (px - a.0);
    let s = [e(t[0], t[1]), e(t[1], t[2]), e(t[2], t[0])];
    let twice = (t[1].0 - t[0].0) * (t[2].1 - t[0].1) - (t[2].0 - t[0].0) * (t[1].1 - t[0].1);
    let s = s.map(|v| v * twice.signum());
    // Within a hair of an edge the answer depends on rounding: no opinion.
    let len = |a: (f64, f64), b: (f64, f64)| ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
    let d = [
        s[0] / len(t[0], t[1]),
        s[1] / len(t[1], t[2]),
        s[2] / len(t[2], t[0]),
    ];
    if d.iter().any(|v| v.abs() < 0.02) {
        return None;
    }
    Some(d.iter().all(|&v| v > 0.0))
}

#[test]
fn near_plane_clipping_keeps_exactly_the_part_in_front() {
    // Orthographic (w = 1) triangle with one vertex at z = -3: the part with z < -1 is clipped.
    // z is linear in screen space here, so the expected set is "inside and z >= -1".
    let (w, h) = (48u32, 48u32);
    let tri = [(4.3, 3.1, 0.0), (44.7, 9.2, 0.0), (20.2, 45.5, -3.0)];
    let pos: Vec<_> = tri
        .iter()
        .map(|&(x, y, z)| {
            let mut p = win(x, y, w, h);
            p[2] = z;
            p
        })
        .collect();
    let fb = count_hits(w, h, PrimitiveMode::Triangles, &pos, None);
    let t2 = tri.map(|(x, y, _)| (x as f64, y as f64));
    let (mut covered, mut clipped_away) = (0, 0);
    for y in 0..h {
        for x in 0..w {
            let (px, py) = (x as f64 + 0.5, y as f64 + 0.5);
            // Barycentric z at the pixel centre.
            let d = (t2[1].0 - t2[0].0) * (t2[2].1 - t2[0].1)
                - (t2[2].0 - t2[0].0) * (t2[1].1 - t2[0].1);
            let b2 =
                ((t2[1].0 - t2[0].0) * (py - t2[0].1) - (t2[1].1 - t2[0].1) * (px - t2[0].0)) / d;
            let z = -3.0 * b2;
            let got = fb.color_at(x, y).unwrap()[0];
            assert!(got <= 1, "double hit at ({x}, {y})");
            if let Some(inside) = inside_f64(t2, px, py) {
                if (z + 1.0).abs() < 0.02 {
                    continue;
                }
                let want = inside && z >= -1.0;
                assert_eq!(got == 1, want, "pixel ({x}, {y}) z = {z}\n{}", picture(&fb));
                covered += usize::from(want);
                clipped_away += usize::from(inside && !want);
            }
        }
    }
    assert!(
        covered > 100 && clipped_away > 100,
        "{covered} {clipped_away}"
    );
}

/// Homogeneous reference (no clipping): the pixel centre at NDC (X, Y) sees the point of the
/// clip-space triangle with `x = X w`, `y = Y w`; it is covered if that point has barycentrics
/// >= 0, w > 0 and -w <= z <= w. `None` within a margin of any boundary.
fn covered_homogeneous(v: [[f64; 4]; 3], ndc: (f64, f64)) -> Option<bool> {
    let row = |i: usize| [v[i][0] - ndc.0 * v[i][3], v[i][1] - ndc.1 * v[i][3]];
    let (r0, r1, r2) = (row(0), row(1), row(2));
    // Solve b0 r0 + b1 r1 + b2 r2 = 0 (2 equations), b0 + b1 + b2 = 1, by Cramer's rule.
    let m = [
        [r0[0], r1[0], r2[0]],
        [r0[1], r1[1], r2[1]],
        [1.0, 1.0, 1.0],
    ];
    let det3 = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det3(m);
    if d.abs() < 1e-12 {
        return None;
    }
    let b: [f64; 3] = std::array::from_fn(|k| {
        let mut mk = m;
        for (r, rhs) in mk.iter_mut().zip([0.0, 0.0, 1.0]) {
            r[k] = rhs;
        }
        det3(mk) / d
    });
    let p: [f64; 4] = std::array::from_fn(|c| b[0] * v[0][c] + b[1] * v[1][c] + b[2] * v[2][c]);
    let margins = [b[0], b[1], b[2], p[3], p[2] + p[3], p[3] - p[2]];
    if margins.iter().any(|m| m.abs() < 2e-3) {
        return None;
    }
    Some(margins.iter().all(|&m| m > 0.0))
}

#[test]
fn triangles_through_the_eye_plane_render_their_visible_part() {
    // Perspective: a vertex behind the eye (w < 0) and one beyond the far plane. GL clips to
    // -w <= z <= w; compare with the homogeneous reference pixel by pixel.
    let (w, h) = (32u32, 32u32);
    let cases = [
        [
            [-0.8, -0.8, 0.0, 1.0],
            [0.8, -0.8, 0.0, 1.0],
            [0.0, 0.5, -2.0, -1.0],
        ],
        [
            [-1.5, -0.5, 0.5, 2.0],
            [0.7, -0.9, -0.2, 0.5],
            [0.3, 2.0, 4.0, 1.5],
        ],
        [
            [-3.0, -3.0, -5.0, 0.5],
            [3.0, -1.0, 0.0, 2.0],
            [0.0, 3.0, 1.0, 3.0],
        ],
    ];
    for tri in cases {
        let mut fb = Framebuffer::new(w, h);
        let st = additive(state(w, h));
        draw(
            &Renderer::new(1),
            &mut fb,
            &const_program(HIT),
            &st,
            PrimitiveMode::Triangles,
            &tri,
            None,
        );
        let v = tri.map(|p| p.map(|c| c as f64));
        let mut n = [0, 0];
        for y in 0..h {
            for x in 0..w {
                let ndc = ((x as f64 + 0.5) / 16.0 - 1.0, (y as f64 + 0.5) / 16.0 - 1.0);
                let got = fb.color_at(x, y).unwrap()[0];
                assert!(got <= 1);
                if let Some(want) = covered_homogeneous(v, ndc) {
                    assert_eq!(
                        got == 1,
                        want,
                        "{tri:?}: pixel ({x}, {y})\n{}",
                        picture(&fb)
                    );
                    n[usize::from(want)] += 1;
                }
            }
        }
        assert!(n[0] > 20 && n[1] > 20, "{tri:?}: {n:?}");
    }
}

#[test]
fn degenerate_triangles_draw_nothing() {
    let (w, h) = (16u32, 16u32);
    let pos = [
        // zero area: collinear
        win(1.0, 1.0, w, h),
        win(8.0, 8.0, w, h),
        win(15.0, 15.0, w, h),
        // repeated vertices
        win(3.5, 3.5, w, h),
        win(3.5, 3.5, w, h),
        win(12.0, 2.0, w, h),
        // all three equal
        win(5.5, 5.5, w, h),
        win(5.5, 5.5, w, h),
        win(5.5, 5.5, w, h),
    ];
    let fb = count_hits(w, h, PrimitiveMode::Triangles, &pos, None);
    assert!(reds(&fb).iter().all(|&r| r == 0), "{}", picture(&fb));
}

#[test]
fn huge_triangles_cover_exactly() {
    let (w, h) = (32u32, 32u32);
    // Covers the whole viewport with coordinates 1e6 times outside: every pixel once.
    let pos = [
        [-1e6, -1e6, 0.0, 1.0],
        [1e6, -1e6, 0.0, 1.0],
        [0.0, 1e6, 0.0, 1.0],
    ];
    let fb = count_hits(w, h, PrimitiveMode::Triangles, &pos, None);
    assert!(reds(&fb).iter().all(|&r| r == 1), "{}", picture(&fb));

    // A huge triangle with one edge crossing the viewport diagonally: compare with an f64
    // half-plane test away from the edge. Vertices far outside go through the guard band.
    let a = (-1e6f64, -1e6f64 + 3.0);
    let b = (1e6f64, 1e6f64 + 3.0);
    let c = (-1e6f64, 1e6f64);
    let to_clip = |p: (f64, f64)| {
        [
            (p.0 / 16.0 - 1.0) as f32,
            (p.1 / 16.0 - 1.0) as f32,
            0.0,
            1.0,
        ]
    };
    let pos = [to_clip(a), to_clip(b), to_clip(c)];
    let fb = count_hits(w, h, PrimitiveMode::Triangles, &pos, None);
    let (mut n_in, mut n_out) = (0, 0);
    for y in 0..h {
        for x in 0..w {
            let (px, py) = (x as f64 + 0.5, y as f64 + 0.5);
            // Above the line y = x + 3 (window coordinates) is inside.
            let d = (py - px - 3.0) / 2f64.sqrt();
            if d.abs() < 0.05 {
                continue;
            }
            let got = fb.color_at(x, y).unwrap()[0];
            assert_eq!(got, u8::from(d > 0.0), "pixel ({x}, {y})\n{}", picture(&fb));
            if d > 0.0 { n_in += 1 } else { n_out += 1 }
        }
    }
    assert!(n_in > 300 && n_out > 300);
}

#[test]
fn nan_and_inf_vertices_drop_only_their_triangle() {
    let (w, h) = (16u32, 16u32);
    let good = [
        win(0.0, 0.0, w, h),
        win(16.0, 0.0, w, h),
        win(0.0, 16.0, w, h),
    ];
    let mut pos = vec![
        [f32::NAN, 0.0, 0.0, 1.0],
        win(16.0, 0.0, w, h),
        win(16.0, 16.0, w, h),
        [0.0, 0.0, 0.0, f32::INFINITY],
        win(16.0, 0.0, w, h),
        win(16.0, 16.0, w, h),
        [f32::NEG_INFINITY, 1.0, 0.0, 1.0],
        [0.0, f32::NAN, f32::NAN, f32::NAN],
        win(16.0, 16.0, w, h),
        [0.0, 0.0, 0.0, 0.0],
        win(16.0, 0.0, w, h),
        win(16.0, 16.0, w, h),
    ];
    pos.extend_from_slice(&good);
    let fb = count_hits(w, h, PrimitiveMode::Triangles, &pos, None);
    // Only the last (lower-left half) triangle is drawn: x + y < 15 strictly, ties on the
    // hypotenuse (top/right edge) excluded.
    for y in 0..h {
        for x in 0..w {
            assert_eq!(
                fb.color_at(x, y).unwrap()[0],
                u8::from(x + y < 15),
                "({x}, {y})\n{}",
                picture(&fb)
            );
        }
    }
    // NaN points and lines are dropped too.
    let fb = count_hits(w, h, PrimitiveMode::Lines, &pos[..4], None);
    assert!(reds(&fb).iter().all(|&r| r == 0));
    let fb = count_hits(w, h, PrimitiveMode::Points, &pos[..1], None);
    assert!(reds(&fb).iter().all(|&r| r == 0));
}

#[test]
fn out_of_range_indices_skip_primitives() {
    let (w, h) = (8u32, 8u32);
    let pos = [
        win(0.0, 0.0, w, h),
        win(8.0, 0.0, w, h),
        win(0.0, 8.0, w, h),
    ];
    let fb = count_hits(
        w,
        h,
        PrimitiveMode::Triangles,
        &pos,
        Some(&[0, 1, 7, 0, 1, 2, u32::MAX, 0, 1]),
    );
    assert_eq!(reds(&fb).iter().filter(|&&r| r == 1).count(), 28);
}

#[test]
fn scissor_and_viewport_bound_triangles() {
    let (w, h) = (16u32, 16u32);
    let mut st = additive(state(w, h));
    st.viewport = vitrail_raster::Rect::new(2, 3, 8, 8);
    st.scissor = Some(vitrail_raster::Rect::new(0, 0, 6, 100));
    // A huge triangle: clipped to the viewport (2..10, 3..11) and the scissor (x < 6).
    let pos = [
        [-50.0, -50.0, 0.0, 1.0],
        [50.0, -50.0, 0.0, 1.0],
        [0.0, 50.0, 0.0, 1.0],
    ];
    let mut fb = Framebuffer::new(w, h);
    draw(
        &Renderer::new(1),
        &mut fb,
        &const_program(HIT),
        &st,
        PrimitiveMode::Triangles,
        &pos,
        None,
    );
    for y in 0..h {
        for x in 0..w {
            let want = u8::from((2..6).contains(&x) && (3..11).contains(&y));
            assert_eq!(
                fb.color_at(x, y).unwrap()[0],
                want,
                "({x}, {y})\n{}",
                picture(&fb)
            );
        }
    }
}

#[test]
fn extreme_coordinates_never_panic() {
    // Every mode, with positions drawn from extreme and special values, through user clip
    // planes and polygon offset: whatever is drawn, nothing may panic or write out of bounds.
    let specials = [
        0.0,
        -0.0,
        1.0,
        -1.0,
        0.5,
        1e-38,
        -1e-38,
        1e38,
        -1e38,
        3e9,
        -3e9,
        f32::MAX,
        f32::MIN,
        f32::INFINITY,
        f32::NEG_INFINITY,
        f32::NAN,
    ];
    let mut rng = Lcg(3);
    let mut pos = Vec::new();
    for _ in 0..3000 {
        let mut p = [0.0f32; 4];
        for c in &mut p {
            *c = if rng.next_f32() < 0.5 {
                specials[(rng.next_f32() * specials.len() as f32) as usize % specials.len()]
            } else {
                rng.range(-2.0, 2.0)
            };
        }
        pos.push(p);
    }
    let (w, h) = (33u32, 17u32);
    let modes = [
        PrimitiveMode::Points,
        PrimitiveMode::Lines,
        PrimitiveMode::LineLoop,
        PrimitiveMode::Triangles,
        PrimitiveMode::TriangleStrip,
        PrimitiveMode::Quads,
        PrimitiveMode::Polygon,
    ];
    let mut drawn = 0;
    for mode in modes {
        for variant in 0..3 {
            let mut st = additive(state(w, h));
            match variant {
                0 => {
                    st.polygon_offset = Some((1.0, 1.0));
                    st.line_width = 3.0;
                    st.point_size = 2.0;
                }
                1 => {
                    st.polygon_offset = Some((1e30, -1e30));
                    st.point_size = 1e9;
                    st.line_width = f32::NAN;
                    st.viewport = vitrail_raster::Rect::new(-5, -3, 4000, 3);
                }
                _ => {
                    st.viewport = vitrail_raster::Rect::new(i32::MIN / 2, -7, u32::MAX, u32::MAX);
                    st.depth_range = (f32::NAN, 7.0);
                    st.cull = Some(vitrail_raster::Face::Back);
                }
            }
            let mut fb = Framebuffer::new(w, h);
            let s = draw(
                &Renderer::new(2).with_tile_size(8),
                &mut fb,
                &const_program(HIT),
                &st,
                mode,
                &pos,
                None,
            );
            assert!(fb.depth.iter().all(|d| (0.0..=1.0).contains(d)));
            drawn += s.fragments_written;
        }
    }
    assert!(drawn > 1000, "{drawn}");
}
