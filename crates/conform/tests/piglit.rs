//! The whole piglit GLSL 1.10 set (`../shared/conformance/piglit`) against
//! `conformance/expectations/piglit.txt`: any unexpected failure or unexpected pass fails.
//! Without the piglit directory (a fresh clone), the test says so and returns.
//! `VITRAIL_BLESS=1` rewrites the list from this run instead (reasons of unchanged failures
//! kept, fixed tests dropped, new failures marked `not diagnosed:` for a human to explain).

use std::path::Path;
use std::time::{Duration, Instant};

use vitrail_conform::expectations::{Expectations, Verdict};
use vitrail_conform::report::Summary;
use vitrail_conform::{Executor, RunOptions, TestKind};

#[test]
fn piglit_matches_expectations() {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    let root = manifest.join("../../../shared/conformance/piglit");
    if !root.is_dir() {
        eprintln!(
            "piglit test skipped: no piglit directory at {}",
            root.display()
        );
        return;
    }
    let exp_path = manifest.join("../../conformance/expectations/piglit.txt");
    let text = std::fs::read_to_string(&exp_path).expect("conformance/expectations/piglit.txt");
    let exp = Expectations::parse(&text).unwrap_or_else(|e| panic!("{}: {e}", exp_path.display()));
    let mut tests = vitrail_conform::discover(&root).expect("list the piglit directory");
    tests.retain(|t| !exp.is_skipped(t));
    let jobs = std::thread::available_parallelism().map_or(1, |n| n.get());
    // Both executors must give the verdicts the list records (issue 7: the JIT passes at least
    // what the interpreter passes); the JIT, vitrail's default, runs first and is what blessing
    // records.
    let mut unexpected = Vec::new();
    let mut jit_results = Vec::new();
    for executor in [Executor::Jit, Executor::Interp] {
        let opts = RunOptions {
            jobs,
            executor,
            timeout: Duration::from_secs(60),
            ..RunOptions::default()
        };
        let start = Instant::now();
        let results = vitrail_conform::run_all(&root, &tests, &opts, |_| {});
        let elapsed = start.elapsed();
        for r in &results {
            match exp.judge(r) {
                Verdict::Expected => {}
                Verdict::UnexpectedPass => unexpected.push(format!(
                    "{executor:?}: UNEXPECTED PASS {} (remove it from piglit.txt)",
                    r.path
                )),
                Verdict::UnexpectedFailure => unexpected.push(format!(
                    "{executor:?}: UNEXPECTED {} {}: {}",
                    r.status.name().to_uppercase(),
                    r.path,
                    r.message
                )),
            }
        }
        for kind in [TestKind::Execution, TestKind::Compiler] {
            let part: Vec<_> = results.iter().filter(|r| r.kind == kind).cloned().collect();
            eprintln!(
                "{executor:?}: {kind:?} tests: {}",
                Summary::of(&part, Some(&exp)).line()
            );
        }
        eprintln!(
            "{executor:?}: {} in {:.1} s on {jobs} threads",
            Summary::of(&results, Some(&exp)).line(),
            elapsed.as_secs_f64()
        );
        assert!(results.len() > 1800, "only {} tests ran", results.len());
        if executor == Executor::Jit {
            jit_results = results;
        }
    }
    let results = jit_results;
    if std::env::var_os("VITRAIL_BLESS").is_some_and(|v| v == "1") {
        let blessed = vitrail_conform::expectations::bless(&text, &results);
        std::fs::write(&exp_path, blessed).expect("write piglit.txt");
        eprintln!(
            "blessed {} ({} unexpected results before)",
            exp_path.display(),
            unexpected.len()
        );
        return;
    }
    assert!(
        unexpected.is_empty(),
        "{} unexpected results:\n{}",
        unexpected.len(),
        unexpected.join("\n")
    );
}
