//! `vitrail`: render, check and inspect GLSL 1.10 shaders on the CPU.
//!
//! Exit codes: 0 ok, 1 shader errors (or failed tests), 2 usage, scene or I/O errors.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod bench;
mod check;
mod compare;
mod conform;
mod frames;
mod render;

#[derive(Parser)]
#[command(
    name = "vitrail",
    version,
    about = "A software GPU for OpenGL 2.x shaders"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Compile (and link, given both stages) shaders and report diagnostics.
    Check(check::Args),
    /// Render shaders with a scene to a PNG.
    Render(render::Args),
    /// Print a program's interface: attributes, varyings, uniforms, samplers.
    Info(check::InfoArgs),
    /// Run piglit's GLSL 1.10 tests (shader_runner and compiler tests).
    Conform(conform::Args),
    /// Time scenes on vitrail and, with --llvmpipe, side by side on Mesa llvmpipe.
    Bench(bench::Args),
    /// Compare two PNGs with the reference tolerances (exit 0 match, 1 mismatch, 2 I/O).
    Compare(compare::Args),
}

/// `vitrail check --dump ir … | head`: when the reader closes the pipe, stop quietly with the
/// status a process killed by SIGPIPE has (128 + 13), instead of the panic `println!` raises.
fn quiet_on_closed_stdout() {
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let payload = info.payload();
        let msg = payload
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| payload.downcast_ref::<&str>().copied())
            .unwrap_or("");
        if msg.starts_with("failed printing to stdout") && msg.contains("Broken pipe") {
            std::process::exit(141);
        }
        previous(info);
    }));
}

fn main() -> ExitCode {
    quiet_on_closed_stdout();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    match cli.command {
        Command::Check(args) => check::run(args),
        Command::Render(args) => render::run(args),
        Command::Info(args) => check::info(args),
        Command::Conform(args) => conform::run(args),
        Command::Bench(args) => bench::run(args),
        Command::Compare(args) => compare::run(args),
    }
}
