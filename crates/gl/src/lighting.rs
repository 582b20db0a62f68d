//! Lights, materials, light model, fog, texture environment, texture coordinate generation
//! and clip planes: state set by the application and read by the legacy block upload and the
//! fixed-function generator. Positions and planes are stored in eye space, transformed at the
//! call by the modelview matrix current then (GL 2.1 §2.12, §2.11.4, §2.14.1).

use glam::{Mat3, Vec3, Vec4};

use crate::consts as c;
use crate::error::{GlResult, invalid_enum, invalid_op, invalid_value};
use crate::{Context, N_CLIP_PLANES, N_LIGHTS, N_TEX_COORDS, N_TEX_UNITS};

#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Light {
    pub(crate) ambient: Vec4,
    pub(crate) diffuse: Vec4,
    pub(crate) specular: Vec4,
    /// Eye space.
    pub(crate) position: Vec4,
    /// Eye space (transformed by the upper-left 3x3 of the modelview).
    pub(crate) spot_direction: Vec3,
    pub(crate) spot_exponent: f32,
    pub(crate) spot_cutoff: f32,
    pub(crate) attenuation: [f32; 3],
}

impl Light {
    /// GL 2.1 table 6.15 initial values: light 0 has white diffuse and specular.
    fn initial(i: usize) -> Light {
        let on = if i == 0 { 1.0 } else { 0.0 };
        Light {
            ambient: Vec4::new(0.0, 0.0, 0.0, 1.0),
            diffuse: Vec4::new(on, on, on, 1.0),
            specular: Vec4::new(on, on, on, 1.0),
            position: Vec4::new(0.0, 0.0, 1.0, 0.0),
            spot_direction: Vec3::new(0.0, 0.0, -1.0),
            spot_exponent: 0.0,
            spot_cutoff: 180.0,
            attenuation: [1.0, 0.0, 0.0],
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct MaterialState {
    pub(crate) emission: Vec4,
    pub(crate) ambient: Vec4,
    pub(crate) diffuse: Vec4,
    pub(crate) specular: Vec4,
    pub(crate) shininess: f32,
}

impl Default for MaterialState {
    fn default() -> Self {
        MaterialState {
            emission: Vec4::new(0.0, 0.0, 0.0, 1.0),
            ambient: Vec4::new(0.2, 0.2, 0.2, 1.0),
            diffuse: Vec4::new(0.8, 0.8, 0.8, 1.0),
            specular: Vec4::new(0.0, 0.0, 0.0, 1.0),
            shininess: 0.0,
        }
    }
}

/// Which material colour follows the current colour (`glColorMaterial`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum ColorMaterialMode {
    Emission,
    Ambient,
    Diffuse,
    Specular,
    AmbientAndDiffuse,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum FogMode {
    Linear,
    Exp,
    Exp2,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum TexEnvMode {
    Modulate,
    Decal,
    Blend,
    Replace,
    Add,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum TexGenMode {
    ObjectLinear,
    EyeLinear,
    SphereMap,
    NormalMap,
    ReflectionMap,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct TexGenCoord {
    pub(crate) mode: TexGenMode,
    pub(crate) object_plane: Vec4,
    pub(crate) eye_plane: Vec4,
}

#[derive(Clone, Debug)]
pub(crate) struct LightingState {
    pub(crate) lights: [Light; N_LIGHTS],
    pub(crate) front: MaterialState,
    pub(crate) back: MaterialState,
    pub(crate) model_ambient: Vec4,
    pub(crate) local_viewer: bool,
    pub(crate) two_side: bool,
    pub(crate) separate_specular: bool,
    pub(crate) color_material_face: u32,
    pub(crate) color_material_mode: ColorMaterialMode,
    pub(crate) flat: bool,
    pub(crate) fog_mode: FogMode,
    pub(crate) fog_density: f32,
    pub(crate) fog_start: f32,
    pub(crate) fog_end: f32,
    pub(crate) fog_color: Vec4,
    /// `FOG_COORD_SRC` = `FOG_COORD` (else `FRAGMENT_DEPTH`).
    pub(crate) fog_coord_src: bool,
    pub(crate) env_mode: [TexEnvMode; N_TEX_UNITS],
    pub(crate) env_color: [Vec4; N_TEX_UNITS],
    pub(crate) unit_lod_bias: [f32; N_TEX_UNITS],
    /// `[unit][s, t, r, q]`.
    pub(crate) texgen: [[TexGenCoord; 4]; N_TEX_COORDS],
    /// Eye space.
    pub(crate) clip_planes: [Vec4; N_CLIP_PLANES],
}

impl Default for LightingState {
    fn default() -> Self {
        let texgen_of = |k: usize| {
            let mut p = Vec4::ZERO;
            if k < 2 {
                p[k] = 1.0;
            }
            TexGenCoord {
                mode: TexGenMode::EyeLinear,
                object_plane: p,
                eye_plane: p,
            }
        };
        LightingState {
            lights: std::array::from_fn(Light::initial),
            front: MaterialState::default(),
            back: MaterialState::default(),
            model_ambient: Vec4::new(0.2, 0.2, 0.2, 1.0),
            local_viewer: false,
            two_side: false,
            separate_specular: false,
            color_material_face: c::FRONT_AND_BACK,
            color_material_mode: ColorMaterialMode::AmbientAndDiffuse,
            flat: false,
            fog_mode: FogMode::Exp,
            fog_density: 1.0,
            fog_start: 0.0,
            fog_end: 1.0,
            fog_color: Vec4::ZERO,
            fog_coord_src: false,
            env_mode: [TexEnvMode::Modulate; N_TEX_UNITS],
            env_color: [Vec4::ZERO; N_TEX_UNITS],
            unit_lod_bias: [0.0; N_TEX_UNITS],
            texgen: [std::array::from_fn(texgen_of); N_TEX_COORDS],
            clip_planes: [Vec4::ZERO; N_CLIP_PLANES],
        }
    }
}

fn vec4_arg(call: &str, v: &[f32], n: usize) -> GlResult<Vec4> {
    if v.len() < n {
        return Err(invalid_value(
            call,
            format!("needs {n} values, got {}", v.len()),
        ));
    }
    let mut out = Vec4::new(0.0, 0.0, 0.0, 1.0);
    for (i, x) in v.iter().take(n).enumerate() {
        out[i] = *x;
    }
    Ok(out)
}

fn light_index(call: &str, light: u32) -> GlResult<usize> {
    light
        .checked_sub(c::LIGHT0)
        .map(|i| i as usize)
        .filter(|&i| i < N_LIGHTS)
        .ok_or_else(|| invalid_enum(call, "light", light))
}

impl Context {
    /// `glLightfv`. `POSITION` is transformed by the current modelview, `SPOT_DIRECTION` by its
    /// upper-left 3x3 (GL 2.1 §2.14.1).
    pub fn light_fv(&mut self, light: u32, pname: u32, params: &[f32]) {
        if let Err(e) = self.not_in_begin("glLightFv") {
            return self.err.record(e);
        }
        let r = self.light_impl("glLightfv", light, pname, params);
        self.check(r);
    }

    /// `glLightf`: only the scalar parameters.
    pub fn light_f(&mut self, light: u32, pname: u32, param: f32) {
        if let Err(e) = self.not_in_begin("glLightF") {
            return self.err.record(e);
        }
        let r = match pname {
            c::SPOT_EXPONENT
            | c::SPOT_CUTOFF
            | c::CONSTANT_ATTENUATION
            | c::LINEAR_ATTENUATION
            | c::QUADRATIC_ATTENUATION => self.light_impl("glLightf", light, pname, &[param]),
            _ => Err(invalid_enum("glLightf", "pname", pname)),
        };
        self.check(r);
    }

    fn light_impl(&mut self, call: &str, light: u32, pname: u32, p: &[f32]) -> GlResult {
        let i = light_index(call, light)?;
        let mv = self.matrices.modelview.top();
        let l = &mut self.lighting.lights[i];
        match pname {
            c::AMBIENT => l.ambient = vec4_arg(call, p, 4)?,
            c::DIFFUSE => l.diffuse = vec4_arg(call, p, 4)?,
            c::SPECULAR => l.specular = vec4_arg(call, p, 4)?,
            c::POSITION => l.position = mv * vec4_arg(call, p, 4)?,
            c::SPOT_DIRECTION => {
                let d = vec4_arg(call, p, 3)?;
                l.spot_direction = Mat3::from_mat4(mv) * d.truncate();
            }
            c::SPOT_EXPONENT => {
                let v = vec4_arg(call, p, 1)?.x;
                if !(0.0..=128.0).contains(&v) {
                    return Err(invalid_value(
                        call,
                        format!("spot exponent {v} outside [0, 128]"),
                    ));
                }
                l.spot_exponent = v;
            }
            c::SPOT_CUTOFF => {
                let v = vec4_arg(call, p, 1)?.x;
                if !((0.0..=90.0).contains(&v) || v == 180.0) {
                    return Err(invalid_value(
                        call,
                        format!("spot cutoff {v} not in [0, 90] or 180"),
                    ));
                }
                l.spot_cutoff = v;
            }
            c::CONSTANT_ATTENUATION | c::LINEAR_ATTENUATION | c::QUADRATIC_ATTENUATION => {
                let v = vec4_arg(call, p, 1)?.x;
                if v < 0.0 || v.is_nan() {
                    return Err(invalid_value(call, format!("negative attenuation {v}")));
                }
                l.attenuation[(pname - c::CONSTANT_ATTENUATION) as usize] = v;
            }
            _ => return Err(invalid_enum(call, "pname", pname)),
        }
        Ok(())
    }

    /// `glMaterialfv` (allowed between `begin` and `end`).
    pub fn material_fv(&mut self, face: u32, pname: u32, params: &[f32]) {
        let r = self.material_impl("glMaterialfv", face, pname, params);
        self.check(r);
    }

    /// `glMaterialf`: only `SHININESS`.
    pub fn material_f(&mut self, face: u32, pname: u32, param: f32) {
        let r = if pname == c::SHININESS {
            self.material_impl("glMaterialf", face, pname, &[param])
        } else {
            Err(invalid_enum("glMaterialf", "pname", pname))
        };
        self.check(r);
    }

    /// `glMateriali` (the course sets the shininess with it).
    pub fn material_i(&mut self, face: u32, pname: u32, param: i32) {
        self.material_f(face, pname, param as f32);
    }

    fn material_impl(&mut self, call: &str, face: u32, pname: u32, p: &[f32]) -> GlResult {
        let (front, back) = match face {
            c::FRONT => (true, false),
            c::BACK => (false, true),
            c::FRONT_AND_BACK => (true, true),
            _ => return Err(invalid_enum(call, "face", face)),
        };
        let value = match pname {
            c::SHININESS => {
                let v = vec4_arg(call, p, 1)?.x;
                if !(0.0..=128.0).contains(&v) {
                    return Err(invalid_value(
                        call,
                        format!("shininess {v} outside [0, 128]"),
                    ));
                }
                Vec4::splat(v)
            }
            c::EMISSION | c::AMBIENT | c::DIFFUSE | c::SPECULAR | c::AMBIENT_AND_DIFFUSE => {
                vec4_arg(call, p, 4)?
            }
            _ => return Err(invalid_enum(call, "pname", pname)),
        };
        let set = |m: &mut MaterialState| match pname {
            c::SHININESS => m.shininess = value.x,
            c::EMISSION => m.emission = value,
            c::AMBIENT => m.ambient = value,
            c::DIFFUSE => m.diffuse = value,
            c::SPECULAR => m.specular = value,
            _ => {
                m.ambient = value;
                m.diffuse = value;
            }
        };
        if front {
            set(&mut self.lighting.front);
        }
        if back {
            set(&mut self.lighting.back);
        }
        Ok(())
    }

    /// `glLightModelfv`: `LIGHT_MODEL_AMBIENT` (4 values) or the flags as floats.
    pub fn light_model_fv(&mut self, pname: u32, params: &[f32]) {
        if let Err(e) = self.not_in_begin("glLightModelFv") {
            return self.err.record(e);
        }
        let r = match pname {
            c::LIGHT_MODEL_AMBIENT => {
                vec4_arg("glLightModelfv", params, 4).map(|v| self.lighting.model_ambient = v)
            }
            _ => match params.first() {
                Some(&v) => self.light_model_scalar("glLightModelfv", pname, v as i32),
                None => Err(invalid_value("glLightModelfv", "no value")),
            },
        };
        self.check(r);
    }

    /// `glLightModeli`: `LIGHT_MODEL_LOCAL_VIEWER`, `LIGHT_MODEL_TWO_SIDE`,
    /// `LIGHT_MODEL_COLOR_CONTROL`.
    pub fn light_model_i(&mut self, pname: u32, param: i32) {
        if let Err(e) = self.not_in_begin("glLightModelI") {
            return self.err.record(e);
        }
        let r = self.light_model_scalar("glLightModeli", pname, param);
        self.check(r);
    }

    /// `glLightModelf`.
    pub fn light_model_f(&mut self, pname: u32, param: f32) {
        if let Err(e) = self.not_in_begin("glLightModelF") {
            return self.err.record(e);
        }
        let r = self.light_model_scalar("glLightModelf", pname, param as i32);
        self.check(r);
    }

    fn light_model_scalar(&mut self, call: &str, pname: u32, v: i32) -> GlResult {
        match pname {
            c::LIGHT_MODEL_LOCAL_VIEWER => self.lighting.local_viewer = v != 0,
            c::LIGHT_MODEL_TWO_SIDE => self.lighting.two_side = v != 0,
            c::LIGHT_MODEL_COLOR_CONTROL => match v as u32 {
                c::SINGLE_COLOR => self.lighting.separate_specular = false,
                c::SEPARATE_SPECULAR_COLOR => self.lighting.separate_specular = true,
                other => return Err(invalid_enum(call, "colour control", other)),
            },
            _ => return Err(invalid_enum(call, "pname", pname)),
        }
        Ok(())
    }

    /// `glColorMaterial`.
    pub fn color_material(&mut self, face: u32, mode: u32) {
        if let Err(e) = self.not_in_begin("glColorMaterial") {
            return self.err.record(e);
        }
        let call = "glColorMaterial";
        if !matches!(face, c::FRONT | c::BACK | c::FRONT_AND_BACK) {
            return self.err.record(invalid_enum(call, "face", face));
        }
        let m = match mode {
            c::EMISSION => ColorMaterialMode::Emission,
            c::AMBIENT => ColorMaterialMode::Ambient,
            c::DIFFUSE => ColorMaterialMode::Diffuse,
            c::SPECULAR => ColorMaterialMode::Specular,
            c::AMBIENT_AND_DIFFUSE => ColorMaterialMode::AmbientAndDiffuse,
            _ => return self.err.record(invalid_enum(call, "mode", mode)),
        };
        self.lighting.color_material_face = face;
        self.lighting.color_material_mode = m;
    }

    /// `glShadeModel`: `FLAT` or `SMOOTH`.
    pub fn shade_model(&mut self, mode: u32) {
        if let Err(e) = self.not_in_begin("glShadeModel") {
            return self.err.record(e);
        }
        match mode {
            c::FLAT => self.lighting.flat = true,
            c::SMOOTH => self.lighting.flat = false,
            _ => self.err.record(invalid_enum("glShadeModel", "mode", mode)),
        }
    }

    /// `glFogfv`.
    pub fn fog_fv(&mut self, pname: u32, params: &[f32]) {
        if let Err(e) = self.not_in_begin("glFogFv") {
            return self.err.record(e);
        }
        let r = if pname == c::FOG_COLOR {
            vec4_arg("glFogfv", params, 4)
                .map(|v| self.lighting.fog_color = v.clamp(Vec4::ZERO, Vec4::ONE))
        } else {
            match params.first() {
                Some(&v) => self.fog_scalar("glFogfv", pname, v),
                None => Err(invalid_value("glFogfv", "no value")),
            }
        };
        self.check(r);
    }

    /// `glFogf`.
    pub fn fog_f(&mut self, pname: u32, param: f32) {
        if let Err(e) = self.not_in_begin("glFogF") {
            return self.err.record(e);
        }
        let r = self.fog_scalar("glFogf", pname, param);
        self.check(r);
    }

    /// `glFogi` (modes are passed as integers).
    pub fn fog_i(&mut self, pname: u32, param: i32) {
        if let Err(e) = self.not_in_begin("glFogI") {
            return self.err.record(e);
        }
        let r = self.fog_scalar("glFogi", pname, param as f32);
        self.check(r);
    }

    fn fog_scalar(&mut self, call: &str, pname: u32, v: f32) -> GlResult {
        let f = &mut self.lighting;
        match pname {
            c::FOG_MODE => {
                f.fog_mode = match v as u32 {
                    c::LINEAR => FogMode::Linear,
                    c::EXP => FogMode::Exp,
                    c::EXP2 => FogMode::Exp2,
                    other => return Err(invalid_enum(call, "fog mode", other)),
                }
            }
            c::FOG_DENSITY => {
                if v < 0.0 || v.is_nan() {
                    return Err(invalid_value(call, format!("negative fog density {v}")));
                }
                f.fog_density = v;
            }
            c::FOG_START => f.fog_start = v,
            c::FOG_END => f.fog_end = v,
            c::FOG_INDEX => {}
            c::FOG_COORD_SRC => match v as u32 {
                c::FOG_COORD => f.fog_coord_src = true,
                c::FRAGMENT_DEPTH => f.fog_coord_src = false,
                other => return Err(invalid_enum(call, "fog coordinate source", other)),
            },
            _ => return Err(invalid_enum(call, "pname", pname)),
        }
        Ok(())
    }

    /// `glTexEnvi`: (`TEXTURE_ENV`, `TEXTURE_ENV_MODE`, mode) or
    /// (`TEXTURE_FILTER_CONTROL`, `TEXTURE_LOD_BIAS`, bias) for the active unit.
    pub fn tex_env_i(&mut self, target: u32, pname: u32, param: i32) {
        if let Err(e) = self.not_in_begin("glTexEnvI") {
            return self.err.record(e);
        }
        let r = self.tex_env_impl(
            "glTexEnvi",
            target,
            pname,
            &[param as f32],
            Some(param as u32),
        );
        self.check(r);
    }

    /// `glTexEnvf`.
    pub fn tex_env_f(&mut self, target: u32, pname: u32, param: f32) {
        if let Err(e) = self.not_in_begin("glTexEnvF") {
            return self.err.record(e);
        }
        let r = self.tex_env_impl("glTexEnvf", target, pname, &[param], Some(param as u32));
        self.check(r);
    }

    /// `glTexEnvfv`: also `TEXTURE_ENV_COLOR`.
    pub fn tex_env_fv(&mut self, target: u32, pname: u32, params: &[f32]) {
        if let Err(e) = self.not_in_begin("glTexEnvFv") {
            return self.err.record(e);
        }
        let e = params.first().map(|&v| v as u32);
        let r = self.tex_env_impl("glTexEnvfv", target, pname, params, e);
        self.check(r);
    }

    fn tex_env_impl(
        &mut self,
        call: &str,
        target: u32,
        pname: u32,
        p: &[f32],
        as_enum: Option<u32>,
    ) -> GlResult {
        let unit = self.textures.active_unit;
        if unit >= N_TEX_UNITS {
            return Err(invalid_op(
                call,
                format!("unit {unit} has no texture environment"),
            ));
        }
        match (target, pname) {
            (c::TEXTURE_ENV, c::TEXTURE_ENV_MODE) => {
                let e = as_enum.ok_or_else(|| invalid_value(call, "no value"))?;
                self.lighting.env_mode[unit] = match e {
                    c::MODULATE => TexEnvMode::Modulate,
                    c::DECAL => TexEnvMode::Decal,
                    c::BLEND => TexEnvMode::Blend,
                    c::REPLACE => TexEnvMode::Replace,
                    c::ADD => TexEnvMode::Add,
                    _ => return Err(invalid_enum(call, "texture env mode", e)),
                };
            }
            (c::TEXTURE_ENV, c::TEXTURE_ENV_COLOR) => {
                self.lighting.env_color[unit] = vec4_arg(call, p, 4)?.clamp(Vec4::ZERO, Vec4::ONE);
            }
            (c::TEXTURE_FILTER_CONTROL, c::TEXTURE_LOD_BIAS) => {
                self.lighting.unit_lod_bias[unit] = vec4_arg(call, p, 1)?.x;
            }
            (c::TEXTURE_ENV | c::TEXTURE_FILTER_CONTROL, _) => {
                return Err(invalid_enum(call, "pname", pname));
            }
            _ => return Err(invalid_enum(call, "target", target)),
        }
        Ok(())
    }

    /// `glTexGeni(coord, TEXTURE_GEN_MODE, mode)` for the active unit.
    pub fn tex_gen_i(&mut self, coord: u32, pname: u32, param: i32) {
        if let Err(e) = self.not_in_begin("glTexGenI") {
            return self.err.record(e);
        }
        let r = self.tex_gen_impl("glTexGeni", coord, pname, &[param as f32]);
        self.check(r);
    }

    /// `glTexGenfv`: `OBJECT_PLANE`, `EYE_PLANE` (transformed by the inverse modelview at the
    /// call, GL 2.1 §2.11.4) or the mode.
    pub fn tex_gen_fv(&mut self, coord: u32, pname: u32, params: &[f32]) {
        if let Err(e) = self.not_in_begin("glTexGenFv") {
            return self.err.record(e);
        }
        let r = self.tex_gen_impl("glTexGenfv", coord, pname, params);
        self.check(r);
    }

    fn tex_gen_impl(&mut self, call: &str, coord: u32, pname: u32, p: &[f32]) -> GlResult {
        let unit = self.textures.active_unit;
        if unit >= N_TEX_COORDS {
            return Err(invalid_op(
                call,
                format!("unit {unit} has no texture coordinates"),
            ));
        }
        let k = match coord {
            c::S => 0,
            c::T => 1,
            c::R => 2,
            c::Q => 3,
            _ => return Err(invalid_enum(call, "coord", coord)),
        };
        let mv_inv = self.matrices.modelview.top().inverse();
        let g = &mut self.lighting.texgen[unit][k];
        match pname {
            c::TEXTURE_GEN_MODE => {
                let e = p
                    .first()
                    .map(|&v| v as u32)
                    .ok_or_else(|| invalid_value(call, "no value"))?;
                let mode = match e {
                    c::OBJECT_LINEAR => TexGenMode::ObjectLinear,
                    c::EYE_LINEAR => TexGenMode::EyeLinear,
                    c::SPHERE_MAP if k < 2 => TexGenMode::SphereMap,
                    c::NORMAL_MAP if k < 3 => TexGenMode::NormalMap,
                    c::REFLECTION_MAP if k < 3 => TexGenMode::ReflectionMap,
                    _ => return Err(invalid_enum(call, "texgen mode", e)),
                };
                g.mode = mode;
            }
            c::OBJECT_PLANE => g.object_plane = vec4_arg(call, p, 4)?,
            // p_eye = p · M⁻¹ (a row vector times the inverse).
            c::EYE_PLANE => g.eye_plane = mv_inv.transpose() * vec4_arg(call, p, 4)?,
            _ => return Err(invalid_enum(call, "pname", pname)),
        }
        Ok(())
    }

    /// `glClipPlane`: the plane is stored in eye space, p · M⁻¹ with M the modelview at the
    /// call (GL 2.1 §2.12).
    pub fn clip_plane(&mut self, plane: u32, equation: &[f64]) {
        if let Err(e) = self.not_in_begin("glClipPlane") {
            return self.err.record(e);
        }
        let call = "glClipPlane";
        let Some(i) = plane
            .checked_sub(c::CLIP_PLANE0)
            .map(|i| i as usize)
            .filter(|&i| i < N_CLIP_PLANES)
        else {
            return self.err.record(invalid_enum(call, "plane", plane));
        };
        if equation.len() < 4 {
            return self.err.record(invalid_value(call, "needs 4 coefficients"));
        }
        if let Err(e) = self.not_in_begin(call) {
            return self.err.record(e);
        }
        let p = Vec4::new(
            equation[0] as f32,
            equation[1] as f32,
            equation[2] as f32,
            equation[3] as f32,
        );
        let inv = self.matrices.modelview.top().inverse();
        self.lighting.clip_planes[i] = inv.transpose() * p;
    }

    /// `glGetClipPlane`: the eye-space plane.
    pub fn get_clip_plane(&mut self, plane: u32) -> Option<[f64; 4]> {
        match plane
            .checked_sub(c::CLIP_PLANE0)
            .map(|i| i as usize)
            .filter(|&i| i < N_CLIP_PLANES)
        {
            Some(i) => Some(self.lighting.clip_planes[i].to_array().map(|v| v as f64)),
            None => {
                self.err
                    .record(invalid_enum("glGetClipPlane", "plane", plane));
                None
            }
        }
    }

    /// `glGetLightfv` (eye-space position and direction as stored).
    pub fn get_light_fv(&mut self, light: u32, pname: u32) -> Option<Vec<f32>> {
        let i = match light_index("glGetLightfv", light) {
            Ok(i) => i,
            Err(e) => {
                self.err.record(e);
                return None;
            }
        };
        let l = &self.lighting.lights[i];
        Some(match pname {
            c::AMBIENT => l.ambient.to_array().to_vec(),
            c::DIFFUSE => l.diffuse.to_array().to_vec(),
            c::SPECULAR => l.specular.to_array().to_vec(),
            c::POSITION => l.position.to_array().to_vec(),
            c::SPOT_DIRECTION => l.spot_direction.to_array().to_vec(),
            c::SPOT_EXPONENT => vec![l.spot_exponent],
            c::SPOT_CUTOFF => vec![l.spot_cutoff],
            c::CONSTANT_ATTENUATION => vec![l.attenuation[0]],
            c::LINEAR_ATTENUATION => vec![l.attenuation[1]],
            c::QUADRATIC_ATTENUATION => vec![l.attenuation[2]],
            _ => {
                self.err
                    .record(invalid_enum("glGetLightfv", "pname", pname));
                return None;
            }
        })
    }
}
