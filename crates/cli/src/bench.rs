//! `vitrail bench`: scene files rendered by vitrail and, with `--llvmpipe`, by Mesa llvmpipe in
//! the same run, frames alternating (the harness is `vitrail_benches`). llvmpipe reads
//! `LP_NUM_THREADS` when it starts, and `std::env::set_var` is unsafe, so the command runs
//! itself again as a child with the environment set (once per thread count with `--threads 1,2`).

use std::path::PathBuf;
use std::process::{Command, ExitCode};

use vitrail_benches::{CHILD_ENV, ChildRun, Executor, Line, Options, Plan, Side, results};

/// Arguments of `vitrail bench`.
#[derive(clap::Args)]
pub(crate) struct Args {
    /// Scene files (.toml).
    #[arg(required = true)]
    scenes: Vec<PathBuf>,
    /// Measured frames per scene and renderer (after the warm-up).
    #[arg(long, default_value_t = 9)]
    frames: u32,
    /// Warm-up frames per scene and renderer (not measured).
    #[arg(long, default_value_t = 2)]
    warmup: u32,
    /// Threads on both sides (`set_threads(N)`, `LP_NUM_THREADS=N`); a list like `1,2` runs the
    /// scenes once per count. Default: all cores.
    #[arg(long, value_delimiter = ',')]
    threads: Vec<usize>,
    /// Image size, overriding every scene's `[render] size`.
    #[arg(long, value_name = "WxH", value_parser = parse_size)]
    size: Option<[u32; 2]>,
    /// Also render on Mesa llvmpipe (EGL surfaceless) and print the ratio.
    #[arg(long)]
    llvmpipe: bool,
    /// Shader executor for vitrail.
    #[arg(long, value_enum, default_value = "jit")]
    executor: ExecutorArg,
    /// Write the table as Markdown to this file (e.g. benches/RESULTS.md).
    #[arg(long, value_name = "FILE")]
    write_results: Option<PathBuf>,
    /// Also measure peak resident memory: every scene runs once more per renderer in a process
    /// of its own, which prints its high-water mark (`NAME peak-rss SIDE MIB MiB`).
    #[arg(long)]
    memory: bool,
    /// (internal, for `--memory`) render on this side only.
    #[arg(long, value_enum, hide = true)]
    only: Option<SideArg>,
    /// (internal, for `--memory`) print this process's peak RSS after the one scene.
    #[arg(long, hide = true)]
    peak_rss: bool,
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum SideArg {
    Vitrail,
    Llvmpipe,
}

impl SideArg {
    fn side(self) -> Side {
        match self {
            SideArg::Vitrail => Side::Vitrail,
            SideArg::Llvmpipe => Side::Llvmpipe,
        }
    }
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum ExecutorArg {
    Interp,
    Jit,
}

fn parse_size(s: &str) -> Result<[u32; 2], String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("`{s}`: expected WxH, e.g. 1024x768"))?;
    let p = |v: &str| {
        v.trim()
            .parse::<u32>()
            .ok()
            .filter(|&n| (1..=16384).contains(&n))
    };
    match (p(w), p(h)) {
        (Some(w), Some(h)) => Ok([w, h]),
        _ => Err(format!(
            "`{s}`: width and height must be integers in 1..=16384"
        )),
    }
}

/// The child's command line: the same arguments for one thread count, no results file.
fn child_command(args: &Args, threads: usize) -> Result<Command, String> {
    child_for(args, &args.scenes, args.frames, args.warmup, threads)
}

/// A `--memory` child: one scene on one side, a couple of frames, then its peak RSS.
fn memory_command(
    args: &Args,
    scene: &std::path::Path,
    side: SideArg,
    threads: usize,
) -> Result<Command, String> {
    let mut cmd = child_for(
        args,
        std::slice::from_ref(&scene.to_path_buf()),
        args.frames.min(3),
        0,
        threads,
    )?;
    cmd.arg("--only")
        .arg(match side {
            SideArg::Vitrail => "vitrail",
            SideArg::Llvmpipe => "llvmpipe",
        })
        .arg("--peak-rss");
    Ok(cmd)
}

fn child_for(
    args: &Args,
    scenes: &[PathBuf],
    frames: u32,
    warmup: u32,
    threads: usize,
) -> Result<Command, String> {
    let exe =
        std::env::current_exe().map_err(|e| format!("error: cannot find this program: {e}"))?;
    let mut cmd = Command::new(exe);
    cmd.arg("bench")
        .args(scenes)
        .arg("--frames")
        .arg(frames.to_string())
        .arg("--warmup")
        .arg(warmup.to_string())
        .arg("--threads")
        .arg(threads.to_string())
        .arg("--executor")
        .arg(match args.executor {
            ExecutorArg::Interp => "interp",
            ExecutorArg::Jit => "jit",
        });
    if let Some([w, h]) = args.size {
        cmd.arg("--size").arg(format!("{w}x{h}"));
    }
    if args.llvmpipe {
        cmd.arg("--llvmpipe");
    }
    Ok(cmd)
}

pub(crate) fn run(args: Args) -> ExitCode {
    match run_inner(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("{}", e.trim_end());
            ExitCode::from(2)
        }
    }
}

fn run_inner(args: &Args) -> Result<(), String> {
    let threads = if args.threads.is_empty() {
        vec![std::thread::available_parallelism().map_or(1, |n| n.get())]
    } else {
        args.threads.clone()
    };
    if let Some(&t) = threads.iter().find(|&&t| t == 0 || t > 64) {
        return Err(format!("error: --threads {t}: expected 1..=64"));
    }
    if args.frames == 0 {
        return Err("error: --frames 0: at least one measured frame is needed".into());
    }
    let executor = match args.executor {
        ExecutorArg::Interp => Executor::Interp,
        ExecutorArg::Jit => Executor::Jit,
    };
    let is_child = std::env::var_os(CHILD_ENV).is_some();
    if (args.only.is_some() || args.peak_rss) && !is_child {
        return Err("error: --only and --peak-rss are internal to `--memory` runs".into());
    }
    let needs_child = args.write_results.is_some()
        || args.memory
        || threads.len() > 1
        || (args.llvmpipe && !vitrail_benches::env_ready(threads[0]));
    if is_child || !needs_child {
        let opts = Options {
            scenes: args.scenes.clone(),
            plan: Plan {
                warmup: args.warmup,
                frames: args.frames,
            },
            threads: threads[0],
            size: args.size,
            llvmpipe: args.llvmpipe,
            executor,
            only: args.only.map(SideArg::side),
            peak_rss: args.peak_rss,
        };
        return run_in_process_printing(&opts);
    }
    let command_line = format!(
        "vitrail {}",
        std::env::args().skip(1).collect::<Vec<_>>().join(" ")
    );
    let mut machine = results::this_machine(&command_line);
    let mut runs = Vec::new();
    for &t in &threads {
        let mut run = vitrail_benches::run_child(child_command(args, t)?, t)?;
        if args.memory {
            measure_memory(args, t, &mut run)?;
        }
        runs.push(run);
    }
    machine.load_after = results::load_average();
    if let Some(path) = &args.write_results {
        let md = results::markdown(&machine, &runs, "");
        std::fs::write(path, md).map_err(|e| format!("error: {}: {e}", path.display()))?;
        eprintln!("wrote {}", path.display());
    }
    if runs.iter().any(|r| r.failed) {
        return Err("error: some scenes failed (see above); the others were measured".into());
    }
    Ok(())
}

/// `--memory`: each scene on each side in a process of its own; keeps the `peak-rss` lines.
fn measure_memory(args: &Args, threads: usize, run: &mut ChildRun) -> Result<(), String> {
    let mut sides = vec![SideArg::Vitrail];
    if args.llvmpipe {
        sides.push(SideArg::Llvmpipe);
    }
    for scene in &args.scenes {
        for &side in &sides {
            let child =
                vitrail_benches::run_child(memory_command(args, scene, side, threads)?, threads)?;
            run.failed |= child.failed;
            run.lines.extend(
                child
                    .lines
                    .into_iter()
                    .filter(|l| matches!(l, Line::PeakRss { .. })),
            );
        }
    }
    Ok(())
}

fn run_in_process_printing(opts: &Options) -> Result<(), String> {
    let out = vitrail_benches::run_in_process(opts, &mut |l| println!("{l}"))
        .map_err(|e| format!("error: {e}"))?;
    for e in &out.errors {
        // Scene errors already read `file:line:col: error: …` or `error: …`.
        let e = e.trim_end();
        if e.contains("error:") {
            eprintln!("{e}");
        } else {
            eprintln!("error: {e}");
        }
    }
    match out.errors.len() {
        0 => Ok(()),
        n => Err(format!(
            "error: {n} scene(s) failed; the others were measured"
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `bench a.toml b.toml --llvmpipe --memory --threads 2` as parsed, other options default.
    fn two_scenes() -> Args {
        Args {
            scenes: vec!["a.toml".into(), "b.toml".into()],
            frames: 9,
            warmup: 2,
            threads: vec![2],
            size: None,
            llvmpipe: true,
            executor: ExecutorArg::Jit,
            write_results: None,
            memory: true,
            only: None,
            peak_rss: false,
        }
    }

    #[test]
    fn sizes_parse_and_bad_ones_say_why() {
        assert_eq!(parse_size("1024x768"), Ok([1024, 768]));
        assert_eq!(parse_size("64X32"), Ok([64, 32]));
        assert!(parse_size("1024").unwrap_err().contains("expected WxH"));
        assert!(parse_size("0x10").unwrap_err().contains("1..=16384"));
    }

    #[test]
    fn child_gets_one_thread_count_and_no_results_file() {
        let args = Args {
            frames: 5,
            warmup: 1,
            threads: vec![1, 2],
            size: Some([64, 32]),
            executor: ExecutorArg::Interp,
            write_results: Some("R.md".into()),
            ..two_scenes()
        };
        let cmd = child_command(&args, 2).unwrap();
        let argv: Vec<String> = cmd
            .get_args()
            .map(|a| a.to_string_lossy().into_owned())
            .collect();
        assert_eq!(
            argv,
            [
                "bench",
                "a.toml",
                "b.toml",
                "--frames",
                "5",
                "--warmup",
                "1",
                "--threads",
                "2",
                "--executor",
                "interp",
                "--size",
                "64x32",
                "--llvmpipe"
            ]
        );
    }

    #[test]
    fn memory_child_runs_one_scene_on_one_side() {
        let args = two_scenes();
        let cmd =
            memory_command(&args, std::path::Path::new("b.toml"), SideArg::Llvmpipe, 2).unwrap();
        let argv: Vec<String> = cmd
            .get_args()
            .map(|a| a.to_string_lossy().into_owned())
            .collect();
        assert_eq!(
            argv,
            [
                "bench",
                "b.toml",
                "--frames",
                "3",
                "--warmup",
                "0",
                "--threads",
                "2",
                "--executor",
                "jit",
                "--llvmpipe",
                "--only",
                "llvmpipe",
                "--peak-rss"
            ]
        );
    }
}
