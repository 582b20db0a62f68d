//! Primitive setup: perspective divide and viewport transform (GL 2.1 §2.11.1), face
//! determination and culling (§2.14.1, §3.5.1), polygon offset (§3.5.5), 8-bit sub-pixel fixed
//! point with the top-left rule, and the per-primitive attribute table in the draw's arena.
//!
//! Fill rule: a pixel centre exactly on an edge belongs to the triangle if the edge is a *left*
//! or *bottom* edge in GL window coordinates (y up) — what llvmpipe does, so edges shared by
//! two triangles are drawn exactly once.

use crate::framebuffer::clamp01;
use crate::interface::{InSource, IoPlan};
use crate::state::{Face, FrontFace, PolygonMode, RasterState};
use wide::{CmpEq, CmpGt, CmpLt, f32x4, f64x4, i32x4};

/// Sub-pixel bits of the fixed-point window coordinates.
pub(crate) const SUBPIXEL_BITS: u32 = 8;
const ONE: i64 = 1 << SUBPIXEL_BITS;
const HALF: i64 = ONE / 2;
/// Fixed-point coordinates are clamped to this magnitude so edge products cannot overflow i64
/// even for a viewport far larger than the guard band expects.
const FIXED_LIMIT: i64 = 1 << 28;
/// The "minimum resolvable difference" r of polygon offset (GL 2.1 §3.5.5), taken as for a
/// 24-bit depth buffer (llvmpipe's default Z24 visual) although depth is stored as f32.
const DEPTH_UNIT: f32 = 1.0 / (1 << 24) as f32;
/// Largest rasterized point size and line width (`GL_ALIASED_POINT_SIZE_RANGE` upper bound).
pub(crate) const MAX_POINT_SIZE: f32 = 255.0;

/// A pixel rectangle `[x0, x1) x [y0, y1)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct PixRect {
    pub(crate) x0: i32,
    pub(crate) y0: i32,
    pub(crate) x1: i32,
    pub(crate) y1: i32,
}

impl PixRect {
    pub(crate) fn intersect(self, o: PixRect) -> PixRect {
        PixRect {
            x0: self.x0.max(o.x0),
            y0: self.y0.max(o.y0),
            x1: self.x1.min(o.x1),
            y1: self.y1.min(o.y1),
        }
    }
    pub(crate) fn is_empty(self) -> bool {
        self.x0 >= self.x1 || self.y0 >= self.y1
    }
}

/// An edge function `E(x, y) = a x + b y + c` evaluated at the centre of pixel (x, y), in
/// fixed-point area units, with the fill rule's tie threshold folded into `c` (`c = c_E −
/// thresh − 1` for the edge's true function `E_true > thresh`): the pixel is inside when
/// `E >= 0` for all three edges.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Edge {
    pub(crate) a: i64,
    pub(crate) b: i64,
    pub(crate) c: i64,
}

impl Edge {
    #[inline]
    pub(crate) fn at(&self, x: i32, y: i32) -> i64 {
        self.a * x as i64 + self.b * y as i64 + self.c
    }
}

/// A value linear in window coordinates, `r + dx (x - x_ref) + dy (y - y_ref)` around the
/// primitive's reference pixel, computed as `(r + dx fx) + dy fy` (`tile::plane4`). Evaluated
/// from absolute pixel offsets (never incrementally), so a pixel's value does not depend on
/// the tile or batch it is shaded in.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Plane {
    pub(crate) r: f32,
    pub(crate) dx: f32,
    pub(crate) dy: f32,
}

#[derive(Clone, Copy, Debug)]
pub(crate) struct TriSetup {
    /// `edges[i]` is the edge opposite vertex i; `E_i / area2` is vertex i's barycentric.
    pub(crate) edges: [Edge; 3],
    /// The pixel the planes are relative to (the bounding box's lower-left corner).
    pub(crate) ref_px: (i32, i32),
    /// Perspective weights (GL 2.1 §3.5.1 eq. 3.9): `q_i = b_i / w_i` for vertices 1 and 2,
    /// and their sum over the three vertices `s` (which is also the interpolated 1/w).
    pub(crate) q1: Plane,
    pub(crate) q2: Plane,
    pub(crate) s: Plane,
    /// Window depth, linear in screen space, polygon offset included.
    pub(crate) z: Plane,
}

#[derive(Clone, Copy, Debug)]
pub(crate) struct LineSetup {
    /// Whether the line is x-major (|dx| >= |dy|); coordinates below are swapped if not.
    pub(crate) x_major: bool,
    /// Start and direction along (major, minor) in window coordinates.
    pub(crate) start: [f32; 2],
    pub(crate) slope: f32,
    pub(crate) inv_len_major: f32,
    /// Covered pixel columns (along the major axis), half-open.
    pub(crate) major_range: (i32, i32),
    pub(crate) width: i32,
    pub(crate) z: [f32; 2],
    pub(crate) inv_w: [f32; 2],
}

impl LineSetup {
    /// The first covered pixel along the minor axis in major column `m`.
    #[inline]
    pub(crate) fn minor_start(&self, m: i32) -> i32 {
        let c = self.start[1] + (m as f32 + 0.5 - self.start[0]) * self.slope;
        to_px((c - self.width as f32 * 0.5 + 0.5).floor())
    }
    /// Line parameter of pixel column `m`, clamped to [0, 1].
    #[inline]
    pub(crate) fn t(&self, m: i32) -> f32 {
        ((m as f32 + 0.5 - self.start[0]) * self.inv_len_major).clamp(0.0, 1.0)
    }
}

#[derive(Clone, Copy, Debug)]
pub(crate) struct PointSetup {
    pub(crate) center: [f32; 2],
    pub(crate) size: f32,
    pub(crate) z: f32,
    pub(crate) inv_w: f32,
}

#[derive(Clone, Copy, Debug)]
pub(crate) enum PrimKind {
    Tri(TriSetup),
    Line(LineSetup),
    Point(PointSetup),
}

/// A set-up primitive: what a tile worker needs to rasterize and shade it.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Prim {
    /// Pixels it may cover, already clipped to the viewport, scissor and framebuffer.
    pub(crate) bbox: PixRect,
    /// Offset of its attribute table in the arena: for a varying at `(offset, n)`
    /// (`IoPlan::varying_at`), component c < n, `[v0, v1 - v0, v2 - v0]` at
    /// `attrs + offset + 3 c`.
    pub(crate) attrs: u32,
    pub(crate) front: bool,
    pub(crate) kind: PrimKind,
}

/// What [`SetupCtx::classify4`] found of four triangles, as lane bit masks (bit l: lane l).
pub(crate) struct Quad4 {
    /// Lanes it answered; the others need the scalar tests.
    pub(crate) exact: u32,
    /// Answered lanes that `triangle_box` or `misses_every_centre` rejects.
    pub(crate) reject: u32,
    /// Answered lanes kept whose box (filled, at most 2 x 2 pixels) was tested: a centre is
    /// covered; `misses_every_centre` needs to run only on the other kept lanes.
    pub(crate) tested: u32,
    /// Per lane: the doubled signed area, and the box `[x0, y0, x1, y1]` of `triangle_box`.
    pub(crate) area: [i32; 4],
    pub(crate) bbox: [[i32; 4]; 4],
}

/// A vertex after the perspective divide and viewport transform.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct WinVertex {
    pub(crate) x: f32,
    pub(crate) y: f32,
    pub(crate) z: f32,
    pub(crate) inv_w: f32,
}

impl WinVertex {
    #[inline]
    pub(crate) fn fixed(&self) -> (i64, i64) {
        (to_fixed(self.x), to_fixed(self.y))
    }
}

/// A whole pixel coordinate as i32, clamped far outside any framebuffer so that adding a
/// width or 1 cannot overflow (NaN → 0).
#[inline]
pub(crate) fn to_px(v: f32) -> i32 {
    const LIMIT: f32 = (1 << 24) as f32;
    v.clamp(-LIMIT, LIMIT) as i32
}

/// Window coordinate → fixed point, rounding to nearest even like llvmpipe's `lrintf`.
#[inline]
fn to_fixed(v: f32) -> i64 {
    let v = v * ONE as f32;
    // Below 2^21, adding 1.5 * 2^23 leaves no fraction bits, so the FPU's round-to-nearest-
    // even does the rounding (no libm call) and the integer is the low 23 mantissa bits minus
    // 2^22 (no float → int conversion, no clamp: the sum stays in [2^23, 2^24)); larger values
    // are rare (guard band) or integral.
    const MAGIC: f32 = 12_582_912.0;
    if v.abs() < (1 << 21) as f32 {
        ((v + MAGIC).to_bits() & 0x7f_ffff) as i64 - (1 << 22)
    } else {
        (v.round_ties_even() as i64).clamp(-FIXED_LIMIT, FIXED_LIMIT)
    }
}

/// Bounding boxes of at most this many pixel centres are tested for coverage in setup.
const TINY_CANDIDATES: i32 = 4;

/// Whether any pixel centre of `r` is inside all three edges (the fill rule `E >= 0`,
/// as the tile walk tests it).
#[inline]
fn covers_a_centre(edges: &[Edge; 3], r: PixRect) -> bool {
    (r.y0..r.y1).any(|y| (r.x0..r.x1).any(|x| edges.iter().all(|e| e.at(x, y) >= 0)))
}

/// The edge functions of a counter-clockwise triangle of fixed-point vertices: `edges[i]` is
/// the edge opposite vertex i, its true function (the barycentric's numerator) and its fill
/// rule threshold (`E_true > thresh` inside).
#[inline(always)]
fn tri_edges(f: &[(i64, i64); 3]) -> [(Edge, i64); 3] {
    let edge = |a: (i64, i64), b: (i64, i64)| {
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        // E(p) = dx (p_y - a_y) - dy (p_x - a_x) > 0 on the interior (left) side.
        let (ea, eb) = (-dy, dx);
        let c0 = -(ea * a.0 + eb * a.1);
        // Left edges go down (dy < 0), bottom edges go right (dy == 0, dx > 0) in a
        // counter-clockwise triangle with y up: those include their ties.
        let inclusive = dy < 0 || (dy == 0 && dx > 0);
        let thresh = if inclusive { -1 } else { 0 };
        (
            Edge {
                a: ea * ONE,
                b: eb * ONE,
                c: c0 + HALF * (ea + eb),
            },
            thresh,
        )
    };
    [edge(f[1], f[2]), edge(f[2], f[0]), edge(f[0], f[1])]
}

/// The coverage form of [`tri_edges`]: the threshold folded into `c` (`E >= 0` inside).
#[inline(always)]
fn coverage_edges(raw: &[(Edge, i64); 3]) -> [Edge; 3] {
    raw.map(|(e, thresh)| Edge {
        c: e.c - thresh - 1,
        ..e
    })
}

/// [`covers_a_centre`] of a counter-clockwise triangle's [`coverage_edges`], for a box of at
/// most [`TINY_CANDIDATES`] pixel centres: the usual one-pixel box tests its single centre
/// straight from the vertices (`E_true > thresh`, the same integers).
#[inline(always)]
fn tiny_covers_a_centre(f: &[(i64, i64); 3], r: PixRect) -> bool {
    if r.x1 - r.x0 != 1 || r.y1 - r.y0 != 1 {
        return covers_a_centre(&coverage_edges(&tri_edges(f)), r);
    }
    let (px, py) = (i64::from(r.x0) * ONE + HALF, i64::from(r.y0) * ONE + HALF);
    let inside = |a: (i64, i64), b: (i64, i64)| {
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let e = dx * (py - a.1) - dy * (px - a.0);
        // `tri_edges`' fill rule: left and bottom edges keep their ties (E >= 0), the others
        // need E > 0.
        let inclusive = dy < 0 || (dy == 0 && dx > 0);
        e >= i64::from(!inclusive)
    };
    // Non-short-circuit `&`: three independent tests, no branches between them.
    inside(f[1], f[2]) & inside(f[2], f[0]) & inside(f[0], f[1])
}

/// [`WinVertex::fixed`] of a triangle's three vertices. When all six coordinates take
/// `to_fixed`'s fast path (the common case), it runs branch-free on all six at once.
#[inline]
fn fixed3(w: &[WinVertex; 3]) -> [(i64, i64); 3] {
    const MAGIC: f32 = 12_582_912.0;
    let v = [w[0].x, w[1].x, w[2].x, w[0].y, w[1].y, w[2].y].map(|c| c * ONE as f32);
    // NaN fails the comparison: the slow path.
    if !v.iter().all(|c| c.abs() < (1 << 21) as f32) {
        return w.map(|v| v.fixed());
    }
    let r = v.map(|c| ((c + MAGIC).to_bits() & 0x7f_ffff) as i32 - (1 << 22));
    let r = r.map(i64::from);
    [(r[0], r[3]), (r[1], r[4]), (r[2], r[5])]
}

/// The perspective divide and viewport transform of a draw (GL 2.1 §2.11.1). The vertex
/// stage applies it once per vertex inside the view volume, setup to clipped vertices: the
/// same function, so the same bits.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ToWindow {
    scale: [f32; 3],
    offset: [f32; 3],
}

impl ToWindow {
    pub(crate) fn new(state: &RasterState) -> Self {
        let vp = state.viewport;
        // Clamped to [0, 1] (GL 2.1 §2.11.1); NaN becomes 0.
        let (n, f) = (clamp01(state.depth_range.0), clamp01(state.depth_range.1));
        ToWindow {
            // x_w = (p_x / 2) x_d + o_x, z_w = ((f - n) / 2) z_d + (n + f) / 2.
            scale: [vp.w as f32 * 0.5, vp.h as f32 * 0.5, (f - n) * 0.5],
            offset: [
                vp.x as f32 + vp.w as f32 * 0.5,
                vp.y as f32 + vp.h as f32 * 0.5,
                (n + f) * 0.5,
            ],
        }
    }

    /// A clip-space position in window coordinates (w > 0 assumed).
    #[inline(always)]
    pub(crate) fn apply(&self, p: [f32; 4]) -> WinVertex {
        let inv_w = 1.0 / p[3];
        WinVertex {
            x: p[0] * inv_w * self.scale[0] + self.offset[0],
            y: p[1] * inv_w * self.scale[1] + self.offset[1],
            z: p[2] * inv_w * self.scale[2] + self.offset[2],
            inv_w,
        }
    }

    /// [`apply`](Self::apply) to four positions given as component lanes: the window
    /// vertices as lanes `[x, y, z, inv_w]`, the same operations in the same order.
    #[inline(always)]
    pub(crate) fn apply4(&self, x: f32x4, y: f32x4, z: f32x4, w: f32x4) -> [f32x4; 4] {
        let inv_w = f32x4::ONE / w;
        let s = self.scale.map(f32x4::splat);
        let o = self.offset.map(f32x4::splat);
        [
            x * inv_w * s[0] + o[0],
            y * inv_w * s[1] + o[1],
            z * inv_w * s[2] + o[2],
            inv_w,
        ]
    }
}

/// Per-draw constants of setup.
pub(crate) struct SetupCtx<'a> {
    pub(crate) state: &'a RasterState,
    pub(crate) plan: &'a IoPlan,
    /// Viewport ∩ scissor ∩ framebuffer: where triangles may write.
    pub(crate) tri_clip: PixRect,
    /// Scissor ∩ framebuffer: points and wide lines may leave the viewport (GL 2.1 §2.12).
    pub(crate) wide_clip: PixRect,
    window: ToWindow,
    /// Whether counter-clockwise (positive window area) / clockwise triangles are culled.
    cull_ccw: bool,
    cull_cw: bool,
    /// Both faces are filled (no `PolygonMode::Line` / `Point`).
    filled: bool,
    /// The fragment kernel's varying inputs, in attribute-table order.
    varyings: Vec<VaryingSrc>,
}

/// Where a varying of the attribute table comes from (`InSource::Varying`), and its
/// component count `n` in 1..=4 (`IoPlan::varying_at`).
#[derive(Clone, Copy)]
struct VaryingSrc {
    front: Option<usize>,
    back: Option<usize>,
    flat: bool,
    n: usize,
}

impl<'a> SetupCtx<'a> {
    pub(crate) fn new(state: &'a RasterState, plan: &'a IoPlan, fb: (u32, u32)) -> Self {
        let vp = state.viewport;
        let fb_rect = PixRect {
            x0: 0,
            y0: 0,
            x1: fb.0 as i32,
            y1: fb.1 as i32,
        };
        let scissor = state.scissor.map_or(fb_rect, |s| PixRect {
            x0: s.x,
            y0: s.y,
            x1: s.x.saturating_add_unsigned(s.w),
            y1: s.y.saturating_add_unsigned(s.h),
        });
        let vp_rect = PixRect {
            x0: vp.x,
            y0: vp.y,
            x1: vp.x.saturating_add_unsigned(vp.w),
            y1: vp.y.saturating_add_unsigned(vp.h),
        };
        let wide_clip = fb_rect.intersect(scissor);
        let ccw_front = state.front_face == FrontFace::Ccw;
        let culled = |front: bool| match state.cull {
            None => false,
            Some(Face::FrontAndBack) => true,
            Some(Face::Front) => front,
            Some(Face::Back) => !front,
        };
        SetupCtx {
            state,
            plan,
            tri_clip: wide_clip.intersect(vp_rect),
            wide_clip,
            window: ToWindow::new(state),
            cull_ccw: culled(ccw_front),
            cull_cw: culled(!ccw_front),
            filled: state.polygon_mode == (PolygonMode::Fill, PolygonMode::Fill),
            varyings: plan
                .fs_inputs
                .iter()
                .zip(&plan.varying_at)
                .filter_map(|(src, &(_, n))| match *src {
                    InSource::Varying { front, back, flat } => Some(VaryingSrc {
                        front,
                        back,
                        flat,
                        n: n.clamp(1, 4),
                    }),
                    _ => None,
                })
                .collect(),
        }
    }

    /// Perspective divide and viewport transform of a clip-space position (w > 0 assumed).
    #[inline]
    pub(crate) fn to_window(&self, p: [f32; 4]) -> WinVertex {
        self.window.apply(p)
    }

    /// Whether a polygon with this facing is culled (GL 2.1 §3.5.1).
    pub(crate) fn culled(&self, front: bool) -> bool {
        match self.state.cull {
            None => false,
            Some(Face::FrontAndBack) => true,
            Some(Face::Front) => front,
            Some(Face::Back) => !front,
        }
    }

    /// Facing of a polygon from its doubled signed window area (counter-clockwise is positive).
    pub(crate) fn is_front(&self, area2: i64) -> bool {
        (area2 > 0) == (self.state.front_face == FrontFace::Ccw)
    }

    /// Append a varying table for a primitive with up to 3 vertices (`verts`, VS output
    /// slots), `provoking` for flat inputs; returns its arena offset.
    pub(crate) fn push_attrs(
        &self,
        arena: &mut Vec<f32>,
        verts: [&[[f32; 4]]; 3],
        provoking: &[[f32; 4]],
        front: bool,
    ) -> u32 {
        const MISSING: [f32; 4] = [0.0, 0.0, 0.0, 1.0];
        let base = arena.len();
        // The table is the varyings' `3 n` floats one after the other (`IoPlan::varying_at`).
        // Each varying is written as a whole 12-float group (constant size: three vector
        // stores), then the length is cut back to its `3 n`: room for the table and one group.
        arena.reserve(self.plan.attr_floats + 12);
        for a in &self.varyings {
            let slot = if front { a.front } else { a.back };
            let val = |v: &[[f32; 4]]| match slot {
                Some(s) => v.get(s).copied().unwrap_or(MISSING),
                None => MISSING,
            };
            let (v0, v1, v2) = if a.flat {
                let p = f32x4::new(val(provoking));
                (p, p, p)
            } else {
                let [v0, v1, v2] = verts.map(|v| f32x4::new(val(v)));
                (v0, v1, v2)
            };
            let (d1, d2) = ((v1 - v0).to_array(), (v2 - v0).to_array());
            let v0 = v0.to_array();
            // Component c at 3 c: [v0, v1 - v0, v2 - v0].
            let t: [f32; 12] = [
                v0[0], d1[0], d2[0], v0[1], d1[1], d2[1], v0[2], d1[2], d2[2], v0[3], d1[3], d2[3],
            ];
            let end = arena.len() + 3 * a.n;
            arena.extend_from_slice(&t);
            arena.truncate(end);
        }
        base as u32
    }

    /// Set up one triangle of window vertices (any winding). Returns the setup, its pixel
    /// bounds and whether vertices 1 and 2 were swapped to make it counter-clockwise (the
    /// triangle was clockwise: the caller swaps its varyings the same way), or `None` for a
    /// zero-area triangle or one outside the viewport/scissor.
    #[inline]
    pub(crate) fn triangle(&self, w: [WinVertex; 3]) -> Option<(TriSetup, PixRect, bool)> {
        let f = fixed3(&w);
        let (area2, bbox) = self.triangle_box(f)?;
        self.triangle_setup(w, f, area2, bbox, false)
    }

    /// Whether a triangle with these pixel bounds gets the candidate test (a filled one whose
    /// box holds at most [`TINY_CANDIDATES`] pixel centres).
    #[inline(always)]
    fn is_tiny(&self, bbox: PixRect) -> bool {
        let (bw, bh) = (bbox.x1 - bbox.x0, bbox.y1 - bbox.y0);
        bw * bh <= TINY_CANDIDATES && self.filled
    }

    /// Whether [`triangle_setup`](Self::triangle_setup) would reject the triangle for
    /// covering no pixel centre of its tiny box (its first test, on the fixed-point vertices
    /// and what [`triangle_box`](Self::triangle_box) returned): most triangles of a dense mesh
    /// end here, before their window vertices are even read.
    #[inline(always)]
    pub(crate) fn misses_every_centre(
        &self,
        mut f: [(i64, i64); 3],
        area2: i64,
        bbox: PixRect,
    ) -> bool {
        if !self.is_tiny(bbox) {
            return false;
        }
        if area2 < 0 {
            f.swap(1, 2);
        }
        !tiny_covers_a_centre(&f, bbox)
    }

    /// [`triangle_box`](Self::triangle_box) and [`misses_every_centre`](Self::misses_every_centre)
    /// of four triangles at once, in i32 lanes, from their snapped vertices (`x[k]`, `y[k]`:
    /// vertex k of each lane, [`Snap`](crate::primitive::Snap) coordinates within ±2^28).
    /// Exact where it answers: a lane whose box spans 2^15 sub-pixels or more in x or y
    /// (products could leave i32) is left to the scalar tests. See [`Quad4`].
    #[inline(always)]
    pub(crate) fn classify4(&self, x: [i32x4; 3], y: [i32x4; 3]) -> Quad4 {
        let lanes = |m: i32x4| m.move_mask() as u32;
        let min3 = |v: [i32x4; 3]| v[0].min(v[1]).min(v[2]);
        let max3 = |v: [i32x4; 3]| v[0].max(v[1]).max(v[2]);
        let (minx, maxx, miny, maxy) = (min3(x), max3(x), min3(y), max3(y));
        // Spans below 2^15 (the coordinates are within ±2^28: no overflow here): every
        // difference below is under 2^15 in magnitude, every product under 2^30.
        let limit = i32x4::splat(1 << 15);
        let exact = lanes((maxx - minx).cmp_lt(limit) & (maxy - miny).cmp_lt(limit));
        let (dx1, dy1) = (x[1] - x[0], y[1] - y[0]);
        let (dx2, dy2) = (x[2] - x[0], y[2] - y[0]);
        let area = dx1 * dy2 - dx2 * dy1;
        let zero = i32x4::splat(0);
        let (ccw, cw) = (area.cmp_gt(zero), area.cmp_lt(zero));
        let culled = (ccw & i32x4::splat(-i32::from(self.cull_ccw)))
            | (cw & i32x4::splat(-i32::from(self.cull_cw)));
        // `triangle_box`'s candidate pixels: lo(m) = floor((m - HALF + ONE - 1) / ONE),
        // hi(m) = floor((m - HALF) / ONE) + 1 (arithmetic shifts are floor divisions).
        let c = self.tri_clip;
        let lo = |m: i32x4, clip: i32| {
            ((m + i32x4::splat((ONE - HALF - 1) as i32)) >> SUBPIXEL_BITS).max(i32x4::splat(clip))
        };
        let hi = |m: i32x4, clip: i32| {
            (((m - i32x4::splat(HALF as i32)) >> SUBPIXEL_BITS) + i32x4::splat(1))
                .min(i32x4::splat(clip))
        };
        let (x0, y0, x1, y1) = (
            lo(minx, c.x0),
            lo(miny, c.y0),
            hi(maxx, c.x1),
            hi(maxy, c.y1),
        );
        let empty = !(x1.cmp_gt(x0) & y1.cmp_gt(y0));
        // Boxes of at most 2 x 2 pixels, filled: `tiny_covers_a_centre` here, on each of the
        // box's centres against the three edges of the counter-clockwise triangle (vertices
        // 1 and 2 swapped where the area is negative), `E > -1` on left and bottom edges,
        // `E > 0` on the others. Steps of one pixel add the edge's `a` or `b` (exact: the
        // centres inside the box are within the triangle's span of every vertex; values at
        // centres outside a one-pixel-wide box are ignored).
        let (bw, bh) = (x1 - x0, y1 - y0);
        let (two, three) = (i32x4::splat(2), i32x4::splat(3));
        let (wide, tall) = (bw.cmp_eq(two), bh.cmp_eq(two));
        let small = lanes(bw.cmp_lt(three) & bh.cmp_lt(three)) & if self.filled { 0xf } else { 0 };
        let (px, py) = (
            x0 * i32x4::splat(ONE as i32) + i32x4::splat(HALF as i32),
            y0 * i32x4::splat(ONE as i32) + i32x4::splat(HALF as i32),
        );
        let v = [
            (x[0], y[0]),
            (cw.blend(x[2], x[1]), cw.blend(y[2], y[1])),
            (cw.blend(x[1], x[2]), cw.blend(y[1], y[2])),
        ];
        // Per edge: inside at centres (x0, y0), (x0 + 1, y0), (x0, y0 + 1), (x0 + 1, y0 + 1).
        let inside = |a: (i32x4, i32x4), b: (i32x4, i32x4)| {
            let (dx, dy) = (b.0 - a.0, b.1 - a.1);
            let e00 = dx * (py - a.1) - dy * (px - a.0);
            let (step_x, step_y) = (dy << SUBPIXEL_BITS, dx << SUBPIXEL_BITS);
            let (e10, e01) = (e00 - step_x, e00 + step_y);
            let e11 = e01 - step_x;
            let inclusive = dy.cmp_lt(zero) | (dy.cmp_eq(zero) & dx.cmp_gt(zero));
            [
                e00.cmp_gt(inclusive),
                e10.cmp_gt(inclusive),
                e01.cmp_gt(inclusive),
                e11.cmp_gt(inclusive),
            ]
        };
        let (e0, e1, e2) = (inside(v[1], v[2]), inside(v[2], v[0]), inside(v[0], v[1]));
        let at = |k: usize| e0[k] & e1[k] & e2[k];
        let covers = lanes(at(0) | (at(1) & wide) | (at(2) & tall) | (at(3) & wide & tall));
        let reject = lanes(area.cmp_eq(zero) | culled | empty) | (small & !covers);
        Quad4 {
            exact,
            reject: reject & exact,
            tested: small & exact,
            area: area.to_array(),
            bbox: [x0.to_array(), y0.to_array(), x1.to_array(), y1.to_array()],
        }
    }

    /// The first tests of [`triangle`](Self::triangle), on the vertices' `WinVertex::fixed`
    /// coordinates alone: zero area, culling, no candidate pixel centre in the viewport and
    /// scissor. Returns the doubled signed area and the pixel bounds otherwise.
    #[inline(always)]
    pub(crate) fn triangle_box(&self, f: [(i64, i64); 3]) -> Option<(i64, PixRect)> {
        let area2 = (f[1].0 - f[0].0) * (f[2].1 - f[0].1) - (f[2].0 - f[0].0) * (f[1].1 - f[0].1);
        if area2 == 0 {
            return None;
        }
        // Culling (GL 2.1 §3.5.1) before any further work: the caller culls by the same facing
        // (a clipped polygon's fan triangles share its facing, or are slivers it skips).
        if if area2 > 0 {
            self.cull_ccw
        } else {
            self.cull_cw
        } {
            return None;
        }
        let (minx, maxx) = (
            f[0].0.min(f[1].0).min(f[2].0),
            f[0].0.max(f[1].0).max(f[2].0),
        );
        let (miny, maxy) = (
            f[0].1.min(f[1].1).min(f[2].1),
            f[0].1.max(f[1].1).max(f[2].1),
        );
        // Sub-pixel triangles mostly hold no pixel centre in their box: out before the edges.
        // Pixel x is a candidate if its centre x * ONE + HALF lies in [minx, maxx].
        let lo = |m: i64| (m - HALF + ONE - 1).div_euclid(ONE) as i32;
        let hi = |m: i64| ((m - HALF).div_euclid(ONE) + 1) as i32;
        let bbox = PixRect {
            x0: lo(minx),
            y0: lo(miny),
            x1: hi(maxx),
            y1: hi(maxy),
        }
        .intersect(self.tri_clip);
        if bbox.is_empty() {
            return None;
        }
        Some((area2, bbox))
    }

    /// The rest of [`triangle`](Self::triangle) once [`triangle_box`](Self::triangle_box)
    /// passed (inlined into `PrimBuilder::unclipped`, out of line itself: most triangles of a
    /// dense mesh never get here).
    #[inline(always)]
    pub(crate) fn triangle_setup(
        &self,
        mut w: [WinVertex; 3],
        mut f: [(i64, i64); 3],
        mut area2: i64,
        bbox: PixRect,
        tested: bool,
    ) -> Option<(TriSetup, PixRect, bool)> {
        // Work on a counter-clockwise triangle; the caller swaps the varyings with `swapped`.
        let swapped = area2 < 0;
        if swapped {
            f.swap(1, 2);
            w.swap(1, 2);
            area2 = -area2;
        }
        // The true edge functions (their values are the barycentrics' numerators) and, for
        // coverage, the same with the threshold folded in.
        let raw = tri_edges(&f);
        let edges = coverage_edges(&raw);
        // Tiny triangles (dense meshes) often cover no pixel centre at all: test the few
        // candidates before the planes (and, in the caller, the attribute table and binning).
        // Only when filled: a polygon mode of lines or points draws its edges or vertices.
        if !tested && self.is_tiny(bbox) && !covers_a_centre(&edges, bbox) {
            return None;
        }
        let ref_px = (bbox.x0, bbox.y0);
        let tri = TriSetup {
            edges,
            ref_px,
            ..self.planes(&raw, ref_px, area2, &w)
        };
        Some((tri, bbox, swapped))
    }

    /// The planes of a counter-clockwise triangle (`area2 > 0`) of true edge functions `raw`
    /// ([`tri_edges`]) around pixel `ref_px`: barycentrics `b_i = E_i / area2` in f64, the
    /// planes `sum k_i b_i` in f64 then rounded to f32 (`edges` and `ref_px` of the result are
    /// placeholders). One f64x4 per barycentric plane, lanes (r, dx, dy, 0): each lane does
    /// the scalar operations in the scalar order, so the same bits.
    #[inline(always)]
    fn planes(
        &self,
        raw: &[(Edge, i64); 3],
        ref_px: (i32, i32),
        area2: i64,
        w: &[WinVertex; 3],
    ) -> TriSetup {
        let inv_a = f64x4::splat(1.0 / area2 as f64);
        let bary = raw.map(|(e, _)| {
            f64x4::new([e.at(ref_px.0, ref_px.1) as f64, e.a as f64, e.b as f64, 0.0]) * inv_a
        });
        let plane = |v: f64x4| {
            let v = v.to_array();
            Plane {
                r: v[0] as f32,
                dx: v[1] as f32,
                dy: v[2] as f32,
            }
        };
        let combine = |k: [f32; 3]| {
            let k = k.map(|k| f64x4::splat(f64::from(k)));
            plane(k[0] * bary[0] + k[1] * bary[1] + k[2] * bary[2])
        };
        // q_i = 0 b_0 + .. + (1/w_i) b_i + .. : the zero terms change no bit when 1/w_i > 0
        // (b_i is +0 or non-zero, and so is its product; x + ±0 = x for x non-zero, and
        // +0 + ±0 = +0). 1/w_i is 0 only for w_i = inf (a clipped vertex far out).
        let q = |i: usize| {
            let iw = w[i].inv_w;
            if iw != 0.0 {
                plane(f64x4::splat(f64::from(iw)) * bary[i])
            } else {
                let mut k = [0.0; 3];
                k[i] = iw;
                combine(k)
            }
        };
        let mut z = combine(w.map(|v| v.z));
        if let Some((factor, units)) = self.state.polygon_offset {
            // GL 2.1 §3.5.5: o = m * factor + r * units, m = max(|dz/dx|, |dz/dy|).
            let m = z.dx.abs().max(z.dy.abs());
            z.r += m * factor + DEPTH_UNIT * units;
        }
        TriSetup {
            edges: [Edge { a: 0, b: 0, c: 0 }; 3],
            ref_px,
            q1: q(1),
            q2: q(2),
            s: combine(w.map(|v| v.inv_w)),
            z,
        }
    }

    /// Set up a line between two window vertices (GL 2.1 §3.4.2 non-antialiased wide-line rule:
    /// for an x-major line, each pixel column whose centre lies in the half-open span from the
    /// first endpoint to the second gets `width` pixels vertically centred on the line; a
    /// width of 1 gives the diamond-exit result except next to the endpoints).
    pub(crate) fn line(
        &self,
        a: WinVertex,
        b: WinVertex,
        width_px: f32,
    ) -> Option<(LineSetup, PixRect)> {
        let (dx, dy) = (b.x - a.x, b.y - a.y);
        let x_major = dx.abs() >= dy.abs();
        let (sa, sb) = if x_major {
            ([a.x, a.y], [b.x, b.y])
        } else {
            ([a.y, a.x], [b.y, b.x])
        };
        let dm = sb[0] - sa[0];
        if dm == 0.0 || !dm.is_finite() {
            return None;
        }
        // Columns m whose centre m + 0.5 is in [start, end) (or (end, start] going backwards).
        let range = if dm > 0.0 {
            (to_px((sa[0] - 0.5).ceil()), to_px((sb[0] - 0.5).ceil()))
        } else {
            (
                to_px((sb[0] - 0.5).floor()) + 1,
                to_px((sa[0] - 0.5).floor()) + 1,
            )
        };
        if range.0 >= range.1 {
            return None;
        }
        // NaN widths (f32::clamp keeps NaN) become 1.
        let width = if width_px.is_nan() {
            1
        } else {
            width_px.round().clamp(1.0, MAX_POINT_SIZE) as i32
        };
        let setup = LineSetup {
            x_major,
            start: sa,
            slope: (sb[1] - sa[1]) / dm,
            inv_len_major: 1.0 / dm,
            major_range: range,
            width,
            z: [a.z, b.z],
            inv_w: [a.inv_w, b.inv_w],
        };
        let m0 = setup.minor_start(range.0);
        let m1 = setup.minor_start(range.1 - 1);
        let minor = (m0.min(m1), m0.max(m1) + width);
        let bbox = if x_major {
            PixRect {
                x0: range.0,
                x1: range.1,
                y0: minor.0,
                y1: minor.1,
            }
        } else {
            PixRect {
                x0: minor.0,
                x1: minor.1,
                y0: range.0,
                y1: range.1,
            }
        };
        let bbox = bbox.intersect(if width > 1 {
            self.wide_clip
        } else {
            self.tri_clip
        });
        (!bbox.is_empty()).then_some((setup, bbox))
    }

    /// Set up a point (GL 2.1 §3.3.1 non-antialiased points: a square of the rounded size,
    /// centred on the pixel-grid point nearest the vertex as the spec's formula gives).
    pub(crate) fn point(&self, v: WinVertex, size: f32) -> Option<(PointSetup, PixRect)> {
        let s = if size.is_nan() {
            1.0
        } else {
            size.round().clamp(1.0, MAX_POINT_SIZE)
        };
        let x0 = to_px((v.x - s * 0.5 + 0.5).floor());
        let y0 = to_px((v.y - s * 0.5 + 0.5).floor());
        let si = s as i32;
        let bbox = PixRect {
            x0,
            y0,
            x1: x0.saturating_add(si),
            y1: y0.saturating_add(si),
        };
        let bbox = bbox.intersect(self.wide_clip);
        let setup = PointSetup {
            center: [v.x, v.y],
            size: s,
            z: v.z,
            inv_w: v.inv_w,
        };
        (!bbox.is_empty()).then_some((setup, bbox))
    }
}

#[cfg(test)]
mod tests {
    use super::{Prim, to_fixed};

    /// Every set-up primitive is copied into its pass's list and read back by each tile it
    /// touches (1M-triangle meshes: a record per triangle). Keep it within 160 bytes (three
    /// edges of 24 bytes with the tie threshold folded into `c`, four planes, the box).
    #[test]
    fn primitive_records_stay_small() {
        assert!(
            std::mem::size_of::<Prim>() <= 160,
            "{}",
            std::mem::size_of::<Prim>()
        );
    }

    /// The one-pixel candidate test agrees with the edge walk's `E >= 0` on the coverage edges
    /// (ties on shared edges and vertices included), both windings, for boxes of up to four
    /// centres.
    #[test]
    fn tiny_candidate_test_matches_the_edge_functions() {
        use super::{PixRect, coverage_edges, covers_a_centre, tiny_covers_a_centre, tri_edges};
        let mut seed = 99u32;
        let mut next = move |n: i64| {
            seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            (seed >> 8) as i64 % n
        };
        let mut covered = 0;
        for k in 0..200_000 {
            // Vertices around pixel (5, 7) in 1/256 steps, on the pixel centre's lines often.
            let coord = |next: &mut dyn FnMut(i64) -> i64, base: i64| {
                let d = if next(4) == 0 { 128 } else { next(3 * 256) };
                base * 256 + d - 256
            };
            let mut f: [(i64, i64); 3] =
                std::array::from_fn(|_| (coord(&mut next, 5), coord(&mut next, 7)));
            let area2 =
                (f[1].0 - f[0].0) * (f[2].1 - f[0].1) - (f[2].0 - f[0].0) * (f[1].1 - f[0].1);
            if area2 == 0 {
                continue;
            }
            if area2 < 0 {
                f.swap(1, 2);
            }
            let (w, h) = [(1, 1), (2, 1), (1, 2), (2, 2), (4, 1)][k % 5];
            let r = PixRect {
                x0: 5,
                y0: 7,
                x1: 5 + w,
                y1: 7 + h,
            };
            let want = covers_a_centre(&coverage_edges(&tri_edges(&f)), r);
            assert_eq!(tiny_covers_a_centre(&f, r), want, "{f:?} {r:?}");
            covered += usize::from(want && w * h == 1);
        }
        assert!(covered > 1000, "{covered}");
    }

    /// A plan whose fragment kernel reads `varyings` (source, components), for set-up alone.
    fn plan_of(varyings: &[(super::InSource, usize)]) -> super::IoPlan {
        let mut at = 0;
        super::IoPlan {
            fs_inputs: varyings.iter().map(|v| v.0).collect(),
            varying_at: varyings
                .iter()
                .map(|&(_, n)| {
                    at += 3 * n;
                    (at - 3 * n, n)
                })
                .collect(),
            attr_floats: at,
            vs_position: Some(0),
            vs_point_size: None,
            vs_clip_vertex: None,
            vs_colors: Vec::new(),
            fs_color: Some(0),
            fs_depth: None,
        }
    }

    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> u64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            self.0 >> 33
        }
        fn below(&mut self, n: i64) -> i64 {
            (self.next() % n as u64) as i64
        }
        /// Mostly ordinary values, sometimes zeros of both signs, huge, tiny or non-finite.
        fn float(&mut self) -> f32 {
            match self.below(40) {
                0 => 0.0,
                1 => -0.0,
                2 => f32::NAN,
                3 => f32::INFINITY,
                4 => 1e-30,
                5 => -3e33,
                _ => (self.below(1 << 20) as f32 / (1 << 16) as f32 - 8.0) * 1.37,
            }
        }
    }

    /// The planes as set-up computed them before they went to f64x4 lanes: one f64 sum per
    /// plane and component, every term included.
    fn reference_planes(
        raw: &[(super::Edge, i64); 3],
        ref_px: (i32, i32),
        area2: i64,
        w: &[super::WinVertex; 3],
        polygon_offset: Option<(f32, f32)>,
    ) -> [super::Plane; 4] {
        let inv_a = 1.0 / area2 as f64;
        let bary: [[f64; 3]; 3] = raw.map(|(e, _)| {
            [
                e.at(ref_px.0, ref_px.1) as f64 * inv_a,
                e.a as f64 * inv_a,
                e.b as f64 * inv_a,
            ]
        });
        let combine = |k: [f64; 3]| {
            let v = |c: usize| k[0] * bary[0][c] + k[1] * bary[1][c] + k[2] * bary[2][c];
            super::Plane {
                r: v(0) as f32,
                dx: v(1) as f32,
                dy: v(2) as f32,
            }
        };
        let iw = w.map(|v| v.inv_w as f64);
        let mut z = combine(w.map(|v| v.z as f64));
        if let Some((factor, units)) = polygon_offset {
            let m = z.dx.abs().max(z.dy.abs());
            z.r += m * factor + super::DEPTH_UNIT * units;
        }
        [
            combine([0.0, iw[1], 0.0]),
            combine([0.0, 0.0, iw[2]]),
            combine(iw),
            z,
        ]
    }

    /// The f64x4 planes, with the zero terms of q1 and q2 left out, give the very bits of the
    /// full scalar sums, for any 1/w (0 for w = inf, huge for tiny w) and depth.
    #[test]
    fn lane_planes_match_the_scalar_sums() {
        use crate::state::RasterState;
        let mut rng = Rng(5);
        let plan = plan_of(&[]);
        for k in 0..60_000 {
            let state = RasterState {
                polygon_offset: (k % 3 == 0).then(|| (rng.float(), rng.float())),
                ..RasterState::default()
            };
            let ctx = super::SetupCtx::new(&state, &plan, (64, 64));
            // Vertices of a few pixels to the whole fixed-point range.
            let scale = [1 << 6, 1 << 10, 1 << 16, 1 << 28][k % 4];
            let mut f: [(i64, i64); 3] = std::array::from_fn(|_| {
                (rng.below(2 * scale) - scale, rng.below(2 * scale) - scale)
            });
            let mut area2 =
                (f[1].0 - f[0].0) * (f[2].1 - f[0].1) - (f[2].0 - f[0].0) * (f[1].1 - f[0].1);
            if area2 == 0 {
                continue;
            }
            if area2 < 0 {
                f.swap(1, 2);
                area2 = -area2;
            }
            let raw = super::tri_edges(&f);
            let ref_px = (
                (f[0].0 >> 8) as i32 + rng.below(3) as i32,
                (f[0].1 >> 8) as i32 - rng.below(3) as i32,
            );
            let inv_w = |r: &mut Rng| match r.below(8) {
                0 => 0.0,
                1 => 1e30,
                2 => 1e-30,
                _ => r.below(1 << 20) as f32 / (1 << 18) as f32 + 1e-3,
            };
            let w: [super::WinVertex; 3] = std::array::from_fn(|_| super::WinVertex {
                x: 0.0,
                y: 0.0,
                z: rng.float(),
                inv_w: inv_w(&mut rng),
            });
            let t = ctx.planes(&raw, ref_px, area2, &w);
            let want = reference_planes(&raw, ref_px, area2, &w, state.polygon_offset);
            for (got, want) in [t.q1, t.q2, t.s, t.z].iter().zip(&want) {
                let bits = |p: &super::Plane| [p.r, p.dx, p.dy].map(f32::to_bits);
                assert_eq!(bits(got), bits(want), "{f:?} {w:?} {ref_px:?}");
            }
        }
    }

    /// The attribute table as set-up wrote it before (component by component, only the `3 n`
    /// floats of each varying).
    fn reference_attrs(
        ctx: &super::SetupCtx<'_>,
        verts: [&[[f32; 4]]; 3],
        provoking: &[[f32; 4]],
        front: bool,
    ) -> Vec<f32> {
        const MISSING: [f32; 4] = [0.0, 0.0, 0.0, 1.0];
        let mut out = Vec::new();
        for a in &ctx.varyings {
            let slot = if front { a.front } else { a.back };
            let val = |v: &[[f32; 4]]| match slot {
                Some(s) => v.get(s).copied().unwrap_or(MISSING),
                None => MISSING,
            };
            let (v0, v1, v2) = if a.flat {
                let p = val(provoking);
                (p, p, p)
            } else {
                (val(verts[0]), val(verts[1]), val(verts[2]))
            };
            for c in 0..a.n {
                out.extend([v0[c], v1[c] - v0[c], v2[c] - v0[c]]);
            }
        }
        out
    }

    /// Whole 12-float groups cut back to `3 n`, from f32x4 differences: the same table, bit
    /// for bit, after what was already in the arena; missing and flat varyings, both faces.
    #[test]
    fn attribute_tables_match_the_component_loop() {
        use super::InSource;
        use crate::state::RasterState;
        let mut rng = Rng(11);
        let state = RasterState::default();
        let srcs = [
            InSource::Varying {
                front: Some(1),
                back: Some(1),
                flat: false,
            },
            InSource::Varying {
                front: Some(2),
                back: Some(3),
                flat: false,
            },
            InSource::Varying {
                front: Some(3),
                back: None,
                flat: true,
            },
            InSource::Varying {
                front: Some(9),
                back: Some(0),
                flat: false,
            },
        ];
        for k in 0..4000 {
            let m = 1 + k % 5;
            let vars: Vec<(InSource, usize)> = (0..m)
                .map(|_| (srcs[rng.below(4) as usize], 1 + rng.below(4) as usize))
                .collect();
            let plan = plan_of(&vars);
            let ctx = super::SetupCtx::new(&state, &plan, (8, 8));
            let v: Vec<Vec<[f32; 4]>> = (0..4)
                .map(|_| {
                    (0..4)
                        .map(|_| std::array::from_fn(|_| rng.float()))
                        .collect()
                })
                .collect();
            let front = k % 2 == 0;
            let mut arena: Vec<f32> = (0..k % 7).map(|i| i as f32).collect();
            let before = arena.clone();
            let at = ctx.push_attrs(&mut arena, [&v[0], &v[1], &v[2]], &v[3], front);
            assert_eq!(at as usize, before.len());
            let mut want = before;
            want.extend(reference_attrs(&ctx, [&v[0], &v[1], &v[2]], &v[3], front));
            assert_eq!(arena.len(), want.len());
            assert_eq!(plan.attr_floats, want.len() - at as usize);
            let bits = |a: &[f32]| a.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&arena), bits(&want), "{vars:?}");
        }
    }

    /// `classify4` answers like `triangle_box` and `misses_every_centre` wherever it answers,
    /// and answers for every triangle spanning under 2^15 sub-pixels: all windings, culling
    /// and fill modes, boxes clipped by the viewport, vertices anywhere in the fixed-point
    /// range, centres on edges and vertices.
    #[test]
    fn four_lane_tests_match_the_scalar_ones() {
        use crate::state::{Face, FrontFace, PolygonMode, RasterState, Rect};
        use wide::i32x4;
        let mut rng = Rng(3);
        let plan = plan_of(&[]);
        let (mut answered, mut kept, mut tested) = (0, 0, 0);
        for k in 0..40_000 {
            let state = RasterState {
                viewport: Rect::new(rng.below(20) as i32 - 10, 3, 50, 40),
                cull: [
                    None,
                    Some(Face::Back),
                    Some(Face::Front),
                    Some(Face::FrontAndBack),
                ][(k / 7) % 4],
                front_face: if k % 3 == 0 {
                    FrontFace::Cw
                } else {
                    FrontFace::Ccw
                },
                polygon_mode: if k % 13 == 0 {
                    (PolygonMode::Fill, PolygonMode::Line)
                } else {
                    (PolygonMode::Fill, PolygonMode::Fill)
                },
                ..RasterState::default()
            };
            let ctx = super::SetupCtx::new(&state, &plan, (48, 40));
            let tri: [[(i64, i64); 3]; 4] = std::array::from_fn(|l| {
                let (span, base) = match (k + l) % 6 {
                    0..=2 => (3 * 256, 256 * rng.below(50)),
                    3 => (40 * 256, 256 * rng.below(50)),
                    4 => ((1 << 15) + rng.below(4) - 2, 256 * rng.below(50)),
                    _ => (1 << 28, 0),
                };
                let c = |r: &mut Rng| {
                    // On pixel centres often.
                    let d = if r.below(3) == 0 {
                        128 + 256 * r.below(3)
                    } else {
                        r.below(span)
                    };
                    (base + d - span / 2).clamp(-(1 << 28), 1 << 28)
                };
                std::array::from_fn(|_| (c(&mut rng), c(&mut rng)))
            });
            let lanes = |c: usize| {
                std::array::from_fn::<_, 3, _>(|v| {
                    i32x4::new(std::array::from_fn(|l| {
                        let p = tri[l][v];
                        (if c == 0 { p.0 } else { p.1 }) as i32
                    }))
                })
            };
            let q = ctx.classify4(lanes(0), lanes(1));
            for (l, f) in tri.iter().enumerate() {
                let bit = 1 << l;
                let xs = f.map(|p| p.0);
                let ys = f.map(|p| p.1);
                let span = |v: [i64; 3]| v.iter().max().unwrap() - v.iter().min().unwrap();
                let small = span(xs) < 1 << 15 && span(ys) < 1 << 15;
                assert_eq!(q.exact & bit != 0, small, "{f:?}");
                if !small {
                    continue;
                }
                answered += 1;
                let boxed = ctx.triangle_box(*f);
                let want = boxed.filter(|&(area2, bbox)| !ctx.misses_every_centre(*f, area2, bbox));
                // Rejected by the lanes: by the box tests or, for a small box, its centres.
                if q.reject & bit != 0 {
                    assert!(want.is_none(), "{f:?} {state:?}");
                    continue;
                }
                let Some((area2, bbox)) = boxed else {
                    panic!("kept by the lanes, not by triangle_box: {f:?} {state:?}");
                };
                assert_eq!(i64::from(q.area[l]), area2, "{f:?}");
                let b = super::PixRect {
                    x0: q.bbox[0][l],
                    y0: q.bbox[1][l],
                    x1: q.bbox[2][l],
                    y1: q.bbox[3][l],
                };
                assert_eq!(b, bbox, "{f:?}");
                if q.tested & bit != 0 {
                    // Its centre was found covered: no scalar test left to run.
                    tested += 1;
                    assert!(b.x1 - b.x0 <= 2 && b.y1 - b.y0 <= 2, "{b:?}");
                    assert!(ctx.filled && want.is_some(), "{f:?} {state:?}");
                } else {
                    // Filled boxes of up to 2 x 2 pixels are always tested in the lanes.
                    let small = b.x1 - b.x0 <= 2 && b.y1 - b.y0 <= 2;
                    assert!(!(ctx.filled && small), "{f:?}");
                }
                kept += usize::from(want.is_some());
            }
        }
        assert!(
            answered > 80_000 && kept > 20_000 && tested > 1_000,
            "{answered} {kept} {tested}"
        );
    }

    /// The window transform of four positions in lanes is the scalar one, bit for bit.
    #[test]
    fn four_lane_window_transform_matches_apply() {
        use crate::state::{RasterState, Rect};
        use wide::f32x4;
        let mut rng = Rng(17);
        for k in 0..5000 {
            let state = RasterState {
                viewport: Rect::new(rng.below(100) as i32 - 50, 7, 1 + k as u32 % 999, 333),
                depth_range: (rng.float(), rng.float()),
                ..RasterState::default()
            };
            let t = super::ToWindow::new(&state);
            let p: [[f32; 4]; 4] = std::array::from_fn(|_| std::array::from_fn(|_| rng.float()));
            let [x, y, z, w] = f32x4::transpose(p.map(f32x4::new));
            let lanes = t.apply4(x, y, z, w).map(f32x4::to_array);
            for (l, p) in p.iter().enumerate() {
                let v = t.apply(*p);
                let want = [v.x, v.y, v.z, v.inv_w].map(f32::to_bits);
                let got = [0, 1, 2, 3].map(|c| lanes[c][l].to_bits());
                assert_eq!(got, want, "{p:?}");
            }
        }
    }

    #[test]
    fn fixed_point_rounds_half_to_even() {
        // 1/512 is half a sub-pixel step: ties go to the even step.
        assert_eq!(to_fixed(1.0 / 512.0), 0);
        assert_eq!(to_fixed(3.0 / 512.0), 2);
        assert_eq!(to_fixed(-3.0 / 512.0), -2);
        for k in -100_000..100_000 {
            let v = k as f32 * 0.013_7;
            assert_eq!(to_fixed(v), (v * 256.0).round_ties_even() as i64, "{v}");
        }
        // Around the fast path's bound (2^21 sub-pixels) and 2^22, both signs.
        for base in [(1 << 21) as f32, (1 << 22) as f32] {
            for k in -64..64 {
                let v = (base + k as f32 * 0.25) / 256.0;
                for v in [v, -v] {
                    let want = ((v * 256.0).round_ties_even() as i64).clamp(-(1 << 28), 1 << 28);
                    assert_eq!(to_fixed(v), want, "{v}");
                }
            }
        }
        assert_eq!(to_fixed(f32::NAN), 0);
        // The three-vertex form agrees, fast path or not.
        let vert = |x: f32, y: f32| super::WinVertex {
            x,
            y,
            z: 0.0,
            inv_w: 1.0,
        };
        for (a, b) in [
            (0.3, 8191.99),
            (8192.5, -3.0),
            (f32::NAN, 1.0),
            (-8191.7, 1e9),
        ] {
            let w = [vert(a, b), vert(b, a), vert(a * 0.5, b * 0.25)];
            assert_eq!(super::fixed3(&w), w.map(|v| v.fixed()), "{a} {b}");
        }
        assert_eq!(to_fixed(1e30), 1 << 28);
    }
}
