//! Math helpers shared by both executors, with their accuracy.
//!
//! Scalar `f32` in and out: the interpreter calls them per lane and the JIT calls (or inlines
//! the same formula for) them, so both executors give bit-identical results.
//!
//! GLSL 1.10 §8 states no precision. The bounds below are the worst error measured against an
//! `f64` reference over the sweeps of `tests/math_accuracy.rs` (which asserts them), in units
//! of the last place of the `f32` result (ULP). They are well inside what later GLSL versions
//! require (GLSL 1.30 §4.1.10 / ES 3.0 §4.5.1: `inversesqrt` 2 ULP, `exp2`/`log2` 3 ULP,
//! `pow` as `exp2(y·log2 x)`, sin/cos absolute 2⁻¹¹) and piglit's 0.01 probes.
//!
//! Where GLSL leaves a result undefined the helpers return what a GPU computing the function
//! the usual way returns: `pow(x, y)` and `log(x)`/`log2(x)` are NaN for x < 0, `log(0)` is −∞,
//! `sqrt(x < 0)` and `inversesqrt(x < 0)` are NaN, `inversesqrt(0)` is +∞, `asin`/`acos` outside
//! [−1, 1] are NaN. Nothing here panics, whatever the input.

pub mod noise;

pub use noise::{noise1, noise2, noise3, noise4};

// The bounds: the measured worst error (on x86-64 glibc's libm, which `f32` methods call)
// rounded up to a round figure; the measurement is in each comment.

/// Error bound of [`sin`] and [`cos`] (ULP), for |x| ≤ 10⁴ (measured 0.56).
pub const SIN_COS_ULP: f64 = 1.0;
/// Error bound of [`tan`] (ULP), for |x| ≤ 10⁴ (measured 0.89).
pub const TAN_ULP: f64 = 1.0;
/// Error bound of [`asin`], [`acos`] (on [−1, 1]) and [`atan`] (ULP) (measured 0.86).
pub const INVERSE_TRIG_ULP: f64 = 1.0;
/// Error bound of [`atan2`] (ULP), all quadrants (measured 1.35).
pub const ATAN2_ULP: f64 = 2.0;
/// Error bound of [`exp`], [`exp2`], [`log`], [`log2`] (ULP) over their finite normal range
/// (measured 0.50, 0.50, 0.80, 0.74).
pub const EXP_LOG_ULP: f64 = 1.0;
/// Error bound of [`pow`] (ULP) for x in [10⁻³, 10³], |y| ≤ 16, normal results (measured 0.50).
pub const POW_ULP: f64 = 1.0;
/// [`sqrt`] is correctly rounded (IEEE 754): 0.5 ULP.
pub const SQRT_ULP: f64 = 0.5;
/// Error bound of [`inversesqrt`] (ULP): two correctly rounded operations (measured 1.47).
pub const INVERSESQRT_ULP: f64 = 1.5;

/// `sin` (GLSL 1.10 §8.1), radians.
#[inline]
pub fn sin(x: f32) -> f32 {
    x.sin()
}

/// `cos` (GLSL 1.10 §8.1), radians.
#[inline]
pub fn cos(x: f32) -> f32 {
    x.cos()
}

/// `tan` (GLSL 1.10 §8.1), radians.
#[inline]
pub fn tan(x: f32) -> f32 {
    x.tan()
}

/// `asin` (GLSL 1.10 §8.1): in [−π/2, π/2]; NaN for |x| > 1 (undefined in GLSL).
#[inline]
pub fn asin(x: f32) -> f32 {
    x.asin()
}

/// `acos` (GLSL 1.10 §8.1): in [0, π]; NaN for |x| > 1 (undefined in GLSL).
#[inline]
pub fn acos(x: f32) -> f32 {
    x.acos()
}

/// One-argument `atan(y_over_x)` (GLSL 1.10 §8.1): in [−π/2, π/2].
#[inline]
pub fn atan(y_over_x: f32) -> f32 {
    y_over_x.atan()
}

/// Two-argument `atan(y, x)` (GLSL 1.10 §8.1): the angle of (x, y) in [−π, π], the quadrant
/// from the signs of x and y; x = 0 gives ±π/2 by the sign of y. (0, 0), undefined in GLSL,
/// gives ±0 or ±π by the signs of the zeros (C `atan2f`).
#[inline]
pub fn atan2(y: f32, x: f32) -> f32 {
    y.atan2(x)
}

/// `pow(x, y)` (GLSL 1.10 §8.2): xʸ. NaN for x < 0 (undefined in GLSL; a GPU's
/// exp2(y·log2 x) is NaN there). x = 0 follows exp2(y·log2 0) = exp2(y·−∞): 0 for y > 0, +∞ for
/// y < 0, and 1 for y = 0 (the C convention, also common GPU behaviour); −0 is read as +0.
#[inline]
pub fn pow(x: f32, y: f32) -> f32 {
    if x < 0.0 {
        return f32::NAN;
    }
    // `+ 0.0` turns −0 into +0 so that pow(−0, −1) is +∞, not −∞.
    (x + 0.0).powf(y)
}

/// `exp` (GLSL 1.10 §8.2): eˣ (+∞ past ≈ 88.72, 0 below ≈ −103.97).
#[inline]
pub fn exp(x: f32) -> f32 {
    x.exp()
}

/// `log` (GLSL 1.10 §8.2): natural logarithm; −∞ at 0, NaN for x < 0 (undefined in GLSL).
#[inline]
pub fn log(x: f32) -> f32 {
    x.ln()
}

/// `exp2` (GLSL 1.10 §8.2): 2ˣ.
#[inline]
pub fn exp2(x: f32) -> f32 {
    x.exp2()
}

/// `log2` (GLSL 1.10 §8.2): −∞ at 0, NaN for x < 0 (undefined in GLSL).
#[inline]
pub fn log2(x: f32) -> f32 {
    x.log2()
}

/// `sqrt` (GLSL 1.10 §8.2): correctly rounded; NaN for x < 0 (undefined in GLSL).
#[inline]
pub fn sqrt(x: f32) -> f32 {
    x.sqrt()
}

/// `inversesqrt` (GLSL 1.10 §8.2): 1/√x as two `f32` operations (what a JIT emits with vector
/// sqrt and divide, so the executors agree bit for bit); +∞ at 0, NaN for x < 0.
#[inline]
pub fn inversesqrt(x: f32) -> f32 {
    1.0 / x.sqrt()
}

/// `radians` (GLSL 1.10 §8.1): degrees · π/180.
#[inline]
pub fn radians(degrees: f32) -> f32 {
    degrees * (std::f32::consts::PI / 180.0)
}

/// `degrees` (GLSL 1.10 §8.1): radians · 180/π.
#[inline]
pub fn degrees(radians: f32) -> f32 {
    radians * (180.0 / std::f32::consts::PI)
}

/// `sign` (GLSL 1.10 §8.3): 1, 0 or −1 (`f32::signum` gives 1 for +0, which GLSL does not);
/// NaN gives 0.
#[inline]
pub fn sign(x: f32) -> f32 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// `fract` (GLSL 1.10 §8.3): x − ⌊x⌋. As on GPUs, a tiny negative x can round to 1.0.
#[inline]
pub fn fract(x: f32) -> f32 {
    x - x.floor()
}

/// `mod(x, y)` (GLSL 1.10 §8.3): x − y·⌊x/y⌋, the sign of y (unlike Rust's `%`); NaN for y = 0.
#[inline]
pub fn modulo(x: f32, y: f32) -> f32 {
    x - y * (x / y).floor()
}

/// `clamp(x, min, max)` (GLSL 1.10 §8.3) as min(max(x, min), max). Never panics: `f32::clamp`
/// does when min > max, which GLSL only calls undefined; here max wins then. A NaN bound is
/// ignored (IEEE minNum/maxNum, as GPUs' min/max).
#[inline]
pub fn clamp(x: f32, min_val: f32, max_val: f32) -> f32 {
    x.max(min_val).min(max_val)
}

/// `mix(x, y, a)` (GLSL 1.10 §8.3): x·(1 − a) + y·a, in that form (exact at a = 0 and a = 1).
#[inline]
pub fn mix(x: f32, y: f32, a: f32) -> f32 {
    x * (1.0 - a) + y * a
}

/// `step(edge, x)` (GLSL 1.10 §8.3): 0 if x < edge, else 1.
#[inline]
pub fn step(edge: f32, x: f32) -> f32 {
    if x < edge { 0.0 } else { 1.0 }
}

/// `smoothstep(edge0, edge1, x)` (GLSL 1.10 §8.3): t = clamp((x − e0)/(e1 − e0), 0, 1),
/// t²(3 − 2t). edge0 ≥ edge1 is undefined in GLSL; the formula is applied as is (edge0 = edge1
/// gives a step at the edge, through ±∞ clamped).
#[inline]
pub fn smoothstep(edge0: f32, edge1: f32, x: f32) -> f32 {
    let t = clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}
