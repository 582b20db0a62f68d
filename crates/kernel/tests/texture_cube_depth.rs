//! Cube map face selection (GL 2.1 §3.8.6, table 3.21), depth textures and shadow comparison
//! (§3.8.14, DEPTH_TEXTURE_MODE per table 3.20), and the base-format expansion helper.

mod support;

use support::*;
use vitrail_kernel::SamplerKind;
use vitrail_kernel::texture::{
    BaseFormat, CompareFunc, DepthMode, Lod, MagFilter, MinFilter, SamplerParams, Texture,
    TextureTarget, TextureUnit, Wrap, expand_texel, sample_quad,
};

const CUBE: SamplerKind = SamplerKind::Cube;

/// A cube map of `size`² faces with levels down to 1x1; texel (i, j) of level L of face f is
/// (f, L, i, j).
fn cube_unit(size: u32, p: SamplerParams) -> TextureUnit {
    let faces = (0..6)
        .map(|f| {
            let mut levels = Vec::new();
            let mut s = size;
            let mut l = 0;
            loop {
                levels.push(Some(image(s, s, 1, move |i, j, _| {
                    [f as f32, l as f32, i as f32, j as f32]
                })));
                if s == 1 {
                    break;
                }
                s /= 2;
                l += 1;
            }
            levels
        })
        .collect();
    unit_with(
        CUBE,
        Texture {
            target: TextureTarget::Cube,
            format: BaseFormat::Rgba,
            faces,
            params: p,
        },
    )
}

#[test]
fn cube_face_is_the_major_axis() {
    let u = cube_unit(
        1,
        params(MinFilter::Nearest, MagFilter::Nearest, Wrap::ClampToEdge),
    );
    let cases = [
        ([1.0, 0.2, -0.3], 0.0),  // +X
        ([-1.0, 0.2, -0.3], 1.0), // −X
        ([0.1, 2.0, 0.3], 2.0),   // +Y
        ([0.1, -2.0, 0.3], 3.0),  // −Y
        ([0.1, 0.2, 3.0], 4.0),   // +Z
        ([0.1, 0.2, -3.0], 5.0),  // −Z
    ];
    for (d, face) in cases {
        let got = at(&u, CUBE, [d[0], d[1], d[2], 0.0], 0.0);
        assert_eq!(got[0], face, "direction {d:?}");
    }
}

#[test]
fn cube_face_ties_prefer_z_then_y() {
    // GL leaves ties to the implementation; these are Mesa llvmpipe 22.3's choices, observed.
    let u = cube_unit(
        1,
        params(MinFilter::Nearest, MagFilter::Nearest, Wrap::ClampToEdge),
    );
    let cases = [
        ([1.0, 1.0, 0.5], 2.0),    // |x| = |y|: +Y
        ([0.5, 1.0, 1.0], 4.0),    // |y| = |z|: +Z
        ([-1.0, 0.3, 1.0], 4.0),   // |x| = |z|: +Z
        ([-1.0, -1.0, -1.0], 5.0), // all equal: −Z
    ];
    for (d, face) in cases {
        assert_eq!(
            at(&u, CUBE, [d[0], d[1], d[2], 0.0], 0.0)[0],
            face,
            "direction {d:?}"
        );
    }
}

#[test]
fn cube_face_coordinates_follow_table_3_21() {
    // 2x2 faces: s, t = ½(sc/|ma| + 1), ½(tc/|ma| + 1); ±0.5 components give s, t of ¼ or ¾,
    // i.e. texel 0 or 1. Expected (face, i, j) worked out from the table per row.
    let u = cube_unit(
        2,
        params(MinFilter::Nearest, MagFilter::Nearest, Wrap::ClampToEdge),
    );
    let cases: [([f32; 3], [f32; 3]); 8] = [
        // +X: sc = −rz = 0.5 → s ¾ → i 1; tc = −ry = 0.5 → j 1.
        ([1.0, -0.5, -0.5], [0.0, 1.0, 1.0]),
        ([1.0, 0.5, 0.5], [0.0, 0.0, 0.0]),
        // −X: sc = rz = −0.5 → i 0; tc = −ry = −0.5 → j 0.
        ([-1.0, 0.5, -0.5], [1.0, 0.0, 0.0]),
        // +Y: sc = rx = 0.5 → i 1; tc = rz = −0.5 → j 0.
        ([0.5, 1.0, -0.5], [2.0, 1.0, 0.0]),
        // −Y: sc = rx = −0.5 → i 0; tc = −rz = −0.5 → j 0.
        ([-0.5, -1.0, 0.5], [3.0, 0.0, 0.0]),
        // +Z: sc = rx = 0.5 → i 1; tc = −ry = −0.5 → j 0.
        ([0.5, 0.5, 1.0], [4.0, 1.0, 0.0]),
        // −Z: sc = −rx = −0.5 → i 0; tc = −ry = 0.5 → j 1.
        ([0.5, -0.5, -1.0], [5.0, 0.0, 1.0]),
        // The magnitude of the major axis does not matter.
        ([4.0, -2.0, -2.0], [0.0, 1.0, 1.0]),
    ];
    for (d, want) in cases {
        let got = at(&u, CUBE, [d[0], d[1], d[2], 0.0], 0.0);
        assert_eq!([got[0], got[2], got[3]], want, "direction {d:?}");
    }
}

#[test]
fn cube_lod_from_face_coordinates() {
    // 4x4 faces. On +Z, s = ½(x + 1), so an x step of 1 is an s step of ½, ρ = 4·½ = 2, λ = 1.
    let u = cube_unit(
        4,
        params(
            MinFilter::NearestMipmapNearest,
            MagFilter::Nearest,
            Wrap::ClampToEdge,
        ),
    );
    let lane = |x: f32, y: f32| [x, y, 1.0, 0.0];
    let coords = [
        lane(-0.5, 0.0),
        lane(0.5, 0.0),
        lane(-0.5, 1.0),
        lane(0.5, 1.0),
    ];
    let mut out = [[f32::NAN; 4]; 4];
    sample_quad(
        Some(&u),
        CUBE,
        &coords,
        Lod::Implicit { bias: [0.0; 4] },
        &mut out,
    );
    for (l, t) in out.iter().enumerate() {
        assert_eq!(t[1], 1.0, "lane {l}: level (λ = 1): {t:?}");
    }
    // A quad straddling the +Z/+X edge: lane 1 is on +X, but ρ comes from the directions
    // projected on lane 0's face (+Z): an s step of 0.1 → ρ 0.4 → magnified → level 0 for all,
    // while each lane still reads its own face.
    let coords = [
        lane(0.9, 0.0),
        [1.1, 0.0, 1.0, 0.0],
        lane(0.9, 0.05),
        lane(0.95, 0.05),
    ];
    sample_quad(
        Some(&u),
        CUBE,
        &coords,
        Lod::Implicit { bias: [0.0; 4] },
        &mut out,
    );
    let faces: Vec<f32> = out.iter().map(|t| t[0]).collect();
    let levels: Vec<f32> = out.iter().map(|t| t[1]).collect();
    assert_eq!(faces, [4.0, 0.0, 4.0, 4.0], "faces");
    assert_eq!(levels, [0.0; 4], "levels");
}

/// A 2x2 depth texture: depth(0,0) 0.2, (1,0) 0.4, (0,1) 0.6, (1,1) 0.8 (stored in R).
fn depth_unit(kind: SamplerKind, p: SamplerParams) -> TextureUnit {
    let depths = [0.2, 0.4, 0.6, 0.8];
    let img = image(2, 2, 1, |i, j, _| {
        [depths[(i + 2 * j) as usize], 0.0, 0.0, 1.0]
    });
    let target = if kind == SamplerKind::Shadow1D {
        TextureTarget::D1
    } else {
        TextureTarget::D2
    };
    unit_with(
        kind,
        texture(target, BaseFormat::DepthComponent, vec![img], p),
    )
}

fn shadow_params(func: CompareFunc, mode: DepthMode, filter: bool) -> SamplerParams {
    let (min, mag) = if filter {
        (MinFilter::Linear, MagFilter::Linear)
    } else {
        (MinFilter::Nearest, MagFilter::Nearest)
    };
    SamplerParams {
        compare: true,
        compare_func: func,
        depth_mode: mode,
        ..params(min, mag, Wrap::ClampToEdge)
    }
}

fn expand(mode: DepthMode, r: f32) -> [f32; 4] {
    // GL 2.1 table 3.20 rows for LUMINANCE, INTENSITY, ALPHA.
    match mode {
        DepthMode::Luminance => [r, r, r, 1.0],
        DepthMode::Intensity => [r, r, r, r],
        DepthMode::Alpha => [0.0, 0.0, 0.0, r],
    }
}

#[test]
fn shadow_compare_each_func_and_depth_mode() {
    // Texel (0, 0), depth 0.2, reference r = 0.3 (and 0.2 for the equality rows).
    let cases = [
        (CompareFunc::Lequal, 0.3, 0.0), // 0.3 ≤ 0.2 fails
        (CompareFunc::Lequal, 0.2, 1.0),
        (CompareFunc::Gequal, 0.3, 1.0),
        (CompareFunc::Less, 0.3, 0.0),
        (CompareFunc::Less, 0.1, 1.0),
        (CompareFunc::Greater, 0.3, 1.0),
        (CompareFunc::Greater, 0.2, 0.0),
        (CompareFunc::Equal, 0.3, 0.0),
        (CompareFunc::Equal, 0.2, 1.0),
        (CompareFunc::Notequal, 0.3, 1.0),
        (CompareFunc::Notequal, 0.2, 0.0),
        (CompareFunc::Always, 0.3, 1.0),
        (CompareFunc::Never, 0.3, 0.0),
    ];
    for mode in [DepthMode::Luminance, DepthMode::Intensity, DepthMode::Alpha] {
        for (func, r, result) in cases {
            let u = depth_unit(SamplerKind::Shadow2D, shadow_params(func, mode, false));
            let got = at(&u, SamplerKind::Shadow2D, [0.25, 0.25, r, 0.0], 0.0);
            assert_eq!(got, expand(mode, result), "{func:?} r {r} {mode:?}");
        }
    }
}

#[test]
fn shadow_linear_is_percentage_closer() {
    // The centre of the 2x2 texture weighs each texel ¼. r 0.5 LEQUAL passes on 0.6 and 0.8.
    let u = depth_unit(
        SamplerKind::Shadow2D,
        shadow_params(CompareFunc::Lequal, DepthMode::Luminance, true),
    );
    assert_close(
        at(&u, SamplerKind::Shadow2D, [0.5, 0.5, 0.5, 0.0], 0.0),
        [0.5, 0.5, 0.5, 1.0],
        1e-6,
        "PCF ½",
    );
    // r 0.3 passes on 0.4, 0.6, 0.8 → ¾.
    assert_close(
        at(&u, SamplerKind::Shadow2D, [0.5, 0.5, 0.3, 0.0], 0.0),
        [0.75, 0.75, 0.75, 1.0],
        1e-6,
        "PCF ¾",
    );
    // s = 0.5, t = 0.25: only row 0 (0.2, 0.4), ½ each; r 0.3 passes on 0.4 → ½.
    assert_close(
        at(&u, SamplerKind::Shadow2D, [0.5, 0.25, 0.3, 0.0], 0.0),
        [0.5, 0.5, 0.5, 1.0],
        1e-6,
        "PCF row",
    );
}

#[test]
fn shadow_reference_and_depth_are_clamped_to_unit_range() {
    // Depth 0 and 1 texels, func EQUAL (as piglit's glsl-fs-shadow2D-clamp-z): r −1 → 0 matches
    // depth 0, r 2 → 1 matches depth 1.
    let img = image(2, 1, 1, |i, _, _| [i as f32, 0.0, 0.0, 1.0]);
    let p = shadow_params(CompareFunc::Equal, DepthMode::Luminance, false);
    let u = unit_with(
        SamplerKind::Shadow2D,
        texture(TextureTarget::D2, BaseFormat::DepthComponent, vec![img], p),
    );
    assert_eq!(
        at(&u, SamplerKind::Shadow2D, [0.25, 0.5, -1.0, 0.0], 0.0),
        [1.0, 1.0, 1.0, 1.0],
        "r −1 vs 0"
    );
    assert_eq!(
        at(&u, SamplerKind::Shadow2D, [0.75, 0.5, 2.0, 0.0], 0.0),
        [1.0, 1.0, 1.0, 1.0],
        "r 2 vs 1"
    );
    // A stored depth of 1.5 is clamped to 1 before the comparison.
    let img = image(1, 1, 1, |_, _, _| [1.5, 0.0, 0.0, 1.0]);
    let u = unit_with(
        SamplerKind::Shadow2D,
        texture(TextureTarget::D2, BaseFormat::DepthComponent, vec![img], p),
    );
    assert_eq!(
        at(&u, SamplerKind::Shadow2D, [0.5, 0.5, 1.0, 0.0], 0.0),
        [1.0, 1.0, 1.0, 1.0],
        "D_t 1.5"
    );
}

#[test]
fn shadow_1d_uses_s_and_the_reference_in_r() {
    // 2x1 depths (0.2, 0.4); shadow1D(s = 0.75, t = 99, r = 0.3): texel 1, 0.3 ≤ 0.4 → 1.
    let img = image(2, 1, 1, |i, _, _| [[0.2, 0.4][i as usize], 0.0, 0.0, 1.0]);
    let p = shadow_params(CompareFunc::Lequal, DepthMode::Alpha, false);
    let u = unit_with(
        SamplerKind::Shadow1D,
        texture(TextureTarget::D1, BaseFormat::DepthComponent, vec![img], p),
    );
    assert_eq!(
        at(&u, SamplerKind::Shadow1D, [0.75, 99.0, 0.3, 0.0], 0.0),
        [0.0, 0.0, 0.0, 1.0],
        "texel 1"
    );
    assert_eq!(
        at(&u, SamplerKind::Shadow1D, [0.25, 99.0, 0.3, 0.0], 0.0),
        [0.0, 0.0, 0.0, 0.0],
        "texel 0"
    );
}

#[test]
fn depth_without_compare_returns_the_depth() {
    for mode in [DepthMode::Luminance, DepthMode::Intensity, DepthMode::Alpha] {
        let p = SamplerParams {
            depth_mode: mode,
            ..params(MinFilter::Nearest, MagFilter::Nearest, Wrap::ClampToEdge)
        };
        let u = depth_unit(SamplerKind::Shadow2D, p);
        let got = at(&u, SamplerKind::Shadow2D, [0.75, 0.75, 0.1, 0.0], 0.0);
        assert_eq!(
            got,
            expand(mode, 0.8),
            "shadow sampler, compare off, {mode:?}"
        );
        // A plain sampler2D on a depth texture reads the depth the same way.
        let u = depth_unit(SamplerKind::D2, p);
        assert_eq!(
            at(&u, SamplerKind::D2, [0.75, 0.25, 0.0, 0.0], 0.0),
            expand(mode, 0.4),
            "sampler2D {mode:?}"
        );
    }
    // Linear filtering of the depth itself: the centre is the mean 0.5.
    let p = params(MinFilter::Linear, MagFilter::Linear, Wrap::ClampToEdge);
    let u = depth_unit(SamplerKind::Shadow2D, p);
    assert_close(
        at(&u, SamplerKind::Shadow2D, [0.5, 0.5, 0.9, 0.0], 0.0),
        [0.5, 0.5, 0.5, 1.0],
        1e-6,
        "linear depth",
    );
}

#[test]
fn shadow_sampler_on_a_colour_texture_returns_the_texel() {
    let img = image(1, 1, 1, |_, _, _| [0.1, 0.2, 0.3, 0.4]);
    let p = SamplerParams {
        compare: true,
        ..params(MinFilter::Nearest, MagFilter::Nearest, Wrap::Repeat)
    };
    let u = unit_with(
        SamplerKind::Shadow2D,
        texture(TextureTarget::D2, BaseFormat::Rgba, vec![img], p),
    );
    assert_eq!(
        at(&u, SamplerKind::Shadow2D, [0.5, 0.5, 0.9, 0.0], 0.0),
        [0.1, 0.2, 0.3, 0.4]
    );
}

#[test]
fn shadow_border_depth_is_the_border_colour_red() {
    // CLAMP_TO_BORDER with border depth 0.5: at s = −1 the lookup compares against 0.5.
    let mut p = shadow_params(CompareFunc::Lequal, DepthMode::Luminance, false);
    p.wrap_s = Wrap::ClampToBorder;
    p.border_color = [0.5, 0.0, 0.0, 0.0];
    let u = depth_unit(SamplerKind::Shadow2D, p);
    assert_eq!(
        at(&u, SamplerKind::Shadow2D, [-1.0, 0.25, 0.4, 0.0], 0.0),
        [1.0, 1.0, 1.0, 1.0],
        "0.4 ≤ 0.5"
    );
    assert_eq!(
        at(&u, SamplerKind::Shadow2D, [-1.0, 0.25, 0.6, 0.0], 0.0),
        [0.0, 0.0, 0.0, 1.0],
        "0.6 > 0.5"
    );
}

#[test]
fn expand_texel_follows_table_3_20() {
    let c = [0.1, 0.2, 0.3, 0.4];
    assert_eq!(expand_texel(BaseFormat::Alpha, c), [0.0, 0.0, 0.0, 0.4]);
    assert_eq!(expand_texel(BaseFormat::Luminance, c), [0.1, 0.1, 0.1, 1.0]);
    assert_eq!(
        expand_texel(BaseFormat::LuminanceAlpha, c),
        [0.1, 0.1, 0.1, 0.4]
    );
    assert_eq!(expand_texel(BaseFormat::Intensity, c), [0.1, 0.1, 0.1, 0.1]);
    assert_eq!(expand_texel(BaseFormat::Rgb, c), [0.1, 0.2, 0.3, 1.0]);
    assert_eq!(expand_texel(BaseFormat::Rgba, c), [0.1, 0.2, 0.3, 0.4]);
    assert_eq!(
        expand_texel(BaseFormat::DepthComponent, c),
        [0.1, 0.0, 0.0, 1.0]
    );
}
