//! [`GlTarget`] for `vitrail_gl::Context` (feature `context`): each trait call is the GL entry
//! point of the same name. Programs are first linked by the front end with the user's file
//! names so diagnostics name `phong.vert:12:5`, not `shader 3`; the GL objects are then made
//! exactly as a C program makes them.

use vitrail_gl::{Context, consts as c};
use vitrail_glsl::{ErrorFormat, GlslType, Options, SamplerKind, SourceUnit, render_diagnostics};

use crate::target::{ElementSource, GlTarget, Pointer, ProgramInfo, ShaderError};
use crate::uniforms::UniformDecl;

impl GlTarget for Context {
    fn viewport(&mut self, x: i32, y: i32, width: i32, height: i32) {
        Context::viewport(self, x, y, width, height)
    }
    fn clear_color(&mut self, r: f32, g: f32, b: f32, a: f32) {
        Context::clear_color(self, r, g, b, a)
    }
    fn clear(&mut self, mask: u32) {
        Context::clear(self, mask)
    }
    fn enable(&mut self, cap: u32) {
        Context::enable(self, cap)
    }
    fn disable(&mut self, cap: u32) {
        Context::disable(self, cap)
    }
    fn cull_face(&mut self, mode: u32) {
        Context::cull_face(self, mode)
    }
    fn blend_func(&mut self, sfactor: u32, dfactor: u32) {
        Context::blend_func(self, sfactor, dfactor)
    }
    fn blend_equation(&mut self, mode: u32) {
        Context::blend_equation(self, mode)
    }
    fn depth_func(&mut self, func: u32) {
        Context::depth_func(self, func)
    }
    fn depth_mask(&mut self, flag: bool) {
        Context::depth_mask(self, flag)
    }
    fn shade_model(&mut self, mode: u32) {
        Context::shade_model(self, mode)
    }
    fn point_size(&mut self, size: f32) {
        Context::point_size(self, size)
    }
    fn line_width(&mut self, width: f32) {
        Context::line_width(self, width)
    }
    fn tex_env_i(&mut self, target: u32, pname: u32, param: i32) {
        Context::tex_env_i(self, target, pname, param)
    }
    fn tex_env_fv(&mut self, target: u32, pname: u32, params: &[f32]) {
        Context::tex_env_fv(self, target, pname, params)
    }
    fn matrix_mode(&mut self, mode: u32) {
        Context::matrix_mode(self, mode)
    }
    fn load_identity(&mut self) {
        Context::load_identity(self)
    }
    fn push_matrix(&mut self) {
        Context::push_matrix(self)
    }
    fn pop_matrix(&mut self) {
        Context::pop_matrix(self)
    }
    fn perspective(&mut self, fovy_deg: f64, aspect: f64, near: f64, far: f64) {
        Context::perspective(self, fovy_deg, aspect, near, far)
    }
    fn ortho(&mut self, l: f64, r: f64, b: f64, t: f64, n: f64, f: f64) {
        Context::ortho(self, l, r, b, t, n, f)
    }
    fn look_at(&mut self, eye: [f64; 3], center: [f64; 3], up: [f64; 3]) {
        Context::look_at(
            self, eye[0], eye[1], eye[2], center[0], center[1], center[2], up[0], up[1], up[2],
        )
    }
    fn translate_f(&mut self, x: f32, y: f32, z: f32) {
        Context::translate_f(self, x, y, z)
    }
    fn rotate_f(&mut self, angle_deg: f32, x: f32, y: f32, z: f32) {
        Context::rotate_f(self, angle_deg, x, y, z)
    }
    fn scale_f(&mut self, x: f32, y: f32, z: f32) {
        Context::scale_f(self, x, y, z)
    }
    fn light_fv(&mut self, light: u32, pname: u32, params: &[f32]) {
        Context::light_fv(self, light, pname, params)
    }
    fn light_model_fv(&mut self, pname: u32, params: &[f32]) {
        Context::light_model_fv(self, pname, params)
    }
    fn material_fv(&mut self, face: u32, pname: u32, params: &[f32]) {
        Context::material_fv(self, face, pname, params)
    }
    fn color_4f(&mut self, r: f32, g: f32, b: f32, a: f32) {
        Context::color_4f(self, r, g, b, a)
    }
    fn normal_3f(&mut self, x: f32, y: f32, z: f32) {
        Context::normal_3f(self, x, y, z)
    }
    fn multi_tex_coord_4f(&mut self, unit: u32, s: f32, t: f32, r: f32, q: f32) {
        Context::multi_tex_coord_4f(self, unit, s, t, r, q)
    }

    fn build_program(
        &mut self,
        vertex: Option<(&str, &str)>,
        fragment: Option<(&str, &str)>,
    ) -> Result<ProgramInfo, ShaderError> {
        let unit = |s: Option<(&str, &str)>| {
            s.map(|(name, text)| SourceUnit {
                name: name.into(),
                text: text.into(),
            })
        };
        let (vs, fs) = (unit(vertex), unit(fragment));
        let sources: Vec<SourceUnit> = vs.iter().chain(fs.iter()).cloned().collect();
        // The front end's own link, with file names, for diagnostics and the uniform table. A
        // missing stage is the fixed-function one, which the context generates; lacking it here,
        // only the given stage is compiled.
        // The front end's own compile/link, with file names, for diagnostics; a missing stage
        // is the fixed-function one, which the context generates at link.
        let opts = Options::default();
        let render = |d: &vitrail_glsl::Diagnostics| ShaderError {
            rendered: render_diagnostics(&d.items, &sources, ErrorFormat::Human),
        };
        let warnings = match (&vs, &fs) {
            (Some(v), Some(f)) => {
                vitrail_glsl::link_program(std::slice::from_ref(v), std::slice::from_ref(f), &opts)
                    .map_err(|d| render(&d))?
                    .warnings
            }
            (Some(v), None) => vitrail_glsl::compile_unit(vitrail_glsl::Stage::Vertex, v, &opts)
                .map_err(|d| render(&d))?,
            (None, Some(f)) => vitrail_glsl::compile_unit(vitrail_glsl::Stage::Fragment, f, &opts)
                .map_err(|d| render(&d))?,
            (None, None) => Vec::new(),
        };
        let warnings = if warnings.is_empty() {
            Vec::new()
        } else {
            vec![render_diagnostics(&warnings, &sources, ErrorFormat::Human)]
        };

        let program = self.create_program();
        for (src, ty) in [(&vs, c::VERTEX_SHADER), (&fs, c::FRAGMENT_SHADER)] {
            let Some(src) = src else { continue };
            let sh = self.create_shader(ty);
            self.shader_source(sh, &[src.text.as_str()], None);
            self.compile_shader(sh);
            if self.get_shader_iv(sh, c::COMPILE_STATUS) == 0 {
                return Err(ShaderError {
                    rendered: format!("{}: {}", src.name, self.get_shader_info_log(sh)),
                });
            }
            self.attach_shader(program, sh);
        }
        self.link_program(program);
        if self.get_program_iv(program, c::LINK_STATUS) == 0 {
            return Err(ShaderError {
                rendered: self.get_program_info_log(program),
            });
        }
        Ok(ProgramInfo {
            id: program,
            uniforms: active_uniforms(self, program),
            warnings,
        })
    }
    fn use_program(&mut self, program: u32) {
        Context::use_program(self, program)
    }
    fn get_uniform_location(&mut self, program: u32, name: &str) -> i32 {
        Context::get_uniform_location(self, program, name)
    }
    fn uniform_fv(&mut self, location: i32, components: u32, count: u32, values: &[f32]) {
        let n = count as i32;
        match components {
            1 => self.uniform_1fv(location, n, values),
            2 => self.uniform_2fv(location, n, values),
            3 => self.uniform_3fv(location, n, values),
            _ => self.uniform_4fv(location, n, values),
        }
    }
    fn uniform_iv(&mut self, location: i32, components: u32, count: u32, values: &[i32]) {
        let n = count as i32;
        match components {
            1 => self.uniform_1iv(location, n, values),
            2 => self.uniform_2iv(location, n, values),
            3 => self.uniform_3iv(location, n, values),
            _ => self.uniform_4iv(location, n, values),
        }
    }
    fn uniform_matrix_fv(
        &mut self,
        location: i32,
        columns: u32,
        rows: u32,
        count: u32,
        values: &[f32],
    ) {
        // GL 2.1 has square matrices only (GL 2.1 §2.15.3); GLSL 1.20's mat2x3 … are not set here.
        let n = count as i32;
        match (columns, rows) {
            (2, 2) => self.uniform_matrix_2fv(location, n, false, values),
            (3, 3) => self.uniform_matrix_3fv(location, n, false, values),
            _ => self.uniform_matrix_4fv(location, n, false, values),
        }
    }

    fn gen_buffer(&mut self) -> u32 {
        Context::gen_buffer(self)
    }
    fn bind_buffer(&mut self, target: u32, buffer: u32) {
        Context::bind_buffer(self, target, buffer)
    }
    fn buffer_data(&mut self, target: u32, bytes: &[u8], usage: u32) {
        Context::buffer_data(self, target, bytes.len() as isize, Some(bytes), usage)
    }
    fn enable_client_state(&mut self, array: u32) {
        Context::enable_client_state(self, array)
    }
    fn disable_client_state(&mut self, array: u32) {
        Context::disable_client_state(self, array)
    }
    fn client_active_texture(&mut self, unit: u32) {
        Context::client_active_texture(self, unit)
    }
    fn vertex_pointer(&mut self, size: i32, stride: i32, pointer: Pointer<'_>) {
        match pointer {
            Pointer::Offset(o) => Context::vertex_pointer(self, size, c::FLOAT, stride, o),
            Pointer::Client(d) => Context::vertex_pointer(self, size, c::FLOAT, stride, d),
        }
    }
    fn normal_pointer(&mut self, stride: i32, pointer: Pointer<'_>) {
        match pointer {
            Pointer::Offset(o) => Context::normal_pointer(self, c::FLOAT, stride, o),
            Pointer::Client(d) => Context::normal_pointer(self, c::FLOAT, stride, d),
        }
    }
    fn color_pointer(&mut self, size: i32, stride: i32, pointer: Pointer<'_>) {
        match pointer {
            Pointer::Offset(o) => Context::color_pointer(self, size, c::FLOAT, stride, o),
            Pointer::Client(d) => Context::color_pointer(self, size, c::FLOAT, stride, d),
        }
    }
    fn tex_coord_pointer(&mut self, size: i32, stride: i32, pointer: Pointer<'_>) {
        match pointer {
            Pointer::Offset(o) => Context::tex_coord_pointer(self, size, c::FLOAT, stride, o),
            Pointer::Client(d) => Context::tex_coord_pointer(self, size, c::FLOAT, stride, d),
        }
    }
    fn draw_arrays(&mut self, mode: u32, first: i32, count: i32) {
        Context::draw_arrays(self, mode, first, count)
    }
    fn draw_elements(&mut self, mode: u32, count: i32, indices: ElementSource<'_>) {
        match indices {
            ElementSource::Offset(o) => {
                Context::draw_elements(self, mode, count, c::UNSIGNED_INT, o)
            }
            ElementSource::Client(i) => {
                Context::draw_elements(self, mode, count, c::UNSIGNED_INT, i)
            }
        }
    }

    fn gen_texture(&mut self) -> u32 {
        Context::gen_texture(self)
    }
    fn active_texture(&mut self, unit: u32) {
        Context::active_texture(self, unit)
    }
    fn bind_texture(&mut self, target: u32, texture: u32) {
        Context::bind_texture(self, target, texture)
    }
    fn tex_image_2d_rgba8(&mut self, target: u32, width: i32, height: i32, rgba: &[u8]) {
        Context::tex_image_2d(
            self,
            target,
            0,
            c::RGBA as i32,
            width,
            height,
            0,
            c::RGBA,
            c::UNSIGNED_BYTE,
            Some(rgba),
        )
    }
    fn tex_parameter_i(&mut self, target: u32, pname: u32, value: i32) {
        Context::tex_parameter_i(self, target, pname, value)
    }
    fn generate_mipmap(&mut self, target: u32) {
        Context::generate_mipmap(self, target)
    }
}

/// The program's active uniforms as glGetActiveUniform lists them (GL 2.1 §2.15.3).
fn active_uniforms(ctx: &mut Context, program: u32) -> Vec<UniformDecl> {
    let n = ctx.get_program_iv(program, c::ACTIVE_UNIFORMS).max(0) as u32;
    let mut out = Vec::new();
    for i in 0..n {
        let Some((size, ty, name)) = ctx.get_active_uniform(program, i) else {
            continue;
        };
        let Some(ty) = glsl_type(ty) else { continue };
        let (name, array_len) = match name.strip_suffix("[0]") {
            Some(base) => (base.to_owned(), Some(size.max(1) as u32)),
            None => (name, None),
        };
        if !name.starts_with("gl_") {
            out.push(UniformDecl {
                name,
                ty,
                array_len,
                declared_at: None,
            });
        }
    }
    out
}

fn glsl_type(e: u32) -> Option<GlslType> {
    let mat = |columns, rows| GlslType::Mat { columns, rows };
    Some(match e {
        c::FLOAT => GlslType::Float,
        c::FLOAT_VEC2 => GlslType::Vec2,
        c::FLOAT_VEC3 => GlslType::Vec3,
        c::FLOAT_VEC4 => GlslType::Vec4,
        c::INT => GlslType::Int,
        c::INT_VEC2 => GlslType::IVec2,
        c::INT_VEC3 => GlslType::IVec3,
        c::INT_VEC4 => GlslType::IVec4,
        c::BOOL => GlslType::Bool,
        c::BOOL_VEC2 => GlslType::BVec2,
        c::BOOL_VEC3 => GlslType::BVec3,
        c::BOOL_VEC4 => GlslType::BVec4,
        c::FLOAT_MAT2 => mat(2, 2),
        c::FLOAT_MAT3 => mat(3, 3),
        c::FLOAT_MAT4 => mat(4, 4),
        c::FLOAT_MAT2X3 => mat(2, 3),
        c::FLOAT_MAT2X4 => mat(2, 4),
        c::FLOAT_MAT3X2 => mat(3, 2),
        c::FLOAT_MAT3X4 => mat(3, 4),
        c::FLOAT_MAT4X2 => mat(4, 2),
        c::FLOAT_MAT4X3 => mat(4, 3),
        c::SAMPLER_1D => GlslType::Sampler(SamplerKind::D1),
        c::SAMPLER_2D => GlslType::Sampler(SamplerKind::D2),
        c::SAMPLER_3D => GlslType::Sampler(SamplerKind::D3),
        c::SAMPLER_CUBE => GlslType::Sampler(SamplerKind::Cube),
        c::SAMPLER_1D_SHADOW => GlslType::Sampler(SamplerKind::Shadow1D),
        c::SAMPLER_2D_SHADOW => GlslType::Sampler(SamplerKind::Shadow2D),
        _ => return None,
    })
}
