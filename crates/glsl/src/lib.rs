//! GLSL 1.10 front end: source text → validated naga modules for a linked program.
//!
//! First stage of the data path: preprocessing (pp-rs), legacy lowering to the GLSL 4.50 dialect
//! naga accepts (every token kept on its original line, a span map back to the user's source),
//! naga parse and validation, and linking of a vertex and a fragment stage into a [`Program`]
//! with its [`InterfaceTable`]. Diagnostics always point into the user's own files.

pub mod diag;
pub mod types;

pub use diag::{Diagnostic, Diagnostics, Severity, SourceLocation};
pub use types::GlslType;
pub use vitrail_kernel::{BindingMap, BindingTarget, SamplerKind};

/// A pipeline stage.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Stage {
    Vertex,
    Fragment,
}

/// One compilation unit (one `glShaderSource` string set, or one file).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SourceUnit {
    /// Shown in diagnostics (a file path, or e.g. `"shader 3"` for API-provided sources).
    pub name: String,
    pub text: String,
}

/// Compiler options.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Options {
    /// Strict GLSL 1.10: reject what the spec rejects (implicit int→float, `0.5f`, …) instead of
    /// accepting it with a portability warning.
    pub strict: bool,
    /// `glBindAttribLocation` requests, applied at link.
    pub attrib_bindings: Vec<(String, u32)>,
}

/// One stage after lowering, parsing and validation.
#[derive(Debug)]
pub struct StageModule {
    pub stage: Stage,
    pub module: naga::Module,
    pub info: naga::valid::ModuleInfo,
    /// The lowered GLSL 4.50 text given to naga (for `--dump lowered`).
    pub lowered: String,
}

/// A user attribute (`attribute T name;`) or a built-in one the vertex stage reads.
#[derive(Clone, Debug, PartialEq)]
pub struct Attribute {
    pub name: String,
    pub ty: GlslType,
    /// The first location it occupies (a matrix takes one location per column).
    pub location: u32,
    pub builtin: bool,
}

/// A varying, matched by name between the stages.
#[derive(Clone, Debug, PartialEq)]
pub struct Varying {
    pub name: String,
    pub ty: GlslType,
    pub array_len: Option<u32>,
    /// The first location it occupies (arrays and matrices take consecutive locations).
    pub location: u32,
    pub builtin: bool,
    pub written_by_vertex: bool,
    pub read_by_fragment: bool,
}

/// One GL-visible uniform: a leaf of basic type, or an array of one, with the name
/// `glGetUniformLocation` takes (`"u"`, `"s.member"`, `"a[0]"` for arrays, `"s.arr[2].x"`).
#[derive(Clone, Debug, PartialEq)]
pub struct Uniform {
    /// The name without a trailing `[0]` (GL accepts both `a` and `a[0]`).
    pub name: String,
    pub ty: GlslType,
    /// `Some(n)` for an array of `n` elements.
    pub array_len: Option<u32>,
    /// Byte offset of element 0 in the uniform arena.
    pub offset: u32,
    /// Bytes between array elements.
    pub stride: u32,
    /// Whether either stage reads it (glGetActiveUniform lists active uniforms only).
    pub active: bool,
    /// A GLSL 1.20 initialiser, as the raw 32-bit words to store at `offset` at link.
    pub default_value: Option<Vec<u32>>,
}

/// The interface of a linked program, as the GL state machine and the rasterizer need it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct InterfaceTable {
    pub attributes: Vec<Attribute>,
    pub varyings: Vec<Varying>,
    /// Every uniform leaf, samplers included (their arena word holds the texture unit).
    pub uniforms: Vec<Uniform>,
    /// Resource bindings of both stages' modules (same name → same binding in both).
    pub bindings: BindingMap,
    /// Size in bytes of the uniform arena.
    pub arena_size: u32,
    /// Legacy built-ins (`gl_*` names) each stage reads or writes, sorted.
    pub vertex_builtins: Vec<String>,
    pub fragment_builtins: Vec<String>,
}

/// A linked program.
#[derive(Debug)]
pub struct Program {
    pub vertex: StageModule,
    pub fragment: StageModule,
    pub interface: InterfaceTable,
    /// Warnings of both stages and of linking (portability, unused, …).
    pub warnings: Vec<Diagnostic>,
}
