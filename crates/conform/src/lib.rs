//! vitrail-conform: piglit's GLSL 1.10 tests run on vitrail.
//!
//! It sits at the very end of the data path, as a client of `vitrail-gl`: a `.shader_test`
//! file is parsed into a typed model ([`model`], [`parse_shader_test`]), then executed on a
//! fresh `vitrail_gl::Context` per test the way piglit's `shader_runner` does (FORMAT.md in
//! the piglit directory); `.vert`/`.frag` compiler tests go straight to `vitrail-glsl` in
//! strict mode. Each test runs in its own thread with a timeout and `catch_unwind`, so a hang
//! or a panic is that test's failure, never the run's. Results are compared with Mesa-CI style
//! expectation lists ([`expectations`]) and written as JSON, JUnit and HTML ([`report`]).

mod compiler;
#[cfg(feature = "gl")]
mod exec;
pub mod expectations;
pub mod model;
mod parse;
#[cfg(feature = "gl")]
mod probe;
pub mod report;
#[cfg(feature = "gl")]
mod textures;

pub use compiler::{CompilerConfig, parse_config};
pub use parse::{ParseError, parse_shader_test};

use std::path::Path;
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// A test's result, with piglit's and Mesa CI's names.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Status {
    Pass,
    Warn,
    Fail,
    Skip,
    /// The test panicked.
    Crash,
    /// The test did not finish within the timeout.
    Timeout,
}

impl Status {
    pub fn name(self) -> &'static str {
        match self {
            Status::Pass => "Pass",
            Status::Warn => "Warn",
            Status::Fail => "Fail",
            Status::Skip => "Skip",
            Status::Crash => "Crash",
            Status::Timeout => "Timeout",
        }
    }

    pub fn from_name(s: &str) -> Option<Status> {
        Some(match s {
            "Pass" => Status::Pass,
            "Warn" => Status::Warn,
            "Fail" => Status::Fail,
            "Skip" => Status::Skip,
            "Crash" => Status::Crash,
            "Timeout" => Status::Timeout,
            _ => return None,
        })
    }

    /// Counted as "failed" in the summary line (a `probe warn` mismatch is not a pass).
    pub fn is_failure(self) -> bool {
        matches!(
            self,
            Status::Warn | Status::Fail | Status::Crash | Status::Timeout
        )
    }
}

/// The kind of a test file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TestKind {
    /// `.shader_test` (shader_runner).
    Execution,
    /// `.vert` / `.frag` (glslparsertest).
    Compiler,
}

impl TestKind {
    pub fn of(path: &str) -> Option<TestKind> {
        if path.ends_with(".shader_test") {
            Some(TestKind::Execution)
        } else if path.ends_with(".vert") || path.ends_with(".frag") {
            Some(TestKind::Compiler)
        } else {
            None
        }
    }
}

/// Which executor runs the shaders of execution tests.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Executor {
    /// The reference interpreter.
    Interp,
    /// The Cranelift JIT (with the GL layer's fallback to the interpreter), vitrail's default.
    #[default]
    Jit,
}

/// Options of a run.
#[derive(Clone, Debug)]
pub struct RunOptions {
    pub executor: Executor,
    /// Per test; a test still running after it is reported as [`Status::Timeout`].
    pub timeout: Duration,
    /// Worker threads (each test additionally gets its own thread for the timeout).
    pub jobs: usize,
    /// Keep the final framebuffer of failing execution tests (for the HTML report).
    pub keep_images: bool,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            executor: Executor::default(),
            timeout: Duration::from_secs(30),
            jobs: 1,
            keep_images: false,
        }
    }
}

/// The result of one test.
#[derive(Clone, Debug)]
pub struct TestResult {
    /// Path relative to the piglit directory, `/`-separated.
    pub path: String,
    pub kind: TestKind,
    pub status: Status,
    /// Why it failed or was skipped; on a pass empty, except for a compiler test expected to
    /// fail, where it is the error that rejected the shader (for auditing).
    pub message: String,
    pub duration: Duration,
    /// Final framebuffer (width, height, RGBA8 top-down) of a failing execution test.
    pub image: Option<(u32, u32, Vec<u8>)>,
}

/// Every test file under `root` (`.shader_test`, `.vert`, `.frag`), relative and sorted.
pub fn discover(root: &Path) -> std::io::Result<Vec<String>> {
    fn walk(dir: &Path, root: &Path, out: &mut Vec<String>) -> std::io::Result<()> {
        for e in std::fs::read_dir(dir)? {
            let p = e?.path();
            if p.is_dir() {
                walk(&p, root, out)?;
            } else if let Ok(rel) = p.strip_prefix(root) {
                let rel = rel.to_string_lossy().replace('\\', "/");
                if TestKind::of(&rel).is_some() {
                    out.push(rel);
                }
            }
        }
        Ok(())
    }
    let mut out = Vec::new();
    walk(root, root, &mut out)?;
    out.sort();
    Ok(out)
}

/// Runs one test in the current thread (no timeout, panics propagate).
pub fn run_test_inline(root: &Path, rel: &str, opts: &RunOptions) -> TestResult {
    let start = Instant::now();
    let kind = TestKind::of(rel).unwrap_or(TestKind::Execution);
    let (status, message, image) = match std::fs::read_to_string(root.join(rel)) {
        Err(e) => (Status::Fail, format!("cannot read {rel}: {e}"), None),
        Ok(text) => match kind {
            TestKind::Compiler => run_compiler(rel, &text),
            TestKind::Execution => run_execution(rel, &text, opts),
        },
    };
    let image = if opts.keep_images { image } else { None };
    TestResult {
        path: rel.to_string(),
        kind,
        status,
        message,
        duration: start.elapsed(),
        image,
    }
}

type Outcome = (Status, String, Option<(u32, u32, Vec<u8>)>);

fn run_compiler(rel: &str, text: &str) -> Outcome {
    let stage = if rel.ends_with(".vert") {
        vitrail_glsl::Stage::Vertex
    } else {
        vitrail_glsl::Stage::Fragment
    };
    match compiler::run_compiler_test(rel, stage, text) {
        compiler::CompilerOutcome::Decided {
            pass: true,
            message,
        } => (Status::Pass, message, None),
        compiler::CompilerOutcome::Decided {
            pass: false,
            message,
        } => (Status::Fail, message, None),
        compiler::CompilerOutcome::Skip(m) => (Status::Skip, m, None),
    }
}

fn run_execution(rel: &str, text: &str, opts: &RunOptions) -> Outcome {
    let test = match parse_shader_test(text) {
        Ok(t) => t,
        Err(e) => {
            return (
                Status::Fail,
                format!("{rel}:{}: {}", e.line, e.message),
                None,
            );
        }
    };
    #[cfg(feature = "gl")]
    {
        let r = exec::run(&test, opts.executor);
        (r.status, r.message, r.image)
    }
    #[cfg(not(feature = "gl"))]
    {
        let _ = (test, opts);
        (
            Status::Skip,
            "vitrail-conform was built without the `gl` feature".into(),
            None,
        )
    }
}

fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "(non-string panic payload)".into()
    }
}

/// Runs one test in its own thread: a panic becomes [`Status::Crash`], a test still running
/// after `opts.timeout` becomes [`Status::Timeout`] (its thread is abandoned: Rust cannot kill
/// a thread, so a hung test keeps one core busy until the process exits).
pub fn run_test(root: &Path, rel: &str, opts: &RunOptions) -> TestResult {
    let (root_owned, rel_owned, o) = (root.to_path_buf(), rel.to_string(), opts.clone());
    guarded(rel, opts.timeout, move || {
        run_test_inline(&root_owned, &rel_owned, &o)
    })
}

/// Runs `f` in a new thread with `catch_unwind` and a timeout.
fn guarded(
    rel: &str,
    timeout: Duration,
    f: impl FnOnce() -> TestResult + Send + 'static,
) -> TestResult {
    let (tx, rx) = mpsc::channel();
    let start = Instant::now();
    // Deeply nested shaders recurse in the front end and the interpreter: a big stack.
    let spawned = std::thread::Builder::new()
        .name(format!("test {rel}"))
        .stack_size(64 << 20)
        .spawn(move || {
            let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(f));
            let _ = tx.send(r.map_err(|p| panic_message(&*p)));
        });
    let kind = TestKind::of(rel).unwrap_or(TestKind::Execution);
    let fail = |status, message| TestResult {
        path: rel.to_string(),
        kind,
        status,
        message,
        duration: start.elapsed(),
        image: None,
    };
    if let Err(e) = spawned {
        return fail(Status::Crash, format!("cannot spawn the test thread: {e}"));
    }
    match rx.recv_timeout(timeout) {
        Ok(Ok(r)) => r,
        Ok(Err(msg)) => fail(Status::Crash, format!("panicked: {msg}")),
        Err(mpsc::RecvTimeoutError::Timeout) => {
            fail(Status::Timeout, format!("no result after {timeout:?}"))
        }
        Err(mpsc::RecvTimeoutError::Disconnected) => fail(
            Status::Crash,
            "the test thread died without a result".into(),
        ),
    }
}

/// Runs `tests` on `opts.jobs` worker threads; `on_result` sees each result as it arrives
/// (in completion order). The returned results are in the order of `tests`.
pub fn run_all(
    root: &Path,
    tests: &[String],
    opts: &RunOptions,
    mut on_result: impl FnMut(&TestResult),
) -> Vec<TestResult> {
    let jobs = opts.jobs.max(1).min(tests.len().max(1));
    let next = std::sync::atomic::AtomicUsize::new(0);
    let (tx, rx) = mpsc::channel::<(usize, TestResult)>();
    let mut results: Vec<Option<TestResult>> = vec![None; tests.len()];
    std::thread::scope(|s| {
        for _ in 0..jobs {
            let tx = tx.clone();
            let next = &next;
            s.spawn(move || {
                loop {
                    let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    let Some(rel) = tests.get(i) else { break };
                    if tx.send((i, run_test(root, rel, opts))).is_err() {
                        break;
                    }
                }
            });
        }
        drop(tx);
        for (i, r) in rx {
            on_result(&r);
            results[i] = Some(r);
        }
    });
    results.into_iter().flatten().collect()
}

/// A result for a test that was not run (listed as `Skip` in the expectations).
pub fn skipped_result(rel: &str, why: &str) -> TestResult {
    TestResult {
        path: rel.to_string(),
        kind: TestKind::of(rel).unwrap_or(TestKind::Execution),
        status: Status::Skip,
        message: why.to_string(),
        duration: Duration::ZERO,
        image: None,
    }
}

/// Selects tests: `list` (paths relative to the root, one per line, `#` comments) or every
/// discovered test, then those whose path contains `filter`.
pub fn select(
    root: &Path,
    list: Option<&str>,
    filter: Option<&str>,
) -> Result<Vec<String>, String> {
    let mut tests = match list {
        Some(text) => text
            .lines()
            .map(|l| l.split('#').next().unwrap_or("").trim())
            .filter(|l| !l.is_empty())
            .map(str::to_string)
            .collect(),
        None => discover(root).map_err(|e| format!("cannot list {}: {e}", root.display()))?,
    };
    if let Some(f) = filter {
        tests.retain(|t| t.contains(f));
    }
    Ok(tests)
}

#[cfg(test)]
mod tests;

#[cfg(test)]
mod guard_tests {
    use super::*;

    #[test]
    fn panic_is_a_crash_of_that_test() {
        let r = guarded("x.shader_test", Duration::from_secs(5), || {
            panic!("boom at line 3")
        });
        assert_eq!(r.status, Status::Crash);
        assert_eq!(r.message, "panicked: boom at line 3");
    }

    #[test]
    fn hang_is_a_timeout() {
        let r = guarded("y.frag", Duration::from_millis(50), || {
            std::thread::sleep(Duration::from_secs(2));
            skipped_result("y.frag", "unreachable")
        });
        assert_eq!((r.status, r.kind), (Status::Timeout, TestKind::Compiler));
        assert!(r.message.starts_with("no result after"), "{}", r.message);
    }

    #[test]
    fn result_passes_through() {
        let r = guarded("z.vert", Duration::from_secs(5), || {
            skipped_result("z.vert", "why")
        });
        assert_eq!((r.status, r.message.as_str()), (Status::Skip, "why"));
    }
}
