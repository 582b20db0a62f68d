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
    let mut out = [0.0f32; 4];
    for lane in 0..4 {
        let bias =
            (fixed_bias + shader_bias[lane]).clamp(-MAX_TEXTURE_LOD_BIAS, MAX_TEXTURE_LOD_BIAS);
        let bias = if bias.is_nan() { 0.0 } else { bias };
        // `max` ignores a NaN operand, `min` too: NaN λ' → min_lod; no `clamp` (it panics when
        // min_lod > max_lod, which a GL application may set).
        out[lane] = (base[lane] + bias).max(p.min_lod).min(p.max_lod);
    }
    out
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
