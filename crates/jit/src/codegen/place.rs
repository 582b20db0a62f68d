//! Places (resolved pointer expressions): variable sets and uniform memory, with clamped
//! dynamic indices; masked stores.

#![allow(
    clippy::needless_range_loop,
    reason = "per-quad loops index several parallel per-quad vectors at once"
)]

use cranelift_codegen::ir::condcodes::IntCC;
use cranelift_codegen::ir::types::{F32, I32, I32X4};
use cranelift_codegen::ir::{InstBuilder, MemFlagsData, Value};
use naga::Handle;
use vitrail_kernel::BindingTarget;

use super::{Comp, Dyn, Gen, MemBase, Place, Root, Val};
use crate::JitError;
use crate::layout::{self, Kind, Rule};

impl Gen<'_, '_> {
    // ---- places --------------------------------------------------------------------------

    pub(super) fn global_place(
        &mut self,
        h: Handle<naga::GlobalVariable>,
    ) -> Result<Place, JitError> {
        let gv = &self.m.global_variables[h];
        let ty = self.m.types[gv.ty].inner.clone();
        match gv.space {
            naga::AddressSpace::Private => {
                let set = *self
                    .globals
                    .get(&h)
                    .ok_or_else(|| JitError::internal("private global"))?;
                Ok(Place {
                    root: Root::Vars(set),
                    base: 0,
                    dyns: Vec::new(),
                    ty,
                })
            }
            naga::AddressSpace::Uniform => {
                let rb = gv
                    .binding
                    .as_ref()
                    .ok_or_else(|| JitError::unsupported("uniform without binding"))?;
                match self.bindings.get(rb.binding) {
                    Some(BindingTarget::Legacy) => Ok(Place {
                        root: Root::Mem(MemBase::Legacy, Rule::Std140),
                        base: 0,
                        dyns: Vec::new(),
                        ty,
                    }),
                    Some(BindingTarget::Arena { offset }) => {
                        let (size, _) = layout::std140_size_align(self.m, &ty)?;
                        self.arena_bytes = self.arena_bytes.max(offset + size);
                        Ok(Place {
                            root: Root::Mem(MemBase::Arena, Rule::Std140),
                            base: offset,
                            dyns: Vec::new(),
                            ty,
                        })
                    }
                    other => Err(JitError::unsupported(format!(
                        "uniform binding {} maps to {other:?}",
                        rb.binding
                    ))),
                }
            }
            space => Err(JitError::unsupported(format!(
                "global in address space {space:?}"
            ))),
        }
    }

    pub(super) fn place_child(&mut self, p: Place, index: u32) -> Result<Place, JitError> {
        let mut p = p;
        match p.root {
            Root::Vars(_) => {
                let (off, child) = layout::flat_child(self.m, &p.ty, index)?;
                p.base += off as u32;
                p.ty = child;
            }
            Root::Mem(_, rule) => {
                let (off, child) = layout::mem_child(self.m, &p.ty, index, rule)?;
                p.base += off;
                p.ty = child;
            }
        }
        Ok(p)
    }

    pub(super) fn place_dyn(&mut self, p: Place, idx: Vec<Value>) -> Result<Place, JitError> {
        let mut p = p;
        let count = layout::child_count(&p.ty)?;
        let (stride, child) = match p.root {
            Root::Vars(_) => {
                let (_, child) = layout::flat_child(self.m, &p.ty, 0)?;
                (layout::flat_len(self.m, &child)? as u32, child)
            }
            Root::Mem(_, rule) => {
                let (_, child) = layout::flat_child(self.m, &p.ty, 0)?;
                (layout::mem_stride(self.m, &p.ty, rule)?, child)
            }
        };
        p.dyns.push(Dyn { idx, stride, count });
        p.ty = child;
        Ok(p)
    }

    /// Lanes where `clamp(idx, 0, count - 1) == k`.
    pub(super) fn index_is(&mut self, idx: Value, k: u32, count: u32) -> Value {
        if count == 1 {
            return self.mask_const(true);
        }
        if k == 0 {
            let one = self.i_const(1);
            self.b.ins().icmp(IntCC::SignedLessThan, idx, one)
        } else if k == count - 1 {
            let c = self.i_const(k as i32);
            self.b.ins().icmp(IntCC::SignedGreaterThanOrEqual, idx, c)
        } else {
            let c = self.i_const(k as i32);
            self.b.ins().icmp(IntCC::Equal, idx, c)
        }
    }

    pub(super) fn load_place(&mut self, p: &Place) -> Result<Val, JitError> {
        match p.root {
            Root::Vars(set) => {
                let n = layout::flat_len(self.m, &p.ty)?;
                Ok(self.load_vars(set, p.base as usize, n, &p.dyns))
            }
            Root::Mem(base, rule) => {
                let comps = layout::mem_comps(self.m, &p.ty, rule)?;
                let mut out = Vec::with_capacity(comps.len());
                for (off, kind) in comps {
                    out.push(self.load_mem(base, p.base + off, kind, &p.dyns));
                }
                Ok(Val(out))
            }
        }
    }

    pub(super) fn load_vars(&mut self, set: usize, base: usize, n: usize, dyns: &[Dyn]) -> Val {
        let Some((d, rest)) = dyns.split_first() else {
            let uniform = self.uni_sets[set];
            let comps = (base..base + n)
                .map(|i| {
                    let (kind, vars) = self.vars[set][i].clone();
                    if uniform {
                        let s = self.b.use_var(vars[0]);
                        return self.uni_comp(kind, s);
                    }
                    Comp {
                        kind,
                        q: vars.iter().map(|&v| self.b.use_var(v)).collect(),
                    }
                })
                .collect();
            return Val(comps);
        };
        // Select chain: clamps the index by construction (GLSL leaves out-of-range undefined).
        let mut acc = self.load_vars(set, base, n, rest);
        for k in 1..d.count {
            let vk = self.load_vars(set, base + (k * d.stride) as usize, n, rest);
            for q in 0..self.q {
                let c = self.i_const(k as i32);
                let ge = self
                    .b
                    .ins()
                    .icmp(IntCC::SignedGreaterThanOrEqual, d.idx[q], c);
                for (a, v) in acc.0.iter_mut().zip(&vk.0) {
                    a.q[q] = self.blend(ge, v.q[q], a.q[q]);
                }
            }
        }
        acc
    }

    pub(super) fn load_mem(&mut self, base: MemBase, off: u32, kind: Kind, dyns: &[Dyn]) -> Comp {
        let ptr = if base == MemBase::Legacy {
            self.legacy_ptr
        } else {
            self.arena_ptr
        };
        let sty = if kind == Kind::F { F32 } else { I32 };
        // Uniform and legacy state memory is never written during a call, and every address is
        // in bounds (clamped indices; `call` checks the arena size): the load may move, so the
        // egraph drops unused ones (a whole `gl_LightSource[0]` read for one field), merges
        // repeated ones and hoists them out of loops.
        let flags = MemFlagsData::trusted().with_readonly().with_can_move();
        // Uniform indices: one scalar load for the whole batch.
        let scalar_idx: Option<Vec<Value>> = dyns
            .iter()
            .map(|d| {
                let v = d.idx[0];
                if d.idx.iter().any(|&x| x != v) {
                    None
                } else {
                    self.scal.get(&v).copied()
                }
            })
            .collect();
        if let Some(idx) = scalar_idx {
            let mut a = ptr;
            for (d, &i) in dyns.iter().zip(&idx) {
                let lo = self.b.ins().iconst(I32, 0);
                let hi = self.b.ins().iconst(I32, d.count as i64 - 1);
                let i = self.b.ins().smax(i, lo);
                let i = self.b.ins().smin(i, hi);
                let t = self.b.ins().imul_imm_s(i, d.stride as i64);
                let t = self.b.ins().uextend(self.ptr, t);
                a = self.b.ins().iadd(a, t);
            }
            let s = self.b.ins().load(sty, flags, a, off as i32);
            let s = if kind == Kind::B {
                // bool uniforms are stored as i32 0/1: make a lane mask.
                let c = self.b.ins().icmp_imm_s(IntCC::NotEqual, s, 0);
                self.scalar_mask(c)
            } else {
                s
            };
            return self.uni_comp(kind, s);
        }
        let mut qs = Vec::with_capacity(self.q);
        for q in 0..self.q {
            let mut offv = self.i_const(off as i32);
            for d in dyns {
                let lo = self.i_const(0);
                let hi = self.i_const(d.count as i32 - 1);
                let i = self.b.ins().smax(d.idx[q], lo);
                let i = self.b.ins().smin(i, hi);
                let st = self.i_const(d.stride as i32);
                let t = self.b.ins().imul(i, st);
                offv = self.b.ins().iadd(offv, t);
            }
            let mut v = {
                let z = self.b.ins().iconst(I32, 0);
                let zs = self.b.ins().splat(I32X4, z);
                self.bitcast(Self::vty(kind), zs)
            };
            for lane in 0..4u8 {
                let o = self.b.ins().extractlane(offv, lane);
                let o = self.b.ins().uextend(self.ptr, o);
                let a = self.b.ins().iadd(ptr, o);
                let s = self.b.ins().load(sty, flags, a, 0);
                v = self.b.ins().insertlane(v, s, lane);
            }
            if kind == Kind::B {
                let z = self.i_const(0);
                v = self.b.ins().icmp(IntCC::NotEqual, v, z);
            }
            qs.push(v);
        }
        Comp { kind, q: qs }
    }

    pub(super) fn store_place(&mut self, p: &Place, v: &Val) -> Result<(), JitError> {
        let Root::Vars(set) = p.root else {
            return Err(JitError::unsupported("store to uniform memory"));
        };
        if self.uni_sets[set] {
            // The analysis only keeps a local uniform when every store to it is uniform, under
            // uniform control flow and without dynamic index: no mask, one scalar.
            if !p.dyns.is_empty() {
                return Err(JitError::internal("dynamic store to a uniform local"));
            }
            for (i, comp) in v.0.iter().enumerate() {
                let s = self.force_scalar(comp);
                let (_, vars) = self.vars[set][p.base as usize + i].clone();
                self.b.def_var(vars[0], s);
            }
            return Ok(());
        }
        self.store_vars(set, p.base as usize, v, &p.dyns, None);
        Ok(())
    }

    pub(super) fn store_vars(
        &mut self,
        set: usize,
        base: usize,
        v: &Val,
        dyns: &[Dyn],
        extra: Option<Vec<Value>>,
    ) {
        if let Some((d, rest)) = dyns.split_first() {
            for k in 0..d.count {
                let mut m = Vec::with_capacity(self.q);
                for q in 0..self.q {
                    let is_k = self.index_is(d.idx[q], k, d.count);
                    m.push(match &extra {
                        Some(e) => self.b.ins().band(e[q], is_k),
                        None => is_k,
                    });
                }
                self.store_vars(set, base + (k * d.stride) as usize, v, rest, Some(m));
            }
            return;
        }
        let mask: Option<Vec<Value>> = match (self.full, extra) {
            (true, None) => None,
            (true, Some(e)) => Some(e),
            (false, e) => {
                let ex = self.exec_vals();
                Some(match e {
                    Some(e) => ex
                        .iter()
                        .zip(&e)
                        .map(|(&a, &b)| self.b.ins().band(a, b))
                        .collect(),
                    None => ex,
                })
            }
        };
        for (i, comp) in v.0.iter().enumerate() {
            let (kind, vars) = self.vars[set][base + i].clone();
            for q in 0..self.q {
                let val = self.convert_comp_lane(comp.kind, kind, comp.q[q]);
                let new = match &mask {
                    None => val,
                    Some(m) => {
                        let old = self.b.use_var(vars[q]);
                        self.blend(m[q], val, old)
                    }
                };
                self.b.def_var(vars[q], new);
            }
        }
    }

    /// Values of the same naga type always share a kind; this only bridges i32/u32 views.
    pub(super) fn convert_comp_lane(&mut self, from: Kind, to: Kind, v: Value) -> Value {
        let ty = Self::vty(to);
        if from == to || self.b.func.dfg.value_type(v) == ty {
            v
        } else {
            self.bitcast(ty, v)
        }
    }
}
