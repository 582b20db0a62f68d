//! The legacy state block upload: GL state → [`LegacyState`] with every derived value of
//! GLSL 1.10 §7.5 (inverses, transposes, normal matrix, products, half vectors).

use glam::{Mat4, Vec3, Vec4};
use vitrail_kernel::state::{self, LegacyState};

use crate::Context;
use crate::lighting::{ColorMaterialMode, MaterialState};
use crate::{LOC_COLOR, consts as c};
use crate::{N_CLIP_PLANES, N_LIGHTS, N_TEX_COORDS, N_TEX_UNITS};

fn m4(m: Mat4) -> state::Mat4 {
    m.to_cols_array_2d()
}

fn v4(v: Vec4) -> state::Vec4 {
    v.to_array()
}

/// `gl_NormalMatrix`: the upper-left 3x3 of (M⁻¹)ᵀ, each column padded to a vec4.
pub(crate) fn normal_matrix(mv: Mat4) -> state::Mat3 {
    let it = mv.inverse().transpose();
    let c = it.to_cols_array_2d();
    [
        [c[0][0], c[0][1], c[0][2], 0.0],
        [c[1][0], c[1][1], c[1][2], 0.0],
        [c[2][0], c[2][1], c[2][2], 0.0],
    ]
}

/// GL 2.1 §2.11.3: the rescale factor is 1 / ‖(m31, m32, m33)‖ of M⁻¹, the third row of the
/// inverse's upper-left 3x3.
pub(crate) fn normal_scale(mv: Mat4) -> f32 {
    let inv = mv.inverse();
    let row = Vec3::new(inv.x_axis.z, inv.y_axis.z, inv.z_axis.z);
    let len = row.length();
    if len > 0.0 && len.is_finite() {
        1.0 / len
    } else {
        1.0
    }
}

/// The half vector Mesa publishes as `gl_LightSource[i].halfVector`
/// (`STATE_LIGHT_HALF_VECTOR`): normalize(normalize(P.xyz) + (0, 0, 1)), w = 1, for every
/// light. GL 2.1 §2.14.1 defines h for a non-local viewer and a directional light; for a
/// positional light there is no single vector and Mesa uses the same formula on P.xyz.
pub(crate) fn half_vector(position: Vec4) -> Vec4 {
    let p = position.truncate().normalize_or_zero();
    let h = (p + Vec3::Z).normalize_or_zero();
    h.extend(1.0)
}

fn material(m: &MaterialState) -> state::Material {
    state::Material {
        emission: v4(m.emission),
        ambient: v4(m.ambient),
        diffuse: v4(m.diffuse),
        specular: v4(m.specular),
        shininess: m.shininess,
        _pad: [0.0; 3],
    }
}

/// rgb = a × b, alpha = the material's alpha (Mesa's `STATE_LIGHTPROD`).
fn product(light: Vec4, mat: Vec4) -> state::Vec4 {
    let p = light * mat;
    [p.x, p.y, p.z, mat.w]
}

impl Context {
    /// The material as lighting sees it: with `COLOR_MATERIAL` enabled, the tracked colours
    /// follow the current colour (GL 2.1 §2.14.3).
    pub(crate) fn effective_materials(&self) -> (MaterialState, MaterialState) {
        let (mut front, mut back) = (self.lighting.front, self.lighting.back);
        if self.caps.color_material {
            let col = self.arrays.current[LOC_COLOR];
            let apply = |m: &mut MaterialState| match self.lighting.color_material_mode {
                ColorMaterialMode::Emission => m.emission = col,
                ColorMaterialMode::Ambient => m.ambient = col,
                ColorMaterialMode::Diffuse => m.diffuse = col,
                ColorMaterialMode::Specular => m.specular = col,
                ColorMaterialMode::AmbientAndDiffuse => {
                    m.ambient = col;
                    m.diffuse = col;
                }
            };
            let face = self.lighting.color_material_face;
            if face != c::BACK {
                apply(&mut front);
            }
            if face != c::FRONT {
                apply(&mut back);
            }
        }
        (front, back)
    }

    /// Builds the legacy block from the current state.
    pub(crate) fn legacy_state(&self) -> LegacyState {
        let mut s = LegacyState::default();
        let mv = self.matrices.modelview.top();
        let p = self.matrices.projection.top();
        let mvp = p * mv;
        let fam = |m: Mat4| {
            (
                m4(m),
                m4(m.inverse()),
                m4(m.transpose()),
                m4(m.inverse().transpose()),
            )
        };
        (
            s.model_view_matrix,
            s.model_view_matrix_inverse,
            s.model_view_matrix_transpose,
            s.model_view_matrix_inverse_transpose,
        ) = fam(mv);
        (
            s.projection_matrix,
            s.projection_matrix_inverse,
            s.projection_matrix_transpose,
            s.projection_matrix_inverse_transpose,
        ) = fam(p);
        (
            s.model_view_projection_matrix,
            s.model_view_projection_matrix_inverse,
            s.model_view_projection_matrix_transpose,
            s.model_view_projection_matrix_inverse_transpose,
        ) = fam(mvp);
        for i in 0..N_TEX_COORDS {
            let t = self.matrices.texture[i].top();
            (
                s.texture_matrix[i],
                s.texture_matrix_inverse[i],
                s.texture_matrix_transpose[i],
                s.texture_matrix_inverse_transpose[i],
            ) = fam(t);
        }
        s.normal_matrix = normal_matrix(mv);
        s.normal_scale = normal_scale(mv);
        let (near, far) = self.frag.depth_range;
        s.depth_range = state::DepthRange {
            near,
            far,
            diff: far - near,
            _pad: 0.0,
        };
        for i in 0..N_CLIP_PLANES {
            s.clip_plane[i] = v4(self.lighting.clip_planes[i]);
        }
        s.point.size = self.frag.point_size;

        let l = &self.lighting;
        let (front, back) = self.effective_materials();
        s.front_material = material(&front);
        s.back_material = material(&back);
        for i in 0..N_LIGHTS {
            let li = &l.lights[i];
            s.light_source[i] = state::LightSource {
                ambient: v4(li.ambient),
                diffuse: v4(li.diffuse),
                specular: v4(li.specular),
                position: v4(li.position),
                half_vector: v4(half_vector(li.position)),
                spot_direction: li.spot_direction.to_array(),
                spot_exponent: li.spot_exponent,
                spot_cutoff: li.spot_cutoff,
                spot_cos_cutoff: if li.spot_cutoff == 180.0 {
                    -1.0
                } else {
                    li.spot_cutoff.to_radians().cos()
                },
                constant_attenuation: li.attenuation[0],
                linear_attenuation: li.attenuation[1],
                quadratic_attenuation: li.attenuation[2],
                _pad: [0.0; 3],
            };
            for (dst, m) in [
                (&mut s.front_light_product[i], &front),
                (&mut s.back_light_product[i], &back),
            ] {
                *dst = state::LightProducts {
                    ambient: product(li.ambient, m.ambient),
                    diffuse: product(li.diffuse, m.diffuse),
                    specular: product(li.specular, m.specular),
                };
            }
        }
        s.light_model.ambient = v4(l.model_ambient);
        // GLSL 1.10 §7.5: sceneColor = Ecm + Acm × Acs; alpha is the diffuse alpha (Mesa).
        let scene = |m: &MaterialState| {
            let v = m.emission + m.ambient * l.model_ambient;
            [v.x, v.y, v.z, m.diffuse.w]
        };
        s.front_light_model_product.scene_color = scene(&front);
        s.back_light_model_product.scene_color = scene(&back);
        for i in 0..N_TEX_UNITS {
            s.texture_env_color[i] = v4(l.env_color[i]);
        }
        for i in 0..N_TEX_COORDS {
            let g = &l.texgen[i];
            s.eye_plane_s[i] = v4(g[0].eye_plane);
            s.eye_plane_t[i] = v4(g[1].eye_plane);
            s.eye_plane_r[i] = v4(g[2].eye_plane);
            s.eye_plane_q[i] = v4(g[3].eye_plane);
            s.object_plane_s[i] = v4(g[0].object_plane);
            s.object_plane_t[i] = v4(g[1].object_plane);
            s.object_plane_r[i] = v4(g[2].object_plane);
            s.object_plane_q[i] = v4(g[3].object_plane);
        }
        let span = l.fog_end - l.fog_start;
        s.fog = state::Fog {
            color: v4(l.fog_color),
            density: l.fog_density,
            start: l.fog_start,
            end: l.fog_end,
            // Mesa uses 1 when end = start rather than an infinity.
            scale: if span == 0.0 { 1.0 } else { 1.0 / span },
        };
        s
    }

    /// The legacy block a draw issued now would see (for tests and debugging tools).
    pub fn legacy_snapshot(&self) -> LegacyState {
        self.legacy_state()
    }
}
