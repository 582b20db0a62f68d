//! Where `vitrail render` writes frames: one PNG (or stdout), a numbered PNG sequence, a GIF.

use std::io::Write;
use std::path::{Path, PathBuf};

/// The output chosen from `-o`, the frame count and `--gif`.
pub(crate) struct Output {
    /// `Some(pattern)` for PNG files: a plain path for one frame, a `%d`/`%0Nd` pattern for more.
    png: Option<String>,
    gif: Option<PathBuf>,
}

impl Output {
    pub(crate) fn choose(
        o: Option<&str>,
        frames: u32,
        gif: Option<&Path>,
    ) -> Result<Output, String> {
        let png = match o {
            None if gif.is_some() => None,
            None if frames > 1 => {
                return Err(format!(
                    "error: {frames} frames need an output pattern (e.g. -o frames/f_%04d.png) or --gif OUT.gif"
                ));
            }
            None => Some("out.png".to_owned()),
            Some("-") if frames > 1 => {
                return Err("error: several frames cannot go to stdout as PNG; use --gif or a pattern like frames/f_%04d.png".into());
            }
            Some(o) if frames > 1 && pattern_width(o).is_none() => {
                return Err(format!(
                    "error: {frames} frames need an output pattern (e.g. -o frames/f_%04d.png) or --gif OUT.gif; `{o}` has no %d"
                ));
            }
            Some(o) => Some(o.to_owned()),
        };
        Ok(Output {
            png,
            gif: gif.map(Path::to_path_buf),
        })
    }
}

/// The zero-padding width of the first `%d` / `%0Nd` in `p`.
fn pattern_width(p: &str) -> Option<(usize, usize, usize)> {
    let start = p.find('%')?;
    let rest = &p[start + 1..];
    let digits: String = rest.chars().take_while(|c| c.is_ascii_digit()).collect();
    if !rest[digits.len()..].starts_with('d') {
        return None;
    }
    let width = digits.trim_start_matches('0').parse::<usize>().unwrap_or(0);
    Some((start, start + 1 + digits.len() + 1, width))
}

fn frame_path(pattern: &str, k: u32) -> String {
    match pattern_width(pattern) {
        Some((a, b, w)) => format!("{}{:0w$}{}", &pattern[..a], k, &pattern[b..], w = w),
        None => pattern.to_owned(),
    }
}

/// Receives rendered frames (top-down RGBA8 rows) and writes them.
pub(crate) struct FrameSink {
    out: Output,
    size: [u32; 2],
    fps: f32,
    gif_frames: Vec<image::Frame>,
    bar: Option<indicatif::ProgressBar>,
}

impl FrameSink {
    pub(crate) fn new(out: Output, frames: u32, fps: f32, size: [u32; 2]) -> Self {
        use std::io::IsTerminal;
        let bar = (frames > 1 && std::io::stderr().is_terminal()).then(|| {
            let b = indicatif::ProgressBar::new(frames as u64);
            if let Ok(style) = indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} frames, {elapsed} (eta {eta})",
            ) {
                b.set_style(style);
            }
            b
        });
        FrameSink {
            out,
            size,
            fps,
            gif_frames: Vec::new(),
            bar,
        }
    }

    pub(crate) fn push(&mut self, k: u32, rgba: Vec<u8>) -> Result<(), String> {
        let [w, h] = self.size;
        let img =
            image::RgbaImage::from_raw(w, h, rgba).ok_or("error: framebuffer size mismatch")?;
        if let Some(p) = &self.out.png {
            if p == "-" {
                let mut bytes = Vec::new();
                img.write_to(
                    &mut std::io::Cursor::new(&mut bytes),
                    image::ImageFormat::Png,
                )
                .map_err(|e| format!("error: cannot encode PNG: {e}"))?;
                std::io::stdout()
                    .write_all(&bytes)
                    .map_err(|e| format!("error: cannot write to stdout: {e}"))?;
            } else {
                let path = frame_path(p, k);
                if let Some(dir) = Path::new(&path)
                    .parent()
                    .filter(|d| !d.as_os_str().is_empty())
                {
                    std::fs::create_dir_all(dir)
                        .map_err(|e| format!("error: cannot create `{}`: {e}", dir.display()))?;
                }
                img.save(&path)
                    .map_err(|e| format!("error: cannot write `{path}`: {e}"))?;
            }
        }
        if self.out.gif.is_some() {
            let delay = image::Delay::from_numer_denom_ms(1000, (self.fps.round() as u32).max(1));
            self.gif_frames
                .push(image::Frame::from_parts(img, 0, 0, delay));
        }
        if let Some(b) = &self.bar {
            b.inc(1);
        }
        Ok(())
    }

    pub(crate) fn finish(self) -> Result<(), String> {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
        let Some(path) = &self.out.gif else {
            return Ok(());
        };
        let file = std::fs::File::create(path)
            .map_err(|e| format!("error: cannot create `{}`: {e}", path.display()))?;
        let mut enc =
            image::codecs::gif::GifEncoder::new_with_speed(std::io::BufWriter::new(file), 10);
        enc.set_repeat(image::codecs::gif::Repeat::Infinite)
            .map_err(|e| format!("error: GIF: {e}"))?;
        enc.encode_frames(self.gif_frames)
            .map_err(|e| format!("error: cannot write `{}`: {e}", path.display()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_patterns() {
        assert_eq!(frame_path("frames/f_%04d.png", 7), "frames/f_0007.png");
        assert_eq!(frame_path("a%d.png", 12), "a12.png");
        assert_eq!(frame_path("plain.png", 3), "plain.png");
        assert!(Output::choose(Some("x.png"), 3, None).is_err());
        assert!(Output::choose(None, 3, None).is_err());
        assert!(Output::choose(Some("-"), 2, None).is_err());
        let gif = Some(Path::new("a.gif"));
        assert!(Output::choose(None, 3, gif).unwrap().png.is_none());
        assert!(
            Output::choose(Some("f_%03d.png"), 3, gif)
                .unwrap()
                .png
                .is_some()
        );
        assert_eq!(
            Output::choose(None, 1, None).unwrap().png.as_deref(),
            Some("out.png")
        );
    }
}
