//! From assembled primitives to set-up ones: NaN/inf rejection, clipping, projection, facing,
//! culling, polygon mode, and the attribute tables. Runs sequentially in draw order.

use crate::assemble::Assembled;
use crate::clip::{Clipper, MAX_PLANES};
use crate::setup::{PixRect, Prim, PrimKind, SetupCtx, WinVertex};
use crate::state::PolygonMode;
use crate::vertex::ShadedVertices;
use wide::{CmpEq, i32x4};

pub(crate) struct PrimBuilder<'a> {
    pub(crate) ctx: SetupCtx<'a>,
    pub(crate) clipper: Clipper,
    pub(crate) verts: &'a ShadedVertices,
    pub(crate) pos: usize,
    pub(crate) prims: Vec<Prim>,
    pub(crate) arena: Vec<f32>,
    /// Per shaded vertex: its clip outcode and snapped position (computed once per vertex,
    /// not once per triangle using it); as long as the shaded vertices.
    pub(crate) snap: &'a [Snap],
    /// Per shaded vertex: its window coordinates when its outcode is 0.
    pub(crate) win: &'a [WinVertex],
}

/// What set-up reads first of a shaded vertex: its clip outcode (a bit per plane it is
/// outside of, or [`NON_FINITE`], or [`W_NOT_POSITIVE`]) and, when that is 0, its
/// `WinVertex::fixed` x, y. 16 bytes, aligned: one vector load
/// ([`PrimBuilder::push_triangles`] reads four triangles' vertices so).
#[derive(Clone, Copy, Debug, Default)]
#[repr(C, align(16))]
pub(crate) struct Snap {
    pub(crate) code: u32,
    pub(crate) x: i32,
    pub(crate) y: i32,
    /// Unused (0): makes the record a whole vector.
    pub(crate) pad: i32,
}

impl Snap {
    /// `[code, x, y, pad]` as lanes.
    #[inline(always)]
    fn lanes(&self) -> i32x4 {
        i32x4::new([self.code as i32, self.x, self.y, self.pad])
    }
}

/// Outcode of a vertex whose position has a NaN or infinite component.
pub(crate) const NON_FINITE: u32 = 1 << 31;
/// Outcode of a vertex inside every plane but with w = 0 (the point (0, 0, 0, 0), which has no
/// window position): a triangle with only such vertices and unclipped ones is dropped, one
/// also crossing a plane is clipped (this bit is not a plane).
pub(crate) const W_NOT_POSITIVE: u32 = 1 << 30;

/// Most vertices of a clipped triangle.
const MAX_POLY: usize = 3 + MAX_PLANES;

impl PrimBuilder<'_> {
    pub(crate) fn push(&mut self, a: Assembled) {
        match a {
            Assembled::Point(v) => {
                if let Some(v) = self.verts.get(v) {
                    self.point(v, v, true);
                }
            }
            Assembled::Line { v, provoking } => {
                let verts = self.verts;
                if let (Some(a), Some(b), Some(p)) =
                    (verts.get(v[0]), verts.get(v[1]), verts.get(provoking))
                {
                    self.line(a, b, p, true);
                }
            }
            Assembled::Tri {
                v,
                provoking,
                edges,
            } => {
                // Vertex v is shaded if v - first < count (= snap.len()).
                let first = self.verts.first;
                let at = v.map(|i| (i as usize).wrapping_sub(first));
                let pv = (provoking as usize).wrapping_sub(first);
                let (Some(&s0), Some(&s1), Some(&s2)) = (
                    self.snap.get(at[0]),
                    self.snap.get(at[1]),
                    self.snap.get(at[2]),
                ) else {
                    return;
                };
                if pv >= self.snap.len() {
                    return;
                }
                let codes = [s0.code, s1.code, s2.code];
                let or = codes[0] | codes[1] | codes[2];
                if or & NON_FINITE != 0 || codes[0] & codes[1] & codes[2] != 0 {
                    return;
                }
                if or == 0 {
                    let f = [s0, s1, s2].map(|s| (i64::from(s.x), i64::from(s.y)));
                    if let Some((area2, bbox)) = self.ctx.triangle_box(f)
                        && !self.ctx.misses_every_centre(f, area2, bbox)
                    {
                        self.unclipped(at, pv, f, area2, bbox, edges);
                    }
                    return;
                }
                if or == W_NOT_POSITIVE {
                    // Inside every plane, but a vertex at w = 0: nothing to project.
                    return;
                }
                let verts = self.verts;
                if let (Some(a), Some(b), Some(c), Some(p)) = (
                    verts.get(v[0]),
                    verts.get(v[1]),
                    verts.get(v[2]),
                    verts.get(provoking),
                ) {
                    self.clipped([a, b, c], or & !W_NOT_POSITIVE, p, edges);
                }
            }
        }
    }

    /// The triangles of an indexed `GL_TRIANGLES` draw, index triples `triples` (what
    /// `assemble_range` emits for them, in the same order, pushed as [`push`](Self::push)
    /// would), four at a time: their first tests ([`SetupCtx::classify4`]) run in vector
    /// lanes, branch-free. Returns how many triples were assembled (all three indices below
    /// `vertex_count`).
    pub(crate) fn push_triangles(&mut self, triples: &[[u32; 3]], vertex_count: usize) -> usize {
        let (groups, rest) = triples.as_chunks::<4>();
        let mut assembled = 0;
        for g in groups {
            assembled += self.push_group(g, vertex_count);
        }
        for &[a, b, c] in rest {
            if [a, b, c].iter().all(|&v| (v as usize) < vertex_count) {
                assembled += 1;
                self.push(Assembled::Tri {
                    v: [a, b, c],
                    provoking: c,
                    edges: 0b111,
                });
            }
        }
        assembled
    }

    /// Four triangles of [`push_triangles`](Self::push_triangles).
    #[inline(always)]
    fn push_group(&mut self, g: &[[u32; 3]; 4], vertex_count: usize) -> usize {
        // An index that is not shaded reads as a non-finite vertex: the scalar path.
        const UNSHADED: Snap = Snap {
            code: NON_FINITE,
            x: 0,
            y: 0,
            pad: 0,
        };
        let first = self.verts.first;
        let snap = self.snap;
        let mut at = [[0usize; 3]; 4];
        let mut valid = 0u32;
        // Vertex k of the four triangles: four records, transposed into code, x, y lanes.
        let mut rec = [[i32x4::splat(0); 4]; 3];
        for l in 0..4 {
            let mut ok = true;
            for k in 0..3 {
                let v = g[l][k];
                ok &= (v as usize) < vertex_count;
                let i = (v as usize).wrapping_sub(first);
                at[l][k] = i;
                rec[k][l] = snap.get(i).unwrap_or(&UNSHADED).lanes();
            }
            valid |= u32::from(ok) << l;
        }
        let [v0, v1, v2] = rec.map(i32x4::transpose);
        let or = v0[0] | v1[0] | v2[0];
        let scalar = !(or.cmp_eq(i32x4::splat(0)).move_mask() as u32) & 0xf;
        let q = self
            .ctx
            .classify4([v0[1], v1[1], v2[1]], [v0[2], v1[2], v2[2]]);
        let x = [v0[1].to_array(), v1[1].to_array(), v2[1].to_array()];
        let y = [v0[2].to_array(), v1[2].to_array(), v2[2].to_array()];
        // Lanes with a vertex outside a plane (or not shaded), or too big for the lanes, take
        // the scalar path; the others that `classify4` rejected end here. In draw order.
        let scalar = valid & (scalar | !q.exact);
        let mut todo = scalar | (valid & !q.reject);
        while todo != 0 {
            let l = todo.trailing_zeros() as usize;
            todo &= todo - 1;
            let t = g[l];
            if scalar & (1 << l) != 0 {
                self.push(Assembled::Tri {
                    v: t,
                    provoking: t[2],
                    edges: 0b111,
                });
                continue;
            }
            let p = |k: usize| (i64::from(x[k][l]), i64::from(y[k][l]));
            let f = [p(0), p(1), p(2)];
            let area2 = i64::from(q.area[l]);
            let bbox = PixRect {
                x0: q.bbox[0][l],
                y0: q.bbox[1][l],
                x1: q.bbox[2][l],
                y1: q.bbox[3][l],
            };
            if q.tested & (1 << l) == 0 && self.ctx.misses_every_centre(f, area2, bbox) {
                continue;
            }
            self.unclipped(at[l], at[l][2], f, area2, bbox, 0b111);
        }
        valid.count_ones() as usize
    }

    /// A point; `provoking` and `front` differ from (v, true) for polygons drawn as points.
    fn point(&mut self, v: &[[f32; 4]], provoking: &[[f32; 4]], front: bool) {
        if !self.clipper.point_inside(v) {
            return;
        }
        let st = self.ctx.state;
        let size = match self.ctx.plan.vs_point_size {
            Some(s) if st.program_point_size => v[s][0],
            _ => st.point_size,
        };
        let w = self.ctx.to_window(v[self.pos]);
        if let Some((p, bbox)) = self.ctx.point(w, size) {
            let attrs = self
                .ctx
                .push_attrs(&mut self.arena, [v, v, v], provoking, front);
            self.prims.push(Prim {
                bbox,
                attrs,
                front,
                kind: PrimKind::Point(p),
            });
        }
    }

    fn line(&mut self, a: &[[f32; 4]], b: &[[f32; 4]], provoking: &[[f32; 4]], front: bool) {
        if !self.clipper.finite(a) || !self.clipper.finite(b) {
            return;
        }
        let Some((t0, t1)) = self.clipper.clip_line(a, b) else {
            return;
        };
        let lerp = |t: f32| -> Vec<[f32; 4]> {
            a.iter()
                .zip(b)
                .map(|(x, y)| std::array::from_fn(|c| x[c] + t * (y[c] - x[c])))
                .collect()
        };
        // Clipped endpoints are rare: allocate only then.
        let (ca, cb);
        let a = if t0 > 0.0 {
            ca = lerp(t0);
            &ca[..]
        } else {
            a
        };
        let b = if t1 < 1.0 {
            cb = lerp(t1);
            &cb[..]
        } else {
            b
        };
        if !(a[self.pos][3] > 0.0 && b[self.pos][3] > 0.0) {
            return;
        }
        let (wa, wb) = (
            self.ctx.to_window(a[self.pos]),
            self.ctx.to_window(b[self.pos]),
        );
        if let Some((l, bbox)) = self.ctx.line(wa, wb, self.ctx.state.line_width) {
            let attrs = self
                .ctx
                .push_attrs(&mut self.arena, [a, b, a], provoking, front);
            self.prims.push(Prim {
                bbox,
                attrs,
                front,
                kind: PrimKind::Line(l),
            });
        }
    }

    /// A triangle inside every plane (shaded vertex indices `at`, provoking `pv`) whose
    /// snapped positions `f` may cover a pixel of `bbox` (`SetupCtx::triangle_box`, and not
    /// `SetupCtx::misses_every_centre`).
    #[inline(never)]
    fn unclipped(
        &mut self,
        at: [usize; 3],
        pv: usize,
        f: [(i64, i64); 3],
        area2: i64,
        bbox: PixRect,
        edges: u8,
    ) {
        // Outcode 0: the vertex stage has the window coordinates.
        let w = at.map(|i| self.win[i]);
        let Some((tri, bbox, swapped)) = self.ctx.triangle_setup(w, f, area2, bbox, true) else {
            return;
        };
        let verts = self.verts;
        let n = verts.n_out;
        let vert = |i: usize| &verts.data[i * n..(i + 1) * n];
        let (v, provoking) = (at.map(vert), vert(pv));
        // A counter-clockwise triangle was not swapped (GL 2.1 §2.14.1 eq. 2.6).
        let front = self.ctx.is_front(if swapped { -1 } else { 1 });
        let filled = self.ctx.state.polygon_mode == (PolygonMode::Fill, PolygonMode::Fill);
        if self.ctx.culled(front) || (!filled && self.non_fill(v, provoking, edges, front)) {
            return;
        }
        let vs = if swapped { [v[0], v[2], v[1]] } else { v };
        let attrs = self.ctx.push_attrs(&mut self.arena, vs, provoking, front);
        self.prims.push(Prim {
            bbox,
            attrs,
            front,
            kind: PrimKind::Tri(tri),
        });
    }

    /// A triangle crossing the planes of `clip_mask` (and none with all three vertices
    /// outside).
    fn clipped(&mut self, v: [&[[f32; 4]]; 3], clip_mask: u32, provoking: &[[f32; 4]], edges: u8) {
        let pos = self.pos;
        // Clip, then fan the convex polygon from its first vertex.
        let n = self.verts.n_out;
        let poly = self.clipper.clip_polygon(&v, clip_mask);
        let m = poly.len() / n;
        if !(3..=MAX_POLY).contains(&m) {
            return;
        }
        let mut win = [WinVertex {
            x: 0.0,
            y: 0.0,
            z: 0.0,
            inv_w: 0.0,
        }; MAX_POLY];
        for k in 0..m {
            let p = poly[k * n + pos];
            // Clipping against near/far leaves w >= |z|; w == 0 is a degenerate sliver.
            if p[3].is_nan() || p[3] <= 0.0 {
                return;
            }
            win[k] = self.ctx.to_window(p);
        }
        // Facing of the whole clipped polygon (GL 2.1 §2.14.1: the signed area of the polygon).
        let fx: [(i64, i64); MAX_POLY] = std::array::from_fn(|k| win[k].fixed());
        // i128: up to 16 fan triangles of 2^59 each (coordinates are clamped to 2^28).
        let area2: i128 = (1..m - 1)
            .map(|k| {
                let (a, b, c) = (fx[0], fx[k], fx[k + 1]);
                ((b.0 - a.0) * (c.1 - a.1) - (c.0 - a.0) * (b.1 - a.1)) as i128
            })
            .sum();
        if area2 == 0 {
            return;
        }
        let front = self.ctx.is_front(area2.signum() as i64);
        if self.ctx.culled(front) {
            return;
        }
        if self.ctx.state.polygon_mode != (PolygonMode::Fill, PolygonMode::Fill) {
            // The original edges are clipped again as lines.
            let mode = if front {
                self.ctx.state.polygon_mode.0
            } else {
                self.ctx.state.polygon_mode.1
            };
            if mode != PolygonMode::Fill {
                self.non_fill(v, provoking, edges, front);
                return;
            }
        }
        let poly = self.clipper.last_polygon();
        for k in 1..m - 1 {
            let Some((tri, bbox, swapped)) = self.ctx.triangle([win[0], win[k], win[k + 1]]) else {
                continue;
            };
            // A fan triangle winding against its polygon is a rounding sliver: skip it.
            if swapped != (area2 < 0) {
                continue;
            }
            let (a, b, c) = (
                &poly[0..n],
                &poly[k * n..(k + 1) * n],
                &poly[(k + 1) * n..(k + 2) * n],
            );
            let vs = if swapped { [a, c, b] } else { [a, b, c] };
            let attrs = self.ctx.push_attrs(&mut self.arena, vs, provoking, front);
            self.prims.push(Prim {
                bbox,
                attrs,
                front,
                kind: PrimKind::Tri(tri),
            });
        }
    }

    /// `glPolygonMode(LINE | POINT)` for this face (GL 2.1 §3.5.4): draw the polygon's boundary
    /// edges (`edges` bit i: edge v[i] → v[i+1]) or the vertices starting them instead.
    /// Returns whether the triangle was handled so.
    fn non_fill(
        &mut self,
        v: [&[[f32; 4]]; 3],
        provoking: &[[f32; 4]],
        edges: u8,
        front: bool,
    ) -> bool {
        let mode = if front {
            self.ctx.state.polygon_mode.0
        } else {
            self.ctx.state.polygon_mode.1
        };
        match mode {
            PolygonMode::Fill => false,
            PolygonMode::Line => {
                for i in 0..3 {
                    if edges & (1 << i) != 0 {
                        self.line(v[i], v[(i + 1) % 3], provoking, front);
                    }
                }
                true
            }
            PolygonMode::Point => {
                for (i, v) in v.iter().enumerate() {
                    if edges & (1 << i) != 0 {
                        self.point(v, provoking, front);
                    }
                }
                true
            }
        }
    }
}
