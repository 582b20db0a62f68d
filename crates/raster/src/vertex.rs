//! The vertex stage: run the vertex kernel over a range of vertices in batches of
//! `lanes()`, gathering AoS attributes into SoA and scattering the outputs back to AoS, split
//! across threads by contiguous ranges (each vertex's result depends only on its inputs).

use vitrail_kernel::{KernelError, soa_index};

use crate::DrawCall;
use crate::framebuffer::clamp01;
use crate::interface::IoPlan;

/// Shaded vertices `first..first + count`: vertex `v`'s output slot `s` is
/// `data[(v - first) * n_out + s]`.
pub(crate) struct ShadedVertices {
    pub(crate) first: usize,
    pub(crate) count: usize,
    pub(crate) n_out: usize,
    pub(crate) data: Vec<[f32; 4]>,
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

pub(crate) fn shade(
    call: &DrawCall<'_>,
    plan: &IoPlan,
    threads: usize,
    first: usize,
    count: usize,
) -> Result<ShadedVertices, KernelError> {
    let vs = &*call.kernels.vertex;
    let n_out = vs.io().outputs.len();
    let lanes = vs.lanes();
    let mut data = vec![[0.0f32; 4]; count * n_out];
    if count == 0 || n_out == 0 {
        return Ok(ShadedVertices {
            first,
            count,
            n_out,
            data,
        });
    }
    let batches = count.div_ceil(lanes);
    let threads = threads.min(count / MIN_VERTICES_PER_THREAD).max(1);
    let batches_per_thread = batches.div_ceil(threads);
    let chunk = batches_per_thread * lanes * n_out;
    if threads == 1 {
        shade_range(call, plan, first, &mut data)?;
    } else {
        std::thread::scope(|scope| {
            let handles: Vec<_> = data
                .chunks_mut(chunk)
                .enumerate()
                .map(|(i, out)| {
                    let start = first + i * batches_per_thread * lanes;
                    scope.spawn(move || shade_range(call, plan, start, out))
                })
                .collect();
            handles.into_iter().try_for_each(|h| {
                h.join()
                    .unwrap_or_else(|_| Err(KernelError::Internal("vertex worker panicked".into())))
            })
        })?;
    }
    Ok(ShadedVertices {
        first,
        count,
        n_out,
        data,
    })
}

/// Shade vertices `start..` into `out` (a whole number of vertices, `n_out` slots each).
fn shade_range(
    call: &DrawCall<'_>,
    plan: &IoPlan,
    start: usize,
    out: &mut [[f32; 4]],
) -> Result<(), KernelError> {
    let vs = &*call.kernels.vertex;
    let n_in = vs.io().inputs.len();
    let n_out = vs.io().outputs.len();
    let lanes = vs.lanes();
    let mut soa_in = vec![0.0f32; n_in * 4 * lanes];
    let mut soa_out = vec![0.0f32; n_out * 4 * lanes];
    let vertices = out.len() / n_out;
    let mut done = 0;
    while done < vertices {
        let n = lanes.min(vertices - done);
        for l in 0..n {
            let v = start + done + l;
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
        vs.run(&call.env, &soa_in, &mut soa_out, n)?;
        for l in 0..n {
            let dst = &mut out[(done + l) * n_out..(done + l + 1) * n_out];
            for (s, slot) in dst.iter_mut().enumerate() {
                for (c, x) in slot.iter_mut().enumerate() {
                    *x = soa_out[soa_index(s, c, l, lanes)];
                }
            }
            if call.state.clamp_color {
                for &s in &plan.vs_colors {
                    dst[s] = dst[s].map(clamp01);
                }
            }
        }
        done += n;
    }
    Ok(())
}
