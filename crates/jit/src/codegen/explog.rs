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

    /// Horner's scheme, `coeffs` from the highest degree down.
    fn poly(&mut self, x: Value, coeffs: &[f32]) -> Value {
        let mut y = self.kf(coeffs[0]);
        for &c in &coeffs[1..] {
            let k = self.kf(c);
            y = self.mad(y, x, k);
        }
        y
    }

    pub(super) fn exp_lane(&mut self, x0: Value) -> Value {
        // x0 > hi ? hi : x0, then x < lo ? lo : x (a NaN lane stays x0): minps, maxps.
        let hi = self.kf(88.376_26);
        let x = self.pick_min(hi, x0);
        let lo = self.kf(-88.376_26);
        let x = self.pick_max(lo, x);
        // t = x·log2(e) + 1.5·2²³ + 127 rounds x·log2(e) to the nearest integer n, which sits
        // in the low bits of t as n + 127 ∈ [0, 255] (x is clamped above): t − (1.5·2²³ + 127)
        // is n exactly, and t's bits shifted left by 23 are those of 2ⁿ (the bits above the
        // ninth shift out). A NaN lane stays NaN through the polynomial.
        const MAGIC: f32 = 12_583_039.0;
        let log2e = self.kf(std::f32::consts::LOG2_E);
        let m = self.kf(MAGIC);
        let t = self.mad(x, log2e, m);
        let fx = self.b.ins().fsub(t, m);
        let c1 = self.kf(-0.693_359_4);
        let x = self.mad(fx, c1, x);
        let c2 = self.kf(2.121_944_4e-4);
        let x = self.mad(fx, c2, x);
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
        let y = self.mad(y, z, x);
        let one = self.kf(1.0);
        let y = self.b.ins().fadd(y, one);
        let ti = self.bitcast(I32X4, t);
        let sh = self.b.ins().iconst(I32, 23);
        let n = self.b.ins().ishl(ti, sh);
        let p2 = self.bitcast(F32X4, n);
        let y = self.b.ins().fmul(y, p2);
        let over = self.kf(88.722_84);
        let inf = self.kf(f32::INFINITY);
        let y = self.fsel(FloatCC::GreaterThan, x0, over, inf, y);
        let under = self.kf(-87.336_55);
        let zero = self.kf(0.0);
        self.fsel(FloatCC::LessThan, x0, under, zero, y)
    }

    /// Natural log; `negative_nan: false` leaves lanes x < 0 unspecified (pow overrides them).
    pub(super) fn ln_lane(&mut self, x0: Value, negative_nan: bool) -> Value {
        // x0 < min_norm ? min_norm : x0 (a NaN lane stays x0): maxps.
        let min_norm = self.kf(f32::MIN_POSITIVE);
        let x = self.pick_max(min_norm, x0);
        let xi = self.bitcast(I32X4, x);
        let sh = self.b.ins().iconst(I32, 23);
        let e = self.b.ins().ushr(xi, sh);
        let bias = self.ki(0x7f);
        let e = self.b.ins().isub(e, bias);
        let mant_mask = self.ki(!0x7f80_0000);
        let m = self.b.ins().band(xi, mant_mask);
        let half_bits = self.ki(0x3f00_0000);
        let m = self.b.ins().bor(m, half_bits);
        let mut x = self.bitcast(F32X4, m);
        let ef = self.b.ins().fcvt_from_sint(F32X4, e);
        let one = self.kf(1.0);
        let mut ef = self.b.ins().fadd(ef, one);
        // m in [0.5, 1): below √½ use 2m − 1 and one less in the exponent.
        let sqrthf = self.kf(std::f32::consts::FRAC_1_SQRT_2);
        // `small ? v : +0` as the mask's `and` with v (the mask is all ones or all zeros): no
        // zero constant to load.
        let small = self.b.ins().fcmp(FloatCC::LessThan, x, sqrthf);
        let small_f = self.bitcast(F32X4, small);
        let tmp = self.b.ins().band(small_f, x);
        let one = self.kf(1.0);
        x = self.b.ins().fsub(x, one);
        let one = self.kf(1.0);
        let dec = self.b.ins().band(small_f, one);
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
        let y = self.b.ins().fmul(y, z);
        let q1 = self.kf(-2.121_944_4e-4);
        let y = self.mad(ef, q1, y);
        let mhalf = self.kf(-0.5);
        let y = self.mad(z, mhalf, y);
        let r = self.b.ins().fadd(x, y);
        let q2 = self.kf(0.693_359_4);
        let r = self.mad(ef, q2, r);
        let inf = self.kf(f32::INFINITY);
        let r = self.fsel(FloatCC::Equal, x0, inf, inf, r);
        let zero = self.kf(0.0);
        let ninf = self.kf(f32::NEG_INFINITY);
        let r = self.fsel(FloatCC::Equal, x0, zero, ninf, r);
        let r = if negative_nan {
            let zero = self.kf(0.0);
            let nan = self.kf(f32::NAN);
            self.fsel(FloatCC::LessThan, x0, zero, nan, r)
        } else {
            r
        };
        self.fsel(FloatCC::Unordered, x0, x0, x0, r)
    }

    /// `pow(x, y)` for a uniform `y` (the scalar `ys`, splatted as `yv` for every quad). When
    /// 0 < |y| < ∞ the edge cases of `pow_lane` that depend on y (y = 0, and x = 1 with an
    /// infinite or NaN y) cannot occur and x < 0 is ln's NaN: ln, one multiply, exp, the same
    /// bits as `pow_lane` (ln 1 is +0, and exp(±0) is exactly 1). A constant y is decided
    /// here; a uniform one once per call (`Target::pow_fast`), and a call whose y is 0, ±∞ or
    /// NaN stops its batch for the general code, which has only `pow_lane` (`ABORT_POW_EXPONENT`).
    pub(super) fn pow_uniform(&mut self, x: &[Value], ys: Value, yv: Value) -> Vec<Value> {
        use cranelift_codegen::ir::condcodes::IntCC;
        use cranelift_codegen::ir::{InstructionData, MemFlagsData, Opcode, ValueDef};
        let known = match self.b.func.dfg.value_def(ys) {
            ValueDef::Result(inst, 0) => match self.b.func.dfg.insts[inst] {
                InstructionData::UnaryIeee32 {
                    opcode: Opcode::F32const,
                    imm,
                } => Some(f32::from_bits(imm.bits())),
                _ => None,
            },
            _ => None,
        };
        // l · y, not y · l (the same bits: y is a number here): Cranelift places the operands'
        // code in their order, so y's splat is made after ln, not kept in a register across it.
        let fast = |g: &mut Self, v: Value| {
            let l = g.ln_lane(v, true);
            g.b.ins().fmul(l, yv)
        };
        match known {
            Some(y) if y.is_finite() && y != 0.0 => {
                return x
                    .iter()
                    .map(|&v| {
                        let t = fast(self, v);
                        self.exp_lane(t)
                    })
                    .collect();
            }
            Some(_) => return x.iter().map(|&v| self.pow_lane(v, yv)).collect(),
            None => {}
        }
        if !self.pow_fast {
            return x.iter().map(|&v| self.pow_lane(v, yv)).collect();
        }
        // 0 < |y| < ∞ as an unsigned compare of the magnitude bits less one. The bits of a
        // loaded y are loaded again as an integer: the float load then stays with its splat.
        let bits = match self.b.func.dfg.value_def(ys) {
            ValueDef::Result(inst, 0) => match self.b.func.dfg.insts[inst] {
                InstructionData::Load {
                    opcode: Opcode::Load,
                    arg,
                    offset,
                    ..
                } => {
                    let flags = MemFlagsData::trusted().with_readonly().with_can_move();
                    Some(self.b.ins().load(I32, flags, arg, offset))
                }
                _ => None,
            },
            _ => None,
        };
        let bits = match bits {
            Some(b) => b,
            None => self.b.ins().bitcast(I32, MemFlagsData::new(), ys),
        };
        let mag = self.b.ins().band_imm_u(bits, 0x7fff_ffff);
        let m1 = self.b.ins().iadd_imm_s(mag, -1);
        let normal = self
            .b
            .ins()
            .icmp_imm_u(IntCC::UnsignedLessThan, m1, 0x7f7f_ffff);
        // Otherwise flag the call and go on: the caller runs the batch again on code compiled
        // without `pow_fast`. No value crosses the branch, so Cranelift still places the
        // shader's arithmetic where it is used, as in one block.
        let flag = self.b.create_block();
        let cont = self.b.create_block();
        self.b.ins().brif(normal, cont, &[], flag, &[]);
        self.b.switch_to_block(flag);
        let code = self
            .b
            .ins()
            .iconst(I32, crate::env::ABORT_POW_EXPONENT as i64);
        self.b.ins().store(
            MemFlagsData::trusted(),
            code,
            self.env,
            crate::env::OFF_ABORT,
        );
        self.b.ins().jump(cont, &[]);
        self.b.switch_to_block(cont);
        self.ol.pow_checked = true;
        x.iter()
            .map(|&v| {
                let t = fast(self, v);
                self.exp_lane(t)
            })
            .collect()
    }

    pub(super) fn pow_lane(&mut self, x: Value, y: Value) -> Value {
        // x < 0 gives NaN below whatever ln says.
        let l = self.ln_lane(x, false);
        let t = self.b.ins().fmul(y, l);
        let r = self.exp_lane(t);
        let zero = self.kf(0.0);
        let one = self.kf(1.0);
        let r = self.fsel(FloatCC::Equal, y, zero, one, r);
        let one = self.kf(1.0);
        let r = self.fsel(FloatCC::Equal, x, one, one, r);
        let zero = self.kf(0.0);
        let nan = self.kf(f32::NAN);
        self.fsel(FloatCC::LessThan, x, zero, nan, r)
    }
}
