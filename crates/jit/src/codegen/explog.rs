//! `exp`, `log` and `pow` inline (notes §3.4 item 6, phase 2), after Cephes' single-precision
//! `expf`/`logf`: range reduction by ln 2 (two-part constant), degree-5 and degree-8 minimax
//! polynomials, exponent assembled or extracted with integer lane ops. Edge cases follow
//! `vitrail_kernel::math` (the interpreter's functions): exp overflows to +∞ past 88.72 and
//! flushes to 0 below −87.34 (where f32 results are denormal); log(0) = −∞, log(x < 0) = NaN,
//! log(+∞) = +∞; pow(x < 0, y) = NaN, pow(x, 0) = pow(1, y) = 1, pow(0, y) by exp(y·−∞).
//! `exp2`/`log2` stay on the Rust helper so that integer powers of two stay exact.

use cranelift_codegen::ir::condcodes::FloatCC;
use cranelift_codegen::ir::types::{F32X4, I32, I32X4};
use cranelift_codegen::ir::{InstBuilder, Value};

use super::Gen;

impl Gen<'_, '_> {
    /// `c ? a : b` keeping NaN in `b` when the comparison fails on it.
    fn fsel(&mut self, cc: FloatCC, x: Value, y: Value, a: Value, b: Value) -> Value {
        let c = self.b.ins().fcmp(cc, x, y);
        self.blend(c, a, b)
    }

    fn poly(&mut self, x: Value, coeffs: &[f32]) -> Value {
        let mut y = self.f_const(coeffs[0]);
        for &c in &coeffs[1..] {
            let k = self.f_const(c);
            let t = self.b.ins().fmul(y, x);
            y = self.b.ins().fadd(t, k);
        }
        y
    }

    pub(super) fn exp_lane(&mut self, x0: Value) -> Value {
        let hi = self.f_const(88.376_26);
        let lo = self.f_const(-88.376_26);
        let x = self.fsel(FloatCC::GreaterThan, x0, hi, hi, x0);
        let x = self.fsel(FloatCC::LessThan, x, lo, lo, x);
        let log2e = self.f_const(std::f32::consts::LOG2_E);
        let half = self.f_const(0.5);
        let fx = self.b.ins().fmul(x, log2e);
        let fx = self.b.ins().fadd(fx, half);
        let fx = self.b.ins().floor(fx);
        let c1 = self.f_const(0.693_359_4);
        let c2 = self.f_const(-2.121_944_4e-4);
        let t = self.b.ins().fmul(fx, c1);
        let x = self.b.ins().fsub(x, t);
        let t = self.b.ins().fmul(fx, c2);
        let x = self.b.ins().fsub(x, t);
        let z = self.b.ins().fmul(x, x);
        let y = self.poly(
            x,
            &[
                1.987_569_1e-4,
                1.398_2e-3,
                8.333_452e-3,
                4.166_579_6e-2,
                1.666_666_5e-1,
                0.5,
            ],
        );
        let y = self.b.ins().fmul(y, z);
        let y = self.b.ins().fadd(y, x);
        let one = self.f_const(1.0);
        let y = self.b.ins().fadd(y, one);
        // fx ∈ [−127, 128] (x was clamped above) or NaN: plain truncation needs no saturation
        // fix-up. On x86 `cvttps2dq` gives NaN lanes 0x80000000 instead of 0, and
        // (0x80000000 + 0x7f) << 23 == 0x7f << 23 (the top bit shifts out): the same 2ⁿ, so the
        // result is bit-identical to `fcvt_to_sint_sat`, at 1 instruction instead of 7.
        let n = if cfg!(target_arch = "x86_64") {
            self.b.ins().x86_cvtt2dq(I32X4, fx)
        } else {
            self.b.ins().fcvt_to_sint_sat(I32X4, fx)
        };
        let bias = self.i_const(0x7f);
        let n = self.b.ins().iadd(n, bias);
        let sh = self.b.ins().iconst(I32, 23);
        let n = self.b.ins().ishl(n, sh);
        let p2 = self.bitcast(F32X4, n);
        let y = self.b.ins().fmul(y, p2);
        let inf = self.f_const(f32::INFINITY);
        let zero = self.f_const(0.0);
        let over = self.f_const(88.722_84);
        let under = self.f_const(-87.336_55);
        let y = self.fsel(FloatCC::GreaterThan, x0, over, inf, y);
        self.fsel(FloatCC::LessThan, x0, under, zero, y)
    }

    pub(super) fn ln_lane(&mut self, x0: Value) -> Value {
        let min_norm = self.f_const(f32::MIN_POSITIVE);
        let x = self.fsel(FloatCC::LessThan, x0, min_norm, min_norm, x0);
        let xi = self.bitcast(I32X4, x);
        let sh = self.b.ins().iconst(I32, 23);
        let e = self.b.ins().ushr(xi, sh);
        let bias = self.i_const(0x7f);
        let e = self.b.ins().isub(e, bias);
        let mant_mask = self.i_const(!0x7f80_0000);
        let m = self.b.ins().band(xi, mant_mask);
        let half_bits = self.i_const(0x3f00_0000);
        let m = self.b.ins().bor(m, half_bits);
        let mut x = self.bitcast(F32X4, m);
        let one = self.f_const(1.0);
        let ef = self.b.ins().fcvt_from_sint(F32X4, e);
        let mut ef = self.b.ins().fadd(ef, one);
        // m in [0.5, 1): below √½ use 2m − 1 and one less in the exponent.
        let sqrthf = self.f_const(std::f32::consts::FRAC_1_SQRT_2);
        let small = self.b.ins().fcmp(FloatCC::LessThan, x, sqrthf);
        let zero = self.f_const(0.0);
        let tmp = self.blend(small, x, zero);
        x = self.b.ins().fsub(x, one);
        let dec = self.blend(small, one, zero);
        ef = self.b.ins().fsub(ef, dec);
        x = self.b.ins().fadd(x, tmp);
        let z = self.b.ins().fmul(x, x);
        let y = self.poly(
            x,
            &[
                7.037_683_6e-2,
                -1.151_461e-1,
                1.167_699_9e-1,
                -1.242_014_1e-1,
                1.424_932_3e-1,
                -1.666_805_8e-1,
                2.000_071_4e-1,
                -2.499_999_4e-1,
                3.333_333e-1,
            ],
        );
        let y = self.b.ins().fmul(y, x);
        let mut y = self.b.ins().fmul(y, z);
        let q1 = self.f_const(-2.121_944_4e-4);
        let t = self.b.ins().fmul(ef, q1);
        y = self.b.ins().fadd(y, t);
        let half = self.f_const(0.5);
        let t = self.b.ins().fmul(z, half);
        y = self.b.ins().fsub(y, t);
        let q2 = self.f_const(0.693_359_4);
        let t = self.b.ins().fmul(ef, q2);
        let r = self.b.ins().fadd(x, y);
        let r = self.b.ins().fadd(r, t);
        let nan = self.f_const(f32::NAN);
        let ninf = self.f_const(f32::NEG_INFINITY);
        let inf = self.f_const(f32::INFINITY);
        let r = self.fsel(FloatCC::Equal, x0, inf, inf, r);
        let r = self.fsel(FloatCC::Equal, x0, zero, ninf, r);
        let r = self.fsel(FloatCC::LessThan, x0, zero, nan, r);
        self.fsel(FloatCC::Unordered, x0, x0, x0, r)
    }

    pub(super) fn pow_lane(&mut self, x: Value, y: Value) -> Value {
        let l = self.ln_lane(x);
        let t = self.b.ins().fmul(y, l);
        let r = self.exp_lane(t);
        let one = self.f_const(1.0);
        let zero = self.f_const(0.0);
        let r = self.fsel(FloatCC::Equal, y, zero, one, r);
        let r = self.fsel(FloatCC::Equal, x, one, one, r);
        let nan = self.f_const(f32::NAN);
        self.fsel(FloatCC::LessThan, x, zero, nan, r)
    }
}
