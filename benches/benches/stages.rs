//! Per-stage criterion benches: the front end (`link_program`: preprocess, legacy lowering, naga
//! parse + validate, link), kernel builds (interpreter plan, Cranelift JIT), and one kernel
//! call of each stage on the course's Phong pair. Inputs are fixed patterns (not a render):
//! these time the code paths, the side-by-side harness times real frames.

use std::path::PathBuf;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use vitrail_glsl::{Options, Program, SourceUnit, link_program};
use vitrail_kernel::{DEFAULT_LOOP_BUDGET, FragmentKernel, KernelEnv, LegacyState, VertexKernel};

/// Course shader pairs (`shaders/course/`).
const PAIRS: &[(&str, &str, &str)] = &[
    ("essai", "essai.vert", "essai.frag"),
    ("diffus", "diffus.vert", "diffus.frag"),
    ("phong", "phong.vert", "phong.frag"),
    ("dilatation", "dilatation.vert", "dilatation.frag"),
    ("interpolation", "interpolation.vert", "interpolation.frag"),
    ("texture", "texture.vert", "texture.frag"),
    ("jourNuit", "jourNuit.vert", "jourNuit.frag"),
];

fn unit(file: &str) -> SourceUnit {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../shaders/course")
        .join(file);
    SourceUnit {
        name: file.to_owned(),
        text: std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display())),
    }
}

fn link(v: &str, f: &str) -> Program {
    link_program(&[unit(v)], &[unit(f)], &Options::default())
        .unwrap_or_else(|d| panic!("{v} + {f} do not link: {d:?}"))
}

fn front_end(c: &mut Criterion) {
    let mut g = c.benchmark_group("link_program");
    for &(name, v, f) in PAIRS {
        let (v, f) = (unit(v), unit(f));
        g.bench_function(name, |b| {
            b.iter(|| {
                link_program(
                    std::hint::black_box(std::slice::from_ref(&v)),
                    std::slice::from_ref(&f),
                    &Options::default(),
                )
                .is_ok()
            })
        });
    }
    g.finish();
}

fn kernel_builds(c: &mut Criterion) {
    let mut g = c.benchmark_group("kernel_build");
    for &(name, v, f) in PAIRS {
        let p = link(v, f);
        let b = &p.interface.bindings;
        g.bench_function(format!("interp/{name}"), |bch| {
            bch.iter(|| {
                let o = vitrail_interp::InterpOptions::default();
                vitrail_interp::vertex_kernel(&p.vertex.module, &p.vertex.info, b, &o).is_ok()
                    & vitrail_interp::fragment_kernel(&p.fragment.module, &p.fragment.info, b, &o)
                        .is_ok()
            })
        });
        let o = vitrail_jit::JitOptions::default();
        let jit_ok =
            vitrail_jit::vertex_kernel(&p.vertex.module, &p.vertex.info, b, &o).and_then(|_| {
                vitrail_jit::fragment_kernel(&p.fragment.module, &p.fragment.info, b, &o)
            });
        match jit_ok {
            Ok(_) => {
                g.bench_function(format!("jit/{name}"), |bch| {
                    bch.iter(|| {
                        vitrail_jit::vertex_kernel(&p.vertex.module, &p.vertex.info, b, &o).is_ok()
                            & vitrail_jit::fragment_kernel(
                                &p.fragment.module,
                                &p.fragment.info,
                                b,
                                &o,
                            )
                            .is_ok()
                    })
                });
            }
            Err(e) => eprintln!("jit/{name}: not benched, the JIT refuses it: {e}"),
        }
    }
    g.finish();
}

/// A deterministic input pattern in [-1, 1] (w components 1), so normalize/pow see ordinary
/// values.
fn pattern(slots: usize, lanes: usize) -> Vec<f32> {
    let mut v = vec![0.0; slots * 4 * lanes];
    for s in 0..slots {
        for c in 0..4 {
            for l in 0..lanes {
                v[vitrail_kernel::soa_index(s, c, l, lanes)] = if c == 3 {
                    1.0
                } else {
                    ((s * 7 + c * 3 + l) as f32 * 0.37).sin()
                };
            }
        }
    }
    v
}

fn run_vertex(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    id: &str,
    k: &dyn VertexKernel,
    env: &KernelEnv<'_>,
) {
    let lanes = k.lanes();
    let input = pattern(k.io().inputs.len(), lanes);
    let mut out = vec![0.0; k.io().outputs.len() * 4 * lanes];
    g.throughput(Throughput::Elements(lanes as u64));
    g.bench_function(id, |b| {
        b.iter(|| k.run(env, &input, &mut out, lanes).is_ok())
    });
}

fn run_fragment(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    id: &str,
    k: &dyn FragmentKernel,
    env: &KernelEnv<'_>,
) {
    let lanes = 4 * k.quads();
    let input = pattern(k.io().inputs.len(), lanes);
    let mut out = vec![0.0; k.io().outputs.len() * 4 * lanes];
    let live = if lanes == 32 {
        u32::MAX
    } else {
        (1u32 << lanes) - 1
    };
    g.throughput(Throughput::Elements(lanes as u64));
    g.bench_function(id, |b| {
        b.iter(|| k.run(env, &input, &mut out, live).is_ok())
    });
}

fn kernels(c: &mut Criterion) {
    let p = link("phong.vert", "phong.frag");
    let b = &p.interface.bindings;
    let legacy = LegacyState::default();
    let arena = vec![0u8; p.interface.arena_size as usize];
    let env = KernelEnv {
        legacy: &legacy,
        uniforms: &arena,
        units: &[],
        loop_budget: DEFAULT_LOOP_BUDGET,
    };
    let io = vitrail_interp::InterpOptions::default();
    let jo = vitrail_jit::JitOptions::default();

    let mut g = c.benchmark_group("vertex_kernel_phong");
    let iv = vitrail_interp::vertex_kernel(&p.vertex.module, &p.vertex.info, b, &io)
        .expect("interp vertex kernel");
    run_vertex(
        &mut g,
        &format!("interp/{}lanes", iv.lanes()),
        iv.as_ref(),
        &env,
    );
    match vitrail_jit::vertex_kernel(&p.vertex.module, &p.vertex.info, b, &jo) {
        Ok(k) => run_vertex(&mut g, &format!("jit/{}lanes", k.lanes()), k.as_ref(), &env),
        Err(e) => eprintln!("vertex_kernel_phong/jit: not benched: {e}"),
    }
    g.finish();

    let mut g = c.benchmark_group("fragment_kernel_phong");
    let ifr = vitrail_interp::fragment_kernel(&p.fragment.module, &p.fragment.info, b, &io)
        .expect("interp fragment kernel");
    run_fragment(
        &mut g,
        &format!("interp/{}quads", ifr.quads()),
        ifr.as_ref(),
        &env,
    );
    match vitrail_jit::fragment_kernel(&p.fragment.module, &p.fragment.info, b, &jo) {
        Ok(k) => run_fragment(&mut g, &format!("jit/{}quads", k.quads()), k.as_ref(), &env),
        Err(e) => eprintln!("fragment_kernel_phong/jit: not benched: {e}"),
    }
    g.finish();
}

criterion_group!(benches, front_end, kernel_builds, kernels);
criterion_main!(benches);
