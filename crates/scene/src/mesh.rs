//! Meshes: the built-in ones, defined exactly (docs/scene-format.md repeats each definition so any
//! GL program can rebuild them), and the shape every mesh takes on its way to `glDrawArrays` /
//! `glDrawElements`.

use crate::model::ObjectDesc;

/// The GL primitive a mesh is drawn with (GL 2.1 §2.6.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Primitive {
    Triangles,
    TriangleStrip,
}

/// glDrawArrays over all vertices, or glDrawElements over `indices`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DrawStyle {
    Arrays,
    Elements,
}

/// Vertex arrays plus how to draw them. `normals`, `texcoords` and `colors` are each either
/// empty (the attribute keeps its current value, glNormal/glTexCoord/glColor) or as long as
/// `positions`.
#[derive(Clone, Debug, PartialEq)]
pub struct Mesh {
    pub positions: Vec<[f32; 3]>,
    pub normals: Vec<[f32; 3]>,
    pub texcoords: Vec<[f32; 2]>,
    pub colors: Vec<[f32; 4]>,
    pub indices: Vec<u32>,
    pub primitive: Primitive,
    pub draw: DrawStyle,
}

impl Mesh {
    /// The number of vertices glDrawArrays or glDrawElements is given.
    pub fn draw_count(&self) -> usize {
        match self.draw {
            DrawStyle::Arrays => self.positions.len(),
            DrawStyle::Elements => self.indices.len(),
        }
    }
}

/// The names [`builtin`] knows.
pub const BUILTIN_NAMES: &[&str] = &["square", "cube8", "cube", "sphere", "torus", "plane"];

/// Parameters of the parametric built-ins (defaults in [`MeshParams::default`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeshParams {
    pub stacks: Option<u32>,
    pub slices: Option<u32>,
    pub major_radius: f32,
    pub minor_radius: f32,
    pub subdivisions: u32,
}

impl Default for MeshParams {
    fn default() -> Self {
        MeshParams {
            stacks: None,
            slices: None,
            major_radius: 0.7,
            minor_radius: 0.3,
            subdivisions: 1,
        }
    }
}

impl MeshParams {
    pub fn from_object(o: &ObjectDesc) -> Self {
        let d = MeshParams::default();
        MeshParams {
            stacks: o.stacks,
            slices: o.slices,
            major_radius: o.major_radius.unwrap_or(d.major_radius),
            minor_radius: o.minor_radius.unwrap_or(d.minor_radius),
            subdivisions: o.subdivisions.unwrap_or(d.subdivisions),
        }
    }
}

/// A built-in mesh by name; `Err` says what is wrong with the parameters. `Ok(None)`: no such
/// built-in (the caller may try a file).
pub fn builtin(name: &str, p: &MeshParams) -> Result<Option<Mesh>, String> {
    let check = |what: &str, v: u32, min: u32| {
        if v < min || v > 4096 {
            Err(format!(
                "`{what}` = {v} is out of range for `{name}` ({min}..=4096)"
            ))
        } else {
            Ok(v)
        }
    };
    Ok(Some(match name {
        "square" => square(),
        "cube8" => cube8(),
        "cube" => cube(),
        "sphere" => {
            let (s, l) = (
                check("stacks", p.stacks.unwrap_or(32), 2)?,
                check("slices", p.slices.unwrap_or(64), 3)?,
            );
            grid_budget(name, s, l)?;
            sphere(s, l)
        }
        "torus" => {
            if !(p.major_radius.is_finite() && p.minor_radius.is_finite()) {
                return Err("torus radii must be finite numbers".into());
            }
            let (s, l) = (
                check("stacks", p.stacks.unwrap_or(32), 3)?,
                check("slices", p.slices.unwrap_or(16), 3)?,
            );
            grid_budget(name, s, l)?;
            torus(s, l, p.major_radius, p.minor_radius)
        }
        "plane" => {
            let n = check("subdivisions", p.subdivisions, 1)?;
            grid_budget(name, n, n)?;
            plane(n)
        }
        _ => return Ok(None),
    }))
}

/// At most 4M vertices, so a typo cannot ask for gigabytes.
fn grid_budget(name: &str, a: u32, b: u32) -> Result<(), String> {
    let n = (a as u64 + 1) * (b as u64 + 1);
    if n > 4 << 20 {
        Err(format!(
            "`{name}` with {a} x {b} has {n} vertices, more than 4M"
        ))
    } else {
        Ok(())
    }
}

/// The course's square: a 4-vertex TRIANGLE_STRIP, glDrawArrays(GL_TRIANGLE_STRIP, 0, 4).
pub fn square() -> Mesh {
    let positions: Vec<[f32; 3]> = vec![
        [-1.0, -1.0, 0.0],
        [-1.0, 1.0, 0.0],
        [1.0, -1.0, 0.0],
        [1.0, 1.0, 0.0],
    ];
    let texcoords = positions
        .iter()
        .map(|p| [(p[0] + 1.0) / 2.0, (p[1] + 1.0) / 2.0])
        .collect();
    Mesh {
        normals: vec![[0.0, 0.0, 1.0]; 4],
        texcoords,
        colors: vec![
            [1.0, 0.0, 0.0, 1.0],
            [0.0, 1.0, 0.0, 1.0],
            [0.0, 0.0, 1.0, 1.0],
            [1.0, 1.0, 0.0, 1.0],
        ],
        positions,
        indices: Vec::new(),
        primitive: Primitive::TriangleStrip,
        draw: DrawStyle::Arrays,
    }
}

/// The 12 triangles of [`cube8`], counter-clockwise seen from outside.
pub const CUBE8_INDICES: [u32; 36] = [
    4, 5, 7, 4, 7, 6, // +z
    0, 2, 3, 0, 3, 1, // -z
    1, 3, 7, 1, 7, 5, // +x
    0, 4, 6, 0, 6, 2, // -x
    2, 6, 7, 2, 7, 3, // +y
    0, 1, 5, 0, 5, 4, // -y
];

/// The course's 8-vertex cube: vertex k has x = bit 0, y = bit 1, z = bit 2 of k (0 → -1,
/// 1 → +1), normal = position/√3, colour ((x+1)/2, (y+1)/2, (z+1)/2, 1), texcoord
/// ((x+1)/2, (y+1)/2).
pub fn cube8() -> Mesh {
    let bit = |k: u32, b: u32| if k >> b & 1 == 1 { 1.0f32 } else { -1.0 };
    let positions: Vec<[f32; 3]> = (0..8).map(|k| [bit(k, 0), bit(k, 1), bit(k, 2)]).collect();
    let inv_sqrt3 = (1.0f64 / 3.0f64.sqrt()) as f32;
    Mesh {
        normals: positions.iter().map(|p| p.map(|c| c * inv_sqrt3)).collect(),
        colors: positions
            .iter()
            .map(|p| {
                [
                    (p[0] + 1.0) / 2.0,
                    (p[1] + 1.0) / 2.0,
                    (p[2] + 1.0) / 2.0,
                    1.0,
                ]
            })
            .collect(),
        texcoords: positions
            .iter()
            .map(|p| [(p[0] + 1.0) / 2.0, (p[1] + 1.0) / 2.0])
            .collect(),
        positions,
        indices: CUBE8_INDICES.to_vec(),
        primitive: Primitive::Triangles,
        draw: DrawStyle::Elements,
    }
}

/// Faces of [`cube`] in order: (normal n, s axis u, t axis v) with u × v = n, so each face is
/// counter-clockwise from outside.
pub const CUBE_FACES: [([f32; 3], [f32; 3], [f32; 3]); 6] = [
    ([1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]),
    ([-1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]),
    ([0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]),
    ([0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
    ([0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
    ([0.0, 0.0, -1.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
];

/// A 24-vertex cube (±1): face f has vertices 4f..4f+3 at n + (2s-1)u + (2t-1)v for
/// (s, t) = (0,0), (1,0), (1,1), (0,1), texcoord (s, t), flat normal n; triangles
/// (4f, 4f+1, 4f+2) and (4f, 4f+2, 4f+3). No colours (glColor applies).
pub fn cube() -> Mesh {
    let mut m = empty(Primitive::Triangles, DrawStyle::Elements);
    for (f, (n, u, v)) in CUBE_FACES.iter().enumerate() {
        for (s, t) in [(0.0f32, 0.0f32), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)] {
            let (a, b) = (2.0 * s - 1.0, 2.0 * t - 1.0);
            m.positions
                .push([0, 1, 2].map(|c| n[c] + a * u[c] + b * v[c]));
            m.normals.push(*n);
            m.texcoords.push([s, t]);
        }
        let base = 4 * f as u32;
        m.indices
            .extend([base, base + 1, base + 2, base, base + 2, base + 3]);
    }
    m
}

/// The unit UV sphere: vertex (i, j), i = 0..=stacks, j = 0..=slices, index i*(slices+1)+j;
/// θ = πi/stacks, φ = 2πj/slices; position = normal = (sin θ sin φ, −cos θ, sin θ cos φ)
/// computed in f64 and rounded; texcoord (j/slices, i/stacks); colour 0.5·p + 0.5 (alpha 1);
/// triangles (a, b, d), (a, d, c) for a = (i, j), b = (i, j+1), c = (i+1, j), d = (i+1, j+1).
pub fn sphere(stacks: u32, slices: u32) -> Mesh {
    let mut m = empty(Primitive::Triangles, DrawStyle::Elements);
    for i in 0..=stacks {
        let theta = std::f64::consts::PI * i as f64 / stacks as f64;
        for j in 0..=slices {
            let phi = 2.0 * std::f64::consts::PI * j as f64 / slices as f64;
            let p = [
                (theta.sin() * phi.sin()) as f32,
                (-theta.cos()) as f32,
                (theta.sin() * phi.cos()) as f32,
            ];
            m.positions.push(p);
            m.normals.push(p);
            m.texcoords.push([
                (j as f64 / slices as f64) as f32,
                (i as f64 / stacks as f64) as f32,
            ]);
            m.colors
                .push([0.5 * p[0] + 0.5, 0.5 * p[1] + 0.5, 0.5 * p[2] + 0.5, 1.0]);
        }
    }
    grid_indices(
        &mut m.indices,
        stacks,
        slices,
        |i, j| i * (slices + 1) + j,
        true,
    );
    m
}

/// A torus around the z axis: vertex (i, j), i = 0..=stacks around the ring (φ = 2πi/stacks),
/// j = 0..=slices around the tube (θ = 2πj/slices), index i*(slices+1)+j; normal
/// n = (cos θ cos φ, cos θ sin φ, sin θ), position (R cos φ, R sin φ, 0) + r·n (f64, rounded);
/// texcoord (i/stacks, j/slices); triangles (a, b, d), (a, d, c) for a = (i, j), b = (i+1, j),
/// c = (i, j+1), d = (i+1, j+1) (counter-clockwise from outside).
pub fn torus(stacks: u32, slices: u32, major: f32, minor: f32) -> Mesh {
    let (major, minor) = (major as f64, minor as f64);
    let mut m = empty(Primitive::Triangles, DrawStyle::Elements);
    for i in 0..=stacks {
        let phi = 2.0 * std::f64::consts::PI * i as f64 / stacks as f64;
        for j in 0..=slices {
            let theta = 2.0 * std::f64::consts::PI * j as f64 / slices as f64;
            let n = [
                theta.cos() * phi.cos(),
                theta.cos() * phi.sin(),
                theta.sin(),
            ];
            m.normals.push(n.map(|c| c as f32));
            m.positions.push([
                (major * phi.cos() + minor * n[0]) as f32,
                (major * phi.sin() + minor * n[1]) as f32,
                (minor * n[2]) as f32,
            ]);
            m.texcoords.push([
                (i as f64 / stacks as f64) as f32,
                (j as f64 / slices as f64) as f32,
            ]);
        }
    }
    grid_indices(
        &mut m.indices,
        stacks,
        slices,
        |i, j| i * (slices + 1) + j,
        false,
    );
    m
}

/// The plane y = 0, x and z in [-1, 1], facing +y: vertex (i, j), i, j = 0..=n, index
/// j*(n+1)+i, position (-1 + 2i/n, 0, 1 - 2j/n), texcoord (i/n, j/n), normal (0, 1, 0);
/// triangles (a, b, d), (a, d, c) for a = (i, j), b = (i+1, j), c = (i, j+1), d = (i+1, j+1).
pub fn plane(n: u32) -> Mesh {
    let mut m = empty(Primitive::Triangles, DrawStyle::Elements);
    for j in 0..=n {
        for i in 0..=n {
            let (s, t) = ((i as f64 / n as f64) as f32, (j as f64 / n as f64) as f32);
            m.positions.push([-1.0 + 2.0 * s, 0.0, 1.0 - 2.0 * t]);
            m.normals.push([0.0, 1.0, 0.0]);
            m.texcoords.push([s, t]);
        }
    }
    grid_indices(&mut m.indices, n, n, |i, j| j * (n + 1) + i, false);
    m
}

fn empty(primitive: Primitive, draw: DrawStyle) -> Mesh {
    Mesh {
        positions: Vec::new(),
        normals: Vec::new(),
        texcoords: Vec::new(),
        colors: Vec::new(),
        indices: Vec::new(),
        primitive,
        draw,
    }
}

/// Two triangles (a, b, d), (a, d, c) per grid cell. `second_is_b`: b = (i, j+1) and
/// c = (i+1, j) (the sphere's naming); otherwise b = (i+1, j), c = (i, j+1).
fn grid_indices(
    out: &mut Vec<u32>,
    ni: u32,
    nj: u32,
    idx: impl Fn(u32, u32) -> u32,
    second_is_b: bool,
) {
    for i in 0..ni {
        for j in 0..nj {
            let a = idx(i, j);
            let (b, c) = if second_is_b {
                (idx(i, j + 1), idx(i + 1, j))
            } else {
                (idx(i + 1, j), idx(i, j + 1))
            };
            let d = idx(i + 1, j + 1);
            out.extend([a, b, d, a, d, c]);
        }
    }
}

/// Smooth per-vertex normals: the normalised sum of the (area-weighted) normals of the triangles
/// using each vertex; (0, 0, 1) where that sum vanishes.
pub fn smooth_normals(positions: &[[f32; 3]], triangles: &[u32]) -> Vec<[f32; 3]> {
    let mut acc = vec![[0.0f64; 3]; positions.len()];
    for t in triangles.chunks_exact(3) {
        let [a, b, c] = [t[0], t[1], t[2]].map(|i| positions[i as usize].map(|v| v as f64));
        let e1 = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let e2 = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
        let n = [
            e1[1] * e2[2] - e1[2] * e2[1],
            e1[2] * e2[0] - e1[0] * e2[2],
            e1[0] * e2[1] - e1[1] * e2[0],
        ];
        for &i in t {
            for k in 0..3 {
                acc[i as usize][k] += n[k];
            }
        }
    }
    acc.iter()
        .map(|n| {
            let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
            if len > 0.0 {
                n.map(|c| (c / len) as f32)
            } else {
                [0.0, 0.0, 1.0]
            }
        })
        .collect()
}
