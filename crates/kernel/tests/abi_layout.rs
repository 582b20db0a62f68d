//! Pins the kernel ABI: the std140 layout of the legacy state block (offsets worked out by hand
//! below from the std140 rules of GLSL 4.50 §7.6.2.2 — vec4/mat columns aligned 16, a vec3 is 12
//! bytes aligned 16, arrays and structs aligned 16 with sizes rounded up to 16) and the SoA
//! index formula of `abi.rs`.

use std::mem::{offset_of, size_of};

use vitrail_kernel::soa_index;
use vitrail_kernel::state::{
    DepthRange, Fog, LegacyState, LightModel, LightModelProducts, LightProducts, LightSource,
    Material, PointParams, legacy_member_offsets,
};

#[test]
fn light_source_layout() {
    // ambient, diffuse, specular, position, halfVector: five vec4 = 80 bytes; spotDirection
    // (vec3, align 16) at 80 takes 12, so the floats follow at 92, 96, …, 112; size 116 → 128.
    type L = LightSource;
    assert_eq!(offset_of!(L, ambient), 0);
    assert_eq!(offset_of!(L, diffuse), 16);
    assert_eq!(offset_of!(L, specular), 32);
    assert_eq!(offset_of!(L, position), 48);
    assert_eq!(offset_of!(L, half_vector), 64);
    assert_eq!(offset_of!(L, spot_direction), 80);
    assert_eq!(offset_of!(L, spot_exponent), 92);
    assert_eq!(offset_of!(L, spot_cutoff), 96);
    assert_eq!(offset_of!(L, spot_cos_cutoff), 100);
    assert_eq!(offset_of!(L, constant_attenuation), 104);
    assert_eq!(offset_of!(L, linear_attenuation), 108);
    assert_eq!(offset_of!(L, quadratic_attenuation), 112);
    assert_eq!(size_of::<L>(), 128);
}

#[test]
fn small_struct_layouts() {
    // Material: four vec4 then shininess at 64; 68 → 80.
    assert_eq!(offset_of!(Material, emission), 0);
    assert_eq!(offset_of!(Material, ambient), 16);
    assert_eq!(offset_of!(Material, diffuse), 32);
    assert_eq!(offset_of!(Material, specular), 48);
    assert_eq!(offset_of!(Material, shininess), 64);
    assert_eq!(size_of::<Material>(), 80);
    // DepthRange: three floats, 12 → 16.
    assert_eq!(offset_of!(DepthRange, near), 0);
    assert_eq!(offset_of!(DepthRange, far), 4);
    assert_eq!(offset_of!(DepthRange, diff), 8);
    assert_eq!(size_of::<DepthRange>(), 16);
    // Point: seven floats, 28 → 32.
    assert_eq!(offset_of!(PointParams, size), 0);
    assert_eq!(offset_of!(PointParams, fade_threshold_size), 12);
    assert_eq!(offset_of!(PointParams, distance_quadratic_attenuation), 24);
    assert_eq!(size_of::<PointParams>(), 32);
    // Fog: vec4 colour then four floats from 16; 32.
    assert_eq!(offset_of!(Fog, color), 0);
    assert_eq!(offset_of!(Fog, density), 16);
    assert_eq!(offset_of!(Fog, start), 20);
    assert_eq!(offset_of!(Fog, end), 24);
    assert_eq!(offset_of!(Fog, scale), 28);
    assert_eq!(size_of::<Fog>(), 32);
    assert_eq!(size_of::<LightModel>(), 16);
    assert_eq!(size_of::<LightModelProducts>(), 16);
    assert_eq!(size_of::<LightProducts>(), 48);
}

/// (member, offset) in declaration order, accumulated by hand:
/// mat4 = 64, mat4[8] = 512, mat3 = 3 columns × 16 = 48.
const EXPECTED: &[(&str, usize)] = &[
    ("gl_ModelViewMatrix", 0),
    ("gl_ProjectionMatrix", 64),
    ("gl_ModelViewProjectionMatrix", 128),
    ("gl_TextureMatrix", 192),
    ("gl_NormalMatrix", 704),
    ("gl_ModelViewMatrixInverse", 752),
    ("gl_ProjectionMatrixInverse", 816),
    ("gl_ModelViewProjectionMatrixInverse", 880),
    ("gl_TextureMatrixInverse", 944),
    ("gl_ModelViewMatrixTranspose", 1456),
    ("gl_ProjectionMatrixTranspose", 1520),
    ("gl_ModelViewProjectionMatrixTranspose", 1584),
    ("gl_TextureMatrixTranspose", 1648),
    ("gl_ModelViewMatrixInverseTranspose", 2160),
    ("gl_ProjectionMatrixInverseTranspose", 2224),
    ("gl_ModelViewProjectionMatrixInverseTranspose", 2288),
    ("gl_TextureMatrixInverseTranspose", 2352),
    // 2352 + 512 = 2864: a float.
    ("gl_NormalScale", 2864),
    // A struct aligns to 16: 2868 → 2880; DepthRange is 16.
    ("gl_DepthRange", 2880),
    // vec4[6] = 96.
    ("gl_ClipPlane", 2896),
    // PointParams is 32.
    ("gl_Point", 2992),
    // Material is 80, twice.
    ("gl_FrontMaterial", 3024),
    ("gl_BackMaterial", 3104),
    // LightSource[8] = 8 × 128 = 1024.
    ("gl_LightSource", 3184),
    ("gl_LightModel", 4208),
    ("gl_FrontLightModelProduct", 4224),
    ("gl_BackLightModelProduct", 4240),
    // LightProducts[8] = 8 × 48 = 384.
    ("gl_FrontLightProduct", 4256),
    ("gl_BackLightProduct", 4640),
    // vec4[8] = 128 each from here on.
    ("gl_TextureEnvColor", 5024),
    ("gl_EyePlaneS", 5152),
    ("gl_EyePlaneT", 5280),
    ("gl_EyePlaneR", 5408),
    ("gl_EyePlaneQ", 5536),
    ("gl_ObjectPlaneS", 5664),
    ("gl_ObjectPlaneT", 5792),
    ("gl_ObjectPlaneR", 5920),
    ("gl_ObjectPlaneQ", 6048),
    // Fog is 32: the block ends at 6208.
    ("gl_Fog", 6176),
];

#[test]
fn legacy_state_offsets_are_std140() {
    let table = legacy_member_offsets();
    assert_eq!(table.len(), EXPECTED.len(), "member count");
    for (got, want) in table.iter().zip(EXPECTED) {
        assert_eq!(got, want, "member {}", want.0);
    }
    // The same pins straight on the struct, for the fields the table names by GLSL name.
    assert_eq!(offset_of!(LegacyState, light_source), 3184);
    assert_eq!(offset_of!(LegacyState, fog), 6176);
    assert_eq!(size_of::<LegacyState>(), 6208);
    assert_eq!(LegacyState::SIZE, 6208);
}

#[test]
fn legacy_state_bytes_are_the_struct() {
    let mut s = LegacyState::default();
    s.light_source[2].spot_exponent = 7.5;
    s.fog.scale = -2.0;
    let bytes = s.as_bytes();
    assert_eq!(bytes.len(), 6208);
    let f32_at = |off: usize| f32::from_le_bytes(bytes[off..off + 4].try_into().unwrap());
    // light 2's spotExponent: 3184 + 2·128 + 92.
    assert_eq!(f32_at(3184 + 2 * 128 + 92), 7.5);
    assert_eq!(f32_at(6176 + 28), -2.0);
    // gl_NormalScale's default is 1, gl_DepthRange.far is 1.
    assert_eq!(f32_at(2864), 1.0);
    assert_eq!(f32_at(2880 + 4), 1.0);
}

#[test]
fn soa_index_formula() {
    // buf[(slot·4 + component)·lanes + lane]
    assert_eq!(soa_index(0, 0, 0, 8), 0);
    assert_eq!(soa_index(0, 0, 7, 8), 7);
    assert_eq!(soa_index(0, 1, 0, 8), 8);
    assert_eq!(soa_index(1, 0, 0, 8), 32);
    assert_eq!(soa_index(2, 3, 1, 8), 89);
    assert_eq!(soa_index(5, 2, 3, 4), 91);
    // Over a 3-slot, 16-lane buffer every (slot, component, lane) has its own index, and the
    // indices fill 0..3·4·16 exactly.
    let lanes = 16;
    let mut seen = vec![false; 3 * 4 * lanes];
    for slot in 0..3 {
        for c in 0..4 {
            for l in 0..lanes {
                let i = soa_index(slot, c, l, lanes);
                assert!(!seen[i], "index {i} twice");
                seen[i] = true;
            }
        }
    }
    assert!(seen.iter().all(|&s| s));
}
