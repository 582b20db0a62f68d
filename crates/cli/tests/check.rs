//! `vitrail check` on the course shaders (exit 0, each pair links) and on broken shaders
//! (exit 1, located diagnostics), plus usage errors (exit 2).

use std::path::PathBuf;
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn vitrail(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_vitrail"))
        .current_dir(root())
        .args(args)
        .output()
        .expect("runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

const PAIRS: &[&str] = &[
    "essai",
    "interpolation",
    "diffus",
    "phong",
    "dilatation",
    "texture",
    "jourNuit",
];

#[test]
fn course_pairs_check_and_link() {
    for p in PAIRS {
        let (v, f) = (
            format!("shaders/course/{p}.vert"),
            format!("shaders/course/{p}.frag"),
        );
        let (code, _, err) = vitrail(&["check", &v, &f]);
        assert_eq!(code, 0, "{p}: {err}");
    }
}

#[test]
fn day_night_warning_in_gnu_format() {
    let (code, _, err) = vitrail(&[
        "check",
        "--error-format",
        "gnu",
        "shaders/course/jourNuit.vert",
        "shaders/course/jourNuit.frag",
    ]);
    assert_eq!(code, 0);
    assert!(
        err.contains("shaders/course/jourNuit.frag:22:33: warning:"),
        "{err}"
    );
    let (code, _, err) = vitrail(&[
        "check",
        "--strict",
        "--error-format",
        "gnu",
        "shaders/course/jourNuit.frag",
    ]);
    assert_eq!(code, 1, "strict mode rejects the implicit conversion");
    assert!(err.contains("jourNuit.frag:22:33: error:"), "{err}");
}

#[test]
fn broken_shader_exit_1_with_location() {
    let (code, out, _) = vitrail(&[
        "check",
        "--error-format",
        "json",
        "crates/glsl/tests/broken/unknown_identifier.frag",
    ]);
    assert_eq!(code, 1);
    assert!(out.contains("\"line\":6,\"column\":26"), "{out}");
    let (code, _, err) = vitrail(&[
        "check",
        "crates/glsl/tests/broken/varying_type.vert",
        "crates/glsl/tests/broken/varying_type.frag",
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("varying_type.frag:3:14"), "{err}");
}

#[test]
fn usage_and_io_errors_exit_2() {
    assert_eq!(vitrail(&["check", "does/not/exist.frag"]).0, 2);
    assert_eq!(vitrail(&["check", "README.md"]).0, 2);
    assert_eq!(
        vitrail(&[
            "check",
            "--error-format",
            "xml",
            "shaders/course/essai.frag"
        ])
        .0,
        2
    );
}

#[test]
fn dump_lowered_and_info() {
    let (code, out, _) = vitrail(&["check", "--dump", "lowered", "shaders/course/texture.frag"]);
    assert_eq!(code, 0);
    assert!(out.contains("uniform texture2D uneTexture__t"), "{out}");
    let (code, out, _) = vitrail(&[
        "info",
        "shaders/course/dilatation.vert",
        "shaders/course/dilatation.frag",
    ]);
    assert_eq!(code, 0);
    assert!(out.contains("offset    0  float      facteur"), "{out}");
    assert!(out.contains("location 16  vec4   couleurDiffus"), "{out}");
}

#[test]
fn dump_clif_shows_the_jit_kernels() {
    let (code, out, err) = vitrail(&[
        "check",
        "--dump",
        "clif",
        "shaders/course/phong.vert",
        "shaders/course/phong.frag",
    ]);
    assert_eq!(code, 0, "{err}");
    // One Cranelift function per stage, working on 4-lane vectors (one lane per pixel of a quad).
    assert!(out.contains("---- vertex stage (Clif) ----"), "{out}");
    assert!(out.contains("---- fragment stage (Clif) ----"), "{out}");
    assert_eq!(
        out.matches("\nfunction ").count() + usize::from(out.starts_with("function ")),
        2
    );
    assert!(out.contains("f32x4"), "{out}");
    // A single stage has no bindings to compile against: said, not guessed.
    let (code, out, _) = vitrail(&["check", "--dump", "clif", "shaders/course/phong.frag"]);
    assert_eq!(code, 0);
    assert!(
        out.contains("needs a vertex and a fragment shader"),
        "{out}"
    );
}

#[test]
fn dump_asm_lists_the_machine_code() {
    let (code, out, err) = vitrail(&[
        "check",
        "--dump",
        "asm",
        "shaders/course/phong.vert",
        "shaders/course/phong.frag",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("---- fragment stage (Asm) ----"), "{out}");
    // A listing per stage, with the kernel's return among the machine instructions.
    assert_eq!(out.matches("; ---- kernel ----").count(), 2, "{out}");
    assert!(out.contains("ret"), "{out}");
    if cfg!(target_arch = "x86_64") {
        assert!(out.contains("mulps"), "{out}");
    }
}

#[test]
fn closed_stdout_stops_quietly() {
    // `vitrail check --dump clif … | head -1`: the reader goes away after one line.
    use std::io::{BufRead, BufReader};
    use std::process::Stdio;
    let mut child = Command::new(env!("CARGO_BIN_EXE_vitrail"))
        .current_dir(root())
        .args([
            "check",
            "--dump",
            "clif",
            "shaders/course/phong.vert",
            "shaders/course/phong.frag",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut first)
        .unwrap();
    assert!(!first.is_empty());
    // The pipe's read end is dropped here; the dump is far longer than the pipe buffer.
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(out.status.code(), Some(141), "{stderr}");
}
