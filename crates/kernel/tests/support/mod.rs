//! Builders shared by the texture tests: small hand-made textures and one-quad lookups.
#![allow(dead_code, unreachable_pub, reason = "each test binary uses a subset")]

use std::sync::Arc;

use vitrail_kernel::SamplerKind;
use vitrail_kernel::texture::{
    BaseFormat, Image, Lod, MagFilter, MinFilter, SamplerParams, Texture, TextureTarget,
    TextureUnit, Wrap, sample_quad,
};

/// An image whose texel (i, j, k) is `f(i, j, k)`.
pub fn image(w: u32, h: u32, d: u32, f: impl Fn(u32, u32, u32) -> [f32; 4]) -> Image {
    let mut texels = Vec::new();
    for k in 0..d {
        for j in 0..h {
            for i in 0..w {
                texels.push(f(i, j, k));
            }
        }
    }
    Image {
        width: w,
        height: h,
        depth: d,
        texels,
    }
}

/// Sampler state with the given filters and the same wrap on every axis.
pub fn params(min: MinFilter, mag: MagFilter, wrap: Wrap) -> SamplerParams {
    SamplerParams {
        min_filter: min,
        mag_filter: mag,
        wrap_s: wrap,
        wrap_t: wrap,
        wrap_r: wrap,
        ..SamplerParams::default()
    }
}

/// A one-face texture of `target` with the given levels.
pub fn texture(
    target: TextureTarget,
    format: BaseFormat,
    levels: Vec<Image>,
    params: SamplerParams,
) -> Texture {
    Texture {
        target,
        format,
        faces: vec![levels.into_iter().map(Some).collect()],
        params,
    }
}

/// A unit with `tex` bound to the target its sampler kind reads.
pub fn unit_with(kind: SamplerKind, tex: Texture) -> TextureUnit {
    let tex = Some(Arc::new(tex));
    let mut unit = TextureUnit::default();
    match kind {
        SamplerKind::D1 | SamplerKind::Shadow1D => unit.tex_1d = tex,
        SamplerKind::D2 | SamplerKind::Shadow2D => unit.tex_2d = tex,
        SamplerKind::D3 => unit.tex_3d = tex,
        SamplerKind::Cube => unit.tex_cube = tex,
    }
    unit
}

/// Four lanes all at the same coordinates, at an explicit λ.
pub fn at(unit: &TextureUnit, kind: SamplerKind, c: [f32; 4], lambda: f32) -> [f32; 4] {
    let mut out = [[f32::NAN; 4]; 4];
    sample_quad(
        Some(unit),
        kind,
        &[c; 4],
        Lod::Explicit([lambda; 4]),
        &mut out,
    );
    // The four lanes saw the same inputs: they must agree.
    for lane in 1..4 {
        assert_eq!(out[lane], out[0], "lane {lane} differs from lane 0");
    }
    out[0]
}

/// A 2x2 quad at (s, t) whose x step moves s by `dsx` and t by `dtx`, y step by `dsy`, `dty`
/// (lane 4q+i is pixel (x0 + (i & 1), y0 + (i >> 1))), sampled with implicit LOD.
pub fn quad(
    unit: &TextureUnit,
    kind: SamplerKind,
    st: [f32; 2],
    dx: [f32; 2],
    dy: [f32; 2],
    bias: [f32; 4],
) -> [[f32; 4]; 4] {
    let lane = |i: usize| {
        let (fx, fy) = ((i & 1) as f32, (i >> 1) as f32);
        [
            st[0] + fx * dx[0] + fy * dy[0],
            st[1] + fx * dx[1] + fy * dy[1],
            0.0,
            0.0,
        ]
    };
    let coords = [lane(0), lane(1), lane(2), lane(3)];
    let mut out = [[f32::NAN; 4]; 4];
    sample_quad(Some(unit), kind, &coords, Lod::Implicit { bias }, &mut out);
    out
}

/// Component-wise |a − b| ≤ tol, with a message naming what was sampled.
#[track_caller]
pub fn assert_close(got: [f32; 4], want: [f32; 4], tol: f32, what: &str) {
    for c in 0..4 {
        assert!(
            (got[c] - want[c]).abs() <= tol,
            "{what}: component {c}: got {got:?}, want {want:?} (tolerance {tol})"
        );
    }
}
