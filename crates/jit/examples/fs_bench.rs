//! Fragment-path benchmark (not a test): JIT vs interpreter Mpix/s on a 64-iteration sin/cos
//! loop and on the course's per-pixel Phong shader, single thread, plus JIT compile time per
//! course shader pair. Run with `cargo run --release -p vitrail-jit --example fs_bench`.

use std::sync::Arc;
use std::time::{Duration, Instant};

use vitrail_kernel::{FragmentKernel, KernelEnv, LegacyState, soa_index};

const HEAVY_VS: &str =
    "varying vec2 uv; void main() { uv = gl_Vertex.xy; gl_Position = ftransform(); }";
const HEAVY_FS: &str = "varying vec2 uv;
void main() {
    float s = 0.0;
    for (int i = 0; i < 64; i++) { s += sin(uv.x * float(i)) * cos(uv.y * float(i)); }
    gl_FragColor = vec4(s, s * 0.5, 0.25, 1.0);
}";

fn unit(name: &str, text: String) -> vitrail_glsl::SourceUnit {
    vitrail_glsl::SourceUnit {
        name: name.into(),
        text,
    }
}

fn course(n: &str) -> String {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../shaders/course/");
    std::fs::read_to_string(format!("{dir}{n}")).expect("course shader")
}

fn link(vs: String, fs: String) -> vitrail_glsl::Program {
    vitrail_glsl::link_program(
        &[unit("a.vert", vs)],
        &[unit("a.frag", fs)],
        &vitrail_glsl::Options::default(),
    )
    .unwrap_or_else(|d| panic!("{d:?}"))
}

/// Mpix/s of `k` over `pixels` pixels (inputs random-ish, all lanes live).
fn mpix(k: &Arc<dyn FragmentKernel>, env: &KernelEnv<'_>, pixels: usize) -> f64 {
    let lanes = 4 * k.quads();
    let io = k.io().clone();
    let mut inp = vec![0.0f32; io.inputs.len() * 4 * lanes];
    for s in 0..io.inputs.len() {
        for c in 0..4 {
            for l in 0..lanes {
                inp[soa_index(s, c, l, lanes)] = 0.1 + 0.37 * ((s * 7 + c * 3 + l) % 11) as f32;
            }
        }
    }
    let mut out = vec![0.0f32; io.outputs.len() * 4 * lanes];
    let live = ((1u64 << lanes) - 1) as u32;
    let calls = pixels.div_ceil(lanes);
    let t = Instant::now();
    let mut acc = 0u32;
    for i in 0..calls {
        inp[0] = i as f32 * 1e-3;
        acc ^= k.run(env, &inp, &mut out, live).expect("kernel run");
    }
    let dt = t.elapsed().as_secs_f64();
    std::hint::black_box((acc, &out));
    (calls * lanes) as f64 / dt / 1e6
}

fn best_of<T>(n: usize, mut f: impl FnMut() -> T) -> Duration {
    (0..n)
        .map(|_| {
            let t = Instant::now();
            std::hint::black_box(f());
            t.elapsed()
        })
        .min()
        .unwrap_or_default()
}

fn main() {
    let mut legacy = LegacyState::default();
    legacy.front_material.shininess = 20.0;
    legacy.light_source[0].diffuse = [1.0, 0.9, 0.8, 1.0];
    legacy.light_source[0].specular = [1.0; 4];
    let cases = [
        ("sin/cos x64 loop", link(HEAVY_VS.into(), HEAVY_FS.into())),
        (
            "Phong (course)",
            link(course("phong.vert"), course("phong.frag")),
        ),
    ];
    println!("single thread, 1024x768 = 786432 pixels per JIT measurement");
    for (name, prog) in &cases {
        let uniforms = vec![0u8; (prog.interface.arena_size as usize).max(16)];
        let env = KernelEnv {
            legacy: &legacy,
            uniforms: &uniforms,
            units: &[],
            loop_budget: u64::MAX,
        };
        let (m, i, b) = (
            &prog.fragment.module,
            &prog.fragment.info,
            &prog.interface.bindings,
        );
        for q in [1, 2, 4] {
            let k = vitrail_jit::fragment_kernel(
                m,
                i,
                b,
                &vitrail_jit::JitOptions {
                    quads: q,
                    lanes: 16,
                },
            )
            .unwrap();
            mpix(&k, &env, 1 << 16); // warm-up
            println!(
                "  {name:18} JIT   Q={q}: {:8.1} Mpix/s",
                mpix(&k, &env, 1024 * 768)
            );
        }
        for q in [1, 2] {
            let k = vitrail_interp::fragment_kernel(
                m,
                i,
                b,
                &vitrail_interp::InterpOptions {
                    lanes: 16,
                    quads: q,
                },
            )
            .unwrap();
            println!(
                "  {name:18} interp Q={q}: {:8.2} Mpix/s",
                mpix(&k, &env, 1 << 16)
            );
        }
    }
    println!("JIT compile time (best of 5, vertex + fragment kernels, after glsl link):");
    for (vs, fs) in [
        ("diffus.vert", "diffus.frag"),
        ("dilatation.vert", "dilatation.frag"),
        ("essai.vert", "essai.frag"),
        ("interpolation.vert", "interpolation.frag"),
        ("jourNuit.vert", "jourNuit.frag"),
        ("phong.vert", "phong.frag"),
        ("texture.vert", "texture.frag"),
    ] {
        let p = link(course(vs), course(fs));
        let b = &p.interface.bindings;
        let o = vitrail_jit::JitOptions::default();
        let t = best_of(5, || {
            let v = vitrail_jit::vertex_kernel(&p.vertex.module, &p.vertex.info, b, &o).unwrap();
            let f =
                vitrail_jit::fragment_kernel(&p.fragment.module, &p.fragment.info, b, &o).unwrap();
            (v.lanes(), f.quads())
        });
        let link_t = best_of(5, || link(course(vs), course(fs)).interface.arena_size);
        println!(
            "  {vs:19} + {fs:19}: JIT {:6.2} ms   (glsl link {:5.2} ms)",
            t.as_secs_f64() * 1e3,
            link_t.as_secs_f64() * 1e3
        );
    }
}
