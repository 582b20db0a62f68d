//! GL error semantics (GL 2.1 §2.5): invalid enums, values, operations and stack errors are
//! recorded, the first one sticks until `get_error`, the failing call has no effect, and
//! nothing panics on bad names, enums, indices or short data.

use vitrail_gl::{self as gl, Context};

fn ctx() -> Context {
    Context::new(16, 16)
}

/// Runs `f` on a fresh context and returns the error it recorded.
fn err_of(f: impl FnOnce(&mut Context)) -> u32 {
    let mut c = ctx();
    f(&mut c);
    c.get_error()
}

#[test]
fn no_error_initially_and_after_reading() {
    let mut c = ctx();
    assert_eq!(c.get_error(), gl::NO_ERROR);
    c.enable(0xFFFF);
    assert_eq!(c.get_error(), gl::INVALID_ENUM);
    assert_eq!(c.get_error(), gl::NO_ERROR);
}

#[test]
fn first_error_sticks() {
    let mut c = ctx();
    c.enable(0xFFFF); // INVALID_ENUM
    c.viewport(0, 0, -1, 4); // INVALID_VALUE
    c.pop_matrix(); // STACK_UNDERFLOW
    assert_eq!(c.get_error(), gl::INVALID_ENUM);
    assert_eq!(c.get_error(), gl::NO_ERROR);
    assert!(
        c.last_error_message()
            .is_some_and(|m| m.contains("glPopMatrix"))
    );
}

#[test]
fn invalid_enums() {
    assert_eq!(err_of(|c| c.matrix_mode(gl::TEXTURE_2D)), gl::INVALID_ENUM);
    assert_eq!(err_of(|c| c.begin(gl::POLYGON + 1)), gl::INVALID_ENUM);
    assert_eq!(err_of(|c| c.draw_arrays(0x1234, 0, 3)), gl::INVALID_ENUM);
    assert_eq!(
        err_of(|c| c.bind_buffer(gl::TEXTURE_2D, 1)),
        gl::INVALID_ENUM
    );
    assert_eq!(
        err_of(|c| c.enable_client_state(gl::LIGHTING)),
        gl::INVALID_ENUM
    );
    assert_eq!(
        err_of(|c| c.light_fv(gl::LIGHT0 + 8, gl::AMBIENT, &[0.0; 4])),
        gl::INVALID_ENUM
    );
    assert_eq!(
        err_of(|c| c.light_f(gl::LIGHT0, gl::AMBIENT, 1.0)),
        gl::INVALID_ENUM
    );
    assert_eq!(
        err_of(|c| c.material_fv(gl::LIGHT0, gl::DIFFUSE, &[0.0; 4])),
        gl::INVALID_ENUM
    );
    assert_eq!(
        err_of(|c| c.material_f(gl::FRONT, gl::DIFFUSE, 1.0)),
        gl::INVALID_ENUM
    );
    assert_eq!(err_of(|c| c.depth_func(gl::FRONT)), gl::INVALID_ENUM);
    assert_eq!(
        err_of(|c| c.blend_func(gl::ONE, gl::SRC_ALPHA_SATURATE)),
        gl::INVALID_ENUM
    );
    assert_eq!(err_of(|c| c.blend_equation(gl::ONE)), gl::INVALID_ENUM);
    assert_eq!(err_of(|c| c.cull_face(gl::CCW)), gl::INVALID_ENUM);
    assert_eq!(err_of(|c| c.front_face(gl::FRONT)), gl::INVALID_ENUM);
    assert_eq!(
        err_of(|c| {
            c.create_shader(gl::TEXTURE_2D);
        }),
        gl::INVALID_ENUM
    );
    assert_eq!(
        err_of(|c| c.active_texture(gl::TEXTURE0 + 16)),
        gl::INVALID_ENUM
    );
    assert_eq!(
        err_of(|c| c.client_active_texture(gl::TEXTURE0 + 8)),
        gl::INVALID_ENUM
    );
    assert_eq!(
        err_of(|c| c.bind_texture(gl::TEXTURE_CUBE_MAP_POSITIVE_X, 1)),
        gl::INVALID_ENUM
    );
    assert_eq!(
        err_of(|c| c.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_MIN_FILTER, gl::REPEAT as i32)),
        gl::INVALID_ENUM
    );
    assert_eq!(
        err_of(|c| c.tex_parameter_i(gl::TEXTURE_2D, 0x9999, 0)),
        gl::INVALID_ENUM
    );
    assert_eq!(
        err_of(|c| c.tex_env_i(gl::TEXTURE_ENV, gl::TEXTURE_ENV_MODE, gl::LINEAR as i32)),
        gl::INVALID_ENUM
    );
    assert_eq!(
        err_of(|c| c.fog_i(gl::FOG_MODE, gl::NEAREST as i32)),
        gl::INVALID_ENUM
    );
    assert_eq!(err_of(|c| c.shade_model(gl::LINEAR)), gl::INVALID_ENUM);
    assert_eq!(
        err_of(|c| c.vertex_pointer(3, gl::UNSIGNED_BYTE, 0, 0)),
        gl::INVALID_ENUM
    );
    assert_eq!(
        err_of(|c| {
            c.get_string(0);
        }),
        gl::INVALID_ENUM
    );
    assert_eq!(
        err_of(|c| c.pixel_store_i(gl::TEXTURE_2D, 4)),
        gl::INVALID_ENUM
    );
    assert_eq!(
        err_of(|c| c.clip_plane(gl::CLIP_PLANE0 + 6, &[0.0; 4])),
        gl::INVALID_ENUM
    );
    assert_eq!(
        err_of(|c| c.tex_gen_i(gl::S + 4, gl::TEXTURE_GEN_MODE, gl::EYE_LINEAR as i32)),
        gl::INVALID_ENUM
    );
    assert_eq!(
        err_of(|c| c.tex_gen_i(gl::R, gl::TEXTURE_GEN_MODE, gl::SPHERE_MAP as i32)),
        gl::INVALID_ENUM
    );
}

#[test]
fn invalid_values() {
    assert_eq!(err_of(|c| c.viewport(0, 0, 4, -1)), gl::INVALID_VALUE);
    assert_eq!(err_of(|c| c.scissor(0, 0, -4, 1)), gl::INVALID_VALUE);
    assert_eq!(
        err_of(|c| c.frustum(-1.0, 1.0, -1.0, 1.0, 0.0, 10.0)),
        gl::INVALID_VALUE
    );
    assert_eq!(
        err_of(|c| c.frustum(1.0, 1.0, -1.0, 1.0, 1.0, 10.0)),
        gl::INVALID_VALUE
    );
    assert_eq!(
        err_of(|c| c.ortho(0.0, 1.0, 2.0, 2.0, -1.0, 1.0)),
        gl::INVALID_VALUE
    );
    assert_eq!(err_of(|c| c.load_matrix_f(&[1.0; 15])), gl::INVALID_VALUE);
    assert_eq!(
        err_of(|c| c.light_f(gl::LIGHT0, gl::SPOT_CUTOFF, 91.0)),
        gl::INVALID_VALUE
    );
    assert_eq!(
        err_of(|c| c.light_f(gl::LIGHT0, gl::SPOT_EXPONENT, 129.0)),
        gl::INVALID_VALUE
    );
    assert_eq!(
        err_of(|c| c.light_f(gl::LIGHT0, gl::LINEAR_ATTENUATION, -1.0)),
        gl::INVALID_VALUE
    );
    assert_eq!(
        err_of(|c| c.light_fv(gl::LIGHT0, gl::POSITION, &[1.0, 2.0])),
        gl::INVALID_VALUE
    );
    assert_eq!(
        err_of(|c| c.material_f(gl::FRONT, gl::SHININESS, 200.0)),
        gl::INVALID_VALUE
    );
    assert_eq!(
        err_of(|c| c.fog_f(gl::FOG_DENSITY, -0.5)),
        gl::INVALID_VALUE
    );
    assert_eq!(err_of(|c| c.point_size(0.0)), gl::INVALID_VALUE);
    assert_eq!(err_of(|c| c.line_width(-1.0)), gl::INVALID_VALUE);
    assert_eq!(err_of(|c| c.clear(0x8000_0000)), gl::INVALID_VALUE);
    assert_eq!(
        err_of(|c| {
            c.gen_buffers(-1);
        }),
        gl::INVALID_VALUE
    );
    assert_eq!(
        err_of(|c| {
            c.gen_textures(-2);
        }),
        gl::INVALID_VALUE
    );
    assert_eq!(
        err_of(|c| c.draw_arrays(gl::TRIANGLES, -1, 3)),
        gl::INVALID_VALUE
    );
    assert_eq!(
        err_of(|c| c.draw_arrays(gl::TRIANGLES, 0, -3)),
        gl::INVALID_VALUE
    );
    assert_eq!(
        err_of(|c| c.vertex_pointer(5, gl::FLOAT, 0, 0)),
        gl::INVALID_VALUE
    );
    assert_eq!(
        err_of(|c| c.vertex_pointer(3, gl::FLOAT, -4, 0)),
        gl::INVALID_VALUE
    );
    assert_eq!(
        err_of(|c| c.vertex_attrib_pointer(32, 4, gl::FLOAT, false, 0, 0)),
        gl::INVALID_VALUE
    );
    assert_eq!(
        err_of(|c| c.enable_vertex_attrib_array(1000)),
        gl::INVALID_VALUE
    );
    assert_eq!(
        err_of(|c| c.vertex_attrib_4f(99, 0.0, 0.0, 0.0, 1.0)),
        gl::INVALID_VALUE
    );
    assert_eq!(
        err_of(|c| c.pixel_store_i(gl::UNPACK_ALIGNMENT, 3)),
        gl::INVALID_VALUE
    );
    assert_eq!(
        err_of(|c| c.shader_source(12345, &["x"], None)),
        gl::INVALID_VALUE
    );
    assert_eq!(err_of(|c| c.attach_shader(777, 778)), gl::INVALID_VALUE);
    assert_eq!(err_of(|c| c.link_program(4242)), gl::INVALID_VALUE);
    assert_eq!(err_of(|c| c.use_program(4242)), gl::INVALID_VALUE);
    assert_eq!(
        err_of(|c| c.bind_attrib_location(1, 32, "a")),
        gl::INVALID_VALUE
    );
    assert_eq!(
        err_of(|c| {
            c.read_pixels(0, 0, -1, 1, gl::RGBA, gl::UNSIGNED_BYTE);
        }),
        gl::INVALID_VALUE
    );
}

#[test]
fn buffer_errors() {
    // No buffer bound.
    assert_eq!(
        err_of(|c| c.buffer_data(gl::ARRAY_BUFFER, 4, Some(&[0u8; 4][..]), gl::STATIC_DRAW)),
        gl::INVALID_OPERATION
    );
    let mut c = ctx();
    let b = c.gen_buffer();
    c.bind_buffer(gl::ARRAY_BUFFER, b);
    // Data shorter than the size.
    c.buffer_data(
        gl::ARRAY_BUFFER,
        16,
        Some(&[1.0f32, 2.0][..]),
        gl::STATIC_DRAW,
    );
    assert_eq!(c.get_error(), gl::INVALID_VALUE);
    c.buffer_data(gl::ARRAY_BUFFER, -1, None::<&[u8]>, gl::STATIC_DRAW);
    assert_eq!(c.get_error(), gl::INVALID_VALUE);
    c.buffer_data(gl::ARRAY_BUFFER, 8, None::<&[u8]>, gl::TEXTURE_2D);
    assert_eq!(c.get_error(), gl::INVALID_ENUM);
    c.buffer_data(
        gl::ARRAY_BUFFER,
        8,
        Some(&[1.0f32, 2.0][..]),
        gl::STATIC_DRAW,
    );
    assert_eq!(c.get_error(), gl::NO_ERROR);
    assert_eq!(
        c.get_buffer_parameter_i(gl::ARRAY_BUFFER, gl::BUFFER_SIZE),
        Some(8)
    );
    // Sub-data past the end, negative offset.
    c.buffer_sub_data(gl::ARRAY_BUFFER, 4, 8, &[0u8; 8]);
    assert_eq!(c.get_error(), gl::INVALID_VALUE);
    c.buffer_sub_data(gl::ARRAY_BUFFER, -4, 4, &[0u8; 4]);
    assert_eq!(c.get_error(), gl::INVALID_VALUE);
    c.buffer_sub_data(gl::ARRAY_BUFFER, 4, 4, &[3.0f32]);
    assert_eq!(c.get_error(), gl::NO_ERROR);
    // Deleting unbinds.
    c.delete_buffers(&[b, 0, 999]);
    assert_eq!(c.get_error(), gl::NO_ERROR);
    assert_eq!(c.get_integer_v(gl::ARRAY_BUFFER_BINDING), vec![0]);
    assert!(!c.is_buffer(b));
}

#[test]
fn stack_overflow_and_underflow() {
    let mut c = ctx();
    c.pop_matrix();
    assert_eq!(c.get_error(), gl::STACK_UNDERFLOW);
    for _ in 0..gl::MAX_STACK_DEPTH - 1 {
        c.push_matrix();
    }
    assert_eq!(c.get_error(), gl::NO_ERROR);
    c.push_matrix();
    assert_eq!(c.get_error(), gl::STACK_OVERFLOW);
    assert_eq!(
        c.get_stack_depth(gl::MODELVIEW_STACK_DEPTH),
        Some(gl::MAX_STACK_DEPTH)
    );
    c.matrix_mode(gl::PROJECTION);
    c.pop_matrix();
    assert_eq!(c.get_error(), gl::STACK_UNDERFLOW);
    c.matrix_mode(gl::TEXTURE);
    c.push_matrix();
    c.pop_matrix();
    c.pop_matrix();
    assert_eq!(c.get_error(), gl::STACK_UNDERFLOW);
}

#[test]
fn operations_between_begin_and_end() {
    let mut c = ctx();
    c.begin(gl::TRIANGLES);
    c.begin(gl::TRIANGLES);
    assert_eq!(c.get_error(), gl::INVALID_OPERATION);
    c.color_3f(1.0, 0.0, 0.0); // allowed
    c.material_fv(gl::FRONT, gl::DIFFUSE, &[1.0; 4]); // allowed
    assert_eq!(c.get_error(), gl::NO_ERROR);
    c.matrix_mode(gl::PROJECTION);
    assert_eq!(c.get_error(), gl::INVALID_OPERATION);
    c.enable(gl::DEPTH_TEST);
    assert_eq!(c.get_error(), gl::INVALID_OPERATION);
    assert!(!c.is_enabled(gl::DEPTH_TEST));
    c.draw_arrays(gl::TRIANGLES, 0, 3);
    assert_eq!(c.get_error(), gl::INVALID_OPERATION);
    c.clear(gl::COLOR_BUFFER_BIT);
    assert_eq!(c.get_error(), gl::INVALID_OPERATION);
    c.viewport(0, 0, 1, 1);
    c.light_f(gl::LIGHT0, gl::SPOT_EXPONENT, 2.0);
    assert_eq!(c.get_error(), gl::INVALID_OPERATION);
    assert_eq!(c.create_program(), 0);
    assert_eq!(c.get_error(), gl::INVALID_OPERATION);
    c.end();
    assert_eq!(c.get_integer_v(gl::VIEWPORT), vec![0, 0, 16, 16]);
    assert_eq!(c.get_error(), gl::NO_ERROR);
    c.end();
    assert_eq!(c.get_error(), gl::INVALID_OPERATION);
}

#[test]
fn failing_call_has_no_effect() {
    let mut c = ctx();
    c.viewport(1, 2, 3, 4);
    c.viewport(0, 0, -5, 5);
    assert_eq!(c.get_error(), gl::INVALID_VALUE);
    assert_eq!(c.get_integer_v(gl::VIEWPORT), vec![1, 2, 3, 4]);
    c.light_f(gl::LIGHT0, gl::SPOT_CUTOFF, 45.0);
    c.light_f(gl::LIGHT0, gl::SPOT_CUTOFF, 100.0);
    assert_eq!(c.get_error(), gl::INVALID_VALUE);
    assert_eq!(
        c.get_light_fv(gl::LIGHT0, gl::SPOT_CUTOFF),
        Some(vec![45.0])
    );
    c.load_identity();
    c.translate_f(1.0, 2.0, 3.0);
    c.load_matrix_f(&[0.0; 3]);
    assert_eq!(c.get_error(), gl::INVALID_VALUE);
    assert_eq!(
        c.get_matrix(gl::MODELVIEW_MATRIX)
            .map(|m| m[12..15].to_vec()),
        Some(vec![1.0, 2.0, 3.0])
    );
}

#[test]
fn draw_out_of_bounds_is_invalid_operation_not_a_crash() {
    let mut c = ctx();
    let b = c.gen_buffer();
    c.bind_buffer(gl::ARRAY_BUFFER, b);
    let tri = [-1.0f32, -1.0, 0.0, 1.0, -1.0, 0.0, 0.0, 1.0, 0.0];
    c.buffer_data(gl::ARRAY_BUFFER, 36, Some(&tri[..]), gl::STATIC_DRAW);
    c.enable_client_state(gl::VERTEX_ARRAY);
    c.vertex_pointer(3, gl::FLOAT, 0, 0);
    // Vertices 0..3 exist; 0..4 do not.
    c.draw_arrays(gl::TRIANGLES, 1, 3);
    assert_eq!(c.get_error(), gl::INVALID_OPERATION);
    // An index past the end, from a client slice and from an element buffer.
    c.draw_elements(gl::TRIANGLES, 3, gl::UNSIGNED_SHORT, &[0u16, 1, 7][..]);
    assert_eq!(c.get_error(), gl::INVALID_OPERATION);
    c.draw_elements(gl::TRIANGLES, 3, gl::UNSIGNED_INT, &[0u32, 1, u32::MAX][..]);
    assert_eq!(c.get_error(), gl::INVALID_OPERATION);
    let e = c.gen_buffer();
    c.bind_buffer(gl::ELEMENT_ARRAY_BUFFER, e);
    c.buffer_data(
        gl::ELEMENT_ARRAY_BUFFER,
        3,
        Some(&[0u8, 1, 200][..]),
        gl::STATIC_DRAW,
    );
    c.draw_elements(gl::TRIANGLES, 3, gl::UNSIGNED_BYTE, 0);
    assert_eq!(c.get_error(), gl::INVALID_OPERATION);
    // More indices than the element buffer holds; an offset past its end.
    c.draw_elements(gl::TRIANGLES, 6, gl::UNSIGNED_BYTE, 0);
    assert_eq!(c.get_error(), gl::INVALID_OPERATION);
    c.draw_elements(gl::TRIANGLES, 1, gl::UNSIGNED_BYTE, 1000);
    assert_eq!(c.get_error(), gl::INVALID_OPERATION);
    c.draw_elements(gl::TRIANGLES, 3, gl::FLOAT, 0);
    assert_eq!(c.get_error(), gl::INVALID_ENUM);
    c.draw_range_elements(gl::TRIANGLES, 5, 2, 3, gl::UNSIGNED_BYTE, 0);
    assert_eq!(c.get_error(), gl::INVALID_VALUE);
    // Nothing was drawn by the failed calls.
    assert!(c.framebuffer().color.iter().all(|p| *p == [0, 0, 0, 0]));
    // A valid draw works.
    c.draw_arrays(gl::TRIANGLES, 0, 3);
    assert_eq!(c.get_error(), gl::NO_ERROR);
    assert!(c.framebuffer().color.iter().any(|p| *p != [0, 0, 0, 0]));
}

#[test]
fn deleted_buffer_of_an_enabled_array() {
    let mut c = ctx();
    let b = c.gen_buffer();
    c.bind_buffer(gl::ARRAY_BUFFER, b);
    c.buffer_data(
        gl::ARRAY_BUFFER,
        36,
        Some(&[0.0f32; 9][..]),
        gl::STATIC_DRAW,
    );
    c.enable_client_state(gl::VERTEX_ARRAY);
    c.vertex_pointer(3, gl::FLOAT, 0, 0);
    c.delete_buffers(&[b]);
    c.draw_arrays(gl::TRIANGLES, 0, 3);
    assert_eq!(c.get_error(), gl::INVALID_OPERATION);
}

#[test]
fn offsets_need_a_bound_buffer() {
    assert_eq!(
        err_of(|c| c.vertex_pointer(3, gl::FLOAT, 0, 16)),
        gl::INVALID_OPERATION
    );
    assert_eq!(
        err_of(|c| c.vertex_pointer(3, gl::FLOAT, 0, -4)),
        gl::INVALID_VALUE
    );
    let mut c = ctx();
    c.enable_client_state(gl::VERTEX_ARRAY);
    c.vertex_pointer(3, gl::FLOAT, 0, &[0.0f32; 9]);
    c.draw_elements(gl::TRIANGLES, 3, gl::UNSIGNED_BYTE, 0);
    assert_eq!(c.get_error(), gl::INVALID_OPERATION);
}

#[test]
fn shader_and_program_object_errors() {
    let mut c = ctx();
    let vs = c.create_shader(gl::VERTEX_SHADER);
    let p = c.create_program();
    // A shader where a program is expected and the reverse.
    c.link_program(vs);
    assert_eq!(c.get_error(), gl::INVALID_OPERATION);
    c.compile_shader(p);
    assert_eq!(c.get_error(), gl::INVALID_OPERATION);
    c.attach_shader(p, vs);
    c.attach_shader(p, vs);
    assert_eq!(c.get_error(), gl::INVALID_OPERATION);
    c.detach_shader(p, 9999);
    assert_eq!(c.get_error(), gl::INVALID_VALUE);
    let fs = c.create_shader(gl::FRAGMENT_SHADER);
    c.detach_shader(p, fs);
    assert_eq!(c.get_error(), gl::INVALID_OPERATION);
    assert_eq!(c.get_shader_iv(vs, gl::LINK_STATUS), 0);
    assert_eq!(c.get_error(), gl::INVALID_ENUM);
    // Not linked yet.
    c.use_program(p);
    assert_eq!(c.get_error(), gl::INVALID_OPERATION);
    assert_eq!(c.get_uniform_location(p, "u"), -1);
    assert_eq!(c.get_error(), gl::INVALID_OPERATION);
    assert_eq!(c.get_attrib_location(p, "a"), -1);
    assert_eq!(c.get_error(), gl::INVALID_OPERATION);
    c.bind_attrib_location(p, 3, "gl_Vertex");
    assert_eq!(c.get_error(), gl::INVALID_OPERATION);
    // uniform* with no program in use.
    c.uniform_1f(0, 1.0);
    assert_eq!(c.get_error(), gl::INVALID_OPERATION);
    // Deleting 0 is silently ignored.
    c.delete_shader(0);
    c.delete_program(0);
    assert_eq!(c.get_error(), gl::NO_ERROR);
}

#[test]
fn texture_errors() {
    let mut c = ctx();
    let t = c.gen_texture();
    c.bind_texture(gl::TEXTURE_2D, t);
    c.bind_texture(gl::TEXTURE_1D, t);
    assert_eq!(c.get_error(), gl::INVALID_OPERATION);
    let img = [255u8; 12];
    c.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        99,
        2,
        2,
        0,
        gl::RGB,
        gl::UNSIGNED_BYTE,
        Some(&img[..]),
    );
    assert_eq!(c.get_error(), gl::INVALID_VALUE);
    c.tex_image_2d(
        gl::TEXTURE_2D,
        -1,
        3,
        2,
        2,
        0,
        gl::RGB,
        gl::UNSIGNED_BYTE,
        Some(&img[..]),
    );
    assert_eq!(c.get_error(), gl::INVALID_VALUE);
    c.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        3,
        -2,
        2,
        0,
        gl::RGB,
        gl::UNSIGNED_BYTE,
        Some(&img[..]),
    );
    assert_eq!(c.get_error(), gl::INVALID_VALUE);
    c.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        3,
        1 << 20,
        2,
        0,
        gl::RGB,
        gl::UNSIGNED_BYTE,
        Some(&img[..]),
    );
    assert_eq!(c.get_error(), gl::INVALID_VALUE);
    c.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        3,
        2,
        2,
        0,
        0x1234,
        gl::UNSIGNED_BYTE,
        Some(&img[..]),
    );
    assert_eq!(c.get_error(), gl::INVALID_ENUM);
    c.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        3,
        2,
        2,
        0,
        gl::RGB,
        gl::TEXTURE_2D,
        Some(&img[..]),
    );
    assert_eq!(c.get_error(), gl::INVALID_ENUM);
    c.tex_image_2d(
        gl::TEXTURE_1D,
        0,
        3,
        2,
        2,
        0,
        gl::RGB,
        gl::UNSIGNED_BYTE,
        Some(&img[..]),
    );
    assert_eq!(c.get_error(), gl::INVALID_ENUM);
    // 2x2 RGB rows are 6 bytes, padded to 8 by the default UNPACK_ALIGNMENT of 4: 14 bytes
    // are needed, 12 given.
    c.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        3,
        2,
        2,
        0,
        gl::RGB,
        gl::UNSIGNED_BYTE,
        Some(&img[..]),
    );
    assert_eq!(c.get_error(), gl::INVALID_VALUE);
    c.pixel_store_i(gl::UNPACK_ALIGNMENT, 1);
    c.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        3,
        2,
        2,
        0,
        gl::RGB,
        gl::UNSIGNED_BYTE,
        Some(&img[..]),
    );
    assert_eq!(c.get_error(), gl::NO_ERROR);
    // Sub-image outside, level never specified.
    c.tex_sub_image_2d(
        gl::TEXTURE_2D,
        0,
        1,
        1,
        2,
        2,
        gl::RGB,
        gl::UNSIGNED_BYTE,
        &img[..],
    );
    assert_eq!(c.get_error(), gl::INVALID_VALUE);
    c.tex_sub_image_2d(
        gl::TEXTURE_2D,
        3,
        0,
        0,
        1,
        1,
        gl::RGB,
        gl::UNSIGNED_BYTE,
        &img[..],
    );
    assert_eq!(c.get_error(), gl::INVALID_OPERATION);
    // Cube faces must be square; depth format with a colour internal format.
    c.tex_image_2d(
        gl::TEXTURE_CUBE_MAP_POSITIVE_X,
        0,
        3,
        2,
        1,
        0,
        gl::RGB,
        gl::UNSIGNED_BYTE,
        Some(&img[..]),
    );
    assert_eq!(c.get_error(), gl::INVALID_VALUE);
    c.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        3,
        1,
        1,
        0,
        gl::DEPTH_COMPONENT,
        gl::FLOAT,
        Some(&[0.5f32][..]),
    );
    assert_eq!(c.get_error(), gl::INVALID_OPERATION);
    c.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_BASE_LEVEL, -1);
    assert_eq!(c.get_error(), gl::INVALID_VALUE);
    c.tex_parameter_fv(gl::TEXTURE_2D, gl::TEXTURE_BORDER_COLOR, &[1.0, 0.0]);
    assert_eq!(c.get_error(), gl::INVALID_VALUE);
    let t3 = c.gen_texture();
    c.bind_texture(gl::TEXTURE_3D, t3);
    c.generate_mipmap(gl::TEXTURE_3D);
    assert_eq!(c.get_error(), gl::INVALID_OPERATION);
    // Fixed-function texturing exists for units 0..7 only.
    c.active_texture(gl::TEXTURE0 + 9);
    c.enable(gl::TEXTURE_2D);
    assert_eq!(c.get_error(), gl::INVALID_OPERATION);
    c.matrix_mode(gl::TEXTURE);
    c.load_identity();
    assert_eq!(c.get_error(), gl::INVALID_OPERATION);
}

#[test]
fn junk_never_panics() {
    let mut c = ctx();
    for e in [0u32, 1, 0x0500, 0x8B30, 0xFFFF_FFFF] {
        c.enable(e);
        c.disable(e);
        c.is_enabled(e);
        c.matrix_mode(e);
        c.begin(e);
        c.end();
        c.draw_arrays(e, 0, 1);
        c.draw_elements(e, 1, e, &[0u8][..]);
        c.bind_buffer(e, e);
        c.bind_texture(e, e);
        c.tex_parameter_i(e, e, e as i32);
        c.tex_env_i(e, e, e as i32);
        c.light_fv(e, e, &[]);
        c.material_fv(e, e, &[]);
        c.light_model_fv(e, &[]);
        c.fog_fv(e, &[]);
        c.get_integer_v(e);
        c.get_matrix(e);
        c.get_shader_iv(e, e);
        c.get_program_iv(e, e);
        c.get_uniform_fv(e, e as i32);
        c.get_active_uniform(e, e);
        c.get_active_attrib(e, e);
        c.uniform_4fv(e as i32, 3, &[]);
        c.uniform_matrix_4fv(e as i32, 2, true, &[1.0; 3]);
        c.read_pixels(-5, -5, 3, 3, e, e);
        c.tex_image_2d(
            gl::TEXTURE_2D,
            0,
            e as i32,
            1,
            1,
            0,
            e,
            e,
            Some(&[0u8; 2][..]),
        );
        c.copy_tex_image_2d(e, 0, e, -10, -10, 3, 3, 0);
        c.clip_plane(e, &[]);
        c.vertex_attrib_pointer(e, 4, e, true, 0, &[0u8; 1][..]);
    }
    // Recorded something, never crashed.
    assert_ne!(c.get_error(), gl::NO_ERROR);
}

#[test]
fn huge_requests_record_out_of_memory_or_invalid_operation() {
    let mut c = ctx();
    let t = c.gen_texture();
    c.bind_texture(gl::TEXTURE_3D, t);
    c.tex_image_3d(
        gl::TEXTURE_3D,
        0,
        gl::RGBA as i32,
        4096,
        4096,
        4096,
        0,
        gl::RGBA,
        gl::UNSIGNED_BYTE,
        None::<&[u8]>,
    );
    assert_eq!(c.get_error(), gl::OUT_OF_MEMORY);
    let b = c.gen_buffer();
    c.bind_buffer(gl::ARRAY_BUFFER, b);
    c.buffer_data(gl::ARRAY_BUFFER, isize::MAX, None::<&[u8]>, gl::STATIC_DRAW);
    assert_eq!(c.get_error(), gl::OUT_OF_MEMORY);
    // A vertex stage that does not read gl_Vertex: the vertex array still bounds the draw.
    let p = c.create_program();
    let s = c.create_shader(gl::VERTEX_SHADER);
    c.shader_source(
        s,
        &["void main() { gl_Position = vec4(0.0, 0.0, 0.0, 1.0); }"],
        None,
    );
    c.compile_shader(s);
    c.attach_shader(p, s);
    c.link_program(p);
    c.use_program(p);
    c.enable_client_state(gl::VERTEX_ARRAY);
    c.vertex_pointer(2, gl::FLOAT, 0, &[0.0f32; 6]);
    c.draw_elements(gl::POINTS, 2, gl::UNSIGNED_INT, &[0u32, u32::MAX - 1][..]);
    assert_eq!(c.get_error(), gl::INVALID_OPERATION);
    c.draw_arrays(gl::POINTS, 0, i32::MAX);
    assert_eq!(c.get_error(), gl::INVALID_OPERATION);
    c.draw_arrays(gl::POINTS, 0, 3);
    assert_eq!(c.get_error(), gl::NO_ERROR);
}
