//! Matrix stacks (GL 2.1 §2.11.2) and the GLU 1.3 helpers `perspective` / `look_at`.

use glam::{Mat4, Vec3, Vec4};

use crate::consts as c;
use crate::error::{GlError, GlResult, fail, invalid_enum, invalid_op, invalid_value};
use crate::{Context, N_TEX_COORDS};

/// Stack depth of every stack (GL 2.1 minimums: 32 modelview, 2 projection, 2 texture).
pub const MAX_STACK_DEPTH: usize = 32;

/// Which stack matrix calls apply to (`MATRIX_MODE`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum MatrixMode {
    ModelView,
    Projection,
    Texture,
}

#[derive(Clone, Debug)]
pub(crate) struct MatrixStack {
    /// Never empty: the last entry is the current matrix.
    stack: Vec<Mat4>,
}

impl Default for MatrixStack {
    fn default() -> Self {
        MatrixStack {
            stack: vec![Mat4::IDENTITY],
        }
    }
}

impl MatrixStack {
    pub(crate) fn top(&self) -> Mat4 {
        *self.stack.last().unwrap_or(&Mat4::IDENTITY)
    }
    fn top_mut(&mut self) -> &mut Mat4 {
        if self.stack.is_empty() {
            self.stack.push(Mat4::IDENTITY);
        }
        let n = self.stack.len() - 1;
        &mut self.stack[n]
    }
    pub(crate) fn depth(&self) -> usize {
        self.stack.len()
    }
}

#[derive(Clone, Debug)]
pub(crate) struct MatrixState {
    pub(crate) mode: MatrixMode,
    pub(crate) modelview: MatrixStack,
    pub(crate) projection: MatrixStack,
    pub(crate) texture: [MatrixStack; N_TEX_COORDS],
}

impl Default for MatrixState {
    fn default() -> Self {
        MatrixState {
            mode: MatrixMode::ModelView,
            modelview: MatrixStack::default(),
            projection: MatrixStack::default(),
            texture: Default::default(),
        }
    }
}

/// GL 2.1 §2.11.2: the rotation by `angle_deg` about the normalized axis u is
/// `u uᵀ + cos θ (I − u uᵀ) + sin θ S`, S the cross-product matrix of u.
pub(crate) fn rotation(angle_deg: f32, x: f32, y: f32, z: f32) -> Mat4 {
    let len = (x * x + y * y + z * z).sqrt();
    // A zero axis has no direction: Mesa leaves the matrix unchanged, so do we.
    if len == 0.0 || !len.is_finite() {
        return Mat4::IDENTITY;
    }
    let (x, y, z) = (x / len, y / len, z / len);
    let (s, co) = angle_deg.to_radians().sin_cos();
    let t = 1.0 - co;
    // Columns of the rotation (column-major).
    Mat4::from_cols(
        Vec4::new(x * x * t + co, y * x * t + z * s, z * x * t - y * s, 0.0),
        Vec4::new(x * y * t - z * s, y * y * t + co, z * y * t + x * s, 0.0),
        Vec4::new(x * z * t + y * s, y * z * t - x * s, z * z * t + co, 0.0),
        Vec4::W,
    )
}

/// GL 2.1 §2.11.2 equation for `glFrustum`.
pub(crate) fn frustum(l: f64, r: f64, b: f64, t: f64, n: f64, f: f64) -> Mat4 {
    let m = [
        [2.0 * n / (r - l), 0.0, 0.0, 0.0],
        [0.0, 2.0 * n / (t - b), 0.0, 0.0],
        [
            (r + l) / (r - l),
            (t + b) / (t - b),
            -(f + n) / (f - n),
            -1.0,
        ],
        [0.0, 0.0, -2.0 * f * n / (f - n), 0.0],
    ];
    mat_from_f64(m)
}

/// GL 2.1 §2.11.2 equation for `glOrtho`.
pub(crate) fn ortho(l: f64, r: f64, b: f64, t: f64, n: f64, f: f64) -> Mat4 {
    let m = [
        [2.0 / (r - l), 0.0, 0.0, 0.0],
        [0.0, 2.0 / (t - b), 0.0, 0.0],
        [0.0, 0.0, -2.0 / (f - n), 0.0],
        [
            -(r + l) / (r - l),
            -(t + b) / (t - b),
            -(f + n) / (f - n),
            1.0,
        ],
    ];
    mat_from_f64(m)
}

fn mat_from_f64(cols: [[f64; 4]; 4]) -> Mat4 {
    Mat4::from_cols_array_2d(&cols.map(|c| c.map(|v| v as f32)))
}

impl Context {
    fn current_stack(&mut self, call: &str) -> GlResult<&mut MatrixStack> {
        self.not_in_begin(call)?;
        let unit = self.textures.active_unit;
        let m = &mut self.matrices;
        Ok(match m.mode {
            MatrixMode::ModelView => &mut m.modelview,
            MatrixMode::Projection => &mut m.projection,
            MatrixMode::Texture => m.texture.get_mut(unit).ok_or_else(|| {
                invalid_op(call, format!("texture unit {unit} has no texture matrix"))
            })?,
        })
    }

    fn with_top(&mut self, call: &str, f: impl FnOnce(&mut Mat4)) {
        match self.current_stack(call) {
            Ok(s) => f(s.top_mut()),
            Err(e) => self.err.record(e),
        }
    }

    /// `glMatrixMode`.
    pub fn matrix_mode(&mut self, mode: u32) {
        let m = match mode {
            c::MODELVIEW => MatrixMode::ModelView,
            c::PROJECTION => MatrixMode::Projection,
            c::TEXTURE => MatrixMode::Texture,
            _ => return self.err.record(invalid_enum("glMatrixMode", "mode", mode)),
        };
        if let Err(e) = self.not_in_begin("glMatrixMode") {
            return self.err.record(e);
        }
        self.matrices.mode = m;
    }

    /// `glPushMatrix`: STACK_OVERFLOW past [`MAX_STACK_DEPTH`].
    pub fn push_matrix(&mut self) {
        let r = self.current_stack("glPushMatrix").and_then(|s| {
            if s.stack.len() >= MAX_STACK_DEPTH {
                return Err(fail(
                    GlError::StackOverflow,
                    "glPushMatrix",
                    "matrix stack is full",
                ));
            }
            let top = s.top();
            s.stack.push(top);
            Ok(())
        });
        self.check(r);
    }

    /// `glPopMatrix`: STACK_UNDERFLOW on a stack of depth 1.
    pub fn pop_matrix(&mut self) {
        let r = self.current_stack("glPopMatrix").and_then(|s| {
            if s.stack.len() <= 1 {
                return Err(fail(
                    GlError::StackUnderflow,
                    "glPopMatrix",
                    "matrix stack has depth 1",
                ));
            }
            s.stack.pop();
            Ok(())
        });
        self.check(r);
    }

    /// `glLoadIdentity`.
    pub fn load_identity(&mut self) {
        self.with_top("glLoadIdentity", |m| *m = Mat4::IDENTITY);
    }

    /// `glLoadMatrixf`: 16 floats, column-major. A shorter slice is INVALID_VALUE.
    pub fn load_matrix_f(&mut self, m: &[f32]) {
        match mat_arg("glLoadMatrixf", m) {
            Ok(mat) => self.with_top("glLoadMatrixf", |t| *t = mat),
            Err(e) => self.err.record(e),
        }
    }

    /// `glMultMatrixf`: current = current × m.
    pub fn mult_matrix_f(&mut self, m: &[f32]) {
        match mat_arg("glMultMatrixf", m) {
            Ok(mat) => self.with_top("glMultMatrixf", |t| *t *= mat),
            Err(e) => self.err.record(e),
        }
    }

    /// `glLoadTransposeMatrixf` (GL 1.3): 16 floats, row-major.
    pub fn load_transpose_matrix_f(&mut self, m: &[f32]) {
        match mat_arg("glLoadTransposeMatrixf", m) {
            Ok(mat) => self.with_top("glLoadTransposeMatrixf", |t| *t = mat.transpose()),
            Err(e) => self.err.record(e),
        }
    }

    /// `glTranslatef`.
    pub fn translate_f(&mut self, x: f32, y: f32, z: f32) {
        self.with_top("glTranslatef", |t| {
            *t *= Mat4::from_translation(Vec3::new(x, y, z))
        });
    }

    /// `glRotatef` (angle in degrees).
    pub fn rotate_f(&mut self, angle: f32, x: f32, y: f32, z: f32) {
        self.with_top("glRotatef", |t| *t *= rotation(angle, x, y, z));
    }

    /// `glScalef`.
    pub fn scale_f(&mut self, x: f32, y: f32, z: f32) {
        self.with_top("glScalef", |t| *t *= Mat4::from_scale(Vec3::new(x, y, z)));
    }

    /// `glFrustum`: INVALID_VALUE if n ≤ 0, f ≤ 0, l = r, b = t or n = f.
    pub fn frustum(&mut self, l: f64, r: f64, b: f64, t: f64, n: f64, f: f64) {
        if n <= 0.0 || f <= 0.0 || l == r || b == t || n == f {
            return self
                .err
                .record(invalid_value("glFrustum", "degenerate frustum"));
        }
        self.with_top("glFrustum", |m| *m *= frustum(l, r, b, t, n, f));
    }

    /// `glOrtho`: INVALID_VALUE if l = r, b = t or n = f.
    pub fn ortho(&mut self, l: f64, r: f64, b: f64, t: f64, n: f64, f: f64) {
        if l == r || b == t || n == f {
            return self
                .err
                .record(invalid_value("glOrtho", "degenerate volume"));
        }
        self.with_top("glOrtho", |m| *m *= ortho(l, r, b, t, n, f));
    }

    /// `gluPerspective` (GLU 1.3 §4.2): `fovy` in degrees. Degenerate arguments (aspect 0,
    /// near = far, fovy multiple of 180°) leave the matrix unchanged, as SGI's GLU does.
    pub fn perspective(&mut self, fovy: f64, aspect: f64, z_near: f64, z_far: f64) {
        let half = fovy.to_radians() / 2.0;
        let dz = z_far - z_near;
        let s = half.sin();
        if dz == 0.0 || s == 0.0 || aspect == 0.0 {
            return;
        }
        let f = half.cos() / s;
        let m = [
            [f / aspect, 0.0, 0.0, 0.0],
            [0.0, f, 0.0, 0.0],
            [0.0, 0.0, -(z_far + z_near) / dz, -1.0],
            [0.0, 0.0, -2.0 * z_near * z_far / dz, 0.0],
        ];
        self.with_top("gluPerspective", |t| *t *= mat_from_f64(m));
    }

    /// `gluLookAt` (GLU 1.3 §4.2): f = normalize(center − eye), s = normalize(f × up),
    /// u = s × f, M = [s; u; −f] then a translation by −eye. (The GLU text leaves s
    /// unnormalized before computing u; SGI's implementation and Mesa's normalize it.)
    pub fn look_at(
        &mut self,
        eye_x: f64,
        eye_y: f64,
        eye_z: f64,
        center_x: f64,
        center_y: f64,
        center_z: f64,
        up_x: f64,
        up_y: f64,
        up_z: f64,
    ) {
        let eye = glam::DVec3::new(eye_x, eye_y, eye_z);
        let f = (glam::DVec3::new(center_x, center_y, center_z) - eye).normalize_or_zero();
        let up = glam::DVec3::new(up_x, up_y, up_z);
        let s = f.cross(up).normalize_or_zero();
        let u = s.cross(f);
        let m = [
            [s.x, u.x, -f.x, 0.0],
            [s.y, u.y, -f.y, 0.0],
            [s.z, u.z, -f.z, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ];
        let m = mat_from_f64(m) * Mat4::from_translation(-eye.as_vec3());
        self.with_top("gluLookAt", |t| *t *= m);
    }

    /// The current matrix of a stack (`glGetFloatv(GL_MODELVIEW_MATRIX …)`), column-major;
    /// for `TEXTURE_MATRIX`, of the active texture unit. `None` (and INVALID_ENUM) for another
    /// `pname`.
    pub fn get_matrix(&mut self, pname: u32) -> Option<[f32; 16]> {
        let unit = self.textures.active_unit.min(N_TEX_COORDS - 1);
        let m = match pname {
            c::MODELVIEW_MATRIX => self.matrices.modelview.top(),
            c::PROJECTION_MATRIX => self.matrices.projection.top(),
            c::TEXTURE_MATRIX => self.matrices.texture[unit].top(),
            _ => {
                self.err
                    .record(invalid_enum("glGetFloatv", "matrix pname", pname));
                return None;
            }
        };
        Some(m.to_cols_array())
    }

    /// Current depth of a stack (`MODELVIEW_STACK_DEPTH` …).
    pub fn get_stack_depth(&mut self, pname: u32) -> Option<usize> {
        let unit = self.textures.active_unit.min(N_TEX_COORDS - 1);
        Some(match pname {
            c::MODELVIEW_STACK_DEPTH => self.matrices.modelview.depth(),
            c::PROJECTION_STACK_DEPTH => self.matrices.projection.depth(),
            c::TEXTURE_STACK_DEPTH => self.matrices.texture[unit].depth(),
            _ => {
                self.err
                    .record(invalid_enum("glGetIntegerv", "stack pname", pname));
                return None;
            }
        })
    }
}

fn mat_arg(call: &str, m: &[f32]) -> GlResult<Mat4> {
    if m.len() < 16 {
        return Err(invalid_value(
            call,
            format!("needs 16 floats, got {}", m.len()),
        ));
    }
    Ok(Mat4::from_cols_slice(&m[..16]))
}
