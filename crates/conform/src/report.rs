//! Run reports: `results.json` (every result), `junit.xml` (for CI dashboards) and
//! `index.html` listing failing tests with their message and final framebuffer as PNG.

use std::fmt::Write as _;
use std::path::Path;

use crate::TestResult;
use crate::expectations::{Expectations, Verdict};

/// Counts for the summary line.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Summary {
    pub passed: usize,
    pub failed: usize,
    pub skipped: usize,
    pub unexpected_failures: usize,
    pub unexpected_passes: usize,
}

impl Summary {
    pub fn of(results: &[TestResult], exp: Option<&Expectations>) -> Summary {
        let mut s = Summary::default();
        for r in results {
            match r.status {
                crate::Status::Pass => s.passed += 1,
                crate::Status::Skip => s.skipped += 1,
                _ => s.failed += 1,
            }
            match exp.map(|e| e.judge(r)) {
                Some(Verdict::UnexpectedFailure) => s.unexpected_failures += 1,
                Some(Verdict::UnexpectedPass) => s.unexpected_passes += 1,
                _ => {}
            }
        }
        s
    }

    /// Exactly `N passed, M failed, K skipped`.
    pub fn line(&self) -> String {
        format!(
            "{} passed, {} failed, {} skipped",
            self.passed, self.failed, self.skipped
        )
    }
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// `results.json`: one object per test.
pub fn json(results: &[TestResult], exp: Option<&Expectations>) -> String {
    let items: Vec<serde_json::Value> = results
        .iter()
        .map(|r| {
            serde_json::json!({
                "path": r.path,
                "kind": format!("{:?}", r.kind),
                "status": r.status.name(),
                "message": r.message,
                "seconds": r.duration.as_secs_f64(),
                "verdict": exp.map(|e| format!("{:?}", e.judge(r))),
            })
        })
        .collect();
    let s = Summary::of(results, exp);
    let doc = serde_json::json!({
        "summary": { "passed": s.passed, "failed": s.failed, "skipped": s.skipped,
                     "unexpected_failures": s.unexpected_failures, "unexpected_passes": s.unexpected_passes },
        "results": items,
    });
    serde_json::to_string_pretty(&doc).unwrap_or_default()
}

/// `junit.xml`: failures are JUnit failures; with expectations, only unexpected ones are.
pub fn junit(results: &[TestResult], exp: Option<&Expectations>) -> String {
    let s = Summary::of(results, exp);
    let failures = if exp.is_some() {
        s.unexpected_failures + s.unexpected_passes
    } else {
        s.failed
    };
    let mut out = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        out,
        "<testsuite name=\"piglit\" tests=\"{}\" failures=\"{failures}\" skipped=\"{}\">",
        results.len(),
        s.skipped
    );
    for r in results {
        let (class, name) = r.path.rsplit_once('/').unwrap_or(("", &r.path));
        let _ = write!(
            out,
            "  <testcase classname=\"{}\" name=\"{}\" time=\"{:.3}\"",
            xml_escape(&class.replace('/', ".")),
            xml_escape(name),
            r.duration.as_secs_f64()
        );
        let verdict = exp.map(|e| e.judge(r));
        let body = match (r.status, verdict) {
            (crate::Status::Skip, _) => {
                format!("<skipped message=\"{}\"/>", xml_escape(&r.message))
            }
            (_, Some(Verdict::Expected)) | (crate::Status::Pass, None) => String::new(),
            (_, Some(Verdict::UnexpectedPass)) => {
                "<failure message=\"unexpected pass\"/>".to_string()
            }
            (st, _) => format!(
                "<failure message=\"{}: {}\"/>",
                st.name(),
                xml_escape(&r.message)
            ),
        };
        if body.is_empty() {
            out.push_str("/>\n");
        } else {
            let _ = writeln!(out, ">{body}</testcase>");
        }
    }
    out.push_str("</testsuite>\n");
    out
}

/// Writes `results.json`, `junit.xml`, `index.html` and `img/*.png` under `dir`.
pub fn write(dir: &Path, results: &[TestResult], exp: Option<&Expectations>) -> Result<(), String> {
    let io = |p: &Path, e: std::io::Error| format!("cannot write {}: {e}", p.display());
    std::fs::create_dir_all(dir.join("img")).map_err(|e| io(dir, e))?;
    for (name, text) in [
        ("results.json", json(results, exp)),
        ("junit.xml", junit(results, exp)),
    ] {
        let p = dir.join(name);
        std::fs::write(&p, text).map_err(|e| io(&p, e))?;
    }
    let mut html = String::from(
        "<!doctype html><meta charset=\"utf-8\"><title>vitrail piglit</title>\n\
         <style>body{font-family:sans-serif}img{image-rendering:pixelated;border:1px solid #888}\
         td{vertical-align:top;padding:4px}</style>\n",
    );
    let s = Summary::of(results, exp);
    let _ = writeln!(html, "<h1>{}</h1>", xml_escape(&s.line()));
    if exp.is_some() {
        let _ = writeln!(
            html,
            "<p>{} unexpected failures, {} unexpected passes</p>",
            s.unexpected_failures, s.unexpected_passes
        );
    }
    html.push_str("<table>\n");
    for (i, r) in results.iter().filter(|r| r.status.is_failure()).enumerate() {
        let verdict = exp.map(|e| format!("{:?}", e.judge(r))).unwrap_or_default();
        let mut img = String::new();
        if let Some((w, h, px)) = &r.image {
            let file = format!("img/{i}.png");
            let p = dir.join(&file);
            // Alpha forced opaque: piglit clears to alpha 0, which a browser shows as blank.
            let rgb: Vec<u8> = px
                .chunks_exact(4)
                .flat_map(|c| [c[0], c[1], c[2]])
                .collect();
            image::save_buffer(&p, &rgb, *w, *h, image::ExtendedColorType::Rgb8)
                .map_err(|e| format!("cannot write {}: {e}", p.display()))?;
            img = format!("<img src=\"{file}\" width=\"{w}\" height=\"{h}\">");
        }
        let _ = writeln!(
            html,
            "<tr><td><b>{}</b><br>{} {}<br><code>{}</code></td><td>{img}</td></tr>",
            xml_escape(&r.path),
            r.status.name(),
            verdict,
            xml_escape(&r.message)
        );
    }
    html.push_str("</table>\n");
    let p = dir.join("index.html");
    std::fs::write(&p, html).map_err(|e| io(&p, e))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Status, TestKind};
    use std::time::Duration;

    fn r(path: &str, status: Status, message: &str) -> TestResult {
        TestResult {
            path: path.into(),
            kind: TestKind::Execution,
            status,
            message: message.into(),
            duration: Duration::from_millis(5),
            image: None,
        }
    }

    #[test]
    fn summary_line_and_junit() {
        let results = [
            r("a/ok.shader_test", Status::Pass, ""),
            r(
                "a/bad.shader_test",
                Status::Fail,
                "line 3: probe at (1,2): expected (0, 1, 0) <x>",
            ),
            r("b/skip.vert", Status::Skip, "requires GLSL 1.30"),
            r("b/hang.frag", Status::Timeout, "no result after 1s"),
        ];
        let s = Summary::of(&results, None);
        assert_eq!(s.line(), "1 passed, 2 failed, 1 skipped");
        let x = junit(&results, None);
        assert!(
            x.contains("<testsuite name=\"piglit\" tests=\"4\" failures=\"2\" skipped=\"1\">"),
            "{x}"
        );
        assert!(
            x.contains("<testcase classname=\"a\" name=\"ok.shader_test\" time=\"0.005\"/>"),
            "{x}"
        );
        assert!(
            x.contains(
                "<failure message=\"Fail: line 3: probe at (1,2): expected (0, 1, 0) &lt;x&gt;\"/>"
            ),
            "{x}"
        );
        assert!(
            x.contains("<skipped message=\"requires GLSL 1.30\"/>"),
            "{x}"
        );
        // With expectations, listed failures are not JUnit failures; an unexpected pass is.
        let exp = Expectations::parse(
            "a/bad.shader_test,Fail # known\nb/hang.frag,Timeout\na/ok.shader_test,Fail\n",
        )
        .unwrap();
        let s = Summary::of(&results, Some(&exp));
        assert_eq!((s.unexpected_failures, s.unexpected_passes), (0, 1));
        assert!(junit(&results, Some(&exp)).contains("failures=\"1\""));
        let j: serde_json::Value = serde_json::from_str(&json(&results, Some(&exp))).unwrap();
        assert_eq!(j["summary"]["passed"], 1);
        assert_eq!(j["results"][0]["verdict"], "UnexpectedPass");
    }
}
