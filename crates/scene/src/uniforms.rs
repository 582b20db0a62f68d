//! Uniform values from a scene or the command line, typed by the program's declaration
//! (so `facteur = 1` sets a `float`), as the glUniform* call that sets them (GL 2.1 §2.15.3).

use vitrail_glsl::GlslType;

/// What a linked program declares, as the scene layer needs it.
#[derive(Clone, Debug, PartialEq)]
pub struct UniformDecl {
    pub name: String,
    pub ty: GlslType,
    pub array_len: Option<u32>,
    /// Where the declaration is, for messages (`"phong.vert:3"`), when known.
    pub declared_at: Option<String>,
}

impl UniformDecl {
    /// `uniform vec3 l` / `uniform float a[4]`, as the shader spells it.
    pub fn spelling(&self) -> String {
        match self.array_len {
            Some(n) => format!("uniform {} {}[{n}]", self.ty.glsl_name(), self.name),
            None => format!("uniform {} {}", self.ty.glsl_name(), self.name),
        }
    }
}

/// The glUniform* family a value goes through.
#[derive(Clone, Debug, PartialEq)]
pub enum UniformData {
    /// glUniform{1,2,3,4}fv or glUniformMatrix{2,3,4}fv (column-major, transpose = false).
    Float(Vec<f32>),
    /// glUniform{1,2,3,4}iv: int, ivec, bool, bvec and sampler uniforms.
    Int(Vec<i32>),
}

/// A value ready to be set: `count` array elements of `ty`.
#[derive(Clone, Debug, PartialEq)]
pub struct UniformValue {
    pub name: String,
    pub ty: GlslType,
    pub count: u32,
    pub data: UniformData,
}

#[derive(Clone, Copy, PartialEq)]
enum Scalar {
    Float,
    Int,
    Bool,
}

fn scalar_of(ty: GlslType) -> Scalar {
    match ty {
        GlslType::Float
        | GlslType::Vec2
        | GlslType::Vec3
        | GlslType::Vec4
        | GlslType::Mat { .. } => Scalar::Float,
        GlslType::Bool | GlslType::BVec2 | GlslType::BVec3 | GlslType::BVec4 => Scalar::Bool,
        _ => Scalar::Int,
    }
}

/// Types `value` by `decl`. The error says what was expected; the caller adds both places.
pub fn typed_value(value: &toml::Value, decl: &UniformDecl) -> Result<UniformValue, String> {
    let per = decl.ty.components() as usize;
    let scalar = scalar_of(decl.ty);
    // Flatten one element: a number, or an array of numbers (matrices also as arrays of columns).
    let element = |v: &toml::Value| -> Result<Vec<f64>, String> {
        let mut out = Vec::new();
        // Matrices may be written as an array of columns.
        let max_depth = if matches!(decl.ty, GlslType::Mat { .. }) {
            2
        } else {
            1
        };
        flatten(v, &mut out, 0, max_depth)?;
        if out.len() != per {
            return Err(format!(
                "expected {per} component(s) for a `{}`, found {}",
                decl.ty.glsl_name(),
                out.len()
            ));
        }
        Ok(out)
    };
    let mut nums = Vec::new();
    let count = match decl.array_len {
        None => {
            nums.extend(element(value)?);
            1
        }
        Some(n) => {
            let toml::Value::Array(items) = value else {
                return Err(format!(
                    "expected an array of up to {n} `{}` values",
                    decl.ty.glsl_name()
                ));
            };
            // A scalar array may be written flat; other element types need one item each.
            if items.is_empty() || items.len() > n as usize {
                return Err(format!(
                    "expected 1 to {n} array elements, found {}",
                    items.len()
                ));
            }
            for it in items {
                nums.extend(element(it)?);
            }
            items.len() as u32
        }
    };
    let data = match scalar {
        Scalar::Float => UniformData::Float(nums.iter().map(|&v| v as f32).collect()),
        Scalar::Int | Scalar::Bool => {
            let mut ints = Vec::with_capacity(nums.len());
            for &v in &nums {
                if v.fract() != 0.0 || v < i32::MIN as f64 || v > i32::MAX as f64 {
                    return Err(format!(
                        "`{}` takes integers, found {v}",
                        decl.ty.glsl_name()
                    ));
                }
                ints.push(if scalar == Scalar::Bool {
                    (v != 0.0) as i32
                } else {
                    v as i32
                });
            }
            UniformData::Int(ints)
        }
    };
    Ok(UniformValue {
        name: decl.name.clone(),
        ty: decl.ty,
        count,
        data,
    })
}

fn flatten(v: &toml::Value, out: &mut Vec<f64>, depth: u32, max_depth: u32) -> Result<(), String> {
    match v {
        toml::Value::Integer(i) => out.push(*i as f64),
        toml::Value::Float(f) => out.push(*f),
        toml::Value::Boolean(b) => out.push(*b as i32 as f64),
        toml::Value::Array(items) if depth < max_depth => {
            for it in items {
                flatten(it, out, depth + 1, max_depth)?;
            }
        }
        other => {
            return Err(format!(
                "expected a number or an array of numbers, found {}",
                other.type_str()
            ));
        }
    }
    Ok(())
}

/// Parses a command-line `--uniform NAME=V[,V..]` value list into the TOML value typing takes.
pub fn value_from_cli(text: &str) -> Result<toml::Value, String> {
    let parse = |s: &str| -> Result<toml::Value, String> {
        let s = s.trim();
        match s {
            "true" => return Ok(toml::Value::Boolean(true)),
            "false" => return Ok(toml::Value::Boolean(false)),
            _ => {}
        }
        if let Ok(i) = s.parse::<i64>() {
            return Ok(toml::Value::Integer(i));
        }
        s.parse::<f64>()
            .map(toml::Value::Float)
            .map_err(|_| format!("`{s}` is not a number"))
    };
    let parts: Vec<&str> = text.split(',').collect();
    if parts.len() == 1 {
        parse(parts[0])
    } else {
        parts
            .into_iter()
            .map(parse)
            .collect::<Result<Vec<_>, _>>()
            .map(toml::Value::Array)
    }
}

/// Finds `uniform … name` in shader sources and returns `"unit:line"`: the front end's uniform
/// table carries no place, and the message for a wrong value should point at the declaration.
pub fn find_declaration(sources: &[(String, String)], name: &str) -> Option<String> {
    for (unit, text) in sources {
        for (n, line) in text.lines().enumerate() {
            let code = line.split("//").next().unwrap_or("");
            let mut words = code
                .split(|c: char| !(c.is_alphanumeric() || c == '_'))
                .filter(|w| !w.is_empty());
            if words.next() == Some("uniform") && words.any(|w| w == name) {
                return Some(format!("{unit}:{}", n + 1));
            }
        }
    }
    None
}
