//! Per-primitive and per-fragment GL state the rasterizer obeys (GL 2.1 §3, §4.1), as typed
//! enums. `Default` is GL 2.1's initial state (GL 2.1 tables 6.10–6.21).

/// An axis-aligned pixel rectangle in window coordinates (origin bottom-left, y up).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Rect {
    pub x: i32,
    pub y: i32,
    pub w: u32,
    pub h: u32,
}

impl Rect {
    pub const fn new(x: i32, y: i32, w: u32, h: u32) -> Self {
        Rect { x, y, w, h }
    }
}

/// GL primitive types (GL 2.1 §2.6.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PrimitiveMode {
    Points,
    Lines,
    LineStrip,
    LineLoop,
    Triangles,
    TriangleStrip,
    TriangleFan,
    Quads,
    QuadStrip,
    Polygon,
}

/// `glCullFace` argument.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Face {
    Front,
    Back,
    FrontAndBack,
}

/// `glFrontFace` argument: which window-space winding is front-facing (GL 2.1 §2.14.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum FrontFace {
    #[default]
    Ccw,
    Cw,
}

/// `glDepthFunc` / `glAlphaFunc` comparisons.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CompareFunc {
    Never,
    Less,
    Equal,
    LessEqual,
    Greater,
    NotEqual,
    GreaterEqual,
    Always,
}

impl CompareFunc {
    /// `incoming <func> stored` (GL 2.1 §4.1.4, §4.1.5).
    #[inline]
    pub fn test(self, incoming: f32, stored: f32) -> bool {
        match self {
            CompareFunc::Never => false,
            CompareFunc::Less => incoming < stored,
            CompareFunc::Equal => incoming == stored,
            CompareFunc::LessEqual => incoming <= stored,
            CompareFunc::Greater => incoming > stored,
            CompareFunc::NotEqual => incoming != stored,
            CompareFunc::GreaterEqual => incoming >= stored,
            CompareFunc::Always => true,
        }
    }
}

/// Blend factors (GL 2.1 table 4.2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BlendFactor {
    Zero,
    One,
    SrcColor,
    OneMinusSrcColor,
    DstColor,
    OneMinusDstColor,
    SrcAlpha,
    OneMinusSrcAlpha,
    DstAlpha,
    OneMinusDstAlpha,
    ConstantColor,
    OneMinusConstantColor,
    ConstantAlpha,
    OneMinusConstantAlpha,
    SrcAlphaSaturate,
}

/// Blend equations (GL 2.1 table 4.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BlendEquation {
    Add,
    Subtract,
    ReverseSubtract,
    Min,
    Max,
}

/// Enabled blending (`glEnable(GL_BLEND)` with its functions, GL 2.1 §4.1.8).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Blend {
    pub src_rgb: BlendFactor,
    pub dst_rgb: BlendFactor,
    pub src_alpha: BlendFactor,
    pub dst_alpha: BlendFactor,
    pub eq_rgb: BlendEquation,
    pub eq_alpha: BlendEquation,
    /// `glBlendColor`, clamped to [0, 1] by the rasterizer when used.
    pub color: [f32; 4],
}

impl Default for Blend {
    /// GL's initial blend functions: ONE, ZERO, FUNC_ADD, constant colour (0, 0, 0, 0).
    fn default() -> Self {
        Blend {
            src_rgb: BlendFactor::One,
            dst_rgb: BlendFactor::Zero,
            src_alpha: BlendFactor::One,
            dst_alpha: BlendFactor::Zero,
            eq_rgb: BlendEquation::Add,
            eq_alpha: BlendEquation::Add,
            color: [0.0; 4],
        }
    }
}

/// `glPolygonMode` values.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum PolygonMode {
    Point,
    Line,
    #[default]
    Fill,
}

/// Everything about a draw besides the vertices and the program.
#[derive(Clone, Debug, PartialEq)]
pub struct RasterState {
    /// `glViewport`. GL's initial viewport is the window size; the default here is 0x0, so the
    /// caller must set it (the GL context knows the framebuffer size, this type does not).
    pub viewport: Rect,
    /// `glDepthRange(n, f)`, each clamped to [0, 1] when used (GL 2.1 §2.11.1).
    pub depth_range: (f32, f32),
    /// `glScissor` when `GL_SCISSOR_TEST` is enabled.
    pub scissor: Option<Rect>,
    /// `glCullFace` when `GL_CULL_FACE` is enabled.
    pub cull: Option<Face>,
    pub front_face: FrontFace,
    pub depth_test: bool,
    pub depth_func: CompareFunc,
    /// `glDepthMask`. Depth is written only when the depth test is enabled (GL 2.1 §4.1.5).
    pub depth_write: bool,
    pub blend: Option<Blend>,
    /// `glColorMask` (r, g, b, a).
    pub color_mask: [bool; 4],
    /// `glAlphaFunc(func, ref)` when `GL_ALPHA_TEST` is enabled.
    pub alpha_test: Option<(CompareFunc, f32)>,
    /// `glPolygonOffset(factor, units)` when `GL_POLYGON_OFFSET_FILL` is enabled.
    pub polygon_offset: Option<(f32, f32)>,
    /// `glPolygonMode` for (front, back) faces. Only `Fill` is rasterized as polygons; `Line`
    /// and `Point` draw the polygon's edges / vertices (GL 2.1 §3.5.4).
    pub polygon_mode: (PolygonMode, PolygonMode),
    /// `glPointSize`, used unless `program_point_size` is set and the VS writes `gl_PointSize`.
    pub point_size: f32,
    /// `GL_VERTEX_PROGRAM_POINT_SIZE`.
    pub program_point_size: bool,
    /// `glLineWidth`.
    pub line_width: f32,
    /// `glShadeModel(GL_FLAT)`: colour varyings (locations 0..=3) take the provoking vertex's
    /// value (GL 2.1 §2.14.7).
    pub flat_shading: bool,
    /// `GL_VERTEX_PROGRAM_TWO_SIDE`: back-facing polygons read the back colours (GL 2.1 §2.15.3).
    pub two_side: bool,
    /// Enabled user clip planes (bit i = `GL_CLIP_PLANE0 + i`). The plane equations are the
    /// eye-space ones in `KernelEnv::legacy.clip_plane`, tested against the VS's
    /// `gl_ClipVertex` (location 5). A VS that does not write `gl_ClipVertex` is not clipped
    /// (GL 2.1 §2.15.2 leaves that case undefined).
    pub clip_planes: u8,
    /// Clamp fragment colours to [0, 1] before blending (always true for the fixed-point RGBA8
    /// framebuffer, GL 2.1 §4.1.8 note; kept as state for `ARB_color_buffer_float`-like use).
    pub clamp_color: bool,
}

impl Default for RasterState {
    fn default() -> Self {
        RasterState {
            viewport: Rect::new(0, 0, 0, 0),
            depth_range: (0.0, 1.0),
            scissor: None,
            cull: None,
            front_face: FrontFace::Ccw,
            depth_test: false,
            depth_func: CompareFunc::Less,
            depth_write: true,
            blend: None,
            color_mask: [true; 4],
            alpha_test: None,
            polygon_offset: None,
            polygon_mode: (PolygonMode::Fill, PolygonMode::Fill),
            point_size: 1.0,
            program_point_size: false,
            line_width: 1.0,
            flat_shading: false,
            two_side: false,
            clip_planes: 0,
            clamp_color: true,
        }
    }
}
