//! The sampler against Mesa llvmpipe: `tests/llvmpipe/llvmpipe-22.3.6.txt` holds what llvmpipe
//! 22.3.6 returned for each lookup of `tests/llvmpipe/cases.txt` (recorded by
//! `tests/llvmpipe/ref.c`, see the README there), an implementation independent of this crate:
//! 1D, 2D, 3D and cube textures, every wrap mode and filter, mip level selection with base/max
//! level, min/max LOD and the three biases, the luminance/alpha/intensity formats' border
//! colours, shadow compare with each depth mode.
//! Every case must agree within 2e-3, except the divergences listed in `KNOWN` with their
//! reason, which must still differ (an unexpected agreement fails too, so the list stays true).

mod support;

use std::sync::Arc;

use support::image;
use vitrail_kernel::SamplerKind;
use vitrail_kernel::texture::{
    BaseFormat, CompareFunc, DepthMode, Image, Lod, MagFilter, MinFilter, SamplerParams, Texture,
    TextureTarget, TextureUnit, Wrap, expand_texel, sample_quad,
};

const RECORDED: &str = include_str!("llvmpipe/llvmpipe-22.3.6.txt");
const TOL: f32 = 2e-3;

/// Cases where vitrail deliberately differs from llvmpipe.
const KNOWN: &[(&str, &str)] = &[
    (
        "chain64 LINEAR_MIPMAP_LINEAR LINEAR REPEAT q3 0.3 0.6 0",
        "λ: llvmpipe takes ½·log2(ρ²) with a piecewise-linear log2 (1.5625 for ρ = 3), we log2 ρ",
    ),
    (
        "chain64 NEAREST_MIPMAP_LINEAR LINEAR REPEAT q6 0.3 0.6 0",
        "λ approximation, as above",
    ),
    (
        "chain64 LINEAR_MIPMAP_LINEAR LINEAR REPEAT q1.5 0.3 0.6 0",
        "λ approximation, as above",
    ),
    (
        "chain64 LINEAR_MIPMAP_LINEAR LINEAR REPEAT q40 0.3 0.6 0",
        "λ approximation, as above",
    ),
    (
        "cube8 LINEAR_MIPMAP_LINEAR LINEAR CLAMP_TO_EDGE q8 -0.3 0.2 -1",
        "a quad straddling −Z and +Y: λ of the +Y lanes is 1.69/1.72 in llvmpipe, 2 here (lane 0's \
         face for the whole quad); GL 2.1 defines no derivatives across faces",
    ),
    (
        "ramp8 NEAREST_MIPMAP_NEAREST LINEAR REPEAT 0.3 0.4 0.5 0",
        "GL 2.1 §3.8.9 c = 0.5 for LINEAR mag + NEAREST_MIPMAP_*: λ 0.3 magnifies; llvmpipe c = 0",
    ),
];

fn min_filter(s: &str) -> MinFilter {
    match s {
        "NEAREST" => MinFilter::Nearest,
        "LINEAR" => MinFilter::Linear,
        "NEAREST_MIPMAP_NEAREST" => MinFilter::NearestMipmapNearest,
        "LINEAR_MIPMAP_NEAREST" => MinFilter::LinearMipmapNearest,
        "NEAREST_MIPMAP_LINEAR" => MinFilter::NearestMipmapLinear,
        "LINEAR_MIPMAP_LINEAR" => MinFilter::LinearMipmapLinear,
        _ => panic!("unknown min filter {s}"),
    }
}

fn wrap(s: &str) -> Wrap {
    match s {
        "REPEAT" => Wrap::Repeat,
        "CLAMP" => Wrap::Clamp,
        "CLAMP_TO_EDGE" => Wrap::ClampToEdge,
        "CLAMP_TO_BORDER" => Wrap::ClampToBorder,
        "MIRRORED_REPEAT" => Wrap::MirroredRepeat,
        _ => panic!("unknown wrap {s}"),
    }
}

fn compare_func(s: &str) -> CompareFunc {
    match s {
        "LEQUAL" => CompareFunc::Lequal,
        "GEQUAL" => CompareFunc::Gequal,
        "LESS" => CompareFunc::Less,
        "GREATER" => CompareFunc::Greater,
        "EQUAL" => CompareFunc::Equal,
        "NOTEQUAL" => CompareFunc::Notequal,
        "ALWAYS" => CompareFunc::Always,
        "NEVER" => CompareFunc::Never,
        _ => panic!("unknown compare func {s}"),
    }
}

fn depth_mode(s: &str) -> DepthMode {
    match s {
        "LUMINANCE" => DepthMode::Luminance,
        "INTENSITY" => DepthMode::Intensity,
        "ALPHA" => DepthMode::Alpha,
        _ => panic!("unknown depth mode {s}"),
    }
}

/// A square chain from `size` down to 1x1, texel i of level L = `f(L, i)`.
fn chain(size: u32, f: impl Fn(u32, u32) -> f32 + Copy) -> Vec<Option<Image>> {
    (0..=size.trailing_zeros())
        .map(|l| {
            Some(image(size >> l, size >> l, 1, move |i, _, _| {
                [f(l, i), 0.0, 0.0, 1.0]
            }))
        })
        .collect()
}

/// The textures of ref.c, built the same way, and the unit/sampler kind to read them.
fn setup(f: &[&str]) -> (TextureUnit, SamplerKind, f32) {
    let mut p = SamplerParams {
        min_filter: min_filter(f[1]),
        mag_filter: if f[2] == "LINEAR" {
            MagFilter::Linear
        } else {
            MagFilter::Nearest
        },
        wrap_s: wrap(f[3]),
        wrap_t: wrap(f[3]),
        wrap_r: wrap(f[3]),
        ..SamplerParams::default()
    };
    let (target, format, faces, kind, size) = match f[0] {
        "grid4" => {
            p.border_color = [8.0, 0.0, 0.0, 1.0];
            let img = image(4, 4, 1, |i, j, _| {
                [i as f32, 10.0 * j as f32, (i * j) as f32, 1.0]
            });
            (
                TextureTarget::D2,
                BaseFormat::Rgba,
                vec![vec![Some(img)]],
                SamplerKind::D2,
                4.0,
            )
        }
        "chain64" => {
            let c = chain(64, |l, _| l as f32);
            (
                TextureTarget::D2,
                BaseFormat::Rgba,
                vec![c],
                SamplerKind::D2,
                64.0,
            )
        }
        "ramp8" => {
            let c = chain(8, |l, i| (10 * l + i) as f32);
            (
                TextureTarget::D2,
                BaseFormat::Rgba,
                vec![c],
                SamplerKind::D2,
                8.0,
            )
        }
        "depth2" => {
            if f[8] != "NONE" {
                p.compare = true;
                p.compare_func = compare_func(f[8]);
            }
            p.depth_mode = depth_mode(f[9]);
            let d = [0.2, 0.4, 0.6, 0.8];
            let img = image(2, 2, 1, |i, j, _| [d[(i + 2 * j) as usize], 0.0, 0.0, 1.0]);
            let faces = vec![vec![Some(img)]];
            (
                TextureTarget::D2,
                BaseFormat::DepthComponent,
                faces,
                SamplerKind::Shadow2D,
                2.0,
            )
        }
        "line8" => {
            p.border_color = [8.0, 0.0, 0.0, 1.0];
            let c = (0..4)
                .map(|l| {
                    Some(image(8 >> l, 1, 1, move |i, _, _| {
                        [(10 * l + i) as f32, 0.0, 0.0, 1.0]
                    }))
                })
                .collect();
            (
                TextureTarget::D1,
                BaseFormat::Rgba,
                vec![c],
                SamplerKind::D1,
                8.0,
            )
        }
        "vol4" => {
            p.border_color = [100.0, 0.0, 0.0, 1.0];
            let img = image(4, 4, 4, |i, j, k| {
                [(i + 4 * j + 16 * k) as f32, 0.0, 0.0, 1.0]
            });
            (
                TextureTarget::D3,
                BaseFormat::Rgba,
                vec![vec![Some(img)]],
                SamplerKind::D3,
                4.0,
            )
        }
        "lum2" | "alpha2" | "int2" | "la2" => {
            // Texel q = i + 2j: value 0.1 + 0.2q (and alpha 0.9 − 0.2q for la2), stored expanded
            // per GL 2.1 table 3.20 as the GL crate stores it.
            p.border_color = [0.1, 0.2, 0.3, 0.4];
            let format = match f[0] {
                "lum2" => BaseFormat::Luminance,
                "alpha2" => BaseFormat::Alpha,
                "int2" => BaseFormat::Intensity,
                _ => BaseFormat::LuminanceAlpha,
            };
            let img = image(2, 2, 1, |i, j, _| {
                let q = (i + 2 * j) as f32;
                let v = 0.1 + 0.2 * q;
                let a = if format == BaseFormat::LuminanceAlpha {
                    0.9 - 0.2 * q
                } else {
                    v
                };
                expand_texel(format, [v, v, v, a])
            });
            (
                TextureTarget::D2,
                format,
                vec![vec![Some(img)]],
                SamplerKind::D2,
                2.0,
            )
        }
        "only64" => {
            let img = image(64, 64, 1, |_, _, _| [0.5, 0.25, 0.75, 0.5]);
            (
                TextureTarget::D2,
                BaseFormat::Rgba,
                vec![vec![Some(img)]],
                SamplerKind::D2,
                64.0,
            )
        }
        "cube8" => {
            let faces = (0..6)
                .map(|face| {
                    (0..4)
                        .map(|l| {
                            let texel = move |i, j, _| [face as f32, l as f32, i as f32, j as f32];
                            Some(image(8 >> l, 8 >> l, 1, texel))
                        })
                        .collect()
                })
                .collect();
            (
                TextureTarget::Cube,
                BaseFormat::Rgba,
                faces,
                SamplerKind::Cube,
                8.0,
            )
        }
        "cube2" => {
            let faces = (0..6)
                .map(|face| {
                    vec![Some(image(2, 2, 1, |i, j, _| {
                        [face as f32, 0.0, i as f32, j as f32]
                    }))]
                })
                .collect();
            (
                TextureTarget::Cube,
                BaseFormat::Rgba,
                faces,
                SamplerKind::Cube,
                2.0,
            )
        }
        other => panic!("unknown texture {other}"),
    };
    // key=value options after r (see cases.txt).
    let mut unit_bias = 0.0;
    for opt in f.iter().skip(8).filter_map(|t| t.split_once('=')) {
        let v: f32 = opt
            .1
            .parse()
            .unwrap_or_else(|_| panic!("bad option value {}", opt.1));
        match opt.0 {
            "base" => p.base_level = v as u32,
            "max" => p.max_level = v as u32,
            "minlod" => p.min_lod = v,
            "maxlod" => p.max_lod = v,
            "bias" => p.lod_bias = v,
            "ubias" => unit_bias = v,
            other => panic!("unknown option {other}"),
        }
    }
    let tex = Some(Arc::new(Texture {
        target,
        format,
        faces,
        params: p,
    }));
    let mut unit = TextureUnit {
        lod_bias: unit_bias,
        ..TextureUnit::default()
    };
    match kind {
        SamplerKind::Cube => unit.tex_cube = tex,
        SamplerKind::D1 => unit.tex_1d = tex,
        SamplerKind::D3 => unit.tex_3d = tex,
        _ => unit.tex_2d = tex,
    }
    (unit, kind, size)
}

/// vitrail's result for one case: lane 0, or the four lanes of a quad case.
fn ours(f: &[&str]) -> Vec<f32> {
    let (unit, kind, size) = setup(f);
    let num = |i: usize| {
        f[i].parse::<f32>()
            .unwrap_or_else(|_| panic!("bad number {}", f[i]))
    };
    let (s, t, r) = (num(5), num(6), num(7));
    let mut out = [[0.0f32; 4]; 4];
    let lanes = if let Some(k) = f[4].strip_prefix('q') {
        let step = k.parse::<f32>().expect("quad step") / size;
        let c = |i: usize| {
            [
                s + (i & 1) as f32 * step,
                t + (i >> 1) as f32 * step,
                r,
                0.0,
            ]
        };
        let coords = [c(0), c(1), c(2), c(3)];
        sample_quad(
            Some(&unit),
            kind,
            &coords,
            Lod::Implicit { bias: [0.0; 4] },
            &mut out,
        );
        4
    } else if f[4] == "mag" {
        let lod = Lod::Implicit { bias: [0.0; 4] };
        sample_quad(Some(&unit), kind, &[[s, t, r, 0.0]; 4], lod, &mut out);
        1
    } else {
        let lod = Lod::Explicit([num(4); 4]);
        sample_quad(Some(&unit), kind, &[[s, t, r, 0.0]; 4], lod, &mut out);
        1
    };
    out[..lanes].iter().flatten().copied().collect()
}

#[test]
fn agrees_with_llvmpipe_except_known_divergences() {
    let mut checked = 0;
    let mut failures = Vec::new();
    for line in RECORDED.lines().filter(|l| !l.trim().is_empty()) {
        let (case, recorded) = line.split_once('|').expect("a 'case | values' line");
        let case = case.trim();
        let fields: Vec<&str> = case.split_whitespace().collect();
        let want: Vec<f32> = recorded
            .split_whitespace()
            .filter(|v| *v != ";")
            .map(|v| v.parse().expect("recorded value"))
            .collect();
        let got = ours(&fields);
        assert_eq!(got.len(), want.len(), "{case}: component count");
        let diff = got
            .iter()
            .zip(&want)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0f32, f32::max);
        let known = KNOWN.iter().find(|(c, _)| *c == case);
        match (diff <= TOL, known) {
            (true, None) | (false, Some(_)) => {}
            (false, None) => failures.push(format!("{case}: got {got:?}, llvmpipe {want:?}")),
            (true, Some((_, why))) => failures.push(format!(
                "{case}: now agrees with llvmpipe; drop it from KNOWN ({why})"
            )),
        }
        checked += 1;
    }
    assert!(checked >= 141, "only {checked} recorded cases");
    assert!(
        failures.is_empty(),
        "{} of {checked} cases:\n{}",
        failures.len(),
        failures.join("\n")
    );
    for (case, _) in KNOWN {
        assert!(
            RECORDED.contains(case),
            "known divergence {case} is not a recorded case"
        );
    }
}
