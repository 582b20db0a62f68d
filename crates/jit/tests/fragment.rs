//! Fragment kernels against values computed here in Rust, under 1, 2 and 4 quads per call.

#![allow(
    clippy::needless_range_loop,
    reason = "lane-indexed loops mirror the SoA layout"
)]

mod common;

use common::*;
use vitrail_kernel::{BindingMap, BindingTarget, IoKind, KernelError};

const QUADS: [usize; 3] = [1, 2, 4];

/// Input value of varying location `loc`, component `c`, lane `l` in these tests.
fn varying(loc: u32, c: usize, l: usize) -> f32 {
    let mut r = Rng(1 + loc as u64 * 977 + c as u64 * 131 + l as u64 * 7);
    r.next_f32(-2.0, 2.0)
}

fn fill(kind: IoKind, c: usize, l: usize) -> f32 {
    match kind {
        IoKind::Location(loc) => varying(loc, c, l),
        IoKind::FragCoord => [(l % 2) as f32 + 0.5, (l % 4 / 2) as f32 + 0.5, 0.5, 1.0][c],
        IoKind::FrontFacing => l.is_multiple_of(3) as u8 as f32,
        _ => 0.0,
    }
}

#[test]
fn straight_line_arithmetic_and_swizzles() {
    let src = "#version 450
layout(location = 0) in vec4 a;
layout(location = 1) in vec2 b;
layout(location = 0) out vec4 o;
void main() {
    vec3 t = a.zyx * 2.0 - vec3(b, 1.0);
    o = vec4(dot(t, vec3(1.0, 2.0, 3.0)), max(a.x, b.y), min(a.w, 0.25), clamp(t.y, -0.5, 0.5));
    o.w += abs(a.y) / (1.0 + a.z * a.z);
}";
    for q in QUADS {
        let k = fs(src, &BindingMap::default(), q);
        let lanes = 4 * q;
        let io = k.io().clone();
        assert_eq!(io.inputs.len(), 2);
        assert_eq!(io.outputs[0].kind, IoKind::Location(0));
        let inp = inputs(&io, lanes, fill);
        let mut out = vec![0.0; io.outputs.len() * 4 * lanes];
        let env = Env::new(Vec::new());
        let live = (1u32 << lanes) - 1;
        assert_eq!(
            k.run(&env.kernel_env(), &inp, &mut out, live).unwrap(),
            live
        );
        for l in 0..lanes {
            let a: Vec<f32> = (0..4).map(|c| varying(0, c, l)).collect();
            let b: Vec<f32> = (0..2).map(|c| varying(1, c, l)).collect();
            let t = [a[2] * 2.0 - b[0], a[1] * 2.0 - b[1], a[0] * 2.0 - 1.0];
            let want = [
                t[0] + 2.0 * t[1] + 3.0 * t[2],
                a[0].max(b[1]),
                a[3].min(0.25),
                t[1].clamp(-0.5, 0.5) + a[1].abs() / (1.0 + a[2] * a[2]),
            ];
            for c in 0..4 {
                let got = output(&io, &out, IoKind::Location(0), c, l, lanes);
                assert!(
                    close(got, want[c], 1e-5),
                    "q={q} lane {l} comp {c}: {got} vs {}",
                    want[c]
                );
            }
        }
    }
}

#[test]
fn arena_uniforms_matrices_and_dynamic_index() {
    // std140: m at 0 (64 bytes), v at 64, arr[3] at 80 with stride 16.
    let src = "#version 450
layout(location = 0) in vec4 a;
layout(location = 0) out vec4 o;
layout(binding = 1) uniform mat4 m;
layout(binding = 2) uniform vec4 v;
layout(binding = 3) uniform float arr[3];
void main() {
    int i = int(a.x * 2.0 + 2.0);
    o = m * a + v * arr[i];
}";
    let bindings = BindingMap {
        entries: vec![
            (1, BindingTarget::Arena { offset: 0 }),
            (2, BindingTarget::Arena { offset: 64 }),
            (3, BindingTarget::Arena { offset: 80 }),
        ],
    };
    let mut vals = Vec::new();
    let mut m = [[0f32; 4]; 4];
    for (c, col) in m.iter_mut().enumerate() {
        for (r, x) in col.iter_mut().enumerate() {
            *x = (c * 4 + r) as f32 * 0.1 - 0.7;
            vals.push((c * 16 + r * 4, *x));
        }
    }
    let v = [1.0f32, -2.0, 0.5, 3.0];
    for (i, x) in v.iter().enumerate() {
        vals.push((64 + 4 * i, *x));
    }
    let arr = [10.0f32, 20.0, 30.0];
    for (i, x) in arr.iter().enumerate() {
        vals.push((80 + 16 * i, *x));
    }
    let env = Env::new(arena(128, &vals));
    for q in QUADS {
        let k = fs(src, &bindings, q);
        let lanes = 4 * q;
        let io = k.io().clone();
        let inp = inputs(&io, lanes, fill);
        let mut out = vec![0.0; 4 * lanes];
        k.run(&env.kernel_env(), &inp, &mut out, (1 << lanes) - 1)
            .unwrap();
        for l in 0..lanes {
            let a: Vec<f32> = (0..4).map(|c| varying(0, c, l)).collect();
            // GLSL: out-of-range index undefined; the JIT clamps.
            let i = ((a[0] * 2.0 + 2.0) as i32).clamp(0, 2) as usize;
            for r in 0..4 {
                let mv: f32 = (0..4).map(|c| m[c][r] * a[c]).sum();
                let want = mv + v[r] * arr[i];
                let got = output(&io, &out, IoKind::Location(0), r, l, lanes);
                assert!(
                    close(got, want, 1e-5),
                    "q={q} lane {l} row {r}: {got} vs {want}"
                );
            }
        }
    }
}

#[test]
fn divergent_if_and_discard() {
    let src = "#version 450
layout(location = 0) in vec4 a;
layout(location = 0) out vec4 o;
void main() {
    if (a.x > 0.0) {
        o = vec4(1.0, a.y, 0.0, 1.0);
    } else {
        if (a.y < -0.5) discard;
        o = vec4(0.5);
    }
    o.z = a.z;
}";
    for q in QUADS {
        let k = fs(src, &BindingMap::default(), q);
        assert!(k.may_discard());
        let lanes = 4 * q;
        let io = k.io().clone();
        let inp = inputs(&io, lanes, fill);
        let mut out = vec![0.0; 4 * lanes];
        let live = ((1u64 << lanes) - 1) as u32 & 0xFFFF_FFFE; // lane 0 uncovered
        let env = Env::new(Vec::new());
        let alive = k.run(&env.kernel_env(), &inp, &mut out, live).unwrap();
        let mut want_alive = 0u32;
        for l in 0..lanes {
            let a: Vec<f32> = (0..4).map(|c| varying(0, c, l)).collect();
            let killed = a[0] <= 0.0 && a[1] < -0.5;
            if !killed && live & (1 << l) != 0 {
                want_alive |= 1 << l;
            }
            if killed {
                continue;
            }
            let want = if a[0] > 0.0 {
                [1.0, a[1], a[2], 1.0]
            } else {
                [0.5, 0.5, a[2], 0.5]
            };
            for c in 0..4 {
                let got = output(&io, &out, IoKind::Location(0), c, l, lanes);
                assert_eq!(got, want[c], "q={q} lane {l} comp {c}");
            }
        }
        assert_eq!(alive, want_alive, "q={q}");
    }
}

#[test]
fn loops_with_break_continue_and_varying_trip_count() {
    let src = "#version 450
layout(location = 0) in vec4 a;
layout(location = 0) out vec4 o;
void main() {
    int n = int(a.x * 4.0 + 8.0);
    int stop = int(a.y * 3.0 + 6.0);
    float s = 0.0;
    for (int i = 0; i < n; i++) {
        if (i == stop) break;
        if (i % 2 == 0) continue;
        s += float(i);
    }
    int j = 0;
    while (j < 3) { j++; s += 0.25; }
    o = vec4(s, float(n), float(stop), 0.0);
}";
    for q in QUADS {
        let k = fs(src, &BindingMap::default(), q);
        let lanes = 4 * q;
        let io = k.io().clone();
        let inp = inputs(&io, lanes, fill);
        let mut out = vec![0.0; 4 * lanes];
        let env = Env::new(Vec::new());
        k.run(&env.kernel_env(), &inp, &mut out, (1 << lanes) - 1)
            .unwrap();
        for l in 0..lanes {
            let a: Vec<f32> = (0..4).map(|c| varying(0, c, l)).collect();
            let n = (a[0] * 4.0 + 8.0) as i32;
            let stop = (a[1] * 3.0 + 6.0) as i32;
            let mut s = 0.0f32;
            for i in 0..n {
                if i == stop {
                    break;
                }
                if i % 2 == 0 {
                    continue;
                }
                s += i as f32;
            }
            s += 0.75;
            assert_eq!(
                output(&io, &out, IoKind::Location(0), 0, l, lanes),
                s,
                "q={q} lane {l}"
            );
            assert_eq!(
                output(&io, &out, IoKind::Location(0), 1, l, lanes),
                n as f32
            );
        }
    }
}

#[test]
fn inlined_calls_with_early_return_and_inout() {
    let src = "#version 450
layout(location = 0) in vec4 a;
layout(location = 0) out vec4 o;
float f(float x) {
    if (x < 0.0) return -x * 10.0;
    return x + 1.0;
}
void g(inout vec2 p, float k) { p = p * k; p.x += 1.0; }
void main() {
    vec2 p = a.xy;
    g(p, 3.0);
    o = vec4(f(a.z), f(a.w), p);
}";
    for q in QUADS {
        let k = fs(src, &BindingMap::default(), q);
        let lanes = 4 * q;
        let io = k.io().clone();
        let inp = inputs(&io, lanes, fill);
        let mut out = vec![0.0; 4 * lanes];
        let env = Env::new(Vec::new());
        k.run(&env.kernel_env(), &inp, &mut out, (1 << lanes) - 1)
            .unwrap();
        let f = |x: f32| if x < 0.0 { -x * 10.0 } else { x + 1.0 };
        for l in 0..lanes {
            let a: Vec<f32> = (0..4).map(|c| varying(0, c, l)).collect();
            let want = [f(a[2]), f(a[3]), a[0] * 3.0 + 1.0, a[1] * 3.0];
            for c in 0..4 {
                let got = output(&io, &out, IoKind::Location(0), c, l, lanes);
                assert!(
                    close(got, want[c], 1e-6),
                    "q={q} lane {l} comp {c}: {got} vs {}",
                    want[c]
                );
            }
        }
    }
}

#[test]
fn transcendental_helpers_and_composed_builtins() {
    let src = "#version 450
layout(location = 0) in vec4 a;
layout(location = 0) out vec4 o;
layout(location = 1) out vec4 o2;
void main() {
    o = vec4(sin(a.x) * cos(a.y), pow(abs(a.z), 1.5), exp(a.w * 0.5), log(abs(a.x) + 1.0));
    vec3 n = normalize(a.xyz);
    o2 = vec4(n.x, fract(a.y * 3.0), smoothstep(-1.0, 1.0, a.z), mix(a.x, a.w, 0.25));
}";
    for q in QUADS {
        let k = fs(src, &BindingMap::default(), q);
        let lanes = 4 * q;
        let io = k.io().clone();
        let inp = inputs(&io, lanes, fill);
        let mut out = vec![0.0; 8 * lanes];
        let env = Env::new(Vec::new());
        k.run(&env.kernel_env(), &inp, &mut out, (1 << lanes) - 1)
            .unwrap();
        for l in 0..lanes {
            let a: Vec<f32> = (0..4).map(|c| varying(0, c, l)).collect();
            let len = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
            let t = ((a[2] + 1.0) / 2.0).clamp(0.0, 1.0);
            let y3 = a[1] * 3.0;
            let want = [
                a[0].sin() * a[1].cos(),
                a[2].abs().powf(1.5),
                (a[3] * 0.5).exp(),
                (a[0].abs() + 1.0).ln(),
                a[0] / len,
                y3 - y3.floor(),
                t * t * (3.0 - 2.0 * t),
                a[0] * 0.75 + a[3] * 0.25,
            ];
            for (i, w) in want.iter().enumerate() {
                let kind = IoKind::Location((i / 4) as u32);
                let got = output(&io, &out, kind, i % 4, l, lanes);
                assert!(
                    close(got, *w, 1e-5),
                    "q={q} lane {l} value {i}: {got} vs {w}"
                );
            }
        }
    }
}

#[test]
fn derivatives_pair_quad_lanes() {
    let src = "#version 450
layout(location = 0) in vec4 a;
layout(location = 0) out vec4 o;
void main() { o = vec4(dFdx(a.x), dFdy(a.x), fwidth(a.y), gl_FragCoord.x + (gl_FrontFacing ? 10.0 : 0.0)); }";
    for q in QUADS {
        let k = fs(src, &BindingMap::default(), q);
        let lanes = 4 * q;
        let io = k.io().clone();
        assert!(io.input(IoKind::FragCoord).is_some() && io.input(IoKind::FrontFacing).is_some());
        let inp = inputs(&io, lanes, fill);
        let mut out = vec![0.0; 4 * lanes];
        let env = Env::new(Vec::new());
        k.run(&env.kernel_env(), &inp, &mut out, (1 << lanes) - 1)
            .unwrap();
        for l in 0..lanes {
            let base = l & !3;
            let v = |i: usize, c: usize| varying(0, c, base + i);
            let (x, yv) = (l & 1, (l >> 1) & 1);
            let dx = v(yv * 2 + 1, 0) - v(yv * 2, 0);
            let dy = v(2 + x, 0) - v(x, 0);
            let wy = (v(yv * 2 + 1, 1) - v(yv * 2, 1)).abs() + (v(2 + x, 1) - v(x, 1)).abs();
            let ff = if l.is_multiple_of(3) { 10.0 } else { 0.0 };
            let want = [dx, dy, wy, (l % 2) as f32 + 0.5 + ff];
            for c in 0..4 {
                let got = output(&io, &out, IoKind::Location(0), c, l, lanes);
                assert!(
                    close(got, want[c], 1e-6),
                    "q={q} lane {l} comp {c}: {got} vs {}",
                    want[c]
                );
            }
        }
    }
}

#[test]
fn endless_loop_stops_with_loop_budget() {
    let src = "#version 450
layout(location = 0) in vec4 a;
layout(location = 0) out vec4 o;
void main() { float x = 1.0; while (a.x < 100.0) { x += 1.0; } o = vec4(x); }";
    let k = fs(src, &BindingMap::default(), 2);
    let io = k.io().clone();
    let inp = inputs(&io, 8, fill);
    let mut out = vec![0.0; 32];
    let mut env = Env::new(Vec::new());
    env.budget = 1000;
    assert_eq!(
        k.run(&env.kernel_env(), &inp, &mut out, 0xFF),
        Err(KernelError::LoopBudget)
    );
}

#[test]
fn endless_loop_in_an_out_of_line_function_stops_with_loop_budget() {
    let mut src = String::from(
        "#version 450
layout(location = 0) in vec4 a;
layout(location = 0) out vec4 o;
float f0(float x) { return x * 1.5 + 1.0; }",
    );
    for k in 1..=8 {
        src.push_str(&format!(
            "\nfloat f{k}(float x) {{ return f{j}(x) + f{j}(x * 2.0); }}",
            j = k - 1
        ));
    }
    src.push_str(
        "\nfloat g(float x) { float y = f8(x); while (a.x < 100.0) { y += 1.0; } return y; }
void main() { o = vec4(g(a.y)); }",
    );
    let (m, i) = parse(&src, naga::ShaderStage::Fragment);
    let clif =
        vitrail_jit::dump_clif(&m, &i, &BindingMap::default(), &Default::default()).expect("clif");
    assert!(clif.contains("call fn"), "g runs out of line");
    let k = fs(&src, &BindingMap::default(), 2);
    let io = k.io().clone();
    let inp = inputs(&io, 8, fill);
    let mut out = vec![0.0; 32];
    let mut env = Env::new(Vec::new());
    env.budget = 1000;
    assert_eq!(
        k.run(&env.kernel_env(), &inp, &mut out, 0xFF),
        Err(KernelError::LoopBudget)
    );
    // With a finite loop the same kernel runs (the abort flag is per call).
    env.budget = u64::MAX;
    let inp = inputs(&io, 8, |_, _, _| 200.0);
    assert!(k.run(&env.kernel_env(), &inp, &mut out, 0xFF).is_ok());
}

#[test]
fn texture_lookup_goes_through_the_kernel_sampler() {
    // No unit bound: GL 2.1 §3.8.10 says an incomplete texture samples (0, 0, 0, 1).
    let src = "#version 450
layout(location = 0) in vec4 a;
layout(location = 0) out vec4 o;
layout(binding = 1) uniform texture2D t;
layout(binding = 2) uniform sampler s;
void main() { o = texture(sampler2D(t, s), a.xy) + vec4(a.z); }";
    let bindings = BindingMap {
        entries: vec![
            (
                1,
                BindingTarget::Texture {
                    unit_offset: 0,
                    kind: vitrail_kernel::SamplerKind::D2,
                },
            ),
            (2, BindingTarget::Sampler),
        ],
    };
    for q in QUADS {
        let k = fs(src, &bindings, q);
        let lanes = 4 * q;
        let io = k.io().clone();
        let inp = inputs(&io, lanes, fill);
        let mut out = vec![0.0; 4 * lanes];
        let env = Env::new(vec![0; 16]);
        k.run(&env.kernel_env(), &inp, &mut out, (1 << lanes) - 1)
            .unwrap();
        for l in 0..lanes {
            let z = varying(0, 2, l);
            let want = [z, z, z, 1.0 + z];
            for c in 0..4 {
                assert_eq!(output(&io, &out, IoKind::Location(0), c, l, lanes), want[c]);
            }
        }
    }
}

#[test]
fn calls_beyond_the_inline_budget_run_out_of_line() {
    // 511 call sites when inlined completely: more than the inline budget (256), so some of the
    // calls go to out-of-line functions (this used to be an "unsupported" error).
    let src = "#version 450
layout(location = 0) in vec4 a;
layout(location = 0) out vec4 o;
float f0(float x) { return x * 1.5 + 1.0; }
float f1(float x) { return f0(x) + f0(x * 2.0); }
float f2(float x) { return f1(x) + f1(x * 2.0); }
float f3(float x) { return f2(x) + f2(x * 2.0); }
float f4(float x) { return f3(x) + f3(x * 2.0); }
float f5(float x) { return f4(x) + f4(x * 2.0); }
float f6(float x) { return f5(x) + f5(x * 2.0); }
float f7(float x) { return f6(x) + f6(x * 2.0); }
float f8(float x) { return f7(x) + f7(x * 2.0); }
void main() { o = vec4(f8(a.x)); }";
    fn f(k: u32, x: f32) -> f32 {
        if k == 0 {
            x * 1.5 + 1.0
        } else {
            f(k - 1, x) + f(k - 1, x * 2.0)
        }
    }
    for q in [1, 2, 4] {
        let k = fs(src, &BindingMap::default(), q);
        let lanes = 4 * q;
        let io = k.io().clone();
        let inp = inputs(&io, lanes, fill);
        let mut out = vec![0.0; 4 * lanes];
        let env = Env::new(Vec::new());
        k.run(&env.kernel_env(), &inp, &mut out, (1 << lanes) - 1)
            .unwrap();
        for l in 0..lanes {
            let x = inp[vitrail_kernel::soa_index(0, 0, l, lanes)];
            let got = output(&io, &out, IoKind::Location(0), 0, l, lanes);
            assert_eq!(got, f(8, x), "q={q} lane {l}");
        }
    }
    let (m, i) = parse(src, naga::ShaderStage::Fragment);
    let clif =
        vitrail_jit::dump_clif(&m, &i, &BindingMap::default(), &Default::default()).expect("clif");
    assert!(clif.contains("call fn"), "an out-of-line call: {clif}");
}

#[test]
fn bad_options_are_rejected() {
    let src = "#version 450
layout(location = 0) out vec4 o;
void main() { o = vec4(1.0); }";
    let (m, i) = parse(src, naga::ShaderStage::Fragment);
    let opts = vitrail_jit::JitOptions {
        quads: 3,
        lanes: 16,
    };
    assert!(matches!(
        vitrail_jit::fragment_kernel(&m, &i, &BindingMap::default(), &opts),
        Err(vitrail_jit::JitError::Options(_))
    ));
}

#[test]
fn inline_sin_cos_accuracy_over_a_wide_range() {
    // The inline polynomials (|x| ≤ 8192) and the helper beyond, against f64.
    let src = "#version 450
layout(location = 0) in vec4 a;
layout(location = 0) out vec4 o;
void main() { o = vec4(sin(a.x), cos(a.x), sin(a.y), cos(a.y)); }";
    let k = fs(src, &BindingMap::default(), 4);
    let io = k.io().clone();
    let env = Env::new(Vec::new());
    let mut worst = 0.0f64;
    for round in 0..2000 {
        let xs = |l: usize| {
            let t = (round * 16 + l) as f32 / 32000.0;
            // a.x sweeps [-8192, 8192]; a.y mixes tiny, huge and special values.
            let y = match l % 4 {
                0 => t * 1e-3,
                1 => 1e5 * (t - 0.5),
                2 => f32::from_bits(0x3f80_0000 + (round as u32) * 977),
                _ => -t * 100.0,
            };
            (16384.0 * (t - 0.5), y)
        };
        let inp = inputs(&io, 16, |_, c, l| if c == 0 { xs(l).0 } else { xs(l).1 });
        let mut out = vec![0.0; 64];
        k.run(&env.kernel_env(), &inp, &mut out, 0xFFFF).unwrap();
        for l in 0..16 {
            let (x, y) = xs(l);
            let want = [
                (x as f64).sin(),
                (x as f64).cos(),
                (y as f64).sin(),
                (y as f64).cos(),
            ];
            for (c, w) in want.iter().enumerate() {
                let got = output(&io, &out, IoKind::Location(0), c, l, 16) as f64;
                let err = (got - w).abs();
                worst = worst.max(err);
                assert!(
                    err <= 1e-6,
                    "round {round} lane {l} comp {c}: x={} got {got} want {w}",
                    [x, x, y, y][c]
                );
            }
        }
    }
    println!("worst absolute error of sin/cos: {worst:e}");
}

#[test]
fn dump_clif_shows_the_soa_kernel() {
    let src = "#version 450
layout(location = 0) in vec4 a;
layout(location = 0) out vec4 o;
void main() { o = a * 2.0; }";
    let (m, i) = parse(src, naga::ShaderStage::Fragment);
    let clif = vitrail_jit::dump_clif(&m, &i, &BindingMap::default(), &Default::default()).unwrap();
    // Q = 2 by default: 4 components x 2 quads of f32x4 multiplies.
    assert_eq!(clif.matches("fmul").count(), 8, "{clif}");
    assert!(clif.contains("f32x4"), "{clif}");
}

#[test]
fn inline_exp_log_pow_accuracy_and_edge_cases() {
    let src = "#version 450
layout(location = 0) in vec4 a;
layout(location = 0) out vec4 o;
void main() { o = vec4(exp(a.x), log(a.y), pow(a.z, a.w), 0.0); }";
    let k = fs(src, &BindingMap::default(), 4);
    let io = k.io().clone();
    let env = Env::new(Vec::new());
    let run = |vals: &dyn Fn(usize, usize) -> f32| {
        let inp = inputs(&io, 16, |_, c, l| vals(c, l));
        let mut out = vec![0.0; 64];
        k.run(&env.kernel_env(), &inp, &mut out, 0xFFFF).unwrap();
        (0..16)
            .map(|l| [0, 1, 2].map(|c| output(&io, &out, IoKind::Location(0), c, l, 16)))
            .collect::<Vec<_>>()
    };
    let mut worst = [0.0f64; 3];
    for round in 0..1000 {
        let t = |l: usize| (round * 16 + l) as f64 / 16000.0;
        let vals = |c: usize, l: usize| -> f32 {
            match c {
                0 => (-87.0 + 175.0 * t(l)) as f32,
                1 => (10f64).powf(-37.0 + 75.0 * t(l)) as f32,
                2 => (100.0 * t(l)) as f32,
                _ => (-8.0 + 16.0 * ((l * 7 + round) % 97) as f64 / 96.0) as f32,
            }
        };
        let got = run(&vals);
        for (l, g) in got.iter().enumerate() {
            let (x, y, z, w) = (
                vals(0, l) as f64,
                vals(1, l) as f64,
                vals(2, l) as f64,
                vals(3, l) as f64,
            );
            let want = [x.exp(), y.ln(), z.powf(w)];
            for c in 0..3 {
                if !want[c].is_finite() || want[c].abs() < 1e-37 || want[c].abs() > 3e38 {
                    continue;
                }
                let rel = (g[c] as f64 - want[c]).abs() / want[c].abs().max(1e-30);
                let rel = if c == 1 {
                    (g[c] as f64 - want[c]).abs() / want[c].abs().max(1.0)
                } else {
                    rel
                };
                // pow inherits exp's error scaled by |y ln x| (as exp2(y log2 x) does on GPUs).
                let bound = if c == 2 {
                    3e-7 * (1.0 + (w * z.ln()).abs())
                } else {
                    2e-6
                };
                worst[c] = worst[c].max(rel / bound * 2e-6);
                assert!(
                    rel < bound,
                    "round {round} lane {l} fn {c}: got {} want {}",
                    g[c],
                    want[c]
                );
            }
        }
    }
    println!(
        "worst error / bound x 2e-6: exp {:e}, log {:e}, pow {:e}",
        worst[0], worst[1], worst[2]
    );
    // Edge cases of `vitrail_kernel::math`.
    let specials: [[f32; 4]; 4] = [
        [100.0, 0.0, -2.0, 0.0],
        // exp(-110) is 0 in f32 (denormal results between -103.97 and -87.34 are flushed to 0).
        [-110.0, -1.0, 0.0, 2.0],
        [f32::INFINITY, f32::INFINITY, 0.0, -1.0],
        [f32::NEG_INFINITY, 1.0, 1.0, f32::NAN],
    ];
    let got = run(&|c, l| specials[l % 4][c]);
    for l in 0..4 {
        let s = specials[l];
        let want = [
            vitrail_kernel::math::exp(s[0]),
            vitrail_kernel::math::log(s[1]),
            vitrail_kernel::math::pow(s[2], s[3]),
        ];
        for c in 0..3 {
            let ok = (got[l][c].is_nan() && want[c].is_nan()) || got[l][c] == want[c];
            assert!(
                ok,
                "special {s:?} fn {c}: got {} want {}",
                got[l][c], want[c]
            );
        }
    }
}

#[test]
fn min_max_against_constants_and_negation_keep_their_nan_and_zero_rules() {
    // max(x, 0.0) / min(x, 1.0) with a constant second operand skip the NaN fix-up for it: a
    // NaN x still gives the constant (minNum/maxNum), as with a variable operand; -x flips
    // the sign bit only (-0.0, NaN stays NaN).
    let src = "#version 450
layout(location = 0) in vec4 a;
layout(location = 0) out vec4 o;
void main() { o = vec4(max(a.x, 0.0), min(a.x, 1.0), clamp(a.x, -0.5, 0.5), -a.x); }";
    let vals = [
        f32::NAN,
        -0.0,
        0.0,
        -3.0,
        0.25,
        7.0,
        f32::INFINITY,
        f32::NEG_INFINITY,
    ];
    for q in [1, 2, 4] {
        let k = fs(src, &BindingMap::default(), q);
        let io = k.io().clone();
        let lanes = 4 * q;
        let x = |l: usize| vals[l % vals.len()];
        let inp = inputs(&io, lanes, |_, _, l| x(l));
        let mut out = vec![0.0; 4 * lanes];
        let env = Env::new(Vec::new());
        k.run(&env.kernel_env(), &inp, &mut out, (1 << lanes) - 1)
            .unwrap();
        for l in 0..lanes {
            let v = x(l);
            let got = |c| output(&io, &out, IoKind::Location(0), c, l, lanes);
            // f32::max/min ignore a NaN operand (IEEE maxNum/minNum), as GLSL GPUs do.
            let want = [
                v.max(0.0),
                v.min(1.0),
                vitrail_kernel::math::clamp(v, -0.5, 0.5),
            ];
            for (c, w) in want.iter().enumerate() {
                let g = got(c);
                assert!(g == *w, "q={q} x={v} comp {c}: got {g} want {w}");
            }
            let n = got(3);
            assert!(
                n.to_bits() == (-v).to_bits() || (v.is_nan() && n.is_nan()),
                "q={q} x={v}: -x gave {n}"
            );
            assert!(!got(0).is_nan() && !got(1).is_nan() && !got(2).is_nan());
        }
    }
}

#[test]
fn pow_with_a_uniform_or_constant_exponent_is_the_per_lane_pow() {
    // o.x: the exponent is a uniform (one scalar test per call picks the path), o.y: a
    // constant, o.z: the same exponent per lane (the general code). Same bits, or both NaN;
    // for the exponents with edge cases (0, ±∞, NaN) also what the interpreter gives.
    let src = "#version 450
layout(location = 0) in vec4 a;
layout(location = 0) out vec4 o;
layout(binding = 1) uniform float y;
void main() { o = vec4(pow(a.x, y), pow(a.x, 40.0), pow(a.x, a.y), 0.0); }";
    let bindings = BindingMap {
        entries: vec![(1, BindingTarget::Arena { offset: 0 })],
    };
    let xs = [
        0.0,
        -0.0,
        1.0,
        -2.0,
        0.5,
        2.0,
        f32::INFINITY,
        f32::NAN,
        1e-40,
        1.0 + f32::EPSILON,
        1.0 - f32::EPSILON / 2.0,
        3e38,
        1e-30,
        0.999,
        f32::NEG_INFINITY,
        0.01,
    ];
    let ys = [
        40.0,
        -3.0,
        0.5,
        1e-40,
        -1e-40,
        f32::MAX,
        0.0,
        -0.0,
        f32::INFINITY,
        f32::NEG_INFINITY,
        f32::NAN,
    ];
    let same = |a: f32, b: f32| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
    for q in QUADS {
        let k = fs(src, &bindings, q);
        let lanes = 4 * q;
        let io = k.io().clone();
        for &y in &ys {
            let env = Env::new(arena(16, &[(0, y)]));
            for base in (0..xs.len()).step_by(lanes) {
                let x = |l: usize| xs[(base + l) % xs.len()];
                let inp = inputs(&io, lanes, |_, c, l| match c {
                    0 => x(l),
                    1 => y,
                    _ => 0.0,
                });
                let mut out = vec![0.0; 4 * lanes];
                k.run(&env.kernel_env(), &inp, &mut out, (1 << lanes) - 1)
                    .unwrap();
                for l in 0..lanes {
                    let got = |c| output(&io, &out, IoKind::Location(0), c, l, lanes);
                    let (uni, lane) = (got(0), got(2));
                    assert!(
                        same(uni, lane),
                        "q={q} pow({}, uniform {y}) = {uni}, per lane {lane}",
                        x(l)
                    );
                    if y == 40.0 {
                        assert!(same(got(1), lane), "q={q} pow({}, 40.0)", x(l));
                    }
                    if !(y.is_finite() && y != 0.0) {
                        let want = vitrail_kernel::math::pow(x(l), y);
                        assert!(
                            same(uni, want),
                            "q={q} pow({}, {y}) = {uni}, interpreter {want}",
                            x(l)
                        );
                    }
                }
            }
        }
    }
}
