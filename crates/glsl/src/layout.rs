//! The user-uniform arena: std140 offsets computed from naga types (the rule is
//! `vitrail_kernel::ARENA_LAYOUT`, GLSL 4.50 §7.6.2.2), and the expansion of a uniform into
//! the GL-visible leaves `glGetUniformLocation` names (GL 2.1 §2.15.3).

use naga::{ArraySize, Module, ScalarKind, TypeInner, VectorSize};

use crate::types::GlslType;

pub(crate) fn round_up(x: u32, a: u32) -> u32 {
    x.div_ceil(a) * a
}

fn vsize(s: VectorSize) -> u32 {
    s as u32
}

/// `(size, alignment)` of a type in the arena.
pub(crate) fn size_align(m: &Module, ty: naga::Handle<naga::Type>) -> (u32, u32) {
    match &m.types[ty].inner {
        TypeInner::Scalar(_) => (4, 4),
        TypeInner::Vector { size, .. } => match vsize(*size) {
            2 => (8, 8),
            3 => (12, 16),
            _ => (16, 16),
        },
        TypeInner::Matrix { columns, .. } => (vsize(*columns) * 16, 16),
        TypeInner::Array { base, size, .. } => {
            let (s, _) = size_align(m, *base);
            let n = match size {
                ArraySize::Constant(n) => n.get(),
                _ => 1,
            };
            (round_up(s, 16) * n, 16)
        }
        TypeInner::Struct { members, .. } => {
            let mut off = 0;
            for mem in members {
                let (s, a) = size_align(m, mem.ty);
                off = round_up(off, a) + s;
            }
            (round_up(off.max(1), 16), 16)
        }
        _ => (4, 4),
    }
}

/// The GLSL type of a basic naga type (`bool_storage` for uniforms lowered from bool to int).
pub(crate) fn glsl_type(
    m: &Module,
    ty: naga::Handle<naga::Type>,
    bool_storage: bool,
) -> Option<GlslType> {
    use GlslType as T;
    let kind = |k: ScalarKind| if bool_storage { ScalarKind::Bool } else { k };
    Some(match &m.types[ty].inner {
        TypeInner::Scalar(s) => match kind(s.kind) {
            ScalarKind::Float => T::Float,
            ScalarKind::Sint | ScalarKind::Uint => T::Int,
            ScalarKind::Bool => T::Bool,
            _ => return None,
        },
        TypeInner::Vector { size, scalar } => {
            let n = vsize(*size);
            match (kind(scalar.kind), n) {
                (ScalarKind::Float, 2) => T::Vec2,
                (ScalarKind::Float, 3) => T::Vec3,
                (ScalarKind::Float, _) => T::Vec4,
                (ScalarKind::Bool, 2) => T::BVec2,
                (ScalarKind::Bool, 3) => T::BVec3,
                (ScalarKind::Bool, _) => T::BVec4,
                (_, 2) => T::IVec2,
                (_, 3) => T::IVec3,
                (_, _) => T::IVec4,
            }
        }
        TypeInner::Matrix { columns, rows, .. } => T::Mat {
            columns: vsize(*columns) as u8,
            rows: vsize(*rows) as u8,
        },
        _ => return None,
    })
}

/// One leaf of a uniform.
#[derive(Debug)]
pub(crate) struct Leaf {
    pub(crate) name: String,
    pub(crate) ty: GlslType,
    pub(crate) array_len: Option<u32>,
    pub(crate) offset: u32,
    pub(crate) stride: u32,
}

/// Expand a uniform of type `ty` at `offset` into leaves (struct members `s.m`, arrays of
/// structs `a[i].m`, arrays of basic types one leaf).
pub(crate) fn leaves(
    m: &Module,
    ty: naga::Handle<naga::Type>,
    name: &str,
    offset: u32,
    bool_storage: bool,
    out: &mut Vec<Leaf>,
) {
    match &m.types[ty].inner {
        TypeInner::Array { base, size, .. } => {
            let n = match size {
                ArraySize::Constant(n) => n.get(),
                _ => 1,
            };
            let stride = round_up(size_align(m, *base).0, 16);
            if let Some(t) = glsl_type(m, *base, bool_storage) {
                out.push(Leaf {
                    name: name.into(),
                    ty: t,
                    array_len: Some(n),
                    offset,
                    stride,
                });
            } else {
                for i in 0..n {
                    leaves(
                        m,
                        *base,
                        &format!("{name}[{i}]"),
                        offset + i * stride,
                        bool_storage,
                        out,
                    );
                }
            }
        }
        TypeInner::Struct { members, .. } => {
            let mut off = 0;
            for mem in members {
                let (s, a) = size_align(m, mem.ty);
                off = round_up(off, a);
                let mname = crate::names::demangle(mem.name.as_deref().unwrap_or("?"));
                leaves(
                    m,
                    mem.ty,
                    &format!("{name}.{mname}"),
                    offset + off,
                    bool_storage,
                    out,
                );
                off += s;
            }
        }
        _ => {
            if let Some(t) = glsl_type(m, ty, bool_storage) {
                out.push(Leaf {
                    name: name.into(),
                    ty: t,
                    array_len: None,
                    offset,
                    stride: 0,
                });
            }
        }
    }
}

/// A structural description of a type, to compare the same uniform across two modules.
pub(crate) fn signature(m: &Module, ty: naga::Handle<naga::Type>) -> String {
    match &m.types[ty].inner {
        TypeInner::Array { base, size, .. } => {
            let n = match size {
                ArraySize::Constant(n) => n.get(),
                _ => 0,
            };
            format!("{}[{n}]", signature(m, *base))
        }
        TypeInner::Struct { members, .. } => {
            let ms: Vec<String> = members
                .iter()
                .map(|mem| {
                    format!(
                        "{} {}",
                        signature(m, mem.ty),
                        mem.name.as_deref().unwrap_or("")
                    )
                })
                .collect();
            format!("struct {{ {} }}", ms.join("; "))
        }
        _ => glsl_type(m, ty, false)
            .map_or_else(|| format!("{:?}", m.types[ty].inner), |t| t.glsl_name()),
    }
}

/// The scalar components of constant expression `e`, as 32-bit words (floats as bits, bools
/// 0/1), in naga's component order; `None` for what is not a plain constant.
pub(crate) fn const_words(
    m: &Module,
    e: naga::Handle<naga::Expression>,
    out: &mut Vec<u32>,
) -> Option<()> {
    use naga::{Expression as E, Literal as L};
    match &m.global_expressions[e] {
        E::Literal(l) => out.push(match *l {
            L::F32(v) => v.to_bits(),
            L::I32(v) => v as u32,
            L::U32(v) => v,
            L::Bool(b) => b as u32,
            L::AbstractFloat(v) => (v as f32).to_bits(),
            L::AbstractInt(v) => v as i32 as u32,
            _ => return None,
        }),
        E::Compose { components, .. } => {
            for &c in components {
                const_words(m, c, out)?;
            }
        }
        E::Splat { size, value } => {
            for _ in 0..vsize(*size) {
                const_words(m, *value, out)?;
            }
        }
        E::Constant(c) => const_words(m, m.constants[*c].init, out)?,
        _ => return None,
    }
    Some(())
}

/// Lay `flat` (components in order) out as the arena stores type `ty` (std140 padding as 0).
pub(crate) fn arena_words(
    m: &Module,
    ty: naga::Handle<naga::Type>,
    flat: &mut std::slice::Iter<'_, u32>,
) -> Option<Vec<u32>> {
    let mut out = Vec::new();
    match &m.types[ty].inner {
        TypeInner::Scalar(_) => out.push(*flat.next()?),
        TypeInner::Vector { size, .. } => {
            for _ in 0..vsize(*size) {
                out.push(*flat.next()?);
            }
        }
        TypeInner::Matrix { columns, rows, .. } => {
            for _ in 0..vsize(*columns) {
                for r in 0..4 {
                    out.push(if r < vsize(*rows) { *flat.next()? } else { 0 });
                }
            }
        }
        TypeInner::Array {
            base,
            size: ArraySize::Constant(n),
            ..
        } => {
            let stride = round_up(size_align(m, *base).0, 16) / 4;
            for _ in 0..n.get() {
                let mut e = arena_words(m, *base, flat)?;
                e.resize(stride as usize, 0);
                out.extend(e);
            }
        }
        _ => return None,
    }
    Some(out)
}
