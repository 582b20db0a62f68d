//! Set-up reads a triangle's vertex outcodes and snapped positions first and goes to the vertex
//! data only for triangles that may cover a pixel or need clipping: the outcome must be the
//! same whichever path a triangle takes.

mod common;

use common::*;
use vitrail_kernel::IoKind;
use vitrail_raster::{Framebuffer, PrimitiveMode, RasterState, Renderer};

const HIT: [f32; 4] = [1.0 / 255.0, 0.0, 0.0, 1.0];

fn hits(w: u32, h: u32, pos: &[[f32; 4]], indices: Option<&[u32]>) -> Vec<u8> {
    let mut fb = Framebuffer::new(w, h);
    draw(
        &Renderer::new(1),
        &mut fb,
        &const_program(HIT),
        &additive(state(w, h)),
        PrimitiveMode::Triangles,
        pos,
        indices,
    );
    reds(&fb)
}

#[test]
fn a_vertex_at_w_zero_drops_its_triangle_whether_or_not_another_vertex_is_clipped() {
    let (w, h) = (16u32, 16u32);
    let origin = [0.0, 0.0, 0.0, 0.0];
    let inside = [win(0.0, 0.0, w, h), win(16.0, 0.0, w, h)];
    // Behind the near plane (z < -w) and far outside the guard band.
    let behind = [0.2, 0.3, -2.0, 1.0];
    let far_right = [1.0e6, 0.0, 0.0, 1.0];
    let full = [
        win(0.0, 0.0, w, h),
        win(16.0, 0.0, w, h),
        win(0.0, 16.0, w, h),
    ];
    let reference = hits(w, h, &full, None);
    assert!(reference.contains(&1));
    for third in [inside[1], behind, far_right] {
        let mut pos = vec![origin, inside[0], third];
        pos.extend_from_slice(&full);
        // Indexed and not: the other triangles of the draw are untouched.
        assert_eq!(hits(w, h, &pos, None), reference);
        let ix: Vec<u32> = (0..pos.len() as u32).rev().collect();
        assert_eq!(hits(w, h, &pos, Some(&ix)), reference);
    }
}

#[test]
fn flat_quads_take_the_fourth_vertex_colour_on_both_paths() {
    // Quads: each splits into two triangles whose provoking vertex (the quad's fourth) is not
    // always one of the triangle's own vertices. One quad is inside the view volume, one
    // crosses the near plane (clipped path), side by side.
    let (w, h) = (32u32, 16u32);
    let prog = program(
        &[IoKind::Position, IoKind::Location(0)],
        &[IoKind::Location(0)],
        |i| Some(i[0]),
    );
    let st = RasterState {
        flat_shading: true,
        ..state(w, h)
    };
    let c = |k: f32| [k / 8.0, 0.0, 0.0, 1.0];
    let mut attribs = Vec::new();
    for (q, z) in [(0.0, [0.0, 0.0, 0.0, 0.0]), (16.0, [0.0, 0.0, -3.0, 0.0])] {
        let corners = [(0.0, 0.0), (16.0, 0.0), (16.0, 16.0), (0.0, 16.0)];
        for (k, (x, y)) in corners.into_iter().enumerate() {
            let mut p = win(q + x, y, w, h);
            p[2] += z[k];
            attribs.push(p);
            attribs.push(c(k as f32 + 1.0 + q / 4.0));
        }
    }
    let mut fb = Framebuffer::new(w, h);
    draw(
        &Renderer::new(2),
        &mut fb,
        &prog,
        &st,
        PrimitiveMode::Quads,
        &attribs,
        None,
    );
    let want = |k: f32| (k / 8.0 * 255.0).round() as u8;
    // Left quad: every pixel has vertex 4's colour.
    for y in 0..h {
        for x in 0..16 {
            assert_eq!(fb.color_at(x, y).unwrap()[0], want(4.0), "({x}, {y})");
        }
    }
    // Right quad: vertex 4's colour wherever it is drawn (its first corner is clipped away).
    let right: Vec<u8> = (0..h)
        .flat_map(|y| (16..w).map(move |x| (x, y)))
        .map(|(x, y)| fb.color_at(x, y).unwrap()[0])
        .filter(|&r| r != 0)
        .collect();
    assert!(right.len() > 64, "{}", right.len());
    assert!(right.iter().all(|&r| r == want(8.0)), "{right:?}");
}
