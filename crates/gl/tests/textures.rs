//! Texture objects through shaders: cube faces, 1D and 3D images, mipmap generation,
//! sub-images, unpack alignment, LUMINANCE expansion, depth textures with shadow samplers.

use vitrail_gl::{self as gl, Context};

const QUAD: [f32; 8] = [-1., -1., 1., -1., -1., 1., 1., 1.];

/// Draws a full-viewport quad with `fs` (vertex stage: position only) and returns the centre.
fn shade(c: &mut Context, fs: &str, setup: impl FnOnce(&mut Context, u32)) -> [u8; 4] {
    let p = c.create_program();
    for (ty, src) in [
        (
            gl::VERTEX_SHADER,
            "void main() { gl_Position = gl_Vertex; }",
        ),
        (gl::FRAGMENT_SHADER, fs),
    ] {
        let s = c.create_shader(ty);
        c.shader_source(s, &[src], None);
        c.compile_shader(s);
        assert_eq!(
            c.get_shader_iv(s, gl::COMPILE_STATUS),
            1,
            "{}",
            c.get_shader_info_log(s)
        );
        c.attach_shader(p, s);
    }
    c.link_program(p);
    assert_eq!(
        c.get_program_iv(p, gl::LINK_STATUS),
        1,
        "{}",
        c.get_program_info_log(p)
    );
    c.use_program(p);
    setup(c, p);
    c.enable_client_state(gl::VERTEX_ARRAY);
    c.vertex_pointer(2, gl::FLOAT, 0, &QUAD);
    c.draw_arrays(gl::TRIANGLE_STRIP, 0, 4);
    assert_eq!(c.get_error(), gl::NO_ERROR, "{:?}", c.last_error_message());
    assert!(c.warnings().is_empty(), "{:?}", c.warnings());
    c.framebuffer().color_at(4, 4).unwrap()
}

fn nearest(c: &mut Context, target: u32) {
    c.tex_parameter_i(target, gl::TEXTURE_MIN_FILTER, gl::NEAREST as i32);
    c.tex_parameter_i(target, gl::TEXTURE_MAG_FILTER, gl::NEAREST as i32);
}

#[test]
fn cube_map_faces() {
    let colours: [[u8; 3]; 6] = [
        [255, 0, 0],
        [0, 255, 0],
        [0, 0, 255],
        [255, 255, 0],
        [0, 255, 255],
        [255, 0, 255],
    ];
    let dirs = [
        "vec3(1.0, 0.1, 0.1)",
        "vec3(-1.0, 0.1, 0.1)",
        "vec3(0.1, 1.0, 0.1)",
        "vec3(0.1, -1.0, 0.1)",
        "vec3(0.1, 0.1, 1.0)",
        "vec3(0.1, 0.1, -1.0)",
    ];
    for (face, dir) in dirs.iter().enumerate() {
        let mut c = Context::new(8, 8);
        let t = c.gen_texture();
        c.bind_texture(gl::TEXTURE_CUBE_MAP, t);
        for (f, col) in colours.iter().enumerate() {
            let img: Vec<u8> = (0..4)
                .flat_map(|_| col.iter().copied().chain([255]))
                .collect();
            c.tex_image_2d(
                gl::TEXTURE_CUBE_MAP_POSITIVE_X + f as u32,
                0,
                gl::RGBA as i32,
                2,
                2,
                0,
                gl::RGBA,
                gl::UNSIGNED_BYTE,
                Some(&img[..]),
            );
        }
        nearest(&mut c, gl::TEXTURE_CUBE_MAP);
        let fs = format!(
            "uniform samplerCube s; void main() {{ gl_FragColor = textureCube(s, {dir}); }}"
        );
        let got = shade(&mut c, &fs, |_, _| {});
        let want = colours[face];
        assert_eq!(got, [want[0], want[1], want[2], 255], "face {face} ({dir})");
    }
}

#[test]
fn one_and_three_dimensional_textures() {
    let mut c = Context::new(8, 8);
    let t = c.gen_texture();
    c.bind_texture(gl::TEXTURE_1D, t);
    c.tex_image_1d(
        gl::TEXTURE_1D,
        0,
        gl::RGB as i32,
        4,
        0,
        gl::RGB,
        gl::UNSIGNED_BYTE,
        Some(&[10u8, 0, 0, 20, 0, 0, 30, 0, 0, 40, 0, 0][..]),
    );
    nearest(&mut c, gl::TEXTURE_1D);
    // s = 0.6 → texel 2.
    let got = shade(
        &mut c,
        "uniform sampler1D s; void main() { gl_FragColor = texture1D(s, 0.6); }",
        |_, _| {},
    );
    assert_eq!(got, [30, 0, 0, 255]);

    let mut d = Context::new(8, 8);
    let t3 = d.gen_texture();
    d.bind_texture(gl::TEXTURE_3D, t3);
    // 2x2x2, LUMINANCE: texel (i, j, k) = 10 (1 + i + 2j + 4k).
    let lum: Vec<u8> = (0..8).map(|v| 10 * (v as u8 + 1)).collect();
    d.pixel_store_i(gl::UNPACK_ALIGNMENT, 1);
    d.tex_image_3d(
        gl::TEXTURE_3D,
        0,
        gl::LUMINANCE as i32,
        2,
        2,
        2,
        0,
        gl::LUMINANCE,
        gl::UNSIGNED_BYTE,
        Some(&lum[..]),
    );
    nearest(&mut d, gl::TEXTURE_3D);
    // (0.75, 0.25, 0.75) → i = 1, j = 0, k = 1 → 10 × 6; LUMINANCE expands to (L, L, L, 1).
    let got = shade(
        &mut d,
        "uniform sampler3D s; void main() { gl_FragColor = texture3D(s, vec3(0.75, 0.25, 0.75)); }",
        |_, _| {},
    );
    assert_eq!(got, [60, 60, 60, 255]);
}

#[test]
fn generated_mipmaps_average_the_base_level() {
    let mut c = Context::new(8, 8);
    let t = c.gen_texture();
    c.bind_texture(gl::TEXTURE_2D, t);
    let img = [
        255u8, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255,
    ];
    c.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        gl::RGBA as i32,
        2,
        2,
        0,
        gl::RGBA,
        gl::UNSIGNED_BYTE,
        Some(&img[..]),
    );
    assert_eq!(c.get_tex_level_size(gl::TEXTURE_2D, 1), None);
    c.generate_mipmap(gl::TEXTURE_2D);
    assert_eq!(c.get_tex_level_size(gl::TEXTURE_2D, 1), Some((1, 1, 1)));
    c.tex_parameter_i(
        gl::TEXTURE_2D,
        gl::TEXTURE_MIN_FILTER,
        gl::NEAREST_MIPMAP_NEAREST as i32,
    );
    // Coordinates moving 4 per pixel over a 2-texel image: ρ = 8 texels per pixel, λ = 3,
    // so the last level (1x1) is chosen: the mean (0.5, 0.5, 0.5, 1) → 127.5 → 128.
    let got = shade(
        &mut c,
        "uniform sampler2D s; void main() { gl_FragColor = texture2D(s, gl_FragCoord.xy * 4.0); }",
        |_, _| {},
    );
    assert_eq!(got, [128, 128, 128, 255]);
}

#[test]
fn sub_images_and_unpack_alignment() {
    let mut c = Context::new(8, 8);
    let t = c.gen_texture();
    c.bind_texture(gl::TEXTURE_2D, t);
    // 3x2 RGB, rows padded to 12 bytes by the default alignment of 4.
    let mut img = [0u8; 24];
    img[12 + 3..12 + 6].copy_from_slice(&[1, 2, 3]); // texel (1, 1)
    c.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        gl::RGB as i32,
        3,
        2,
        0,
        gl::RGB,
        gl::UNSIGNED_BYTE,
        Some(&img[..]),
    );
    nearest(&mut c, gl::TEXTURE_2D);
    // Texel (2, 0) replaced by a 1x1 sub-image.
    c.tex_sub_image_2d(
        gl::TEXTURE_2D,
        0,
        2,
        0,
        1,
        1,
        gl::RGB,
        gl::UNSIGNED_BYTE,
        &[200u8, 100, 50],
    );
    assert_eq!(c.get_error(), gl::NO_ERROR);
    let probe = |c: &mut Context, s: f32, t: f32| {
        let fs = format!(
            "uniform sampler2D s; void main() {{ gl_FragColor = texture2D(s, vec2({s:?}, {t:?})); }}"
        );
        shade(c, &fs, |_, _| {})
    };
    assert_eq!(probe(&mut c, 0.5, 0.75), [1, 2, 3, 255]);
    assert_eq!(probe(&mut c, 0.9, 0.25), [200, 100, 50, 255]);
}

#[test]
fn depth_texture_with_a_shadow_sampler() {
    let mut c = Context::new(8, 8);
    let t = c.gen_texture();
    c.bind_texture(gl::TEXTURE_2D, t);
    c.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        gl::DEPTH_COMPONENT as i32,
        1,
        1,
        0,
        gl::DEPTH_COMPONENT,
        gl::FLOAT,
        Some(&[0.5f32][..]),
    );
    nearest(&mut c, gl::TEXTURE_2D);
    c.tex_parameter_i(
        gl::TEXTURE_2D,
        gl::TEXTURE_COMPARE_MODE,
        gl::COMPARE_R_TO_TEXTURE as i32,
    );
    c.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_COMPARE_FUNC, gl::LEQUAL as i32);
    // r ≤ 0.5 passes (1), r = 0.75 fails (0); DEPTH_TEXTURE_MODE LUMINANCE → (r, r, r, 1).
    let pass = shade(
        &mut c,
        "uniform sampler2DShadow s; void main() { gl_FragColor = shadow2D(s, vec3(0.5, 0.5, 0.25)); }",
        |_, _| {},
    );
    assert_eq!(pass, [255, 255, 255, 255]);
    let fail = shade(
        &mut c,
        "uniform sampler2DShadow s; void main() { gl_FragColor = shadow2D(s, vec3(0.5, 0.5, 0.75)); }",
        |_, _| {},
    );
    assert_eq!(fail, [0, 0, 0, 255]);
}

#[test]
fn samplers_read_the_unit_their_uniform_names() {
    let mut c = Context::new(8, 8);
    let tex = c.gen_textures(2);
    for (unit, (t, col)) in tex.iter().zip([[255u8, 0, 0], [0, 0, 255]]).enumerate() {
        c.active_texture(gl::TEXTURE0 + unit as u32);
        c.bind_texture(gl::TEXTURE_2D, *t);
        c.tex_image_2d(
            gl::TEXTURE_2D,
            0,
            gl::RGB as i32,
            1,
            1,
            0,
            gl::RGB,
            gl::UNSIGNED_BYTE,
            Some(&col[..]),
        );
        nearest(&mut c, gl::TEXTURE_2D);
    }
    c.active_texture(gl::TEXTURE0);
    let fs = "uniform sampler2D s; void main() { gl_FragColor = texture2D(s, vec2(0.5)); }";
    assert_eq!(shade(&mut c, fs, |_, _| {}), [255, 0, 0, 255]);
    let got = shade(&mut c, fs, |c, p| {
        let l = c.get_uniform_location(p, "s");
        c.uniform_1i(l, 1);
    });
    assert_eq!(got, [0, 0, 255, 255]);
    // An incomplete texture (no level 0 on unit 2) samples (0, 0, 0, 1).
    let got = shade(&mut c, fs, |c, p| {
        let l = c.get_uniform_location(p, "s");
        c.uniform_1i(l, 2);
    });
    assert_eq!(got, [0, 0, 0, 255]);
    // Deleting the bound texture reverts the unit to texture 0 (empty).
    c.delete_textures(&tex);
    assert_eq!(c.get_integer_v(gl::TEXTURE_BINDING_2D), vec![0]);
}

#[test]
fn eight_bit_formats_store_unorm8_and_sixteen_bit_ones_keep_floats() {
    // 0.01 read back ×20: stored as 3/255 (an 8-bit format) → 0.2353 → 60; kept as a float
    // (RGBA16 may keep more than 8 bits) → 0.2 → 51.
    const RGBA16: i32 = 0x805B;
    for (internal, want) in [(gl::RGBA as i32, 60u8), (RGBA16, 51)] {
        let mut c = Context::new(8, 8);
        let t = c.gen_texture();
        c.bind_texture(gl::TEXTURE_2D, t);
        nearest(&mut c, gl::TEXTURE_2D);
        let texel = [0.01f32, 0.01, 0.01, 1.0];
        c.tex_image_2d(
            gl::TEXTURE_2D,
            0,
            internal,
            1,
            1,
            0,
            gl::RGBA,
            gl::FLOAT,
            Some(&texel[..]),
        );
        let got = shade(
            &mut c,
            "uniform sampler2D s; void main() { gl_FragColor = texture2D(s, vec2(0.5)) * 20.0; }",
            |_, _| {},
        );
        assert_eq!(got[0], want, "internal format {internal:#x}");
    }
}
