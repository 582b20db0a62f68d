//! Flat value layout, uniform byte layouts and constant evaluation.
//!
//! Every naga value is flattened to a sequence of 32-bit scalars (vectors in component order,
//! matrices column-major, arrays element after element, structs member after member); a
//! uniform global additionally gets a table mapping each flat scalar to its byte offset in the
//! memory it lives in (the legacy block by the IR's own std140 offsets, the arena by the std140
//! rule of `vitrail_kernel::ARENA_LAYOUT`).

use naga::{ArraySize, Handle, Literal, Module, Type, TypeInner, UniqueArena};

use crate::InterpError;

/// Scalar kind of a flat component.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Kind {
    F,
    I,
    U,
    B,
    /// Structs, arrays, images, samplers: no arithmetic on them.
    Other,
}

/// The shape of an expression's value, enough for every operator: `rows` is the vector size
/// (1 for scalars), `cols` the matrix column count (1 for non-matrices).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Shape {
    pub(crate) kind: Kind,
    pub(crate) rows: u8,
    pub(crate) cols: u8,
}

impl Shape {
    pub(crate) const OTHER: Shape = Shape {
        kind: Kind::Other,
        rows: 1,
        cols: 1,
    };

    pub(crate) fn is_matrix(self) -> bool {
        self.cols > 1
    }
}

pub(crate) fn kind_of(scalar: naga::Scalar) -> Result<Kind, InterpError> {
    use naga::ScalarKind as S;
    if scalar.width != 4 && scalar.kind != S::Bool {
        return Err(InterpError::new(format!("{}-byte scalars", scalar.width)));
    }
    Ok(match scalar.kind {
        S::Float => Kind::F,
        S::Sint => Kind::I,
        S::Uint => Kind::U,
        S::Bool => Kind::B,
        S::AbstractInt | S::AbstractFloat => {
            return Err(InterpError::new("abstract numeric type left in the IR"));
        }
    })
}

pub(crate) fn shape_of(inner: &TypeInner) -> Result<Shape, InterpError> {
    Ok(match *inner {
        TypeInner::Scalar(s) => Shape {
            kind: kind_of(s)?,
            rows: 1,
            cols: 1,
        },
        TypeInner::Vector { size, scalar } => Shape {
            kind: kind_of(scalar)?,
            rows: size as u8,
            cols: 1,
        },
        TypeInner::Matrix {
            columns,
            rows,
            scalar,
        } => Shape {
            kind: kind_of(scalar)?,
            rows: rows as u8,
            cols: columns as u8,
        },
        _ => Shape::OTHER,
    })
}

pub(crate) fn array_len(size: ArraySize) -> Result<usize, InterpError> {
    match size {
        ArraySize::Constant(n) => Ok(n.get() as usize),
        _ => Err(InterpError::new("array without a constant size")),
    }
}

/// Number of flat scalars of a type (pointers take none: they live in the place table).
pub(crate) fn flat_inner(
    types: &UniqueArena<Type>,
    inner: &TypeInner,
) -> Result<usize, InterpError> {
    Ok(match *inner {
        TypeInner::Scalar(_) => 1,
        TypeInner::Vector { size, .. } => size as usize,
        TypeInner::Matrix { columns, rows, .. } => columns as usize * rows as usize,
        TypeInner::Array { base, size, .. } => array_len(size)? * flat(types, base)?,
        TypeInner::Struct { ref members, .. } => {
            let mut n = 0;
            for m in members {
                n += flat(types, m.ty)?;
            }
            n
        }
        // A texture or sampler value is the index of its global variable.
        TypeInner::Image { .. } | TypeInner::Sampler { .. } => 1,
        TypeInner::Pointer { .. } | TypeInner::ValuePointer { .. } => 0,
        ref other => return Err(InterpError::new(format!("values of type {other:?}"))),
    })
}

pub(crate) fn flat(types: &UniqueArena<Type>, ty: Handle<Type>) -> Result<usize, InterpError> {
    flat_inner(types, &types[ty].inner)
}

/// Flat offset of member `index` of a struct, element `index` of an array / matrix column /
/// vector component, and the flat size of that part.
pub(crate) fn part(
    types: &UniqueArena<Type>,
    inner: &TypeInner,
    index: u32,
) -> Result<(usize, usize), InterpError> {
    let i = index as usize;
    Ok(match *inner {
        TypeInner::Vector { .. } => (i, 1),
        TypeInner::Matrix { rows, .. } => (i * rows as usize, rows as usize),
        TypeInner::Array { base, .. } => {
            let es = flat(types, base)?;
            (i * es, es)
        }
        TypeInner::Struct { ref members, .. } => {
            let mut off = 0;
            for m in members.iter().take(i) {
                off += flat(types, m.ty)?;
            }
            let m = members
                .get(i)
                .ok_or_else(|| InterpError::new("struct member out of range"))?;
            (off, flat(types, m.ty)?)
        }
        ref other => return Err(InterpError::new(format!("indexing into {other:?}"))),
    })
}

/// `(element flat size, element count)` of an indexable type (dynamic `Access`).
pub(crate) fn elements(
    types: &UniqueArena<Type>,
    inner: &TypeInner,
) -> Result<(usize, usize), InterpError> {
    Ok(match *inner {
        TypeInner::Vector { size, .. } => (1, size as usize),
        TypeInner::Matrix { columns, rows, .. } => (rows as usize, columns as usize),
        TypeInner::Array { base, size, .. } => (flat(types, base)?, array_len(size)?),
        ref other => return Err(InterpError::new(format!("dynamic indexing into {other:?}"))),
    })
}

/// Which byte layout a uniform global follows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum UniformRule {
    /// The legacy block: the IR's member offsets and array strides (the front end declares it
    /// std140, so naga computed them by std140); matrix columns 16 bytes apart (std140).
    Ir,
    /// The user-uniform arena: std140 from the type alone (`ARENA_LAYOUT`).
    Std140,
}

fn round_up(x: u32, a: u32) -> u32 {
    x.div_ceil(a) * a
}

/// std140 `(size, alignment)` of a type as `ARENA_LAYOUT` states it.
fn std140(types: &UniqueArena<Type>, inner: &TypeInner) -> Result<(u32, u32), InterpError> {
    Ok(match *inner {
        TypeInner::Scalar(_) => (4, 4),
        TypeInner::Vector { size, .. } => match size as u32 {
            2 => (8, 8),
            3 => (12, 16),
            _ => (16, 16),
        },
        TypeInner::Matrix { columns, .. } => (columns as u32 * 16, 16),
        TypeInner::Array { base, size, .. } => {
            let (es, _) = std140(types, &types[base].inner)?;
            (array_len(size)? as u32 * round_up(es, 16), 16)
        }
        TypeInner::Struct { ref members, .. } => {
            let mut off = 0;
            for m in members {
                let (s, a) = std140(types, &types[m.ty].inner)?;
                off = round_up(off, a) + s;
            }
            (round_up(off, 16), 16)
        }
        // A sampler in the arena is its i32 unit number.
        TypeInner::Image { .. } | TypeInner::Sampler { .. } => (4, 4),
        ref other => return Err(InterpError::new(format!("uniform of type {other:?}"))),
    })
}

/// Append the byte offset of every flat scalar of a uniform of type `inner` starting at `base`.
pub(crate) fn uniform_offsets(
    types: &UniqueArena<Type>,
    inner: &TypeInner,
    rule: UniformRule,
    base: u32,
    out: &mut Vec<u32>,
) -> Result<(), InterpError> {
    match *inner {
        TypeInner::Scalar(_) => out.push(base),
        TypeInner::Vector { size, .. } => out.extend((0..size as u32).map(|i| base + 4 * i)),
        TypeInner::Matrix { columns, rows, .. } => {
            for c in 0..columns as u32 {
                out.extend((0..rows as u32).map(|r| base + 16 * c + 4 * r));
            }
        }
        TypeInner::Array {
            base: elem,
            size,
            stride,
        } => {
            let stride = match rule {
                UniformRule::Ir => stride,
                UniformRule::Std140 => round_up(std140(types, &types[elem].inner)?.0, 16),
            };
            for i in 0..array_len(size)? as u32 {
                uniform_offsets(types, &types[elem].inner, rule, base + i * stride, out)?;
            }
        }
        TypeInner::Struct { ref members, .. } => {
            let mut off = 0;
            for m in members {
                let mi = &types[m.ty].inner;
                let at = match rule {
                    UniformRule::Ir => m.offset,
                    UniformRule::Std140 => {
                        let (s, a) = std140(types, mi)?;
                        let at = round_up(off, a);
                        off = at + s;
                        at
                    }
                };
                uniform_offsets(types, mi, rule, base + at, out)?;
            }
        }
        ref other => return Err(InterpError::new(format!("uniform of type {other:?}"))),
    }
    Ok(())
}

pub(crate) fn literal_bits(lit: &Literal) -> Result<u32, InterpError> {
    Ok(match *lit {
        Literal::F32(v) => v.to_bits(),
        Literal::F64(v) => (v as f32).to_bits(),
        Literal::I32(v) => v as u32,
        Literal::U32(v) => v,
        Literal::Bool(b) => b as u32,
        Literal::I64(v) | Literal::AbstractInt(v) => v as i32 as u32,
        Literal::U64(v) => v as u32,
        Literal::AbstractFloat(v) => (v as f32).to_bits(),
        ref other => return Err(InterpError::new(format!("literal {other:?}"))),
    })
}

/// Evaluate a constant expression of `module.global_expressions` to flat scalars.
pub(crate) fn const_eval(
    module: &Module,
    expr: Handle<naga::Expression>,
    out: &mut Vec<u32>,
) -> Result<(), InterpError> {
    use naga::Expression as E;
    match module.global_expressions[expr] {
        E::Literal(ref lit) => out.push(literal_bits(lit)?),
        E::Constant(c) => const_eval(module, module.constants[c].init, out)?,
        E::ZeroValue(ty) => out.extend(std::iter::repeat_n(0, flat(&module.types, ty)?)),
        E::Compose { ref components, .. } => {
            for &c in components {
                const_eval(module, c, out)?;
            }
        }
        E::Splat { size, value } => {
            let start = out.len();
            const_eval(module, value, out)?;
            let v = out[start..].to_vec();
            for _ in 1..size as usize {
                out.extend_from_slice(&v);
            }
        }
        ref other => {
            return Err(InterpError::new(format!("constant expression {other:?}")));
        }
    }
    Ok(())
}
