//! The RGBA8 + f32 depth framebuffer, stored bottom row first (GL window coordinates).

use crate::state::Rect;

/// A colour buffer of RGBA8 pixels and a depth buffer of window depths in [0, 1].
/// Pixel (x, y) is at index `y * width + x`, row 0 is the bottom row.
#[derive(Clone, Debug, PartialEq)]
pub struct Framebuffer {
    pub width: u32,
    pub height: u32,
    pub color: Vec<[u8; 4]>,
    pub depth: Vec<f32>,
}

/// float → unorm8 as llvmpipe does it: clamp to [0, 1], then round-half-to-even of the float32
/// product `c * 255` (GL 2.1 §2.14.9 allows any conversion within 1/2 ulp of the formula).
#[inline]
pub fn float_to_unorm8(c: f32) -> u8 {
    // Adding 2^23 leaves no fraction bits: the FPU's default round-to-nearest-even rounds
    // c * 255 (in [0, 255]) and the integer lands in the low mantissa bits. Same result as
    // `round_ties_even`, without the libm call.
    ((clamp01(c) * 255.0 + 8_388_608.0).to_bits() & 0xff) as u8
}

/// Clamp to [0, 1], NaN to 0 (GL's colour clamps must not let a NaN through), -0.0 to +0.0.
/// Written with comparisons, not `f32::max`/`min`: those may return either zero for
/// `max(-0.0, 0.0)`, and did differ between the scalar and the vectorised (F4) code in
/// release builds (x86 `maxss`/`minss` compute exactly these selects).
#[inline]
pub(crate) fn clamp01(x: f32) -> f32 {
    let x = if x > 0.0 { x } else { 0.0 };
    if x < 1.0 { x } else { 1.0 }
}

impl Framebuffer {
    /// A `width` x `height` framebuffer, colour (0, 0, 0, 0) and depth 1 (GL's clear defaults).
    pub fn new(width: u32, height: u32) -> Self {
        let n = width as usize * height as usize;
        Framebuffer {
            width,
            height,
            color: vec![[0; 4]; n],
            depth: vec![1.0; n],
        }
    }

    /// The pixel rectangle `r` clipped to the framebuffer as `(x0, y0, x1, y1)` half-open.
    fn clip_rect(&self, r: Option<Rect>) -> (usize, usize, usize, usize) {
        let (w, h) = (self.width as i64, self.height as i64);
        match r {
            None => (0, 0, w as usize, h as usize),
            Some(r) => {
                let x0 = (r.x as i64).clamp(0, w);
                let y0 = (r.y as i64).clamp(0, h);
                let x1 = (r.x as i64 + r.w as i64).clamp(x0, w);
                let y1 = (r.y as i64 + r.h as i64).clamp(y0, h);
                (x0 as usize, y0 as usize, x1 as usize, y1 as usize)
            }
        }
    }

    /// `glClear(GL_COLOR_BUFFER_BIT)` with `glClearColor(rgba)`, the colour mask and the
    /// scissor rectangle if the scissor test is enabled (GL 2.1 §4.2.3).
    pub fn clear_color(&mut self, rgba: [f32; 4], mask: [bool; 4], scissor: Option<Rect>) {
        let value = rgba.map(float_to_unorm8);
        let (x0, y0, x1, y1) = self.clip_rect(scissor);
        let w = self.width as usize;
        if x0 >= x1 || y0 >= y1 {
            return;
        }
        if mask == [true; 4] {
            // The whole rectangle gets one pixel value: one `fill` per row, or one for all
            // rows when the rectangle spans the full width.
            if x0 == 0 && x1 == w {
                self.color[y0 * w..y1 * w].fill(value);
            } else {
                for row in self.color[y0 * w..y1 * w].chunks_exact_mut(w) {
                    row[x0..x1].fill(value);
                }
            }
            return;
        }
        for row in self.color[y0 * w..y1 * w].chunks_exact_mut(w) {
            for px in &mut row[x0..x1] {
                for c in 0..4 {
                    if mask[c] {
                        px[c] = value[c];
                    }
                }
            }
        }
    }

    /// `glClear(GL_DEPTH_BUFFER_BIT)` with `glClearDepth(d)` (clamped to [0, 1]).
    pub fn clear_depth(&mut self, d: f32, scissor: Option<Rect>) {
        let d = if d.is_nan() { 0.0 } else { d.clamp(0.0, 1.0) };
        let (x0, y0, x1, y1) = self.clip_rect(scissor);
        let w = self.width as usize;
        if x0 >= x1 || y0 >= y1 {
            return;
        }
        if x0 == 0 && x1 == w {
            self.depth[y0 * w..y1 * w].fill(d);
        } else {
            for row in self.depth[y0 * w..y1 * w].chunks_exact_mut(w) {
                row[x0..x1].fill(d);
            }
        }
    }

    /// `glReadPixels(x, y, w, h, GL_RGBA, GL_UNSIGNED_BYTE)`: `w * h * 4` bytes, bottom row
    /// first. Pixels outside the framebuffer read as 0 (GL 2.1 §4.3.2 leaves them undefined).
    pub fn read_pixels(&self, x: i32, y: i32, w: u32, h: u32) -> Vec<u8> {
        let (fw, fh) = (self.width as i64, self.height as i64);
        let (w, h) = (w as usize, h as usize);
        let mut out = vec![0u8; w * h * 4];
        if w == 0 {
            return out;
        }
        // The columns inside the framebuffer, as a range of the output row and of the source
        // row; whatever lies outside stays 0.
        let (x, y) = (x as i64, y as i64);
        let c0 = (-x).clamp(0, w as i64) as usize;
        let c1 = (fw - x).clamp(c0 as i64, w as i64) as usize;
        if c0 == c1 {
            return out;
        }
        let src_x = (x + c0 as i64) as usize;
        for (row, dst) in out.chunks_exact_mut(w * 4).enumerate() {
            let fy = y + row as i64;
            if fy < 0 || fy >= fh {
                continue;
            }
            let at = fy as usize * fw as usize + src_x;
            if let Some(src) = self.color.get(at..at + (c1 - c0)) {
                dst[c0 * 4..c1 * 4].copy_from_slice(src.as_flattened());
            }
        }
        out
    }

    /// The depth of pixel (x, y), if it is inside the framebuffer.
    pub fn depth_at(&self, x: u32, y: u32) -> Option<f32> {
        (x < self.width && y < self.height)
            .then(|| self.depth[y as usize * self.width as usize + x as usize])
    }

    /// The colour of pixel (x, y), if it is inside the framebuffer.
    pub fn color_at(&self, x: u32, y: u32) -> Option<[u8; 4]> {
        (x < self.width && y < self.height)
            .then(|| self.color[y as usize * self.width as usize + x as usize])
    }

    /// The colour buffer as RGBA bytes, top row first (image file order).
    pub fn to_rgba_top_down(&self) -> Vec<u8> {
        let w = self.width as usize;
        let mut out = Vec::with_capacity(self.color.len() * 4);
        if w == 0 {
            return out;
        }
        let n = (w * self.height as usize).min(self.color.len());
        for row in self.color[..n].chunks_exact(w).rev() {
            out.extend_from_slice(row.as_flattened());
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clamp01_is_deterministic_on_signed_zero_and_nan() {
        let bits = |x: f32| super::clamp01(x).to_bits();
        assert_eq!(bits(-0.0), 0);
        assert_eq!(bits(0.0), 0);
        assert_eq!(bits(f32::NAN), 0);
        assert_eq!(bits(-f32::NAN), 0);
        assert_eq!(bits(-1e-30), 0);
        assert_eq!(bits(f32::NEG_INFINITY), 0);
        assert_eq!(bits(f32::INFINITY), 1.0f32.to_bits());
        assert_eq!(bits(1.5), 1.0f32.to_bits());
        assert_eq!(bits(0.25), 0.25f32.to_bits());
        // The four-lane form gives the same bits lane by lane.
        let v = [-0.0, f32::NAN, 0.75, 3.0];
        let f = crate::fragment_ops::F4::new(v).clamp01().to_array();
        assert_eq!(f.map(f32::to_bits), v.map(bits));
    }

    #[test]
    fn unorm8_rounds_half_to_even() {
        // 0.5 * 255 = 127.5 exactly in f32 → 128 (the even neighbour).
        assert_eq!(float_to_unorm8(0.5), 128);
        assert_eq!(float_to_unorm8(0.0), 0);
        assert_eq!(float_to_unorm8(1.0), 255);
        assert_eq!(float_to_unorm8(-3.0), 0);
        assert_eq!(float_to_unorm8(7.0), 255);
        assert_eq!(float_to_unorm8(f32::NAN), 0);
        // float32(0.3) * 255 rounds to exactly 76.5 in f32 → 76 (even), not 77.
        assert_eq!(float_to_unorm8(0.3), 76);
        // Agrees with round_ties_even on a dense sweep.
        for k in 0..=1_000_000 {
            let c = k as f32 / 1_000_000.0;
            assert_eq!(
                float_to_unorm8(c),
                (c * 255.0).round_ties_even() as u8,
                "{c}"
            );
        }
    }

    #[test]
    fn clear_respects_mask_and_scissor() {
        let mut fb = Framebuffer::new(4, 3);
        fb.clear_color([1.0, 0.5, 0.0, 1.0], [true, true, false, true], None);
        assert_eq!(fb.color[0], [255, 128, 0, 255]);
        fb.clear_color([0.0; 4], [true; 4], Some(Rect::new(1, 1, 2, 5)));
        assert_eq!(fb.color_at(0, 1), Some([255, 128, 0, 255]));
        assert_eq!(fb.color_at(1, 1), Some([0, 0, 0, 0]));
        assert_eq!(fb.color_at(2, 2), Some([0, 0, 0, 0]));
        assert_eq!(fb.color_at(3, 2), Some([255, 128, 0, 255]));
        assert_eq!(fb.color_at(1, 0), Some([255, 128, 0, 255]));
        fb.clear_depth(0.25, Some(Rect::new(-5, -5, 6, 6)));
        assert_eq!(fb.depth_at(0, 0), Some(0.25));
        assert_eq!(fb.depth_at(1, 0), Some(1.0));
    }

    #[test]
    fn read_pixels_and_top_down_order() {
        let mut fb = Framebuffer::new(2, 2);
        fb.color[0] = [1, 2, 3, 4]; // (0, 0), bottom left
        fb.color[3] = [9, 9, 9, 9]; // (1, 1), top right
        let top = fb.to_rgba_top_down();
        assert_eq!(&top[4..8], &[9, 9, 9, 9]);
        assert_eq!(&top[8..12], &[1, 2, 3, 4]);
        let px = fb.read_pixels(-1, 0, 2, 1);
        assert_eq!(px, vec![0, 0, 0, 0, 1, 2, 3, 4]);
    }

    /// `read_pixels` pixel by pixel, as the row copy must behave.
    fn read_naive(fb: &Framebuffer, x: i32, y: i32, w: u32, h: u32) -> Vec<u8> {
        let mut out = Vec::new();
        for row in 0..h as i32 {
            for col in 0..w as i32 {
                let (fx, fy) = (x + col, y + row);
                let inside =
                    fx >= 0 && fy >= 0 && (fx as u32) < fb.width && (fy as u32) < fb.height;
                let px = if inside {
                    fb.color_at(fx as u32, fy as u32).unwrap()
                } else {
                    [0; 4]
                };
                out.extend_from_slice(&px);
            }
        }
        out
    }

    #[test]
    fn read_pixels_rows_match_the_pixel_by_pixel_read() {
        let mut fb = Framebuffer::new(7, 5);
        for (i, px) in fb.color.iter_mut().enumerate() {
            *px = [i as u8, (i * 3) as u8, 200 - i as u8, 1 + i as u8];
        }
        for x in -9..10 {
            for y in -7..8 {
                for (w, h) in [(0, 3), (3, 0), (1, 1), (2, 3), (7, 5), (9, 2), (20, 12)] {
                    assert_eq!(
                        fb.read_pixels(x, y, w, h),
                        read_naive(&fb, x, y, w, h),
                        "{x} {y} {w}x{h}"
                    );
                }
            }
        }
        let top = fb.to_rgba_top_down();
        assert_eq!(&top[..4], &fb.color[28]);
        assert_eq!(&top[top.len() - 4..], &fb.color[6]);
        assert_eq!(top.len(), 7 * 5 * 4);
    }

    #[test]
    fn clears_fill_exactly_the_scissor_rows() {
        let mut fb = Framebuffer::new(6, 4);
        fb.clear_color([0.0, 1.0, 0.0, 1.0], [true; 4], None);
        fb.clear_color([1.0, 0.0, 0.0, 1.0], [true; 4], Some(Rect::new(2, 1, 3, 2)));
        fb.clear_depth(0.5, Some(Rect::new(0, 2, 100, 100)));
        for y in 0..4 {
            for x in 0..6 {
                let red = (2..5).contains(&x) && (1..3).contains(&y);
                let want = if red {
                    [255, 0, 0, 255]
                } else {
                    [0, 255, 0, 255]
                };
                assert_eq!(fb.color_at(x, y), Some(want), "{x} {y}");
                let d = if y >= 2 { 0.5 } else { 1.0 };
                assert_eq!(fb.depth_at(x, y), Some(d), "{x} {y}");
            }
        }
        // Empty scissor rectangles clear nothing.
        let before = fb.clone();
        fb.clear_color([0.0; 4], [true; 4], Some(Rect::new(3, 3, 0, 2)));
        fb.clear_depth(0.0, Some(Rect::new(9, 0, 2, 2)));
        assert_eq!(fb, before);
    }
}
