//! Broken shaders (`tests/broken/`): each error is reported at the user's line:column, with
//! the user's names, and the rendered forms are snapshot-tested (`INSTA_UPDATE=always` to bless).

use std::path::PathBuf;

use vitrail_glsl::{
    Diagnostic, ErrorFormat, Options, Severity, SourceUnit, Stage, compile_unit, link_program,
    render_diagnostics,
};

fn unit(name: &str) -> SourceUnit {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/broken")
        .join(name);
    SourceUnit {
        name: name.into(),
        text: std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display())),
    }
}

fn errors(d: &[Diagnostic]) -> Vec<&Diagnostic> {
    d.iter().filter(|d| d.severity == Severity::Error).collect()
}

fn at(d: &Diagnostic) -> Option<(&str, u32, u32)> {
    d.location
        .as_ref()
        .map(|l| (l.unit.as_str(), l.line, l.column))
}

fn compile_err(name: &str) -> (Vec<Diagnostic>, SourceUnit) {
    let u = unit(name);
    let stage = if name.ends_with(".vert") {
        Stage::Vertex
    } else {
        Stage::Fragment
    };
    match compile_unit(stage, &u, &Options::default()) {
        Ok(w) => panic!("{name} compiled (warnings {w:?})"),
        Err(d) => (d.items, u),
    }
}

fn link_err(base: &str) -> (Vec<Diagnostic>, Vec<SourceUnit>) {
    let (v, f) = (unit(&format!("{base}.vert")), unit(&format!("{base}.frag")));
    match link_program(
        std::slice::from_ref(&v),
        std::slice::from_ref(&f),
        &Options::default(),
    ) {
        Ok(_) => panic!("{base} linked"),
        Err(d) => (d.items, vec![v, f]),
    }
}

fn rendered(d: &[Diagnostic], src: &[SourceUnit]) -> String {
    format!(
        "{}\n---- gnu ----\n{}---- json ----\n{}",
        render_diagnostics(d, src, ErrorFormat::Human),
        render_diagnostics(d, src, ErrorFormat::Gnu),
        render_diagnostics(d, src, ErrorFormat::Json)
    )
}

#[test]
fn unknown_identifier() {
    let (d, u) = compile_err("unknown_identifier.frag");
    let e = errors(&d);
    assert_eq!(e.len(), 1, "{d:?}");
    assert_eq!(at(e[0]), Some(("unknown_identifier.frag", 6, 26)));
    assert!(e[0].message.contains("intensite"), "{}", e[0].message);
    insta::assert_snapshot!(rendered(&d, &[u]));
}

#[test]
fn type_mismatch() {
    let (d, u) = compile_err("type_mismatch.vert");
    let e = errors(&d);
    assert_eq!(at(e[0]), Some(("type_mismatch.vert", 4, 19)));
    assert!(e[0].message.contains("type mismatch"), "{}", e[0].message);
    insta::assert_snapshot!(rendered(&d, &[u]));
}

#[test]
fn missing_semicolon() {
    let (d, u) = compile_err("missing_semicolon.frag");
    let e = errors(&d);
    // Reported at the first token that cannot continue the declaration (next line).
    assert_eq!(at(e[0]), Some(("missing_semicolon.frag", 5, 5)));
    assert!(e[0].message.contains("Semicolon"), "{}", e[0].message);
    insta::assert_snapshot!(rendered(&d, &[u]));
}

#[test]
fn wrong_varying_type_across_stages() {
    let (d, src) = link_err("varying_type");
    let e = errors(&d);
    assert_eq!(e.len(), 1, "{d:?}");
    assert_eq!(at(e[0]), Some(("varying_type.frag", 3, 14)));
    assert!(
        e[0].message.contains("`couleur`") && e[0].message.contains("vec3"),
        "{}",
        e[0].message
    );
    assert!(
        e[0].notes[0].contains("varying_type.vert:3:14"),
        "{:?}",
        e[0].notes
    );
    insta::assert_snapshot!(rendered(&d, &src));
}

#[test]
fn undefined_function_at_link() {
    // Each unit compiles on its own: the prototype is enough for glCompileShader.
    let v = unit("undefined_function.vert");
    compile_unit(Stage::Vertex, &v, &Options::default()).expect("compiles alone");
    let (d, src) = link_err("undefined_function");
    let e = errors(&d);
    assert_eq!(e.len(), 1, "{d:?}");
    assert_eq!(at(e[0]), Some(("undefined_function.vert", 8, 13)));
    assert!(e[0].message.contains("eclairer"), "{}", e[0].message);
    insta::assert_snapshot!(rendered(&d, &src));
}

#[test]
fn recursion_is_refused_with_a_location() {
    let (d, u) = compile_err("recursion.frag");
    let e = errors(&d);
    assert_eq!(at(e[0]), Some(("recursion.frag", 3, 7)));
    assert!(e[0].message.contains("recursi"), "{}", e[0].message);
    insta::assert_snapshot!(rendered(&d, &[u]));
}

#[test]
fn messages_never_show_lowered_names() {
    let bad = SourceUnit {
        name: "s.frag".into(),
        text: "uniform sampler2D tex;\nuniform bool b;\nvoid main() { gl_FragColor = texture2D(tex, 1.0) + vec4(b); }\n".into(),
    };
    let d =
        compile_unit(Stage::Fragment, &bad, &Options::default()).expect_err("bad coordinate type");
    for x in &d.items {
        for bad in ["__t", "__s", "__b", "__glx", "_r_"] {
            assert!(!x.message.contains(bad), "{}", x.message);
        }
    }
    assert_eq!(at(&d.items[0]).map(|l| l.1), Some(3));
}

#[test]
fn all_errors_of_a_unit_are_reported() {
    let bad = SourceUnit {
        name: "two.frag".into(),
        text: "#version 330\nvoid main() { gl_FragColor = vec4(0.5f); }\nfloat switch;\n".into(),
    };
    let d = compile_unit(Stage::Fragment, &bad, &Options::default()).expect_err("three problems");
    let lines: Vec<(Severity, u32)> = d
        .items
        .iter()
        .map(|d| (d.severity, at(d).map_or(0, |l| l.1)))
        .collect();
    assert!(lines.contains(&(Severity::Error, 1)), "{lines:?}");
    assert!(lines.contains(&(Severity::Error, 3)), "{lines:?}");
    assert!(lines.contains(&(Severity::Warning, 2)), "{lines:?}");
}
