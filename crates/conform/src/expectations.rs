//! Mesa-CI style expectation lists: `path,Status # reason` per known non-pass. A listed test
//! must produce exactly its status; an unlisted one must pass (or skip for an unmet
//! `[require]`). `Skip` lines are not run at all (Mesa CI's skips list). Anything else is
//! unexpected — an unexpected pass included, so the list stays true.

use std::collections::HashMap;

use crate::{Status, TestResult};

/// One expectation line.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Expectation {
    pub status: Status,
    pub reason: String,
    pub line: u32,
}

/// A parsed expectation list.
#[derive(Clone, Debug, Default)]
pub struct Expectations {
    pub entries: HashMap<String, Expectation>,
}

impl Expectations {
    /// Parses the list; errors name the line.
    pub fn parse(text: &str) -> Result<Expectations, String> {
        let mut entries = HashMap::new();
        for (i, raw) in text.lines().enumerate() {
            let line = i as u32 + 1;
            let (body, reason) = match raw.split_once('#') {
                Some((b, r)) => (b.trim(), r.trim()),
                None => (raw.trim(), ""),
            };
            if body.is_empty() {
                continue;
            }
            let Some((path, status)) = body.rsplit_once(',') else {
                return Err(format!(
                    "line {line}: expected `path,Status`, found `{body}`"
                ));
            };
            let status = Status::from_name(status.trim())
                .filter(|s| *s != Status::Pass)
                .ok_or_else(|| {
                    format!(
                        "line {line}: unknown status `{}` (Fail, Crash, Timeout, Warn, Skip)",
                        status.trim()
                    )
                })?;
            let e = Expectation {
                status,
                reason: reason.to_string(),
                line,
            };
            if entries.insert(path.trim().to_string(), e).is_some() {
                return Err(format!("line {line}: `{}` is listed twice", path.trim()));
            }
        }
        Ok(Expectations { entries })
    }

    /// Tests listed as `Skip`: not to be run.
    pub fn is_skipped(&self, path: &str) -> bool {
        self.entries
            .get(path)
            .is_some_and(|e| e.status == Status::Skip)
    }

    /// Compares one result with the list.
    pub fn judge(&self, r: &TestResult) -> Verdict {
        match self.entries.get(&r.path) {
            None if matches!(r.status, Status::Pass | Status::Skip) => Verdict::Expected,
            None => Verdict::UnexpectedFailure,
            Some(e) if e.status == r.status => Verdict::Expected,
            Some(_) if r.status == Status::Pass => Verdict::UnexpectedPass,
            Some(_) => Verdict::UnexpectedFailure,
        }
    }
}

/// How a result compares with the expectations.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    Expected,
    /// Listed as failing but passed: the line should be removed.
    UnexpectedPass,
    /// Fails (or fails differently) and is not listed so.
    UnexpectedFailure,
}

/// Writes a list from results (every non-pass, non-skip result with its message as reason;
/// reasons are cut to one line). Used to bootstrap the list, whose reasons are then checked
/// by hand.
pub fn generate(results: &[TestResult]) -> String {
    let mut out = String::new();
    let mut sorted: Vec<&TestResult> = results.iter().filter(|r| r.status.is_failure()).collect();
    sorted.sort_by(|a, b| a.path.cmp(&b.path));
    for r in sorted {
        let reason: String = r
            .message
            .lines()
            .next()
            .unwrap_or("")
            .chars()
            .take(200)
            .collect();
        out.push_str(&format!(
            "{},{} # {}\n",
            r.path,
            r.status.name(),
            reason.replace('#', "no.")
        ));
    }
    out
}

/// Rewrites an expectation list after a run (`VITRAIL_BLESS=1`): comment lines and `Skip`
/// lines are kept, lines of tests that now pass are dropped, a test that still fails the same
/// way keeps its reason, and a new or changed failure gets `not diagnosed: <message>` so the
/// diff shows what a human still has to explain.
pub fn bless(old_text: &str, results: &[TestResult]) -> String {
    let old = Expectations::parse(old_text).unwrap_or_default();
    let mut out: String = old_text
        .lines()
        .take_while(|l| l.trim().is_empty() || l.starts_with('#'))
        .map(|l| format!("{l}\n"))
        .collect();
    let mut lines: Vec<(String, String)> = Vec::new();
    for (path, e) in &old.entries {
        if e.status == Status::Skip {
            lines.push((path.clone(), format!("{path},Skip # {}", e.reason)));
        }
    }
    for r in results.iter().filter(|r| r.status.is_failure()) {
        let reason = match old.entries.get(&r.path) {
            Some(e) if e.status == r.status => e.reason.clone(),
            _ => {
                let m: String = r
                    .message
                    .lines()
                    .next()
                    .unwrap_or("")
                    .chars()
                    .take(200)
                    .collect();
                format!("not diagnosed: {}", m.replace('#', "no."))
            }
        };
        lines.push((
            r.path.clone(),
            format!("{},{} # {reason}", r.path, r.status.name()),
        ));
    }
    lines.sort();
    for (_, l) in lines {
        out.push_str(&l);
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::TestKind;
    use std::time::Duration;

    fn result(path: &str, status: Status) -> TestResult {
        TestResult {
            path: path.into(),
            kind: TestKind::Execution,
            status,
            message: String::new(),
            duration: Duration::ZERO,
            image: None,
        }
    }

    #[test]
    fn judge_all_cases() {
        let e = Expectations::parse(
            "# comment\na.shader_test,Fail # probe\nb.frag,Crash\nc.vert,Skip # slow\n",
        )
        .unwrap();
        assert_eq!(
            e.judge(&result("a.shader_test", Status::Fail)),
            Verdict::Expected
        );
        assert_eq!(
            e.judge(&result("a.shader_test", Status::Pass)),
            Verdict::UnexpectedPass
        );
        assert_eq!(
            e.judge(&result("a.shader_test", Status::Crash)),
            Verdict::UnexpectedFailure
        );
        assert_eq!(e.judge(&result("b.frag", Status::Crash)), Verdict::Expected);
        assert_eq!(e.judge(&result("z.frag", Status::Pass)), Verdict::Expected);
        assert_eq!(e.judge(&result("z.frag", Status::Skip)), Verdict::Expected);
        assert_eq!(
            e.judge(&result("z.frag", Status::Timeout)),
            Verdict::UnexpectedFailure
        );
        assert!(e.is_skipped("c.vert") && !e.is_skipped("a.shader_test"));
        assert_eq!(e.entries["a.shader_test"].reason, "probe");
    }

    #[test]
    fn parse_errors_name_the_line() {
        assert_eq!(
            Expectations::parse("\nx\n").unwrap_err(),
            "line 2: expected `path,Status`, found `x`"
        );
        assert!(
            Expectations::parse("x,Pass\n")
                .unwrap_err()
                .starts_with("line 1: unknown status `Pass`")
        );
        assert!(
            Expectations::parse("x,Fail\nx,Crash\n")
                .unwrap_err()
                .contains("listed twice")
        );
    }

    #[test]
    fn bless_keeps_reasons_and_drops_passes() {
        let old = "# header\n\na.shader_test,Fail # diagnosed cause\nb.frag,Fail # fixed since\nc.vert,Skip # slow\nd.vert,Fail # was a fail\n";
        let mut d = result("d.vert", Status::Crash);
        d.message = "panicked: boom".into();
        let mut e = result("e.frag", Status::Fail);
        e.message = "compile failed but expect_result is pass: x".into();
        let results = [
            result("a.shader_test", Status::Fail),
            result("b.frag", Status::Pass),
            d,
            e,
        ];
        assert_eq!(
            bless(old, &results),
            "# header\n\na.shader_test,Fail # diagnosed cause\nc.vert,Skip # slow\nd.vert,Crash # not diagnosed: panicked: boom\ne.frag,Fail # not diagnosed: compile failed but expect_result is pass: x\n"
        );
    }

    #[test]
    fn generated_list_round_trips() {
        let mut r = result("p/q.shader_test", Status::Fail);
        r.message = "line 3: probe at (1,2): expected (0, 1, 0)\nmore".into();
        let text = generate(&[r.clone(), result("ok.frag", Status::Pass)]);
        assert_eq!(
            text,
            "p/q.shader_test,Fail # line 3: probe at (1,2): expected (0, 1, 0)\n"
        );
        assert_eq!(
            Expectations::parse(&text).unwrap().judge(&r),
            Verdict::Expected
        );
    }
}
