//! The legacy GL state block: every built-in uniform of GLSL 1.10 §7.5 in one `#[repr(C)]` type.
//!
//! The front end declares the same block in GLSL ([`LEGACY_STATE_GLSL`], std140, binding 0) and
//! a test in `vitrail-glsl` checks that naga's member offsets equal the `offset_of!` values here,
//! so compiled code and Rust agree on one layout.

/// A column-major `mat4` as std140 lays it out.
pub type Mat4 = [[f32; 4]; 4];
/// A std140 `mat3`: three columns, each padded to a `vec4`.
pub type Mat3 = [[f32; 4]; 3];
/// A `vec4`.
pub type Vec4 = [f32; 4];

/// Texture coordinate sets, lights and clip planes of this implementation (GL 2.1 minimums or
/// more). The front end publishes them as the `gl_Max*` constants.
pub const MAX_TEXTURE_COORDS: usize = 8;
/// `gl_MaxLights`.
pub const MAX_LIGHTS: usize = 8;
/// `gl_MaxClipPlanes`.
pub const MAX_CLIP_PLANES: usize = 6;
/// `gl_MaxTextureUnits` (fixed-function units).
pub const MAX_TEXTURE_UNITS: usize = 8;
/// `gl_MaxTextureImageUnits` / `gl_MaxCombinedTextureImageUnits`.
pub const MAX_TEXTURE_IMAGE_UNITS: usize = 16;
/// `gl_MaxDrawBuffers`.
pub const MAX_DRAW_BUFFERS: usize = 8;

/// `gl_DepthRangeParameters` (GLSL 1.10 §7.5).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DepthRange {
    pub near: f32,
    pub far: f32,
    pub diff: f32,
    pub _pad: f32,
}

/// `gl_PointParameters`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PointParams {
    pub size: f32,
    pub size_min: f32,
    pub size_max: f32,
    pub fade_threshold_size: f32,
    pub distance_constant_attenuation: f32,
    pub distance_linear_attenuation: f32,
    pub distance_quadratic_attenuation: f32,
    pub _pad: f32,
}

/// `gl_MaterialParameters`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Material {
    pub emission: Vec4,
    pub ambient: Vec4,
    pub diffuse: Vec4,
    pub specular: Vec4,
    pub shininess: f32,
    pub _pad: [f32; 3],
}

/// `gl_LightSourceParameters`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LightSource {
    pub ambient: Vec4,
    pub diffuse: Vec4,
    pub specular: Vec4,
    pub position: Vec4,
    pub half_vector: Vec4,
    pub spot_direction: [f32; 3],
    pub spot_exponent: f32,
    pub spot_cutoff: f32,
    pub spot_cos_cutoff: f32,
    pub constant_attenuation: f32,
    pub linear_attenuation: f32,
    pub quadratic_attenuation: f32,
    pub _pad: [f32; 3],
}

/// `gl_LightModelParameters`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LightModel {
    pub ambient: Vec4,
}

/// `gl_LightModelProducts`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LightModelProducts {
    pub scene_color: Vec4,
}

/// `gl_LightProducts`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LightProducts {
    pub ambient: Vec4,
    pub diffuse: Vec4,
    pub specular: Vec4,
}

/// `gl_FogParameters`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Fog {
    pub color: Vec4,
    pub density: f32,
    pub start: f32,
    pub end: f32,
    pub scale: f32,
}

/// Every built-in uniform state variable of GLSL 1.10 §7.5, in the order of
/// [`LEGACY_STATE_GLSL`]. The GL state machine fills it (derived values included: inverses,
/// transposes, the normal matrix, light products, half vectors).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegacyState {
    pub model_view_matrix: Mat4,
    pub projection_matrix: Mat4,
    pub model_view_projection_matrix: Mat4,
    pub texture_matrix: [Mat4; MAX_TEXTURE_COORDS],
    pub normal_matrix: Mat3,
    pub model_view_matrix_inverse: Mat4,
    pub projection_matrix_inverse: Mat4,
    pub model_view_projection_matrix_inverse: Mat4,
    pub texture_matrix_inverse: [Mat4; MAX_TEXTURE_COORDS],
    pub model_view_matrix_transpose: Mat4,
    pub projection_matrix_transpose: Mat4,
    pub model_view_projection_matrix_transpose: Mat4,
    pub texture_matrix_transpose: [Mat4; MAX_TEXTURE_COORDS],
    pub model_view_matrix_inverse_transpose: Mat4,
    pub projection_matrix_inverse_transpose: Mat4,
    pub model_view_projection_matrix_inverse_transpose: Mat4,
    pub texture_matrix_inverse_transpose: [Mat4; MAX_TEXTURE_COORDS],
    pub normal_scale: f32,
    pub _pad0: [f32; 3],
    pub depth_range: DepthRange,
    pub clip_plane: [Vec4; MAX_CLIP_PLANES],
    pub point: PointParams,
    pub front_material: Material,
    pub back_material: Material,
    pub light_source: [LightSource; MAX_LIGHTS],
    pub light_model: LightModel,
    pub front_light_model_product: LightModelProducts,
    pub back_light_model_product: LightModelProducts,
    pub front_light_product: [LightProducts; MAX_LIGHTS],
    pub back_light_product: [LightProducts; MAX_LIGHTS],
    pub texture_env_color: [Vec4; MAX_TEXTURE_UNITS],
    pub eye_plane_s: [Vec4; MAX_TEXTURE_COORDS],
    pub eye_plane_t: [Vec4; MAX_TEXTURE_COORDS],
    pub eye_plane_r: [Vec4; MAX_TEXTURE_COORDS],
    pub eye_plane_q: [Vec4; MAX_TEXTURE_COORDS],
    pub object_plane_s: [Vec4; MAX_TEXTURE_COORDS],
    pub object_plane_t: [Vec4; MAX_TEXTURE_COORDS],
    pub object_plane_r: [Vec4; MAX_TEXTURE_COORDS],
    pub object_plane_q: [Vec4; MAX_TEXTURE_COORDS],
    pub fog: Fog,
}

/// The std140 block the front end's prelude declares at binding 0, member for member the same
/// as [`LegacyState`]. The `gl_*Parameters` struct declarations come first.
pub const LEGACY_STATE_GLSL: &str = "\
struct gl_DepthRangeParameters { float near; float far; float diff; };
struct gl_PointParameters { float size; float sizeMin; float sizeMax; float fadeThresholdSize; \
float distanceConstantAttenuation; float distanceLinearAttenuation; \
float distanceQuadraticAttenuation; };
struct gl_MaterialParameters { vec4 emission; vec4 ambient; vec4 diffuse; vec4 specular; \
float shininess; };
struct gl_LightSourceParameters { vec4 ambient; vec4 diffuse; vec4 specular; vec4 position; \
vec4 halfVector; vec3 spotDirection; float spotExponent; float spotCutoff; float spotCosCutoff; \
float constantAttenuation; float linearAttenuation; float quadraticAttenuation; };
struct gl_LightModelParameters { vec4 ambient; };
struct gl_LightModelProducts { vec4 sceneColor; };
struct gl_LightProducts { vec4 ambient; vec4 diffuse; vec4 specular; };
struct gl_FogParameters { vec4 color; float density; float start; float end; float scale; };
layout(std140, binding = 0) uniform gl_LegacyState {
mat4 gl_ModelViewMatrix;
mat4 gl_ProjectionMatrix;
mat4 gl_ModelViewProjectionMatrix;
mat4 gl_TextureMatrix[8];
mat3 gl_NormalMatrix;
mat4 gl_ModelViewMatrixInverse;
mat4 gl_ProjectionMatrixInverse;
mat4 gl_ModelViewProjectionMatrixInverse;
mat4 gl_TextureMatrixInverse[8];
mat4 gl_ModelViewMatrixTranspose;
mat4 gl_ProjectionMatrixTranspose;
mat4 gl_ModelViewProjectionMatrixTranspose;
mat4 gl_TextureMatrixTranspose[8];
mat4 gl_ModelViewMatrixInverseTranspose;
mat4 gl_ProjectionMatrixInverseTranspose;
mat4 gl_ModelViewProjectionMatrixInverseTranspose;
mat4 gl_TextureMatrixInverseTranspose[8];
float gl_NormalScale;
gl_DepthRangeParameters gl_DepthRange;
vec4 gl_ClipPlane[6];
gl_PointParameters gl_Point;
gl_MaterialParameters gl_FrontMaterial;
gl_MaterialParameters gl_BackMaterial;
gl_LightSourceParameters gl_LightSource[8];
gl_LightModelParameters gl_LightModel;
gl_LightModelProducts gl_FrontLightModelProduct;
gl_LightModelProducts gl_BackLightModelProduct;
gl_LightProducts gl_FrontLightProduct[8];
gl_LightProducts gl_BackLightProduct[8];
vec4 gl_TextureEnvColor[8];
vec4 gl_EyePlaneS[8];
vec4 gl_EyePlaneT[8];
vec4 gl_EyePlaneR[8];
vec4 gl_EyePlaneQ[8];
vec4 gl_ObjectPlaneS[8];
vec4 gl_ObjectPlaneT[8];
vec4 gl_ObjectPlaneR[8];
vec4 gl_ObjectPlaneQ[8];
gl_FogParameters gl_Fog;
};
";

/// Byte offsets of the block's members, in declaration order, as `(GLSL name, offset)`. The front
/// end's layout test compares naga's offsets against this table.
pub fn legacy_member_offsets() -> Vec<(&'static str, usize)> {
    use std::mem::offset_of;
    type S = LegacyState;
    vec![
        ("gl_ModelViewMatrix", offset_of!(S, model_view_matrix)),
        ("gl_ProjectionMatrix", offset_of!(S, projection_matrix)),
        (
            "gl_ModelViewProjectionMatrix",
            offset_of!(S, model_view_projection_matrix),
        ),
        ("gl_TextureMatrix", offset_of!(S, texture_matrix)),
        ("gl_NormalMatrix", offset_of!(S, normal_matrix)),
        (
            "gl_ModelViewMatrixInverse",
            offset_of!(S, model_view_matrix_inverse),
        ),
        (
            "gl_ProjectionMatrixInverse",
            offset_of!(S, projection_matrix_inverse),
        ),
        (
            "gl_ModelViewProjectionMatrixInverse",
            offset_of!(S, model_view_projection_matrix_inverse),
        ),
        (
            "gl_TextureMatrixInverse",
            offset_of!(S, texture_matrix_inverse),
        ),
        (
            "gl_ModelViewMatrixTranspose",
            offset_of!(S, model_view_matrix_transpose),
        ),
        (
            "gl_ProjectionMatrixTranspose",
            offset_of!(S, projection_matrix_transpose),
        ),
        (
            "gl_ModelViewProjectionMatrixTranspose",
            offset_of!(S, model_view_projection_matrix_transpose),
        ),
        (
            "gl_TextureMatrixTranspose",
            offset_of!(S, texture_matrix_transpose),
        ),
        (
            "gl_ModelViewMatrixInverseTranspose",
            offset_of!(S, model_view_matrix_inverse_transpose),
        ),
        (
            "gl_ProjectionMatrixInverseTranspose",
            offset_of!(S, projection_matrix_inverse_transpose),
        ),
        (
            "gl_ModelViewProjectionMatrixInverseTranspose",
            offset_of!(S, model_view_projection_matrix_inverse_transpose),
        ),
        (
            "gl_TextureMatrixInverseTranspose",
            offset_of!(S, texture_matrix_inverse_transpose),
        ),
        ("gl_NormalScale", offset_of!(S, normal_scale)),
        ("gl_DepthRange", offset_of!(S, depth_range)),
        ("gl_ClipPlane", offset_of!(S, clip_plane)),
        ("gl_Point", offset_of!(S, point)),
        ("gl_FrontMaterial", offset_of!(S, front_material)),
        ("gl_BackMaterial", offset_of!(S, back_material)),
        ("gl_LightSource", offset_of!(S, light_source)),
        ("gl_LightModel", offset_of!(S, light_model)),
        (
            "gl_FrontLightModelProduct",
            offset_of!(S, front_light_model_product),
        ),
        (
            "gl_BackLightModelProduct",
            offset_of!(S, back_light_model_product),
        ),
        ("gl_FrontLightProduct", offset_of!(S, front_light_product)),
        ("gl_BackLightProduct", offset_of!(S, back_light_product)),
        ("gl_TextureEnvColor", offset_of!(S, texture_env_color)),
        ("gl_EyePlaneS", offset_of!(S, eye_plane_s)),
        ("gl_EyePlaneT", offset_of!(S, eye_plane_t)),
        ("gl_EyePlaneR", offset_of!(S, eye_plane_r)),
        ("gl_EyePlaneQ", offset_of!(S, eye_plane_q)),
        ("gl_ObjectPlaneS", offset_of!(S, object_plane_s)),
        ("gl_ObjectPlaneT", offset_of!(S, object_plane_t)),
        ("gl_ObjectPlaneR", offset_of!(S, object_plane_r)),
        ("gl_ObjectPlaneQ", offset_of!(S, object_plane_q)),
        ("gl_Fog", offset_of!(S, fog)),
    ]
}

impl LegacyState {
    /// Size of the block in bytes.
    pub const SIZE: usize = std::mem::size_of::<LegacyState>();

    /// The block as bytes, for executors that read it by offset like compiled code does.
    pub fn as_bytes(&self) -> &[u8] {
        // The struct is plain `f32` data without padding holes (every pad is an explicit field).
        let words: &[f32] = bytemuck_f32(self);
        // Reinterpret the f32 slice as bytes.
        let len = std::mem::size_of_val(words);
        let ptr = words.as_ptr().cast::<u8>();
        // SAFETY: `words` covers `len` initialised bytes of `self`, and u8 has alignment 1.
        unsafe { std::slice::from_raw_parts(ptr, len) }
    }
}

fn bytemuck_f32(s: &LegacyState) -> &[f32] {
    const N: usize = LegacyState::SIZE / 4;
    let ptr = (s as *const LegacyState).cast::<f32>();
    // SAFETY: `LegacyState` is `repr(C)` and made only of `f32`s (arrays and structs of them,
    // padding explicit), so it is `N` consecutive, initialised, aligned `f32`s.
    unsafe { std::slice::from_raw_parts(ptr, N) }
}

impl Default for LegacyState {
    /// GL 2.1's initial state (GL 2.1 §2.11–2.14, §3.8, table 6.x): identity matrices, light 0
    /// white, the default material, the default light model ambient, depth range [0, 1].
    fn default() -> Self {
        const I4: Mat4 = [
            [1., 0., 0., 0.],
            [0., 1., 0., 0.],
            [0., 0., 1., 0.],
            [0., 0., 0., 1.],
        ];
        const I3: Mat3 = [[1., 0., 0., 0.], [0., 1., 0., 0.], [0., 0., 1., 0.]];
        let material = Material {
            emission: [0., 0., 0., 1.],
            ambient: [0.2, 0.2, 0.2, 1.],
            diffuse: [0.8, 0.8, 0.8, 1.],
            specular: [0., 0., 0., 1.],
            shininess: 0.,
            _pad: [0.; 3],
        };
        let light = |i: usize| {
            let on = if i == 0 { 1. } else { 0. };
            LightSource {
                ambient: [0., 0., 0., 1.],
                diffuse: [on, on, on, 1.],
                specular: [on, on, on, 1.],
                position: [0., 0., 1., 0.],
                half_vector: [0., 0., 1., 0.],
                spot_direction: [0., 0., -1.],
                spot_exponent: 0.,
                spot_cutoff: 180.,
                spot_cos_cutoff: -1.,
                constant_attenuation: 1.,
                linear_attenuation: 0.,
                quadratic_attenuation: 0.,
                _pad: [0.; 3],
            }
        };
        let plane = |k: usize| {
            let mut p = [[0.; 4]; MAX_TEXTURE_COORDS];
            for v in &mut p {
                v[k] = 1.;
            }
            p
        };
        LegacyState {
            model_view_matrix: I4,
            projection_matrix: I4,
            model_view_projection_matrix: I4,
            texture_matrix: [I4; MAX_TEXTURE_COORDS],
            normal_matrix: I3,
            model_view_matrix_inverse: I4,
            projection_matrix_inverse: I4,
            model_view_projection_matrix_inverse: I4,
            texture_matrix_inverse: [I4; MAX_TEXTURE_COORDS],
            model_view_matrix_transpose: I4,
            projection_matrix_transpose: I4,
            model_view_projection_matrix_transpose: I4,
            texture_matrix_transpose: [I4; MAX_TEXTURE_COORDS],
            model_view_matrix_inverse_transpose: I4,
            projection_matrix_inverse_transpose: I4,
            model_view_projection_matrix_inverse_transpose: I4,
            texture_matrix_inverse_transpose: [I4; MAX_TEXTURE_COORDS],
            normal_scale: 1.,
            _pad0: [0.; 3],
            depth_range: DepthRange {
                near: 0.,
                far: 1.,
                diff: 1.,
                _pad: 0.,
            },
            clip_plane: [[0.; 4]; MAX_CLIP_PLANES],
            point: PointParams {
                size: 1.,
                size_min: 0.,
                size_max: 64.,
                fade_threshold_size: 1.,
                distance_constant_attenuation: 1.,
                distance_linear_attenuation: 0.,
                distance_quadratic_attenuation: 0.,
                _pad: 0.,
            },
            front_material: material,
            back_material: material,
            light_source: std::array::from_fn(light),
            light_model: LightModel {
                ambient: [0.2, 0.2, 0.2, 1.],
            },
            // scene colour = emission + material ambient * light model ambient (GL 2.1 §2.14.1)
            front_light_model_product: LightModelProducts {
                scene_color: [0.04, 0.04, 0.04, 1.],
            },
            back_light_model_product: LightModelProducts {
                scene_color: [0.04, 0.04, 0.04, 1.],
            },
            front_light_product: std::array::from_fn(|i| {
                let on = if i == 0 { 1. } else { 0. };
                LightProducts {
                    ambient: [0., 0., 0., 1.],
                    diffuse: [0.8 * on, 0.8 * on, 0.8 * on, 1.],
                    specular: [0., 0., 0., 1.],
                }
            }),
            back_light_product: std::array::from_fn(|i| {
                let on = if i == 0 { 1. } else { 0. };
                LightProducts {
                    ambient: [0., 0., 0., 1.],
                    diffuse: [0.8 * on, 0.8 * on, 0.8 * on, 1.],
                    specular: [0., 0., 0., 1.],
                }
            }),
            texture_env_color: [[0.; 4]; MAX_TEXTURE_UNITS],
            eye_plane_s: plane(0),
            eye_plane_t: plane(1),
            eye_plane_r: [[0.; 4]; MAX_TEXTURE_COORDS],
            eye_plane_q: [[0.; 4]; MAX_TEXTURE_COORDS],
            object_plane_s: plane(0),
            object_plane_t: plane(1),
            object_plane_r: [[0.; 4]; MAX_TEXTURE_COORDS],
            object_plane_q: [[0.; 4]; MAX_TEXTURE_COORDS],
            fog: Fog {
                color: [0.; 4],
                density: 1.,
                start: 0.,
                end: 1.,
                scale: 1.,
            },
        }
    }
}
