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
use crate::primitive::{NON_FINITE, Snap, W_NOT_POSITIVE};
use crate::setup::{ToWindow, WinVertex};
use wide::f32x4;

/// Shaded vertices `first..first + count`: vertex `v`'s output slot `s` is
/// `data[(v - first) * n_out + s]`, its clip outcode `snap[v - first].code`. Kept by the renderer
/// across draws so big meshes do not allocate (and fault in) fresh memory every frame.
#[derive(Default)]
pub(crate) struct ShadedVertices {
    pub(crate) first: usize,
    pub(crate) count: usize,
    pub(crate) n_out: usize,
    pub(crate) data: Vec<[f32; 4]>,
    /// Per vertex: its clip outcode (with [`NON_FINITE`], [`W_NOT_POSITIVE`]) and, when the
    /// outcode is 0, its snapped x, y (`WinVertex::fixed`, within ±2^28): what set-up reads of
    /// every triangle, most of which (in a dense mesh) go no further.
    pub(crate) snap: Vec<Snap>,
    /// Per vertex with outcode 0 (inside the view volume and every clip plane): its window
    /// coordinates (`ToWindow::apply`, once per vertex rather than once per triangle using
    /// it). Unspecified for other vertices.
    pub(crate) win: Vec<WinVertex>,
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

/// A work item: the outputs, outcodes and window coordinates of one chunk of vertices,
/// taken by one thread.
type Item<'a> = Mutex<Option<(&'a mut [[f32; 4]], &'a mut [Snap], &'a mut [WinVertex])>>;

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
    out.snap.resize(count, Snap::default());
    out.win.resize(count, WinVertex::default());
    if count == 0 || n_out == 0 {
        out.snap.fill(Snap {
            code: NON_FINITE,
            ..Snap::default()
        });
        return Ok(());
    }
    let chunk = CHUNK_VERTICES.next_multiple_of(lanes);
    let items: Vec<Item<'_>> = out
        .data
        .chunks_mut(chunk * n_out)
        .zip(out.snap.chunks_mut(chunk))
        .zip(out.win.chunks_mut(chunk))
        .map(|((d, c), w)| Mutex::new(Some((d, c, w))))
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
                (codes, win),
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
/// their outcodes and snapped x, y into `snap`, their window coordinates into `win`.
#[allow(clippy::too_many_arguments)]
fn shade_range(
    call: &DrawCall<'_>,
    plan: &IoPlan,
    clipper: &Clipper,
    start: usize,
    out: &mut [[f32; 4]],
    (snap, win): (&mut [Snap], &mut [WinVertex]),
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
            Some(src) => match lanes {
                4 => gather::<4>(src, n_in, soa_in),
                8 => gather::<8>(src, n_in, soa_in),
                16 => gather::<16>(src, n_in, soa_in),
                _ => {
                    // Slot s of the batch is 4 rows of `lanes` floats, one per component.
                    for (s, rows) in soa_in.chunks_exact_mut(4 * lanes).take(n_in).enumerate() {
                        let (c0, rest) = rows.split_at_mut(lanes);
                        let (c1, rest) = rest.split_at_mut(lanes);
                        let (c2, c3) = rest.split_at_mut(lanes);
                        let lanes_of = c0.iter_mut().zip(c1).zip(c2).zip(c3);
                        for ((((x, y), z), w), a) in lanes_of.zip(src.iter().skip(s).step_by(n_in))
                        {
                            (*x, *y, *z, *w) = (a[0], a[1], a[2], a[3]);
                        }
                    }
                }
            },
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
        match lanes {
            4 => scatter::<4>(soa_out, n_out, batch),
            8 => scatter::<8>(soa_out, n_out, batch),
            16 => scatter::<16>(soa_out, n_out, batch),
            _ => {
                for (s, rows) in soa_out.chunks_exact(4 * lanes).take(n_out).enumerate() {
                    let (c0, rest) = rows.split_at(lanes);
                    let (c1, rest) = rest.split_at(lanes);
                    let (c2, c3) = rest.split_at(lanes);
                    let lanes_of = c0.iter().zip(c1).zip(c2).zip(c3);
                    for ((((&x, &y), &z), &w), o) in
                        lanes_of.zip(batch.iter_mut().skip(s).step_by(n_out))
                    {
                        *o = [x, y, z, w];
                    }
                }
            }
        }
        // Four vertices at a time when only the view volume clips: their positions
        // transposed into lanes for the finiteness test, the outcodes and the window
        // transform; the same results as the loop below, which takes the rest.
        let mut first = 0;
        if let Some(p) = pos.filter(|_| clipper.view_only()) {
            while first + 4 <= n {
                let vs = &mut batch[first * n_out..(first + 4) * n_out];
                if call.state.clamp_color {
                    for dst in vs.chunks_exact_mut(n_out) {
                        for &s in &plan.vs_colors {
                            dst[s] = dst[s].map(clamp01);
                        }
                    }
                }
                let lane = |k: usize| f32x4::new(vs[k * n_out + p]);
                let [x, y, z, w] = f32x4::transpose([lane(0), lane(1), lane(2), lane(3)]);
                let finite =
                    (x.is_finite() & y.is_finite() & z.is_finite() & w.is_finite()).move_mask();
                let codes = clipper.outcodes4(x, y, z, w);
                let [wx, wy, wz, iw] = to_window.apply4(x, y, z, w).map(f32x4::to_array);
                let w = w.to_array();
                for k in 0..4 {
                    let mut s = Snap {
                        code: if finite & (1 << k) != 0 {
                            codes[k]
                        } else {
                            NON_FINITE
                        },
                        ..Snap::default()
                    };
                    if s.code == 0 {
                        // Inside every plane, so w >= |z| >= 0: only (0, 0, 0, 0) has no
                        // projection.
                        if w[k] > 0.0 {
                            let v = WinVertex {
                                x: wx[k],
                                y: wy[k],
                                z: wz[k],
                                inv_w: iw[k],
                            };
                            let (x, y) = v.fixed();
                            win[done + first + k] = v;
                            (s.x, s.y) = (x as i32, y as i32);
                        } else {
                            s.code = W_NOT_POSITIVE;
                        }
                    }
                    snap[done + first + k] = s;
                }
                first += 4;
            }
        }
        for l in first..n {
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
            let mut s = Snap {
                code,
                ..Snap::default()
            };
            if let (0, Some(p)) = (code, pos) {
                // Inside every plane, so w >= |z| >= 0: only (0, 0, 0, 0) has no projection.
                if dst[p][3] > 0.0 {
                    let w = to_window.apply(dst[p]);
                    let (x, y) = w.fixed();
                    win[done + l] = w;
                    (s.x, s.y) = (x as i32, y as i32);
                } else {
                    s.code = W_NOT_POSITIVE;
                }
            }
            snap[done + l] = s;
        }
        done += n;
    }
    Ok(())
}

/// AoS attributes of up to `L` vertices (`n_in` slots each) into the kernel's SoA input batch
/// (slot s, component c, lane l at `(4 s + c) L + l`), with the batch width a constant.
fn gather<const L: usize>(src: &[[f32; 4]], n_in: usize, soa: &mut [f32]) {
    let (rows, _) = soa.as_chunks_mut::<L>();
    let (slots, _) = rows.as_chunks_mut::<4>();
    for (l, attrs) in (0..L).zip(src.chunks_exact(n_in)) {
        for (a, slot) in attrs.iter().zip(slots.iter_mut()) {
            for (c, row) in slot.iter_mut().enumerate() {
                row[l] = a[c];
            }
        }
    }
}

/// The kernel's SoA output batch back to AoS (`n_out` slots per vertex), batch width `L`.
fn scatter<const L: usize>(soa: &[f32], n_out: usize, out: &mut [[f32; 4]]) {
    let (rows, _) = soa.as_chunks::<L>();
    let (slots, _) = rows.as_chunks::<4>();
    for (l, dst) in (0..L).zip(out.chunks_exact_mut(n_out)) {
        for (o, slot) in dst.iter_mut().zip(slots) {
            *o = [slot[0][l], slot[1][l], slot[2][l], slot[3][l]];
        }
    }
}
