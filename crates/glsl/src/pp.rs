//! Preprocessing (pp-rs, the crate naga itself uses) into a flat token list that remembers, for
//! every token, the unit and byte range it came from (GLSL 1.10 §3.3).

use pp_rs::pp::Preprocessor;
use pp_rs::token::{Punct, TokenValue};

use crate::diag::{Diagnostic, Severity, SourceLocation};
use crate::{Options, SourceUnit};

/// Tokens a unit may produce before we stop (guards against macro blow-ups).
const MAX_TOKENS: usize = 1 << 20;
/// Preprocessor errors reported per unit before giving up.
const MAX_ERRORS: usize = 50;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum TokKind {
    Ident,
    Int,
    Float,
    Punct,
}

/// One token after preprocessing. `start` is its byte offset in unit `unit`'s text (for a
/// macro-expanded token, the place in the `#define` body).
#[derive(Clone, Debug)]
pub(crate) struct Tok {
    pub(crate) kind: TokKind,
    pub(crate) text: String,
    pub(crate) unit: usize,
    pub(crate) start: u32,
    /// 1-based line in the unit, never decreasing along the stream (macro bodies are placed on
    /// the line of their invocation).
    pub(crate) line: u32,
}

impl Tok {
    pub(crate) fn is(&self, s: &str) -> bool {
        self.text == s
    }
    pub(crate) fn is_ident(&self) -> bool {
        self.kind == TokKind::Ident
    }
}

/// The result of preprocessing one unit.
#[derive(Debug, Default)]
pub(crate) struct Preprocessed {
    pub(crate) toks: Vec<Tok>,
    pub(crate) version: u32,
    pub(crate) diags: Vec<Diagnostic>,
}

/// 1-based line and character column of byte `at` in `text`.
pub(crate) fn line_col(text: &str, at: u32) -> (u32, u32) {
    let mut at = (at as usize).min(text.len());
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    let before = &text[..at];
    let line = before.matches('\n').count() as u32 + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let col = before[line_start..].chars().count() as u32 + 1;
    (line, col)
}

pub(crate) fn location(unit: &SourceUnit, at: u32) -> SourceLocation {
    let (line, column) = line_col(&unit.text, at);
    SourceLocation {
        unit: unit.name.clone(),
        line,
        column,
    }
}

pub(crate) fn diag_at(sev: Severity, unit: &SourceUnit, at: u32, msg: String) -> Diagnostic {
    Diagnostic {
        severity: sev,
        message: msg,
        location: Some(location(unit, at)),
        notes: vec![],
    }
}

/// `#version` as written, found before preprocessing so `__VERSION__` can be defined
/// (GLSL 1.10 §3.3: `__VERSION__` is the version number).
pub(crate) fn sniff_version(text: &str) -> u32 {
    for line in text.lines() {
        let t = line.trim_start();
        if let Some(rest) = t.strip_prefix('#') {
            let rest = rest.trim_start();
            if let Some(v) = rest.strip_prefix("version") {
                return v
                    .split_whitespace()
                    .next()
                    .and_then(|n| n.parse().ok())
                    .unwrap_or(110);
            }
        }
    }
    110
}

fn punct_text(p: Punct) -> &'static str {
    use Punct::*;
    match p {
        AddAssign => "+=",
        SubAssign => "-=",
        MulAssign => "*=",
        DivAssign => "/=",
        ModAssign => "%=",
        LeftShiftAssign => "<<=",
        RightShiftAssign => ">>=",
        AndAssign => "&=",
        XorAssign => "^=",
        OrAssign => "|=",
        Increment => "++",
        Decrement => "--",
        LogicalAnd => "&&",
        LogicalOr => "||",
        LogicalXor => "^^",
        LessEqual => "<=",
        GreaterEqual => ">=",
        EqualEqual => "==",
        NotEqual => "!=",
        LeftShift => "<<",
        RightShift => ">>",
        LeftBrace => "{",
        RightBrace => "}",
        LeftParen => "(",
        RightParen => ")",
        LeftBracket => "[",
        RightBracket => "]",
        LeftAngle => "<",
        RightAngle => ">",
        Semicolon => ";",
        Comma => ",",
        Colon => ":",
        Dot => ".",
        Equal => "=",
        Bang => "!",
        Minus => "-",
        Tilde => "~",
        Plus => "+",
        Star => "*",
        Slash => "/",
        Percent => "%",
        Pipe => "|",
        Caret => "^",
        Ampersand => "&",
        Question => "?",
    }
}

fn pp_message(e: &pp_rs::token::PreprocessorError) -> String {
    use pp_rs::token::PreprocessorError as E;
    match e {
        E::IntegerOverflow => "integer literal too large".into(),
        E::FloatParsingError => "malformed floating-point literal".into(),
        E::UnexpectedCharacter => "unexpected character".into(),
        E::UnexpectedToken(t) => format!("unexpected token {}", token_spelling(t)),
        E::UnexpectedHash => "unexpected `#`".into(),
        E::UnexpectedNewLine => "unexpected end of line in directive".into(),
        E::UnexpectedEndOfInput => "unexpected end of input".into(),
        E::TooFewDefineArguments => "too few arguments in macro invocation".into(),
        E::TooManyDefineArguments => "too many arguments in macro invocation".into(),
        E::ErrorDirective => "#error directive".into(),
        E::DuplicateParameter => "duplicate macro parameter".into(),
        E::UnknownDirective => "unknown preprocessor directive".into(),
        E::DefineRedefined => "macro redefined differently".into(),
        E::ElifOutsideOfBlock => "#elif without #if".into(),
        E::ElseOutsideOfBlock => "#else without #if".into(),
        E::EndifOutsideOfBlock => "#endif without #if".into(),
        E::ElifAfterElse => "#elif after #else".into(),
        E::MoreThanOneElse => "more than one #else".into(),
        E::UnfinishedBlock => "unterminated #if block".into(),
        E::LineOverflow => "#line number too large".into(),
        E::NotSupported16BitLiteral => "16-bit literals are not GLSL 1.10".into(),
        E::NotSupported64BitLiteral => "64-bit literals are not GLSL 1.10".into(),
        E::MacroNotDefined => "macro not defined".into(),
        E::RecursionLimitReached => "macro recursion limit reached".into(),
        E::DivisionByZero => "division by zero in #if".into(),
        E::RemainderByZero => "remainder by zero in #if".into(),
    }
}

fn token_spelling(t: &TokenValue) -> String {
    match t {
        TokenValue::Ident(s) => format!("`{s}`"),
        TokenValue::Integer(i) => format!("`{}`", i.value),
        TokenValue::Float(f) => format!("`{:?}`", f.value),
        TokenValue::Punct(p) => format!("`{}`", punct_text(*p)),
        TokenValue::Version(_) => "`#version`".into(),
        TokenValue::Extension(_) => "`#extension`".into(),
        TokenValue::Pragma(_) => "`#pragma`".into(),
    }
}

/// Preprocess unit `idx`. Directives are consumed here: `#version` checked, `#extension`
/// checked (GLSL 1.10 §3.3: `require` of an unknown extension is an error, `enable`/`warn`
/// only warn), `#pragma` dropped.
pub(crate) fn preprocess(idx: usize, unit: &SourceUnit, opts: &Options) -> Preprocessed {
    let text = unit.text.as_str();
    let mut out = Preprocessed {
        version: sniff_version(text),
        ..Default::default()
    };
    let mut pp = Preprocessor::new(text);
    let v = if out.version == 120 { "120" } else { "110" };
    // Adding a define to a fresh preprocessor cannot fail.
    let _ = pp.add_define("__VERSION__", v);
    let _ = pp.add_define("GL_ARB_texture_rectangle", "1");
    let mut errors = 0usize;
    let mut line = 1u32;
    let mut last_end = 0u32;
    let mut seen_code = false;
    for item in pp {
        if out.toks.len() >= MAX_TOKENS {
            out.diags.push(diag_at(
                Severity::Error,
                unit,
                last_end,
                "too many tokens after macro expansion".into(),
            ));
            break;
        }
        let tok = match item {
            Ok(t) => t,
            Err((e, loc)) => {
                errors += 1;
                out.diags
                    .push(diag_at(Severity::Error, unit, loc.start, pp_message(&e)));
                if errors >= MAX_ERRORS {
                    break;
                }
                continue;
            }
        };
        let (start, end) = (tok.location.start, tok.location.end);
        // Tokens out of order come from a macro body: keep them on the current line.
        if start >= last_end {
            line = line.max(line_col(text, start).0);
            last_end = end;
        }
        let (kind, spelling) = match tok.value {
            // `centroid` and `invariant` are GLSL 1.20 keywords, plain identifiers in 1.10.
            TokenValue::Ident(s) if out.version == 110 && (s == "centroid" || s == "invariant") => {
                (TokKind::Ident, format!("_r_{s}"))
            }
            TokenValue::Ident(s) => (TokKind::Ident, s),
            TokenValue::Integer(i) => {
                if i.value > u32::MAX as u64 {
                    out.diags.push(diag_at(
                        Severity::Error,
                        unit,
                        start,
                        "integer literal does not fit in 32 bits".into(),
                    ));
                }
                let s = if i.signed {
                    (i.value as u32 as i32 as i64).to_string()
                } else {
                    out.diags.push(diag_at(
                        Severity::Error,
                        unit,
                        start,
                        "unsigned integer literals (`u` suffix) are not GLSL 1.10".into(),
                    ));
                    format!("{}u", i.value)
                };
                // Negative values (0xFFFFFFFF) print with a sign; naga would mis-parse `-1`
                // after an identifier, so keep the bit pattern as an unsigned-looking decimal.
                let s = if s.starts_with('-') {
                    (i.value as u32).to_string()
                } else {
                    s
                };
                (TokKind::Int, s)
            }
            TokenValue::Float(f) => {
                if !f.value.is_finite() {
                    out.diags.push(diag_at(
                        Severity::Error,
                        unit,
                        start,
                        "floating-point literal out of range for float".into(),
                    ));
                }
                let spelled = text.get(start as usize..end as usize).unwrap_or("");
                if spelled.ends_with(['f', 'F']) {
                    let sev = if opts.strict {
                        Severity::Error
                    } else {
                        Severity::Warning
                    };
                    out.diags.push(diag_at(
                        sev,
                        unit,
                        start,
                        "the `f` suffix on floating-point literals is GLSL 1.20, not 1.10 \
                         (portability)"
                            .into(),
                    ));
                }
                let v = if f.value.is_finite() {
                    f.value
                } else {
                    f32::MAX
                };
                let mut s = format!("{v:?}");
                if !s.contains(['.', 'e']) {
                    s.push_str(".0");
                }
                (TokKind::Float, s)
            }
            TokenValue::Punct(p) => (TokKind::Punct, punct_text(p).to_string()),
            TokenValue::Version(ver) => {
                check_version(&ver, unit, start, seen_code, &mut out);
                continue;
            }
            TokenValue::Extension(ext) => {
                check_extension(&ext.tokens, unit, start, &mut out.diags);
                continue;
            }
            TokenValue::Pragma(_) => continue,
        };
        seen_code = true;
        out.toks.push(Tok {
            kind,
            text: spelling,
            unit: idx,
            start,
            line,
        });
    }
    out
}

fn check_version(
    ver: &pp_rs::token::Version,
    unit: &SourceUnit,
    at: u32,
    seen_code: bool,
    out: &mut Preprocessed,
) {
    let mut toks = ver.tokens.iter();
    let n = match toks.next().map(|t| &t.value) {
        Some(TokenValue::Integer(i)) => i.value,
        _ => {
            out.diags.push(diag_at(
                Severity::Error,
                unit,
                at,
                "malformed #version".into(),
            ));
            return;
        }
    };
    if !ver.is_first_directive || seen_code {
        out.diags.push(diag_at(
            Severity::Error,
            unit,
            at,
            "#version must come before anything else (GLSL 1.10 §3.3)".into(),
        ));
    }
    if n != 110 && n != 120 {
        out.diags.push(diag_at(
            Severity::Error,
            unit,
            at,
            format!("unsupported #version {n} (this compiler accepts 110 and 120)"),
        ));
    }
    if let Some(t) = toks.next() {
        out.diags.push(diag_at(
            Severity::Error,
            unit,
            t.location.start,
            format!(
                "unexpected {} after #version {n} (1.10 has no profiles)",
                token_spelling(&t.value)
            ),
        ));
    }
    out.version = n as u32;
}

fn check_extension(
    toks: &[pp_rs::token::Token],
    unit: &SourceUnit,
    at: u32,
    diags: &mut Vec<Diagnostic>,
) {
    let ident = |i: usize| match toks.get(i).map(|t| &t.value) {
        Some(TokenValue::Ident(s)) => Some(s.as_str()),
        _ => None,
    };
    let colon = matches!(
        toks.get(1).map(|t| &t.value),
        Some(TokenValue::Punct(Punct::Colon))
    );
    let (Some(name), true, Some(behavior), 3) = (ident(0), colon, ident(2), toks.len()) else {
        diags.push(diag_at(
            Severity::Error,
            unit,
            at,
            "malformed #extension (expected `#extension name : behavior`)".into(),
        ));
        return;
    };
    match (name, behavior) {
        ("all", "warn" | "disable") => {}
        ("all", _) => diags.push(diag_at(
            Severity::Error,
            unit,
            at,
            format!("`#extension all : {behavior}` is not allowed (GLSL 1.10 §3.3)"),
        )),
        ("GL_ARB_texture_rectangle", _) => {}
        (_, "require") => diags.push(diag_at(
            Severity::Error,
            unit,
            at,
            format!("extension `{name}` is not supported"),
        )),
        (_, "enable" | "warn") => diags.push(diag_at(
            Severity::Warning,
            unit,
            at,
            format!("extension `{name}` is not supported"),
        )),
        (_, "disable") => {}
        _ => diags.push(diag_at(
            Severity::Error,
            unit,
            at,
            format!("unknown #extension behavior `{behavior}`"),
        )),
    }
}
