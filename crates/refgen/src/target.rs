//! [`GlTarget`] for a real GL compatibility context: each loader call is the GL entry point of
//! the same name; gluPerspective / gluLookAt are the GLU 1.3 matrices given to glMultMatrixd.

use std::ffi::c_void;

use vitrail_glsl::{GlslType, SamplerKind};
use vitrail_scene::UniformDecl;
use vitrail_scene::target::{ElementSource, GlTarget, Pointer, ProgramInfo, ShaderError};

use crate::glfns::{Gl, enums as e};

/// A current GL context driven by the scene loader.
pub struct MesaGl {
    pub gl: Gl,
}

fn ptr(p: Pointer<'_>) -> *const c_void {
    match p {
        Pointer::Offset(o) => o as *const c_void,
        Pointer::Client(d) => d.as_ptr().cast(),
    }
}

/// gluPerspective (GLU 1.3 §4.2), column-major.
fn perspective_matrix(fovy_deg: f64, aspect: f64, n: f64, f: f64) -> [f64; 16] {
    let c = 1.0 / (fovy_deg.to_radians() / 2.0).tan();
    let mut m = [0.0; 16];
    m[0] = c / aspect;
    m[5] = c;
    m[10] = (f + n) / (n - f);
    m[11] = -1.0;
    m[14] = 2.0 * f * n / (n - f);
    m
}

/// gluLookAt (GLU 1.3 §4.2): rows s, u, −f, then the translation by −eye, column-major.
fn look_at_matrix(eye: [f64; 3], center: [f64; 3], up: [f64; 3]) -> [f64; 16] {
    let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let norm = |a: [f64; 3]| {
        let l = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
        if l == 0.0 { a } else { a.map(|x| x / l) }
    };
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let f = norm(sub(center, eye));
    let s = norm(cross(f, up));
    let u = cross(s, f);
    [
        s[0],
        u[0],
        -f[0],
        0.0,
        s[1],
        u[1],
        -f[1],
        0.0,
        s[2],
        u[2],
        -f[2],
        0.0,
        -dot(s, eye),
        -dot(u, eye),
        dot(f, eye),
        1.0,
    ]
}

impl MesaGl {
    fn info_log(&self, object: u32, shader: bool) -> String {
        let mut len = 0;
        let mut buf;
        // SAFETY: `object` is a shader (resp. program) name of the current context; the buffer
        // holds `len` bytes as GL was told.
        unsafe {
            if shader {
                (self.gl.GetShaderiv)(object, e::INFO_LOG_LENGTH, &mut len);
            } else {
                (self.gl.GetProgramiv)(object, e::INFO_LOG_LENGTH, &mut len);
            }
            buf = vec![0u8; len.max(1) as usize];
            let mut written = 0;
            if shader {
                (self.gl.GetShaderInfoLog)(
                    object,
                    buf.len() as i32,
                    &mut written,
                    buf.as_mut_ptr(),
                );
            } else {
                (self.gl.GetProgramInfoLog)(
                    object,
                    buf.len() as i32,
                    &mut written,
                    buf.as_mut_ptr(),
                );
            }
            buf.truncate(written.max(0) as usize);
        }
        String::from_utf8_lossy(&buf).into_owned()
    }

    /// glGetActiveUniform over the program (GL 2.1 §2.15.3), `gl_*` state left out.
    fn active_uniforms(&self, program: u32) -> Vec<UniformDecl> {
        let mut n = 0;
        // SAFETY: `program` is linked in the current context.
        unsafe { (self.gl.GetProgramiv)(program, e::ACTIVE_UNIFORMS, &mut n) };
        let mut out = Vec::new();
        for i in 0..n.max(0) as u32 {
            let mut buf = [0u8; 256];
            let (mut len, mut size, mut ty) = (0, 0, 0);
            // SAFETY: `i` < ACTIVE_UNIFORMS; the buffer is 256 bytes as passed.
            unsafe {
                (self.gl.GetActiveUniform)(
                    program,
                    i,
                    buf.len() as i32,
                    &mut len,
                    &mut size,
                    &mut ty,
                    buf.as_mut_ptr(),
                )
            };
            let name = String::from_utf8_lossy(&buf[..len.max(0) as usize]).into_owned();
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
}

/// GL 2.1 table 2.9 (glGetActiveUniform types) → the front end's type.
fn glsl_type(t: u32) -> Option<GlslType> {
    let mat = |columns, rows| GlslType::Mat { columns, rows };
    Some(match t {
        0x1406 => GlslType::Float,
        0x8B50 => GlslType::Vec2,
        0x8B51 => GlslType::Vec3,
        0x8B52 => GlslType::Vec4,
        0x1404 => GlslType::Int,
        0x8B53 => GlslType::IVec2,
        0x8B54 => GlslType::IVec3,
        0x8B55 => GlslType::IVec4,
        0x8B56 => GlslType::Bool,
        0x8B57 => GlslType::BVec2,
        0x8B58 => GlslType::BVec3,
        0x8B59 => GlslType::BVec4,
        0x8B5A => mat(2, 2),
        0x8B5B => mat(3, 3),
        0x8B5C => mat(4, 4),
        0x8B5D => GlslType::Sampler(SamplerKind::D1),
        0x8B5E => GlslType::Sampler(SamplerKind::D2),
        0x8B5F => GlslType::Sampler(SamplerKind::D3),
        0x8B60 => GlslType::Sampler(SamplerKind::Cube),
        0x8B61 => GlslType::Sampler(SamplerKind::Shadow1D),
        0x8B62 => GlslType::Sampler(SamplerKind::Shadow2D),
        _ => return None,
    })
}

// SAFETY (for every block below): the context these pointers were loaded from is current on this
// thread for the whole life of `MesaGl` (see `crate::mesa`), and each call passes GL arguments
// of the types its prototype names; slices passed as pointers outlive the call (client arrays:
// the loader keeps them alive until its draw call returns, GL 2.1 §2.8).
impl GlTarget for MesaGl {
    fn viewport(&mut self, x: i32, y: i32, width: i32, height: i32) {
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.Viewport)(x, y, width, height) }
    }
    fn clear_color(&mut self, r: f32, g: f32, b: f32, a: f32) {
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.ClearColor)(r, g, b, a) }
    }
    fn clear(&mut self, mask: u32) {
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.Clear)(mask) }
    }
    fn enable(&mut self, cap: u32) {
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.Enable)(cap) }
    }
    fn disable(&mut self, cap: u32) {
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.Disable)(cap) }
    }
    fn cull_face(&mut self, mode: u32) {
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.CullFace)(mode) }
    }
    fn blend_func(&mut self, sfactor: u32, dfactor: u32) {
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.BlendFunc)(sfactor, dfactor) }
    }
    fn blend_equation(&mut self, mode: u32) {
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.BlendEquation)(mode) }
    }
    fn depth_func(&mut self, func: u32) {
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.DepthFunc)(func) }
    }
    fn depth_mask(&mut self, flag: bool) {
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.DepthMask)(flag as u8) }
    }
    fn shade_model(&mut self, mode: u32) {
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.ShadeModel)(mode) }
    }
    fn point_size(&mut self, size: f32) {
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.PointSize)(size) }
    }
    fn line_width(&mut self, width: f32) {
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.LineWidth)(width) }
    }
    fn tex_env_i(&mut self, target: u32, pname: u32, param: i32) {
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.TexEnvi)(target, pname, param) }
    }
    fn tex_env_fv(&mut self, target: u32, pname: u32, params: &[f32]) {
        // glTexEnvfv reads 4 floats for GL_TEXTURE_ENV_COLOR, 1 otherwise: pad to 4.
        let mut p = [0.0f32; 4];
        for (d, s) in p.iter_mut().zip(params) {
            *d = *s;
        }
        // SAFETY: see the impl's comment; `p` holds 4 floats.
        unsafe { (self.gl.TexEnvfv)(target, pname, p.as_ptr()) }
    }
    fn matrix_mode(&mut self, mode: u32) {
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.MatrixMode)(mode) }
    }
    fn load_identity(&mut self) {
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.LoadIdentity)() }
    }
    fn push_matrix(&mut self) {
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.PushMatrix)() }
    }
    fn pop_matrix(&mut self) {
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.PopMatrix)() }
    }
    fn perspective(&mut self, fovy_deg: f64, aspect: f64, near: f64, far: f64) {
        let m = perspective_matrix(fovy_deg, aspect, near, far);
        // SAFETY: see the impl's comment; `m` holds 16 doubles.
        unsafe { (self.gl.MultMatrixd)(m.as_ptr()) }
    }
    fn ortho(&mut self, l: f64, r: f64, b: f64, t: f64, n: f64, f: f64) {
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.Ortho)(l, r, b, t, n, f) }
    }
    fn look_at(&mut self, eye: [f64; 3], center: [f64; 3], up: [f64; 3]) {
        let m = look_at_matrix(eye, center, up);
        // SAFETY: see the impl's comment; `m` holds 16 doubles.
        unsafe { (self.gl.MultMatrixd)(m.as_ptr()) }
    }
    fn translate_f(&mut self, x: f32, y: f32, z: f32) {
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.Translatef)(x, y, z) }
    }
    fn rotate_f(&mut self, angle_deg: f32, x: f32, y: f32, z: f32) {
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.Rotatef)(angle_deg, x, y, z) }
    }
    fn scale_f(&mut self, x: f32, y: f32, z: f32) {
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.Scalef)(x, y, z) }
    }
    fn light_fv(&mut self, light: u32, pname: u32, params: &[f32]) {
        let mut v = [0.0f32; 4];
        v[..params.len().min(4)].copy_from_slice(&params[..params.len().min(4)]);
        // SAFETY: see the impl's comment; GL reads at most 4 floats.
        unsafe { (self.gl.Lightfv)(light, pname, v.as_ptr()) }
    }
    fn light_model_fv(&mut self, pname: u32, params: &[f32]) {
        let mut v = [0.0f32; 4];
        v[..params.len().min(4)].copy_from_slice(&params[..params.len().min(4)]);
        // SAFETY: see the impl's comment; GL reads at most 4 floats.
        unsafe { (self.gl.LightModelfv)(pname, v.as_ptr()) }
    }
    fn material_fv(&mut self, face: u32, pname: u32, params: &[f32]) {
        let mut v = [0.0f32; 4];
        v[..params.len().min(4)].copy_from_slice(&params[..params.len().min(4)]);
        // SAFETY: see the impl's comment; GL reads at most 4 floats.
        unsafe { (self.gl.Materialfv)(face, pname, v.as_ptr()) }
    }
    fn color_4f(&mut self, r: f32, g: f32, b: f32, a: f32) {
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.Color4f)(r, g, b, a) }
    }
    fn normal_3f(&mut self, x: f32, y: f32, z: f32) {
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.Normal3f)(x, y, z) }
    }
    fn multi_tex_coord_4f(&mut self, unit: u32, s: f32, t: f32, r: f32, q: f32) {
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.MultiTexCoord4f)(unit, s, t, r, q) }
    }

    fn build_program(
        &mut self,
        vertex: Option<(&str, &str)>,
        fragment: Option<(&str, &str)>,
    ) -> Result<ProgramInfo, ShaderError> {
        // SAFETY: see the impl's comment; each source pointer/length pair describes `text`.
        unsafe {
            let program = (self.gl.CreateProgram)();
            for (src, ty) in [(vertex, e::VERTEX_SHADER), (fragment, e::FRAGMENT_SHADER)] {
                let Some((name, text)) = src else { continue };
                let sh = (self.gl.CreateShader)(ty);
                let ptrs = [text.as_ptr()];
                let lens = [text.len() as i32];
                (self.gl.ShaderSource)(sh, 1, ptrs.as_ptr(), lens.as_ptr());
                (self.gl.CompileShader)(sh);
                let mut ok = 0;
                (self.gl.GetShaderiv)(sh, e::COMPILE_STATUS, &mut ok);
                if ok == 0 {
                    return Err(ShaderError {
                        rendered: format!("{name}: Mesa: {}", self.info_log(sh, true)),
                    });
                }
                (self.gl.AttachShader)(program, sh);
            }
            (self.gl.LinkProgram)(program);
            let mut ok = 0;
            (self.gl.GetProgramiv)(program, e::LINK_STATUS, &mut ok);
            if ok == 0 {
                return Err(ShaderError {
                    rendered: format!("link: Mesa: {}", self.info_log(program, false)),
                });
            }
            Ok(ProgramInfo {
                id: program,
                uniforms: self.active_uniforms(program),
                warnings: Vec::new(),
            })
        }
    }
    fn use_program(&mut self, program: u32) {
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.UseProgram)(program) }
    }
    fn get_uniform_location(&mut self, program: u32, name: &str) -> i32 {
        let Ok(c) = std::ffi::CString::new(name) else {
            return -1;
        };
        // SAFETY: see the impl's comment; `c` is NUL-terminated.
        unsafe { (self.gl.GetUniformLocation)(program, c.as_ptr().cast()) }
    }
    fn uniform_fv(&mut self, location: i32, components: u32, count: u32, values: &[f32]) {
        if values.len() < (components * count) as usize {
            return;
        }
        let (l, n, p) = (location, count as i32, values.as_ptr());
        // SAFETY: see the impl's comment; `values` holds components × count floats.
        unsafe {
            match components {
                1 => (self.gl.Uniform1fv)(l, n, p),
                2 => (self.gl.Uniform2fv)(l, n, p),
                3 => (self.gl.Uniform3fv)(l, n, p),
                _ => (self.gl.Uniform4fv)(l, n, p),
            }
        }
    }
    fn uniform_iv(&mut self, location: i32, components: u32, count: u32, values: &[i32]) {
        if values.len() < (components * count) as usize {
            return;
        }
        let (l, n, p) = (location, count as i32, values.as_ptr());
        // SAFETY: see the impl's comment; `values` holds components × count ints.
        unsafe {
            match components {
                1 => (self.gl.Uniform1iv)(l, n, p),
                2 => (self.gl.Uniform2iv)(l, n, p),
                3 => (self.gl.Uniform3iv)(l, n, p),
                _ => (self.gl.Uniform4iv)(l, n, p),
            }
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
        if values.len() < (columns * rows * count) as usize {
            return;
        }
        let (l, n, p) = (location, count as i32, values.as_ptr());
        // SAFETY: see the impl's comment; `values` holds columns × rows × count floats.
        unsafe {
            match (columns, rows) {
                (2, 2) => (self.gl.UniformMatrix2fv)(l, n, 0, p),
                (3, 3) => (self.gl.UniformMatrix3fv)(l, n, 0, p),
                _ => (self.gl.UniformMatrix4fv)(l, n, 0, p),
            }
        }
    }

    fn gen_buffer(&mut self) -> u32 {
        let mut b = 0;
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.GenBuffers)(1, &mut b) };
        b
    }
    fn bind_buffer(&mut self, target: u32, buffer: u32) {
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.BindBuffer)(target, buffer) }
    }
    fn buffer_data(&mut self, target: u32, bytes: &[u8], usage: u32) {
        // SAFETY: see the impl's comment; GL copies `bytes` before returning.
        unsafe { (self.gl.BufferData)(target, bytes.len() as isize, bytes.as_ptr().cast(), usage) }
    }
    fn enable_client_state(&mut self, array: u32) {
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.EnableClientState)(array) }
    }
    fn disable_client_state(&mut self, array: u32) {
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.DisableClientState)(array) }
    }
    fn client_active_texture(&mut self, unit: u32) {
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.ClientActiveTexture)(unit) }
    }
    fn vertex_pointer(&mut self, size: i32, stride: i32, pointer: Pointer<'_>) {
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.VertexPointer)(size, e::FLOAT, stride, ptr(pointer)) }
    }
    fn normal_pointer(&mut self, stride: i32, pointer: Pointer<'_>) {
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.NormalPointer)(e::FLOAT, stride, ptr(pointer)) }
    }
    fn color_pointer(&mut self, size: i32, stride: i32, pointer: Pointer<'_>) {
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.ColorPointer)(size, e::FLOAT, stride, ptr(pointer)) }
    }
    fn tex_coord_pointer(&mut self, size: i32, stride: i32, pointer: Pointer<'_>) {
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.TexCoordPointer)(size, e::FLOAT, stride, ptr(pointer)) }
    }
    fn draw_arrays(&mut self, mode: u32, first: i32, count: i32) {
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.DrawArrays)(mode, first, count) }
    }
    fn draw_elements(&mut self, mode: u32, count: i32, indices: ElementSource<'_>) {
        let p = match indices {
            ElementSource::Offset(o) => o as *const c_void,
            ElementSource::Client(i) => i.as_ptr().cast(),
        };
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.DrawElements)(mode, count, e::UNSIGNED_INT, p) }
    }

    fn gen_texture(&mut self) -> u32 {
        let mut t = 0;
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.GenTextures)(1, &mut t) };
        t
    }
    fn active_texture(&mut self, unit: u32) {
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.ActiveTexture)(unit) }
    }
    fn bind_texture(&mut self, target: u32, texture: u32) {
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.BindTexture)(target, texture) }
    }
    fn tex_image_2d_rgba8(&mut self, target: u32, width: i32, height: i32, rgba: &[u8]) {
        if rgba.len() < (width.max(0) as usize) * (height.max(0) as usize) * 4 {
            return;
        }
        // SAFETY: see the impl's comment; `rgba` holds width × height × 4 bytes, rows of
        // 4-byte-aligned length (UNPACK_ALIGNMENT 4 is met by RGBA8).
        unsafe {
            (self.gl.TexImage2D)(
                target,
                0,
                e::RGBA as i32,
                width,
                height,
                0,
                e::RGBA,
                e::UNSIGNED_BYTE,
                rgba.as_ptr().cast(),
            )
        }
    }
    fn tex_parameter_i(&mut self, target: u32, pname: u32, value: i32) {
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.TexParameteri)(target, pname, value) }
    }
    fn generate_mipmap(&mut self, target: u32) {
        // SAFETY: see the impl's comment.
        unsafe { (self.gl.GenerateMipmap)(target) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn perspective_matches_glu_by_hand() {
        // fovy 90° → cot(45°) = 1; aspect 2; n = 1, f = 3.
        let m = perspective_matrix(90.0, 2.0, 1.0, 3.0);
        let want = [
            0.5, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, -2.0, -1.0, 0.0, 0.0, -3.0, 0.0,
        ];
        for (a, b) in m.iter().zip(want) {
            assert!((a - b).abs() < 1e-12, "{m:?}");
        }
    }

    #[test]
    fn look_at_from_plus_z_is_a_translation() {
        let m = look_at_matrix([0.0, 0.0, 3.0], [0.0; 3], [0.0, 1.0, 0.0]);
        let want = [
            1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, -3.0, 1.0,
        ];
        assert_eq!(m, want);
    }
}
