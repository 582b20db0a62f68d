//! Rasterization and per-fragment state (GL 2.1 §3.3–3.5, §4.1, §4.2): viewport, depth range,
//! scissor, clear values, depth/alpha/blend state, culling, point and line sizes, and the
//! framebuffer operations `clear` and `read_pixels`.

use vitrail_raster::{
    Blend, BlendEquation, BlendFactor, CompareFunc, Face, FrontFace, PolygonMode, Rect,
};

use crate::Context;
use crate::consts as c;
use crate::error::{GlResult, invalid_enum, invalid_op, invalid_value};

#[derive(Clone, Debug)]
pub(crate) struct FragState {
    pub(crate) viewport: Rect,
    pub(crate) depth_range: (f32, f32),
    pub(crate) scissor: Rect,
    pub(crate) clear_color: [f32; 4],
    pub(crate) clear_depth: f32,
    pub(crate) depth_func: CompareFunc,
    pub(crate) depth_mask: bool,
    pub(crate) color_mask: [bool; 4],
    pub(crate) blend: Blend,
    pub(crate) alpha_func: CompareFunc,
    pub(crate) alpha_ref: f32,
    pub(crate) cull_face: Face,
    pub(crate) front_face: FrontFace,
    pub(crate) polygon_offset: (f32, f32),
    pub(crate) point_size: f32,
    pub(crate) line_width: f32,
    /// (front, back).
    pub(crate) polygon_mode: (PolygonMode, PolygonMode),
}

impl FragState {
    pub(crate) fn new(width: u32, height: u32) -> Self {
        FragState {
            viewport: Rect::new(0, 0, width, height),
            depth_range: (0.0, 1.0),
            scissor: Rect::new(0, 0, width, height),
            clear_color: [0.0; 4],
            clear_depth: 1.0,
            depth_func: CompareFunc::Less,
            depth_mask: true,
            color_mask: [true; 4],
            blend: Blend::default(),
            alpha_func: CompareFunc::Always,
            alpha_ref: 0.0,
            cull_face: Face::Back,
            front_face: FrontFace::Ccw,
            polygon_offset: (0.0, 0.0),
            point_size: 1.0,
            line_width: 1.0,
            polygon_mode: (PolygonMode::Fill, PolygonMode::Fill),
        }
    }
}

pub(crate) fn compare_func(call: &str, func: u32) -> GlResult<CompareFunc> {
    Ok(match func {
        c::NEVER => CompareFunc::Never,
        c::LESS => CompareFunc::Less,
        c::EQUAL => CompareFunc::Equal,
        c::LEQUAL => CompareFunc::LessEqual,
        c::GREATER => CompareFunc::Greater,
        c::NOTEQUAL => CompareFunc::NotEqual,
        c::GEQUAL => CompareFunc::GreaterEqual,
        c::ALWAYS => CompareFunc::Always,
        _ => return Err(invalid_enum(call, "function", func)),
    })
}

fn blend_factor(call: &str, f: u32, is_src: bool) -> GlResult<BlendFactor> {
    Ok(match f {
        c::ZERO => BlendFactor::Zero,
        c::ONE => BlendFactor::One,
        c::SRC_COLOR => BlendFactor::SrcColor,
        c::ONE_MINUS_SRC_COLOR => BlendFactor::OneMinusSrcColor,
        c::DST_COLOR => BlendFactor::DstColor,
        c::ONE_MINUS_DST_COLOR => BlendFactor::OneMinusDstColor,
        c::SRC_ALPHA => BlendFactor::SrcAlpha,
        c::ONE_MINUS_SRC_ALPHA => BlendFactor::OneMinusSrcAlpha,
        c::DST_ALPHA => BlendFactor::DstAlpha,
        c::ONE_MINUS_DST_ALPHA => BlendFactor::OneMinusDstAlpha,
        c::CONSTANT_COLOR => BlendFactor::ConstantColor,
        c::ONE_MINUS_CONSTANT_COLOR => BlendFactor::OneMinusConstantColor,
        c::CONSTANT_ALPHA => BlendFactor::ConstantAlpha,
        c::ONE_MINUS_CONSTANT_ALPHA => BlendFactor::OneMinusConstantAlpha,
        // GL 2.1 table 4.2: SRC_ALPHA_SATURATE is a source factor only.
        c::SRC_ALPHA_SATURATE if is_src => BlendFactor::SrcAlphaSaturate,
        _ => return Err(invalid_enum(call, "blend factor", f)),
    })
}

fn blend_equation(call: &str, e: u32) -> GlResult<BlendEquation> {
    Ok(match e {
        c::FUNC_ADD => BlendEquation::Add,
        c::FUNC_SUBTRACT => BlendEquation::Subtract,
        c::FUNC_REVERSE_SUBTRACT => BlendEquation::ReverseSubtract,
        c::MIN => BlendEquation::Min,
        c::MAX => BlendEquation::Max,
        _ => return Err(invalid_enum(call, "blend equation", e)),
    })
}

fn clamp01(v: f32) -> f32 {
    if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) }
}

impl Context {
    /// `glViewport`: INVALID_VALUE for a negative size; sizes are clamped to 16384.
    pub fn viewport(&mut self, x: i32, y: i32, width: i32, height: i32) {
        if let Err(e) = self.not_in_begin("glViewport") {
            return self.err.record(e);
        }
        if width < 0 || height < 0 {
            return self.err.record(invalid_value(
                "glViewport",
                format!("size {width}x{height}"),
            ));
        }
        self.frag.viewport = Rect::new(x, y, width.min(16384) as u32, height.min(16384) as u32);
    }

    /// `glDepthRange` (clamped to [0, 1]).
    pub fn depth_range(&mut self, near: f64, far: f64) {
        if let Err(e) = self.not_in_begin("glDepthRange") {
            return self.err.record(e);
        }
        self.frag.depth_range = (clamp01(near as f32), clamp01(far as f32));
    }

    /// `glScissor`.
    pub fn scissor(&mut self, x: i32, y: i32, width: i32, height: i32) {
        if let Err(e) = self.not_in_begin("glScissor") {
            return self.err.record(e);
        }
        if width < 0 || height < 0 {
            return self
                .err
                .record(invalid_value("glScissor", format!("size {width}x{height}")));
        }
        self.frag.scissor = Rect::new(x, y, width as u32, height as u32);
    }

    /// `glClearColor` (clamped to [0, 1], GL 2.1 §4.2.3).
    pub fn clear_color(&mut self, r: f32, g: f32, b: f32, a: f32) {
        if let Err(e) = self.not_in_begin("glClearColor") {
            return self.err.record(e);
        }
        self.frag.clear_color = [r, g, b, a].map(clamp01);
    }

    /// `glClearDepth`.
    pub fn clear_depth(&mut self, depth: f64) {
        if let Err(e) = self.not_in_begin("glClearDepth") {
            return self.err.record(e);
        }
        self.frag.clear_depth = clamp01(depth as f32);
    }

    /// `glClear`: COLOR_BUFFER_BIT and DEPTH_BUFFER_BIT (STENCIL and ACCUM are accepted and
    /// ignored: there are no such buffers). Honours the scissor and the colour and depth masks.
    pub fn clear(&mut self, mask: u32) {
        let known =
            c::COLOR_BUFFER_BIT | c::DEPTH_BUFFER_BIT | c::STENCIL_BUFFER_BIT | c::ACCUM_BUFFER_BIT;
        if mask & !known != 0 {
            return self
                .err
                .record(invalid_value("glClear", format!("unknown bits 0x{mask:X}")));
        }
        if let Err(e) = self.not_in_begin("glClear") {
            return self.err.record(e);
        }
        let scissor = self.caps.scissor_test.then_some(self.frag.scissor);
        if mask & c::COLOR_BUFFER_BIT != 0 {
            self.fb
                .clear_color(self.frag.clear_color, self.frag.color_mask, scissor);
        }
        if mask & c::DEPTH_BUFFER_BIT != 0 && self.frag.depth_mask {
            self.fb.clear_depth(self.frag.clear_depth, scissor);
        }
    }

    /// `glDepthFunc`.
    pub fn depth_func(&mut self, func: u32) {
        if let Err(e) = self.not_in_begin("glDepthFunc") {
            return self.err.record(e);
        }
        match compare_func("glDepthFunc", func) {
            Ok(f) => self.frag.depth_func = f,
            Err(e) => self.err.record(e),
        }
    }

    /// `glDepthMask`.
    pub fn depth_mask(&mut self, flag: bool) {
        if let Err(e) = self.not_in_begin("glDepthMask") {
            return self.err.record(e);
        }
        self.frag.depth_mask = flag;
    }

    /// `glColorMask`.
    pub fn color_mask(&mut self, r: bool, g: bool, b: bool, a: bool) {
        if let Err(e) = self.not_in_begin("glColorMask") {
            return self.err.record(e);
        }
        self.frag.color_mask = [r, g, b, a];
    }

    /// `glBlendFunc`.
    pub fn blend_func(&mut self, sfactor: u32, dfactor: u32) {
        if let Err(e) = self.not_in_begin("glBlendFunc") {
            return self.err.record(e);
        }
        self.blend_func_separate(sfactor, dfactor, sfactor, dfactor);
    }

    /// `glBlendFuncSeparate`.
    pub fn blend_func_separate(
        &mut self,
        src_rgb: u32,
        dst_rgb: u32,
        src_alpha: u32,
        dst_alpha: u32,
    ) {
        let call = "glBlendFuncSeparate";
        let r = (|| {
            Ok::<_, crate::error::Fail>((
                blend_factor(call, src_rgb, true)?,
                blend_factor(call, dst_rgb, false)?,
                blend_factor(call, src_alpha, true)?,
                blend_factor(call, dst_alpha, false)?,
            ))
        })();
        match r {
            Ok((a, b, cc, d)) => {
                let bl = &mut self.frag.blend;
                (bl.src_rgb, bl.dst_rgb, bl.src_alpha, bl.dst_alpha) = (a, b, cc, d);
            }
            Err(e) => self.err.record(e),
        }
    }

    /// `glBlendEquation`.
    pub fn blend_equation(&mut self, mode: u32) {
        if let Err(e) = self.not_in_begin("glBlendEquation") {
            return self.err.record(e);
        }
        self.blend_equation_separate(mode, mode);
    }

    /// `glBlendEquationSeparate`.
    pub fn blend_equation_separate(&mut self, mode_rgb: u32, mode_alpha: u32) {
        if let Err(e) = self.not_in_begin("glBlendEquationSeparate") {
            return self.err.record(e);
        }
        let call = "glBlendEquationSeparate";
        match (
            blend_equation(call, mode_rgb),
            blend_equation(call, mode_alpha),
        ) {
            (Ok(a), Ok(b)) => (self.frag.blend.eq_rgb, self.frag.blend.eq_alpha) = (a, b),
            (Err(e), _) | (_, Err(e)) => self.err.record(e),
        }
    }

    /// `glBlendColor` (clamped).
    pub fn blend_color(&mut self, r: f32, g: f32, b: f32, a: f32) {
        if let Err(e) = self.not_in_begin("glBlendColor") {
            return self.err.record(e);
        }
        self.frag.blend.color = [r, g, b, a].map(clamp01);
    }

    /// `glAlphaFunc` (reference clamped to [0, 1]).
    pub fn alpha_func(&mut self, func: u32, reference: f32) {
        if let Err(e) = self.not_in_begin("glAlphaFunc") {
            return self.err.record(e);
        }
        match compare_func("glAlphaFunc", func) {
            Ok(f) => (self.frag.alpha_func, self.frag.alpha_ref) = (f, clamp01(reference)),
            Err(e) => self.err.record(e),
        }
    }

    /// `glCullFace`.
    pub fn cull_face(&mut self, mode: u32) {
        if let Err(e) = self.not_in_begin("glCullFace") {
            return self.err.record(e);
        }
        self.frag.cull_face = match mode {
            c::FRONT => Face::Front,
            c::BACK => Face::Back,
            c::FRONT_AND_BACK => Face::FrontAndBack,
            _ => return self.err.record(invalid_enum("glCullFace", "mode", mode)),
        };
    }

    /// `glFrontFace`.
    pub fn front_face(&mut self, mode: u32) {
        if let Err(e) = self.not_in_begin("glFrontFace") {
            return self.err.record(e);
        }
        self.frag.front_face = match mode {
            c::CCW => FrontFace::Ccw,
            c::CW => FrontFace::Cw,
            _ => return self.err.record(invalid_enum("glFrontFace", "mode", mode)),
        };
    }

    /// `glPolygonOffset`.
    pub fn polygon_offset(&mut self, factor: f32, units: f32) {
        if let Err(e) = self.not_in_begin("glPolygonOffset") {
            return self.err.record(e);
        }
        self.frag.polygon_offset = (factor, units);
    }

    /// `glPointSize`: INVALID_VALUE for size ≤ 0.
    pub fn point_size(&mut self, size: f32) {
        if let Err(e) = self.not_in_begin("glPointSize") {
            return self.err.record(e);
        }
        if size.is_nan() || size <= 0.0 {
            return self
                .err
                .record(invalid_value("glPointSize", format!("size {size}")));
        }
        self.frag.point_size = size;
    }

    /// `glLineWidth`: INVALID_VALUE for width ≤ 0.
    pub fn line_width(&mut self, width: f32) {
        if let Err(e) = self.not_in_begin("glLineWidth") {
            return self.err.record(e);
        }
        if width.is_nan() || width <= 0.0 {
            return self
                .err
                .record(invalid_value("glLineWidth", format!("width {width}")));
        }
        self.frag.line_width = width;
    }

    /// `glReadPixels` with `RGBA`/`UNSIGNED_BYTE`: rows bottom-up as GL returns them, 4 bytes
    /// per pixel; pixels outside the framebuffer read 0.
    pub fn read_pixels(
        &mut self,
        x: i32,
        y: i32,
        width: i32,
        height: i32,
        format: u32,
        ty: u32,
    ) -> Vec<u8> {
        let r = self.read_check("glReadPixels", width, height, format, ty, c::UNSIGNED_BYTE);
        match r {
            Ok(()) => self.fb.read_pixels(x, y, width as u32, height as u32),
            Err(e) => {
                self.err.record(e);
                Vec::new()
            }
        }
    }

    /// `glReadPixels` with `RGBA`/`FLOAT`: each channel c / 255.
    pub fn read_pixels_f32(
        &mut self,
        x: i32,
        y: i32,
        width: i32,
        height: i32,
        format: u32,
        ty: u32,
    ) -> Vec<f32> {
        match self.read_check("glReadPixels", width, height, format, ty, c::FLOAT) {
            Ok(()) => self
                .fb
                .read_pixels(x, y, width as u32, height as u32)
                .iter()
                .map(|&b| b as f32 / 255.0)
                .collect(),
            Err(e) => {
                self.err.record(e);
                Vec::new()
            }
        }
    }

    fn read_check(
        &self,
        call: &str,
        w: i32,
        h: i32,
        format: u32,
        ty: u32,
        want_ty: u32,
    ) -> GlResult {
        self.not_in_begin(call)?;
        if w < 0 || h < 0 {
            return Err(invalid_value(call, format!("size {w}x{h}")));
        }
        if (w as u64) * (h as u64) > (1 << 24) {
            return Err(invalid_value(call, format!("size {w}x{h} too large")));
        }
        if format != c::RGBA {
            return Err(match format {
                c::RGB | c::ALPHA | c::LUMINANCE | c::LUMINANCE_ALPHA | c::DEPTH_COMPONENT => {
                    invalid_op(
                        call,
                        format!(
                            "format 0x{format:04X} is not supported by this entry point (use RGBA)"
                        ),
                    )
                }
                _ => invalid_enum(call, "format", format),
            });
        }
        if ty != want_ty {
            return Err(if matches!(ty, c::UNSIGNED_BYTE | c::FLOAT) {
                invalid_op(
                    call,
                    "wrong entry point for this type (read_pixels: UNSIGNED_BYTE, read_pixels_f32: FLOAT)",
                )
            } else {
                invalid_enum(call, "type", ty)
            });
        }
        Ok(())
    }

    /// `glPolygonMode`.
    pub fn polygon_mode(&mut self, face: u32, mode: u32) {
        if let Err(e) = self.not_in_begin("glPolygonMode") {
            return self.err.record(e);
        }
        let m = match mode {
            c::POINT => PolygonMode::Point,
            c::LINE => PolygonMode::Line,
            c::FILL => PolygonMode::Fill,
            _ => return self.err.record(invalid_enum("glPolygonMode", "mode", mode)),
        };
        match face {
            c::FRONT => self.frag.polygon_mode.0 = m,
            c::BACK => self.frag.polygon_mode.1 = m,
            c::FRONT_AND_BACK => self.frag.polygon_mode = (m, m),
            _ => self.err.record(invalid_enum("glPolygonMode", "face", face)),
        }
    }

    /// `glGetFloatv` for floating-point state: clear values, depth range, blend colour,
    /// point size, line width, polygon offset, current colour/normal/texture coordinates
    /// (unit of `active_texture`), and the matrices (`MODELVIEW_MATRIX` …, column-major).
    pub fn get_float_v(&mut self, pname: u32) -> Vec<f32> {
        let f = &self.frag;
        let cur = |loc: usize| {
            self.arrays
                .current
                .get(loc)
                .map_or(Vec::new(), |v| v.to_array().to_vec())
        };
        match pname {
            c::COLOR_CLEAR_VALUE => f.clear_color.to_vec(),
            c::DEPTH_CLEAR_VALUE => vec![f.clear_depth],
            c::DEPTH_RANGE => vec![f.depth_range.0, f.depth_range.1],
            c::BLEND_COLOR => f.blend.color.to_vec(),
            c::POINT_SIZE => vec![f.point_size],
            c::LINE_WIDTH => vec![f.line_width],
            c::POLYGON_OFFSET_FACTOR => vec![f.polygon_offset.0],
            c::POLYGON_OFFSET_UNITS => vec![f.polygon_offset.1],
            c::CURRENT_COLOR => cur(crate::LOC_COLOR),
            c::CURRENT_NORMAL => cur(crate::LOC_NORMAL)[..3].to_vec(),
            c::CURRENT_TEXTURE_COORDS => {
                cur(crate::LOC_TEX_COORD0 + self.textures.active_unit.min(7))
            }
            c::MODELVIEW_MATRIX | c::PROJECTION_MATRIX | c::TEXTURE_MATRIX => {
                self.get_matrix(pname).map_or(Vec::new(), |m| m.to_vec())
            }
            _ => {
                self.err.record(invalid_enum("glGetFloatv", "pname", pname));
                Vec::new()
            }
        }
    }

    /// `glFinish`: drawing is synchronous, nothing to wait for.
    pub fn finish(&mut self) {}

    /// `glFlush`.
    pub fn flush(&mut self) {}
}
