//! Expressions: each one writes its flat value for the 4 lanes into its registers.
//!
//! Dynamic indices are clamped into range for reads and writes (what robust GL implementations
//! do; GLSL 1.10 §4.1.9 leaves out-of-range indexing undefined), integer division by zero gives
//! 0 and shift counts are masked to 5 bits, so no shader input can make the interpreter panic.

use naga::{BinaryOperator as B, Expression as E, Handle, UnaryOperator as U};
use vitrail_kernel::KernelError;

use crate::exec::Exec;
use crate::layout::{Kind, Shape};
use crate::plan::{ExprPlan, L, Place, Root};

#[inline]
pub(crate) fn f(x: u32) -> f32 {
    f32::from_bits(x)
}
#[inline]
pub(crate) fn fb(x: f32) -> u32 {
    x.to_bits()
}

/// Register of component `k` of a value, broadcasting scalars (GLSL's `vec op scalar`).
#[inline]
pub(crate) fn at(p: ExprPlan, k: usize) -> usize {
    p.reg as usize + if p.size == 1 { 0 } else { k }
}

/// Per-lane map and build; `inline(always)` because the crate's debug profile (opt-level 1)
/// would otherwise leave a call per lane in every operator.
#[inline(always)]
pub(crate) fn m4<T: Copy, U>(a: [T; 4], op: impl Fn(T) -> U) -> [U; 4] {
    [op(a[0]), op(a[1]), op(a[2]), op(a[3])]
}
#[inline(always)]
pub(crate) fn l4<T>(mut op: impl FnMut(usize) -> T) -> [T; 4] {
    [op(0), op(1), op(2), op(3)]
}
#[inline(always)]
fn zip4(a: L, b: L, op: impl Fn(u32, u32) -> u32) -> L {
    [
        op(a[0], b[0]),
        op(a[1], b[1]),
        op(a[2], b[2]),
        op(a[3], b[3]),
    ]
}

fn clamp_index(kind: Kind, v: u32, n: u32) -> u32 {
    let i = match kind {
        Kind::I => (v as i32).max(0) as u32,
        _ => v,
    };
    i.min(n.saturating_sub(1))
}

fn bin_lanes(op: B, kind: Kind, a: L, b: L) -> Result<L, KernelError> {
    let bo = |x: bool| x as u32;
    Ok(match kind {
        Kind::F => match op {
            B::Add => zip4(a, b, |x, y| fb(f(x) + f(y))),
            B::Subtract => zip4(a, b, |x, y| fb(f(x) - f(y))),
            B::Multiply => zip4(a, b, |x, y| fb(f(x) * f(y))),
            B::Divide => zip4(a, b, |x, y| fb(f(x) / f(y))),
            B::Modulo => zip4(a, b, |x, y| fb(f(x) % f(y))),
            B::Equal => zip4(a, b, |x, y| bo(f(x) == f(y))),
            B::NotEqual => zip4(a, b, |x, y| bo(f(x) != f(y))),
            B::Less => zip4(a, b, |x, y| bo(f(x) < f(y))),
            B::LessEqual => zip4(a, b, |x, y| bo(f(x) <= f(y))),
            B::Greater => zip4(a, b, |x, y| bo(f(x) > f(y))),
            B::GreaterEqual => zip4(a, b, |x, y| bo(f(x) >= f(y))),
            other => {
                return Err(KernelError::Unsupported(format!(
                    "float operator {other:?}"
                )));
            }
        },
        Kind::I => {
            let i = |x: u32| x as i32;
            match op {
                B::Add => zip4(a, b, |x, y| i(x).wrapping_add(i(y)) as u32),
                B::Subtract => zip4(a, b, |x, y| i(x).wrapping_sub(i(y)) as u32),
                B::Multiply => zip4(a, b, |x, y| i(x).wrapping_mul(i(y)) as u32),
                B::Divide => zip4(a, b, |x, y| i(x).checked_div(i(y)).unwrap_or(0) as u32),
                B::Modulo => zip4(a, b, |x, y| i(x).checked_rem(i(y)).unwrap_or(0) as u32),
                B::Equal => zip4(a, b, |x, y| bo(x == y)),
                B::NotEqual => zip4(a, b, |x, y| bo(x != y)),
                B::Less => zip4(a, b, |x, y| bo(i(x) < i(y))),
                B::LessEqual => zip4(a, b, |x, y| bo(i(x) <= i(y))),
                B::Greater => zip4(a, b, |x, y| bo(i(x) > i(y))),
                B::GreaterEqual => zip4(a, b, |x, y| bo(i(x) >= i(y))),
                B::And => zip4(a, b, |x, y| x & y),
                B::InclusiveOr => zip4(a, b, |x, y| x | y),
                B::ExclusiveOr => zip4(a, b, |x, y| x ^ y),
                B::ShiftLeft => zip4(a, b, |x, y| x << (y & 31)),
                B::ShiftRight => zip4(a, b, |x, y| (i(x) >> (y & 31)) as u32),
                other => return Err(KernelError::Unsupported(format!("int operator {other:?}"))),
            }
        }
        Kind::U => match op {
            B::Add => zip4(a, b, |x, y| x.wrapping_add(y)),
            B::Subtract => zip4(a, b, |x, y| x.wrapping_sub(y)),
            B::Multiply => zip4(a, b, |x, y| x.wrapping_mul(y)),
            B::Divide => zip4(a, b, |x, y| x.checked_div(y).unwrap_or(0)),
            B::Modulo => zip4(a, b, |x, y| x.checked_rem(y).unwrap_or(0)),
            B::Equal => zip4(a, b, |x, y| bo(x == y)),
            B::NotEqual => zip4(a, b, |x, y| bo(x != y)),
            B::Less => zip4(a, b, |x, y| bo(x < y)),
            B::LessEqual => zip4(a, b, |x, y| bo(x <= y)),
            B::Greater => zip4(a, b, |x, y| bo(x > y)),
            B::GreaterEqual => zip4(a, b, |x, y| bo(x >= y)),
            B::And => zip4(a, b, |x, y| x & y),
            B::InclusiveOr => zip4(a, b, |x, y| x | y),
            B::ExclusiveOr => zip4(a, b, |x, y| x ^ y),
            B::ShiftLeft => zip4(a, b, |x, y| x << (y & 31)),
            B::ShiftRight => zip4(a, b, |x, y| x >> (y & 31)),
            other => return Err(KernelError::Unsupported(format!("uint operator {other:?}"))),
        },
        Kind::B => match op {
            B::Equal => zip4(a, b, |x, y| bo((x != 0) == (y != 0))),
            B::NotEqual => zip4(a, b, |x, y| bo((x != 0) != (y != 0))),
            B::LogicalAnd | B::And => zip4(a, b, |x, y| bo(x != 0 && y != 0)),
            B::LogicalOr | B::InclusiveOr => zip4(a, b, |x, y| bo(x != 0 || y != 0)),
            B::ExclusiveOr => zip4(a, b, |x, y| bo((x != 0) != (y != 0))),
            other => return Err(KernelError::Unsupported(format!("bool operator {other:?}"))),
        },
        Kind::Other => {
            return Err(KernelError::Unsupported(format!(
                "operator {op:?} on aggregates"
            )));
        }
    })
}

#[inline(always)]
fn float_op(
    regs: &mut [L],
    lp: ExprPlan,
    rp: ExprPlan,
    out: ExprPlan,
    op: impl Fn(f32, f32) -> f32,
) -> bool {
    for k in 0..out.size as usize {
        let (a, b) = (regs[at(lp, k)], regs[at(rp, k)]);
        regs[out.reg as usize + k] = l4(|l| fb(op(f(a[l]), f(b[l]))));
    }
    true
}

/// Convert one lane value between scalar kinds (GLSL 1.10 §5.4.1 constructors).
fn convert(from: Kind, to: Kind, x: u32) -> u32 {
    match (from, to) {
        (a, b) if a == b => x,
        (Kind::F, Kind::I) => f(x) as i32 as u32, // saturating, NaN → 0: never UB
        (Kind::F, Kind::U) => f(x) as u32,
        (Kind::F, Kind::B) => (f(x) != 0.0) as u32,
        (Kind::I, Kind::F) => fb(x as i32 as f32),
        (Kind::U, Kind::F) => fb(x as f32),
        (Kind::B, Kind::F) => fb((x != 0) as u32 as f32),
        (Kind::I | Kind::U, Kind::B) => (x != 0) as u32,
        (Kind::B, Kind::I | Kind::U) => (x != 0) as u32,
        _ => x, // int ↔ uint keep their bits
    }
}

impl Exec<'_> {
    pub(crate) fn eval(
        &mut self,
        fid: usize,
        h: Handle<naga::Expression>,
    ) -> Result<(), KernelError> {
        let p = self.p;
        let plan = &p.fns[fid];
        let func = p.function(fid);
        let out = plan.exprs[h.index()];
        let ep = |e: Handle<naga::Expression>| plan.exprs[e.index()];
        let o = out.reg as usize;
        match func.expressions[h] {
            // Pre-evaluated at build time or bound at call time.
            E::Literal(_)
            | E::Constant(_)
            | E::ZeroValue(_)
            | E::GlobalVariable(_)
            | E::LocalVariable(_)
            | E::FunctionArgument(_)
            | E::CallResult(_) => {}
            E::Compose { ref components, .. } => {
                let mut pos = o;
                for &c in components {
                    let cp = ep(c);
                    let s = cp.reg as usize;
                    self.regs.copy_within(s..s + cp.size as usize, pos);
                    pos += cp.size as usize;
                }
            }
            E::Splat { value, .. } => {
                let v = self.regs[ep(value).reg as usize];
                self.regs[o..o + out.size as usize].fill(v);
            }
            E::Swizzle {
                size,
                vector,
                pattern,
            } => {
                let vp = ep(vector);
                let mut tmp = [[0u32; 4]; 4];
                for (k, t) in tmp.iter_mut().enumerate().take(size as usize) {
                    *t = self.regs[vp.reg as usize + pattern[k] as usize];
                }
                self.regs[o..o + size as usize].copy_from_slice(&tmp[..size as usize]);
            }
            E::AccessIndex { base, .. } => {
                let bp = ep(base);
                if out.ptr {
                    let mut pl = self.ptrs[plan.ptr_base + base.index()];
                    for x in &mut pl.off {
                        *x += out.a;
                    }
                    self.ptrs[plan.ptr_base + h.index()] = pl;
                } else {
                    let s = bp.reg as usize + out.a as usize;
                    self.regs.copy_within(s..s + out.b as usize, o);
                }
            }
            E::Access { base, index } => {
                let ip = ep(index);
                let iv = self.regs[ip.reg as usize];
                let idx = m4(iv, |v| clamp_index(ip.shape.kind, v, out.b) * out.a);
                if out.ptr {
                    let mut pl = self.ptrs[plan.ptr_base + base.index()];
                    for l in 0..4 {
                        pl.off[l] += idx[l];
                    }
                    self.ptrs[plan.ptr_base + h.index()] = pl;
                } else {
                    let b = ep(base).reg as usize;
                    for k in 0..out.size as usize {
                        self.regs[o + k] = l4(|l| self.regs[b + idx[l] as usize + k][l]);
                    }
                }
            }
            E::Load { pointer } => {
                let pl = self.ptrs[plan.ptr_base + pointer.index()];
                self.load(pl, o, out.size as usize)?;
            }
            E::Unary { op, expr } => {
                let a = ep(expr);
                for k in 0..out.size as usize {
                    let v = self.regs[a.reg as usize + k];
                    self.regs[o + k] = match (op, a.shape.kind) {
                        (U::Negate, Kind::F) => m4(v, |x| x ^ 0x8000_0000),
                        (U::Negate, _) => m4(v, |x| (x as i32).wrapping_neg() as u32),
                        (U::LogicalNot, _) => m4(v, |x| (x == 0) as u32),
                        (U::BitwiseNot, Kind::B) => m4(v, |x| (x == 0) as u32),
                        (U::BitwiseNot, _) => m4(v, |x| !x),
                    };
                }
            }
            E::Binary { op, left, right } => self.binary(op, ep(left), ep(right), out)?,
            E::Select {
                condition,
                accept,
                reject,
            } => {
                let (c, a, r) = (ep(condition), ep(accept), ep(reject));
                for k in 0..out.size as usize {
                    let cv = self.regs[at(c, k)];
                    let av = self.regs[a.reg as usize + k];
                    let rv = self.regs[r.reg as usize + k];
                    self.regs[o + k] = l4(|l| if cv[l] != 0 { av[l] } else { rv[l] });
                }
            }
            E::Relational { fun, argument } => {
                use naga::RelationalFunction as R;
                let a = ep(argument);
                let n = a.size as usize;
                match fun {
                    R::All | R::Any => {
                        let all = fun == R::All;
                        let mut acc = [all as u32; 4];
                        for k in 0..n {
                            let v = self.regs[a.reg as usize + k];
                            for l in 0..4 {
                                let t = v[l] != 0;
                                acc[l] = if all {
                                    acc[l] & t as u32
                                } else {
                                    acc[l] | t as u32
                                };
                            }
                        }
                        self.regs[o] = acc;
                    }
                    R::IsNan | R::IsInf => {
                        for k in 0..n {
                            let v = self.regs[a.reg as usize + k];
                            self.regs[o + k] = m4(v, |x| {
                                let x = f(x);
                                (if fun == R::IsNan {
                                    x.is_nan()
                                } else {
                                    x.is_infinite()
                                }) as u32
                            });
                        }
                    }
                }
            }
            E::As { expr, target } => {
                let a = ep(expr);
                let to = crate::layout::kind_of(target)
                    .map_err(|e| KernelError::Unsupported(e.message))?;
                for k in 0..out.size as usize {
                    let v = self.regs[a.reg as usize + k];
                    self.regs[o + k] = m4(v, |x| convert(a.shape.kind, to, x));
                }
            }
            E::Bitcast { expr, .. } => {
                let s = ep(expr).reg as usize;
                self.regs.copy_within(s..s + out.size as usize, o);
            }
            E::Derivative { axis, expr, .. } => {
                let a = ep(expr);
                let vs = p.stage == naga::ShaderStage::Vertex;
                for k in 0..out.size as usize {
                    let v = m4(self.regs[a.reg as usize + k], f);
                    // Lanes (0,1),(2,3) are horizontal neighbours, (0,2),(1,3) vertical.
                    let dx = [v[1] - v[0], v[1] - v[0], v[3] - v[2], v[3] - v[2]];
                    let dy = [v[2] - v[0], v[3] - v[1], v[2] - v[0], v[3] - v[1]];
                    let r = match axis {
                        _ if vs => [0.0; 4],
                        naga::DerivativeAxis::X => dx,
                        naga::DerivativeAxis::Y => dy,
                        naga::DerivativeAxis::Width => l4(|l| dx[l].abs() + dy[l].abs()),
                    };
                    self.regs[o + k] = m4(r, fb);
                }
            }
            E::Math {
                fun,
                arg,
                arg1,
                arg2,
                arg3,
            } => {
                let args = [Some(ep(arg)), arg1.map(ep), arg2.map(ep), arg3.map(ep)];
                crate::math::eval(self.regs, fun, out, args)?;
            }
            E::ImageSample {
                image,
                coordinate,
                ref level,
                depth_ref,
                ..
            } => {
                let lv = match *level {
                    naga::SampleLevel::Auto => crate::sample::Level::Auto,
                    naga::SampleLevel::Zero => crate::sample::Level::Zero,
                    naga::SampleLevel::Exact(e) => crate::sample::Level::Exact(ep(e)),
                    naga::SampleLevel::Bias(e) => crate::sample::Level::Bias(ep(e)),
                    naga::SampleLevel::Gradient { .. } => {
                        return Err(KernelError::Unsupported("textureGrad".into()));
                    }
                };
                let img = self.regs[ep(image).reg as usize][0] as usize;
                let dref = depth_ref.map(ep);
                crate::sample::sample(self, img, ep(coordinate), lv, dref, out);
            }
            E::ImageQuery { image, ref query } => {
                let img = self.regs[ep(image).reg as usize][0] as usize;
                let lvl = match *query {
                    naga::ImageQuery::Size { level } => level.map(ep),
                    _ => None,
                };
                crate::sample::query(self, img, query, lvl, out)?;
            }
            ref other => {
                return Err(KernelError::Unsupported(format!("expression {other:?}")));
            }
        }
        Ok(())
    }

    fn load(&mut self, pl: Place, o: usize, size: usize) -> Result<(), KernelError> {
        match pl.root {
            Root::Mem => {
                for k in 0..size {
                    let mut v = [0u32; 4];
                    for (l, x) in v.iter_mut().enumerate() {
                        *x = self.mem.get(pl.off[l] as usize + k).map_or(0, |m| m[l]);
                    }
                    self.regs[o + k] = v;
                }
            }
            Root::Uniform(g) => {
                let up = self.p.uniforms[g as usize]
                    .as_ref()
                    .ok_or_else(|| KernelError::Internal("uniform without a layout".into()))?;
                let bytes = if up.legacy {
                    self.env.legacy.as_bytes()
                } else {
                    self.env.uniforms
                };
                for k in 0..size {
                    let mut v = [0u32; 4];
                    for (l, x) in v.iter_mut().enumerate() {
                        // A short arena reads as zeros rather than failing the draw.
                        *x = up
                            .offsets
                            .get(pl.off[l] as usize + k)
                            .and_then(|&b| bytes.get(b as usize..b as usize + 4))
                            .map_or(0, |s| u32::from_le_bytes([s[0], s[1], s[2], s[3]]));
                    }
                    self.regs[o + k] = v;
                }
            }
        }
        Ok(())
    }

    fn binary(
        &mut self,
        op: B,
        lp: ExprPlan,
        rp: ExprPlan,
        out: ExprPlan,
    ) -> Result<(), KernelError> {
        let (ls, rs) = (lp.shape, rp.shape);
        let is_scalar = |s: Shape| s.rows == 1 && s.cols == 1;
        if op == B::Multiply
            && (ls.is_matrix() || rs.is_matrix())
            && !is_scalar(ls)
            && !is_scalar(rs)
        {
            // Linear-algebra product (GLSL 1.10 §5.11): left as (cols, rows), a left vector
            // is a row (n, 1), a right vector a column (1, n).
            let (lc, lr) = if ls.is_matrix() {
                (ls.cols as usize, ls.rows as usize)
            } else {
                (ls.rows as usize, 1)
            };
            let (rc, rr) = if rs.is_matrix() {
                (rs.cols as usize, rs.rows as usize)
            } else {
                (1, rs.rows as usize)
            };
            if lc != rr {
                return Err(KernelError::Internal(
                    "matrix product of mismatched sizes".into(),
                ));
            }
            let mut tmp = [[0u32; 4]; 16];
            for j in 0..rc {
                for i in 0..lr {
                    let mut acc = [0f32; 4];
                    for k in 0..lc {
                        let a = self.regs[lp.reg as usize + k * lr + i];
                        let b = self.regs[rp.reg as usize + j * rr + k];
                        for l in 0..4 {
                            acc[l] += f(a[l]) * f(b[l]);
                        }
                    }
                    tmp[j * lr + i] = m4(acc, fb);
                }
            }
            let n = (rc * lr).min(out.size as usize);
            self.regs[out.reg as usize..out.reg as usize + n].copy_from_slice(&tmp[..n]);
            return Ok(());
        }
        let kind = if ls.kind == Kind::Other {
            rs.kind
        } else {
            ls.kind
        };
        // The float arithmetic of shading code, with the operator chosen once per expression.
        if kind == Kind::F {
            let regs = &mut *self.regs;
            let done = match op {
                B::Add => float_op(regs, lp, rp, out, |x, y| x + y),
                B::Subtract => float_op(regs, lp, rp, out, |x, y| x - y),
                B::Multiply => float_op(regs, lp, rp, out, |x, y| x * y),
                B::Divide => float_op(regs, lp, rp, out, |x, y| x / y),
                _ => false,
            };
            if done {
                return Ok(());
            }
        }
        for k in 0..out.size as usize {
            let a = self.regs[at(lp, k)];
            let b = self.regs[at(rp, k)];
            self.regs[out.reg as usize + k] = bin_lanes(op, kind, a, b)?;
        }
        Ok(())
    }
}
