//! Texture completeness (GL 2.1 §3.8.10): an absent or incomplete texture samples
//! (0, 0, 0, 1) (§3.11.2), and malformed texture data never panics.

mod support;

use support::*;
use vitrail_kernel::SamplerKind;
use vitrail_kernel::texture::{
    BaseFormat, INCOMPLETE_TEXEL, Image, Lod, MagFilter, MinFilter, SamplerParams, Texture,
    TextureTarget, TextureUnit, Wrap, sample_quad,
};

const D2: SamplerKind = SamplerKind::D2;
const C: [f32; 4] = [0.3, 0.6, 0.0, 0.0];
const GREEN: [f32; 4] = [0.0, 1.0, 0.0, 1.0];

fn solid(w: u32, h: u32) -> Image {
    image(w, h, 1, |_, _, _| GREEN)
}

fn full_chain() -> Vec<Option<Image>> {
    (0..4).map(|l| Some(solid(8 >> l, 8 >> l))).collect()
}

fn unit2d(levels: Vec<Option<Image>>, p: SamplerParams) -> TextureUnit {
    let tex = Texture {
        target: TextureTarget::D2,
        format: BaseFormat::Rgba,
        faces: vec![levels],
        params: p,
    };
    unit_with(D2, tex)
}

fn mip() -> SamplerParams {
    params(
        MinFilter::LinearMipmapLinear,
        MagFilter::Linear,
        Wrap::Repeat,
    )
}

fn lin() -> SamplerParams {
    params(MinFilter::Linear, MagFilter::Linear, Wrap::Repeat)
}

#[test]
fn no_unit_or_no_texture_is_incomplete() {
    let mut out = [[9.0; 4]; 4];
    sample_quad(None, D2, &[C; 4], Lod::Explicit([0.0; 4]), &mut out);
    assert_eq!(out, [[0.0, 0.0, 0.0, 1.0]; 4], "unit out of range");
    let empty = TextureUnit::default();
    assert_eq!(at(&empty, D2, C, 0.0), INCOMPLETE_TEXEL, "nothing bound");
    // A 2D texture bound does not serve a 3D sampler of the same unit.
    let u = unit2d(full_chain(), mip());
    assert_eq!(
        at(&u, SamplerKind::D3, C, 0.0),
        INCOMPLETE_TEXEL,
        "3D sampler, 2D texture"
    );
    assert_eq!(at(&u, D2, C, 0.0), GREEN, "complete chain");
}

#[test]
fn mipmap_filters_need_the_whole_chain() {
    // Only the base level: incomplete under a mipmap filter, complete under LINEAR.
    let base_only = vec![Some(solid(8, 8))];
    assert_eq!(
        at(&unit2d(base_only.clone(), mip()), D2, C, 0.0),
        INCOMPLETE_TEXEL,
        "mip, base only"
    );
    assert_eq!(
        at(&unit2d(base_only, lin()), D2, C, 0.0),
        GREEN,
        "linear, base only"
    );
    // A hole in the chain.
    let mut holed = full_chain();
    holed[2] = None;
    assert_eq!(
        at(&unit2d(holed.clone(), mip()), D2, C, 0.0),
        INCOMPLETE_TEXEL,
        "hole at 2"
    );
    assert_eq!(
        at(&unit2d(holed, lin()), D2, C, 3.0),
        GREEN,
        "hole at 2, linear"
    );
    // A level of the wrong size (3x4 instead of 4x4).
    let mut wrong = full_chain();
    wrong[1] = Some(solid(3, 4));
    assert_eq!(
        at(&unit2d(wrong, mip()), D2, C, 0.0),
        INCOMPLETE_TEXEL,
        "wrong size"
    );
    // Non-square chains halve each dimension down to 1: 8x2 → 4x1 → 2x1 → 1x1.
    let rect = vec![
        Some(solid(8, 2)),
        Some(solid(4, 1)),
        Some(solid(2, 1)),
        Some(solid(1, 1)),
    ];
    assert_eq!(at(&unit2d(rect, mip()), D2, C, 2.0), GREEN, "8x2 chain");
    let rect_bad = vec![
        Some(solid(8, 2)),
        Some(solid(4, 1)),
        Some(solid(2, 0)),
        Some(solid(1, 1)),
    ];
    assert_eq!(
        at(&unit2d(rect_bad, mip()), D2, C, 2.0),
        INCOMPLETE_TEXEL,
        "8x2 chain, 2x0"
    );
}

#[test]
fn base_and_max_level_decide_which_levels_are_needed() {
    // max_level 1: levels 0 and 1 suffice (q = min(p, level_max)).
    let mut p = mip();
    p.max_level = 1;
    let short = vec![Some(solid(8, 8)), Some(solid(4, 4))];
    assert_eq!(at(&unit2d(short, p), D2, C, 5.0), GREEN, "max_level 1");
    // base_level 1: level 0 may be absent.
    let mut p = mip();
    p.base_level = 1;
    let mut chain = full_chain();
    chain[0] = None;
    assert_eq!(at(&unit2d(chain, p), D2, C, 0.0), GREEN, "base_level 1");
    // base_level > max_level: incomplete for mipmapping, fine for LINEAR.
    let mut p = mip();
    p.base_level = 2;
    p.max_level = 1;
    assert_eq!(
        at(&unit2d(full_chain(), p), D2, C, 0.0),
        INCOMPLETE_TEXEL,
        "base > max, mip"
    );
    p.min_filter = MinFilter::Linear;
    assert_eq!(
        at(&unit2d(full_chain(), p), D2, C, 0.0),
        GREEN,
        "base > max, linear"
    );
    // base_level past the chain.
    let mut p = lin();
    p.base_level = 9;
    assert_eq!(
        at(&unit2d(full_chain(), p), D2, C, 0.0),
        INCOMPLETE_TEXEL,
        "base past chain"
    );
}

#[test]
fn malformed_images_are_incomplete_not_panics() {
    let zero = vec![Some(Image {
        width: 0,
        height: 4,
        depth: 1,
        texels: vec![],
    })];
    assert_eq!(
        at(&unit2d(zero, lin()), D2, C, 0.0),
        INCOMPLETE_TEXEL,
        "zero width"
    );
    let short = vec![Some(Image {
        width: 4,
        height: 4,
        depth: 1,
        texels: vec![GREEN; 15],
    })];
    assert_eq!(
        at(&unit2d(short, lin()), D2, C, 0.0),
        INCOMPLETE_TEXEL,
        "15 texels for 4x4"
    );
    // A mip level (not the base) with too few texels.
    let mut chain = full_chain();
    chain[2] = Some(Image {
        width: 2,
        height: 2,
        depth: 1,
        texels: vec![GREEN; 3],
    });
    assert_eq!(
        at(&unit2d(chain, mip()), D2, C, 2.0),
        INCOMPLETE_TEXEL,
        "3 texels for 2x2 level"
    );
    let no_faces = Texture {
        target: TextureTarget::D2,
        format: BaseFormat::Rgba,
        faces: vec![],
        params: lin(),
    };
    assert_eq!(
        at(&unit_with(D2, no_faces), D2, C, 0.0),
        INCOMPLETE_TEXEL,
        "no faces"
    );
    // A 3D lookup needs depth > 0; a 1D lookup ignores height.
    let flat = Texture {
        target: TextureTarget::D3,
        format: BaseFormat::Rgba,
        faces: vec![vec![Some(Image {
            width: 2,
            height: 2,
            depth: 0,
            texels: vec![GREEN; 4],
        })]],
        params: lin(),
    };
    assert_eq!(
        at(&unit_with(SamplerKind::D3, flat), SamplerKind::D3, C, 0.0),
        INCOMPLETE_TEXEL,
        "depth 0"
    );
    let line = Texture {
        target: TextureTarget::D1,
        format: BaseFormat::Rgba,
        faces: vec![vec![Some(Image {
            width: 4,
            height: 0,
            depth: 0,
            texels: vec![GREEN; 4],
        })]],
        params: lin(),
    };
    assert_eq!(
        at(&unit_with(SamplerKind::D1, line), SamplerKind::D1, C, 0.0),
        GREEN,
        "1D, height 0"
    );
}

fn cube(faces: Vec<Vec<Option<Image>>>, p: SamplerParams) -> TextureUnit {
    let tex = Texture {
        target: TextureTarget::Cube,
        format: BaseFormat::Rgba,
        faces,
        params: p,
    };
    unit_with(SamplerKind::Cube, tex)
}

#[test]
fn cube_completeness() {
    let dir = [0.2, 0.1, 1.0, 0.0];
    let face = || vec![Some(solid(4, 4)), Some(solid(2, 2)), Some(solid(1, 1))];
    assert_eq!(
        at(&cube(vec![face(); 6], mip()), SamplerKind::Cube, dir, 0.0),
        GREEN,
        "complete"
    );
    assert_eq!(
        at(&cube(vec![face(); 5], lin()), SamplerKind::Cube, dir, 0.0),
        INCOMPLETE_TEXEL,
        "5 faces"
    );
    // Faces must be square and all the same size.
    let rect = vec![vec![Some(solid(4, 2))]; 6];
    assert_eq!(
        at(&cube(rect, lin()), SamplerKind::Cube, dir, 0.0),
        INCOMPLETE_TEXEL,
        "non-square"
    );
    let mut mixed = vec![face(); 6];
    mixed[3] = vec![Some(solid(2, 2)), Some(solid(1, 1))];
    assert_eq!(
        at(&cube(mixed, lin()), SamplerKind::Cube, dir, 0.0),
        INCOMPLETE_TEXEL,
        "face sizes differ"
    );
    // Cube mipmap completeness: one face missing level 1.
    let mut holed = vec![face(); 6];
    holed[5][1] = None;
    assert_eq!(
        at(&cube(holed.clone(), mip()), SamplerKind::Cube, dir, 0.0),
        INCOMPLETE_TEXEL,
        "face 5 hole"
    );
    assert_eq!(
        at(&cube(holed, lin()), SamplerKind::Cube, dir, 0.0),
        GREEN,
        "face 5 hole, linear"
    );
}
