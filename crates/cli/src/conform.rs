//! `vitrail conform`: run piglit's GLSL 1.10 tests (shader_runner and glslparsertest files)
//! on vitrail, optionally against a Mesa-CI style expectation list.
//!
//! Exit codes: 0 all tests as expected (without `--expectations`: none failed), 1 unexpected
//! results, 2 usage or I/O errors.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::{Duration, Instant};

use vitrail_conform::expectations::{Expectations, Verdict};
use vitrail_conform::report::{self, Summary};
use vitrail_conform::{Executor, RunOptions, Status, TestResult};

#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub(crate) enum ExecutorArg {
    Interp,
    Jit,
}

/// Arguments of `vitrail conform`.
#[derive(clap::Args)]
pub(crate) struct Args {
    /// The piglit directory (holding `tests/` and `generated_tests/`).
    #[arg(long)]
    piglit: PathBuf,
    /// Run only the tests listed in FILE (paths relative to the piglit directory, one a line).
    #[arg(long, value_name = "FILE")]
    list: Option<PathBuf>,
    /// Run only tests whose path contains PATTERN.
    #[arg(long, value_name = "PATTERN")]
    filter: Option<String>,
    /// Executor of the shaders of execution tests.
    #[arg(long, value_enum, default_value = "jit")]
    executor: ExecutorArg,
    /// Worker threads.
    #[arg(long, default_value_t = 1)]
    jobs: usize,
    /// Expectation list (`path,Fail # reason` lines): fail on unexpected failures and passes.
    #[arg(long, value_name = "FILE")]
    expectations: Option<PathBuf>,
    /// Write results.json, junit.xml and index.html (with images of failing tests) here.
    #[arg(long, value_name = "DIR")]
    report: Option<PathBuf>,
    /// Per-test timeout in seconds (a test still running is a Timeout failure).
    #[arg(long, default_value_t = 60)]
    timeout: u64,
    /// Print a fresh expectation list for this run's failures to FILE (reasons from messages).
    #[arg(long, value_name = "FILE")]
    write_expectations: Option<PathBuf>,
}

fn usage(msg: String) -> ExitCode {
    eprintln!("error: {msg}");
    ExitCode::from(2)
}

pub(crate) fn run(args: Args) -> ExitCode {
    if !args.piglit.is_dir() {
        return usage(format!(
            "--piglit {}: not a directory",
            args.piglit.display()
        ));
    }
    let list = match &args.list {
        Some(p) => match std::fs::read_to_string(p) {
            Ok(t) => Some(t),
            Err(e) => return usage(format!("--list {}: {e}", p.display())),
        },
        None => None,
    };
    let exp = match &args.expectations {
        Some(p) => match std::fs::read_to_string(p)
            .map_err(|e| e.to_string())
            .and_then(|t| Expectations::parse(&t))
        {
            Ok(e) => Some(e),
            Err(e) => return usage(format!("--expectations {}: {e}", p.display())),
        },
        None => None,
    };
    let mut tests =
        match vitrail_conform::select(&args.piglit, list.as_deref(), args.filter.as_deref()) {
            Ok(t) => t,
            Err(e) => return usage(e),
        };
    let mut skipped: Vec<TestResult> = Vec::new();
    if let Some(e) = &exp {
        // Mesa CI: `Skip` lines are not run.
        tests.retain(|t| {
            if e.is_skipped(t) {
                skipped.push(vitrail_conform::skipped_result(
                    t,
                    "listed as Skip in the expectations",
                ));
                false
            } else {
                true
            }
        });
    }
    let opts = RunOptions {
        executor: match args.executor {
            ExecutorArg::Interp => Executor::Interp,
            ExecutorArg::Jit => Executor::Jit,
        },
        timeout: Duration::from_secs(args.timeout.max(1)),
        jobs: args.jobs.max(1),
        keep_images: args.report.is_some(),
    };
    let start = Instant::now();
    // Progress on stderr as results arrive; the per-test lines on stdout come sorted by path
    // after the run, so logs of runs with any --jobs compare with diff.
    let total = tests.len();
    let mut done = 0usize;
    let mut results = vitrail_conform::run_all(&args.piglit, &tests, &opts, |_| {
        done += 1;
        if done.is_multiple_of(250) {
            eprintln!("{done}/{total} tests run");
        }
    });
    results.extend(skipped);
    results.sort_by(|a, b| a.path.cmp(&b.path));
    for r in &results {
        let verdict = exp.as_ref().map(|e| e.judge(r));
        let show = match verdict {
            Some(v) => v != Verdict::Expected,
            None => r.status.is_failure(),
        };
        if show {
            let tag = match verdict {
                Some(Verdict::UnexpectedPass) => "UNEXPECTED PASS".to_string(),
                Some(Verdict::UnexpectedFailure) => {
                    format!("UNEXPECTED {}", r.status.name().to_uppercase())
                }
                _ => r.status.name().to_uppercase(),
            };
            let msg = if r.status == Status::Pass {
                ""
            } else {
                r.message.as_str()
            };
            println!("{tag} {}: {msg}", r.path);
        }
    }
    let elapsed = start.elapsed();
    let s = Summary::of(&results, exp.as_ref());
    let (exec, comp) = counts(&results);
    eprintln!(
        "execution tests: {exec}; compiler tests: {comp}; {:.1} s",
        elapsed.as_secs_f64()
    );
    // The slowest tests, for keeping the CI budget in view.
    let mut slow: Vec<&TestResult> = results.iter().collect();
    slow.sort_by_key(|r| std::cmp::Reverse(r.duration));
    let slow: Vec<String> = slow
        .iter()
        .take(3)
        .map(|r| format!("{} {:.2} s", r.path, r.duration.as_secs_f64()))
        .collect();
    if !slow.is_empty() {
        eprintln!("slowest: {}", slow.join(", "));
    }
    if let Some(dir) = &args.report
        && let Err(e) = report::write(dir, &results, exp.as_ref())
    {
        return usage(e);
    }
    if let Some(p) = &args.write_expectations
        && let Err(e) = std::fs::write(p, vitrail_conform::expectations::generate(&results))
    {
        return usage(format!("{}: {e}", p.display()));
    }
    if exp.is_some() {
        println!(
            "{} unexpected failures, {} unexpected passes",
            s.unexpected_failures, s.unexpected_passes
        );
    }
    // The exact summary line comes last, for scripts.
    println!("{}", s.line());
    let bad = if exp.is_some() {
        s.unexpected_failures + s.unexpected_passes
    } else {
        s.failed
    };
    if bad > 0 {
        return ExitCode::from(1);
    }
    ExitCode::SUCCESS
}

fn counts(results: &[TestResult]) -> (String, String) {
    let mut c = [[0usize; 3]; 2];
    for r in results {
        let k = match r.kind {
            vitrail_conform::TestKind::Execution => 0,
            vitrail_conform::TestKind::Compiler => 1,
        };
        let s = match r.status {
            Status::Pass => 0,
            Status::Skip => 1,
            _ => 2,
        };
        c[k][s] += 1;
    }
    let f = |c: [usize; 3]| format!("{} passed, {} failed, {} skipped", c[0], c[2], c[1]);
    (f(c[0]), f(c[1]))
}
