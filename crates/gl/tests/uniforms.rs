//! Programs and uniforms: info logs, locations (GL names "u", "a[2]", "s.m"), the GL 2.1
//! §2.15.3 type rules of `uniform*`, values read back, active uniform/attribute queries and
//! attribute bindings.

use vitrail_gl::{self as gl, Context};

const VS: &str = "#version 110
uniform float f;
uniform vec3 v3;
uniform int i;
uniform bool b;
uniform mat3 m3;
uniform mat2 m2;
uniform vec4 arr[3];
struct S { float x; vec2 y; };
uniform S s;
attribute vec4 extra;
void main() {
    vec4 p = gl_Vertex * f + vec4(v3, float(i)) + arr[0] + arr[1] + arr[2] + vec4(m3[0], 0.0);
    p.xy += m2[1];
    if (b) { p.x += s.x + s.y.y; }
    gl_Position = p + extra;
}
";

const FS: &str = "#version 110
uniform sampler2D tex;
uniform float unused;
void main() {
    gl_FragColor = texture2D(tex, vec2(0.5));
}
";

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

#[test]
fn locations_by_gl_name() {
    let mut c = Context::new(8, 8);
    let p = program(&mut c, VS, FS);
    let f = c.get_uniform_location(p, "f");
    assert!(f >= 0);
    let arr = c.get_uniform_location(p, "arr");
    assert!(arr >= 0);
    assert_eq!(c.get_uniform_location(p, "arr[0]"), arr);
    assert_eq!(c.get_uniform_location(p, "arr[2]"), arr + 2);
    assert_eq!(c.get_uniform_location(p, "arr[3]"), -1);
    assert_eq!(c.get_uniform_location(p, "arr[x]"), -1);
    assert_eq!(c.get_uniform_location(p, "f[0]"), -1);
    assert!(c.get_uniform_location(p, "s.x") >= 0);
    assert!(c.get_uniform_location(p, "s.y") >= 0);
    assert_eq!(c.get_uniform_location(p, "s"), -1);
    assert_eq!(c.get_uniform_location(p, "nope"), -1);
    assert_eq!(c.get_uniform_location(p, "gl_ModelViewMatrix"), -1);
    assert_eq!(c.get_error(), gl::NO_ERROR);
}

#[test]
fn type_rules() {
    let mut c = Context::new(8, 8);
    let p = program(&mut c, VS, FS);
    c.use_program(p);
    let loc = |c: &mut Context, n: &str| c.get_uniform_location(p, n);
    let (f, v3, i, b, m3, m2, arr, tex) = (
        loc(&mut c, "f"),
        loc(&mut c, "v3"),
        loc(&mut c, "i"),
        loc(&mut c, "b"),
        loc(&mut c, "m3"),
        loc(&mut c, "m2"),
        loc(&mut c, "arr"),
        loc(&mut c, "tex"),
    );
    let ok =
        |c: &mut Context| assert_eq!(c.get_error(), gl::NO_ERROR, "{:?}", c.last_error_message());
    let bad = |c: &mut Context| assert_eq!(c.get_error(), gl::INVALID_OPERATION);
    c.uniform_1f(f, 2.0);
    ok(&mut c);
    c.uniform_1i(f, 2);
    bad(&mut c);
    c.uniform_2f(f, 1.0, 2.0);
    bad(&mut c);
    c.uniform_3f(v3, 1.0, 2.0, 3.0);
    ok(&mut c);
    c.uniform_4f(v3, 1.0, 2.0, 3.0, 4.0);
    bad(&mut c);
    c.uniform_1i(i, 7);
    ok(&mut c);
    c.uniform_1f(i, 7.0);
    bad(&mut c);
    // Booleans take either kind.
    c.uniform_1i(b, 5);
    ok(&mut c);
    assert_eq!(c.get_uniform_fv(p, b), vec![1.0]);
    c.uniform_1f(b, 0.0);
    ok(&mut c);
    assert_eq!(c.get_uniform_fv(p, b), vec![0.0]);
    // Samplers only through uniform1i(v), with a unit in range.
    c.uniform_1i(tex, 3);
    ok(&mut c);
    c.uniform_1f(tex, 3.0);
    bad(&mut c);
    c.uniform_1i(tex, 99);
    assert_eq!(c.get_error(), gl::INVALID_VALUE);
    c.uniform_1i(tex, -1);
    assert_eq!(c.get_error(), gl::INVALID_VALUE);
    // Matrices: the matching size only; count > 1 only for arrays.
    c.uniform_matrix_3fv(m3, 1, false, &[1., 2., 3., 4., 5., 6., 7., 8., 9.]);
    ok(&mut c);
    assert_eq!(
        c.get_uniform_fv(p, m3),
        vec![1., 2., 3., 4., 5., 6., 7., 8., 9.]
    );
    c.uniform_matrix_4fv(m3, 1, false, &[0.0; 16]);
    bad(&mut c);
    c.uniform_matrix_3fv(m3, 2, false, &[0.0; 18]);
    bad(&mut c);
    c.uniform_matrix_2fv(m2, 1, true, &[1., 2., 3., 4.]);
    ok(&mut c);
    // Row-major input: rows (1 2) (3 4), so columns (1 3) (2 4).
    assert_eq!(c.get_uniform_fv(p, m2), vec![1., 3., 2., 4.]);
    c.uniform_1fv(f, 2, &[1.0, 2.0]);
    bad(&mut c);
    // Too few values for the count.
    c.uniform_4fv(arr, 3, &[0.0; 8]);
    assert_eq!(c.get_error(), gl::INVALID_VALUE);
    // Location -1 is ignored silently; an unknown one is an error.
    c.uniform_1f(-1, 3.0);
    ok(&mut c);
    c.uniform_1f(999, 3.0);
    bad(&mut c);
    // The failed calls left the value.
    assert_eq!(c.get_uniform_fv(p, f), vec![2.0]);
    assert_eq!(c.get_uniform_fv(p, v3), vec![1.0, 2.0, 3.0]);
    assert_eq!(c.get_uniform_fv(p, i), vec![7.0]);
    assert_eq!(c.get_uniform_fv(p, tex), vec![3.0]);
}

#[test]
fn arrays_from_an_element_and_clipped_at_the_end() {
    let mut c = Context::new(8, 8);
    let p = program(&mut c, VS, FS);
    c.use_program(p);
    let arr = c.get_uniform_location(p, "arr");
    let vals: Vec<f32> = (0..12).map(|v| v as f32).collect();
    c.uniform_4fv(arr, 3, &vals);
    assert_eq!(c.get_error(), gl::NO_ERROR);
    assert_eq!(c.get_uniform_fv(p, arr + 2), vec![8., 9., 10., 11.]);
    // From element 1, two elements; a count past the end is clipped (GL 2.1 §2.15.3).
    c.uniform_4fv(arr + 1, 5, &[-1.0; 20]);
    assert_eq!(c.get_error(), gl::NO_ERROR);
    assert_eq!(c.get_uniform_fv(p, arr), vec![0., 1., 2., 3.]);
    assert_eq!(c.get_uniform_fv(p, arr + 1), vec![-1.0; 4]);
    assert_eq!(c.get_uniform_fv(p, arr + 2), vec![-1.0; 4]);
    let sy = c.get_uniform_location(p, "s.y");
    c.uniform_2f(sy, 0.5, 0.25);
    assert_eq!(c.get_uniform_fv(p, sy), vec![0.5, 0.25]);
}

#[test]
fn active_uniforms_and_attributes() {
    let mut c = Context::new(8, 8);
    let p = program(&mut c, VS, FS);
    let n = c.get_program_iv(p, gl::ACTIVE_UNIFORMS);
    let mut found = Vec::new();
    for k in 0..n as u32 {
        found.push(c.get_active_uniform(p, k).expect("active uniform"));
    }
    assert!(
        found.contains(&(3, gl::FLOAT_VEC4, "arr[0]".to_string())),
        "{found:?}"
    );
    assert!(found.contains(&(1, gl::FLOAT_MAT3, "m3".to_string())));
    assert!(found.contains(&(1, gl::SAMPLER_2D, "tex".to_string())));
    assert!(found.contains(&(1, gl::BOOL, "b".to_string())));
    assert!(found.contains(&(1, gl::FLOAT_VEC2, "s.y".to_string())));
    // 10 uniforms are read; the front end may also count the declared-but-unread `unused`
    // as active (GL 2.1 §2.15.3 lets a compiler be conservative).
    assert!(n == 10 || n == 11, "{found:?}");
    let max = c.get_program_iv(p, gl::ACTIVE_UNIFORM_MAX_LENGTH);
    assert_eq!(max, "arr[0]".len() as i32 + 1);
    assert_eq!(c.get_active_uniform(p, n as u32), None);
    assert_eq!(c.get_error(), gl::INVALID_VALUE);
    let na = c.get_program_iv(p, gl::ACTIVE_ATTRIBUTES);
    let attrs: Vec<_> = (0..na as u32)
        .filter_map(|k| c.get_active_attrib(p, k))
        .collect();
    assert!(
        attrs
            .iter()
            .any(|a| a.2 == "extra" && a.1 == gl::FLOAT_VEC4),
        "{attrs:?}"
    );
    assert!(attrs.iter().any(|a| a.2 == "gl_Vertex"), "{attrs:?}");
    // Mesa's rule (the front end's): user attributes take the lowest generic location no used
    // built-in occupies; this shader reads gl_Vertex (0), so `extra` gets 1.
    assert_eq!(c.get_attrib_location(p, "extra"), 1);
    assert_eq!(c.get_attrib_location(p, "gl_Vertex"), -1);
    assert_eq!(c.get_attrib_location(p, "missing"), -1);
}

#[test]
fn bind_attrib_location_applies_at_link() {
    let mut c = Context::new(8, 8);
    let p = program(&mut c, VS, FS);
    let before = c.get_attrib_location(p, "extra");
    c.bind_attrib_location(p, 20, "extra");
    assert_eq!(c.get_attrib_location(p, "extra"), before);
    c.link_program(p);
    assert_eq!(c.get_attrib_location(p, "extra"), 20);
}

#[test]
fn info_logs_carry_the_front_end_diagnostics() {
    let mut c = Context::new(8, 8);
    let s = c.create_shader(gl::VERTEX_SHADER);
    c.shader_source(
        s,
        &["#version 110\nvoid main() {\n    gl_Position = undefined_thing;\n}\n"],
        None,
    );
    c.compile_shader(s);
    assert_eq!(c.get_shader_iv(s, gl::COMPILE_STATUS), 0);
    let log = c.get_shader_info_log(s);
    assert!(log.contains(&format!("shader {s}:3:")), "{log}");
    assert!(log.contains("error"), "{log}");
    assert_eq!(
        c.get_shader_iv(s, gl::INFO_LOG_LENGTH),
        log.len() as i32 + 1
    );
    // Linking a program with a shader that did not compile fails with a log.
    let p = c.create_program();
    c.attach_shader(p, s);
    c.link_program(p);
    assert_eq!(c.get_program_iv(p, gl::LINK_STATUS), 0);
    assert!(!c.get_program_info_log(p).is_empty());
    assert_eq!(c.get_error(), gl::NO_ERROR);
    // Strings are concatenated, lengths honoured.
    let s2 = c.create_shader(gl::FRAGMENT_SHADER);
    c.shader_source(
        s2,
        &[
            "#version 110\nvoid main() ",
            "{ gl_FragColor = vec4(1.0); }GARBAGE",
        ],
        Some(&[-1, 29]),
    );
    c.compile_shader(s2);
    assert_eq!(
        c.get_shader_iv(s2, gl::COMPILE_STATUS),
        1,
        "{}",
        c.get_shader_info_log(s2)
    );
}

#[test]
fn link_errors_and_relink_of_the_current_program() {
    let mut c = Context::new(8, 8);
    let p = program(
        &mut c,
        "void main() { gl_Position = gl_Vertex; }",
        "void main() { gl_FragColor = vec4(1.0); }",
    );
    c.use_program(p);
    // A varying read by the fragment stage and never declared by the vertex stage.
    let fs = c.create_shader(gl::FRAGMENT_SHADER);
    c.shader_source(
        fs,
        &["varying vec3 nowhere; void main() { gl_FragColor = vec4(nowhere, 1.0); }"],
        None,
    );
    c.compile_shader(fs);
    let vs = c.get_attached_shaders(p)[0];
    let q = c.create_program();
    c.attach_shader(q, vs);
    c.attach_shader(q, fs);
    c.link_program(q);
    assert_eq!(c.get_program_iv(q, gl::LINK_STATUS), 0);
    assert!(
        c.get_program_info_log(q).contains("nowhere"),
        "{}",
        c.get_program_info_log(q)
    );
    c.use_program(q);
    assert_eq!(c.get_error(), gl::INVALID_OPERATION);
    assert_eq!(c.get_integer_v(gl::CURRENT_PROGRAM), vec![p as i32]);
    c.validate_program(p);
    assert_eq!(c.get_program_iv(p, gl::VALIDATE_STATUS), 1);
    // Deleting the program in use is deferred.
    c.delete_program(p);
    assert!(c.is_program(p));
    assert_eq!(c.get_program_iv(p, gl::DELETE_STATUS), 1);
    c.use_program(0);
    assert!(!c.is_program(p));
}
