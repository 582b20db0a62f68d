//! Cube map lookups (GL 2.1 §3.8.6): face selection by the major axis, then a 2D lookup of the
//! face at (s, t).

use super::complete::Levels;
use super::{BaseFormat, Lod, Texture, depth_texel, filter, lod};

/// The face (GL order +X, −X, +Y, −Y, +Z, −Z) whose major axis `dir` points along. GL 2.1
/// §3.8.6 lets the implementation break ties; like Mesa llvmpipe (checked against it), z wins
/// over x and y, then y over x.
#[inline]
pub(super) fn face_of(dir: [f32; 3]) -> usize {
    let [x, y, z] = [dir[0].abs(), dir[1].abs(), dir[2].abs()];
    if z >= x && z >= y {
        if dir[2] >= 0.0 { 4 } else { 5 }
    } else if y >= x {
        if dir[1] >= 0.0 { 2 } else { 3 }
    } else if dir[0] >= 0.0 {
        0
    } else {
        1
    }
}

/// (s, t) of `dir` on `face` per GL 2.1 table 3.21: s = ½(s_c/|m_a| + 1), t = ½(t_c/|m_a| + 1).
/// A zero direction gives NaN, which the wrap step reads as 0.
#[inline]
pub(super) fn face_coords(dir: [f32; 3], face: usize) -> [f32; 3] {
    let [rx, ry, rz] = dir;
    let (sc, tc, ma) = match face {
        0 => (-rz, -ry, rx),
        1 => (rz, -ry, rx),
        2 => (rx, rz, ry),
        3 => (rx, -rz, ry),
        4 => (rx, -ry, rz),
        _ => (-rx, -ry, rz),
    };
    let inv = 1.0 / ma.abs();
    [0.5 * (sc * inv + 1.0), 0.5 * (tc * inv + 1.0), 0.0]
}

/// Sample a quad of a (cube complete) cube map. Each lane reads its own face; ρ is computed
/// from all four directions projected on lane 0's face, so a quad straddling an edge still
/// gets continuous derivatives.
pub(super) fn sample_quad(
    tex: &Texture,
    levels: &Levels<'_>,
    unit_bias: f32,
    coords: &[[f32; 4]; 4],
    lod: Lod,
    out: &mut [[f32; 4]; 4],
) {
    // Explicit per-lane arrays: `[T; 4]::map` does not optimise away in this hot path.
    let dir = |l: usize| [coords[l][0], coords[l][1], coords[l][2]];
    let dirs = [dir(0), dir(1), dir(2), dir(3)];
    let face0 = face_of(dirs[0]);
    let on0 = |l: usize| face_coords(dirs[l], face0);
    let projected = [on0(0), on0(1), on0(2), on0(3)];
    let scale = levels.image(0, levels.base).scale(2);
    let lambdas = lod::lambdas(lod, &projected, scale, &tex.params, unit_bias);
    let faces = [
        face_of(dirs[0]),
        face_of(dirs[1]),
        face_of(dirs[2]),
        face_of(dirs[3]),
    ];
    let mut st = projected;
    for lane in 0..4 {
        if faces[lane] != face0 {
            st[lane] = face_coords(dirs[lane], faces[lane]);
        }
    }
    filter::sample_lanes(tex, levels, faces, lambdas, &st, None, out);
    // GL 2.1 has no depth cube maps; expanding keeps a depth texture consistent with 2D.
    if tex.format == BaseFormat::DepthComponent {
        for texel in out.iter_mut() {
            *texel = depth_texel(tex.params.depth_mode, texel[0]);
        }
    }
}
