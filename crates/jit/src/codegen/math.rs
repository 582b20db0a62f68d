//! GLSL built-in functions (GLSL 1.10 §8.1–8.4) on scalarised lane vectors. Native CLIF where
//! one instruction exists, short inline sequences for the composed ones, a Rust helper for the
//! transcendental functions (notes §3.4 item 6, phase 1).

use cranelift_codegen::ir::condcodes::{FloatCC, IntCC};
use cranelift_codegen::ir::types::{F32X4, I32, I32X4};
use cranelift_codegen::ir::{InstBuilder, MemFlagsData, Value};
use cranelift_frontend::Variable;
use naga::{MathFunction as Mf, TypeInner};

use super::{Comp, Gen, Val};
use crate::JitError;
use crate::env::{self, MathOp};
use crate::layout::Kind;

impl Gen<'_, '_> {
    // GLSL min/max with IEEE 754 minNum/maxNum NaN handling (a NaN operand is ignored), as
    // GPUs and `vitrail_kernel::math::clamp` do; piglit's saturate tests clamp a NaN to 0.
    // `bitselect(fcmp lt)` becomes one minps/maxps (notes §3.5); the unordered test fixes the
    // case where the second operand is NaN.
    fn fmin(&mut self, a: Value, b: Value) -> Value {
        let r = self.pick_min(a, b);
        if self.is_number_const(b) {
            return r;
        }
        let nan_b = self.b.ins().fcmp(FloatCC::Unordered, b, b);
        self.blend(nan_b, a, r)
    }

    fn fmax(&mut self, a: Value, b: Value) -> Value {
        let r = self.pick_max(a, b);
        if self.is_number_const(b) {
            return r;
        }
        let nan_b = self.b.ins().fcmp(FloatCC::Unordered, b, b);
        self.blend(nan_b, a, r)
    }

    /// `v` is a splat of a float constant that is not NaN (`max(x, 0.0)` then needs no NaN
    /// fix-up for its second operand: the comparison alone gives the same result).
    fn is_number_const(&self, v: Value) -> bool {
        use cranelift_codegen::ir::{InstructionData, Opcode, ValueDef};
        let Some(&s) = self.scal.get(&v) else {
            return false;
        };
        let ValueDef::Result(inst, 0) = self.b.func.dfg.value_def(s) else {
            return false;
        };
        match self.b.func.dfg.insts[inst] {
            InstructionData::UnaryIeee32 {
                opcode: Opcode::F32const,
                imm,
            } => !f32::from_bits(imm.bits()).is_nan(),
            _ => false,
        }
    }

    fn call_math(&mut self, op: MathOp, a: &Comp, b: Option<&Comp>) -> Comp {
        let flags = MemFlagsData::trusted();
        let q = self.q as i32;
        let buf = self.b.ins().stack_addr(self.ptr, self.scratch, 0);
        for (i, &v) in a.q.iter().enumerate() {
            self.b.ins().store(flags, v, buf, 16 * i as i32);
        }
        if let Some(b) = b {
            for (i, &v) in b.q.iter().enumerate() {
                self.b.ins().store(flags, v, buf, 16 * q + 16 * i as i32);
            }
        }
        let pb = self.b.ins().iadd_imm_s(buf, 16 * q as i64);
        let po = self.b.ins().iadd_imm_s(buf, 32 * q as i64);
        let opv = self
            .b
            .ins()
            .iconst(cranelift_codegen::ir::types::I32, op as i64);
        let n = self
            .b
            .ins()
            .iconst(cranelift_codegen::ir::types::I32, 4 * q as i64);
        if let Some(fref) = self.math_trampoline() {
            self.b.ins().call(fref, &[opv, buf, pb, po, n]);
        } else {
            let f = self
                .b
                .ins()
                .iconst(self.ptr, env::math_helper as *const () as usize as i64);
            self.b
                .ins()
                .call_indirect(self.math_sig, f, &[opv, buf, pb, po, n]);
        }
        let out = (0..self.q)
            .map(|i| self.b.ins().load(F32X4, flags, buf, 32 * q + 16 * i as i32))
            .collect();
        Comp {
            kind: Kind::F,
            q: out,
        }
    }

    /// sin or cos inline (notes §3.4 item 6, phase 2): x = j·π/2 + r with j = round(x·2/π)
    /// and |r| ≤ π/4 (Cody–Waite reduction in Cephes' three parts of π, doubled), then Cephes'
    /// single-precision minimax polynomials for sin r and cos r, chosen and signed by j mod 4
    /// (≈1 ULP for |x| ≤ 8192). Lanes beyond that range (or ±∞, NaN) take the Rust helper for
    /// the whole component, so the result never depends on a reduction that has run out of
    /// precision.
    fn sin_cos(&mut self, x: &Comp, cos: bool) -> Comp {
        let q: Vec<Value> = x.q.iter().map(|&v| self.sin_cos_lane(v, cos)).collect();
        // |x| > 8192 as an integer compare of the magnitude bits (the same order for
        // non-negative floats; NaN is above +∞): one `pand` and one `pcmpgtd`.
        let big: Vec<Value> =
            x.q.iter()
                .map(|&v| {
                    let xi = self.bitcast(I32X4, v);
                    let m = self.ki(i32::MAX);
                    let a = self.b.ins().band(xi, m);
                    let lim = self.ki(8192f32.to_bits() as i32);
                    self.b.ins().icmp(IntCC::SignedGreaterThan, a, lim)
                })
                .collect();
        let vars: Vec<Variable> = q
            .iter()
            .map(|&v| {
                let var = self.b.declare_var(F32X4);
                self.b.def_var(var, v);
                var
            })
            .collect();
        let any = self.any_lane(&big);
        let slow = self.b.create_block();
        let done = self.b.create_block();
        self.b.ins().brif(any, slow, &[], done, &[]);
        self.b.switch_to_block(slow);
        let h = self.call_math(if cos { MathOp::Cos } else { MathOp::Sin }, x, None);
        for (i, &var) in vars.iter().enumerate() {
            self.b.def_var(var, h.q[i]);
        }
        self.b.ins().jump(done, &[]);
        self.b.switch_to_block(done);
        Comp {
            kind: Kind::F,
            q: vars.iter().map(|&v| self.b.use_var(v)).collect(),
        }
    }

    fn sin_cos_lane(&mut self, x: Value, cos: bool) -> Value {
        // t = x·2/π + 1.5·2²³ rounds x·2/π to the nearest integer j, which then sits in the low
        // bits of t (|j| ≤ 5216 < 2²² on every lane whose inline result is kept), and
        // t − 1.5·2²³ = j exactly: no float/int conversions.
        const MAGIC: f32 = 12_582_912.0;
        let c = self.kf(std::f32::consts::FRAC_2_PI);
        let m = self.kf(MAGIC);
        let t = self.mad(x, c, m);
        let jf = self.b.ins().fsub(t, m);
        // r = x − j·π/2. With fma, in two parts: P1 = f32(π/2) and P2 = f32(π/2 − P1); the
        // first step x − j·P1 is exact (its exact value is a multiple of min(ulp x, 2⁻²³) below
        // 1 in magnitude), the second rounds once, and the neglected j·(π/2 − P1 − P2) is below
        // 10⁻¹¹. Without fma, Cephes' three parts (of π/4, doubled), where each j·DPᵢ is exact
        // for |j| < 2¹³.
        let parts: &[f32] = if self.fma {
            &[-1.570_796_4, 4.371_139e-8]
        } else {
            &[-1.570_312_5, -4.837_513e-4, -7.549_79e-8]
        };
        let mut r = x;
        for &dp in parts {
            let k = self.kf(dp);
            r = self.mad(jf, k, r);
        }
        let z = self.b.ins().fmul(r, r);
        // cos r ≈ 1 + z (−1/2 + z (c2 + z (c1 + z c0)))
        let mut pc = self.kf(2.443_315_7e-5);
        for k in [-1.388_731_6e-3, 4.166_664_6e-2, -0.5, 1.0] {
            let k = self.kf(k);
            pc = self.mad(pc, z, k);
        }
        // sin r ≈ r + r z (s2 + z (s1 + z s0))
        let s0 = self.kf(-1.951_529_6e-4);
        let s1 = self.kf(8.332_161e-3);
        let p = self.mad(z, s0, s1);
        let s2 = self.kf(-1.666_665_5e-1);
        let p = self.mad(p, z, s2);
        let rz = self.b.ins().fmul(r, z);
        let ps = self.mad(p, rz, r);
        // sin(j·π/2 + r) is ±sin r for even j, ±cos r for odd j, negative when j & 2; and
        // cos x = sin(x + π/2): quadrant j + 1.
        let ti = self.bitcast(I32X4, t);
        let s31 = self.b.ins().iconst(I32, 31);
        let odd = self.b.ins().ishl(ti, s31);
        let (v, q) = if cos {
            let one = self.ki(1);
            (self.blend_sign(odd, ps, pc), self.b.ins().iadd(ti, one))
        } else {
            (self.blend_sign(odd, pc, ps), ti)
        };
        let s30 = self.b.ins().iconst(I32, 30);
        let q2 = self.b.ins().ishl(q, s30);
        let sm = self.ki(i32::MIN);
        let sign = self.b.ins().band(q2, sm);
        let vi = self.bitcast(I32X4, v);
        let vi = self.b.ins().bxor(vi, sign);
        self.bitcast(F32X4, vi)
    }

    fn helper1(&mut self, op: MathOp, v: &Val) -> Val {
        Val(v.0.iter().map(|c| self.call_math(op, c, None)).collect())
    }

    fn helper2(&mut self, op: MathOp, a: &Val, b: &Val) -> Val {
        let n = a.0.len().max(b.0.len());
        Val((0..n)
            .map(|i| {
                let ac = a.0[if a.0.len() == 1 { 0 } else { i }].clone();
                let bc = b.0[if b.0.len() == 1 { 0 } else { i }].clone();
                self.call_math(op, &ac, Some(&bc))
            })
            .collect())
    }

    fn fscale(&mut self, v: &Val, k: f32) -> Val {
        self.map1(v, |g, _, x| {
            let c = g.f_const(k);
            g.b.ins().fmul(x, c)
        })
    }

    fn length(&mut self, v: &Val) -> Comp {
        let d = self.dot(v, v);
        Comp {
            kind: Kind::F,
            q: d.q.iter().map(|&x| self.b.ins().sqrt(x)).collect(),
        }
    }

    fn clamp(&mut self, x: &Val, lo: &Val, hi: &Val) -> Val {
        let k = x.0[0].kind;
        let t = self.map2(x, lo, None, |g, _, a, b| {
            if k == Kind::F {
                g.fmax(a, b)
            } else {
                g.imax(k, a, b)
            }
        });
        self.map2(&t, hi, None, |g, _, a, b| {
            if k == Kind::F {
                g.fmin(a, b)
            } else {
                g.imin(k, a, b)
            }
        })
    }

    fn imin(&mut self, k: Kind, a: Value, b: Value) -> Value {
        if k == Kind::U {
            self.b.ins().umin(a, b)
        } else {
            self.b.ins().smin(a, b)
        }
    }

    fn imax(&mut self, k: Kind, a: Value, b: Value) -> Value {
        if k == Kind::U {
            self.b.ins().umax(a, b)
        } else {
            self.b.ins().smax(a, b)
        }
    }

    fn broadcast(&self, v: &Val, n: usize) -> Val {
        if v.0.len() == 1 && n > 1 {
            Val(vec![v.0[0].clone(); n])
        } else {
            v.clone()
        }
    }

    pub(super) fn math(&mut self, fun: Mf, ty: &TypeInner, args: &[Val]) -> Result<Val, JitError> {
        let x = &args[0];
        let kind = x.0[0].kind;
        let arg = |i: usize| {
            args.get(i)
                .ok_or_else(|| JitError::internal(format!("{fun:?} argument {i}")))
        };
        let helper = |op| Some(op);
        if matches!(fun, Mf::Sin | Mf::Cos) {
            let c = fun == Mf::Cos;
            return Ok(Val(x.0.iter().map(|comp| self.sin_cos(comp, c)).collect()));
        }
        let trans = match fun {
            Mf::Tan => helper(MathOp::Tan),
            Mf::Asin => helper(MathOp::Asin),
            Mf::Acos => helper(MathOp::Acos),
            Mf::Atan => helper(MathOp::Atan),
            Mf::Sinh => helper(MathOp::Sinh),
            Mf::Cosh => helper(MathOp::Cosh),
            Mf::Tanh => helper(MathOp::Tanh),
            Mf::Asinh => helper(MathOp::Asinh),
            Mf::Acosh => helper(MathOp::Acosh),
            Mf::Atanh => helper(MathOp::Atanh),
            Mf::Exp2 => helper(MathOp::Exp2),
            Mf::Log2 => helper(MathOp::Log2),
            _ => None,
        };
        if let Some(op) = trans {
            return Ok(self.helper1(op, x));
        }
        Ok(match fun {
            Mf::Atan2 => self.helper2(MathOp::Atan2, x, arg(1)?),
            Mf::Pow => {
                let y = arg(1)?;
                match (y.0.len(), y.0.first().and_then(|c| self.scalar_of(c))) {
                    (1, Some(ys)) => {
                        let yv = y.0[0].q[0];
                        Val(x
                            .0
                            .iter()
                            .map(|c| Comp {
                                kind: c.kind,
                                q: self.pow_uniform(&c.q, ys, yv),
                            })
                            .collect())
                    }
                    _ => self.map2(x, y, None, |g, _, a, b| g.pow_lane(a, b)),
                }
            }
            Mf::Exp => self.map1(x, |g, _, v| g.exp_lane(v)),
            Mf::Log => self.map1(x, |g, _, v| g.ln_lane(v, true)),
            Mf::Abs => self.map1(x, |g, k, v| {
                if k == Kind::F {
                    g.b.ins().fabs(v)
                } else {
                    g.b.ins().iabs(v)
                }
            }),
            Mf::Min => self.map2(x, arg(1)?, None, |g, k, a, b| {
                if k == Kind::F {
                    g.fmin(a, b)
                } else {
                    g.imin(k, a, b)
                }
            }),
            Mf::Max => self.map2(x, arg(1)?, None, |g, k, a, b| {
                if k == Kind::F {
                    g.fmax(a, b)
                } else {
                    g.imax(k, a, b)
                }
            }),
            Mf::Clamp => {
                let (lo, hi) = (arg(1)?.clone(), arg(2)?.clone());
                self.clamp(x, &lo, &hi)
            }
            Mf::Saturate => {
                let z = Val(vec![self.comp_const(Kind::F, 0f32.to_bits())]);
                let o = Val(vec![self.comp_const(Kind::F, 1f32.to_bits())]);
                self.clamp(x, &z, &o)
            }
            Mf::Radians => self.fscale(x, std::f32::consts::PI / 180.0),
            Mf::Degrees => self.fscale(x, 180.0 / std::f32::consts::PI),
            Mf::Ceil => self.map1(x, |g, _, v| g.b.ins().ceil(v)),
            Mf::Floor => self.map1(x, |g, _, v| g.b.ins().floor(v)),
            Mf::Trunc => self.map1(x, |g, _, v| g.b.ins().trunc(v)),
            // naga's Round is round-half-to-even (GLSL roundEven; round may do the same).
            Mf::Round => self.map1(x, |g, _, v| g.b.ins().nearest(v)),
            Mf::Fract => self.map1(x, |g, _, v| {
                let f = g.b.ins().floor(v);
                g.b.ins().fsub(v, f)
            }),
            Mf::Sqrt => self.map1(x, |g, _, v| g.b.ins().sqrt(v)),
            Mf::InverseSqrt => self.map1(x, |g, _, v| {
                let s = g.b.ins().sqrt(v);
                let one = g.f_const(1.0);
                g.b.ins().fdiv(one, s)
            }),
            Mf::Sign => {
                if kind == Kind::F {
                    self.map1(x, |g, _, v| {
                        let z = g.f_const(0.0);
                        let one = g.f_const(1.0);
                        let m1 = g.f_const(-1.0);
                        let gt = g.b.ins().fcmp(FloatCC::GreaterThan, v, z);
                        let lt = g.b.ins().fcmp(FloatCC::LessThan, v, z);
                        // NaN and ±0 give 0 (`vitrail_kernel::math::sign`).
                        let t = g.blend(lt, m1, z);
                        g.blend(gt, one, t)
                    })
                } else {
                    self.map1(x, |g, _, v| {
                        let lo = g.i_const(-1);
                        let hi = g.i_const(1);
                        let t = g.b.ins().smax(v, lo);
                        g.b.ins().smin(t, hi)
                    })
                }
            }
            Mf::Dot => Val(vec![self.dot(x, arg(1)?)]),
            Mf::Length => Val(vec![self.length(x)]),
            Mf::Distance => {
                let d = self.map2(x, arg(1)?, None, |g, _, a, b| g.b.ins().fsub(a, b));
                Val(vec![self.length(&d)])
            }
            // x · (1 / |x|): one division per vector instead of one per component (the
            // interpreter computes the same two roundings).
            Mf::Normalize => {
                let l = self.length(x);
                let inv = self.map1_kind(&Val(vec![l]), Kind::F, |g, l| {
                    let one = g.f_const(1.0);
                    g.b.ins().fdiv(one, l)
                });
                self.map2(x, &inv, None, |g, _, a, b| g.b.ins().fmul(a, b))
            }
            Mf::Cross => {
                let (a, b) = (x, arg(1)?);
                let mut out = Vec::new();
                for (i, j) in [(1, 2), (2, 0), (0, 1)] {
                    let q = (0..self.q)
                        .map(|q| {
                            let p = self.b.ins().fmul(a.0[i].q[q], b.0[j].q[q]);
                            let r = self.b.ins().fmul(a.0[j].q[q], b.0[i].q[q]);
                            self.b.ins().fsub(p, r)
                        })
                        .collect();
                    out.push(Comp { kind: Kind::F, q });
                }
                Val(out)
            }
            Mf::FaceForward => {
                // faceforward(N, I, Nref) = dot(Nref, I) < 0 ? N : -N (GLSL 1.10 §8.4).
                let d = self.dot(arg(2)?, arg(1)?);
                let z = self.f_const(0.0);
                let m: Vec<Value> =
                    d.q.iter()
                        .map(|&v| self.b.ins().fcmp(FloatCC::LessThan, v, z))
                        .collect();
                let neg = self.map1(x, |g, _, v| g.b.ins().fneg(v));
                Val(x
                    .0
                    .iter()
                    .zip(&neg.0)
                    .map(|(p, n)| Comp {
                        kind: Kind::F,
                        q: (0..self.q)
                            .map(|q| self.blend(m[q], p.q[q], n.q[q]))
                            .collect(),
                    })
                    .collect())
            }
            Mf::Reflect => {
                // I - 2 dot(N, I) N
                let n = arg(1)?;
                let d = self.dot(n, x);
                let d2 = self.fscale(&Val(vec![d]), 2.0);
                let t = self.map2(n, &d2, None, |g, _, a, b| g.b.ins().fmul(a, b));
                self.map2(x, &t, None, |g, _, a, b| g.b.ins().fsub(a, b))
            }
            Mf::Refract => {
                // k = 1 - eta² (1 - dot(N,I)²); k < 0 ? 0 : eta I - (eta dot(N,I) + sqrt k) N
                let (n, eta) = (arg(1)?, arg(2)?);
                let d = self.dot(n, x);
                let mut coef = Vec::new();
                let mut neg = Vec::new();
                for q in 0..self.q {
                    let e = eta.0[0].q[q];
                    let one = self.f_const(1.0);
                    let dd = self.b.ins().fmul(d.q[q], d.q[q]);
                    let t = self.b.ins().fsub(one, dd);
                    let ee = self.b.ins().fmul(e, e);
                    let t = self.b.ins().fmul(ee, t);
                    let k = self.b.ins().fsub(one, t);
                    let z = self.f_const(0.0);
                    neg.push(self.b.ins().fcmp(FloatCC::LessThan, k, z));
                    let s = self.b.ins().sqrt(k);
                    let ed = self.b.ins().fmul(e, d.q[q]);
                    coef.push(self.b.ins().fadd(ed, s));
                }
                let mut out = Vec::new();
                for (ic, nc) in x.0.iter().zip(&n.0) {
                    let q = (0..self.q)
                        .map(|q| {
                            let a = self.b.ins().fmul(eta.0[0].q[q], ic.q[q]);
                            let b = self.b.ins().fmul(coef[q], nc.q[q]);
                            let r = self.b.ins().fsub(a, b);
                            let z = self.f_const(0.0);
                            self.blend(neg[q], z, r)
                        })
                        .collect();
                    out.push(Comp { kind: Kind::F, q });
                }
                Val(out)
            }
            Mf::Fma => {
                let t = self.map2(x, arg(1)?, None, |g, _, a, b| g.b.ins().fmul(a, b));
                self.map2(&t, arg(2)?, None, |g, _, a, b| g.b.ins().fadd(a, b))
            }
            Mf::Mix => {
                // x (1 - a) + y a (GLSL 1.10 §8.3).
                let n = x.0.len();
                let a = self.broadcast(arg(2)?, n);
                if a.0[0].kind == Kind::B {
                    return Err(JitError::unsupported("mix with a boolean selector"));
                }
                let y = arg(1)?.clone();
                let one = Val(vec![self.comp_const(Kind::F, 1f32.to_bits())]);
                let om = self.map2(&one, &a, None, |g, _, o, v| g.b.ins().fsub(o, v));
                let l = self.map2(x, &om, None, |g, _, p, v| g.b.ins().fmul(p, v));
                let r = self.map2(&y, &a, None, |g, _, p, v| g.b.ins().fmul(p, v));
                self.map2(&l, &r, None, |g, _, p, v| g.b.ins().fadd(p, v))
            }
            Mf::Step => {
                // step(edge, x) = x < edge ? 0 : 1
                let e = x;
                let v = arg(1)?;
                self.map2(e, v, Some(Kind::F), |g, _, e, v| {
                    let lt = g.b.ins().fcmp(FloatCC::LessThan, v, e);
                    let z = g.f_const(0.0);
                    let one = g.f_const(1.0);
                    g.blend(lt, z, one)
                })
            }
            Mf::SmoothStep => {
                let (e0, e1, v) = (x, arg(1)?, arg(2)?);
                let n = v.0.len();
                let (e0, e1) = (self.broadcast(e0, n), self.broadcast(e1, n));
                let num = self.map2(v, &e0, None, |g, _, a, b| g.b.ins().fsub(a, b));
                let den = self.map2(&e1, &e0, None, |g, _, a, b| g.b.ins().fsub(a, b));
                let t = self.map2(&num, &den, None, |g, _, a, b| g.b.ins().fdiv(a, b));
                let z = Val(vec![self.comp_const(Kind::F, 0f32.to_bits())]);
                let o = Val(vec![self.comp_const(Kind::F, 1f32.to_bits())]);
                let t = self.clamp(&t, &z, &o);
                self.map1(&t, |g, _, t| {
                    let three = g.f_const(3.0);
                    let two = g.f_const(2.0);
                    let tt = g.b.ins().fmul(t, t);
                    let t2 = g.b.ins().fmul(two, t);
                    let s = g.b.ins().fsub(three, t2);
                    g.b.ins().fmul(tt, s)
                })
            }
            Mf::Transpose => {
                let TypeInner::Matrix { columns, rows, .. } = *ty else {
                    return Err(JitError::internal("transpose of a non-matrix"));
                };
                let (c, r) = (columns as usize, rows as usize);
                let mut out = Vec::new();
                for i in 0..r {
                    for j in 0..c {
                        out.push(x.0[j * r + i].clone());
                    }
                }
                Val(out)
            }
            Mf::Outer => {
                // outerProduct(c, r)[j][i] = c[i] r[j]
                let (c, r) = (x, arg(1)?);
                let mut out = Vec::new();
                for rj in &r.0 {
                    for ci in &c.0 {
                        let q = (0..self.q)
                            .map(|q| self.b.ins().fmul(ci.q[q], rj.q[q]))
                            .collect();
                        out.push(Comp { kind: Kind::F, q });
                    }
                }
                Val(out)
            }
            Mf::Determinant => {
                let TypeInner::Matrix { columns, .. } = *ty else {
                    return Err(JitError::internal("determinant of a non-matrix"));
                };
                let n = columns as usize;
                let q = (0..self.q)
                    .map(|q| {
                        let e: Vec<Value> = x.0.iter().map(|c| c.q[q]).collect();
                        self.det(&e, n)
                    })
                    .collect();
                Val(vec![Comp { kind: Kind::F, q }])
            }
            Mf::Inverse => {
                let TypeInner::Matrix { columns, rows, .. } = *ty else {
                    return Err(JitError::internal("inverse of a non-matrix"));
                };
                let n = columns as usize;
                if n != rows as usize {
                    return Err(JitError::internal("inverse of a non-square matrix"));
                }
                let mut out: Vec<Comp> = (0..n * n)
                    .map(|_| Comp {
                        kind: Kind::F,
                        q: Vec::with_capacity(self.q),
                    })
                    .collect();
                for q in 0..self.q {
                    let e: Vec<Value> = x.0.iter().map(|c| c.q[q]).collect();
                    for (k, v) in self.inverse(&e, n).into_iter().enumerate() {
                        out[k].q.push(v);
                    }
                }
                Val(out)
            }
            other => {
                return Err(JitError::unsupported(format!(
                    "built-in function {other:?}"
                )));
            }
        })
    }

    /// Inverse by the adjugate, the same formula and operation order as `vitrail-interp`
    /// (`math::inverse`) so both executors agree; a singular matrix gives ±inf/NaN (undefined,
    /// GLSL 1.40 §8.5). `e` and the result are column-major.
    fn inverse(&mut self, e: &[Value], n: usize) -> Vec<Value> {
        let d = self.det(e, n);
        let mut out = vec![d; n * n];
        for c in 0..n {
            for r in 0..n {
                // out[c][r] = cofactor(r, c) / det (the adjugate is the cofactor transpose).
                let cof = if n == 1 {
                    self.f_const(1.0)
                } else {
                    let mut minor = Vec::with_capacity((n - 1) * (n - 1));
                    for cc in 0..n {
                        if cc == r {
                            continue;
                        }
                        for rr in 0..n {
                            if rr != c {
                                minor.push(e[cc * n + rr]);
                            }
                        }
                    }
                    self.det(&minor, n - 1)
                };
                let cof = if (r + c) % 2 == 0 {
                    cof
                } else {
                    self.b.ins().fneg(cof)
                };
                out[c * n + r] = self.b.ins().fdiv(cof, d);
            }
        }
        out
    }

    /// Determinant by cofactor expansion along the first column (`e` column-major, n ≤ 4).
    fn det(&mut self, e: &[Value], n: usize) -> Value {
        if n == 1 {
            return e[0];
        }
        let mut acc: Option<Value> = None;
        for r in 0..n {
            let mut minor = Vec::new();
            for c in 1..n {
                for rr in 0..n {
                    if rr != r {
                        minor.push(e[c * n + rr]);
                    }
                }
            }
            let m = self.det(&minor, n - 1);
            let t = self.b.ins().fmul(e[r], m);
            acc = Some(match acc {
                None => t,
                Some(a) if r % 2 == 1 => self.b.ins().fsub(a, t),
                Some(a) => self.b.ins().fadd(a, t),
            });
        }
        acc.unwrap_or(e[0])
    }
}
