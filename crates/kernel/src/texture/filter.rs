//! Wrapping (GL 2.1 §3.8.7), NEAREST/LINEAR filtering of one level (§3.8.8), the per-lane
//! magnification/minification and mipmap choice (§3.8.9) and shadow comparison (§3.8.14).

use super::complete::{LevelView, Levels};
use super::lod::{linear_levels, nearest_level, switch_point};
use super::{CompareFunc, MagFilter, MinFilter, SamplerParams, Texture, Wrap, expand_texel};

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
    #[inline(always)]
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
    #[inline(always)]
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

/// Sample the four lanes of a quad: lane `l` reads `faces[l]` at `lambdas[l]` and
/// `stp[l]`; `refs` are the shadow references when the lookup compares (a shadow sampler on a
/// depth texture with `COMPARE_R_TO_TEXTURE`).
///
/// The wrap modes are matched once per quad: when every used axis has the same REPEAT or
/// CLAMP_TO_EDGE mode (the usual case) the filters are compiled for that mode, so the per-texel
/// path has no wrap dispatch.
pub(super) fn sample_lanes(
    tex: &Texture,
    levels: &Levels<'_>,
    faces: [usize; 4],
    lambdas: [f32; 4],
    stp: &[[f32; 3]; 4],
    refs: Option<[f32; 4]>,
    out: &mut [[f32; 4]; 4],
) {
    let p = &tex.params;
    let dims = levels.dims;
    let all = |w: Wrap| p.wrap_s == w && (dims < 2 || p.wrap_t == w) && (dims < 3 || p.wrap_r == w);
    if all(Wrap::Repeat) {
        lanes::<RepeatAll>(tex, levels, faces, lambdas, stp, refs, out);
    } else if all(Wrap::ClampToEdge) {
        lanes::<EdgeAll>(tex, levels, faces, lambdas, stp, refs, out);
    } else {
        lanes::<AsGiven>(tex, levels, faces, lambdas, stp, refs, out);
    }
}

/// A wrap mode fixed at compile time for every axis, or `None` for the texture's own.
trait WrapChoice {
    const FIXED: Option<Wrap>;
    #[inline(always)]
    fn pick(w: Wrap) -> Wrap {
        match Self::FIXED {
            Some(f) => f,
            None => w,
        }
    }
}
struct RepeatAll;
impl WrapChoice for RepeatAll {
    const FIXED: Option<Wrap> = Some(Wrap::Repeat);
}
struct EdgeAll;
impl WrapChoice for EdgeAll {
    const FIXED: Option<Wrap> = Some(Wrap::ClampToEdge);
}
struct AsGiven;
impl WrapChoice for AsGiven {
    const FIXED: Option<Wrap> = None;
}

#[inline(always)]
fn lanes<W: WrapChoice>(
    tex: &Texture,
    levels: &Levels<'_>,
    faces: [usize; 4],
    lambdas: [f32; 4],
    stp: &[[f32; 3]; 4],
    refs: Option<[f32; 4]>,
    out: &mut [[f32; 4]; 4],
) {
    let p = &tex.params;
    let wraps = [W::pick(p.wrap_s), W::pick(p.wrap_t), W::pick(p.wrap_r)];
    let border = expand_texel(tex.format, p.border_color);
    // Explicit, not `[T; 4]::map`, which does not optimise away here.
    let picks = [
        pick(tex, levels, lambdas[0]),
        pick(tex, levels, lambdas[1]),
        pick(tex, levels, lambdas[2]),
        pick(tex, levels, lambdas[3]),
    ];
    match refs {
        None => {
            let tap = ColorTap { border };
            let uniform = faces == [0; 4] && picks[1..].iter().all(|pk| *pk == picks[0]);
            // Trilinear-style picks shared by the whole quad (λ is per quad, biases usually
            // uniform), 2D, no border reachable: two straight four-lane passes and a blend.
            if uniform && picks[0].f != 0.0 && W::FIXED.is_some() && dims_2d(levels) {
                let pk = picks[0];
                let (mut lo, mut hi) = ([[0.0f32; 4]; 4], [[0.0f32; 4]; 4]);
                for (level, dst) in [(pk.d1, &mut lo), (pk.d2, &mut hi)] {
                    let img = levels.image(0, level);
                    if pk.linear {
                        quad_linear_2d(&img, stp, wraps, border, dst);
                    } else {
                        quad_nearest_2d(&img, stp, wraps, border, dst);
                    }
                }
                for l in 0..4 {
                    out[l] = lerp4(lo[l], hi[l], pk.f);
                }
                return;
            }
            // The common case: one face, and every lane reads the same single level with the
            // same filter: one view for the quad.
            if uniform && picks[0].f == 0.0 {
                let img = levels.image(0, picks[0].d1);
                // 2D with REPEAT or CLAMP_TO_EDGE on both axes never reads a border texel:
                // the straight four-lane path.
                if W::FIXED.is_some() && img.uses_t && !img.uses_r {
                    if picks[0].linear {
                        quad_linear_2d(&img, stp, wraps, border, out);
                    } else {
                        quad_nearest_2d(&img, stp, wraps, border, out);
                    }
                    return;
                }
                for l in 0..4 {
                    out[l] = if picks[0].linear {
                        filter_linear(&img, stp[l], wraps, &tap)
                    } else {
                        filter_nearest(&img, stp[l], wraps, &tap)
                    };
                }
                return;
            }
            for l in 0..4 {
                out[l] = apply(levels, faces[l], picks[l], stp[l], wraps, &tap);
            }
        }
        Some(refs) => {
            for l in 0..4 {
                let r = refs[l];
                let tap = CompareTap {
                    border_depth: border[0],
                    // GL 2.1 §3.8.14: "r is clamped to the range [0, 1]".
                    reference: if r.is_nan() { 0.0 } else { r.clamp(0.0, 1.0) },
                    func: p.compare_func,
                };
                out[l] = apply(levels, faces[l], picks[l], stp[l], wraps, &tap);
            }
        }
    }
}

/// The four lanes' row offsets and columns, or their LINEAR taps, computed lane-parallel (the
/// loops have no data-dependent control flow, so they compile to straight, partly vector, code).
/// The indices are inside the image for the wrap modes this path is used with; the fetch is
/// still bounds checked (a miss reads the border) so a bug cannot read out of bounds.
#[inline(always)]
fn quad_nearest_2d(
    img: &LevelView<'_>,
    stp: &[[f32; 3]; 4],
    wraps: [Wrap; 3],
    border: [f32; 4],
    out: &mut [[f32; 4]; 4],
) {
    let mut idx = [0usize; 4];
    for l in 0..4 {
        let i = wrap_nearest(stp[l][0], img.width, wraps[0]);
        let j = wrap_nearest(stp[l][1], img.height, wraps[1]);
        idx[l] = j as usize * img.row() + i as usize;
    }
    for l in 0..4 {
        out[l] = img.texels.get(idx[l]).copied().unwrap_or(border);
    }
}

#[inline(always)]
fn quad_linear_2d(
    img: &LevelView<'_>,
    stp: &[[f32; 3]; 4],
    wraps: [Wrap; 3],
    border: [f32; 4],
    out: &mut [[f32; 4]; 4],
) {
    let (mut i0, mut i1, mut a) = ([0usize; 4], [0usize; 4], [0.0f32; 4]);
    let (mut r0, mut r1, mut b) = ([0usize; 4], [0usize; 4], [0.0f32; 4]);
    let row = img.row();
    for l in 0..4 {
        let (x0, x1, wa) = wrap_linear(stp[l][0], img.width, wraps[0]);
        let (y0, y1, wb) = wrap_linear(stp[l][1], img.height, wraps[1]);
        (i0[l], i1[l], a[l]) = (x0 as usize, x1 as usize, wa);
        (r0[l], r1[l], b[l]) = (y0 as usize * row, y1 as usize * row, wb);
    }
    let t = img.texels;
    let fetch = |k: usize| t.get(k).copied().unwrap_or(border);
    for l in 0..4 {
        let top = lerp4(fetch(r0[l] + i0[l]), fetch(r0[l] + i1[l]), a[l]);
        let bottom = lerp4(fetch(r1[l] + i0[l]), fetch(r1[l] + i1[l]), a[l]);
        out[l] = lerp4(top, bottom, b[l]);
    }
}

#[inline(always)]
fn dims_2d(levels: &Levels<'_>) -> bool {
    levels.dims == 2
}

/// Which level(s) one lane reads and how (GL 2.1 §3.8.9): level `d1` with NEAREST or LINEAR,
/// blended with weight `f` with level `d2` for the *_MIPMAP_LINEAR filters (`f = 0`: `d1` only).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Pick {
    pub(super) d1: usize,
    pub(super) d2: usize,
    pub(super) f: f32,
    pub(super) linear: bool,
}

#[inline(always)]
fn pick(tex: &Texture, levels: &Levels<'_>, lambda: f32) -> Pick {
    pick_in(&tex.params, levels.base, levels.q, lambda)
}

/// [`Pick`] for one λ with the levels `base..=q` (shared with the fast path).
#[inline(always)]
pub(super) fn pick_in(p: &SamplerParams, base: usize, q: usize, lambda: f32) -> Pick {
    let single = |d: usize, linear: bool| Pick {
        d1: d,
        d2: d,
        f: 0.0,
        linear,
    };
    if lambda <= switch_point(p.mag_filter, p.min_filter) {
        return single(base, p.mag_filter == MagFilter::Linear);
    }
    match p.min_filter {
        MinFilter::Nearest => single(base, false),
        MinFilter::Linear => single(base, true),
        MinFilter::NearestMipmapNearest => single(nearest_level(lambda, base, q), false),
        MinFilter::LinearMipmapNearest => single(nearest_level(lambda, base, q), true),
        MinFilter::NearestMipmapLinear | MinFilter::LinearMipmapLinear => {
            let linear = p.min_filter == MinFilter::LinearMipmapLinear;
            let (d1, d2, f) = linear_levels(lambda, base, q);
            if d1 == d2 {
                single(d1, linear)
            } else {
                Pick { d1, d2, f, linear }
            }
        }
    }
}

/// [`pick_in`] for one sampler state and level range, with everything that does not depend
/// on λ decided once (the fast path keeps one per plan): the same [`Pick`] for every λ, with
/// cheaper arithmetic for the λ a lookup meets (|λ| ≤ 2²⁰; others go through `pick_in`).
#[derive(Clone, Copy, Debug)]
pub(super) struct Picker {
    base: usize,
    q: usize,
    /// The switch-over point c and the magnification filter (λ ≤ c).
    switch: f32,
    mag_linear: bool,
    /// The minification filter: the level rule and whether each level is read LINEAR.
    rule: LevelRule,
    min_linear: bool,
    /// q − level_base, as `linear_levels` and `nearest_level` compare λ with it.
    span: f32,
    params: SamplerParams,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum LevelRule {
    /// NEAREST, LINEAR: level_base.
    Base,
    /// *_MIPMAP_NEAREST (`nearest_level`).
    Nearest,
    /// *_MIPMAP_LINEAR (`linear_levels`).
    Linear,
}

impl Picker {
    pub(super) fn new(p: &SamplerParams, base: usize, q: usize) -> Picker {
        let (rule, min_linear) = match p.min_filter {
            MinFilter::Nearest => (LevelRule::Base, false),
            MinFilter::Linear => (LevelRule::Base, true),
            MinFilter::NearestMipmapNearest => (LevelRule::Nearest, false),
            MinFilter::LinearMipmapNearest => (LevelRule::Nearest, true),
            MinFilter::NearestMipmapLinear => (LevelRule::Linear, false),
            MinFilter::LinearMipmapLinear => (LevelRule::Linear, true),
        };
        Picker {
            base,
            q,
            switch: switch_point(p.mag_filter, p.min_filter),
            mag_linear: p.mag_filter == MagFilter::Linear,
            rule,
            min_linear,
            span: (q - base) as f32,
            params: *p,
        }
    }

    /// `pick_in(p, base, q, lambda)`.
    #[inline(always)]
    pub(super) fn pick(&self, lambda: f32) -> Pick {
        let single = |d: usize, linear: bool| Pick {
            d1: d,
            d2: d,
            f: 0.0,
            linear,
        };
        // NaN, huge: the general form.
        let small = lambda.abs() <= 1_048_576.0;
        if !small {
            return pick_in(&self.params, self.base, self.q, lambda);
        }
        if lambda <= self.switch {
            return single(self.base, self.mag_linear);
        }
        match self.rule {
            LevelRule::Base => single(self.base, self.min_linear),
            LevelRule::Nearest => {
                // `nearest_level`: ⌈λ + ½⌉ − 1 levels above level_base for λ > ½, at most q.
                if lambda <= 0.5 {
                    return single(self.base, self.min_linear);
                }
                let up = ceil_small(lambda + 0.5);
                let d = (up - 1).min(self.q - self.base);
                single(self.base + d, self.min_linear)
            }
            LevelRule::Linear => {
                // `linear_levels`, and `pick_in`'s d1 = d2 case (λ at or past q).
                let lambda = lambda.max(0.0);
                if lambda >= self.span {
                    return single(self.q, self.min_linear);
                }
                let (fl, d) = floor_small(lambda);
                Pick {
                    d1: self.base + d,
                    d2: self.base + d + 1,
                    f: lambda - fl,
                    linear: self.min_linear,
                }
            }
        }
    }
}

/// 1.5 · 2²³: x + this rounds x (|x| ≤ 2²²) to an integer, in the low mantissa bits.
const MAGIC: f32 = 12_582_912.0;
const MAGIC_BITS: u32 = 0x4B40_0000;

/// ⌊x⌋ (as `floor` gives it, +0 for 0) and as an integer, for 0 ≤ x < 2²² (no float-to-int
/// conversion).
#[inline(always)]
fn floor_small(x: f32) -> (f32, usize) {
    let m = x + MAGIC;
    let r = m - MAGIC;
    let i = (m.to_bits() - MAGIC_BITS) as usize;
    if r > x { (r - 1.0, i - 1) } else { (r, i) }
}

/// ⌈x⌉ as an integer for 1 < x < 2²².
#[inline(always)]
fn ceil_small(x: f32) -> usize {
    let m = x + MAGIC;
    let i = (m.to_bits() - MAGIC_BITS) as usize;
    if m - MAGIC < x { i + 1 } else { i }
}

/// One lane's lookup per its [`Pick`].
#[inline(always)]
fn apply<T: Tap>(
    levels: &Levels<'_>,
    face: usize,
    pk: Pick,
    stp: [f32; 3],
    wraps: [Wrap; 3],
    tap: &T,
) -> [f32; 4] {
    let t1 = one_level(levels, face, pk.d1, pk.linear, stp, wraps, tap);
    if pk.f == 0.0 {
        return t1;
    }
    lerp4(
        t1,
        one_level(levels, face, pk.d2, pk.linear, stp, wraps, tap),
        pk.f,
    )
}

/// NEAREST or LINEAR on one level of one face.
#[inline(always)]
fn one_level<T: Tap>(
    levels: &Levels<'_>,
    face: usize,
    level: usize,
    linear: bool,
    stp: [f32; 3],
    wraps: [Wrap; 3],
    tap: &T,
) -> [f32; 4] {
    let img = levels.image(face, level);
    if linear {
        filter_linear(&img, stp, wraps, tap)
    } else {
        filter_nearest(&img, stp, wraps, tap)
    }
}

#[inline(always)]
pub(super) fn lerp4(a: [f32; 4], b: [f32; 4], f: f32) -> [f32; 4] {
    [
        a[0] + f * (b[0] - a[0]),
        a[1] + f * (b[1] - a[1]),
        a[2] + f * (b[2] - a[2]),
        a[3] + f * (b[3] - a[3]),
    ]
}

/// ⌊x⌋ without a libm call (baseline x86-64 has no SSE4.1 `roundss`, so `f32::floor` is a call
/// to `floorf`, which dominated the profile). Exact: every |x| ≥ 2²³ is already an integer.
#[inline(always)]
pub(super) fn floor(x: f32) -> f32 {
    if x.abs() < 8_388_608.0 {
        let t = x as i32 as f32;
        if t > x { t - 1.0 } else { t }
    } else {
        x
    }
}

/// ⌊x⌋ as an integer, x first clamped to ±2³⁰ (so the result and ±1 on it never overflow;
/// texel coordinates are far smaller); NaN gives 0.
#[inline(always)]
pub(super) fn ifloor(x: f32) -> i32 {
    let x = x.clamp(-1.0e9, 1.0e9);
    let t = x as i32;
    if t as f32 > x { t - 1 } else { t }
}

/// f − ⌊f⌋ whatever the sign of f (GL 2.1 §3.8.7, REPEAT).
#[inline(always)]
fn fract(f: f32) -> f32 {
    f - floor(f)
}

/// mirror(f) of GL 2.1 §3.8.7: frac f when ⌊f⌋ is even, 1 − frac f when odd.
#[inline(always)]
fn mirror(f: f32) -> f32 {
    let fl = floor(f);
    let fr = f - fl;
    // Floats of magnitude ≥ 2²⁴ are even integers.
    let odd = fl.abs() < 16_777_216.0 && (fl as i32) & 1 != 0;
    if odd { 1.0 - fr } else { fr }
}

/// Texel index of NEAREST along one axis of `size` texels (GL 2.1 eq. 3.19: i = ⌊u⌋, and
/// w_t − 1 at s = 1). Out of [0, size) means a border texel. CLAMP_TO_BORDER does not take the
/// s = 1 exception: s = 1 reads the border there, as in GL 3.0+'s wrap(⌊u⌋) and Mesa llvmpipe
/// (checked against it), where the literal GL 2.1 formula would read texel w_t − 1.
///
/// Clamping u to [½, size − ½] (CLAMP_TO_EDGE) or [0, size] (CLAMP) and then flooring is the
/// same as clamping ⌊u⌋ to [0, size − 1], which is what is done here.
#[inline(always)]
pub(super) fn wrap_nearest(s: f32, size: i32, wrap: Wrap) -> i32 {
    let s = if s.is_finite() { s } else { 0.0 };
    let n = size as f32;
    match wrap {
        // frac(s)·size can round up to size for tiny negative s: wrap that index to 0.
        Wrap::Repeat => {
            let i = ifloor(fract(s) * n);
            if i >= size { 0 } else { i }
        }
        Wrap::Clamp | Wrap::ClampToEdge => ifloor(s * n).clamp(0, size - 1),
        // Clamping s to [−1/2N, 1 + 1/2N] lets ⌊u⌋ reach −1 and N: border texels.
        Wrap::ClampToBorder => ifloor(s.clamp(-0.5 / n, 1.0 + 0.5 / n) * n),
        // "The mirrored coordinate is then clamped as described for CLAMP_TO_EDGE."
        Wrap::MirroredRepeat => ifloor(mirror(s) * n).clamp(0, size - 1),
    }
}

/// The two texel indices i0, i1 of LINEAR along one axis and the weight α of i1
/// (GL 2.1 eq. 3.20: i0 = ⌊u − ½⌋, i1 = i0 + 1, both mod size for REPEAT; α = frac(u − ½)).
/// Indices outside [0, size) are border texels (CLAMP and CLAMP_TO_BORDER reach them).
#[inline(always)]
pub(super) fn wrap_linear(s: f32, size: i32, wrap: Wrap) -> (i32, i32, f32) {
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
    let i0 = ifloor(x);
    let alpha = x - i0 as f32;
    match wrap {
        // u ∈ [0, size]: i0 ∈ [−1, size − 1], i1 ∈ [0, size]; wrapping is one compare each.
        Wrap::Repeat => {
            let i0 = if i0 < 0 { i0 + size } else { i0 };
            let i1 = if i0 + 1 >= size {
                i0 + 1 - size
            } else {
                i0 + 1
            };
            (i0, i1, alpha)
        }
        // α = 0 at the last texel: i1 would be a border texel of weight 0; keep it inside.
        Wrap::ClampToEdge | Wrap::MirroredRepeat => (i0, (i0 + 1).min(size - 1), alpha),
        Wrap::Clamp | Wrap::ClampToBorder => (i0, i0 + 1, alpha),
    }
}

/// NEAREST on one level; an unused dimension reads index 0.
#[inline(always)]
fn filter_nearest<T: Tap>(
    img: &LevelView<'_>,
    stp: [f32; 3],
    wraps: [Wrap; 3],
    tap: &T,
) -> [f32; 4] {
    let i = wrap_nearest(stp[0], img.width, wraps[0]);
    let j = if img.uses_t {
        wrap_nearest(stp[1], img.height, wraps[1])
    } else {
        0
    };
    let k = if img.uses_r {
        wrap_nearest(stp[2], img.depth, wraps[2])
    } else {
        0
    };
    tap.tap(img.texel(i, j, k))
}

/// LINEAR on one level: 2, 4 or 8 taps for 1D, 2D, 3D (GL 2.1 eq. 3.21 and its 1D/3D forms).
/// A dimension the lookup does not use (1D's t, 2D's r) is a single tap at index 0, so it never
/// reads border texels; a used dimension of size 1 filters like any other (CLAMP_TO_BORDER
/// still blends with the border there). Taps of weight 0 are still read and weighted by 0,
/// which keeps the path branch-free and changes nothing for finite texels.
#[inline(always)]
fn filter_linear<T: Tap>(
    img: &LevelView<'_>,
    stp: [f32; 3],
    wraps: [Wrap; 3],
    tap: &T,
) -> [f32; 4] {
    let (i0, i1, a) = wrap_linear(stp[0], img.width, wraps[0]);
    let row = |j: i32, k: i32| {
        lerp4(
            tap.tap(img.texel(i0, j, k)),
            tap.tap(img.texel(i1, j, k)),
            a,
        )
    };
    if !img.uses_t {
        return row(0, 0);
    }
    let (j0, j1, b) = wrap_linear(stp[1], img.height, wraps[1]);
    if !img.uses_r {
        return lerp4(row(j0, 0), row(j1, 0), b);
    }
    let (k0, k1, g) = wrap_linear(stp[2], img.depth, wraps[2]);
    let p0 = lerp4(row(j0, k0), row(j1, k0), b);
    let p1 = lerp4(row(j0, k1), row(j1, k1), b);
    lerp4(p0, p1, g)
}

#[cfg(test)]
mod tests {
    //! The libm-free floor helpers against `f32::floor` over a sweep of bit patterns.
    use super::{floor, fract, ifloor, mirror};

    /// Every 4099th bit pattern (all exponents and signs), plus the edges around integers.
    fn samples() -> impl Iterator<Item = f32> {
        let sweep = (0..u32::MAX / 4099).map(|i| f32::from_bits(i.wrapping_mul(4099)));
        let edges = (-70..70).flat_map(|i| {
            let x = i as f32 * 0.5;
            [x, x.next_up(), x.next_down()]
        });
        sweep.chain(edges).filter(|x| !x.is_nan())
    }

    /// `Picker::pick` is `pick_in` for every filter pair and level range, on λ around every
    /// integer and half (where the level rules switch) and across the whole range.
    #[test]
    fn picker_is_pick_in() {
        use super::{Picker, pick_in};
        use crate::texture::{MagFilter, MinFilter, SamplerParams};
        let mut lambdas = vec![f32::NAN, f32::INFINITY, f32::NEG_INFINITY, 0.0, -0.0, 3.0e9];
        for k in -80..80 {
            let mut x = k as f32 * 0.25;
            for _ in 0..40 {
                x = x.next_down();
            }
            for _ in 0..80 {
                lambdas.push(x);
                x = x.next_up();
            }
        }
        lambdas.extend(samples().filter(|x| x.abs() < 1.0e7).step_by(7));
        for min in [
            MinFilter::Nearest,
            MinFilter::Linear,
            MinFilter::NearestMipmapNearest,
            MinFilter::LinearMipmapNearest,
            MinFilter::NearestMipmapLinear,
            MinFilter::LinearMipmapLinear,
        ] {
            for mag in [MagFilter::Nearest, MagFilter::Linear] {
                let p = SamplerParams {
                    min_filter: min,
                    mag_filter: mag,
                    ..SamplerParams::default()
                };
                for (base, q) in [(0, 0), (0, 9), (2, 5), (3, 4), (1, 30)] {
                    let picker = Picker::new(&p, base, q);
                    for &l in &lambdas {
                        let (got, want) = (picker.pick(l), pick_in(&p, base, q, l));
                        assert_eq!(
                            (got.d1, got.d2, got.f.to_bits(), got.linear),
                            (want.d1, want.d2, want.f.to_bits(), want.linear),
                            "{min:?} {mag:?} levels {base}..={q} λ {l:e}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn floor_matches_std() {
        for x in samples() {
            // ±0 may come back as +0: equal as values, which is all the callers use.
            assert_eq!(floor(x), x.floor(), "floor({x:e})");
        }
    }

    #[test]
    fn ifloor_matches_std_in_range_and_saturates_outside() {
        for x in samples() {
            let want = x.clamp(-1.0e9, 1.0e9).floor() as i32;
            assert_eq!(ifloor(x), want, "ifloor({x:e})");
        }
        assert_eq!(ifloor(f32::NAN), 0);
        assert_eq!(ifloor(f32::INFINITY), 1_000_000_000);
    }

    #[test]
    fn fract_and_mirror_follow_gl() {
        for x in samples().filter(|x| x.abs() < 1.0e6) {
            let (fl, fr) = ((x as f64).floor(), x as f64 - (x as f64).floor());
            assert!(
                (fract(x) as f64 - fr).abs() <= 1e-6 * (1.0 + x.abs() as f64),
                "fract({x:e})"
            );
            let want = if fl.rem_euclid(2.0) == 0.0 {
                fr
            } else {
                1.0 - fr
            };
            let tol = 1e-6 * (1.0 + x.abs() as f64);
            assert!(
                (mirror(x) as f64 - want).abs() <= tol,
                "mirror({x:e}) = {}",
                mirror(x)
            );
        }
    }
}
