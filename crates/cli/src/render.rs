//! `vitrail render`.

use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `vitrail render`.
#[derive(clap::Args)]
pub(crate) struct Args {
    /// A scene file (.toml) and/or shader files (.vert, .frag).
    files: Vec<PathBuf>,
}

pub(crate) fn run(args: Args) -> ExitCode {
    eprintln!("vitrail render: not implemented yet ({} files)", args.files.len());
    ExitCode::from(2)
}
