//! Base-format conversion (GL 2.1 table 3.20) and mipmap generation (GL 2.1 §3.8.8,
//! `GENERATE_MIPMAP`), helpers for the GL crate that builds [`Texture`](super::Texture)s.

use super::{BaseFormat, Image};

/// The stored RGBA of an incoming RGBA value for a texture of base format `format` (GL 2.1
/// table 3.20, with L and I taken from R as table 3.15 assigns them): ALPHA (0, 0, 0, A),
/// LUMINANCE (L, L, L, 1), LUMINANCE_ALPHA (L, L, L, A), INTENSITY (I, I, I, I), RGB (R, G, B, 1),
/// RGBA unchanged, DEPTH_COMPONENT (D, 0, 0, 1) with D = R (expanded again at sampling time per
/// `DEPTH_TEXTURE_MODE`).
#[inline]
pub fn expand_texel(format: BaseFormat, rgba_in: [f32; 4]) -> [f32; 4] {
    let [r, g, b, a] = rgba_in;
    match format {
        BaseFormat::Alpha => [0.0, 0.0, 0.0, a],
        BaseFormat::Luminance => [r, r, r, 1.0],
        BaseFormat::LuminanceAlpha => [r, r, r, a],
        BaseFormat::Intensity => [r, r, r, r],
        BaseFormat::Rgb => [r, g, b, 1.0],
        BaseFormat::Rgba => [r, g, b, a],
        BaseFormat::DepthComponent => [r, 0.0, 0.0, 1.0],
    }
}

/// The mip levels derived from `base` by `GENERATE_MIPMAP` (GL 2.1 §3.8.8): levels base+1,
/// base+2, … down to 1×1×1, each dimension max(1, ⌊previous / 2⌋) (so a 1D image, height and
/// depth 1, stays 1D). The base level itself is **not** included; an image that is already
/// 1×1×1, has a zero dimension or too few texels gives an empty list.
///
/// Each level is a box filter of the previous one (GL recommends a box filter): texel (i, j, k)
/// averages source texels 2i..2i+1 × 2j..2j+1 × 2k..2k+1 along the dimensions that halve; for
/// an odd size the last source row/column is dropped, as Mesa's software path does.
pub fn build_mipmaps(base: &Image) -> Vec<Image> {
    let (w, h, d) = (
        base.width as usize,
        base.height as usize,
        base.depth as usize,
    );
    let mut levels = Vec::new();
    if w == 0 || h == 0 || d == 0 || w.saturating_mul(h).saturating_mul(d) > base.texels.len() {
        return levels;
    }
    loop {
        let next = {
            let prev = levels.last().unwrap_or(base);
            if prev.width <= 1 && prev.height <= 1 && prev.depth <= 1 {
                break;
            }
            halve(prev)
        };
        levels.push(next);
    }
    levels
}

fn halve(src: &Image) -> Image {
    let (sw, sh, sd) = (src.width as usize, src.height as usize, src.depth as usize);
    let (w, h, d) = ((sw / 2).max(1), (sh / 2).max(1), (sd / 2).max(1));
    // Taps per dimension: 2 where the size halves, 1 where it is already 1.
    let (nx, ny, nz) = (
        if sw > 1 { 2 } else { 1 },
        if sh > 1 { 2 } else { 1 },
        if sd > 1 { 2 } else { 1 },
    );
    let inv = 1.0 / (nx * ny * nz) as f32;
    let mut texels = Vec::with_capacity(w * h * d);
    for k in 0..d {
        for j in 0..h {
            for i in 0..w {
                let mut sum = [0.0f32; 4];
                for dz in 0..nz {
                    for dy in 0..ny {
                        for dx in 0..nx {
                            let idx = ((k * nz + dz) * sh + (j * ny + dy)) * sw + (i * nx + dx);
                            let t = src.texels.get(idx).copied().unwrap_or([0.0; 4]);
                            for c in 0..4 {
                                sum[c] += t[c];
                            }
                        }
                    }
                }
                texels.push(sum.map(|v| v * inv));
            }
        }
    }
    Image {
        width: w as u32,
        height: h as u32,
        depth: d as u32,
        texels,
    }
}
