//! Every GLSL 1.10 §8.1–8.6 built-in function against an f64 reference, table-driven.
//!
//! Each row: the GLSL expression (a `vec4` built from the inputs `a`, `b`, `c`), the input
//! ranges, the f64 formula (from the spec's definition, computed on the same f32 inputs), and
//! the tolerance `abs + rel·|want|` the row accepts. Rows run 128 inputs each through a vertex
//! kernel (16 lanes per call). Texture lookups and derivatives have their own test files;
//! `matrixCompMult`, `ftransform` and `noise*` are prelude functions of the front end (plain
//! GLSL), not interpreter built-ins.

#![allow(
    clippy::needless_range_loop,
    reason = "lane-indexed loops mirror the SoA layout"
)]

mod common;

use common::*;
use std::f64::consts::PI;
use vitrail_kernel::IoKind;

type Ref = fn(&[f64], &[f64], &[f64]) -> Vec<f64>;

struct Row {
    glsl: &'static str,
    /// Ranges of every component of a, b, c.
    ranges: [(f64, f64); 3],
    reference: Ref,
    abs: f64,
    rel: f64,
}

const R1: (f64, f64) = (-1.0, 1.0);
const R5: (f64, f64) = (-5.0, 5.0);

fn b2f(x: bool) -> f64 {
    x as u8 as f64
}

fn dot(a: &[f64], b: &[f64], n: usize) -> f64 {
    (0..n).map(|i| a[i] * b[i]).sum()
}

fn norm(a: &[f64], n: usize) -> Vec<f64> {
    let l = dot(a, a, n).sqrt();
    (0..n).map(|i| a[i] / l).collect()
}

fn rows() -> Vec<Row> {
    let r = |glsl, ranges, reference: Ref, abs, rel| Row {
        glsl,
        ranges,
        reference,
        abs,
        rel,
    };
    vec![
        // §8.1 angle and trigonometry
        r(
            "vec4(radians(a.x))",
            [(-360.0, 360.0), R1, R1],
            |a, _, _| vec![a[0] * PI / 180.0],
            0.0,
            1e-6,
        ),
        r(
            "vec4(degrees(a.x))",
            [(-7.0, 7.0), R1, R1],
            |a, _, _| vec![a[0] * 180.0 / PI],
            0.0,
            1e-6,
        ),
        r(
            "vec4(sin(a.x))",
            [(-10.0, 10.0), R1, R1],
            |a, _, _| vec![a[0].sin()],
            2e-6,
            0.0,
        ),
        r(
            "vec4(cos(a.x))",
            [(-10.0, 10.0), R1, R1],
            |a, _, _| vec![a[0].cos()],
            2e-6,
            0.0,
        ),
        r(
            "vec4(tan(a.x))",
            [(-1.4, 1.4), R1, R1],
            |a, _, _| vec![a[0].tan()],
            1e-6,
            2e-6,
        ),
        r(
            "vec4(asin(a.x))",
            [R1, R1, R1],
            |a, _, _| vec![a[0].asin()],
            2e-6,
            0.0,
        ),
        r(
            "vec4(acos(a.x))",
            [R1, R1, R1],
            |a, _, _| vec![a[0].acos()],
            2e-6,
            0.0,
        ),
        r(
            "vec4(atan(a.x))",
            [(-20.0, 20.0), R1, R1],
            |a, _, _| vec![a[0].atan()],
            2e-6,
            0.0,
        ),
        r(
            "vec4(atan(a.x, b.x))",
            [R5, R5, R1],
            |a, b, _| vec![a[0].atan2(b[0])],
            2e-6,
            0.0,
        ),
        r(
            "vec4(sin(a.xyz), 0.0)",
            [(-3.0, 3.0), R1, R1],
            |a, _, _| vec![a[0].sin(), a[1].sin(), a[2].sin()],
            2e-6,
            0.0,
        ),
        // §8.2 exponential
        r(
            "vec4(pow(a.x, b.x))",
            [(0.1, 10.0), (-3.0, 3.0), R1],
            |a, b, _| vec![a[0].powf(b[0])],
            0.0,
            1e-5,
        ),
        r(
            "vec4(exp(a.x))",
            [(-10.0, 10.0), R1, R1],
            |a, _, _| vec![a[0].exp()],
            0.0,
            2e-6,
        ),
        r(
            "vec4(log(a.x))",
            [(1e-3, 1e3), R1, R1],
            |a, _, _| vec![a[0].ln()],
            1e-6,
            1e-6,
        ),
        r(
            "vec4(exp2(a.x))",
            [(-10.0, 10.0), R1, R1],
            |a, _, _| vec![a[0].exp2()],
            0.0,
            2e-6,
        ),
        r(
            "vec4(log2(a.x))",
            [(1e-3, 1e3), R1, R1],
            |a, _, _| vec![a[0].log2()],
            1e-6,
            1e-6,
        ),
        r(
            "vec4(sqrt(a.x))",
            [(0.0, 1e4), R1, R1],
            |a, _, _| vec![a[0].sqrt()],
            0.0,
            1e-6,
        ),
        r(
            "vec4(inversesqrt(a.x))",
            [(1e-3, 1e4), R1, R1],
            |a, _, _| vec![1.0 / a[0].sqrt()],
            0.0,
            2e-6,
        ),
        // §8.3 common
        r(
            "vec4(abs(a.x))",
            [R5, R1, R1],
            |a, _, _| vec![a[0].abs()],
            0.0,
            0.0,
        ),
        r(
            "vec4(sign(a.x))",
            [R5, R1, R1],
            |a, _, _| vec![a[0].signum()],
            0.0,
            0.0,
        ),
        r(
            "vec4(floor(a.x))",
            [(-100.0, 100.0), R1, R1],
            |a, _, _| vec![a[0].floor()],
            0.0,
            0.0,
        ),
        r(
            "vec4(ceil(a.x))",
            [(-100.0, 100.0), R1, R1],
            |a, _, _| vec![a[0].ceil()],
            0.0,
            0.0,
        ),
        r(
            "vec4(fract(a.x))",
            [(-100.0, 100.0), R1, R1],
            |a, _, _| vec![a[0] - a[0].floor()],
            1e-7,
            0.0,
        ),
        r(
            "vec4(mod(a.x, b.x))",
            [(-50.0, 50.0), (0.5, 5.0), R1],
            |a, b, _| vec![a[0] - b[0] * (a[0] / b[0]).floor()],
            2e-5,
            0.0,
        ),
        r(
            "vec4(mod(a.xy, b.x), 0.0, 0.0)",
            [(-50.0, 50.0), (0.5, 5.0), R1],
            |a, b, _| {
                vec![
                    a[0] - b[0] * (a[0] / b[0]).floor(),
                    a[1] - b[0] * (a[1] / b[0]).floor(),
                ]
            },
            2e-5,
            0.0,
        ),
        r(
            "vec4(min(a.x, b.x), max(a.x, b.x), min(a.yz, b.w))",
            [R5, R5, R1],
            |a, b, _| {
                vec![
                    a[0].min(b[0]),
                    a[0].max(b[0]),
                    a[1].min(b[3]),
                    a[2].min(b[3]),
                ]
            },
            0.0,
            0.0,
        ),
        r(
            "vec4(clamp(a.x, b.x, b.x + abs(c.x)), clamp(a.yzw, -1.0, 1.0))",
            [R5, R5, R5],
            |a, b, c| {
                let hi = (b[0] as f32 + (c[0] as f32).abs()) as f64;
                vec![
                    a[0].max(b[0]).min(hi),
                    a[1].clamp(-1.0, 1.0),
                    a[2].clamp(-1.0, 1.0),
                    a[3].clamp(-1.0, 1.0),
                ]
            },
            0.0,
            0.0,
        ),
        r(
            "vec4(mix(a.x, b.x, c.x), mix(a.yzw, b.yzw, c.y))",
            [R5, R5, (0.0, 1.0)],
            |a, b, c| {
                let m = |x: f64, y: f64, t: f64| x * (1.0 - t) + y * t;
                vec![
                    m(a[0], b[0], c[0]),
                    m(a[1], b[1], c[1]),
                    m(a[2], b[2], c[1]),
                    m(a[3], b[3], c[1]),
                ]
            },
            1e-5,
            0.0,
        ),
        r(
            "vec4(step(b.x, a.x), step(0.0, a.yzw))",
            [R5, R5, R1],
            |a, b, _| {
                let s = |e: f64, x: f64| b2f(x >= e);
                vec![s(b[0], a[0]), s(0.0, a[1]), s(0.0, a[2]), s(0.0, a[3])]
            },
            0.0,
            0.0,
        ),
        r(
            "vec4(smoothstep(b.x, b.x + 1.0 + abs(c.x), a.x), smoothstep(-1.0, 1.0, a.yzw))",
            [R5, R1, R1],
            |a, b, c| {
                let ss = |e0: f64, e1: f64, x: f64| {
                    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
                    t * t * (3.0 - 2.0 * t)
                };
                let e1 = (b[0] as f32 + 1.0 + (c[0] as f32).abs()) as f64;
                vec![
                    ss(b[0], e1, a[0]),
                    ss(-1.0, 1.0, a[1]),
                    ss(-1.0, 1.0, a[2]),
                    ss(-1.0, 1.0, a[3]),
                ]
            },
            1e-6,
            0.0,
        ),
        // §8.4 geometric
        r(
            "vec4(length(a.xyz), length(a), length(a.xy), length(a.x))",
            [R5, R1, R1],
            |a, _, _| {
                vec![
                    dot(a, a, 3).sqrt(),
                    dot(a, a, 4).sqrt(),
                    dot(a, a, 2).sqrt(),
                    a[0].abs(),
                ]
            },
            0.0,
            1e-6,
        ),
        r(
            "vec4(distance(a.xyz, b.xyz))",
            [R5, R5, R1],
            |a, b, _| {
                let d: Vec<f64> = (0..3).map(|i| a[i] - b[i]).collect();
                vec![dot(&d, &d, 3).sqrt()]
            },
            0.0,
            1e-6,
        ),
        r(
            "vec4(dot(a, b), dot(a.xyz, b.xyz), dot(a.xy, b.xy), 0.0)",
            [R5, R5, R1],
            |a, b, _| vec![dot(a, b, 4), dot(a, b, 3), dot(a, b, 2)],
            2e-5,
            0.0,
        ),
        r(
            "vec4(cross(a.xyz, b.xyz), 0.0)",
            [R5, R5, R1],
            |a, b, _| {
                vec![
                    a[1] * b[2] - a[2] * b[1],
                    a[2] * b[0] - a[0] * b[2],
                    a[0] * b[1] - a[1] * b[0],
                ]
            },
            1e-5,
            0.0,
        ),
        r(
            "vec4(normalize(a.xyz), 0.0)",
            [R5, R1, R1],
            |a, _, _| norm(a, 3),
            1e-6,
            0.0,
        ),
        r(
            "normalize(a)",
            [R5, R1, R1],
            |a, _, _| norm(a, 4),
            1e-6,
            0.0,
        ),
        r(
            "vec4(faceforward(a.xyz, b.xyz, c.xyz), 0.0)",
            [R5, R5, R5],
            |a, b, c| {
                let s = if dot(c, b, 3) < 0.0 { 1.0 } else { -1.0 };
                vec![s * a[0], s * a[1], s * a[2]]
            },
            0.0,
            0.0,
        ),
        r(
            "vec4(reflect(a.xyz, normalize(b.xyz)), 0.0)",
            [R5, R5, R1],
            |a, b, _| {
                let n = norm(b, 3);
                let d = dot(&n, a, 3);
                (0..3).map(|i| a[i] - 2.0 * d * n[i]).collect()
            },
            2e-5,
            0.0,
        ),
        r(
            "vec4(refract(normalize(a.xyz), normalize(b.xyz), c.x), 0.0)",
            [R5, R5, (0.3, 0.9)],
            |a, b, c| {
                let (i, n, eta) = (norm(a, 3), norm(b, 3), c[0]);
                let d = dot(&n, &i, 3);
                let k = 1.0 - eta * eta * (1.0 - d * d);
                (0..3)
                    .map(|j| eta * i[j] - (eta * d + k.sqrt()) * n[j])
                    .collect()
            },
            2e-5,
            0.0,
        ),
        // §8.6 vector relational
        r(
            "vec4(lessThan(a, b))",
            [R5, R5, R1],
            |a, b, _| (0..4).map(|i| b2f(a[i] < b[i])).collect(),
            0.0,
            0.0,
        ),
        r(
            "vec4(lessThanEqual(floor(a), floor(b)))",
            [(-2.0, 2.0), (-2.0, 2.0), R1],
            |a, b, _| (0..4).map(|i| b2f(a[i].floor() <= b[i].floor())).collect(),
            0.0,
            0.0,
        ),
        r(
            "vec4(greaterThan(a, b))",
            [R5, R5, R1],
            |a, b, _| (0..4).map(|i| b2f(a[i] > b[i])).collect(),
            0.0,
            0.0,
        ),
        r(
            "vec4(greaterThanEqual(floor(a), floor(b)))",
            [(-2.0, 2.0), (-2.0, 2.0), R1],
            |a, b, _| (0..4).map(|i| b2f(a[i].floor() >= b[i].floor())).collect(),
            0.0,
            0.0,
        ),
        r(
            "vec4(equal(floor(a), floor(b)))",
            [(-2.0, 2.0), (-2.0, 2.0), R1],
            |a, b, _| (0..4).map(|i| b2f(a[i].floor() == b[i].floor())).collect(),
            0.0,
            0.0,
        ),
        r(
            "vec4(notEqual(ivec4(floor(a)), ivec4(floor(b))))",
            [(-2.0, 2.0), (-2.0, 2.0), R1],
            |a, b, _| (0..4).map(|i| b2f(a[i].floor() != b[i].floor())).collect(),
            0.0,
            0.0,
        ),
        r(
            "vec4(any(lessThan(a, b)), all(lessThan(a, b)), not(lessThan(a.xy, b.xy)))",
            [R1, R1, R1],
            |a, b, _| {
                let lt: Vec<bool> = (0..4).map(|i| a[i] < b[i]).collect();
                vec![
                    b2f(lt.iter().any(|&x| x)),
                    b2f(lt.iter().all(|&x| x)),
                    b2f(!lt[0]),
                    b2f(!lt[1]),
                ]
            },
            0.0,
            0.0,
        ),
    ]
}

#[test]
fn every_builtin_matches_f64_reference() {
    let mut failures = Vec::new();
    let rows = rows();
    for (ri, row) in rows.iter().enumerate() {
        let src = format!(
            "#version 450
layout(location=16) in vec4 a;
layout(location=17) in vec4 b;
layout(location=18) in vec4 c;
layout(location=16) out vec4 o;
void main() {{ gl_Position = vec4(0.0); o = {}; }}",
            row.glsl
        );
        let k = vs(&src, &arena(&[]));
        let mut rng = Lcg(ri as u64 * 7919 + 1);
        let mut worst = 0f64;
        for _batch in 0..8 {
            let mut ins: [Vec<[f32; 4]>; 3] = Default::default();
            for (v, &(lo, hi)) in ins.iter_mut().zip(&row.ranges) {
                *v = (0..16)
                    .map(|_| [0; 4].map(|_| rng.next(lo, hi) as f32))
                    .collect();
            }
            let inputs = [
                (IoKind::Location(16), ins[0].clone()),
                (IoKind::Location(17), ins[1].clone()),
                (IoKind::Location(18), ins[2].clone()),
            ];
            let out = run_vs(&*k, &Env::default(), &inputs, 16).unwrap();
            let o = out.get(IoKind::Location(16));
            for l in 0..16 {
                let f64s = |v: &[f32; 4]| v.map(|x| x as f64);
                let (a, b, c) = (f64s(&ins[0][l]), f64s(&ins[1][l]), f64s(&ins[2][l]));
                let want = (row.reference)(&a, &b, &c);
                for (i, &w) in want.iter().enumerate() {
                    let err = (o[l][i] as f64 - w).abs();
                    let tol = row.abs + row.rel * w.abs();
                    worst = worst.max(if tol > 0.0 { err / tol } else { err * 1e30 });
                    if err.is_nan() || err > tol {
                        failures.push(format!(
                            "{}: a={a:?} b={b:?} c={c:?}: component {i} got {} want {w} (err {err:e}, tol {tol:e})",
                            row.glsl, o[l][i]
                        ));
                    }
                }
            }
        }
        println!("{:<80} worst error / tolerance = {worst:.3}", row.glsl);
    }
    assert!(
        failures.is_empty(),
        "{} mismatches:\n{}",
        failures.len(),
        failures[..failures.len().min(20)].join("\n")
    );
}
