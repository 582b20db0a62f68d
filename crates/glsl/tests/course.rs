//! The course shaders (`shaders/course/`) compile, link, and produce the interface tables the
//! GL state machine and executors rely on.

use std::path::PathBuf;

use vitrail_glsl::{
    BindingTarget, GlslType, Options, Program, SamplerKind, SourceUnit, Stage, compile_unit,
    link_program,
};

fn course_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shaders/course")
}

fn unit(name: &str) -> SourceUnit {
    let p = course_dir().join(name);
    SourceUnit {
        name: name.into(),
        text: std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display())),
    }
}

pub const PAIRS: &[&str] = &[
    "essai",
    "interpolation",
    "diffus",
    "phong",
    "dilatation",
    "texture",
    "jourNuit",
];

fn link(name: &str) -> Program {
    let (v, f) = (unit(&format!("{name}.vert")), unit(&format!("{name}.frag")));
    match link_program(
        std::slice::from_ref(&v),
        std::slice::from_ref(&f),
        &Options::default(),
    ) {
        Ok(p) => p,
        Err(d) => panic!("{name} failed to link:\n{d}"),
    }
}

#[test]
fn every_course_shader_compiles_alone() {
    for name in PAIRS {
        for (ext, stage) in [("vert", Stage::Vertex), ("frag", Stage::Fragment)] {
            let u = unit(&format!("{name}.{ext}"));
            if let Err(d) = compile_unit(stage, &u, &Options::default()) {
                panic!("{name}.{ext}:\n{d}");
            }
        }
    }
}

#[test]
fn every_course_pair_links() {
    for name in PAIRS {
        let p = link(name);
        assert_eq!(p.vertex.module.entry_points.len(), 1, "{name}");
        assert_eq!(p.fragment.module.entry_points.len(), 1, "{name}");
    }
}

#[test]
fn day_night_warns_about_implicit_int_to_float_once() {
    let u = unit("jourNuit.frag");
    let w = compile_unit(Stage::Fragment, &u, &Options::default()).expect("compiles");
    assert_eq!(w.len(), 1, "{w:?}");
    let l = w[0].location.as_ref().expect("located");
    // `gl_FragColor = couleurJour*(1-eclaire)+…` — the `1` is on line 22, column 33.
    assert_eq!((l.line, l.column), (22, 33), "{w:?}");
    let strict = Options {
        strict: true,
        ..Options::default()
    };
    let e = compile_unit(Stage::Fragment, &u, &strict).expect_err("strict rejects it");
    assert_eq!(
        e.items[0].location.as_ref().map(|l| (l.line, l.column)),
        Some((22, 33))
    );
}

#[test]
fn day_night_samplers_and_varyings() {
    let p = link("jourNuit");
    let t = &p.interface;
    // Varyings in vertex declaration order from 16.
    let v: Vec<(&str, u32, GlslType)> = t
        .varyings
        .iter()
        .filter(|v| !v.builtin)
        .map(|v| (v.name.as_str(), v.location, v.ty))
        .collect();
    assert_eq!(
        v,
        vec![
            ("texCoord", 16, GlslType::Vec2),
            ("normal", 17, GlslType::Vec3),
            ("L", 18, GlslType::Vec3)
        ]
    );
    // Two samplers: bindings 1/2 and 3/4, unit words at arena offsets 0 and 16.
    let names: Vec<(&str, u32)> = t
        .uniforms
        .iter()
        .map(|u| (u.name.as_str(), u.offset))
        .collect();
    assert_eq!(names, vec![("texJour", 0), ("texNuit", 16)]);
    assert_eq!(
        t.bindings.get(0),
        Some(BindingTarget::Legacy),
        "vertex shader reads gl_LightSource"
    );
    assert_eq!(
        t.bindings.get(1),
        Some(BindingTarget::Texture {
            unit_offset: 0,
            kind: SamplerKind::D2
        })
    );
    assert_eq!(t.bindings.get(2), Some(BindingTarget::Sampler));
    assert_eq!(
        t.bindings.get(3),
        Some(BindingTarget::Texture {
            unit_offset: 16,
            kind: SamplerKind::D2
        })
    );
    assert_eq!(t.bindings.get(4), Some(BindingTarget::Sampler));
    assert_eq!(t.arena_size, 32);
    let attrs: Vec<(&str, u32)> = t
        .attributes
        .iter()
        .map(|a| (a.name.as_str(), a.location))
        .collect();
    assert_eq!(
        attrs,
        vec![("gl_Vertex", 0), ("gl_Normal", 2), ("gl_MultiTexCoord0", 8)]
    );
}

#[test]
fn dilatation_uniform_facteur() {
    let p = link("dilatation");
    let t = &p.interface;
    assert_eq!(t.uniforms.len(), 1);
    let u = &t.uniforms[0];
    assert_eq!(
        (u.name.as_str(), u.ty, u.offset, u.array_len, u.active),
        ("facteur", GlslType::Float, 0, None, true)
    );
    assert_eq!(t.bindings.get(1), Some(BindingTarget::Arena { offset: 0 }));
    assert_eq!(t.arena_size, 16);
    // The fragment stage declares N, L, V but does not read them: still matched by name.
    let nlv: Vec<(&str, u32, bool, bool)> = t
        .varyings
        .iter()
        .filter(|v| !v.builtin)
        .map(|v| {
            (
                v.name.as_str(),
                v.location,
                v.written_by_vertex,
                v.read_by_fragment,
            )
        })
        .collect();
    assert_eq!(
        nlv,
        vec![
            ("couleurDiffus", 16, true, true),
            ("N", 17, true, false),
            ("L", 18, true, false),
            ("V", 19, true, false)
        ]
    );
}

#[test]
fn interpolation_builtins() {
    let p = link("interpolation");
    let t = &p.interface;
    assert_eq!(
        t.vertex_builtins,
        vec![
            "gl_Color",
            "gl_ModelViewMatrix",
            "gl_Position",
            "gl_ProjectionMatrix",
            "gl_Vertex"
        ]
    );
    assert_eq!(t.fragment_builtins, vec!["gl_FragColor"]);
    assert!(t.uniforms.is_empty());
    let attrs: Vec<(&str, u32, bool)> = t
        .attributes
        .iter()
        .map(|a| (a.name.as_str(), a.location, a.builtin))
        .collect();
    assert_eq!(attrs, vec![("gl_Vertex", 0, true), ("gl_Color", 3, true)]);
}

#[test]
fn uniform_initialisers_become_default_values() {
    let v = SourceUnit {
        name: "init.vert".into(),
        text: "#version 120\nuniform float k = 0.5;\nuniform vec3 c = vec3(1.0, 2.0, 3.0);\nuniform bool on = true;\n\
               uniform mat2 m = mat2(1.0, 2.0, 3.0, 4.0);\nvoid main() { gl_Position = vec4(c * k, on ? m[1][0] : 0.0); }\n"
            .into(),
    };
    let f = SourceUnit {
        name: "init.frag".into(),
        text: "void main() { gl_FragColor = vec4(1.0); }\n".into(),
    };
    let p = link_program(&[v], &[f], &Options::default()).unwrap_or_else(|d| panic!("{d}"));
    let get = |n: &str| {
        p.interface
            .uniforms
            .iter()
            .find(|u| u.name == n)
            .and_then(|u| u.default_value.clone())
    };
    let f32s = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<u32>>();
    assert_eq!(get("k"), Some(f32s(&[0.5])));
    assert_eq!(get("c"), Some(f32s(&[1.0, 2.0, 3.0])));
    assert_eq!(get("on"), Some(vec![1]));
    // mat2: two columns, each padded to a vec4 in the arena.
    assert_eq!(
        get("m"),
        Some(f32s(&[1.0, 2.0, 0.0, 0.0, 3.0, 4.0, 0.0, 0.0]))
    );
}
