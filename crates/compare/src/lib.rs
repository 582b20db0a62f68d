//! vitrail-compare: the last gate of the conformance path — a framebuffer read back from vitrail
//! against a reference rendered by a real OpenGL (Mesa llvmpipe), as DESIGN.md "Conformance and
//! quality gates" states: per pixel the max |Δ| over R, G, B; a pixel over the tolerance is
//! forgiven when one of the *reference's* pixels within 1 px matches it (silhouette and edge
//! jitter the GL spec allows, GL 2.1 §3.5.1 "Invariance" only asks for exactness within one
//! implementation); at most a fraction (0.1 %) of unforgiven pixels. Alpha is ignored: references
//! and `vitrail render` output are opaque.

use std::path::Path;

/// An RGBA8 image, rows top to bottom (PNG order).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Image {
    pub width: u32,
    pub height: u32,
    pub rgba: Vec<u8>,
}

impl Image {
    /// `None` when `rgba` is not `width * height * 4` bytes.
    pub fn new(width: u32, height: u32, rgba: Vec<u8>) -> Option<Image> {
        (rgba.len() as u64 == width as u64 * height as u64 * 4).then_some(Image {
            width,
            height,
            rgba,
        })
    }

    fn rgb(&self, x: u32, y: u32) -> [u8; 3] {
        let i = ((y * self.width + x) * 4) as usize;
        [self.rgba[i], self.rgba[i + 1], self.rgba[i + 2]]
    }
}

/// What a comparison allows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerance {
    /// Largest per-channel |Δ| (in 1/255) that still matches; DESIGN.md: 3.
    pub max_delta: u8,
    /// Largest fraction of unforgiven pixels; DESIGN.md: 0.001 (0.1 %).
    pub max_unforgiven: f64,
}

impl Default for Tolerance {
    fn default() -> Self {
        Tolerance {
            max_delta: 3,
            max_unforgiven: 0.001,
        }
    }
}

/// The result of [`compare`].
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    pub width: u32,
    pub height: u32,
    /// Pixels whose own Δ is over the tolerance (forgiven or not).
    pub over_tolerance: usize,
    /// Of those, the ones no reference neighbour within 1 px matches.
    pub unforgiven: usize,
    /// Largest Δ over all pixels.
    pub max_delta: u8,
    /// First unforgiven pixel (x, y from the top), for messages.
    pub first_unforgiven: Option<(u32, u32)>,
    pub passed: bool,
}

impl Outcome {
    pub fn unforgiven_fraction(&self) -> f64 {
        self.unforgiven as f64 / (self.width as f64 * self.height as f64).max(1.0)
    }
}

impl std::fmt::Display for Outcome {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} ({}x{}): {} pixels over tolerance, {} unforgiven ({:.3} %), max |Δ| {}",
            if self.passed { "match" } else { "MISMATCH" },
            self.width,
            self.height,
            self.over_tolerance,
            self.unforgiven,
            self.unforgiven_fraction() * 100.0,
            self.max_delta
        )?;
        if let Some((x, y)) = self.first_unforgiven {
            write!(f, ", first unforgiven at ({x}, {y})")?;
        }
        Ok(())
    }
}

/// Two images of different sizes cannot be compared.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SizeMismatch {
    pub actual: (u32, u32),
    pub reference: (u32, u32),
}

impl std::fmt::Display for SizeMismatch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "sizes differ: actual {}x{}, reference {}x{}",
            self.actual.0, self.actual.1, self.reference.0, self.reference.1
        )
    }
}

impl std::error::Error for SizeMismatch {}

fn delta(a: [u8; 3], b: [u8; 3]) -> u8 {
    (0..3).map(|c| a[c].abs_diff(b[c])).max().unwrap_or(0)
}

/// Compares `actual` with `reference` under `tol`.
pub fn compare(
    actual: &Image,
    reference: &Image,
    tol: &Tolerance,
) -> Result<Outcome, SizeMismatch> {
    if (actual.width, actual.height) != (reference.width, reference.height) {
        return Err(SizeMismatch {
            actual: (actual.width, actual.height),
            reference: (reference.width, reference.height),
        });
    }
    let (w, h) = (actual.width, actual.height);
    let mut out = Outcome {
        width: w,
        height: h,
        over_tolerance: 0,
        unforgiven: 0,
        max_delta: 0,
        first_unforgiven: None,
        passed: true,
    };
    for y in 0..h {
        for x in 0..w {
            let a = actual.rgb(x, y);
            let d = delta(a, reference.rgb(x, y));
            out.max_delta = out.max_delta.max(d);
            if d <= tol.max_delta {
                continue;
            }
            out.over_tolerance += 1;
            let forgiven = (y.saturating_sub(1)..=(y + 1).min(h - 1)).any(|ny| {
                (x.saturating_sub(1)..=(x + 1).min(w - 1))
                    .any(|nx| delta(a, reference.rgb(nx, ny)) <= tol.max_delta)
            });
            if !forgiven {
                out.unforgiven += 1;
                out.first_unforgiven.get_or_insert((x, y));
            }
        }
    }
    out.passed = out.unforgiven_fraction() <= tol.max_unforgiven;
    Ok(out)
}

/// An amplified difference image: each channel |Δ| × 16 (saturated), so a 1/255 error is
/// visible; unforgiven pixels are drawn pure magenta, forgiven ones keep the amplified Δ.
pub fn diff_image(actual: &Image, reference: &Image, tol: &Tolerance) -> Option<Image> {
    if (actual.width, actual.height) != (reference.width, reference.height) {
        return None;
    }
    let (w, h) = (actual.width, actual.height);
    let mut rgba = vec![0u8; (w * h * 4) as usize];
    for y in 0..h {
        for x in 0..w {
            let a = actual.rgb(x, y);
            let r = reference.rgb(x, y);
            let i = ((y * w + x) * 4) as usize;
            let d = delta(a, r);
            let unforgiven = d > tol.max_delta
                && !(y.saturating_sub(1)..=(y + 1).min(h - 1)).any(|ny| {
                    (x.saturating_sub(1)..=(x + 1).min(w - 1))
                        .any(|nx| delta(a, reference.rgb(nx, ny)) <= tol.max_delta)
                });
            let px = if unforgiven {
                [255, 0, 255]
            } else {
                [0, 1, 2].map(|c| a[c].abs_diff(r[c]).saturating_mul(16))
            };
            rgba[i..i + 3].copy_from_slice(&px);
            rgba[i + 3] = 255;
        }
    }
    Image::new(w, h, rgba)
}

/// Reads a PNG (any colour type) as RGBA8.
pub fn load_png(path: &Path) -> Result<Image, String> {
    let img = image::open(path).map_err(|e| format!("cannot read `{}`: {e}", path.display()))?;
    let rgba = img.to_rgba8();
    let (w, h) = rgba.dimensions();
    Image::new(w, h, rgba.into_raw()).ok_or_else(|| format!("`{}`: bad size", path.display()))
}

/// Writes an RGBA8 PNG, creating the parent directory.
pub fn save_png(path: &Path, img: &Image) -> Result<(), String> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("cannot create `{}`: {e}", dir.display()))?;
    }
    image::save_buffer(
        path,
        &img.rgba,
        img.width,
        img.height,
        image::ExtendedColorType::Rgba8,
    )
    .map_err(|e| format!("cannot write `{}`: {e}", path.display()))
}

/// Writes `NAME.actual.png`, `NAME.reference.png` and `NAME.diff.png` under `dir`; returns
/// the diff's path.
pub fn write_failure_images(
    dir: &Path,
    name: &str,
    actual: &Image,
    reference: &Image,
    tol: &Tolerance,
) -> Result<std::path::PathBuf, String> {
    save_png(&dir.join(format!("{name}.actual.png")), actual)?;
    save_png(&dir.join(format!("{name}.reference.png")), reference)?;
    let diff_path = dir.join(format!("{name}.diff.png"));
    if let Some(d) = diff_image(actual, reference, tol) {
        save_png(&diff_path, &d)?;
    }
    Ok(diff_path)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solid(w: u32, h: u32, c: [u8; 3]) -> Image {
        let rgba = (0..w * h).flat_map(|_| [c[0], c[1], c[2], 255]).collect();
        Image::new(w, h, rgba).unwrap()
    }

    fn set(img: &mut Image, x: u32, y: u32, c: [u8; 3]) {
        let i = ((y * img.width + x) * 4) as usize;
        img.rgba[i..i + 3].copy_from_slice(&c);
    }

    #[test]
    fn within_tolerance_matches() {
        let a = solid(10, 10, [100, 100, 100]);
        let b = solid(10, 10, [103, 97, 100]);
        let o = compare(&a, &b, &Tolerance::default()).unwrap();
        assert_eq!((o.over_tolerance, o.unforgiven, o.max_delta), (0, 0, 3));
        assert!(o.passed);
        let c = solid(10, 10, [104, 100, 100]);
        let o = compare(&a, &c, &Tolerance::default()).unwrap();
        assert_eq!((o.over_tolerance, o.unforgiven, o.max_delta), (100, 100, 4));
        assert!(!o.passed);
    }

    #[test]
    fn alpha_is_ignored() {
        let a = solid(4, 4, [10, 20, 30]);
        let mut b = a.clone();
        b.rgba[3] = 0;
        assert!(compare(&a, &b, &Tolerance::default()).unwrap().passed);
    }

    #[test]
    fn shifted_edge_is_forgiven() {
        // A vertical edge one pixel to the right in the actual image: every differing actual
        // pixel has a reference neighbour of its own colour.
        let mut r = solid(40, 40, [0, 0, 0]);
        let mut a = solid(40, 40, [0, 0, 0]);
        for y in 0..40 {
            for x in 0..20 {
                set(&mut r, x, y, [255, 255, 255]);
            }
            for x in 0..21 {
                set(&mut a, x, y, [255, 255, 255]);
            }
        }
        let o = compare(&a, &r, &Tolerance::default()).unwrap();
        assert_eq!((o.over_tolerance, o.unforgiven), (40, 0));
        assert!(o.passed);
    }

    #[test]
    fn isolated_wrong_pixels_count_against_the_budget() {
        // 100x100 = 10000 pixels: 10 unforgiven (0.1 %) pass, 11 fail.
        let r = solid(100, 100, [0, 0, 0]);
        let mut a = r.clone();
        for k in 0..10 {
            set(&mut a, k * 10, 50, [0, 200, 0]);
        }
        let o = compare(&a, &r, &Tolerance::default()).unwrap();
        assert_eq!(o.unforgiven, 10);
        assert_eq!(o.first_unforgiven, Some((0, 50)));
        assert!(o.passed);
        set(&mut a, 5, 5, [0, 200, 0]);
        let o = compare(&a, &r, &Tolerance::default()).unwrap();
        assert_eq!(o.unforgiven, 11);
        assert!(!o.passed);
    }

    #[test]
    fn forgiveness_looks_at_the_reference_not_the_actual() {
        // The actual has a lone wrong pixel next to other wrong actual pixels: no reference
        // neighbour has that colour, so none is forgiven.
        let r = solid(8, 8, [0, 0, 0]);
        let mut a = r.clone();
        set(&mut a, 3, 3, [90, 0, 0]);
        set(&mut a, 4, 3, [90, 0, 0]);
        let o = compare(&a, &r, &Tolerance::default()).unwrap();
        assert_eq!(o.unforgiven, 2);
    }

    #[test]
    fn size_mismatch_is_an_error() {
        let e = compare(
            &solid(2, 2, [0; 3]),
            &solid(2, 3, [0; 3]),
            &Tolerance::default(),
        );
        assert_eq!(
            e.unwrap_err().to_string(),
            "sizes differ: actual 2x2, reference 2x3"
        );
    }

    #[test]
    fn diff_marks_unforgiven_in_magenta_and_amplifies_the_rest() {
        let r = solid(3, 3, [0, 0, 0]);
        let mut a = r.clone();
        set(&mut a, 1, 1, [0, 0, 200]);
        set(&mut a, 0, 0, [2, 0, 0]);
        let d = diff_image(&a, &r, &Tolerance::default()).unwrap();
        assert_eq!(&d.rgba[16..20], &[255, 0, 255, 255]);
        assert_eq!(&d.rgba[0..4], &[32, 0, 0, 255]);
    }
}
