//! Expressions: values, places (pointer expressions), operators, conversions, derivatives and
//! texture sampling.

use cranelift_codegen::ir::condcodes::{FloatCC, IntCC};
use cranelift_codegen::ir::types::{F32, F32X4, I32, I32X4};
use cranelift_codegen::ir::{InstBuilder, MemFlagsData, Value};
use naga::{BinaryOperator as Bo, Expression as E, Handle, Literal, TypeInner, UnaryOperator};
use vitrail_kernel::BindingTarget;

use super::{Arg, Cached, Comp, Frame, Gen, Place, Val};
use crate::JitError;
use crate::env;
use crate::layout::{self, Kind};

impl<'a> Gen<'a, '_> {
    pub(super) fn ty_of(&self, fr: &Frame<'a>, h: Handle<naga::Expression>) -> &'a TypeInner {
        fr.finfo[h].ty.inner_with(&self.m.types)
    }

    pub(super) fn is_pointer(&self, fr: &Frame<'a>, h: Handle<naga::Expression>) -> bool {
        matches!(
            self.ty_of(fr, h),
            TypeInner::Pointer { .. } | TypeInner::ValuePointer { .. }
        )
    }

    pub(super) fn resolve_global(
        &mut self,
        fr: &Frame<'a>,
        h: Handle<naga::Expression>,
    ) -> Result<Handle<naga::GlobalVariable>, JitError> {
        match fr.fun.expressions[h] {
            E::GlobalVariable(g) => Ok(g),
            E::FunctionArgument(i) => match fr.args.get(i as usize) {
                Some(Arg::Global(g)) => Ok(*g),
                _ => Err(JitError::internal("image argument not bound to a global")),
            },
            ref other => Err(JitError::unsupported(format!(
                "texture or sampler from {other:?}"
            ))),
        }
    }

    pub(super) fn eval_place(
        &mut self,
        fr: &mut Frame<'a>,
        h: Handle<naga::Expression>,
    ) -> Result<Place, JitError> {
        if let Some(Cached::Place(p)) = &fr.cache[h.index()] {
            return Ok(p.clone());
        }
        match fr.fun.expressions[h] {
            E::LocalVariable(l) => {
                let ty = self.m.types[fr.fun.local_variables[l].ty].inner.clone();
                Ok(Place {
                    root: super::Root::Vars(fr.locals[l.index()]),
                    base: 0,
                    dyns: Vec::new(),
                    ty,
                })
            }
            E::GlobalVariable(g) => self.global_place(g),
            E::FunctionArgument(i) => match fr.args.get(i as usize) {
                Some(Arg::Place(p)) => Ok(p.clone()),
                _ => Err(JitError::internal("pointer argument not bound to a place")),
            },
            E::AccessIndex { base, index } => {
                let p = self.eval_place(fr, base)?;
                self.place_child(p, index)
            }
            E::Access { base, index } => {
                let p = self.eval_place(fr, base)?;
                let i = self.eval(fr, index)?;
                let idx = self.index_lanes(&i.0[0]);
                self.place_dyn(p, idx)
            }
            ref other => Err(JitError::unsupported(format!(
                "pointer expression {other:?}"
            ))),
        }
    }

    fn index_lanes(&mut self, c: &Comp) -> Vec<Value> {
        match c.kind {
            Kind::F => {
                c.q.iter()
                    .map(|&v| self.b.ins().fcvt_to_sint_sat(I32X4, v))
                    .collect()
            }
            // An unsigned index above i32::MAX reads as negative and clamps to 0; fine for GLSL
            // where out-of-range indices are undefined.
            _ => c.q.clone(),
        }
    }

    fn literal(&mut self, lit: Literal) -> Result<Comp, JitError> {
        Ok(match lit {
            Literal::F32(x) => self.comp_const(Kind::F, x.to_bits()),
            Literal::AbstractFloat(x) => self.comp_const(Kind::F, (x as f32).to_bits()),
            Literal::I32(x) => self.comp_const(Kind::I, x as u32),
            Literal::AbstractInt(x) => self.comp_const(Kind::I, x as i32 as u32),
            Literal::U32(x) => self.comp_const(Kind::U, x),
            Literal::Bool(x) => self.comp_const(Kind::B, x as u32),
            other => return Err(JitError::unsupported(format!("literal {other:?}"))),
        })
    }

    fn zero_of(&mut self, ty: Handle<naga::Type>) -> Result<Val, JitError> {
        let kinds = layout::flat_kinds(self.m, &self.m.types[ty].inner)?;
        Ok(Val(kinds
            .into_iter()
            .map(|k| self.comp_const(k, 0))
            .collect()))
    }

    /// A constant expression of `module.global_expressions` (constants, global initialisers).
    pub(super) fn const_expr(&mut self, h: Handle<naga::Expression>) -> Result<Val, JitError> {
        match self.m.global_expressions[h] {
            E::Literal(l) => Ok(Val(vec![self.literal(l)?])),
            E::Constant(c) => self.const_expr(self.m.constants[c].init),
            E::ZeroValue(ty) => self.zero_of(ty),
            E::Compose { ref components, .. } => {
                let mut out = Vec::new();
                for &c in components {
                    out.extend(self.const_expr(c)?.0);
                }
                Ok(Val(out))
            }
            E::Splat { size, value } => {
                let v = self.const_expr(value)?;
                Ok(Val(vec![v.0[0].clone(); size as usize]))
            }
            ref other => Err(JitError::unsupported(format!(
                "constant expression {other:?}"
            ))),
        }
    }

    pub(super) fn eval(
        &mut self,
        fr: &mut Frame<'a>,
        h: Handle<naga::Expression>,
    ) -> Result<Val, JitError> {
        if let Some(Cached::Val(v)) = &fr.cache[h.index()] {
            return Ok(v.clone());
        }
        let expr = &fr.fun.expressions[h];
        Ok(match *expr {
            E::Literal(l) => Val(vec![self.literal(l)?]),
            E::Constant(c) => self.const_expr(self.m.constants[c].init)?,
            E::ZeroValue(ty) => self.zero_of(ty)?,
            E::Compose { ref components, .. } => {
                let mut out = Vec::new();
                for &c in components {
                    out.extend(self.eval(fr, c)?.0);
                }
                Val(out)
            }
            E::Splat { size, value } => {
                let v = self.eval(fr, value)?;
                Val(vec![v.0[0].clone(); size as usize])
            }
            E::Swizzle {
                size,
                vector,
                pattern,
            } => {
                let v = self.eval(fr, vector)?;
                Val((0..size as usize)
                    .map(|i| v.0[pattern[i] as usize].clone())
                    .collect())
            }
            E::AccessIndex { base, index } => {
                if self.is_pointer(fr, base) {
                    return Err(JitError::internal(
                        "pointer AccessIndex evaluated as a value",
                    ));
                }
                let ty = self.ty_of(fr, base);
                let (off, child) = layout::flat_child(self.m, ty, index)?;
                let n = layout::flat_len(self.m, &child)?;
                let v = self.eval(fr, base)?;
                Val(v.0[off..off + n].to_vec())
            }
            E::Access { base, index } => {
                let ty = self.ty_of(fr, base);
                let count = layout::child_count(ty)?;
                let (_, child) = layout::flat_child(self.m, ty, 0)?;
                let n = layout::flat_len(self.m, &child)?;
                let v = self.eval(fr, base)?;
                let i = self.eval(fr, index)?;
                let idx = self.index_lanes(&i.0[0]);
                // Select chain; clamps the index (notes §3.4 item 3).
                let mut acc: Vec<Comp> = v.0[..n].to_vec();
                for k in 1..count as usize {
                    for q in 0..self.q {
                        let c = self.i_const(k as i32);
                        let ge = self
                            .b
                            .ins()
                            .icmp(IntCC::SignedGreaterThanOrEqual, idx[q], c);
                        for (j, a) in acc.iter_mut().enumerate() {
                            a.q[q] = self.blend(ge, v.0[k * n + j].q[q], a.q[q]);
                        }
                    }
                }
                Val(acc)
            }
            E::FunctionArgument(i) => match fr.args.get(i as usize) {
                Some(Arg::Val(v)) => v.clone(),
                _ => return Err(JitError::internal("value argument not bound")),
            },
            E::Load { pointer } => {
                let p = self.eval_place(fr, pointer)?;
                self.load_place(&p)?
            }
            E::CallResult(_) => return Err(JitError::internal("call result used before its call")),
            E::Unary { op, expr } => {
                let v = self.eval(fr, expr)?;
                if let Some(out) = self.scalar_map(&v, None, |g, k, x| {
                    Some(match (op, k) {
                        (UnaryOperator::Negate, Kind::F) => g.fneg_v(x),
                        (UnaryOperator::Negate, _) => g.b.ins().ineg(x),
                        (UnaryOperator::LogicalNot, _) => g.scalar_not(x),
                        (UnaryOperator::BitwiseNot, _) => g.b.ins().bnot(x),
                    })
                }) {
                    return Ok(out);
                }
                self.map1(&v, |g, k, x| match (op, k) {
                    (UnaryOperator::Negate, Kind::F) => g.fneg_v(x),
                    (UnaryOperator::Negate, _) => g.b.ins().ineg(x),
                    (UnaryOperator::LogicalNot | UnaryOperator::BitwiseNot, _) => g.b.ins().bnot(x),
                })
            }
            E::Binary { op, left, right } => {
                let lt = self.ty_of(fr, left);
                let rt = self.ty_of(fr, right);
                let a = self.eval(fr, left)?;
                let b = self.eval(fr, right)?;
                self.binary(op, lt, rt, &a, &b)?
            }
            E::Select {
                condition,
                accept,
                reject,
            } => {
                let c = self.eval(fr, condition)?;
                let a = self.eval(fr, accept)?;
                let r = self.eval(fr, reject)?;
                if let Some(out) = self.scalar_select(&c, &a, &r) {
                    return Ok(out);
                }
                let mut out = Vec::with_capacity(a.0.len());
                for (i, (ac, rc)) in a.0.iter().zip(&r.0).enumerate() {
                    let cc = &c.0[if c.0.len() == 1 { 0 } else { i }];
                    let q = (0..self.q)
                        .map(|q| self.blend(cc.q[q], ac.q[q], rc.q[q]))
                        .collect();
                    out.push(Comp { kind: ac.kind, q });
                }
                Val(out)
            }
            E::Relational { fun, argument } => {
                use naga::RelationalFunction as R;
                let v = self.eval(fr, argument)?;
                match fun {
                    R::All | R::Any => {
                        let mut acc = v.0[0].q.clone();
                        for c in &v.0[1..] {
                            for q in 0..self.q {
                                acc[q] = if fun == R::All {
                                    self.b.ins().band(acc[q], c.q[q])
                                } else {
                                    self.b.ins().bor(acc[q], c.q[q])
                                };
                            }
                        }
                        Val(vec![Comp {
                            kind: Kind::B,
                            q: acc,
                        }])
                    }
                    R::IsNan => {
                        self.map1_kind(&v, Kind::B, |g, x| g.b.ins().fcmp(FloatCC::Unordered, x, x))
                    }
                    R::IsInf => self.map1_kind(&v, Kind::B, |g, x| {
                        let a = g.b.ins().fabs(x);
                        let inf = g.f_const(f32::INFINITY);
                        g.b.ins().fcmp(FloatCC::Equal, a, inf)
                    }),
                }
            }
            E::Math {
                fun,
                arg,
                arg1,
                arg2,
                arg3,
            } => {
                let ty = self.ty_of(fr, arg);
                let mut args = vec![self.eval(fr, arg)?];
                for a in [arg1, arg2, arg3].into_iter().flatten() {
                    args.push(self.eval(fr, a)?);
                }
                self.math(fun, ty, &args)?
            }
            E::As { expr, target } => {
                let v = self.eval(fr, expr)?;
                let to = Kind::of(target)?;
                if let Some(out) =
                    self.scalar_map(&v, Some(to), |g, k, x| g.convert_scalar(k, to, x))
                {
                    return Ok(out);
                }
                self.convert(&v, to)
            }
            E::Derivative { axis, ctrl, expr } => {
                use naga::{DerivativeAxis as Ax, DerivativeControl as Ct};
                if self.stage != naga::ShaderStage::Fragment {
                    return Err(JitError::unsupported(
                        "derivative outside a fragment shader",
                    ));
                }
                let v = self.eval(fr, expr)?;
                let coarse = ctrl == Ct::Coarse;
                self.map1(&v, |g, _, x| {
                    let dx = |g: &mut Gen<'_, '_>, x| {
                        let (a, b) = if coarse {
                            ([1, 1, 1, 1], [0, 0, 0, 0])
                        } else {
                            ([1, 1, 3, 3], [0, 0, 2, 2])
                        };
                        let hi = g.shuffle_lanes(x, a);
                        let lo = g.shuffle_lanes(x, b);
                        g.b.ins().fsub(hi, lo)
                    };
                    let dy = |g: &mut Gen<'_, '_>, x| {
                        let (a, b) = if coarse {
                            ([2, 2, 2, 2], [0, 0, 0, 0])
                        } else {
                            ([2, 3, 2, 3], [0, 1, 0, 1])
                        };
                        let hi = g.shuffle_lanes(x, a);
                        let lo = g.shuffle_lanes(x, b);
                        g.b.ins().fsub(hi, lo)
                    };
                    match axis {
                        Ax::X => dx(g, x),
                        Ax::Y => dy(g, x),
                        Ax::Width => {
                            let a = dx(g, x);
                            let b = dy(g, x);
                            let a = g.b.ins().fabs(a);
                            let b = g.b.ins().fabs(b);
                            g.b.ins().fadd(a, b)
                        }
                    }
                })
            }
            E::ImageSample {
                image,
                coordinate,
                array_index,
                offset,
                level,
                depth_ref,
                gather,
                ..
            } => {
                if gather.is_some() || array_index.is_some() || offset.is_some() {
                    return Err(JitError::unsupported(
                        "texture gather, array or offset lookup",
                    ));
                }
                let g = self.resolve_global(fr, image)?;
                let coords = self.eval(fr, coordinate)?;
                let dref = match depth_ref {
                    Some(d) => Some(self.eval(fr, d)?),
                    None => None,
                };
                let (mode, lod) = match level {
                    naga::SampleLevel::Auto if self.stage == naga::ShaderStage::Fragment => {
                        (env::LOD_IMPLICIT, None)
                    }
                    naga::SampleLevel::Auto | naga::SampleLevel::Zero => (env::LOD_EXPLICIT, None),
                    naga::SampleLevel::Exact(e) => (env::LOD_EXPLICIT, Some(self.eval(fr, e)?)),
                    // GLSL 1.10 §8.7: the bias form exists only in fragment shaders.
                    naga::SampleLevel::Bias(e) if self.stage == naga::ShaderStage::Fragment => {
                        (env::LOD_IMPLICIT, Some(self.eval(fr, e)?))
                    }
                    _ => {
                        return Err(JitError::unsupported(
                            "texture lookup with gradients or vertex bias",
                        ));
                    }
                };
                let scalar_result = matches!(self.ty_of(fr, h), TypeInner::Scalar(_));
                self.sample(g, &coords, dref.as_ref(), mode, lod.as_ref(), scalar_result)?
            }
            ref other => return Err(JitError::unsupported(format!("expression {other:?}"))),
        })
    }

    fn sample(
        &mut self,
        g: Handle<naga::GlobalVariable>,
        coords: &Val,
        dref: Option<&Val>,
        mode: u32,
        lod: Option<&Val>,
        scalar_result: bool,
    ) -> Result<Val, JitError> {
        let gv = &self.m.global_variables[g];
        let rb = gv
            .binding
            .as_ref()
            .ok_or_else(|| JitError::unsupported("texture without binding"))?;
        let Some(BindingTarget::Texture { unit_offset, kind }) = self.bindings.get(rb.binding)
        else {
            return Err(JitError::unsupported(format!(
                "texture binding {} has no texture target",
                rb.binding
            )));
        };
        self.arena_bytes = self.arena_bytes.max(unit_offset + 4);
        let kind_no = env::SAMPLER_KINDS
            .iter()
            .position(|&k| k == kind)
            .unwrap_or(1) as i64;
        // A baked unit and texture class: a direct call to the entry for this kind, LOD mode
        // and class, with the unit number as its first argument (no arena read, no dispatch).
        let baked = self
            .spec
            .iter()
            .find(|s| s.binding == rb.binding)
            .map(|s| (s.unit, env::specialised_helper(kind, mode, s.class)));
        let (helper_fn, first_arg) = match baked {
            Some((unit, f)) => (f, unit as i64),
            None => (env::sample_helper as *const (), unit_offset as i64),
        };
        let helper = self.b.ins().iconst(self.ptr, helper_fn as usize as i64);
        let flags = MemFlagsData::trusted();
        let zero = self.f_const(0.0);
        let mut out: Vec<Comp> = (0..4)
            .map(|_| Comp {
                kind: Kind::F,
                q: Vec::new(),
            })
            .collect();
        for q in 0..self.q {
            let buf = self.b.ins().stack_addr(self.ptr, self.scratch, 0);
            for c in 0..4 {
                let mut v = coords.0.get(c).map_or(zero, |x| x.q[q]);
                if c == 2
                    && let Some(d) = dref
                {
                    // Shadow lookups carry the reference in r (`sample_quad`'s layout).
                    v = d.0[0].q[q];
                }
                self.b
                    .ins()
                    .store(flags, v, buf, (env::SB_COORDS + 4 * c as i32) * 4);
            }
            let l = lod.map_or(zero, |x| x.0[0].q[q]);
            self.b.ins().store(flags, l, buf, env::SB_LOD * 4);
            let uo = self.b.ins().iconst(I32, first_arg);
            let kn = self.b.ins().iconst(I32, kind_no);
            let md = self.b.ins().iconst(I32, mode as i64);
            self.b
                .ins()
                .call_indirect(self.sample_sig, helper, &[self.env, uo, kn, md, buf]);
            for (c, o) in out.iter_mut().enumerate() {
                let v = self
                    .b
                    .ins()
                    .load(F32X4, flags, buf, (env::SB_OUT + 4 * c as i32) * 4);
                o.q.push(v);
            }
        }
        if scalar_result {
            out.truncate(1);
        }
        Ok(Val(out))
    }

    // ---- uniform (scalar) helpers --------------------------------------------------------

    /// Element-wise over a value whose components are all uniform scalars: one scalar
    /// operation per component, splatted. `None` when some component is not a scalar splat (or
    /// `f` declines).
    fn scalar_map(
        &mut self,
        v: &Val,
        kind: Option<Kind>,
        mut f: impl FnMut(&mut Self, Kind, Value) -> Option<Value>,
    ) -> Option<Val> {
        let xs: Vec<Value> =
            v.0.iter()
                .map(|c| self.scalar_of(c))
                .collect::<Option<_>>()?;
        let mut out = Vec::with_capacity(xs.len());
        for (c, x) in v.0.iter().zip(xs) {
            let k = kind.unwrap_or(c.kind);
            let r = f(self, c.kind, x)?;
            out.push(self.uni_comp(k, r));
        }
        Some(Val(out))
    }

    fn scalar_select(&mut self, c: &Val, a: &Val, r: &Val) -> Option<Val> {
        let cs: Vec<Value> =
            c.0.iter()
                .map(|x| self.scalar_of(x))
                .collect::<Option<_>>()?;
        let as_: Vec<Value> =
            a.0.iter()
                .map(|x| self.scalar_of(x))
                .collect::<Option<_>>()?;
        let rs: Vec<Value> =
            r.0.iter()
                .map(|x| self.scalar_of(x))
                .collect::<Option<_>>()?;
        let mut out = Vec::with_capacity(as_.len());
        for (i, (&x, &y)) in as_.iter().zip(&rs).enumerate() {
            let cc = cs[if cs.len() == 1 { 0 } else { i }];
            let s = self.b.ins().select(cc, x, y);
            out.push(self.uni_comp(a.0[i].kind, s));
        }
        Some(Val(out))
    }

    fn scalar_binary(&mut self, op: Bo, a: &Val, b: &Val, kind: Option<Kind>) -> Option<Val> {
        let xs: Vec<Value> =
            a.0.iter()
                .map(|c| self.scalar_of(c))
                .collect::<Option<_>>()?;
        let ys: Vec<Value> =
            b.0.iter()
                .map(|c| self.scalar_of(c))
                .collect::<Option<_>>()?;
        let n = xs.len().max(ys.len());
        let mut out = Vec::with_capacity(n);
        for i in 0..n {
            let x = xs[if xs.len() == 1 { 0 } else { i }];
            let y = ys[if ys.len() == 1 { 0 } else { i }];
            let k = a.0[if a.0.len() == 1 { 0 } else { i }].kind;
            let r = self.binary_op(op, k, x, y);
            out.push(self.uni_comp(kind.unwrap_or(k), r));
        }
        Some(Val(out))
    }

    /// The scalar twin of `convert` (booleans are 0/-1 masks).
    fn convert_scalar(&mut self, from: Kind, to: Kind, x: Value) -> Option<Value> {
        Some(match (from, to) {
            (Kind::F, Kind::F) => x,
            (Kind::F, Kind::I) => self.b.ins().fcvt_to_sint_sat(I32, x),
            (Kind::F, Kind::U) => self.b.ins().fcvt_to_uint_sat(I32, x),
            (Kind::F, Kind::B) => {
                let z = self.b.ins().f32const(0.0);
                let c = self.b.ins().fcmp(FloatCC::NotEqual, x, z);
                self.scalar_mask(c)
            }
            (Kind::B, Kind::F) => {
                let one = self.b.ins().f32const(1.0);
                let z = self.b.ins().f32const(0.0);
                self.b.ins().select(x, one, z)
            }
            (Kind::B, Kind::I | Kind::U) => self.b.ins().band_imm_u(x, 1),
            (Kind::I, Kind::F) => self.b.ins().fcvt_from_sint(F32, x),
            (Kind::U, Kind::F) => self.b.ins().fcvt_from_uint(F32, x),
            (Kind::I | Kind::U, Kind::B) => {
                let c = self.b.ins().icmp_imm_s(IntCC::NotEqual, x, 0);
                self.scalar_mask(c)
            }
            (Kind::I | Kind::U | Kind::B, _) => x,
        })
    }

    // ---- element-wise helpers ----------------------------------------------------------

    pub(super) fn map1(
        &mut self,
        v: &Val,
        mut f: impl FnMut(&mut Self, Kind, Value) -> Value,
    ) -> Val {
        Val(v
            .0
            .iter()
            .map(|c| Comp {
                kind: c.kind,
                q: c.q.iter().map(|&x| f(self, c.kind, x)).collect(),
            })
            .collect())
    }

    pub(super) fn map1_kind(
        &mut self,
        v: &Val,
        kind: Kind,
        mut f: impl FnMut(&mut Self, Value) -> Value,
    ) -> Val {
        Val(v
            .0
            .iter()
            .map(|c| Comp {
                kind,
                q: c.q.iter().map(|&x| f(self, x)).collect(),
            })
            .collect())
    }

    /// Element-wise over two values, broadcasting a one-component operand.
    pub(super) fn map2(
        &mut self,
        a: &Val,
        b: &Val,
        kind: Option<Kind>,
        mut f: impl FnMut(&mut Self, Kind, Value, Value) -> Value,
    ) -> Val {
        let n = a.0.len().max(b.0.len());
        let mut out = Vec::with_capacity(n);
        for i in 0..n {
            let ac = &a.0[if a.0.len() == 1 { 0 } else { i }];
            let bc = &b.0[if b.0.len() == 1 { 0 } else { i }];
            let q = (0..self.q)
                .map(|q| f(self, ac.kind, ac.q[q], bc.q[q]))
                .collect();
            out.push(Comp {
                kind: kind.unwrap_or(ac.kind),
                q,
            });
        }
        Val(out)
    }

    fn convert(&mut self, v: &Val, to: Kind) -> Val {
        self.map1_kind(v, to, |g, x| {
            let from_f = g.b.func.dfg.value_type(x) == F32X4;
            match (from_f, to) {
                (true, Kind::F) => x,
                (true, Kind::I) => g.b.ins().fcvt_to_sint_sat(I32X4, x),
                (true, Kind::U) => g.b.ins().fcvt_to_uint_sat(I32X4, x),
                (true, Kind::B) => {
                    let z = g.f_const(0.0);
                    g.b.ins().fcmp(FloatCC::NotEqual, x, z)
                }
                (false, _) => x,
            }
        })
        .fix_from_int(self, v, to)
    }
}

impl Val {
    /// Second half of `convert` for integer and boolean sources (needs the source kinds).
    fn fix_from_int(self, g: &mut Gen<'_, '_>, src: &Val, to: Kind) -> Val {
        let mut out = self;
        for (o, s) in out.0.iter_mut().zip(&src.0) {
            if s.kind == Kind::F {
                continue;
            }
            for x in o.q.iter_mut() {
                *x = match (s.kind, to) {
                    (Kind::B, Kind::F) => {
                        let one = g.f_const(1.0);
                        let z = g.f_const(0.0);
                        g.blend(*x, one, z)
                    }
                    (Kind::B, Kind::I | Kind::U) => {
                        let one = g.i_const(1);
                        g.b.ins().band(*x, one)
                    }
                    (Kind::I, Kind::F) => g.b.ins().fcvt_from_sint(F32X4, *x),
                    (Kind::U, Kind::F) => g.b.ins().fcvt_from_uint(F32X4, *x),
                    (Kind::I | Kind::U, Kind::B) => {
                        let z = g.i_const(0);
                        g.b.ins().icmp(IntCC::NotEqual, *x, z)
                    }
                    _ => *x,
                };
            }
        }
        out
    }
}

impl<'a> Gen<'a, '_> {
    fn binary(
        &mut self,
        op: Bo,
        lt: &TypeInner,
        rt: &TypeInner,
        a: &Val,
        b: &Val,
    ) -> Result<Val, JitError> {
        if op == Bo::Multiply {
            match (lt, rt) {
                (&TypeInner::Matrix { columns, rows, .. }, &TypeInner::Vector { .. }) => {
                    return Ok(self.mat_vec(a, columns as usize, rows as usize, b));
                }
                (&TypeInner::Vector { .. }, &TypeInner::Matrix { columns, rows, .. }) => {
                    return Ok(self.vec_mat(a, b, columns as usize, rows as usize));
                }
                (
                    &TypeInner::Matrix {
                        columns: k,
                        rows: r,
                        ..
                    },
                    &TypeInner::Matrix { columns: c, .. },
                ) => {
                    let (k, r, c) = (k as usize, r as usize, c as usize);
                    let mut out = Vec::new();
                    for col in 0..c {
                        let bcol = Val(b.0[col * k..(col + 1) * k].to_vec());
                        out.extend(self.mat_vec(a, k, r, &bcol).0);
                    }
                    return Ok(Val(out));
                }
                _ => {}
            }
        }
        let cmp = matches!(
            op,
            Bo::Equal | Bo::NotEqual | Bo::Less | Bo::LessEqual | Bo::Greater | Bo::GreaterEqual
        );
        let out_kind = if cmp { Some(Kind::B) } else { None };
        if let Some(v) = self.scalar_binary(op, a, b, out_kind) {
            return Ok(v);
        }
        if matches!(op, Bo::ShiftLeft | Bo::ShiftRight) {
            return Ok(self.map2(a, b, None, |g, k, x, y| g.shift_lane(op, k, x, y)));
        }
        Ok(self.map2(a, b, out_kind, |g, k, x, y| g.binary_op(op, k, x, y)))
    }

    /// `<<` / `>>` per lane. Cranelift's vector shifts take one scalar count for all lanes, so
    /// each lane is shifted on its own; the count is masked to 0..31 like the interpreter (an
    /// out-of-range count is undefined in GLSL 1.30 §5.9, GLSL 1.10 reserves the operators).
    /// `>>` is arithmetic on `int` and logical on `uint` (GLSL 1.30 §5.9).
    fn shift_lane(&mut self, op: Bo, k: Kind, x: Value, y: Value) -> Value {
        let mut out = x;
        for l in 0..4u8 {
            let xl = self.b.ins().extractlane(x, l);
            let yl = self.b.ins().extractlane(y, l);
            let n = self.b.ins().band_imm_u(yl, 31);
            let r = match (op, k) {
                (Bo::ShiftLeft, _) => self.b.ins().ishl(xl, n),
                (_, Kind::U) => self.b.ins().ushr(xl, n),
                _ => self.b.ins().sshr(xl, n),
            };
            out = self.b.ins().insertlane(out, r, l);
        }
        out
    }

    /// `x op y` on one vector per quad or, for uniform values, on scalars: the same
    /// operations in the same order either way; comparisons give 0/-1 masks of the operands'
    /// width (scalar booleans as i32).
    fn binary_op(&mut self, op: Bo, k: Kind, x: Value, y: Value) -> Value {
        let scalar = !self.b.func.dfg.value_type(x).is_vector();
        match (op, k) {
            (Bo::Add, Kind::F) => self.b.ins().fadd(x, y),
            (Bo::Add, _) => self.b.ins().iadd(x, y),
            (Bo::Subtract, Kind::F) => self.b.ins().fsub(x, y),
            (Bo::Subtract, _) => self.b.ins().isub(x, y),
            (Bo::Multiply, Kind::F) => self.b.ins().fmul(x, y),
            (Bo::Multiply, _) => self.b.ins().imul(x, y),
            (Bo::Divide, Kind::F) => self.b.ins().fdiv(x, y),
            (Bo::Divide, _) => self.int_div(k, x, y),
            (Bo::Modulo, Kind::F) => {
                // naga `%` on floats truncates (WGSL semantics); GLSL `mod` is lowered to floor.
                let d = self.b.ins().fdiv(x, y);
                let t = self.b.ins().trunc(d);
                let p = self.b.ins().fmul(y, t);
                self.b.ins().fsub(x, p)
            }
            (Bo::Modulo, _) => {
                let d = self.int_div(k, x, y);
                let p = self.b.ins().imul(d, y);
                self.b.ins().isub(x, p)
            }
            (
                Bo::Equal
                | Bo::NotEqual
                | Bo::Less
                | Bo::LessEqual
                | Bo::Greater
                | Bo::GreaterEqual,
                Kind::F,
            ) => {
                let c = self.b.ins().fcmp(fcc(op), x, y);
                if scalar { self.scalar_mask(c) } else { c }
            }
            (
                Bo::Equal
                | Bo::NotEqual
                | Bo::Less
                | Bo::LessEqual
                | Bo::Greater
                | Bo::GreaterEqual,
                _,
            ) => {
                let c = self.b.ins().icmp(icc(op, k == Kind::U), x, y);
                if scalar { self.scalar_mask(c) } else { c }
            }
            (Bo::And | Bo::LogicalAnd, _) => self.b.ins().band(x, y),
            (Bo::InclusiveOr | Bo::LogicalOr, _) => self.b.ins().bor(x, y),
            (Bo::ExclusiveOr, _) => self.b.ins().bxor(x, y),
            (Bo::ShiftLeft | Bo::ShiftRight, _) if scalar => {
                let n = self.b.ins().band_imm_u(y, 31);
                match (op, k) {
                    (Bo::ShiftLeft, _) => self.b.ins().ishl(x, n),
                    (_, Kind::U) => self.b.ins().ushr(x, n),
                    _ => self.b.ins().sshr(x, n),
                }
            }
            (Bo::ShiftLeft | Bo::ShiftRight, _) => self.shift_lane(op, k, x, y),
        }
    }

    /// Integer division through f32: exact for |x| < 2^24, which covers GLSL 1.10's 16-bit
    /// integer precision (GLSL 1.10 §4.1.3); Cranelift has no i32x4 division.
    /// Scalars (uniform values) or one vector per quad, as `x` is.
    fn int_div(&mut self, k: Kind, x: Value, y: Value) -> Value {
        let (ft, it) = if self.b.func.dfg.value_type(x).is_vector() {
            (F32X4, I32X4)
        } else {
            (F32, I32)
        };
        let (fx, fy) = if k == Kind::U {
            (
                self.b.ins().fcvt_from_uint(ft, x),
                self.b.ins().fcvt_from_uint(ft, y),
            )
        } else {
            (
                self.b.ins().fcvt_from_sint(ft, x),
                self.b.ins().fcvt_from_sint(ft, y),
            )
        };
        let d = self.b.ins().fdiv(fx, fy);
        let t = self.b.ins().trunc(d);
        if k == Kind::U {
            self.b.ins().fcvt_to_uint_sat(it, t)
        } else {
            self.b.ins().fcvt_to_sint_sat(it, t)
        }
    }

    /// `m * v` for a column-major `cols x rows` matrix: result[r] = Σc m[c][r] v[c].
    fn mat_vec(&mut self, m: &Val, cols: usize, rows: usize, v: &Val) -> Val {
        let mut out = Vec::with_capacity(rows);
        for r in 0..rows {
            let mut q = Vec::with_capacity(self.q);
            for qi in 0..self.q {
                let mut acc = self.b.ins().fmul(m.0[r].q[qi], v.0[0].q[qi]);
                for c in 1..cols {
                    let t = self.b.ins().fmul(m.0[c * rows + r].q[qi], v.0[c].q[qi]);
                    acc = self.b.ins().fadd(acc, t);
                }
                q.push(acc);
            }
            out.push(Comp { kind: Kind::F, q });
        }
        Val(out)
    }

    /// `v * m`: result[c] = Σr v[r] m[c][r].
    fn vec_mat(&mut self, v: &Val, m: &Val, cols: usize, rows: usize) -> Val {
        let mut out = Vec::with_capacity(cols);
        for c in 0..cols {
            let col = Val(m.0[c * rows..(c + 1) * rows].to_vec());
            out.push(self.dot(v, &col));
        }
        Val(out)
    }

    pub(super) fn dot(&mut self, a: &Val, b: &Val) -> Comp {
        let mut q = Vec::with_capacity(self.q);
        for qi in 0..self.q {
            let mut acc = self.b.ins().fmul(a.0[0].q[qi], b.0[0].q[qi]);
            for i in 1..a.0.len() {
                let t = self.b.ins().fmul(a.0[i].q[qi], b.0[i].q[qi]);
                acc = self.b.ins().fadd(acc, t);
            }
            q.push(acc);
        }
        Comp { kind: Kind::F, q }
    }
}

fn fcc(op: Bo) -> FloatCC {
    match op {
        Bo::Equal => FloatCC::Equal,
        Bo::NotEqual => FloatCC::NotEqual,
        Bo::Less => FloatCC::LessThan,
        Bo::LessEqual => FloatCC::LessThanOrEqual,
        Bo::Greater => FloatCC::GreaterThan,
        _ => FloatCC::GreaterThanOrEqual,
    }
}

fn icc(op: Bo, unsigned: bool) -> IntCC {
    match (op, unsigned) {
        (Bo::Equal, _) => IntCC::Equal,
        (Bo::NotEqual, _) => IntCC::NotEqual,
        (Bo::Less, false) => IntCC::SignedLessThan,
        (Bo::LessEqual, false) => IntCC::SignedLessThanOrEqual,
        (Bo::Greater, false) => IntCC::SignedGreaterThan,
        (Bo::GreaterEqual, false) => IntCC::SignedGreaterThanOrEqual,
        (Bo::Less, true) => IntCC::UnsignedLessThan,
        (Bo::LessEqual, true) => IntCC::UnsignedLessThanOrEqual,
        (Bo::Greater, true) => IntCC::UnsignedGreaterThan,
        _ => IntCC::UnsignedGreaterThanOrEqual,
    }
}
