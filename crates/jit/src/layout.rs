//! How naga types are flattened into scalar components, and where those components live in
//! uniform memory.
//!
//! Every value the kernel handles is a list of scalar components in naga declaration order
//! (vector lanes, matrix columns then rows, array elements, struct members). In registers each
//! component is one `f32x4`/`i32x4` per quad; in uniform memory it has a byte offset given by
//! std140 (GLSL 4.50 §7.6.2.2) computed here from the type, for the user arena
//! (`vitrail_kernel::ARENA_LAYOUT`) and for the legacy block alike (see [`Rule`]).

use naga::{ArraySize, Module, ScalarKind, TypeInner};

use crate::JitError;

/// The scalar class of one component: decides the Cranelift lane type (`f32x4` for floats,
/// `i32x4` otherwise; booleans are lane masks, all ones for true).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Kind {
    F,
    I,
    U,
    B,
}

impl Kind {
    pub(crate) fn of(scalar: naga::Scalar) -> Result<Kind, JitError> {
        match (scalar.kind, scalar.width) {
            (ScalarKind::Float, 4) | (ScalarKind::AbstractFloat, _) => Ok(Kind::F),
            (ScalarKind::Sint, 4) | (ScalarKind::AbstractInt, _) => Ok(Kind::I),
            (ScalarKind::Uint, 4) => Ok(Kind::U),
            (ScalarKind::Bool, _) => Ok(Kind::B),
            _ => Err(JitError::unsupported(format!("scalar type {scalar:?}"))),
        }
    }
}

/// Which layout rule a uniform place follows. Both the legacy block and the user arena use
/// std140 computed from the type: naga 31's GLSL front end aligns a struct member of a std140
/// block to its largest member (4 for `gl_DepthRangeParameters`) instead of 16 (GLSL 4.50
/// §7.6.2.2 rule 9), so its IR offsets for `gl_DepthRange` onwards are 16 bytes short of
/// `LegacyState`'s `offset_of!` values unless the front end pads the block (vitrail-glsl adds
/// scalar `__glx_pad*` members, which std140 places exactly where naga does). Computing std140
/// ourselves matches the Rust struct either way (pinned by a test against
/// `legacy_member_offsets` on the unpadded text).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Rule {
    Std140,
}

fn array_len(size: ArraySize) -> Result<u32, JitError> {
    match size {
        ArraySize::Constant(n) => Ok(n.get()),
        _ => Err(JitError::unsupported(
            "runtime-sized or override-sized array",
        )),
    }
}

/// Scalar kinds of the flattened components of `ty`.
pub(crate) fn flat_kinds(module: &Module, ty: &TypeInner) -> Result<Vec<Kind>, JitError> {
    let mut out = Vec::new();
    push_kinds(module, ty, &mut out)?;
    Ok(out)
}

fn push_kinds(module: &Module, ty: &TypeInner, out: &mut Vec<Kind>) -> Result<(), JitError> {
    match *ty {
        TypeInner::Scalar(s) => out.push(Kind::of(s)?),
        TypeInner::Vector { size, scalar } => {
            let k = Kind::of(scalar)?;
            out.extend(std::iter::repeat_n(k, size as usize));
        }
        TypeInner::Matrix {
            columns,
            rows,
            scalar,
        } => {
            let k = Kind::of(scalar)?;
            out.extend(std::iter::repeat_n(k, columns as usize * rows as usize));
        }
        TypeInner::Array { base, size, .. } => {
            let n = array_len(size)?;
            let mut elem = Vec::new();
            push_kinds(module, &module.types[base].inner, &mut elem)?;
            for _ in 0..n {
                out.extend_from_slice(&elem);
            }
        }
        TypeInner::Struct { ref members, .. } => {
            for m in members {
                push_kinds(module, &module.types[m.ty].inner, out)?;
            }
        }
        ref other => return Err(JitError::unsupported(format!("value of type {other:?}"))),
    }
    Ok(())
}

/// Number of flattened components of `ty`.
pub(crate) fn flat_len(module: &Module, ty: &TypeInner) -> Result<usize, JitError> {
    Ok(flat_kinds(module, ty)?.len())
}

/// Component offset of member `index` of a struct, or of element `index` of an array, vector or
/// matrix (a matrix element is a column).
pub(crate) fn flat_child(
    module: &Module,
    ty: &TypeInner,
    index: u32,
) -> Result<(usize, TypeInner), JitError> {
    match *ty {
        TypeInner::Vector { scalar, .. } => Ok((index as usize, TypeInner::Scalar(scalar))),
        TypeInner::Matrix { rows, scalar, .. } => Ok((
            index as usize * rows as usize,
            TypeInner::Vector { size: rows, scalar },
        )),
        TypeInner::Array { base, .. } => {
            let elem = module.types[base].inner.clone();
            Ok((index as usize * flat_len(module, &elem)?, elem))
        }
        TypeInner::Struct { ref members, .. } => {
            let mut off = 0;
            for m in &members[..index as usize] {
                off += flat_len(module, &module.types[m.ty].inner)?;
            }
            Ok((off, module.types[members[index as usize].ty].inner.clone()))
        }
        ref other => Err(JitError::unsupported(format!("indexing into {other:?}"))),
    }
}

/// Number of elements an index into `ty` may select (for clamping dynamic indices).
pub(crate) fn child_count(ty: &TypeInner) -> Result<u32, JitError> {
    match *ty {
        TypeInner::Vector { size, .. } => Ok(size as u32),
        TypeInner::Matrix { columns, .. } => Ok(columns as u32),
        TypeInner::Array { size, .. } => array_len(size),
        ref other => Err(JitError::unsupported(format!(
            "dynamic index into {other:?}"
        ))),
    }
}

fn round_up(x: u32, a: u32) -> u32 {
    x.div_ceil(a) * a
}

/// (size, alignment) of `ty` under the std140 rule of `ARENA_LAYOUT`.
pub(crate) fn std140_size_align(module: &Module, ty: &TypeInner) -> Result<(u32, u32), JitError> {
    Ok(match *ty {
        TypeInner::Scalar(_) => (4, 4),
        TypeInner::Vector { size, .. } => match size as u32 {
            2 => (8, 8),
            3 => (12, 16),
            _ => (16, 16),
        },
        TypeInner::Matrix { columns, .. } => (columns as u32 * 16, 16),
        TypeInner::Array { base, size, .. } => {
            let (es, _) = std140_size_align(module, &module.types[base].inner)?;
            (round_up(es, 16) * array_len(size)?, 16)
        }
        TypeInner::Struct { ref members, .. } => {
            let mut off = 0;
            for m in members {
                let (s, a) = std140_size_align(module, &module.types[m.ty].inner)?;
                off = round_up(off, a) + s;
            }
            (round_up(off, 16), 16)
        }
        ref other => return Err(JitError::unsupported(format!("uniform of type {other:?}"))),
    })
}

/// Byte offset of child `index` of `ty` in uniform memory under `rule`, and the child's type.
pub(crate) fn mem_child(
    module: &Module,
    ty: &TypeInner,
    index: u32,
    rule: Rule,
) -> Result<(u32, TypeInner), JitError> {
    let (_, child) = flat_child(module, ty, index)?;
    let off = match *ty {
        TypeInner::Struct { .. } => member_offset(module, ty, index, rule)?,
        _ => index * mem_stride(module, ty, rule)?,
    };
    Ok((off, child))
}

/// Byte distance between consecutive children of an array, matrix or vector (0 for structs).
pub(crate) fn mem_stride(module: &Module, ty: &TypeInner, rule: Rule) -> Result<u32, JitError> {
    Ok(match *ty {
        TypeInner::Vector { .. } => 4,
        // std140: a column is a vec4-aligned vector, GLSL 4.50 §7.6.2.2 rule 5.
        TypeInner::Matrix { .. } => 16,
        TypeInner::Array { base, .. } => match rule {
            Rule::Std140 => round_up(std140_size_align(module, &module.types[base].inner)?.0, 16),
        },
        _ => 0,
    })
}

fn member_offset(module: &Module, ty: &TypeInner, index: u32, rule: Rule) -> Result<u32, JitError> {
    let TypeInner::Struct { ref members, .. } = *ty else {
        return Err(JitError::internal("member offset of a non-struct"));
    };
    match rule {
        Rule::Std140 => {
            let mut off = 0;
            for (i, m) in members.iter().enumerate() {
                let (s, a) = std140_size_align(module, &module.types[m.ty].inner)?;
                off = round_up(off, a);
                if i == index as usize {
                    return Ok(off);
                }
                off += s;
            }
            Err(JitError::internal("member index out of range"))
        }
    }
}

/// Byte offsets (relative to the start of `ty`) and kinds of every flattened component of `ty`.
pub(crate) fn mem_comps(
    module: &Module,
    ty: &TypeInner,
    rule: Rule,
) -> Result<Vec<(u32, Kind)>, JitError> {
    let mut out = Vec::new();
    push_mem(module, ty, rule, 0, &mut out)?;
    Ok(out)
}

fn push_mem(
    module: &Module,
    ty: &TypeInner,
    rule: Rule,
    base: u32,
    out: &mut Vec<(u32, Kind)>,
) -> Result<(), JitError> {
    match *ty {
        TypeInner::Scalar(s) => out.push((base, Kind::of(s)?)),
        TypeInner::Vector { size, scalar } => {
            let k = Kind::of(scalar)?;
            for i in 0..size as u32 {
                out.push((base + 4 * i, k));
            }
        }
        TypeInner::Matrix { .. } | TypeInner::Array { .. } | TypeInner::Struct { .. } => {
            let n = match *ty {
                TypeInner::Struct { ref members, .. } => members.len() as u32,
                _ => child_count(ty)?,
            };
            for i in 0..n {
                let (off, child) = mem_child(module, ty, i, rule)?;
                push_mem(module, &child, rule, base + off, out)?;
            }
        }
        ref other => return Err(JitError::unsupported(format!("uniform of type {other:?}"))),
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn legacy_block_offsets_match_the_rust_struct() {
        let src = format!(
            "#version 450\n{}\nvoid main() {{ gl_Position = vec4(gl_NormalScale); }}",
            vitrail_kernel::state::LEGACY_STATE_GLSL
        );
        let module = naga::front::glsl::Frontend::default()
            .parse(
                &naga::front::glsl::Options::from(naga::ShaderStage::Vertex),
                &src,
            )
            .expect("prelude parses");
        let block = module
            .global_variables
            .iter()
            .find(|(_, g)| g.space == naga::AddressSpace::Uniform)
            .map(|(_, g)| module.types[g.ty].inner.clone())
            .expect("legacy block");
        let want = vitrail_kernel::state::legacy_member_offsets();
        for (i, (name, off)) in want.iter().enumerate() {
            let (got, _) = mem_child(&module, &block, i as u32, Rule::Std140).unwrap();
            assert_eq!(got as usize, *off, "{name}");
        }
        let (size, _) = std140_size_align(&module, &block).unwrap();
        assert_eq!(size as usize, vitrail_kernel::LegacyState::SIZE);
    }

    #[test]
    fn arena_rule_examples() {
        // ARENA_LAYOUT: vec3 12 aligned 16; mat3 three 16-byte columns; float[3] stride 16.
        let src = "#version 450
struct S { float a; vec3 b; vec2 c; mat3 m; float f[3]; };
layout(binding = 1) uniform S s;
void main() { gl_Position = vec4(s.a); }";
        let module = naga::front::glsl::Frontend::default()
            .parse(
                &naga::front::glsl::Options::from(naga::ShaderStage::Vertex),
                src,
            )
            .expect("parses");
        let s = module
            .global_variables
            .iter()
            .find(|(_, g)| g.space == naga::AddressSpace::Uniform)
            .map(|(_, g)| module.types[g.ty].inner.clone())
            .unwrap();
        let offs: Vec<u32> = (0..5)
            .map(|i| mem_child(&module, &s, i, Rule::Std140).unwrap().0)
            .collect();
        assert_eq!(offs, [0, 16, 32, 48, 96]);
        assert_eq!(std140_size_align(&module, &s).unwrap(), (144, 16));
        let comps = mem_comps(&module, &s, Rule::Std140).unwrap();
        let m_col0: Vec<u32> = comps[6..9].iter().map(|c| c.0).collect();
        assert_eq!(m_col0, [48, 52, 56]);
        assert_eq!(comps[9].0, 64);
        assert_eq!((comps[15].0, comps[16].0), (96, 112));
    }
}
