//! Uniform locations and values (GL 2.1 §2.15.3): `get_uniform_location`, the `uniform*`
//! family with GL's type rules, `get_active_uniform`, `get_uniform_fv`. Values are written into
//! the program's std140 arena at the offsets the front end assigned.

use vitrail_glsl::{GlslType, SamplerKind};

use crate::consts as c;
use crate::error::{GlResult, invalid_op, invalid_value};
use crate::program::LinkedProgram;
use crate::{Context, N_TEX_IMAGE_UNITS};

/// The GL type enumerant of a GLSL type (GL 2.1 table 2.9).
pub(crate) fn gl_type_enum(t: GlslType) -> u32 {
    match t {
        GlslType::Float => c::FLOAT,
        GlslType::Vec2 => c::FLOAT_VEC2,
        GlslType::Vec3 => c::FLOAT_VEC3,
        GlslType::Vec4 => c::FLOAT_VEC4,
        GlslType::Int => c::INT,
        GlslType::IVec2 => c::INT_VEC2,
        GlslType::IVec3 => c::INT_VEC3,
        GlslType::IVec4 => c::INT_VEC4,
        GlslType::Bool => c::BOOL,
        GlslType::BVec2 => c::BOOL_VEC2,
        GlslType::BVec3 => c::BOOL_VEC3,
        GlslType::BVec4 => c::BOOL_VEC4,
        GlslType::Mat {
            columns: 2,
            rows: 2,
        } => c::FLOAT_MAT2,
        GlslType::Mat {
            columns: 3,
            rows: 3,
        } => c::FLOAT_MAT3,
        GlslType::Mat {
            columns: 4,
            rows: 4,
        } => c::FLOAT_MAT4,
        GlslType::Mat {
            columns: 2,
            rows: 3,
        } => c::FLOAT_MAT2X3,
        GlslType::Mat {
            columns: 2,
            rows: 4,
        } => c::FLOAT_MAT2X4,
        GlslType::Mat {
            columns: 3,
            rows: 2,
        } => c::FLOAT_MAT3X2,
        GlslType::Mat {
            columns: 3,
            rows: 4,
        } => c::FLOAT_MAT3X4,
        GlslType::Mat {
            columns: 4,
            rows: 2,
        } => c::FLOAT_MAT4X2,
        GlslType::Mat {
            columns: 4,
            rows: 3,
        } => c::FLOAT_MAT4X3,
        GlslType::Mat { .. } => c::FLOAT_MAT4,
        GlslType::Sampler(k) => match k {
            SamplerKind::D1 => c::SAMPLER_1D,
            SamplerKind::D2 => c::SAMPLER_2D,
            SamplerKind::D3 => c::SAMPLER_3D,
            SamplerKind::Cube => c::SAMPLER_CUBE,
            SamplerKind::Shadow1D => c::SAMPLER_1D_SHADOW,
            SamplerKind::Shadow2D => c::SAMPLER_2D_SHADOW,
        },
    }
}

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Base {
    Float,
    Int,
    Bool,
    Sampler,
    Mat(u8, u8),
}

fn base_of(t: GlslType) -> (Base, u32) {
    match t {
        GlslType::Float | GlslType::Vec2 | GlslType::Vec3 | GlslType::Vec4 => {
            (Base::Float, t.components())
        }
        GlslType::Int | GlslType::IVec2 | GlslType::IVec3 | GlslType::IVec4 => {
            (Base::Int, t.components())
        }
        GlslType::Bool | GlslType::BVec2 | GlslType::BVec3 | GlslType::BVec4 => {
            (Base::Bool, t.components())
        }
        GlslType::Sampler(_) => (Base::Sampler, 1),
        GlslType::Mat { columns, rows } => (Base::Mat(columns, rows), t.components()),
    }
}

/// What a `uniform*` call supplies.
#[derive(Clone, Copy)]
enum Supplied<'a> {
    F(&'a [f32]),
    I(&'a [i32]),
    /// Column-major unless `transpose`.
    Mat {
        cols: u8,
        rows: u8,
        transpose: bool,
        v: &'a [f32],
    },
}

/// Resolves a GL uniform name: exact leaf name (`"u"`, `"s.m"`, `"s.a[1].x"`), or an array
/// name with an optional trailing element index (`"a"`, `"a[0]"`, `"a[2]"`).
fn find_location(l: &LinkedProgram, name: &str) -> i32 {
    let (base, elem) = match name.strip_suffix(']').and_then(|s| s.rsplit_once('[')) {
        Some((b, idx)) if !idx.is_empty() && idx.bytes().all(|c| c.is_ascii_digit()) => {
            (b, idx.parse::<u32>().ok())
        }
        _ => (name, None),
    };
    let lookup = |n: &str, e: u32, need_array: bool| {
        let (k, u) = l
            .interface
            .uniforms
            .iter()
            .enumerate()
            .find(|(_, u)| u.active && u.name == n)?;
        if need_array && u.array_len.is_none() {
            return None;
        }
        if e >= u.array_len.unwrap_or(1) {
            return None;
        }
        l.locations
            .iter()
            .position(|&(i, el)| i == k && el == e)
            .map(|p| p as i32)
    };
    if let Some(loc) = lookup(name, 0, false) {
        return loc;
    }
    match elem {
        Some(e) => lookup(base, e, true).unwrap_or(-1),
        None => -1,
    }
}

impl Context {
    /// `glGetUniformLocation`: -1 when the name is not an active uniform (or is a `gl_` name);
    /// INVALID_OPERATION if the program is not linked.
    pub fn get_uniform_location(&mut self, program: u32, name: &str) -> i32 {
        let call = "glGetUniformLocation";
        let r = self.program_obj(call, program).and_then(|p| {
            let l = p
                .linked
                .as_ref()
                .filter(|_| p.link_status)
                .ok_or_else(|| invalid_op(call, "program is not linked"))?;
            Ok(if name.starts_with("gl_") {
                -1
            } else {
                find_location(l, name)
            })
        });
        self.check_value(r).unwrap_or(-1)
    }

    /// `glGetActiveUniform`: (array size, type, name) of active uniform `index`.
    pub fn get_active_uniform(&mut self, program: u32, index: u32) -> Option<(i32, u32, String)> {
        let call = "glGetActiveUniform";
        let r = self.program_obj(call, program).and_then(|p| {
            let l = p
                .linked
                .as_ref()
                .ok_or_else(|| invalid_op(call, "program is not linked"))?;
            let u = l
                .interface
                .uniforms
                .iter()
                .filter(|u| u.active)
                .nth(index as usize)
                .ok_or_else(|| invalid_value(call, format!("index {index}")))?;
            let name = if u.array_len.is_some() {
                format!("{}[0]", u.name)
            } else {
                u.name.clone()
            };
            Ok((u.array_len.unwrap_or(1) as i32, gl_type_enum(u.ty), name))
        });
        self.check_value(r)
    }

    /// `glGetUniformfv`: the value at `location` (all components; matrices column-major;
    /// ints and bools converted to float).
    pub fn get_uniform_fv(&mut self, program: u32, location: i32) -> Vec<f32> {
        let call = "glGetUniformfv";
        let r = self.program_obj(call, program).and_then(|p| {
            let l = p
                .linked
                .as_ref()
                .ok_or_else(|| invalid_op(call, "program is not linked"))?;
            let &(k, e) = usize::try_from(location)
                .ok()
                .and_then(|i| l.locations.get(i))
                .ok_or_else(|| invalid_op(call, format!("invalid location {location}")))?;
            let u = &l.interface.uniforms[k];
            let (base, n) = base_of(u.ty);
            let at = (u.offset + e * u.stride) as usize;
            let word = |o: usize| -> [u8; 4] {
                l.arena
                    .get(o..o + 4)
                    .map_or([0; 4], |b| [b[0], b[1], b[2], b[3]])
            };
            let mut out = Vec::new();
            match base {
                Base::Mat(cols, rows) => {
                    for col in 0..cols as usize {
                        for row in 0..rows as usize {
                            out.push(f32::from_ne_bytes(word(at + col * 16 + row * 4)));
                        }
                    }
                }
                Base::Float => {
                    (0..n as usize).for_each(|i| out.push(f32::from_ne_bytes(word(at + 4 * i))))
                }
                _ => (0..n as usize)
                    .for_each(|i| out.push(i32::from_ne_bytes(word(at + 4 * i)) as f32)),
            }
            Ok(out)
        });
        self.check_value(r).unwrap_or_default()
    }

    fn set_uniform(
        &mut self,
        call: &str,
        location: i32,
        count: i32,
        what: Supplied<'_>,
    ) -> GlResult {
        self.not_in_begin(call)?;
        if count < 0 {
            return Err(invalid_value(call, format!("count {count}")));
        }
        let current = self.programs.current;
        if current == 0 {
            return Err(invalid_op(call, "no program in use"));
        }
        // GL 2.1 §2.15.3: location -1 is silently ignored.
        if location == -1 {
            return Ok(());
        }
        let p = self
            .programs
            .program_mut(current)
            .ok_or_else(|| invalid_op(call, "no program in use"))?;
        let l = p
            .linked
            .as_mut()
            .ok_or_else(|| invalid_op(call, "program is not linked"))?;
        let &(k, first) = usize::try_from(location)
            .ok()
            .and_then(|i| l.locations.get(i))
            .ok_or_else(|| invalid_op(call, format!("invalid location {location}")))?;
        let u = l.interface.uniforms[k].clone();
        let (base, n) = base_of(u.ty);
        let per = match what {
            Supplied::F(_) | Supplied::I(_) => n as usize,
            Supplied::Mat { cols, rows, .. } => cols as usize * rows as usize,
        };
        let count = count as usize;
        if count > 1 && u.array_len.is_none() {
            return Err(invalid_op(
                call,
                format!("count {count} for `{}`, which is not an array", u.name),
            ));
        }
        // Type rules: float calls for float and bool uniforms, int calls for int, bool and
        // sampler (1i only) uniforms, matrix calls for the matching matrix type; the call's
        // component count must equal the uniform's.
        let (ok, arity) = match what {
            Supplied::F(v) => (
                matches!(base, Base::Float | Base::Bool),
                v.len() / count.max(1),
            ),
            Supplied::I(v) => (
                matches!(base, Base::Int | Base::Bool)
                    || (base == Base::Sampler && v.len() / count.max(1) == 1),
                v.len() / count.max(1),
            ),
            Supplied::Mat { cols, rows, .. } => (base == Base::Mat(cols, rows), per),
        };
        if !ok || (count > 0 && arity != per) {
            return Err(invalid_op(
                call,
                format!(
                    "`{}` is a {}, which this call cannot set",
                    u.name,
                    u.ty.glsl_name()
                ),
            ));
        }
        let total = match what {
            Supplied::F(v) | Supplied::Mat { v, .. } => v.len(),
            Supplied::I(v) => v.len(),
        };
        if total < per * count {
            return Err(invalid_value(
                call,
                format!(
                    "{count} values of {per} components need {} numbers, got {total}",
                    per * count
                ),
            ));
        }
        let elems = u.array_len.unwrap_or(1);
        let count = count.min((elems - first) as usize);
        if let (Supplied::I(v), Base::Sampler) = (what, base)
            && v[..count]
                .iter()
                .any(|&unit| unit < 0 || unit as usize >= N_TEX_IMAGE_UNITS)
        {
            return Err(invalid_value(
                call,
                format!("sampler unit outside 0..{N_TEX_IMAGE_UNITS}"),
            ));
        }
        for e in 0..count {
            let at = (u.offset + (first + e as u32) * u.stride) as usize;
            let mut put = |o: usize, w: [u8; 4]| {
                if let Some(dst) = l.arena.get_mut(at + o..at + o + 4) {
                    dst.copy_from_slice(&w);
                }
            };
            match what {
                Supplied::F(v) => {
                    for i in 0..per {
                        let x = v[e * per + i];
                        let w = if base == Base::Bool {
                            ((x != 0.0) as i32).to_ne_bytes()
                        } else {
                            x.to_ne_bytes()
                        };
                        put(4 * i, w);
                    }
                }
                Supplied::I(v) => {
                    for i in 0..per {
                        let x = v[e * per + i];
                        let w = if base == Base::Bool {
                            ((x != 0) as i32).to_ne_bytes()
                        } else {
                            x.to_ne_bytes()
                        };
                        put(4 * i, w);
                    }
                }
                Supplied::Mat {
                    cols,
                    rows,
                    transpose,
                    v,
                } => {
                    let m = &v[e * per..(e + 1) * per];
                    for col in 0..cols as usize {
                        for row in 0..rows as usize {
                            // Row-major input when transposed: element (row, col) at row*cols+col.
                            let x = if transpose {
                                m[row * cols as usize + col]
                            } else {
                                m[col * rows as usize + row]
                            };
                            put(col * 16 + row * 4, x.to_ne_bytes());
                        }
                    }
                }
            }
        }
        Ok(())
    }

    fn uf(&mut self, call: &str, location: i32, count: i32, v: &[f32]) {
        let r = self.set_uniform(call, location, count, Supplied::F(v));
        self.check(r);
    }
    fn ui(&mut self, call: &str, location: i32, count: i32, v: &[i32]) {
        let r = self.set_uniform(call, location, count, Supplied::I(v));
        self.check(r);
    }

    /// `glUniform1f`.
    pub fn uniform_1f(&mut self, location: i32, v0: f32) {
        self.uf("glUniform1f", location, 1, &[v0]);
    }
    /// `glUniform2f`.
    pub fn uniform_2f(&mut self, location: i32, v0: f32, v1: f32) {
        self.uf("glUniform2f", location, 1, &[v0, v1]);
    }
    /// `glUniform3f`.
    pub fn uniform_3f(&mut self, location: i32, v0: f32, v1: f32, v2: f32) {
        self.uf("glUniform3f", location, 1, &[v0, v1, v2]);
    }
    /// `glUniform4f`.
    pub fn uniform_4f(&mut self, location: i32, v0: f32, v1: f32, v2: f32, v3: f32) {
        self.uf("glUniform4f", location, 1, &[v0, v1, v2, v3]);
    }
    /// `glUniform1i` (also samplers: the texture unit).
    pub fn uniform_1i(&mut self, location: i32, v0: i32) {
        self.ui("glUniform1i", location, 1, &[v0]);
    }
    /// `glUniform2i`.
    pub fn uniform_2i(&mut self, location: i32, v0: i32, v1: i32) {
        self.ui("glUniform2i", location, 1, &[v0, v1]);
    }
    /// `glUniform3i`.
    pub fn uniform_3i(&mut self, location: i32, v0: i32, v1: i32, v2: i32) {
        self.ui("glUniform3i", location, 1, &[v0, v1, v2]);
    }
    /// `glUniform4i`.
    pub fn uniform_4i(&mut self, location: i32, v0: i32, v1: i32, v2: i32, v3: i32) {
        self.ui("glUniform4i", location, 1, &[v0, v1, v2, v3]);
    }

    fn ufv(&mut self, call: &str, n: usize, location: i32, count: i32, v: &[f32]) {
        let want = n * count.max(0) as usize;
        if v.len() < want {
            return self.err.record(invalid_value(
                call,
                format!("{count} × {n} values needed, got {}", v.len()),
            ));
        }
        self.uf(call, location, count, &v[..want]);
    }
    fn uiv(&mut self, call: &str, n: usize, location: i32, count: i32, v: &[i32]) {
        let want = n * count.max(0) as usize;
        if v.len() < want {
            return self.err.record(invalid_value(
                call,
                format!("{count} × {n} values needed, got {}", v.len()),
            ));
        }
        self.ui(call, location, count, &v[..want]);
    }

    /// `glUniform1fv`.
    pub fn uniform_1fv(&mut self, location: i32, count: i32, value: &[f32]) {
        self.ufv("glUniform1fv", 1, location, count, value);
    }
    /// `glUniform2fv`.
    pub fn uniform_2fv(&mut self, location: i32, count: i32, value: &[f32]) {
        self.ufv("glUniform2fv", 2, location, count, value);
    }
    /// `glUniform3fv`.
    pub fn uniform_3fv(&mut self, location: i32, count: i32, value: &[f32]) {
        self.ufv("glUniform3fv", 3, location, count, value);
    }
    /// `glUniform4fv`.
    pub fn uniform_4fv(&mut self, location: i32, count: i32, value: &[f32]) {
        self.ufv("glUniform4fv", 4, location, count, value);
    }
    /// `glUniform1iv`.
    pub fn uniform_1iv(&mut self, location: i32, count: i32, value: &[i32]) {
        self.uiv("glUniform1iv", 1, location, count, value);
    }
    /// `glUniform2iv`.
    pub fn uniform_2iv(&mut self, location: i32, count: i32, value: &[i32]) {
        self.uiv("glUniform2iv", 2, location, count, value);
    }
    /// `glUniform3iv`.
    pub fn uniform_3iv(&mut self, location: i32, count: i32, value: &[i32]) {
        self.uiv("glUniform3iv", 3, location, count, value);
    }
    /// `glUniform4iv`.
    pub fn uniform_4iv(&mut self, location: i32, count: i32, value: &[i32]) {
        self.uiv("glUniform4iv", 4, location, count, value);
    }

    fn umat(
        &mut self,
        call: &str,
        cols: u8,
        rows: u8,
        location: i32,
        count: i32,
        transpose: bool,
        v: &[f32],
    ) {
        let per = cols as usize * rows as usize;
        let want = per * count.max(0) as usize;
        if v.len() < want {
            return self.err.record(invalid_value(
                call,
                format!("{count} matrices need {want} values, got {}", v.len()),
            ));
        }
        let r = self.set_uniform(
            call,
            location,
            count,
            Supplied::Mat {
                cols,
                rows,
                transpose,
                v: &v[..want],
            },
        );
        self.check(r);
    }

    /// `glUniformMatrix2fv`.
    pub fn uniform_matrix_2fv(
        &mut self,
        location: i32,
        count: i32,
        transpose: bool,
        value: &[f32],
    ) {
        self.umat(
            "glUniformMatrix2fv",
            2,
            2,
            location,
            count,
            transpose,
            value,
        );
    }
    /// `glUniformMatrix3fv`.
    pub fn uniform_matrix_3fv(
        &mut self,
        location: i32,
        count: i32,
        transpose: bool,
        value: &[f32],
    ) {
        self.umat(
            "glUniformMatrix3fv",
            3,
            3,
            location,
            count,
            transpose,
            value,
        );
    }
    /// `glUniformMatrix4fv`.
    pub fn uniform_matrix_4fv(
        &mut self,
        location: i32,
        count: i32,
        transpose: bool,
        value: &[f32],
    ) {
        self.umat(
            "glUniformMatrix4fv",
            4,
            4,
            location,
            count,
            transpose,
            value,
        );
    }
}
