//! One draw, end to end: vertex stage with clip outcodes (parallel) → assembly (sequential) →
//! passes of up to `pass_prims` primitives, pipelined: while pass k is rasterized by bands of
//! tiles, pass k + 1 is clipped, set up and binned in contiguous shares, all as work items on
//! the renderer's pool.
//!
//! Determinism: setting up a primitive depends on that primitive alone; each share bins its own
//! primitives and a tile reads the shares' bins in share order (so in draw order); a band of
//! tiles runs pass k + 1 only after pass k (the step barrier); and a pixel's value depends only
//! on its window coordinates and that order. So neither the thread count, nor the scheduling,
//! nor the tile size can change a single byte.

use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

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
    /// Two sets of per-share buffers: the pass being rasterized and the one being set up.
    sets: [Vec<ShareBufs>; 2],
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

/// Below this many primitives per share, a pass is set up as one share.
const MIN_PRIMS_PER_SHARE: usize = 2048;

/// Primitives set up, binned and rasterized together, by default.
pub(crate) const PRIMS_PER_PASS: usize = 1 << 15;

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
    // Builders own the reused buffers for the draw and give them back at the end.
    let mut sets: [Vec<Share<'_>>; 2] = std::array::from_fn(|k| {
        let bufs = &mut scratch.sets[k];
        bufs.resize_with(n_shares, ShareBufs::default);
        bufs.iter_mut()
            .map(|s| {
                let mut bins = std::mem::take(&mut s.bins);
                bins.resize_with(n_tiles, Vec::new);
                bins.truncate(n_tiles);
                Share {
                    b: PrimBuilder {
                        ctx: SetupCtx::new(st, &plan, (fb.width, fb.height)),
                        clipper: clipper(),
                        verts,
                        pos,
                        prims: std::mem::take(&mut s.prims),
                        arena: std::mem::take(&mut s.arena),
                        codes: &verts.codes,
                        win: &verts.win,
                        fixed: &verts.fixed,
                    },
                    bins,
                    assembled: 0,
                }
            })
            .collect()
    });
    let result = run_passes(r, fb, call, &plan, &grid, &el, &mut sets, &mut stats);
    for (k, set) in sets.into_iter().enumerate() {
        for (bufs, s) in scratch.sets[k].iter_mut().zip(set) {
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

#[allow(clippy::too_many_arguments)]
fn run_passes(
    r: &Renderer,
    fb: &mut Framebuffer,
    call: &DrawCall<'_>,
    plan: &IoPlan,
    grid: &Grid,
    el: &Elements<'_>,
    sets: &mut [Vec<Share<'_>>; 2],
    stats: &mut DrawStats,
) -> Result<(), KernelError> {
    // Passes are ranges of primitive slots (assembly runs inside the setup shares).
    let mode = call.mode;
    let n_slots = slots(mode, el.len);
    let per_pass = (r.pass_prims() / prims_per_slot(mode)).max(1);
    let passes: Vec<std::ops::Range<usize>> = (0..n_slots)
        .step_by(per_pass)
        .map(|k| k..(k + per_pass).min(n_slots))
        .collect();
    // Shares used by the pass last set up into each set.
    let mut used = [0usize; 2];
    // Step k rasterizes pass k - 1 (if any) while setting up pass k (if any).
    for k in 0..=passes.len() {
        let (first, second) = sets.split_at_mut(1);
        let (setup_set, raster_set) = if k % 2 == 0 {
            (&mut first[0], &second[0])
        } else {
            (&mut second[0], &first[0])
        };
        let raster = (k > 0).then(|| &raster_set[..used[(k + 1) % 2]]);
        let setup = passes.get(k).map(|p| {
            let n = if p.len() >= 2 * MIN_PRIMS_PER_SHARE {
                setup_set.len()
            } else {
                1
            };
            let share = p.len().div_ceil(n);
            used[k % 2] = p.len().div_ceil(share);
            (&mut setup_set[..used[k % 2]], p.clone(), share)
        });
        if let Some(rs) = raster {
            stats.primitives_in += rs.iter().map(|s| s.assembled as u64).sum::<u64>();
            stats.primitives_out += rs.iter().map(|s| s.b.prims.len() as u64).sum::<u64>();
        }
        let (shaded, written) = step(r, fb, call, plan, grid, el, raster, setup)?;
        stats.fragments_shaded += shaded;
        stats.fragments_written += written;
    }
    Ok(())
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
    let mut assembled = 0;
    assemble_range(mode, el, part, |a| {
        assembled += 1;
        b.push(a);
    });
    s.assembled = assembled;
    for bin in &mut s.bins {
        bin.clear();
    }
    let ts = grid.ts;
    for (i, p) in b.prims.iter().enumerate() {
        for ty in p.bbox.y0 / ts..=(p.bbox.y1 - 1) / ts {
            let row = &mut s.bins[(ty * grid.tiles_x) as usize..][..grid.tiles_x as usize];
            for bin in &mut row[(p.bbox.x0 / ts) as usize..=((p.bbox.x1 - 1) / ts) as usize] {
                bin.push(i as u32);
            }
        }
    }
}

/// One pipeline step: rasterize the pass in `raster` (its shares, in draw order) by bands of
/// one tile row, and set up `setup` (shares, the pass, primitives per share), as work items on
/// the pool. Returns (fragments shaded, fragments written) of the rasterized pass.
fn step(
    r: &Renderer,
    fb: &mut Framebuffer,
    call: &DrawCall<'_>,
    plan: &IoPlan,
    grid: &Grid,
    el: &Elements<'_>,
    raster: Option<&[Share<'_>]>,
    setup: Option<(&mut [Share<'_>], std::ops::Range<usize>, usize)>,
) -> Result<(u64, u64), KernelError> {
    let ts = grid.ts;
    let tiles_x = grid.tiles_x;
    let shares = raster.unwrap_or(&[]);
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
    let busy = |ty: i32| {
        (0..tiles_x).any(|tx| {
            let t = (ty * tiles_x + tx) as usize;
            shares.iter().any(|s| !s.bins[t].is_empty())
        })
    };
    let fs = &*call.kernels.fragment;
    let ops = FragOps::new(call.state);
    let job = RasterJob {
        call,
        plan,
        ops,
        prims,
        early_z: ops.depth_enabled() && !fs.may_discard() && !fs.writes_depth(),
        fb_width: fb.width as usize,
        tile_size: r.tile_size(),
    };
    // Bands of one tile row each: disjoint slices of the framebuffer.
    let band_px = (ts * grid.w) as usize;
    let bands: Vec<Mutex<Option<Band<'_>>>> = fb
        .color
        .chunks_mut(band_px)
        .zip(fb.depth.chunks_mut(band_px))
        .enumerate()
        .filter(|&(i, _)| busy(i as i32))
        .map(|(i, (color, depth))| {
            Mutex::new(Some(Band {
                y0: i as i32 * ts,
                color,
                depth,
            }))
        })
        .collect();
    let (setup_items, part, per_share): (Vec<Mutex<Option<&mut Share<'_>>>>, _, usize) = match setup
    {
        Some((s, p, n)) => (s.iter_mut().map(|s| Mutex::new(Some(s))).collect(), p, n),
        None => (Vec::new(), 0..0, 1),
    };
    let n_items = bands.len() + setup_items.len();
    if n_items == 0 {
        return Ok((0, 0));
    }
    let next = AtomicUsize::new(0);
    let failed = AtomicBool::new(false);
    let error: Mutex<Option<(usize, KernelError)>> = Mutex::new(None);
    let totals = Mutex::new((0u64, 0u64));
    let run = |_id: usize| {
        let mut worker: Option<Worker<'_>> = None;
        let mut merged: Vec<u32> = Vec::new();
        loop {
            let i = next.fetch_add(1, Ordering::Relaxed);
            if i >= n_items || failed.load(Ordering::Relaxed) {
                break;
            }
            if let Some(j) = i.checked_sub(bands.len()) {
                let taken = setup_items[j].lock().map_or(None, |mut g| g.take());
                if let Some(s) = taken {
                    let lo = (part.start + j * per_share).min(part.end);
                    let hi = (lo + per_share).min(part.end);
                    setup_share(s, call.mode, el, lo..hi, grid);
                }
                continue;
            }
            let taken = bands[i].lock().map_or(None, |mut g| g.take());
            let Some(mut band) = taken else { continue };
            let worker = worker.get_or_insert_with(|| Worker::new(&job));
            let ty = band.y0 / ts;
            let rows = (band.color.len() / job.fb_width) as i32;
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
                        &merged
                    }
                };
                let tile = PixRect {
                    x0: tx * ts,
                    y0: ty * ts,
                    x1: ((tx + 1) * ts).min(grid.w),
                    y1: ty * ts + rows,
                };
                if let Err(e) = worker.tile(&mut band, tile, bin) {
                    failed.store(true, Ordering::Relaxed);
                    let mut g = error.lock().unwrap_or_else(|p| p.into_inner());
                    if g.as_ref().is_none_or(|(j, _)| i < *j) {
                        *g = Some((i, e));
                    }
                    break;
                }
            }
        }
        if let Some(w) = worker {
            let mut t = totals.lock().unwrap_or_else(|p| p.into_inner());
            t.0 += w.shaded;
            t.1 += w.written;
        }
    };
    let threads = r.pool.threads().min(n_items);
    if r.pool.broadcast(threads, run).is_err() {
        return Err(KernelError::Internal("raster worker panicked".into()));
    }
    if let Some((_, e)) = error.into_inner().unwrap_or_else(|p| p.into_inner()) {
        return Err(e);
    }
    Ok(totals.into_inner().unwrap_or_else(|p| p.into_inner()))
}
