//! NEAREST and LINEAR filtering with every wrap mode (GL 2.1 §3.8.7–3.8.8) on small hand-made
//! textures. Every expected value is worked out in the comments from the spec formulas:
//! NEAREST i = ⌊u⌋ (u = s·w_t), LINEAR i0 = ⌊u − ½⌋, i1 = i0 + 1, α = frac(u − ½).

mod support;

use support::*;
use vitrail_kernel::SamplerKind;
use vitrail_kernel::texture::{BaseFormat, MagFilter, MinFilter, TextureTarget, TextureUnit, Wrap};

const BORDER: [f32; 4] = [8.0, 0.0, 0.0, 1.0];
const TOL: f32 = 1e-5;

/// A 4x4 RGBA texture with texel (i, j) = (i, 10·j, i·j, 1) and border colour (8, 0, 0, 1).
fn grid(min: MinFilter, mag: MagFilter, wrap: Wrap) -> TextureUnit {
    let img = image(4, 4, 1, |i, j, _| {
        [i as f32, 10.0 * j as f32, (i * j) as f32, 1.0]
    });
    let mut p = params(min, mag, wrap);
    p.border_color = BORDER;
    unit_with(
        SamplerKind::D2,
        texture(TextureTarget::D2, BaseFormat::Rgba, vec![img], p),
    )
}

#[test]
fn nearest_2d_takes_the_texel_under_u_v() {
    let u = grid(MinFilter::Nearest, MagFilter::Nearest, Wrap::ClampToEdge);
    // u = 0.375·4 = 1.5 → i = 1; v = 0.8·4 = 3.2 → j = 3.
    let got = at(&u, SamplerKind::D2, [0.375, 0.8, 0.0, 0.0], 0.0);
    assert_close(got, [1.0, 30.0, 3.0, 1.0], 0.0, "nearest (0.375, 0.8)");
}

#[test]
fn nearest_wrap_modes() {
    // t = 0.125 → v = 0.5 → j = 0, so the result is (i, 0, 0, 1) or the border.
    let texel = |i: f32| [i, 0.0, 0.0, 1.0];
    let cases: &[(Wrap, f32, [f32; 4])] = &[
        // REPEAT uses frac(s) = s − ⌊s⌋ whatever the sign.
        (Wrap::Repeat, 1.375, texel(1.0)),  // frac 0.375, u 1.5
        (Wrap::Repeat, -0.625, texel(1.0)), // frac 0.375
        (Wrap::Repeat, 0.999, texel(3.0)),  // u 3.996
        (Wrap::Repeat, 4.0, texel(0.0)),    // frac 0
        // CLAMP: s in [0, 1], i = w − 1 at s = 1.
        (Wrap::Clamp, -3.0, texel(0.0)),
        (Wrap::Clamp, 1.0, texel(3.0)),
        (Wrap::Clamp, 0.5, texel(2.0)),
        (Wrap::Clamp, 7.0, texel(3.0)),
        // CLAMP_TO_EDGE: s in [1/8, 7/8].
        (Wrap::ClampToEdge, -0.5, texel(0.0)),
        (Wrap::ClampToEdge, 1.5, texel(3.0)),
        (Wrap::ClampToEdge, 1.0, texel(3.0)),
        // CLAMP_TO_BORDER: s in [−1/8, 9/8]; ⌊u⌋ = −1 or 4 is a border texel.
        (Wrap::ClampToBorder, -0.1, BORDER), // u −0.4 → −1
        (Wrap::ClampToBorder, -0.2, BORDER), // clamped to −1/8, u −0.5 → −1
        (Wrap::ClampToBorder, 1.1, BORDER),  // clamped to 9/8, u 4.5 → 4
        // s = 1 is u = 4: the border (GL 3.0+'s wrap(⌊u⌋), and what Mesa llvmpipe returns; the
        // literal GL 2.1 eq. 3.19 would give texel 3).
        (Wrap::ClampToBorder, 1.0, BORDER),
        (Wrap::ClampToBorder, 0.0, texel(0.0)),
        // MIRRORED_REPEAT: frac(s) for even ⌊s⌋, 1 − frac(s) for odd.
        (Wrap::MirroredRepeat, 1.375, texel(2.0)), // odd: 0.625, u 2.5
        (Wrap::MirroredRepeat, -0.125, texel(0.0)), // ⌊s⌋ = −1 odd: 1 − 0.875 = 0.125
        (Wrap::MirroredRepeat, 2.125, texel(0.0)), // even: 0.125
        (Wrap::MirroredRepeat, -1.375, texel(2.0)), // ⌊s⌋ = −2 even: 0.625
        (Wrap::MirroredRepeat, 1.875, texel(0.0)), // odd: 0.125
    ];
    for &(wrap, s, want) in cases {
        let u = grid(MinFilter::Nearest, MagFilter::Nearest, wrap);
        let got = at(&u, SamplerKind::D2, [s, 0.125, 0.0, 0.0], 0.0);
        assert_close(got, want, 0.0, &format!("nearest {wrap:?} s = {s}"));
    }
}

#[test]
fn linear_wrap_modes_along_s() {
    // t = 0.125 → v − ½ = 0 → j0 = 0 with weight 1, so only s filters. R = Σ weight·i with a
    // border texel counting R = 8; G and B are 0 (j = 0), A is 1 everywhere.
    let r = |v: f32| [v, 0.0, 0.0, 1.0];
    let cases: &[(Wrap, f32, [f32; 4])] = &[
        // u 1.6 → i0 1, α 0.1 → 0.9·1 + 0.1·2.
        (Wrap::Repeat, 0.4, r(1.1)),
        // u 0.2 → ⌊−0.3⌋ = −1 mod 4 = 3, i1 0, α 0.7 → 0.3·3 + 0.7·0.
        (Wrap::Repeat, 0.05, r(0.9)),
        // u 3.8 → i0 3, i1 (3 + 1) mod 4 = 0, α 0.3 → 0.7·3.
        (Wrap::Repeat, 0.95, r(2.1)),
        // CLAMP: u 0 → i0 −1 (border), i1 0, α 0.5 → 0.5·8.
        (Wrap::Clamp, 0.0, r(4.0)),
        // s clamped to 1, u 4 → i0 3, i1 4 (border), α 0.5 → 0.5·3 + 0.5·8.
        (Wrap::Clamp, 1.2, r(5.5)),
        (Wrap::Clamp, 0.4, r(1.1)),
        // CLAMP_TO_EDGE: u in [½, 3½]: edge texels only.
        (Wrap::ClampToEdge, 0.05, r(0.0)),
        (Wrap::ClampToEdge, 0.99, r(3.0)),
        (Wrap::ClampToEdge, 0.4, r(1.1)),
        // CLAMP_TO_BORDER: u in [−½, 4½].
        (Wrap::ClampToBorder, -0.2, r(8.0)), // u −½ → i0 −1, α 0: all border
        (Wrap::ClampToBorder, 1.05, r(6.5)), // u 4.2 → i0 3, α 0.7 → 0.3·3 + 0.7·8
        (Wrap::ClampToBorder, 0.0, r(4.0)),  // u 0 → 0.5·8 + 0.5·0
        // MIRRORED_REPEAT: mirror, then clamp as CLAMP_TO_EDGE.
        (Wrap::MirroredRepeat, 1.05, r(3.0)), // 0.95 → u 3.8 → clamped 3.5 → texel 3
        (Wrap::MirroredRepeat, -0.3, r(0.7)), // 0.3 → u 1.2 → i0 0, α 0.7
        (Wrap::MirroredRepeat, 1.4, r(1.9)),  // 0.6 → u 2.4 → i0 1, α 0.9
    ];
    for &(wrap, s, want) in cases {
        let u = grid(MinFilter::Linear, MagFilter::Linear, wrap);
        let got = at(&u, SamplerKind::D2, [s, 0.125, 0.0, 0.0], 0.0);
        assert_close(got, want, TOL, &format!("linear {wrap:?} s = {s}"));
    }
}

#[test]
fn bilinear_2d_weights() {
    let u = grid(MinFilter::Linear, MagFilter::Linear, Wrap::Repeat);
    // u 1.6 → i0 1, α 0.1; v 1.2 → j0 0, β 0.7.
    // R = i blended = 1.1; G = 10·(0.3·0 + 0.7·1) = 7;
    // B = (1−α)(1−β)·1·0 + α(1−β)·2·0 + (1−α)β·1·1 + αβ·2·1 = 0.63 + 0.14 = 0.77.
    let got = at(&u, SamplerKind::D2, [0.4, 0.3, 0.0, 0.0], 0.0);
    assert_close(got, [1.1, 7.0, 0.77, 1.0], TOL, "bilinear (0.4, 0.3)");
}

#[test]
fn mag_filter_below_switch_point_min_filter_above() {
    // Base level only; MIN NEAREST, MAG LINEAR: c = 0 (GL 2.1 §3.8.9).
    let u = grid(MinFilter::Nearest, MagFilter::Linear, Wrap::Repeat);
    let c = [0.4, 0.3, 0.0, 0.0];
    // λ = 0 ≤ c: magnified, LINEAR → the bilinear result above.
    assert_close(
        at(&u, SamplerKind::D2, c, 0.0),
        [1.1, 7.0, 0.77, 1.0],
        TOL,
        "λ 0",
    );
    // λ = 1 > c: minified, NEAREST → texel (⌊1.6⌋, ⌊1.2⌋) = (1, 1).
    assert_close(
        at(&u, SamplerKind::D2, c, 1.0),
        [1.0, 10.0, 1.0, 1.0],
        0.0,
        "λ 1",
    );
    // λ = −2: magnified.
    assert_close(
        at(&u, SamplerKind::D2, c, -2.0),
        [1.1, 7.0, 0.77, 1.0],
        TOL,
        "λ −2",
    );
}

#[test]
fn one_d_uses_s_only_and_two_d_uses_t() {
    // A 4x1 image with texel i = (i, 0, 0, 1), border (8, 0, 0, 1), CLAMP_TO_BORDER everywhere.
    let img = || image(4, 1, 1, |i, _, _| [i as f32, 0.0, 0.0, 1.0]);
    let mut p = params(MinFilter::Linear, MagFilter::Linear, Wrap::ClampToBorder);
    p.border_color = BORDER;
    let u1 = unit_with(
        SamplerKind::D1,
        texture(TextureTarget::D1, BaseFormat::Rgba, vec![img()], p),
    );
    let u2 = unit_with(
        SamplerKind::D2,
        texture(TextureTarget::D2, BaseFormat::Rgba, vec![img()], p),
    );
    // 1D: t is ignored however far out of range it is: u 1.6 → 1.1.
    let c = [0.4, 57.0, -3.0, 0.0];
    assert_close(
        at(&u1, SamplerKind::D1, c, 0.0),
        [1.1, 0.0, 0.0, 1.0],
        TOL,
        "1D linear",
    );
    // The same image as 2D at t = 0.9: v 0.9 → j0 0, j1 1 (border), β 0.4:
    // R = 0.6·1.1 + 0.4·8 = 3.86.
    let got = at(&u2, SamplerKind::D2, [0.4, 0.9, 0.0, 0.0], 0.0);
    assert_close(
        got,
        [3.86, 0.0, 0.0, 1.0],
        TOL,
        "2D linear, t into the border",
    );
    // NEAREST 1D: u 1.5 → 1, t ignored.
    let mut pn = p;
    pn.min_filter = MinFilter::Nearest;
    pn.mag_filter = MagFilter::Nearest;
    let un = unit_with(
        SamplerKind::D1,
        texture(TextureTarget::D1, BaseFormat::Rgba, vec![img()], pn),
    );
    assert_close(
        at(&un, SamplerKind::D1, [0.375, 9.0, 9.0, 0.0], 0.0),
        [1.0, 0.0, 0.0, 1.0],
        0.0,
        "1D nearest",
    );
}

#[test]
fn two_d_ignores_r() {
    let u = grid(MinFilter::Linear, MagFilter::Linear, Wrap::ClampToBorder);
    let without = at(&u, SamplerKind::D2, [0.4, 0.3, 0.0, 0.0], 0.0);
    let with = at(&u, SamplerKind::D2, [0.4, 0.3, 5.0, 0.0], 0.0);
    // Hand value as in `bilinear_2d_weights` (no border reached at (0.4, 0.3)).
    assert_close(without, [1.1, 7.0, 0.77, 1.0], TOL, "2D, r = 0");
    assert_close(with, [1.1, 7.0, 0.77, 1.0], TOL, "2D, r = 5");
}

#[test]
fn three_d_nearest_and_trilinear() {
    // 2x2x2, texel (i, j, k) = (i + 2j + 4k, 0, 0, 1).
    let img = image(2, 2, 2, |i, j, k| {
        [(i + 2 * j + 4 * k) as f32, 0.0, 0.0, 1.0]
    });
    let tex = |min, mag| {
        unit_with(
            SamplerKind::D3,
            texture(
                TextureTarget::D3,
                BaseFormat::Rgba,
                vec![img.clone()],
                params(min, mag, Wrap::ClampToEdge),
            ),
        )
    };
    let n = tex(MinFilter::Nearest, MagFilter::Nearest);
    // (1.5, 0.5, 1.5) → (1, 0, 1) → 1 + 0 + 4.
    assert_close(
        at(&n, SamplerKind::D3, [0.75, 0.25, 0.75, 0.0], 0.0),
        [5.0, 0.0, 0.0, 1.0],
        0.0,
        "3D nearest",
    );
    let l = tex(MinFilter::Linear, MagFilter::Linear);
    // The centre: α = β = γ = ½ → the mean of 0..7.
    assert_close(
        at(&l, SamplerKind::D3, [0.5, 0.5, 0.5, 0.0], 0.0),
        [3.5, 0.0, 0.0, 1.0],
        TOL,
        "3D centre",
    );
    // u 0.5 → i 0 (α 0); v 1.5 → j 1 (edge); w 1.0 → k0 0, k1 1, γ ½ → 0 + 2 + 4·½.
    assert_close(
        at(&l, SamplerKind::D3, [0.25, 0.75, 0.5, 0.0], 0.0),
        [4.0, 0.0, 0.0, 1.0],
        TOL,
        "3D edge",
    );
}

#[test]
fn border_colour_follows_the_base_format() {
    let border = [0.1, 0.2, 0.3, 0.4];
    // GL 2.1 §3.8.8: the border colour is taken as the texture's internal format takes RGBA
    // (table 3.15: L = R, I = R).
    let cases = [
        (BaseFormat::Rgba, [0.1, 0.2, 0.3, 0.4]),
        (BaseFormat::Rgb, [0.1, 0.2, 0.3, 1.0]),
        (BaseFormat::Luminance, [0.1, 0.1, 0.1, 1.0]),
        (BaseFormat::LuminanceAlpha, [0.1, 0.1, 0.1, 0.4]),
        (BaseFormat::Intensity, [0.1, 0.1, 0.1, 0.1]),
        (BaseFormat::Alpha, [0.0, 0.0, 0.0, 0.4]),
    ];
    for (format, want) in cases {
        let img = image(2, 2, 1, |_, _, _| [0.5, 0.5, 0.5, 0.5]);
        let mut p = params(MinFilter::Nearest, MagFilter::Nearest, Wrap::ClampToBorder);
        p.border_color = border;
        let u = unit_with(
            SamplerKind::D2,
            texture(TextureTarget::D2, format, vec![img], p),
        );
        let got = at(&u, SamplerKind::D2, [-1.0, 0.5, 0.0, 0.0], 0.0);
        assert_close(got, want, 0.0, &format!("border of {format:?}"));
    }
}

#[test]
fn non_finite_coordinates_read_as_zero() {
    for wrap in [
        Wrap::Repeat,
        Wrap::Clamp,
        Wrap::ClampToEdge,
        Wrap::ClampToBorder,
        Wrap::MirroredRepeat,
    ] {
        for filter in [MinFilter::Nearest, MinFilter::Linear] {
            let mag = if filter == MinFilter::Nearest {
                MagFilter::Nearest
            } else {
                MagFilter::Linear
            };
            let u = grid(filter, mag, wrap);
            let zero = at(&u, SamplerKind::D2, [0.0, 0.0, 0.0, 0.0], 0.0);
            for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
                let got = at(&u, SamplerKind::D2, [bad, bad, bad, 0.0], 0.0);
                assert_close(got, zero, 0.0, &format!("{wrap:?} {filter:?} at {bad}"));
            }
            // Huge finite coordinates stay in range too (no overflow in the index math).
            let got = at(&u, SamplerKind::D2, [3.0e38, -3.0e38, 0.0, 0.0], f32::NAN);
            assert!(
                got.iter().all(|c| c.is_finite()),
                "{wrap:?} {filter:?} huge: {got:?}"
            );
        }
    }
}
