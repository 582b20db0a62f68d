//! `vitrail compare A.png B.png`: the reference-image comparison of the conformance tests
//! (DESIGN.md: per-pixel max |Δ| over RGB, 1-pixel neighbour forgiveness in B, at most 0.1 %
//! unforgiven) for users' own images. B is the reference.

use std::path::PathBuf;
use std::process::ExitCode;

use vitrail_compare::{Tolerance, compare, diff_image, load_png, save_png};

#[derive(clap::Args)]
pub(crate) struct Args {
    /// The image under test.
    actual: PathBuf,
    /// The reference image (forgiveness looks at its pixels).
    reference: PathBuf,
    /// Largest per-channel difference that still matches, in 1/255.
    #[arg(long, default_value_t = 3)]
    tolerance: u8,
    /// Largest share of unforgiven pixels, in percent.
    #[arg(long, default_value_t = 0.1)]
    max_unforgiven_percent: f64,
    /// Write an amplified difference image (|Δ| × 16, unforgiven pixels magenta).
    #[arg(long)]
    diff: Option<PathBuf>,
}

pub(crate) fn run(args: Args) -> ExitCode {
    let (a, r) = match (load_png(&args.actual), load_png(&args.reference)) {
        (Ok(a), Ok(r)) => (a, r),
        (Err(e), _) | (_, Err(e)) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let tol = Tolerance {
        max_delta: args.tolerance,
        max_unforgiven: args.max_unforgiven_percent / 100.0,
    };
    let outcome = match compare(&a, &r, &tol) {
        Ok(o) => o,
        Err(e) => {
            println!("MISMATCH: {e}");
            return ExitCode::from(1);
        }
    };
    println!("{outcome}");
    if let Some(path) = &args.diff
        && let Some(d) = diff_image(&a, &r, &tol)
        && let Err(e) = save_png(path, &d)
    {
        eprintln!("error: {e}");
        return ExitCode::from(2);
    }
    if outcome.passed {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}
