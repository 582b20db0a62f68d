//! Texture objects (GL 2.1 §3.8): names, bindings per unit, image specification with unpack
//! alignment, sub-images, copies from the framebuffer, parameters and mipmap generation. At draw
//! time each unit becomes a [`TextureUnit`] of shared immutable [`Texture`]s.

mod image;

use std::collections::HashMap;
use std::sync::Arc;

use vitrail_kernel::texture::{
    BaseFormat, CompareFunc, DepthMode, Image, MagFilter, MinFilter, SamplerParams, TextureTarget,
    Wrap, build_mipmaps,
};
use vitrail_kernel::{Texture, TextureUnit};

use crate::consts as c;
use crate::error::{GlResult, invalid_enum, invalid_op, invalid_value};
use crate::{Context, N_TEX_IMAGE_UNITS};

/// `MAX_TEXTURE_SIZE` (also the 3D and cube map limits), in texels.
pub const TEXTURE_SIZE_LIMIT: i32 = 4096;
/// Mipmap levels 0..=12 (log2 of the size limit).
const MAX_LEVELS: i32 = 13;

#[derive(Clone, Debug)]
pub(crate) struct TexObject {
    pub(super) target: TextureTarget,
    pub(super) format: BaseFormat,
    /// Texels are kept as the 8-bit unsigned normalised values an 8-bit internal format
    /// stores (`c / 255`), as real GL implementations do; see `image::stores_unorm8`.
    pub(super) unorm8: bool,
    pub(super) faces: Vec<Vec<Option<Image>>>,
    pub(super) params: SamplerParams,
    pub(super) generate_mipmap: bool,
    pub(super) cache: Option<Arc<Texture>>,
}

impl TexObject {
    fn new(target: TextureTarget) -> Self {
        let nfaces = if target == TextureTarget::Cube { 6 } else { 1 };
        TexObject {
            target,
            format: BaseFormat::Rgba,
            unorm8: true,
            faces: vec![Vec::new(); nfaces],
            params: SamplerParams::default(),
            generate_mipmap: false,
            cache: None,
        }
    }

    fn shared(&mut self) -> Arc<Texture> {
        if let Some(t) = &self.cache {
            return t.clone();
        }
        let t = Arc::new(Texture {
            target: self.target,
            format: self.format,
            faces: self.faces.clone(),
            params: self.params,
        });
        self.cache = Some(t.clone());
        t
    }

    pub(super) fn regenerate_mipmaps(&mut self) {
        let base = self.params.base_level as usize;
        for face in &mut self.faces {
            let Some(Some(img)) = face.get(base) else {
                continue;
            };
            let mut levels = build_mipmaps(img);
            if self.unorm8 {
                for l in &mut levels {
                    image::quantise_unorm8(&mut l.texels);
                }
            }
            face.truncate(base + 1);
            face.extend(levels.into_iter().map(Some));
        }
        self.cache = None;
    }
}

#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct UnitBindings {
    pub(crate) names: [u32; 4],
}

#[derive(Debug)]
pub(crate) struct TextureState {
    objects: HashMap<u32, TexObject>,
    next_name: u32,
    /// Texture object 0 of each target.
    defaults: [TexObject; 4],
    pub(crate) active_unit: usize,
    pub(crate) units: [UnitBindings; N_TEX_IMAGE_UNITS],
    pub(crate) unpack_alignment: usize,
    pub(crate) pack_alignment: usize,
}

impl Default for TextureState {
    fn default() -> Self {
        TextureState {
            objects: HashMap::new(),
            next_name: 0,
            defaults: [
                TextureTarget::D1,
                TextureTarget::D2,
                TextureTarget::D3,
                TextureTarget::Cube,
            ]
            .map(TexObject::new),
            active_unit: 0,
            units: [UnitBindings::default(); N_TEX_IMAGE_UNITS],
            unpack_alignment: 4,
            pack_alignment: 4,
        }
    }
}

fn target_index(t: TextureTarget) -> usize {
    match t {
        TextureTarget::D1 => 0,
        TextureTarget::D2 => 1,
        TextureTarget::D3 => 2,
        TextureTarget::Cube => 3,
    }
}

pub(crate) fn bind_target(call: &str, target: u32) -> GlResult<TextureTarget> {
    Ok(match target {
        c::TEXTURE_1D => TextureTarget::D1,
        c::TEXTURE_2D => TextureTarget::D2,
        c::TEXTURE_3D => TextureTarget::D3,
        c::TEXTURE_CUBE_MAP => TextureTarget::Cube,
        _ => return Err(invalid_enum(call, "target", target)),
    })
}

impl Context {
    pub(super) fn object_mut(&mut self, target: TextureTarget) -> &mut TexObject {
        let t = &mut self.textures;
        let name = t.units[t.active_unit].names[target_index(target)];
        if name == 0 {
            return &mut t.defaults[target_index(target)];
        }
        t.objects
            .entry(name)
            .or_insert_with(|| TexObject::new(target))
    }

    /// `glGenTextures`.
    pub fn gen_textures(&mut self, n: i32) -> Vec<u32> {
        if let Err(e) = self.not_in_begin("glGenTextures") {
            self.err.record(e);
            return Vec::new();
        }
        if n < 0 {
            self.err
                .record(invalid_value("glGenTextures", format!("n = {n}")));
            return Vec::new();
        }
        let t = &mut self.textures;
        (0..n)
            .map(|_| {
                t.next_name += 1;
                while t.objects.contains_key(&t.next_name) {
                    t.next_name += 1;
                }
                // Reserved; the object gets its target at the first bind.
                t.objects
                    .insert(t.next_name, TexObject::new(TextureTarget::D2));
                if let Some(o) = t.objects.get_mut(&t.next_name) {
                    o.faces.clear();
                }
                t.next_name
            })
            .collect()
    }

    /// One name, as `glGenTextures(1, &t)`.
    pub fn gen_texture(&mut self) -> u32 {
        self.gen_textures(1).first().copied().unwrap_or(0)
    }

    /// `glIsTexture`.
    pub fn is_texture(&self, name: u32) -> bool {
        name != 0 && self.textures.objects.contains_key(&name)
    }

    /// `glBindTexture` on the active unit. A name first bound to another target is
    /// INVALID_OPERATION (GL 2.1 §3.8.12).
    pub fn bind_texture(&mut self, target: u32, texture: u32) {
        let call = "glBindTexture";
        let r = (|| {
            self.not_in_begin(call)?;
            let tt = bind_target(call, target)?;
            if texture != 0 {
                let o = self.textures.objects.entry(texture).or_insert_with(|| {
                    let mut o = TexObject::new(tt);
                    o.faces.clear();
                    o
                });
                if o.faces.is_empty() {
                    // First bind of a generated name: it takes this target.
                    *o = TexObject::new(tt);
                } else if o.target != tt {
                    return Err(invalid_op(
                        call,
                        format!("texture {texture} was created with another target"),
                    ));
                }
            }
            let unit = self.textures.active_unit;
            self.textures.units[unit].names[target_index(tt)] = texture;
            Ok(())
        })();
        self.check(r);
    }

    /// `glDeleteTextures`: bindings of deleted names revert to texture 0.
    pub fn delete_textures(&mut self, textures: &[u32]) {
        if let Err(e) = self.not_in_begin("glDeleteTextures") {
            return self.err.record(e);
        }
        for &t in textures {
            if t == 0 || self.textures.objects.remove(&t).is_none() {
                continue;
            }
            for u in &mut self.textures.units {
                for n in &mut u.names {
                    if *n == t {
                        *n = 0;
                    }
                }
            }
        }
    }

    /// `glActiveTexture`: `TEXTURE0` … `TEXTURE15`.
    pub fn active_texture(&mut self, texture: u32) {
        if let Err(e) = self.not_in_begin("glActiveTexture") {
            return self.err.record(e);
        }
        match texture
            .checked_sub(c::TEXTURE0)
            .map(|u| u as usize)
            .filter(|&u| u < N_TEX_IMAGE_UNITS)
        {
            Some(u) => self.textures.active_unit = u,
            None => self
                .err
                .record(invalid_enum("glActiveTexture", "texture", texture)),
        }
    }

    /// `glPixelStorei`: `UNPACK_ALIGNMENT` and `PACK_ALIGNMENT` (1, 2, 4, 8).
    pub fn pixel_store_i(&mut self, pname: u32, param: i32) {
        if let Err(e) = self.not_in_begin("glPixelStoreI") {
            return self.err.record(e);
        }
        let call = "glPixelStorei";
        if !matches!(param, 1 | 2 | 4 | 8)
            && matches!(pname, c::UNPACK_ALIGNMENT | c::PACK_ALIGNMENT)
        {
            return self
                .err
                .record(invalid_value(call, format!("alignment {param}")));
        }
        match pname {
            c::UNPACK_ALIGNMENT => self.textures.unpack_alignment = param as usize,
            c::PACK_ALIGNMENT => self.textures.pack_alignment = param as usize,
            _ => self.err.record(invalid_enum(call, "pname", pname)),
        }
    }

    /// `glTexParameteri`.
    pub fn tex_parameter_i(&mut self, target: u32, pname: u32, param: i32) {
        let r = self.tex_parameter(
            "glTexParameteri",
            target,
            pname,
            &[param as f32],
            Some(param as u32),
        );
        self.check(r);
    }

    /// `glTexParameterf`.
    pub fn tex_parameter_f(&mut self, target: u32, pname: u32, param: f32) {
        let r = self.tex_parameter(
            "glTexParameterf",
            target,
            pname,
            &[param],
            Some(param as u32),
        );
        self.check(r);
    }

    /// `glTexParameterfv` (also `TEXTURE_BORDER_COLOR`).
    pub fn tex_parameter_fv(&mut self, target: u32, pname: u32, params: &[f32]) {
        let e = params.first().map(|&v| v as u32);
        let r = self.tex_parameter("glTexParameterfv", target, pname, params, e);
        self.check(r);
    }

    fn tex_parameter(
        &mut self,
        call: &str,
        target: u32,
        pname: u32,
        p: &[f32],
        e: Option<u32>,
    ) -> GlResult {
        self.not_in_begin(call)?;
        let tt = bind_target(call, target)?;
        let first = *p.first().ok_or_else(|| invalid_value(call, "no value"))?;
        let e = e.unwrap_or(0);
        let wrap = |e: u32| -> GlResult<Wrap> {
            Ok(match e {
                c::REPEAT => Wrap::Repeat,
                c::CLAMP => Wrap::Clamp,
                c::CLAMP_TO_EDGE => Wrap::ClampToEdge,
                c::CLAMP_TO_BORDER => Wrap::ClampToBorder,
                c::MIRRORED_REPEAT => Wrap::MirroredRepeat,
                _ => return Err(invalid_enum(call, "wrap mode", e)),
            })
        };
        let o = self.object_mut(tt);
        let prm = &mut o.params;
        match pname {
            c::TEXTURE_MIN_FILTER => {
                prm.min_filter = match e {
                    c::NEAREST => MinFilter::Nearest,
                    c::LINEAR => MinFilter::Linear,
                    c::NEAREST_MIPMAP_NEAREST => MinFilter::NearestMipmapNearest,
                    c::LINEAR_MIPMAP_NEAREST => MinFilter::LinearMipmapNearest,
                    c::NEAREST_MIPMAP_LINEAR => MinFilter::NearestMipmapLinear,
                    c::LINEAR_MIPMAP_LINEAR => MinFilter::LinearMipmapLinear,
                    _ => return Err(invalid_enum(call, "min filter", e)),
                }
            }
            c::TEXTURE_MAG_FILTER => {
                prm.mag_filter = match e {
                    c::NEAREST => MagFilter::Nearest,
                    c::LINEAR => MagFilter::Linear,
                    _ => return Err(invalid_enum(call, "mag filter", e)),
                }
            }
            c::TEXTURE_WRAP_S => prm.wrap_s = wrap(e)?,
            c::TEXTURE_WRAP_T => prm.wrap_t = wrap(e)?,
            c::TEXTURE_WRAP_R => prm.wrap_r = wrap(e)?,
            c::TEXTURE_BORDER_COLOR => {
                if p.len() < 4 {
                    return Err(invalid_value(call, "border colour needs 4 values"));
                }
                prm.border_color = [p[0], p[1], p[2], p[3]]
                    .map(|v| if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) });
            }
            c::TEXTURE_MIN_LOD => prm.min_lod = first,
            c::TEXTURE_MAX_LOD => prm.max_lod = first,
            c::TEXTURE_BASE_LEVEL | c::TEXTURE_MAX_LEVEL => {
                if first < 0.0 || first.is_nan() {
                    return Err(invalid_value(call, format!("level {first}")));
                }
                if pname == c::TEXTURE_BASE_LEVEL {
                    prm.base_level = first as u32;
                } else {
                    prm.max_level = first as u32;
                }
            }
            c::TEXTURE_LOD_BIAS => prm.lod_bias = first,
            c::TEXTURE_COMPARE_MODE => {
                prm.compare = match e {
                    c::NONE => false,
                    c::COMPARE_R_TO_TEXTURE => true,
                    _ => return Err(invalid_enum(call, "compare mode", e)),
                }
            }
            c::TEXTURE_COMPARE_FUNC => {
                prm.compare_func = match e {
                    c::NEVER => CompareFunc::Never,
                    c::LESS => CompareFunc::Less,
                    c::EQUAL => CompareFunc::Equal,
                    c::LEQUAL => CompareFunc::Lequal,
                    c::GREATER => CompareFunc::Greater,
                    c::NOTEQUAL => CompareFunc::Notequal,
                    c::GEQUAL => CompareFunc::Gequal,
                    c::ALWAYS => CompareFunc::Always,
                    _ => return Err(invalid_enum(call, "compare func", e)),
                }
            }
            c::DEPTH_TEXTURE_MODE => {
                prm.depth_mode = match e {
                    c::LUMINANCE => DepthMode::Luminance,
                    c::INTENSITY => DepthMode::Intensity,
                    c::ALPHA => DepthMode::Alpha,
                    _ => return Err(invalid_enum(call, "depth texture mode", e)),
                }
            }
            c::GENERATE_MIPMAP => {
                o.generate_mipmap = first != 0.0;
                if o.generate_mipmap {
                    o.regenerate_mipmaps();
                }
            }
            _ => return Err(invalid_enum(call, "pname", pname)),
        }
        o.cache = None;
        Ok(())
    }

    /// `glGenerateMipmap` (GL 3.0 / ARB_framebuffer_object): rebuilds the levels above the
    /// base level from it. INVALID_OPERATION if the base level was never specified.
    pub fn generate_mipmap(&mut self, target: u32) {
        let call = "glGenerateMipmap";
        let r = bind_target(call, target).and_then(|tt| {
            let o = self.object_mut(tt);
            let base = o.params.base_level as usize;
            if o.faces
                .iter()
                .any(|f| !matches!(f.get(base), Some(Some(_))))
            {
                return Err(invalid_op(call, "the base level is not specified"));
            }
            o.regenerate_mipmaps();
            Ok(())
        });
        self.check(r);
    }

    /// Dimensions of a level (`glGetTexLevelParameteriv` WIDTH/HEIGHT/DEPTH), for tests.
    pub fn get_tex_level_size(&mut self, target: u32, level: i32) -> Option<(u32, u32, u32)> {
        let call = "glGetTexLevelParameteriv";
        let dims = match target {
            c::TEXTURE_1D => 1,
            c::TEXTURE_3D => 3,
            _ => 2,
        };
        match Self::image_target(call, target, dims) {
            Ok((tt, face)) => {
                let o = self.object_mut(tt);
                let img = o.faces.get(face)?.get(level.max(0) as usize)?.as_ref()?;
                Some((img.width, img.height, img.depth))
            }
            Err(e) => {
                self.err.record(e);
                None
            }
        }
    }

    /// The texture units as shaders see them (every image unit).
    pub(crate) fn texture_units(&mut self) -> Vec<TextureUnit> {
        let mut out = Vec::with_capacity(N_TEX_IMAGE_UNITS);
        for u in 0..N_TEX_IMAGE_UNITS {
            let names = self.textures.units[u].names;
            let mut get = |i: usize| -> Option<Arc<Texture>> {
                let t = &mut self.textures;
                let o = if names[i] == 0 {
                    Some(&mut t.defaults[i])
                } else {
                    t.objects.get_mut(&names[i])
                }?;
                if o.faces.iter().all(|f| f.iter().all(Option::is_none)) {
                    return None;
                }
                Some(o.shared())
            };
            let unit = TextureUnit {
                tex_1d: get(0),
                tex_2d: get(1),
                tex_3d: get(2),
                tex_cube: get(3),
                lod_bias: self.lighting.unit_lod_bias.get(u).copied().unwrap_or(0.0),
                ..TextureUnit::default()
            };
            out.push(unit);
        }
        out
    }
}
