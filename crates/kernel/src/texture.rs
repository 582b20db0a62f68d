//! GL 2.1 texture objects and sampling (GL 2.1 §3.8), shared by both executors.
//!
//! Texel data is stored already expanded to RGBA `f32` per GL 2.1 table 3.20 (LUMINANCE →
//! (L, L, L, 1), …, see [`expand_texel`]); depth textures keep the depth in R and are expanded at
//! sampling time according to `DEPTH_TEXTURE_MODE`.
//!
//! The sampling path of one quad: completeness ([`complete`], §3.8.10) → level of detail
//! ([`lod`], §3.8.8) → per lane the magnification/minification choice and level selection
//! (§3.8.9) → wrap and filter on one level ([`filter`], §3.8.7–3.8.8) → shadow comparison and
//! depth-texture expansion (§3.8.14). Cube maps first pick a face per lane ([`cube`], §3.8.6).
//!
//! What depends on the texture alone (completeness, level sizes) is memoised per unit and
//! bound texture ([`cache`]). 1D/2D lookups with REPEAT or CLAMP_TO_EDGE, no comparison and one
//! level choice for the quad take a four-lane path ([`fast`]) that computes the same values bit
//! for bit; everything else, and [`sample_quad_reference`] always, takes the general path
//! above, which is the oracle the fast one is tested against.

mod cache;
mod complete;
mod cube;
mod fast;
mod filter;
mod format;
mod lanes;
mod lod;

use std::sync::Arc;

use crate::abi::SamplerKind;

pub use cache::UnitCache;
pub use format::{build_mipmaps, expand_texel};

/// `MAX_TEXTURE_LOD_BIAS` (GL 2.1 §3.8.8): the sum of the object, unit and shader biases is
/// clamped to ±this value. 16 is llvmpipe's value.
pub const MAX_TEXTURE_LOD_BIAS: f32 = 16.0;

/// What an absent or incomplete texture samples as (GL 2.1 §3.11.2, "Texture Access").
pub const INCOMPLETE_TEXEL: [f32; 4] = [0.0, 0.0, 0.0, 1.0];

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
///
/// Build it with `..TextureUnit::default()` for the fields you do not set: `cache` memoises
/// per bound texture what lookups derive from the texture alone (completeness, level sizes) and
/// is checked against the bound object on every lookup, so the texture fields may be assigned
/// freely, before or after sampling.
#[derive(Clone, Debug, Default)]
pub struct TextureUnit {
    pub tex_1d: Option<Arc<Texture>>,
    pub tex_2d: Option<Arc<Texture>>,
    pub tex_3d: Option<Arc<Texture>>,
    pub tex_cube: Option<Arc<Texture>>,
    pub lod_bias: f32,
    pub cache: UnitCache,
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
    /// `texture*Lod` and vertex-shader lookups: λ given per lane, used in place of log2 ρ
    /// (GL 2.1 §2.15.4, §3.8.8); the object and unit `lod_bias` are still added. A vertex
    /// shader's lookup without `Lod` has no derivatives: pass `Explicit([0.0; 4])`.
    Explicit([f32; 4]),
}

/// Sample one 2x2 quad (or, with [`Lod::Explicit`], any 4 lanes).
///
/// `coords[lane]` holds (s, t, r, _) after any projective divide. Layout by `kind`:
/// 1D: s; 2D: s, t; 3D: s, t, r; cube: a direction (x, y, z); shadow 1D: s and the reference
/// in r (t ignored); shadow 2D: s, t and the reference in r.
/// `unit` is `None` for a unit number out of range; an absent or incomplete texture samples
/// (0, 0, 0, 1) (GL 2.1 §3.8.10).
///
/// With [`Lod::Implicit`] the scale factor ρ is computed **once per quad** from lane 0's
/// differences (lanes 1 − 0 for x, 2 − 0 for y), as llvmpipe and GPUs do; the shader bias is
/// still applied per lane. Nothing panics on odd input: a non-finite coordinate (NaN, ±∞)
/// reads as 0 and a NaN level of detail as `min_lod`.
pub fn sample_quad(
    unit: Option<&TextureUnit>,
    kind: SamplerKind,
    coords: &[[f32; 4]; 4],
    lod: Lod,
    out: &mut [[f32; 4]; 4],
) {
    let Some(unit) = unit else {
        *out = [INCOMPLETE_TEXEL; 4];
        return;
    };
    let Some(tex) = unit.texture_for(kind) else {
        *out = [INCOMPLETE_TEXEL; 4];
        return;
    };
    // The memoised info of this texture, or (the unit's slot holds another texture) derived
    // afresh for this call.
    let fresh;
    let info = match unit.cache.get(tex, kind) {
        Some(info) => info,
        None => {
            fresh = cache::Info::new(tex, kind);
            &fresh
        }
    };
    let Some(shape) = info.shape else {
        *out = [INCOMPLETE_TEXEL; 4];
        return;
    };
    if let Some(plan) = &info.fast
        && !compares(tex, kind)
        && plan.sample_quad(tex, unit.lod_bias, coords, lod, out)
    {
        if tex.format == BaseFormat::DepthComponent {
            for texel in out.iter_mut() {
                *texel = depth_texel(tex.params.depth_mode, texel[0]);
            }
        }
        return;
    }
    let levels = complete::Levels::from_shape(tex, shape);
    if kind == SamplerKind::Cube {
        cube::sample_quad(tex, &levels, unit.lod_bias, coords, lod, out);
        return;
    }
    sample_levels(tex, &levels, unit.lod_bias, kind, coords, lod, out);
}

/// Whether a lookup of `tex` as `kind` is a depth comparison (GL 2.1 §3.8.14): a shadow
/// sampler on a depth texture with `COMPARE_R_TO_TEXTURE`.
#[inline]
fn compares(tex: &Texture, kind: SamplerKind) -> bool {
    matches!(kind, SamplerKind::Shadow1D | SamplerKind::Shadow2D)
        && tex.format == BaseFormat::DepthComponent
        && tex.params.compare
}

/// [`sample_quad`] through the general path only, completeness checked on the call: the oracle
/// the fast path and the memoised texture info are tested against. Same contract as
/// [`sample_quad`]; slower.
pub fn sample_quad_reference(
    unit: Option<&TextureUnit>,
    kind: SamplerKind,
    coords: &[[f32; 4]; 4],
    lod: Lod,
    out: &mut [[f32; 4]; 4],
) {
    let Some(unit) = unit else {
        *out = [INCOMPLETE_TEXEL; 4];
        return;
    };
    let Some(tex) = unit.texture_for(kind) else {
        *out = [INCOMPLETE_TEXEL; 4];
        return;
    };
    let Some(levels) = complete::check(tex, kind) else {
        *out = [INCOMPLETE_TEXEL; 4];
        return;
    };
    if kind == SamplerKind::Cube {
        cube::sample_quad(tex, &levels, unit.lod_bias, coords, lod, out);
        return;
    }
    sample_levels(tex, &levels, unit.lod_bias, kind, coords, lod, out);
}

/// A 1D, 2D, 3D or shadow lookup of a complete texture through the general path.
fn sample_levels(
    tex: &Texture,
    levels: &complete::Levels<'_>,
    unit_bias: f32,
    kind: SamplerKind,
    coords: &[[f32; 4]; 4],
    lod: Lod,
    out: &mut [[f32; 4]; 4],
) {
    let dims = levels.dims;
    // Coordinates actually used: 1D ignores t (and a shadow 1D lookup's t), 2D ignores r.
    let mut stp = [[0.0f32; 3]; 4];
    for (lane, c) in coords.iter().enumerate() {
        stp[lane] = [
            c[0],
            if dims >= 2 { c[1] } else { 0.0 },
            if dims >= 3 { c[2] } else { 0.0 },
        ];
    }
    let base = levels.image(0, levels.base);
    let lambdas = lod::lambdas(lod, &stp, base.scale(dims), &tex.params, unit_bias);
    let refs =
        compares(tex, kind).then(|| [coords[0][2], coords[1][2], coords[2][2], coords[3][2]]);
    filter::sample_lanes(tex, levels, [0; 4], lambdas, &stp, refs, out);
    if tex.format == BaseFormat::DepthComponent {
        for texel in out.iter_mut() {
            *texel = depth_texel(tex.params.depth_mode, texel[0]);
        }
    }
}

/// The `DEPTH_TEXTURE_MODE` expansion of a depth value or comparison result (GL 2.1 §3.8.14,
/// table 3.20).
#[inline]
fn depth_texel(mode: DepthMode, d: f32) -> [f32; 4] {
    match mode {
        DepthMode::Luminance => [d, d, d, 1.0],
        DepthMode::Intensity => [d, d, d, d],
        DepthMode::Alpha => [0.0, 0.0, 0.0, d],
    }
}

impl MinFilter {
    /// Whether the filter reads more than the base level (GL 2.1 §3.8.10: only then does
    /// completeness need the whole mip chain).
    #[inline]
    pub fn needs_mipmaps(self) -> bool {
        !matches!(self, MinFilter::Nearest | MinFilter::Linear)
    }
}

/// What a specialised lookup may assume about the texture a sampler reads (the "texture
/// class" of a JIT specialisation key): nothing (`General`), that it is absent or incomplete
/// (`Incomplete`), or that the four-lane fast path covers it (`Fast`). The specialised entries
/// ([`sample_quad_soa_incomplete`], [`sample_quad_soa_fast`]) check the assumption cheaply
/// and take the general path when it does not hold, so a stale class costs time, never
/// correctness.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TexClass {
    Incomplete,
    Fast,
    General,
}

/// The class of the texture a sampler of `kind` reads on `unit` (`None`: a unit number out of
/// range, which samples as incomplete). Fills the unit's cache slot as a lookup would.
pub fn texture_class(unit: Option<&TextureUnit>, kind: SamplerKind) -> TexClass {
    let Some(unit) = unit else {
        return TexClass::Incomplete;
    };
    let Some(tex) = unit.texture_for(kind) else {
        return TexClass::Incomplete;
    };
    let fresh;
    let info = match unit.cache.get(tex, kind) {
        Some(info) => info,
        None => {
            fresh = cache::Info::new(tex, kind);
            &fresh
        }
    };
    if info.shape.is_none() {
        TexClass::Incomplete
    } else if info.fast.is_some() && !compares(tex, kind) {
        TexClass::Fast
    } else {
        TexClass::General
    }
}

/// The four lanes' texels `aos[lane]` into SoA `out[comp * 4 + lane]`.
#[inline(always)]
fn to_soa(aos: &[[f32; 4]; 4], out: &mut [f32; 16]) {
    for (lane, texel) in aos.iter().enumerate() {
        for (comp, v) in texel.iter().enumerate() {
            out[comp * 4 + lane] = *v;
        }
    }
}

/// [`sample_quad`] on SoA buffers: `coords[comp * 4 + lane]` in, `out[comp * 4 + lane]` out
/// (the layout of the JIT's lane values). Same results bit for bit.
pub fn sample_quad_soa(
    unit: Option<&TextureUnit>,
    kind: SamplerKind,
    coords: &[f32; 16],
    lod: Lod,
    out: &mut [f32; 16],
) {
    let mut c = [[0.0f32; 4]; 4];
    for (lane, cl) in c.iter_mut().enumerate() {
        for (comp, v) in cl.iter_mut().enumerate() {
            *v = coords[comp * 4 + lane];
        }
    }
    let mut o = [[0.0f32; 4]; 4];
    sample_quad(unit, kind, &c, lod, &mut o);
    to_soa(&o, out);
}

/// [`sample_quad_soa`] for a lookup classed [`TexClass::Incomplete`]: (0, 0, 0, 1) after
/// checking that the texture is indeed absent or incomplete (else the general entry).
#[inline(always)]
pub fn sample_quad_soa_incomplete(
    unit: &TextureUnit,
    kind: SamplerKind,
    coords: &[f32; 16],
    lod: Lod,
    out: &mut [f32; 16],
) {
    let incomplete = match unit.texture_for(kind) {
        None => true,
        Some(tex) => matches!(unit.cache.get(tex, kind), Some(info) if info.shape.is_none()),
    };
    if incomplete {
        to_soa(&[INCOMPLETE_TEXEL; 4], out);
    } else {
        sample_quad_soa(Some(unit), kind, coords, lod, out);
    }
}

/// [`sample_quad_soa`] for a lookup classed [`TexClass::Fast`]: straight to the four-lane
/// path from the SoA coordinates into `out` (no completeness or comparison decisions beyond
/// checking the class still holds: the unit's memoised plan is there and `kind` does not
/// compare). Meant to be inlined with a constant `kind`. Falls back to the general entry when
/// the class does not hold or the quad's lanes need different levels.
#[inline(always)]
pub fn sample_quad_soa_fast(
    unit: &TextureUnit,
    kind: SamplerKind,
    coords: &[f32; 16],
    lod: Lod,
    out: &mut [f32; 16],
) {
    if let Some(tex) = unit.texture_for(kind)
        && let Some(info) = unit.cache.get(tex, kind)
        && let Some(plan) = &info.fast
        && !compares(tex, kind)
    {
        let s: &[f32; 4] = coords[0..4].try_into().unwrap_or(&[0.0; 4]);
        let t: &[f32; 4] = coords[4..8].try_into().unwrap_or(&[0.0; 4]);
        if plan.sample_quad_soa(tex, unit.lod_bias, s, t, lod, out) {
            if tex.format == BaseFormat::DepthComponent {
                depth_soa(tex.params.depth_mode, out);
            }
            return;
        }
    }
    sample_quad_soa(Some(unit), kind, coords, lod, out);
}

/// [`depth_texel`] of the depths in component 0 of SoA `out`, in place.
#[inline]
fn depth_soa(mode: DepthMode, out: &mut [f32; 16]) {
    let d: [f32; 4] = out[0..4].try_into().unwrap_or([0.0; 4]);
    let comps = match mode {
        DepthMode::Luminance => [d, d, d, [1.0; 4]],
        DepthMode::Intensity => [d, d, d, d],
        DepthMode::Alpha => [[0.0; 4], [0.0; 4], [0.0; 4], d],
    };
    for (c, v) in comps.iter().enumerate() {
        out[c * 4..c * 4 + 4].copy_from_slice(v);
    }
}
