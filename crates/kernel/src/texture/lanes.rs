//! The fast path's coordinate arithmetic on four lanes at once (`wide` vectors: SSE2 on
//! x86-64): the general path's floor, wrap and weight formulas ([`super::filter`]) written
//! with compares, masks and selects, so each lane gets exactly the value the scalar formula
//! gives (the tests below compare them bit for bit).
//!
//! Only IEEE-exact operations are used (add, sub, mul, compares, bit masks, int ↔ float
//! conversions of small integers): no fused multiply-add, no approximate instructions, so the
//! results do not depend on the target features `wide` compiles for.

use wide::{CmpGt, CmpLt, f32x4, i32x4};

/// 1.5 · 2²³: adding it to an f32 of magnitude ≤ 2²² rounds it to an integer whose value sits
/// in the low mantissa bits (`bits − 0x4B40_0000`).
pub(super) const MAGIC: f32 = 12_582_912.0;
pub(super) const MAGIC_BITS: i32 = 0x4B40_0000;
/// 2²³: every f32 at least this large in magnitude is an integer.
pub(super) const TWO_23: f32 = 8_388_608.0;
/// Bound of the integer conversions: |x| ≤ 2²² (the fast path's sizes are far below it).
pub(super) const INT_RANGE: f32 = 4_194_304.0;

/// The bits of each lane (a no-op: LLVM sees through the array round trip).
#[inline(always)]
pub(super) fn bits(v: f32x4) -> i32x4 {
    i32x4::new(v.to_array().map(|x| x.to_bits() as i32))
}

/// A non-finite coordinate reads as +0 (as in the general path): `|x| < ∞` is false for NaN
/// and ±∞, and masking with it keeps x or gives +0.
#[inline(always)]
pub(super) fn finite(x: f32x4) -> f32x4 {
    x & x.abs().cmp_lt(f32x4::splat(f32::INFINITY))
}

/// `filter::floor` with no float-to-int conversion: the same value for every input, +0 for a
/// zero result (see [`super::fast::floor_sel`], its scalar form).
#[cfg(test)]
pub(super) fn floor(x: f32x4) -> f32x4 {
    x.abs()
        .cmp_lt(f32x4::splat(TWO_23))
        .blend(floor_small(x), x)
}

/// [`floor`] where |x| < 2²³ (elsewhere anything).
#[inline(always)]
fn floor_small(x: f32x4) -> f32x4 {
    let two23 = f32x4::splat(TWO_23);
    // (|x| + 2²³) − 2²³ is |x| rounded, never −0; or-ing x's sign bit in is `copysign`.
    let r = ((x.abs() + two23) - two23) | (x & f32x4::splat(-0.0));
    // r − 1 where r > x, r − (+0) = r elsewhere; + 0 turns −0 into +0.
    (r - (r.cmp_gt(x) & f32x4::ONE)) + f32x4::ZERO
}

/// `filter::ifloor` for |x| ≤ 2²² (the callers clamp or know the range): the rounded value
/// out of the bits of x + 1.5 · 2²³, one less where it rounded up (the compare mask is −1).
#[inline(always)]
pub(super) fn ifloor(x: f32x4) -> i32x4 {
    let magic = f32x4::splat(MAGIC);
    let m = x + magic;
    let i = bits(m) - i32x4::splat(MAGIC_BITS);
    i + bits((m - magic).cmp_gt(x))
}

/// How one used axis wraps, as the const parameter of the fast path's kernels.
pub(super) const REPEAT_POW2: u8 = 0;
/// REPEAT with a size that is not a power of two on some level.
pub(super) const REPEAT: u8 = 1;
pub(super) const EDGE: u8 = 2;
/// The axis is not used (t of a 1D lookup).
pub(super) const UNUSED: u8 = 3;

/// One level's extent along an axis, as the wraps read it (in all four lanes).
#[derive(Clone, Copy, Debug)]
pub(super) struct Extent {
    /// Texels along the axis, as integers and as f32.
    pub(super) n: i32x4,
    pub(super) nf: f32x4,
    /// `n − 1`: the REPEAT mask when n is a power of two, the CLAMP_TO_EDGE limit.
    pub(super) last: i32x4,
    /// `n − ½`: the upper clamp of CLAMP_TO_EDGE LINEAR.
    pub(super) top: f32x4,
}

impl Extent {
    pub(super) fn new(n: i32) -> Extent {
        let nf = n as f32;
        Extent {
            n: i32x4::splat(n),
            nf: f32x4::splat(nf),
            last: i32x4::splat(n - 1),
            top: f32x4::splat(nf - 0.5),
        }
    }
}

/// The level-independent part of the wrap: the coordinate with non-finite values read as 0,
/// and for REPEAT its fraction.
#[inline(always)]
pub(super) fn prepare<const A: u8>(x: f32x4) -> f32x4 {
    match A {
        // f − ⌊f⌋ (`filter::fract`) of the finite f: a non-finite x and any |x| ≥ 2²³ (an
        // integer) have fraction +0, which is what masking with |x| < 2²³ (false for NaN)
        // leaves; below it `floor` is `floor_small`.
        REPEAT_POW2 | REPEAT => (x - floor_small(x)) & x.abs().cmp_lt(f32x4::splat(TWO_23)),
        _ => finite(x),
    }
}

/// `filter::wrap_nearest` for REPEAT or CLAMP_TO_EDGE, `x` from [`prepare`].
#[inline(always)]
pub(super) fn nearest<const A: u8>(x: f32x4, e: &Extent) -> i32x4 {
    match A {
        // frac(s)·size ∈ [0, size]: only `size` itself wraps (to 0).
        REPEAT_POW2 => ifloor(x * e.nf) & e.last,
        REPEAT => {
            let i = ifloor(x * e.nf);
            i & !i.cmp_gt(e.last)
        }
        _ => {
            // Clamping u to ±2²² first changes nothing once ⌊u⌋ is clamped to the size; u is
            // finite or ±∞, never NaN, so min/max are the scalar clamp.
            let r = f32x4::splat(INT_RANGE);
            let u = (x * e.nf).fast_max(-r).fast_min(r);
            ifloor(u).max(i32x4::ZERO).min(e.last)
        }
    }
}

/// `filter::wrap_linear` for REPEAT or CLAMP_TO_EDGE: (i0, i1, α), `x` from [`prepare`].
#[inline(always)]
pub(super) fn linear<const A: u8>(x: f32x4, e: &Extent) -> (i32x4, i32x4, f32x4) {
    let half = f32x4::splat(0.5);
    let u = match A {
        REPEAT_POW2 | REPEAT => x * e.nf,
        // n − ½ ≥ ½ and u is never NaN: the scalar clamp.
        _ => (x * e.nf).fast_max(half).fast_min(e.top),
    };
    let xm = u - half;
    let i0 = ifloor(xm);
    let a = xm - f32x4::from_i32x4(i0);
    let one = i32x4::splat(1);
    match A {
        // i0 ∈ [−1, size − 1], i0 + 1 ∈ [0, size].
        REPEAT_POW2 => ((i0 & e.last), (i0 + one) & e.last, a),
        REPEAT => {
            let w0 = i0 + (i0.cmp_lt(i32x4::ZERO) & e.n);
            let n1 = w0 + one;
            (w0, n1 - (n1.cmp_gt(e.last) & e.n), a)
        }
        _ => (i0, (i0 + one).min(e.last), a),
    }
}

/// a + f·(b − a) on the four components of a texel (`filter::lerp4`).
#[inline(always)]
pub(super) fn lerp(a: f32x4, b: f32x4, f: f32) -> f32x4 {
    a + f32x4::splat(f) * (b - a)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::texture::fast::{floor_sel, ifloor_sel};

    /// Every 1031st bit pattern (all exponents, signs, NaNs and infinities) plus the edges
    /// around small integers and halves.
    fn samples() -> Vec<f32> {
        let mut v: Vec<f32> = (0..u32::MAX / 1031)
            .map(|i| f32::from_bits(i.wrapping_mul(1031)))
            .collect();
        for i in -70..70 {
            let x = i as f32 * 0.5;
            v.extend([x, x.next_up(), x.next_down()]);
        }
        v.extend([
            0.0,
            -0.0,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::NAN,
            TWO_23,
            -TWO_23,
        ]);
        v
    }

    fn quads(v: &[f32]) -> impl Iterator<Item = [f32; 4]> + '_ {
        v.chunks(4)
            .map(|c| [0, 1, 2, 3].map(|l| c.get(l).copied().unwrap_or(0.5)))
    }

    #[test]
    fn vector_floors_are_the_scalar_ones_bit_for_bit() {
        let v = samples();
        for q in quads(&v) {
            let x = f32x4::new(q);
            let fl = floor(x).to_array();
            let fin = finite(x).to_array();
            for l in 0..4 {
                assert_eq!(
                    fl[l].to_bits(),
                    floor_sel(q[l]).to_bits(),
                    "floor({:e})",
                    q[l]
                );
                let want = if q[l].is_finite() { q[l] } else { 0.0 };
                assert_eq!(fin[l].to_bits(), want.to_bits(), "finite({:e})", q[l]);
            }
            // The REPEAT preparation is fract(finite(x)).
            let fr = prepare::<REPEAT>(x).to_array();
            for l in 0..4 {
                let f = if q[l].is_finite() { q[l] } else { 0.0 };
                let want = f - floor_sel(f);
                assert_eq!(fr[l].to_bits(), want.to_bits(), "fract({:e})", q[l]);
            }
            let clamped = q.map(|x| if x.abs() <= INT_RANGE { x } else { 0.25 });
            let i = ifloor(f32x4::new(clamped)).to_array();
            for l in 0..4 {
                assert_eq!(i[l], ifloor_sel(clamped[l]), "ifloor({:e})", clamped[l]);
            }
        }
    }

    /// The wraps against `filter`'s scalar ones through the general path's functions, for
    /// sizes 1..=70 and 256, on coordinates around every texel edge and centre.
    #[test]
    fn vector_wraps_are_the_scalar_ones() {
        use crate::texture::Wrap;
        use crate::texture::filter::{wrap_linear, wrap_nearest};
        for n in (1..=70).chain([256]) {
            let mut xs = Vec::new();
            for k in -3 * n..=3 * n {
                let x = k as f32 * 0.5 / n as f32;
                xs.extend([x, x.next_up(), x.next_down()]);
            }
            xs.extend([f32::NAN, f32::INFINITY, -1.0e30, 3.0e9, -0.0, 1.0 - 1.0e-7]);
            let pow2 = n & (n - 1) == 0;
            let e = &Extent::new(n);
            for q in quads(&xs) {
                let x = f32x4::new(q);
                for (wrap, a) in [
                    (Wrap::Repeat, REPEAT),
                    (Wrap::Repeat, REPEAT_POW2),
                    (Wrap::ClampToEdge, EDGE),
                ] {
                    if a == REPEAT_POW2 && !pow2 {
                        continue;
                    }
                    let (ni, (i0, i1, al)) = match a {
                        REPEAT_POW2 => {
                            let p = prepare::<REPEAT_POW2>(x);
                            (nearest::<REPEAT_POW2>(p, e), linear::<REPEAT_POW2>(p, e))
                        }
                        REPEAT => {
                            let p = prepare::<REPEAT>(x);
                            (nearest::<REPEAT>(p, e), linear::<REPEAT>(p, e))
                        }
                        _ => {
                            let p = prepare::<EDGE>(x);
                            (nearest::<EDGE>(p, e), linear::<EDGE>(p, e))
                        }
                    };
                    let (ni, i0, i1, al) =
                        (ni.to_array(), i0.to_array(), i1.to_array(), al.to_array());
                    for l in 0..4 {
                        assert_eq!(
                            ni[l],
                            wrap_nearest(q[l], n, wrap),
                            "{wrap:?} {n} {:e}",
                            q[l]
                        );
                        let (w0, w1, wa) = wrap_linear(q[l], n, wrap);
                        assert_eq!(
                            (i0[l], i1[l], al[l].to_bits()),
                            (w0, w1, wa.to_bits()),
                            "{wrap:?} {n} {:e}",
                            q[l]
                        );
                    }
                }
            }
        }
    }
}
