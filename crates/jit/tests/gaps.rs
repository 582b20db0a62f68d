//! `switch`, integer shifts and `inverse()` (the constructs that used to make the JIT fall back
//! to the interpreter), against values computed here in Rust, under 1, 2 and 4 quads per call.

#![allow(
    clippy::needless_range_loop,
    reason = "lane-indexed loops mirror the SoA layout"
)]

mod common;

use common::*;
use vitrail_kernel::{BindingMap, IoKind};

const QUADS: [usize; 3] = [1, 2, 4];

fn varying(loc: u32, c: usize, l: usize) -> f32 {
    let mut r = Rng(11 + loc as u64 * 977 + c as u64 * 131 + l as u64 * 7);
    r.next_f32(-2.0, 2.0)
}

fn fill(kind: IoKind, c: usize, l: usize) -> f32 {
    match kind {
        IoKind::Location(loc) => varying(loc, c, l),
        _ => 0.0,
    }
}

/// Runs `src` on every quad count; `check(lane, out(loc, comp))`.
fn run_fs(src: &str, check: impl Fn(usize, &dyn Fn(u32, usize) -> f32)) {
    for q in QUADS {
        let k = fs(src, &BindingMap::default(), q);
        let lanes = 4 * q;
        let io = k.io().clone();
        let inp = inputs(&io, lanes, fill);
        let mut out = vec![0.0; io.outputs.len() * 4 * lanes];
        let env = Env::new(Vec::new());
        k.run(&env.kernel_env(), &inp, &mut out, (1 << lanes) - 1)
            .unwrap();
        for l in 0..lanes {
            check(l, &|loc, c| {
                output(&io, &out, IoKind::Location(loc), c, l, lanes)
            });
        }
    }
}

#[test]
fn switch_with_fall_through_default_break_and_continue() {
    let src = "#version 450
layout(location = 0) in vec4 a;
layout(location = 0) out vec4 o;
void main() {
    int sel = int(floor(a.x * 2.0 + 2.0));
    float s = 0.0;
    switch (sel) {
        case 0: s += 1.0;
        case 1: s += 10.0; break;
        default: s += 100.0;
        case 3: s += 1000.0; break;
        case 4: s += 5.0;
    }
    float t = 0.0;
    for (int i = 0; i < 6; i++) {
        switch ((i + sel + 6) % 3) {
            case 0: continue;
            case 1: t += float(i); break;
            case 2:
                if (a.y > 0.0) { t += 0.5; break; }
                t -= 0.25;
        }
        t += 0.125;
    }
    o = vec4(s, t, float(sel), 0.0);
}";
    run_fs(src, |l, out| {
        let a: Vec<f32> = (0..4).map(|c| varying(0, c, l)).collect();
        let sel = (a[0] * 2.0 + 2.0).floor() as i32;
        let s = match sel {
            0 => 11.0,
            1 => 10.0,
            3 => 1000.0,
            4 => 5.0,
            _ => 1100.0,
        };
        let mut t = 0.0f32;
        for i in 0..6 {
            match (i + sel + 6) % 3 {
                0 => continue,
                1 => t += i as f32,
                _ => {
                    if a[1] > 0.0 {
                        t += 0.5;
                    } else {
                        t -= 0.25;
                    }
                }
            }
            t += 0.125;
        }
        assert_eq!(out(0, 2), sel as f32, "lane {l}");
        assert_eq!(out(0, 0), s, "lane {l} sel {sel}");
        assert_eq!(out(0, 1), t, "lane {l} sel {sel}");
    });
    // The inputs must reach several cases, the default and the fall-through ones.
    let sels: std::collections::BTreeSet<i32> = (0..16)
        .map(|l| (varying(0, 0, l) * 2.0 + 2.0).floor() as i32)
        .collect();
    assert!(
        [0, 1, 3].iter().all(|v| sels.contains(v))
            && sels.iter().any(|v| ![0, 1, 3, 4].contains(v)),
        "selectors {sels:?}"
    );
}

#[test]
fn shifts_on_int_and_uint_with_masked_counts() {
    let src = "#version 450
layout(location = 0) in vec4 a;
layout(location = 0) out vec4 o;
layout(location = 1) out vec4 p;
void main() {
    int x = int(a.z * 1000.0);
    int n = int(a.w * 20.0 + 40.0);
    uint u = uint(x) * 65537u;
    ivec2 v = ivec2(x, -x) >> ivec2(3, n);
    o = vec4(float(x << n), float(x >> n), float(u >> uint(n)), float(u << 5u));
    p = vec4(float(v.x), float(v.y), float(x >> 2), 0.0);
}";
    let mut counts = Vec::new();
    run_fs(src, |l, out| {
        let a: Vec<f32> = (0..4).map(|c| varying(0, c, l)).collect();
        let x = (a[2] * 1000.0) as i32;
        let n = (a[3] * 20.0 + 40.0) as i32;
        let u = (x as u32).wrapping_mul(65537);
        // Counts are masked to 0..31, as in the interpreter; `>>` is arithmetic on int.
        let m = (n & 31) as u32;
        assert_eq!(out(0, 0), x.wrapping_shl(m) as f32, "lane {l} x {x} n {n}");
        assert_eq!(out(0, 1), (x >> m) as f32, "lane {l} x {x} n {n}");
        assert_eq!(out(0, 2), (u >> m) as f32, "lane {l} u {u} n {n}");
        assert_eq!(out(0, 3), (u << 5) as f32, "lane {l} u {u}");
        assert_eq!(out(1, 0), (x >> 3) as f32, "lane {l}");
        assert_eq!(out(1, 1), ((-x) >> m) as f32, "lane {l}");
        assert_eq!(out(1, 2), (x >> 2) as f32, "lane {l}");
    });
    for l in 0..16 {
        counts.push((varying(0, 3, l) * 20.0 + 40.0) as i32);
    }
    // Some counts exceed 31 (masked) and some x are negative (arithmetic shift).
    assert!(counts.iter().any(|&n| n > 31) && counts.iter().any(|&n| n < 32));
    assert!((0..16).any(|l| varying(0, 2, l) < -0.01));
}

/// Reference inverse by Gauss-Jordan elimination in f64 (a different method from the adjugate
/// both executors use). `m` is column-major.
fn gauss_inverse(m: &[f32], n: usize) -> Vec<f64> {
    let mut a: Vec<Vec<f64>> = (0..n)
        .map(|r| {
            let mut row: Vec<f64> = (0..n).map(|c| m[c * n + r] as f64).collect();
            row.extend((0..n).map(|c| if c == r { 1.0 } else { 0.0 }));
            row
        })
        .collect();
    for c in 0..n {
        let piv = (c..n)
            .max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))
            .unwrap();
        a.swap(c, piv);
        let d = a[c][c];
        for k in 0..2 * n {
            a[c][k] /= d;
        }
        for r in 0..n {
            if r != c {
                let f = a[r][c];
                for k in 0..2 * n {
                    a[r][k] -= f * a[c][k];
                }
            }
        }
    }
    let mut out = vec![0.0; n * n];
    for c in 0..n {
        for r in 0..n {
            out[c * n + r] = a[r][n + c];
        }
    }
    out
}

#[test]
fn inverse_of_mat2_mat3_mat4() {
    for n in 2..=4usize {
        let sw = ["", "", "xy", "xyz", "xyzw"][n];
        let cols: Vec<String> = (0..n).map(|i| format!("c{i}.{sw}")).collect();
        let ins: String = (0..n)
            .map(|i| format!("layout(location = {i}) in vec4 c{i};\n"))
            .collect();
        let outs: String = (0..n)
            .map(|i| format!("layout(location = {i}) out vec4 o{i};\n"))
            .collect();
        let pad = ["", "", ", 0.0, 0.0", ", 0.0", ""][n];
        let writes: String = (0..n)
            .map(|i| format!("    o{i} = vec4(r[{i}]{pad});\n"))
            .collect();
        let src = format!(
            "#version 450
{ins}{outs}void main() {{
    mat{n} m = mat{n}({}) + mat{n}(3.0);
    mat{n} r = inverse(m);
{writes}}}",
            cols.join(", ")
        );
        run_fs(&src, |l, out| {
            let mut m = vec![0f32; n * n];
            for c in 0..n {
                for r in 0..n {
                    m[c * n + r] = varying(c as u32, r, l) + if c == r { 3.0 } else { 0.0 };
                }
            }
            let want = gauss_inverse(&m, n);
            for c in 0..n {
                for r in 0..n {
                    let got = out(c as u32, r);
                    let w = want[c * n + r] as f32;
                    assert!(
                        close(got, w, 1e-3),
                        "mat{n} lane {l} [{c}][{r}]: {got} vs {w}"
                    );
                }
            }
        });
    }
}
