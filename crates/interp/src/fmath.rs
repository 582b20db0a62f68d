//! The transcendental functions the interpreter calls, in one place: today Rust's `f32` (libm,
//! correctly rounded or within 1–2 ulp on this platform); switching to `vitrail_kernel::math`
//! once it lands is an edit of this file only, so both executors share one set of helpers.


pub(crate) fn sin(x: f32) -> f32 {
    x.sin()
}
pub(crate) fn cos(x: f32) -> f32 {
    x.cos()
}
pub(crate) fn tan(x: f32) -> f32 {
    x.tan()
}
pub(crate) fn asin(x: f32) -> f32 {
    x.asin()
}
pub(crate) fn acos(x: f32) -> f32 {
    x.acos()
}
pub(crate) fn atan(x: f32) -> f32 {
    x.atan()
}
pub(crate) fn atan2(y: f32, x: f32) -> f32 {
    y.atan2(x)
}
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
pub(crate) fn exp(x: f32) -> f32 {
    x.exp()
}
pub(crate) fn exp2(x: f32) -> f32 {
    x.exp2()
}
pub(crate) fn log(x: f32) -> f32 {
    x.ln()
}
pub(crate) fn log2(x: f32) -> f32 {
    x.log2()
}
pub(crate) fn pow(x: f32, y: f32) -> f32 {
    x.powf(y)
}
pub(crate) fn sqrt(x: f32) -> f32 {
    x.sqrt()
}
