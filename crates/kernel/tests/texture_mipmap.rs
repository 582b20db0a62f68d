//! Level of detail (GL 2.1 §3.8.8) and mipmap level selection (§3.8.9) on a 64x64 texture
//! whose level L is the constant colour (L, 0, 0, 1): the red channel of a lookup tells which
//! levels were read and with what weights. A quad step of k/64 in s is ρ = k, λ = log2 k.

mod support;

use support::*;
use vitrail_kernel::SamplerKind;
use vitrail_kernel::texture::{
    BaseFormat, Image, MagFilter, MinFilter, SamplerParams, TextureTarget, TextureUnit, Wrap,
    build_mipmaps,
};

const TOL: f32 = 1e-4;
const D2: SamplerKind = SamplerKind::D2;

fn chain() -> Vec<Image> {
    (0..7)
        .map(|l| {
            image(64 >> l, 64 >> l, 1, move |_, _, _| {
                [l as f32, 0.0, 0.0, 1.0]
            })
        })
        .collect()
}

fn mip_unit(p: SamplerParams, unit_bias: f32) -> TextureUnit {
    let mut u = unit_with(D2, texture(TextureTarget::D2, BaseFormat::Rgba, chain(), p));
    u.lod_bias = unit_bias;
    u
}

fn trilinear() -> SamplerParams {
    params(
        MinFilter::LinearMipmapLinear,
        MagFilter::Linear,
        Wrap::Repeat,
    )
}

/// Red of each lane of a quad at (0.3, 0.6) with x step `dx` and y step `dy`.
fn quad_red(u: &TextureUnit, dx: [f32; 2], dy: [f32; 2], bias: [f32; 4]) -> [f32; 4] {
    quad(u, D2, [0.3, 0.6], dx, dy, bias).map(|t| t[0])
}

#[track_caller]
fn assert_reds(got: [f32; 4], want: [f32; 4], what: &str) {
    for l in 0..4 {
        assert!(
            (got[l] - want[l]).abs() <= TOL,
            "{what}: lane {l}: got {got:?}, want {want:?}"
        );
    }
}

#[test]
fn implicit_lod_from_quad_derivatives() {
    let u = mip_unit(trilinear(), 0.0);
    let step = |k: f32| k / 64.0;
    // ρ = 1 → λ = 0: magnified (c = 0 for LINEAR_MIPMAP_LINEAR) → level 0.
    assert_reds(
        quad_red(&u, [step(1.0), 0.0], [0.0, step(1.0)], [0.0; 4]),
        [0.0; 4],
        "λ 0",
    );
    // ρ = 2 → λ = 1: d1 = 1, frac 0 → level 1.
    assert_reds(
        quad_red(&u, [step(2.0), 0.0], [0.0, step(2.0)], [0.0; 4]),
        [1.0; 4],
        "λ 1",
    );
    // ρ = 2^2.5 → λ = 2.5: ½·level 2 + ½·level 3.
    let k = 2f32.powf(2.5);
    assert_reds(
        quad_red(&u, [step(k), 0.0], [0.0, step(k)], [0.0; 4]),
        [2.5; 4],
        "λ 2.5",
    );
    // ρ is the larger of the x and y scale factors: 4 along x, 1 along y → λ = 2.
    assert_reds(
        quad_red(&u, [step(4.0), 0.0], [0.0, step(1.0)], [0.0; 4]),
        [2.0; 4],
        "anisotropic x",
    );
    assert_reds(
        quad_red(&u, [step(1.0), 0.0], [0.0, step(4.0)], [0.0; 4]),
        [2.0; 4],
        "anisotropic y",
    );
    // A rotated footprint: ‖(2, 2)‖ = 2√2 → λ = 1.5.
    let d = step(2.0);
    assert_reds(quad_red(&u, [d, d], [-d, d], [0.0; 4]), [1.5; 4], "rotated");
    // Far minified: λ ≈ 9.97 > q = 6 → the 1x1 level.
    assert_reds(
        quad_red(&u, [step(1000.0), 0.0], [0.0, 0.0], [0.0; 4]),
        [6.0; 4],
        "beyond q",
    );
    // A zero footprint: λ = −∞ → clamped to min_lod → magnified → level 0.
    assert_reds(
        quad_red(&u, [0.0, 0.0], [0.0, 0.0], [0.0; 4]),
        [0.0; 4],
        "zero footprint",
    );
}

#[test]
fn shader_bias_is_per_lane_and_added_to_object_and_unit_bias() {
    // λ_base = 1 (ρ = 2) for the whole quad; shader biases per lane.
    let u = mip_unit(trilinear(), 0.0);
    let d = 2.0 / 64.0;
    // λ = 1, 2, 1.5, −2 (magnified → level 0).
    assert_reds(
        quad_red(&u, [d, 0.0], [0.0, d], [0.0, 1.0, 0.5, -3.0]),
        [1.0, 2.0, 1.5, 0.0],
        "shader bias",
    );
    // Object bias 1 + unit bias 0.5 + shader bias 0.25 on λ_base 1 → 2.75.
    let mut p = trilinear();
    p.lod_bias = 1.0;
    let u = mip_unit(p, 0.5);
    assert_reds(
        quad_red(&u, [d, 0.0], [0.0, d], [0.25; 4]),
        [2.75; 4],
        "all biases",
    );
}

#[test]
fn explicit_lod_plus_object_and_unit_bias() {
    let mut p = trilinear();
    p.lod_bias = 1.0;
    let u = mip_unit(p, 0.5);
    // 0.25 + 1 + 0.5 = 1.75 → ¼·level 1 + ¾·level 2.
    assert_close(
        at(&u, D2, [0.3, 0.6, 0.0, 0.0], 0.25),
        [1.75, 0.0, 0.0, 1.0],
        TOL,
        "explicit + biases",
    );
    // The summed bias is clamped to MAX_TEXTURE_LOD_BIAS = 16: −14 + min(100, 16) = 2.
    let mut p = trilinear();
    p.lod_bias = 100.0;
    let u = mip_unit(p, 0.0);
    assert_close(
        at(&u, D2, [0.3, 0.6, 0.0, 0.0], -14.0),
        [2.0, 0.0, 0.0, 1.0],
        TOL,
        "bias clamp",
    );
}

#[test]
fn min_and_max_lod_clamp_lambda() {
    let mut p = trilinear();
    p.max_lod = 1.5;
    let u = mip_unit(p, 0.0);
    // λ 4 → 1.5.
    assert_close(
        at(&u, D2, [0.3, 0.6, 0.0, 0.0], 4.0),
        [1.5, 0.0, 0.0, 1.0],
        TOL,
        "max_lod",
    );
    let mut p = trilinear();
    p.min_lod = 2.25;
    let u = mip_unit(p, 0.0);
    // λ 0 → 2.25, which is > c: minified between levels 2 and 3.
    assert_close(
        at(&u, D2, [0.3, 0.6, 0.0, 0.0], 0.0),
        [2.25, 0.0, 0.0, 1.0],
        TOL,
        "min_lod",
    );
    // min_lod > max_lod is undefined in GL; it must not panic (max_lod wins here).
    let mut p = trilinear();
    p.min_lod = 5.0;
    p.max_lod = 1.0;
    let u = mip_unit(p, 0.0);
    assert_close(
        at(&u, D2, [0.3, 0.6, 0.0, 0.0], 3.0),
        [1.0, 0.0, 0.0, 1.0],
        TOL,
        "min > max",
    );
}

#[test]
fn nearest_mipmap_level_is_ceil_lambda_plus_half_minus_one() {
    let c = [0.3, 0.6, 0.0, 0.0];
    for min in [
        MinFilter::NearestMipmapNearest,
        MinFilter::LinearMipmapNearest,
    ] {
        let u = mip_unit(params(min, MagFilter::Nearest, Wrap::Repeat), 0.0);
        // d = base for λ ≤ ½, else ⌈λ + ½⌉ − 1, at most q = 6.
        for (lambda, level) in [
            (0.4, 0.0),
            (0.5, 0.0),
            (0.6, 1.0),
            (1.4, 1.0),
            (1.6, 2.0),
            (2.3, 2.0),
            (2.7, 3.0),
            (50.0, 6.0),
        ] {
            let got = at(&u, D2, c, lambda);
            assert_close(
                got,
                [level, 0.0, 0.0, 1.0],
                0.0,
                &format!("{min:?} λ {lambda}"),
            );
        }
    }
}

#[test]
fn linear_mipmap_blends_floor_and_next_level() {
    let c = [0.3, 0.6, 0.0, 0.0];
    for min in [
        MinFilter::NearestMipmapLinear,
        MinFilter::LinearMipmapLinear,
    ] {
        let u = mip_unit(params(min, MagFilter::Nearest, Wrap::Repeat), 0.0);
        // (1 − frac λ)·level ⌊λ⌋ + frac λ·level ⌊λ⌋+1, and level q once λ ≥ q.
        for (lambda, want) in [
            (0.25, 0.25),
            (1.25, 1.25),
            (3.9, 3.9),
            (5.5, 5.5),
            (6.0, 6.0),
            (6.5, 6.0),
        ] {
            let got = at(&u, D2, c, lambda);
            assert_close(
                got,
                [want, 0.0, 0.0, 1.0],
                TOL,
                &format!("{min:?} λ {lambda}"),
            );
        }
    }
}

#[test]
fn base_and_max_level_bound_the_chain() {
    let mut p = trilinear();
    p.base_level = 2;
    p.max_level = 4;
    let u = mip_unit(p, 0.0);
    let c = [0.3, 0.6, 0.0, 0.0];
    // Magnified → level_base = 2.
    assert_close(
        at(&u, D2, c, 0.0),
        [2.0, 0.0, 0.0, 1.0],
        TOL,
        "λ 0 at base 2",
    );
    // λ 1.5 → d1 = 2 + 1, d2 = 4, ½ each.
    assert_close(
        at(&u, D2, c, 1.5),
        [3.5, 0.0, 0.0, 1.0],
        TOL,
        "λ 1.5 at base 2",
    );
    // q = min(p, level_max) = 4.
    assert_close(
        at(&u, D2, c, 3.0),
        [4.0, 0.0, 0.0, 1.0],
        TOL,
        "λ 3 capped at max_level",
    );
    // ρ uses level_base's size (16x16): a step of 2/16 is ρ = 2, λ = 1 → level 3.
    let d = 2.0 / 16.0;
    assert_reds(
        quad_red(&u, [d, 0.0], [0.0, d], [0.0; 4]),
        [3.0; 4],
        "implicit at base 2",
    );
}

#[test]
fn switch_point_is_half_for_linear_mag_with_nearest_mipmap_min() {
    // Level 0 is (i, 0, 0, 1) across s so NEAREST and LINEAR differ; smaller levels are 9.
    let mut levels = vec![image(4, 4, 1, |i, _, _| [i as f32, 0.0, 0.0, 1.0])];
    levels.push(image(2, 2, 1, |_, _, _| [9.0, 0.0, 0.0, 1.0]));
    levels.push(image(1, 1, 1, |_, _, _| [9.0, 0.0, 0.0, 1.0]));
    let c = [0.4, 0.125, 0.0, 0.0]; // u 1.6: NEAREST → 1, LINEAR → 1.1
    let unit = |min| {
        let p = params(min, MagFilter::Linear, Wrap::Repeat);
        unit_with(
            D2,
            texture(TextureTarget::D2, BaseFormat::Rgba, levels.clone(), p),
        )
    };
    // NEAREST_MIPMAP_NEAREST with LINEAR mag: c = ½, λ 0.3 magnifies → LINEAR on level 0.
    let got = at(&unit(MinFilter::NearestMipmapNearest), D2, c, 0.3);
    assert_close(got, [1.1, 0.0, 0.0, 1.0], TOL, "c = 0.5");
    // LINEAR_MIPMAP_NEAREST: c = 0, λ 0.3 minifies → level ⌈0.8⌉ − 1 = 0, LINEAR → the same
    // value, so use NEAREST min to see the switch: c = 0, λ 0.3 → NEAREST on level 0.
    let got = at(&unit(MinFilter::Nearest), D2, c, 0.3);
    assert_close(got, [1.0, 0.0, 0.0, 1.0], 0.0, "c = 0");
}

#[test]
fn build_mipmaps_box_filters_down_to_one_texel() {
    // 4x2: rows (0 1 2 3) and (4 5 6 7) in R.
    let base = image(4, 2, 1, |i, j, _| [(i + 4 * j) as f32, 1.0, 0.0, 1.0]);
    let levels = build_mipmaps(&base);
    assert_eq!(levels.len(), 2, "4x2 → 2x1 → 1x1");
    assert_eq!(
        (levels[0].width, levels[0].height, levels[0].depth),
        (2, 1, 1)
    );
    // (0+1+4+5)/4 = 2.5, (2+3+6+7)/4 = 4.5.
    assert_eq!(
        levels[0].texels,
        vec![[2.5, 1.0, 0.0, 1.0], [4.5, 1.0, 0.0, 1.0]]
    );
    // 2x1 → 1x1 halves x only: (2.5 + 4.5)/2.
    assert_eq!((levels[1].width, levels[1].height), (1, 1));
    assert_eq!(levels[1].texels, vec![[3.5, 1.0, 0.0, 1.0]]);

    // An odd 3x3 drops the last row and column: (0 + 1 + 3 + 4)/4 = 2.
    let odd = image(3, 3, 1, |i, j, _| [(i + 3 * j) as f32, 0.0, 0.0, 0.0]);
    let levels = build_mipmaps(&odd);
    assert_eq!(levels.len(), 1);
    assert_eq!(levels[0].texels, vec![[2.0, 0.0, 0.0, 0.0]]);

    // 3D 2x2x2 → 1x1x1: the mean of 0..7.
    let cube = image(2, 2, 2, |i, j, k| {
        [(i + 2 * j + 4 * k) as f32, 0.0, 0.0, 0.0]
    });
    let levels = build_mipmaps(&cube);
    assert_eq!(levels.len(), 1);
    assert_eq!(levels[0].texels, vec![[3.5, 0.0, 0.0, 0.0]]);

    // Already 1x1, a zero size, or too few texels: nothing to derive, no panic.
    assert!(build_mipmaps(&image(1, 1, 1, |_, _, _| [0.0; 4])).is_empty());
    assert!(
        build_mipmaps(&Image {
            width: 0,
            height: 4,
            depth: 1,
            texels: vec![]
        })
        .is_empty()
    );
    assert!(
        build_mipmaps(&Image {
            width: 4,
            height: 4,
            depth: 1,
            texels: vec![[0.0; 4]; 3]
        })
        .is_empty()
    );

    // A generated 64x64 chain is mipmap complete: sampling level 3 through it works.
    let base = image(64, 64, 1, |_, _, _| [0.5, 0.5, 0.5, 1.0]);
    let mut all = vec![base.clone()];
    all.extend(build_mipmaps(&base));
    assert_eq!(all.len(), 7);
    let u = unit_with(
        D2,
        texture(TextureTarget::D2, BaseFormat::Rgba, all, trilinear()),
    );
    assert_close(
        at(&u, D2, [0.3, 0.6, 0.0, 0.0], 3.0),
        [0.5, 0.5, 0.5, 1.0],
        TOL,
        "generated chain",
    );
}

/// An 8x8 chain whose texel i of level L is 10·L + i (whatever j): both the level choice and
/// the filtering inside a level show in the result.
fn ramp_chain() -> Vec<Image> {
    (0..4)
        .map(|l| {
            image(8 >> l, 8 >> l, 1, move |i, _, _| {
                [(10 * l + i) as f32, 0.0, 0.0, 1.0]
            })
        })
        .collect()
}

#[test]
fn mipmap_modes_filter_inside_the_selected_levels() {
    let c = [0.4, 0.5, 0.0, 0.0];
    let unit = |min| {
        let p = params(min, MagFilter::Linear, Wrap::Repeat);
        unit_with(
            D2,
            texture(TextureTarget::D2, BaseFormat::Rgba, ramp_chain(), p),
        )
    };
    // NEAREST_MIPMAP_LINEAR, λ 1.5: level 1 (4 wide) u 1.6 → i 1 → 11; level 2 (2 wide) u 0.8 →
    // i 0 → 20; ½ each → 15.5.
    let got = at(&unit(MinFilter::NearestMipmapLinear), D2, c, 1.5);
    assert_close(got, [15.5, 0.0, 0.0, 1.0], TOL, "NEAREST_MIPMAP_LINEAR");
    // LINEAR_MIPMAP_NEAREST, λ 1.2: level ⌈1.7⌉ − 1 = 1; u 1.6 → i0 1, α 0.1 → 11.1.
    let got = at(&unit(MinFilter::LinearMipmapNearest), D2, c, 1.2);
    assert_close(got, [11.1, 0.0, 0.0, 1.0], TOL, "LINEAR_MIPMAP_NEAREST");
    // LINEAR_MIPMAP_LINEAR, λ 1.5: level 1 → 11.1; level 2: u 0.8 → i0 0, α 0.3 → 20.3; ½ each.
    let got = at(&unit(MinFilter::LinearMipmapLinear), D2, c, 1.5);
    assert_close(got, [15.7, 0.0, 0.0, 1.0], TOL, "LINEAR_MIPMAP_LINEAR");
    // NEAREST_MIPMAP_NEAREST, λ 2.8: level ⌈3.3⌉ − 1 = 3, the 1x1 level → 30.
    let got = at(&unit(MinFilter::NearestMipmapNearest), D2, c, 2.8);
    assert_close(got, [30.0, 0.0, 0.0, 1.0], 0.0, "NEAREST_MIPMAP_NEAREST");
}

#[test]
fn one_d_lod_ignores_t_derivatives() {
    // An 8-wide 1D chain (8, 4, 2, 1); level L is constant L.
    let levels: Vec<Image> = (0..4)
        .map(|l| image(8 >> l, 1, 1, move |_, _, _| [l as f32, 0.0, 0.0, 1.0]))
        .collect();
    let u = unit_with(
        SamplerKind::D1,
        texture(TextureTarget::D1, BaseFormat::Rgba, levels, trilinear()),
    );
    // s step 2/8 along x → ρ = 2, λ = 1; the huge t steps must not count.
    let out = quad(
        &u,
        SamplerKind::D1,
        [0.3, 0.6],
        [2.0 / 8.0, 5.0],
        [0.0, 7.0],
        [0.0; 4],
    );
    assert_reds(out.map(|t| t[0]), [1.0; 4], "1D λ");
}
