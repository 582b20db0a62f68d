//! GLSL types as the program interface reports them.

use vitrail_kernel::SamplerKind;

/// The type of an attribute, varying or uniform leaf.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum GlslType {
    Float,
    Vec2,
    Vec3,
    Vec4,
    Int,
    IVec2,
    IVec3,
    IVec4,
    Bool,
    BVec2,
    BVec3,
    BVec4,
    /// `matCxR`: `columns` columns of `rows` components (mat2 = 2x2, GLSL 1.20 adds mat2x3 …).
    Mat {
        columns: u8,
        rows: u8,
    },
    Sampler(SamplerKind),
}

impl GlslType {
    /// Number of scalar components (matrices: columns × rows; samplers: 1).
    pub fn components(self) -> u32 {
        match self {
            GlslType::Float | GlslType::Int | GlslType::Bool | GlslType::Sampler(_) => 1,
            GlslType::Vec2 | GlslType::IVec2 | GlslType::BVec2 => 2,
            GlslType::Vec3 | GlslType::IVec3 | GlslType::BVec3 => 3,
            GlslType::Vec4 | GlslType::IVec4 | GlslType::BVec4 => 4,
            GlslType::Mat { columns, rows } => columns as u32 * rows as u32,
        }
    }

    /// The GLSL spelling (`vec3`, `mat4`, `mat2x3`, `sampler2D`, …).
    pub fn glsl_name(self) -> String {
        match self {
            GlslType::Float => "float".into(),
            GlslType::Vec2 => "vec2".into(),
            GlslType::Vec3 => "vec3".into(),
            GlslType::Vec4 => "vec4".into(),
            GlslType::Int => "int".into(),
            GlslType::IVec2 => "ivec2".into(),
            GlslType::IVec3 => "ivec3".into(),
            GlslType::IVec4 => "ivec4".into(),
            GlslType::Bool => "bool".into(),
            GlslType::BVec2 => "bvec2".into(),
            GlslType::BVec3 => "bvec3".into(),
            GlslType::BVec4 => "bvec4".into(),
            GlslType::Mat { columns, rows } if columns == rows => format!("mat{columns}"),
            GlslType::Mat { columns, rows } => format!("mat{columns}x{rows}"),
            GlslType::Sampler(k) => match k {
                SamplerKind::D1 => "sampler1D",
                SamplerKind::D2 => "sampler2D",
                SamplerKind::D3 => "sampler3D",
                SamplerKind::Cube => "samplerCube",
                SamplerKind::Shadow1D => "sampler1DShadow",
                SamplerKind::Shadow2D => "sampler2DShadow",
            }
            .into(),
        }
    }
}

impl GlslType {
    /// The non-sampler type a GLSL type name denotes (`vec3`, `mat4`, `mat2x3`), if any.
    pub fn from_name(name: &str) -> Option<GlslType> {
        use GlslType as T;
        Some(match name {
            "float" => T::Float,
            "vec2" => T::Vec2,
            "vec3" => T::Vec3,
            "vec4" => T::Vec4,
            "int" => T::Int,
            "ivec2" => T::IVec2,
            "ivec3" => T::IVec3,
            "ivec4" => T::IVec4,
            "bool" => T::Bool,
            "bvec2" => T::BVec2,
            "bvec3" => T::BVec3,
            "bvec4" => T::BVec4,
            _ => {
                let rest = name.strip_prefix("mat")?;
                let (c, r) = match rest.as_bytes() {
                    [c] => (*c, *c),
                    [c, b'x', r] => (*c, *r),
                    _ => return None,
                };
                let (c, r) = (c.wrapping_sub(b'0'), r.wrapping_sub(b'0'));
                if !(2..=4).contains(&c) || !(2..=4).contains(&r) {
                    return None;
                }
                T::Mat {
                    columns: c,
                    rows: r,
                }
            }
        })
    }
}
