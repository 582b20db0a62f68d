//! Every shape of generated stage compiles and links through the front end (a generated
//! stage that does not compile would be a vitrail bug reported as a GL error at draw time).

use vitrail_kernel::texture::BaseFormat;

use super::*;

fn light(positional: bool, spot: bool) -> Option<LightKey> {
    Some(LightKey { positional, spot })
}

fn vertex_keys() -> Vec<VertexKey> {
    let mut keys = Vec::new();
    let none_tc: [Option<[Option<TexGenMode>; 4]>; N_TEX_COORDS] = Default::default();
    let all_tc: [Option<[Option<TexGenMode>; 4]>; N_TEX_COORDS] =
        std::array::from_fn(|_| Some([None; 4]));
    let mut gen_tc = none_tc;
    gen_tc[0] = Some([
        Some(TexGenMode::ObjectLinear),
        Some(TexGenMode::EyeLinear),
        None,
        None,
    ]);
    gen_tc[1] = Some([
        Some(TexGenMode::SphereMap),
        Some(TexGenMode::SphereMap),
        None,
        None,
    ]);
    gen_tc[2] = Some([
        Some(TexGenMode::NormalMap),
        Some(TexGenMode::NormalMap),
        Some(TexGenMode::NormalMap),
        None,
    ]);
    gen_tc[3] = Some([
        Some(TexGenMode::ReflectionMap),
        Some(TexGenMode::ReflectionMap),
        Some(TexGenMode::ReflectionMap),
        None,
    ]);
    gen_tc[7] = Some([None, None, None, Some(TexGenMode::ObjectLinear)]);
    let modes = [
        None,
        Some((true, true, ColorMaterialMode::AmbientAndDiffuse)),
        Some((true, false, ColorMaterialMode::Emission)),
        Some((false, true, ColorMaterialMode::Specular)),
        Some((true, true, ColorMaterialMode::Ambient)),
        Some((true, true, ColorMaterialMode::Diffuse)),
    ];
    for (i, cm) in modes.into_iter().enumerate() {
        let b = |k: usize| (i >> k) & 1 == 1;
        keys.push(VertexKey {
            lighting: Some(LightingKey {
                lights: [
                    light(false, false),
                    light(true, false),
                    light(true, true),
                    None,
                    None,
                    None,
                    None,
                    light(false, true),
                ],
                local_viewer: b(0),
                two_side: b(1) || i == 0,
                separate_specular: b(2) || i == 3,
                color_material: cm,
            }),
            tex_coords: if i % 2 == 0 { gen_tc } else { all_tc },
            fog: [None, Some(true), Some(false)][i % 3],
            normalize: b(0),
            rescale_normal: b(1),
        });
    }
    keys.push(VertexKey {
        lighting: None,
        tex_coords: none_tc,
        fog: None,
        normalize: false,
        rescale_normal: false,
    });
    keys.push(VertexKey {
        lighting: None,
        tex_coords: gen_tc,
        fog: Some(false),
        normalize: false,
        rescale_normal: true,
    });
    keys
}

fn fragment_keys() -> Vec<FragmentKey> {
    let formats = [
        BaseFormat::Alpha,
        BaseFormat::Luminance,
        BaseFormat::LuminanceAlpha,
        BaseFormat::Intensity,
        BaseFormat::Rgb,
        BaseFormat::Rgba,
        BaseFormat::DepthComponent,
    ];
    let modes = [
        TexEnvMode::Modulate,
        TexEnvMode::Decal,
        TexEnvMode::Blend,
        TexEnvMode::Replace,
        TexEnvMode::Add,
    ];
    let targets = [
        UnitTarget::D1,
        UnitTarget::D2,
        UnitTarget::D3,
        UnitTarget::Cube,
    ];
    let mut keys = vec![FragmentKey {
        units: [None; N_TEX_UNITS],
        color_sum: false,
        fog: None,
    }];
    for (m, mode) in modes.iter().enumerate() {
        let units = std::array::from_fn(|u| {
            Some((
                targets[(u + m) % 4],
                *mode,
                formats[(u + m) % formats.len()],
            ))
        });
        keys.push(FragmentKey {
            units,
            color_sum: m % 2 == 0,
            fog: [
                None,
                Some(FogMode::Linear),
                Some(FogMode::Exp),
                Some(FogMode::Exp2),
            ][m % 4],
        });
    }
    keys
}

#[test]
fn generated_stages_compile_and_link() {
    let opts = vitrail_glsl::Options::default();
    let vks = vertex_keys();
    let fks = fragment_keys();
    let n = vks.len().max(fks.len());
    for i in 0..n {
        let key = StageKey {
            vertex: Some(vks[i % vks.len()].clone()),
            fragment: Some(fks[i % fks.len()].clone()),
        };
        let (vs, fs) = generate(&key, &[], &[]);
        if let Err(d) = vitrail_glsl::link_program(&vs, &fs, &opts) {
            panic!(
                "key {key:?}\n{d}\n--- vertex\n{}\n--- fragment\n{}",
                vs[0].text, fs[0].text
            );
        }
    }
}

#[test]
fn generated_stages_are_strict_glsl_110() {
    // The generated code must not rely on the lenient mode's extensions.
    let opts = vitrail_glsl::Options {
        strict: true,
        ..Default::default()
    };
    for vk in vertex_keys() {
        let fk = fragment_keys().pop().expect("keys");
        let (vs, fs) = generate(
            &StageKey {
                vertex: Some(vk),
                fragment: Some(fk),
            },
            &[],
            &[],
        );
        if let Err(d) = vitrail_glsl::link_program(&vs, &fs, &opts) {
            panic!(
                "{d}\n--- vertex\n{}\n--- fragment\n{}",
                vs[0].text, fs[0].text
            );
        }
    }
}
