//! The vertex stage: run the vertex kernel over a range of vertices in batches of `lanes()`,
//! gathering AoS attributes into SoA and scattering the outputs back to AoS, and compute each
//! vertex's clip outcode while its outputs are still in cache. Work is handed out in chunks of
//! whole batches to the renderer's pool; each vertex's result depends only on its inputs, so
//! which thread shades which chunk cannot change a bit.

use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use vitrail_kernel::{KernelError, soa_index};

use crate::DrawCall;
use crate::clip::Clipper;
use crate::framebuffer::clamp01;
use crate::interface::IoPlan;
use crate::pool::Pool;
use crate::primitive::NON_FINITE;
use crate::setup::{ToWindow, WinVertex};

/// Shaded vertices `first..first + count`: vertex `v`'s output slot `s` is
/// `data[(v - first) * n_out + s]`, its clip outcode `codes[v - first]`. Kept by the renderer
/// across draws so big meshes do not allocate (and fault in) fresh memory every frame.
#[derive(Default)]
pub(crate) struct ShadedVertices {
    pub(crate) first: usize,
    pub(crate) count: usize,
    pub(crate) n_out: usize,
    pub(crate) data: Vec<[f32; 4]>,
    /// Per vertex: its clip outcode, or [`NON_FINITE`].
    pub(crate) codes: Vec<u32>,
    /// Per vertex with outcode 0 (inside the view volume and every clip plane): its window
    /// coordinates (`ToWindow::apply`, once per vertex rather than once per triangle using
    /// it). Unspecified for other vertices.
    pub(crate) win: Vec<WinVertex>,
    /// The same vertices' snapped x, y (`WinVertex::fixed`, which is within ±2^28).
    pub(crate) fixed: Vec<[i32; 2]>,
}

impl ShadedVertices {
    /// The output slots of vertex `v` (a vertex number of the draw), if it was shaded.
    #[inline]
    pub(crate) fn get(&self, v: u32) -> Option<&[[f32; 4]]> {
        let i = (v as usize).checked_sub(self.first)?;
        (i < self.count).then(|| &self.data[i * self.n_out..(i + 1) * self.n_out])
    }
}

/// Fewer vertices than this per thread are not worth a thread.
const MIN_VERTICES_PER_THREAD: usize = 1024;

/// Vertices per work item (rounded to whole batches).
const CHUNK_VERTICES: usize = 512;

/// A work item: the outputs and outcodes of one chunk of vertices, taken by one thread.
type Item<'a> = Mutex<Option<(&'a mut [[f32; 4]], &'a mut [u32], Window<'a>)>>;

/// Per-vertex window coordinates and their snapped x, y.
type Window<'a> = (&'a mut [WinVertex], &'a mut [[i32; 2]]);

/// Shade vertices `first..first + count` into `out` (its buffers are reused).
pub(crate) fn shade(
    call: &DrawCall<'_>,
    plan: &IoPlan,
    pool: &Pool,
    clipper: &Clipper,
    first: usize,
    count: usize,
    out: &mut ShadedVertices,
) -> Result<(), KernelError> {
    let vs = &*call.kernels.vertex;
    let n_out = vs.io().outputs.len();
    let lanes = vs.lanes();
    out.first = first;
    out.count = count;
    out.n_out = n_out;
    // Every slot of every vertex is written below: no need to clear what is reused.
    out.data.resize(count * n_out, [0.0; 4]);
    out.codes.resize(count, 0);
    out.win.resize(count, WinVertex::default());
    out.fixed.resize(count, [0; 2]);
    if count == 0 || n_out == 0 {
        out.codes.fill(NON_FINITE);
        return Ok(());
    }
    let chunk = CHUNK_VERTICES.next_multiple_of(lanes);
    let items: Vec<Item<'_>> = out
        .data
        .chunks_mut(chunk * n_out)
        .zip(out.codes.chunks_mut(chunk))
        .zip(out.win.chunks_mut(chunk))
        .zip(out.fixed.chunks_mut(chunk))
        .map(|(((d, c), w), f)| Mutex::new(Some((d, c, (w, f)))))
        .collect();
    let threads = pool
        .threads()
        .min(count / MIN_VERTICES_PER_THREAD)
        .min(items.len())
        .max(1);
    let next = AtomicUsize::new(0);
    let failed = AtomicBool::new(false);
    let error: Mutex<Option<(usize, KernelError)>> = Mutex::new(None);
    let run = |_id: usize| {
        let n_in = vs.io().inputs.len();
        let mut soa_in = vec![0.0f32; n_in * 4 * lanes];
        let mut soa_out = vec![0.0f32; n_out * 4 * lanes];
        loop {
            let i = next.fetch_add(1, Ordering::Relaxed);
            if i >= items.len() || failed.load(Ordering::Relaxed) {
                return;
            }
            let taken = items[i].lock().map_or(None, |mut g| g.take());
            let Some((data, codes, win)) = taken else {
                continue;
            };
            let start = first + i * chunk;
            if let Err(e) = shade_range(
                call,
                plan,
                clipper,
                start,
                data,
                (codes, win.0, win.1),
                &mut soa_in,
                &mut soa_out,
            ) {
                failed.store(true, Ordering::Relaxed);
                let mut g = error.lock().unwrap_or_else(|p| p.into_inner());
                if g.as_ref().is_none_or(|(j, _)| i < *j) {
                    *g = Some((i, e));
                }
                return;
            }
        }
    };
    if pool.broadcast(threads, run).is_err() {
        return Err(KernelError::Internal("vertex worker panicked".into()));
    }
    match error.into_inner().unwrap_or_else(|p| p.into_inner()) {
        Some((_, e)) => Err(e),
        None => Ok(()),
    }
}

/// Shade vertices `start..` into `out` (a whole number of vertices, `n_out` slots each) and
/// their outcodes, window coordinates and snapped x, y into `codes`, `win`, `fixed`.
#[allow(clippy::too_many_arguments)]
fn shade_range(
    call: &DrawCall<'_>,
    plan: &IoPlan,
    clipper: &Clipper,
    start: usize,
    out: &mut [[f32; 4]],
    (codes, win, fixed): (&mut [u32], &mut [WinVertex], &mut [[i32; 2]]),
    soa_in: &mut [f32],
    soa_out: &mut [f32],
) -> Result<(), KernelError> {
    let vs = &*call.kernels.vertex;
    let n_in = vs.io().inputs.len();
    let n_out = vs.io().outputs.len();
    let lanes = vs.lanes();
    let vertices = out.len() / n_out;
    let to_window = ToWindow::new(call.state);
    let pos = plan.vs_position;
    let mut done = 0;
    while done < vertices {
        let n = lanes.min(vertices - done);
        let v0 = start + done;
        match call.attribs.get(v0 * n_in..(v0 + n) * n_in) {
            Some(src) => {
                // Slot s of the batch is 4 rows of `lanes` floats, one per component.
                for (s, rows) in soa_in.chunks_exact_mut(4 * lanes).take(n_in).enumerate() {
                    let (c0, rest) = rows.split_at_mut(lanes);
                    let (c1, rest) = rest.split_at_mut(lanes);
                    let (c2, c3) = rest.split_at_mut(lanes);
                    let lanes_of = c0.iter_mut().zip(c1).zip(c2).zip(c3);
                    for ((((x, y), z), w), a) in lanes_of.zip(src.iter().skip(s).step_by(n_in)) {
                        (*x, *y, *z, *w) = (a[0], a[1], a[2], a[3]);
                    }
                }
            }
            None => {
                for l in 0..n {
                    let v = v0 + l;
                    for s in 0..n_in {
                        // A vertex past the end of the attribute array reads (0, 0, 0, 1).
                        let a = call
                            .attribs
                            .get(v * n_in + s)
                            .copied()
                            .unwrap_or([0.0, 0.0, 0.0, 1.0]);
                        for (c, &x) in a.iter().enumerate() {
                            soa_in[soa_index(s, c, l, lanes)] = x;
                        }
                    }
                }
            }
        }
        vs.run(&call.env, soa_in, soa_out, n)?;
        let batch = &mut out[done * n_out..(done + n) * n_out];
        for (s, rows) in soa_out.chunks_exact(4 * lanes).take(n_out).enumerate() {
            let (c0, rest) = rows.split_at(lanes);
            let (c1, rest) = rest.split_at(lanes);
            let (c2, c3) = rest.split_at(lanes);
            let lanes_of = c0.iter().zip(c1).zip(c2).zip(c3);
            for ((((&x, &y), &z), &w), o) in lanes_of.zip(batch.iter_mut().skip(s).step_by(n_out)) {
                *o = [x, y, z, w];
            }
        }
        for l in 0..n {
            let dst = &mut batch[l * n_out..(l + 1) * n_out];
            if call.state.clamp_color {
                for &s in &plan.vs_colors {
                    dst[s] = dst[s].map(clamp01);
                }
            }
            let code = if clipper.finite(dst) {
                clipper.outcode_finite(dst)
            } else {
                NON_FINITE
            };
            codes[done + l] = code;
            if let (0, Some(p)) = (code, pos) {
                let w = to_window.apply(dst[p]);
                let (x, y) = w.fixed();
                win[done + l] = w;
                fixed[done + l] = [x as i32, y as i32];
            }
        }
        done += n;
    }
    Ok(())
}
