//! Compile time (source → validated naga modules) per course shader, and per linked pair.
//! Run in release: `cargo run --release -p vitrail-glsl --example timings`.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use vitrail_glsl::{Options, SourceUnit, Stage, compile_unit, link_program};

const PAIRS: &[&str] = &[
    "essai",
    "interpolation",
    "diffus",
    "phong",
    "dilatation",
    "texture",
    "jourNuit",
];
const RUNS: u32 = 200;

fn unit(name: &str) -> Option<SourceUnit> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../shaders/course")
        .join(name);
    Some(SourceUnit {
        name: name.into(),
        text: std::fs::read_to_string(p).ok()?,
    })
}

/// Median of `RUNS` timings of `f`.
fn median(mut f: impl FnMut()) -> Duration {
    let mut t: Vec<Duration> = (0..RUNS)
        .map(|_| {
            let s = Instant::now();
            f();
            s.elapsed()
        })
        .collect();
    t.sort();
    t[t.len() / 2]
}

fn main() {
    let opts = Options::default();
    println!("{:<22} {:>10}", "shader", "median");
    for p in PAIRS {
        let (Some(v), Some(f)) = (unit(&format!("{p}.vert")), unit(&format!("{p}.frag"))) else {
            eprintln!("{p}: course shader missing");
            continue;
        };
        for (u, stage) in [(&v, Stage::Vertex), (&f, Stage::Fragment)] {
            let d = median(|| {
                let _ = compile_unit(stage, u, &opts);
            });
            println!("{:<22} {:>7.3} ms", u.name, d.as_secs_f64() * 1e3);
        }
        let d = median(|| {
            let _ = link_program(std::slice::from_ref(&v), std::slice::from_ref(&f), &opts);
        });
        println!(
            "{:<22} {:>7.3} ms",
            format!("{p} (link)"),
            d.as_secs_f64() * 1e3
        );
    }
}
