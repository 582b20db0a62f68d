//! `Expression::Math`: the built-in functions of GLSL 1.10 §8.1–8.4 as naga lowers them
//! (plus the few GLSL 4.50 ones naga's front end can emit for 1.10 sources: `trunc`,
//! `roundEven`, `fma`, the hyperbolic functions, `inverse`, `determinant`, `outerProduct`).
//!
//! Formulas are the spec's own definitions, evaluated in `f32`; transcendentals go through
//! [`crate::fmath`].

use naga::MathFunction as M;
use vitrail_kernel::KernelError;

use crate::InterpError;
use crate::eval::{at, f, fb, l4, m4};
use crate::fmath as fm;
use crate::layout::Kind;
use crate::plan::{ExprPlan, L};

/// Build-time check: the functions [`eval`] implements.
pub(crate) fn check(fun: M) -> Result<(), InterpError> {
    match fun {
        M::Modf | M::Frexp | M::QuantizeToF16 | M::Dot4I8Packed | M::Dot4U8Packed => {
            Err(InterpError::new(format!("built-in function {fun:?}")))
        }
        M::ExtractBits | M::InsertBits | M::FirstTrailingBit | M::FirstLeadingBit => {
            Err(InterpError::new(format!("built-in function {fun:?}")))
        }
        f if format!("{f:?}").starts_with("Pack") || format!("{f:?}").starts_with("Unpack") => {
            Err(InterpError::new(format!("built-in function {fun:?}")))
        }
        _ => Ok(()),
    }
}

fn un(regs: &mut [L], out: ExprPlan, a: ExprPlan, op: impl Fn(f32) -> f32) {
    for k in 0..out.size as usize {
        let v = regs[at(a, k)];
        regs[out.reg as usize + k] = m4(v, |x| fb(op(f(x))));
    }
}

fn bin(regs: &mut [L], out: ExprPlan, a: ExprPlan, b: ExprPlan, op: impl Fn(f32, f32) -> f32) {
    for k in 0..out.size as usize {
        let (x, y) = (regs[at(a, k)], regs[at(b, k)]);
        regs[out.reg as usize + k] = l4(|l| fb(op(f(x[l]), f(y[l]))));
    }
}

fn tri(
    regs: &mut [L],
    out: ExprPlan,
    a: ExprPlan,
    b: ExprPlan,
    c: ExprPlan,
    op: impl Fn(f32, f32, f32) -> f32,
) {
    for k in 0..out.size as usize {
        let (x, y, z) = (regs[at(a, k)], regs[at(b, k)], regs[at(c, k)]);
        regs[out.reg as usize + k] = l4(|l| fb(op(f(x[l]), f(y[l]), f(z[l]))));
    }
}

fn int_bin(regs: &mut [L], out: ExprPlan, a: ExprPlan, b: ExprPlan, op: impl Fn(u32, u32) -> u32) {
    for k in 0..out.size as usize {
        let (x, y) = (regs[at(a, k)], regs[at(b, k)]);
        regs[out.reg as usize + k] = l4(|l| op(x[l], y[l]));
    }
}

/// Lane values of a whole vector argument.
fn vec(regs: &[L], a: ExprPlan) -> [[f32; 4]; 4] {
    let mut v = [[0f32; 4]; 4];
    for k in 0..(a.size as usize).min(4) {
        v[k] = m4(regs[a.reg as usize + k], f);
    }
    v
}

fn dot_lanes(x: &[[f32; 4]; 4], y: &[[f32; 4]; 4], n: usize) -> [f32; 4] {
    let mut d = [0f32; 4];
    for k in 0..n {
        for l in 0..4 {
            d[l] += x[k][l] * y[k][l];
        }
    }
    d
}

fn min_f(x: f32, y: f32) -> f32 {
    if y < x { y } else { x }
}
fn max_f(x: f32, y: f32) -> f32 {
    if x < y { y } else { x }
}

/// Determinant of an n×n column-major matrix by cofactor expansion along the first column.
pub(crate) fn det(m: &[f32], n: usize) -> f32 {
    match n {
        1 => m[0],
        2 => m[0] * m[3] - m[2] * m[1],
        _ => {
            let mut d = 0.0;
            for r in 0..n {
                let mut minor = [0f32; 9];
                let mut w = 0;
                for c in 1..n {
                    for rr in 0..n {
                        if rr != r {
                            minor[w] = m[c * n + rr];
                            w += 1;
                        }
                    }
                }
                let s = if r % 2 == 0 { 1.0 } else { -1.0 };
                d += s * m[r] * det(&minor[..(n - 1) * (n - 1)], n - 1);
            }
            d
        }
    }
}

/// Inverse by the adjugate (undefined, here ±inf/NaN, for a singular matrix: GLSL 4.50 §8.6).
fn inverse(m: &[f32], n: usize, out: &mut [f32]) {
    let d = det(m, n);
    for c in 0..n {
        for r in 0..n {
            // out[c][r] = cofactor(r, c) / det (adjugate is the cofactor transpose).
            let mut minor = [0f32; 9];
            let mut w = 0;
            for cc in 0..n {
                if cc == r {
                    continue;
                }
                for rr in 0..n {
                    if rr != c {
                        minor[w] = m[cc * n + rr];
                        w += 1;
                    }
                }
            }
            let s = if (r + c) % 2 == 0 { 1.0 } else { -1.0 };
            let cof = if n == 1 {
                1.0
            } else {
                det(&minor[..(n - 1) * (n - 1)], n - 1)
            };
            out[c * n + r] = s * cof / d;
        }
    }
}

pub(crate) fn eval(
    regs: &mut [L],
    fun: M,
    out: ExprPlan,
    args: [Option<ExprPlan>; 4],
) -> Result<(), KernelError> {
    let missing = || KernelError::Internal(format!("{fun:?}: missing argument"));
    let a = args[0].ok_or_else(missing)?;
    let b = || args[1].ok_or_else(missing);
    let c = || args[2].ok_or_else(missing);
    let kind = a.shape.kind;
    let o = out.reg as usize;
    match fun {
        M::Abs => match kind {
            Kind::F => un(regs, out, a, f32::abs),
            _ => int_bin(regs, out, a, a, |x, _| (x as i32).wrapping_abs() as u32),
        },
        M::Min | M::Max => {
            let max = fun == M::Max;
            match kind {
                Kind::F => bin(regs, out, a, b()?, if max { max_f } else { min_f }),
                Kind::I => int_bin(regs, out, a, b()?, |x, y| {
                    let (x, y) = (x as i32, y as i32);
                    (if max { x.max(y) } else { x.min(y) }) as u32
                }),
                _ => int_bin(
                    regs,
                    out,
                    a,
                    b()?,
                    |x, y| if max { x.max(y) } else { x.min(y) },
                ),
            }
        }
        M::Clamp => match kind {
            Kind::F => tri(regs, out, a, b()?, c()?, fm::clamp),
            Kind::I => {
                let (lo, hi) = (b()?, c()?);
                for k in 0..out.size as usize {
                    let (x, l0, h0) = (regs[at(a, k)], regs[at(lo, k)], regs[at(hi, k)]);
                    regs[o + k] = [0, 1, 2, 3]
                        .map(|l| (x[l] as i32).max(l0[l] as i32).min(h0[l] as i32) as u32);
                }
            }
            _ => {
                let (lo, hi) = (b()?, c()?);
                for k in 0..out.size as usize {
                    let (x, l0, h0) = (regs[at(a, k)], regs[at(lo, k)], regs[at(hi, k)]);
                    regs[o + k] = l4(|l| x[l].max(l0[l]).min(h0[l]));
                }
            }
        },
        M::Saturate => un(regs, out, a, |x| fm::clamp(x, 0.0, 1.0)),
        M::Cos => un(regs, out, a, fm::cos),
        M::Cosh => un(regs, out, a, fm::cosh),
        M::Sin => un(regs, out, a, fm::sin),
        M::Sinh => un(regs, out, a, fm::sinh),
        M::Tan => un(regs, out, a, fm::tan),
        M::Tanh => un(regs, out, a, fm::tanh),
        M::Acos => un(regs, out, a, fm::acos),
        M::Asin => un(regs, out, a, fm::asin),
        M::Atan => un(regs, out, a, fm::atan),
        M::Atan2 => bin(regs, out, a, b()?, fm::atan2),
        M::Asinh => un(regs, out, a, fm::asinh),
        M::Acosh => un(regs, out, a, fm::acosh),
        M::Atanh => un(regs, out, a, fm::atanh),
        M::Radians => un(regs, out, a, fm::radians),
        M::Degrees => un(regs, out, a, fm::degrees),
        M::Ceil => un(regs, out, a, f32::ceil),
        M::Floor => un(regs, out, a, f32::floor),
        M::Round => un(regs, out, a, f32::round_ties_even),
        M::Fract => un(regs, out, a, fm::fract),
        M::Trunc => un(regs, out, a, f32::trunc),
        M::Ldexp => {
            let e = b()?;
            for k in 0..out.size as usize {
                let (x, y) = (regs[at(a, k)], regs[at(e, k)]);
                regs[o + k] = l4(|l| {
                    let p = (y[l] as i32).clamp(-300, 300);
                    fb((f(x[l]) as f64 * 2f64.powi(p)) as f32)
                });
            }
        }
        M::Exp => un(regs, out, a, fm::exp),
        M::Exp2 => un(regs, out, a, fm::exp2),
        M::Log => un(regs, out, a, fm::log),
        M::Log2 => un(regs, out, a, fm::log2),
        M::Pow => bin(regs, out, a, b()?, fm::pow),
        M::Sqrt => un(regs, out, a, fm::sqrt),
        M::InverseSqrt => un(regs, out, a, fm::inversesqrt),
        M::Sign => match kind {
            Kind::F => un(regs, out, a, fm::sign),
            _ => int_bin(regs, out, a, a, |x, _| (x as i32).signum() as u32),
        },
        M::Fma => tri(regs, out, a, b()?, c()?, f32::mul_add),
        M::Mix => tri(regs, out, a, b()?, c()?, fm::mix),
        M::Step => bin(regs, out, a, b()?, fm::step),
        M::SmoothStep => tri(regs, out, a, b()?, c()?, fm::smoothstep),
        M::Dot => {
            let bb = b()?;
            match kind {
                Kind::F => {
                    let n = a.size as usize;
                    regs[o] = m4(dot_lanes(&vec(regs, a), &vec(regs, bb), n), fb);
                }
                _ => {
                    let mut acc = [0u32; 4];
                    for k in 0..a.size as usize {
                        let (x, y) = (regs[a.reg as usize + k], regs[bb.reg as usize + k]);
                        for l in 0..4 {
                            acc[l] = acc[l].wrapping_add(x[l].wrapping_mul(y[l]));
                        }
                    }
                    regs[o] = acc;
                }
            }
        }
        M::Length => {
            let v = vec(regs, a);
            regs[o] = dot_lanes(&v, &v, a.size as usize).map(|d| fb(fm::sqrt(d)));
        }
        M::Distance => {
            let (x, y) = (vec(regs, a), vec(regs, b()?));
            let mut d = [[0f32; 4]; 4];
            for k in 0..a.size as usize {
                for l in 0..4 {
                    d[k][l] = x[k][l] - y[k][l];
                }
            }
            regs[o] = dot_lanes(&d, &d, a.size as usize).map(|s| fb(fm::sqrt(s)));
        }
        // x · (1 / |x|), as the JIT computes it (one division per vector).
        M::Normalize => {
            let v = vec(regs, a);
            let inv = dot_lanes(&v, &v, a.size as usize).map(|d| 1.0 / fm::sqrt(d));
            for k in 0..a.size as usize {
                regs[o + k] = l4(|l| fb(v[k][l] * inv[l]));
            }
        }
        M::Cross => {
            let (x, y) = (vec(regs, a), vec(regs, b()?));
            for k in 0..3 {
                let (i, j) = ((k + 1) % 3, (k + 2) % 3);
                regs[o + k] = l4(|l| fb(x[i][l] * y[j][l] - y[i][l] * x[j][l]));
            }
        }
        // GLSL 1.10 §8.4: faceforward(N, I, Nref) = dot(Nref, I) < 0 ? N : −N.
        M::FaceForward => {
            let (nn, i, nref) = (vec(regs, a), vec(regs, b()?), vec(regs, c()?));
            let d = dot_lanes(&nref, &i, a.size as usize);
            for k in 0..a.size as usize {
                regs[o + k] = l4(|l| fb(if d[l] < 0.0 { nn[k][l] } else { -nn[k][l] }));
            }
        }
        // reflect(I, N) = I − 2·dot(N, I)·N.
        M::Reflect => {
            let (i, nn) = (vec(regs, a), vec(regs, b()?));
            let d = dot_lanes(&nn, &i, a.size as usize);
            for k in 0..a.size as usize {
                regs[o + k] = l4(|l| fb(i[k][l] - 2.0 * d[l] * nn[k][l]));
            }
        }
        // refract(I, N, eta): k = 1 − eta²(1 − dot(N, I)²); 0 if k < 0, else
        // eta·I − (eta·dot(N, I) + √k)·N.
        M::Refract => {
            let (i, nn) = (vec(regs, a), vec(regs, b()?));
            let eta = m4(regs[c()?.reg as usize], f);
            let d = dot_lanes(&nn, &i, a.size as usize);
            for k in 0..a.size as usize {
                regs[o + k] = l4(|l| {
                    let kk = 1.0 - eta[l] * eta[l] * (1.0 - d[l] * d[l]);
                    if kk < 0.0 {
                        fb(0.0)
                    } else {
                        fb(eta[l] * i[k][l] - (eta[l] * d[l] + fm::sqrt(kk)) * nn[k][l])
                    }
                });
            }
        }
        M::Outer => {
            let (x, y) = (a, b()?);
            let rows = x.size as usize;
            for j in 0..y.size as usize {
                for i in 0..rows {
                    let (p, q) = (regs[x.reg as usize + i], regs[y.reg as usize + j]);
                    regs[o + j * rows + i] = l4(|l| fb(f(p[l]) * f(q[l])));
                }
            }
        }
        M::Transpose => {
            let (cols, rows) = (a.shape.cols as usize, a.shape.rows as usize);
            let mut tmp = [[0u32; 4]; 16];
            for c in 0..cols {
                for r in 0..rows {
                    tmp[r * cols + c] = regs[a.reg as usize + c * rows + r];
                }
            }
            regs[o..o + cols * rows].copy_from_slice(&tmp[..cols * rows]);
        }
        M::Determinant | M::Inverse => {
            let n = a.shape.cols as usize;
            if n != a.shape.rows as usize || !(1..=4).contains(&n) {
                return Err(KernelError::Internal(format!(
                    "{fun:?} of a non-square matrix"
                )));
            }
            let mut res = [[0u32; 4]; 16];
            for l in 0..4 {
                let mut m = [0f32; 16];
                for (k, x) in m.iter_mut().enumerate().take(n * n) {
                    *x = f(regs[a.reg as usize + k][l]);
                }
                if fun == M::Determinant {
                    res[0][l] = fb(det(&m[..n * n], n));
                } else {
                    let mut inv = [0f32; 16];
                    inverse(&m[..n * n], n, &mut inv[..n * n]);
                    for k in 0..n * n {
                        res[k][l] = fb(inv[k]);
                    }
                }
            }
            let cnt = out.size as usize;
            regs[o..o + cnt].copy_from_slice(&res[..cnt]);
        }
        M::CountOneBits => int_bin(regs, out, a, a, |x, _| x.count_ones()),
        M::ReverseBits => int_bin(regs, out, a, a, |x, _| x.reverse_bits()),
        M::CountTrailingZeros => int_bin(regs, out, a, a, |x, _| x.trailing_zeros()),
        M::CountLeadingZeros => int_bin(regs, out, a, a, |x, _| x.leading_zeros()),
        other => {
            return Err(KernelError::Unsupported(format!(
                "built-in function {other:?}"
            )));
        }
    }
    Ok(())
}
