//! `noise1`–`noise4` (GLSL 1.10 §8.9): gradient ("Perlin") noise.
//!
//! GLSL asks for values in [−1, 1] with average 0, repeatable for the same input, C1 continuous,
//! statistically invariant under rotation and translation, and lets an implementation return
//! 0 (Mesa does). This is classic gradient noise: a pseudo-random gradient per integer lattice
//! point (an integer hash, no table), dotted with the offset to the point and blended with the
//! quintic fade 6t⁵ − 15t⁴ + 10t³, which makes it C2. It is 0 at every lattice point.
//!
//! The multilinear blend of corner contributions g·(f − c) is bounded by |g|·√N/2 (reached at
//! the cell centre), so each dimension's result is scaled by 1/(|g|max·√N/2) into [−1, 1];
//! a final clamp only guards rounding.

/// `noise1(x)` for `x` of 1 to 4 components (`float`, `vec2`, `vec3`, `vec4`); an empty slice
/// gives 0 and components past the fourth are ignored.
#[inline]
pub fn noise1(x: &[f32]) -> f32 {
    match x.len() {
        0 => 0.0,
        1 => gradient_noise([x[0]]),
        2 => gradient_noise([x[0], x[1]]),
        3 => gradient_noise([x[0], x[1], x[2]]),
        _ => gradient_noise([x[0], x[1], x[2], x[3]]),
    }
}

/// Offsets that decorrelate the components of `noise2`–`noise4`: far from the lattice's
/// integer points and from each other.
const OFFSETS: [[f32; 4]; 3] = [
    [19.34, 7.66, 3.23, 2.77],
    [5.47, 17.85, 11.04, 13.19],
    [23.54, 29.11, 31.91, 37.48],
];

fn shifted(x: &[f32], k: usize) -> [f32; 4] {
    let mut p = [0.0f32; 4];
    for (d, v) in x.iter().take(4).enumerate() {
        p[d] = v + OFFSETS[k][d];
    }
    p
}

/// `noise2(x)`: two decorrelated noise values.
#[inline]
pub fn noise2(x: &[f32]) -> [f32; 2] {
    let n = x.len().min(4);
    [noise1(x), noise1(&shifted(x, 0)[..n])]
}

/// `noise3(x)`: three decorrelated noise values.
#[inline]
pub fn noise3(x: &[f32]) -> [f32; 3] {
    let n = x.len().min(4);
    [
        noise1(x),
        noise1(&shifted(x, 0)[..n]),
        noise1(&shifted(x, 1)[..n]),
    ]
}

/// `noise4(x)`: four decorrelated noise values.
#[inline]
pub fn noise4(x: &[f32]) -> [f32; 4] {
    let n = x.len().min(4);
    [
        noise1(x),
        noise1(&shifted(x, 0)[..n]),
        noise1(&shifted(x, 1)[..n]),
        noise1(&shifted(x, 2)[..n]),
    ]
}

#[inline]
fn fade(t: f32) -> f32 {
    t * t * t * (t * (t * 6.0 - 15.0) + 10.0)
}

/// A 32-bit avalanche hash of a lattice point (murmur3's finaliser after each coordinate).
#[inline]
fn hash<const N: usize>(cell: [i32; N]) -> u32 {
    let mut h: u32 = 0x9E37_79B9;
    for c in cell {
        h ^= c as u32;
        h ^= h >> 16;
        h = h.wrapping_mul(0x85EB_CA6B);
        h ^= h >> 13;
        h = h.wrapping_mul(0xC2B2_AE35);
        h ^= h >> 16;
    }
    h
}

/// The gradient of a lattice point, and the largest gradient length of dimension N.
/// 1D: one of ±1/8 … ±8/8; 2D: the 8 unit directions at 45° steps; 3D: the 12 cube-edge
/// directions (±1, ±1, 0)…; 4D: the 32 directions with one zero and three ±1.
#[inline]
fn gradient<const N: usize>(h: u32) -> [f32; N] {
    let mut g = [0.0f32; N];
    let sign = |bit: u32| if h >> bit & 1 == 0 { 1.0 } else { -1.0 };
    match N {
        1 => g[0] = sign(3) * ((h & 7) + 1) as f32 / 8.0,
        2 => {
            const D: f32 = std::f32::consts::FRAC_1_SQRT_2;
            let dirs = [
                [1.0, 0.0],
                [D, D],
                [0.0, 1.0],
                [-D, D],
                [-1.0, 0.0],
                [-D, -D],
                [0.0, -1.0],
                [D, -D],
            ];
            let d = dirs[(h & 7) as usize];
            g[0] = d[0];
            g[1] = d[1];
        }
        _ => {
            // One zero component, ±1 elsewhere (Perlin's 3D edge set, its 4D analogue).
            let zero = (h >> 8) as usize % N;
            for (d, gd) in g.iter_mut().enumerate() {
                *gd = if d == zero { 0.0 } else { sign(d as u32) };
            }
        }
    }
    g
}

/// 1 / (|g|max · √N / 2) per dimension (see the module comment).
const SCALE: [f32; 5] = [
    0.0,
    2.0,                      // |g| ≤ 1, √1/2
    std::f32::consts::SQRT_2, // |g| = 1, √2/2
    0.816_496_6,              // |g| = √2, √3/2: 1/(√2·√3/2) = √(2/3)
    0.577_350_26,             // |g| = √3, √4/2: 1/√3
];

fn gradient_noise<const N: usize>(p: [f32; N]) -> f32 {
    let mut cell = [0i32; N];
    let mut f = [0.0f32; N];
    let mut w = [0.0f32; N];
    for d in 0..N {
        // Non-finite input reads as 0 (noise(0) = 0) rather than spreading NaN.
        let x = if p[d].is_finite() { p[d] } else { 0.0 };
        let fl = x.floor();
        // Far from 0 the lattice wraps (saturating cast, then wrapping arithmetic): the noise
        // stays defined, it just repeats.
        cell[d] = fl as i32;
        f[d] = x - fl;
        w[d] = fade(f[d]);
    }
    let mut sum = 0.0f32;
    for corner in 0..(1u32 << N) {
        let mut c = cell;
        let mut weight = 1.0f32;
        let mut off = f;
        for d in 0..N {
            if corner >> d & 1 == 1 {
                c[d] = c[d].wrapping_add(1);
                off[d] -= 1.0;
                weight *= w[d];
            } else {
                weight *= 1.0 - w[d];
            }
        }
        let g: [f32; N] = gradient(hash(c));
        let dot: f32 = (0..N).map(|d| g[d] * off[d]).sum();
        sum += weight * dot;
    }
    (sum * SCALE[N]).clamp(-1.0, 1.0)
}
