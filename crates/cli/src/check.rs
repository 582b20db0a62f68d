//! `vitrail check` and `vitrail info`: compile (and, given both stages, link) shader files and
//! print diagnostics or the program's interface table.
//!
//! Exit codes: 0 ok (warnings allowed), 1 shader errors, 2 usage or I/O errors.

use std::path::PathBuf;
use std::process::ExitCode;

use vitrail_glsl::{
    Diagnostic, ErrorFormat, InterfaceTable, Options, SourceUnit, Stage, StageModule,
    compile_stage, link_program, render_diagnostics,
};

#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub(crate) enum Format {
    Human,
    Gnu,
    Json,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum Dump {
    /// The GLSL 4.50 text given to naga.
    Lowered,
    /// naga's IR (debug form).
    Ir,
    /// The Cranelift IR the JIT generates (needs both stages: bindings come from linking).
    Clif,
    /// The machine code the JIT emits, as Cranelift lists it after register allocation (needs
    /// both stages).
    Asm,
}

/// Arguments of `vitrail check`.
#[derive(clap::Args)]
pub(crate) struct Args {
    /// Shader files; the stage comes from the extension (.vert/.vs, .frag/.fs).
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// Strict GLSL 1.10: reject the 1.20 conveniences lenient mode accepts with a warning.
    #[arg(long)]
    strict: bool,
    /// How to print diagnostics.
    #[arg(long, value_enum, default_value = "human")]
    error_format: Format,
    /// Print the lowered GLSL or the naga IR of each stage.
    #[arg(long, value_enum)]
    dump: Option<Dump>,
}

/// Arguments of `vitrail info`.
#[derive(clap::Args)]
pub(crate) struct InfoArgs {
    /// A vertex and a fragment shader.
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// Strict GLSL 1.10.
    #[arg(long)]
    strict: bool,
}

struct Inputs {
    vertex: Vec<SourceUnit>,
    fragment: Vec<SourceUnit>,
}

fn stage_of(p: &std::path::Path) -> Option<Stage> {
    match p.extension()?.to_str()? {
        "vert" | "vs" => Some(Stage::Vertex),
        "frag" | "fs" => Some(Stage::Fragment),
        _ => None,
    }
}

fn read_inputs(files: &[PathBuf]) -> Result<Inputs, String> {
    let mut i = Inputs {
        vertex: vec![],
        fragment: vec![],
    };
    for f in files {
        let stage = stage_of(f).ok_or_else(|| {
            format!(
                "{}: unknown shader stage (use .vert/.vs or .frag/.fs)",
                f.display()
            )
        })?;
        let text = std::fs::read_to_string(f).map_err(|e| format!("{}: {e}", f.display()))?;
        let unit = SourceUnit {
            name: f.display().to_string(),
            text,
        };
        match stage {
            Stage::Vertex => i.vertex.push(unit),
            Stage::Fragment => i.fragment.push(unit),
        }
    }
    Ok(i)
}

fn format(f: Format) -> ErrorFormat {
    match f {
        Format::Human => ErrorFormat::Human,
        Format::Gnu => ErrorFormat::Gnu,
        Format::Json => ErrorFormat::Json,
    }
}

fn dump(m: &StageModule, d: Dump, bindings: Option<&vitrail_glsl::BindingMap>) {
    let name = match m.stage {
        Stage::Vertex => "vertex",
        Stage::Fragment => "fragment",
    };
    println!("// ---- {name} stage ({d:?}) ----");
    match d {
        Dump::Lowered => println!("{}", m.lowered),
        Dump::Ir => println!("{:#?}", m.module),
        Dump::Clif | Dump::Asm => match bindings {
            Some(b) => {
                let opts = vitrail_jit::JitOptions::default();
                let text = if matches!(d, Dump::Clif) {
                    vitrail_jit::dump_clif(&m.module, &m.info, b, &opts)
                } else {
                    vitrail_jit::dump_asm(&m.module, &m.info, b, &opts)
                };
                match text {
                    Ok(t) => println!("{t}"),
                    Err(e) => println!("// the JIT cannot compile this stage: {e}"),
                }
            }
            None => println!(
                "// --dump {} needs a vertex and a fragment shader: resource bindings come from linking",
                if matches!(d, Dump::Clif) {
                    "clif"
                } else {
                    "asm"
                }
            ),
        },
    }
}

pub(crate) fn run(args: Args) -> ExitCode {
    let inputs = match read_inputs(&args.files) {
        Ok(i) => i,
        Err(e) => {
            eprintln!("vitrail check: {e}");
            return ExitCode::from(2);
        }
    };
    let opts = Options {
        strict: args.strict,
        ..Options::default()
    };
    let all: Vec<SourceUnit> = inputs
        .vertex
        .iter()
        .chain(&inputs.fragment)
        .cloned()
        .collect();
    let mut diags: Vec<Diagnostic> = Vec::new();
    let mut failed = false;
    if !inputs.vertex.is_empty() && !inputs.fragment.is_empty() {
        match link_program(&inputs.vertex, &inputs.fragment, &opts) {
            Ok(p) => {
                diags.extend(p.warnings);
                if let Some(d) = args.dump {
                    dump(&p.vertex, d, Some(&p.interface.bindings));
                    dump(&p.fragment, d, Some(&p.interface.bindings));
                }
            }
            Err(e) => {
                diags.extend(e.items);
                failed = true;
            }
        }
    } else {
        let (stage, units) = if inputs.vertex.is_empty() {
            (Stage::Fragment, &inputs.fragment)
        } else {
            (Stage::Vertex, &inputs.vertex)
        };
        match compile_stage(stage, units, &opts) {
            Ok((m, w)) => {
                diags.extend(w);
                if let Some(d) = args.dump {
                    dump(&m, d, None);
                }
            }
            Err(e) => {
                diags.extend(e.items);
                failed = true;
            }
        }
    }
    let text = render_diagnostics(&diags, &all, format(args.error_format));
    match args.error_format {
        // JSON always goes to stdout so tools can parse it, even when empty.
        Format::Json => print!("{text}"),
        _ => eprint!("{text}"),
    }
    if failed {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}

fn print_interface(t: &InterfaceTable) {
    println!("attributes:");
    for a in &t.attributes {
        let b = if a.builtin { " (built-in)" } else { "" };
        println!(
            "  location {:>2}  {:<6} {}{b}",
            a.location,
            a.ty.glsl_name(),
            a.name
        );
    }
    println!("varyings:");
    for v in &t.varyings {
        let arr = v.array_len.map(|n| format!("[{n}]")).unwrap_or_default();
        let dir = match (v.written_by_vertex, v.read_by_fragment) {
            (true, true) => "vs→fs",
            (true, false) => "vs only",
            (false, true) => "fs only",
            (false, false) => "unused",
        };
        let b = if v.builtin { ", built-in" } else { "" };
        println!(
            "  location {:>2}  {:<6} {}{arr}  ({dir}{b})",
            v.location,
            v.ty.glsl_name(),
            v.name
        );
    }
    println!("uniforms (arena {} bytes):", t.arena_size);
    for u in &t.uniforms {
        let arr = u
            .array_len
            .map(|n| format!("[{n}] stride {}", u.stride))
            .unwrap_or_default();
        let act = if u.active { "" } else { "  (inactive)" };
        println!(
            "  offset {:>4}  {:<10} {}{arr}{act}",
            u.offset,
            u.ty.glsl_name(),
            u.name
        );
    }
    println!("bindings:");
    for (b, target) in &t.bindings.entries {
        println!("  {b:>2}: {target:?}");
    }
    println!("vertex built-ins:   {}", t.vertex_builtins.join(" "));
    println!("fragment built-ins: {}", t.fragment_builtins.join(" "));
}

pub(crate) fn info(args: InfoArgs) -> ExitCode {
    let inputs = match read_inputs(&args.files) {
        Ok(i) => i,
        Err(e) => {
            eprintln!("vitrail info: {e}");
            return ExitCode::from(2);
        }
    };
    if inputs.vertex.is_empty() || inputs.fragment.is_empty() {
        eprintln!("vitrail info: needs a vertex and a fragment shader");
        return ExitCode::from(2);
    }
    let all: Vec<SourceUnit> = inputs
        .vertex
        .iter()
        .chain(&inputs.fragment)
        .cloned()
        .collect();
    let opts = Options {
        strict: args.strict,
        ..Options::default()
    };
    match link_program(&inputs.vertex, &inputs.fragment, &opts) {
        Ok(p) => {
            eprint!(
                "{}",
                render_diagnostics(&p.warnings, &all, ErrorFormat::Human)
            );
            print_interface(&p.interface);
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprint!("{}", render_diagnostics(&e.items, &all, ErrorFormat::Human));
            ExitCode::from(1)
        }
    }
}
