//! Per-fragment operations after the fragment kernel (GL 2.1 §4.1), in GL's order: alpha test
//! (§4.1.4), depth test (§4.1.5), blending (§4.1.8), colour mask (§4.2.2). The scissor test
//! (§4.1.2) is applied earlier, as a clip of every primitive's pixel bounds. There is no
//! stencil buffer, dithering or logic op.

use crate::framebuffer::{clamp01, float_to_unorm8};
use crate::state::{Blend, BlendEquation, BlendFactor, CompareFunc, RasterState};

/// The per-fragment state of a draw, with GL's clamps applied once.
#[derive(Clone, Copy, Debug)]
pub(crate) struct FragOps {
    alpha: Option<(CompareFunc, f32)>,
    depth: Option<CompareFunc>,
    depth_write: bool,
    blend: Option<Blend>,
    mask: [bool; 4],
    clamp: bool,
    /// No alpha test, no blending, all channels written, colours clamped: the quad path.
    plain: bool,
}

/// Four f32 lanes, one per pixel of a 2x2 quad (lane i is pixel `(x + (i & 1), y + (i >> 1))`).
/// Plain lane-wise arrays that LLVM keeps in one SSE register (`std::arch` intrinsics would need
/// `unsafe`, which this crate does not allow). Every lane computes exactly the scalar
/// expression (same operations in the same order, no FMA), so results are bit-identical to
/// scalar code.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(16))]
pub(crate) struct F4(f4::Repr);

impl Default for F4 {
    fn default() -> F4 {
        F4::splat(0.0)
    }
}

/// A 4-bit mask from four lane conditions: bit i from lane i.
#[inline(always)]
fn bits4(b: [bool; 4]) -> u32 {
    u32::from(b[0]) | u32::from(b[1]) << 1 | u32::from(b[2]) << 2 | u32::from(b[3]) << 3
}

mod f4 {
    use super::{F4, bits4};

    pub(super) type Repr = [f32; 4];

    impl F4 {
        #[inline(always)]
        pub(crate) fn new(a: [f32; 4]) -> F4 {
            F4(a)
        }
        #[inline(always)]
        pub(crate) fn splat(v: f32) -> F4 {
            F4([v; 4])
        }
        #[inline(always)]
        pub(crate) fn to_array(self) -> [f32; 4] {
            self.0
        }
        #[inline(always)]
        fn zip(self, o: F4, f: impl Fn(f32, f32) -> f32) -> F4 {
            let (a, b) = (self.0, o.0);
            F4([f(a[0], b[0]), f(a[1], b[1]), f(a[2], b[2]), f(a[3], b[3])])
        }
        #[inline(always)]
        fn cmp(self, o: F4, f: impl Fn(f32, f32) -> bool) -> u32 {
            let (a, b) = (self.0, o.0);
            bits4([f(a[0], b[0]), f(a[1], b[1]), f(a[2], b[2]), f(a[3], b[3])])
        }
        #[inline(always)]
        pub(crate) fn add(self, o: F4) -> F4 {
            self.zip(o, |a, b| a + b)
        }
        #[inline(always)]
        pub(crate) fn mul(self, o: F4) -> F4 {
            self.zip(o, |a, b| a * b)
        }
        #[inline(always)]
        pub(crate) fn div(self, o: F4) -> F4 {
            self.zip(o, |a, b| a / b)
        }
        #[inline(always)]
        pub(crate) fn clamp01(self) -> F4 {
            F4(self.0.map(super::clamp01))
        }
        #[inline(always)]
        pub(crate) fn lt(self, o: F4) -> u32 {
            self.cmp(o, |a, b| a < b)
        }
        #[inline(always)]
        pub(crate) fn le(self, o: F4) -> u32 {
            self.cmp(o, |a, b| a <= b)
        }
        #[inline(always)]
        pub(crate) fn eq(self, o: F4) -> u32 {
            self.cmp(o, |a, b| a == b)
        }
        #[inline(always)]
        pub(crate) fn ne(self, o: F4) -> u32 {
            self.cmp(o, |a, b| a != b)
        }
        #[inline(always)]
        pub(crate) fn gt(self, o: F4) -> u32 {
            self.cmp(o, |a, b| a > b)
        }
        #[inline(always)]
        pub(crate) fn ge(self, o: F4) -> u32 {
            self.cmp(o, |a, b| a >= b)
        }
    }
}

impl std::ops::Add for F4 {
    type Output = F4;
    #[inline(always)]
    fn add(self, o: F4) -> F4 {
        F4::add(self, o)
    }
}

impl std::ops::Mul for F4 {
    type Output = F4;
    #[inline(always)]
    fn mul(self, o: F4) -> F4 {
        F4::mul(self, o)
    }
}

impl std::ops::Div for F4 {
    type Output = F4;
    #[inline(always)]
    fn div(self, o: F4) -> F4 {
        F4::div(self, o)
    }
}

/// `popcount` of a 4-bit mask. A table: without the `popcnt` target feature `count_ones` is a
/// dozen instructions.
#[inline(always)]
pub(crate) fn live4(mask: u32) -> u64 {
    const LIVE: [u8; 16] = [0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4];
    u64::from(LIVE[(mask & 0xf) as usize])
}

/// Lanes of a quad after the fragment kernel, channel-major (`color[c][lane]`).
pub(crate) struct QuadOut {
    pub(crate) color: [[f32; 4]; 4],
    pub(crate) z: [f32; 4],
    /// Surviving lanes (bits 0..4).
    pub(crate) mask: u32,
}

impl FragOps {
    pub(crate) fn new(s: &RasterState) -> Self {
        FragOps {
            // The reference value is clamped to [0, 1] (GL 2.1 §4.1.4).
            alpha: s.alpha_test.map(|(f, r)| (f, clamp01(r))),
            depth: s.depth_test.then_some(s.depth_func),
            // With the depth test disabled the depth buffer is not updated (GL 2.1 §4.1.5).
            depth_write: s.depth_test && s.depth_write,
            // GL 2.1 §4.1.8: the constant colour is clamped to [0, 1] when specified.
            blend: s.blend.map(|b| Blend {
                color: b.color.map(clamp01),
                ..b
            }),
            mask: s.color_mask,
            clamp: s.clamp_color,
            plain: s.alpha_test.is_none()
                && s.blend.is_none()
                && s.color_mask == [true; 4]
                && s.clamp_color,
        }
    }

    /// Whether the depth test can run before shading with the same result (the shader neither
    /// discards nor writes depth; alpha test and depth write still run after shading).
    pub(crate) fn depth_enabled(&self) -> bool {
        self.depth.is_some()
    }

    /// Whether passing fragments write the depth buffer.
    pub(crate) fn writes_depth(&self) -> bool {
        self.depth_write
    }

    /// The depth test alone (used for early-Z).
    #[inline]
    pub(crate) fn depth_pass(&self, z: f32, stored: f32) -> bool {
        self.depth.is_none_or(|f| f.test(clamp01(z), stored))
    }

    /// [`depth_pass`](Self::depth_pass) on four lanes at once: bit i set where lane i passes.
    #[inline(always)]
    pub(crate) fn depth_pass4(&self, z: F4, stored: F4) -> u32 {
        let Some(f) = self.depth else { return 0xf };
        let z = z.clamp01();
        match f {
            CompareFunc::Never => 0,
            CompareFunc::Less => z.lt(stored),
            CompareFunc::Equal => z.eq(stored),
            CompareFunc::LessEqual => z.le(stored),
            CompareFunc::Greater => z.gt(stored),
            CompareFunc::NotEqual => z.ne(stored),
            CompareFunc::GreaterEqual => z.ge(stored),
            CompareFunc::Always => 0xf,
        }
    }

    /// Whether [`plain_quad`](Self::plain_quad) applies (no alpha test, no blending, all
    /// channels written, colours clamped).
    #[inline(always)]
    pub(crate) fn is_plain(&self) -> bool {
        self.plain
    }

    /// The plain path for a quad whose four pixels exist: `px` the lanes' colours already
    /// converted by [`pack_lanes`], `rows[r]` / `depth[r]` the quad's row r (lanes 2r, 2r + 1).
    /// Same result as [`apply_quad`](Self::apply_quad); returns how many fragments were
    /// written.
    #[inline(always)]
    pub(crate) fn plain_quad(
        &self,
        px: [u32; 4],
        z: F4,
        mask: u32,
        rows: [&mut [[u8; 4]; 2]; 2],
        depth: [&mut [f32; 2]; 2],
        depth_tested: bool,
    ) -> u64 {
        debug_assert!(self.plain);
        let [d0, d1] = depth;
        let mut mask = mask & 0xf;
        if !depth_tested && self.depth.is_some() {
            mask &= self.depth_pass4(z, F4::new([d0[0], d0[1], d1[0], d1[1]]));
        }
        if self.depth_write {
            let zs = z.clamp01().to_array();
            if mask == 0xf {
                *d0 = [zs[0], zs[1]];
                *d1 = [zs[2], zs[3]];
            } else {
                for i in 0..4 {
                    if mask & (1 << i) != 0 {
                        let d = if i < 2 { &mut d0[i] } else { &mut d1[i - 2] };
                        *d = zs[i];
                    }
                }
            }
        }
        let px = px.map(u32::to_le_bytes);
        let [c0, c1] = rows;
        if mask == 0xf {
            *c0 = [px[0], px[1]];
            *c1 = [px[2], px[3]];
        } else {
            for (i, px) in px.into_iter().enumerate() {
                if mask & (1 << i) != 0 {
                    let c = if i < 2 { &mut c0[i] } else { &mut c1[i - 2] };
                    *c = px;
                }
            }
        }
        live4(mask)
    }

    /// The plain path for one fragment of a packed batch (see `tile.rs`): `px` its colour as
    /// [`pack_lanes`] converted it. Same result as [`apply_quad`](Self::apply_quad) on a quad
    /// whose only live lane it is; returns 1 if it was written.
    #[inline(always)]
    pub(crate) fn plain_lane(
        &self,
        px: u32,
        z: f32,
        color: &mut [u8; 4],
        depth: &mut f32,
        depth_tested: bool,
    ) -> u64 {
        debug_assert!(self.plain);
        if (depth_tested || self.depth.is_none()) && !self.depth_write {
            *color = px.to_le_bytes();
            return 1;
        }
        let z = clamp01(z);
        if !depth_tested && !self.depth_pass(z, *depth) {
            return 0;
        }
        if self.depth_write {
            *depth = z;
        }
        *color = px.to_le_bytes();
        1
    }

    /// The fragments of one quad: lane i is pixel `row0[i]` (i < 2) or `row1[i - 2]`.
    /// Returns how many were written. `depth_tested` as for [`apply`](Self::apply).
    #[inline]
    pub(crate) fn apply_quad(
        &self,
        q: &QuadOut,
        color: [&mut [[u8; 4]]; 2],
        depth: [&mut [f32]; 2],
        depth_tested: bool,
    ) -> u64 {
        let [c0, c1] = color;
        let [d0, d1] = depth;
        let mut written = 0;
        if !self.plain {
            for i in 0..4 {
                if q.mask & (1 << i) != 0 {
                    let (px, d) = if i < 2 {
                        (&mut c0[i], &mut d0[i])
                    } else {
                        (&mut c1[i - 2], &mut d1[i - 2])
                    };
                    let rgba = [q.color[0][i], q.color[1][i], q.color[2][i], q.color[3][i]];
                    written += u64::from(self.apply(rgba, q.z[i], px, d, depth_tested));
                }
            }
            return written;
        }
        // The common case, converted four lanes at a time.
        let u = |c: usize| unorm8x4(q.color[c]);
        let (r, g, b, a) = (u(0), u(1), u(2), u(3));
        if (depth_tested || self.depth.is_none()) && !self.depth_write {
            // No depth test left to run and no depth write (GL 2.1 §4.1.5): z plays no part,
            // every live lane is written.
            let px = |i: usize| [r[i], g[i], b[i], a[i]];
            if q.mask & 1 != 0 {
                c0[0] = px(0);
            }
            if q.mask & 2 != 0 {
                c0[1] = px(1);
            }
            if q.mask & 4 != 0 {
                c1[0] = px(2);
            }
            if q.mask & 8 != 0 {
                c1[1] = px(3);
            }
            // A table: without the `popcnt` target feature `count_ones` is a dozen instructions.
            const LIVE: [u8; 16] = [0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4];
            return u64::from(LIVE[(q.mask & 0xf) as usize]);
        }
        let lane = |i: usize, px: &mut [u8; 4], d: &mut f32| -> u64 {
            let z = clamp01(q.z[i]);
            if !depth_tested && !self.depth_pass(z, *d) {
                return 0;
            }
            if self.depth_write {
                *d = z;
            }
            *px = [r[i], g[i], b[i], a[i]];
            1
        };
        if q.mask & 1 != 0 {
            written += lane(0, &mut c0[0], &mut d0[0]);
        }
        if q.mask & 2 != 0 {
            written += lane(1, &mut c0[1], &mut d0[1]);
        }
        if q.mask & 4 != 0 {
            written += lane(2, &mut c1[0], &mut d1[0]);
        }
        if q.mask & 8 != 0 {
            written += lane(3, &mut c1[1], &mut d1[1]);
        }
        written
    }

    /// Run the fragment through the tests and write it. `depth_tested`: the depth test already
    /// passed before shading. Returns whether the colour or depth was written.
    #[inline]
    pub(crate) fn apply(
        &self,
        color: [f32; 4],
        z: f32,
        px: &mut [u8; 4],
        depth: &mut f32,
        depth_tested: bool,
    ) -> bool {
        let color = if self.clamp {
            color.map(clamp01)
        } else {
            color
        };
        if let Some((func, reference)) = self.alpha
            && !func.test(color[3], reference)
        {
            return false;
        }
        let z = clamp01(z);
        if !depth_tested && !self.depth_pass(z, *depth) {
            return false;
        }
        if self.depth_write {
            *depth = z;
        }
        let out = match &self.blend {
            None => color,
            Some(b) => blend(b, color, px.map(|c| c as f32 / 255.0)),
        };
        for c in 0..4 {
            if self.mask[c] {
                px[c] = float_to_unorm8(out[c]);
            }
        }
        true
    }
}

/// [`float_to_unorm8`] of whole channels (`r[l]`, `g[l]`, ... for lane l), packed into RGBA8
/// pixels as little-endian u32 (`px[l]`). Contiguous loops the compiler vectorises.
#[inline(always)]
pub(crate) fn pack_lanes(r: &[f32], g: &[f32], b: &[f32], a: &[f32], px: &mut [u32]) {
    let n = px.len();
    let (r, g, b, a) = (&r[..n], &g[..n], &b[..n], &a[..n]);
    let byte = |c: f32| (clamp01(c) * 255.0 + 8_388_608.0).to_bits() & 0xff;
    for l in 0..n {
        px[l] = byte(r[l]) | byte(g[l]) << 8 | byte(b[l]) << 16 | byte(a[l]) << 24;
    }
}

/// [`float_to_unorm8`] on four lanes, written so the compiler can keep it in vector registers.
#[inline(always)]
fn unorm8x4(c: [f32; 4]) -> [u8; 4] {
    let mut bits = [0u32; 4];
    for (b, &v) in bits.iter_mut().zip(&c) {
        *b = (clamp01(v) * 255.0 + 8_388_608.0).to_bits();
    }
    bits.map(|b| b as u8)
}

/// GL 2.1 tables 4.1 and 4.2.
fn blend(b: &Blend, s: [f32; 4], d: [f32; 4]) -> [f32; 4] {
    let k = b.color;
    let rgb_factor = |f: BlendFactor| -> [f32; 3] {
        match f {
            BlendFactor::Zero => [0.0; 3],
            BlendFactor::One => [1.0; 3],
            BlendFactor::SrcColor => [s[0], s[1], s[2]],
            BlendFactor::OneMinusSrcColor => [1.0 - s[0], 1.0 - s[1], 1.0 - s[2]],
            BlendFactor::DstColor => [d[0], d[1], d[2]],
            BlendFactor::OneMinusDstColor => [1.0 - d[0], 1.0 - d[1], 1.0 - d[2]],
            BlendFactor::SrcAlpha => [s[3]; 3],
            BlendFactor::OneMinusSrcAlpha => [1.0 - s[3]; 3],
            BlendFactor::DstAlpha => [d[3]; 3],
            BlendFactor::OneMinusDstAlpha => [1.0 - d[3]; 3],
            BlendFactor::ConstantColor => [k[0], k[1], k[2]],
            BlendFactor::OneMinusConstantColor => [1.0 - k[0], 1.0 - k[1], 1.0 - k[2]],
            BlendFactor::ConstantAlpha => [k[3]; 3],
            BlendFactor::OneMinusConstantAlpha => [1.0 - k[3]; 3],
            BlendFactor::SrcAlphaSaturate => [s[3].min(1.0 - d[3]); 3],
        }
    };
    let alpha_factor = |f: BlendFactor| -> f32 {
        match f {
            BlendFactor::Zero => 0.0,
            BlendFactor::One | BlendFactor::SrcAlphaSaturate => 1.0,
            BlendFactor::SrcColor | BlendFactor::SrcAlpha => s[3],
            BlendFactor::OneMinusSrcColor | BlendFactor::OneMinusSrcAlpha => 1.0 - s[3],
            BlendFactor::DstColor | BlendFactor::DstAlpha => d[3],
            BlendFactor::OneMinusDstColor | BlendFactor::OneMinusDstAlpha => 1.0 - d[3],
            BlendFactor::ConstantColor | BlendFactor::ConstantAlpha => k[3],
            BlendFactor::OneMinusConstantColor | BlendFactor::OneMinusConstantAlpha => 1.0 - k[3],
        }
    };
    let eq = |e: BlendEquation, s: f32, sf: f32, d: f32, df: f32| match e {
        BlendEquation::Add => s * sf + d * df,
        BlendEquation::Subtract => s * sf - d * df,
        BlendEquation::ReverseSubtract => d * df - s * sf,
        // MIN and MAX ignore the factors (GL 2.1 table 4.1).
        BlendEquation::Min => s.min(d),
        BlendEquation::Max => s.max(d),
    };
    let (sf, df) = (rgb_factor(b.src_rgb), rgb_factor(b.dst_rgb));
    let (sa, da) = (alpha_factor(b.src_alpha), alpha_factor(b.dst_alpha));
    [
        eq(b.eq_rgb, s[0], sf[0], d[0], df[0]),
        eq(b.eq_rgb, s[1], sf[1], d[1], df[1]),
        eq(b.eq_rgb, s[2], sf[2], d[2], df[2]),
        eq(b.eq_alpha, s[3], sa, d[3], da),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ops(blend: Blend) -> FragOps {
        FragOps::new(&RasterState {
            blend: Some(blend),
            ..RasterState::default()
        })
    }

    #[test]
    fn blend_equations_on_known_values() {
        let mut px = [100, 200, 40, 255];
        let over = Blend {
            src_rgb: BlendFactor::SrcAlpha,
            dst_rgb: BlendFactor::OneMinusSrcAlpha,
            src_alpha: BlendFactor::One,
            dst_alpha: BlendFactor::Zero,
            ..Blend::default()
        };
        ops(over).apply([1.0, 0.0, 0.0, 0.25], 0.5, &mut px, &mut 1.0, false);
        // r: 0.25 * 255 + 0.75 * 100 = 138.75 → 139; g: 0.75 * 200 = 150; b: 0.75 * 40 = 30;
        // a: 0.25 * 255 = 63.75 → 64.
        assert_eq!(px, [139, 150, 30, 64]);

        let mut px = [100, 200, 50, 10];
        let minmax = Blend {
            eq_rgb: BlendEquation::Min,
            eq_alpha: BlendEquation::Max,
            ..Blend::default()
        };
        ops(minmax).apply([0.2, 0.9, 0.5, 0.0], 0.5, &mut px, &mut 1.0, false);
        // min(0.2 → 51, 100), min(0.9, 200), min(0.5, 50); max(0, 10).
        assert_eq!(px, [51, 200, 50, 10]);

        let mut px = [255, 255, 255, 255];
        let rsub = Blend {
            src_rgb: BlendFactor::ConstantColor,
            dst_rgb: BlendFactor::One,
            eq_rgb: BlendEquation::ReverseSubtract,
            color: [0.2, 2.0, -1.0, 1.0],
            ..Blend::default()
        };
        ops(rsub).apply([1.0, 0.5, 1.0, 1.0], 0.5, &mut px, &mut 1.0, false);
        // dst - src * clamp(k): 1 - 0.2 = 0.8 → 204; 1 - 0.5 * 1 = 0.5 → 128; 1 - 0 → 255.
        assert_eq!(px, [204, 128, 255, 255]);
    }

    /// The quad's pixels through [`pack_lanes`].
    fn packed(color: [F4; 4]) -> [u32; 4] {
        let c = color.map(F4::to_array);
        let mut px = [0; 4];
        pack_lanes(&c[0], &c[1], &c[2], &c[3], &mut px);
        px
    }

    #[test]
    fn pack_lanes_matches_the_scalar_conversion() {
        let vals: Vec<f32> = (-40..1040)
            .map(|k| k as f32 / 1000.0)
            .chain([f32::NAN, -0.0, f32::INFINITY, f32::NEG_INFINITY, 0.5])
            .collect();
        let n = vals.len();
        let rot = |k: usize| -> Vec<f32> { (0..n).map(|i| vals[(i * 7 + k) % n]).collect() };
        let (r, g, b, a) = (rot(0), rot(1), rot(2), rot(3));
        let mut px = vec![0; n];
        pack_lanes(&r, &g, &b, &a, &mut px);
        for l in 0..n {
            let want = [r[l], g[l], b[l], a[l]].map(float_to_unorm8);
            assert_eq!(px[l].to_le_bytes(), want, "lane {l}");
        }
    }

    #[test]
    fn plain_quad_matches_apply_quad() {
        let funcs = [
            CompareFunc::Never,
            CompareFunc::Less,
            CompareFunc::Equal,
            CompareFunc::LessEqual,
            CompareFunc::Greater,
            CompareFunc::NotEqual,
            CompareFunc::GreaterEqual,
            CompareFunc::Always,
        ];
        let stored = [0.5f32, 0.25, 0.0, 0.0];
        let zs = [0.5f32, -1.0, -0.0, 0.3];
        let mut cases = 0;
        for test in [false, true] {
            for write in [false, true] {
                for &func in &funcs {
                    let o = FragOps::new(&RasterState {
                        depth_test: test,
                        depth_write: write,
                        depth_func: func,
                        ..RasterState::default()
                    });
                    assert!(o.is_plain());
                    for mask in 0..16 {
                        for tested in [false, true] {
                            for z in [
                                F4::new(zs),
                                F4::new([zs[3], zs[2], zs[1], zs[0]]),
                                F4::new([f32::NAN; 4]),
                            ] {
                                let color = [
                                    F4::new([0.1, 0.9, 0.5, 2.0]),
                                    F4::new([0.0, 1.0, -1.0, 0.25]),
                                    F4::new([0.75, 0.3, 0.6, f32::NAN]),
                                    F4::new([1.0, 0.5, 0.0, 0.2]),
                                ];
                                let (mut a_c, mut a_d) = (
                                    [[[7u8; 4]; 2]; 2],
                                    [[stored[0], stored[1]], [stored[2], stored[3]]],
                                );
                                let (mut b_c, mut b_d) = (a_c, a_d);
                                let [ac0, ac1] = &mut a_c;
                                let [ad0, ad1] = &mut a_d;
                                let na = o.plain_quad(
                                    packed(color),
                                    z,
                                    mask,
                                    [ac0, ac1],
                                    [ad0, ad1],
                                    tested,
                                );
                                let q = QuadOut {
                                    color: color.map(F4::to_array),
                                    z: z.to_array(),
                                    mask,
                                };
                                let [bc0, bc1] = &mut b_c;
                                let [bd0, bd1] = &mut b_d;
                                let nb = o.apply_quad(&q, [bc0, bc1], [bd0, bd1], tested);
                                // The same fragments one at a time, as a packed batch
                                // writes them.
                                let (mut c_c, mut c_d) = (
                                    [[[7u8; 4]; 2]; 2],
                                    [[stored[0], stored[1]], [stored[2], stored[3]]],
                                );
                                let (px, zs) = (packed(color), z.to_array());
                                let mut nc = 0;
                                for i in (0..4).filter(|i| mask & (1 << i) != 0) {
                                    let (c, d) = (&mut c_c[i / 2][i % 2], &mut c_d[i / 2][i % 2]);
                                    nc += o.plain_lane(px[i], zs[i], c, d, tested);
                                }
                                assert_eq!((nc, c_c), (nb, b_c), "lanes {func:?} {mask}");
                                assert_eq!(
                                    c_d.map(|r| r.map(f32::to_bits)),
                                    b_d.map(|r| r.map(f32::to_bits))
                                );
                                assert_eq!(
                                    (na, a_c),
                                    (nb, b_c),
                                    "{func:?} {test} {write} {mask} {tested}"
                                );
                                assert_eq!(
                                    a_d.map(|r| r.map(f32::to_bits)),
                                    b_d.map(|r| r.map(f32::to_bits))
                                );
                                cases += usize::from(na > 0);
                            }
                        }
                    }
                }
            }
        }
        assert!(cases > 500, "{cases}");
    }

    #[test]
    fn unorm8x4_matches_the_scalar_conversion() {
        for k in -10..=1010 {
            let v = [k as f32 / 1000.0, 0.5, f32::NAN, k as f32 * 0.37];
            assert_eq!(unorm8x4(v), v.map(float_to_unorm8), "{v:?}");
        }
    }

    #[test]
    fn alpha_then_depth_then_mask() {
        let s = RasterState {
            alpha_test: Some((CompareFunc::Greater, 0.5)),
            depth_test: true,
            depth_func: CompareFunc::Less,
            color_mask: [true, false, true, true],
            ..RasterState::default()
        };
        let o = FragOps::new(&s);
        let (mut px, mut d) = ([0, 7, 0, 0], 0.5);
        assert!(o.apply([1.0; 4], 0.2, &mut px, &mut d, false));
        assert!(!o.apply([1.0, 1.0, 1.0, 0.5], 0.1, &mut px, &mut d, false));
        assert!(!o.apply([1.0; 4], 0.6, &mut px, &mut d, false));
        assert_eq!(d, 0.2);
        assert_eq!(px, [255, 7, 255, 255]);
        // Depth writes clamp to [0, 1].
        assert!(o.apply([1.0; 4], -3.0, &mut px, &mut d, false));
        assert_eq!(d, 0.0);
    }
}
