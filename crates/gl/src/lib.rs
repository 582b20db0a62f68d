//! vitrail-gl: the OpenGL 2.1 state machine and the embedding API, [`Context`].
//!
//! It sits at the top of the data path: applications (the course examples, `vitrail-scene`,
//! the CLI) call GL entry points under their GL names in snake_case; at each draw the context
//! snapshots its state into the kernel contract — the legacy state block ([`legacy`]), the
//! uniform arena, texture units, attribute values fetched per vertex (`arrays`) — and hands a
//! `DrawCall` to `vitrail-raster`. Programs are compiled by `vitrail-glsl` and executed by
//! `vitrail-interp` (the [`Executor`] seam); missing stages are generated GLSL 1.10 from the
//! fixed-function state (`fixed`) and go through the same compiler.
//!
//! Errors follow GL 2.1 §2.5: a failing call records an error (see [`Context::get_error`]) and
//! has no other effect; no input panics.
//!
//! Not implemented (calls are refused with an error or accepted as no-ops, never misdrawn
//! silently): texture borders (`border` ≠ 0 is INVALID_VALUE), `TEXTURE_ENV_MODE` `COMBINE`,
//! stencil and accumulation buffers (their clear bits are ignored), antialiasing/dithering/
//! multisampling enables (no-ops), `read_pixels` formats other than RGBA, depth copies in
//! `copy_tex_image_2d`. Client-memory arrays are copied at the pointer call, not read at draw
//! time (a Rust slice cannot outlive the call).

mod arrays;
mod buffers;
pub mod consts;
#[doc(hidden)]
pub mod course;
mod data;
mod draw;
mod error;
mod fixed;
mod fragment;
pub mod legacy;
mod lighting;
mod matrix;
mod program;
mod texture;
mod uniform;

pub use consts::*;
pub use data::{ArraySource, GlData};
pub use error::GlError;
pub use matrix::MAX_STACK_DEPTH;
pub use texture::TEXTURE_SIZE_LIMIT;
pub use vitrail_raster::Framebuffer;

use error::{ErrorState, GlResult, invalid_enum, invalid_op};
use std::collections::HashMap;
use vitrail_kernel::state::{
    MAX_CLIP_PLANES as N_CLIP_PLANES, MAX_LIGHTS as N_LIGHTS, MAX_TEXTURE_COORDS as N_TEX_COORDS,
    MAX_TEXTURE_IMAGE_UNITS as N_TEX_IMAGE_UNITS, MAX_TEXTURE_UNITS as N_TEX_UNITS,
};

/// Fixed attribute locations of the front end (notes §2.3).
pub(crate) const LOC_VERTEX: usize = 0;
pub(crate) const LOC_NORMAL: usize = 2;
pub(crate) const LOC_COLOR: usize = 3;
pub(crate) const LOC_SECONDARY_COLOR: usize = 4;
pub(crate) const LOC_FOG_COORD: usize = 5;
pub(crate) const LOC_TEX_COORD0: usize = 8;
/// Generic attribute indices (`N_VERTEX_ATTRIBS`): 0..15 alias the built-in attributes (the
/// front end gives user attributes the lowest of them no used built-in occupies, as Mesa does);
/// 16..31 are accepted for `bind_attrib_location`.
pub const N_VERTEX_ATTRIBS: usize = 32;

/// Which executor runs compiled programs (both implement the same kernel traits).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Executor {
    /// `vitrail-interp`: the reference interpreter of naga IR (the oracle).
    Interp,
    /// `vitrail-jit`: Cranelift kernels, the default. A stage the JIT cannot compile falls back
    /// to the interpreter, with a warning in the program's info log and in [`Context::warnings`].
    #[default]
    Jit,
}

/// `enable`/`disable` flags that are not per unit (GL 2.1 table 6.x).
#[derive(Clone, Debug, Default)]
pub(crate) struct Caps {
    pub(crate) depth_test: bool,
    pub(crate) blend: bool,
    pub(crate) cull_face: bool,
    pub(crate) scissor_test: bool,
    pub(crate) alpha_test: bool,
    pub(crate) lighting: bool,
    pub(crate) lights: [bool; N_LIGHTS],
    pub(crate) color_material: bool,
    pub(crate) normalize: bool,
    pub(crate) rescale_normal: bool,
    pub(crate) fog: bool,
    /// `COLOR_SUM` (GL 2.1 §3.9).
    pub(crate) color_sum: bool,
    pub(crate) clip_planes: [bool; N_CLIP_PLANES],
    pub(crate) polygon_offset_fill: bool,
    pub(crate) program_point_size: bool,
    pub(crate) program_two_side: bool,
    /// Accepted, no effect (no antialiasing, dithering or multisampling is implemented).
    pub(crate) no_op: HashMap<u32, bool>,
    /// `[unit][1D, 2D, 3D, cube]`, for fixed-function texturing.
    pub(crate) texture: [[bool; 4]; N_TEX_UNITS],
    /// `[unit][s, t, r, q]` texture coordinate generation.
    pub(crate) texgen: [[bool; 4]; N_TEX_COORDS],
}

/// An OpenGL 2.1 context with its own framebuffer (RGBA8 + depth, row 0 at the bottom).
pub struct Context {
    pub(crate) err: ErrorState,
    pub(crate) caps: Caps,
    pub(crate) matrices: matrix::MatrixState,
    pub(crate) lighting: lighting::LightingState,
    pub(crate) arrays: arrays::ArrayState,
    pub(crate) buffers: buffers::BufferTable,
    pub(crate) textures: texture::TextureState,
    pub(crate) frag: fragment::FragState,
    pub(crate) programs: program::ProgramTable,
    pub(crate) imm: Option<arrays::Immediate>,
    pub(crate) fixed: fixed::FixedCache,
    pub(crate) fb: Framebuffer,
    pub(crate) renderer: vitrail_raster::Renderer,
    pub(crate) executor: Executor,
    pub(crate) stats: vitrail_raster::DrawStats,
    /// Warnings that are not GL errors (executor fallbacks, kernel errors), newest last.
    pub(crate) warnings: Vec<String>,
}

impl std::fmt::Debug for Context {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Context")
            .field("width", &self.fb.width)
            .field("height", &self.fb.height)
            .finish()
    }
}

impl Context {
    /// A context drawing into a new `width` × `height` framebuffer (each clamped to 8192), cleared to (0, 0, 0, 0) and
    /// depth 1, viewport and scissor covering it, with every GL 2.1 initial state.
    pub fn new(width: u32, height: u32) -> Context {
        let (width, height) = (width.min(8192), height.min(8192));
        Context {
            err: ErrorState::default(),
            caps: Caps::default(),
            matrices: Default::default(),
            lighting: Default::default(),
            arrays: Default::default(),
            buffers: Default::default(),
            textures: Default::default(),
            frag: fragment::FragState::new(width, height),
            programs: Default::default(),
            imm: None,
            fixed: Default::default(),
            fb: Framebuffer::new(width, height),
            renderer: vitrail_raster::Renderer::new(1),
            executor: Executor::default(),
            stats: Default::default(),
            warnings: Vec::new(),
        }
    }

    /// Worker threads of the rasterizer (0 = the machine's parallelism). Output does not depend
    /// on it.
    pub fn set_threads(&mut self, threads: usize) {
        let tile = self.renderer.tile_size();
        self.renderer = vitrail_raster::Renderer::new(threads).with_tile_size(tile);
    }

    /// Tile edge of the rasterizer in pixels. Output does not depend on it.
    pub fn set_tile_size(&mut self, px: u32) {
        self.renderer = self.renderer.clone().with_tile_size(px);
    }

    /// Chooses the executor for programs linked from now on.
    pub fn set_executor(&mut self, executor: Executor) {
        self.executor = executor;
    }

    /// The framebuffer (for writing PNGs: `to_rgba_top_down`).
    pub fn framebuffer(&self) -> &Framebuffer {
        &self.fb
    }

    /// Counters accumulated over every draw since the context was created.
    pub fn draw_stats(&self) -> vitrail_raster::DrawStats {
        self.stats
    }

    /// Non-error warnings (e.g. a draw a kernel aborted), oldest first.
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// `glGetError`: the first error recorded since the last call, then `NO_ERROR`.
    pub fn get_error(&mut self) -> u32 {
        self.err.take()
    }

    /// The message of the most recent failing call (which call, which argument) — not a GL
    /// entry point, a debugging aid.
    pub fn last_error_message(&self) -> Option<&str> {
        self.err.last_message()
    }

    pub(crate) fn check(&mut self, r: GlResult) {
        if let Err(e) = r {
            self.err.record(e);
        }
    }

    pub(crate) fn check_value<T>(&mut self, r: GlResult<T>) -> Option<T> {
        match r {
            Ok(v) => Some(v),
            Err(e) => {
                self.err.record(e);
                None
            }
        }
    }

    /// GL 2.1 §2.6.3: only vertex-attribute calls are allowed between `begin` and `end`.
    pub(crate) fn not_in_begin(&self, call: &str) -> GlResult {
        if self.imm.is_some() {
            Err(invalid_op(call, "not allowed between glBegin and glEnd"))
        } else {
            Ok(())
        }
    }

    fn cap_flag(&mut self, call: &str, cap: u32) -> GlResult<&mut bool> {
        let unit = self.textures.active_unit;
        let caps = &mut self.caps;
        Ok(match cap {
            c::DEPTH_TEST => &mut caps.depth_test,
            c::BLEND => &mut caps.blend,
            c::CULL_FACE => &mut caps.cull_face,
            c::SCISSOR_TEST => &mut caps.scissor_test,
            c::ALPHA_TEST => &mut caps.alpha_test,
            c::LIGHTING => &mut caps.lighting,
            c::LIGHT0..=c::LIGHT7 => &mut caps.lights[(cap - c::LIGHT0) as usize],
            c::COLOR_MATERIAL => &mut caps.color_material,
            c::NORMALIZE => &mut caps.normalize,
            c::RESCALE_NORMAL => &mut caps.rescale_normal,
            c::FOG => &mut caps.fog,
            c::COLOR_SUM => &mut caps.color_sum,
            c::CLIP_PLANE0..=c::CLIP_PLANE5 => {
                &mut caps.clip_planes[(cap - c::CLIP_PLANE0) as usize]
            }
            c::POLYGON_OFFSET_FILL => &mut caps.polygon_offset_fill,
            c::VERTEX_PROGRAM_POINT_SIZE => &mut caps.program_point_size,
            c::VERTEX_PROGRAM_TWO_SIDE => &mut caps.program_two_side,
            c::TEXTURE_1D | c::TEXTURE_2D | c::TEXTURE_3D | c::TEXTURE_CUBE_MAP => {
                if unit >= N_TEX_UNITS {
                    return Err(invalid_op(
                        call,
                        format!("unit {unit} has no fixed-function texturing"),
                    ));
                }
                let i = match cap {
                    c::TEXTURE_1D => 0,
                    c::TEXTURE_2D => 1,
                    c::TEXTURE_3D => 2,
                    _ => 3,
                };
                &mut caps.texture[unit][i]
            }
            c::TEXTURE_GEN_S..=c::TEXTURE_GEN_Q => {
                if unit >= N_TEX_COORDS {
                    return Err(invalid_op(
                        call,
                        format!("unit {unit} has no texture coordinates"),
                    ));
                }
                &mut caps.texgen[unit][(cap - c::TEXTURE_GEN_S) as usize]
            }
            // Accepted with no effect: antialiasing, dithering, multisampling, point sprites,
            // offsets for point/line polygon modes, the stencil test (no stencil buffer).
            c::POINT_SMOOTH
            | c::LINE_SMOOTH
            | c::POLYGON_SMOOTH
            | c::DITHER
            | c::MULTISAMPLE
            | c::POINT_SPRITE
            | c::POLYGON_OFFSET_LINE
            | c::POLYGON_OFFSET_POINT
            | c::STENCIL_TEST => caps.no_op.entry(cap).or_insert(cap == c::DITHER),
            _ => return Err(invalid_enum(call, "capability", cap)),
        })
    }

    /// `glEnable`. POINT_SMOOTH, LINE_SMOOTH, POLYGON_SMOOTH, DITHER, MULTISAMPLE,
    /// POINT_SPRITE, POLYGON_OFFSET_LINE/POINT and STENCIL_TEST are accepted and have no effect.
    pub fn enable(&mut self, cap: u32) {
        let r = self
            .not_in_begin("glEnable")
            .and_then(|_| self.cap_flag("glEnable", cap).map(|f| *f = true));
        self.check(r);
    }

    /// `glDisable`.
    pub fn disable(&mut self, cap: u32) {
        let r = self
            .not_in_begin("glDisable")
            .and_then(|_| self.cap_flag("glDisable", cap).map(|f| *f = false));
        self.check(r);
    }

    /// `glIsEnabled`. Client arrays (`VERTEX_ARRAY` …) are answered too.
    pub fn is_enabled(&mut self, cap: u32) -> bool {
        let unit = self.arrays.client_active;
        let a = &self.arrays;
        let client = match cap {
            c::VERTEX_ARRAY => Some(a.vertex.enabled),
            c::NORMAL_ARRAY => Some(a.normal.enabled),
            c::COLOR_ARRAY => Some(a.color.enabled),
            c::SECONDARY_COLOR_ARRAY => Some(a.secondary.enabled),
            c::FOG_COORD_ARRAY => Some(a.fog.enabled),
            c::TEXTURE_COORD_ARRAY => Some(a.tex_coord[unit].enabled),
            _ => None,
        };
        if let Some(v) = client {
            return v;
        }
        match self.cap_flag("glIsEnabled", cap) {
            Ok(f) => *f,
            Err(e) => {
                self.err.record(e);
                false
            }
        }
    }

    /// `glGetIntegerv` for the integer state the examples and tests need: bindings, limits,
    /// viewport, scissor, matrix mode, stack depths, active units, current program.
    pub fn get_integer_v(&mut self, pname: u32) -> Vec<i32> {
        let f = &self.frag;
        let rect = |r: vitrail_raster::Rect| vec![r.x, r.y, r.w as i32, r.h as i32];
        let unit = self.textures.active_unit;
        match pname {
            c::VIEWPORT => rect(f.viewport),
            c::SCISSOR_BOX => rect(f.scissor),
            c::ARRAY_BUFFER_BINDING => vec![self.buffers.array_binding as i32],
            c::ELEMENT_ARRAY_BUFFER_BINDING => vec![self.buffers.element_binding as i32],
            c::CURRENT_PROGRAM => vec![self.programs.current as i32],
            c::ACTIVE_TEXTURE => vec![(c::TEXTURE0 + unit as u32) as i32],
            c::CLIENT_ACTIVE_TEXTURE => {
                vec![(c::TEXTURE0 + self.arrays.client_active as u32) as i32]
            }
            c::TEXTURE_BINDING_1D => vec![self.textures.units[unit].names[0] as i32],
            c::TEXTURE_BINDING_2D => vec![self.textures.units[unit].names[1] as i32],
            c::TEXTURE_BINDING_3D => vec![self.textures.units[unit].names[2] as i32],
            c::TEXTURE_BINDING_CUBE_MAP => vec![self.textures.units[unit].names[3] as i32],
            c::MATRIX_MODE => vec![match self.matrices.mode {
                matrix::MatrixMode::ModelView => c::MODELVIEW,
                matrix::MatrixMode::Projection => c::PROJECTION,
                matrix::MatrixMode::Texture => c::TEXTURE,
            } as i32],
            c::MODELVIEW_STACK_DEPTH | c::PROJECTION_STACK_DEPTH | c::TEXTURE_STACK_DEPTH => {
                vec![self.get_stack_depth(pname).unwrap_or(0) as i32]
            }
            c::MAX_MODELVIEW_STACK_DEPTH
            | c::MAX_PROJECTION_STACK_DEPTH
            | c::MAX_TEXTURE_STACK_DEPTH => {
                vec![MAX_STACK_DEPTH as i32]
            }
            c::MAX_LIGHTS => vec![N_LIGHTS as i32],
            c::MAX_CLIP_PLANES => vec![N_CLIP_PLANES as i32],
            c::MAX_TEXTURE_UNITS => vec![N_TEX_UNITS as i32],
            c::MAX_TEXTURE_COORDS => vec![N_TEX_COORDS as i32],
            c::MAX_TEXTURE_IMAGE_UNITS
            | c::MAX_COMBINED_TEXTURE_IMAGE_UNITS
            | c::MAX_VERTEX_TEXTURE_IMAGE_UNITS => {
                vec![N_TEX_IMAGE_UNITS as i32]
            }
            c::MAX_TEXTURE_SIZE | c::MAX_3D_TEXTURE_SIZE | c::MAX_CUBE_MAP_TEXTURE_SIZE => {
                vec![TEXTURE_SIZE_LIMIT]
            }
            c::MAX_VERTEX_ATTRIBS => vec![N_VERTEX_ATTRIBS as i32],
            c::UNPACK_ALIGNMENT => vec![self.textures.unpack_alignment as i32],
            c::PACK_ALIGNMENT => vec![self.textures.pack_alignment as i32],
            _ => {
                self.err
                    .record(invalid_enum("glGetIntegerv", "pname", pname));
                Vec::new()
            }
        }
    }

    /// `glGetString`.
    pub fn get_string(&mut self, name: u32) -> Option<&'static str> {
        match name {
            c::VENDOR => Some("vitrail"),
            c::RENDERER => Some("vitrail software rasterizer"),
            c::VERSION => Some("2.1 vitrail"),
            c::SHADING_LANGUAGE_VERSION => Some("1.10"),
            c::EXTENSIONS => Some(""),
            _ => {
                self.err.record(invalid_enum("glGetString", "name", name));
                None
            }
        }
    }
}

use consts as c;
