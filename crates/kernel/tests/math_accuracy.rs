//! Accuracy of `vitrail_kernel::math` against `f64` references over input sweeps: the worst
//! error found must be within the ULP bound each function documents. Also the GLSL 1.10 §8
//! edge cases (undefined inputs return what the module says) and the noise properties.

use vitrail_kernel::math;

/// Error of `got` against the exact value `want`, in ULPs of the f32 nearest to `want`.
fn ulp_error(got: f32, want: f64) -> f64 {
    if got.is_nan() || want.is_nan() {
        return if got.is_nan() && want.is_nan() {
            0.0
        } else {
            f64::INFINITY
        };
    }
    if got.is_infinite() || want.is_infinite() || want.abs() > f32::MAX as f64 {
        // Overflow: exact only if both overflow the same way.
        let want32 = want as f32;
        return if got == want32 { 0.0 } else { f64::INFINITY };
    }
    let exp = if want == 0.0 {
        -149
    } else {
        (want.abs().log2().floor() as i32).max(-126) - 23
    };
    let ulp = 2f64.powi(exp.max(-149));
    (got as f64 - want).abs() / ulp
}

/// `n` points spread evenly over [lo, hi], plus both ends.
fn linspace(lo: f64, hi: f64, n: usize) -> impl Iterator<Item = f32> {
    (0..=n).map(move |i| (lo + (hi - lo) * i as f64 / n as f64) as f32)
}

/// `n` points spread geometrically over [lo, hi] (lo > 0).
fn logspace(lo: f64, hi: f64, n: usize) -> impl Iterator<Item = f32> {
    let (a, b) = (lo.ln(), hi.ln());
    (0..=n).map(move |i| (a + (b - a) * i as f64 / n as f64).exp() as f32)
}

/// Worst error of `f` against `reference` over `inputs`, with the input where it happened.
fn worst(
    inputs: impl Iterator<Item = f32>,
    f: impl Fn(f32) -> f32,
    reference: impl Fn(f64) -> f64,
) -> (f64, f32) {
    let mut w = (0.0, 0.0);
    for x in inputs {
        let e = ulp_error(f(x), reference(x as f64));
        if e > w.0 {
            w = (e, x);
        }
    }
    w
}

#[track_caller]
fn check(name: &str, (err, at): (f64, f32), bound: f64) {
    eprintln!("{name}: worst {err:.3} ulp at {at:e} (bound {bound})");
    assert!(
        err <= bound,
        "{name}: {err} ulp at x = {at:e} exceeds the documented {bound}"
    );
}

const N: usize = 200_000;

#[test]
fn trigonometry() {
    let wide = || linspace(-1.0e4, 1.0e4, N).chain(linspace(-7.0, 7.0, N));
    check("sin", worst(wide(), math::sin, f64::sin), math::SIN_COS_ULP);
    check("cos", worst(wide(), math::cos, f64::cos), math::SIN_COS_ULP);
    check("tan", worst(wide(), math::tan, f64::tan), math::TAN_ULP);
    let unit = || linspace(-1.0, 1.0, N);
    check(
        "asin",
        worst(unit(), math::asin, f64::asin),
        math::INVERSE_TRIG_ULP,
    );
    check(
        "acos",
        worst(unit(), math::acos, f64::acos),
        math::INVERSE_TRIG_ULP,
    );
    let line = || linspace(-100.0, 100.0, N).chain(logspace(1e-6, 1e30, N));
    check(
        "atan",
        worst(line(), math::atan, f64::atan),
        math::INVERSE_TRIG_ULP,
    );
    // atan2 over a polar sweep of all four quadrants and the axes.
    let mut w = (0.0, 0.0);
    for i in 0..=N {
        let a = -std::f64::consts::PI + 2.0 * std::f64::consts::PI * i as f64 / N as f64;
        let r = 0.5 + (i % 7) as f64;
        let (y, x) = ((r * a.sin()) as f32, (r * a.cos()) as f32);
        let e = ulp_error(math::atan2(y, x), (y as f64).atan2(x as f64));
        if e > w.0 {
            w = (e, a as f32);
        }
    }
    check("atan2", w, math::ATAN2_ULP);
}

#[test]
fn exponentials_and_logarithms() {
    check(
        "exp",
        worst(linspace(-87.0, 88.0, N), math::exp, f64::exp),
        math::EXP_LOG_ULP,
    );
    check(
        "exp2",
        worst(linspace(-126.0, 127.0, N), math::exp2, f64::exp2),
        math::EXP_LOG_ULP,
    );
    let pos = || logspace(1e-37, 1e37, N).chain(linspace(0.5, 2.0, N));
    check("log", worst(pos(), math::log, f64::ln), math::EXP_LOG_ULP);
    check(
        "log2",
        worst(pos(), math::log2, f64::log2),
        math::EXP_LOG_ULP,
    );
    check(
        "sqrt",
        worst(logspace(1e-37, 1e37, N), math::sqrt, f64::sqrt),
        math::SQRT_ULP,
    );
    check(
        "inversesqrt",
        worst(logspace(1e-37, 1e37, N), math::inversesqrt, |x| {
            1.0 / x.sqrt()
        }),
        math::INVERSESQRT_ULP,
    );
    // pow over a grid of x in (0, 1000] and y in [−16, 16], where the result is a finite normal.
    let mut w = (0.0, 0.0);
    for x in logspace(1e-3, 1e3, 700) {
        for y in linspace(-16.0, 16.0, 700) {
            let want = (x as f64).powf(y as f64);
            if !(1e-37..1e37).contains(&want) {
                continue;
            }
            let e = ulp_error(math::pow(x, y), want);
            if e > w.0 {
                w = (e, x);
            }
        }
    }
    check("pow", w, math::POW_ULP);
}

#[test]
fn undefined_inputs_give_the_documented_values() {
    assert!(math::pow(-2.0, 2.0).is_nan(), "pow of a negative base");
    assert!(math::pow(-0.5, 0.5).is_nan());
    assert_eq!(math::pow(0.0, 3.0), 0.0);
    assert_eq!(math::pow(0.0, -1.0), f32::INFINITY);
    assert_eq!(math::pow(-0.0, -1.0), f32::INFINITY, "−0 reads as +0");
    assert_eq!(math::pow(0.0, 0.0), 1.0);
    assert_eq!(math::log(0.0), f32::NEG_INFINITY);
    assert_eq!(math::log2(0.0), f32::NEG_INFINITY);
    assert!(math::log(-1.0).is_nan() && math::log2(-1.0).is_nan());
    assert!(math::sqrt(-1.0).is_nan() && math::inversesqrt(-1.0).is_nan());
    assert_eq!(math::inversesqrt(0.0), f32::INFINITY);
    assert!(math::asin(1.5).is_nan() && math::acos(-1.5).is_nan());
    // atan(y, x) with x = 0: ±π/2 by the sign of y; x < 0 on the negative real axis: ±π.
    let half_pi = std::f32::consts::FRAC_PI_2;
    assert_eq!(math::atan2(2.0, 0.0), half_pi);
    assert_eq!(math::atan2(-2.0, 0.0), -half_pi);
    assert_eq!(math::atan2(2.0, -0.0), half_pi);
    assert_eq!(math::atan2(0.0, -1.0), std::f32::consts::PI);
    assert_eq!(math::atan2(-0.0, -1.0), -std::f32::consts::PI);
    assert_eq!(math::atan2(1.0, 1.0), std::f32::consts::FRAC_PI_4);
}

#[test]
fn common_functions() {
    assert_eq!(
        [
            math::sign(-3.0),
            math::sign(0.0),
            math::sign(-0.0),
            math::sign(2.0)
        ],
        [-1.0, 0.0, 0.0, 1.0]
    );
    assert_eq!(math::sign(f32::NAN), 0.0);
    assert_eq!(math::fract(-1.25), 0.75);
    assert_eq!(math::fract(2.5), 0.5);
    // GLSL mod takes the sign of y: −1 mod 3 = 2, 1 mod −3 = −2.
    assert_eq!(math::modulo(-1.0, 3.0), 2.0);
    assert_eq!(math::modulo(1.0, -3.0), -2.0);
    assert_eq!(math::modulo(7.5, 2.0), 1.5);
    assert!(math::modulo(1.0, 0.0).is_nan());
    assert_eq!(math::clamp(5.0, 0.0, 1.0), 1.0);
    assert_eq!(math::clamp(-5.0, 0.0, 1.0), 0.0);
    assert_eq!(
        math::clamp(0.5, 1.0, 0.0),
        0.0,
        "min > max: max wins, no panic"
    );
    assert_eq!(math::mix(2.0, 4.0, 0.25), 2.5);
    assert_eq!(math::mix(1e30, 1.0, 1.0), 1.0, "exact at a = 1");
    assert_eq!([math::step(0.5, 0.4), math::step(0.5, 0.5)], [0.0, 1.0]);
    // smoothstep: t = ¼ → t²(3 − 2t) = 0.0625·2.5 = 0.15625.
    assert_eq!(math::smoothstep(1.0, 3.0, 1.5), 0.156_25);
    assert_eq!(
        [
            math::smoothstep(1.0, 3.0, 0.0),
            math::smoothstep(1.0, 3.0, 9.0)
        ],
        [0.0, 1.0]
    );
    assert!((math::radians(180.0) - std::f32::consts::PI).abs() <= 1e-6);
    assert!((math::degrees(std::f32::consts::PI) - 180.0).abs() <= 1e-4);
}

/// Points of a pseudo-random walk through 4D (an LCG, deterministic).
fn points(n: usize, scale: f32) -> Vec<[f32; 4]> {
    let mut s: u64 = 0x1234_5678;
    let mut next = move || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((s >> 40) as f32 / (1u64 << 24) as f32 - 0.5) * 2.0 * scale
    };
    (0..n).map(|_| [next(), next(), next(), next()]).collect()
}

#[test]
fn noise_is_bounded_centred_varied_repeatable_and_smooth() {
    for dims in 1..=4 {
        let pts = points(20_000, 50.0);
        let vals: Vec<f32> = pts.iter().map(|p| math::noise1(&p[..dims])).collect();
        let (min, max) = vals
            .iter()
            .fold((1.0f32, -1.0f32), |(a, b), &v| (a.min(v), b.max(v)));
        let mean = vals.iter().map(|&v| v as f64).sum::<f64>() / vals.len() as f64;
        let var = vals.iter().map(|&v| (v as f64 - mean).powi(2)).sum::<f64>() / vals.len() as f64;
        eprintln!(
            "noise {dims}D: range [{min:.3}, {max:.3}], mean {mean:.4}, sd {:.3}",
            var.sqrt()
        );
        assert!(
            (-1.0..=1.0).contains(&min) && (-1.0..=1.0).contains(&max),
            "{dims}D range"
        );
        assert!(mean.abs() < 0.02, "{dims}D mean {mean}");
        assert!(
            var.sqrt() > 0.05,
            "{dims}D is (nearly) constant: sd {}",
            var.sqrt()
        );
        assert!(max > 0.25 && min < -0.25, "{dims}D spread [{min}, {max}]");
        // Repeatable: the same input, the same value.
        for (p, &v) in pts.iter().zip(&vals).take(100) {
            assert_eq!(math::noise1(&p[..dims]), v);
        }
        // Zero on the integer lattice (gradient noise).
        assert_eq!(math::noise1(&[3.0, -2.0, 7.0, 1.0][..dims]), 0.0);
        // Continuous with a bounded slope: a step of 1e-3 moves the value by < 1e-2 (the
        // slope of gradient noise is a few units at most).
        for p in pts.iter().take(2000) {
            let mut q = *p;
            q[0] += 1e-3;
            let d = (math::noise1(&q[..dims]) - math::noise1(&p[..dims])).abs();
            assert!(d < 1e-2, "{dims}D jump {d} at {p:?}");
        }
    }
    // The components of noise2..4 are decorrelated, and the first is noise1.
    let p = [0.3, 1.7, -2.2, 0.9];
    let n4 = math::noise4(&p);
    assert_eq!(n4[0], math::noise1(&p));
    assert_eq!(math::noise2(&p), [n4[0], n4[1]]);
    assert_eq!(math::noise3(&p), [n4[0], n4[1], n4[2]]);
    assert!(n4[0] != n4[1] && n4[1] != n4[2] && n4[2] != n4[3], "{n4:?}");
    // Odd inputs do not panic.
    assert_eq!(math::noise1(&[]), 0.0);
    assert_eq!(math::noise1(&[f32::NAN, f32::INFINITY]), 0.0);
    assert!(math::noise1(&[3.0e38, -3.0e38, 1e20]).is_finite());
}
