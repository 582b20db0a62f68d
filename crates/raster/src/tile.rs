//! Per-tile work: walk a tile's bin in draw order, find the covered 2x2 quads of each primitive,
//! interpolate the fragment inputs, run the fragment kernel on batches of quads and hand the
//! survivors to the per-fragment operations.
//!
//! Quads are aligned to even window coordinates and tiles have an even size, so a quad never
//! straddles two tiles and its helper lanes are the same whatever the tiling. A batch may hold
//! quads of several primitives, but never the same quad twice: a quad already in the batch
//! flushes it first, so every pixel still sees its fragments in primitive order.

use vitrail_kernel::KernelError;
use wide::f32x4;

use crate::DrawCall;
use crate::fragment_ops::{F4, FragOps, QuadOut, live4, pack_lanes};
use crate::interface::{InSource, IoPlan};
use crate::setup::{LineSetup, PixRect, Plane, Prim, PrimKind, TriSetup};

/// What every worker shares for one draw.
pub(crate) struct RasterJob<'a> {
    pub(crate) call: &'a DrawCall<'a>,
    pub(crate) plan: &'a IoPlan,
    pub(crate) ops: FragOps,
    pub(crate) prims: PrimSet<'a>,
    /// Depth test before shading (the kernel cannot discard or write depth).
    pub(crate) early_z: bool,
    pub(crate) fb_width: usize,
    pub(crate) tile_size: u32,
}

/// The primitives of one pass, set up by several threads: segment k holds global indices
/// `starts[k]..starts[k + 1]`, each with its own attribute arena.
pub(crate) struct PrimSet<'a> {
    pub(crate) segments: Vec<(&'a [Prim], &'a [f32])>,
    pub(crate) starts: Vec<u32>,
}

impl<'a> PrimSet<'a> {
    pub(crate) fn new(segments: Vec<(&'a [Prim], &'a [f32])>) -> Self {
        let mut starts = Vec::with_capacity(segments.len());
        let mut n = 0u32;
        for (p, _) in &segments {
            starts.push(n);
            n += p.len() as u32;
        }
        PrimSet { segments, starts }
    }

    /// All primitives in draw order, with their global indices.
    pub(crate) fn iter(&self) -> impl Iterator<Item = (u32, &'a Prim)> + '_ {
        self.segments
            .iter()
            .zip(&self.starts)
            .flat_map(|(&(p, _), &s)| (s..).zip(p))
    }

    /// Primitive `i` and the arena its `attrs` offset points into.
    #[inline]
    pub(crate) fn get(&self, i: u32) -> (&'a Prim, &'a [f32]) {
        let mut k = 0;
        while k + 1 < self.starts.len() && i >= self.starts[k + 1] {
            k += 1;
        }
        let (prims, arena) = self.segments[k];
        (&prims[(i - self.starts[k]) as usize], arena)
    }
}

/// A band of framebuffer rows `[y0, y0 + rows)`, owned by one worker at a time.
pub(crate) struct Band<'a> {
    pub(crate) y0: i32,
    pub(crate) color: &'a mut [[u8; 4]],
    pub(crate) depth: &'a mut [f32],
}

/// A primitive and the attribute arena its `attrs` offset points into.
type PrimRef<'a> = (&'a Prim, &'a [f32]);

#[derive(Clone, Copy)]
struct QuadRef<'a> {
    x: i32,
    y: i32,
    live: u32,
    /// Window depth of the four lanes, computed once in `emit` (early-Z, `gl_FragCoord.z`,
    /// the late depth test and the depth write all use it).
    z: F4,
    prim: PrimRef<'a>,
}

/// Lane offsets inside a quad: lane i is pixel (x0 + (i & 1), y0 + (i >> 1)).
const LANE_DX: [f32; 4] = [0.0, 1.0, 0.0, 1.0];
const LANE_DY: [f32; 4] = [0.0, 0.0, 1.0, 1.0];

/// Window x, y of the four lanes of a quad whose lane 0 is at (x, y) (any origin).
#[inline(always)]
fn lanes_xy(x: f32, y: f32) -> (F4, F4) {
    (
        F4::splat(x) + F4::new(LANE_DX),
        F4::splat(y) + F4::new(LANE_DY),
    )
}
/// The most quads a fragment kernel runs per call (`draw` checks it: the live mask is a
/// `u32`).
const MAX_QUADS: usize = 8;
const MAX_LANES: usize = 4 * MAX_QUADS;
/// Triangles are classified per block of this many pixels square before per-quad tests.
const BLOCK: i32 = 8;
/// Triangles whose clipped box is at most this many pixels square skip the block
/// classification: per-quad edge tests straight away, a row of at most 16 quads at a time
/// (one 64-bit word of quad masks). Phong 20k at 1024x768 (boxes up to ~24x12 pixels), per
/// frame against 8: −5.8 % instructions.
const SMALL: i32 = 30;

/// Per-quad interpolation weights: perspective-correct `p1`, `p2` for varyings
/// (`v = v0 + p1 (v1 - v0) + p2 (v2 - v0)`), 1/w (linear in screen space) and
/// `gl_PointCoord`. (Depth is in [`QuadRef::z`].)
#[derive(Clone, Copy, Default)]
struct QuadWeights {
    p1: F4,
    p2: F4,
    inv_w: F4,
    point: [F4; 2],
}

/// Per-thread scratch buffers, reused across tiles (the hot loop does not allocate).
pub(crate) struct Worker<'a> {
    job: &'a RasterJob<'a>,
    lanes: usize,
    fs_in: Vec<f32>,
    fs_out: Vec<f32>,
    /// The batch's colours as RGBA8 (plain path), one per lane.
    px: [u32; 32],
    batch: Vec<QuadRef<'a>>,
    /// `stamp[q] >> 4 == generation`: quad q of the current tile is in the batch, with the
    /// pixels `stamp[q] & 0xf` (all four for quad batches, the pushed ones for packed
    /// batches).
    stamp: Vec<u32>,
    /// Below 2^28 (the stamps keep 4 bits of pixels).
    generation: u32,
    tile: PixRect,
    stamp_stride: usize,
    /// Some fragment input is a varying: the perspective weights are needed.
    varyings: bool,
    /// The interpolated components the fragment kernel reads: (component index in a
    /// primitive's attribute table, which holds `[v0, v1 - v0, v2 - v0]` per component;
    /// fragment input group of its lanes for the batch's first quad).
    comps: Vec<(u32, u32)>,
    /// The built-in input slots (`gl_FragCoord`, `gl_FrontFacing`, `gl_PointCoord`) and
    /// their slot numbers. Zero slots are not listed: their lanes stay 0.
    builtins: Vec<(InSource, usize)>,
    /// The fragment kernel's depth output slot, if it writes depth.
    depth_slot: Option<usize>,
    /// The fragment kernel reads no other lane of a quad (no derivatives, no implicit level of
    /// detail): a batch may hold covered fragments side by side ([`Lanes`]), not whole quads
    /// with their uncovered lanes.
    can_pack: bool,
    /// The current tile's batches are packed. Chosen per tile from the occupancy of the quads
    /// shaded so far: packing costs more per fragment and pays when quads are mostly empty
    /// (meshes of triangles about a pixel big). Both ways give the same bits.
    packed: bool,
    /// (quads, covered fragments) shaded by this worker in this draw, in quad batches (a worker
    /// that packs stays packed for the draw).
    occupancy: (u64, u64),
    lanes_in: Lanes<'a>,
    /// Hidden-surface removal is possible for this draw: batches may be packed, the depth
    /// test runs before shading and the fragment operations are plain (no blending, no alpha
    /// test, all channels written). A tile is then rasterized and depth-tested whole before
    /// any shading, and only each pixel's last passing fragment, the one whose colour GL
    /// keeps, is shaded.
    can_hide: bool,
    /// The current tile is rasterized that way ([`Hidden`]).
    hiding: bool,
    hidden: Hidden,
    /// Position in the tile's bin of the primitive being rasterized.
    cur: u32,
    pub(crate) shaded: u64,
    pub(crate) written: u64,
}

impl<'a> Worker<'a> {
    pub(crate) fn new(job: &'a RasterJob<'a>) -> Self {
        let fs = &*job.call.kernels.fragment;
        // `draw` checked 1 <= quads <= 8 (the live mask is a u32).
        let quads = fs.quads();
        let lanes = 4 * quads;
        let stamp_stride = job.tile_size as usize / 2;
        let mut comps = Vec::new();
        let mut builtins = Vec::new();
        let slots = job.plan.fs_inputs.iter().zip(&job.plan.varying_at);
        for (j, (&src, &(off, n))) in slots.enumerate() {
            match src {
                // Only the n components the kernel reads (e.g. not a vec3's fourth).
                InSource::Varying { .. } => comps
                    .extend((0..n).map(|c| ((off / 3 + c) as u32, ((4 * j + c) * quads) as u32))),
                InSource::Zero => {}
                _ => builtins.push((src, j)),
            }
        }
        Worker {
            job,
            lanes,
            fs_in: vec![0.0; fs.io().inputs.len() * 4 * lanes],
            fs_out: vec![0.0; fs.io().outputs.len() * 4 * lanes],
            px: [0; 32],
            batch: Vec::with_capacity(quads),
            stamp: vec![0; stamp_stride * stamp_stride],
            generation: 1,
            tile: PixRect {
                x0: 0,
                y0: 0,
                x1: 0,
                y1: 0,
            },
            stamp_stride,
            varyings: job
                .plan
                .fs_inputs
                .iter()
                .any(|s| matches!(s, InSource::Varying { .. })),
            comps,
            builtins,
            depth_slot: if fs.writes_depth() {
                job.plan.fs_depth
            } else {
                None
            },
            can_pack: !fs.needs_quads(),
            can_hide: !fs.needs_quads() && job.early_z && job.ops.is_plain(),
            hiding: false,
            hidden: Hidden {
                // Allocated by the first tile that hides (a worker is made per band of a pass).
                prim: Vec::new(),
                z: Vec::new(),
                mask: Vec::new(),
                count: Vec::new(),
                order: Vec::new(),
                sorted: Vec::new(),
                passed: 0,
                shaded: 0,
                tiles: 0,
                qbox: [0; 4],
            },
            cur: 0,
            packed: false,
            occupancy: (0, 0),
            lanes_in: Lanes {
                x: [0; MAX_LANES],
                y: [0; MAX_LANES],
                z: [0.0; MAX_LANES],
                quad_lane: [0; MAX_LANES],
                len: 0,
                runs: Vec::with_capacity(MAX_LANES),
            },
            shaded: 0,
            written: 0,
        }
    }

    /// Rasterize the primitives of `bin` (indices into `job.prims`, in draw order) clipped to
    /// `tile`, which lies inside `band`.
    pub(crate) fn tile(
        &mut self,
        band: &mut Band<'_>,
        tile: PixRect,
        bin: &[u32],
    ) -> Result<(), KernelError> {
        self.tile = tile;
        self.next_generation();
        // Packed when fewer than 2 of a quad's 4 lanes are covered on average. Measured per
        // frame, all tiles packed against none: the 1M-triangle Phong sphere (1.3 lanes per
        // quad) −9 % instructions, the 20k one (2.9 per quad) +2 %.
        let (quads, frags) = self.occupancy;
        self.packed = self.can_pack && quads > 0 && frags < 2 * quads;
        // Hidden-surface removal pays where fragments hide others (the back of a closed mesh
        // drawn before its front), with primitives big enough for their shaded fragments to
        // make runs of lanes (judged from the first ones' boxes). It stays on while the
        // worker's passing fragments outnumber the shaded ones by 1/8 or more, and every 16th
        // tile tries it again. Phong 20k (about 15 pixels per triangle): −4 % instructions per
        // frame; Phong 1M (under 1): +5 % if it were on.
        let h = &mut self.hidden;
        h.tiles += 1;
        self.hiding = self.can_hide
            && (h.passed < 4096 || h.passed * 8 >= h.shaded * 9 || h.tiles.is_multiple_of(16))
            && {
                // The first primitives' boxes in the tile, 8 pixels each or more on average.
                let boxes = bin.iter().take(8).map(|&i| {
                    let r = self.job.prims.get(i).0.bbox.intersect(tile);
                    if r.is_empty() {
                        0
                    } else {
                        i64::from(r.x1 - r.x0) * i64::from(r.y1 - r.y0)
                    }
                });
                boxes.sum::<i64>() >= 8 * bin.len().min(8) as i64
            };
        if self.hiding {
            let hd = &mut self.hidden;
            if hd.mask.is_empty() {
                let quads = self.stamp_stride * self.stamp_stride;
                hd.prim = vec![0; 4 * quads];
                hd.z = vec![0.0; 4 * quads];
                hd.mask = vec![0; quads];
                hd.order = vec![0; 4 * quads];
                hd.sorted = vec![0; 4 * quads];
            }
            // The masks set by the last hiding tile are all in its box of quads.
            let [x0, y0, x1, y1] = hd.qbox;
            for row in hd.mask.chunks_mut(self.stamp_stride).take(y1).skip(y0) {
                row[x0..x1].fill(0);
            }
            hd.qbox = [usize::MAX, usize::MAX, 0, 0];
        }
        for (k, &i) in bin.iter().enumerate() {
            self.cur = k as u32;
            let pr = self.job.prims.get(i);
            let prim = pr.0;
            let r = prim.bbox.intersect(tile);
            if r.is_empty() {
                continue;
            }
            match &prim.kind {
                PrimKind::Tri(t) => self.triangle(band, pr, t, r)?,
                PrimKind::Point(_) => {
                    for qy in (r.y0 & !1..r.y1).step_by(2) {
                        for qx in (r.x0 & !1..r.x1).step_by(2) {
                            self.emit(band, pr, qx, qy, rect_mask(r, qx, qy))?;
                        }
                    }
                }
                PrimKind::Line(l) => self.line(band, pr, l, r)?,
            }
        }
        if self.hiding {
            return self.shade_hidden(band, bin);
        }
        self.flush(band)
    }

    fn triangle(
        &mut self,
        band: &mut Band<'_>,
        prim: PrimRef<'a>,
        t: &TriSetup,
        r: PixRect,
    ) -> Result<(), KernelError> {
        // Triangles about a pixel big (meshes of a million triangles): the box's candidate
        // pixels lie in one or two quads, tested straight from the edge functions.
        let (ox, oy) = (r.x0 & !1, r.y0 & !1);
        let (nx, ny) = ((r.x1 - ox + 1) >> 1, (r.y1 - oy + 1) >> 1);
        if nx * ny <= 2 {
            for qy in (oy..r.y1).step_by(2) {
                for qx in (ox..r.x1).step_by(2) {
                    let live = rect_mask(r, qx, qy) & edge_mask(t, qx, qy);
                    self.emit(band, prim, qx, qy, live)?;
                }
            }
            return Ok(());
        }
        // Small triangles (the common case of dense meshes): per-quad tests straight away.
        if (r.x1 - r.x0) <= SMALL && (r.y1 - r.y0) <= SMALL {
            return self.quads_of(band, prim, t, r);
        }
        for by in (r.y0 & !(BLOCK - 1)..r.y1).step_by(BLOCK as usize) {
            'block: for bx in (r.x0 & !(BLOCK - 1)..r.x1).step_by(BLOCK as usize) {
                let c = PixRect {
                    x0: bx.max(r.x0),
                    y0: by.max(r.y0),
                    x1: (bx + BLOCK).min(r.x1),
                    y1: (by + BLOCK).min(r.y1),
                };
                // Edge functions are linear: their extremes over the block are at its corners.
                let mut full = true;
                for e in &t.edges {
                    let v = [
                        e.at(c.x0, c.y0),
                        e.at(c.x1 - 1, c.y0),
                        e.at(c.x0, c.y1 - 1),
                        e.at(c.x1 - 1, c.y1 - 1),
                    ];
                    if v.iter().all(|&v| v < 0) {
                        continue 'block;
                    }
                    full &= v.iter().all(|&v| v >= 0);
                }
                if !full {
                    self.quads_of(band, prim, t, c)?;
                    continue;
                }
                for qy in (c.y0 & !1..c.y1).step_by(2) {
                    for qx in (c.x0 & !1..c.x1).step_by(2) {
                        self.emit(band, prim, qx, qy, rect_mask(c, qx, qy))?;
                    }
                }
            }
        }
        Ok(())
    }

    /// The quads of `r` (at most `SMALL` or `BLOCK` pixels square) with per-quad edge tests:
    /// in 32-bit lanes stepped from the rectangle's corner when the edge values there fit
    /// (always, for the small triangles of dense meshes), else from the 64-bit edge functions.
    /// Same coverage either way: integer steps are exact.
    #[inline(always)]
    fn quads_of(
        &mut self,
        band: &mut Band<'_>,
        prim: PrimRef<'a>,
        t: &TriSetup,
        r: PixRect,
    ) -> Result<(), KernelError> {
        let (ox, oy) = (r.x0 & !1, r.y0 & !1);
        let Some(mut rows) = EdgeLanes::new(t, ox, oy, r.x1 - ox, r.y1 - oy) else {
            for qy in (oy..r.y1).step_by(2) {
                for qx in (ox..r.x1).step_by(2) {
                    let live = rect_mask(r, qx, qy) & edge_mask(t, qx, qy);
                    self.emit(band, prim, qx, qy, live)?;
                }
            }
            return Ok(());
        };
        // Quads per row: qx = ox, ox + 2, … < x1 (at most 16 for the callers' 30-pixel squares).
        let n = (r.x1 - ox + 1) / 2;
        if n > 16 {
            for qy in (oy..r.y1).step_by(2) {
                let mut cur = rows.v;
                for qx in (ox..r.x1).step_by(2) {
                    let live = rect_mask(r, qx, qy) & covered4(&cur);
                    self.emit(band, prim, qx, qy, live)?;
                    step(&mut cur, &rows.step_x);
                }
                step(&mut rows.v, &rows.step_y);
            }
            return Ok(());
        }
        // The rectangle's left and right pixel columns, as masks on a row's 4-bit quad masks
        // packed in a word (quad i in bits 4 i..4 i + 4).
        let mut cols = u64::MAX >> (64 - 4 * n);
        if ox < r.x0 {
            cols &= !0b0101;
        }
        if ox + 2 * (n - 1) + 1 >= r.x1 {
            cols &= !(0b1010 << (4 * (n - 1)));
        }
        for qy in (oy..r.y1).step_by(2) {
            // A whole row's coverage first, without branches, then only its covered quads.
            let mut cur = rows.v;
            let mut word = 0u64;
            for i in 0..n {
                word |= u64::from(covered4(&cur)) << (4 * i);
                step(&mut cur, &rows.step_x);
            }
            // The bottom and top pixel rows, the same for the row's quads (`rect_mask`).
            let mut rows_in = 0b1111u64;
            if qy < r.y0 {
                rows_in &= 0b1100;
            }
            if qy + 1 >= r.y1 {
                rows_in &= 0b0011;
            }
            word &= cols & (rows_in * 0x1111_1111_1111_1111);
            while word != 0 {
                let i = word.trailing_zeros() / 4;
                let live = (word >> (4 * i)) as u32 & 0xf;
                word &= !(0xf << (4 * i));
                self.emit(band, prim, ox + 2 * i as i32, qy, live)?;
            }
            step(&mut rows.v, &rows.step_y);
        }
        Ok(())
    }

    fn line(
        &mut self,
        band: &mut Band<'_>,
        prim: PrimRef<'a>,
        l: &LineSetup,
        r: PixRect,
    ) -> Result<(), KernelError> {
        // Visit only the quads along the line: per pair of major columns, the minor span
        // both columns cover.
        let (maj, min) = if l.x_major {
            ((r.x0, r.x1), (r.y0, r.y1))
        } else {
            ((r.y0, r.y1), (r.x0, r.x1))
        };
        for qm in (maj.0 & !1..maj.1).step_by(2) {
            let a = l.minor_start(qm.max(l.major_range.0));
            let b = l.minor_start((qm + 1).min(l.major_range.1 - 1));
            let lo = a.min(b).max(min.0);
            let hi = (a.max(b) + l.width).min(min.1);
            for qn in (lo & !1..hi).step_by(2) {
                let (qx, qy) = if l.x_major { (qm, qn) } else { (qn, qm) };
                let mut live = rect_mask(r, qx, qy);
                for i in 0..4 {
                    if !line_covers(l, qx + (i & 1), qy + (i >> 1)) {
                        live &= !(1 << i);
                    }
                }
                self.emit(band, prim, qx, qy, live)?;
            }
        }
        Ok(())
    }

    fn next_generation(&mut self) {
        self.generation += 1;
        if self.generation == 1 << 28 {
            self.stamp.fill(0);
            self.generation = 1;
        }
    }

    /// A covered quad: early-Z, then into the batch (flushing first if it is already there).
    #[inline(always)]
    fn emit(
        &mut self,
        band: &mut Band<'_>,
        prim: PrimRef<'a>,
        qx: i32,
        qy: i32,
        mut live: u32,
    ) -> Result<(), KernelError> {
        if live == 0 {
            return Ok(());
        }
        // Tiles start at even coordinates and contain the quad: the offsets are even, >= 0.
        let (sx, sy) = ((qx - self.tile.x0) as usize, (qy - self.tile.y0) as usize);
        let q = (sy >> 1) * self.stamp_stride + (sx >> 1);
        if self.hiding {
            self.hide(band, prim.0, qx, qy, q, live);
            return Ok(());
        }
        // Quad batches flush when the quad is in the batch; packed ones only when one of its
        // pixels is (tiny triangles that share a quad rarely share a pixel).
        let s = self.stamp[q];
        let need = if self.packed { live } else { 0xf };
        if s >> 4 == self.generation && s & need != 0 {
            self.flush(band)?;
        }
        let job = self.job;
        let z = quad_depth(prim.0, qx, qy);
        if job.early_z {
            live &= job
                .ops
                .depth_pass4(z, stored_depth(band, job.fb_width, qx, qy, live));
            if live == 0 {
                return Ok(());
            }
        }
        if self.packed {
            let zs = z.to_array();
            self.lanes_in.start_run(prim);
            // The pixels of this quad pushed since the last flush.
            let mut pushed = 0;
            while live != 0 {
                let i = live.trailing_zeros();
                live &= live - 1;
                pushed |= 1 << i;
                let (x, y) = (qx + (i as i32 & 1), qy + (i as i32 >> 1));
                let l = self.lanes_in.len;
                self.lanes_in.put(l, x, y, zs[i as usize], i as u8);
                if l + 1 == self.lanes {
                    self.flush(band)?;
                    pushed = 0;
                    if live != 0 {
                        self.lanes_in.start_run(prim);
                    }
                }
            }
            let s = self.stamp[q];
            let old = if s >> 4 == self.generation {
                s & 0xf
            } else {
                0
            };
            self.stamp[q] = self.generation << 4 | old | pushed;
            return Ok(());
        }
        self.stamp[q] = self.generation << 4 | 0xf;
        self.batch.push(QuadRef {
            x: qx,
            y: qy,
            live,
            z,
            prim,
        });
        if self.batch.len() * 4 == self.lanes {
            self.flush(band)?;
        }
        Ok(())
    }

    /// Hidden-surface removal, first pass: the depth test (and depth write) of a covered quad
    /// of the current primitive, which becomes its passing pixels' last fragment.
    #[inline(always)]
    fn hide(&mut self, band: &mut Band<'_>, prim: &Prim, qx: i32, qy: i32, q: usize, live: u32) {
        let job = self.job;
        let w = job.fb_width;
        let z = quad_depth(prim, qx, qy);
        let live = live & job.ops.depth_pass4(z, stored_depth(band, w, qx, qy, live));
        if live == 0 {
            return;
        }
        let n = live4(live);
        self.written += n;
        self.hidden.passed += n;
        let (zs, zc) = (z.to_array(), z.clamp01().to_array());
        let writes = job.ops.writes_depth();
        let at0 = (qy - band.y0) as usize * w + qx as usize;
        // The quad's pixels in the tile: rows of 2 stamp_stride pixels.
        let stride = 2 * self.stamp_stride;
        let p0 = (qy - self.tile.y0) as usize * stride + (qx - self.tile.x0) as usize;
        let mut m = live;
        while m != 0 {
            let i = m.trailing_zeros() as usize;
            m &= m - 1;
            if writes && let Some(d) = band.depth.get_mut(at0 + (i >> 1) * w + (i & 1)) {
                *d = zc[i];
            }
            let p = p0 + (i >> 1) * stride + (i & 1);
            self.hidden.prim[p] = self.cur;
            self.hidden.z[p] = zs[i];
        }
        self.hidden.mask[q] |= live as u8;
        let (bx, by) = (
            (qx - self.tile.x0) as usize >> 1,
            (qy - self.tile.y0) as usize >> 1,
        );
        let b = &mut self.hidden.qbox;
        *b = [
            b[0].min(bx),
            b[1].min(by),
            b[2].max(bx + 1),
            b[3].max(by + 1),
        ];
    }

    /// Hidden-surface removal, second pass: shade each pixel's last passing fragment, in
    /// packed batches (the same lanes, with the same operations, as without removal), grouped
    /// by primitive in draw order.
    fn shade_hidden(&mut self, band: &mut Band<'_>, bin: &[u32]) -> Result<(), KernelError> {
        let tile = self.tile;
        let stride = self.stamp_stride;
        let row_px = 2 * stride;
        let hd = &mut self.hidden;
        hd.count.clear();
        hd.count.resize(bin.len() + 1, 0);
        let n = sort_winners(
            &hd.prim,
            &hd.mask,
            stride,
            hd.qbox,
            &mut hd.count,
            &mut hd.order,
            &mut hd.sorted,
        );
        self.hidden.shaded += n as u64;
        // The fragments were counted as written when they passed the depth test.
        let written = self.written;
        // Primitive k's winners are `sorted[count[k - 1]..count[k]]`.
        let mut j = 0;
        for (k, &i) in bin.iter().enumerate() {
            let end = self.hidden.count[k] as usize;
            if j == end {
                continue;
            }
            let pr = self.job.prims.get(i);
            self.lanes_in.start_run(pr);
            while j < end {
                let at = self.hidden.sorted[j];
                j += 1;
                let (sx, sy) = ((at & 0xffff) as usize, (at >> 16) as usize);
                let z = self.hidden.z[sy * row_px + sx];
                let l = self.lanes_in.len;
                let (x, y) = (tile.x0 + sx as i32, tile.y0 + sy as i32);
                self.lanes_in
                    .put(l, x, y, z, ((sy & 1) << 1 | (sx & 1)) as u8);
                if l + 1 == self.lanes {
                    self.flush_lanes(band)?;
                    if j < end {
                        self.lanes_in.start_run(pr);
                    }
                }
            }
        }
        self.flush_lanes(band)?;
        self.written = written;
        Ok(())
    }

    /// Interpolate, shade and write the batched quads.
    #[inline(never)]
    fn flush(&mut self, band: &mut Band<'_>) -> Result<(), KernelError> {
        if self.lanes_in.len > 0 {
            return self.flush_lanes(band);
        }
        if self.batch.is_empty() {
            return Ok(());
        }
        let job = self.job;
        let lanes = self.lanes;
        let mut live_mask = 0u32;
        // Views of the SoA buffers as 4-lane groups (`lanes` is a multiple of 4): one bounds
        // check per 4-lane store or load instead of a range check.
        let quads = lanes / 4;
        let (fs_in, _) = self.fs_in.as_chunks_mut::<4>();
        let n = self.batch.len();
        // Per run of consecutive quads of one primitive (most of a batch, for meshes of small
        // triangles): its planes and its varyings' table values are loaded and splatted once
        // per run, and a varying component's lanes for the run are contiguous in `fs_in`.
        // (`f32x4`: explicit vector operations, which LLVM does not re-vectorise across quads.)
        let mut p1 = [f32x4::ZERO; MAX_QUADS];
        let mut p2 = [f32x4::ZERO; MAX_QUADS];
        let mut inv_w = [f32x4::ZERO; MAX_QUADS];
        let mut point = [[F4::splat(0.0); 2]; MAX_QUADS];
        let mut q0 = 0;
        while q0 < n {
            let (prim, arena) = self.batch[q0].prim;
            let q1 = q0
                + 1
                + self.batch[q0 + 1..]
                    .iter()
                    .take_while(|b| std::ptr::eq(b.prim.0, prim))
                    .count();
            let run = &self.batch[q0..q1];
            if let PrimKind::Tri(t) = &prim.kind {
                let s = Planes4::new(&t.s);
                let (a, b) = (Planes4::new(&t.q1), Planes4::new(&t.q2));
                for (q, quad) in (q0..).zip(run) {
                    let (fx, fy) = ((quad.x - t.ref_px.0) as f32, (quad.y - t.ref_px.1) as f32);
                    let (x, y) = (f32x4::splat(fx) + LANES_DX, f32x4::splat(fy) + LANES_DY);
                    let sw = s.at(x, y);
                    inv_w[q] = sw;
                    if self.varyings {
                        let inv_s = f32x4::ONE / sw;
                        p1[q] = a.at(x, y) * inv_s;
                        p2[q] = b.at(x, y) * inv_s;
                    }
                }
            } else {
                for (q, quad) in (q0..).zip(run) {
                    let w = other_weights(prim, quad.x, quad.y).0;
                    p1[q] = f32x4::new(w.p1.to_array());
                    p2[q] = f32x4::new(w.p2.to_array());
                    inv_w[q] = f32x4::new(w.inv_w.to_array());
                    point[q] = w.point;
                }
            }
            if !self.comps.is_empty() {
                let t = attr_table(arena, prim, job.plan.attr_floats);
                let (p1, p2) = (&p1[q0..q1], &p2[q0..q1]);
                // Runs are short (a 4-quad batch of a mesh's triangles): unrolled per length.
                match q1 - q0 {
                    1 => lerp_run::<1>(fs_in, &self.comps, t, (p1, p2), q0, None),
                    2 => lerp_run::<2>(fs_in, &self.comps, t, (p1, p2), q0, None),
                    3 => lerp_run::<3>(fs_in, &self.comps, t, (p1, p2), q0, None),
                    4 => lerp_run::<4>(fs_in, &self.comps, t, (p1, p2), q0, None),
                    _ => {
                        for &(k, g) in &self.comps {
                            let [v0, d1, d2] = t[k as usize];
                            let (v0, d1, d2) =
                                (f32x4::splat(v0), f32x4::splat(d1), f32x4::splat(d2));
                            let g = g as usize;
                            let dst = fs_in[g + q0..g + q1].iter_mut();
                            for ((dst, &a), &b) in dst.zip(p1).zip(p2) {
                                // `v0 + p1 d1 + p2 d2`, in this order (exact for constant
                                // varyings).
                                *dst = (v0 + a * d1 + b * d2).to_array();
                            }
                        }
                    }
                }
            }
            q0 = q1;
        }
        let frags: u64 = self.batch.iter().map(|b| live4(b.live)).sum();
        self.shaded += frags;
        self.occupancy.0 += n as u64;
        self.occupancy.1 += frags;
        for (q, quad) in self.batch.iter().enumerate() {
            live_mask |= quad.live << (4 * q);
            for &(src, j) in &self.builtins {
                let at = j * 4 * quads + q;
                let v = match src {
                    // GLSL 1.10 §7.2: window x, y of the pixel centre, depth, 1/w.
                    InSource::FragCoord => {
                        let (x, y) = lanes_xy(quad.x as f32 + 0.5, quad.y as f32 + 0.5);
                        [x, y, quad.z, F4::new(inv_w[q].to_array())]
                    }
                    InSource::FrontFacing => [
                        F4::splat(if quad.prim.0.front { 1.0 } else { 0.0 }),
                        F4::splat(0.0),
                        F4::splat(0.0),
                        F4::splat(0.0),
                    ],
                    InSource::PointCoord => {
                        [point[q][0], point[q][1], F4::splat(0.0), F4::splat(0.0)]
                    }
                    // Varyings are in `comps`; zero slots stay as `new` wrote them.
                    InSource::Varying { .. } | InSource::Zero => continue,
                };
                for (c, v) in v.into_iter().enumerate() {
                    fs_in[at + c * quads] = v.to_array();
                }
            }
        }
        let fs = &*job.call.kernels.fragment;
        let survivors =
            fs.run(&job.call.env, &self.fs_in, &mut self.fs_out, live_mask)? & live_mask;
        let depth_slot = self.depth_slot;
        let (out, _) = self.fs_out.as_chunks::<4>();
        let w = job.fb_width;
        let plain = job.ops.is_plain();
        let pairs = plain && w.is_multiple_of(2);
        let color_base = job.plan.fs_color.map(|s| s * 4 * quads);
        if plain {
            // All lanes' colours at once: one contiguous run of `lanes` floats per channel.
            let px = &mut self.px[..lanes];
            match job.plan.fs_color {
                Some(s) => {
                    let ch = |c: usize| &self.fs_out[(s * 4 + c) * lanes..][..lanes];
                    pack_lanes(ch(0), ch(1), ch(2), ch(3), px);
                }
                // A shader that writes no colour leaves it undefined (GLSL 1.10 §7.2).
                None => px.fill(u32::from_le_bytes([0, 0, 0, 255])),
            }
        }
        for (q, quad) in self.batch.iter().enumerate() {
            let mask = (survivors >> (4 * q)) & 0xf;
            if mask == 0 {
                continue;
            }
            // Output slot s, component c of this quad: group `(4 s + c) quads + q`.
            let lane4 = |g: usize| F4::new(out[g + q]);
            let z = match depth_slot {
                Some(s) => lane4(s * 4 * quads),
                None => quad.z,
            };
            let x = quad.x as usize;
            let row0 = (quad.y - band.y0) as usize * w;
            if pairs {
                // An even width and an even x: the quad's rows are pixel pairs `p0` and
                // `p0 + w / 2` of the band seen two pixels at a time.
                let p0 = (row0 + x) / 2;
                let (cp, _) = band.color.as_chunks_mut::<2>();
                let (dp, _) = band.depth.as_chunks_mut::<2>();
                if let (Ok([c0, c1]), Ok([d0, d1])) = (
                    cp.get_disjoint_mut([p0, p0 + w / 2]),
                    dp.get_disjoint_mut([p0, p0 + w / 2]),
                ) {
                    let (px, _) = self.px.as_chunks::<4>();
                    self.written +=
                        job.ops
                            .plain_quad(px[q], z, mask, [c0, c1], [d0, d1], job.early_z);
                    continue;
                }
            } else if plain {
                // Both rows hold two pixels from x on (the second may be the next row's first
                // pixel when x + 1 is the right edge: that lane is not live and not touched).
                let (lo_c, hi_c) = band.color.split_at_mut(row0 + w);
                let (lo_d, hi_d) = band.depth.split_at_mut(row0 + w);
                let rows = (
                    lo_c[row0 + x..].first_chunk_mut::<2>(),
                    hi_c.get_mut(x..).and_then(|r| r.first_chunk_mut::<2>()),
                    lo_d[row0 + x..].first_chunk_mut::<2>(),
                    hi_d.get_mut(x..).and_then(|r| r.first_chunk_mut::<2>()),
                );
                if let (Some(c0), Some(c1), Some(d0), Some(d1)) = rows {
                    let p = &self.px[4 * q..4 * q + 4];
                    let px = [p[0], p[1], p[2], p[3]];
                    self.written +=
                        job.ops
                            .plain_quad(px, z, mask, [c0, c1], [d0, d1], job.early_z);
                    continue;
                }
            }
            let color = match color_base {
                Some(g) => [
                    lane4(g),
                    lane4(g + quads),
                    lane4(g + 2 * quads),
                    lane4(g + 3 * quads),
                ],
                // A shader that writes no colour leaves it undefined (GLSL 1.10 §7.2).
                None => [
                    F4::splat(0.0),
                    F4::splat(0.0),
                    F4::splat(0.0),
                    F4::splat(1.0),
                ],
            };
            self.written += write_quad(job, band, quad.x, quad.y, &color, z, mask);
        }
        self.batch.clear();
        self.next_generation();
        Ok(())
    }
}

impl Worker<'_> {
    /// Interpolate, shade and write a packed batch ([`Lanes`]). Every lane gets the same
    /// operations, in the same order, as in a quad batch: the images are the same bits.
    #[inline(never)]
    fn flush_lanes(&mut self, band: &mut Band<'_>) -> Result<(), KernelError> {
        let n = self.lanes_in.len;
        if n == 0 {
            return Ok(());
        }
        let job = self.job;
        let lanes = self.lanes;
        let quads = lanes / 4;
        let li = &mut self.lanes_in;
        // The unused lanes repeat the last fragment: defined inputs, and they are not live.
        for l in n..lanes {
            li.x[l] = li.x[n - 1];
            li.y[l] = li.y[n - 1];
            li.z[l] = li.z[n - 1];
            li.quad_lane[l] = li.quad_lane[n - 1];
        }
        let li = &self.lanes_in;
        let live_mask = u32::MAX >> (32 - n);
        self.shaded += n as u64;
        let (fs_in, _) = self.fs_in.as_chunks_mut::<4>();
        // Per 4-lane group: perspective weights, 1/w, facing and point coordinates.
        let mut p1 = [f32x4::ZERO; MAX_QUADS];
        let mut p2 = [f32x4::ZERO; MAX_QUADS];
        let mut inv_w = [[0.0f32; 4]; MAX_QUADS];
        let mut front = [[0.0f32; 4]; MAX_QUADS];
        let mut point = [[[0.0f32; 4]; 2]; MAX_QUADS];
        for (k, &(l0, (prim, arena))) in li.runs.iter().enumerate() {
            let l1 = li.runs.get(k + 1).map_or(lanes, |r| r.0);
            // Groups g0..g1 hold the run. They are written whole, in run order: the next run
            // rewrites its lanes of the last one, and only the first one, when the previous
            // run ends inside it, is blended (`first` selects the run's lanes there).
            let (g0, g1) = (l0 / 4, l1.div_ceil(4));
            let first = (l0 % 4 != 0).then(|| {
                f32x4::new(std::array::from_fn(|i| {
                    if i >= l0 % 4 {
                        f32::from_bits(u32::MAX)
                    } else {
                        0.0
                    }
                }))
            });
            let put = |dst: &mut [f32; 4], v: f32x4, g: usize| {
                *dst = match first {
                    Some(m) if g == g0 => m.blend(v, f32x4::new(*dst)),
                    _ => v,
                }
                .to_array();
            };
            if let PrimKind::Tri(t) = &prim.kind {
                let s = Planes4::new(&t.s);
                let (pa, pb) = (Planes4::new(&t.q1), Planes4::new(&t.q2));
                for g in g0..g1 {
                    let at = |v: &[i32; MAX_LANES], r: i32| {
                        f32x4::new(std::array::from_fn(|i| (v[4 * g + i] - r) as f32))
                    };
                    let (x, y) = (at(&li.x, t.ref_px.0), at(&li.y, t.ref_px.1));
                    let sw = s.at(x, y);
                    put(&mut inv_w[g], sw, g);
                    if self.varyings {
                        // Whole groups: only `fs_in` keeps the previous run's lanes.
                        let inv_s = f32x4::ONE / sw;
                        p1[g] = pa.at(x, y) * inv_s;
                        p2[g] = pb.at(x, y) * inv_s;
                    }
                }
            } else {
                for l in l0..l1 {
                    let i = usize::from(li.quad_lane[l]);
                    let (qx, qy) = (li.x[l] - (i as i32 & 1), li.y[l] - (i as i32 >> 1));
                    let w = other_weights(prim, qx, qy).0;
                    let (g, j) = (l / 4, l % 4);
                    p1[g].as_array_mut()[j] = w.p1.to_array()[i];
                    p2[g].as_array_mut()[j] = w.p2.to_array()[i];
                    inv_w[g][j] = w.inv_w.to_array()[i];
                    point[g][0][j] = w.point[0].to_array()[i];
                    point[g][1][j] = w.point[1].to_array()[i];
                }
            }
            let facing = if prim.front { f32x4::ONE } else { f32x4::ZERO };
            for (g, f) in front.iter_mut().enumerate().take(g1).skip(g0) {
                put(f, facing, g);
            }
            if !self.comps.is_empty() {
                let t = attr_table(arena, prim, job.plan.attr_floats);
                let (p1, p2) = (&p1[g0..g1], &p2[g0..g1]);
                let comps = &self.comps;
                // 1 group: triangles about a pixel big; up to 4: a batch of 16 lanes.
                match g1 - g0 {
                    1 => lerp_run::<1>(fs_in, comps, t, (p1, p2), g0, first),
                    2 => lerp_run::<2>(fs_in, comps, t, (p1, p2), g0, first),
                    3 => lerp_run::<3>(fs_in, comps, t, (p1, p2), g0, first),
                    4 => lerp_run::<4>(fs_in, comps, t, (p1, p2), g0, first),
                    _ => {
                        for &(k, c) in comps {
                            let [v0, d1, d2] = t[k as usize];
                            let (v0, d1, d2) =
                                (f32x4::splat(v0), f32x4::splat(d1), f32x4::splat(d2));
                            let c = c as usize;
                            let dst = &mut fs_in[c + g0..c + g1];
                            // `v0 + p1 d1 + p2 d2`, in this order, as for quads.
                            let at = |g: usize| v0 + p1[g] * d1 + p2[g] * d2;
                            let (head, rest) = dst.split_at_mut(1);
                            put(&mut head[0], at(0), g0);
                            for (g, d) in (1..).zip(rest) {
                                *d = at(g).to_array();
                            }
                        }
                    }
                }
            }
        }
        for &(src, j) in &self.builtins {
            for g in 0..quads {
                let lane = |v: &[i32; MAX_LANES]| -> [f32; 4] {
                    std::array::from_fn(|i| v[4 * g + i] as f32 + 0.5)
                };
                let v = match src {
                    // GLSL 1.10 §7.2: window x, y of the pixel centre, depth, 1/w.
                    InSource::FragCoord => [
                        lane(&li.x),
                        lane(&li.y),
                        std::array::from_fn(|i| li.z[4 * g + i]),
                        inv_w[g],
                    ],
                    InSource::FrontFacing => [front[g], [0.0; 4], [0.0; 4], [0.0; 4]],
                    InSource::PointCoord => [point[g][0], point[g][1], [0.0; 4], [0.0; 4]],
                    InSource::Varying { .. } | InSource::Zero => continue,
                };
                for (c, v) in v.into_iter().enumerate() {
                    fs_in[(4 * j + c) * quads + g] = v;
                }
            }
        }
        let fs = &*job.call.kernels.fragment;
        let survivors =
            fs.run(&job.call.env, &self.fs_in, &mut self.fs_out, live_mask)? & live_mask;
        let w = job.fb_width;
        let plain = job.ops.is_plain();
        let color = job.plan.fs_color;
        let ch = |c: usize, s: usize| &self.fs_out[(s * 4 + c) * lanes..][..lanes];
        if plain {
            let px = &mut self.px[..lanes];
            match color {
                Some(s) => pack_lanes(ch(0, s), ch(1, s), ch(2, s), ch(3, s), px),
                // A shader that writes no colour leaves it undefined (GLSL 1.10 §7.2).
                None => px.fill(u32::from_le_bytes([0, 0, 0, 255])),
            }
        }
        // Locals, so that the loop keeps the state in registers.
        let (ops, early_z, depth_slot) = (job.ops, job.early_z, self.depth_slot);
        let mut live = survivors;
        if self.hiding {
            // Hidden-surface removal tested and wrote the depth (plain operations): the
            // colours are all that is left.
            while live != 0 {
                let l = live.trailing_zeros() as usize;
                live &= live - 1;
                let at = (li.y[l] - band.y0) as usize * w + li.x[l] as usize;
                if let Some(px) = band.color.get_mut(at) {
                    *px = self.px[l].to_le_bytes();
                }
            }
        }
        while live != 0 {
            let l = live.trailing_zeros() as usize;
            live &= live - 1;
            let z = match depth_slot {
                Some(s) => ch(0, s)[l],
                None => li.z[l],
            };
            let at = (li.y[l] - band.y0) as usize * w + li.x[l] as usize;
            let (Some(px), Some(d)) = (band.color.get_mut(at), band.depth.get_mut(at)) else {
                continue;
            };
            self.written += if plain {
                ops.plain_lane(self.px[l], z, px, d, early_z)
            } else {
                let rgba = match color {
                    Some(s) => [ch(0, s)[l], ch(1, s)[l], ch(2, s)[l], ch(3, s)[l]],
                    None => [0.0, 0.0, 0.0, 1.0],
                };
                u64::from(ops.apply(rgba, z, px, d, early_z))
            };
        }
        self.lanes_in.len = 0;
        self.lanes_in.runs.clear();
        self.next_generation();
        Ok(())
    }
}

/// Per tile, for hidden-surface removal: each pixel's last fragment that passed the depth test
/// (its primitive and depth), and per quad the pixels that have one.
struct Hidden {
    /// Per pixel of the tile (rows of `2 stamp_stride`): the fragment's primitive (position
    /// in the bin) and depth.
    prim: Vec<u32>,
    z: Vec<f32>,
    mask: Vec<u8>,
    /// Scratch for the second pass: winners per primitive (then the end of each one's
    /// slots), the winners' tile coordinates `y << 16 | x` in scan order, then by primitive.
    count: Vec<u32>,
    order: Vec<u32>,
    sorted: Vec<u32>,
    /// Fragments that passed the depth test and fragments shaded by this worker (one band of
    /// a pass).
    passed: u64,
    shaded: u64,
    /// The quads with a mask set: `[x0, y0, x1, y1)` in the tile's quads.
    qbox: [usize; 4],
    /// Tiles started by this worker.
    tiles: u64,
}

/// A packed batch: covered fragments side by side, in the order they were emitted (so never
/// the same pixel twice: a quad already in the batch flushes it first, as for quads).
struct Lanes<'a> {
    /// Per lane: window x, y, depth and the lane's place in its quad (0..4).
    x: [i32; MAX_LANES],
    y: [i32; MAX_LANES],
    z: [f32; MAX_LANES],
    quad_lane: [u8; MAX_LANES],
    len: usize,
    /// `(first lane, primitive)`: lanes from the first up to the next run's are the
    /// primitive's.
    runs: Vec<(usize, PrimRef<'a>)>,
}

impl<'a> Lanes<'a> {
    /// The next lanes are `prim`'s.
    #[inline(always)]
    fn start_run(&mut self, prim: PrimRef<'a>) {
        if self
            .runs
            .last()
            .is_none_or(|r| !std::ptr::eq(r.1.0, prim.0))
        {
            self.runs.push((self.len, prim));
        }
    }

    /// Lane `l` (`self.len`) of the current run.
    #[inline(always)]
    fn put(&mut self, l: usize, x: i32, y: i32, z: f32, quad_lane: u8) {
        self.x[l] = x;
        self.y[l] = y;
        self.z[l] = z;
        self.quad_lane[l] = quad_lane;
        self.len = l + 1;
    }
}

/// The varying components of a run of `N` 4-lane groups of one primitive from its attribute
/// table `t`: lanes `v0 + p1 d1 + p2 d2`, in this order (exact for constant varyings), into
/// the groups `g + g0..g + g0 + N` of each component's first group `g`. With `first`, the
/// first group only takes the lanes `first` selects (a packed run that starts inside it).
#[inline(always)]
fn lerp_run<const N: usize>(
    fs_in: &mut [[f32; 4]],
    comps: &[(u32, u32)],
    t: &[[f32; 3]],
    (p1, p2): (&[f32x4], &[f32x4]),
    g0: usize,
    first: Option<f32x4>,
) {
    // The callers pass runs of N groups of a batch, whose groups `fs_in` holds: the `else`
    // branches are not taken (they replace a panicking index check).
    let (Some(p1), Some(p2)) = (p1.first_chunk::<N>(), p2.first_chunk::<N>()) else {
        debug_assert!(false, "a run of {N} groups");
        return;
    };
    for &(k, g) in comps {
        let [v0, d1, d2] = t[k as usize];
        let (v0, d1, d2) = (f32x4::splat(v0), f32x4::splat(d1), f32x4::splat(d2));
        let Some(dst) = fs_in[g as usize + g0..].first_chunk_mut::<N>() else {
            debug_assert!(false, "component groups of {N} groups");
            return;
        };
        let at = |i: usize| v0 + p1[i] * d1 + p2[i] * d2;
        dst[0] = match first {
            Some(m) => m.blend(at(0), f32x4::new(dst[0])),
            None => at(0),
        }
        .to_array();
        for (i, d) in dst.iter_mut().enumerate().skip(1) {
            *d = at(i).to_array();
        }
    }
}

/// The pixels of a tile that have a last passing fragment ([`Hidden`]), as `y << 16 | x` in
/// `sorted[..n]` grouped by the fragment's primitive in bin order (a counting sort: then
/// primitive k's are `sorted[count[k - 1]..count[k]]`), and n. `mask` has `stride` quads per
/// row and is 0 outside the box of quads `[x0, y0, x1, y1)`, the pixel arrays have `2 stride`
/// pixels per row; `count` is zeroed, one longer than the bin.
fn sort_winners(
    prim: &[u32],
    mask: &[u8],
    stride: usize,
    [x0, y0, x1, y1]: [usize; 4],
    count: &mut [u32],
    order: &mut [u32],
    sorted: &mut [u32],
) -> usize {
    let row_px = 2 * stride;
    let mut n = 0;
    for (qy, masks) in mask.chunks(stride).enumerate().take(y1).skip(y0) {
        for (qx, &m) in masks.iter().enumerate().take(x1).skip(x0) {
            let mut m = u32::from(m);
            while m != 0 {
                let i = m.trailing_zeros() as usize;
                m &= m - 1;
                let (sx, sy) = (2 * qx + (i & 1), 2 * qy + (i >> 1));
                count[prim[sy * row_px + sx] as usize + 1] += 1;
                order[n] = (sy << 16 | sx) as u32;
                n += 1;
            }
        }
    }
    for k in 1..count.len() {
        count[k] += count[k - 1];
    }
    for &at in &order[..n] {
        let p = (at >> 16) as usize * row_px + (at & 0xffff) as usize;
        let slot = &mut count[prim[p] as usize];
        sorted[*slot as usize] = at;
        *slot += 1;
    }
    n
}

/// The stored depths of the quad at (qx, qy) of `band` (`w` pixels wide). Lane 0's pixel;
/// lane i is (i & 1) to the right and (i >> 1) rows up. Lanes past the framebuffer's right
/// edge are not live: what they read (the next row's first pixel, still in the band) is masked
/// off.
#[inline(always)]
fn stored_depth(band: &Band<'_>, w: usize, qx: i32, qy: i32, live: u32) -> F4 {
    let at0 = (qy - band.y0) as usize * w + qx as usize;
    let d = &*band.depth;
    match d.get(at0..at0 + w + 2) {
        Some(r) => F4::new([r[0], r[1], r[w], r[w + 1]]),
        // The band's last row or pixel: read the live lanes only.
        None => {
            let at = |i: usize| at0 + (i >> 1) * w + (i & 1);
            let get = |i: usize| if live & (1 << i) != 0 { d[at(i)] } else { 0.0 };
            F4::new([get(0), get(1), get(2), get(3)])
        }
    }
}

/// A primitive's attribute table in its arena: `[v0, v1 - v0, v2 - v0]` per interpolated
/// component.
#[inline(always)]
fn attr_table<'t>(arena: &'t [f32], prim: &Prim, floats: usize) -> &'t [[f32; 3]] {
    let t = arena
        .get(prim.attrs as usize..)
        .and_then(|t| t.get(..floats))
        .expect("the arena holds the primitive's attribute table");
    t.as_chunks::<3>().0
}

/// The per-fragment operations of a quad in general (blending, alpha test, masks, a quad at
/// the band's last row or pixel). Kept out of line: the plain path stays small.
#[inline(never)]
fn write_quad(
    job: &RasterJob<'_>,
    band: &mut Band<'_>,
    qx: i32,
    qy: i32,
    color: &[F4; 4],
    z: F4,
    mask: u32,
) -> u64 {
    // The quad's two rows; lanes past the framebuffer edge are never live, so the rows are
    // cut to what exists.
    let w = job.fb_width;
    let x = qx as usize;
    let row0 = (qy - band.y0) as usize * w;
    let n = 2.min(w - x);
    let (lo_c, hi_c) = band.color.split_at_mut(row0 + w);
    let (lo_d, hi_d) = band.depth.split_at_mut(row0 + w);
    let (r1c, r1d): (&mut [[u8; 4]], &mut [f32]) = if mask & 0b1100 != 0 {
        (&mut hi_c[x..x + n], &mut hi_d[x..x + n])
    } else {
        (&mut [], &mut [])
    };
    let qo = QuadOut {
        color: color.map(F4::to_array),
        z: z.to_array(),
        mask,
    };
    job.ops.apply_quad(
        &qo,
        [&mut lo_c[row0 + x..row0 + x + n], r1c],
        [&mut lo_d[row0 + x..row0 + x + n], r1d],
        job.early_z,
    )
}

/// Lanes of the quad at (qx, qy) inside `r`.
#[inline]
fn rect_mask(r: PixRect, qx: i32, qy: i32) -> u32 {
    let mut m = 0b1111;
    if qx < r.x0 {
        m &= 0b1010;
    }
    if qx + 1 >= r.x1 {
        m &= 0b0101;
    }
    if qy < r.y0 {
        m &= 0b1100;
    }
    if qy + 1 >= r.y1 {
        m &= 0b0011;
    }
    m
}

/// Four i32 lanes (one per pixel of a quad), in one SSE register (`wide`: safe SIMD).
#[derive(Clone, Copy)]
struct I4(wide::i32x4);

impl I4 {
    #[inline(always)]
    fn new(a: [i32; 4]) -> I4 {
        I4(wide::i32x4::new(a))
    }
    #[inline(always)]
    fn add(self, o: I4) -> I4 {
        I4(self.0 + o.0)
    }
    #[inline(always)]
    fn or(self, o: I4) -> I4 {
        I4(self.0 | o.0)
    }
    /// Bit i set where lane i is negative.
    #[inline(always)]
    fn negative(self) -> u32 {
        self.0.move_mask() as u32
    }
}

/// The three edge functions of a triangle on the four pixels of the quad at a rectangle's
/// corner (a pixel is inside iff all three are >= 0: the threshold is in `Edge::c`), with their steps to
/// the next quad right and up. Only built when no value over the rectangle can leave i32.
struct EdgeLanes {
    v: [I4; 3],
    step_x: [I4; 3],
    step_y: [I4; 3],
}

impl EdgeLanes {
    /// Edge lanes for quads from (ox, oy) over `w` x `h` pixels, or `None` if some value
    /// might not fit in an i32 (huge triangles' far edges: the 64-bit path takes those).
    #[inline(always)]
    fn new(t: &TriSetup, ox: i32, oy: i32, w: i32, h: i32) -> Option<EdgeLanes> {
        let mut v = [I4::new([0; 4]); 3];
        let mut step_x = v;
        let mut step_y = v;
        // Every value computed (the steps past the last quad of a row or column included) is
        // base + i a + j b with 0 <= i <= w + 2, 0 <= j <= h + 2.
        let (w, h) = (i64::from(w) + 2, i64::from(h) + 2);
        for (k, e) in t.edges.iter().enumerate() {
            let base = e.at(ox, oy);
            let reach = base.abs() + e.a.abs() * w + e.b.abs() * h;
            if reach > i64::from(i32::MAX) {
                return None;
            }
            // Each of these is at most `reach` in magnitude.
            let (b0, a, b) = (base as i32, e.a as i32, e.b as i32);
            v[k] = I4::new([b0, b0 + a, b0 + b, b0 + a + b]);
            step_x[k] = I4::new([2 * a; 4]);
            step_y[k] = I4::new([2 * b; 4]);
        }
        Some(EdgeLanes { v, step_x, step_y })
    }
}

/// The three edges' lanes moved by one quad (`d`: a row's or a column's step).
#[inline(always)]
fn step(v: &mut [I4; 3], d: &[I4; 3]) {
    for (v, &d) in v.iter_mut().zip(d) {
        *v = v.add(d);
    }
}

/// Lanes inside all three edges: those where no edge value is negative (sign bit of the OR).
#[inline(always)]
fn covered4(v: &[I4; 3]) -> u32 {
    !v[0].or(v[1]).or(v[2]).negative() & 0xf
}

/// Lanes of the quad at (qx, qy) inside all three edges (the fill rule of `setup`).
#[inline]
fn edge_mask(t: &TriSetup, qx: i32, qy: i32) -> u32 {
    let mut m = 0b1111;
    for e in &t.edges {
        let v0 = e.at(qx, qy);
        let out = |v: i64, bit: u32| u32::from(v < 0) << bit;
        m &= !(out(v0, 0) | out(v0 + e.a, 1) | out(v0 + e.b, 2) | out(v0 + e.a + e.b, 3));
    }
    m
}

/// GL 2.1 §3.4.2: column `m` of the major axis covers `width` pixels from `minor_start(m)`.
#[inline]
fn line_covers(l: &LineSetup, x: i32, y: i32) -> bool {
    let (m, n) = if l.x_major { (x, y) } else { (y, x) };
    if m < l.major_range.0 || m >= l.major_range.1 {
        return false;
    }
    let n0 = l.minor_start(m);
    n >= n0 && n < n0 + l.width
}

/// Lane offsets of a quad as vectors (see [`LANE_DX`]).
const LANES_DX: f32x4 = f32x4::new(LANE_DX);
const LANES_DY: f32x4 = f32x4::new(LANE_DY);

/// A plane's three coefficients splatted, for evaluating it at several quads.
struct Planes4 {
    r: f32x4,
    dx: f32x4,
    dy: f32x4,
}

impl Planes4 {
    #[inline(always)]
    fn new(p: &Plane) -> Self {
        Planes4 {
            r: f32x4::splat(p.r),
            dx: f32x4::splat(p.dx),
            dy: f32x4::splat(p.dy),
        }
    }
    /// The plane at lanes `(x, y)` from the reference pixel: the same operations, in the same
    /// order, as [`plane4`].
    #[inline(always)]
    fn at(&self, x: f32x4, y: f32x4) -> f32x4 {
        self.r + self.dx * x + self.dy * y
    }
}

/// A plane at the four lanes of a quad whose lane 0 is `(fx, fy)` from the reference pixel:
/// lane by lane the scalar `Plane::at` (lanes 1 and 3 at `fx + 1`, lanes 2 and 3 at `fy + 1`).
#[inline(always)]
fn plane4(p: &Plane, fx: f32, fy: f32) -> F4 {
    let (x, y) = lanes_xy(fx, fy);
    F4::splat(p.r) + F4::splat(p.dx) * x + F4::splat(p.dy) * y
}

/// Window depth of the quad's lanes.
#[inline(always)]
fn quad_depth(prim: &Prim, qx: i32, qy: i32) -> F4 {
    match &prim.kind {
        PrimKind::Tri(t) => {
            let (fx, fy) = ((qx - t.ref_px.0) as f32, (qy - t.ref_px.1) as f32);
            plane4(&t.z, fx, fy)
        }
        _ => other_weights(prim, qx, qy).1,
    }
}

/// Weights and depth of a line's or point's quad (scalar: these are rare).
#[inline(never)]
fn other_weights(prim: &Prim, qx: i32, qy: i32) -> (QuadWeights, F4) {
    let (mut p1, mut z, mut inv_w, mut pc) = ([0.0; 4], [0.0; 4], [0.0; 4], [[0.0; 4]; 2]);
    match &prim.kind {
        PrimKind::Tri(_) => unreachable!("triangles are interpolated from their planes in `flush`"),
        PrimKind::Line(l) => {
            for i in 0..4 {
                let (x, y) = (qx + (i as i32 & 1), qy + (i as i32 >> 1));
                let t = l.t(if l.x_major { x } else { y });
                let (qa, qb) = ((1.0 - t) * l.inv_w[0], t * l.inv_w[1]);
                let s = qa + qb;
                p1[i] = qb / s;
                z[i] = l.z[0] + t * (l.z[1] - l.z[0]);
                inv_w[i] = s;
            }
        }
        PrimKind::Point(p) => {
            for i in 0..4 {
                let (x, y) = (qx as f32 + LANE_DX[i], qy as f32 + LANE_DY[i]);
                z[i] = p.z;
                inv_w[i] = p.inv_w;
                // GL 2.1 §3.3.1 (point sprites): s = 1/2 + (x_f + 1/2 - x_w) / size,
                // t = 1/2 - (y_f + 1/2 - y_w) / size (origin at the upper left).
                pc[0][i] = 0.5 + (x + 0.5 - p.center[0]) / p.size;
                pc[1][i] = 0.5 - (y + 0.5 - p.center[1]) / p.size;
            }
        }
    }
    let w = QuadWeights {
        p1: F4::new(p1),
        p2: F4::splat(0.0),
        inv_w: F4::new(inv_w),
        point: pc.map(F4::new),
    };
    (w, F4::new(z))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::setup::Edge;

    /// A small xorshift generator: the test is reproducible without a dependency.
    struct Rng(u64);

    impl Rng {
        fn next(&mut self) -> u64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            self.0
        }
        fn range(&mut self, lo: i64, hi: i64) -> i64 {
            lo + (self.next() % (hi - lo) as u64) as i64
        }
    }

    fn tri(edges: [Edge; 3]) -> TriSetup {
        TriSetup {
            edges,
            ref_px: (0, 0),
            q1: Default::default(),
            q2: Default::default(),
            s: Default::default(),
            z: Default::default(),
        }
    }

    /// The 32-bit stepped lanes give the 64-bit edge functions' coverage on every quad of the
    /// rectangle, and decline (64-bit path) only when a value could leave i32.
    #[test]
    fn stepped_i32_lanes_match_the_i64_edge_functions() {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        let (mut stepped, mut declined) = (0, 0);
        for case in 0..20_000 {
            // Coefficients from tiny to large, so both paths are exercised.
            let scale = [1 << 6, 1 << 12, 1 << 20, 1 << 28][case % 4];
            let edge = |rng: &mut Rng| Edge {
                a: rng.range(-scale, scale),
                b: rng.range(-scale, scale),
                c: rng.range(-scale * 64, scale * 64),
            };
            let t = tri([edge(&mut rng), edge(&mut rng), edge(&mut rng)]);
            let x0 = rng.range(-20, 40) as i32;
            let y0 = rng.range(-20, 40) as i32;
            let r = PixRect {
                x0,
                y0,
                x1: x0 + rng.range(1, 17) as i32,
                y1: y0 + rng.range(1, 17) as i32,
            };
            let (ox, oy) = (r.x0 & !1, r.y0 & !1);
            let Some(mut rows) = EdgeLanes::new(&t, ox, oy, r.x1 - ox, r.y1 - oy) else {
                declined += 1;
                // Declining is only allowed when some value really is out of i32's range.
                let far = t.edges.iter().any(|e| {
                    let v = e.at(ox, oy);
                    v.abs() + (e.a.abs() + e.b.abs()) * 20 > i64::from(i32::MAX) / 4
                });
                assert!(far, "case {case}: small values declined");
                continue;
            };
            stepped += 1;
            for qy in (oy..r.y1).step_by(2) {
                let mut cur = rows.v;
                for qx in (ox..r.x1).step_by(2) {
                    assert_eq!(
                        covered4(&cur),
                        edge_mask(&t, qx, qy),
                        "case {case}, quad ({qx}, {qy})"
                    );
                    for (v, &s) in cur.iter_mut().zip(&rows.step_x) {
                        *v = v.add(s);
                    }
                }
                for (v, &s) in rows.v.iter_mut().zip(&rows.step_y) {
                    *v = v.add(s);
                }
            }
        }
        assert!(
            stepped > 5_000 && declined > 1_000,
            "{stepped} stepped, {declined} declined"
        );
    }
}
