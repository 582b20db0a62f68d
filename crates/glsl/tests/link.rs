//! Linking rules (GL 2.1 §2.15.3, GLSL 1.10 §4.3.6): several units per stage, varyings by
//! name, attribute bindings, matrix varyings as columns, link errors.

use vitrail_glsl::{GlslType, Options, SourceUnit, link_program};

fn u(name: &str, text: &str) -> SourceUnit {
    SourceUnit {
        name: name.into(),
        text: text.into(),
    }
}

const FS: &str = "void main() { gl_FragColor = vec4(1.0); }\n";

#[test]
fn function_declared_in_one_unit_defined_in_another() {
    let a = u(
        "a.vert",
        "vec4 place(vec4 p);\nvoid main() { gl_Position = place(gl_Vertex); }\n",
    );
    let b = u(
        "b.vert",
        "vec4 place(vec4 p) { return gl_ModelViewProjectionMatrix * p; }\n",
    );
    let p = link_program(&[a, b], &[u("f.frag", FS)], &Options::default())
        .unwrap_or_else(|d| panic!("{d}"));
    assert!(
        p.vertex
            .module
            .functions
            .iter()
            .any(|(_, f)| f.name.as_deref() == Some("place"))
    );
}

#[test]
fn missing_main_is_a_link_error() {
    let a = u("a.vert", "vec4 place(vec4 p) { return p; }\n");
    let d = link_program(&[a], &[u("f.frag", FS)], &Options::default()).expect_err("no main");
    assert!(
        d.items
            .iter()
            .any(|d| d.message.contains("vertex stage has no `main`") && d.location.is_none()),
        "{d}"
    );
}

#[test]
fn fragment_reading_an_unwritten_varying_fails() {
    let v = u("v.vert", "void main() { gl_Position = gl_Vertex; }\n");
    let f = u(
        "f.frag",
        "varying vec3 n;\nvoid main() { gl_FragColor = vec4(n, 1.0); }\n",
    );
    let d = link_program(std::slice::from_ref(&v), &[f], &Options::default())
        .expect_err("n is not written");
    let e = &d.items[0];
    assert!(e.message.contains("`n`"), "{d}");
    assert_eq!(
        e.location.as_ref().map(|l| (l.line, l.column)),
        Some((1, 14))
    );
    // Declared but unused: fine.
    let f2 = u(
        "f.frag",
        "varying vec3 n;\nvoid main() { gl_FragColor = vec4(1.0); }\n",
    );
    link_program(&[v], &[f2], &Options::default()).unwrap_or_else(|d| panic!("{d}"));
}

#[test]
fn bind_attrib_location_overrides_and_auto_locations_skip_it() {
    let v = u(
        "v.vert",
        "attribute vec4 pos;\nattribute mat3 frame;\nattribute float w;\n\
         void main() { gl_Position = vec4(frame * pos.xyz * w, 1.0); }\n",
    );
    let opts = Options {
        attrib_bindings: vec![("w".into(), 1)],
        ..Options::default()
    };
    let p = link_program(&[v], &[u("f.frag", FS)], &opts).unwrap_or_else(|d| panic!("{d}"));
    let a: Vec<(&str, u32, GlslType)> = p
        .interface
        .attributes
        .iter()
        .map(|a| (a.name.as_str(), a.location, a.ty))
        .collect();
    // Mesa's rule (generic locations from 0, largest first): frame takes three columns and
    // cannot start at 0 or 1 (w is bound to 1) → 2..=4; then pos → 0, the lowest free.
    assert_eq!(
        a,
        vec![
            ("pos", 0, GlslType::Vec4),
            (
                "frame",
                2,
                GlslType::Mat {
                    columns: 3,
                    rows: 3
                }
            ),
            ("w", 1, GlslType::Float)
        ]
    );
    // The matrix attribute arrives as three vec3 entry-point inputs at 2, 3, 4.
    let ep = &p.vertex.module.entry_points[0];
    let mut locs: Vec<u32> = ep
        .function
        .arguments
        .iter()
        .filter_map(|arg| match arg.binding {
            Some(naga::Binding::Location { location, .. }) => Some(location),
            _ => None,
        })
        .collect();
    locs.sort();
    assert_eq!(locs, vec![0, 1, 2, 3, 4]);
}

fn attribute_locations(vs: &str) -> Vec<(String, u32)> {
    let p = link_program(&[u("v.vert", vs)], &[u("f.frag", FS)], &Options::default())
        .unwrap_or_else(|d| panic!("{d}"));
    p.interface
        .attributes
        .iter()
        .map(|a| (a.name.clone(), a.location))
        .collect()
}

#[test]
fn user_attributes_skip_the_builtin_attributes_the_shader_reads() {
    // gl_Vertex (0) and gl_Color (3) are read: generic slots 0 and 3 are those arrays.
    let got = attribute_locations(
        "attribute vec4 a;\nattribute vec4 b;\nattribute vec4 c;\n\
         void main() { gl_FrontColor = gl_Color + a + b + c; gl_Position = gl_Vertex; }\n",
    );
    assert_eq!(
        got,
        vec![
            ("a".into(), 1),
            ("b".into(), 2),
            ("c".into(), 4),
            ("gl_Vertex".into(), 0),
            ("gl_Color".into(), 3)
        ]
    );
    // Without gl_Vertex the first user attribute is generic 0 (GL 2.1 §2.8 draws need it).
    let got =
        attribute_locations("attribute vec4 vertex;\nvoid main() { gl_Position = vertex; }\n");
    assert_eq!(got, vec![("vertex".into(), 0)]);
}

#[test]
fn inactive_attributes_get_no_location() {
    let got = attribute_locations(
        "attribute vec4 unused;\nattribute vec4 pos;\nvoid main() { gl_Position = pos; }\n",
    );
    assert_eq!(got, vec![("pos".into(), 0)]);
}

#[test]
fn more_than_sixteen_attribute_slots_is_a_link_error() {
    // Four mat4 take all 16 locations; one more vec4 does not fit.
    let v = u(
        "v.vert",
        "attribute mat4 m0, m1, m2, m3;\nattribute vec4 extra;\n\
         void main() { gl_Position = m0 * m1 * m2 * m3 * extra; }\n",
    );
    let d = link_program(&[v], &[u("f.frag", FS)], &Options::default())
        .expect_err("17 attribute slots");
    assert!(
        d.items
            .iter()
            .any(|e| e.message.contains("too many vertex attributes")
                && e.message.contains("`extra`")
                && e.location.as_ref().map(|l| l.line) == Some(2)),
        "{d}"
    );
    // Sixteen fit exactly.
    let v = u(
        "v.vert",
        "attribute mat4 m0, m1, m2, m3;\nvoid main() { gl_Position = m0 * m1 * m2 * m3[0]; }\n",
    );
    link_program(&[v], &[u("f.frag", FS)], &Options::default()).unwrap_or_else(|d| panic!("{d}"));
}

#[test]
fn matrix_varying_travels_as_consecutive_columns() {
    let v = u(
        "v.vert",
        "varying mat2 m;\nvarying float k;\nvoid main() { m = mat2(1.0); k = 2.0; gl_Position = gl_Vertex; }\n",
    );
    let f = u(
        "f.frag",
        "varying mat2 m;\nvarying float k;\nvoid main() { gl_FragColor = vec4(m[0], m[1] * k); }\n",
    );
    let p = link_program(&[v], &[f], &Options::default()).unwrap_or_else(|d| panic!("{d}"));
    let vs: Vec<(&str, u32)> = p
        .interface
        .varyings
        .iter()
        .map(|v| (v.name.as_str(), v.location))
        .collect();
    assert_eq!(vs, vec![("m", 16), ("k", 18)]);
    let outs: Vec<u32> = p.vertex.module.entry_points[0]
        .function
        .result
        .as_ref()
        .map(|r| match &p.vertex.module.types[r.ty].inner {
            naga::TypeInner::Struct { members, .. } => members
                .iter()
                .filter_map(|m| match m.binding {
                    Some(naga::Binding::Location { location, .. }) => Some(location),
                    _ => None,
                })
                .collect(),
            _ => vec![],
        })
        .unwrap_or_default();
    let mut outs = outs;
    outs.sort();
    assert_eq!(outs, vec![16, 17, 18]);
}

#[test]
fn vertex_shader_without_gl_position_is_allowed_only_when_lenient() {
    let v = u("v.vert", "varying float k;\nvoid main() { k = 1.0; }\n");
    let f = u(
        "f.frag",
        "varying float k;\nvoid main() { gl_FragColor = vec4(k); }\n",
    );
    link_program(
        std::slice::from_ref(&v),
        std::slice::from_ref(&f),
        &Options::default(),
    )
    .unwrap_or_else(|d| panic!("{d}"));
    // Strict mode follows Mesa: a link error (GLSL 1.10 §7.1 says gl_Position must be written).
    let strict = Options {
        strict: true,
        ..Options::default()
    };
    let d = link_program(&[v], &[f], &strict).expect_err("no gl_Position in strict mode");
    assert!(
        d.items.iter().any(|e| e.message.contains("`gl_Position`")),
        "{d}"
    );
}

#[test]
fn same_uniform_in_both_stages_shares_binding_and_offset() {
    let v = u(
        "v.vert",
        "uniform vec4 c;\nuniform float a[3];\nvoid main() { gl_Position = c * a[1]; }\n",
    );
    let f = u(
        "f.frag",
        "uniform float t;\nuniform vec4 c;\nvoid main() { gl_FragColor = c * t; }\n",
    );
    let p = link_program(&[v], &[f], &Options::default()).unwrap_or_else(|d| panic!("{d}"));
    let un: Vec<(&str, u32, u32, Option<u32>)> = p
        .interface
        .uniforms
        .iter()
        .map(|u| (u.name.as_str(), u.offset, u.stride, u.array_len))
        .collect();
    // std140 arena: c at 0 (16 bytes), a[3] at 16 with stride 16, t at 64.
    assert_eq!(
        un,
        vec![
            ("c", 0, 0, None),
            ("a", 16, 16, Some(3)),
            ("t", 64, 0, None)
        ]
    );
    assert_eq!(p.interface.arena_size, 80);
    let binding = |m: &naga::Module, n: &str| {
        m.global_variables
            .iter()
            .find(|(_, g)| g.name.as_deref() == Some(n))
            .and_then(|(_, g)| g.binding.as_ref().map(|b| b.binding))
    };
    assert_eq!(
        binding(&p.vertex.module, "c"),
        binding(&p.fragment.module, "c")
    );
}

/// The array size naga gives the private global `name`.
fn global_array_len(m: &naga::Module, name: &str) -> Option<u32> {
    let (_, g) = m
        .global_variables
        .iter()
        .find(|(_, g)| g.name.as_deref() == Some(name))?;
    match m.types[g.ty].inner {
        naga::TypeInner::Array {
            size: naga::ArraySize::Constant(n),
            ..
        } => Some(n.get()),
        _ => None,
    }
}

#[test]
fn implicitly_sized_global_array_takes_its_largest_constant_index() {
    // GLSL 1.10 §4.1.9: `a[]` indexed up to 3 is a 4-element array; the two units share it.
    let f1 = u(
        "a.frag",
        "vec2 a[];\nvoid set() { a[3].y = 1.0; a[1] = vec2(0.0); }\n",
    );
    let f2 = u(
        "b.frag",
        "vec2 a[];\nvoid set();\nvoid main() { set(); gl_FragColor = vec4(a[3], 0.0, 1.0); }\n",
    );
    let v = u("v.vert", "void main() { gl_Position = gl_Vertex; }\n");
    let p = link_program(&[v], &[f1, f2], &Options::default()).unwrap_or_else(|d| panic!("{d}"));
    assert_eq!(global_array_len(&p.fragment.module, "a"), Some(4));
}

#[test]
fn varying_declared_but_never_written_by_the_vertex_stage_fails_when_read() {
    let v = u(
        "v.vert",
        "varying vec4 foo;\nvoid main() { gl_Position = ftransform(); }\n",
    );
    let f = u(
        "f.frag",
        "varying vec4 foo;\nvoid main() { gl_FragColor = foo; }\n",
    );
    let d = link_program(&[v], &[f], &Options::default()).expect_err("foo is never written");
    assert!(
        d.items
            .iter()
            .any(|e| e.message.contains("never written") && e.message.contains("`foo`")),
        "{d}"
    );
}

#[test]
fn a_global_initialised_in_two_units_needs_the_same_constant() {
    let main = "void main() { gl_Position = gl_Vertex * g; }\n";
    let link = |a: &str, b: &str| {
        link_program(
            &[u("a.vert", a), u("b.vert", &format!("{b}{main}"))],
            &[u("f.frag", FS)],
            &Options::default(),
        )
    };
    // Different constants.
    let d = link("float g = 1.0;\n", "float g = 2.0;\n").expect_err("mismatch");
    assert!(
        d.items
            .iter()
            .any(|e| e.message.contains("different initialiser") && e.location.is_some()),
        "{d}"
    );
    // The same non-constant expression.
    let uni = "uniform float s;\n";
    let d = link(
        &format!("{uni}float g = sin(s);\n"),
        &format!("{uni}float g = sin(s);\n"),
    )
    .expect_err("not constant");
    assert!(
        d.items.iter().any(|e| e.message.contains("not a constant")),
        "{d}"
    );
    // The same constant, or a single initialiser: one variable, fine.
    link("float g = 2.0;\n", "float g = 2.0;\n").unwrap_or_else(|d| panic!("{d}"));
    link("float g;\n", "float g = 1.0;\n").unwrap_or_else(|d| panic!("{d}"));
}
