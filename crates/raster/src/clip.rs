//! Homogeneous clipping (GL 2.1 §2.12, §2.15.2) in clip space, before the perspective divide.
//!
//! Planes: near `z >= -w`, far `z <= w`, user planes `dot(p_eye, gl_ClipVertex) >= 0`, and a
//! guard band `|x|, |y| <= G w` instead of the exact `±w` sides: inside the band the fixed-point
//! setup stays in range and the rasterizer's viewport scissor does the exact side clipping,
//! so only huge triangles pay for polygon clipping. A vertex is a slice of VS output slots;
//! every slot is interpolated linearly, which is what GL 2.1 §2.14.8 asks of clipped varyings.

/// Largest window-space extent (in pixels, around the viewport) the guard band allows. With 8
/// sub-pixel bits, 2^14 px keeps fixed-point coordinates within 2^22 and edge products in i64.
const GUARD_BAND_PX: f32 = 8192.0;

use wide::{CmpGe, f32x4};

/// A clip plane: `dot(coef, vertex[slot]) >= 0` is inside.
#[derive(Clone, Copy, Debug)]
struct Plane {
    slot: usize,
    coef: [f32; 4],
}

/// Most vertices a triangle can have after clipping by `n` planes is `3 + n`.
pub(crate) const MAX_PLANES: usize = 6 + vitrail_kernel::state::MAX_CLIP_PLANES;

pub(crate) struct Clipper {
    planes: Vec<Plane>,
    /// The first planes, the exact view volume for points (GL 2.1 §2.12: points are clipped
    /// by position only): near, far, then the 4 guard planes replaced by exact ones.
    point_planes: Vec<Plane>,
    n_out: usize,
    pos: usize,
    /// The guard band factor `G` of the four side planes.
    guard: f32,
    buf_a: Vec<[f32; 4]>,
    buf_b: Vec<[f32; 4]>,
}

#[inline]
fn dot(a: [f32; 4], b: [f32; 4]) -> f32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]
}

impl Clipper {
    /// `pos`: the VS slot of `gl_Position`; `clip_vertex`: the slot of `gl_ClipVertex`, if the
    /// VS writes it; `user`: enabled user planes with their eye-space equations.
    pub(crate) fn new(
        n_out: usize,
        pos: usize,
        clip_vertex: Option<usize>,
        user: impl Iterator<Item = [f32; 4]>,
        viewport_px: (u32, u32),
    ) -> Self {
        let extent = viewport_px.0.max(viewport_px.1).max(1) as f32;
        let g = (GUARD_BAND_PX / extent).max(1.0);
        let p = |coef| Plane { slot: pos, coef };
        let mut planes = vec![
            p([0.0, 0.0, 1.0, 1.0]),
            p([0.0, 0.0, -1.0, 1.0]),
            p([-1.0, 0.0, 0.0, g]),
            p([1.0, 0.0, 0.0, g]),
            p([0.0, -1.0, 0.0, g]),
            p([0.0, 1.0, 0.0, g]),
        ];
        let mut point_planes = vec![
            p([0.0, 0.0, 1.0, 1.0]),
            p([0.0, 0.0, -1.0, 1.0]),
            p([-1.0, 0.0, 0.0, 1.0]),
            p([1.0, 0.0, 0.0, 1.0]),
            p([0.0, -1.0, 0.0, 1.0]),
            p([0.0, 1.0, 0.0, 1.0]),
        ];
        if let Some(cv) = clip_vertex {
            for coef in user {
                planes.push(Plane { slot: cv, coef });
                point_planes.push(Plane { slot: cv, coef });
            }
        }
        Clipper {
            planes,
            point_planes,
            n_out,
            pos,
            guard: g,
            buf_a: Vec::new(),
            buf_b: Vec::new(),
        }
    }

    /// Whether every component of the vertex's position is finite (NaN/inf vertices drop their
    /// primitive: GL leaves them undefined, and the fixed-point setup needs finite input).
    #[inline]
    pub(crate) fn finite(&self, v: &[[f32; 4]]) -> bool {
        v[self.pos].iter().all(|c| c.is_finite())
    }

    /// Bit i set: the vertex is outside plane i (the reference for [`Self::outcode_finite`]).
    #[cfg(test)]
    pub(crate) fn outcode(&self, v: &[[f32; 4]]) -> u32 {
        let mut code = 0;
        for (i, p) in self.planes.iter().enumerate() {
            // A NaN distance (from a NaN clip vertex) is outside too.
            let d = dot(p.coef, v[p.slot]);
            if d.is_nan() || d < 0.0 {
                code |= 1 << i;
            }
        }
        code
    }

    /// [`Self::outcode`] of a vertex whose position is finite, with the six view-volume planes
    /// written out (the same sums as `dot`: the zero terms only add signed zeros, which cannot
    /// change a sign test).
    #[inline]
    pub(crate) fn outcode_finite(&self, v: &[[f32; 4]]) -> u32 {
        let [x, y, z, w] = v[self.pos];
        let gw = self.guard * w;
        let d = [z + w, w - z, gw - x, x + gw, gw - y, y + gw];
        let mut code = 0;
        for (i, d) in d.into_iter().enumerate() {
            if d.is_nan() || d < 0.0 {
                code |= 1 << i;
            }
        }
        for (i, p) in self.planes.iter().enumerate().skip(d.len()) {
            let d = dot(p.coef, v[p.slot]);
            if d.is_nan() || d < 0.0 {
                code |= 1 << i;
            }
        }
        code
    }

    /// [`Self::outcode_finite`] of four vertices whose position components are the lanes of
    /// `x`, `y`, `z`, `w` (all finite), when no user plane is enabled ([`Self::view_only`]):
    /// the same six sums, lane by lane, and the same `NaN or < 0` test as `!(d >= 0)`.
    #[inline(always)]
    pub(crate) fn outcodes4(&self, x: f32x4, y: f32x4, z: f32x4, w: f32x4) -> [u32; 4] {
        debug_assert!(self.view_only());
        let gw = f32x4::splat(self.guard) * w;
        let d = [z + w, w - z, gw - x, x + gw, gw - y, y + gw];
        let zero = f32x4::ZERO;
        let mut code = [0u32; 4];
        for (i, d) in d.into_iter().enumerate() {
            let out = !d.cmp_ge(zero).move_mask() as u32;
            for (l, c) in code.iter_mut().enumerate() {
                *c |= ((out >> l) & 1) << i;
            }
        }
        code
    }

    /// Whether only the view volume's six planes clip (no user plane is enabled).
    pub(crate) fn view_only(&self) -> bool {
        self.planes.len() == 6
    }

    /// Whether a point survives clipping (exact view volume and user planes).
    pub(crate) fn point_inside(&self, v: &[[f32; 4]]) -> bool {
        self.finite(v)
            && self
                .point_planes
                .iter()
                .all(|p| dot(p.coef, v[p.slot]) >= 0.0)
    }

    /// Clip the polygon `verts` against the planes in `mask`; returns the clipped polygon's
    /// vertices, `n_out` slots each (empty if nothing is left).
    pub(crate) fn clip_polygon(&mut self, verts: &[&[[f32; 4]]], mask: u32) -> &[[f32; 4]] {
        let n = self.n_out;
        let mut cur = std::mem::take(&mut self.buf_a);
        let mut next = std::mem::take(&mut self.buf_b);
        cur.clear();
        for v in verts {
            cur.extend_from_slice(v);
        }
        for (i, p) in self.planes.iter().enumerate() {
            if mask & (1 << i) == 0 {
                continue;
            }
            next.clear();
            let count = cur.len() / n;
            for k in 0..count {
                let a = &cur[k * n..(k + 1) * n];
                let b = &cur[((k + 1) % count) * n..((k + 1) % count + 1) * n];
                let da = dot(p.coef, a[p.slot]);
                let db = dot(p.coef, b[p.slot]);
                let (a_in, b_in) = (da >= 0.0, db >= 0.0);
                if a_in {
                    next.extend_from_slice(a);
                }
                if a_in != b_in {
                    // Always interpolate from the inside vertex to the outside one, so the
                    // two triangles sharing an edge get the very same new vertex.
                    let (inside, outside, di, dout) =
                        if a_in { (a, b, da, db) } else { (b, a, db, da) };
                    let t = di / (di - dout);
                    for s in 0..n {
                        let mut out = [0.0; 4];
                        for c in 0..4 {
                            out[c] = inside[s][c] + t * (outside[s][c] - inside[s][c]);
                        }
                        next.push(out);
                    }
                }
            }
            std::mem::swap(&mut cur, &mut next);
            if cur.len() < 3 * n {
                cur.clear();
                break;
            }
        }
        self.buf_a = cur;
        self.buf_b = next;
        &self.buf_a
    }

    /// The polygon returned by the last [`clip_polygon`](Self::clip_polygon).
    pub(crate) fn last_polygon(&self) -> &[[f32; 4]] {
        &self.buf_a
    }

    /// Clip the segment a→b; returns the parameters `(t0, t1)` of the visible part, if any.
    pub(crate) fn clip_line(&self, a: &[[f32; 4]], b: &[[f32; 4]]) -> Option<(f32, f32)> {
        let (mut t0, mut t1) = (0.0f32, 1.0f32);
        for p in &self.planes {
            let da = dot(p.coef, a[p.slot]);
            let db = dot(p.coef, b[p.slot]);
            match (da >= 0.0, db >= 0.0) {
                (true, true) => {}
                (false, false) => return None,
                (true, false) => t1 = t1.min(da / (da - db)),
                (false, true) => t0 = t0.max(da / (da - db)),
            }
        }
        (t0 < t1 || (t0 == 0.0 && t1 == 1.0)).then_some((t0, t1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn four_lane_outcodes_agree_with_outcode() {
        use wide::f32x4;
        let c = Clipper::new(1, 0, None, std::iter::empty(), (640, 480));
        assert!(c.view_only());
        let user = [[1.0, 0.0, 0.0, 0.0]];
        assert!(!Clipper::new(1, 0, Some(0), user.into_iter(), (64, 64)).view_only());
        let mut seed = 777u32;
        let mut r = || {
            seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            let v = (seed >> 8) as f32 / (1 << 24) as f32 * 40.0 - 20.0;
            match seed % 13 {
                0 => 0.0,
                1 => -0.0,
                2 => v * 1e30,
                _ => v,
            }
        };
        let mut outside = 0;
        for _ in 0..20_000 {
            let v: [[f32; 4]; 4] = std::array::from_fn(|k| {
                let mut p = [r(), r(), r(), r()];
                // On the planes now and then: z = ±w, x = ±G w.
                match (k + p[0].to_bits() as usize) % 5 {
                    0 => p[2] = p[3],
                    1 => p[2] = -p[3],
                    2 => p[0] = c.guard * p[3],
                    _ => {}
                }
                p
            });
            let lanes = f32x4::transpose(v.map(f32x4::new));
            let got = c.outcodes4(lanes[0], lanes[1], lanes[2], lanes[3]);
            for (k, p) in v.iter().enumerate() {
                let want = c.outcode(&[*p]);
                assert_eq!(got[k], want, "{p:?}");
                outside |= want;
            }
        }
        assert_eq!(outside, 0x3f);
    }

    #[test]
    fn outcode_finite_agrees_with_outcode() {
        let user = [[0.3, -0.7, 0.2, 0.1], [-1.0, 0.0, 0.5, 0.0]];
        let c = Clipper::new(2, 0, Some(1), user.into_iter(), (640, 480));
        let mut seed = 12345u32;
        let mut r = || {
            seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            let v = (seed >> 8) as f32 / (1 << 24) as f32 * 40.0 - 20.0;
            // Exact zeros and signed zeros too.
            if seed.is_multiple_of(7) {
                0.0
            } else if seed.is_multiple_of(11) {
                -0.0
            } else {
                v
            }
        };
        let mut outside = 0;
        for _ in 0..20_000 {
            let v = [[r(), r(), r(), r() * 0.2], [r(), r(), r(), r()]];
            let code = c.outcode(&v);
            assert_eq!(c.outcode_finite(&v), code, "{v:?}");
            outside |= code;
        }
        assert_eq!(outside, 0xff);
    }

    #[test]
    fn near_plane_cuts_a_triangle_into_a_quad() {
        // One vertex behind the eye (z < -w): the polygon keeps 4 vertices, all with z >= -w.
        let mut c = Clipper::new(1, 0, None, std::iter::empty(), (100, 100));
        let a = [[0.0, 0.0, 0.0, 1.0]];
        let b = [[0.5, 0.0, 0.0, 1.0]];
        let behind = [[0.0, 0.5, -3.0, 1.0]];
        let code = c.outcode(&behind);
        assert_eq!(code, 1);
        let out = c.clip_polygon(&[&a, &b, &behind], code).to_vec();
        assert_eq!(out.len(), 4);
        for v in &out {
            assert!(v[2] >= -v[3] - 1e-6, "{v:?}");
        }
        // The edge a→behind is cut at t = 1/3 (d: 1 → -2): y = 0.5 / 3.
        assert!(
            out.iter()
                .any(|v| (v[1] - 0.5 / 3.0).abs() < 1e-6 && (v[2] + 1.0).abs() < 1e-6)
        );
    }

    #[test]
    fn lines_clip_parametrically() {
        let c = Clipper::new(1, 0, None, std::iter::empty(), (100, 100));
        let a = [[0.0, 0.0, -3.0, 1.0]];
        let b = [[0.0, 0.0, 1.0, 1.0]];
        let (t0, t1) = c.clip_line(&a, &b).unwrap();
        assert_eq!((t0, t1), (0.5, 1.0));
        assert_eq!(c.clip_line(&a, &a), None);
    }
}
