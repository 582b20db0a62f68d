//! Throughput of the interpreter on the course's per-pixel Phong fragment shader
//! (`shaders/course/phong.frag`, compiled by `vitrail_glsl`): shades a 512x512 frame of quads
//! with varying N, L, V and prints Mpix/s. A measurement, not a test.
//!
//! `cargo run -p vitrail-interp --example phong_mpix [quads_per_call]`

use std::time::Instant;

use vitrail_interp::{InterpOptions, fragment_kernel};
use vitrail_kernel::{DEFAULT_LOOP_BUDGET, IoKind, KernelEnv, LegacyState, soa_index};

fn main() {
    let quads: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(1);
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../shaders/course/");
    let unit = |n: &str| vitrail_glsl::SourceUnit {
        name: n.into(),
        text: std::fs::read_to_string(format!("{dir}{n}")).expect("course shader"),
    };
    let prog = vitrail_glsl::link_program(
        &[unit("phong.vert")],
        &[unit("phong.frag")],
        &Default::default(),
    )
    .expect("phong links");
    let opts = InterpOptions {
        quads,
        ..InterpOptions::default()
    };
    let k = fragment_kernel(
        &prog.fragment.module,
        &prog.fragment.info,
        &prog.interface.bindings,
        &opts,
    )
    .expect("kernel");
    let mut legacy = LegacyState::default();
    legacy.front_material.shininess = 20.0;
    legacy.front_material.specular = [0.5, 0.5, 0.5, 1.0];
    let uniforms = vec![0u8; prog.interface.arena_size as usize + 16];
    let env = KernelEnv {
        legacy: &legacy,
        uniforms: &uniforms,
        units: &[],
        loop_budget: DEFAULT_LOOP_BUDGET,
    };
    let lanes = 4 * quads;
    let io = k.io().clone();
    let mut inputs = vec![0f32; io.inputs.len() * 4 * lanes];
    let mut outputs = vec![0f32; io.outputs.len() * 4 * lanes];
    let (w, h) = (512usize, 512usize);
    let calls = w * h / lanes;
    let mut checksum = 0f64;
    let t = Instant::now();
    for call in 0..calls {
        for (s, slot) in io.inputs.iter().enumerate() {
            let IoKind::Location(loc) = slot.kind else {
                continue;
            };
            for l in 0..lanes {
                let p = (call * lanes + l) as f32 * 1e-5;
                for c in 0..3 {
                    inputs[soa_index(s, c, l, lanes)] = (p + loc as f32 * 0.37 + c as f32).sin();
                }
            }
        }
        k.run(&env, &inputs, &mut outputs, u32::MAX >> (32 - lanes))
            .expect("run");
        checksum += outputs[0] as f64;
    }
    let secs = t.elapsed().as_secs_f64();
    println!(
        "phong.frag, {w}x{h}, {quads} quad(s)/call: {:.3} s, {:.2} Mpix/s (checksum {checksum:.3})",
        secs,
        (w * h) as f64 / secs / 1e6
    );
}
