//! GLSL 1.10 front end: source text → validated naga modules for a linked program.
//!
//! First stage of the data path: preprocessing (pp-rs), legacy lowering to the GLSL 4.50 dialect
//! naga accepts (every token kept on its original line, a span map back to the user's source),
//! naga parse and validation, and linking of a vertex and a fragment stage into a [`Program`]
//! with its [`InterfaceTable`]. Diagnostics always point into the user's own files.

mod checks;
pub mod diag;
mod items;
mod layout;
mod link;
mod lower;
mod naga_run;
mod names;
mod pp;
mod prelude;
mod render;
mod rules110;
mod scan;
pub mod types;

pub use diag::{Diagnostic, Diagnostics, Severity, SourceLocation};
pub use render::{ErrorFormat, render_diagnostics};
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
    /// Bytes of `lowered` taken by the built-in prelude (all on line 1, before user tokens).
    pub prelude_len: usize,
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

/// A stage after preprocessing and scanning (all its units).
struct Front {
    stage: Stage,
    units: Vec<SourceUnit>,
    toks: Vec<pp::Tok>,
    items: Vec<items::Item>,
    scan: scan::StageScan,
    diags: Vec<Diagnostic>,
}

impl Front {
    fn new(stage: Stage, units: &[SourceUnit], opts: &Options) -> Front {
        let mut toks = Vec::new();
        let mut diags = Vec::new();
        for (k, u) in units.iter().enumerate() {
            let p = pp::preprocess(k, u, opts);
            toks.extend(p.toks);
            diags.extend(p.diags);
        }
        let items = items::scan(&toks);
        let scan = scan::scan_stage(&toks, &items);
        diags.extend(checks::check(stage, &toks, &items, &scan, units, opts));
        Front {
            stage,
            units: units.to_vec(),
            toks,
            items,
            scan,
            diags,
        }
    }

    fn locate(&self, tok: usize) -> Option<SourceLocation> {
        let t = self.toks.get(tok)?;
        Some(pp::location(self.units.get(t.unit)?, t.start))
    }

    /// Lower, parse and validate with `map`. Errors include the front diagnostics.
    fn back(
        &self,
        map: &lower::LinkMap,
        compile_only: bool,
    ) -> Result<(StageModule, Vec<Diagnostic>), Vec<Diagnostic>> {
        let mut diags = self.diags.clone();
        let lowered = lower::lower(
            self.stage,
            &self.units,
            &self.toks,
            &self.items,
            &self.scan,
            map,
            compile_only,
        );
        diags.extend(lowered.diags.iter().cloned());
        if diags.iter().any(|d| d.severity == Severity::Error) {
            return Err(diags);
        }
        let m = naga_run::Mapper {
            lowered: &lowered,
            toks: &self.toks,
            units: &self.units,
        };
        match naga_run::parse_validate(self.stage, &m) {
            Ok((module, info)) => {
                let prelude_len = lowered.prelude_len;
                Ok((
                    StageModule {
                        stage: self.stage,
                        module,
                        info,
                        lowered: lowered.text,
                        prelude_len,
                    },
                    diags,
                ))
            }
            Err(e) => {
                diags.extend(e);
                Err(diags)
            }
        }
    }
}

fn sorted(mut d: Vec<Diagnostic>) -> Diagnostics {
    // Errors first (in source order), then warnings; GL's info log lists errors first.
    d.sort_by_key(|x| std::cmp::Reverse(x.severity));
    Diagnostics { items: d }
}

/// glCompileShader: compile one shader object on its own (status + info log). Warnings on Ok.
pub fn compile_unit(
    stage: Stage,
    unit: &SourceUnit,
    opts: &Options,
) -> Result<Vec<Diagnostic>, Diagnostics> {
    let front = Front::new(stage, std::slice::from_ref(unit), opts);
    let map = link::assign(&[&front.scan], opts);
    match front.back(&map, true) {
        Ok((_, warnings)) => Ok(warnings),
        Err(d) => Err(sorted(d)),
    }
}

/// Lower, parse and validate one stage made of several units, as `link_program` does but
/// without the other stage (for `vitrail check` on a single file and for `--dump`).
pub fn compile_stage(
    stage: Stage,
    units: &[SourceUnit],
    opts: &Options,
) -> Result<(StageModule, Vec<Diagnostic>), Diagnostics> {
    let front = Front::new(stage, units, opts);
    let map = link::assign(&[&front.scan], opts);
    front.back(&map, true).map_err(sorted)
}

/// glLinkProgram: lower, parse, validate and link all units of both stages.
pub fn link_program(
    vertex: &[SourceUnit],
    fragment: &[SourceUnit],
    opts: &Options,
) -> Result<Program, Diagnostics> {
    link_program_threads(vertex, fragment, opts, false)
}

/// [`link_program`], parsing and validating the fragment stage on a second thread beside the
/// vertex stage when `parallel` (what a caller with a core to spare asks for: a new program's
/// compile time). The result is the same.
pub fn link_program_threads(
    vertex: &[SourceUnit],
    fragment: &[SourceUnit],
    opts: &Options,
    parallel: bool,
) -> Result<Program, Diagnostics> {
    let vs = Front::new(Stage::Vertex, vertex, opts);
    let fs = Front::new(Stage::Fragment, fragment, opts);
    let map = link::assign(&[&vs.scan, &fs.scan], opts);
    let mut diags = Vec::new();
    let vat = |t: usize| vs.locate(t);
    let fat = |t: usize| fs.locate(t);
    let mut link_errors = link::check(
        &link::StageRef {
            scan: &vs.scan,
            at: &vat,
        },
        &link::StageRef {
            scan: &fs.scan,
            at: &fat,
        },
    );
    link_errors.extend(link::attribute_overflow(&map, &vs.scan, &vat));
    // GLSL 1.10 §7.1: "All executions of a well-formed vertex shader must write a value into"
    // gl_Position; Mesa (strict mode's model) refuses to link one that never does.
    if opts.strict && !vs.scan.idents.contains_key("gl_Position") {
        link_errors.push(Diagnostic {
            severity: Severity::Error,
            message: "the vertex shader never writes `gl_Position` (GLSL 1.10 §7.1)".into(),
            location: None,
            notes: vec![],
        });
    }
    link_errors.extend(link::repeated_initialisers(
        &vs.toks, &vs.items, &vs.scan, &vat,
    ));
    link_errors.extend(link::repeated_initialisers(
        &fs.toks, &fs.items, &fs.scan, &fat,
    ));
    let (v, f) = if parallel {
        std::thread::scope(|s| {
            let f = s.spawn(|| fs.back(&map, false));
            let v = vs.back(&map, false);
            // A panic there is a bug: it propagates as it would unthreaded.
            (v, f.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
        })
    } else {
        (vs.back(&map, false), fs.back(&map, false))
    };
    let (v, f) = match (v, f) {
        (Ok((v, wv)), Ok((f, wf))) => {
            diags.extend(wv);
            diags.extend(wf);
            (v, f)
        }
        (v, f) => {
            for r in [v.map(|x| x.1), f.map(|x| x.1)] {
                match r {
                    Ok(w) | Err(w) => diags.extend(w),
                }
            }
            diags.extend(link_errors);
            return Err(sorted(diags));
        }
    };
    if !link_errors.is_empty() {
        diags.extend(link_errors);
        return Err(sorted(diags));
    }
    match link::interface((&vs.scan, &v), (&fs.scan, &f), &map, &fat) {
        Ok(interface) => Ok(Program {
            vertex: v,
            fragment: f,
            interface,
            warnings: diags,
        }),
        Err(e) => {
            diags.extend(e);
            Err(sorted(diags))
        }
    }
}
