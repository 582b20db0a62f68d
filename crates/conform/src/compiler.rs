//! piglit compiler tests (glslparsertest, FORMAT.md §4): a `.vert`/`.frag` file with a
//! `[config]` comment header, compiled whole and unchanged by the front end in strict mode.

use vitrail_glsl::{Options, SourceUnit, Stage};

/// The `[config]` header of a compiler test.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CompilerConfig {
    pub expect_pass: bool,
    /// `glsl_version`, as 100 * major + minor.
    pub glsl_version: u32,
    pub check_link: bool,
    pub require_extensions: Vec<String>,
}

/// Reads the `[config]` … `[end config]` block (`//`, `/*` and ` *` comment styles).
/// Errors name the line.
pub fn parse_config(text: &str) -> Result<CompilerConfig, String> {
    let mut inside = false;
    let mut expect = None;
    let mut version = None;
    let mut check_link = false;
    let mut exts = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let s = raw.trim_start();
        let s = s
            .strip_prefix("//")
            .or_else(|| s.strip_prefix("/*"))
            .or_else(|| s.strip_prefix('*'))
            .unwrap_or(s);
        let s = s.trim().trim_end_matches("*/").trim();
        if !inside {
            if s == "[config]" {
                inside = true;
            }
            continue;
        }
        if s == "[end config]" {
            let Some(expect_pass) = expect else {
                return Err(format!(
                    "line {line}: the [config] block has no `expect_result`"
                ));
            };
            let Some(glsl_version) = version else {
                return Err(format!(
                    "line {line}: the [config] block has no `glsl_version`"
                ));
            };
            return Ok(CompilerConfig {
                expect_pass,
                glsl_version,
                check_link,
                require_extensions: exts,
            });
        }
        if s.is_empty() {
            continue;
        }
        let Some((key, value)) = s.split_once(':') else {
            return Err(format!(
                "line {line}: expected `key: value` in [config], found `{s}`"
            ));
        };
        let value = value.trim();
        match key.trim() {
            "expect_result" => {
                expect = Some(match value {
                    "pass" => true,
                    "fail" => false,
                    v => {
                        return Err(format!(
                            "line {line}: expect_result must be pass or fail, found `{v}`"
                        ));
                    }
                })
            }
            "glsl_version" => {
                let parsed = value
                    .split_once('.')
                    .and_then(|(a, b)| Some(a.parse::<u32>().ok()? * 100 + b.parse::<u32>().ok()?));
                version =
                    Some(parsed.ok_or_else(|| format!("line {line}: bad glsl_version `{value}`"))?);
            }
            "check_link" => {
                check_link = match value {
                    "true" => true,
                    "false" => false,
                    v => {
                        return Err(format!(
                            "line {line}: check_link must be true or false, found `{v}`"
                        ));
                    }
                }
            }
            "require_extensions" => exts = value.split_whitespace().map(str::to_string).collect(),
            // piglit ignores keys it does not know only for a few; be lenient and ignore.
            _ => {}
        }
    }
    Err(if inside {
        "the [config] block has no [end config]".into()
    } else {
        "no [config] block".into()
    })
}

/// Outcome of a compiler test before pass/fail is decided.
#[derive(Debug)]
pub(crate) enum CompilerOutcome {
    /// The test passes or fails with this message.
    Decided {
        pass: bool,
        message: String,
    },
    Skip(String),
}

/// Runs one compiler test: `stage` from the extension, `text` the whole file.
pub(crate) fn run_compiler_test(name: &str, stage: Stage, text: &str) -> CompilerOutcome {
    let cfg = match parse_config(text) {
        Ok(c) => c,
        Err(e) => {
            return CompilerOutcome::Decided {
                pass: false,
                message: format!("{name}: {e}"),
            };
        }
    };
    if cfg.glsl_version > 110 {
        return CompilerOutcome::Skip(format!(
            "requires GLSL {}.{:02}",
            cfg.glsl_version / 100,
            cfg.glsl_version % 100
        ));
    }
    // No extension is supported: a required one skips, a `!`-prefixed one is met.
    if let Some(e) = cfg.require_extensions.iter().find(|e| !e.starts_with('!')) {
        return CompilerOutcome::Skip(format!("requires extension {e}"));
    }
    let opts = Options {
        strict: true,
        ..Options::default()
    };
    let unit = SourceUnit {
        name: name.to_string(),
        text: text.to_string(),
    };
    let mut result = vitrail_glsl::compile_unit(stage, &unit, &opts)
        .map(|_| ())
        .map_err(|d| first_error(&d));
    let mut what = "compile";
    if result.is_ok() && cfg.check_link {
        result = link_alone(stage, &unit);
        what = "link";
    }
    let pass = result.is_ok() == cfg.expect_pass;
    let message = match (&result, cfg.expect_pass) {
        (Ok(()), true) => String::new(),
        // Kept on a pass so reports show *why* it was rejected (a rejection for an unrelated
        // reason would pass too, as in glslparsertest).
        (Err(e), false) => format!("{what} failed as expected: {e}"),
        (Ok(()), false) => format!("{what} succeeded but expect_result is fail"),
        (Err(e), _) => format!("{what} failed but expect_result is pass: {e}"),
    };
    CompilerOutcome::Decided { pass, message }
}

/// Links the stage alone into a program, as glslparsertest does: through vitrail-gl, which
/// supplies the missing stage from the fixed-function state (GL 2.1 §2.15).
#[cfg(feature = "gl")]
fn link_alone(stage: Stage, unit: &SourceUnit) -> Result<(), String> {
    use vitrail_gl as gl;
    let mut ctx = gl::Context::new(1, 1);
    ctx.set_strict_glsl(true);
    let ty = match stage {
        Stage::Vertex => gl::VERTEX_SHADER,
        Stage::Fragment => gl::FRAGMENT_SHADER,
    };
    let (sh, prog) = (ctx.create_shader(ty), ctx.create_program());
    ctx.shader_source(sh, &[&unit.text], None);
    ctx.compile_shader(sh);
    ctx.attach_shader(prog, sh);
    ctx.link_program(prog);
    if ctx.get_program_iv(prog, gl::LINK_STATUS) != 0 {
        return Ok(());
    }
    let log = ctx.get_program_info_log(prog);
    Err(log
        .lines()
        .find(|l| l.contains("error"))
        .unwrap_or("link failed (empty log)")
        .to_string())
}

/// Without vitrail-gl there is no fixed-function stage to link with.
#[cfg(not(feature = "gl"))]
fn link_alone(_: Stage, _: &SourceUnit) -> Result<(), String> {
    Err("check_link needs the `gl` feature (fixed-function stage)".into())
}

fn first_error(d: &vitrail_glsl::Diagnostics) -> String {
    let text = d.to_string();
    let line = text
        .lines()
        .find(|l| l.contains("error:"))
        .or_else(|| text.lines().next());
    line.unwrap_or("(no diagnostic)").to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn config_slash_style() {
        let t = "// [config]\n// expect_result: fail\n// glsl_version: 1.10\n//\n// [end config]\nvoid main() {}\n";
        let c = parse_config(t).unwrap();
        assert_eq!(
            c,
            CompilerConfig {
                expect_pass: false,
                glsl_version: 110,
                check_link: false,
                require_extensions: vec![]
            }
        );
    }

    #[test]
    fn config_star_style() {
        let t = "/* [config]\n * expect_result: pass\n * glsl_version: 1.10\n * check_link: true\n * [end config]\n */\n";
        let c = parse_config(t).unwrap();
        assert!(c.expect_pass && c.check_link);
    }

    #[test]
    fn config_errors_name_the_line() {
        let t = "// [config]\n// expect_result: maybe\n// [end config]\n";
        assert_eq!(
            parse_config(t).unwrap_err(),
            "line 2: expect_result must be pass or fail, found `maybe`"
        );
        assert_eq!(
            parse_config("void main(){}").unwrap_err(),
            "no [config] block"
        );
        let t = "// [config]\n// glsl_version: 1.10\n// [end config]\n";
        assert!(parse_config(t).unwrap_err().contains("no `expect_result`"));
    }

    #[cfg(feature = "gl")]
    #[test]
    fn check_link_links_a_valid_stage_alone() {
        // A valid lone stage must link (the other stage is fixed function): otherwise every
        // `check_link` + `expect_result: fail` test would pass for the wrong reason.
        let vs = "// [config]\n// expect_result: pass\n// glsl_version: 1.10\n// check_link: true\n// [end config]\nvoid main() { gl_Position = gl_Vertex; gl_TexCoord[1] = vec4(1.0); }\n";
        match run_compiler_test("t.vert", Stage::Vertex, vs) {
            CompilerOutcome::Decided { pass, message } => assert!(pass, "{message}"),
            o => panic!("{o:?}"),
        }
        let fs = "// [config]\n// expect_result: pass\n// glsl_version: 1.10\n// check_link: true\n// [end config]\nvoid main() { gl_FragColor = gl_TexCoord[1]; }\n";
        match run_compiler_test("t.frag", Stage::Fragment, fs) {
            CompilerOutcome::Decided { pass, message } => assert!(pass, "{message}"),
            o => panic!("{o:?}"),
        }
    }

    #[test]
    fn strict_rejects_implicit_conversion() {
        // GLSL 1.10 §4.1.10: no implicit int→float conversion; strict mode must reject it.
        let bad = "// [config]\n// expect_result: fail\n// glsl_version: 1.10\n// [end config]\nvoid main() { float f = 1; gl_FragColor = vec4(f); }\n";
        match run_compiler_test("t.frag", Stage::Fragment, bad) {
            CompilerOutcome::Decided { pass, message } => assert!(pass, "{message}"),
            o => panic!("{o:?}"),
        }
        let good = bad.replace("fail", "pass").replace("= 1;", "= 1.0;");
        match run_compiler_test("t.frag", Stage::Fragment, &good) {
            CompilerOutcome::Decided { pass, message } => assert!(pass, "{message}"),
            o => panic!("{o:?}"),
        }
        let wrong = bad.replace("fail", "pass");
        match run_compiler_test("t.frag", Stage::Fragment, &wrong) {
            CompilerOutcome::Decided { pass, message } => {
                assert!(!pass);
                assert!(
                    message.starts_with("compile failed but expect_result is pass"),
                    "{message}"
                );
            }
            o => panic!("{o:?}"),
        }
    }
}
