//! Robustness sweep: every piglit `.shader_test` under a directory is linked by `vitrail_glsl`,
//! both stages are built into interpreter kernels and run once on arbitrary inputs. Reports
//! kernel-build errors and run errors grouped by message, and any panic (a bug by definition).
//! It checks no rendering results (that is the conformance runner's job).
//!
//! `cargo run -p vitrail-interp --example piglit_sweep -- ../shared/conformance/piglit`

use std::collections::BTreeMap;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};

use vitrail_interp::{InterpOptions, fragment_kernel, vertex_kernel};
use vitrail_kernel::{DEFAULT_LOOP_BUDGET, KernelEnv, LegacyState, TextureUnit};

const PASSTHROUGH: &str =
    "attribute vec4 piglit_vertex; void main() { gl_Position = piglit_vertex; }";

fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    for e in rd.flatten() {
        let p = e.path();
        if p.is_dir() {
            walk(&p, out);
        } else if p.extension().is_some_and(|x| x == "shader_test") {
            out.push(p);
        }
    }
}

fn sections(text: &str) -> (Vec<String>, Vec<String>) {
    let (mut vs, mut fs) = (Vec::new(), Vec::new());
    let mut cur: Option<(u8, String)> = None;
    let flush = |c: Option<(u8, String)>, vs: &mut Vec<String>, fs: &mut Vec<String>| {
        if let Some((k, s)) = c {
            match k {
                b'v' => vs.push(s),
                b'f' => fs.push(s),
                b'p' => vs.push(PASSTHROUGH.into()),
                _ => {}
            }
        }
    };
    for line in text.lines() {
        if line.starts_with('[') {
            flush(cur.take(), &mut vs, &mut fs);
            let name = line.trim_start_matches('[').split(']').next().unwrap_or("");
            let k = match name {
                "vertex shader" => b'v',
                "fragment shader" => b'f',
                "vertex shader passthrough" => b'p',
                _ => b'-',
            };
            cur = Some((k, String::new()));
        } else if let Some((_, s)) = cur.as_mut() {
            s.push_str(line);
            s.push('\n');
        }
    }
    flush(cur, &mut vs, &mut fs);
    (vs, fs)
}

fn main() {
    let dir = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "../shared/conformance/piglit".into());
    let mut files = Vec::new();
    walk(Path::new(&dir), &mut files);
    files.sort();
    let (mut linked, mut built, mut ran, mut link_fail) = (0, 0, 0, 0);
    let mut build_err: BTreeMap<String, Vec<String>> = BTreeMap::new();
    let mut run_err: BTreeMap<String, Vec<String>> = BTreeMap::new();
    let mut panics = Vec::new();
    let legacy = LegacyState::default();
    let units = vec![TextureUnit::default(); 4];
    for f in &files {
        let name = f.display().to_string();
        let text = std::fs::read_to_string(f).unwrap_or_default();
        let (vs, fs) = sections(&text);
        if vs.is_empty() && fs.is_empty() {
            continue;
        }
        let unit = |s: &String| vitrail_glsl::SourceUnit {
            name: name.clone(),
            text: s.clone(),
        };
        let vu: Vec<_> = vs.iter().map(unit).collect();
        let fu: Vec<_> = fs.iter().map(unit).collect();
        let Ok(prog) = vitrail_glsl::link_program(&vu, &fu, &Default::default()) else {
            link_fail += 1;
            continue;
        };
        linked += 1;
        let r = catch_unwind(AssertUnwindSafe(|| {
            let b = &prog.interface.bindings;
            let o = InterpOptions::default();
            let v = vertex_kernel(&prog.vertex.module, &prog.vertex.info, b, &o);
            let fr = fragment_kernel(&prog.fragment.module, &prog.fragment.info, b, &o);
            let (v, fr) = match (v, fr) {
                (Ok(v), Ok(fr)) => (v, fr),
                (Err(e), _) | (_, Err(e)) => return Err((true, e.message)),
            };
            let uniforms = vec![0u8; prog.interface.arena_size as usize];
            let env = KernelEnv {
                legacy: &legacy,
                uniforms: &uniforms,
                units: &units,
                loop_budget: DEFAULT_LOOP_BUDGET,
            };
            let inputs: Vec<f32> = (0..v.io().inputs.len() * 4 * v.lanes())
                .map(|i| (i % 7) as f32 * 0.25)
                .collect();
            let mut outputs = vec![0f32; v.io().outputs.len() * 4 * v.lanes()];
            v.run(&env, &inputs, &mut outputs, v.lanes())
                .map_err(|e| (false, e.to_string()))?;
            let lanes = 4 * fr.quads();
            let inputs: Vec<f32> = (0..fr.io().inputs.len() * 4 * lanes)
                .map(|i| (i % 5) as f32 * 0.3)
                .collect();
            let mut outputs = vec![0f32; fr.io().outputs.len() * 4 * lanes];
            fr.run(&env, &inputs, &mut outputs, 0xF)
                .map_err(|e| (false, e.to_string()))?;
            Ok(())
        }));
        match r {
            Ok(Ok(())) => {
                built += 1;
                ran += 1;
            }
            Ok(Err((true, m))) => build_err.entry(m).or_default().push(name),
            Ok(Err((false, m))) => {
                built += 1;
                run_err.entry(m).or_default().push(name)
            }
            Err(_) => panics.push(name),
        }
    }
    println!(
        "{} shader_test files: {link_fail} not linked by the front end, {linked} linked",
        files.len()
    );
    println!(
        "  kernels built for {built}, ran without error: {ran}, panics: {}",
        panics.len()
    );
    for (m, v) in &build_err {
        println!("  build error ({}): {m}\n      e.g. {}", v.len(), v[0]);
    }
    for (m, v) in &run_err {
        println!("  run error ({}): {m}\n      e.g. {}", v.len(), v[0]);
    }
    for p in &panics {
        println!("  PANIC: {p}");
    }
}
