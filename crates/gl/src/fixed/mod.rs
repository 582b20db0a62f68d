//! The fixed-function pipeline as generated GLSL 1.10 (GL 2.1 §2.11–2.14 vertex processing,
//! §3.8.13–3.10 texture environments, colour sum and fog). When no program is in use, or the
//! program lacks a stage, the missing stage is written from the current state, compiled by the
//! same front end and cached by a state key ([`StageKey`]): everything baked into the source is
//! in the key, everything else (matrices, colours, planes) is read from the legacy block.

mod fragment;
#[cfg(test)]
mod tests;
mod vertex;

use std::collections::HashMap;
use std::sync::Arc;

use vitrail_glsl::{GlslType, InterfaceTable, SourceUnit};
use vitrail_kernel::ProgramKernels;
use vitrail_kernel::texture::BaseFormat;

use crate::draw::Resolved;
use crate::error::{GlResult, invalid_op};
use crate::lighting::{ColorMaterialMode, FogMode, TexEnvMode, TexGenMode};
use crate::program::build_kernels;
use crate::{Context, N_LIGHTS, N_TEX_COORDS, N_TEX_UNITS};

/// What the generated vertex stage depends on.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub(crate) struct VertexKey {
    pub(crate) lighting: Option<LightingKey>,
    /// Texture coordinate sets to output (`gl_TexCoord[i]`), with texgen modes for s, t, r, q.
    pub(crate) tex_coords: [Option<[Option<TexGenMode>; 4]>; N_TEX_COORDS],
    pub(crate) fog: Option<bool>,
    pub(crate) normalize: bool,
    pub(crate) rescale_normal: bool,
}

#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub(crate) struct LightingKey {
    /// Per enabled light: (positional, spot, attenuated).
    pub(crate) lights: [Option<LightKey>; N_LIGHTS],
    pub(crate) local_viewer: bool,
    pub(crate) two_side: bool,
    pub(crate) separate_specular: bool,
    /// Tracked material on (front, back).
    pub(crate) color_material: Option<(bool, bool, ColorMaterialMode)>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) struct LightKey {
    pub(crate) positional: bool,
    pub(crate) spot: bool,
}

/// Texture target of an enabled fixed-function unit.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum UnitTarget {
    D1,
    D2,
    D3,
    Cube,
}

/// What the generated fragment stage depends on.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub(crate) struct FragmentKey {
    pub(crate) units: [Option<(UnitTarget, TexEnvMode, BaseFormat)>; N_TEX_UNITS],
    pub(crate) color_sum: bool,
    pub(crate) fog: Option<FogMode>,
}

/// The generated stages of one draw (`None`: the application supplies that stage).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub(crate) struct StageKey {
    pub(crate) vertex: Option<VertexKey>,
    pub(crate) fragment: Option<FragmentKey>,
}

/// A linked program with a generated stage: kernels, interface, initial uniform arena (the
/// generated samplers already point at their units).
#[derive(Debug)]
pub(crate) struct Built {
    pub(crate) kernels: Arc<ProgramKernels>,
    pub(crate) interface: InterfaceTable,
    pub(crate) arena: Vec<u8>,
    /// Executor fallbacks taken when building it.
    pub(crate) warnings: Vec<String>,
}

#[derive(Debug, Default)]
pub(crate) struct FixedCache {
    programs: HashMap<StageKey, Arc<Built>>,
}

/// Uniform name of the generated sampler of unit `i`.
pub(crate) fn sampler_name(i: usize) -> String {
    format!("vitrailFixedTex{i}")
}

impl Context {
    fn vertex_key(&self, user_fragment: bool) -> VertexKey {
        let caps = &self.caps;
        let l = &self.lighting;
        let lighting = caps.lighting.then(|| LightingKey {
            lights: std::array::from_fn(|i| {
                caps.lights[i].then(|| LightKey {
                    positional: l.lights[i].position.w != 0.0,
                    spot: l.lights[i].spot_cutoff != 180.0,
                })
            }),
            local_viewer: l.local_viewer,
            two_side: l.two_side,
            separate_specular: l.separate_specular,
            color_material: caps.color_material.then(|| {
                let f = l.color_material_face;
                (
                    f != crate::consts::BACK,
                    f != crate::consts::FRONT,
                    l.color_material_mode,
                )
            }),
        });
        let tex_coords = std::array::from_fn(|i| {
            // A user fragment shader may read any gl_TexCoord[i]; the generated one only the
            // enabled units.
            let wanted = if user_fragment {
                true
            } else {
                i < N_TEX_UNITS && caps.texture[i].iter().any(|&e| e)
            };
            wanted
                .then(|| std::array::from_fn(|k| caps.texgen[i][k].then_some(l.texgen[i][k].mode)))
        });
        VertexKey {
            lighting,
            tex_coords,
            fog: caps.fog.then_some(l.fog_coord_src),
            normalize: caps.normalize,
            rescale_normal: caps.rescale_normal,
        }
    }

    fn fragment_key(&mut self) -> FragmentKey {
        let units = self.texture_units();
        let caps = &self.caps;
        FragmentKey {
            units: std::array::from_fn(|i| {
                let en = caps.texture[i];
                let u = &units[i];
                // GL 2.1 §3.8.15: cube beats 3D beats 2D beats 1D; a unit whose texture has no
                // image is as if disabled (an incomplete one samples (0, 0, 0, 1)).
                let (t, tex) = if en[3] {
                    (UnitTarget::Cube, u.tex_cube.as_ref())
                } else if en[2] {
                    (UnitTarget::D3, u.tex_3d.as_ref())
                } else if en[1] {
                    (UnitTarget::D2, u.tex_2d.as_ref())
                } else if en[0] {
                    (UnitTarget::D1, u.tex_1d.as_ref())
                } else {
                    return None;
                };
                tex.map(|tex| (t, self.lighting.env_mode[i], tex.format))
            }),
            // GL 2.1 §3.9: COLOR_SUM, and always with lighting in SEPARATE_SPECULAR_COLOR mode.
            color_sum: caps.color_sum || (caps.lighting && self.lighting.separate_specular),
            fog: caps.fog.then_some(self.lighting.fog_mode),
        }
    }

    /// The key of the stages to generate for a draw now.
    pub(crate) fn stage_key(&mut self, vertex_missing: bool, fragment_missing: bool) -> StageKey {
        StageKey {
            vertex: vertex_missing.then(|| self.vertex_key(!fragment_missing)),
            fragment: if fragment_missing {
                Some(self.fragment_key())
            } else {
                None
            },
        }
    }

    /// The application's units plus generated ones for a missing stage.
    pub(crate) fn complete_stages(
        &mut self,
        vs: &[SourceUnit],
        fs: &[SourceUnit],
    ) -> (Vec<SourceUnit>, Vec<SourceUnit>) {
        let key = self.stage_key(vs.is_empty(), fs.is_empty());
        generate(&key, vs, fs)
    }

    fn build(
        &self,
        key: &StageKey,
        vs: &[SourceUnit],
        fs: &[SourceUnit],
        opts: &vitrail_glsl::Options,
    ) -> Result<Built, String> {
        let (vs, fs) = generate(key, vs, fs);
        let p = vitrail_glsl::link_program(&vs, &fs, opts)
            .map_err(|d| format!("fixed-function stage failed to compile (a vitrail bug):\n{d}"))?;
        let built = build_kernels(self.executor, &p, self.renderer.threads() > 1)?;
        let mut arena = vec![0u8; p.interface.arena_size as usize];
        for u in &p.interface.uniforms {
            if let GlslType::Sampler(_) = u.ty
                && let Some(i) = (0..N_TEX_UNITS).find(|&i| u.name == sampler_name(i))
                && let Some(dst) = arena.get_mut(u.offset as usize..u.offset as usize + 4)
            {
                dst.copy_from_slice(&(i as i32).to_ne_bytes());
            }
        }
        Ok(Built {
            kernels: Arc::new(built.kernels),
            interface: p.interface,
            arena,
            warnings: built.warnings,
        })
    }

    /// The kernels and uniforms a draw issued now runs.
    pub(crate) fn resolve_program(&mut self, call: &str) -> GlResult<Resolved> {
        let current = self.programs.current;
        if current == 0 {
            let key = self.stage_key(true, true);
            let built = match self.fixed.programs.get(&key) {
                Some(b) => b.clone(),
                None => {
                    let b = Arc::new(
                        self.build(&key, &[], &[], &self.compile_options())
                            .map_err(|e| invalid_op(call, e))?,
                    );
                    self.warnings.extend(
                        b.warnings
                            .iter()
                            .map(|w| format!("fixed-function program: {w}")),
                    );
                    self.fixed.programs.insert(key, b.clone());
                    b
                }
            };
            return Ok(Resolved {
                kernels: built.kernels.clone(),
                arena: built.arena.clone(),
                user_vertex: false,
            });
        }
        let Some(p) = self.programs.program(current) else {
            return Err(invalid_op(call, "the current program was deleted"));
        };
        let Some(l) = p.linked.as_ref() else {
            return Err(invalid_op(call, "the current program has no executable"));
        };
        if let Some(k) = &l.kernels {
            return Ok(Resolved {
                kernels: Arc::new(k.clone()),
                arena: l.arena.clone(),
                user_vertex: true,
            });
        }
        let user_vertex = !l.vertex_units.is_empty();
        let key = self.stage_key(l.vertex_units.is_empty(), l.fragment_units.is_empty());
        let l = self
            .programs
            .program(current)
            .and_then(|p| p.linked.as_ref())
            .ok_or_else(|| invalid_op(call, "no executable"))?;
        let built = match l.completions.get(&key) {
            Some(b) => b.clone(),
            None => {
                let b = Arc::new(
                    self.build(&key, &l.vertex_units, &l.fragment_units, &l.options)
                        .map_err(|e| invalid_op(call, e))?,
                );
                self.warnings
                    .extend(b.warnings.iter().map(|w| format!("program {current}: {w}")));
                if let Some(l) = self
                    .programs
                    .program_mut(current)
                    .and_then(|p| p.linked.as_mut())
                {
                    l.completions.insert(key, b.clone());
                }
                b
            }
        };
        let l = self
            .programs
            .program(current)
            .and_then(|p| p.linked.as_ref())
            .ok_or_else(|| invalid_op(call, "no executable"))?;
        // The application's uniform values, moved by name into this link's layout.
        let mut arena = built.arena.clone();
        for u in &l.interface.uniforms {
            let Some(dst) = built
                .interface
                .uniforms
                .iter()
                .find(|d| d.name == u.name && d.ty == u.ty)
            else {
                continue;
            };
            let n = u.array_len.unwrap_or(1).min(dst.array_len.unwrap_or(1));
            // std140: a matrix is one vec4 per column, anything else fits one 16-byte slot.
            let size = match u.ty {
                GlslType::Mat { columns, .. } => columns as usize * 16,
                _ => 16,
            };
            for e in 0..n {
                let (s, d) = (
                    (u.offset + e * u.stride) as usize,
                    (dst.offset + e * dst.stride) as usize,
                );
                let len = size
                    .min(l.arena.len().saturating_sub(s))
                    .min(arena.len().saturating_sub(d));
                if let (Some(dst), Some(src)) = (arena.get_mut(d..d + len), l.arena.get(s..s + len))
                {
                    dst.copy_from_slice(src);
                }
            }
        }
        Ok(Resolved {
            kernels: built.kernels.clone(),
            arena,
            user_vertex,
        })
    }
}

fn generate(
    key: &StageKey,
    vs: &[SourceUnit],
    fs: &[SourceUnit],
) -> (Vec<SourceUnit>, Vec<SourceUnit>) {
    let mut vs = vs.to_vec();
    let mut fs = fs.to_vec();
    if let Some(k) = &key.vertex {
        vs = vec![SourceUnit {
            name: "fixed-function vertex stage".into(),
            text: vertex::source(k),
        }];
    }
    if let Some(k) = &key.fragment {
        fs = vec![SourceUnit {
            name: "fixed-function fragment stage".into(),
            text: fragment::source(k),
        }];
    }
    (vs, fs)
}
