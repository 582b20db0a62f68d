//! Texture images: procedural specs and PNG/JPEG files, as the RGBA8 rows glTexImage2D takes
//! (row 0 is t = 0, GL 2.1 §3.8.1).

use std::path::Path;

/// An RGBA8 image in GL's row order: `texels[j * width + i]` is texel (i, j), j counted from t = 0.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TextureImage {
    pub width: u32,
    pub height: u32,
    pub texels: Vec<[u8; 4]>,
}

impl TextureImage {
    pub fn texel(&self, i: u32, j: u32) -> [u8; 4] {
        self.texels[(j * self.width + i) as usize]
    }

    /// Bytes in row order, as glTexImage2D(…, GL_RGBA, GL_UNSIGNED_BYTE, data) reads them.
    pub fn bytes(&self) -> Vec<u8> {
        self.texels.iter().flatten().copied().collect()
    }
}

/// Largest side accepted, so a typo cannot ask for gigabytes.
const MAX_SIDE: u32 = 8192;

/// A procedural spec error: the message and the byte offset inside the spec it refers to.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SpecError {
    pub offset: usize,
    pub message: String,
}

/// Parses and generates a procedural texture:
/// * `checker:SIZE:CELL[:R,G,B:R,G,B]` — SIZE×SIZE; texel (i, j) has colour 1 when
///   (i/CELL + j/CELL) is even (integer division), else colour 2; defaults white and black;
/// * `gradient:W:H` — texel (i, j) = (i·255/(W−1), j·255/(H−1), 128) (integer division;
///   a side of 1 gives 0);
/// * `solid:R,G,B` — 1×1;
/// * `earth_day:W:H`, `earth_night:W:H` — the generated maps of [`crate::earth`].
///
/// Colour components are integers 0..=255; alpha is 255.
pub fn procedural(spec: &str) -> Result<TextureImage, SpecError> {
    // (text, byte offset in spec) of each ':'-separated field.
    let mut fields = Vec::new();
    let mut start = 0;
    for part in spec.split(':') {
        fields.push((part, start));
        start += part.len() + 1;
    }
    let err = |offset: usize, message: String| SpecError { offset, message };
    let (kind, _) = fields[0];
    let expect = |n: std::ops::RangeInclusive<usize>, usage: &str| {
        if n.contains(&(fields.len() - 1)) {
            Ok(())
        } else {
            Err(err(
                0,
                format!(
                    "`{kind}` takes {usage}, found {} field(s)",
                    fields.len() - 1
                ),
            ))
        }
    };
    let side = |(text, off): (&str, usize), what: &str| -> Result<u32, SpecError> {
        match text.trim().parse::<u32>() {
            Ok(v) if (1..=MAX_SIDE).contains(&v) => Ok(v),
            _ => Err(err(
                off,
                format!("{what} must be an integer in 1..={MAX_SIDE}, found `{text}`"),
            )),
        }
    };
    match kind {
        "checker" => {
            expect(2..=4, "`checker:SIZE:CELL[:R,G,B:R,G,B]`")?;
            if fields.len() == 4 {
                return Err(err(0, "`checker` takes both colours or neither".into()));
            }
            let size = side(fields[1], "SIZE")?;
            let cell = side(fields[2], "CELL")?;
            let (c1, c2) = if fields.len() == 5 {
                (
                    rgb(fields[3]).map_err(|(o, m)| err(o, m))?,
                    rgb(fields[4]).map_err(|(o, m)| err(o, m))?,
                )
            } else {
                ([255, 255, 255, 255], [0, 0, 0, 255])
            };
            Ok(generate(size, size, |i, j| {
                if (i / cell + j / cell) % 2 == 0 {
                    c1
                } else {
                    c2
                }
            }))
        }
        "gradient" => {
            expect(2..=2, "`gradient:W:H`")?;
            let (w, h) = (side(fields[1], "W")?, side(fields[2], "H")?);
            let ramp = |v: u32, n: u32| if n > 1 { (v * 255 / (n - 1)) as u8 } else { 0 };
            Ok(generate(w, h, |i, j| [ramp(i, w), ramp(j, h), 128, 255]))
        }
        "solid" => {
            expect(1..=1, "`solid:R,G,B`")?;
            let c = rgb(fields[1]).map_err(|(o, m)| err(o, m))?;
            Ok(generate(1, 1, |_, _| c))
        }
        _ => Err(err(
            0,
            format!("unknown procedural texture `{kind}` (expected checker, gradient or solid)"),
        )),
    }
}

fn rgb((text, off): (&str, usize)) -> Result<[u8; 4], (usize, String)> {
    let parts: Vec<&str> = text.split(',').collect();
    let bad = || {
        (
            off,
            format!("expected a colour `R,G,B` of integers 0..=255, found `{text}`"),
        )
    };
    if parts.len() != 3 {
        return Err(bad());
    }
    let mut c = [0u8, 0, 0, 255];
    for (k, p) in parts.iter().enumerate() {
        c[k] = p.trim().parse::<u8>().map_err(|_| bad())?;
    }
    Ok(c)
}

fn generate(w: u32, h: u32, f: impl Fn(u32, u32) -> [u8; 4]) -> TextureImage {
    let texels = (0..h)
        .flat_map(|j| (0..w).map(move |i| (i, j)))
        .map(|(i, j)| f(i, j))
        .collect();
    TextureImage {
        width: w,
        height: h,
        texels,
    }
}

/// Loads a PNG or JPEG, flipped so the file's top row is t = 1 (the image appears upright).
pub fn load_image(path: &Path) -> Result<TextureImage, String> {
    let img = image::ImageReader::open(path)
        .map_err(|e| format!("cannot open image `{}`: {e}", path.display()))?
        .with_guessed_format()
        .map_err(|e| format!("cannot read image `{}`: {e}", path.display()))?
        .decode()
        .map_err(|e| format!("cannot decode image `{}`: {e}", path.display()))?;
    let rgba = image::imageops::flip_vertical(&img.to_rgba8());
    let (width, height) = rgba.dimensions();
    if width > MAX_SIDE || height > MAX_SIDE {
        return Err(format!(
            "image `{}` is {width}x{height}, larger than {MAX_SIDE}",
            path.display()
        ));
    }
    Ok(TextureImage {
        width,
        height,
        texels: rgba.pixels().map(|p| p.0).collect(),
    })
}
