//! Every piglit GLSL 1.10 `.shader_test` program the front end links: the JIT must compile what
//! the interpreter compiles (or name the unsupported construct), and on random varyings and
//! uniforms both executors must agree, under 1, 2 and 4 quads per call.
//! The tests live outside the repository (`../shared/conformance/piglit`); when the directory is
//! absent the test prints a message and passes.

mod common;

use std::path::{Path, PathBuf};
use std::sync::Arc;

use common::Rng;
use vitrail_glsl::{GlslType, Options, SourceUnit, link_program};
use vitrail_interp::InterpOptions;
use vitrail_jit::{JitError, JitOptions};
use vitrail_kernel::{FragmentKernel, KernelEnv, LegacyState, VertexKernel, soa_index};

fn piglit_dir() -> Option<PathBuf> {
    let d = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/conformance/piglit");
    d.is_dir().then_some(d)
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

/// The `[vertex shader]` / `[fragment shader]` sections of a `.shader_test` (FORMAT.md §1.1).
fn sections(text: &str) -> (Vec<String>, Vec<String>) {
    let (mut vs, mut fs) = (Vec::new(), Vec::new());
    let mut cur: Option<(bool, String)> = None;
    let mut flush = |cur: &mut Option<(bool, String)>| {
        if let Some((is_vs, s)) = cur.take() {
            if is_vs { vs.push(s) } else { fs.push(s) }
        }
    };
    for line in text.split_inclusive('\n') {
        if line.starts_with('[') {
            flush(&mut cur);
            match line.trim_end() {
                "[vertex shader passthrough]" => {
                    cur = Some((true, "attribute vec4 piglit_vertex; void main() { gl_Position = piglit_vertex; }\n".into()));
                    flush(&mut cur);
                }
                "[vertex shader]" => cur = Some((true, String::new())),
                "[fragment shader]" => cur = Some((false, String::new())),
                _ => {}
            }
            continue;
        }
        if let Some((_, s)) = &mut cur {
            s.push_str(line);
        }
    }
    flush(&mut cur);
    (vs, fs)
}

fn agree(j: f32, r: f32) -> bool {
    (j.is_nan() && r.is_nan()) || j == r || (j - r).abs() <= 1e-3 * r.abs().max(1.0)
}

#[derive(Default)]
struct Tally {
    linked: usize,
    interp_ok: usize,
    jit_ok: usize,
    compared: usize,
    unsupported: Vec<String>,
    mismatches: Vec<String>,
}

fn fill_uniforms(prog: &vitrail_glsl::Program, rng: &mut Rng) -> Vec<u8> {
    let itf = &prog.interface;
    let mut bytes = vec![0u8; (itf.arena_size as usize).max(16)];
    for u in &itf.uniforms {
        let comps = u.ty.components() as usize;
        let count = u.array_len.unwrap_or(1) as usize;
        let is_mat = matches!(u.ty, GlslType::Mat { .. });
        for e in 0..count {
            for c in 0..comps {
                // std140: matrix columns are 16 bytes apart (ARENA_LAYOUT).
                let off = match u.ty {
                    GlslType::Mat { rows, .. } if is_mat => {
                        (c / rows as usize) * 16 + (c % rows as usize) * 4
                    }
                    _ => c * 4,
                };
                let o = u.offset as usize + e * u.stride as usize + off;
                if o + 4 > bytes.len() {
                    continue;
                }
                let v: [u8; 4] = match u.ty {
                    GlslType::Int | GlslType::IVec2 | GlslType::IVec3 | GlslType::IVec4 => {
                        ((rng.next_f32(0.0, 4.0)) as i32).to_le_bytes()
                    }
                    GlslType::Bool | GlslType::BVec2 | GlslType::BVec3 | GlslType::BVec4 => {
                        ((rng.next_f32(0.0, 2.0)) as i32).to_le_bytes()
                    }
                    GlslType::Sampler(_) => 0i32.to_le_bytes(),
                    _ => rng.next_f32(-2.0, 2.0).to_le_bytes(),
                };
                bytes[o..o + 4].copy_from_slice(&v);
            }
        }
    }
    bytes
}

fn compare_outputs(
    what: &str,
    io: &vitrail_kernel::StageIo,
    oj: &[f32],
    or: &[f32],
    lanes: usize,
    alive: u32,
) -> Option<String> {
    for (s, slot) in io.outputs.iter().enumerate() {
        for c in 0..slot.components as usize {
            for l in (0..lanes).filter(|l| alive & (1 << l) != 0) {
                let i = soa_index(s, c, l, lanes);
                if !agree(oj[i], or[i]) {
                    return Some(format!(
                        "{what}: {:?}.{c} lane {l}: jit {} interp {}",
                        slot.kind, oj[i], or[i]
                    ));
                }
            }
        }
    }
    None
}

fn check_program(name: &str, prog: &vitrail_glsl::Program, t: &mut Tally) {
    let b = &prog.interface.bindings;
    let (vm, vi, fm, fi) = (
        &prog.vertex.module,
        &prog.vertex.info,
        &prog.fragment.module,
        &prog.fragment.info,
    );
    let iv = vitrail_interp::vertex_kernel(vm, vi, b, &InterpOptions { lanes: 8, quads: 1 });
    let ifr = vitrail_interp::fragment_kernel(fm, fi, b, &InterpOptions { lanes: 8, quads: 1 });
    let (Ok(iv), Ok(_)) = (iv, ifr) else { return };
    t.interp_ok += 1;
    let jv = vitrail_jit::vertex_kernel(vm, vi, b, &JitOptions { quads: 1, lanes: 8 });
    let jf = vitrail_jit::fragment_kernel(fm, fi, b, &JitOptions { quads: 1, lanes: 8 });
    let (jv, _) = match (jv, jf) {
        (Ok(v), Ok(f)) => (v, f),
        (Err(e), _) | (_, Err(e)) => {
            match e {
                JitError::Unsupported(_) => t.unsupported.push(format!("{name}: {e}")),
                other => t.mismatches.push(format!(
                    "{name}: JIT failed where the interpreter compiled: {other}"
                )),
            }
            return;
        }
    };
    t.jit_ok += 1;
    let mut rng = Rng(name.len() as u64 * 7919 + 1);
    let uniforms = fill_uniforms(prog, &mut rng);
    let legacy = LegacyState::default();
    let env = KernelEnv {
        legacy: &legacy,
        uniforms: &uniforms,
        units: &[],
        loop_budget: 4096,
    };
    // Vertex stage.
    let vio = jv.io().clone();
    let inp: Vec<f32> = (0..vio.inputs.len() * 32)
        .map(|_| rng.next_f32(-1.0, 1.0))
        .collect();
    let (mut oj, mut or) = (
        vec![0.0; vio.outputs.len() * 32],
        vec![0.0; vio.outputs.len() * 32],
    );
    let (rj, rr) = (
        jv.run(&env, &inp, &mut oj, 8),
        iv.run(&env, &inp, &mut or, 8),
    );
    if rj != rr {
        t.mismatches
            .push(format!("{name} VS: jit {rj:?} interp {rr:?}"));
        return;
    }
    if rr.is_ok()
        && let Some(m) = compare_outputs(&format!("{name} VS"), &vio, &oj, &or, 8, 0xFF)
    {
        t.mismatches.push(m);
        return;
    }
    // Fragment stage, Q = 1, 2, 4.
    for q in [1, 2, 4] {
        let jf: Arc<dyn FragmentKernel> =
            match vitrail_jit::fragment_kernel(fm, fi, b, &JitOptions { quads: q, lanes: 8 }) {
                Ok(k) => k,
                Err(e) => {
                    t.mismatches.push(format!("{name}: JIT Q={q}: {e}"));
                    return;
                }
            };
        let Ok(rf) =
            vitrail_interp::fragment_kernel(fm, fi, b, &InterpOptions { lanes: 8, quads: q })
        else {
            return;
        };
        let lanes = 4 * q;
        let fio = jf.io().clone();
        if fio != *rf.io() {
            t.mismatches.push(format!(
                "{name}: interfaces differ {fio:?} vs {:?}",
                rf.io()
            ));
            return;
        }
        let inp: Vec<f32> = (0..fio.inputs.len() * 4 * lanes)
            .map(|_| rng.next_f32(-1.0, 1.0))
            .collect();
        let (mut oj, mut or) = (
            vec![0.0; fio.outputs.len() * 4 * lanes],
            vec![0.0; fio.outputs.len() * 4 * lanes],
        );
        let live = ((1u64 << lanes) - 1) as u32;
        let (rj, rr) = (
            jf.run(&env, &inp, &mut oj, live),
            rf.run(&env, &inp, &mut or, live),
        );
        if rj != rr {
            t.mismatches
                .push(format!("{name} FS Q={q}: jit {rj:?} interp {rr:?}"));
            return;
        }
        if let Ok(alive) = rr
            && let Some(m) =
                compare_outputs(&format!("{name} FS Q={q}"), &fio, &oj, &or, lanes, alive)
        {
            t.mismatches.push(m);
            return;
        }
    }
    t.compared += 1;
    let _: &Arc<dyn VertexKernel> = &jv;
}

#[test]
fn piglit_programs_jit_matches_interpreter() {
    let Some(dir) = piglit_dir() else {
        println!("piglit not found next to the workspace: skipped");
        return;
    };
    let mut files = Vec::new();
    walk(&dir, &mut files);
    let mut t = Tally::default();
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
        let Ok(prog) = link_program(&vs, &fs, &opts) else {
            continue;
        };
        t.linked += 1;
        check_program(&name, &prog, &mut t);
    }
    for u in &t.unsupported {
        println!("JIT UNSUPPORTED {u}");
    }
    for m in &t.mismatches {
        println!("MISMATCH {m}");
    }
    println!(
        "piglit programs: {} linked, {} interpreter-compiled, {} JIT-compiled, {} compared equal, {} unsupported, {} mismatches",
        t.linked,
        t.interp_ok,
        t.jit_ok,
        t.compared,
        t.unsupported.len(),
        t.mismatches.len()
    );
    assert!(t.linked > 0);
    // Calls beyond the inline budget run out of line: no inline-explosion fallback any more.
    assert!(
        !t.unsupported.iter().any(|u| u.contains("inline-explosion")),
        "{:?}",
        t.unsupported
    );
    assert!(
        t.mismatches.is_empty(),
        "{} JIT/interpreter mismatches (listed above)",
        t.mismatches.len()
    );
}
