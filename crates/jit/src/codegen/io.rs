//! The stage interface: entry-point arguments and result members → `StageIo` slots, loads of
//! the SoA input buffer and stores to the output buffer (`vitrail_kernel::soa_index`).

use cranelift_codegen::ir::condcodes::FloatCC;
use cranelift_codegen::ir::types::{F32X4, I32X4};
use cranelift_codegen::ir::{InstBuilder, MemFlagsData, Value};
use naga::{Handle, ShaderStage, TypeInner};
use vitrail_kernel::{IoKind, IoSlot};

use super::{Arg, Comp, Gen, Val};
use crate::JitError;
use crate::layout::{self, Kind};

impl Gen<'_, '_> {
    // ---- stage interface -----------------------------------------------------------------

    pub(super) fn io_kind(&self, binding: &naga::Binding, input: bool) -> Result<IoKind, JitError> {
        use naga::BuiltIn as B;
        Ok(match *binding {
            naga::Binding::Location { location, .. } => IoKind::Location(location),
            naga::Binding::BuiltIn(bi) => match (bi, self.stage, input) {
                (B::Position { .. }, ShaderStage::Vertex, false) => IoKind::Position,
                (B::Position { .. }, ShaderStage::Fragment, true) => IoKind::FragCoord,
                (B::PointSize, ShaderStage::Vertex, false) => IoKind::PointSize,
                (B::FrontFacing, ShaderStage::Fragment, true) => IoKind::FrontFacing,
                (B::PointCoord, ShaderStage::Fragment, true) => IoKind::PointCoord,
                (B::FragDepth, ShaderStage::Fragment, false) => IoKind::FragDepth,
                _ => return Err(JitError::unsupported(format!("built-in {bi:?}"))),
            },
        })
    }

    pub(super) fn io_components(ty: &TypeInner) -> Result<u8, JitError> {
        match *ty {
            TypeInner::Scalar(_) => Ok(1),
            TypeInner::Vector { size, .. } => Ok(size as u8),
            ref other => Err(JitError::unsupported(format!(
                "interface value of type {other:?}"
            ))),
        }
    }

    /// Entry arguments → input slots (entry order), each loaded once, where first used.
    pub(super) fn load_inputs(
        &mut self,
        ep: &naga::Function,
        inputs: Value,
    ) -> Result<Vec<Arg>, JitError> {
        let mut args = Vec::new();
        for a in &ep.arguments {
            let binding = a.binding.as_ref().ok_or_else(|| {
                JitError::unsupported("entry argument without binding (struct input)")
            })?;
            let kind = self.io_kind(binding, true)?;
            let ty = &self.m.types[a.ty].inner;
            let components = Self::io_components(ty)?;
            let slot = self.desc.io.inputs.len();
            self.desc.io.inputs.push(IoSlot { kind, components });
            let kinds = layout::flat_kinds(self.m, ty)?;
            let mut comps = Vec::new();
            for (c, &k) in kinds.iter().enumerate() {
                let mut qs = Vec::new();
                for q in 0..self.q {
                    let idx = vitrail_kernel::soa_index(slot, c, 4 * q, self.lanes);
                    // The input buffer is read-only for the call and `call` checks its length:
                    // the load may move, so the egraph places it at its first use (folded into
                    // the instruction when it is the only one) instead of loading every input
                    // up front and spilling what does not fit in registers.
                    let flags = MemFlagsData::trusted().with_readonly().with_can_move();
                    let v = self.b.ins().load(F32X4, flags, inputs, (idx * 4) as i32);
                    let v = match k {
                        Kind::F => v,
                        // gl_FrontFacing: 1.0 / 0.0 in component 0.
                        Kind::B => {
                            let z = self.f_const(0.0);
                            self.b.ins().fcmp(FloatCC::NotEqual, v, z)
                        }
                        Kind::I | Kind::U => self.b.ins().fcvt_to_sint_sat(I32X4, v),
                    };
                    qs.push(v);
                }
                comps.push(Comp { kind: k, q: qs });
            }
            args.push(Arg::Val(Val(comps)));
        }
        Ok(args)
    }

    pub(super) fn plan_outputs(&mut self, ep: &naga::Function) -> Result<(), JitError> {
        let Some(res) = &ep.result else { return Ok(()) };
        let members: Vec<(naga::Binding, Handle<naga::Type>)> = match &self.m.types[res.ty].inner {
            TypeInner::Struct { members, .. } => members
                .iter()
                .map(|mb| {
                    mb.binding
                        .clone()
                        .map(|b| (b, mb.ty))
                        .ok_or_else(|| JitError::unsupported("output member without binding"))
                })
                .collect::<Result<_, _>>()?,
            _ => vec![(
                res.binding
                    .clone()
                    .ok_or_else(|| JitError::unsupported("output without binding"))?,
                res.ty,
            )],
        };
        for (binding, ty) in members {
            let kind = self.io_kind(&binding, false)?;
            if kind == IoKind::FragDepth {
                self.desc.writes_depth = true;
            }
            let components = Self::io_components(&self.m.types[ty].inner)?;
            self.desc.io.outputs.push(IoSlot { kind, components });
        }
        Ok(())
    }

    /// The entry wrapper's `Return`: write the result members to their output slots.
    pub(super) fn write_outputs(&mut self, val: &Val) -> Result<(), JitError> {
        let mut c0 = 0;
        for slot in 0..self.desc.io.outputs.len() {
            let n = self.desc.io.outputs[slot].components as usize;
            for c in 0..n {
                let comp = val
                    .0
                    .get(c0 + c)
                    .cloned()
                    .ok_or_else(|| JitError::internal("output shape"))?;
                for q in 0..self.q {
                    let v = match comp.kind {
                        Kind::F => comp.q[q],
                        Kind::B => {
                            let one = self.f_const(1.0);
                            let z = self.f_const(0.0);
                            self.blend(comp.q[q], one, z)
                        }
                        Kind::I | Kind::U => self.b.ins().fcvt_from_sint(F32X4, comp.q[q]),
                    };
                    let idx = vitrail_kernel::soa_index(slot, c, 4 * q, self.lanes);
                    self.b
                        .ins()
                        .store(MemFlagsData::trusted(), v, self.outputs, (idx * 4) as i32);
                }
            }
            c0 += n;
        }
        Ok(())
    }
}
