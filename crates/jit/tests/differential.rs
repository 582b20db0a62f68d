//! Differential tests: the JIT against the reference interpreter (`vitrail-interp`) on the same
//! naga modules and random inputs, under 1, 2 and 4 quads per call (vertex: 4, 8, 16 lanes).
//! Tolerances are relative (to max(1, |reference|)) and per case: transcendental functions go
//! through the same `vitrail_kernel::math` helpers in both executors, so the remaining
//! differences come from operation order (dot products, matrix products, `normalize`).

#![allow(
    clippy::needless_range_loop,
    reason = "lane-indexed loops mirror the SoA layout"
)]

mod common;

use std::sync::Arc;

use common::*;
use vitrail_interp::InterpOptions;
use vitrail_jit::JitOptions;
use vitrail_kernel::texture::{
    BaseFormat, Image, MagFilter, MinFilter, SamplerParams, Texture, TextureTarget,
};
use vitrail_kernel::{BindingMap, FragmentKernel, IoKind, KernelEnv, TextureUnit, VertexKernel};

const QUADS: [usize; 3] = [1, 2, 4];

fn agree(jit: f32, reference: f32, tol: f32) -> bool {
    (jit.is_nan() && reference.is_nan())
        || jit == reference
        || (jit - reference).abs() <= tol * reference.abs().max(1.0)
}

fn compare_fs(
    what: &str,
    m: &naga::Module,
    info: &naga::valid::ModuleInfo,
    bindings: &BindingMap,
    env: &KernelEnv<'_>,
    tol: f32,
    seed: u64,
) {
    for q in QUADS {
        let jit = vitrail_jit::fragment_kernel(
            m,
            info,
            bindings,
            &JitOptions {
                quads: q,
                lanes: 16,
            },
        )
        .unwrap_or_else(|e| panic!("{what}: {e}"));
        let reference: Arc<dyn FragmentKernel> = vitrail_interp::fragment_kernel(
            m,
            info,
            bindings,
            &InterpOptions {
                lanes: 16,
                quads: q,
            },
        )
        .unwrap_or_else(|e| panic!("{what}: {e}"));
        assert_eq!(jit.io(), reference.io(), "{what}: interfaces differ");
        assert_eq!(jit.may_discard(), reference.may_discard(), "{what}");
        let io = jit.io().clone();
        let lanes = 4 * q;
        for round in 0..8u64 {
            let mut rng = Rng(seed ^ (round * 7919 + q as u64));
            let inp = inputs(&io, lanes, |kind, c, _| match kind {
                IoKind::FrontFacing => (rng_bit(seed, round, c)) as u8 as f32,
                _ => 0.0,
            });
            // Random varyings everywhere except gl_FrontFacing (0/1 above).
            let mut inp = inp;
            for (s, slot) in io.inputs.iter().enumerate() {
                if slot.kind == IoKind::FrontFacing {
                    continue;
                }
                for c in 0..4 {
                    for l in 0..lanes {
                        inp[vitrail_kernel::soa_index(s, c, l, lanes)] = rng.next_f32(-2.0, 2.0);
                    }
                }
            }
            let live = ((1u64 << lanes) - 1) as u32 & !(1 << (round as usize % lanes));
            let mut oj = vec![0.0; io.outputs.len() * 4 * lanes];
            let mut or = oj.clone();
            let aj = jit.run(env, &inp, &mut oj, live);
            let ar = reference.run(env, &inp, &mut or, live);
            assert_eq!(aj, ar, "{what} q={q} round {round}: surviving lanes");
            let Ok(alive) = ar else { continue };
            for (s, slot) in io.outputs.iter().enumerate() {
                for c in 0..slot.components as usize {
                    for l in (0..lanes).filter(|l| alive & (1 << l) != 0) {
                        let i = vitrail_kernel::soa_index(s, c, l, lanes);
                        assert!(
                            agree(oj[i], or[i], tol),
                            "{what} q={q} round {round} {:?}.{c} lane {l}: jit {} interp {}",
                            slot.kind,
                            oj[i],
                            or[i]
                        );
                    }
                }
            }
        }
    }
}

fn rng_bit(seed: u64, round: u64, c: usize) -> bool {
    (seed.wrapping_add(round * 31 + c as u64)).is_multiple_of(2)
}

fn compare_vs(
    what: &str,
    m: &naga::Module,
    info: &naga::valid::ModuleInfo,
    bindings: &BindingMap,
    env: &KernelEnv<'_>,
    tol: f32,
    seed: u64,
) {
    for lanes in [4, 8, 16] {
        let jit = vitrail_jit::vertex_kernel(m, info, bindings, &JitOptions { quads: 2, lanes })
            .unwrap_or_else(|e| panic!("{what}: {e}"));
        let reference: Arc<dyn VertexKernel> =
            vitrail_interp::vertex_kernel(m, info, bindings, &InterpOptions { lanes, quads: 1 })
                .unwrap_or_else(|e| panic!("{what}: {e}"));
        assert_eq!(jit.io(), reference.io(), "{what}: interfaces differ");
        let io = jit.io().clone();
        let mut rng = Rng(seed);
        let inp: Vec<f32> = (0..io.inputs.len() * 4 * lanes)
            .map(|_| rng.next_f32(-2.0, 2.0))
            .collect();
        let mut oj = vec![0.0; io.outputs.len() * 4 * lanes];
        let mut or = oj.clone();
        jit.run(env, &inp, &mut oj, lanes)
            .unwrap_or_else(|e| panic!("{what}: {e}"));
        reference
            .run(env, &inp, &mut or, lanes)
            .unwrap_or_else(|e| panic!("{what}: {e}"));
        for (s, slot) in io.outputs.iter().enumerate() {
            for c in 0..slot.components as usize {
                for l in 0..lanes {
                    let i = vitrail_kernel::soa_index(s, c, l, lanes);
                    assert!(
                        agree(oj[i], or[i], tol),
                        "{what} lanes={lanes} {:?}.{c} lane {l}: jit {} interp {}",
                        slot.kind,
                        oj[i],
                        or[i]
                    );
                }
            }
        }
    }
}

/// Built-in functions and operators, one fragment shader each: (expression, tolerance).
const EXPRESSIONS: &[(&str, f32)] = &[
    ("a + b * 2.0 - a.wzyx / (abs(b) + 1.0)", 1e-6),
    ("sin(a) + cos(b) + tan(a * 0.5)", 1e-6),
    (
        "asin(clamp(a, -1.0, 1.0)) + acos(clamp(b, -1.0, 1.0)) + atan(a) + atan(a, b)",
        1e-6,
    ),
    (
        "pow(abs(a) + 0.1, b) + exp(a) + exp2(b) + log(abs(a) + 0.5) + log2(abs(b) + 0.5)",
        1e-6,
    ),
    ("sinh(a * 0.5) + cosh(b * 0.5) + tanh(a)", 1e-6),
    ("sqrt(abs(a)) + inversesqrt(abs(b) + 0.1)", 1e-6),
    (
        "abs(a) + sign(b) + floor(a) + ceil(b) + fract(a * 3.0) + trunc(b * 2.0) + roundEven(a * 2.0)",
        1e-6,
    ),
    (
        "mod(a, b + 3.0) + min(a, b) + max(a, 0.5) + clamp(a, -0.5, 0.75) + clamp(b, -abs(a), abs(a))",
        1e-5,
    ),
    (
        "mix(a, b, 0.3) + mix(a, b, b) + step(0.2, a) + smoothstep(-1.0, 1.0, b)",
        1e-5,
    ),
    (
        "vec4(length(a), distance(a, b), dot(a, b), length(a.xyz))",
        1e-5,
    ),
    (
        "vec4(normalize(a.xyz), 0.0) + vec4(cross(a.xyz, b.xyz), 1.0)",
        1e-5,
    ),
    (
        "vec4(faceforward(a.xyz, b.xyz, a.zyx), 1.0) + vec4(reflect(a.xyz, normalize(b.xyz)), 0.0)",
        1e-5,
    ),
    (
        "vec4(refract(normalize(a.xyz), normalize(b.xyz), 0.7), 1.0)",
        1e-4,
    ),
    (
        "mat4(a, b, a.yzwx, b.wzyx) * a + b * mat4(b, a, a, b)",
        1e-5,
    ),
    (
        "vec4(transpose(mat3(a.xyz, b.xyz, a.zxy)) * b.xyz, determinant(mat3(a.xyz, b.xyz, a.zxy)))",
        1e-4,
    ),
    (
        "vec4(determinant(mat2(a.xy, b.xy)), determinant(mat4(a, b, a.yxwz, b.zwxy)), 0.0, 1.0)",
        1e-4,
    ),
    (
        "(mat3(a.xyz, b.xyz, a.zxy) * mat3(b.xyz, a.xyz, b.zxy))[1].xyzz + vec4(outerProduct(a.xy, b.xy)[1], 0.0, 0.0)",
        1e-5,
    ),
    (
        "vec4(greaterThan(a, b)) + vec4(lessThanEqual(a, b)) + vec4(any(greaterThan(a, b)), all(lessThan(a, b + 1.0)), 0.0, 0.0)",
        0.0,
    ),
    (
        "vec4(ivec4(a * 3.0) / ivec4(2) + ivec4(b * 4.0) % ivec4(3))",
        0.0,
    ),
    (
        "inverse(mat4(a, b, a.yzwx, b.wzyx) + mat4(3.0)) * a + vec4(inverse(mat3(a.xyz, b.xyz, a.zxy) + mat3(3.0))[2], inverse(mat2(a.xy, b.xy))[1].y)",
        1e-5,
    ),
    (
        "vec4(ivec4(a * 1000.0) << ivec4(b * 20.0 + 40.0)) + vec4(ivec4(a * 1000.0) >> ivec4(b * 20.0 + 40.0)) + vec4(uvec4(ivec4(a * 1000.0)) >> uvec4(b * 20.0 + 40.0))",
        0.0,
    ),
    ("radians(a) + degrees(b)", 1e-6),
    ("a.x > b.x ? a : b", 0.0),
    (
        "(a.x > 0.0 && b.y < 0.5) || !(a.z > b.z) ? vec4(1.0) : vec4(-1.0)",
        0.0,
    ),
    ("dFdx(a) + dFdy(b) + fwidth(a * b)", 1e-6),
    ("gl_FragCoord + vec4(gl_FrontFacing ? 1.0 : 0.0)", 0.0),
];

#[test]
fn builtin_functions_match_the_interpreter() {
    let env = Env::new(Vec::new());
    for (i, (expr, tol)) in EXPRESSIONS.iter().enumerate() {
        let src = format!(
            "#version 450
layout(location = 0) in vec4 a;
layout(location = 1) in vec4 b;
layout(location = 0) out vec4 o;
void main() {{ o = vec4({expr}); }}"
        );
        let (m, info) = parse(&src, naga::ShaderStage::Fragment);
        compare_fs(
            expr,
            &m,
            &info,
            &BindingMap::default(),
            &env.kernel_env(),
            *tol,
            100 + i as u64,
        );
    }
}

/// Control flow: masks, loops, calls, discard (exact agreement expected).
const PROGRAMS: &[&str] = &[
    "void main() { if (a.x > 0.0) { o = a; if (a.y > 0.0) discard; } else { o = b; } o.w += 1.0; }",
    "void main() { float s = 0.0; for (int i = 0; i < int(a.x * 4.0 + 8.0); i++) { if (i == int(b.x * 3.0 + 5.0)) break; if (i % 3 == 1) continue; s += float(i) * a.y; } o = vec4(s); }",
    "float f(float x) { if (x < 0.0) return -x; for (int i = 0; i < 4; i++) { x *= 1.5; if (x > 3.0) return x; } return x + 10.0; }
     void main() { o = vec4(f(a.x), f(a.y), f(b.z), f(b.w)); }",
    "void g(inout vec4 p, out float k) { p = p.yzwx * 2.0; k = p.x; if (p.y > 0.0) discard; }
     void main() { vec4 p = a; float k; g(p, k); o = p + vec4(k); }",
    "void main() { float arr[4] = float[4](a.x, a.y, b.x, b.y); int i = int(abs(b.z) * 3.0); arr[i] = 9.0; o = vec4(arr[0], arr[1], arr[2], arr[3]) + vec4(arr[int(a.w * 2.0 + 2.0)]); }",
    "void main() { float s = 0.0; for (int i = 0; i < 5; i++) { switch (int(a.x * 3.0 + 3.0) + i) { case 1: s += a.y; case 2: s += 2.0; break; default: if (b.x > 0.0) continue; s -= 1.0; case 5: s *= 1.5; break; case 6: if (b.y > 0.0) break; discard; } s += 0.5; } o = vec4(s); }",
    "void main() { vec4 v = vec4(0.0); int j = 0; while (true) { j++; v += a * float(j); if (v.x > 3.0 || j > 10) break; } do { v.y -= 1.0; } while (v.y > b.y); o = v; }",
];

/// Uniform vs divergent control flow (the uniformity analysis decides which loops and `if`s are
/// plain): exact agreement expected.
const UNIFORMITY_PROGRAMS: &[&str] = &[
    // Uniform loop with a uniform break and a uniform continue.
    "void main() { float s = 0.0; for (int i = 0; i < 10; i++) { if (i == 7) break; if (i % 3 == 1) continue; s += a.x * float(i); } o = vec4(s, a.y, b.x, 1.0); }",
    // The same loop made divergent by a varying break.
    "void main() { float s = 0.0; for (int i = 0; i < 10; i++) { if (a.x * 4.0 + 4.0 < float(i)) break; if (i % 3 == 1) continue; s += b.x * float(i); } o = vec4(s); }",
    // A uniform if (on the loop counter) inside a divergent if.
    "void main() { float s = 0.0; if (a.x > 0.0) { for (int i = 0; i < 4; i++) { if (i == 2) { s += a.y; } else { s -= 1.0; } } } else { s = b.z; } o = vec4(s); }",
    // A local assigned in a divergent branch, then the bound of a loop.
    "void main() { int n = 3; if (a.x > 0.0) n = 6; float s = 0.0; for (int i = 0; i < n; i++) s += b.x + float(i); o = vec4(s, float(n), 0.0, 1.0); }",
    // Nested uniform loops, the inner one left early by a uniform break.
    "void main() { float s = 0.0; for (int i = 0; i < 4; i++) { for (int j = 0; j < 4; j++) { if (j > i) break; s += a.x * float(i * j + 1); } } o = vec4(s); }",
    // A discard in a uniform-bound loop makes it divergent.
    "void main() { float s = 0.0; for (int i = 0; i < 4; i++) { if (a.x > float(i) * 0.5) discard; s += 1.0; } o = vec4(s); }",
    // One function, called with a uniform and with a varying loop bound.
    "float f(int n) { float s = 0.0; for (int i = 0; i < n; i++) s += 1.5 * float(i); return s; }
     void main() { o = vec4(f(3), f(int(a.x * 3.0 + 3.0)), f(5) + a.y, 1.0); }",
    // Derivatives of a value computed from uniform locals in a function called under a
    // divergent if (inactive lanes keep what the masked code gives them).
    "float g(float x) { float t = 2.0; for (int i = 0; i < 2; i++) t *= 1.5; return dFdx(t) + dFdy(t * 2.0 + x); }
     void main() { float r = 0.0; if (a.x > 0.0) r = g(a.y); o = vec4(r, dFdx(a.z), 0.0, 1.0); }",
    // A discard, then a uniform loop and a derivative of what it computes.
    "void main() { if (a.x > 0.5) discard; float t = 1.0; for (int i = 0; i < 3; i++) t += 0.5; o = vec4(dFdx(t * a.y), dFdy(a.y * t + t), t, 1.0); }",
    // A switch (masked) inside a uniform loop, with a continue that targets the loop.
    "void main() { float s = 0.0; for (int i = 0; i < 6; i++) { switch (i) { case 1: s += a.x; break; case 2: continue; default: s += 1.0; } s *= 1.25; } o = vec4(s); }",
    // An infinite-looking uniform loop left by a uniform break, with a uniform select.
    "void main() { int k = 0; float s = 0.0; while (true) { k += 2; s += (k > 4 ? a.x : b.x); if (k >= 10) break; } o = vec4(s, float(k), 0.0, 1.0); }",
    // A do-while with a uniform exit condition; integer arithmetic on uniform scalars.
    "void main() { int k = 17; int m = 0; do { m += k / 3 + k % 4 - (k << 1) + (k >> 2); k -= 3; } while (k > 0); o = vec4(float(m), a.x, b.y, 1.0); }",
    // A uniform early return inside a loop of a called function (the loop stays masked).
    "float h(float x) { for (int i = 0; i < 8; i++) { if (i == 5) return x + float(i); x *= 0.5; } return -1.0; }
     void main() { o = vec4(h(a.x), h(b.y), 0.0, 1.0); }",
];

#[test]
fn uniform_and_divergent_control_flow_match_the_interpreter() {
    let env = Env::new(Vec::new());
    for (i, body) in UNIFORMITY_PROGRAMS.iter().enumerate() {
        let src = format!(
            "#version 450
layout(location = 0) in vec4 a;
layout(location = 1) in vec4 b;
layout(location = 0) out vec4 o;
{body}"
        );
        let (m, info) = parse(&src, naga::ShaderStage::Fragment);
        compare_fs(
            body,
            &m,
            &info,
            &BindingMap::default(),
            &env.kernel_env(),
            0.0,
            1500 + i as u64,
        );
    }
}

/// A call tree of 510 calls under `f8`: more than the inline budget, so `f8` (and functions
/// calling it) run out of line. `f0` is the leaf.
fn explosion(f0: &str) -> String {
    let mut s = String::from(f0);
    for k in 1..=8 {
        s.push_str(&format!(
            "\nfloat f{k}(float x) {{ return f{j}(x) + f{j}(x * 2.0); }}",
            j = k - 1
        ));
    }
    s
}

#[test]
fn out_of_line_calls_match_the_interpreter() {
    let env = Env::new(Vec::new());
    let leaf = "float f0(float x) { if (x > 1.0) return x * 0.5; return x * 1.5 + dFdx(x); }";
    let programs = [
        // Derivatives, early returns and an inout argument in out-of-line code, called under a
        // divergent if and unconditionally.
        format!(
            "{}
float g(vec4 p, inout float acc) {{
    if (p.y > 0.8) return -1.0;
    float r = f8(p.x * 0.01);
    acc += dFdy(r) + r;
    for (int i = 0; i < 3; i++) {{ if (p.w > float(i) - 1.0) break; acc += 1.0; }}
    return dFdx(r * p.w);
}}
void main() {{ float acc = a.w; float r = 0.0; if (b.x > -0.5) r = g(a, acc); o = vec4(r, acc, g(b, acc), f8(b.z)); }}",
            explosion(leaf)
        ),
        // A discard inside an out-of-line function, then more work in the caller.
        format!(
            "{}
float h(float x) {{ float r = f8(x * 0.01); if (r > 150.0) discard; return r + dFdx(r); }}
void main() {{ float s = h(a.x); if (a.y > 0.0) s += h(b.y); o = vec4(s, dFdy(s), a.z, 1.0); }}",
            explosion(leaf)
        ),
    ];
    for (i, body) in programs.iter().enumerate() {
        let src = format!(
            "#version 450
layout(location = 0) in vec4 a;
layout(location = 1) in vec4 b;
layout(location = 0) out vec4 o;
{body}"
        );
        let (m, info) = parse(&src, naga::ShaderStage::Fragment);
        let clif =
            vitrail_jit::dump_clif(&m, &info, &BindingMap::default(), &JitOptions::default())
                .expect("clif");
        assert!(
            clif.contains("call fn"),
            "program {i} is called out of line"
        );
        if i == 1 {
            // The discard in `h` must split the lanes (else the comparison proves little).
            let k = vitrail_jit::fragment_kernel(
                &m,
                &info,
                &BindingMap::default(),
                &JitOptions::default(),
            )
            .expect("compile");
            let io = k.io().clone();
            let mut rng = Rng(77);
            let inp: Vec<f32> = (0..io.inputs.len() * 32)
                .map(|_| rng.next_f32(-2.0, 2.0))
                .collect();
            let mut out = vec![0.0; io.outputs.len() * 32];
            let alive = k.run(&env.kernel_env(), &inp, &mut out, 0xFF).expect("run");
            assert!(
                alive != 0 && alive != 0xFF,
                "alive {alive:#x} {:?}",
                &out[..8]
            );
        }
        compare_fs(
            &format!("out-of-line program {i}"),
            &m,
            &info,
            &BindingMap::default(),
            &env.kernel_env(),
            0.0,
            2500 + i as u64,
        );
    }
    // Vertex stage: a private global written by out-of-line functions.
    let mut tree = String::from("void v0(float x) { acc = acc * 0.5 + vec4(x, -x, x * x, 1.0); }");
    for k in 1..=8 {
        tree.push_str(&format!(
            "\nvoid v{k}(float x) {{ v{j}(x); v{j}(x + 0.25); }}",
            j = k - 1
        ));
    }
    let src = format!(
        "#version 450
layout(location = 0) in vec4 a;
layout(location = 0) out vec4 o;
vec4 acc = vec4(0.0);
{tree}
void main() {{ v8(a.x); o = acc; v2(a.y); gl_Position = acc + a; }}"
    );
    let (m, info) = parse(&src, naga::ShaderStage::Vertex);
    compare_vs(
        "out-of-line vertex functions",
        &m,
        &info,
        &BindingMap::default(),
        &env.kernel_env(),
        0.0,
        2600,
    );
}

#[test]
fn texture_lookups_in_out_of_line_functions_match_the_interpreter() {
    // GLSL 1.10 through the linker: a sampler passed to a function that runs out of line.
    let mut fs = String::from(
        "uniform sampler2D tex;
varying vec4 c;
float f0(float x) { return x * 1.5 + 0.25; }",
    );
    for k in 1..=8 {
        fs.push_str(&format!(
            "\nfloat f{k}(float x) {{ return f{j}(x) + f{j}(x * 0.5); }}",
            j = k - 1
        ));
    }
    fs.push_str(
        "\nvec4 look(sampler2D s, vec2 uv) { float w = f8(uv.x) * 0.002; if (uv.y > 0.9) discard; return texture2D(s, uv + vec2(w, 0.0)) + texture2D(s, uv * 2.0, 0.5) * w; }
void main() { gl_FragColor = look(tex, c.xy) + (c.z > 0.0 ? look(tex, c.zw) : vec4(0.0)); }",
    );
    let vs = "varying vec4 c; void main() { c = gl_Vertex; gl_Position = gl_Vertex; }";
    let unit = |name: &str, text: &str| vitrail_glsl::SourceUnit {
        name: name.into(),
        text: text.into(),
    };
    let prog = vitrail_glsl::link_program(
        &[unit("t.vert", vs)],
        &[unit("t.frag", &fs)],
        &vitrail_glsl::Options::default(),
    )
    .unwrap_or_else(|d| panic!("{d:?}"));
    let itf = &prog.interface;
    let uniforms = vec![0u8; (itf.arena_size as usize).max(16)];
    let mut env = Env::new(uniforms);
    env.units = vec![TextureUnit {
        tex_2d: Some(checker_texture(3)),
        ..TextureUnit::default()
    }];
    let (m, info) = (&prog.fragment.module, &prog.fragment.info);
    let clif =
        vitrail_jit::dump_clif(m, info, &itf.bindings, &JitOptions::default()).expect("clif");
    assert!(clif.contains("call fn"), "look() runs out of line");
    compare_fs(
        "texture lookups out of line",
        m,
        info,
        &itf.bindings,
        &env.kernel_env(),
        1e-6,
        2700,
    );
}

#[test]
fn control_flow_matches_the_interpreter() {
    let env = Env::new(Vec::new());
    for (i, body) in PROGRAMS.iter().enumerate() {
        let src = format!(
            "#version 450
layout(location = 0) in vec4 a;
layout(location = 1) in vec4 b;
layout(location = 0) out vec4 o;
{body}"
        );
        let (m, info) = parse(&src, naga::ShaderStage::Fragment);
        compare_fs(
            body,
            &m,
            &info,
            &BindingMap::default(),
            &env.kernel_env(),
            1e-6,
            500 + i as u64,
        );
    }
}

fn checker_texture(seed: u64) -> Arc<Texture> {
    let mut rng = Rng(seed);
    let texels = (0..16)
        .map(|_| {
            [
                rng.next_f32(0.0, 1.0),
                rng.next_f32(0.0, 1.0),
                rng.next_f32(0.0, 1.0),
                1.0,
            ]
        })
        .collect();
    Arc::new(Texture {
        target: TextureTarget::D2,
        format: BaseFormat::Rgba,
        faces: vec![vec![Some(Image {
            width: 4,
            height: 4,
            depth: 1,
            texels,
        })]],
        params: SamplerParams {
            min_filter: MinFilter::Linear,
            mag_filter: MagFilter::Linear,
            ..SamplerParams::default()
        },
    })
}

fn random_legacy(env: &mut Env, seed: u64) {
    let mut rng = Rng(seed);
    let mut mat = || {
        let mut m = [[0f32; 4]; 4];
        for (c, col) in m.iter_mut().enumerate() {
            for (r, x) in col.iter_mut().enumerate() {
                *x = rng.next_f32(-1.0, 1.0) + if c == r { 2.0 } else { 0.0 };
            }
        }
        m
    };
    let l = &mut env.legacy;
    l.model_view_matrix = mat();
    l.projection_matrix = mat();
    l.model_view_projection_matrix = mat();
    let n = mat();
    l.normal_matrix = [n[0], n[1], n[2]];
    let mut rng = Rng(seed + 1);
    let mut v4 = || {
        [
            rng.next_f32(0.0, 1.0),
            rng.next_f32(0.0, 1.0),
            rng.next_f32(0.0, 1.0),
            rng.next_f32(0.0, 1.0),
        ]
    };
    l.light_source[0].position = v4();
    l.light_source[0].diffuse = v4();
    l.light_source[0].specular = v4();
    l.front_material.diffuse = v4();
    l.front_material.specular = v4();
    l.front_material.shininess = 12.0;
}

#[test]
fn course_shaders_match_the_interpreter() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../shaders/course/");
    let mut stems: Vec<String> = std::fs::read_dir(dir)
        .expect("shaders/course")
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter_map(|n| n.strip_suffix(".vert").map(str::to_string))
        .collect();
    stems.sort();
    assert!(stems.len() >= 5, "course shaders found: {stems:?}");
    for (i, stem) in stems.iter().enumerate() {
        let unit = |ext: &str| vitrail_glsl::SourceUnit {
            name: format!("{stem}.{ext}"),
            text: std::fs::read_to_string(format!("{dir}{stem}.{ext}")).expect("shader file"),
        };
        let prog = vitrail_glsl::link_program(
            &[unit("vert")],
            &[unit("frag")],
            &vitrail_glsl::Options::default(),
        )
        .unwrap_or_else(|d| panic!("{stem}: {d:?}"));
        let itf = &prog.interface;
        let mut rng = Rng(900 + i as u64);
        let mut uniforms = vec![0u8; (itf.arena_size as usize).max(16)];
        for chunk in uniforms.chunks_exact_mut(4) {
            chunk.copy_from_slice(&rng.next_f32(-1.0, 1.0).to_le_bytes());
        }
        let mut unit_no = 0i32;
        for u in &itf.uniforms {
            if matches!(u.ty, vitrail_glsl::GlslType::Sampler(_)) {
                let o = u.offset as usize;
                uniforms[o..o + 4].copy_from_slice(&unit_no.to_le_bytes());
                unit_no += 1;
            }
        }
        let mut env = Env::new(uniforms);
        random_legacy(&mut env, 1000 + i as u64);
        env.units = (0..2)
            .map(|k| TextureUnit {
                tex_2d: Some(checker_texture(k)),
                ..TextureUnit::default()
            })
            .collect();
        let b = &itf.bindings;
        compare_vs(
            &format!("{stem}.vert"),
            &prog.vertex.module,
            &prog.vertex.info,
            b,
            &env.kernel_env(),
            1e-5,
            7 + i as u64,
        );
        compare_fs(
            &format!("{stem}.frag"),
            &prog.fragment.module,
            &prog.fragment.info,
            b,
            &env.kernel_env(),
            1e-4,
            70 + i as u64,
        );
    }
}
