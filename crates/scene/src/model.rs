//! The scene file's data model: TOML keys mapped one-to-one onto GL 2.1 state, each default the
//! GL spec's own (GL 2.1 §6.2 state tables) unless `docs/scene-format.md` says otherwise.

use std::collections::BTreeMap;

use serde::Deserialize;
use toml::Spanned;

/// A whole scene file as written (paths still relative to the file).
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SceneDesc {
    pub render: RenderDesc,
    pub shaders: ShadersDesc,
    pub camera: CameraDesc,
    pub light: Vec<LightDesc>,
    pub light_model: LightModelDesc,
    pub object: Vec<ObjectDesc>,
    pub uniforms: BTreeMap<String, Spanned<toml::Value>>,
    pub animation: AnimationDesc,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RenderDesc {
    pub size: [u32; 2],
    /// glClearColor; GL's default is (0, 0, 0, 0).
    pub clear_color: Color,
    /// glEnable(GL_DEPTH_TEST); on by default here since every scene draws a 3D mesh.
    pub depth_test: bool,
    pub cull: Cull,
    /// glEnable(GL_LIGHTING): only the fixed-function pipeline (no shaders) looks at it.
    pub lighting: bool,
    /// glEnable(GL_BLEND) + glBlendFunc + glBlendEquation; absent: blending off (GL's default).
    pub blend: Option<BlendDesc>,
    /// glDepthFunc; GL's default is `less` (GL 2.1 table 6.23).
    pub depth_func: DepthFunc,
    /// glDepthMask; GL's default is true (depth writes on).
    pub depth_mask: bool,
    /// glShadeModel; GL's default is `smooth` (GL 2.1 §2.14.7). It applies to the colours
    /// (the built-in colour varyings under shaders); user varyings are always interpolated.
    pub shade_model: ShadeModel,
}

impl Default for RenderDesc {
    fn default() -> Self {
        RenderDesc {
            size: [512, 512],
            clear_color: Color([0.0, 0.0, 0.0, 0.0]),
            depth_test: true,
            cull: Cull::None,
            lighting: false,
            blend: None,
            depth_func: DepthFunc::Less,
            depth_mask: true,
            shade_model: ShadeModel::Smooth,
        }
    }
}

/// glCullFace / glEnable(GL_CULL_FACE).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Cull {
    #[default]
    None,
    Back,
    Front,
}

/// `[render] blend = { src = …, dst = …, equation = … }` (GL 2.1 §4.1.8). Defaults are GL's:
/// src `one`, dst `zero`, equation `add` (table 6.21).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BlendDesc {
    pub src: BlendFactor,
    pub dst: BlendFactor,
    pub equation: BlendEquation,
}

impl Default for BlendDesc {
    fn default() -> Self {
        BlendDesc {
            src: BlendFactor::One,
            dst: BlendFactor::Zero,
            equation: BlendEquation::Add,
        }
    }
}

/// glBlendFunc factors (GL 2.1 table 4.2), without the constant-colour ones (no glBlendColor).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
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
    SrcAlphaSaturate,
}

/// glBlendEquation modes (GL 2.1 table 4.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BlendEquation {
    Add,
    Subtract,
    ReverseSubtract,
    Min,
    Max,
}

/// glDepthFunc (GL 2.1 §4.1.6).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DepthFunc {
    Never,
    #[default]
    Less,
    Equal,
    Lequal,
    Greater,
    Notequal,
    Gequal,
    Always,
}

/// glShadeModel (GL 2.1 §2.14.7).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ShadeModel {
    Flat,
    #[default]
    Smooth,
}

/// An object's `primitive`: the glDrawArrays / glDrawElements mode (GL 2.1 §2.6.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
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

/// glTexEnv GL_TEXTURE_ENV_MODE (GL 2.1 §3.8.13, table 3.22).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TexEnvMode {
    #[default]
    Modulate,
    Replace,
    Decal,
    Blend,
    Add,
}

#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ShadersDesc {
    /// Relative to the scene file. Both absent: the fixed-function pipeline.
    pub vertex: Option<Spanned<String>>,
    pub fragment: Option<Spanned<String>>,
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Projection {
    #[default]
    Perspective,
    Ortho,
    /// Projection and view both identity: vertices are given in clip space.
    Identity,
}

/// gluLookAt + gluPerspective (aspect from `render.size`) or glOrtho.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CameraDesc {
    pub projection: Projection,
    pub eye: [f32; 3],
    pub center: [f32; 3],
    pub up: [f32; 3],
    /// Degrees, as gluPerspective.
    pub fovy: f32,
    pub near: f32,
    pub far: f32,
    /// glOrtho(left, right, bottom, top, near, far).
    pub ortho: [f32; 6],
}

impl Default for CameraDesc {
    fn default() -> Self {
        CameraDesc {
            projection: Projection::Perspective,
            eye: [0.0, 0.0, 3.0],
            center: [0.0; 3],
            up: [0.0, 1.0, 0.0],
            fovy: 45.0,
            near: 0.1,
            far: 100.0,
            ortho: [-1.0, 1.0, -1.0, 1.0, -1.0, 1.0],
        }
    }
}

/// Where a light's position and spot direction are given.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Space {
    /// Transformed by the view matrix, like glLightfv called after gluLookAt.
    #[default]
    World,
    /// Used as given (glLightfv with an identity modelview): e.g. a headlight.
    Eye,
}

/// One `[[light]]`: GL_LIGHTi in order. Absent fields keep GL's defaults (GL 2.1 table 6.11),
/// which differ for light 0 (white diffuse and specular) — hence `Option`s.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LightDesc {
    pub position: Option<[f32; 4]>,
    pub space: Space,
    pub ambient: Option<Color>,
    pub diffuse: Option<Color>,
    pub specular: Option<Color>,
    pub spot_direction: Option<[f32; 3]>,
    pub spot_exponent: Option<f32>,
    pub spot_cutoff: Option<f32>,
    pub constant_attenuation: Option<f32>,
    pub linear_attenuation: Option<f32>,
    pub quadratic_attenuation: Option<f32>,
}

/// glLightModel (GL 2.1 table 6.10 defaults).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LightModelDesc {
    pub ambient: Color,
    pub two_side: bool,
    pub local_viewer: bool,
}

impl Default for LightModelDesc {
    fn default() -> Self {
        LightModelDesc {
            ambient: Color([0.2, 0.2, 0.2, 1.0]),
            two_side: false,
            local_viewer: false,
        }
    }
}

/// How vertex data reaches GL.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Arrays {
    /// Vertex buffer objects (glGenBuffers/glBufferData), as the course does.
    #[default]
    Vbo,
    /// Client-side arrays (glVertexPointer on application memory).
    Client,
}

/// One `[[object]]`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectDesc {
    /// A built-in mesh name or a path to a `.obj` file (relative to the scene file).
    pub mesh: Spanned<String>,
    /// Sphere: rings from pole to pole (default 32); torus: around the ring (default 32).
    pub stacks: Option<u32>,
    /// Sphere: segments around the axis (default 64); torus: around the tube (default 16).
    pub slices: Option<u32>,
    /// Torus: distance from the centre to the tube's centre (default 0.7).
    pub major_radius: Option<f32>,
    /// Torus: tube radius (default 0.3).
    pub minor_radius: Option<f32>,
    /// Plane: quads per side (default 1).
    pub subdivisions: Option<u32>,
    /// Successive glTranslatef/glRotatef/glScalef calls after the view matrix.
    #[serde(default)]
    pub transform: Vec<Transform>,
    /// `[degrees per second, x, y, z]`: glRotatef(t · speed, x, y, z) before `transform`, as a
    /// C program's idle callback that advances an angle.
    pub spin: Option<[f32; 4]>,
    /// glColor4f, used when the mesh has no colours. GL's default is (1, 1, 1, 1).
    pub color: Option<Color>,
    pub material: Option<MaterialDesc>,
    pub back_material: Option<MaterialDesc>,
    #[serde(default)]
    pub uniforms: BTreeMap<String, Spanned<toml::Value>>,
    #[serde(default)]
    pub texture: Vec<TextureDesc>,
    #[serde(default)]
    pub arrays: Arrays,
    /// Draws the mesh's index list (or, for a mesh without one, its vertices in order) in this
    /// mode instead of the mesh's own (triangles or triangle strip).
    pub primitive: Option<PrimitiveMode>,
    /// glPointSize before the draw; GL's default is 1.
    pub point_size: Option<f32>,
    /// glLineWidth before the draw; GL's default is 1.
    pub line_width: Option<f32>,
}

/// One modelview step.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Transform {
    Translate([f32; 3]),
    /// Degrees around an axis, as glRotatef(angle, x, y, z).
    Rotate([f32; 4]),
    Scale([f32; 3]),
}

/// glMaterialfv values (GL 2.1 table 6.9 defaults).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MaterialDesc {
    pub ambient: Color,
    pub diffuse: Color,
    pub specular: Color,
    pub emission: Color,
    pub shininess: f32,
}

impl Default for MaterialDesc {
    fn default() -> Self {
        MaterialDesc {
            ambient: Color([0.2, 0.2, 0.2, 1.0]),
            diffuse: Color([0.8, 0.8, 0.8, 1.0]),
            specular: Color([0.0, 0.0, 0.0, 1.0]),
            emission: Color([0.0, 0.0, 0.0, 1.0]),
            shininess: 0.0,
        }
    }
}

/// One `[[object.texture]]`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TextureDesc {
    /// Texture unit (glActiveTexture(GL_TEXTURE0 + unit)); default: the entry's index.
    pub unit: Option<u32>,
    /// The sampler uniform set to this unit.
    pub sampler: Option<Spanned<String>>,
    /// PNG or JPEG, relative to the scene file.
    pub file: Option<Spanned<String>>,
    /// `checker:…`, `gradient:…`, `solid:…`, see [`crate::texture`].
    pub procedural: Option<Spanned<String>>,
    /// GL's default is nearest_mipmap_linear (GL 2.1 table 6.20).
    #[serde(default = "default_min_filter")]
    pub min_filter: MinFilter,
    #[serde(default)]
    pub mag_filter: MagFilter,
    #[serde(default)]
    pub wrap: Wrap,
    /// GL_TEXTURE_ENV_MODE of the entry's unit; used by fixed-function fragment processing only.
    #[serde(default)]
    pub env: TexEnvMode,
    /// GL_TEXTURE_ENV_COLOR (the `blend` mode's C_c); GL's default is (0, 0, 0, 0).
    #[serde(default = "default_env_color")]
    pub env_color: Color,
}

fn default_env_color() -> Color {
    Color([0.0; 4])
}

fn default_min_filter() -> MinFilter {
    MinFilter::NearestMipmapLinear
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MinFilter {
    Nearest,
    Linear,
    NearestMipmapNearest,
    LinearMipmapNearest,
    NearestMipmapLinear,
    LinearMipmapLinear,
}

impl MinFilter {
    pub fn uses_mipmaps(self) -> bool {
        !matches!(self, MinFilter::Nearest | MinFilter::Linear)
    }
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MagFilter {
    Nearest,
    #[default]
    Linear,
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Wrap {
    #[default]
    Repeat,
    Clamp,
    ClampToEdge,
    MirroredRepeat,
}

/// `[animation]`: `--frames`/`--fps` override it. Frame k is rendered at t = k / fps seconds.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AnimationDesc {
    pub frames: u32,
    pub fps: f32,
    /// Float uniforms fed with t (seconds) when the program declares them.
    pub time_uniforms: Vec<String>,
}

impl Default for AnimationDesc {
    fn default() -> Self {
        AnimationDesc {
            frames: 1,
            fps: 24.0,
            time_uniforms: vec!["time".into(), "u_time".into(), "iTime".into()],
        }
    }
}

/// An RGBA colour; written `[r, g, b]` (alpha 1) or `[r, g, b, a]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Color(pub [f32; 4]);

impl<'de> Deserialize<'de> for Color {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = Vec::<f32>::deserialize(d)?;
        match v[..] {
            [r, g, b] => Ok(Color([r, g, b, 1.0])),
            [r, g, b, a] => Ok(Color([r, g, b, a])),
            _ => Err(serde::de::Error::invalid_length(
                v.len(),
                &"a colour of 3 or 4 numbers",
            )),
        }
    }
}
