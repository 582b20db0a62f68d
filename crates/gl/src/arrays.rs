//! Vertex arrays (GL 2.1 §2.8), current attribute values (§2.7), immediate mode
//! (`begin`/`end`, §2.6) and the attribute fetch that turns them into per-vertex slot values.
//!
//! Attributes are addressed by the front end's fixed locations (`LOC_*`): a conventional array
//! (vertex, normal, colour …) feeds its location, a generic array of the same index takes
//! precedence (NVIDIA-style aliasing, generic 0 = `gl_Vertex`), and a location with no enabled
//! array reads its current value.

use std::sync::Arc;

use glam::Vec4;

use crate::consts as c;
use crate::data::{ArraySource, ScalarType};
use crate::error::{GlResult, invalid_enum, invalid_op, invalid_value};
use crate::{
    Context, LOC_COLOR, LOC_FOG_COORD, LOC_NORMAL, LOC_SECONDARY_COLOR, LOC_TEX_COORD0, LOC_VERTEX,
    N_TEX_COORDS, N_VERTEX_ATTRIBS,
};

#[derive(Clone, Debug, PartialEq)]
pub(crate) enum ArrayData {
    None,
    Buffer { name: u32, offset: usize },
    Client(Arc<[u8]>),
}

#[derive(Clone, Debug)]
pub(crate) struct VertexArray {
    pub(crate) enabled: bool,
    pub(crate) size: u8,
    pub(crate) ty: ScalarType,
    pub(crate) normalized: bool,
    /// 0 = tightly packed.
    pub(crate) stride: usize,
    pub(crate) data: ArrayData,
}

impl Default for VertexArray {
    fn default() -> Self {
        VertexArray {
            enabled: false,
            size: 4,
            ty: ScalarType::F32,
            normalized: false,
            stride: 0,
            data: ArrayData::None,
        }
    }
}

impl VertexArray {
    fn elem_bytes(&self) -> usize {
        self.size as usize * self.ty.size()
    }
    fn step(&self) -> usize {
        if self.stride == 0 {
            self.elem_bytes()
        } else {
            self.stride
        }
    }
}

#[derive(Clone, Debug)]
pub(crate) struct ArrayState {
    pub(crate) vertex: VertexArray,
    pub(crate) normal: VertexArray,
    pub(crate) color: VertexArray,
    pub(crate) secondary: VertexArray,
    pub(crate) fog: VertexArray,
    pub(crate) tex_coord: [VertexArray; N_TEX_COORDS],
    pub(crate) generic: Vec<VertexArray>,
    pub(crate) client_active: usize,
    /// Current value per location (GL 2.1 §2.7): colour (1,1,1,1), normal (0,0,1),
    /// texture coordinates (0,0,0,1), generic attributes (0,0,0,1).
    pub(crate) current: [Vec4; N_VERTEX_ATTRIBS],
}

impl Default for ArrayState {
    fn default() -> Self {
        let mut current = [Vec4::W; N_VERTEX_ATTRIBS];
        current[LOC_NORMAL] = Vec4::new(0.0, 0.0, 1.0, 1.0);
        current[LOC_COLOR] = Vec4::ONE;
        current[LOC_SECONDARY_COLOR] = Vec4::new(0.0, 0.0, 0.0, 1.0);
        current[LOC_FOG_COORD] = Vec4::new(0.0, 0.0, 0.0, 1.0);
        ArrayState {
            vertex: VertexArray::default(),
            normal: VertexArray {
                size: 3,
                normalized: true,
                ..Default::default()
            },
            color: VertexArray {
                normalized: true,
                ..Default::default()
            },
            secondary: VertexArray {
                size: 3,
                normalized: true,
                ..Default::default()
            },
            fog: VertexArray {
                size: 1,
                ..Default::default()
            },
            tex_coord: Default::default(),
            generic: vec![VertexArray::default(); N_VERTEX_ATTRIBS],
            client_active: 0,
            current,
        }
    }
}

impl ArrayState {
    pub(crate) fn forget_buffer(&mut self, name: u32) {
        let all = [
            &mut self.vertex,
            &mut self.normal,
            &mut self.color,
            &mut self.secondary,
            &mut self.fog,
        ]
        .into_iter()
        .chain(self.tex_coord.iter_mut())
        .chain(self.generic.iter_mut());
        for a in all {
            if matches!(a.data, ArrayData::Buffer { name: n, .. } if n == name) {
                a.data = ArrayData::None;
            }
        }
    }

    /// The array feeding `loc`, if one is enabled.
    pub(crate) fn array_for(&self, loc: usize) -> Option<&VertexArray> {
        if let Some(g) = self.generic.get(loc).filter(|g| g.enabled) {
            return Some(g);
        }
        let conv = match loc {
            LOC_VERTEX => &self.vertex,
            LOC_NORMAL => &self.normal,
            LOC_COLOR => &self.color,
            LOC_SECONDARY_COLOR => &self.secondary,
            LOC_FOG_COORD => &self.fog,
            l if (LOC_TEX_COORD0..LOC_TEX_COORD0 + N_TEX_COORDS).contains(&l) => {
                &self.tex_coord[l - LOC_TEX_COORD0]
            }
            _ => return None,
        };
        conv.enabled.then_some(conv)
    }
}

/// One immediate-mode vertex: the value of every location when `vertex*` was called.
pub(crate) type ImmVertex = [Vec4; N_VERTEX_ATTRIBS];

#[derive(Clone, Debug)]
pub(crate) struct Immediate {
    pub(crate) mode: u32,
    pub(crate) vertices: Vec<ImmVertex>,
}

/// Resolved data of one array for a draw: bytes and layout, checked against the element count.
pub(crate) struct BoundArray {
    bytes: Bytes,
    base: usize,
    step: usize,
    size: usize,
    ty: ScalarType,
    normalized: bool,
    /// Elements readable without leaving `bytes`.
    pub(crate) len: usize,
}

impl BoundArray {
    pub(crate) fn read(&self, i: usize) -> [f32; 4] {
        let mut v = [0.0, 0.0, 0.0, 1.0];
        if i >= self.len {
            return v;
        }
        let at = self.base + i * self.step;
        let ts = self.ty.size();
        for (k, out) in v.iter_mut().take(self.size).enumerate() {
            let o = at + k * ts;
            if let Some(b) = self.bytes.as_slice().get(o..o + ts) {
                *out = self.ty.read(b, self.normalized);
            }
        }
        v
    }

    /// Writes element `first + v` into `out[v * stride + slot]` for every `v` with
    /// `v * stride + slot < out.len()` (elements past `len` read (0, 0, 0, 1), as `read`).
    /// Plain floats are read without the per-component type dispatch.
    pub(crate) fn read_into(&self, first: usize, out: &mut [[f32; 4]], stride: usize, slot: usize) {
        let bytes = self.bytes.as_slice();
        let dst = out.iter_mut().skip(slot).step_by(stride.max(1));
        if self.ty != ScalarType::F32 {
            for (v, o) in dst.enumerate() {
                *o = self.read(first + v);
            }
            return;
        }
        let size = self.size.min(4);
        for (v, o) in dst.enumerate() {
            let i = first + v;
            let at = self.base + i * self.step;
            match bytes.get(at..at + 4 * size) {
                Some(b) if i < self.len => {
                    let mut x = [0.0, 0.0, 0.0, 1.0];
                    for (k, c) in b.chunks_exact(4).enumerate() {
                        x[k] = f32::from_ne_bytes([c[0], c[1], c[2], c[3]]);
                    }
                    *o = x;
                }
                _ => *o = self.read(i),
            }
        }
    }
}

/// Shared bytes of a buffer object or of client data (no copy per draw).
#[derive(Clone)]
pub(crate) enum Bytes {
    Buffer(Arc<Vec<u8>>),
    Client(Arc<[u8]>),
}

impl Bytes {
    pub(crate) fn as_slice(&self) -> &[u8] {
        match self {
            Bytes::Buffer(b) => b,
            Bytes::Client(b) => b,
        }
    }
}

/// Where a draw reads one location.
pub(crate) enum AttribFetch {
    Array(BoundArray),
    Constant([f32; 4]),
}

impl Context {
    /// Resolves the source of `loc` for a draw: INVALID_OPERATION if an enabled array points
    /// into no buffer.
    pub(crate) fn attrib_fetch(&self, call: &str, loc: usize) -> GlResult<AttribFetch> {
        let Some(a) = self.arrays.array_for(loc) else {
            let cur = self.arrays.current.get(loc).copied().unwrap_or(Vec4::W);
            return Ok(AttribFetch::Constant(cur.to_array()));
        };
        let (bytes, base) = match &a.data {
            ArrayData::Client(b) => (Bytes::Client(b.clone()), 0),
            ArrayData::Buffer { name, offset } => {
                let data = self.buffers.bytes(*name).ok_or_else(|| {
                    invalid_op(
                        call,
                        format!("array of location {loc} reads deleted buffer {name}"),
                    )
                })?;
                (Bytes::Buffer(data), *offset)
            }
            ArrayData::None => {
                return Err(invalid_op(
                    call,
                    format!("array of location {loc} is enabled but has no data"),
                ));
            }
        };
        let eb = a.elem_bytes();
        let n = bytes.as_slice().len();
        let len = if n < base + eb {
            0
        } else {
            (n - base - eb) / a.step() + 1
        };
        Ok(AttribFetch::Array(BoundArray {
            bytes,
            base,
            step: a.step(),
            size: a.size as usize,
            ty: a.ty,
            normalized: a.normalized,
            len,
        }))
    }

    #[allow(clippy::too_many_arguments)]
    fn set_pointer(
        &mut self,
        call: &str,
        which: PointerTarget,
        size: i32,
        ty: u32,
        normalized: bool,
        stride: i32,
        src: ArraySource,
        sizes: &[i32],
        types: &[u32],
    ) -> GlResult {
        self.not_in_begin(call)?;
        if !types.contains(&ty) {
            return Err(invalid_enum(call, "type", ty));
        }
        if !sizes.contains(&size) {
            return Err(invalid_value(call, format!("size {size}")));
        }
        if stride < 0 {
            return Err(invalid_value(call, format!("negative stride {stride}")));
        }
        let data = match src {
            ArraySource::Offset(o) if o < 0 => {
                return Err(invalid_value(call, format!("negative offset {o}")));
            }
            ArraySource::Offset(o) => match self.buffers.array_binding {
                0 if o == 0 => ArrayData::None,
                0 => return Err(invalid_op(call, "an offset needs a bound ARRAY_BUFFER")),
                name => ArrayData::Buffer {
                    name,
                    offset: o as usize,
                },
            },
            ArraySource::Client(b) => ArrayData::Client(b),
        };
        let client = self.arrays.client_active;
        let a = match which {
            PointerTarget::Vertex => &mut self.arrays.vertex,
            PointerTarget::Normal => &mut self.arrays.normal,
            PointerTarget::Color => &mut self.arrays.color,
            PointerTarget::Secondary => &mut self.arrays.secondary,
            PointerTarget::Fog => &mut self.arrays.fog,
            PointerTarget::TexCoord => &mut self.arrays.tex_coord[client],
            PointerTarget::Generic(i) => self
                .arrays
                .generic
                .get_mut(i)
                .ok_or_else(|| invalid_value(call, format!("attribute index {i}")))?,
        };
        a.size = size as u8;
        a.ty = ScalarType::from_gl(ty).ok_or_else(|| invalid_enum(call, "type", ty))?;
        a.normalized = normalized;
        a.stride = stride as usize;
        a.data = data;
        Ok(())
    }

    /// `glVertexPointer` (size 2–4; SHORT, INT, FLOAT, DOUBLE). `pointer`: a byte offset
    /// into the bound `ARRAY_BUFFER`, or a client slice (copied now).
    pub fn vertex_pointer(
        &mut self,
        size: i32,
        ty: u32,
        stride: i32,
        pointer: impl Into<ArraySource>,
    ) {
        let r = self.set_pointer(
            "glVertexPointer",
            PointerTarget::Vertex,
            size,
            ty,
            false,
            stride,
            pointer.into(),
            &[2, 3, 4],
            &[c::SHORT, c::INT, c::FLOAT, c::DOUBLE],
        );
        self.check(r);
    }

    /// `glNormalPointer` (3 components; integer types are normalized).
    pub fn normal_pointer(&mut self, ty: u32, stride: i32, pointer: impl Into<ArraySource>) {
        let r = self.set_pointer(
            "glNormalPointer",
            PointerTarget::Normal,
            3,
            ty,
            true,
            stride,
            pointer.into(),
            &[3],
            &[c::BYTE, c::SHORT, c::INT, c::FLOAT, c::DOUBLE],
        );
        self.check(r);
    }

    /// `glColorPointer` (size 3 or 4; integer types are normalized: `UNSIGNED_BYTE` 255 = 1.0).
    pub fn color_pointer(
        &mut self,
        size: i32,
        ty: u32,
        stride: i32,
        pointer: impl Into<ArraySource>,
    ) {
        let r = self.set_pointer(
            "glColorPointer",
            PointerTarget::Color,
            size,
            ty,
            true,
            stride,
            pointer.into(),
            &[3, 4],
            &ALL_TYPES,
        );
        self.check(r);
    }

    /// `glSecondaryColorPointer` (size 3).
    pub fn secondary_color_pointer(
        &mut self,
        size: i32,
        ty: u32,
        stride: i32,
        pointer: impl Into<ArraySource>,
    ) {
        let r = self.set_pointer(
            "glSecondaryColorPointer",
            PointerTarget::Secondary,
            size,
            ty,
            true,
            stride,
            pointer.into(),
            &[3],
            &ALL_TYPES,
        );
        self.check(r);
    }

    /// `glFogCoordPointer` (FLOAT or DOUBLE).
    pub fn fog_coord_pointer(&mut self, ty: u32, stride: i32, pointer: impl Into<ArraySource>) {
        let r = self.set_pointer(
            "glFogCoordPointer",
            PointerTarget::Fog,
            1,
            ty,
            false,
            stride,
            pointer.into(),
            &[1],
            &[c::FLOAT, c::DOUBLE],
        );
        self.check(r);
    }

    /// `glTexCoordPointer` for the client-active unit (size 1–4).
    pub fn tex_coord_pointer(
        &mut self,
        size: i32,
        ty: u32,
        stride: i32,
        pointer: impl Into<ArraySource>,
    ) {
        let r = self.set_pointer(
            "glTexCoordPointer",
            PointerTarget::TexCoord,
            size,
            ty,
            false,
            stride,
            pointer.into(),
            &[1, 2, 3, 4],
            &[c::SHORT, c::INT, c::FLOAT, c::DOUBLE],
        );
        self.check(r);
    }

    /// `glVertexAttribPointer`.
    pub fn vertex_attrib_pointer(
        &mut self,
        index: u32,
        size: i32,
        ty: u32,
        normalized: bool,
        stride: i32,
        pointer: impl Into<ArraySource>,
    ) {
        let call = "glVertexAttribPointer";
        if index as usize >= N_VERTEX_ATTRIBS {
            return self.err.record(invalid_value(
                call,
                format!("index {index} ≥ {N_VERTEX_ATTRIBS}"),
            ));
        }
        let r = self.set_pointer(
            call,
            PointerTarget::Generic(index as usize),
            size,
            ty,
            normalized,
            stride,
            pointer.into(),
            &[1, 2, 3, 4],
            &ALL_TYPES,
        );
        self.check(r);
    }

    fn client_state(&mut self, call: &str, array: u32, on: bool) -> GlResult {
        self.not_in_begin(call)?;
        let unit = self.arrays.client_active;
        let a = &mut self.arrays;
        let target = match array {
            c::VERTEX_ARRAY => &mut a.vertex,
            c::NORMAL_ARRAY => &mut a.normal,
            c::COLOR_ARRAY => &mut a.color,
            c::SECONDARY_COLOR_ARRAY => &mut a.secondary,
            c::FOG_COORD_ARRAY => &mut a.fog,
            c::TEXTURE_COORD_ARRAY => &mut a.tex_coord[unit],
            _ => return Err(invalid_enum(call, "array", array)),
        };
        target.enabled = on;
        Ok(())
    }

    /// `glEnableClientState`.
    pub fn enable_client_state(&mut self, array: u32) {
        let r = self.client_state("glEnableClientState", array, true);
        self.check(r);
    }

    /// `glDisableClientState`.
    pub fn disable_client_state(&mut self, array: u32) {
        let r = self.client_state("glDisableClientState", array, false);
        self.check(r);
    }

    /// `glClientActiveTexture`: selects the unit of `tex_coord_pointer` and
    /// `TEXTURE_COORD_ARRAY`.
    pub fn client_active_texture(&mut self, texture: u32) {
        match texture
            .checked_sub(c::TEXTURE0)
            .map(|u| u as usize)
            .filter(|&u| u < N_TEX_COORDS)
        {
            Some(u) => self.arrays.client_active = u,
            None => self
                .err
                .record(invalid_enum("glClientActiveTexture", "texture", texture)),
        }
    }

    fn generic_array(&mut self, call: &str, index: u32, on: bool) {
        match self.arrays.generic.get_mut(index as usize) {
            Some(a) => a.enabled = on,
            None => self.err.record(invalid_value(
                call,
                format!("index {index} ≥ {N_VERTEX_ATTRIBS}"),
            )),
        }
    }

    /// `glEnableVertexAttribArray`.
    pub fn enable_vertex_attrib_array(&mut self, index: u32) {
        self.generic_array("glEnableVertexAttribArray", index, true);
    }

    /// `glDisableVertexAttribArray`.
    pub fn disable_vertex_attrib_array(&mut self, index: u32) {
        self.generic_array("glDisableVertexAttribArray", index, false);
    }

    // ---- current values and immediate mode ----

    fn set_current(&mut self, loc: usize, v: Vec4) {
        self.arrays.current[loc] = v;
        if loc == LOC_VERTEX {
            self.emit_vertex(v);
        }
    }

    fn emit_vertex(&mut self, pos: Vec4) {
        let mut snapshot = self.arrays.current;
        snapshot[LOC_VERTEX] = pos;
        // GL 2.1 §2.6.3: a vertex outside begin/end has undefined effect; we ignore it.
        if let Some(imm) = &mut self.imm {
            imm.vertices.push(snapshot);
        }
    }

    /// `glVertex2f`.
    pub fn vertex_2f(&mut self, x: f32, y: f32) {
        self.emit_vertex(Vec4::new(x, y, 0.0, 1.0));
    }
    /// `glVertex3f`.
    pub fn vertex_3f(&mut self, x: f32, y: f32, z: f32) {
        self.emit_vertex(Vec4::new(x, y, z, 1.0));
    }
    /// `glVertex4f`.
    pub fn vertex_4f(&mut self, x: f32, y: f32, z: f32, w: f32) {
        self.emit_vertex(Vec4::new(x, y, z, w));
    }
    /// `glVertex3fv` (INVALID_VALUE for fewer than 3 values).
    pub fn vertex_3fv(&mut self, v: &[f32]) {
        match v {
            [x, y, z, ..] => self.vertex_3f(*x, *y, *z),
            _ => self
                .err
                .record(invalid_value("glVertex3fv", "needs 3 values")),
        }
    }
    /// `glColor3f`.
    pub fn color_3f(&mut self, r: f32, g: f32, b: f32) {
        self.set_current(LOC_COLOR, Vec4::new(r, g, b, 1.0));
    }
    /// `glColor4f`.
    pub fn color_4f(&mut self, r: f32, g: f32, b: f32, a: f32) {
        self.set_current(LOC_COLOR, Vec4::new(r, g, b, a));
    }
    /// `glColor3ub` (255 = 1.0).
    pub fn color_3ub(&mut self, r: u8, g: u8, b: u8) {
        self.color_3f(r as f32 / 255.0, g as f32 / 255.0, b as f32 / 255.0);
    }
    /// `glColor4ub`.
    pub fn color_4ub(&mut self, r: u8, g: u8, b: u8, a: u8) {
        self.color_4f(
            r as f32 / 255.0,
            g as f32 / 255.0,
            b as f32 / 255.0,
            a as f32 / 255.0,
        );
    }
    /// `glColor3fv` / `glColor4fv` (3 or 4 values).
    pub fn color_fv(&mut self, v: &[f32]) {
        match v {
            [r, g, b, a, ..] => self.color_4f(*r, *g, *b, *a),
            [r, g, b] => self.color_3f(*r, *g, *b),
            _ => self
                .err
                .record(invalid_value("glColor3fv", "needs 3 or 4 values")),
        }
    }
    /// `glSecondaryColor3f`.
    pub fn secondary_color_3f(&mut self, r: f32, g: f32, b: f32) {
        self.set_current(LOC_SECONDARY_COLOR, Vec4::new(r, g, b, 1.0));
    }
    /// `glNormal3f`.
    pub fn normal_3f(&mut self, x: f32, y: f32, z: f32) {
        self.set_current(LOC_NORMAL, Vec4::new(x, y, z, 1.0));
    }
    /// `glNormal3fv`.
    pub fn normal_3fv(&mut self, v: &[f32]) {
        match v {
            [x, y, z, ..] => self.normal_3f(*x, *y, *z),
            _ => self
                .err
                .record(invalid_value("glNormal3fv", "needs 3 values")),
        }
    }
    /// `glFogCoordf`.
    pub fn fog_coord_f(&mut self, f: f32) {
        self.set_current(LOC_FOG_COORD, Vec4::new(f, 0.0, 0.0, 1.0));
    }
    /// `glTexCoord1f` (unit 0).
    pub fn tex_coord_1f(&mut self, s: f32) {
        self.set_current(LOC_TEX_COORD0, Vec4::new(s, 0.0, 0.0, 1.0));
    }
    /// `glTexCoord2f` (unit 0).
    pub fn tex_coord_2f(&mut self, s: f32, t: f32) {
        self.set_current(LOC_TEX_COORD0, Vec4::new(s, t, 0.0, 1.0));
    }
    /// `glTexCoord3f` (unit 0).
    pub fn tex_coord_3f(&mut self, s: f32, t: f32, r: f32) {
        self.set_current(LOC_TEX_COORD0, Vec4::new(s, t, r, 1.0));
    }
    /// `glTexCoord4f` (unit 0).
    pub fn tex_coord_4f(&mut self, s: f32, t: f32, r: f32, q: f32) {
        self.set_current(LOC_TEX_COORD0, Vec4::new(s, t, r, q));
    }

    fn multi_tex(&mut self, call: &str, target: u32, v: Vec4) {
        match target
            .checked_sub(c::TEXTURE0)
            .map(|u| u as usize)
            .filter(|&u| u < N_TEX_COORDS)
        {
            Some(u) => self.set_current(LOC_TEX_COORD0 + u, v),
            None => self.err.record(invalid_enum(call, "texture", target)),
        }
    }
    /// `glMultiTexCoord1f`.
    pub fn multi_tex_coord_1f(&mut self, target: u32, s: f32) {
        self.multi_tex("glMultiTexCoord1f", target, Vec4::new(s, 0.0, 0.0, 1.0));
    }
    /// `glMultiTexCoord2f`.
    pub fn multi_tex_coord_2f(&mut self, target: u32, s: f32, t: f32) {
        self.multi_tex("glMultiTexCoord2f", target, Vec4::new(s, t, 0.0, 1.0));
    }
    /// `glMultiTexCoord3f`.
    pub fn multi_tex_coord_3f(&mut self, target: u32, s: f32, t: f32, r: f32) {
        self.multi_tex("glMultiTexCoord3f", target, Vec4::new(s, t, r, 1.0));
    }
    /// `glMultiTexCoord4f`.
    pub fn multi_tex_coord_4f(&mut self, target: u32, s: f32, t: f32, r: f32, q: f32) {
        self.multi_tex("glMultiTexCoord4f", target, Vec4::new(s, t, r, q));
    }

    fn generic_current(&mut self, call: &str, index: u32, v: Vec4) {
        if index as usize >= N_VERTEX_ATTRIBS {
            return self.err.record(invalid_value(
                call,
                format!("index {index} ≥ {N_VERTEX_ATTRIBS}"),
            ));
        }
        // Generic attribute 0 is gl_Vertex: setting it emits a vertex (GL 2.1 §2.7).
        self.set_current(index as usize, v);
    }
    /// `glVertexAttrib1f`.
    pub fn vertex_attrib_1f(&mut self, index: u32, x: f32) {
        self.generic_current("glVertexAttrib1f", index, Vec4::new(x, 0.0, 0.0, 1.0));
    }
    /// `glVertexAttrib2f`.
    pub fn vertex_attrib_2f(&mut self, index: u32, x: f32, y: f32) {
        self.generic_current("glVertexAttrib2f", index, Vec4::new(x, y, 0.0, 1.0));
    }
    /// `glVertexAttrib3f`.
    pub fn vertex_attrib_3f(&mut self, index: u32, x: f32, y: f32, z: f32) {
        self.generic_current("glVertexAttrib3f", index, Vec4::new(x, y, z, 1.0));
    }
    /// `glVertexAttrib4f`.
    pub fn vertex_attrib_4f(&mut self, index: u32, x: f32, y: f32, z: f32, w: f32) {
        self.generic_current("glVertexAttrib4f", index, Vec4::new(x, y, z, w));
    }
    /// `glVertexAttrib4fv`.
    pub fn vertex_attrib_4fv(&mut self, index: u32, v: &[f32]) {
        match v {
            [x, y, z, w, ..] => self.vertex_attrib_4f(index, *x, *y, *z, *w),
            _ => self
                .err
                .record(invalid_value("glVertexAttrib4fv", "needs 4 values")),
        }
    }

    /// `glGetVertexAttribfv(index, CURRENT_VERTEX_ATTRIB)`.
    pub fn get_current_vertex_attrib(&mut self, index: u32) -> Option<[f32; 4]> {
        match self.arrays.current.get(index as usize) {
            Some(v) => Some(v.to_array()),
            None => {
                self.err.record(invalid_value(
                    "glGetVertexAttribfv",
                    format!("index {index}"),
                ));
                None
            }
        }
    }

    /// `glBegin`: INVALID_ENUM for a bad mode, INVALID_OPERATION inside `begin`/`end`.
    pub fn begin(&mut self, mode: u32) {
        if mode > c::POLYGON {
            return self.err.record(invalid_enum("glBegin", "mode", mode));
        }
        if self.imm.is_some() {
            return self
                .err
                .record(invalid_op("glBegin", "already between glBegin and glEnd"));
        }
        self.imm = Some(Immediate {
            mode,
            vertices: Vec::new(),
        });
    }

    /// `glEnd`: draws the vertices given since `begin` with the current state.
    pub fn end(&mut self) {
        let Some(imm) = self.imm.take() else {
            return self.err.record(invalid_op("glEnd", "no glBegin"));
        };
        let r = self.draw_immediate(imm);
        self.check(r);
    }
}

#[derive(Clone, Copy)]
enum PointerTarget {
    Vertex,
    Normal,
    Color,
    Secondary,
    Fog,
    TexCoord,
    Generic(usize),
}

const ALL_TYPES: [u32; 8] = [
    c::BYTE,
    c::UNSIGNED_BYTE,
    c::SHORT,
    c::UNSIGNED_SHORT,
    c::INT,
    c::UNSIGNED_INT,
    c::FLOAT,
    c::DOUBLE,
];
