//! The draw path: arrays from buffers and from client memory, types, strides, generic
//! attributes, immediate mode, index types, every primitive mode, per-fragment state.

use vitrail_gl::{self as gl, Context};

const COLOR_VS: &str = "void main() { gl_FrontColor = gl_Color; gl_Position = gl_ModelViewProjectionMatrix * gl_Vertex; }";
const COLOR_FS: &str = "void main() { gl_FragColor = gl_Color; }";

fn program(c: &mut Context, vs: &str, fs: &str) -> u32 {
    let p = c.create_program();
    for (ty, src) in [(gl::VERTEX_SHADER, vs), (gl::FRAGMENT_SHADER, fs)] {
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
    p
}

fn ctx_with_program() -> Context {
    let mut c = Context::new(32, 32);
    let p = program(&mut c, COLOR_VS, COLOR_FS);
    c.use_program(p);
    c
}

/// A full-viewport quad as a strip.
const QUAD: [f32; 8] = [-1., -1., 1., -1., -1., 1., 1., 1.];

fn pixels(c: &Context) -> Vec<[u8; 4]> {
    c.framebuffer().color.clone()
}

#[test]
fn client_memory_and_buffers_draw_the_same() {
    let tri = [-0.8f32, -0.8, 0.0, 0.9, -0.5, 0.0, 0.1, 0.9, 0.0];
    let col = [1.0f32, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
    let mut a = ctx_with_program();
    a.enable_client_state(gl::VERTEX_ARRAY);
    a.enable_client_state(gl::COLOR_ARRAY);
    a.vertex_pointer(3, gl::FLOAT, 0, &tri);
    a.color_pointer(3, gl::FLOAT, 0, &col);
    a.draw_arrays(gl::TRIANGLES, 0, 3);
    assert_eq!(a.get_error(), gl::NO_ERROR);

    let mut b = ctx_with_program();
    let bufs = b.gen_buffers(2);
    b.bind_buffer(gl::ARRAY_BUFFER, bufs[0]);
    b.buffer_data(gl::ARRAY_BUFFER, 36, Some(&tri[..]), gl::STATIC_DRAW);
    b.enable_client_state(gl::VERTEX_ARRAY);
    b.vertex_pointer(3, gl::FLOAT, 0, 0);
    b.bind_buffer(gl::ARRAY_BUFFER, bufs[1]);
    b.buffer_data(gl::ARRAY_BUFFER, 36, Some(&col[..]), gl::STATIC_DRAW);
    b.enable_client_state(gl::COLOR_ARRAY);
    b.color_pointer(3, gl::FLOAT, 0, 0);
    b.draw_arrays(gl::TRIANGLES, 0, 3);
    assert_eq!(b.get_error(), gl::NO_ERROR);
    assert_eq!(pixels(&a), pixels(&b));
    assert!(pixels(&a).iter().any(|p| p[0] > 200));

    // Interleaved in one buffer: position (3 floats) then colour (4 unsigned bytes), stride 16.
    let mut c = ctx_with_program();
    let mut bytes = Vec::new();
    for v in 0..3 {
        for k in 0..3 {
            bytes.extend_from_slice(&tri[v * 3 + k].to_ne_bytes());
        }
        bytes.extend(col[v * 3..v * 3 + 3].iter().map(|&x| (x * 255.0) as u8));
        bytes.push(255);
    }
    let buf = c.gen_buffer();
    c.bind_buffer(gl::ARRAY_BUFFER, buf);
    c.buffer_data(
        gl::ARRAY_BUFFER,
        bytes.len() as isize,
        Some(&bytes[..]),
        gl::STATIC_DRAW,
    );
    c.enable_client_state(gl::VERTEX_ARRAY);
    c.vertex_pointer(3, gl::FLOAT, 16, 0);
    c.enable_client_state(gl::COLOR_ARRAY);
    c.color_pointer(4, gl::UNSIGNED_BYTE, 16, 12);
    c.draw_arrays(gl::TRIANGLES, 0, 3);
    assert_eq!(c.get_error(), gl::NO_ERROR);
    assert_eq!(pixels(&a), pixels(&c));
}

#[test]
fn vertex_types_short_int_double() {
    let mut reference = ctx_with_program();
    reference.enable_client_state(gl::VERTEX_ARRAY);
    reference.vertex_pointer(2, gl::FLOAT, 0, &[-1.0f32, -1.0, 1.0, -1.0, 0.0, 1.0]);
    reference.draw_arrays(gl::TRIANGLES, 0, 3);
    for (name, setup) in [
        (
            "SHORT",
            Box::new(|c: &mut Context| c.vertex_pointer(2, gl::SHORT, 0, &[-1i16, -1, 1, -1, 0, 1]))
                as Box<dyn Fn(&mut Context)>,
        ),
        (
            "INT",
            Box::new(|c: &mut Context| c.vertex_pointer(2, gl::INT, 0, &[-1i32, -1, 1, -1, 0, 1])),
        ),
        (
            "DOUBLE",
            Box::new(|c: &mut Context| {
                c.vertex_pointer(2, gl::DOUBLE, 0, &[-1.0f64, -1.0, 1.0, -1.0, 0.0, 1.0])
            }),
        ),
    ] {
        let mut c = ctx_with_program();
        c.enable_client_state(gl::VERTEX_ARRAY);
        setup(&mut c);
        c.draw_arrays(gl::TRIANGLES, 0, 3);
        assert_eq!(c.get_error(), gl::NO_ERROR, "{name}");
        assert_eq!(pixels(&c), pixels(&reference), "{name}");
    }
}

#[test]
fn current_values_feed_disabled_arrays() {
    let mut c = ctx_with_program();
    c.color_4f(0.0, 1.0, 0.0, 1.0);
    c.enable_client_state(gl::VERTEX_ARRAY);
    c.vertex_pointer(2, gl::FLOAT, 0, &QUAD);
    c.draw_arrays(gl::TRIANGLE_STRIP, 0, 4);
    assert_eq!(c.framebuffer().color_at(16, 16), Some([0, 255, 0, 255]));
    // Default colour is white.
    let mut d = ctx_with_program();
    d.enable_client_state(gl::VERTEX_ARRAY);
    d.vertex_pointer(2, gl::FLOAT, 0, &QUAD);
    d.draw_arrays(gl::TRIANGLE_STRIP, 0, 4);
    assert_eq!(d.framebuffer().color_at(16, 16), Some([255, 255, 255, 255]));
    // Without a vertex array nothing is drawn (GL 2.1 §2.8) and no error is recorded.
    d.clear(gl::COLOR_BUFFER_BIT);
    d.disable_client_state(gl::VERTEX_ARRAY);
    d.draw_arrays(gl::TRIANGLE_STRIP, 0, 4);
    assert_eq!(d.get_error(), gl::NO_ERROR);
    assert!(d.framebuffer().color.iter().all(|p| *p == [0, 0, 0, 0]));
}

#[test]
fn generic_attributes() {
    let vs = "attribute vec2 pos; attribute vec3 col; varying vec3 c;
        void main() { c = col; gl_Position = vec4(pos, 0.0, 1.0); }";
    let fs = "varying vec3 c; void main() { gl_FragColor = vec4(c, 1.0); }";
    let mut c = Context::new(32, 32);
    let p = c.create_program();
    for (ty, src) in [(gl::VERTEX_SHADER, vs), (gl::FRAGMENT_SHADER, fs)] {
        let s = c.create_shader(ty);
        c.shader_source(s, &[src], None);
        c.compile_shader(s);
        c.attach_shader(p, s);
    }
    // Generic attribute 0 aliases gl_Vertex: `pos` provides the vertices.
    c.bind_attrib_location(p, 0, "pos");
    c.link_program(p);
    assert_eq!(
        c.get_program_iv(p, gl::LINK_STATUS),
        1,
        "{}",
        c.get_program_info_log(p)
    );
    c.use_program(p);
    assert_eq!(c.get_attrib_location(p, "pos"), 0);
    let col = c.get_attrib_location(p, "col") as u32;
    c.vertex_attrib_pointer(0, 2, gl::FLOAT, false, 0, &QUAD);
    c.enable_vertex_attrib_array(0);
    // `col` from its current value, then from a normalized unsigned byte array.
    c.vertex_attrib_3f(col, 0.0, 0.0, 1.0);
    c.draw_arrays(gl::TRIANGLE_STRIP, 0, 4);
    assert_eq!(c.get_error(), gl::NO_ERROR, "{:?}", c.last_error_message());
    assert_eq!(c.framebuffer().color_at(16, 16), Some([0, 0, 255, 255]));
    c.vertex_attrib_pointer(
        col,
        3,
        gl::UNSIGNED_BYTE,
        true,
        0,
        &[255u8, 0, 0, 255, 0, 0, 255, 0, 0, 255, 0, 0],
    );
    c.enable_vertex_attrib_array(col);
    c.draw_arrays(gl::TRIANGLE_STRIP, 0, 4);
    assert_eq!(c.framebuffer().color_at(16, 16), Some([255, 0, 0, 255]));
    // Not normalized: 255 stays 255, clamped to 1 at the output anyway; 1 → 1.0.
    c.vertex_attrib_pointer(
        col,
        3,
        gl::UNSIGNED_BYTE,
        false,
        0,
        &[0u8, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0],
    );
    c.draw_arrays(gl::TRIANGLE_STRIP, 0, 4);
    assert_eq!(c.framebuffer().color_at(16, 16), Some([0, 255, 0, 255]));
}

#[test]
fn immediate_mode_matches_arrays() {
    let mut a = ctx_with_program();
    a.begin(gl::TRIANGLE_STRIP);
    let colors = [
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
        [1.0, 1.0, 0.0],
    ];
    for v in 0..4 {
        a.color_3f(colors[v][0], colors[v][1], colors[v][2]);
        a.vertex_2f(QUAD[2 * v], QUAD[2 * v + 1]);
    }
    a.end();
    assert_eq!(a.get_error(), gl::NO_ERROR);
    let mut b = ctx_with_program();
    b.enable_client_state(gl::VERTEX_ARRAY);
    b.vertex_pointer(2, gl::FLOAT, 0, &QUAD);
    b.enable_client_state(gl::COLOR_ARRAY);
    b.color_pointer(3, gl::FLOAT, 0, colors.as_flattened());
    b.draw_arrays(gl::TRIANGLE_STRIP, 0, 4);
    assert_eq!(pixels(&a), pixels(&b));
    // The current colour after glEnd is the last one given.
    assert_eq!(a.get_current_vertex_attrib(3), Some([1.0, 1.0, 0.0, 1.0]));
}

#[test]
fn index_types_agree() {
    let verts = [-1.0f32, -1.0, 1.0, -1.0, -1.0, 1.0, 1.0, 1.0, 0.0, 0.0];
    let draw = |ty: u32, idx: vitrail_gl::ArraySource| {
        let mut c = ctx_with_program();
        c.enable_client_state(gl::VERTEX_ARRAY);
        c.vertex_pointer(2, gl::FLOAT, 0, &verts);
        c.draw_elements(gl::TRIANGLES, 3, ty, idx);
        assert_eq!(c.get_error(), gl::NO_ERROR);
        pixels(&c)
    };
    let a = draw(gl::UNSIGNED_BYTE, (&[4u8, 1, 3][..]).into());
    let b = draw(gl::UNSIGNED_SHORT, (&[4u16, 1, 3][..]).into());
    let c = draw(gl::UNSIGNED_INT, (&[4u32, 1, 3][..]).into());
    assert_eq!(a, b);
    assert_eq!(a, c);
    assert!(a.iter().any(|p| *p != [0, 0, 0, 0]));
    // The same from an element buffer with an offset, and draw_range_elements.
    let mut d = ctx_with_program();
    d.enable_client_state(gl::VERTEX_ARRAY);
    d.vertex_pointer(2, gl::FLOAT, 0, &verts);
    let e = d.gen_buffer();
    d.bind_buffer(gl::ELEMENT_ARRAY_BUFFER, e);
    d.buffer_data(
        gl::ELEMENT_ARRAY_BUFFER,
        8,
        Some(&[9u16, 4, 1, 3][..]),
        gl::STATIC_DRAW,
    );
    d.draw_range_elements(gl::TRIANGLES, 1, 4, 3, gl::UNSIGNED_SHORT, 2);
    assert_eq!(d.get_error(), gl::NO_ERROR);
    assert_eq!(pixels(&d), a);
}

/// Index lists longer than the block `read_indices` converts and bounds at a time: the
/// smallest and largest index come late, after thousands of degenerate triangles on another
/// vertex, and the draw still fetches and draws the triangle that uses them.
#[test]
fn long_index_lists_are_bounded_whole() {
    let expect = {
        let verts = [-1.0f32, -1.0, 1.0, -1.0, -1.0, 1.0];
        let mut c = ctx_with_program();
        c.enable_client_state(gl::VERTEX_ARRAY);
        c.vertex_pointer(2, gl::FLOAT, 0, &verts);
        c.draw_arrays(gl::TRIANGLES, 0, 3);
        pixels(&c)
    };
    assert!(expect.iter().any(|p| *p != [0, 0, 0, 0]));
    let draw = |n_verts: usize, idle: u32, tri: [u32; 3], ty: u32| {
        let mut verts = vec![0.0f32; 2 * n_verts];
        for (v, xy) in tri.iter().zip([[-1.0, -1.0], [1.0, -1.0], [-1.0, 1.0]]) {
            verts[2 * *v as usize..][..2].copy_from_slice(&xy);
        }
        let mut idx: Vec<u32> = vec![idle; 3 * 3000];
        idx.extend(tri);
        let src: vitrail_gl::ArraySource = match ty {
            gl::UNSIGNED_BYTE => (&idx.iter().map(|&i| i as u8).collect::<Vec<_>>()).into(),
            gl::UNSIGNED_SHORT => (&idx.iter().map(|&i| i as u16).collect::<Vec<_>>()).into(),
            _ => (&idx).into(),
        };
        let mut c = ctx_with_program();
        c.enable_client_state(gl::VERTEX_ARRAY);
        c.vertex_pointer(2, gl::FLOAT, 0, &verts);
        c.draw_elements(gl::TRIANGLES, idx.len() as i32, ty, src);
        assert_eq!(c.get_error(), gl::NO_ERROR);
        pixels(&c)
    };
    assert_eq!(draw(256, 200, [250, 101, 103], gl::UNSIGNED_BYTE), expect);
    assert_eq!(
        draw(20_000, 15_000, [12_000, 19_999, 11_000], gl::UNSIGNED_SHORT),
        expect
    );
    assert_eq!(
        draw(20_000, 15_000, [12_000, 19_999, 11_000], gl::UNSIGNED_INT),
        expect
    );
}

#[test]
fn every_primitive_mode_draws() {
    let pts: Vec<f32> = (0..8)
        .flat_map(|i| {
            let a = i as f32 * std::f32::consts::TAU / 8.0;
            [0.8 * a.cos(), 0.8 * a.sin()]
        })
        .collect();
    for mode in [
        gl::POINTS,
        gl::LINES,
        gl::LINE_LOOP,
        gl::LINE_STRIP,
        gl::TRIANGLES,
        gl::TRIANGLE_STRIP,
        gl::TRIANGLE_FAN,
        gl::QUADS,
        gl::QUAD_STRIP,
        gl::POLYGON,
    ] {
        let mut c = ctx_with_program();
        c.point_size(3.0);
        c.enable_client_state(gl::VERTEX_ARRAY);
        c.vertex_pointer(2, gl::FLOAT, 0, &pts[..]);
        c.draw_arrays(mode, 0, 8);
        assert_eq!(c.get_error(), gl::NO_ERROR, "mode {mode}");
        assert!(c.warnings().is_empty(), "mode {mode}: {:?}", c.warnings());
        let lit = pixels(&c).iter().filter(|p| **p != [0, 0, 0, 0]).count();
        assert!(lit > 0, "mode {mode} drew nothing");
    }
    // A polygon and a fan of the same convex outline cover the same pixels.
    let mut p = ctx_with_program();
    p.enable_client_state(gl::VERTEX_ARRAY);
    p.vertex_pointer(2, gl::FLOAT, 0, &pts[..]);
    p.draw_arrays(gl::POLYGON, 0, 8);
    let mut f = ctx_with_program();
    f.enable_client_state(gl::VERTEX_ARRAY);
    f.vertex_pointer(2, gl::FLOAT, 0, &pts[..]);
    f.draw_arrays(gl::TRIANGLE_FAN, 0, 8);
    assert_eq!(pixels(&p), pixels(&f));
}

#[test]
fn blending_scissor_masks_and_read_pixels() {
    let mut c = ctx_with_program();
    c.clear_color(0.0, 0.0, 1.0, 1.0);
    c.clear(gl::COLOR_BUFFER_BIT);
    c.enable(gl::BLEND);
    c.blend_func(gl::SRC_ALPHA, gl::ONE_MINUS_SRC_ALPHA);
    c.color_4f(1.0, 0.0, 0.0, 0.5);
    c.enable_client_state(gl::VERTEX_ARRAY);
    c.vertex_pointer(2, gl::FLOAT, 0, &QUAD);
    c.enable(gl::SCISSOR_TEST);
    c.scissor(0, 0, 16, 32);
    c.draw_arrays(gl::TRIANGLE_STRIP, 0, 4);
    assert_eq!(c.get_error(), gl::NO_ERROR);
    // 0.5 red over blue: (0.5, 0, 0.5) → 127.5 → 128.
    let left = c.framebuffer().color_at(4, 4).unwrap();
    assert!(
        left[0].abs_diff(128) <= 1 && left[1] == 0 && left[2].abs_diff(128) <= 1,
        "{left:?}"
    );
    assert_eq!(c.framebuffer().color_at(20, 4), Some([0, 0, 255, 255]));
    // Colour mask: only green is written.
    c.disable(gl::BLEND);
    c.disable(gl::SCISSOR_TEST);
    c.color_mask(false, true, false, false);
    c.color_4f(1.0, 1.0, 1.0, 1.0);
    c.draw_arrays(gl::TRIANGLE_STRIP, 0, 4);
    assert_eq!(c.framebuffer().color_at(20, 4), Some([0, 255, 255, 255]));
    // read_pixels is bottom-up, 4 bytes a pixel; FLOAT gives c / 255.
    let px = c.read_pixels(20, 4, 2, 1, gl::RGBA, gl::UNSIGNED_BYTE);
    assert_eq!(px, vec![0, 255, 255, 255, 0, 255, 255, 255]);
    let pf = c.read_pixels_f32(20, 4, 1, 1, gl::RGBA, gl::FLOAT);
    assert_eq!(pf, vec![0.0, 1.0, 1.0, 1.0]);
    c.read_pixels(0, 0, 1, 1, gl::RGBA, gl::FLOAT);
    assert_eq!(c.get_error(), gl::INVALID_OPERATION);
}

#[test]
fn depth_test_and_clear_depth() {
    let mut c = ctx_with_program();
    c.enable(gl::DEPTH_TEST);
    c.clear_depth(1.0);
    c.clear(gl::COLOR_BUFFER_BIT | gl::DEPTH_BUFFER_BIT);
    c.enable_client_state(gl::VERTEX_ARRAY);
    // Near green quad (z = −0.5) then far red quad (z = 0.5): red fails the LESS test.
    c.color_3f(0.0, 1.0, 0.0);
    c.vertex_pointer(
        3,
        gl::FLOAT,
        0,
        &[
            -1.0f32, -1.0, -0.5, 1.0, -1.0, -0.5, -1.0, 1.0, -0.5, 1.0, 1.0, -0.5,
        ],
    );
    c.draw_arrays(gl::TRIANGLE_STRIP, 0, 4);
    c.color_3f(1.0, 0.0, 0.0);
    c.vertex_pointer(
        3,
        gl::FLOAT,
        0,
        &[
            -1.0f32, -1.0, 0.5, 1.0, -1.0, 0.5, -1.0, 1.0, 0.5, 1.0, 1.0, 0.5,
        ],
    );
    c.draw_arrays(gl::TRIANGLE_STRIP, 0, 4);
    assert_eq!(c.framebuffer().color_at(16, 16), Some([0, 255, 0, 255]));
    // z_ndc −0.5 → window depth 0.25.
    assert!((c.framebuffer().depth_at(16, 16).unwrap() - 0.25).abs() < 1e-6);
    c.depth_func(gl::ALWAYS);
    c.draw_arrays(gl::TRIANGLE_STRIP, 0, 4);
    assert_eq!(c.framebuffer().color_at(16, 16), Some([255, 0, 0, 255]));
}

#[test]
fn copy_tex_image_from_the_framebuffer() {
    let mut c = Context::new(32, 32);
    c.clear_color(1.0, 0.5, 0.0, 1.0);
    c.clear(gl::COLOR_BUFFER_BIT);
    let t = c.gen_texture();
    c.bind_texture(gl::TEXTURE_2D, t);
    c.copy_tex_image_2d(gl::TEXTURE_2D, 0, gl::RGB, 0, 0, 4, 4, 0);
    assert_eq!(c.get_error(), gl::NO_ERROR);
    assert_eq!(c.get_tex_level_size(gl::TEXTURE_2D, 0), Some((4, 4, 1)));
    c.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_MIN_FILTER, gl::NEAREST as i32);
    // Draw it with the fixed-function pipeline (REPLACE) over a cleared framebuffer.
    c.clear_color(0.0, 0.0, 0.0, 1.0);
    c.clear(gl::COLOR_BUFFER_BIT);
    c.enable(gl::TEXTURE_2D);
    c.tex_env_i(gl::TEXTURE_ENV, gl::TEXTURE_ENV_MODE, gl::REPLACE as i32);
    c.enable_client_state(gl::VERTEX_ARRAY);
    c.vertex_pointer(2, gl::FLOAT, 0, &QUAD);
    c.enable_client_state(gl::TEXTURE_COORD_ARRAY);
    c.tex_coord_pointer(
        2,
        gl::FLOAT,
        0,
        &[0.0f32, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 1.0],
    );
    c.draw_arrays(gl::TRIANGLE_STRIP, 0, 4);
    assert_eq!(c.get_error(), gl::NO_ERROR, "{:?}", c.last_error_message());
    assert_eq!(c.framebuffer().color_at(16, 16), Some([255, 128, 0, 255]));
}

#[test]
fn output_does_not_depend_on_threads() {
    let mut one = Context::new(96, 96);
    vitrail_gl::course::phong_sphere(&mut one);
    let mut many = Context::new(96, 96);
    many.set_threads(3);
    many.set_tile_size(16);
    vitrail_gl::course::phong_sphere(&mut many);
    assert_eq!(pixels(&one), pixels(&many));
}
