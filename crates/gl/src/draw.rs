//! Draw calls (GL 2.1 §2.8): `draw_arrays`, `draw_elements`, `draw_range_elements` and the
//! immediate-mode flush. Each draw resolves the program (user kernels, or a fixed-function
//! completion), fetches every vertex-shader input slot per vertex, snapshots the legacy block,
//! uniforms, texture units and raster state, and runs `vitrail-raster`.

use std::sync::Arc;

use vitrail_kernel::{DEFAULT_LOOP_BUDGET, IoKind, KernelEnv, ProgramKernels};
use vitrail_raster::{DrawCall, PrimitiveMode, RasterState};

use crate::arrays::{AttribFetch, Bytes, Immediate};
use crate::consts as c;
use crate::data::{ArraySource, ScalarType};
use crate::error::{GlResult, invalid_enum, invalid_op, invalid_value};
use crate::{Context, LOC_VERTEX, N_VERTEX_ATTRIBS};

/// Index and attribute buffers kept from one draw to the next on this thread, so that big
/// meshes do not allocate (and fault in) tens of megabytes per draw. Taken out for a draw and
/// put back after it (a nested draw would just get empty ones).
#[derive(Default)]
struct DrawBuffers {
    indices: Vec<u32>,
    attribs: Vec<[f32; 4]>,
}

thread_local! {
    static DRAW_BUFFERS: std::cell::Cell<Option<DrawBuffers>> = const { std::cell::Cell::new(None) };
}

impl DrawBuffers {
    fn take() -> Self {
        DRAW_BUFFERS.with(|c| c.take()).unwrap_or_default()
    }

    fn put_back(self) {
        DRAW_BUFFERS.with(|c| c.set(Some(self)));
    }
}

fn primitive(call: &str, mode: u32) -> GlResult<PrimitiveMode> {
    Ok(match mode {
        c::POINTS => PrimitiveMode::Points,
        c::LINES => PrimitiveMode::Lines,
        c::LINE_LOOP => PrimitiveMode::LineLoop,
        c::LINE_STRIP => PrimitiveMode::LineStrip,
        c::TRIANGLES => PrimitiveMode::Triangles,
        c::TRIANGLE_STRIP => PrimitiveMode::TriangleStrip,
        c::TRIANGLE_FAN => PrimitiveMode::TriangleFan,
        c::QUADS => PrimitiveMode::Quads,
        c::QUAD_STRIP => PrimitiveMode::QuadStrip,
        c::POLYGON => PrimitiveMode::Polygon,
        _ => return Err(invalid_enum(call, "mode", mode)),
    })
}

/// The program a draw runs: kernels, uniform arena, and whether the vertex stage is the
/// application's (for two-sided colour selection).
pub(crate) struct Resolved {
    pub(crate) kernels: Arc<ProgramKernels>,
    pub(crate) arena: Vec<u8>,
    pub(crate) user_vertex: bool,
}

impl Context {
    fn raster_state(&self, user_vertex: bool) -> RasterState {
        let f = &self.frag;
        let caps = &self.caps;
        let mut clip = 0u8;
        for (i, on) in caps.clip_planes.iter().enumerate() {
            if *on {
                clip |= 1 << i;
            }
        }
        RasterState {
            viewport: f.viewport,
            depth_range: f.depth_range,
            scissor: caps.scissor_test.then_some(f.scissor),
            cull: caps.cull_face.then_some(f.cull_face),
            front_face: f.front_face,
            depth_test: caps.depth_test,
            depth_func: f.depth_func,
            depth_write: f.depth_mask,
            blend: caps.blend.then_some(f.blend),
            color_mask: f.color_mask,
            alpha_test: caps.alpha_test.then_some((f.alpha_func, f.alpha_ref)),
            polygon_offset: caps.polygon_offset_fill.then_some(f.polygon_offset),
            polygon_mode: f.polygon_mode,
            point_size: f.point_size,
            program_point_size: user_vertex && caps.program_point_size,
            line_width: f.line_width,
            flat_shading: self.lighting.flat,
            // GL 2.1 §2.14.1 (fixed function) and §2.15.3 (VERTEX_PROGRAM_TWO_SIDE).
            two_side: if user_vertex {
                caps.program_two_side
            } else {
                caps.lighting && self.lighting.two_side
            },
            clip_planes: clip,
            clamp_color: true,
        }
    }

    /// The vertex-stage input slots as attribute locations (non-location inputs read nothing).
    fn input_locations(k: &ProgramKernels) -> Vec<Option<usize>> {
        k.vertex
            .io()
            .inputs
            .iter()
            .map(|s| match s.kind {
                IoKind::Location(l) if (l as usize) < N_VERTEX_ATTRIBS => Some(l as usize),
                _ => None,
            })
            .collect()
    }

    /// Whether the draw has positions at all (GL 2.1 §2.8: the vertex array or generic
    /// attribute 0 must be enabled for array draws to produce vertices).
    fn has_vertex_array(&self) -> bool {
        self.arrays.array_for(LOC_VERTEX).is_some()
    }

    fn run(
        &mut self,
        res: &Resolved,
        mode: PrimitiveMode,
        attribs: &[[f32; 4]],
        n: usize,
        idx: Option<(&[u32], (u32, u32))>,
    ) {
        let legacy = self.legacy_state();
        let units = self.texture_units();
        let state = self.raster_state(res.user_vertex);
        let variant = self.specialised_kernels(&res.kernels.fragment, &units);
        let call = DrawCall {
            mode,
            attribs,
            vertex_count: n,
            indices: idx.map(|(ix, _)| ix),
            index_range: idx.map(|(_, r)| r),
            kernels: variant.as_ref().unwrap_or(&res.kernels),
            env: KernelEnv {
                legacy: &legacy,
                uniforms: &res.arena,
                units: &units,
                loop_budget: DEFAULT_LOOP_BUDGET,
            },
            state: &state,
        };
        match self.renderer.draw(&mut self.fb, &call) {
            Ok(s) => self.stats += s,
            Err(e) => self.warnings.push(format!("draw stopped: {e}")),
        }
    }

    /// Fetches vertices `first..first + n` of the enabled arrays into the AoS layout of
    /// `DrawCall::attribs`, in `out` (whose allocation is reused). INVALID_OPERATION if an
    /// enabled array is too short.
    fn fetch(
        &self,
        call: &str,
        k: &ProgramKernels,
        first: usize,
        n: usize,
        out: &mut Vec<[f32; 4]>,
    ) -> GlResult {
        let locs = Self::input_locations(k);
        let mut sources = Vec::with_capacity(locs.len());
        for l in &locs {
            sources.push(match l {
                Some(l) => self.attrib_fetch(call, *l)?,
                None => AttribFetch::Constant([0.0, 0.0, 0.0, 1.0]),
            });
        }
        let end = first
            .checked_add(n)
            .ok_or_else(|| invalid_value(call, "vertex range overflows"))?;
        for (s, l) in sources.iter().zip(&locs) {
            if let AttribFetch::Array(a) = s
                && a.len < end
            {
                return Err(invalid_op(
                    call,
                    format!(
                        "vertex {} is past the end of the array of location {} ({} vertices)",
                        end - 1,
                        l.unwrap_or(0),
                        a.len
                    ),
                ));
            }
        }
        // The position array bounds the draw even when the vertex stage does not read it, so
        // an index list cannot make us allocate for vertices that do not exist.
        if let AttribFetch::Array(a) = self.attrib_fetch(call, LOC_VERTEX)?
            && a.len < end
        {
            return Err(invalid_op(
                call,
                format!(
                    "vertex {} is past the end of the vertex array ({} vertices)",
                    end - 1,
                    a.len
                ),
            ));
        }
        let ns = sources.len();
        // Every slot of every vertex is written below: no need to clear what is reused.
        out.resize(n * ns, [0.0, 0.0, 0.0, 1.0]);
        if ns == 0 {
            return Ok(());
        }
        // Chunks of vertices fetched on the renderer's threads (each vertex independently).
        const CHUNK: usize = 4096;
        let fill = |i: usize, out: &mut [[f32; 4]]| {
            for (s, src) in sources.iter().enumerate() {
                match src {
                    AttribFetch::Array(a) => a.read_into(first + i * CHUNK, out, ns, s),
                    AttribFetch::Constant(cv) => {
                        for o in out.iter_mut().skip(s).step_by(ns) {
                            *o = *cv;
                        }
                    }
                }
            }
        };
        if n <= CHUNK {
            fill(0, out);
        } else {
            self.renderer.for_each_chunk_mut(out, CHUNK * ns, fill);
        }
        Ok(())
    }

    /// `glDrawArrays`.
    pub fn draw_arrays(&mut self, mode: u32, first: i32, count: i32) {
        let r = self.draw_arrays_impl(mode, first, count);
        self.check(r);
    }

    fn draw_arrays_impl(&mut self, mode: u32, first: i32, count: i32) -> GlResult {
        let call = "glDrawArrays";
        self.not_in_begin(call)?;
        let mode = primitive(call, mode)?;
        if first < 0 || count < 0 {
            return Err(invalid_value(call, format!("first {first}, count {count}")));
        }
        if count == 0 || !self.has_vertex_array() {
            return Ok(());
        }
        let res = self.resolve_program(call)?;
        let mut bufs = DrawBuffers::take();
        let r = self.fetch(
            call,
            &res.kernels,
            first as usize,
            count as usize,
            &mut bufs.attribs,
        );
        if r.is_ok() {
            self.run(&res, mode, &bufs.attribs, count as usize, None);
        }
        bufs.put_back();
        r
    }

    /// `glDrawElements`: `indices` is a byte offset into the bound `ELEMENT_ARRAY_BUFFER` or a
    /// client slice; `ty` is UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT. An index past the
    /// end of an enabled array is INVALID_OPERATION (nothing is drawn).
    pub fn draw_elements(
        &mut self,
        mode: u32,
        count: i32,
        ty: u32,
        indices: impl Into<ArraySource>,
    ) {
        let r = self.draw_elements_impl("glDrawElements", mode, count, ty, indices.into(), None);
        self.check(r);
    }

    /// `glDrawRangeElements`: as `draw_elements`, INVALID_VALUE if `end < start`; indices
    /// outside `[start, end]` are drawn anyway (GL leaves them undefined).
    pub fn draw_range_elements(
        &mut self,
        mode: u32,
        start: u32,
        end: u32,
        count: i32,
        ty: u32,
        indices: impl Into<ArraySource>,
    ) {
        let r = self.draw_elements_impl(
            "glDrawRangeElements",
            mode,
            count,
            ty,
            indices.into(),
            Some((start, end)),
        );
        self.check(r);
    }

    /// Reads `count` indices into `out` (whose allocation is reused) and returns their smallest
    /// and largest (`None` if there are none), found in the same pass: each block is scanned
    /// right after it is converted, while it is still in cache.
    fn read_indices(
        &self,
        call: &str,
        count: usize,
        ty: u32,
        src: ArraySource,
        out: &mut Vec<u32>,
    ) -> GlResult<Option<(u32, u32)>> {
        let st = match ty {
            c::UNSIGNED_BYTE => ScalarType::U8,
            c::UNSIGNED_SHORT => ScalarType::U16,
            c::UNSIGNED_INT => ScalarType::U32,
            _ => return Err(invalid_enum(call, "index type", ty)),
        };
        let size = st.size();
        let (bytes, base) = match src {
            ArraySource::Client(b) => (Bytes::Client(b), 0),
            ArraySource::Offset(o) if o < 0 => {
                return Err(invalid_value(call, format!("negative offset {o}")));
            }
            ArraySource::Offset(o) => {
                let name = self.buffers.element_binding;
                if name == 0 {
                    return Err(invalid_op(
                        call,
                        "an offset needs a bound ELEMENT_ARRAY_BUFFER",
                    ));
                }
                (
                    Bytes::Buffer(self.buffers.bytes(name).unwrap_or_default()),
                    o as usize,
                )
            }
        };
        let bytes = bytes.as_slice();
        let need = count.checked_mul(size).and_then(|n| n.checked_add(base));
        if need.is_none_or(|n| n > bytes.len()) {
            return Err(invalid_op(
                call,
                format!(
                    "{count} indices at byte {base} run past the {} bytes of index data",
                    bytes.len()
                ),
            ));
        }
        let b = &bytes[base..base + count * size];
        out.clear();
        out.reserve(count);
        /// Indices converted and scanned per block.
        const BLOCK: usize = 4096;
        let mut bounds: Option<(u32, u32)> = None;
        for block in b.chunks(BLOCK * size) {
            let start = out.len();
            match st {
                ScalarType::U8 => out.extend(block.iter().map(|&x| x as u32)),
                ScalarType::U16 => out.extend(
                    block
                        .as_chunks::<2>()
                        .0
                        .iter()
                        .map(|&c| u16::from_ne_bytes(c) as u32),
                ),
                _ => out.extend(
                    block
                        .as_chunks::<4>()
                        .0
                        .iter()
                        .map(|&c| u32::from_ne_bytes(c)),
                ),
            }
            if let Some((lo, hi)) = vitrail_raster::index_bounds(&out[start..]) {
                bounds = Some(bounds.map_or((lo, hi), |(l, h)| (l.min(lo), h.max(hi))));
            }
        }
        Ok(bounds)
    }

    fn draw_elements_impl(
        &mut self,
        call: &str,
        mode: u32,
        count: i32,
        ty: u32,
        src: ArraySource,
        range: Option<(u32, u32)>,
    ) -> GlResult {
        self.not_in_begin(call)?;
        let mode = primitive(call, mode)?;
        if count < 0 {
            return Err(invalid_value(call, format!("count {count}")));
        }
        if let Some((s, e)) = range
            && e < s
        {
            return Err(invalid_value(call, format!("end {e} < start {s}")));
        }
        let mut bufs = DrawBuffers::take();
        let r = self.draw_elements_with(call, mode, count as usize, ty, src, &mut bufs);
        bufs.put_back();
        r
    }

    fn draw_elements_with(
        &mut self,
        call: &str,
        mode: PrimitiveMode,
        count: usize,
        ty: u32,
        src: ArraySource,
        bufs: &mut DrawBuffers,
    ) -> GlResult {
        let indices = &mut bufs.indices;
        let bounds = self.read_indices(call, count, ty, src, indices)?;
        if !self.has_vertex_array() {
            return Ok(());
        }
        let Some((lo, hi)) = bounds else {
            return Ok(());
        };
        let res = self.resolve_program(call)?;
        let n = (hi - lo) as usize + 1;
        self.fetch(call, &res.kernels, lo as usize, n, &mut bufs.attribs)?;
        if lo > 0 {
            for i in indices.iter_mut() {
                *i -= lo;
            }
        }
        // Rebased on `lo`: the indices span 0..=hi - lo, which the rasterizer need not scan for.
        self.run(
            &res,
            mode,
            &bufs.attribs,
            n,
            Some((&bufs.indices, (0, hi - lo))),
        );
        Ok(())
    }

    /// `glEnd`'s draw: the captured vertices with their captured attribute values.
    pub(crate) fn draw_immediate(&mut self, imm: Immediate) -> GlResult {
        let call = "glEnd";
        let mode = primitive(call, imm.mode)?;
        if imm.vertices.is_empty() {
            return Ok(());
        }
        let res = self.resolve_program(call)?;
        let locs = Self::input_locations(&res.kernels);
        let ns = locs.len();
        let mut attribs = Vec::with_capacity(imm.vertices.len() * ns);
        for v in &imm.vertices {
            for l in &locs {
                attribs.push(l.map_or([0.0, 0.0, 0.0, 1.0], |l| v[l].to_array()));
            }
        }
        self.run(&res, mode, &attribs, imm.vertices.len(), None);
        Ok(())
    }
}
