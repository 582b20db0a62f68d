//! Language semantics under SIMT masks: derivatives over a quad, divergent control flow,
//! discard, functions with out/inout, structs, arrays, matrices, clamped indexing, loop budget.
//! Expected values are computed here in Rust from the GLSL semantics, lane by lane.

#![allow(
    clippy::needless_range_loop,
    reason = "lane-indexed loops mirror the SoA layout"
)]

mod common;

use common::*;
use vitrail_kernel::{IoKind, KernelError};

const HEAD: &str = "#version 450
layout(location=16) in vec4 v;
layout(location=0) out vec4 o;
";

/// Run a fragment shader body on one quad with per-lane `v`, all lanes live.
fn quad(body: &str, v: [[f32; 4]; 4]) -> ([[f32; 4]; 4], u32) {
    quad_env(body, v, &Env::default(), &arena(&[(1, 0)])).unwrap()
}

fn quad_env(
    body: &str,
    v: [[f32; 4]; 4],
    env: &Env,
    bindings: &vitrail_kernel::BindingMap,
) -> Result<([[f32; 4]; 4], u32), KernelError> {
    let k = fs(&format!("{HEAD}{body}"), bindings);
    let (out, survive) = run_fs(&*k, env, &[(IoKind::Location(16), v.to_vec())], 0xF)?;
    let o = out.get(IoKind::Location(0));
    Ok(([o[0], o[1], o[2], o[3]], survive))
}

fn lanes_x(xs: [f32; 4]) -> [[f32; 4]; 4] {
    xs.map(|x| [x, 0.0, 0.0, 0.0])
}

#[test]
fn derivatives_over_a_quad() {
    let src = "#version 450
layout(location=0) out vec4 o;
layout(location=1) out vec4 p;
void main() {
    float x = gl_FragCoord.x; float y = gl_FragCoord.y;
    o = vec4(dFdx(x), dFdy(y), dFdx(y), dFdy(x));
    p = vec4(dFdx(x * y), dFdy(x * y), dFdx(x * x), fwidth(x * y));
}";
    let k = fs(src, &arena(&[]));
    let (x0, y0) = (10.0f32, 20.0f32);
    let (out, _) = run_fs(
        &*k,
        &Env::default(),
        &[(IoKind::FragCoord, quad_coords(x0, y0))],
        0xF,
    )
    .unwrap();
    for l in 0..4 {
        let x = x0 + 0.5 + (l & 1) as f32;
        let y = y0 + 0.5 + (l >> 1) as f32;
        let _ = x;
        assert_eq!(
            out.get(IoKind::Location(0))[l],
            [1.0, 1.0, 0.0, 0.0],
            "lane {l}"
        );
        // d(xy)/dx over the pair = y of the lane's row; d(xy)/dy = x of the lane's column.
        let xcol = x0 + 0.5 + (l & 1) as f32;
        let d_xx = (x0 + 1.5) * (x0 + 1.5) - (x0 + 0.5) * (x0 + 0.5);
        assert_eq!(
            out.get(IoKind::Location(1))[l],
            [y, xcol, d_xx, y.abs() + xcol.abs()],
            "lane {l}"
        );
    }
}

#[test]
fn derivative_inside_divergent_branch_sees_inactive_lanes() {
    // Lanes 0 and 3 take the branch; their neighbours still computed `t` (helper semantics).
    let body = "void main() { float t = v.x * v.x; o = vec4(0.0); if (v.y > 0.5) { o = vec4(dFdx(t), dFdy(t), 0.0, 0.0); } }";
    let v = [
        [1.0, 1.0, 0.0, 0.0],
        [2.0, 0.0, 0.0, 0.0],
        [3.0, 0.0, 0.0, 0.0],
        [5.0, 1.0, 0.0, 0.0],
    ];
    let (o, _) = quad(body, v);
    assert_eq!(o[0], [4.0 - 1.0, 9.0 - 1.0, 0.0, 0.0]);
    assert_eq!(o[1], [0.0; 4]);
    assert_eq!(o[2], [0.0; 4]);
    assert_eq!(o[3], [25.0 - 9.0, 25.0 - 4.0, 0.0, 0.0]);
}

#[test]
fn divergent_if_else() {
    let body = "void main() { if (v.x > 0.5) { o = vec4(1.0, v.x, 0.0, 0.0); } else if (v.x > -0.5) { o = vec4(2.0); } else { o = vec4(3.0); } }";
    let (o, _) = quad(body, lanes_x([1.0, 0.0, -1.0, 2.0]));
    assert_eq!(
        o,
        [
            [1.0, 1.0, 0.0, 0.0],
            [2.0; 4],
            [3.0; 4],
            [1.0, 2.0, 0.0, 0.0]
        ]
    );
}

#[test]
fn loops_with_break_and_continue() {
    let body = "void main() {
        float s = 0.0; int n = 0;
        for (int i = 0; i < 10; i++) {
            if (i == int(v.x)) continue;
            if (i > int(v.y)) break;
            s += float(i); n++;
        }
        int j = 0; float w = 0.0;
        while (j < int(v.z)) { j++; w += 2.0; }
        int d = 0;
        do { d++; } while (d < int(v.w));
        o = vec4(s, float(n), w, float(d));
    }";
    let v = [
        [2.0, 5.0, 0.0, 0.0],
        [-1.0, 9.0, 3.0, 4.0],
        [0.0, 0.0, 1.0, 1.0],
        [7.0, 3.0, 6.0, 2.0],
    ];
    let (o, _) = quad(body, v);
    for (l, vl) in v.iter().enumerate() {
        let (skip, stop) = (vl[0] as i32, vl[1] as i32);
        let (mut s, mut n) = (0.0f32, 0);
        for i in 0..10 {
            if i == skip {
                continue;
            }
            if i > stop {
                break;
            }
            s += i as f32;
            n += 1;
        }
        let w = 2.0 * (vl[2] as i32).max(0) as f32;
        let d = (vl[3] as i32).max(1) as f32;
        assert_eq!(o[l], [s, n as f32, w, d], "lane {l}");
    }
}

#[test]
fn nested_loops_and_early_returns() {
    let body = "
    float f(float x) { if (x > 2.0) return 10.0; for (int i = 0; i < 4; i++) { if (float(i) >= x) return float(i) * 100.0; } return -1.0; }
    void main() {
        o = vec4(f(v.x), 0.0, 0.0, 0.0);
        if (v.y > 0.5) { o.y = 7.0; return; }
        float acc = 0.0;
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++) {
                if (j > i) break;
                if (float(i + j) == v.z) continue;
                acc += 1.0;
            }
        }
        o.z = acc;
    }";
    let v = [
        [3.0, 0.0, 2.0, 0.0],
        [1.5, 1.0, 0.0, 0.0],
        [0.0, 0.0, -1.0, 0.0],
        [-1.0, 0.0, 1.0, 0.0],
    ];
    let (o, _) = quad(body, v);
    let f = |x: f32| -> f32 {
        if x > 2.0 {
            return 10.0;
        }
        for i in 0..4 {
            if i as f32 >= x {
                return i as f32 * 100.0;
            }
        }
        -1.0
    };
    for (l, vl) in v.iter().enumerate() {
        assert_eq!(o[l][0], f(vl[0]), "lane {l} f");
        if vl[1] > 0.5 {
            assert_eq!(o[l][1], 7.0);
            assert_eq!(o[l][2], 0.0, "returned lane must not run the loop");
            continue;
        }
        let mut acc = 0.0;
        for i in 0..3 {
            for j in 0..3 {
                if j > i {
                    break;
                }
                if (i + j) as f32 == vl[2] {
                    continue;
                }
                acc += 1.0;
            }
        }
        assert_eq!(o[l][2], acc, "lane {l} acc");
    }
}

#[test]
fn discard_removes_lanes_and_keeps_others() {
    let body = "void helper(float x) { if (x > 2.5) discard; }
    void main() { o = vec4(1.0); if (v.x > 1.5 && v.x < 2.5) discard; helper(v.x); o = vec4(v.x); }";
    let k = fs(&format!("{HEAD}{body}"), &arena(&[]));
    assert!(k.may_discard());
    assert!(!k.writes_depth());
    let (out, survive) = run_fs(
        &*k,
        &Env::default(),
        &[(IoKind::Location(16), lanes_x([0.0, 2.0, 1.0, 3.0]).to_vec())],
        0b1011,
    )
    .unwrap();
    // Lane 1 discarded in main, lane 3 in helper, lane 2 not live.
    assert_eq!(survive, 0b0001);
    assert_eq!(out.get(IoKind::Location(0))[0], [0.0; 4]);
}

#[test]
fn switch_with_fallthrough_and_default() {
    let body = "void main() { int s = int(v.x); float r = 0.0;
        switch (s) { case 0: r += 1.0; case 1: r += 10.0; break; case 2: r = 5.0; break; default: r = -1.0; }
        o = vec4(r); }";
    let (o, _) = quad(body, lanes_x([0.0, 1.0, 2.0, 9.0]));
    assert_eq!(
        [o[0][0], o[1][0], o[2][0], o[3][0]],
        [11.0, 10.0, 5.0, -1.0]
    );
}

#[test]
fn out_and_inout_parameters() {
    let body = "struct S { vec3 a; float b[2]; };
    void f(inout float x, out vec2 y, inout S s) { x = x * 2.0; y = vec2(x, -x); s.b[1] += x; s.a.y = 4.0; }
    void main() { float x = v.x; vec2 y; S s; s.a = vec3(1.0); s.b[0] = 0.5; s.b[1] = 1.0;
        f(x, y, s); o = vec4(x, y.y, s.b[1], s.a.y + s.b[0]); }";
    let (o, _) = quad(body, lanes_x([1.0, -2.0, 0.0, 3.5]));
    for (l, x) in [1.0f32, -2.0, 0.0, 3.5].iter().enumerate() {
        assert_eq!(o[l], [2.0 * x, -2.0 * x, 1.0 + 2.0 * x, 4.5]);
    }
}

#[test]
fn out_of_range_dynamic_indices_are_clamped() {
    let body = "layout(binding=1) uniform vec4 u[3];
    void main() {
        int i = int(v.x);
        float arr[4] = float[4](1.0, 2.0, 3.0, 4.0);
        float r = arr[i];
        arr[i] = 9.0;
        vec4 w = vec4(10.0, 20.0, 30.0, 40.0);
        w[i] = -1.0;
        o = vec4(r, arr[0] + arr[3] * 100.0, u[i].y, w.x + w.w);
    }";
    let mut env = Env::default();
    // std140: vec4 array stride 16; u[k].y = 100 k + 1.
    for kk in 0..3 {
        env.put_f32(16 * kk, &[0.0, 100.0 * kk as f32 + 1.0, 0.0, 0.0]);
    }
    let (o, _) = quad_env(
        body,
        lanes_x([-3.0, 7.0, 1.0, 3.0]),
        &env,
        &arena(&[(1, 0)]),
    )
    .unwrap();
    // Lane 0: i=-3 → 0; lane 1: i=7 → 3; lane 2: i=1; lane 3: i=3.
    assert_eq!(o[0], [1.0, 9.0 + 400.0, 1.0, -1.0 + 40.0]);
    assert_eq!(o[1], [4.0, 1.0 + 900.0, 201.0, 10.0 - 1.0]);
    assert_eq!(o[2], [2.0, 1.0 + 400.0, 101.0, 50.0]);
    assert_eq!(o[3], [4.0, 1.0 + 900.0, 201.0, 10.0 - 1.0]);
}

#[test]
fn infinite_loop_stops_with_loop_budget() {
    let body = "void main() { float x = 0.0; while (true) { if (v.x > 100.0) break; x += 1.0; } o = vec4(x); }";
    let env = Env {
        loop_budget: 10_000,
        ..Env::default()
    };
    let t = std::time::Instant::now();
    let r = quad_env(body, lanes_x([0.0; 4]), &env, &arena(&[]));
    assert_eq!(r.unwrap_err(), KernelError::LoopBudget);
    assert!(
        t.elapsed().as_secs_f64() < 2.0,
        "budget should stop the loop quickly"
    );
    // The same shader with a lane that leaves: others still hit the budget.
    let r = quad_env(body, lanes_x([200.0, 0.0, 200.0, 200.0]), &env, &arena(&[]));
    assert_eq!(r.unwrap_err(), KernelError::LoopBudget);
    // All lanes leave: no error.
    let (o, _) = quad_env(body, lanes_x([200.0; 4]), &env, &arena(&[])).unwrap();
    assert_eq!(o[0], [0.0; 4]);
}

#[test]
fn arena_structs_follow_std140() {
    let body = "struct L { vec3 p; float k; vec2 q; mat3 m; };
    layout(binding=1) uniform L lu;
    layout(binding=2) uniform float after;
    void main() { o = vec4(lu.p.z, lu.k, lu.q.y, lu.m[2][1] + after * 1000.0); }";
    let mut env = Env::default();
    // std140: p at 0, k at 12, q at 16, m at 32 (columns at 32, 48, 64); struct size 80.
    env.put_f32(0, &[1.0, 2.0, 3.0]);
    env.put_f32(12, &[4.0]);
    env.put_f32(16, &[5.0, 6.0]);
    env.put_f32(64, &[7.0, 8.0, 9.0]);
    env.put_f32(96, &[0.5]);
    let (o, _) = quad_env(body, lanes_x([0.0; 4]), &env, &arena(&[(1, 0), (2, 96)])).unwrap();
    assert_eq!(o[0], [3.0, 4.0, 6.0, 8.0 + 500.0]);
}

fn mat_mul(a: &[[f32; 4]; 4], b: &[[f32; 4]; 4]) -> [[f32; 4]; 4] {
    let mut r = [[0.0; 4]; 4];
    for (j, col) in r.iter_mut().enumerate() {
        for (i, x) in col.iter_mut().enumerate() {
            *x = (0..4).map(|k| a[k][i] * b[j][k]).sum();
        }
    }
    r
}

#[test]
fn matrix_products_and_functions() {
    let body = "layout(binding=1) uniform mat4 A; layout(binding=2) uniform mat4 B;
    layout(location=1) out vec4 p; layout(location=2) out vec4 q; layout(location=3) out vec4 r;
    void main() {
        mat4 C = A * B;
        o = C[2];
        p = A * v;
        q = v * A;
        mat2 m = mat2(v.x, v.y, v.z, v.w);
        mat2 mi = inverse(m);
        r = vec4(determinant(m), (mi * m)[0][0], transpose(A)[1][2], outerProduct(v.xy, v.zw)[1][0]);
    }";
    let (a, b): ([[f32; 4]; 4], [[f32; 4]; 4]) = (
        [
            [1.0, 2.0, 0.0, 1.0],
            [0.0, 1.0, 3.0, 0.0],
            [2.0, 0.0, 1.0, 1.0],
            [0.0, 1.0, 0.0, 2.0],
        ],
        [
            [0.5, 0.0, 1.0, 0.0],
            [1.0, 2.0, 0.0, 1.0],
            [0.0, 1.0, 1.0, 3.0],
            [2.0, 0.0, 0.0, 1.0],
        ],
    );
    let mut env = Env::default();
    for c in 0..4 {
        env.put_f32(16 * c, &a[c]);
        env.put_f32(64 + 16 * c, &b[c]);
    }
    let v = [
        [1.0, 2.0, 3.0, 4.0],
        [2.0, 0.0, 1.0, 3.0],
        [-1.0, 1.0, 1.0, 1.0],
        [0.5, 0.25, 2.0, 4.0],
    ];
    let k = fs(&format!("{HEAD}{body}"), &arena(&[(1, 0), (2, 64)]));
    let (out, _) = run_fs(&*k, &env, &[(IoKind::Location(16), v.to_vec())], 0xF).unwrap();
    let c = mat_mul(&a, &b);
    for l in 0..4 {
        let vl = v[l];
        assert_eq!(out.get(IoKind::Location(0))[l], c[2]);
        let av: [f32; 4] = [0, 1, 2, 3].map(|i| (0..4).map(|k| a[k][i] * vl[k]).sum());
        let va: [f32; 4] = [0, 1, 2, 3].map(|j| (0..4).map(|k| vl[k] * a[j][k]).sum());
        assert_eq!(out.get(IoKind::Location(1))[l], av);
        assert_eq!(out.get(IoKind::Location(2))[l], va);
        let r = out.get(IoKind::Location(3))[l];
        let det = vl[0] * vl[3] - vl[2] * vl[1];
        assert_close(r[0], det as f64, 1e-6, "determinant");
        assert_close(r[1], 1.0, 1e-5, "inverse(m) * m");
        assert_eq!(r[2], a[2][1], "transpose");
        assert_eq!(r[3], vl[0] * vl[3], "outerProduct");
    }
}

#[test]
fn arrays_of_structs_and_constants() {
    let body = "struct P { vec2 a; int n; };
    const float K[3] = float[3](0.25, 0.5, 0.75);
    void main() {
        P ps[3];
        for (int i = 0; i < 3; i++) { ps[i].a = vec2(float(i), K[i]); ps[i].n = i * i; }
        int j = int(v.x);
        P sel = ps[j];
        o = vec4(sel.a, float(sel.n), K[j] * 4.0);
    }";
    let (o, _) = quad(body, lanes_x([0.0, 1.0, 2.0, 5.0]));
    let k = [0.25f32, 0.5, 0.75];
    for l in 0..4 {
        let j = l.min(2);
        assert_eq!(
            o[l],
            [j as f32, k[j], (j * j) as f32, k[j] * 4.0],
            "lane {l}"
        );
    }
}

#[test]
fn int_and_bool_conversions_and_operators() {
    let body = "void main() {
        int a = int(v.x); int b = int(v.y);
        int q = b != 0 ? a / b : 123;
        bool t = a > b;
        o = vec4(float(q), float(a % 3 == 0), float(t), float(int(-v.x)));
    }";
    let (o, _) = quad(
        body,
        [
            [7.0, 2.0, 0.0, 0.0],
            [-7.0, 2.0, 0.0, 0.0],
            [3.9, 0.0, 0.0, 0.0],
            [-2.5, -3.0, 0.0, 0.0],
        ],
    );
    assert_eq!(o[0], [3.0, 0.0, 1.0, -7.0]);
    assert_eq!(o[1], [-3.0, 0.0, 0.0, 7.0]);
    assert_eq!(o[2], [123.0, 1.0, 1.0, -3.0]);
    assert_eq!(o[3], [0.0, 0.0, 1.0, 2.0]);
}

#[test]
fn frag_depth_and_front_facing() {
    let src = "#version 450
layout(location=0) out vec4 o;
void main() { o = gl_FrontFacing ? vec4(1.0) : vec4(0.0); gl_FragDepth = gl_FragCoord.x * 0.01; }";
    let k = fs(src, &arena(&[]));
    assert!(k.writes_depth());
    let ff = vec![
        [1.0, 0.0, 0.0, 0.0],
        [0.0; 4],
        [1.0, 0.0, 0.0, 0.0],
        [0.0; 4],
    ];
    let (out, s) = run_fs(
        &*k,
        &Env::default(),
        &[
            (IoKind::FrontFacing, ff),
            (IoKind::FragCoord, quad_coords(0.0, 0.0)),
        ],
        0xF,
    )
    .unwrap();
    assert_eq!(s, 0xF);
    let o = out.get(IoKind::Location(0));
    assert_eq!([o[0][0], o[1][0], o[2][0], o[3][0]], [1.0, 0.0, 1.0, 0.0]);
    assert_eq!(out.get(IoKind::FragDepth)[1][0], 1.5 * 0.01);
}
