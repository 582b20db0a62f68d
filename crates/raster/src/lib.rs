//! vitrail-raster: the software GPU's fixed-function middle. It sits between the GL state
//! machine (`vitrail-gl`, which calls [`Renderer::draw`]) and the compiled shaders, which it only
//! sees through the `vitrail_kernel::{VertexKernel, FragmentKernel}` traits.
//!
//! Data path of one draw: vertex kernel over the referenced vertices (`vertex`) → primitive
//! assembly (`assemble`) → homogeneous clipping (`clip`) → perspective divide, viewport,
//! culling, fixed-point setup (`setup`, driven by `primitive`) → binning into tiles (`draw`) →
//! per-tile workers: coverage with the top-left rule, 2x2 quads, interpolation, fragment
//! kernel (`tile`) → per-fragment operations (`fragment_ops`) → [`Framebuffer`].
//!
//! Output is byte-identical for any thread count and tile size: each primitive's setup depends
//! on it alone, each tile replays its bin in draw order, and every per-pixel value is computed
//! from absolute window coordinates only (never incrementally across a tile).
//!
//! Rules followed (GL 2.1 unless said otherwise):
//! * triangles: 8 sub-pixel bits (round to nearest even), pixel centres at half-integers, and on
//!   an exact tie the *left* and *bottom* edges (window y up) own the pixel, as llvmpipe does;
//!   clipping against near/far and user planes (`gl_ClipVertex`), a guard band for x/y (the
//!   viewport rectangle does the exact side clipping); NaN/inf positions drop the primitive;
//! * varyings perspective-correct; depth and `gl_FragCoord.w` (1/w) linear in screen space;
//!   colours (locations 0..=3) clamped after the vertex stage and flat-shaded from the
//!   provoking vertex of table 2.12 when `flat_shading`;
//! * points: squares of the rounded size (§3.3.1), `gl_PointCoord` with origin upper left;
//! * lines: the §3.4.2 column rule (x-major: each column whose centre lies in the half-open
//!   span from the first endpoint gets `width` pixels); for width 1 this is the diamond-exit
//!   result except next to the endpoints. (llvmpipe draws lines as two triangles; expect
//!   small differences at line ends.)
//! * per fragment: scissor, alpha test, depth test (early when the shader can neither discard
//!   nor write depth), blending with every GL 2.1 factor/equation, colour mask; unorm8 by
//!   round-half-to-even of `float32(c * 255)`. No stencil, dithering, logic op, stipple,
//!   antialiasing, or polygon offset for line/point polygon modes; only colour output 0 is
//!   written (one colour buffer).

mod assemble;
mod clip;
mod draw;
mod fragment_ops;
mod framebuffer;
mod interface;
mod pool;
mod primitive;
mod setup;
mod state;
mod tile;
mod vertex;

pub use assemble::index_bounds;
pub use framebuffer::{Framebuffer, float_to_unorm8};
pub use state::{
    Blend, BlendEquation, BlendFactor, CompareFunc, Face, FrontFace, PolygonMode, PrimitiveMode,
    RasterState, Rect,
};
pub use vitrail_kernel::{KernelEnv, KernelError, ProgramKernels};

/// One `glDrawArrays` / `glDrawElements` worth of work.
#[derive(Clone, Copy, Debug)]
pub struct DrawCall<'a> {
    pub mode: PrimitiveMode,
    /// Vertex shader inputs, AoS: vertex `v`'s slot `s` is `attribs[v * n + s]` with
    /// `n = kernels.vertex.io().inputs.len()`. A vertex past the end of `attribs` reads
    /// (0, 0, 0, 1) for every slot (a robust zero, never an out-of-bounds read).
    pub attribs: &'a [[f32; 4]],
    /// Vertices `0..vertex_count` may be referenced.
    pub vertex_count: usize,
    /// Optional element indices. A primitive that uses an index `>= vertex_count` is skipped.
    pub indices: Option<&'a [u32]>,
    /// The smallest and largest of `indices` when the caller knows them (it scanned them
    /// already): they must be exactly those. `None`: the rasterizer scans the indices itself.
    pub index_range: Option<(u32, u32)>,
    pub kernels: &'a ProgramKernels,
    pub env: KernelEnv<'a>,
    pub state: &'a RasterState,
}

/// Counters of one draw, for tests and benchmarks.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct DrawStats {
    /// Vertices run through the vertex kernel.
    pub vertices_shaded: u64,
    /// Primitives produced by assembly (triangles after splitting quads/polygons, lines, points).
    pub primitives_in: u64,
    /// Primitives that reached rasterization (after clipping, which may split a triangle into a
    /// fan, and culling).
    pub primitives_out: u64,
    /// Covered fragments sent to the fragment kernel (helper lanes not counted).
    pub fragments_shaded: u64,
    /// Fragments that passed every test and were written.
    pub fragments_written: u64,
}

impl std::ops::AddAssign for DrawStats {
    fn add_assign(&mut self, o: DrawStats) {
        self.vertices_shaded += o.vertices_shaded;
        self.primitives_in += o.primitives_in;
        self.primitives_out += o.primitives_out;
        self.fragments_shaded += o.fragments_shaded;
        self.fragments_written += o.fragments_written;
    }
}

/// Default tile edge in pixels.
pub const DEFAULT_TILE_SIZE: u32 = 64;

/// The rasterizer: a persistent pool of worker threads, a tile size, and buffers kept from
/// one draw to the next. Clones share the pool and the buffers (a clone drawing while another
/// draws gets fresh buffers); the threads are joined when the last clone is dropped.
#[derive(Clone)]
pub struct Renderer {
    pool: std::sync::Arc<pool::Pool>,
    tile_size: u32,
    pass_prims: usize,
    scratch: std::sync::Arc<std::sync::Mutex<draw::Scratch>>,
}

impl std::fmt::Debug for Renderer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Renderer")
            .field("threads", &self.threads())
            .field("tile_size", &self.tile_size)
            .field("pass_prims", &self.pass_prims)
            .finish()
    }
}

impl Renderer {
    /// A renderer using `threads` threads, the caller's included (0 = the machine's available
    /// parallelism). Starts `threads - 1` worker threads, parked between draws.
    pub fn new(threads: usize) -> Self {
        let threads = if threads == 0 {
            std::thread::available_parallelism().map_or(1, |n| n.get())
        } else {
            threads
        };
        Renderer {
            pool: std::sync::Arc::new(pool::Pool::new(threads)),
            tile_size: DEFAULT_TILE_SIZE,
            pass_prims: draw::PRIMS_PER_PASS,
            scratch: Default::default(),
        }
    }

    /// Use square tiles of `px` pixels, rounded up to an even number in 8..=1024 (quads must not
    /// straddle tiles).
    pub fn with_tile_size(mut self, px: u32) -> Self {
        self.tile_size = px.clamp(8, 1024).next_multiple_of(2);
        self
    }

    /// Set up and rasterize at most `n` (at least 1) primitives per pass (memory is bounded by
    /// two passes). Output does not depend on it; tests use small passes to exercise the
    /// pipelining of big draws with small meshes.
    #[doc(hidden)]
    pub fn with_pass_size(mut self, n: usize) -> Self {
        self.pass_prims = n.max(1);
        self
    }

    /// Runs `f(i, c)` for every chunk `c = data.chunks_mut(chunk).nth(i)` on the renderer's
    /// threads (the caller's included), returning when all are done. For work whose result
    /// per chunk does not depend on which thread runs it (the GL layer's vertex fetch).
    ///
    /// # Panics
    /// If `f` panics (on whichever thread).
    pub fn for_each_chunk_mut<T: Send>(
        &self,
        data: &mut [T],
        chunk: usize,
        f: impl Fn(usize, &mut [T]) + Sync,
    ) {
        let items: Vec<std::sync::Mutex<Option<&mut [T]>>> = data
            .chunks_mut(chunk.max(1))
            .map(|c| std::sync::Mutex::new(Some(c)))
            .collect();
        let next = std::sync::atomic::AtomicUsize::new(0);
        let run = |_| {
            loop {
                let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let Some(item) = items.get(i) else { return };
                if let Some(c) = item.lock().map_or(None, |mut g| g.take()) {
                    f(i, c);
                }
            }
        };
        if self.pool.broadcast(items.len(), run).is_err() {
            panic!("a Renderer::for_each_chunk_mut call panicked");
        }
    }

    fn pass_prims(&self) -> usize {
        self.pass_prims
    }

    pub fn threads(&self) -> usize {
        self.pool.threads()
    }

    pub fn tile_size(&self) -> u32 {
        self.tile_size
    }

    /// Run one draw into `fb`. Errors come only from the kernels (e.g. a loop budget exceeded);
    /// the framebuffer may then hold part of the draw.
    pub fn draw(
        &self,
        fb: &mut Framebuffer,
        call: &DrawCall<'_>,
    ) -> Result<DrawStats, KernelError> {
        draw::draw(self, fb, call)
    }
}
