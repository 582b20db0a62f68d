//! Vertex kernels: legacy state block reads (IR offsets), built-in outputs, lane batches.

#![allow(
    clippy::needless_range_loop,
    reason = "lane-indexed loops mirror the SoA layout"
)]

mod common;

use common::*;
use vitrail_kernel::state::LEGACY_STATE_GLSL;
use vitrail_kernel::{BindingMap, BindingTarget, IoKind};

fn attr(loc: u32, c: usize, l: usize) -> f32 {
    Rng(3 + loc as u64 * 31 + c as u64 * 5 + l as u64 * 101).next_f32(-3.0, 3.0)
}

#[test]
fn legacy_matrices_and_lights_feed_position_and_varyings() {
    let src = format!(
        "#version 450
{LEGACY_STATE_GLSL}
layout(location = 0) in vec4 gl_Vertex;
layout(location = 2) in vec3 gl_Normal;
layout(location = 0) out vec4 gl_FrontColor;
void main() {{
    gl_Position = gl_ModelViewProjectionMatrix * gl_Vertex;
    vec3 n = gl_NormalMatrix * gl_Normal;
    int i = int(gl_Vertex.w);
    gl_FrontColor = gl_LightSource[i].diffuse * max(dot(n, vec3(0.0, 0.0, 1.0)), 0.0)
                  + vec4(gl_FrontMaterial.shininess);
    gl_PointSize = gl_Point.size;
}}"
    );
    let bindings = BindingMap {
        entries: vec![(0, BindingTarget::Legacy)],
    };
    for lanes in [4, 8, 16] {
        let k = vs(&src, &bindings, lanes);
        let io = k.io().clone();
        assert_eq!(io.input(IoKind::Location(0)), Some(0));
        assert_eq!(io.input(IoKind::Location(2)), Some(1));
        assert!(io.output(IoKind::Position).is_some() && io.output(IoKind::PointSize).is_some());
        let mut env = Env::new(Vec::new());
        let mut mvp = [[0f32; 4]; 4];
        for (c, col) in mvp.iter_mut().enumerate() {
            for (r, x) in col.iter_mut().enumerate() {
                *x = (c as f32 - r as f32) * 0.25 + if c == r { 1.0 } else { 0.0 };
            }
        }
        env.legacy.model_view_projection_matrix = mvp;
        env.legacy.normal_matrix = [
            [0.0, 2.0, 0.0, 0.0],
            [1.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 3.0, 0.0],
        ];
        for (i, light) in env.legacy.light_source.iter_mut().enumerate() {
            light.diffuse = [i as f32, 0.5, 0.25, 1.0];
        }
        env.legacy.front_material.shininess = 7.0;
        env.legacy.point.size = 4.5;
        let inp = inputs(&io, lanes, |kind, c, l| match kind {
            // w selects a light: values 0..=9 so that the index clamps at 7.
            IoKind::Location(0) if c == 3 => (l % 10) as f32,
            IoKind::Location(loc) => attr(loc, c, l),
            _ => 0.0,
        });
        let mut out = vec![0.0; io.outputs.len() * 4 * lanes];
        k.run(&env.kernel_env(), &inp, &mut out, lanes).unwrap();
        for l in 0..lanes {
            let v = [attr(0, 0, l), attr(0, 1, l), attr(0, 2, l), (l % 10) as f32];
            let n = [attr(2, 0, l), attr(2, 1, l), attr(2, 2, l)];
            for r in 0..4 {
                let want: f32 = (0..4).map(|c| mvp[c][r] * v[c]).sum();
                let got = output(&io, &out, IoKind::Position, r, l, lanes);
                assert!(
                    close(got, want, 1e-5),
                    "lanes={lanes} lane {l} row {r}: {got} vs {want}"
                );
            }
            let nz = 3.0 * n[2];
            let light = (l % 10).min(7);
            let diffuse = [light as f32, 0.5, 0.25, 1.0];
            for c in 0..4 {
                let want = diffuse[c] * nz.max(0.0) + 7.0;
                let got = output(&io, &out, IoKind::Location(0), c, l, lanes);
                assert!(
                    close(got, want, 1e-5),
                    "lanes={lanes} lane {l} colour {c}: {got} vs {want}"
                );
            }
            assert_eq!(output(&io, &out, IoKind::PointSize, 0, l, lanes), 4.5);
        }
    }
}

#[test]
fn arena_struct_and_array_layout_is_std140() {
    // struct S { vec3 a; float b; vec2 c; } at 0: a 0, b 12, c 16, size 32; s.c at 16.
    // float w[2] at 32: stride 16. vec2 z at 64.
    let src = "#version 450
struct S { vec3 a; float b; vec2 c; };
layout(binding = 1) uniform S s;
layout(binding = 2) uniform float w[2];
layout(binding = 3) uniform vec2 z;
layout(location = 0) in vec4 p;
layout(location = 16) out vec4 v;
void main() {
    gl_Position = p;
    v = vec4(s.a.y + s.b, s.c.x * w[1], w[0] + z.y, s.c.y);
}";
    let bindings = BindingMap {
        entries: vec![
            (1, BindingTarget::Arena { offset: 0 }),
            (2, BindingTarget::Arena { offset: 32 }),
            (3, BindingTarget::Arena { offset: 64 }),
        ],
    };
    let env = Env::new(arena(
        80,
        &[
            (4, 2.0),
            (12, 0.5),
            (16, 3.0),
            (20, -1.0),
            (32, 10.0),
            (48, 4.0),
            (68, 0.25),
        ],
    ));
    let k = vs(src, &bindings, 8);
    let io = k.io().clone();
    let inp = inputs(&io, 8, |_, c, l| (c + l) as f32);
    let mut out = vec![0.0; io.outputs.len() * 32];
    k.run(&env.kernel_env(), &inp, &mut out, 8).unwrap();
    for l in 0..8 {
        let want = [2.5, 12.0, 10.25, -1.0];
        for c in 0..4 {
            assert_eq!(
                output(&io, &out, IoKind::Location(16), c, l, 8),
                want[c],
                "lane {l} comp {c}"
            );
        }
    }
}

#[test]
fn pow_with_a_uniform_exponent_of_zero_infinity_or_nan_runs_the_general_code() {
    // The code assumes 0 < |y| < ∞ for a uniform exponent and checks it once per call; a
    // batch that breaks it runs again on code compiled without the assumption: then the same
    // values as the per-lane exponent (v.y) and the interpreter, batch after batch.
    let src = "#version 450
layout(binding = 1) uniform float y;
layout(location = 0) in vec4 p;
layout(location = 16) out vec4 v;
void main() {
    gl_Position = p;
    v = vec4(pow(p.x, y), pow(p.x, p.y), 0.0, 1.0);
}";
    let bindings = BindingMap {
        entries: vec![(1, BindingTarget::Arena { offset: 0 })],
    };
    let xs = [0.0, 1.0, -2.0, 0.5, 2.0, f32::INFINITY, f32::NAN, 1e-40];
    let k = vs(src, &bindings, 8);
    let io = k.io().clone();
    for y in [
        2.5,
        0.0,
        f32::INFINITY,
        2.5,
        f32::NEG_INFINITY,
        f32::NAN,
        -0.5,
    ] {
        let env = Env::new(arena(16, &[(0, y)]));
        let inp = inputs(&io, 8, |_, c, l| match c {
            0 => xs[l],
            1 => y,
            _ => 1.0,
        });
        let mut out = vec![0.0; io.outputs.len() * 32];
        k.run(&env.kernel_env(), &inp, &mut out, 8).unwrap();
        for (l, &x) in xs.iter().enumerate() {
            let uni = output(&io, &out, IoKind::Location(16), 0, l, 8);
            let lane = output(&io, &out, IoKind::Location(16), 1, l, 8);
            let same = |a: f32, b: f32| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
            assert!(
                same(uni, lane),
                "pow({x}, uniform {y}) = {uni}, per lane {lane}"
            );
            if !(y.is_finite() && y != 0.0) {
                let want = vitrail_kernel::math::pow(x, y);
                assert!(same(uni, want), "pow({x}, {y}) = {uni}, interpreter {want}");
            }
        }
    }
}
