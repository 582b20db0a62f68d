//! Indexed `GL_TRIANGLES` draws are set up four triangles at a time (their first tests in
//! vector lanes); every other draw one triangle at a time. The same triangles must give the
//! same pixels either way: tiny and big ones, zero-area ones, ones crossing the view volume's
//! planes or behind the eye, both windings, culled or not, filled or drawn as lines, and
//! indices that are out of range.

mod common;

use common::*;
use vitrail_raster::{
    Face, Framebuffer, FrontFace, PolygonMode, PrimitiveMode, RasterState, Rect, Renderer,
};

/// Red counts the fragments per pixel (additive), so a pixel covered twice or missed shows.
fn render(
    st: &RasterState,
    attribs: &[[f32; 4]],
    indices: Option<&[u32]>,
) -> (Vec<[u8; 4]>, Vec<u32>) {
    let (w, h) = (st.viewport.w, st.viewport.h);
    let mut fb = Framebuffer::new(w, h);
    let r = Renderer::new(2);
    draw(
        &r,
        &mut fb,
        &color_program(),
        st,
        PrimitiveMode::Triangles,
        attribs,
        indices,
    );

    (
        fb.color.clone(),
        fb.depth.iter().map(|d| d.to_bits()).collect(),
    )
}

/// A vertex (position, colour) near window point (x, y) of a `w` x `h` viewport.
fn vertex(rng: &mut Lcg, x: f32, y: f32, w: u32, h: u32) -> [[f32; 4]; 2] {
    let mut p = win(x, y, w, h);
    let wc = rng.range(0.5, 2.0);
    p = [p[0] * wc, p[1] * wc, rng.range(-0.9, 0.9) * wc, wc];
    let c = [1.0 / 255.0, rng.next_f32(), rng.next_f32(), 1.0];
    [p, c]
}

/// Triangles of every kind, as a non-indexed list (three vertices each, two slots per vertex).
fn triangles(seed: u64, w: u32, h: u32, n: usize) -> Vec<[f32; 4]> {
    let mut rng = Lcg(seed);
    let mut out = Vec::new();
    for k in 0..n {
        let (cx, cy) = (
            rng.range(-4.0, w as f32 + 4.0),
            rng.range(-4.0, h as f32 + 4.0),
        );
        // Sizes from a fraction of a pixel (most of a dense mesh) to beyond the 2^15
        // sub-pixel span the lanes handle exactly, and some snapped to half pixels.
        let size = match k % 7 {
            0..=2 => rng.range(0.1, 1.5),
            3 => rng.range(1.0, 6.0),
            4 => rng.range(6.0, 40.0),
            5 => rng.range(100.0, 300.0),
            _ => 0.5,
        };
        let mut v: Vec<[[f32; 4]; 2]> = (0..3)
            .map(|_| {
                let (mut x, mut y) = (cx + rng.range(-size, size), cy + rng.range(-size, size));
                if k % 7 == 6 {
                    (x, y) = ((x * 2.0).round() / 2.0, (y * 2.0).round() / 2.0);
                }
                vertex(&mut rng, x, y, w, h)
            })
            .collect();
        match k % 11 {
            // Zero area: a repeated vertex.
            0 => v[2] = v[0],
            // Behind the eye or crossing the near plane: clipped.
            1 => v[1][0] = [v[1][0][0], v[1][0][1], -3.0, 1.0],
            // Far outside the guard band.
            2 => v[2][0] = [4.0e5, v[2][0][1], 0.0, 1.0],
            _ => {}
        }
        for [p, c] in v {
            out.push(p);
            out.push(c);
        }
    }
    out
}

#[test]
fn indexed_triangle_lists_are_set_up_like_every_other_draw() {
    let (w, h) = (61u32, 47u32);
    // 4k + 1 .. 4k + 3 triangles too: the groups of four and the rest.
    for (seed, n) in [(1u64, 1200usize), (2, 401), (3, 402), (4, 403)] {
        let list = triangles(seed, w, h, n);
        let verts = list.len() / 2;
        let states = {
            let base = additive(RasterState {
                viewport: Rect::new(0, 0, w, h),
                ..RasterState::default()
            });
            let mut v = vec![base.clone()];
            for (cull, ff) in [
                (Some(Face::Back), FrontFace::Ccw),
                (Some(Face::Front), FrontFace::Ccw),
                (Some(Face::Back), FrontFace::Cw),
                (Some(Face::FrontAndBack), FrontFace::Ccw),
            ] {
                v.push(RasterState {
                    cull,
                    front_face: ff,
                    ..base.clone()
                });
            }
            v.push(RasterState {
                polygon_mode: (PolygonMode::Line, PolygonMode::Fill),
                ..base.clone()
            });
            v.push(RasterState {
                scissor: Some(Rect::new(7, 5, 30, 22)),
                ..base.clone()
            });
            v
        };
        for st in &states {
            let want = render(st, &list, None);
            let culls_all = st.cull == Some(Face::FrontAndBack);
            assert_eq!(
                want.0.iter().any(|p| p[0] > 0),
                !culls_all,
                "seed {seed}: {st:?}"
            );
            // The identity index list, and a shuffled copy of the vertices with indices
            // pointing back at them.
            let ix: Vec<u32> = (0..verts as u32).collect();
            assert!(
                render(st, &list, Some(&ix)) == want,
                "seed {seed}, identity indices, {st:?}"
            );
            let perm: Vec<usize> = (0..verts).map(|i| (i * 7919) % verts).collect();
            if !verts.is_multiple_of(7919) {
                let mut shuffled = vec![[0.0; 4]; list.len()];
                let mut ix = vec![0u32; verts];
                for (i, &p) in perm.iter().enumerate() {
                    shuffled[2 * p] = list[2 * i];
                    shuffled[2 * p + 1] = list[2 * i + 1];
                    ix[i] = p as u32;
                }
                assert!(
                    render(st, &shuffled, Some(&ix)) == want,
                    "seed {seed}, shuffled, {st:?}"
                );
            }
        }
        // Out-of-range indices drop their triangle only.
        let st = &states[0];
        let mut ix: Vec<u32> = (0..verts as u32).collect();
        let mut kept = list.clone();
        for t in (0..verts / 3).step_by(5) {
            ix[3 * t + t % 3] = verts as u32 + t as u32;
            for k in 0..3 {
                // A zero-area triangle draws nothing.
                kept[2 * (3 * t + k)] = kept[2 * (3 * t)];
            }
        }
        assert!(
            render(st, &list, Some(&ix)) == render(st, &kept, None),
            "seed {seed}, bad indices"
        );
    }
}
