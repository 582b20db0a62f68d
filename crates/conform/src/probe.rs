//! piglit's probe comparisons (FORMAT.md §3.3): the float rule for single pixels and the byte
//! rule for `probe all` / `probe rect`, with piglit's messages.

use crate::model::{ColorProbe, ProbeRegion};

/// The window rectangle (x, y, w, h) a probe reads; errors for one outside the window.
pub(crate) fn region(
    r: ProbeRegion,
    width: i32,
    height: i32,
) -> Result<(i32, i32, i32, i32), String> {
    let rect = match r {
        ProbeRegion::Pixel { x, y } => (x, y, 1, 1),
        // piglit: x = fx * W truncated, clamped to W - 1 (likewise y).
        ProbeRegion::Relative { fx, fy } => (
            ((fx * width as f32) as i32).min(width - 1),
            ((fy * height as f32) as i32).min(height - 1),
            1,
            1,
        ),
        ProbeRegion::All => (0, 0, width, height),
        ProbeRegion::Rect { x, y, w, h } => (x, y, w, h),
    };
    let (x, y, w, h) = rect;
    if x < 0 || y < 0 || w < 0 || h < 0 || x + w > width || y + h > height {
        return Err(format!(
            "probe region ({x}, {y}, {w}, {h}) is outside the {width}x{height} window"
        ));
    }
    Ok(rect)
}

fn fmt_color(c: &[f32]) -> String {
    let parts: Vec<String> = c.iter().map(|v| format!("{v}")).collect();
    format!("({})", parts.join(", "))
}

/// Compares the read-back `pixels` (RGBA8, bottom-up rows of the rectangle) with the probe.
pub(crate) fn check(
    p: &ColorProbe,
    (x0, y0, w, _h): (i32, i32, i32, i32),
    pixels: &[u8],
    tol: [f32; 4],
) -> Result<(), String> {
    let n = p.channels.count();
    let expected = &p.expected[..n];
    let byte_rule = matches!(p.region, ProbeRegion::All | ProbeRegion::Rect { .. });
    for (i, px) in pixels.chunks_exact(4).enumerate() {
        let (x, y) = (x0 + i as i32 % w.max(1), y0 + i as i32 / w.max(1));
        let bad = if byte_rule {
            // piglit_probe_rect_*: expected byte = trunc(e * 255), tolerance ceil(tol * 255).
            (0..n).any(|c| {
                let e = (expected[c] * 255.0) as i32;
                let t = (tol[c] * 255.0).ceil() as i32;
                (px[c] as i32 - e).abs() > t
            })
        } else {
            (0..n).any(|c| (px[c] as f32 / 255.0 - expected[c]).abs() > tol[c])
        };
        if bad {
            let observed: Vec<f32> = px[..n].iter().map(|&b| b as f32 / 255.0).collect();
            return Err(format!(
                "probe at ({x},{y}): expected {}, observed {} (bytes {:?})",
                fmt_color(expected),
                fmt_color(&observed),
                &px[..n]
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Channels;

    fn probe(region: ProbeRegion, channels: Channels, e: [f32; 4]) -> ColorProbe {
        ColorProbe {
            region,
            channels,
            expected: e,
            warn: false,
        }
    }

    #[test]
    fn relative_clamps_to_last_pixel() {
        assert_eq!(
            region(ProbeRegion::Relative { fx: 1.0, fy: 0.5 }, 250, 250).unwrap(),
            (249, 125, 1, 1)
        );
        assert!(region(ProbeRegion::Pixel { x: 250, y: 0 }, 250, 250).is_err());
        assert!(
            region(
                ProbeRegion::Rect {
                    x: -1,
                    y: 0,
                    w: 2,
                    h: 2
                },
                250,
                250
            )
            .is_err()
        );
    }

    #[test]
    fn float_rule_tolerance() {
        let p = probe(
            ProbeRegion::Pixel { x: 0, y: 0 },
            Channels::Rgb,
            [0.5, 0.0, 1.0, 0.0],
        );
        // 128/255 = 0.50196: within 0.01 of 0.5; alpha is not compared.
        assert!(check(&p, (0, 0, 1, 1), &[128, 0, 255, 7], [0.01; 4]).is_ok());
        // 131/255 = 0.5137: off by 0.0137.
        let e = check(&p, (0, 0, 1, 1), &[131, 0, 255, 7], [0.01; 4]).unwrap_err();
        assert!(
            e.starts_with("probe at (0,0): expected (0.5, 0, 1), observed (0.5137255, 0, 1)"),
            "{e}"
        );
    }

    #[test]
    fn byte_rule_truncates_and_allows_three() {
        // trunc(0.5 * 255) = 127; 130 is within 3, 131 is not.
        let p = probe(
            ProbeRegion::Rect {
                x: 2,
                y: 3,
                w: 2,
                h: 1,
            },
            Channels::Rgba,
            [0.5, 0.5, 0.5, 0.5],
        );
        assert!(
            check(
                &p,
                (2, 3, 2, 1),
                &[130, 124, 127, 127, 127, 127, 127, 127],
                [0.01; 4]
            )
            .is_ok()
        );
        let e = check(
            &p,
            (2, 3, 2, 1),
            &[127, 127, 127, 127, 127, 131, 127, 127],
            [0.01; 4],
        )
        .unwrap_err();
        assert!(e.starts_with("probe at (3,3):"), "{e}");
    }
}
