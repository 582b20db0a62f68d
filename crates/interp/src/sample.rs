//! Texture lookups: from naga's `ImageSample` to `vitrail_kernel::texture::sample_quad`.
//!
//! The sampler's GLSL type comes from the binding map (`BindingTarget::Texture::kind`), not
//! from naga's image type: the front end lowers `sampler1D` to a 2D image and the shadow
//! samplers to a 3D image whose coordinate carries the depth reference in r.

use vitrail_kernel::texture::{Lod, sample_quad};
use vitrail_kernel::{KernelError, SamplerKind, TextureUnit};

use crate::eval::{f, fb, l4, m4};
use crate::exec::Exec;
use crate::plan::ExprPlan;

pub(crate) enum Level {
    Auto,
    Zero,
    Exact(ExprPlan),
    Bias(ExprPlan),
}

/// The unit a sampler global reads, and its GLSL type.
fn unit<'e>(ex: &Exec<'e>, img: usize) -> Option<(Option<&'e TextureUnit>, SamplerKind)> {
    let (unit_offset, kind) = ex.p.textures.get(img).copied().flatten()?;
    let o = unit_offset as usize;
    let n = ex
        .env
        .uniforms
        .get(o..o + 4)
        .map(|s| i32::from_le_bytes([s[0], s[1], s[2], s[3]]))
        .unwrap_or(-1);
    let u = usize::try_from(n).ok().and_then(|n| ex.env.units.get(n));
    Some((u, kind))
}

pub(crate) fn sample(
    ex: &mut Exec<'_>,
    img: usize,
    coord: ExprPlan,
    level: Level,
    depth_ref: Option<ExprPlan>,
    out: ExprPlan,
) {
    let mut res = [[0.0, 0.0, 0.0, 1.0f32]; 4];
    if let Some((u, kind)) = unit(ex, img) {
        let c = |k: usize| -> [f32; 4] {
            if k < coord.size as usize {
                m4(ex.regs[coord.reg as usize + k], f)
            } else {
                [0.0; 4]
            }
        };
        let (c0, c1, c2) = (c(0), c(1), c(2));
        let r = depth_ref.map(|d| m4(ex.regs[d.reg as usize], f));
        let mut coords = [[0f32; 4]; 4];
        for l in 0..4 {
            coords[l] = match kind {
                SamplerKind::D1 => [c0[l], 0.0, 0.0, 0.0],
                SamplerKind::D2 => [c0[l], c1[l], 0.0, 0.0],
                SamplerKind::D3 | SamplerKind::Cube => [c0[l], c1[l], c2[l], 0.0],
                // With a naga depth image the reference is separate; otherwise it is in r.
                SamplerKind::Shadow1D | SamplerKind::Shadow2D => match r {
                    Some(r) => [c0[l], c1[l], r[l], 0.0],
                    None => [c0[l], c1[l], c2[l], 0.0],
                },
            };
        }
        let lane = |e: ExprPlan| m4(ex.regs[e.reg as usize], f);
        let fragment = ex.p.stage == naga::ShaderStage::Fragment;
        // GLSL 1.10 §8.7: implicit LOD only in fragment shaders; the vertex stage reads
        // level 0 plus an explicit LOD.
        let lod = match level {
            Level::Auto if fragment => Lod::Implicit { bias: [0.0; 4] },
            Level::Bias(b) if fragment => Lod::Implicit { bias: lane(b) },
            Level::Auto | Level::Zero => Lod::Explicit([0.0; 4]),
            Level::Bias(b) | Level::Exact(b) => Lod::Explicit(lane(b)),
        };
        sample_quad(u, kind, &coords, lod, &mut res);
    }
    let o = out.reg as usize;
    for (k, r) in ex.regs[o..o + (out.size as usize).min(4)]
        .iter_mut()
        .enumerate()
    {
        *r = l4(|l| fb(res[l][k]));
    }
}

/// `textureSize`-like queries (not in GLSL 1.10; naga can emit them for 1.30-style sources).
pub(crate) fn query(
    ex: &mut Exec<'_>,
    img: usize,
    query: &naga::ImageQuery,
    level: Option<ExprPlan>,
    out: ExprPlan,
) -> Result<(), KernelError> {
    let tex = unit(ex, img).and_then(|(u, kind)| u.and_then(|u| u.texture_for(kind)).cloned());
    let o = out.reg as usize;
    match query {
        naga::ImageQuery::Size { .. } => {
            let lvl = level.map_or([0; 4], |e| ex.regs[e.reg as usize]);
            for (l, &lv) in lvl.iter().enumerate() {
                let img = tex
                    .as_ref()
                    .and_then(|t| t.faces.first())
                    .and_then(|f| f.get(lv as usize).and_then(|i| i.as_ref()));
                let dims = img.map_or([0, 0, 0], |i| [i.width, i.height, i.depth]);
                for (k, &d) in dims.iter().enumerate().take((out.size as usize).min(3)) {
                    ex.regs[o + k][l] = d;
                }
            }
        }
        naga::ImageQuery::NumLevels => {
            let n = tex
                .as_ref()
                .and_then(|t| t.faces.first())
                .map_or(0, |f| f.len() as u32);
            ex.regs[o] = [n; 4];
        }
        other => return Err(KernelError::Unsupported(format!("image query {other:?}"))),
    }
    Ok(())
}
