//! The four-lane fast path for the common lookups: 1D and 2D textures (not cube faces, not 3D),
//! REPEAT or CLAMP_TO_EDGE on each used axis, any of the NEAREST/LINEAR magnification and six
//! minification filters, no depth comparison, and one level choice shared by the quad's four
//! lanes (λ is computed once per quad, so that is the rule for fragment lookups without a
//! per-lane bias).
//!
//! It computes exactly what the general path ([`super::filter`]) computes — the same f32
//! operations in the same order, so the results are bit-identical (the kernel tests compare the
//! two on random inputs) — but lane-parallel: the coordinate, wrap and weight arithmetic runs on
//! four-lane vectors ([`super::lanes`]) with selects instead of branches, a texel is one
//! four-component vector, and the result comes out in the SoA layout of the JIT's lane values.
//! What depends on the texture alone is decided when the plan is built (in the unit's cache,
//! [`super::cache`]): the per-level sizes, and a kernel monomorphised on the filter (NEAREST
//! or LINEAR with λ irrelevant, or λ-dependent) and on each axis' wrap (REPEAT of power-of-two
//! sizes, REPEAT, CLAMP_TO_EDGE, unused). Anything else returns `false` and the caller takes
//! the general path.

use wide::{CmpEq, f32x4, i32x4};

use super::complete::Levels;
use super::filter::{Pick, Picker, pick_in};
use super::lanes::{self, EDGE, Extent, INT_RANGE, REPEAT, REPEAT_POW2, UNUSED, lerp};
use super::lod::{lambda_2d_uniform, lambda_matters, lambdas_2d};
use super::{Lod, SamplerParams, Texture, Wrap, expand_texel};
use crate::abi::SamplerKind;

#[cfg(test)]
use super::lanes::{MAGIC, MAGIC_BITS, TWO_23};

/// Size of one level of face 0, as the fast path reads it.
#[derive(Clone, Copy, Debug)]
struct Geom {
    /// Along s and t (t: 1 texel for a 1D lookup).
    s: Extent,
    t: Extent,
    /// Row stride in texels (the image's own width), and its log2 when it is a power of two
    /// (the row offset is then a shift: SSE2 has no 32-bit vector multiply).
    row: i32,
    row_shift: Option<u32>,
}

impl Geom {
    /// Offsets of rows `j` (four lanes).
    #[inline(always)]
    fn rows(&self, j: i32x4) -> i32x4 {
        match self.row_shift {
            Some(sh) => j << sh,
            None => j * i32x4::splat(self.row),
        }
    }
}

/// A plan's per-quad kernel: [`quad`] for its filter and wrap modes. Writes the four lanes'
/// RGBA in SoA (`out[comp * 4 + lane]`), or returns `false` with nothing written.
type Kernel = fn(&Plan, &Texture, f32, &[f32; 4], &[f32; 4], Lod, &mut [f32; 16]) -> bool;

/// The kernel's filter: λ cannot change the result and the base level is read with NEAREST
/// or LINEAR (`lod::lambda_matters`), or the level choice and filter follow λ per quad.
const NEAREST: u8 = 0;
const LINEAR: u8 = 1;
const MIPMAP: u8 = 2;

/// The fast path's view of a texture for one lookup dimensionality (1 or 2).
#[derive(Clone, Debug)]
pub(super) struct Plan {
    base: usize,
    /// (w_t, h_t) of level_base for λ, h_t = 0 in 1D (`LevelView::scale`).
    scale: [f32; 2],
    params: SamplerParams,
    /// `filter::pick_in` for these parameters and levels.
    picker: Picker,
    /// `TEXTURE_BORDER_COLOR` in the base format. REPEAT and CLAMP_TO_EDGE never read the
    /// border; a texel fetch that misses (impossible by construction) reads it, as the general
    /// path would.
    border: [f32; 4],
    /// Levels base..=q.
    geoms: Vec<Geom>,
    kernel: Kernel,
    /// The kernel's (filter, wrap s, wrap t), for the tests.
    #[cfg(test)]
    variant: [u8; 3],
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
        let two_d = match levels.dims {
            1 => false,
            2 => true,
            _ => return None,
        };
        let fast_wrap = |w: Wrap| matches!(w, Wrap::Repeat | Wrap::ClampToEdge);
        if !fast_wrap(p.wrap_s) || (two_d && !fast_wrap(p.wrap_t)) {
            return None;
        }
        let pow2 = |n: i32| n > 0 && n & (n - 1) == 0;
        let (mut all_pow2_w, mut all_pow2_h) = (true, true);
        let geoms = (levels.base..=levels.q)
            .map(|level| {
                let v = levels.image(0, level);
                // Sizes within the exact range of the integer conversions, texel indices in
                // i32 (both far beyond GL's 4096 limit).
                let limit = INT_RANGE as i32 / 2;
                let fits = v.width <= limit
                    && v.height <= limit
                    && (v.row() as u64) * (v.height as u64) <= i32::MAX as u64;
                let row = v.row() as i32;
                all_pow2_w &= pow2(v.width);
                all_pow2_h &= pow2(v.height);
                fits.then(|| Geom {
                    s: Extent::new(v.width),
                    t: Extent::new(v.height),
                    row,
                    row_shift: pow2(row).then(|| row.trailing_zeros()),
                })
            })
            .collect::<Option<Vec<_>>>()?;
        let axis = |w: Wrap, all_pow2: bool| match w {
            Wrap::Repeat if all_pow2 => REPEAT_POW2,
            Wrap::Repeat => REPEAT,
            _ => EDGE,
        };
        let s = axis(p.wrap_s, all_pow2_w);
        let t = if two_d {
            axis(p.wrap_t, all_pow2_h)
        } else {
            UNUSED
        };
        // λ cannot change the result (`lod::lambda_matters`): `lod::lambdas` gives 0 and the
        // pick is always this one, level_base with one filter.
        let filter = if lambda_matters(p.min_filter, p.mag_filter) {
            MIPMAP
        } else if pick_in(p, levels.base, levels.q, 0.0).linear {
            LINEAR
        } else {
            NEAREST
        };
        let base = levels.image(0, levels.base);
        let scale = [
            base.width as f32,
            if two_d { base.height as f32 } else { 0.0 },
        ];
        Some(Plan {
            base: levels.base,
            scale,
            params: *p,
            picker: Picker::new(p, levels.base, levels.q),
            border: expand_texel(tex.format, p.border_color),
            geoms,
            kernel: kernel(filter, s, t),
            #[cfg(test)]
            variant: [filter, s, t],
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
        let mut soa = [0.0f32; 16];
        if !self.sample_quad_soa(tex, unit_bias, &s, &t, lod, &mut soa) {
            return false;
        }
        for (lane, texel) in out.iter_mut().enumerate() {
            for (comp, v) in texel.iter_mut().enumerate() {
                *v = soa[comp * 4 + lane];
            }
        }
        true
    }

    /// [`Plan::sample_quad`] from the s and t coordinates of the four lanes (SoA; `t` is
    /// ignored by a 1D lookup) into SoA `out[comp * 4 + lane]`.
    #[inline(always)]
    pub(super) fn sample_quad_soa(
        &self,
        tex: &Texture,
        unit_bias: f32,
        s: &[f32; 4],
        t: &[f32; 4],
        lod: Lod,
        out: &mut [f32; 16],
    ) -> bool {
        (self.kernel)(self, tex, unit_bias, s, t, lod, out)
    }

    /// The level choice of a quad whose λ matters, or `None` when its lanes differ (the general
    /// path picks per lane). `t` is zero in 1D.
    #[inline(always)]
    fn pick(&self, unit_bias: f32, s: &[f32; 4], t: &[f32; 4], lod: Lod) -> Option<Pick> {
        // The general path's λ (same value, see `lambdas_2d`), once for the usual quad.
        if let Some(lambda) = lambda_2d_uniform(lod, s, t, self.scale, &self.params, unit_bias) {
            return Some(self.picker.pick(lambda));
        }
        let lambdas = lambdas_2d(lod, s, t, self.scale, &self.params, unit_bias);
        let pk = self.picker.pick(lambdas[0]);
        let same = lambdas[1..]
            .iter()
            .all(|l| l.to_bits() == lambdas[0].to_bits());
        if !same && lambdas[1..].iter().any(|&l| self.picker.pick(l) != pk) {
            return None;
        }
        Some(pk)
    }

    /// Level `d`'s geometry and texels (`None`: not a level of the plan, never for a pick).
    #[inline(always)]
    fn level<'t>(
        &self,
        chain: &'t [Option<super::Image>],
        d: usize,
    ) -> Option<(&Geom, &'t [[f32; 4]])> {
        let g = self.geoms.get(d.checked_sub(self.base)?)?;
        let img = chain.get(d)?.as_ref()?;
        Some((g, &img.texels))
    }
}

/// The kernel for a filter ([`NEAREST`], [`LINEAR`], [`MIPMAP`]) and wrap per axis
/// (`lanes::REPEAT_POW2` …, t [`UNUSED`] in 1D).
fn kernel(filter: u8, s: u8, t: u8) -> Kernel {
    match filter {
        NEAREST => kernel_f::<NEAREST>(s, t),
        LINEAR => kernel_f::<LINEAR>(s, t),
        _ => kernel_f::<MIPMAP>(s, t),
    }
}

fn kernel_f<const F: u8>(s: u8, t: u8) -> Kernel {
    match s {
        REPEAT_POW2 => kernel_fs::<F, REPEAT_POW2>(t),
        REPEAT => kernel_fs::<F, REPEAT>(t),
        _ => kernel_fs::<F, EDGE>(t),
    }
}

fn kernel_fs<const F: u8, const S: u8>(t: u8) -> Kernel {
    match t {
        REPEAT_POW2 => quad::<F, S, REPEAT_POW2>,
        REPEAT => quad::<F, S, REPEAT>,
        EDGE => quad::<F, S, EDGE>,
        _ => quad::<F, S, UNUSED>,
    }
}

/// One quad with filter `F` and wraps `S`, `T` (see [`Kernel`]).
fn quad<const F: u8, const S: u8, const T: u8>(
    plan: &Plan,
    tex: &Texture,
    unit_bias: f32,
    s: &[f32; 4],
    t: &[f32; 4],
    lod: Lod,
    out: &mut [f32; 16],
) -> bool {
    let pk = if F == MIPMAP {
        let t = if T == UNUSED { &[0.0; 4] } else { t };
        match plan.pick(unit_bias, s, t, lod) {
            Some(pk) => pk,
            None => return false,
        }
    } else {
        Pick {
            d1: plan.base,
            d2: plan.base,
            f: 0.0,
            linear: F == LINEAR,
        }
    };
    let Some(chain) = tex.faces.first() else {
        return false;
    };
    let Some((g1, t1)) = plan.level(chain, pk.d1) else {
        return false;
    };
    // What does not depend on the level: the finite coordinate, and its fraction for REPEAT.
    let sv = lanes::prepare::<S>(f32x4::new(*s));
    let tv = if T == UNUSED {
        f32x4::ZERO
    } else {
        lanes::prepare::<T>(f32x4::new(*t))
    };
    let b = &plan.border;
    let texels = if F == MIPMAP && pk.f != 0.0 {
        let Some((g2, t2)) = plan.level(chain, pk.d2) else {
            return false;
        };
        let (lo, hi) = if pk.linear {
            (
                level::<true, S, T>(b, g1, t1, sv, tv),
                level::<true, S, T>(b, g2, t2, sv, tv),
            )
        } else {
            (
                level::<false, S, T>(b, g1, t1, sv, tv),
                level::<false, S, T>(b, g2, t2, sv, tv),
            )
        };
        let f = pk.f;
        [
            lerp(lo[0], hi[0], f),
            lerp(lo[1], hi[1], f),
            lerp(lo[2], hi[2], f),
            lerp(lo[3], hi[3], f),
        ]
    } else if F == LINEAR || (F == MIPMAP && pk.linear) {
        level::<true, S, T>(b, g1, t1, sv, tv)
    } else {
        level::<false, S, T>(b, g1, t1, sv, tv)
    };
    let [c0, c1, c2, c3] = f32x4::transpose(texels);
    out[0..4].copy_from_slice(c0.as_array_ref());
    out[4..8].copy_from_slice(c1.as_array_ref());
    out[8..12].copy_from_slice(c2.as_array_ref());
    out[12..16].copy_from_slice(c3.as_array_ref());
    true
}

/// NEAREST (`LIN` false) or LINEAR of the four lanes on one level, from coordinates prepared
/// by [`lanes::prepare`]: each lane's RGBA. Each lane is written out (not a loop or `map`) so
/// the lanes stay in registers.
#[inline(always)]
fn level<const LIN: bool, const S: u8, const T: u8>(
    border: &[f32; 4],
    g: &Geom,
    texels: &[[f32; 4]],
    s: f32x4,
    t: f32x4,
) -> [f32x4; 4] {
    // Indices are in range by construction (and < 2³¹, see `Plan::new`); a miss would read
    // the border rather than panic.
    let fetch = |k: i32| f32x4::from(fetch(texels, border, k));
    if LIN {
        let (i0, i1, a) = lanes::linear::<S>(s, &g.s);
        let a = a.to_array();
        if T == UNUSED {
            let (i0, i1) = (i0.to_array(), i1.to_array());
            return [
                lerp(fetch(i0[0]), fetch(i1[0]), a[0]),
                lerp(fetch(i0[1]), fetch(i1[1]), a[1]),
                lerp(fetch(i0[2]), fetch(i1[2]), a[2]),
                lerp(fetch(i0[3]), fetch(i1[3]), a[3]),
            ];
        }
        let (j0, j1, b) = lanes::linear::<T>(t, &g.t);
        let (r0, r1) = (g.rows(j0), g.rows(j1));
        let b = b.to_array();
        let k00 = (r0 + i0).to_array();
        // Away from the wrap and clamp edges (the usual case) each lane's four taps are
        // texels k, k + 1, k + row, k + row + 1: one bounds check of k..k + row + 2 covers them.
        let one = i32x4::splat(1);
        if ((i1 - i0).cmp_eq(one) & (j1 - j0).cmp_eq(one)).all() {
            let row = g.row as u32 as usize;
            let blocks = (
                block(texels, k00[0], row),
                block(texels, k00[1], row),
                block(texels, k00[2], row),
                block(texels, k00[3], row),
            );
            if let (Some(b0), Some(b1), Some(b2), Some(b3)) = blocks {
                return [
                    bilinear(b0.0, b0.1, a[0], b[0]),
                    bilinear(b1.0, b1.1, a[1], b[1]),
                    bilinear(b2.0, b2.1, a[2], b[2]),
                    bilinear(b3.0, b3.1, a[3], b[3]),
                ];
            }
        }
        let k = [
            k00,
            (r0 + i1).to_array(),
            (r1 + i0).to_array(),
            (r1 + i1).to_array(),
        ];
        let taps = |l: usize| {
            let top = [fetch(k[0][l]), fetch(k[1][l])];
            let bottom = [fetch(k[2][l]), fetch(k[3][l])];
            bilinear(&top, &bottom, a[l], b[l])
        };
        [taps(0), taps(1), taps(2), taps(3)]
    } else {
        let i = lanes::nearest::<S>(s, &g.s);
        let k = if T == UNUSED {
            i
        } else {
            g.rows(lanes::nearest::<T>(t, &g.t)) + i
        };
        let k = k.to_array();
        [fetch(k[0]), fetch(k[1]), fetch(k[2]), fetch(k[3])]
    }
}

/// The texel at index `k`, or the border for an index outside the level.
#[inline(always)]
fn fetch(texels: &[[f32; 4]], border: &[f32; 4], k: i32) -> [f32; 4] {
    *texels.get(k as u32 as usize).unwrap_or(border)
}

/// Two horizontally adjacent texels.
type Pair<'a> = &'a [[f32; 4]; 2];

/// Texels k, k + 1 and k + row, k + row + 1 of a level: a 2x2 LINEAR footprint away from the
/// edges, with one bounds check (`None` past the end of the level, never for a footprint).
#[inline(always)]
fn block(texels: &[[f32; 4]], k: i32, row: usize) -> Option<(Pair<'_>, Pair<'_>)> {
    let k = k as u32 as usize;
    let rows = texels.get(k..k + row + 2)?;
    Some((rows.first_chunk()?, rows.last_chunk()?))
}

/// LINEAR in 2D from the taps (`filter::quad_linear_2d`): the rows blended by α, then the
/// two rows by β.
#[inline(always)]
fn bilinear<T: Copy + Into<f32x4>>(top: &[T; 2], bottom: &[T; 2], a: f32, b: f32) -> f32x4 {
    let top = lerp(top[0].into(), top[1].into(), a);
    let bottom = lerp(bottom[0].into(), bottom[1].into(), a);
    lerp(top, bottom, b)
}

/// The scalar form of [`lanes::floor`] (its tests compare the two):
/// `filter::floor` with no float-to-int conversion (Rust's saturating `as` does not vectorise
/// on SSE2): the same value for every input, +0 for a zero result as there (the unit tests
/// check bit equality). For |x| < 2²³, (|x| + 2²³) − 2²³ rounds |x| to an integer exactly;
/// with x's sign back that is x rounded, one less if it rounded up; `+ 0.0` turns −0 into +0.
#[cfg(test)]
pub(super) fn floor_sel(x: f32) -> f32 {
    let r = ((x.abs() + TWO_23) - TWO_23).copysign(x);
    let fl = if r > x { r - 1.0 } else { r } + 0.0;
    if x.abs() < TWO_23 { fl } else { x }
}

/// The scalar form of [`lanes::ifloor`]: `filter::ifloor` for |x| ≤ 2²² (the caller clamps),
/// with no float-to-int conversion: the rounded value comes out of the bits of x + 1.5 · 2²³,
/// one less if it rounded up.
#[cfg(test)]
pub(super) fn ifloor_sel(x: f32) -> i32 {
    let m = x + MAGIC;
    let i = m.to_bits() as i32 - MAGIC_BITS;
    if m - MAGIC > x { i - 1 } else { i }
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

    /// Every kernel — each filter kind, wrap per axis (REPEAT of power-of-two sizes, REPEAT,
    /// CLAMP_TO_EDGE; t unused in 1D) — is chosen for its textures and gives the general
    /// path's results bit for bit, on quads inside the texture (the one-check 2x2 footprints)
    /// and across its wrap and clamp edges (the per-tap reads).
    #[test]
    fn every_kernel_matches_the_general_path() {
        use super::{LINEAR, MIPMAP, NEAREST};
        use crate::texture::lanes::{EDGE, REPEAT, REPEAT_POW2, UNUSED};
        use crate::texture::{TextureUnit, sample_quad, sample_quad_reference};
        use std::sync::Arc;
        let mut x = 0x0DDB_1A5E_5BAD_5EEDu64;
        let mut rand = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 40) as f32 / (1u64 << 24) as f32
        };
        let filters = [
            (MinFilter::Nearest, MagFilter::Nearest, NEAREST),
            (MinFilter::Linear, MagFilter::Linear, LINEAR),
            (MinFilter::LinearMipmapLinear, MagFilter::Linear, MIPMAP),
            (MinFilter::NearestMipmapNearest, MagFilter::Nearest, MIPMAP),
            (MinFilter::Linear, MagFilter::Nearest, MIPMAP),
        ];
        let mut seen = std::collections::HashSet::new();
        // (kind, w, h): both axes powers of two, neither, s only, t only; 1D.
        let shapes = [
            (SamplerKind::D2, 16, 8),
            (SamplerKind::D2, 12, 5),
            (SamplerKind::D2, 16, 5),
            (SamplerKind::D2, 6, 32),
            (SamplerKind::D1, 32, 1),
            (SamplerKind::D1, 7, 1),
        ];
        for (kind, w, h) in shapes {
            let base = Image {
                width: w,
                height: h,
                depth: 1,
                texels: (0..w * h)
                    .map(|k| [k as f32 / 7.0, (k % 5) as f32, 0.25 * k as f32, 1.0])
                    .collect(),
            };
            let mut levels = vec![Some(base.clone())];
            levels.extend(build_mipmaps(&base).into_iter().map(Some));
            for (min, mag, filter) in filters {
                for (wrap_s, wrap_t) in [
                    (Wrap::Repeat, Wrap::Repeat),
                    (Wrap::Repeat, Wrap::ClampToEdge),
                    (Wrap::ClampToEdge, Wrap::Repeat),
                    (Wrap::ClampToEdge, Wrap::ClampToEdge),
                ] {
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
                            wrap_s,
                            wrap_t,
                            ..SamplerParams::default()
                        },
                    };
                    let axis = |w: Wrap, n: u32| match w {
                        Wrap::Repeat if n.is_power_of_two() => REPEAT_POW2,
                        Wrap::Repeat => REPEAT,
                        _ => EDGE,
                    };
                    let t_axis = if kind == SamplerKind::D1 {
                        UNUSED
                    } else {
                        axis(wrap_t, h)
                    };
                    let want = [filter, axis(wrap_s, w), t_axis];
                    let info = Info::new(&tex, kind);
                    let plan = info.fast.as_ref().expect("a fast lookup");
                    assert_eq!(plan.variant, want, "{kind:?} {w}x{h} {min:?} {mag:?}");
                    seen.insert(want);
                    let unit = TextureUnit {
                        tex_1d: (kind == SamplerKind::D1).then(|| Arc::new(tex.clone())),
                        tex_2d: (kind == SamplerKind::D2).then(|| Arc::new(tex.clone())),
                        ..TextureUnit::default()
                    };
                    for q in 0..600 {
                        // Inside, or straddling an edge of the [0, 1] square (and beyond).
                        let (s, t) = if q % 3 == 0 {
                            (rand() * 3.0 - 1.0, rand() * 3.0 - 1.0)
                        } else {
                            (0.1 + 0.8 * rand(), 0.1 + 0.8 * rand())
                        };
                        let d = 2f32.powf(rand() * 9.0 - 7.0) / w as f32;
                        let c = |i: f32, j: f32| [s + i * d, t + j * d * 0.7, 0.0, 0.0];
                        let coords = [c(0.0, 0.0), c(1.0, 0.0), c(0.0, 1.0), c(1.0, 1.0)];
                        let lod = Lod::Implicit { bias: [0.0; 4] };
                        let (mut fast, mut slow) = ([[0.0f32; 4]; 4], [[0.0f32; 4]; 4]);
                        sample_quad(Some(&unit), kind, &coords, lod, &mut fast);
                        sample_quad_reference(Some(&unit), kind, &coords, lod, &mut slow);
                        assert_eq!(
                            fast.map(|l| l.map(f32::to_bits)),
                            slow.map(|l| l.map(f32::to_bits)),
                            "{kind:?} {w}x{h} {min:?} {mag:?} {wrap_s:?} {wrap_t:?} {coords:?}"
                        );
                    }
                }
            }
        }
        // 3 filters × (9 wrap pairs in 2D + 3 in 1D).
        assert_eq!(seen.len(), 36, "{seen:?}");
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
