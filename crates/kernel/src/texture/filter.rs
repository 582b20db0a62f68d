//! Wrapping (GL 2.1 §3.8.7), NEAREST/LINEAR filtering of one level (§3.8.8), the per-lane
//! magnification/minification and mipmap choice (§3.8.9) and shadow comparison (§3.8.14).

use super::complete::{LevelView, Levels};
use super::lod::{linear_levels, nearest_level, switch_point};
use super::{CompareFunc, MagFilter, MinFilter, Texture, Wrap, expand_texel};

/// What a filter tap yields for one texel (`None` = a border texel).
pub(super) trait Tap {
    fn tap(&self, texel: Option<&[f32; 4]>) -> [f32; 4];
}

/// Colour (and uncompared depth) lookups: border texels read `TEXTURE_BORDER_COLOR` converted
/// to the base format (GL 2.1 §3.8.8: "interpreted as an RGBA color to match the texture's
/// internal format"; for depth textures its first component is the depth).
struct ColorTap {
    border: [f32; 4],
}

impl Tap for ColorTap {
    #[inline]
    fn tap(&self, texel: Option<&[f32; 4]>) -> [f32; 4] {
        match texel {
            Some(t) => *t,
            None => self.border,
        }
    }
}

/// Shadow lookups: each tap is the 0/1 result of comparing the reference with the tap's depth,
/// so LINEAR filtering averages the results (percentage-closer filtering, which GL 2.1 §3.8.14
/// allows: "a value in the range [0, 1] which is proportional to the number of comparison
/// passes"). D_ref and D_t are clamped to [0, 1] as for fixed-point depth formats.
struct CompareTap {
    border_depth: f32,
    reference: f32,
    func: CompareFunc,
}

impl Tap for CompareTap {
    #[inline]
    fn tap(&self, texel: Option<&[f32; 4]>) -> [f32; 4] {
        let d = texel.map_or(self.border_depth, |t| t[0]).clamp(0.0, 1.0);
        let r = self.reference;
        let pass = match self.func {
            CompareFunc::Never => false,
            CompareFunc::Less => r < d,
            CompareFunc::Equal => r == d,
            CompareFunc::Lequal => r <= d,
            CompareFunc::Greater => r > d,
            CompareFunc::Notequal => r != d,
            CompareFunc::Gequal => r >= d,
            CompareFunc::Always => true,
        };
        [if pass { 1.0 } else { 0.0 }, 0.0, 0.0, 0.0]
    }
}

/// Sample one lane of `face` at λ. `reference` is the shadow reference when the lookup
/// compares (a shadow sampler on a depth texture with `COMPARE_R_TO_TEXTURE`).
#[inline]
pub(super) fn sample_lane(
    tex: &Texture,
    levels: &Levels<'_>,
    face: usize,
    lambda: f32,
    stp: [f32; 3],
    reference: Option<f32>,
) -> [f32; 4] {
    let border = expand_texel(tex.format, tex.params.border_color);
    match reference {
        None => sample_with(tex, levels, face, lambda, stp, &ColorTap { border }),
        Some(r) => {
            let tap = CompareTap {
                border_depth: border[0],
                // GL 2.1 §3.8.14: "r is clamped to the range [0, 1]".
                reference: if r.is_nan() { 0.0 } else { r.clamp(0.0, 1.0) },
                func: tex.params.compare_func,
            };
            sample_with(tex, levels, face, lambda, stp, &tap)
        }
    }
}

fn sample_with<T: Tap>(
    tex: &Texture,
    levels: &Levels<'_>,
    face: usize,
    lambda: f32,
    stp: [f32; 3],
    tap: &T,
) -> [f32; 4] {
    let p = &tex.params;
    let wraps = [p.wrap_s, p.wrap_t, p.wrap_r];
    let (base, q) = (levels.base, levels.q);
    let one = |level: usize, linear: bool| {
        let img = levels.image(face, level);
        if linear {
            filter_linear(&img, stp, wraps, tap)
        } else {
            filter_nearest(&img, stp, wraps, tap)
        }
    };
    if lambda <= switch_point(p.mag_filter, p.min_filter) {
        return one(base, p.mag_filter == MagFilter::Linear);
    }
    match p.min_filter {
        MinFilter::Nearest => one(base, false),
        MinFilter::Linear => one(base, true),
        MinFilter::NearestMipmapNearest => one(nearest_level(lambda, base, q), false),
        MinFilter::LinearMipmapNearest => one(nearest_level(lambda, base, q), true),
        MinFilter::NearestMipmapLinear | MinFilter::LinearMipmapLinear => {
            let linear = p.min_filter == MinFilter::LinearMipmapLinear;
            let (d1, d2, f) = linear_levels(lambda, base, q);
            let t1 = one(d1, linear);
            if d1 == d2 || f == 0.0 {
                return t1;
            }
            lerp4(t1, one(d2, linear), f)
        }
    }
}

#[inline]
fn lerp4(a: [f32; 4], b: [f32; 4], f: f32) -> [f32; 4] {
    [0, 1, 2, 3].map(|c| a[c] + f * (b[c] - a[c]))
}

/// f − ⌊f⌋ whatever the sign of f (GL 2.1 §3.8.7, REPEAT).
#[inline]
fn fract(f: f32) -> f32 {
    f - f.floor()
}

/// mirror(f) of GL 2.1 §3.8.7: frac f when ⌊f⌋ is even, 1 − frac f when odd.
#[inline]
fn mirror(f: f32) -> f32 {
    let fl = f.floor();
    let fr = f - fl;
    if fl.rem_euclid(2.0) == 0.0 { fr } else { 1.0 - fr }
}

/// Texel index of NEAREST along one axis of `size` texels (GL 2.1 eq. 3.19: i = ⌊u⌋, and
/// w_t − 1 at s = 1). Out of [0, size) means a border texel.
///
/// Clamping u to [½, size − ½] (CLAMP_TO_EDGE) or [0, size] (CLAMP) and then flooring is the
/// same as clamping ⌊u⌋ to [0, size − 1], which is what is done here.
#[inline]
fn wrap_nearest(s: f32, size: i32, wrap: Wrap) -> i32 {
    let s = if s.is_finite() { s } else { 0.0 };
    let n = size as f32;
    match wrap {
        // frac(s)·size can round up to size for tiny negative s: wrap the index too.
        Wrap::Repeat => ((fract(s) * n).floor() as i32).rem_euclid(size),
        Wrap::Clamp | Wrap::ClampToEdge => ((s * n).floor() as i32).clamp(0, size - 1),
        // Clamping s to [−1/2N, 1 + 1/2N] lets ⌊u⌋ reach −1 and N: border texels.
        Wrap::ClampToBorder => {
            if s == 1.0 {
                size - 1
            } else {
                (s.clamp(-0.5 / n, 1.0 + 0.5 / n) * n).floor() as i32
            }
        }
        // "The mirrored coordinate is then clamped as described for CLAMP_TO_EDGE."
        Wrap::MirroredRepeat => ((mirror(s) * n).floor() as i32).clamp(0, size - 1),
    }
}

/// The two texel indices i0, i1 of LINEAR along one axis and the weight α of i1
/// (GL 2.1 eq. 3.20: i0 = ⌊u − ½⌋, i1 = i0 + 1, both mod size for REPEAT; α = frac(u − ½)).
/// Indices outside [0, size) are border texels (CLAMP and CLAMP_TO_BORDER reach them).
#[inline]
fn wrap_linear(s: f32, size: i32, wrap: Wrap) -> (i32, i32, f32) {
    let s = if s.is_finite() { s } else { 0.0 };
    let n = size as f32;
    let u = match wrap {
        Wrap::Repeat => fract(s) * n,
        Wrap::Clamp => s.clamp(0.0, 1.0) * n,
        Wrap::ClampToEdge => (s * n).clamp(0.5, n - 0.5),
        Wrap::ClampToBorder => (s * n).clamp(-0.5, n + 0.5),
        Wrap::MirroredRepeat => (mirror(s) * n).clamp(0.5, n - 0.5),
    };
    let x = u - 0.5;
    let fl = x.floor();
    let alpha = x - fl;
    let i0 = fl as i32;
    match wrap {
        Wrap::Repeat => {
            let i0 = i0.rem_euclid(size);
            (i0, (i0 + 1) % size, alpha)
        }
        // α = 0 at the last texel: i1 would be a border texel of weight 0; keep it inside.
        Wrap::ClampToEdge | Wrap::MirroredRepeat => (i0, (i0 + 1).min(size - 1), alpha),
        Wrap::Clamp | Wrap::ClampToBorder => (i0, i0 + 1, alpha),
    }
}

/// NEAREST on one level; an unused dimension reads index 0.
#[inline]
fn filter_nearest<T: Tap>(
    img: &LevelView<'_>,
    stp: [f32; 3],
    wraps: [Wrap; 3],
    tap: &T,
) -> [f32; 4] {
    let i = wrap_nearest(stp[0], img.width, wraps[0]);
    let j = if img.uses_t { wrap_nearest(stp[1], img.height, wraps[1]) } else { 0 };
    let k = if img.uses_r { wrap_nearest(stp[2], img.depth, wraps[2]) } else { 0 };
    tap.tap(img.texel(i, j, k))
}

/// LINEAR on one level: 2, 4 or 8 taps for 1D, 2D, 3D (GL 2.1 eq. 3.21 and its 1D/3D forms).
#[inline]
fn filter_linear<T: Tap>(
    img: &LevelView<'_>,
    stp: [f32; 3],
    wraps: [Wrap; 3],
    tap: &T,
) -> [f32; 4] {
    let (i0, i1, a) = wrap_linear(stp[0], img.width, wraps[0]);
    // A dimension of size 1 that the lookup does not use (1D's t, 2D's r) must not read
    // border texels, so it is a single tap at index 0. A used dimension of size 1 filters like
    // any other (CLAMP_TO_BORDER still blends with the border there).
    let row = |j: i32, k: i32| {
        let t0 = tap.tap(img.texel(i0, j, k));
        if a == 0.0 {
            return t0;
        }
        lerp4(t0, tap.tap(img.texel(i1, j, k)), a)
    };
    let plane = |k: i32| {
        if !img.uses_t {
            return row(0, k);
        }
        let (j0, j1, b) = wrap_linear(stp[1], img.height, wraps[1]);
        let r0 = row(j0, k);
        if b == 0.0 {
            return r0;
        }
        lerp4(r0, row(j1, k), b)
    };
    if !img.uses_r {
        return plane(0);
    }
    let (k0, k1, g) = wrap_linear(stp[2], img.depth, wraps[2]);
    let p0 = plane(k0);
    if g == 0.0 {
        return p0;
    }
    lerp4(p0, plane(k1), g)
}
