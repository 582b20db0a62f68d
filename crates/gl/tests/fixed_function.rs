//! The fixed-function pipeline (generated GLSL 1.10): GL 2.1 §2.14.1 lighting, §3.8.13
//! texture environments and §3.10 fog, checked against values computed by hand from the
//! spec's equations, plus programs that lack one stage.

use vitrail_gl::{self as gl, Context};

const QUAD: [f32; 8] = [-1., -1., 1., -1., -1., 1., 1., 1.];

fn unorm(v: f32) -> u8 {
    (v.clamp(0.0, 1.0) * 255.0).round_ties_even() as u8
}

fn quad(c: &mut Context) {
    c.enable_client_state(gl::VERTEX_ARRAY);
    c.vertex_pointer(2, gl::FLOAT, 0, &QUAD);
    c.draw_arrays(gl::TRIANGLE_STRIP, 0, 4);
    assert_eq!(c.get_error(), gl::NO_ERROR, "{:?}", c.last_error_message());
    assert!(c.warnings().is_empty(), "{:?}", c.warnings());
}

fn centre(c: &Context) -> [u8; 4] {
    c.framebuffer().color_at(8, 8).unwrap()
}

fn lit() -> Context {
    let mut c = Context::new(16, 16);
    c.enable(gl::LIGHTING);
    c.enable(gl::LIGHT0);
    c.normal_3f(0.0, 0.0, 1.0);
    c
}

#[test]
fn diffuse_and_ambient() {
    let mut c = lit();
    c.material_fv(gl::FRONT, gl::DIFFUSE, &[0.5, 0.25, 1.0, 1.0]);
    quad(&mut c);
    // scene = 0.2 (material ambient) × 0.2 (model ambient) = 0.04; light 0 at (0, 0, 1, 0):
    // n · VP = 1, so + (0.5, 0.25, 1.0) × white.
    assert_eq!(centre(&c), [unorm(0.54), unorm(0.29), 255, 255]);
}

#[test]
fn specular_with_the_infinite_viewer() {
    let mut c = lit();
    c.material_fv(gl::FRONT, gl::AMBIENT, &[0.0, 0.0, 0.0, 1.0]);
    c.material_fv(gl::FRONT, gl::DIFFUSE, &[0.0, 0.0, 0.0, 1.0]);
    c.material_fv(gl::FRONT, gl::SPECULAR, &[0.5, 0.25, 0.0, 1.0]);
    c.material_f(gl::FRONT, gl::SHININESS, 10.0);
    quad(&mut c);
    // h = normalize(VP + (0, 0, 1)) = (0, 0, 1): (n · h)^10 = 1.
    assert_eq!(centre(&c), [unorm(0.5), unorm(0.25), 0, 255]);
}

#[test]
fn positional_light_attenuation_and_spot() {
    let mut c = lit();
    c.light_fv(gl::LIGHT0, gl::POSITION, &[0.0, 0.0, 2.0, 1.0]);
    c.light_f(gl::LIGHT0, gl::CONSTANT_ATTENUATION, 0.0);
    c.light_f(gl::LIGHT0, gl::QUADRATIC_ATTENUATION, 1.0);
    c.material_fv(gl::FRONT, gl::DIFFUSE, &[1.0, 1.0, 1.0, 1.0]);
    quad(&mut c);
    // Each corner (±1, ±1, 0) sees the light at distance √6: n · VP = 2/√6, att = 1/6.
    let v = 0.04 + (2.0 / 6f32.sqrt()) / 6.0;
    let got = centre(&c);
    assert!(
        got[0].abs_diff(unorm(v)) <= 1 && got[0] == got[1] && got[1] == got[2],
        "{got:?} vs {}",
        unorm(v)
    );

    // A spot of 30° pointing down −z: the corners are 35.3° off axis, outside the cone.
    let mut s = lit();
    s.light_fv(gl::LIGHT0, gl::POSITION, &[0.0, 0.0, 2.0, 1.0]);
    s.light_fv(gl::LIGHT0, gl::SPOT_DIRECTION, &[0.0, 0.0, -1.0]);
    s.light_f(gl::LIGHT0, gl::SPOT_CUTOFF, 30.0);
    s.material_fv(gl::FRONT, gl::DIFFUSE, &[1.0, 1.0, 1.0, 1.0]);
    quad(&mut s);
    assert_eq!(centre(&s), [unorm(0.04), unorm(0.04), unorm(0.04), 255]);
    // 40°: inside, exponent 0 → factor 1, no attenuation.
    s.light_f(gl::LIGHT0, gl::SPOT_CUTOFF, 40.0);
    quad(&mut s);
    let v = 0.04 + 2.0 / 6f32.sqrt();
    assert!(
        centre(&s)[0].abs_diff(unorm(v)) <= 1,
        "{:?} vs {}",
        centre(&s),
        unorm(v)
    );
}

#[test]
fn two_sided_lighting_uses_the_back_material() {
    let mut c = lit();
    c.light_model_i(gl::LIGHT_MODEL_TWO_SIDE, 1);
    c.material_fv(gl::BACK, gl::EMISSION, &[0.0, 0.5, 0.0, 1.0]);
    // Clockwise in window space: a back face.
    c.enable_client_state(gl::VERTEX_ARRAY);
    c.vertex_pointer(
        2,
        gl::FLOAT,
        0,
        &[-1.0f32, -1.0, -1.0, 1.0, 1.0, -1.0, 1.0, 1.0],
    );
    c.draw_arrays(gl::TRIANGLE_STRIP, 0, 4);
    assert_eq!(c.get_error(), gl::NO_ERROR);
    // Back: −n · VP < 0, so only emission + ambient × model ambient = (0.04, 0.54, 0.04).
    assert_eq!(centre(&c), [unorm(0.04), unorm(0.54), unorm(0.04), 255]);
}

#[test]
fn color_material_follows_gl_color() {
    let mut c = lit();
    c.enable(gl::COLOR_MATERIAL);
    c.color_3f(0.5, 0.0, 0.25);
    quad(&mut c);
    // Ambient and diffuse = (0.5, 0, 0.25): 0.2 × colour + 1 × colour.
    assert_eq!(centre(&c), [unorm(0.6), 0, unorm(0.3), 255]);
}

#[test]
fn normalize_rescales_the_normal() {
    let mut c = lit();
    c.material_fv(gl::FRONT, gl::DIFFUSE, &[1.0, 1.0, 1.0, 1.0]);
    c.normal_3f(0.0, 0.0, 0.25);
    quad(&mut c);
    // Unnormalized: n · VP = 0.25.
    assert_eq!(centre(&c)[0], unorm(0.04 + 0.25));
    c.enable(gl::NORMALIZE);
    quad(&mut c);
    assert_eq!(centre(&c)[0], 255);
}

fn textured(mode: u32, format: u32, texel: &[u8], color: [f32; 4]) -> [u8; 4] {
    let mut c = Context::new(16, 16);
    let t = c.gen_texture();
    c.bind_texture(gl::TEXTURE_2D, t);
    c.pixel_store_i(gl::UNPACK_ALIGNMENT, 1);
    c.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        format as i32,
        1,
        1,
        0,
        format,
        gl::UNSIGNED_BYTE,
        Some(texel),
    );
    c.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_MIN_FILTER, gl::NEAREST as i32);
    c.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_MAG_FILTER, gl::NEAREST as i32);
    c.enable(gl::TEXTURE_2D);
    c.tex_env_i(gl::TEXTURE_ENV, gl::TEXTURE_ENV_MODE, mode as i32);
    c.tex_env_fv(
        gl::TEXTURE_ENV,
        gl::TEXTURE_ENV_COLOR,
        &[0.0, 1.0, 0.0, 0.5],
    );
    c.color_4f(color[0], color[1], color[2], color[3]);
    c.tex_coord_2f(0.5, 0.5);
    quad(&mut c);
    centre(&c)
}

#[test]
fn texture_environments() {
    let cf = [0.2f32, 0.4, 0.6, 0.8];
    let t = [200u8, 100, 50, 128];
    let ts = t.map(|v| v as f32 / 255.0);
    let m = |a: f32, b: f32| unorm(a * b);
    // GL 2.1 table 3.22, RGBA texture.
    assert_eq!(
        textured(gl::MODULATE, gl::RGBA, &t, cf),
        [
            m(cf[0], ts[0]),
            m(cf[1], ts[1]),
            m(cf[2], ts[2]),
            m(cf[3], ts[3])
        ]
    );
    assert_eq!(textured(gl::REPLACE, gl::RGBA, &t, cf), t);
    let decal = |k: usize| unorm(cf[k] * (1.0 - ts[3]) + ts[k] * ts[3]);
    assert_eq!(
        textured(gl::DECAL, gl::RGBA, &t, cf),
        [decal(0), decal(1), decal(2), unorm(cf[3])]
    );
    let add = |k: usize| unorm(cf[k] + ts[k]);
    assert_eq!(
        textured(gl::ADD, gl::RGBA, &t, cf),
        [add(0), add(1), add(2), m(cf[3], ts[3])]
    );
    // BLEND with Cc = (0, 1, 0, 0.5): C = Cf (1 − Cs) + Cc Cs, A = Af As.
    let cc = [0.0f32, 1.0, 0.0];
    let bl = |k: usize| unorm(cf[k] * (1.0 - ts[k]) + cc[k] * ts[k]);
    assert_eq!(
        textured(gl::BLEND, gl::RGBA, &t, cf),
        [bl(0), bl(1), bl(2), m(cf[3], ts[3])]
    );
    // RGB texture: alpha from the fragment.
    assert_eq!(
        textured(gl::REPLACE, gl::RGB, &t[..3], cf),
        [t[0], t[1], t[2], unorm(cf[3])]
    );
    // LUMINANCE: REPLACE gives (L, L, L, Af); ALPHA: MODULATE keeps the colour.
    assert_eq!(
        textured(gl::REPLACE, gl::LUMINANCE, &t[..1], cf),
        [t[0], t[0], t[0], unorm(cf[3])]
    );
    assert_eq!(
        textured(gl::MODULATE, gl::ALPHA, &t[3..4], cf),
        [unorm(cf[0]), unorm(cf[1]), unorm(cf[2]), m(cf[3], ts[3])]
    );
}

fn fogged(mode: u32) -> [u8; 4] {
    let mut c = Context::new(16, 16);
    c.matrix_mode(gl::PROJECTION);
    c.ortho(-1.0, 1.0, -1.0, 1.0, -5.0, 5.0);
    c.matrix_mode(gl::MODELVIEW);
    c.translate_f(0.0, 0.0, -1.0);
    c.enable(gl::FOG);
    c.fog_i(gl::FOG_MODE, mode as i32);
    c.fog_f(gl::FOG_START, 0.0);
    c.fog_f(gl::FOG_END, 4.0);
    c.fog_f(gl::FOG_DENSITY, 0.5);
    c.fog_fv(gl::FOG_COLOR, &[1.0, 1.0, 1.0, 1.0]);
    c.color_3f(0.0, 0.0, 0.0);
    quad(&mut c);
    centre(&c)
}

#[test]
fn fog_modes() {
    // Eye distance |z_e| = 1; C = f Cf + (1 − f) Cfog with Cf = black, Cfog = white.
    let lin = fogged(gl::LINEAR);
    assert_eq!(lin[0], unorm(1.0 - 0.75)); // f = (4 − 1) / 4
    assert_eq!(lin[3], 255);
    assert!(fogged(gl::EXP)[0].abs_diff(unorm(1.0 - (-0.5f32).exp())) <= 1);
    assert!(fogged(gl::EXP2)[0].abs_diff(unorm(1.0 - (-0.25f32).exp())) <= 1);
}

#[test]
fn texture_matrix_and_object_linear_texgen() {
    // A 2x1 texture, left red, right blue; NEAREST.
    let mut c = Context::new(16, 16);
    let t = c.gen_texture();
    c.bind_texture(gl::TEXTURE_2D, t);
    c.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        gl::RGB as i32,
        2,
        1,
        0,
        gl::RGB,
        gl::UNSIGNED_BYTE,
        Some(&[255u8, 0, 0, 0, 0, 255, 0, 0][..]),
    );
    c.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_MIN_FILTER, gl::NEAREST as i32);
    c.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_MAG_FILTER, gl::NEAREST as i32);
    c.enable(gl::TEXTURE_2D);
    // s = x_object (OBJECT_LINEAR, default plane (1, 0, 0, 0)), t = 0.5 from the current
    // texture coordinate.
    c.enable(gl::TEXTURE_GEN_S);
    c.tex_gen_i(gl::S, gl::TEXTURE_GEN_MODE, gl::OBJECT_LINEAR as i32);
    c.tex_coord_2f(0.0, 0.5);
    quad(&mut c);
    // Pixel 10: x = 10.5 / 8 − 1 = 0.3125 = s → texel 0 (red). Pixel 5: x = −0.3125, REPEAT
    // wraps s to 0.6875 → texel 1 (blue).
    assert_eq!(c.framebuffer().color_at(10, 8), Some([255, 0, 0, 255]));
    assert_eq!(c.framebuffer().color_at(5, 8), Some([0, 0, 255, 255]));
    // Texture matrix: s' = s + 0.5 swaps them.
    c.matrix_mode(gl::TEXTURE);
    c.translate_f(0.5, 0.0, 0.0);
    quad(&mut c);
    assert_eq!(c.framebuffer().color_at(10, 8), Some([0, 0, 255, 255]));
    assert_eq!(c.framebuffer().color_at(5, 8), Some([255, 0, 0, 255]));
}

#[test]
fn program_with_only_one_stage() {
    // Only a vertex shader: the fragment stage is generated (gl_Color through).
    let mut c = Context::new(16, 16);
    let p = c.create_program();
    let vs = c.create_shader(gl::VERTEX_SHADER);
    c.shader_source(
        vs,
        &["void main() { gl_FrontColor = vec4(0.0, 0.0, 1.0, 1.0); gl_Position = gl_Vertex; }"],
        None,
    );
    c.compile_shader(vs);
    c.attach_shader(p, vs);
    c.link_program(p);
    assert_eq!(
        c.get_program_iv(p, gl::LINK_STATUS),
        1,
        "{}",
        c.get_program_info_log(p)
    );
    c.use_program(p);
    quad(&mut c);
    assert_eq!(centre(&c), [0, 0, 255, 255]);
    // Fog then changes the generated stage (another key), still the application's vertex
    // stage; its gl_FogFragCoord is 0 → LINEAR f = (1 − 0)/1 = 1: unchanged colour.
    c.enable(gl::FOG);
    c.fog_i(gl::FOG_MODE, gl::LINEAR as i32);
    quad(&mut c);
    assert_eq!(centre(&c), [0, 0, 255, 255]);

    // Only a fragment shader with a uniform: the vertex stage is generated.
    let mut d = Context::new(16, 16);
    let q = d.create_program();
    let fs = d.create_shader(gl::FRAGMENT_SHADER);
    d.shader_source(
        fs,
        &["uniform float k; void main() { gl_FragColor = gl_Color * k; }"],
        None,
    );
    d.compile_shader(fs);
    d.attach_shader(q, fs);
    d.link_program(q);
    assert_eq!(
        d.get_program_iv(q, gl::LINK_STATUS),
        1,
        "{}",
        d.get_program_info_log(q)
    );
    d.use_program(q);
    let k = d.get_uniform_location(q, "k");
    d.uniform_1f(k, 0.5);
    d.color_3f(1.0, 1.0, 0.0);
    quad(&mut d);
    assert_eq!(centre(&d), [128, 128, 0, 128]);
}

#[test]
fn separate_specular_and_color_sum() {
    let mut c = lit();
    c.material_fv(gl::FRONT, gl::AMBIENT, &[0.0, 0.0, 0.0, 1.0]);
    c.material_fv(gl::FRONT, gl::DIFFUSE, &[0.25, 0.0, 0.0, 1.0]);
    c.material_fv(gl::FRONT, gl::SPECULAR, &[0.0, 0.5, 0.0, 1.0]);
    c.light_model_i(
        gl::LIGHT_MODEL_COLOR_CONTROL,
        gl::SEPARATE_SPECULAR_COLOR as i32,
    );
    quad(&mut c);
    // Primary (0.25, 0, 0) and secondary (0, 0.5, 0) are summed after texturing.
    assert_eq!(centre(&c), [unorm(0.25), unorm(0.5), 0, 255]);
    // Lighting off: COLOR_SUM adds gl_SecondaryColor.
    let mut d = Context::new(16, 16);
    d.color_3f(0.5, 0.0, 0.0);
    d.secondary_color_3f(0.0, 0.0, 0.5);
    quad(&mut d);
    assert_eq!(centre(&d), [unorm(0.5), 0, 0, 255]);
    d.enable(gl::COLOR_SUM);
    quad(&mut d);
    assert_eq!(centre(&d), [unorm(0.5), 0, unorm(0.5), 255]);
}
