//! Scene-file errors carry the file, line and column of the offending text.

use std::path::{Path, PathBuf};

use vitrail_scene::{Scene, SceneError};

fn parse(text: &str) -> Result<Scene, SceneError> {
    Scene::from_str(Path::new("dir/s.toml"), text)
}

fn err_at(text: &str) -> (u32, u32, String) {
    let e = parse(text).expect_err("the scene should be rejected");
    let l = e
        .location
        .clone()
        .unwrap_or_else(|| panic!("no location in {e}"));
    assert_eq!(l.file, PathBuf::from("dir/s.toml"));
    (l.line, l.column, e.message)
}

#[test]
fn syntax_error_is_located() {
    let (line, col, msg) = err_at("[render]\nsize = [64, 64\nclear_color = [0, 0, 0]\n");
    // toml reports the unclosed array where it expected `,` or `]`.
    assert!(line >= 2, "line {line}: {msg}");
    assert!(col >= 1);
    let (line, col, _) = err_at("[render]\nsize = = 3\n");
    assert_eq!((line, col), (2, 8));
}

#[test]
fn unknown_key_is_located() {
    let (line, col, msg) = err_at("[render]\nsize = [8, 8]\n  clear_colour = [1, 0, 0]\n");
    assert_eq!((line, col), (3, 3), "{msg}");
    assert!(msg.contains("clear_colour"), "{msg}");
    let (line, col, msg) = err_at("[[object]]\nmesh = \"cube\"\n[object.material]\nshine = 3\n");
    assert_eq!((line, col), (4, 1), "{msg}");
    assert!(msg.contains("shine"), "{msg}");
}

#[test]
fn wrong_type_is_located() {
    let (line, col, msg) = err_at("[render]\ndepth_test = \"yes\"\n");
    assert_eq!((line, col), (2, 14), "{msg}");
    let (line, col, msg) = err_at("[camera]\neye = [0, 1]\n");
    assert_eq!((line, col), (2, 7), "{msg}");
    let (line, col, msg) = err_at("[render]\ncull = \"sideways\"\n");
    assert_eq!((line, col), (2, 8), "{msg}");
    assert!(msg.contains("sideways"), "{msg}");
}

#[test]
fn missing_files_are_located() {
    let (line, col, msg) = err_at("# shaders\n[shaders]\nvertex = \"nope.vert\"\n");
    assert_eq!((line, col), (3, 10), "{msg}");
    assert!(
        msg.contains("dir/nope.vert"),
        "paths resolve from the scene's directory: {msg}"
    );
    let (line, col, msg) =
        err_at("[[object]]\nmesh = \"square\"\n[[object.texture]]\nfile = \"missing.png\"\n");
    assert_eq!((line, col), (4, 8), "{msg}");
    let (line, col, msg) = err_at("[[object]]\nmesh   = \"models/none.obj\"\n");
    assert_eq!((line, col), (2, 10), "{msg}");
}

#[test]
fn bad_mesh_and_procedural_specs_are_located() {
    let (line, col, msg) = err_at("[[object]]\nmesh = \"teacup\"\n");
    assert_eq!((line, col), (2, 8));
    assert!(msg.contains("teacup") && msg.contains("sphere"), "{msg}");
    // The column points into the string at the faulty field.
    let (line, col, msg) =
        err_at("[[object]]\nmesh = \"square\"\n[[object.texture]]\nprocedural = \"checker:8:x\"\n");
    assert_eq!((line, col), (4, 25), "{msg}");
    assert!(msg.contains("CELL"), "{msg}");
}

#[test]
fn defaults_are_gl_defaults() {
    let s = parse("[[object]]\nmesh = \"cube8\"\n").unwrap();
    let d = &s.desc;
    assert_eq!(d.render.size, [512, 512]);
    assert_eq!(d.render.clear_color.0, [0.0, 0.0, 0.0, 0.0]);
    assert_eq!(d.light_model.ambient.0, [0.2, 0.2, 0.2, 1.0]);
    let m = vitrail_scene::model::MaterialDesc::default();
    assert_eq!(
        (m.ambient.0, m.diffuse.0, m.specular.0, m.shininess),
        (
            [0.2, 0.2, 0.2, 1.0],
            [0.8, 0.8, 0.8, 1.0],
            [0.0, 0.0, 0.0, 1.0],
            0.0
        )
    );
    assert_eq!(s.objects.len(), 1);
    assert_eq!(s.objects[0].mesh.positions.len(), 8);
}

#[test]
fn transforms_parse_in_order() {
    use vitrail_scene::model::Transform;
    let s = parse(
        "[[object]]\nmesh = \"cube\"\ntransform = [{ translate = [1, 2, 3] }, { rotate = [30, 0, 1, 0] }, { scale = [2, 2, 2] }]\n",
    )
    .unwrap();
    assert_eq!(
        s.objects[0].desc.transform,
        vec![
            Transform::Translate([1.0, 2.0, 3.0]),
            Transform::Rotate([30.0, 0.0, 1.0, 0.0]),
            Transform::Scale([2.0; 3])
        ]
    );
    let (line, _, msg) = err_at("[[object]]\nmesh = \"cube\"\ntransform = [{ spin = 3 }]\n");
    assert_eq!(line, 3, "{msg}");
}

#[test]
fn every_course_scene_loads() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shaders/course");
    let mut n = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "toml") {
            let s = Scene::from_file(&p).unwrap_or_else(|e| panic!("{e}"));
            assert!(
                s.vertex.is_some() && s.fragment.is_some() && !s.objects.is_empty(),
                "{}",
                p.display()
            );
            n += 1;
        }
    }
    assert!(n >= 7, "{n} course scenes");
}

#[test]
fn implicit_scenes_and_overrides() {
    use vitrail_scene::model::Projection;
    let f = Scene::fragment_only();
    assert_eq!(f.desc.camera.projection, Projection::Identity);
    assert!(!f.desc.render.depth_test);
    assert_eq!(f.objects[0].mesh.positions.len(), 4);
    assert!(
        f.vertex
            .as_ref()
            .unwrap()
            .text
            .contains("gl_Position = gl_Vertex")
    );

    let mut d = Scene::default_3d();
    assert_eq!(
        d.objects[0].mesh.positions.len(),
        33 * 65,
        "the default sphere"
    );
    d.set_mesh("torus").unwrap();
    assert_eq!(d.objects[0].mesh.positions.len(), 33 * 17);
    let e = d.set_mesh("teacup").unwrap_err();
    assert!(e.location.is_none() && e.message.contains("teacup"), "{e}");
    assert!(
        d.add_texture(Some("t"), Path::new("/nonexistent/x.png"))
            .is_err()
    );
    assert!(
        d.set_shader_file(Path::new("shader.glsl")).is_err(),
        "no stage from the extension"
    );
}

#[test]
fn gl_range_checks() {
    for text in [
        "[[light]]\nspot_cutoff = 120\n",
        "[[light]]\nspot_exponent = -1\n",
        "[[object]]\nmesh = \"cube\"\n[object.material]\nshininess = 200\n",
        "[render]\nsize = [0, 10]\n",
        "[camera]\nnear = 0\n",
    ] {
        let e = parse(text).expect_err(text);
        assert!(!e.message.is_empty());
    }
    assert!(parse("[[light]]\nspot_cutoff = 180\n").is_ok());
    let (line, _, msg) = err_at(
        "[[object]]\nmesh = \"cube\"\n[[object.texture]]\nprocedural = \"solid:1,2,3\"\n[[object.texture]]\nunit = 0\nprocedural = \"solid:1,2,3\"\n",
    );
    assert_eq!(line, 7, "{msg}");
}

#[test]
fn parameters_a_mesh_does_not_take_are_warned() {
    let s = parse(
        "[[object]]\nmesh = \"cube\"\nstacks = 8\n[[object]]\nmesh = \"sphere\"\nstacks = 8\n",
    )
    .unwrap();
    assert_eq!(s.warnings.len(), 1, "{:?}", s.warnings);
    assert!(
        s.warnings[0].starts_with("dir/s.toml:2:8: warning:") && s.warnings[0].contains("stacks"),
        "{}",
        s.warnings[0]
    );
}

#[test]
fn bad_primitive_blend_env_values_are_located() {
    let (line, col, msg) = err_at("[[object]]\nmesh = \"square\"\nprimitive = \"quadz\"\n");
    assert_eq!((line, col), (3, 13), "{msg}");
    assert!(
        msg.contains("quad_strip"),
        "the message lists the modes: {msg}"
    );
    let (line, _, msg) =
        err_at("[render]\nblend = { src = \"src_alpha\", dst = \"one_minus_alpha\" }\n");
    assert_eq!(line, 2, "{msg}");
    assert!(msg.contains("one_minus_alpha"), "{msg}");
    let (line, _, msg) = err_at("[render]\nblend = { src = \"one\", eq = \"add\" }\n");
    assert_eq!(line, 2, "{msg}");
    assert!(msg.contains("eq"), "{msg}");
    let (line, _, msg) = err_at(
        "[[object]]\nmesh = \"square\"\n[[object.texture]]\nprocedural = \"solid:1,1,1\"\nenv = \"mix\"\n",
    );
    assert_eq!(line, 5, "{msg}");
    assert!(msg.contains("mix"), "{msg}");
    let (line, _, msg) = err_at("[render]\nshade_model = \"gouraud\"\n");
    assert_eq!(line, 2, "{msg}");
    let (line, _, msg) = err_at("[render]\ndepth_func = \"le\"\n");
    assert_eq!(line, 2, "{msg}");
    // GL 2.1 §3.3: a size ≤ 0 is INVALID_VALUE; said at the object's mesh.
    let (line, _, msg) = err_at("[[object]]\nmesh = \"square\"\npoint_size = 0\n");
    assert_eq!(line, 2, "{msg}");
    assert!(msg.contains("point_size = 0"), "{msg}");
    let (_, _, msg) = err_at("[[object]]\nmesh = \"square\"\nline_width = -2\n");
    assert!(msg.contains("line_width = -2"), "{msg}");
}
