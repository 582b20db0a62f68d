//! The GL 2.1 entry points the scene loader calls, as a trait: the loader issues exactly the call
//! sequence a course C program would, and tests record that sequence. `vitrail_gl::Context`
//! implements it (through the CLI's adapter); names and arguments follow the GL/GLU functions.

use crate::uniforms::UniformDecl;

/// GL enumerants used by the loader (values of the Khronos `gl.h`).
#[allow(missing_docs)]
pub mod glenum {
    pub const POINTS: u32 = 0x0000;
    pub const LINES: u32 = 0x0001;
    pub const LINE_LOOP: u32 = 0x0002;
    pub const LINE_STRIP: u32 = 0x0003;
    pub const TRIANGLES: u32 = 0x0004;
    pub const TRIANGLE_STRIP: u32 = 0x0005;
    pub const TRIANGLE_FAN: u32 = 0x0006;
    pub const QUADS: u32 = 0x0007;
    pub const QUAD_STRIP: u32 = 0x0008;
    pub const POLYGON: u32 = 0x0009;
    pub const BLEND: u32 = 0x0BE2;
    pub const ZERO: u32 = 0;
    pub const ONE: u32 = 1;
    pub const SRC_COLOR: u32 = 0x0300;
    pub const ONE_MINUS_SRC_COLOR: u32 = 0x0301;
    pub const SRC_ALPHA: u32 = 0x0302;
    pub const ONE_MINUS_SRC_ALPHA: u32 = 0x0303;
    pub const DST_ALPHA: u32 = 0x0304;
    pub const ONE_MINUS_DST_ALPHA: u32 = 0x0305;
    pub const DST_COLOR: u32 = 0x0306;
    pub const ONE_MINUS_DST_COLOR: u32 = 0x0307;
    pub const SRC_ALPHA_SATURATE: u32 = 0x0308;
    pub const FUNC_ADD: u32 = 0x8006;
    pub const MIN: u32 = 0x8007;
    pub const MAX: u32 = 0x8008;
    pub const FUNC_SUBTRACT: u32 = 0x800A;
    pub const FUNC_REVERSE_SUBTRACT: u32 = 0x800B;
    pub const NEVER: u32 = 0x0200;
    pub const LESS: u32 = 0x0201;
    pub const EQUAL: u32 = 0x0202;
    pub const LEQUAL: u32 = 0x0203;
    pub const GREATER: u32 = 0x0204;
    pub const NOTEQUAL: u32 = 0x0205;
    pub const GEQUAL: u32 = 0x0206;
    pub const ALWAYS: u32 = 0x0207;
    pub const FLAT: u32 = 0x1D00;
    pub const SMOOTH: u32 = 0x1D01;
    pub const TEXTURE_ENV: u32 = 0x2300;
    pub const TEXTURE_ENV_MODE: u32 = 0x2200;
    pub const TEXTURE_ENV_COLOR: u32 = 0x2201;
    pub const MODULATE: u32 = 0x2100;
    pub const DECAL: u32 = 0x2101;
    pub const REPLACE: u32 = 0x1E01;
    pub const ADD: u32 = 0x0104;
    pub const UNSIGNED_INT: u32 = 0x1405;
    pub const FLOAT: u32 = 0x1406;
    pub const UNSIGNED_BYTE: u32 = 0x1401;
    pub const RGBA: u32 = 0x1908;
    pub const ARRAY_BUFFER: u32 = 0x8892;
    pub const ELEMENT_ARRAY_BUFFER: u32 = 0x8893;
    pub const STATIC_DRAW: u32 = 0x88E4;
    pub const VERTEX_ARRAY: u32 = 0x8074;
    pub const NORMAL_ARRAY: u32 = 0x8075;
    pub const COLOR_ARRAY: u32 = 0x8076;
    pub const TEXTURE_COORD_ARRAY: u32 = 0x8078;
    pub const COLOR_BUFFER_BIT: u32 = 0x4000;
    pub const DEPTH_BUFFER_BIT: u32 = 0x0100;
    pub const DEPTH_TEST: u32 = 0x0B71;
    pub const CULL_FACE: u32 = 0x0B44;
    pub const LIGHTING: u32 = 0x0B50;
    pub const LIGHT0: u32 = 0x4000;
    pub const FRONT: u32 = 0x0404;
    pub const BACK: u32 = 0x0405;
    pub const FRONT_AND_BACK: u32 = 0x0408;
    pub const MODELVIEW: u32 = 0x1700;
    pub const PROJECTION: u32 = 0x1701;
    pub const AMBIENT: u32 = 0x1200;
    pub const DIFFUSE: u32 = 0x1201;
    pub const SPECULAR: u32 = 0x1202;
    pub const POSITION: u32 = 0x1203;
    pub const SPOT_DIRECTION: u32 = 0x1204;
    pub const SPOT_EXPONENT: u32 = 0x1205;
    pub const SPOT_CUTOFF: u32 = 0x1206;
    pub const CONSTANT_ATTENUATION: u32 = 0x1207;
    pub const LINEAR_ATTENUATION: u32 = 0x1208;
    pub const QUADRATIC_ATTENUATION: u32 = 0x1209;
    pub const EMISSION: u32 = 0x1600;
    pub const SHININESS: u32 = 0x1601;
    pub const LIGHT_MODEL_LOCAL_VIEWER: u32 = 0x0B51;
    pub const LIGHT_MODEL_TWO_SIDE: u32 = 0x0B52;
    pub const LIGHT_MODEL_AMBIENT: u32 = 0x0B53;
    pub const TEXTURE_2D: u32 = 0x0DE1;
    pub const TEXTURE0: u32 = 0x84C0;
    pub const TEXTURE_MAG_FILTER: u32 = 0x2800;
    pub const TEXTURE_MIN_FILTER: u32 = 0x2801;
    pub const TEXTURE_WRAP_S: u32 = 0x2802;
    pub const TEXTURE_WRAP_T: u32 = 0x2803;
    pub const NEAREST: u32 = 0x2600;
    pub const LINEAR: u32 = 0x2601;
    pub const NEAREST_MIPMAP_NEAREST: u32 = 0x2700;
    pub const LINEAR_MIPMAP_NEAREST: u32 = 0x2701;
    pub const NEAREST_MIPMAP_LINEAR: u32 = 0x2702;
    pub const LINEAR_MIPMAP_LINEAR: u32 = 0x2703;
    pub const CLAMP: u32 = 0x2900;
    pub const REPEAT: u32 = 0x2901;
    pub const CLAMP_TO_EDGE: u32 = 0x812F;
    pub const MIRRORED_REPEAT: u32 = 0x8370;
    pub const CCW: u32 = 0x0901;
}

/// A linked program as the loader sees it.
#[derive(Clone, Debug)]
pub struct ProgramInfo {
    /// The GL program name, for glUseProgram.
    pub id: u32,
    /// Active uniforms with their declared types.
    pub uniforms: Vec<UniformDecl>,
    /// Warnings of compile and link, already rendered (`unit:line:col: warning: …`).
    pub warnings: Vec<String>,
}

/// A vertex or fragment shader that failed to compile, or a program that failed to link: the
/// rendered diagnostics (exit code 1 in the CLI).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ShaderError {
    pub rendered: String,
}

/// Where an array pointer reads: an offset into the bound GL_ARRAY_BUFFER, or client memory
/// (copied by the implementation before the draw returns).
#[derive(Clone, Copy, Debug)]
pub enum Pointer<'a> {
    Offset(usize),
    Client(&'a [f32]),
}

/// The GL (and GLU) calls the loader issues.
pub trait GlTarget {
    fn viewport(&mut self, x: i32, y: i32, width: i32, height: i32);
    fn clear_color(&mut self, r: f32, g: f32, b: f32, a: f32);
    fn clear(&mut self, mask: u32);
    fn enable(&mut self, cap: u32);
    fn disable(&mut self, cap: u32);
    fn cull_face(&mut self, mode: u32);
    fn blend_func(&mut self, sfactor: u32, dfactor: u32);
    fn blend_equation(&mut self, mode: u32);
    fn depth_func(&mut self, func: u32);
    fn depth_mask(&mut self, flag: bool);
    fn shade_model(&mut self, mode: u32);
    fn point_size(&mut self, size: f32);
    fn line_width(&mut self, width: f32);
    /// glTexEnvi(target, pname, param) on the active texture unit.
    fn tex_env_i(&mut self, target: u32, pname: u32, param: i32);
    /// glTexEnvfv(target, pname, params) on the active texture unit.
    fn tex_env_fv(&mut self, target: u32, pname: u32, params: &[f32]);
    fn matrix_mode(&mut self, mode: u32);
    fn load_identity(&mut self);
    fn push_matrix(&mut self);
    fn pop_matrix(&mut self);
    /// gluPerspective.
    fn perspective(&mut self, fovy_deg: f64, aspect: f64, near: f64, far: f64);
    fn ortho(&mut self, l: f64, r: f64, b: f64, t: f64, n: f64, f: f64);
    /// gluLookAt.
    fn look_at(&mut self, eye: [f64; 3], center: [f64; 3], up: [f64; 3]);
    fn translate_f(&mut self, x: f32, y: f32, z: f32);
    fn rotate_f(&mut self, angle_deg: f32, x: f32, y: f32, z: f32);
    fn scale_f(&mut self, x: f32, y: f32, z: f32);
    fn light_fv(&mut self, light: u32, pname: u32, params: &[f32]);
    fn light_model_fv(&mut self, pname: u32, params: &[f32]);
    fn material_fv(&mut self, face: u32, pname: u32, params: &[f32]);
    fn color_4f(&mut self, r: f32, g: f32, b: f32, a: f32);
    fn normal_3f(&mut self, x: f32, y: f32, z: f32);
    fn multi_tex_coord_4f(&mut self, unit: u32, s: f32, t: f32, r: f32, q: f32);

    /// Compiles both stages and links them (glCreateShader … glLinkProgram); `Err` carries the
    /// rendered diagnostics. `None` sources mean the fixed-function pipeline for that stage.
    fn build_program(
        &mut self,
        vertex: Option<(&str, &str)>,
        fragment: Option<(&str, &str)>,
    ) -> Result<ProgramInfo, ShaderError>;
    fn use_program(&mut self, program: u32);
    fn get_uniform_location(&mut self, program: u32, name: &str) -> i32;
    fn uniform_fv(&mut self, location: i32, components: u32, count: u32, values: &[f32]);
    fn uniform_iv(&mut self, location: i32, components: u32, count: u32, values: &[i32]);
    fn uniform_matrix_fv(
        &mut self,
        location: i32,
        columns: u32,
        rows: u32,
        count: u32,
        values: &[f32],
    );

    fn gen_buffer(&mut self) -> u32;
    fn bind_buffer(&mut self, target: u32, buffer: u32);
    fn buffer_data(&mut self, target: u32, bytes: &[u8], usage: u32);
    fn enable_client_state(&mut self, array: u32);
    fn disable_client_state(&mut self, array: u32);
    fn client_active_texture(&mut self, unit: u32);
    fn vertex_pointer(&mut self, size: i32, stride: i32, pointer: Pointer<'_>);
    fn normal_pointer(&mut self, stride: i32, pointer: Pointer<'_>);
    fn color_pointer(&mut self, size: i32, stride: i32, pointer: Pointer<'_>);
    fn tex_coord_pointer(&mut self, size: i32, stride: i32, pointer: Pointer<'_>);
    fn draw_arrays(&mut self, mode: u32, first: i32, count: i32);
    /// glDrawElements with GL_UNSIGNED_INT indices: from the bound element buffer at `offset`
    /// bytes, or from client memory.
    fn draw_elements(&mut self, mode: u32, count: i32, indices: ElementSource<'_>);

    fn gen_texture(&mut self) -> u32;
    fn active_texture(&mut self, unit: u32);
    fn bind_texture(&mut self, target: u32, texture: u32);
    /// glTexImage2D(target, 0, GL_RGBA, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba).
    fn tex_image_2d_rgba8(&mut self, target: u32, width: i32, height: i32, rgba: &[u8]);
    fn tex_parameter_i(&mut self, target: u32, pname: u32, value: i32);
    fn generate_mipmap(&mut self, target: u32);
}

/// Where glDrawElements reads its indices.
#[derive(Clone, Copy, Debug)]
pub enum ElementSource<'a> {
    Offset(usize),
    Client(&'a [u32]),
}
