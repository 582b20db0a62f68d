//! The course examples run as tests: every listing draws without a GL error, its image is
//! compared with a golden PNG made by vitrail (`tests/golden/<name>.png`, a regression guard;
//! `VITRAIL_BLESS=1` rewrites them), and hand-checkable pixels are probed. On a mismatch the
//! actual image and an amplified diff are written under `target/gl-golden/`.

use std::path::PathBuf;

use vitrail_gl::{self as gl, Context, course};

const SIZE: u32 = 128;
/// Largest per-channel difference accepted against a golden image.
const TOLERANCE: u8 = 3;

fn render(name: &str) -> Context {
    let (_, draw) = course::EXAMPLES
        .iter()
        .find(|(n, _)| *n == name)
        .expect("example exists");
    let mut c = Context::new(SIZE, SIZE);
    draw(&mut c);
    assert_eq!(
        c.get_error(),
        gl::NO_ERROR,
        "{name}: {:?}",
        c.last_error_message()
    );
    assert!(c.warnings().is_empty(), "{name}: {:?}", c.warnings());
    c
}

fn out_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../target/gl-golden")
}

fn check_golden(name: &str, c: &Context) {
    let fb = c.framebuffer();
    let actual = fb.to_rgba_top_down();
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(format!("{name}.png"));
    if std::env::var_os("VITRAIL_BLESS").is_some_and(|v| v == "1") {
        image::save_buffer(&path, &actual, fb.width, fb.height, image::ColorType::Rgba8)
            .expect("write golden");
        return;
    }
    let golden = image::open(&path)
        .unwrap_or_else(|e| {
            panic!(
                "{}: {e} (run with VITRAIL_BLESS=1 to create it)",
                path.display()
            )
        })
        .to_rgba8();
    assert_eq!(
        (golden.width(), golden.height()),
        (fb.width, fb.height),
        "{name}: size"
    );
    let mut diff = vec![0u8; actual.len()];
    let mut bad = 0usize;
    let mut worst = 0u8;
    for (i, (a, g)) in actual.iter().zip(golden.as_raw()).enumerate() {
        let d = a.abs_diff(*g);
        worst = worst.max(d);
        diff[i] = if i % 4 == 3 {
            255
        } else {
            d.saturating_mul(16)
        };
        if d > TOLERANCE && i % 4 != 3 {
            bad += 1;
        }
        // Alpha differences count too.
        if d > TOLERANCE && i % 4 == 3 {
            bad += 1;
        }
    }
    if bad > 0 {
        let dir = out_dir();
        let _ = std::fs::create_dir_all(&dir);
        let a = dir.join(format!("{name}.actual.png"));
        let d = dir.join(format!("{name}.diff.png"));
        let _ = image::save_buffer(&a, &actual, fb.width, fb.height, image::ColorType::Rgba8);
        let _ = image::save_buffer(&d, &diff, fb.width, fb.height, image::ColorType::Rgba8);
        panic!(
            "{name}: {bad} channel values differ by more than {TOLERANCE} (worst {worst}); see {} and {}",
            a.display(),
            d.display()
        );
    }
}

/// Pixel (x, y) in GL window coordinates (row 0 at the bottom).
fn px(c: &Context, x: u32, y: u32) -> [u8; 4] {
    c.framebuffer().color_at(x, y).expect("inside")
}

fn near(got: [u8; 4], want: [u8; 4], tol: u8) {
    assert!(
        got.iter().zip(&want).all(|(g, w)| g.abs_diff(*w) <= tol),
        "got {got:?}, want {want:?} ± {tol}"
    );
}

// Window pixel centre (i + 0.5) → object coordinate in the 2D examples' ortho [-1.5, 1.5].
// Pixel 24: (24.5 / 64 − 1) × 1.5 = −0.92578; pixel 64: +0.01172; pixel 63: −0.01172.

#[test]
fn square_immediate() {
    let c = render("square_immediate");
    check_golden("square_immediate", &c);
    near(px(&c, 2, 2), [0, 0, 0, 255], 0);
    // (−0.926, −0.926) in triangle V0 V1 V2: λ1 = λ2 = (1 − 0.926) / 2 = 0.0371, λ0 = 0.926:
    // colour 0.926 red + 0.037 green + 0.037 blue.
    near(px(&c, 24, 24), [236, 9, 9, 255], 2);
    // (0.0117, 0.0117) in triangle V1 V2 V3: s = t = (1 − 0.0117) / 2 = 0.494 for V1 (green)
    // and V2 (blue), 0.0117 for V3 (yellow).
    near(px(&c, 64, 64), [3, 129, 126, 255], 2);
}

#[test]
fn square_buffer() {
    let c = render("square_buffer");
    check_golden("square_buffer", &c);
    // essai.frag writes vec4(0, 1, 0, 0): green with alpha 0.
    near(px(&c, 64, 64), [0, 255, 0, 0], 0);
    near(px(&c, 24, 100), [0, 255, 0, 0], 0);
    near(px(&c, 10, 64), [0, 0, 0, 255], 0);
}

#[test]
fn interpolation() {
    let c = render("interpolation");
    check_golden("interpolation", &c);
    // Pixel (63, 49) is (−0.0117, −0.3398): λ(blue) = (y + 1) / 2 = 0.330,
    // λ(green) − λ(red) = x, so red 0.341, green 0.329.
    near(px(&c, 63, 49), [87, 84, 84, 255], 2);
    near(px(&c, 5, 120), [0, 0, 0, 255], 0);
}

#[test]
fn cube_strips() {
    let c = render("cube_strips");
    check_golden("cube_strips", &c);
    // Clear colour 0.1 → 25.5 → 26 (round half to even).
    near(px(&c, 1, 1), [26, 26, 26, 255], 0);
}

#[test]
fn cube_triangles_equals_strips() {
    let a = render("cube_strips");
    let b = render("cube_triangles");
    check_golden("cube_triangles", &b);
    // Same visible faces (the strips cover the 6 faces too): the front-most surfaces agree
    // except along edges, where the two triangulations split quads differently.
    let (fa, fb) = (a.framebuffer(), b.framebuffer());
    let differ = fa
        .color
        .iter()
        .zip(&fb.color)
        .filter(|(x, y)| x.iter().zip(y.iter()).any(|(p, q)| p.abs_diff(*q) > 3))
        .count();
    assert!(differ < fa.color.len() / 100, "{differ} pixels differ");
}

#[test]
fn gouraud_sphere() {
    let c = render("gouraud_sphere");
    check_golden("gouraud_sphere", &c);
    near(px(&c, 1, 1), [26, 26, 38, 255], 0);
    // The sphere's front vertex (0, 0, 1) faces the eye: N · L = 1/√3 with L = (1, 1, 1)/√3,
    // colour 0.577 × (0.2, 0.4, 0.9, 1) = (29, 59, 132, 147). The pixel centre is half a
    // pixel from that vertex, towards the light: a few units brighter.
    near(px(&c, 64, 64), [29, 59, 132, 147], 6);
}

#[test]
fn phong_sphere() {
    let c = render("phong_sphere");
    check_golden("phong_sphere", &c);
    near(px(&c, 1, 1), [26, 26, 38, 255], 0);
}

#[test]
fn dilatation() {
    let c = render("dilatation");
    check_golden("dilatation", &c);
    // facteur = 0.1 grows the unit sphere to radius 1.1: at distance 4 with fovy 45° the
    // silhouette radius is 1.1 / √(16 − 1.21) / tan 22.5° × 64 px = 44.2 px, against
    // 1 / √15 / tan 22.5° × 64 = 39.9 px for the unit sphere.
    let row: Vec<bool> = (0..SIZE)
        .map(|x| px(&c, x, 64) != [26, 26, 38, 255])
        .collect();
    let first = row
        .iter()
        .position(|&b| b)
        .expect("sphere on the middle row") as f32;
    let radius = 64.0 - first;
    assert!((radius - 44.2).abs() <= 1.0, "silhouette radius {radius}");
}

#[test]
fn textured_square() {
    let c = render("textured_square");
    check_golden("textured_square", &c);
    // s = t = (−0.926 + 1) / 2 = 0.037 → texel 2.4 of 64: cell (0, 0), orange.
    near(px(&c, 24, 24), [240, 140, 20, 255], 0);
    // s = 0.037, t = (0.5 + 1)/2 … pixel 85: (85.5/64 − 1) × 1.5 = 0.504 → t = 0.752, texel
    // 48.1: cell (0, 6) → even → orange; pixel 90: 0.609 → t = 0.80, texel 51.5, cell 6.
    near(px(&c, 24, 90), [240, 140, 20, 255], 0);
    // Pixel 35: (35.5/64 − 1) × 1.5 = −0.668 → s = 0.166, texel 10.6: cell (1, 0) → blue.
    near(px(&c, 35, 24), [30, 60, 200, 255], 0);
    near(px(&c, 5, 5), [0, 0, 0, 255], 0);
}

#[test]
fn day_night() {
    let c = render("day_night");
    check_golden("day_night", &c);
    near(px(&c, 1, 1), [0, 0, 0, 255], 0);
    // The globe covers the centre.
    assert_ne!(px(&c, 64, 64), [0, 0, 0, 255]);
}

#[test]
fn every_example_is_tested() {
    let names: Vec<&str> = course::EXAMPLES.iter().map(|(n, _)| *n).collect();
    assert_eq!(
        names,
        [
            "square_immediate",
            "square_buffer",
            "interpolation",
            "cube_strips",
            "cube_triangles",
            "gouraud_sphere",
            "phong_sphere",
            "dilatation",
            "textured_square",
            "day_night"
        ]
    );
}
