//! One draw, end to end: vertex stage (parallel) → assembly (sequential) → in passes of up to
//! 32k primitives: clipping and setup (contiguous shares in parallel) → binning into tiles in
//! draw order → workers draining bands of tiles (parallel).
//!
//! Determinism: setting up a primitive depends on that primitive alone, each tile replays its
//! bin in primitive order, and a pixel's value depends only on its window coordinates and that
//! order, so the thread count and tile size cannot change a single byte.

use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use vitrail_kernel::KernelError;
use vitrail_kernel::state::MAX_CLIP_PLANES;

use crate::assemble::Assembled;
use crate::assemble::{Elements, assemble};
use crate::clip::Clipper;
use crate::fragment_ops::FragOps;
use crate::interface::IoPlan;
use crate::primitive::{NON_FINITE, PrimBuilder};
use crate::setup::{PixRect, SetupCtx};
use crate::tile::{Band, PrimSet, RasterJob, Worker};
use crate::{DrawCall, DrawStats, Framebuffer, Renderer, vertex};

pub(crate) fn draw(
    r: &Renderer,
    fb: &mut Framebuffer,
    call: &DrawCall<'_>,
) -> Result<DrawStats, KernelError> {
    let mut stats = DrawStats::default();
    let st = call.state;
    let quads = call.kernels.fragment.quads();
    if !(1..=8).contains(&quads) || call.kernels.vertex.lanes() == 0 {
        // The batch contract: fragment live masks are u32 (at most 8 quads), batches non-empty.
        return Err(KernelError::Internal(format!(
            "kernel batch shape unsupported by the rasterizer: {} vertex lanes, {quads} fragment quads (1..=8)",
            call.kernels.vertex.lanes()
        )));
    }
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
    let verts = vertex::shade(call, &plan, r.threads(), lo, hi - lo + 1)?;
    stats.vertices_shaded = verts.count as u64;

    let user_planes = (0..MAX_CLIP_PLANES)
        .filter(|i| st.clip_planes & (1 << i) != 0)
        .map(|i| call.env.legacy.clip_plane[i]);
    let user_planes: Vec<[f32; 4]> = user_planes.collect();
    let clipper = || {
        Clipper::new(
            verts.n_out,
            pos,
            plan.vs_clip_vertex,
            user_planes.iter().copied(),
            (st.viewport.w, st.viewport.h),
        )
    };
    let codes: Vec<u32> = {
        let c = clipper();
        verts
            .data
            .chunks(verts.n_out.max(1))
            .take(verts.count)
            .map(|v| {
                if c.finite(v) {
                    c.outcode(v)
                } else {
                    NON_FINITE
                }
            })
            .collect()
    };
    // One builder per setup thread; each sets up a contiguous share of a pass, and the shares
    // are read back in order, so the result does not depend on the split.
    let setup_threads = r.threads().max(1);
    let mut builders: Vec<PrimBuilder<'_>> = (0..setup_threads)
        .map(|_| PrimBuilder {
            ctx: SetupCtx::new(st, &plan, (fb.width, fb.height)),
            clipper: clipper(),
            verts: &verts,
            pos,
            prims: Vec::new(),
            arena: Vec::new(),
            codes: &codes,
        })
        .collect();
    let mut assembled = Vec::new();
    assemble(call.mode, &el, |a| assembled.push(a));
    stats.primitives_in = assembled.len() as u64;
    // Set up and rasterize in passes of bounded size (memory stays bounded for huge meshes);
    // passes run one after the other, so draw order is kept.
    for chunk in assembled.chunks(PRIMS_PER_PASS) {
        let n = if chunk.len() >= MIN_PRIMS_PER_SETUP_THREAD * 2 {
            setup_threads
        } else {
            1
        };
        let share = chunk.len().div_ceil(n);
        let setup = |b: &mut PrimBuilder<'_>, part: &[Assembled]| {
            b.prims.clear();
            b.arena.clear();
            b.prims.reserve(part.len());
            b.arena.reserve(part.len() * plan.varying_index.len() * 12);
            for &a in part {
                b.push(a);
            }
        };
        if n == 1 {
            setup(&mut builders[0], chunk);
        } else {
            std::thread::scope(|s| {
                for (b, part) in builders.iter_mut().zip(chunk.chunks(share)) {
                    s.spawn(move || setup(b, part));
                }
            });
        }
        let used = &builders[..n.min(chunk.len().div_ceil(share))];
        let set = PrimSet::new(used.iter().map(|b| (&b.prims[..], &b.arena[..])).collect());
        let total: usize = used.iter().map(|b| b.prims.len()).sum();
        stats.primitives_out += total as u64;
        if total > 0 {
            let (shaded, written) = raster_pass(r, fb, call, &plan, set)?;
            stats.fragments_shaded += shaded;
            stats.fragments_written += written;
        }
    }
    Ok(stats)
}

/// Below this many primitives per thread, setup stays on one thread.
const MIN_PRIMS_PER_SETUP_THREAD: usize = 2048;

/// Primitives set up, binned and rasterized together.
const PRIMS_PER_PASS: usize = 1 << 15;

/// Bin `prims` into tiles and rasterize them with the renderer's threads. Returns
/// (fragments shaded, fragments written).
fn raster_pass(
    r: &Renderer,
    fb: &mut Framebuffer,
    call: &DrawCall<'_>,
    plan: &IoPlan,
    prims: PrimSet<'_>,
) -> Result<(u64, u64), KernelError> {
    // Bin by bounding box, in draw order.
    let ts = r.tile_size() as i32;
    let (w, h) = (fb.width as i32, fb.height as i32);
    let tiles_x = (w + ts - 1) / ts;
    let tiles_y = (h + ts - 1) / ts;
    let mut bins: Vec<Vec<u32>> = vec![Vec::new(); (tiles_x * tiles_y) as usize];
    for (i, p) in prims.iter() {
        for ty in p.bbox.y0 / ts..=(p.bbox.y1 - 1) / ts {
            for tx in p.bbox.x0 / ts..=(p.bbox.x1 - 1) / ts {
                bins[(ty * tiles_x + tx) as usize].push(i);
            }
        }
    }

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
    // Bands of one tile row each: disjoint slices of the framebuffer, handed out in order.
    let band_px = (ts * w) as usize;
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
    let next = AtomicUsize::new(0);
    let failed = AtomicBool::new(false);
    let run = || -> Result<(u64, u64), KernelError> {
        let mut worker = Worker::new(&job);
        loop {
            let b = next.fetch_add(1, Ordering::Relaxed);
            if b >= bands.len() || failed.load(Ordering::Relaxed) {
                return Ok((worker.shaded, worker.written));
            }
            let taken = bands[b].lock().map_or(None, |mut g| g.take());
            let Some(mut band) = taken else { continue };
            let ty = b as i32;
            let rows = (band.color.len() / job.fb_width) as i32;
            for tx in 0..tiles_x {
                let bin = &bins[(ty * tiles_x + tx) as usize];
                if bin.is_empty() {
                    continue;
                }
                let tile = PixRect {
                    x0: tx * ts,
                    y0: ty * ts,
                    x1: ((tx + 1) * ts).min(w),
                    y1: ty * ts + rows,
                };
                if let Err(e) = worker.tile(&mut band, tile, bin) {
                    failed.store(true, Ordering::Relaxed);
                    return Err(e);
                }
            }
        }
    };
    // Small passes are not worth a thread each.
    let busy_bands = (0..tiles_y)
        .filter(|&ty| (0..tiles_x).any(|tx| !bins[(ty * tiles_x + tx) as usize].is_empty()));
    let threads = r.threads().min(busy_bands.count()).max(1);
    let results: Vec<Result<(u64, u64), KernelError>> = if threads == 1 {
        vec![run()]
    } else {
        std::thread::scope(|s| {
            let handles: Vec<_> = (0..threads).map(|_| s.spawn(run)).collect();
            handles
                .into_iter()
                .map(|h| {
                    h.join().unwrap_or_else(|_| {
                        Err(KernelError::Internal("raster worker panicked".into()))
                    })
                })
                .collect()
        })
    };
    let mut totals = (0, 0);
    for res in results {
        let (shaded, written) = res?;
        totals.0 += shaded;
        totals.1 += written;
    }
    Ok(totals)
}
