//! The runner on hand-written files (`tests/in/`): statuses and messages written out by hand
//! from FORMAT.md's semantics, so the runner is checked, not re-described.

use std::path::Path;

use vitrail_conform::{RunOptions, Status};

fn run(name: &str) -> (Status, String) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/in");
    let r = vitrail_conform::run_test(&root, name, &RunOptions::default());
    (r.status, r.message)
}

#[test]
fn green_passes() {
    assert_eq!(run("green.shader_test"), (Status::Pass, String::new()));
}

#[test]
fn wrong_probe_fails_with_location_and_colours() {
    let (s, m) = run("wrong-probe.shader_test");
    assert_eq!(s, Status::Fail);
    assert!(
        m.starts_with("line 9: probe at (5,5): expected (1, 0, 0), observed (0, 1, 0)"),
        "{m}"
    );
    // The second probe passes: only one failure is counted.
    assert!(!m.contains("more failures"), "{m}");
}

#[test]
fn link_error_command() {
    assert_eq!(run("link-error.shader_test").0, Status::Pass);
    let (s, m) = run("link-success-but-fails.shader_test");
    assert_eq!(s, Status::Fail);
    assert!(
        m.starts_with("line 13: `link success` but linking failed"),
        "{m}"
    );
}

#[test]
fn missing_uniform_fails() {
    let (s, m) = run("missing-uniform.shader_test");
    assert_eq!(s, Status::Fail);
    assert_eq!(m, "line 10: uniform `nope` not found in the program");
}

#[test]
fn unmet_requirement_skips() {
    assert_eq!(
        run("needs-glsl-130.shader_test"),
        (Status::Skip, "requires GLSL 1.30".to_string())
    );
}

#[test]
fn compile_error_fails_naming_the_section() {
    let (s, m) = run("compile-error.shader_test");
    assert_eq!(s, Status::Fail);
    assert!(
        m.starts_with("fragment shader at line 4 failed to compile"),
        "{m}"
    );
}

#[test]
fn draw_rect_ortho_covers_exact_pixels() {
    assert_eq!(run("cells.shader_test"), (Status::Pass, String::new()));
}

#[test]
fn rgbw_texture_quadrants() {
    assert_eq!(run("rgbw.shader_test"), (Status::Pass, String::new()));
}

#[test]
fn compiler_tests() {
    assert_eq!(run("pass.vert").0, Status::Pass);
    let (s, m) = run("fail.frag");
    assert_eq!(s, Status::Pass);
    assert!(
        m.starts_with("compile failed as expected: fail.frag:8:"),
        "{m}"
    );
    let (s, m) = run("wrongly-expected-pass.frag");
    assert_eq!(s, Status::Fail);
    assert!(
        m.starts_with("compile failed but expect_result is pass"),
        "{m}"
    );
}

#[test]
fn shadow_texture_compare_and_depth_mode() {
    assert_eq!(run("shadow.shader_test"), (Status::Pass, String::new()));
}

#[test]
fn checkerboard_blocks_and_border() {
    assert_eq!(
        run("checkerboard-border.shader_test"),
        (Status::Pass, String::new())
    );
}

#[test]
fn missing_fragment_stage_is_fixed_function() {
    assert_eq!(
        run("fixed-function-fs.shader_test"),
        (Status::Pass, String::new())
    );
}

#[test]
fn limits_and_missing_glsl_requirement() {
    let (s, m) = run("needs-many-varyings.shader_test");
    assert_eq!(s, Status::Skip);
    assert_eq!(
        m,
        "line 3: requires GL_MAX_VARYING_COMPONENTS >= 1000, have 128"
    );
    // FORMAT.md §1.2: GLSL shaders without a `GLSL >=` line fail.
    assert_eq!(run("no-glsl-line.shader_test").0, Status::Fail);
}
