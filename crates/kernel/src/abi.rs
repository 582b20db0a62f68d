//! The batch contract: how the rasterizer hands lanes to an executor and gets results back.
//!
//! Everything is structure-of-arrays. A stage's inputs and outputs are numbered *slots*
//! ([`StageIo`]); each slot has four `f32` components; the value of component `c` of slot `s`
//! for lane `l` lives at `buf[(s * 4 + c) * lanes + l]`, where `lanes` is the batch width
//! ([`VertexKernel::lanes`], or `4 * FragmentKernel::quads` for fragments).
//!
//! Fragment lanes come in 2x2 quads: lane `4q + i` is pixel `(x0 + (i & 1), y0 + (i >> 1))` of
//! quad `q` (window y up), so `dFdx` pairs lanes (0,1) and (2,3), `dFdy` pairs (0,2) and (1,3).

use std::sync::Arc;

use crate::state::LegacyState;
use crate::texture::TextureUnit;

/// What a slot carries. Locations are the front end's numbering (see `vitrail-glsl`'s interface
/// table): built-in attributes and varyings have fixed locations, user ones come after.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum IoKind {
    /// `layout(location = N)` in the lowered shader: attributes (VS in), varyings (VS out /
    /// FS in), colour outputs (FS out, `gl_FragColor` = `gl_FragData[0]` = 0).
    Location(u32),
    /// `gl_Position` (VS out).
    Position,
    /// `gl_PointSize` (VS out).
    PointSize,
    /// `gl_FragCoord` (FS in): window x, y, depth z in [0, 1], 1/w.
    FragCoord,
    /// `gl_FrontFacing` (FS in): 1.0 for front-facing, 0.0 for back-facing, in component 0.
    FrontFacing,
    /// `gl_PointCoord` (FS in, GLSL 1.20).
    PointCoord,
    /// `gl_FragDepth` (FS out), in component 0.
    FragDepth,
}

/// One slot of a stage's interface.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct IoSlot {
    pub kind: IoKind,
    /// Components actually used (1..=4); the buffer always reserves four.
    pub components: u8,
}

/// The slot tables of one compiled stage: slot `i` of the input buffer is `inputs[i]`, slot `j`
/// of the output buffer is `outputs[j]`.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct StageIo {
    pub inputs: Vec<IoSlot>,
    pub outputs: Vec<IoSlot>,
}

impl StageIo {
    /// The input slot index that carries `kind`, if the stage reads it.
    pub fn input(&self, kind: IoKind) -> Option<usize> {
        self.inputs.iter().position(|s| s.kind == kind)
    }
    /// The output slot index that carries `kind`, if the stage writes it.
    pub fn output(&self, kind: IoKind) -> Option<usize> {
        self.outputs.iter().position(|s| s.kind == kind)
    }
}

/// Index of component `c` of slot `s` for lane `l` in a buffer `lanes` wide.
#[inline]
pub fn soa_index(slot: usize, component: usize, lane: usize, lanes: usize) -> usize {
    (slot * 4 + component) * lanes + lane
}

/// What a resource binding of a lowered shader refers to. Built by the front end's interface
/// table, consumed by both executors when they build a kernel.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BindingTarget {
    /// The legacy state block ([`LegacyState`], always binding 0).
    Legacy,
    /// A user uniform stored at this byte offset of the uniform arena (layout: see
    /// [`crate::ARENA_LAYOUT`]).
    Arena { offset: u32 },
    /// The texture half of a GLSL sampler: the texture unit number is the `i32` at `unit_offset`
    /// in the arena; `kind` is the GLSL sampler type (the lowered naga image type may differ:
    /// 1D is lowered as 2D, shadow samplers as 3D with the reference in `r`).
    Texture { unit_offset: u32, kind: SamplerKind },
    /// The sampler half of a GLSL sampler (carries no data: state comes from the texture).
    Sampler,
}

/// GLSL 1.10 sampler types.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SamplerKind {
    D1,
    D2,
    D3,
    Cube,
    Shadow1D,
    Shadow2D,
}

/// `binding → target` for every resource global of a program (group 0).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct BindingMap {
    pub entries: Vec<(u32, BindingTarget)>,
}

impl BindingMap {
    /// The target of `binding`, if the program has it.
    pub fn get(&self, binding: u32) -> Option<BindingTarget> {
        self.entries
            .iter()
            .find(|(b, _)| *b == binding)
            .map(|&(_, t)| t)
    }
}

/// Everything a kernel reads besides its lane inputs. Shared, read-only, by all threads.
#[derive(Clone, Copy)]
pub struct KernelEnv<'a> {
    /// The legacy state block (binding 0).
    pub legacy: &'a LegacyState,
    /// The program's user-uniform arena.
    pub uniforms: &'a [u8],
    /// Texture units, indexed by the unit number stored in a sampler uniform. A unit past the
    /// end, or a unit without a complete texture of the sampler's target, samples (0, 0, 0, 1).
    pub units: &'a [TextureUnit],
    /// Loop iterations one invocation may run before the kernel stops with
    /// [`KernelError::LoopBudget`] (so a shader that never ends cannot hang the caller).
    pub loop_budget: u64,
}

impl std::fmt::Debug for KernelEnv<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("KernelEnv")
            .field("uniforms", &self.uniforms.len())
            .field("units", &self.units.len())
            .field("loop_budget", &self.loop_budget)
            .finish()
    }
}

/// Default for [`KernelEnv::loop_budget`].
pub const DEFAULT_LOOP_BUDGET: u64 = 1 << 20;

/// Why a kernel call stopped. The batch's outputs are unspecified after an error.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum KernelError {
    /// A loop ran more than [`KernelEnv::loop_budget`] iterations.
    LoopBudget,
    /// The shader needs something this executor does not do; the message names the construct.
    Unsupported(String),
    /// Anything else that went wrong while running the shader (a bug, reported, not a panic).
    Internal(String),
}

impl std::fmt::Display for KernelError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            KernelError::LoopBudget => write!(f, "shader loop exceeded its iteration budget"),
            KernelError::Unsupported(m) => write!(f, "unsupported: {m}"),
            KernelError::Internal(m) => write!(f, "internal error: {m}"),
        }
    }
}

impl std::error::Error for KernelError {}

/// A compiled vertex stage. Runs up to [`lanes`](Self::lanes) vertices per call.
pub trait VertexKernel: Send + Sync {
    /// The slot tables (inputs are attributes, outputs are varyings and built-ins).
    fn io(&self) -> &StageIo;
    /// Batch width (vertices per call).
    fn lanes(&self) -> usize;
    /// Shade `count` (≤ `lanes`) vertices. `inputs` and `outputs` are SoA buffers
    /// `lanes` wide with `io().inputs.len()` and `io().outputs.len()` slots.
    fn run(
        &self,
        env: &KernelEnv<'_>,
        inputs: &[f32],
        outputs: &mut [f32],
        count: usize,
    ) -> Result<(), KernelError>;
}

/// A compiled fragment stage. Runs [`quads`](Self::quads) 2x2 quads per call.
pub trait FragmentKernel: Send + Sync {
    /// The slot tables (inputs are varyings and built-ins, outputs colours and depth).
    fn io(&self) -> &StageIo;
    /// Quads per call (the batch is `4 * quads` lanes wide).
    fn quads(&self) -> usize;
    /// Whether the shader may `discard` (no early depth test then).
    fn may_discard(&self) -> bool;
    /// Whether the shader writes `gl_FragDepth` (no early depth test then).
    fn writes_depth(&self) -> bool;
    /// Whether a lane's result may depend on the other lanes of its 2x2 quad (derivatives,
    /// texture lookups with an implicit level of detail). When it is false, the rasterizer may
    /// put any covered fragments side by side in a batch instead of whole quads with their
    /// helper lanes. The default is the safe answer.
    fn needs_quads(&self) -> bool {
        true
    }
    /// Shade one batch. Bit `l` of `live` is set for lanes that are covered; uncovered lanes of a
    /// quad are still computed (helper lanes, for derivatives) but their outputs are ignored.
    /// Returns the lanes that survive `discard` (a subset of `live`).
    fn run(
        &self,
        env: &KernelEnv<'_>,
        inputs: &[f32],
        outputs: &mut [f32],
        live: u32,
    ) -> Result<u32, KernelError>;
}

/// Whether a lowered fragment module reads the other lanes of a 2x2 quad: a derivative
/// (`dFdx`, `dFdy`, `fwidth`) or a texture lookup whose level of detail is implicit (with or
/// without a bias). Every function of the module counts, called or not, so the answer is
/// conservative. Executors report it through [`FragmentKernel::needs_quads`].
pub fn needs_helper_lanes(module: &naga::Module) -> bool {
    use naga::{Expression, SampleLevel};
    let reads_neighbours = |f: &naga::Function| {
        f.expressions.iter().any(|(_, e)| {
            matches!(
                e,
                Expression::Derivative { .. }
                    | Expression::ImageSample {
                        level: SampleLevel::Auto | SampleLevel::Bias(_),
                        ..
                    }
            )
        })
    };
    module.functions.iter().any(|(_, f)| reads_neighbours(f))
        || module
            .entry_points
            .iter()
            .any(|ep| reads_neighbours(&ep.function))
}

/// A linked program's two kernels, shared between threads.
#[derive(Clone)]
pub struct ProgramKernels {
    pub vertex: Arc<dyn VertexKernel>,
    pub fragment: Arc<dyn FragmentKernel>,
}

impl std::fmt::Debug for ProgramKernels {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ProgramKernels")
            .field("vertex", self.vertex.io())
            .field("fragment", self.fragment.io())
            .finish()
    }
}
