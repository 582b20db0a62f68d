//! Texture lookups through the interpreter: the unit comes from the arena, coordinates are
//! built per `SamplerKind` (1D lowered to 2D, shadow to 3D with the reference in r, or naga's
//! depth images), LOD is implicit with bias in fragment shaders and explicit otherwise.
//! Expected texels are picked by hand from the small textures built here.

#![allow(
    clippy::needless_range_loop,
    reason = "lane-indexed loops mirror the SoA layout"
)]

mod common;

use std::sync::Arc;

use common::*;
use vitrail_kernel::texture::{
    BaseFormat, CompareFunc, Image, MagFilter, MinFilter, SamplerParams, Texture, TextureTarget,
};
use vitrail_kernel::{BindingMap, BindingTarget, IoKind, SamplerKind, TextureUnit};

fn tex_bindings(kind: SamplerKind) -> BindingMap {
    BindingMap {
        entries: vec![
            (0, BindingTarget::Legacy),
            (
                1,
                BindingTarget::Texture {
                    unit_offset: 0,
                    kind,
                },
            ),
            (2, BindingTarget::Sampler),
        ],
    }
}

fn image(w: u32, h: u32, texels: Vec<[f32; 4]>) -> Option<Image> {
    Some(Image {
        width: w,
        height: h,
        depth: 1,
        texels,
    })
}

fn nearest() -> SamplerParams {
    SamplerParams {
        min_filter: MinFilter::Nearest,
        mag_filter: MagFilter::Nearest,
        ..SamplerParams::default()
    }
}

const RED: [f32; 4] = [1.0, 0.0, 0.0, 1.0];
const GREEN: [f32; 4] = [0.0, 1.0, 0.0, 1.0];
const BLUE: [f32; 4] = [0.0, 0.0, 1.0, 1.0];

/// 4x4 red level 0, 2x2 green level 1, 1x1 blue level 2; nearest-mipmap-nearest.
fn mip_unit() -> TextureUnit {
    let tex = Texture {
        target: TextureTarget::D2,
        format: BaseFormat::Rgba,
        faces: vec![vec![
            image(4, 4, vec![RED; 16]),
            image(2, 2, vec![GREEN; 4]),
            image(1, 1, vec![BLUE]),
        ]],
        params: SamplerParams {
            min_filter: MinFilter::NearestMipmapNearest,
            ..nearest()
        },
    };
    TextureUnit {
        tex_2d: Some(Arc::new(tex)),
        ..TextureUnit::default()
    }
}

fn env_with(unit_no: i32, units: Vec<TextureUnit>) -> Env {
    let mut env = Env {
        units,
        ..Env::default()
    };
    env.put_i32(0, unit_no);
    env
}

/// Fragment quad whose `uv` varies by `step` per pixel.
fn uv_quad(step: f32) -> Vec<[f32; 4]> {
    (0..4)
        .map(|i| {
            [
                0.1 + step * (i & 1) as f32,
                0.1 + step * (i >> 1) as f32,
                0.0,
                0.0,
            ]
        })
        .collect()
}

#[test]
fn implicit_lod_and_bias_select_mip_levels() {
    let src = "#version 450
layout(binding=1) uniform texture2D t__t; layout(binding=2) uniform sampler t__s;
layout(location=16) in vec2 uv;
layout(location=0) out vec4 o; layout(location=1) out vec4 b1; layout(location=2) out vec4 b2;
void main() {
    o = texture(sampler2D(t__t, t__s), uv);
    b1 = texture(sampler2D(t__t, t__s), uv, 1.0);
    b2 = texture(sampler2D(t__t, t__s), uv, 5.0);
}";
    let k = fs(src, &tex_bindings(SamplerKind::D2));
    let env = env_with(0, vec![mip_unit()]);
    // One texel of level 0 per pixel: λ = 0 → level 0; bias 1 → level 1; bias 5 → clamped to 2.
    let (out, _) = run_fs(&*k, &env, &[(IoKind::Location(16), uv_quad(0.25))], 0xF).unwrap();
    for l in 0..4 {
        assert_eq!(out.get(IoKind::Location(0))[l], RED, "lane {l}");
        assert_eq!(out.get(IoKind::Location(1))[l], GREEN, "lane {l}");
        assert_eq!(out.get(IoKind::Location(2))[l], BLUE, "lane {l}");
    }
    // Minified 2x (two level-0 texels per pixel): λ = 1 → level 1.
    let (out, _) = run_fs(&*k, &env, &[(IoKind::Location(16), uv_quad(0.5))], 0xF).unwrap();
    assert_eq!(out.get(IoKind::Location(0))[0], GREEN);
}

#[test]
fn explicit_lod_in_fragment_and_vertex_shaders() {
    let fsrc = "#version 450
layout(binding=1) uniform texture2D t__t; layout(binding=2) uniform sampler t__s;
layout(location=16) in vec2 uv;
layout(location=0) out vec4 o;
void main() { o = textureLod(sampler2D(t__t, t__s), uv, uv.x * 10.0); }";
    let k = fs(fsrc, &tex_bindings(SamplerKind::D2));
    let env = env_with(0, vec![mip_unit()]);
    let uv: Vec<[f32; 4]> = vec![
        [0.0, 0.5, 0.0, 0.0],
        [0.1, 0.5, 0.0, 0.0],
        [0.2, 0.5, 0.0, 0.0],
        [0.09, 0.5, 0.0, 0.0],
    ];
    let (out, _) = run_fs(&*k, &env, &[(IoKind::Location(16), uv)], 0xF).unwrap();
    let o = out.get(IoKind::Location(0));
    // Per-lane LOD 0, 1, 2 and 0.9 (nearest mip: level round(0.9) = 1 per GL 2.1 §3.8.8).
    assert_eq!([o[0], o[1], o[2], o[3]], [RED, GREEN, BLUE, GREEN]);

    let vsrc = "#version 450
layout(binding=1) uniform texture2D t__t; layout(binding=2) uniform sampler t__s;
layout(location=16) in vec2 uv;
layout(location=16) out vec4 c;
void main() { gl_Position = vec4(0.0); c = textureLod(sampler2D(t__t, t__s), uv, 2.0); }";
    let k = vs(vsrc, &tex_bindings(SamplerKind::D2));
    let out = run_vs(&*k, &env, &[(IoKind::Location(16), uv_quad(0.3))], 4).unwrap();
    assert_eq!(out.get(IoKind::Location(16))[3], BLUE);
}

#[test]
fn one_d_texture_lowered_to_2d_uses_s() {
    let src = "#version 450
layout(binding=1) uniform texture2D t__t; layout(binding=2) uniform sampler t__s;
layout(location=16) in vec2 uv;
layout(location=0) out vec4 o;
void main() { o = texture(sampler2D(t__t, t__s), vec2(uv.x, 0.5)); }";
    let k = fs(src, &tex_bindings(SamplerKind::D1));
    let texels = vec![RED, GREEN, BLUE, [1.0; 4]];
    let tex = Texture {
        target: TextureTarget::D1,
        format: BaseFormat::Rgba,
        faces: vec![vec![image(4, 1, texels.clone())]],
        params: nearest(),
    };
    let env = env_with(
        0,
        vec![TextureUnit {
            tex_1d: Some(Arc::new(tex)),
            ..TextureUnit::default()
        }],
    );
    let uv: Vec<[f32; 4]> = (0..4)
        .map(|i| [0.125 + 0.25 * i as f32, 0.9, 0.0, 0.0])
        .collect();
    let (out, _) = run_fs(&*k, &env, &[(IoKind::Location(16), uv)], 0xF).unwrap();
    for l in 0..4 {
        assert_eq!(out.get(IoKind::Location(0))[l], texels[l], "lane {l}");
    }
}

fn depth_unit() -> TextureUnit {
    // 2x1 depth texture: left texel 0.25, right 0.75; compare LEQUAL (ref <= D passes).
    let tex = Texture {
        target: TextureTarget::D2,
        format: BaseFormat::DepthComponent,
        faces: vec![vec![image(
            2,
            1,
            vec![[0.25, 0.0, 0.0, 1.0], [0.75, 0.0, 0.0, 1.0]],
        )]],
        params: SamplerParams {
            compare: true,
            compare_func: CompareFunc::Lequal,
            ..nearest()
        },
    };
    TextureUnit {
        tex_2d: Some(Arc::new(tex)),
        ..TextureUnit::default()
    }
}

#[test]
fn shadow_compare_with_reference_in_r() {
    // The front end's lowering: a naga 3D image whose coordinate carries (s, t, ref).
    let src = "#version 450
layout(binding=1) uniform texture3D t__t; layout(binding=2) uniform sampler t__s;
layout(location=16) in vec3 p;
layout(location=0) out vec4 o;
void main() { o = textureLod(sampler3D(t__t, t__s), p, 0.0); }";
    let k = fs(src, &tex_bindings(SamplerKind::Shadow2D));
    let env = env_with(0, vec![depth_unit()]);
    let p = vec![
        [0.25, 0.5, 0.2, 0.0],
        [0.25, 0.5, 0.5, 0.0],
        [0.75, 0.5, 0.5, 0.0],
        [0.75, 0.5, 0.9, 0.0],
    ];
    let (out, _) = run_fs(&*k, &env, &[(IoKind::Location(16), p)], 0xF).unwrap();
    let o = out.get(IoKind::Location(0));
    // DEPTH_TEXTURE_MODE LUMINANCE: (r, r, r, 1).
    assert_eq!(
        [o[0], o[1], o[2], o[3]],
        [
            [1.0; 4],
            [0.0, 0.0, 0.0, 1.0],
            [1.0; 4],
            [0.0, 0.0, 0.0, 1.0]
        ]
    );
}

#[test]
fn shadow_compare_through_naga_depth_image() {
    let src = "#version 450
layout(binding=1) uniform texture2D t__t; layout(binding=2) uniform samplerShadow t__s;
layout(location=16) in vec3 p;
layout(location=0) out vec4 o;
void main() { float r = texture(sampler2DShadow(t__t, t__s), p); o = vec4(r, r, r, 1.0); }";
    let k = fs(src, &tex_bindings(SamplerKind::Shadow2D));
    let env = env_with(0, vec![depth_unit()]);
    let p = vec![
        [0.25, 0.5, 0.2, 0.0],
        [0.25, 0.5, 0.5, 0.0],
        [0.75, 0.5, 0.5, 0.0],
        [0.75, 0.5, 0.9, 0.0],
    ];
    let (out, _) = run_fs(&*k, &env, &[(IoKind::Location(16), p)], 0xF).unwrap();
    let o = out.get(IoKind::Location(0));
    assert_eq!([o[0][0], o[1][0], o[2][0], o[3][0]], [1.0, 0.0, 1.0, 0.0]);
}

#[test]
fn unit_number_out_of_range_samples_incomplete() {
    let src = "#version 450
layout(binding=1) uniform texture2D t__t; layout(binding=2) uniform sampler t__s;
layout(location=16) in vec2 uv;
layout(location=0) out vec4 o;
void main() { o = texture(sampler2D(t__t, t__s), uv); }";
    let k = fs(src, &tex_bindings(SamplerKind::D2));
    for unit in [-1, 1, 1000] {
        let env = env_with(unit, vec![mip_unit()]);
        let (out, _) = run_fs(&*k, &env, &[(IoKind::Location(16), uv_quad(0.25))], 0xF).unwrap();
        assert_eq!(
            out.get(IoKind::Location(0))[0],
            [0.0, 0.0, 0.0, 1.0],
            "unit {unit}"
        );
    }
}

#[test]
fn texture_size_query() {
    let src = "#version 450
layout(binding=1) uniform texture2D t__t; layout(binding=2) uniform sampler t__s;
layout(location=0) out vec4 o;
void main() {
    ivec2 s0 = textureSize(sampler2D(t__t, t__s), 0);
    ivec2 s1 = textureSize(sampler2D(t__t, t__s), 1);
    o = vec4(s0, s1);
}";
    let k = fs(src, &tex_bindings(SamplerKind::D2));
    let env = env_with(0, vec![mip_unit()]);
    let (out, _) = run_fs(&*k, &env, &[], 0xF).unwrap();
    assert_eq!(out.get(IoKind::Location(0))[0], [4.0, 4.0, 2.0, 2.0]);
}
