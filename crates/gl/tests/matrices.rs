//! Matrix stacks and the derived legacy-state values, against matrices computed by hand from
//! the GL 2.1 §2.11.2 / GLU 1.3 formulas and the GLSL 1.10 §7.5 definitions.

use vitrail_gl::{self as gl, Context};

fn close(a: &[f32], b: &[f32]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-5)
}

fn assert_close(a: &[f32], b: &[f32]) {
    assert!(close(a, b), "\n got {a:?}\nwant {b:?}");
}

fn flat(m: &[[f32; 4]; 4]) -> Vec<f32> {
    m.iter().flatten().copied().collect()
}

const I: [f32; 16] = [
    1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1.,
];

#[test]
fn rotate_translate_scale() {
    let mut c = Context::new(4, 4);
    c.rotate_f(90.0, 0.0, 0.0, 1.0);
    // x → y, y → −x (column-major).
    assert_close(
        &c.get_matrix(gl::MODELVIEW_MATRIX).unwrap(),
        &[
            0., 1., 0., 0., -1., 0., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1.,
        ],
    );
    c.load_identity();
    // The axis is normalized: (0, 0, 5) is the z axis.
    c.rotate_f(90.0, 0.0, 0.0, 5.0);
    assert_close(&c.get_matrix(gl::MODELVIEW_MATRIX).unwrap()[..2], &[0., 1.]);
    c.load_identity();
    c.translate_f(1.0, 2.0, 3.0);
    c.scale_f(2.0, 2.0, 2.0);
    assert_close(
        &c.get_matrix(gl::MODELVIEW_MATRIX).unwrap(),
        &[
            2., 0., 0., 0., 0., 2., 0., 0., 0., 0., 2., 0., 1., 2., 3., 1.,
        ],
    );
    // Rotation about y by 90°: z → x.
    c.load_identity();
    c.rotate_f(90.0, 0.0, 1.0, 0.0);
    let m = c.get_matrix(gl::MODELVIEW_MATRIX).unwrap();
    assert_close(&m[8..12], &[1., 0., 0., 0.]);
    // A zero axis leaves the matrix unchanged.
    c.load_identity();
    c.rotate_f(30.0, 0.0, 0.0, 0.0);
    assert_close(&c.get_matrix(gl::MODELVIEW_MATRIX).unwrap(), &I);
}

#[test]
fn frustum_ortho_perspective_look_at() {
    let mut c = Context::new(4, 4);
    c.matrix_mode(gl::PROJECTION);
    c.frustum(-1.0, 1.0, -1.0, 1.0, 1.0, 3.0);
    // 2n/(r−l) = 1, −(f+n)/(f−n) = −2, −2fn/(f−n) = −3.
    let want = [
        1., 0., 0., 0., 0., 1., 0., 0., 0., 0., -2., -1., 0., 0., -3., 0.,
    ];
    assert_close(&c.get_matrix(gl::PROJECTION_MATRIX).unwrap(), &want);
    c.load_identity();
    // gluPerspective(90°, 1, 1, 3) is the same frustum (cot 45° = 1).
    c.perspective(90.0, 1.0, 1.0, 3.0);
    assert_close(&c.get_matrix(gl::PROJECTION_MATRIX).unwrap(), &want);
    c.load_identity();
    c.ortho(0.0, 2.0, 0.0, 4.0, -1.0, 1.0);
    assert_close(
        &c.get_matrix(gl::PROJECTION_MATRIX).unwrap(),
        &[
            1., 0., 0., 0., 0., 0.5, 0., 0., 0., 0., -1., 0., -1., -1., 0., 1.,
        ],
    );
    c.matrix_mode(gl::MODELVIEW);
    c.look_at(0.0, 0.0, 5.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0);
    assert_close(
        &c.get_matrix(gl::MODELVIEW_MATRIX).unwrap(),
        &[
            1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1., 0., 0., 0., -5., 1.,
        ],
    );
    c.load_identity();
    // Looking down −x from (3, 0, 0): s = f × up = (−1,0,0) × (0,1,0) = (0,0,−1), u = (0,1,0).
    c.look_at(3.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0);
    let m = c.get_matrix(gl::MODELVIEW_MATRIX).unwrap();
    // Rows s, u, −f: x_e = −z, y_e = y, z_e = x − 3.
    assert_close(
        &m,
        &[
            0., 0., 1., 0., 0., 1., 0., 0., -1., 0., 0., 0., 0., 0., -3., 1.,
        ],
    );
}

#[test]
fn push_pop_and_mult_and_texture_units() {
    let mut c = Context::new(4, 4);
    c.translate_f(1.0, 0.0, 0.0);
    c.push_matrix();
    c.scale_f(3.0, 3.0, 3.0);
    assert_eq!(c.get_stack_depth(gl::MODELVIEW_STACK_DEPTH), Some(2));
    c.pop_matrix();
    assert_close(
        &c.get_matrix(gl::MODELVIEW_MATRIX).unwrap(),
        &[
            1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1., 0., 1., 0., 0., 1.,
        ],
    );
    let t = [
        1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1., 0., 0., 5., 0., 1.,
    ];
    c.mult_matrix_f(&t);
    assert_close(
        &c.get_matrix(gl::MODELVIEW_MATRIX).unwrap()[12..16],
        &[1., 5., 0., 1.],
    );
    c.load_transpose_matrix_f(&[
        1., 0., 0., 7., 0., 1., 0., 8., 0., 0., 1., 9., 0., 0., 0., 1.,
    ]);
    assert_close(
        &c.get_matrix(gl::MODELVIEW_MATRIX).unwrap()[12..16],
        &[7., 8., 9., 1.],
    );
    // Texture matrices are per unit.
    c.active_texture(gl::TEXTURE3);
    c.matrix_mode(gl::TEXTURE);
    c.translate_f(0.5, 0.0, 0.0);
    c.active_texture(gl::TEXTURE0);
    assert_close(&c.get_matrix(gl::TEXTURE_MATRIX).unwrap(), &I);
    let s = c.legacy_snapshot();
    assert_close(&flat(&s.texture_matrix[3])[12..13], &[0.5]);
    assert_close(&flat(&s.texture_matrix_inverse[3])[12..13], &[-0.5]);
    assert_close(&flat(&s.texture_matrix_transpose[3])[3..4], &[0.5]);
    assert_close(&flat(&s.texture_matrix[0]), &I);
}

#[test]
fn derived_matrices() {
    let mut c = Context::new(4, 4);
    c.matrix_mode(gl::PROJECTION);
    c.frustum(-1.0, 1.0, -1.0, 1.0, 1.0, 3.0);
    c.matrix_mode(gl::MODELVIEW);
    c.translate_f(0.0, 0.0, -2.0);
    c.scale_f(2.0, 2.0, 2.0);
    let s = c.legacy_snapshot();
    // MV = T(0,0,−2) S(2): columns (2,0,0,0) (0,2,0,0) (0,0,2,0) (0,0,−2,1).
    let mv = [
        2., 0., 0., 0., 0., 2., 0., 0., 0., 0., 2., 0., 0., 0., -2., 1.,
    ];
    assert_close(&flat(&s.model_view_matrix), &mv);
    // MV⁻¹ = S(1/2) T(0,0,2): columns (.5,0,0,0) (0,.5,0,0) (0,0,.5,0) (0,0,1,1).
    assert_close(
        &flat(&s.model_view_matrix_inverse),
        &[
            0.5, 0., 0., 0., 0., 0.5, 0., 0., 0., 0., 0.5, 0., 0., 0., 1., 1.,
        ],
    );
    assert_close(
        &flat(&s.model_view_matrix_transpose),
        &[
            2., 0., 0., 0., 0., 2., 0., -0., 0., 0., 2., -2., 0., 0., 0., 1.,
        ],
    );
    assert_close(
        &flat(&s.model_view_matrix_inverse_transpose),
        &[
            0.5, 0., 0., 0., 0., 0.5, 0., 0., 0., 0., 0.5, 1., 0., 0., 0., 1.,
        ],
    );
    // MVP = P · MV: P's columns (1,0,0,0) (0,1,0,0) (0,0,−2,−1) (0,0,−3,0).
    // Column 2 = P · (0,0,2,0) = (0,0,−4,−2); column 3 = P · (0,0,−2,1) = (0,0,1,2).
    assert_close(
        &flat(&s.model_view_projection_matrix),
        &[
            2., 0., 0., 0., 0., 2., 0., 0., 0., 0., -4., -2., 0., 0., 1., 2.,
        ],
    );
    // Normal matrix: upper 3x3 of (MV⁻¹)ᵀ = I / 2; rescale factor 1 / ‖(0, 0, 1/2)‖ = 2.
    let nm: Vec<f32> = s.normal_matrix.iter().flatten().copied().collect();
    assert_close(&nm, &[0.5, 0., 0., 0., 0., 0.5, 0., 0., 0., 0., 0.5, 0.]);
    assert!((s.normal_scale - 2.0).abs() < 1e-6);
    assert_close(
        &flat(&s.projection_matrix_inverse)[10..12],
        &[0., -1.0 / 3.0],
    );
}

#[test]
fn depth_range_fog_point() {
    let mut c = Context::new(4, 4);
    c.depth_range(0.25, 0.75);
    c.fog_f(gl::FOG_START, 2.0);
    c.fog_f(gl::FOG_END, 6.0);
    c.fog_f(gl::FOG_DENSITY, 0.5);
    c.fog_fv(gl::FOG_COLOR, &[0.1, 0.2, 0.3, 1.0]);
    c.point_size(3.0);
    let s = c.legacy_snapshot();
    assert_eq!(
        (s.depth_range.near, s.depth_range.far, s.depth_range.diff),
        (0.25, 0.75, 0.5)
    );
    assert_eq!(
        (s.fog.start, s.fog.end, s.fog.density, s.fog.scale),
        (2.0, 6.0, 0.5, 0.25)
    );
    assert_eq!(s.fog.color, [0.1, 0.2, 0.3, 1.0]);
    assert_eq!(s.point.size, 3.0);
}

#[test]
fn lights_are_stored_in_eye_space() {
    let mut c = Context::new(4, 4);
    c.translate_f(0.0, 0.0, -5.0);
    c.light_fv(gl::LIGHT1, gl::POSITION, &[0.0, 0.0, 0.0, 1.0]);
    c.load_identity();
    c.rotate_f(90.0, 0.0, 1.0, 0.0);
    c.light_fv(gl::LIGHT2, gl::POSITION, &[0.0, 0.0, 1.0, 0.0]);
    c.light_fv(gl::LIGHT2, gl::SPOT_DIRECTION, &[0.0, 0.0, -1.0]);
    // Changing the modelview afterwards does not move them.
    c.load_identity();
    let s = c.legacy_snapshot();
    assert_close(&s.light_source[1].position, &[0., 0., -5., 1.]);
    assert_close(&s.light_source[2].position, &[1., 0., 0., 0.]);
    assert_close(&s.light_source[2].spot_direction, &[-1., 0., 0.]);
    // Half vectors: normalize(normalize(P.xyz) + (0, 0, 1)), w = 1 (Mesa).
    assert_close(&s.light_source[0].half_vector, &[0., 0., 1., 1.]);
    let h = std::f32::consts::FRAC_1_SQRT_2;
    assert_close(&s.light_source[2].half_vector, &[h, 0., h, 1.]);
    // The positional light at (0, 0, −5): normalize((0,0,−1) + (0,0,1)) is the zero vector.
    assert_close(&s.light_source[1].half_vector[..3], &[0., 0., 0.]);
    assert_eq!(
        c.get_light_fv(gl::LIGHT1, gl::POSITION),
        Some(vec![0., 0., -5., 1.])
    );
}

#[test]
fn spot_products_scene_colour() {
    let mut c = Context::new(4, 4);
    c.light_f(gl::LIGHT0, gl::SPOT_CUTOFF, 60.0);
    c.light_fv(gl::LIGHT0, gl::DIFFUSE, &[1.0, 0.5, 0.25, 1.0]);
    c.light_fv(gl::LIGHT0, gl::AMBIENT, &[0.5, 0.5, 0.5, 1.0]);
    c.light_fv(gl::LIGHT0, gl::SPECULAR, &[0.0, 1.0, 0.0, 1.0]);
    c.material_fv(gl::FRONT, gl::DIFFUSE, &[0.5, 0.5, 0.5, 0.7]);
    c.material_fv(gl::FRONT, gl::AMBIENT, &[0.2, 0.2, 0.2, 1.0]);
    c.material_fv(gl::FRONT, gl::EMISSION, &[0.1, 0.0, 0.0, 1.0]);
    c.material_fv(gl::FRONT, gl::SPECULAR, &[0.4, 0.4, 0.4, 1.0]);
    c.material_f(gl::BACK, gl::SHININESS, 20.0);
    c.light_model_fv(gl::LIGHT_MODEL_AMBIENT, &[0.5, 0.5, 0.5, 1.0]);
    let s = c.legacy_snapshot();
    assert!((s.light_source[0].spot_cos_cutoff - 0.5).abs() < 1e-6);
    assert_eq!(s.light_source[1].spot_cos_cutoff, -1.0);
    // rgb = light × material, alpha = material alpha (Mesa's STATE_LIGHTPROD).
    assert_close(&s.front_light_product[0].diffuse, &[0.5, 0.25, 0.125, 0.7]);
    assert_close(&s.front_light_product[0].ambient, &[0.1, 0.1, 0.1, 1.0]);
    assert_close(&s.front_light_product[0].specular, &[0.0, 0.4, 0.0, 1.0]);
    // The back material is still the default: diffuse (0.8, 0.8, 0.8, 1).
    assert_close(&s.back_light_product[0].diffuse, &[0.8, 0.4, 0.2, 1.0]);
    // e + a × lm.ambient = (0.1, 0, 0) + (0.1, 0.1, 0.1); alpha = diffuse alpha.
    assert_close(
        &s.front_light_model_product.scene_color,
        &[0.2, 0.1, 0.1, 0.7],
    );
    assert_close(
        &s.back_light_model_product.scene_color,
        &[0.1, 0.1, 0.1, 1.0],
    );
    assert_eq!(s.back_material.shininess, 20.0);
    assert_eq!(s.front_material.shininess, 0.0);
    // AMBIENT_AND_DIFFUSE sets both.
    c.material_fv(
        gl::FRONT_AND_BACK,
        gl::AMBIENT_AND_DIFFUSE,
        &[0.3, 0.3, 0.3, 1.0],
    );
    let s = c.legacy_snapshot();
    assert_eq!(s.back_material.ambient, [0.3, 0.3, 0.3, 1.0]);
    assert_eq!(s.front_material.diffuse, [0.3, 0.3, 0.3, 1.0]);
}

#[test]
fn color_material_tracks_the_current_colour() {
    let mut c = Context::new(4, 4);
    c.color_material(gl::FRONT, gl::DIFFUSE);
    c.enable(gl::COLOR_MATERIAL);
    c.color_4f(0.25, 0.5, 0.75, 1.0);
    let s = c.legacy_snapshot();
    assert_eq!(s.front_material.diffuse, [0.25, 0.5, 0.75, 1.0]);
    assert_eq!(s.back_material.diffuse, [0.8, 0.8, 0.8, 1.0]);
}

#[test]
fn clip_planes_and_eye_planes_in_eye_space() {
    let mut c = Context::new(4, 4);
    c.translate_f(2.0, 0.0, 0.0);
    c.clip_plane(gl::CLIP_PLANE0, &[1.0, 0.0, 0.0, 0.0]);
    // p · M⁻¹ with M⁻¹ = T(−2, 0, 0): (1, 0, 0, −2); the eye point x_e = 2 lies on it.
    assert_eq!(
        c.get_clip_plane(gl::CLIP_PLANE0),
        Some([1.0, 0.0, 0.0, -2.0])
    );
    c.tex_gen_fv(gl::S, gl::EYE_PLANE, &[1.0, 0.0, 0.0, 0.0]);
    let s = c.legacy_snapshot();
    assert_close(&s.clip_plane[0], &[1., 0., 0., -2.]);
    assert_close(&s.eye_plane_s[0], &[1., 0., 0., -2.]);
    assert_close(&s.object_plane_t[0], &[0., 1., 0., 0.]);
}

#[test]
fn get_float_v_state() {
    let mut c = Context::new(4, 4);
    c.clear_color(0.25, 0.5, 2.0, -1.0);
    assert_eq!(
        c.get_float_v(gl::COLOR_CLEAR_VALUE),
        vec![0.25, 0.5, 1.0, 0.0]
    );
    c.color_3f(0.1, 0.2, 0.3);
    assert_eq!(c.get_float_v(gl::CURRENT_COLOR), vec![0.1, 0.2, 0.3, 1.0]);
    assert_eq!(c.get_float_v(gl::CURRENT_NORMAL), vec![0.0, 0.0, 1.0]);
    c.multi_tex_coord_2f(gl::TEXTURE1, 0.5, 0.25);
    c.active_texture(gl::TEXTURE1);
    assert_eq!(
        c.get_float_v(gl::CURRENT_TEXTURE_COORDS),
        vec![0.5, 0.25, 0.0, 1.0]
    );
    c.depth_range(0.5, 0.25);
    assert_eq!(c.get_float_v(gl::DEPTH_RANGE), vec![0.5, 0.25]);
    assert_close(&c.get_float_v(gl::MODELVIEW_MATRIX), &I);
    assert!(c.get_float_v(gl::LIGHTING).is_empty());
    assert_eq!(c.get_error(), gl::INVALID_ENUM);
}
