//! The four-lane fast path for the common lookups: 1D and 2D textures (not cube faces, not 3D),
//! REPEAT or CLAMP_TO_EDGE on each used axis, any of the NEAREST/LINEAR magnification and six
//! minification filters, no depth comparison, and one level choice shared by the quad's four
//! lanes (λ is computed once per quad, so that is the rule for fragment lookups without a
//! per-lane bias).
//!
//! It computes exactly what the general path ([`super::filter`]) computes — the same f32
//! operations in the same order, so the results are bit-identical (the kernel tests compare the
//! two on random inputs) — but lane-parallel: the coordinate, wrap and weight arithmetic runs on
//! `[f32; 4]` / `[i32; 4]` with selects instead of branches (so it compiles to SSE), each mode
//! decision (filter, wrap per axis, power-of-two size) is taken once per quad outside the lane
//! loops, and the per-level sizes come precomputed from the texture unit's cache
//! ([`super::cache`]). Anything else returns `false` and the caller takes the general path.

use super::complete::Levels;
use super::filter::{Pick, lerp4, pick_in};
use super::lod::{lambda_matters, lambdas_2d};
use super::{Lod, SamplerParams, Texture, Wrap, expand_texel};
use crate::abi::SamplerKind;

/// Size of one level of face 0, as the fast path reads it.
#[derive(Clone, Copy, Debug)]
struct Geom {
    /// Texels along s and t (t: 1 for a 1D lookup) and the same as f32.
    w: i32,
    h: i32,
    wf: f32,
    hf: f32,
    /// `size − 1` when the size is a power of two (REPEAT wraps with a mask), else `None`.
    wmask: Option<i32>,
    hmask: Option<i32>,
    /// Row stride in texels (the image's own width).
    row: i32,
}

/// How one used axis wraps on the fast path.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Axis {
    Repeat,
    Edge,
}

/// The fast path's view of a texture for one lookup dimensionality (1 or 2).
#[derive(Clone, Debug)]
pub(super) struct Plan {
    base: usize,
    q: usize,
    two_d: bool,
    s: Axis,
    t: Axis,
    /// The level choice when λ cannot change it (LINEAR/LINEAR, NEAREST/NEAREST).
    fixed: Option<Pick>,
    /// (w_t, h_t) of level_base for λ, h_t = 0 in 1D (`LevelView::scale`).
    scale: [f32; 2],
    params: SamplerParams,
    /// `TEXTURE_BORDER_COLOR` in the base format. REPEAT and CLAMP_TO_EDGE never read the
    /// border; a texel fetch that misses (impossible by construction) reads it, as the general
    /// path would.
    border: [f32; 4],
    /// Levels base..=q.
    geoms: Vec<Geom>,
}

impl Plan {
    /// The plan for `tex` as `check` found it (`levels`), or `None` if the lookup is not one
    /// the fast path covers.
    pub(super) fn new(tex: &Texture, kind: SamplerKind, levels: &Levels<'_>) -> Option<Plan> {
        let p = &tex.params;
        // Cube faces are 2D, but a quad may read several: the cube path handles them.
        if kind == SamplerKind::Cube {
            return None;
        }
        let axis = |w: Wrap| match w {
            Wrap::Repeat => Some(Axis::Repeat),
            Wrap::ClampToEdge => Some(Axis::Edge),
            _ => None,
        };
        let two_d = match levels.dims {
            1 => false,
            2 => true,
            _ => return None,
        };
        let s = axis(p.wrap_s)?;
        let t = if two_d { axis(p.wrap_t)? } else { Axis::Edge };
        let mask = |n: i32| (n > 0 && n & (n - 1) == 0).then_some(n - 1);
        let geoms = (levels.base..=levels.q)
            .map(|level| {
                let v = levels.image(0, level);
                // Sizes within the exact range of the integer conversions, texel indices in
                // i32 (both far beyond GL's 4096 limit).
                let limit = INT_RANGE as i32 / 2;
                let fits = v.width <= limit
                    && v.height <= limit
                    && (v.row() as u64) * (v.height as u64) <= i32::MAX as u64;
                fits.then(|| Geom {
                    w: v.width,
                    h: v.height,
                    wf: v.width as f32,
                    hf: v.height as f32,
                    wmask: mask(v.width),
                    hmask: mask(v.height),
                    row: v.row() as i32,
                })
            })
            .collect::<Option<Vec<_>>>()?;
        // λ cannot change the result (`lod::lambda_matters`): `lod::lambdas` gives 0 and the
        // pick is always this one.
        let fixed = (!lambda_matters(p.min_filter, p.mag_filter))
            .then(|| pick_in(p, levels.base, levels.q, 0.0));
        let base = geoms.first()?;
        let scale = [base.wf, if two_d { base.hf } else { 0.0 }];
        Some(Plan {
            base: levels.base,
            q: levels.q,
            two_d,
            s,
            t,
            fixed,
            scale,
            params: *p,
            border: expand_texel(tex.format, p.border_color),
            geoms,
        })
    }

    /// Sample the quad (`sample_quad`'s `coords` and `lod`, the unit's `unit_bias`) into
    /// `out`, or return `false` (nothing written) when the lanes do not share one level choice.
    /// The caller has excluded depth comparison and does the depth-texture expansion.
    #[inline]
    pub(super) fn sample_quad(
        &self,
        tex: &Texture,
        unit_bias: f32,
        coords: &[[f32; 4]; 4],
        lod: Lod,
        out: &mut [[f32; 4]; 4],
    ) -> bool {
        let s = [coords[0][0], coords[1][0], coords[2][0], coords[3][0]];
        let t = [coords[0][1], coords[1][1], coords[2][1], coords[3][1]];
        self.sample_quad_st(tex, unit_bias, &s, &t, lod, out)
    }

    /// [`Plan::sample_quad`] from the s and t coordinates of the four lanes (SoA; `t` is
    /// ignored by a 1D lookup).
    #[inline]
    pub(super) fn sample_quad_st(
        &self,
        tex: &Texture,
        unit_bias: f32,
        s: &[f32; 4],
        t: &[f32; 4],
        lod: Lod,
        out: &mut [[f32; 4]; 4],
    ) -> bool {
        let s = *s;
        let t = if self.two_d { *t } else { [0.0; 4] };
        let pk = match self.fixed {
            Some(pk) => pk,
            None => {
                // The general path's λ (same value, see `lambdas_2d`).
                let lambdas = lambdas_2d(lod, &s, &t, self.scale, &self.params, unit_bias);
                let pk = pick_in(&self.params, self.base, self.q, lambdas[0]);
                let same = lambdas[1..]
                    .iter()
                    .all(|l| l.to_bits() == lambdas[0].to_bits());
                if !same
                    && lambdas[1..]
                        .iter()
                        .any(|&l| pick_in(&self.params, self.base, self.q, l) != pk)
                {
                    return false;
                }
                pk
            }
        };
        self.sample_pick(tex, pk, &s, &t, out)
    }

    /// The quad's lookup with the level choice `pk` shared by its lanes.
    #[inline(always)]
    fn sample_pick(
        &self,
        tex: &Texture,
        pk: Pick,
        s: &[f32; 4],
        t: &[f32; 4],
        out: &mut [[f32; 4]; 4],
    ) -> bool {
        let chain = match tex.faces.first() {
            Some(c) => c,
            None => return false,
        };
        let level = |d: usize| -> Option<(&Geom, &[[f32; 4]])> {
            let g = self.geoms.get(d.checked_sub(self.base)?)?;
            let img = chain.get(d)?.as_ref()?;
            Some((g, &img.texels))
        };
        let Some((g1, t1)) = level(pk.d1) else {
            return false;
        };
        // What does not depend on the level: the finite coordinate, and its fraction for
        // REPEAT.
        let s = self.s.prepare(s);
        let t = if self.two_d {
            self.t.prepare(t)
        } else {
            [0.0; 4]
        };
        if pk.f == 0.0 {
            *out = self.level(g1, t1, pk.linear, &s, &t);
            return true;
        }
        let Some((g2, t2)) = level(pk.d2) else {
            return false;
        };
        let lo = self.level(g1, t1, pk.linear, &s, &t);
        let hi = self.level(g2, t2, pk.linear, &s, &t);
        let f = pk.f;
        *out = [
            lerp4(lo[0], hi[0], f),
            lerp4(lo[1], hi[1], f),
            lerp4(lo[2], hi[2], f),
            lerp4(lo[3], hi[3], f),
        ];
        true
    }

    /// NEAREST or LINEAR of the four lanes on one level, from coordinates prepared by
    /// [`Axis::prepare`]. Each lane is written out (not a loop) so the lanes stay in registers.
    #[inline(always)]
    fn level(
        &self,
        g: &Geom,
        texels: &[[f32; 4]],
        linear: bool,
        s: &[f32; 4],
        t: &[f32; 4],
    ) -> [[f32; 4]; 4] {
        let tx = Texels {
            texels,
            border: &self.border,
        };
        if linear {
            let (i0, i1, a) = axis_linear(s, g.wf, g.w, g.wmask, self.s);
            if !self.two_d {
                return [
                    lerp4(tx.fetch(i0[0]), tx.fetch(i1[0]), a[0]),
                    lerp4(tx.fetch(i0[1]), tx.fetch(i1[1]), a[1]),
                    lerp4(tx.fetch(i0[2]), tx.fetch(i1[2]), a[2]),
                    lerp4(tx.fetch(i0[3]), tx.fetch(i1[3]), a[3]),
                ];
            }
            let (j0, j1, b) = axis_linear(t, g.hf, g.h, g.hmask, self.t);
            let (mut k00, mut k10, mut k01, mut k11) = ([0i32; 4], [0i32; 4], [0i32; 4], [0i32; 4]);
            for l in 0..4 {
                let (r0, r1) = (j0[l] * g.row, j1[l] * g.row);
                (k00[l], k10[l]) = (r0 + i0[l], r0 + i1[l]);
                (k01[l], k11[l]) = (r1 + i0[l], r1 + i1[l]);
            }
            let k = [k00, k10, k01, k11];
            [
                tx.bilinear(&k, 0, a[0], b[0]),
                tx.bilinear(&k, 1, a[1], b[1]),
                tx.bilinear(&k, 2, a[2], b[2]),
                tx.bilinear(&k, 3, a[3], b[3]),
            ]
        } else {
            let i = axis_nearest(s, g.wf, g.w, g.wmask, self.s);
            if !self.two_d {
                return [
                    tx.fetch(i[0]),
                    tx.fetch(i[1]),
                    tx.fetch(i[2]),
                    tx.fetch(i[3]),
                ];
            }
            let j = axis_nearest(t, g.hf, g.h, g.hmask, self.t);
            let mut k = [0i32; 4];
            for l in 0..4 {
                k[l] = j[l] * g.row + i[l];
            }
            [
                tx.fetch(k[0]),
                tx.fetch(k[1]),
                tx.fetch(k[2]),
                tx.fetch(k[3]),
            ]
        }
    }
}

/// One level's texels and the border a missing index reads.
#[derive(Clone, Copy)]
struct Texels<'a> {
    texels: &'a [[f32; 4]],
    border: &'a [f32; 4],
}

impl Texels<'_> {
    /// The texel at index `k`. Indices are in range by construction (and < 2³¹, see
    /// `Plan::new`); a miss would read the border rather than panic.
    #[inline(always)]
    fn fetch(self, k: i32) -> [f32; 4] {
        *self.texels.get(k as u32 as usize).unwrap_or(self.border)
    }

    /// Lane `l` of LINEAR in 2D from the tap indices `k` = [k00, k10, k01, k11]
    /// (`filter::quad_linear_2d`: rows blended by α, then the two rows by β).
    #[inline(always)]
    fn bilinear(self, k: &[[i32; 4]; 4], l: usize, a: f32, b: f32) -> [f32; 4] {
        let top = lerp4(self.fetch(k[0][l]), self.fetch(k[1][l]), a);
        let bottom = lerp4(self.fetch(k[2][l]), self.fetch(k[3][l]), a);
        lerp4(top, bottom, b)
    }
}

impl Axis {
    /// The level-independent part of the wrap: the coordinate with non-finite values read as
    /// 0, and for REPEAT its fraction f − ⌊f⌋ (`filter::fract`).
    #[inline(always)]
    fn prepare(self, x: &[f32; 4]) -> [f32; 4] {
        let x = finite4(x);
        match self {
            Axis::Repeat => fract4(&x),
            Axis::Edge => x,
        }
    }
}

/// A non-finite coordinate reads as 0 (as in the general path).
#[inline(always)]
fn finite4(x: &[f32; 4]) -> [f32; 4] {
    let mut r = [0.0f32; 4];
    for l in 0..4 {
        r[l] = if x[l].is_finite() { x[l] } else { 0.0 };
    }
    r
}

/// 1.5 · 2²³: adding it to an f32 of magnitude ≤ 2²² rounds it to an integer whose value sits
/// in the low mantissa bits (`bits − 0x4B40_0000`).
const MAGIC: f32 = 12_582_912.0;
const MAGIC_BITS: i32 = 0x4B40_0000;
/// 2²³: every f32 at least this large in magnitude is an integer.
const TWO_23: f32 = 8_388_608.0;
/// Bound of the integer conversions: |x| ≤ 2²² (the fast path's sizes are far below it).
pub(super) const INT_RANGE: f32 = 4_194_304.0;

/// `filter::floor` with no float-to-int conversion (Rust's saturating `as` does not vectorise
/// on SSE2): the same value for every input, +0 for a zero result as there (the unit tests
/// check bit equality). For |x| < 2²³, (|x| + 2²³) − 2²³ rounds |x| to an integer exactly;
/// with x's sign back that is x rounded, one less if it rounded up; `+ 0.0` turns −0 into +0.
#[inline(always)]
pub(super) fn floor_sel(x: f32) -> f32 {
    let r = ((x.abs() + TWO_23) - TWO_23).copysign(x);
    let fl = if r > x { r - 1.0 } else { r } + 0.0;
    if x.abs() < TWO_23 { fl } else { x }
}

/// `filter::ifloor` for |x| ≤ 2²² (the caller clamps), with no float-to-int conversion: the
/// rounded value comes out of the bits of x + 1.5 · 2²³, one less if it rounded up.
#[inline(always)]
pub(super) fn ifloor_sel(x: f32) -> i32 {
    let m = x + MAGIC;
    let i = m.to_bits() as i32 - MAGIC_BITS;
    if m - MAGIC > x { i - 1 } else { i }
}

/// f − ⌊f⌋ (`filter::fract`).
#[inline(always)]
fn fract4(x: &[f32; 4]) -> [f32; 4] {
    let mut r = [0.0f32; 4];
    for l in 0..4 {
        r[l] = x[l] - floor_sel(x[l]);
    }
    r
}

/// `filter::wrap_nearest` for REPEAT or CLAMP_TO_EDGE on four lanes, `x` prepared by
/// [`Axis::prepare`] (REPEAT: the fraction).
#[inline(always)]
fn axis_nearest(x: &[f32; 4], n: f32, size: i32, mask: Option<i32>, axis: Axis) -> [i32; 4] {
    let mut i = [0i32; 4];
    match axis {
        Axis::Repeat => {
            let fr = x;
            for l in 0..4 {
                i[l] = ifloor_sel(fr[l] * n);
            }
            // frac(s)·size ∈ [0, size]: only `size` itself wraps (to 0).
            match mask {
                Some(m) => {
                    for v in &mut i {
                        *v &= m;
                    }
                }
                None => {
                    for v in &mut i {
                        *v = if *v >= size { 0 } else { *v };
                    }
                }
            }
        }
        Axis::Edge => {
            for l in 0..4 {
                // Clamping u to ±2²² first changes nothing once ⌊u⌋ is clamped to the size.
                let u = (x[l] * n).clamp(-INT_RANGE, INT_RANGE);
                i[l] = ifloor_sel(u).clamp(0, size - 1);
            }
        }
    }
    i
}

/// `filter::wrap_linear` for REPEAT or CLAMP_TO_EDGE on four lanes: (i0, i1, α), `x`
/// prepared by [`Axis::prepare`].
#[inline(always)]
fn axis_linear(
    x: &[f32; 4],
    n: f32,
    size: i32,
    mask: Option<i32>,
    axis: Axis,
) -> ([i32; 4], [i32; 4], [f32; 4]) {
    let mut u = [0.0f32; 4];
    match axis {
        Axis::Repeat => {
            for l in 0..4 {
                u[l] = x[l] * n;
            }
        }
        Axis::Edge => {
            for l in 0..4 {
                u[l] = (x[l] * n).clamp(0.5, n - 0.5);
            }
        }
    }
    let (mut i0, mut i1, mut a) = ([0i32; 4], [0i32; 4], [0.0f32; 4]);
    for l in 0..4 {
        let xm = u[l] - 0.5;
        i0[l] = ifloor_sel(xm);
        a[l] = xm - i0[l] as f32;
    }
    match (axis, mask) {
        // i0 ∈ [−1, size − 1], i0 + 1 ∈ [0, size].
        (Axis::Repeat, Some(m)) => {
            for l in 0..4 {
                i1[l] = (i0[l] + 1) & m;
                i0[l] &= m;
            }
        }
        (Axis::Repeat, None) => {
            for l in 0..4 {
                let w0 = if i0[l] < 0 { i0[l] + size } else { i0[l] };
                let n1 = w0 + 1;
                i0[l] = w0;
                i1[l] = if n1 >= size { n1 - size } else { n1 };
            }
        }
        (Axis::Edge, _) => {
            for l in 0..4 {
                i1[l] = (i0[l] + 1).min(size - 1);
            }
        }
    }
    (i0, i1, a)
}

#[cfg(test)]
mod tests {
    use super::{INT_RANGE, floor_sel, ifloor_sel};
    use crate::abi::SamplerKind;
    use crate::texture::cache::Info;
    use crate::texture::filter::{floor, ifloor};
    use crate::texture::{
        BaseFormat, Image, Lod, MagFilter, MinFilter, SamplerParams, Texture, TextureTarget, Wrap,
        build_mipmaps,
    };

    /// The cases the fast path is for do take it (so the kernel tests comparing `sample_quad`
    /// with the general path exercise it): every filter pair, REPEAT and CLAMP_TO_EDGE,
    /// 1D and 2D, power-of-two and other sizes, for a quad with one λ; and the cases it is not
    /// for do not get a plan.
    #[test]
    fn common_lookups_take_the_fast_path() {
        let mins = [
            MinFilter::Nearest,
            MinFilter::Linear,
            MinFilter::NearestMipmapNearest,
            MinFilter::LinearMipmapNearest,
            MinFilter::NearestMipmapLinear,
            MinFilter::LinearMipmapLinear,
        ];
        let mut taken = 0;
        for (kind, (w, h)) in [
            (SamplerKind::D2, (16, 8)),
            (SamplerKind::D2, (12, 5)),
            (SamplerKind::D1, (32, 1)),
            (SamplerKind::D1, (7, 1)),
        ] {
            let base = Image {
                width: w,
                height: h,
                depth: 1,
                texels: (0..w * h).map(|k| [k as f32, 0.5, 0.25, 1.0]).collect(),
            };
            let mut levels = vec![Some(base.clone())];
            levels.extend(build_mipmaps(&base).into_iter().map(Some));
            for min in mins {
                for mag in [MagFilter::Nearest, MagFilter::Linear] {
                    for wrap in [Wrap::Repeat, Wrap::ClampToEdge, Wrap::MirroredRepeat] {
                        let tex = Texture {
                            target: if kind == SamplerKind::D1 {
                                TextureTarget::D1
                            } else {
                                TextureTarget::D2
                            },
                            format: BaseFormat::Rgba,
                            faces: vec![levels.clone()],
                            params: SamplerParams {
                                min_filter: min,
                                mag_filter: mag,
                                wrap_s: wrap,
                                wrap_t: wrap,
                                ..SamplerParams::default()
                            },
                        };
                        let info = Info::new(&tex, kind);
                        assert!(info.shape.is_some(), "complete");
                        let Some(plan) = info.fast else {
                            assert_eq!(wrap, Wrap::MirroredRepeat, "{min:?} {mag:?} {wrap:?}");
                            continue;
                        };
                        assert_ne!(wrap, Wrap::MirroredRepeat);
                        // Magnified, minified by 2.5 levels, and with an explicit λ.
                        for (step, lod) in [
                            (0.5, Lod::Implicit { bias: [0.0; 4] }),
                            (5.7, Lod::Implicit { bias: [0.0; 4] }),
                            (1.0, Lod::Explicit([1.5; 4])),
                        ] {
                            let d = step / w as f32;
                            let c = |x: f32, y: f32| [0.3 + x * d, 0.6 + y * d, 0.0, 0.0];
                            let coords = [c(0.0, 0.0), c(1.0, 0.0), c(0.0, 1.0), c(1.0, 1.0)];
                            let mut out = [[0.0; 4]; 4];
                            assert!(
                                plan.sample_quad(&tex, 0.0, &coords, lod, &mut out),
                                "{kind:?} {w}x{h} {min:?} {mag:?} {wrap:?} {lod:?}"
                            );
                            taken += 1;
                        }
                    }
                }
            }
        }
        assert_eq!(taken, 4 * 6 * 2 * 2 * 3);
        // A 3D or cube lookup has no plan.
        let tex3 = Texture {
            target: TextureTarget::D3,
            format: BaseFormat::Rgba,
            faces: vec![vec![Some(Image {
                width: 2,
                height: 2,
                depth: 2,
                texels: vec![[0.0; 4]; 8],
            })]],
            params: SamplerParams {
                min_filter: MinFilter::Linear,
                ..SamplerParams::default()
            },
        };
        assert!(Info::new(&tex3, SamplerKind::D3).fast.is_none());
    }

    /// Every 4099th bit pattern (all exponents, signs, NaNs and infinities) plus the edges
    /// around small integers and halves.
    fn samples() -> impl Iterator<Item = f32> {
        let sweep = (0..u32::MAX / 4099).map(|i| f32::from_bits(i.wrapping_mul(4099)));
        let edges = (-70..70).flat_map(|i| {
            let x = i as f32 * 0.5;
            [x, x.next_up(), x.next_down()]
        });
        let special = [
            0.0,
            -0.0,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::NAN,
            8_388_608.0,
            -8_388_608.0,
            1.0e9,
            -1.0e9,
            3.0e9,
            -3.0e9,
        ];
        sweep.chain(edges).chain(special)
    }

    #[test]
    fn select_floors_equal_the_branchy_ones_bit_for_bit() {
        let mut in_range = 0;
        for x in samples() {
            assert_eq!(floor_sel(x).to_bits(), floor(x).to_bits(), "floor({x:e})");
            if x.abs() <= INT_RANGE {
                assert_eq!(ifloor_sel(x), ifloor(x), "ifloor({x:e})");
                in_range += 1;
            }
        }
        assert!(in_range > 100_000, "{in_range} samples in the ifloor range");
    }

    #[test]
    fn select_floors_on_every_value_near_texel_coordinates() {
        // Every f32 in [-4, 4] around the integers and halves, densely: all bit patterns
        // within 2^12 ulps of each k/2, and a stride through the rest.
        for k in -8..=8 {
            let c = k as f32 * 0.5;
            let mut x = c;
            for _ in 0..4096 {
                x = x.next_down();
            }
            for _ in 0..8192 {
                assert_eq!(floor_sel(x).to_bits(), floor(x).to_bits(), "floor({x:e})");
                assert_eq!(ifloor_sel(x), ifloor(x), "ifloor({x:e})");
                x = x.next_up();
            }
        }
        for e in [INT_RANGE, -INT_RANGE, INT_RANGE - 0.5, 1.5 - INT_RANGE] {
            assert_eq!(ifloor_sel(e), ifloor(e), "ifloor({e:e})");
        }
    }
}
