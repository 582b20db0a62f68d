//! Texture completeness (GL 2.1 §3.8.10).
//!
//! [`check`] walks at most one mip chain per face (≤ 15 levels for 16k textures). Its result,
//! without borrows, is a [`Shape`]; the texture unit memoises it per bound texture object
//! (`super::cache`), and [`Levels::from_shape`] rebuilds the level table from it in O(1). A
//! texture the check refuses samples (0, 0, 0, 1).

use super::{Image, Texture};
use crate::abi::SamplerKind;

/// Texel-space dimensionality of a sampler type: 1D, 2D (also each cube face) or 3D.
#[inline]
pub(super) fn dims_of(kind: SamplerKind) -> usize {
    match kind {
        SamplerKind::D1 | SamplerKind::Shadow1D => 1,
        SamplerKind::D2 | SamplerKind::Shadow2D | SamplerKind::Cube => 2,
        SamplerKind::D3 => 3,
    }
}

/// A level image viewed with the dimensionality of the lookup: the unused dimensions are 1, so
/// a 1D lookup reads row 0 of its image whatever its `height`.
#[derive(Clone, Copy)]
pub(super) struct LevelView<'a> {
    pub(super) texels: &'a [[f32; 4]],
    pub(super) width: i32,
    pub(super) height: i32,
    pub(super) depth: i32,
    /// Whether the lookup uses t (2D, 3D, cube) and r (3D): an unused coordinate is never
    /// wrapped or filtered, so it cannot reach a border texel.
    pub(super) uses_t: bool,
    pub(super) uses_r: bool,
    /// Row stride in texels (the image's own width) and slice stride (width × height).
    row: usize,
    slice: usize,
}

impl<'a> LevelView<'a> {
    /// The view of `img` for a `dims`-dimensional lookup, or `None` if the image has a zero
    /// used dimension or fewer texels than its dimensions say (both make the texture incomplete
    /// rather than panic later).
    fn new(img: &'a Image, dims: usize) -> Option<Self> {
        let w = img.width as u64;
        let h = if dims >= 2 { img.height as u64 } else { 1 };
        let d = if dims >= 3 { img.depth as u64 } else { 1 };
        if w == 0 || h == 0 || d == 0 || w > i32::MAX as u64 || h > i32::MAX as u64 {
            return None;
        }
        // Index of the last texel a lookup may touch: ((d-1)*H + (h-1))*W + (w-1) with the
        // image's own strides.
        let row = w;
        let slice = w * img.height.max(1) as u64;
        let last = (d - 1) * slice + (h - 1) * row + (w - 1);
        if last >= img.texels.len() as u64 || d > i32::MAX as u64 {
            return None;
        }
        Some(LevelView {
            texels: &img.texels,
            width: w as i32,
            height: h as i32,
            depth: d as i32,
            uses_t: dims >= 2,
            uses_r: dims >= 3,
            row: row as usize,
            slice: slice as usize,
        })
    }

    /// The view of an image `check` has validated with [`LevelView::new`].
    #[inline]
    fn trusted(img: &'a Image, dims: usize) -> Self {
        let w = img.width as usize;
        LevelView {
            texels: &img.texels,
            width: img.width as i32,
            height: if dims >= 2 { img.height as i32 } else { 1 },
            depth: if dims >= 3 { img.depth as i32 } else { 1 },
            uses_t: dims >= 2,
            uses_r: dims >= 3,
            row: w,
            slice: w * img.height.max(1) as usize,
        }
    }

    /// Texels per row (the image's own width).
    #[inline(always)]
    pub(super) fn row(&self) -> usize {
        self.row
    }

    /// The texel at integer coordinates, or `None` outside the image (a border texel: the
    /// caller substitutes `TEXTURE_BORDER_COLOR`, GL 2.1 §3.8.8).
    #[inline]
    pub(super) fn texel(&self, i: i32, j: i32, k: i32) -> Option<&'a [f32; 4]> {
        // One unsigned compare per axis catches both i < 0 and i ≥ width.
        if i as u32 >= self.width as u32
            || j as u32 >= self.height as u32
            || k as u32 >= self.depth as u32
        {
            return None;
        }
        // In range by the check above and the length check of `new`.
        self.texels
            .get(k as usize * self.slice + j as usize * self.row + i as usize)
    }

    /// (w_t, h_t, d_t) of GL 2.1 §3.8.8 for the used dimensions, 0 for the others (so they add
    /// nothing to ρ).
    #[inline]
    pub(super) fn scale(&self, dims: usize) -> [f32; 3] {
        [
            self.width as f32,
            if dims >= 2 { self.height as f32 } else { 0.0 },
            if dims >= 3 { self.depth as f32 } else { 0.0 },
        ]
    }

    fn extent(&self) -> (i32, i32, i32) {
        (self.width, self.height, self.depth)
    }
}

/// The usable levels of a complete texture: `base` (level_base) to `q` (GL 2.1 §3.8.9,
/// q = min(p, level_max)); `q == base` when the minification filter needs no mipmaps.
/// Views are rebuilt on demand (a few bounds checks) rather than stored, so a lookup does not
/// initialise a table per quad.
pub(super) struct Levels<'a> {
    pub(super) base: usize,
    pub(super) q: usize,
    /// Dimensionality of the lookup (1, 2 or 3; cube faces are 2).
    pub(super) dims: usize,
    tex: &'a Texture,
    /// Face 0's base level, the one magnification and non-mipmap filters read.
    base0: LevelView<'a>,
}

/// What [`check`] found for one texture and lookup dimensionality, owning nothing: the usable
/// levels `base..=q` and the dimensionality. Only meaningful for the texture it was computed on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Shape {
    pub(super) base: usize,
    pub(super) q: usize,
    pub(super) dims: usize,
}

impl<'a> Levels<'a> {
    /// What [`check`] found, to be memoised.
    pub(super) fn shape(&self) -> Shape {
        Shape {
            base: self.base,
            q: self.q,
            dims: self.dims,
        }
    }

    /// The levels of `tex` as a [`check`] of the same texture found them (`shape`), without
    /// re-validating: every level in base..=q was checked then and the texture is immutable
    /// while shared. Still total: a missing base image views as one (0, 0, 0, 1) texel.
    #[inline]
    pub(super) fn from_shape(tex: &'a Texture, shape: Shape) -> Self {
        let base0 = tex
            .faces
            .first()
            .and_then(|chain| chain.get(shape.base))
            .and_then(Option::as_ref)
            .map(|img| LevelView::trusted(img, shape.dims))
            .unwrap_or_else(unreachable_view);
        Levels {
            base: shape.base,
            q: shape.q,
            dims: shape.dims,
            tex,
            base0,
        }
    }

    /// The view of `level` (clamped to base..=q) of `face`.
    #[inline]
    pub(super) fn image(&self, face: usize, level: usize) -> LevelView<'a> {
        if face == 0 && level <= self.base {
            return self.base0;
        }
        let level = level.clamp(self.base, self.q);
        let view = self
            .tex
            .faces
            .get(face)
            .and_then(|chain| chain.get(level))
            .and_then(Option::as_ref)
            .map(|img| LevelView::trusted(img, self.dims));
        // `check` validated every face and level in base..=q (dimensions and texel count), so
        // this is always `Some` and the view needs no second validation (and `texel` is bounds
        // checked anyway); the fallback keeps the function total instead of panicking.
        view.unwrap_or_else(unreachable_view)
    }
}

#[cold]
fn unreachable_view<'a>() -> LevelView<'a> {
    static EMPTY: [[f32; 4]; 1] = [[0.0, 0.0, 0.0, 1.0]];
    LevelView {
        texels: &EMPTY,
        width: 1,
        height: 1,
        depth: 1,
        uses_t: false,
        uses_r: false,
        row: 1,
        slice: 1,
    }
}

/// The usable levels of `tex` sampled as `kind`, or `None` if the texture is incomplete
/// (GL 2.1 §3.8.10):
///
/// * the base level must exist with positive dimensions (cube maps: all six faces, square,
///   equal sizes — "cube complete");
/// * if the minification filter needs mipmaps: `level_base ≤ level_max`, and every level
///   base+1..=q of every face exists with dimensions max(1, ⌊size_base / 2^(i−base)⌋)
///   ("mipmap complete" / "cube mipmap complete").
///
/// All levels share the texture's one `format`, so format consistency holds by construction.
pub(super) fn check(tex: &Texture, kind: SamplerKind) -> Option<Levels<'_>> {
    let dims = dims_of(kind);
    let n_faces = if kind == SamplerKind::Cube { 6 } else { 1 };
    if tex.faces.len() < n_faces {
        return None;
    }
    let params = &tex.params;
    let base = params.base_level as usize;

    let base_view = |face: usize| -> Option<LevelView<'_>> {
        let img = tex.faces[face].get(base)?.as_ref()?;
        LevelView::new(img, dims)
    };
    let first = base_view(0)?;
    let (w, h, d) = first.extent();
    let mut levels = Levels {
        base,
        q: base,
        dims,
        tex,
        base0: first,
    };
    if n_faces == 6 && w != h {
        return None;
    }
    for face in 1..n_faces {
        let v = base_view(face)?;
        if v.extent() != (w, h, d) {
            return None;
        }
    }
    if !params.min_filter.needs_mipmaps() {
        return Some(levels);
    }

    if params.base_level > params.max_level {
        return None;
    }
    // p = ⌊log2(max size)⌋ + level_base (GL 2.1 §3.8.9).
    let max_size = w.max(h).max(d) as u32;
    let p = base + (31 - max_size.leading_zeros()) as usize;
    let q = p.min(params.max_level as usize);
    // This loop runs per quad for every mipmapped lookup, so it checks exactly what
    // `LevelView::new` would, with plain compares: the size of each used dimension, and
    // enough texels for them (unused dimensions count 1, as in `LevelView`).
    let chains = tex.faces.get(..n_faces)?;
    for chain in chains {
        let levels_needed = chain.get(base + 1..=q)?;
        for (k, img) in (1u32..).zip(levels_needed) {
            let img = img.as_ref()?;
            let (ew, eh, ed) = (
                (w >> k).max(1) as u32,
                (h >> k).max(1) as u32,
                (d >> k).max(1) as u32,
            );
            let eh_used = if dims >= 2 { eh } else { 1 };
            let ed_used = if dims >= 3 { ed } else { 1 };
            if img.width != ew
                || (dims >= 2 && img.height != eh)
                || (dims >= 3 && img.depth != ed)
                || (img.texels.len() as u64) < ew as u64 * eh_used as u64 * ed_used as u64
            {
                return None;
            }
        }
    }
    levels.q = q;
    Some(levels)
}
