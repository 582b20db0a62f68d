//! Texture image specification (GL 2.1 §3.8.1–3.8.3): unpacking client pixels with
//! `UNPACK_ALIGNMENT` (§3.6.4), `tex_image_*`, `tex_sub_image_*` and `copy_tex_image_2d`.

use vitrail_kernel::texture::{BaseFormat, Image, TextureTarget, expand_texel};

use crate::Context;
use crate::consts as c;
use crate::data::{GlData, ScalarType, to_bytes};
use crate::error::{GlResult, invalid_enum, invalid_op, invalid_value};

use super::{MAX_LEVELS, TEXTURE_SIZE_LIMIT};

/// The base format of an `internalformat` argument (GL 2.1 tables 3.15–3.16; 1–4 are the
/// GL 1.0 component counts).
fn internal_base(v: i32) -> Option<BaseFormat> {
    const ALPHA4: u32 = 0x803B;
    const ALPHA16: u32 = 0x803E;
    const LUMINANCE4: u32 = 0x803F;
    const LUMINANCE16: u32 = 0x8042;
    const LUMINANCE4_ALPHA4: u32 = 0x8043;
    const LUMINANCE16_ALPHA16: u32 = 0x8048;
    const INTENSITY4: u32 = 0x804A;
    const INTENSITY16: u32 = 0x804D;
    const R3_G3_B2: u32 = 0x2A10;
    const RGB4: u32 = 0x804F;
    const RGB16: u32 = 0x8054;
    const RGBA2: u32 = 0x8055;
    const RGBA16: u32 = 0x805B;
    Some(match v as u32 {
        1 | c::LUMINANCE | LUMINANCE4..=LUMINANCE16 => BaseFormat::Luminance,
        2 | c::LUMINANCE_ALPHA | LUMINANCE4_ALPHA4..=LUMINANCE16_ALPHA16 => {
            BaseFormat::LuminanceAlpha
        }
        3 | c::RGB | R3_G3_B2 | RGB4..=RGB16 => BaseFormat::Rgb,
        4 | c::RGBA | RGBA2..=RGBA16 => BaseFormat::Rgba,
        c::ALPHA | ALPHA4..=ALPHA16 => BaseFormat::Alpha,
        c::INTENSITY | INTENSITY4..=INTENSITY16 => BaseFormat::Intensity,
        c::DEPTH_COMPONENT | c::DEPTH_COMPONENT16 | c::DEPTH_COMPONENT24 | c::DEPTH_COMPONENT32 => {
            BaseFormat::DepthComponent
        }
        _ => return None,
    })
}

/// Whether `internalformat` keeps 8 bits or fewer per component — the unsized formats and
/// the sized ones up to 8 bits — so texels are stored as 8-bit unsigned normalised values,
/// as Mesa and hardware drivers store them (GL 2.1 §3.8.1 lets an implementation choose the
/// resolution; with floats, `0.01` would not read back as `3/255`). Depth and the 10-, 12- and
/// 16-bit formats keep full float precision.
pub(super) fn stores_unorm8(v: i32) -> bool {
    const HIGH_PRECISION: [u32; 15] = [
        0x803D, 0x803E, // ALPHA12, ALPHA16
        0x8041, 0x8042, // LUMINANCE12, LUMINANCE16
        0x8046, 0x8047,
        0x8048, // LUMINANCE12_ALPHA4, LUMINANCE12_ALPHA12, LUMINANCE16_ALPHA16
        0x804C, 0x804D, // INTENSITY12, INTENSITY16
        0x8052, 0x8053, 0x8054, // RGB10, RGB12, RGB16
        0x8059, 0x805A, 0x805B, // RGB10_A2, RGBA12, RGBA16
    ];
    internal_base(v).is_some_and(|b| b != BaseFormat::DepthComponent)
        && !HIGH_PRECISION.contains(&(v as u32))
}

/// Rounds every component to the nearest `c / 255` (GL 2.1 §2.14.9's conversion to an 8-bit
/// fixed-point value and back).
pub(super) fn quantise_unorm8(texels: &mut [[f32; 4]]) {
    for t in texels {
        for v in t {
            *v = (*v * 255.0).round() / 255.0;
        }
    }
}

/// Components of a client pixel `format` (GL 2.1 table 3.6) and how to place them in RGBA.
fn pixel_format(call: &str, format: u32) -> GlResult<&'static [Chan]> {
    use Chan::*;
    Ok(match format {
        c::RED => &[R],
        c::GREEN => &[G],
        c::BLUE => &[B],
        c::ALPHA => &[A],
        c::RGB => &[R, G, B],
        c::BGR => &[B, G, R],
        c::RGBA => &[R, G, B, A],
        c::BGRA => &[B, G, R, A],
        c::LUMINANCE => &[L],
        c::LUMINANCE_ALPHA => &[L, A],
        c::DEPTH_COMPONENT => &[R],
        _ => return Err(invalid_enum(call, "format", format)),
    })
}

#[derive(Clone, Copy)]
enum Chan {
    R,
    G,
    B,
    A,
    /// Luminance: replicated into R, G and B (GL 2.1 §3.6.4 "Conversion to RGB").
    L,
}

/// Decoded client pixels.
struct Pixels {
    width: usize,
    height: usize,
    depth: usize,
    rgba: Vec<[f32; 4]>,
}

impl Context {
    /// Unpacks `data` (or zeros) into RGBA, following `UNPACK_ALIGNMENT` (GL 2.1 §3.6.4).
    fn unpack(
        &self,
        call: &str,
        (w, h, d): (i32, i32, i32),
        format: u32,
        ty: u32,
        data: Option<&[u8]>,
    ) -> GlResult<Pixels> {
        let chans = pixel_format(call, format)?;
        let st = ScalarType::from_gl(ty)
            .filter(|t| *t != ScalarType::F64)
            .ok_or_else(|| invalid_enum(call, "type", ty))?;
        let (w, h, d) = (w as usize, h as usize, d as usize);
        let n = chans.len();
        let s = st.size();
        let a = self.textures.unpack_alignment;
        let row = if s >= a {
            n * w * s
        } else {
            (s * n * w).div_ceil(a) * a
        };
        let count = w * h * d;
        let mut rgba = Vec::with_capacity(count);
        match data {
            None => rgba.resize(count, [0.0, 0.0, 0.0, 1.0]),
            Some(bytes) => {
                let rows = h * d;
                let need = if rows == 0 || w == 0 {
                    0
                } else {
                    row * (rows - 1) + n * w * s
                };
                if bytes.len() < need {
                    return Err(invalid_value(
                        call,
                        format!(
                            "{w}x{h}x{d} pixels need {need} bytes, data has {}",
                            bytes.len()
                        ),
                    ));
                }
                for r in 0..rows {
                    for x in 0..w {
                        let at = r * row + x * n * s;
                        let mut px = [0.0, 0.0, 0.0, 1.0];
                        for (k, ch) in chans.iter().enumerate() {
                            let v = st.read(&bytes[at + k * s..], true);
                            let v = if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) };
                            match ch {
                                Chan::R => px[0] = v,
                                Chan::G => px[1] = v,
                                Chan::B => px[2] = v,
                                Chan::A => px[3] = v,
                                Chan::L => (px[0], px[1], px[2]) = (v, v, v),
                            }
                        }
                        rgba.push(px);
                    }
                }
            }
        }
        Ok(Pixels {
            width: w,
            height: h,
            depth: d,
            rgba,
        })
    }

    pub(super) fn image_target(
        call: &str,
        target: u32,
        dims: u8,
    ) -> GlResult<(TextureTarget, usize)> {
        Ok(match (dims, target) {
            (1, c::TEXTURE_1D) => (TextureTarget::D1, 0),
            (2, c::TEXTURE_2D) => (TextureTarget::D2, 0),
            (2, c::TEXTURE_CUBE_MAP_POSITIVE_X..=c::TEXTURE_CUBE_MAP_NEGATIVE_Z) => (
                TextureTarget::Cube,
                (target - c::TEXTURE_CUBE_MAP_POSITIVE_X) as usize,
            ),
            (3, c::TEXTURE_3D) => (TextureTarget::D3, 0),
            _ => return Err(invalid_enum(call, "target", target)),
        })
    }

    #[allow(clippy::too_many_arguments)]
    fn tex_image(
        &mut self,
        call: &str,
        dims: u8,
        target: u32,
        level: i32,
        internal_format: i32,
        size: (i32, i32, i32),
        border: i32,
        format: u32,
        ty: u32,
        data: Option<Vec<u8>>,
    ) -> GlResult {
        self.not_in_begin(call)?;
        let (tt, face) = Self::image_target(call, target, dims)?;
        let base = internal_base(internal_format)
            .ok_or_else(|| invalid_value(call, format!("internal format 0x{internal_format:X}")))?;
        let (w, h, d) = size;
        if !(0..MAX_LEVELS).contains(&level) {
            return Err(invalid_value(call, format!("level {level}")));
        }
        let max = TEXTURE_SIZE_LIMIT >> level;
        if [w, h, d].iter().any(|&v| v < 0 || v > max.max(1)) {
            return Err(invalid_value(
                call,
                format!("size {w}x{h}x{d} at level {level}"),
            ));
        }
        if border != 0 {
            // Texture borders (GL 2.1 §3.8.1) are not implemented: refuse rather than misdraw.
            return Err(invalid_value(
                call,
                format!("border {border} (only 0 is supported)"),
            ));
        }
        // Texels are stored as RGBA f32: cap one image at 2²⁴ texels (256 MiB) rather than
        // let an allocation abort the process.
        if (w as u64) * (h as u64) * (d as u64) > 1 << 24 {
            return Err(crate::error::fail(
                crate::error::GlError::OutOfMemory,
                call,
                format!("{w}x{h}x{d} texels"),
            ));
        }
        if tt == TextureTarget::Cube && w != h {
            return Err(invalid_value(
                call,
                format!("cube face {w}x{h} is not square"),
            ));
        }
        let depth_fmt = format == c::DEPTH_COMPONENT;
        if depth_fmt != (base == BaseFormat::DepthComponent) {
            return Err(invalid_op(
                call,
                "DEPTH_COMPONENT format and internal format must go together",
            ));
        }
        if base == BaseFormat::DepthComponent
            && !matches!(tt, TextureTarget::D1 | TextureTarget::D2)
        {
            return Err(invalid_op(call, "depth textures are 1D or 2D only"));
        }
        let px = self.unpack(call, size, format, ty, data.as_deref())?;
        let unorm8 = stores_unorm8(internal_format);
        let mut img = Image {
            width: px.width as u32,
            height: px.height as u32,
            depth: px.depth as u32,
            texels: px.rgba.into_iter().map(|t| expand_texel(base, t)).collect(),
        };
        if unorm8 {
            quantise_unorm8(&mut img.texels);
        }
        let o = self.object_mut(tt);
        o.unorm8 = unorm8;
        if o.format != base && level != o.params.base_level as i32 {
            // Mixed formats make the texture incomplete; keep the latest as GL's would.
        }
        o.format = base;
        let faces = &mut o.faces[face];
        if faces.len() <= level as usize {
            faces.resize(level as usize + 1, None);
        }
        faces[level as usize] = Some(img);
        o.cache = None;
        if o.generate_mipmap && level as u32 == o.params.base_level {
            o.regenerate_mipmaps();
        }
        Ok(())
    }

    /// `glTexImage1D`.
    pub fn tex_image_1d<T: GlData>(
        &mut self,
        target: u32,
        level: i32,
        internal_format: i32,
        width: i32,
        border: i32,
        format: u32,
        ty: u32,
        data: Option<&[T]>,
    ) {
        let d = data.map(to_bytes);
        let r = self.tex_image(
            "glTexImage1D",
            1,
            target,
            level,
            internal_format,
            (width, 1, 1),
            border,
            format,
            ty,
            d,
        );
        self.check(r);
    }

    /// `glTexImage2D` (also the six `TEXTURE_CUBE_MAP_*` faces). `data: None` allocates the
    /// level with undefined (here: black) contents.
    pub fn tex_image_2d<T: GlData>(
        &mut self,
        target: u32,
        level: i32,
        internal_format: i32,
        width: i32,
        height: i32,
        border: i32,
        format: u32,
        ty: u32,
        data: Option<&[T]>,
    ) {
        let d = data.map(to_bytes);
        let r = self.tex_image(
            "glTexImage2D",
            2,
            target,
            level,
            internal_format,
            (width, height, 1),
            border,
            format,
            ty,
            d,
        );
        self.check(r);
    }

    /// `glTexImage3D`.
    pub fn tex_image_3d<T: GlData>(
        &mut self,
        target: u32,
        level: i32,
        internal_format: i32,
        width: i32,
        height: i32,
        depth: i32,
        border: i32,
        format: u32,
        ty: u32,
        data: Option<&[T]>,
    ) {
        let d = data.map(to_bytes);
        let r = self.tex_image(
            "glTexImage3D",
            3,
            target,
            level,
            internal_format,
            (width, height, depth),
            border,
            format,
            ty,
            d,
        );
        self.check(r);
    }

    #[allow(clippy::too_many_arguments)]
    fn tex_sub_image(
        &mut self,
        call: &str,
        dims: u8,
        target: u32,
        level: i32,
        offset: (i32, i32, i32),
        size: (i32, i32, i32),
        format: u32,
        ty: u32,
        data: &[u8],
    ) -> GlResult {
        self.not_in_begin(call)?;
        let (tt, face) = Self::image_target(call, target, dims)?;
        if size.0 < 0 || size.1 < 0 || size.2 < 0 {
            return Err(invalid_value(call, "negative size"));
        }
        let px = self.unpack(call, size, format, ty, Some(data))?;
        let o = self.object_mut(tt);
        let base = o.format;
        let unorm8 = o.unorm8;
        let img = o
            .faces
            .get_mut(face)
            .and_then(|f| f.get_mut(level.max(0) as usize))
            .and_then(Option::as_mut)
            .filter(|_| level >= 0)
            .ok_or_else(|| invalid_op(call, format!("level {level} was never specified")))?;
        let (x0, y0, z0) = offset;
        let fits = |o: i32, s: i32, dim: u32| o >= 0 && (o as i64 + s as i64) <= dim as i64;
        if !(fits(x0, size.0, img.width)
            && fits(y0, size.1, img.height)
            && fits(z0, size.2, img.depth))
        {
            return Err(invalid_value(call, "region outside the image"));
        }
        let (w, h) = (img.width as usize, img.height as usize);
        let mut i = 0;
        for z in 0..px.depth {
            for y in 0..px.height {
                for x in 0..px.width {
                    let at = ((z0 as usize + z) * h + y0 as usize + y) * w + x0 as usize + x;
                    img.texels[at] = expand_texel(base, px.rgba[i]);
                    if unorm8 {
                        quantise_unorm8(std::slice::from_mut(&mut img.texels[at]));
                    }
                    i += 1;
                }
            }
        }
        o.cache = None;
        if o.generate_mipmap && level as u32 == o.params.base_level {
            o.regenerate_mipmaps();
        }
        Ok(())
    }

    /// `glTexSubImage1D`.
    pub fn tex_sub_image_1d<T: GlData>(
        &mut self,
        target: u32,
        level: i32,
        xoffset: i32,
        width: i32,
        format: u32,
        ty: u32,
        data: &[T],
    ) {
        let r = self.tex_sub_image(
            "glTexSubImage1D",
            1,
            target,
            level,
            (xoffset, 0, 0),
            (width, 1, 1),
            format,
            ty,
            &to_bytes(data),
        );
        self.check(r);
    }

    /// `glTexSubImage2D`.
    pub fn tex_sub_image_2d<T: GlData>(
        &mut self,
        target: u32,
        level: i32,
        xoffset: i32,
        yoffset: i32,
        width: i32,
        height: i32,
        format: u32,
        ty: u32,
        data: &[T],
    ) {
        let r = self.tex_sub_image(
            "glTexSubImage2D",
            2,
            target,
            level,
            (xoffset, yoffset, 0),
            (width, height, 1),
            format,
            ty,
            &to_bytes(data),
        );
        self.check(r);
    }

    /// `glTexSubImage3D`.
    pub fn tex_sub_image_3d<T: GlData>(
        &mut self,
        target: u32,
        level: i32,
        offset: (i32, i32, i32),
        size: (i32, i32, i32),
        format: u32,
        ty: u32,
        data: &[T],
    ) {
        let r = self.tex_sub_image(
            "glTexSubImage3D",
            3,
            target,
            level,
            offset,
            size,
            format,
            ty,
            &to_bytes(data),
        );
        self.check(r);
    }

    /// `glCopyTexImage2D`: the framebuffer rectangle (window coordinates, bottom-up) becomes the
    /// level's image; pixels outside the framebuffer read 0.
    pub fn copy_tex_image_2d(
        &mut self,
        target: u32,
        level: i32,
        internal_format: u32,
        x: i32,
        y: i32,
        width: i32,
        height: i32,
        border: i32,
    ) {
        let call = "glCopyTexImage2D";
        if width < 0 || height < 0 || width > TEXTURE_SIZE_LIMIT || height > TEXTURE_SIZE_LIMIT {
            return self
                .err
                .record(invalid_value(call, format!("size {width}x{height}")));
        }
        if internal_base(internal_format as i32) == Some(BaseFormat::DepthComponent) {
            return self
                .err
                .record(invalid_op(call, "copying depth is not supported"));
        }
        let bytes = self.fb.read_pixels(x, y, width as u32, height as u32);
        let saved = self.textures.unpack_alignment;
        self.textures.unpack_alignment = 1;
        let r = self.tex_image(
            call,
            2,
            target,
            level,
            internal_format as i32,
            (width, height, 1),
            border,
            c::RGBA,
            c::UNSIGNED_BYTE,
            Some(bytes),
        );
        self.textures.unpack_alignment = saved;
        self.check(r);
    }
}
