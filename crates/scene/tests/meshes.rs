//! Built-in meshes against their written definitions (docs/scene-format.md), recomputed here.

use vitrail_scene::mesh::{self, CUBE8_INDICES, DrawStyle, MeshParams, Primitive};

#[test]
fn square_is_the_course_strip() {
    let m = mesh::square();
    assert_eq!(
        m.positions,
        vec![
            [-1.0, -1.0, 0.0],
            [-1.0, 1.0, 0.0],
            [1.0, -1.0, 0.0],
            [1.0, 1.0, 0.0]
        ]
    );
    assert_eq!(
        m.texcoords,
        vec![[0.0, 0.0], [0.0, 1.0], [1.0, 0.0], [1.0, 1.0]]
    );
    assert_eq!(
        m.colors,
        vec![
            [1.0, 0.0, 0.0, 1.0],
            [0.0, 1.0, 0.0, 1.0],
            [0.0, 0.0, 1.0, 1.0],
            [1.0, 1.0, 0.0, 1.0]
        ]
    );
    assert_eq!(m.normals, vec![[0.0, 0.0, 1.0]; 4]);
    assert_eq!(
        (m.primitive, m.draw, m.draw_count()),
        (Primitive::TriangleStrip, DrawStyle::Arrays, 4)
    );
}

#[test]
fn cube8_vertices_and_indices() {
    let m = mesh::cube8();
    assert_eq!(m.positions.len(), 8);
    assert_eq!(m.positions[0], [-1.0, -1.0, -1.0]);
    assert_eq!(m.positions[5], [1.0, -1.0, 1.0]);
    assert_eq!(m.positions[6], [-1.0, 1.0, 1.0]);
    assert_eq!(m.colors[6], [0.0, 1.0, 1.0, 1.0]);
    assert_eq!(m.texcoords[3], [1.0, 1.0]);
    let s = 1.0 / 3.0f32.sqrt();
    assert!((m.normals[7][0] - s).abs() < 1e-7 && (m.normals[0][2] + s).abs() < 1e-7);
    assert_eq!(
        m.indices,
        vec![
            4, 5, 7, 4, 7, 6, 0, 2, 3, 0, 3, 1, 1, 3, 7, 1, 7, 5, 0, 4, 6, 0, 6, 2, 2, 6, 7, 2, 7,
            3, 0, 1, 5, 0, 5, 4
        ]
    );
    assert_eq!(m.indices, CUBE8_INDICES.to_vec());
    assert_eq!(
        (m.primitive, m.draw),
        (Primitive::Triangles, DrawStyle::Elements)
    );
}

fn sub(a: [f32; 3], b: [f32; 3]) -> [f64; 3] {
    [0, 1, 2].map(|k| a[k] as f64 - b[k] as f64)
}
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Every non-degenerate triangle faces away from `centre_of(tri)`: counter-clockwise from outside.
fn assert_ccw_outside(m: &vitrail_scene::Mesh, inside: impl Fn([f32; 3]) -> [f32; 3]) {
    let mut checked = 0;
    for t in m.indices.chunks_exact(3) {
        let [a, b, c] = [t[0], t[1], t[2]].map(|i| m.positions[i as usize]);
        let n = cross(sub(b, a), sub(c, a));
        if dot(n, n) < 1e-12 {
            continue; // pole triangles of the sphere are degenerate
        }
        let centroid = [0, 1, 2].map(|k| (a[k] + b[k] + c[k]) / 3.0);
        assert!(
            dot(n, sub(centroid, inside(centroid))) > 0.0,
            "triangle {t:?} faces inwards"
        );
        checked += 1;
    }
    assert!(checked > 0);
}

#[test]
fn cube8_and_cube_wind_counter_clockwise_from_outside() {
    assert_ccw_outside(&mesh::cube8(), |_| [0.0; 3]);
    let c = mesh::cube();
    assert_eq!((c.positions.len(), c.indices.len()), (24, 36));
    assert_ccw_outside(&c, |_| [0.0; 3]);
    // Flat normals: each face's 4 vertices share one axis-aligned normal lying on that face.
    for f in 0..6 {
        let n = c.normals[4 * f];
        for v in 0..4 {
            assert_eq!(c.normals[4 * f + v], n);
            assert_eq!(
                dot(
                    c.positions[4 * f + v].map(|x| x as f64),
                    n.map(|x| x as f64)
                ),
                1.0
            );
        }
    }
    assert_eq!(
        c.texcoords[0..4],
        [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]
    );
}

#[test]
fn sphere_follows_the_formula() {
    let (s, l) = (5u32, 7u32);
    let m = mesh::builtin(
        "sphere",
        &MeshParams {
            stacks: Some(s),
            slices: Some(l),
            ..Default::default()
        },
    )
    .unwrap()
    .unwrap();
    assert_eq!(m.positions.len(), ((s + 1) * (l + 1)) as usize);
    assert_eq!(m.indices.len(), (6 * s * l) as usize);
    for (i, j) in [(0u32, 0u32), (1, 2), (2, 5), (3, 7), (5, 3)] {
        let k = (i * (l + 1) + j) as usize;
        let th = std::f64::consts::PI * i as f64 / s as f64;
        let ph = 2.0 * std::f64::consts::PI * j as f64 / l as f64;
        let want = [
            (th.sin() * ph.sin()) as f32,
            (-th.cos()) as f32,
            (th.sin() * ph.cos()) as f32,
        ];
        assert_eq!(m.positions[k], want, "vertex ({i}, {j})");
        assert_eq!(m.normals[k], want);
        assert_eq!(m.texcoords[k], [j as f32 / l as f32, i as f32 / s as f32]);
        assert_eq!(
            m.colors[k],
            [
                0.5 * want[0] + 0.5,
                0.5 * want[1] + 0.5,
                0.5 * want[2] + 0.5,
                1.0
            ]
        );
    }
    // Cell (i, j) = (1, 2): a = 1*8+2, b = a+1, c = a+8, d = c+1; triangles (a,b,d), (a,d,c).
    let (ci, cj) = (1, 2);
    let cell = (ci * l + cj) as usize * 6;
    assert_eq!(m.indices[cell..cell + 6], [10, 11, 19, 10, 19, 18]);
    assert_ccw_outside(&m, |_| [0.0; 3]);
    let d = mesh::builtin("sphere", &MeshParams::default())
        .unwrap()
        .unwrap();
    assert_eq!(d.positions.len(), 33 * 65);
}

#[test]
fn torus_and_plane() {
    let t = mesh::builtin("torus", &MeshParams::default())
        .unwrap()
        .unwrap();
    assert_eq!(t.positions.len(), 33 * 17);
    assert_eq!(t.indices.len(), 6 * 32 * 16);
    // Outside = away from the tube's centre circle (radius 0.7 in the xy plane).
    assert_ccw_outside(&t, |p| {
        let r = ((p[0] * p[0] + p[1] * p[1]) as f64).sqrt();
        [
            (p[0] as f64 * 0.7 / r) as f32,
            (p[1] as f64 * 0.7 / r) as f32,
            0.0,
        ]
    });
    let p = mesh::plane(3);
    assert_eq!((p.positions.len(), p.indices.len()), (16, 54));
    assert_eq!(p.positions[1], [-1.0 + 2.0 / 3.0, 0.0, 1.0]);
    assert_eq!(p.positions[15], [1.0, 0.0, -1.0]);
    assert_ccw_outside(&p, |c| [c[0], -1.0, c[2]]);
}

#[test]
fn bad_parameters_and_unknown_names() {
    assert!(
        mesh::builtin(
            "sphere",
            &MeshParams {
                stacks: Some(1),
                ..Default::default()
            }
        )
        .is_err()
    );
    assert!(
        mesh::builtin(
            "torus",
            &MeshParams {
                slices: Some(100_000),
                ..Default::default()
            }
        )
        .is_err()
    );
    assert_eq!(mesh::builtin("teacup", &MeshParams::default()), Ok(None));
    let huge = MeshParams {
        stacks: Some(4096),
        slices: Some(4096),
        ..Default::default()
    };
    assert!(mesh::builtin("sphere", &huge).unwrap_err().contains("4M"));
}

#[test]
fn obj_without_normals_gets_smooth_normals() {
    let dir = std::env::temp_dir().join(format!("vitrail-scene-obj-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("tri.obj");
    // Two triangles of the z = 0 plane sharing an edge, plus texcoords.
    std::fs::write(&path, "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\nf 1/1 2/2 3/3\nf 2/2 4/4 3/3\n").unwrap();
    let m = vitrail_scene::obj::load_obj(&path).unwrap();
    assert_eq!(m.positions.len(), 4);
    assert_eq!(m.indices.len(), 6);
    assert_eq!(m.texcoords.len(), 4);
    for n in &m.normals {
        assert_eq!(*n, [0.0, 0.0, 1.0]);
    }
    assert!(vitrail_scene::obj::load_obj(&dir.join("absent.obj")).is_err());
    std::fs::remove_dir_all(&dir).unwrap();
}
