//! `cargo bench -p vitrail-benches --bench side_by_side [-- NAME...]`: the same run as
//! `vitrail bench --llvmpipe benches/scenes/*.toml` (the code is `vitrail_benches`'s), at the
//! machine's thread count. NAME filters scenes by file-stem substring. Without a usable libEGL
//! it measures vitrail alone and says so.

use std::path::PathBuf;
use std::process::{Command, ExitCode};

use vitrail_benches::{CHILD_ENV, Executor, Options, Plan, run_child, run_in_process};

fn main() -> ExitCode {
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let filters: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let mut scenes: Vec<PathBuf> = match std::fs::read_dir(&dir) {
        Ok(d) => d
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .filter(|p| {
                let n = vitrail_benches::scene_name(p);
                filters.is_empty() || filters.iter().any(|f| n.contains(f.as_str()))
            })
            .collect(),
        Err(e) => {
            eprintln!("{}: {e}", dir.display());
            return ExitCode::from(2);
        }
    };
    scenes.sort();
    if std::env::var_os(CHILD_ENV).is_none() {
        // llvmpipe reads LP_NUM_THREADS at start-up: run again with it set.
        let mut cmd =
            Command::new(std::env::current_exe().unwrap_or_else(|_| "side_by_side".into()));
        cmd.args(std::env::args_os().skip(1));
        return match run_child(cmd, threads) {
            Ok(_) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("{e}");
                ExitCode::FAILURE
            }
        };
    }
    let llvmpipe = match vitrail_benches::llvmpipe::Llvmpipe::open() {
        Ok(_) => true,
        Err(e) => {
            eprintln!("note: llvmpipe not available ({e}); measuring vitrail alone");
            false
        }
    };
    let opts = Options {
        scenes,
        plan: Plan {
            warmup: 2,
            frames: 7,
        },
        threads,
        size: None,
        llvmpipe,
        executor: Executor::Jit,
        only: None,
        peak_rss: false,
    };
    match run_in_process(&opts, &mut |l| println!("{l}")) {
        Ok(out) if out.errors.is_empty() => ExitCode::SUCCESS,
        Ok(out) => {
            for e in &out.errors {
                eprintln!("error: {e}");
            }
            ExitCode::FAILURE
        }
        Err(e) => {
            eprintln!("{e}");
            ExitCode::FAILURE
        }
    }
}
