//! The typed model of a piglit `.shader_test` file (FORMAT.md §1–3). Strings live only in the
//! parser; everything here is enums and numbers, each command with the line it came from.

/// A value with the 1-based line of the file it was read from.
#[derive(Clone, Debug, PartialEq)]
pub struct Located<T> {
    pub line: u32,
    pub item: T,
}

/// A comparison of a `[require]` limit line (FORMAT.md §1.2).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CmpOp {
    Ge,
    Gt,
    Le,
    Lt,
    Eq,
}

impl CmpOp {
    pub fn symbol(self) -> &'static str {
        match self {
            CmpOp::Ge => ">=",
            CmpOp::Gt => ">",
            CmpOp::Le => "<=",
            CmpOp::Lt => "<",
            CmpOp::Eq => "==",
        }
    }

    pub fn holds(self, have: u32, want: u32) -> bool {
        match self {
            CmpOp::Ge => have >= want,
            CmpOp::Gt => have > want,
            CmpOp::Le => have <= want,
            CmpOp::Lt => have < want,
            CmpOp::Eq => have == want,
        }
    }
}

/// An implementation limit a test may require.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Limit {
    MaxFragmentUniformComponents,
    MaxVertexUniformComponents,
    MaxVaryingComponents,
}

impl Limit {
    /// The GL enum name used in `[require]`.
    pub fn gl_name(self) -> &'static str {
        match self {
            Limit::MaxFragmentUniformComponents => "GL_MAX_FRAGMENT_UNIFORM_COMPONENTS",
            Limit::MaxVertexUniformComponents => "GL_MAX_VERTEX_UNIFORM_COMPONENTS",
            Limit::MaxVaryingComponents => "GL_MAX_VARYING_COMPONENTS",
        }
    }
}

/// One `[require]` line.
#[derive(Clone, Debug, PartialEq)]
pub enum Require {
    /// `GLSL >= major.minor`, as 100 * major + minor (1.10 → 110).
    Glsl(u32),
    /// `GL >= major.minor`, as 10 * major + minor (2.1 → 21).
    Gl(u32),
    Size {
        width: u32,
        height: u32,
    },
    DepthBuffer,
    Limit {
        limit: Limit,
        op: CmpOp,
        value: u32,
    },
    /// `rlimit N`: an address-space cap; accepted as a no-op (FORMAT.md §1.2).
    Rlimit(u64),
}

/// The kind of a shader section.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShaderKind {
    Vertex,
    /// `[vertex shader passthrough]`: `gl_Position = piglit_vertex` (FORMAT.md §1.3).
    VertexPassthrough,
    Fragment,
}

/// One shader section: a separate compilation unit.
#[derive(Clone, Debug, PartialEq)]
pub struct ShaderSection {
    pub kind: ShaderKind,
    /// Line of the section header; source line k is file line `header_line + k`.
    pub header_line: u32,
    pub source: String,
}

/// A `[vertex data]` column `NAME/TYPE/N`.
#[derive(Clone, Debug, PartialEq)]
pub struct Column {
    pub name: String,
    /// A purely numeric NAME is a generic attribute location.
    pub location: Option<u32>,
    pub components: u32,
}

/// `[vertex data]`: columns and one row of floats per vertex (each row has the sum of the
/// columns' component counts).
#[derive(Clone, Debug, PartialEq)]
pub struct VertexData {
    pub columns: Vec<Column>,
    pub rows: Vec<Vec<f32>>,
}

/// `enable`/`disable` capabilities that piglit's shader_runner knows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cap {
    DepthTest,
    ClipPlane(u32),
    VertexProgramTwoSide,
    ProgramPointSize,
    DepthClamp,
}

/// `draw arrays` primitive modes (GL 2.1 §2.6.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PrimMode {
    Points,
    Lines,
    LineLoop,
    LineStrip,
    Triangles,
    TriangleStrip,
    TriangleFan,
    Quads,
    QuadStrip,
    Polygon,
}

/// Where `draw rect` coordinates live.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RectSpace {
    /// Object coordinates, through the current matrices.
    Object,
    /// `draw rect ortho`: pixels, converted to NDC by the runner.
    Pixels,
}

/// The upload a `uniform` command performs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UniformType {
    /// `float`, `vecN`.
    Float(u32),
    /// `int`, `ivecN`, `uint` (treated as `int` on GL 2.1), also for bool/bvec and samplers.
    Int(u32),
    /// `matN` / `matCxR`: columns, rows.
    Mat(u32, u32),
}

impl UniformType {
    pub fn count(self) -> usize {
        match self {
            UniformType::Float(n) | UniformType::Int(n) => n as usize,
            UniformType::Mat(c, r) => (c * r) as usize,
        }
    }
}

/// Values of a `uniform` command, typed by its [`UniformType`].
#[derive(Clone, Debug, PartialEq)]
pub enum UniformValues {
    Floats(Vec<f32>),
    Ints(Vec<i32>),
}

/// Texture images the `texture` command builds (FORMAT.md §3.2).
#[derive(Clone, Debug, PartialEq)]
pub enum TextureImage {
    Rgbw2d {
        width: u32,
        height: u32,
    },
    Rgbw1d,
    Rgbw3d,
    Checkerboard {
        level: u32,
        width: u32,
        height: u32,
        color1: [f32; 4],
        color2: [f32; 4],
    },
    Shadow2d {
        width: u32,
        height: u32,
    },
    Shadow1d {
        width: u32,
    },
}

/// `texparameter` targets.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TexTarget {
    Tex1d,
    Tex2d,
    Tex3d,
}

/// GL 2.1 §3.8.14 comparison functions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CompareFunc {
    Never,
    Less,
    Equal,
    Lequal,
    Greater,
    Notequal,
    Gequal,
    Always,
}

/// GL 2.1 §3.8.14 `DEPTH_TEXTURE_MODE`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DepthMode {
    Luminance,
    Intensity,
    Alpha,
}

/// A `texparameter` setting.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TexParam {
    CompareFunc(CompareFunc),
    DepthMode(DepthMode),
}

/// Colour channels a probe compares.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Channels {
    Rgb,
    Rgba,
}

impl Channels {
    pub fn count(self) -> usize {
        match self {
            Channels::Rgb => 3,
            Channels::Rgba => 4,
        }
    }
}

/// The region a colour probe reads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ProbeRegion {
    /// `probe rgb x y`: one pixel, float rule.
    Pixel { x: i32, y: i32 },
    /// `relative probe`: fractions of the window, float rule.
    Relative { fx: f32, fy: f32 },
    /// `probe all`: the whole window, byte rule.
    All,
    /// `probe rect`: pixels x..x+w-1, y..y+h-1, byte rule.
    Rect { x: i32, y: i32, w: i32, h: i32 },
}

/// A colour probe (FORMAT.md §3.3).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ColorProbe {
    pub region: ProbeRegion,
    pub channels: Channels,
    /// Unused channels are 0.
    pub expected: [f32; 4],
    /// `probe warn`: a mismatch gives WARN, not FAIL.
    pub warn: bool,
}

/// One `[test]` command.
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    ClearColor([f32; 4]),
    ClearDepth(f64),
    Clear,
    Color([f32; 4]),
    /// `ortho` (`None`: 0..W, 0..H) or `ortho l r b t`.
    Ortho(Option<[f64; 4]>),
    Frustum([f64; 6]),
    DrawRect {
        space: RectSpace,
        rect: [f32; 4],
        tex: Option<[f32; 4]>,
    },
    DrawArrays {
        mode: PrimMode,
        first: i32,
        count: i32,
    },
    Enable(Cap, bool),
    ShadeFlat(bool),
    ClipPlane {
        plane: u32,
        equation: [f64; 4],
    },
    /// A hint: accepted and ignored.
    Hint,
    Uniform {
        ty: UniformType,
        name: String,
        values: UniformValues,
    },
    Texture {
        unit: u32,
        image: TextureImage,
    },
    TexParameter {
        target: TexTarget,
        param: TexParam,
    },
    Probe(ColorProbe),
    ProbeDepth {
        x: i32,
        y: i32,
        depth: f32,
    },
    LinkError,
    LinkSuccess,
    /// `tolerance r g b a`.
    Tolerance([f32; 4]),
}

/// A parsed `.shader_test` file.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ShaderTest {
    pub requires: Vec<Located<Require>>,
    pub shaders: Vec<ShaderSection>,
    pub vertex_data: Option<Located<VertexData>>,
    /// `None` when the file has no `[test]` section (it passes if its shaders compile).
    pub commands: Option<Vec<Located<Command>>>,
}

impl ShaderTest {
    /// The required GLSL version, if any `GLSL >=` line is present.
    pub fn glsl_version(&self) -> Option<u32> {
        self.requires.iter().find_map(|r| match r.item {
            Require::Glsl(v) => Some(v),
            _ => None,
        })
    }

    /// The window size (`SIZE w h`, else 250x250).
    pub fn window_size(&self) -> (u32, u32) {
        self.requires
            .iter()
            .find_map(|r| match r.item {
                Require::Size { width, height } => Some((width, height)),
                _ => None,
            })
            .unwrap_or((250, 250))
    }

    pub fn wants_depth_buffer(&self) -> bool {
        self.requires.iter().any(|r| r.item == Require::DepthBuffer)
    }
}
