//! The images of piglit's `texture` command (FORMAT.md §3.2): built here as float RGBA (or
//! depth) texels, uploaded through `glTexImage*` like piglit does, so the 8-bit storage
//! rounding is the GL implementation's.

use vitrail_gl::{self as gl, Context};

use crate::model::TextureImage;

const RED: [f32; 4] = [1.0, 0.0, 0.0, 1.0];
const GREEN: [f32; 4] = [0.0, 1.0, 0.0, 1.0];
const BLUE: [f32; 4] = [0.0, 0.0, 1.0, 1.0];
const WHITE: [f32; 4] = [1.0, 1.0, 1.0, 1.0];

/// Four quadrants with integer halves: red bottom-left, green bottom-right, blue top-left,
/// white top-right; row 0 is t = 0.
pub(crate) fn rgbw_texels(w: u32, h: u32) -> Vec<f32> {
    let mut v = Vec::with_capacity((w * h * 4) as usize);
    for y in 0..h {
        for x in 0..w {
            let c = match (x < w / 2, y < h / 2) {
                (true, true) => RED,
                (false, true) => GREEN,
                (true, false) => BLUE,
                (false, false) => WHITE,
            };
            v.extend_from_slice(&c);
        }
    }
    v
}

/// 2x2 blocks of (w/2, h/2): bottom-left and top-right colour 1, the others colour 2.
pub(crate) fn checkerboard_texels(w: u32, h: u32, c1: [f32; 4], c2: [f32; 4]) -> Vec<f32> {
    let (bw, bh) = ((w / 2).max(1), (h / 2).max(1));
    let mut v = Vec::with_capacity((w * h * 4) as usize);
    for y in 0..h {
        for x in 0..w {
            let same = ((x / bw) + (y / bh)) % 2 == 0;
            v.extend_from_slice(if same { &c1 } else { &c2 });
        }
    }
    v
}

/// Depth ramp: the texel in column x holds x / (w - 1), for every row.
pub(crate) fn shadow_texels(w: u32, h: u32) -> Vec<f32> {
    let denom = w.saturating_sub(1).max(1) as f32;
    (0..h)
        .flat_map(|_| (0..w).map(move |x| x as f32 / denom))
        .collect()
}

fn params(ctx: &mut Context, target: u32, wrap: u32) {
    ctx.tex_parameter_i(target, gl::TEXTURE_MIN_FILTER, gl::NEAREST as i32);
    ctx.tex_parameter_i(target, gl::TEXTURE_MAG_FILTER, gl::NEAREST as i32);
    ctx.tex_parameter_i(target, gl::TEXTURE_WRAP_S, wrap as i32);
    ctx.tex_parameter_i(target, gl::TEXTURE_WRAP_T, wrap as i32);
    if target == gl::TEXTURE_3D {
        ctx.tex_parameter_i(target, gl::TEXTURE_WRAP_R, wrap as i32);
    }
}

fn shadow_params(ctx: &mut Context, target: u32) {
    params(ctx, target, gl::CLAMP_TO_EDGE);
    ctx.tex_parameter_i(
        target,
        gl::TEXTURE_COMPARE_MODE,
        gl::COMPARE_R_TO_TEXTURE as i32,
    );
    ctx.tex_parameter_i(target, gl::TEXTURE_COMPARE_FUNC, gl::GREATER as i32);
    ctx.tex_parameter_i(target, gl::DEPTH_TEXTURE_MODE, gl::LUMINANCE as i32);
}

/// Binds a new texture on `unit` holding `image`; `unit` stays the active unit and its target
/// is enabled for fixed-function texturing. GL errors are left for the caller's check.
pub(crate) fn create(ctx: &mut Context, unit: u32, image: &TextureImage) {
    let tex = ctx.gen_texture();
    ctx.active_texture(gl::TEXTURE0 + unit);
    let rgba = gl::RGBA as i32;
    let depth = gl::DEPTH_COMPONENT as i32;
    let target = match image {
        TextureImage::Rgbw2d { width, height } => {
            ctx.bind_texture(gl::TEXTURE_2D, tex);
            let d = rgbw_texels(*width, *height);
            ctx.tex_image_2d(
                gl::TEXTURE_2D,
                0,
                rgba,
                *width as i32,
                *height as i32,
                0,
                gl::RGBA,
                gl::FLOAT,
                Some(&d),
            );
            params(ctx, gl::TEXTURE_2D, gl::CLAMP_TO_EDGE);
            gl::TEXTURE_2D
        }
        TextureImage::Rgbw1d => {
            ctx.bind_texture(gl::TEXTURE_1D, tex);
            let d: Vec<f32> = [RED, GREEN, BLUE, WHITE].concat();
            ctx.tex_image_1d(gl::TEXTURE_1D, 0, rgba, 4, 0, gl::RGBA, gl::FLOAT, Some(&d));
            params(ctx, gl::TEXTURE_1D, gl::CLAMP_TO_EDGE);
            gl::TEXTURE_1D
        }
        TextureImage::Rgbw3d => {
            ctx.bind_texture(gl::TEXTURE_3D, tex);
            let (y, m, c, k) = (
                [1.0, 1.0, 0.0, 1.0],
                [1.0, 0.0, 1.0, 1.0],
                [0.0, 1.0, 1.0, 1.0],
                [0.0, 0.0, 0.0, 1.0],
            );
            let d: Vec<f32> = [RED, GREEN, BLUE, WHITE, y, m, c, k].concat();
            ctx.tex_image_3d(
                gl::TEXTURE_3D,
                0,
                rgba,
                2,
                2,
                2,
                0,
                gl::RGBA,
                gl::FLOAT,
                Some(&d),
            );
            params(ctx, gl::TEXTURE_3D, gl::CLAMP_TO_EDGE);
            gl::TEXTURE_3D
        }
        TextureImage::Checkerboard {
            level,
            width,
            height,
            color1,
            color2,
        } => {
            ctx.bind_texture(gl::TEXTURE_2D, tex);
            let d = checkerboard_texels(*width, *height, *color1, *color2);
            let (w, h) = (*width as i32, *height as i32);
            ctx.tex_image_2d(
                gl::TEXTURE_2D,
                *level as i32,
                rgba,
                w,
                h,
                0,
                gl::RGBA,
                gl::FLOAT,
                Some(&d),
            );
            params(ctx, gl::TEXTURE_2D, gl::CLAMP_TO_BORDER);
            ctx.tex_parameter_fv(gl::TEXTURE_2D, gl::TEXTURE_BORDER_COLOR, &RED);
            gl::TEXTURE_2D
        }
        TextureImage::Shadow2d { width, height } => {
            ctx.bind_texture(gl::TEXTURE_2D, tex);
            let d = shadow_texels(*width, *height);
            let (w, h) = (*width as i32, *height as i32);
            ctx.tex_image_2d(
                gl::TEXTURE_2D,
                0,
                depth,
                w,
                h,
                0,
                gl::DEPTH_COMPONENT,
                gl::FLOAT,
                Some(&d),
            );
            shadow_params(ctx, gl::TEXTURE_2D);
            gl::TEXTURE_2D
        }
        TextureImage::Shadow1d { width } => {
            ctx.bind_texture(gl::TEXTURE_1D, tex);
            let d = shadow_texels(*width, 1);
            ctx.tex_image_1d(
                gl::TEXTURE_1D,
                0,
                depth,
                *width as i32,
                0,
                gl::DEPTH_COMPONENT,
                gl::FLOAT,
                Some(&d),
            );
            shadow_params(ctx, gl::TEXTURE_1D);
            gl::TEXTURE_1D
        }
    };
    // Fixed-function texturing exists on the first GL_MAX_TEXTURE_UNITS units only.
    let units = ctx
        .get_integer_v(gl::MAX_TEXTURE_UNITS)
        .first()
        .copied()
        .unwrap_or(0);
    if (unit as i32) < units {
        ctx.enable(target);
    }
}
