//! piglit's GLSL 1.10 compiler tests (`expect_result: pass` must compile in lenient mode,
//! ≥ 95 %) and every shader in piglit's `.shader_test` files: no input may panic.
//! The tests live outside the repository (`../shared/conformance/piglit`); when the directory is
//! absent the tests print a message and pass.

use std::path::{Path, PathBuf};

use vitrail_glsl::{Options, SourceUnit, Stage, compile_unit, link_program};

fn piglit_dir() -> Option<PathBuf> {
    let d = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/conformance/piglit");
    if d.is_dir() { Some(d) } else { None }
}

fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<PathBuf> = rd.filter_map(|e| e.ok().map(|e| e.path())).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            walk(&p, out);
        } else {
            out.push(p);
        }
    }
}

/// `expect_result` of a compiler test's `[config]` block.
fn expect_pass(text: &str) -> Option<bool> {
    let start = text.find("[config]")?;
    let end = text[start..]
        .find("[end config]")
        .map_or(text.len(), |e| start + e);
    let block = &text[start..end];
    let line = block.lines().find(|l| l.contains("expect_result:"))?;
    let v = line.split("expect_result:").nth(1)?.trim();
    Some(v.starts_with("pass"))
}

#[derive(Default)]
struct Tally {
    pass_total: usize,
    pass_ok: usize,
    fail_total: usize,
    fail_rejected: usize,
    failures: Vec<(PathBuf, String)>,
}

fn compiler_tests(opts: &Options) -> Option<Tally> {
    let dir = piglit_dir()?;
    let mut files = Vec::new();
    walk(&dir, &mut files);
    let mut t = Tally::default();
    for f in files {
        let stage = match f.extension().and_then(|e| e.to_str()) {
            Some("vert") => Stage::Vertex,
            Some("frag") => Stage::Fragment,
            _ => continue,
        };
        let Ok(text) = std::fs::read_to_string(&f) else {
            continue;
        };
        let Some(pass) = expect_pass(&text) else {
            continue;
        };
        let name = f.strip_prefix(&dir).unwrap_or(&f).display().to_string();
        let r = compile_unit(stage, &SourceUnit { name, text }, opts);
        if pass {
            t.pass_total += 1;
            match r {
                Ok(_) => t.pass_ok += 1,
                Err(d) => t.failures.push((f.clone(), d.to_string())),
            }
        } else {
            t.fail_total += 1;
            if r.is_err() {
                t.fail_rejected += 1;
            } else if std::env::var_os("VITRAIL_PIGLIT_VERBOSE").is_some() {
                println!("ACCEPTED (expect fail) {}", f.display());
            }
        }
    }
    Some(t)
}

#[test]
fn compiler_tests_expected_to_pass_compile_in_lenient_mode() {
    let Some(t) = compiler_tests(&Options::default()) else {
        println!("piglit not found next to the workspace: skipped");
        return;
    };
    for (f, d) in &t.failures {
        println!("FAIL {}\n{d}", f.display());
    }
    let rate = t.pass_ok as f64 / t.pass_total.max(1) as f64;
    println!(
        "piglit compiler tests (lenient): expect pass {}/{} compile ({:.1} %); expect fail {}/{} rejected",
        t.pass_ok,
        t.pass_total,
        rate * 100.0,
        t.fail_rejected,
        t.fail_total
    );
    assert!(t.pass_total > 0);
    assert!(rate >= 0.95, "pass rate {:.1} % below 95 %", rate * 100.0);
}

#[test]
fn compiler_tests_strict_mode_figures() {
    let Some(t) = compiler_tests(&Options {
        strict: true,
        ..Options::default()
    }) else {
        println!("piglit not found next to the workspace: skipped");
        return;
    };
    println!(
        "piglit compiler tests (strict): expect pass {}/{} compile; expect fail {}/{} rejected",
        t.pass_ok, t.pass_total, t.fail_rejected, t.fail_total
    );
    assert!(t.fail_rejected > 0);
}

/// The `[vertex shader]` / `[fragment shader]` sections of a `.shader_test`.
fn sections(text: &str) -> (Vec<String>, Vec<String>) {
    let (mut vs, mut fs) = (Vec::new(), Vec::new());
    let mut cur: Option<(bool, String)> = None;
    let flush = |cur: &mut Option<(bool, String)>, vs: &mut Vec<String>, fs: &mut Vec<String>| {
        if let Some((is_vs, s)) = cur.take() {
            if is_vs { vs.push(s) } else { fs.push(s) }
        }
    };
    for line in text.split_inclusive('\n') {
        if line.starts_with('[') {
            flush(&mut cur, &mut vs, &mut fs);
            let name = line.trim_end();
            if name == "[vertex shader passthrough]" {
                vs.push(
                    "attribute vec4 piglit_vertex; void main() { gl_Position = piglit_vertex; }\n"
                        .into(),
                );
            } else if name == "[vertex shader]" {
                cur = Some((true, String::new()));
            } else if name == "[fragment shader]" {
                cur = Some((false, String::new()));
            }
            continue;
        }
        if let Some((_, s)) = &mut cur {
            s.push_str(line);
        }
    }
    flush(&mut cur, &mut vs, &mut fs);
    (vs, fs)
}

#[test]
fn shader_test_programs_never_panic() {
    let Some(dir) = piglit_dir() else {
        println!("piglit not found next to the workspace: skipped");
        return;
    };
    let mut files = Vec::new();
    walk(&dir, &mut files);
    let (mut total, mut linked) = (0, 0);
    let mut failures = Vec::new();
    for f in files
        .iter()
        .filter(|f| f.extension().is_some_and(|e| e == "shader_test"))
    {
        let Ok(text) = std::fs::read_to_string(f) else {
            continue;
        };
        let (vs, fs) = sections(&text);
        if vs.is_empty() || fs.is_empty() {
            continue;
        }
        let name = f.strip_prefix(&dir).unwrap_or(f).display().to_string();
        let unit = |k: usize, s: &String, st: &str| SourceUnit {
            name: format!("{name}[{st}{k}]"),
            text: s.clone(),
        };
        let vs: Vec<SourceUnit> = vs
            .iter()
            .enumerate()
            .map(|(k, s)| unit(k, s, "vs"))
            .collect();
        let fs: Vec<SourceUnit> = fs
            .iter()
            .enumerate()
            .map(|(k, s)| unit(k, s, "fs"))
            .collect();
        let opts = Options {
            attrib_bindings: vec![("piglit_vertex".into(), 0)],
            ..Options::default()
        };
        total += 1;
        match link_program(&vs, &fs, &opts) {
            Ok(_) => linked += 1,
            Err(d) => failures.push((name, d.to_string())),
        }
    }
    for (n, d) in &failures {
        println!("LINK FAIL {n}\n{d}");
    }
    println!("piglit shader_test programs: {linked}/{total} compile and link (lenient)");
    assert!(total > 0);
}
