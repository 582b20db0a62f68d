//! Level of detail (GL 2.1 §3.8.8, equations 3.16–3.18) and level selection (§3.8.9).

use super::filter::floor;
use super::{Lod, MAX_TEXTURE_LOD_BIAS, MagFilter, MinFilter, SamplerParams};

/// λ for each lane of a quad.
///
/// `stp[lane]` are the lookup coordinates in [0, 1] texture space (cube maps: the face
/// coordinates), `scale` is (w_t, h_t, d_t) of level_base, 0 for unused dimensions.
///
/// Implicit: ρ = max(‖∂(u,v,w)/∂x‖, ‖∂(u,v,w)/∂y‖) with the derivatives taken once per quad
/// from lane 0 (x: lane 1 − lane 0, y: lane 2 − lane 0; window y up, so lane 2 is the row
/// above), λ_base = log2 ρ, exactly (Mesa llvmpipe approximates it as ½·log2(ρ²) with a
/// piecewise-linear log2, so its λ is up to ≈ 0.043 lower between powers of two; measured:
/// ρ = 3 gives 1.5625 there, 1.585 here). Explicit: λ_base is the given value.
/// λ' = λ_base + clamp(bias_texobj + bias_texunit + bias_shader, ±MAX_TEXTURE_LOD_BIAS),
/// λ = λ' clamped to [min_lod, max_lod] (a NaN λ' becomes min_lod; min_lod > max_lod, undefined
/// in GL, gives max_lod). When λ cannot change the result ([`lambda_matters`]) it is not
/// computed and reads 0.
/// Whether λ can change the result: with a non-mipmap minification filter of the same kind
/// as the magnification filter (LINEAR/LINEAR, NEAREST/NEAREST) both sides of the switch read
/// the base level the same way, so the log2 of ρ can be skipped.
#[inline]
pub(super) fn lambda_matters(min: MinFilter, mag: MagFilter) -> bool {
    !matches!(
        (min, mag),
        (MinFilter::Linear, MagFilter::Linear) | (MinFilter::Nearest, MagFilter::Nearest)
    )
}

#[inline]
pub(super) fn lambdas(
    lod: Lod,
    stp: &[[f32; 3]; 4],
    scale: [f32; 3],
    p: &SamplerParams,
    unit_bias: f32,
) -> [f32; 4] {
    if !lambda_matters(p.min_filter, p.mag_filter) {
        return [0.0; 4];
    }
    let fixed_bias = p.lod_bias + unit_bias;
    let (base, shader_bias) = match lod {
        Lod::Implicit { bias } => {
            let (a, bx, by) = (stp[0], stp[1], stp[2]);
            let mut dx2 = 0.0f32;
            let mut dy2 = 0.0f32;
            for c in 0..3 {
                let dx = (bx[c] - a[c]) * scale[c];
                let dy = (by[c] - a[c]) * scale[c];
                dx2 += dx * dx;
                dy2 += dy * dy;
            }
            // log2(sqrt(m)) = log2(m) / 2: one transcendental per quad.
            let lambda = 0.5 * dx2.max(dy2).log2();
            ([lambda; 4], bias)
        }
        Lod::Explicit(l) => (l, [0.0; 4]),
    };
    biased(base, shader_bias, fixed_bias, p)
}

/// [`lambdas`] of a 1D or 2D lookup whose λ matters, from the lanes' s and t (t = 0 and
/// `scale_t` = 0 in 1D) and level_base's (w_t, h_t): the same value bit for bit — the general
/// form's ((0 + ds²) + dt²) + 0² equals ds² + dt² for every input (0 + x = x for x ≥ +0 or
/// NaN, and + 0 changes nothing but −0, which a sum of squares is not) — without going
/// through the `[[f32; 3]; 4]` the general form reads (built lane by lane, that array costs a
/// store-forwarding stall per call).
#[inline(always)]
pub(super) fn lambdas_2d(
    lod: Lod,
    s: &[f32; 4],
    t: &[f32; 4],
    scale: [f32; 2],
    p: &SamplerParams,
    unit_bias: f32,
) -> [f32; 4] {
    let fixed_bias = p.lod_bias + unit_bias;
    let (base, shader_bias) = match lod {
        Lod::Implicit { bias } => ([implicit_2d(s, t, scale); 4], bias),
        Lod::Explicit(l) => (l, [0.0; 4]),
    };
    biased(base, shader_bias, fixed_bias, p)
}

/// [`lambdas_2d`] of a quad whose four lanes are sure to get one λ — an implicit λ with the
/// same shader bias (bit for bit) on every lane, or explicit λs all equal — computed once,
/// with the same operations as each lane there; `None` for any other quad.
#[inline(always)]
pub(super) fn lambda_2d_uniform(
    lod: Lod,
    s: &[f32; 4],
    t: &[f32; 4],
    scale: [f32; 2],
    p: &SamplerParams,
    unit_bias: f32,
) -> Option<f32> {
    let uniform = |v: &[f32; 4]| v[1..].iter().all(|x| x.to_bits() == v[0].to_bits());
    let fixed_bias = p.lod_bias + unit_bias;
    let (base, shader_bias) = match lod {
        Lod::Implicit { bias } => {
            if !uniform(&bias) {
                return None;
            }
            (implicit_2d(s, t, scale), bias[0])
        }
        Lod::Explicit(l) => {
            if !uniform(&l) {
                return None;
            }
            (l[0], 0.0)
        }
    };
    Some(biased_lane(base, shader_bias, fixed_bias, p))
}

/// The implicit λ of a 1D or 2D quad (one value for its four lanes): half the log2 of the larger
/// squared screen-space derivative of (s, t) in texels, from lanes 1 − 0 (x) and 2 − 0 (y).
#[inline(always)]
fn implicit_2d(s: &[f32; 4], t: &[f32; 4], scale: [f32; 2]) -> f32 {
    let (dsx, dtx) = ((s[1] - s[0]) * scale[0], (t[1] - t[0]) * scale[1]);
    let (dsy, dty) = ((s[2] - s[0]) * scale[0], (t[2] - t[0]) * scale[1]);
    let dx2 = dsx * dsx + dtx * dtx;
    let dy2 = dsy * dsy + dty * dty;
    0.5 * dx2.max(dy2).log2()
}

/// λ' = λ_base + the clamped sum of the biases, clamped to [min_lod, max_lod].
#[inline(always)]
fn biased(base: [f32; 4], shader_bias: [f32; 4], fixed_bias: f32, p: &SamplerParams) -> [f32; 4] {
    let mut out = [0.0f32; 4];
    for lane in 0..4 {
        out[lane] = biased_lane(base[lane], shader_bias[lane], fixed_bias, p);
    }
    out
}

/// [`biased`] of one lane.
#[inline(always)]
fn biased_lane(base: f32, shader_bias: f32, fixed_bias: f32, p: &SamplerParams) -> f32 {
    let bias = (fixed_bias + shader_bias).clamp(-MAX_TEXTURE_LOD_BIAS, MAX_TEXTURE_LOD_BIAS);
    let bias = if bias.is_nan() { 0.0 } else { bias };
    // `max` ignores a NaN operand, `min` too: NaN λ' → min_lod; no `clamp` (it panics when
    // min_lod > max_lod, which a GL application may set).
    (base + bias).max(p.min_lod).min(p.max_lod)
}

/// The minification/magnification switch-over point c (GL 2.1 §3.8.9): 0.5 when the
/// magnification filter is LINEAR and the minification filter NEAREST_MIPMAP_NEAREST or
/// NEAREST_MIPMAP_LINEAR, else 0. λ ≤ c magnifies. (GL 3.0+ and Mesa llvmpipe use c = 0 always,
/// so for those two filter pairs and 0 < λ ≤ ½ llvmpipe filters with the min filter where this
/// follows GL 2.1 and uses the mag filter.)
#[inline]
pub(super) fn switch_point(mag: MagFilter, min: MinFilter) -> f32 {
    match (mag, min) {
        (MagFilter::Linear, MinFilter::NearestMipmapNearest | MinFilter::NearestMipmapLinear) => {
            0.5
        }
        _ => 0.0,
    }
}

/// The level d of the *_MIPMAP_NEAREST filters (GL 2.1 eq. 3.22): level_base for λ ≤ ½, else
/// level_base + ⌈λ + ½⌉ − 1, at most q.
#[inline]
pub(super) fn nearest_level(lambda: f32, base: usize, q: usize) -> usize {
    if lambda <= 0.5 {
        return base;
    }
    let span = (q - base) as f32;
    // ⌈y⌉ − 1 = −⌊−y⌋ − 1 (no libm `ceilf` call).
    let d = (-floor(-(lambda + 0.5)) - 1.0).clamp(0.0, span);
    base + d as usize
}

/// The levels d1, d2 and the weight of d2 of the *_MIPMAP_LINEAR filters (GL 2.1 eq. 3.23–3.24):
/// d1 = q if level_base + λ ≥ q, else level_base + ⌊λ⌋; d2 = q then, else d1 + 1; the result is
/// (1 − frac λ)·τ1 + frac λ·τ2.
#[inline]
pub(super) fn linear_levels(lambda: f32, base: usize, q: usize) -> (usize, usize, f32) {
    let lambda = lambda.max(0.0);
    if lambda >= (q - base) as f32 {
        return (q, q, 0.0);
    }
    let fl = floor(lambda);
    let d1 = base + fl as usize;
    (d1, d1 + 1, lambda - fl)
}

#[cfg(test)]
mod tests {
    use super::{Lod, lambda_2d_uniform, lambdas, lambdas_2d};
    use crate::texture::{MagFilter, MinFilter, SamplerParams};

    /// `lambdas_2d` against `lambdas` on the (s, t, 0) lanes it stands for, bit for bit, over
    /// random derivatives (including zero, huge and non-finite ones) and biases, 1D and 2D.
    #[test]
    fn lambdas_2d_is_lambdas_bit_for_bit() {
        let mut x = 0x2545_F491_4F6C_DD1Du64;
        let mut next = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        let specials = [0.0, -0.0, 1.0e-30, 3.0e38, f32::NAN, f32::INFINITY, -1.0];
        let mut coord = || {
            let r = next();
            if r % 9 == 0 {
                specials[(r >> 8) as usize % specials.len()]
            } else {
                ((r >> 11) as f32 / (1u64 << 53) as f32 - 0.5) * 2f32.powi((r % 17) as i32 - 8)
            }
        };
        let p = SamplerParams {
            min_filter: MinFilter::LinearMipmapLinear,
            mag_filter: MagFilter::Linear,
            lod_bias: 0.25,
            min_lod: -3.0,
            max_lod: 9.0,
            ..SamplerParams::default()
        };
        let mut uniform = 0;
        for case in 0..20_000 {
            let two_d = case % 2 == 0;
            let s = [coord(), coord(), coord(), coord()];
            let t = if two_d {
                [coord(), coord(), coord(), coord()]
            } else {
                [0.0; 4]
            };
            let (w, h) = (
                (1 + case % 300) as f32,
                if two_d { (1 + case % 70) as f32 } else { 0.0 },
            );
            let lod = match case % 5 {
                0 => Lod::Implicit { bias: [0.0; 4] },
                1 => Lod::Implicit {
                    bias: [coord(), 0.5, -1.0, coord()],
                },
                2 => Lod::Explicit([coord(), coord(), coord(), coord()]),
                3 => Lod::Implicit { bias: [coord(); 4] },
                _ => Lod::Explicit([coord(); 4]),
            };
            let stp = [0, 1, 2, 3].map(|l| [s[l], t[l], 0.0]);
            let want = lambdas(lod, &stp, [w, h, 0.0], &p, -0.5);
            let got = lambdas_2d(lod, &s, &t, [w, h], &p, -0.5);
            assert_eq!(
                got.map(f32::to_bits),
                want.map(f32::to_bits),
                "s {s:?} t {t:?} size {w}x{h} {lod:?}: {got:?} vs {want:?}"
            );
            // The once-per-quad form: lane 0's λ whenever it answers, and it answers for a
            // uniform bias.
            let one = lambda_2d_uniform(lod, &s, &t, [w, h], &p, -0.5);
            let uniform_lod = match lod {
                Lod::Implicit { bias } | Lod::Explicit(bias) => {
                    bias.map(f32::to_bits) == [bias[0].to_bits(); 4]
                }
            };
            assert_eq!(one.is_some(), uniform_lod, "{lod:?}");
            if let Some(l) = one {
                uniform += 1;
                assert_eq!(
                    got.map(f32::to_bits),
                    [l.to_bits(); 4],
                    "s {s:?} t {t:?} size {w}x{h} {lod:?}: {got:?} vs {l:?}"
                );
            }
        }
        assert!(uniform > 8_000, "{uniform} uniform quads");
    }
}
