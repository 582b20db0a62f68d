//! Per-tile work: walk a tile's bin in draw order, find the covered 2x2 quads of each primitive,
//! interpolate the fragment inputs, run the fragment kernel on batches of quads and hand the
//! survivors to the per-fragment operations.
//!
//! Quads are aligned to even window coordinates and tiles have an even size, so a quad never
//! straddles two tiles and its helper lanes are the same whatever the tiling.

use vitrail_kernel::{KernelError, soa_index};

use crate::DrawCall;
use crate::fragment_ops::FragOps;
use crate::interface::{InSource, IoPlan};
use crate::setup::{PixRect, Prim, PrimKind};

/// What every worker shares for one draw.
pub(crate) struct RasterJob<'a> {
    pub(crate) call: &'a DrawCall<'a>,
    pub(crate) plan: &'a IoPlan,
    pub(crate) ops: FragOps,
    pub(crate) prims: &'a [Prim],
    pub(crate) arena: &'a [f32],
    /// Depth test before shading (the kernel cannot discard or write depth).
    pub(crate) early_z: bool,
    pub(crate) fb_width: usize,
}

/// A band of framebuffer rows `[y0, y0 + rows)`, owned by one worker at a time.
pub(crate) struct Band<'a> {
    pub(crate) y0: i32,
    pub(crate) color: &'a mut [[u8; 4]],
    pub(crate) depth: &'a mut [f32],
}

#[derive(Clone, Copy, Default)]
struct QuadRef {
    x: i32,
    y: i32,
    live: u32,
}

/// Per-thread scratch buffers, reused across tiles (the hot loop does not allocate).
pub(crate) struct Worker<'a> {
    job: &'a RasterJob<'a>,
    lanes: usize,
    fs_in: Vec<f32>,
    fs_out: Vec<f32>,
    z: Vec<f32>,
    batch: Vec<QuadRef>,
    pub(crate) shaded: u64,
    pub(crate) written: u64,
}

/// Interpolation weights of one lane: perspective-correct `p1`, `p2` for varyings, window
/// depth and `1/w` (linear in screen space), and `gl_PointCoord`.
#[derive(Clone, Copy)]
struct LaneWeights {
    p1: f32,
    p2: f32,
    z: f32,
    inv_w: f32,
    point: [f32; 2],
}

impl<'a> Worker<'a> {
    pub(crate) fn new(job: &'a RasterJob<'a>) -> Self {
        let fs = &*job.call.kernels.fragment;
        let quads = fs.quads().max(1);
        let lanes = 4 * quads;
        Worker {
            job,
            lanes,
            fs_in: vec![0.0; fs.io().inputs.len() * 4 * lanes],
            fs_out: vec![0.0; fs.io().outputs.len() * 4 * lanes],
            z: vec![0.0; lanes],
            batch: Vec::with_capacity(quads),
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
        for &i in bin {
            let prim = &self.job.prims[i as usize];
            let r = prim.bbox.intersect(tile);
            if r.is_empty() {
                continue;
            }
            match prim.kind {
                PrimKind::Tri(_) | PrimKind::Point(_) => {
                    for qy in (r.y0 & !1..r.y1).step_by(2) {
                        for qx in (r.x0 & !1..r.x1).step_by(2) {
                            self.quad(band, prim, r, qx, qy)?;
                        }
                    }
                }
                PrimKind::Line(l) => {
                    // Visit only the quads along the line: per pair of major columns, the
                    // minor span both columns cover.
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
                            self.quad(band, prim, r, qx, qy)?;
                        }
                    }
                }
            }
            self.flush(band, prim)?;
        }
        Ok(())
    }

    /// Coverage of the quad at (qx, qy) within `r`, then early-Z, then into the batch.
    #[inline]
    fn quad(
        &mut self,
        band: &mut Band<'_>,
        prim: &Prim,
        r: PixRect,
        qx: i32,
        qy: i32,
    ) -> Result<(), KernelError> {
        let mut live = 0u32;
        for i in 0..4 {
            let (x, y) = (qx + (i & 1), qy + (i >> 1));
            if x >= r.x0 && x < r.x1 && y >= r.y0 && y < r.y1 && covers(prim, x, y) {
                live |= 1 << i;
            }
        }
        if live == 0 {
            return Ok(());
        }
        if self.early_z_enabled() {
            for i in 0..4 {
                if live & (1 << i) != 0 {
                    let (x, y) = (qx + (i & 1), qy + (i >> 1));
                    let z = weights(prim, x, y).z;
                    let idx = (y - band.y0) as usize * self.job.fb_width + x as usize;
                    if !self.job.ops.depth_pass(z, band.depth[idx]) {
                        live &= !(1 << i);
                    }
                }
            }
            if live == 0 {
                return Ok(());
            }
        }
        self.batch.push(QuadRef { x: qx, y: qy, live });
        if self.batch.len() * 4 == self.lanes {
            self.flush(band, prim)?;
        }
        Ok(())
    }

    fn early_z_enabled(&self) -> bool {
        self.job.early_z
    }

    /// Interpolate, shade and write the batched quads of `prim`.
    fn flush(&mut self, band: &mut Band<'_>, prim: &Prim) -> Result<(), KernelError> {
        if self.batch.is_empty() {
            return Ok(());
        }
        let job = self.job;
        let lanes = self.lanes;
        let mut live_mask = 0u32;
        for (q, quad) in self.batch.iter().enumerate() {
            live_mask |= quad.live << (4 * q);
            for i in 0..4 {
                let (x, y) = (quad.x + (i & 1) as i32, quad.y + (i >> 1) as i32);
                let l = 4 * q + i;
                let w = weights(prim, x, y);
                self.z[l] = w.z;
                for (j, src) in job.plan.fs_inputs.iter().enumerate() {
                    let v = match *src {
                        InSource::Varying { .. } => {
                            let base = prim.attrs as usize + job.plan.varying_index[j] * 12;
                            let t = &job.arena[base..base + 12];
                            let c = |k: usize| t[3 * k] + w.p1 * t[3 * k + 1] + w.p2 * t[3 * k + 2];
                            [c(0), c(1), c(2), c(3)]
                        }
                        // GLSL 1.10 §7.2: window x, y of the pixel centre, depth, 1/w.
                        InSource::FragCoord => [x as f32 + 0.5, y as f32 + 0.5, w.z, w.inv_w],
                        InSource::FrontFacing => {
                            [if prim.front { 1.0 } else { 0.0 }, 0.0, 0.0, 0.0]
                        }
                        InSource::PointCoord => [w.point[0], w.point[1], 0.0, 0.0],
                        InSource::Zero => [0.0; 4],
                    };
                    for (c, &x) in v.iter().enumerate() {
                        self.fs_in[soa_index(j, c, l, lanes)] = x;
                    }
                }
            }
        }
        let fs = &*job.call.kernels.fragment;
        let survivors =
            fs.run(&job.call.env, &self.fs_in, &mut self.fs_out, live_mask)? & live_mask;
        self.shaded += live_mask.count_ones() as u64;
        let depth_slot = if fs.writes_depth() {
            job.plan.fs_depth
        } else {
            None
        };
        for (q, quad) in self.batch.iter().enumerate() {
            for i in 0..4 {
                let l = 4 * q + i;
                if survivors & (1 << l) == 0 {
                    continue;
                }
                let color = match job.plan.fs_color {
                    Some(s) => std::array::from_fn(|c| self.fs_out[soa_index(s, c, l, lanes)]),
                    // A shader that writes no colour leaves it undefined (GLSL 1.10 §7.2).
                    None => [0.0, 0.0, 0.0, 1.0],
                };
                let z = depth_slot.map_or(self.z[l], |s| self.fs_out[soa_index(s, 0, l, lanes)]);
                let (x, y) = (quad.x + (i & 1) as i32, quad.y + (i >> 1) as i32);
                let idx = (y - band.y0) as usize * job.fb_width + x as usize;
                if job.ops.apply(
                    color,
                    z,
                    &mut band.color[idx],
                    &mut band.depth[idx],
                    job.early_z,
                ) {
                    self.written += 1;
                }
            }
        }
        self.batch.clear();
        Ok(())
    }
}

/// Whether pixel (x, y) is covered (GL 2.1 §3.3–§3.5 with the fill rules of `setup`).
#[inline]
fn covers(prim: &Prim, x: i32, y: i32) -> bool {
    match &prim.kind {
        PrimKind::Tri(t) => t.edges.iter().all(|e| e.at(x, y) > e.thresh),
        PrimKind::Point(_) => true,
        PrimKind::Line(l) => {
            let (m, n) = if l.x_major { (x, y) } else { (y, x) };
            if m < l.major_range.0 || m >= l.major_range.1 {
                return false;
            }
            let n0 = l.minor_start(m);
            n >= n0 && n < n0 + l.width
        }
    }
}

#[inline]
fn weights(prim: &Prim, x: i32, y: i32) -> LaneWeights {
    match &prim.kind {
        PrimKind::Tri(t) => {
            // Screen-space barycentrics from the exact edge functions, then perspective
            // correction by 1/w (GL 2.1 §3.5.1 eq. 3.9).
            let b = t.edges.map(|e| e.at(x, y) as f32 * t.inv_area2);
            let q = [b[0] * t.inv_w[0], b[1] * t.inv_w[1], b[2] * t.inv_w[2]];
            let s = q[0] + q[1] + q[2];
            let inv_s = 1.0 / s;
            LaneWeights {
                p1: q[1] * inv_s,
                p2: q[2] * inv_s,
                z: t.z[0] + b[1] * t.z[1] + b[2] * t.z[2],
                inv_w: s,
                point: [0.0; 2],
            }
        }
        PrimKind::Line(l) => {
            let tt = l.t(if l.x_major { x } else { y });
            let (qa, qb) = ((1.0 - tt) * l.inv_w[0], tt * l.inv_w[1]);
            let s = qa + qb;
            LaneWeights {
                p1: qb / s,
                p2: 0.0,
                z: l.z[0] + tt * (l.z[1] - l.z[0]),
                inv_w: s,
                point: [0.0; 2],
            }
        }
        PrimKind::Point(p) => LaneWeights {
            p1: 0.0,
            p2: 0.0,
            z: p.z,
            inv_w: p.inv_w,
            // GL 2.1 §3.3.1 (point sprites): s = 1/2 + (x_f + 1/2 - x_w) / size,
            // t = 1/2 - (y_f + 1/2 - y_w) / size (origin at the upper left).
            point: [
                0.5 + (x as f32 + 0.5 - p.center[0]) / p.size,
                0.5 - (y as f32 + 0.5 - p.center[1]) / p.size,
            ],
        },
    }
}
