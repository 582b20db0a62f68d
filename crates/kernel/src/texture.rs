//! GL 2.1 texture objects and sampling (GL 2.1 §3.8), shared by both executors.
//!
//! Texel data is stored already expanded to RGBA `f32` per GL 2.1 table 3.20 (LUMINANCE →
//! (L, L, L, 1), …); depth textures keep the depth in R and are expanded at sampling time
//! according to `DEPTH_TEXTURE_MODE`.

use std::sync::Arc;

use crate::abi::SamplerKind;

/// The four GL 2.1 texture targets.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TextureTarget {
    D1,
    D2,
    D3,
    Cube,
}

/// Base internal formats (GL 2.1 table 3.15).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BaseFormat {
    Alpha,
    Luminance,
    LuminanceAlpha,
    Intensity,
    Rgb,
    Rgba,
    DepthComponent,
}

/// `TEXTURE_WRAP_S/T/R` values.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Wrap {
    Repeat,
    Clamp,
    ClampToEdge,
    ClampToBorder,
    MirroredRepeat,
}

/// `TEXTURE_MIN_FILTER` values.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MinFilter {
    Nearest,
    Linear,
    NearestMipmapNearest,
    LinearMipmapNearest,
    NearestMipmapLinear,
    LinearMipmapLinear,
}

/// `TEXTURE_MAG_FILTER` values.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MagFilter {
    Nearest,
    Linear,
}

/// `TEXTURE_COMPARE_FUNC` values (GL 2.1 §3.8.14).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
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

/// `DEPTH_TEXTURE_MODE` values.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum DepthMode {
    Luminance,
    Intensity,
    Alpha,
}

/// Per-texture sampler state (GL 2.1 table 6.19).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SamplerParams {
    pub min_filter: MinFilter,
    pub mag_filter: MagFilter,
    pub wrap_s: Wrap,
    pub wrap_t: Wrap,
    pub wrap_r: Wrap,
    pub border_color: [f32; 4],
    pub min_lod: f32,
    pub max_lod: f32,
    pub base_level: u32,
    pub max_level: u32,
    /// `TEXTURE_LOD_BIAS` of the texture object.
    pub lod_bias: f32,
    /// `TEXTURE_COMPARE_MODE` = `COMPARE_R_TO_TEXTURE`.
    pub compare: bool,
    pub compare_func: CompareFunc,
    pub depth_mode: DepthMode,
}

impl Default for SamplerParams {
    /// GL 2.1 initial values.
    fn default() -> Self {
        SamplerParams {
            min_filter: MinFilter::NearestMipmapLinear,
            mag_filter: MagFilter::Linear,
            wrap_s: Wrap::Repeat,
            wrap_t: Wrap::Repeat,
            wrap_r: Wrap::Repeat,
            border_color: [0.0; 4],
            min_lod: -1000.0,
            max_lod: 1000.0,
            base_level: 0,
            max_level: 1000,
            lod_bias: 0.0,
            compare: false,
            compare_func: CompareFunc::Lequal,
            depth_mode: DepthMode::Luminance,
        }
    }
}

/// One mipmap level image: `width * height * depth` texels, row-major from (s, t, r) = 0, i.e.
/// texel (i, j, k) at `(k * height + j) * width + i`.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    pub width: u32,
    pub height: u32,
    pub depth: u32,
    pub texels: Vec<[f32; 4]>,
}

/// A texture object's data and state. Immutable once shared: the GL state machine builds a new
/// `Arc<Texture>` when the application changes it.
#[derive(Clone, Debug, PartialEq)]
pub struct Texture {
    pub target: TextureTarget,
    pub format: BaseFormat,
    /// One mip chain (`levels[level]`) per face: one face, or six cube faces in GL order
    /// (+X, −X, +Y, −Y, +Z, −Z). A level never specified is `None`.
    pub faces: Vec<Vec<Option<Image>>>,
    pub params: SamplerParams,
}

/// A texture unit as shaders see it: the object bound to each target, and the unit's
/// `TEXTURE_LOD_BIAS` (texture environment).
#[derive(Clone, Debug, Default)]
pub struct TextureUnit {
    pub tex_1d: Option<Arc<Texture>>,
    pub tex_2d: Option<Arc<Texture>>,
    pub tex_3d: Option<Arc<Texture>>,
    pub tex_cube: Option<Arc<Texture>>,
    pub lod_bias: f32,
}

impl TextureUnit {
    /// The texture a sampler of `kind` reads on this unit.
    pub fn texture_for(&self, kind: SamplerKind) -> Option<&Arc<Texture>> {
        match kind {
            SamplerKind::D1 | SamplerKind::Shadow1D => self.tex_1d.as_ref(),
            SamplerKind::D2 | SamplerKind::Shadow2D => self.tex_2d.as_ref(),
            SamplerKind::D3 => self.tex_3d.as_ref(),
            SamplerKind::Cube => self.tex_cube.as_ref(),
        }
    }
}

/// How the level of detail of one quad's lookup is chosen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Lod {
    /// Fragment shaders: λ from the quad's coordinate derivatives, plus this per-lane bias
    /// (the `bias` argument of `texture2D(s, p, bias)`, 0 without it).
    Implicit { bias: [f32; 4] },
    /// `texture*Lod` and vertex-shader lookups: λ given per lane.
    Explicit([f32; 4]),
}

/// Sample one 2x2 quad (or, with [`Lod::Explicit`], any 4 lanes).
///
/// `coords[lane]` holds (s, t, r, _) after any projective divide. Layout by `kind`:
/// 1D: s; 2D: s, t; 3D: s, t, r; cube: a direction (x, y, z); shadow 1D: s and the reference
/// in r (t ignored); shadow 2D: s, t and the reference in r.
/// `unit` is `None` for a unit number out of range; an absent or incomplete texture samples
/// (0, 0, 0, 1) (GL 2.1 §3.8.10).
pub fn sample_quad(
    unit: Option<&TextureUnit>,
    kind: SamplerKind,
    coords: &[[f32; 4]; 4],
    lod: Lod,
    out: &mut [[f32; 4]; 4],
) {
    // Placeholder until the sampling module lands: every lookup reads as incomplete.
    let _ = (unit, kind, coords, lod);
    *out = [[0.0, 0.0, 0.0, 1.0]; 4];
}
