//! `vitrail check` and `vitrail info`.

use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `vitrail check`.
#[derive(clap::Args)]
pub(crate) struct Args {
    /// Shader files; the stage comes from the extension (.vert/.vs, .frag/.fs).
    #[arg(required = true)]
    files: Vec<PathBuf>,
}

/// Arguments of `vitrail info`.
#[derive(clap::Args)]
pub(crate) struct InfoArgs {
    /// A vertex and a fragment shader.
    #[arg(required = true)]
    files: Vec<PathBuf>,
}

pub(crate) fn run(args: Args) -> ExitCode {
    eprintln!("vitrail check: not implemented yet ({} files)", args.files.len());
    ExitCode::from(2)
}

pub(crate) fn info(args: InfoArgs) -> ExitCode {
    eprintln!("vitrail info: not implemented yet ({} files)", args.files.len());
    ExitCode::from(2)
}
