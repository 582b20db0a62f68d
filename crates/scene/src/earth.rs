//! Earth-like day and night maps for the course's day/night example, made here so the project
//! ships no third-party imagery: equirectangular (s = longitude, t = latitude from the south
//! pole, matching the `sphere` mesh's texcoords), continents from 3D value noise sampled on the
//! unit sphere (no seam at s = 0/1), polar ice, and city lights on land for the night side.

use crate::texture::TextureImage;

/// A lattice hash in [0, 1).
fn hash(x: i32, y: i32, z: i32, seed: u32) -> f64 {
    let mut h = (x as u32).wrapping_mul(0x8da6_b343)
        ^ (y as u32).wrapping_mul(0xd816_3841)
        ^ (z as u32).wrapping_mul(0xcb1a_b31f)
        ^ seed;
    h ^= h >> 13;
    h = h.wrapping_mul(0x5bd1_e995);
    h ^= h >> 15;
    (h & 0xff_ffff) as f64 / 16_777_216.0
}

/// Trilinear value noise with a smoothstep fade.
fn value_noise(p: [f64; 3], seed: u32) -> f64 {
    let i = p.map(|c| c.floor() as i32);
    let f = [0, 1, 2].map(|k| {
        let t = p[k] - p[k].floor();
        t * t * (3.0 - 2.0 * t)
    });
    let mut acc = 0.0;
    for corner in 0..8 {
        let d = [corner & 1, corner >> 1 & 1, corner >> 2 & 1];
        let w: f64 = (0..3)
            .map(|k| if d[k] == 1 { f[k] } else { 1.0 - f[k] })
            .product();
        acc += w * hash(i[0] + d[0], i[1] + d[1], i[2] + d[2], seed);
    }
    acc
}

fn fbm(p: [f64; 3], octaves: u32, seed: u32) -> f64 {
    let (mut sum, mut amp, mut freq, mut norm) = (0.0, 1.0, 1.0, 0.0);
    for o in 0..octaves {
        sum += amp * value_noise(p.map(|c| c * freq), seed.wrapping_add(o * 7919));
        norm += amp;
        amp *= 0.5;
        freq *= 2.0;
    }
    sum / norm
}

/// Per texel: (latitude in radians, point on the unit sphere).
fn sphere_point(i: u32, j: u32, w: u32, h: u32) -> (f64, [f64; 3]) {
    let lon = 2.0 * std::f64::consts::PI * (i as f64 + 0.5) / w as f64;
    let lat = std::f64::consts::PI * ((j as f64 + 0.5) / h as f64 - 0.5);
    (
        lat,
        [lat.cos() * lon.sin(), lat.sin(), lat.cos() * lon.cos()],
    )
}

fn land(p: [f64; 3]) -> f64 {
    fbm(p.map(|c| c * 1.6 + 3.0), 5, 17)
}

const SEA_LEVEL: f64 = 0.52;

fn mix(a: [f64; 3], b: [f64; 3], t: f64) -> [f64; 3] {
    let t = t.clamp(0.0, 1.0);
    [0, 1, 2].map(|k| a[k] + (b[k] - a[k]) * t)
}

fn rgba(c: [f64; 3]) -> [u8; 4] {
    let q = |v: f64| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
    [q(c[0]), q(c[1]), q(c[2]), 255]
}

/// The day map: oceans, green-to-brown land, white poles.
pub fn day(w: u32, h: u32) -> TextureImage {
    let texels = (0..h)
        .flat_map(|j| (0..w).map(move |i| (i, j)))
        .map(|(i, j)| {
            let (lat, p) = sphere_point(i, j, w, h);
            let e = land(p);
            let ice = lat.abs() > 1.22 + 0.08 * (fbm(p.map(|c| c * 6.0), 2, 5) - 0.5);
            let c = if ice {
                [0.93, 0.95, 0.97]
            } else if e < SEA_LEVEL {
                mix(
                    [0.02, 0.08, 0.30],
                    [0.10, 0.30, 0.55],
                    (e - 0.3) / (SEA_LEVEL - 0.3),
                )
            } else {
                let dry = fbm(p.map(|c| c * 4.0 + 11.0), 3, 23)
                    + 0.4 * (1.0 - lat.abs() / 1.3).max(0.0)
                    - 0.2;
                let base = mix([0.16, 0.42, 0.14], [0.62, 0.52, 0.32], (dry - 0.35) * 2.5);
                mix(base, [0.45, 0.40, 0.36], (e - 0.68) * 5.0)
            };
            rgba(c)
        })
        .collect();
    TextureImage {
        width: w,
        height: h,
        texels,
    }
}

/// The night map: dark oceans and land, warm city lights scattered on land away from the poles.
pub fn night(w: u32, h: u32) -> TextureImage {
    let texels = (0..h)
        .flat_map(|j| (0..w).map(move |i| (i, j)))
        .map(|(i, j)| {
            let (lat, p) = sphere_point(i, j, w, h);
            let e = land(p);
            if e < SEA_LEVEL + 0.01 || lat.abs() > 1.1 {
                return rgba([0.01, 0.01, 0.03]);
            }
            let cities = fbm(p.map(|c| c * 18.0), 2, 99);
            let lit = ((cities - 0.58) * 6.0).clamp(0.0, 1.0);
            rgba(mix([0.03, 0.03, 0.02], [1.0, 0.82, 0.45], lit))
        })
        .collect();
    TextureImage {
        width: w,
        height: h,
        texels,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn maps_have_land_sea_ice_and_lights() {
        let d = day(64, 32);
        let n = night(64, 32);
        let blue = d
            .texels
            .iter()
            .filter(|t| t[2] > t[0] && t[2] > t[1])
            .count();
        let green = d
            .texels
            .iter()
            .filter(|t| t[1] > t[0] && t[1] > t[2])
            .count();
        assert!(
            blue > 64 * 32 / 5 && green > 64 * 32 / 20,
            "blue {blue}, green {green}"
        );
        assert!(
            d.texels[..64].iter().all(|t| t[0] > 200),
            "the south pole row is ice"
        );
        let lit = n.texels.iter().filter(|t| t[0] > 128).count();
        assert!(lit > 10 && lit < 64 * 32 / 3, "lit {lit}");
        // s = 0 and s = 1 meet without a seam: the noise is sampled on the sphere.
        let row = 16;
        let (a, b) = (d.texel(0, row), d.texel(63, row));
        assert!(
            a.iter().zip(b).all(|(x, y)| x.abs_diff(y) < 60),
            "{a:?} vs {b:?}"
        );
    }
}
