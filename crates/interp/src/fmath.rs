//! The scalar math the interpreter calls, in one place: `vitrail_kernel::math` (shared with the
//! JIT, so both executors agree bit for bit; ULP bounds stated there), and Rust's `f32` for the
//! few functions the kernel does not provide (hyperbolics: GLSL 1.30+, reachable only through
//! naga's GLSL 4.50 front end).

pub(crate) use vitrail_kernel::math::{
    acos, asin, atan, atan2, clamp, cos, degrees, exp, exp2, fract, inversesqrt, log, log2, mix,
    pow, radians, sign, sin, smoothstep, sqrt, step, tan,
};

pub(crate) fn sinh(x: f32) -> f32 {
    x.sinh()
}
pub(crate) fn cosh(x: f32) -> f32 {
    x.cosh()
}
pub(crate) fn tanh(x: f32) -> f32 {
    x.tanh()
}
pub(crate) fn asinh(x: f32) -> f32 {
    x.asinh()
}
pub(crate) fn acosh(x: f32) -> f32 {
    x.acosh()
}
pub(crate) fn atanh(x: f32) -> f32 {
    x.atanh()
}
