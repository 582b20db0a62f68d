//! One draw, end to end: vertex stage with clip outcodes (parallel) → passes of up to
//! `pass_prims` primitives, each cut into work items on the renderer's pool: shares (assemble,
//! clip, set up and bin a contiguous range of the pass) and bands (rasterize the pass in one
//! tile row). A thread takes the earliest item whose inputs are ready, so while bands
//! rasterize pass k, later passes may be set up (up to [`MAX_SETS`] passes in flight), and no
//! barrier makes every thread wait for the slowest item of a step.
//!
//! Determinism: setting up a primitive depends on that primitive alone; each share bins its own
//! primitives and a tile reads the shares' bins in share order (so in draw order); a band
//! rasterizes pass k + 1 only after pass k; and a pixel's value depends only on its window
//! coordinates and that order. So neither the thread count, nor the scheduling, nor the tile
//! size can change a single byte.

use std::sync::{Condvar, Mutex, RwLock};

use vitrail_kernel::KernelError;
use vitrail_kernel::state::MAX_CLIP_PLANES;

use crate::assemble::{Elements, assemble_range, prims_per_slot, slots};
use crate::clip::Clipper;
use crate::fragment_ops::FragOps;
use crate::interface::IoPlan;
use crate::primitive::PrimBuilder;
use crate::setup::{PixRect, Prim, SetupCtx};
use crate::tile::{Band, PrimSet, RasterJob, Worker};
use crate::vertex::ShadedVertices;
use crate::{DrawCall, DrawStats, Framebuffer, Renderer, vertex};

/// Buffers a renderer keeps from one draw to the next (big meshes would otherwise allocate and
/// fault in hundreds of megabytes per frame).
#[derive(Default)]
pub(crate) struct Scratch {
    verts: ShadedVertices,
    /// Per-share buffers of the passes in flight (a pass takes a free set when its set-up
    /// starts and gives it back once all its bands are rasterized).
    sets: Vec<Vec<ShareBufs>>,
}

#[derive(Default)]
struct ShareBufs {
    prims: Vec<Prim>,
    arena: Vec<f32>,
    bins: Vec<Vec<u32>>,
}

/// One share of a pass: its builder and, per tile, the (share-local) indices of its primitives
/// touching the tile, in draw order.
struct Share<'a> {
    b: PrimBuilder<'a>,
    bins: Vec<Vec<u32>>,
    /// Primitives assembled (before clipping and culling) in the last pass set up.
    assembled: usize,
}

/// Most passes whose buffers are alive at once with several threads: while bands rasterize
/// pass k, passes up to k + MAX_SETS - 1 may be set up (replaying the 1M-triangle sphere's
/// measured item times on two workers, 3 sets are within 1 % of no limit). One thread takes
/// the items in order and needs a single set, which stays warm in its caches.
const MAX_SETS: usize = 3;

/// Below this many primitives per share, a pass is set up as one share.
const MIN_PRIMS_PER_SHARE: usize = 2048;

/// Primitives set up, binned and rasterized together, by default: small enough that a pass's
/// records and attribute tables (~280 bytes per triangle) are still in a core's L2 cache when
/// its bands are rasterized right after its set-up.
pub(crate) const PRIMS_PER_PASS: usize = 1 << 13;

pub(crate) fn draw(
    r: &Renderer,
    fb: &mut Framebuffer,
    call: &DrawCall<'_>,
) -> Result<DrawStats, KernelError> {
    let quads = call.kernels.fragment.quads();
    if !(1..=8).contains(&quads) || call.kernels.vertex.lanes() == 0 {
        // The batch contract: fragment live masks are u32 (at most 8 quads), batches non-empty.
        return Err(KernelError::Internal(format!(
            "kernel batch shape unsupported by the rasterizer: {} vertex lanes, {quads} fragment quads (1..=8)",
            call.kernels.vertex.lanes()
        )));
    }
    // A renderer used from several threads at once gives the late comers fresh buffers.
    match r.scratch.try_lock() {
        Ok(mut s) => draw_with(r, fb, call, &mut s),
        Err(std::sync::TryLockError::Poisoned(p)) => {
            let mut s = p.into_inner();
            *s = Scratch::default();
            draw_with(r, fb, call, &mut s)
        }
        Err(std::sync::TryLockError::WouldBlock) => draw_with(r, fb, call, &mut Scratch::default()),
    }
}

fn draw_with(
    r: &Renderer,
    fb: &mut Framebuffer,
    call: &DrawCall<'_>,
    scratch: &mut Scratch,
) -> Result<DrawStats, KernelError> {
    let mut stats = DrawStats::default();
    let st = call.state;
    let plan = IoPlan::new(call.kernels.vertex.io(), call.kernels.fragment.io(), st);
    // Without gl_Position nothing can be rasterized; an empty framebuffer has no pixels.
    let Some(pos) = plan.vs_position else {
        return Ok(stats);
    };
    let n_px = fb.width as usize * fb.height as usize;
    if n_px == 0 || fb.color.len() != n_px || fb.depth.len() != n_px {
        return Ok(stats);
    }
    let len = call.indices.map_or(call.vertex_count, <[u32]>::len);
    let el = Elements {
        indices: call.indices,
        len,
        vertex_count: call.vertex_count,
        bounds: call.index_range,
    };
    let Some((lo, hi)) = el.range() else {
        return Ok(stats);
    };
    let pool = &*r.pool;
    let n_out = call.kernels.vertex.io().outputs.len();
    let user_planes: Vec<[f32; 4]> = (0..MAX_CLIP_PLANES)
        .filter(|i| st.clip_planes & (1 << i) != 0)
        .map(|i| call.env.legacy.clip_plane[i])
        .collect();
    let clipper = || {
        Clipper::new(
            n_out,
            pos,
            plan.vs_clip_vertex,
            user_planes.iter().copied(),
            (st.viewport.w, st.viewport.h),
        )
    };
    let verts = &mut scratch.verts;
    vertex::shade(call, &plan, pool, &clipper(), lo, hi - lo + 1, verts)?;
    let verts = &scratch.verts;
    stats.vertices_shaded = verts.count as u64;

    let ts = r.tile_size() as i32;
    let (w, h) = (fb.width as i32, fb.height as i32);
    let grid = Grid {
        ts,
        w,
        tiles_x: (w + ts - 1) / ts,
        tiles_y: (h + ts - 1) / ts,
    };
    let n_tiles = (grid.tiles_x * grid.tiles_y) as usize;
    let n_shares = if pool.threads() > 1 {
        2 * pool.threads()
    } else {
        1
    };
    let n_passes = slots(call.mode, len).div_ceil(per_pass(r, call.mode));
    let n_sets = if pool.threads() > 1 {
        MAX_SETS.min(n_passes).max(1)
    } else {
        1
    };
    if scratch.sets.len() < n_sets {
        scratch.sets.resize_with(n_sets, Vec::new);
    }
    // Builders own the reused buffers for the draw and give them back at the end.
    let sets: Vec<Vec<RwLock<Share<'_>>>> = (0..n_sets)
        .map(|k| {
            let bufs = &mut scratch.sets[k];
            bufs.resize_with(n_shares, ShareBufs::default);
            bufs.iter_mut()
                .map(|s| {
                    let mut bins = std::mem::take(&mut s.bins);
                    bins.resize_with(n_tiles, Vec::new);
                    bins.truncate(n_tiles);
                    RwLock::new(Share {
                        b: PrimBuilder {
                            ctx: SetupCtx::new(st, &plan, (fb.width, fb.height)),
                            clipper: clipper(),
                            verts,
                            pos,
                            prims: std::mem::take(&mut s.prims),
                            arena: std::mem::take(&mut s.arena),
                            snap: &verts.snap,
                            win: &verts.win,
                        },
                        bins,
                        assembled: 0,
                    })
                })
                .collect()
        })
        .collect();
    let result = run_passes(r, fb, call, &plan, &grid, &el, &sets, &mut stats);
    for (k, set) in sets.into_iter().enumerate() {
        for (bufs, s) in scratch.sets[k].iter_mut().zip(set) {
            let s = s.into_inner().unwrap_or_else(|p| p.into_inner());
            bufs.prims = s.b.prims;
            bufs.arena = s.b.arena;
            bufs.bins = s.bins;
        }
    }
    result.map(|()| stats)
}

#[derive(Clone, Copy)]
struct Grid {
    ts: i32,
    w: i32,
    tiles_x: i32,
    tiles_y: i32,
}

/// What one work item of a draw does: rasterize pass `pass` in band `band` (one tile row),
/// or set up share `share` of pass `pass`.
#[derive(Clone, Copy)]
enum Item {
    Raster { pass: usize, band: usize },
    Setup { pass: usize, share: usize },
}

/// How a pass is cut into shares.
#[derive(Clone)]
struct PassPlan {
    slots: std::ops::Range<usize>,
    /// Shares used, primitive slots per share.
    shares: usize,
    per_share: usize,
}

/// Progress of a draw's work items, under the scheduler's lock. An item may start once the
/// items it reads have finished: setting up pass k needs a buffer set, its own or a free one
/// (a set is freed when all bands of its pass are rasterized), rasterizing band b of pass k
/// reads every share of pass k and must follow pass k - 1 in that band. A pass takes a set
/// only once every earlier pass has one (set-ups are taken in order), and every dependency is
/// on an earlier item of `items`, so the earliest item not yet taken can always start once
/// the running ones finish.
struct Progress {
    taken: Vec<bool>,
    /// Items before this one are all taken.
    first_open: usize,
    /// Per pass: shares not yet set up, bands not yet rasterized.
    setup_left: Vec<usize>,
    raster_left: Vec<usize>,
    /// Per band: the next pass it may rasterize.
    band_next: Vec<usize>,
    /// Per pass: its buffer set once its set-up started ([`NO_SET`] before).
    set_of: Vec<usize>,
    /// Buffer sets no pass holds, the last freed on top (still warm in a cache).
    free_sets: Vec<usize>,
    /// An item failed or a worker panicked: everyone stops.
    failed: bool,
}

impl Progress {
    fn ready(&self, it: Item) -> bool {
        match it {
            Item::Raster { pass, band } => {
                self.setup_left[pass] == 0 && self.band_next[band] == pass
            }
            Item::Setup { pass, .. } => self.set_of[pass] != NO_SET || !self.free_sets.is_empty(),
        }
    }

    /// The earliest item not taken that may start, taken, and the buffer set of its pass.
    fn take(&mut self, items: &[Item]) -> Option<(usize, usize)> {
        while self.first_open < items.len() && self.taken[self.first_open] {
            self.first_open += 1;
        }
        for (i, &it) in items.iter().enumerate().skip(self.first_open) {
            if self.taken[i] {
                continue;
            }
            if self.ready(it) {
                let pass = match it {
                    Item::Raster { pass, .. } | Item::Setup { pass, .. } => pass,
                };
                if self.set_of[pass] == NO_SET {
                    // `ready`: a set-up, and a set is free.
                    self.set_of[pass] = self.free_sets.pop()?;
                }
                self.taken[i] = true;
                return Some((i, self.set_of[pass]));
            }
            // Items after a set-up that cannot start belong to its pass or later ones, which
            // wait for it (or for what it waits for).
            if matches!(it, Item::Setup { .. }) {
                break;
            }
        }
        None
    }

    fn done(&mut self, it: Item) {
        match it {
            Item::Raster { pass, band } => {
                self.raster_left[pass] -= 1;
                self.band_next[band] = pass + 1;
                if self.raster_left[pass] == 0 {
                    self.free_sets.push(self.set_of[pass]);
                }
            }
            Item::Setup { pass, .. } => self.setup_left[pass] -= 1,
        }
    }
}

/// The work items of a draw whose pass k has `shares[k]` shares, over `n_bands` bands with
/// `n_sets` buffer sets, in the order they are taken (step k: the bands of pass k - 1, then
/// the shares of pass k), and their progress before any is taken.
fn schedule(shares: &[usize], n_bands: usize, n_sets: usize) -> (Vec<Item>, Progress) {
    let mut items = Vec::new();
    for k in 0..=shares.len() {
        if k > 0 {
            items.extend((0..n_bands).map(|band| Item::Raster { pass: k - 1, band }));
        }
        if let Some(&n) = shares.get(k) {
            items.extend((0..n).map(|share| Item::Setup { pass: k, share }));
        }
    }
    let progress = Progress {
        taken: vec![false; items.len()],
        first_open: 0,
        setup_left: shares.to_vec(),
        raster_left: vec![n_bands; shares.len()],
        band_next: vec![0; n_bands],
        set_of: vec![NO_SET; shares.len()],
        free_sets: (0..n_sets).rev().collect(),
        failed: false,
    };
    (items, progress)
}

/// `Progress::set_of` of a pass that has no buffer set yet.
const NO_SET: usize = usize::MAX;

/// Primitive slots per pass.
fn per_pass(r: &Renderer, mode: crate::PrimitiveMode) -> usize {
    (r.pass_prims() / prims_per_slot(mode)).max(1)
}

/// Marks the draw failed if a worker unwinds, so that the others stop waiting.
struct PanicGuard<'a> {
    progress: &'a Mutex<Progress>,
    wake: &'a Condvar,
}

impl Drop for PanicGuard<'_> {
    fn drop(&mut self) {
        if std::thread::panicking() {
            let mut g = self.progress.lock().unwrap_or_else(|p| p.into_inner());
            g.failed = true;
            self.wake.notify_all();
        }
    }
}

/// Set up, bin and rasterize the draw's passes as work items on the pool: each thread takes
/// the earliest item whose inputs are ready (see [`Progress`]), so set-up of later passes fills
/// the time a band of an earlier pass leaves idle, and a thread held up elsewhere delays only
/// what depends on its item.
#[allow(clippy::too_many_arguments)]
fn run_passes(
    r: &Renderer,
    fb: &mut Framebuffer,
    call: &DrawCall<'_>,
    plan: &IoPlan,
    grid: &Grid,
    el: &Elements<'_>,
    sets: &[Vec<RwLock<Share<'_>>>],
    stats: &mut DrawStats,
) -> Result<(), KernelError> {
    // Passes are ranges of primitive slots (assembly runs inside the setup shares).
    let mode = call.mode;
    let n_slots = slots(mode, el.len);
    let per_pass = per_pass(r, mode);
    let n_shares = sets[0].len();
    let passes: Vec<PassPlan> = (0..n_slots)
        .step_by(per_pass)
        .map(|k| {
            let slots = k..(k + per_pass).min(n_slots);
            let n = if slots.len() >= 2 * MIN_PRIMS_PER_SHARE {
                n_shares
            } else {
                1
            };
            let per_share = slots.len().div_ceil(n);
            PassPlan {
                shares: slots.len().div_ceil(per_share),
                slots,
                per_share,
            }
        })
        .collect();
    if passes.is_empty() {
        return Ok(());
    }
    let ts = grid.ts;
    let tiles_x = grid.tiles_x;
    // Bands of one tile row each: disjoint slices of the framebuffer.
    let band_px = (ts * grid.w) as usize;
    let bands: Vec<Mutex<Option<Band<'_>>>> = fb
        .color
        .chunks_mut(band_px)
        .zip(fb.depth.chunks_mut(band_px))
        .enumerate()
        .map(|(i, (color, depth))| {
            Mutex::new(Some(Band {
                y0: i as i32 * ts,
                color,
                depth,
            }))
        })
        .collect();
    let shares: Vec<usize> = passes.iter().map(|p| p.shares).collect();
    let (items, progress) = schedule(&shares, bands.len(), sets.len());
    let progress = Mutex::new(progress);
    let wake = Condvar::new();
    let error: Mutex<Option<(usize, KernelError)>> = Mutex::new(None);
    let totals = Mutex::new((0u64, 0u64));
    let counts = Mutex::new((0u64, 0u64));
    let fs = &*call.kernels.fragment;
    let ops = FragOps::new(call.state);
    let early_z = ops.depth_enabled() && !fs.may_discard() && !fs.writes_depth();
    let run = |_id: usize| {
        let _guard = PanicGuard {
            progress: &progress,
            wake: &wake,
        };
        let mut merged: Vec<u32> = Vec::new();
        let mut finished: Option<Item> = None;
        loop {
            let (i, set) = {
                let mut g = progress.lock().unwrap_or_else(|p| p.into_inner());
                if let Some(it) = finished.take() {
                    g.done(it);
                    wake.notify_all();
                }
                loop {
                    if g.failed {
                        return;
                    }
                    if let Some(i) = g.take(&items) {
                        break i;
                    }
                    if g.first_open >= items.len() {
                        return;
                    }
                    g = wake.wait(g).unwrap_or_else(|p| p.into_inner());
                }
            };
            let it = items[i];
            let outcome = match it {
                Item::Setup { pass, share } => {
                    let p = &passes[pass];
                    let mut s = sets[set][share].write().unwrap_or_else(|p| p.into_inner());
                    let lo = (p.slots.start + share * p.per_share).min(p.slots.end);
                    let hi = (lo + p.per_share).min(p.slots.end);
                    setup_share(&mut s, mode, el, lo..hi, grid);
                    let mut c = counts.lock().unwrap_or_else(|p| p.into_inner());
                    c.0 += s.assembled as u64;
                    c.1 += s.b.prims.len() as u64;
                    Ok(())
                }
                Item::Raster { pass, band } => {
                    let shares: Vec<_> = sets[set][..passes[pass].shares]
                        .iter()
                        .map(|s| s.read().unwrap_or_else(|p| p.into_inner()))
                        .collect();
                    let ty = band as i32;
                    let row = (ty * tiles_x) as usize..((ty + 1) * tiles_x) as usize;
                    let busy = shares
                        .iter()
                        .any(|s| s.bins[row.clone()].iter().any(|b| !b.is_empty()));
                    if busy {
                        raster_band(
                            call,
                            plan,
                            ops,
                            early_z,
                            r.tile_size(),
                            grid,
                            &shares,
                            &bands[band],
                            &mut merged,
                            &totals,
                        )
                    } else {
                        Ok(())
                    }
                }
            };
            match outcome {
                Ok(()) => finished = Some(it),
                Err(e) => {
                    let mut g = error.lock().unwrap_or_else(|p| p.into_inner());
                    if g.as_ref().is_none_or(|(j, _)| i < *j) {
                        *g = Some((i, e));
                    }
                    drop(g);
                    let mut g = progress.lock().unwrap_or_else(|p| p.into_inner());
                    g.failed = true;
                    wake.notify_all();
                    return;
                }
            }
        }
    };
    let threads = r.pool.threads().min(items.len());
    if r.pool.broadcast(threads, run).is_err() {
        return Err(KernelError::Internal("raster worker panicked".into()));
    }
    if let Some((_, e)) = error.into_inner().unwrap_or_else(|p| p.into_inner()) {
        return Err(e);
    }
    let (shaded, written) = totals.into_inner().unwrap_or_else(|p| p.into_inner());
    let (assembled, out) = counts.into_inner().unwrap_or_else(|p| p.into_inner());
    stats.fragments_shaded += shaded;
    stats.fragments_written += written;
    stats.primitives_in += assembled;
    stats.primitives_out += out;
    Ok(())
}

/// Rasterize one band (tile row) of a pass from its shares' bins, in draw order.
#[allow(clippy::too_many_arguments)]
fn raster_band(
    call: &DrawCall<'_>,
    plan: &IoPlan,
    ops: FragOps,
    early_z: bool,
    tile_size: u32,
    grid: &Grid,
    shares: &[std::sync::RwLockReadGuard<'_, Share<'_>>],
    band: &Mutex<Option<Band<'_>>>,
    merged: &mut Vec<u32>,
    totals: &Mutex<(u64, u64)>,
) -> Result<(), KernelError> {
    let ts = grid.ts;
    let tiles_x = grid.tiles_x;
    let prims = PrimSet::new(
        shares
            .iter()
            .map(|s| (&s.b.prims[..], &s.b.arena[..]))
            .collect(),
    );
    let starts = prims.starts.clone();
    debug_assert_eq!(
        prims.iter().count(),
        shares.iter().map(|s| s.b.prims.len()).sum::<usize>()
    );
    let job = RasterJob {
        call,
        plan,
        ops,
        prims,
        early_z,
        fb_width: grid.w as usize,
        tile_size,
    };
    let mut slot = band.lock().unwrap_or_else(|p| p.into_inner());
    let Some(band) = slot.as_mut() else {
        return Err(KernelError::Internal("raster band missing".into()));
    };
    let mut worker = Worker::new(&job);
    let ty = band.y0 / ts;
    let rows = (band.color.len() / job.fb_width) as i32;
    let mut result = Ok(());
    for tx in 0..tiles_x {
        let t = (ty * tiles_x + tx) as usize;
        let mut full = shares
            .iter()
            .zip(&starts)
            .filter(|(s, _)| !s.bins[t].is_empty());
        let bin: &[u32] = match (full.next(), full.next()) {
            (None, _) => continue,
            (Some((s, 0)), None) => &s.bins[t],
            _ => {
                merged.clear();
                for (s, &base) in shares.iter().zip(&starts) {
                    merged.extend(s.bins[t].iter().map(|&l| l + base));
                }
                merged
            }
        };
        let tile = PixRect {
            x0: tx * ts,
            y0: ty * ts,
            x1: ((tx + 1) * ts).min(grid.w),
            y1: ty * ts + rows,
        };
        if let Err(e) = worker.tile(band, tile, bin) {
            result = Err(e);
            break;
        }
    }
    let mut t = totals.lock().unwrap_or_else(|p| p.into_inner());
    t.0 += worker.shaded;
    t.1 += worker.written;
    result
}

/// Assemble, clip, set up and bin the primitive slots `part` of `el` into `s`.
fn setup_share(
    s: &mut Share<'_>,
    mode: crate::PrimitiveMode,
    el: &Elements<'_>,
    part: std::ops::Range<usize>,
    grid: &Grid,
) {
    let b = &mut s.b;
    b.prims.clear();
    b.arena.clear();
    let most = part.len() * prims_per_slot(mode);
    b.prims.reserve(most);
    b.arena.reserve(most * b.ctx.plan.attr_floats);
    // Indexed triangle lists (`assemble_range`'s whole-triples case) are tested four at a time.
    let end = part.end.min(slots(mode, el.len));
    let part = part.start.min(end)..end;
    s.assembled = match el.indices {
        Some(ix) if mode == crate::PrimitiveMode::Triangles && 3 * part.end <= ix.len() => {
            let (triples, _) = ix[3 * part.start..3 * part.end].as_chunks::<3>();
            b.push_triangles(triples, el.vertex_count)
        }
        _ => {
            let mut assembled = 0;
            assemble_range(mode, el, part, |a| {
                assembled += 1;
                b.push(a);
            });
            assembled
        }
    };
    for bin in &mut s.bins {
        bin.clear();
    }
    // Boxes are within the framebuffer (non-negative): a power-of-two tile size divides by a
    // shift (four integer divisions per primitive otherwise).
    let ts = grid.ts;
    if ts > 0 && ts.count_ones() == 1 {
        let shift = ts.trailing_zeros();
        bin_prims(&b.prims, &mut s.bins, grid, |v| v >> shift);
    } else {
        bin_prims(&b.prims, &mut s.bins, grid, |v| v / ts);
    }
}

/// Append each primitive's index to the bins of the tiles its box touches (`tile(v)`: the
/// tile row or column of pixel coordinate v).
#[inline(always)]
fn bin_prims(prims: &[Prim], bins: &mut [Vec<u32>], grid: &Grid, tile: impl Fn(i32) -> i32) {
    for (i, p) in prims.iter().enumerate() {
        for ty in tile(p.bbox.y0)..=tile(p.bbox.y1 - 1) {
            let row = &mut bins[(ty * grid.tiles_x) as usize..][..grid.tiles_x as usize];
            for bin in &mut row[tile(p.bbox.x0) as usize..=tile(p.bbox.x1 - 1) as usize] {
                bin.push(i as u32);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{Item, schedule};

    /// Workers taking and finishing items in a pseudo-random order: every item runs once,
    /// after what it reads, and no buffer set is used by two passes at once.
    #[test]
    fn the_scheduler_keeps_dependencies_and_buffer_sets_apart() {
        let mut seed = 7u32;
        let mut next = move |n: usize| {
            seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            (seed >> 8) as usize % n
        };
        for (passes, bands, n_sets, workers) in [
            (1, 1, 1, 1),
            (9, 3, 1, 1),
            (9, 4, 3, 2),
            (20, 5, 3, 4),
            (7, 2, 2, 3),
        ] {
            let shares: Vec<usize> = (0..passes).map(|k| 1 + k % 3).collect();
            let (items, mut g) = schedule(&shares, bands, n_sets);
            let mut running: Vec<(usize, usize)> = Vec::new();
            let mut done = vec![false; items.len()];
            // Per set: the pass holding it, until its last band is rasterized.
            let mut holder: Vec<Option<usize>> = vec![None; n_sets];
            let mut rastered = vec![0; passes];
            let mut set_up = vec![0; passes];
            while done.iter().any(|d| !d) {
                let start = running.len() < workers && next(3) != 0;
                let took = if start { g.take(&items) } else { None };
                match took {
                    Some((i, set)) => {
                        match items[i] {
                            Item::Setup { pass, .. } => {
                                assert!(holder[set].is_none_or(|p| p == pass), "set {set} in use");
                                holder[set] = Some(pass);
                            }
                            Item::Raster { pass, band } => {
                                assert_eq!(set_up[pass], shares[pass], "pass {pass} not set up");
                                assert_eq!(holder[set], Some(pass));
                                // Earlier passes of this band are done.
                                for (j, it) in items.iter().enumerate() {
                                    if let Item::Raster { pass: p, band: b } = *it
                                        && b == band
                                        && p < pass
                                    {
                                        assert!(done[j], "band {band}: pass {p} before {pass}");
                                    }
                                }
                            }
                        }
                        running.push((i, set));
                    }
                    None => {
                        if start {
                            assert!(!running.is_empty(), "stuck with nothing running");
                        }
                        if running.is_empty() {
                            continue;
                        }
                        let (i, set) = running.swap_remove(next(running.len()));
                        g.done(items[i]);
                        done[i] = true;
                        match items[i] {
                            Item::Setup { pass, .. } => set_up[pass] += 1,
                            Item::Raster { pass, .. } => {
                                rastered[pass] += 1;
                                if rastered[pass] == bands {
                                    holder[set] = None;
                                }
                            }
                        }
                    }
                }
            }
            assert!(g.take(&items).is_none());
            assert_eq!(g.free_sets.len(), n_sets);
        }
    }
}
