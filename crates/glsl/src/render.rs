//! Diagnostic renderers: `human` (a codespan-reporting snippet of the user's line), `gnu`
//! (`file:line:col: error: msg`, what editors parse) and `json` (one object per diagnostic).

use codespan_reporting::diagnostic::{Diagnostic as CsDiag, Label};
use codespan_reporting::files::SimpleFiles;
use codespan_reporting::term;

use crate::SourceUnit;
use crate::diag::{Diagnostic, Severity};

/// How to print diagnostics.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ErrorFormat {
    #[default]
    Human,
    Gnu,
    Json,
}

fn sev_name(s: Severity) -> &'static str {
    match s {
        Severity::Warning => "warning",
        Severity::Error => "error",
    }
}

/// Byte offset of 1-based `line`:`col` (characters) in `text`.
fn offset_of(text: &str, line: u32, col: u32) -> usize {
    let mut off = 0;
    for (k, l) in text.split_inclusive('\n').enumerate() {
        if k + 1 == line as usize {
            let c = l
                .char_indices()
                .nth(col.saturating_sub(1) as usize)
                .map_or(l.len(), |(i, _)| i);
            return off + c;
        }
        off += l.len();
    }
    text.len()
}

/// Length in bytes of the identifier or token starting at `off` (at least 1 if any text).
fn token_len(text: &str, off: usize) -> usize {
    let rest = &text[off.min(text.len())..];
    let n = rest
        .chars()
        .take_while(|c| c.is_alphanumeric() || *c == '_')
        .map(char::len_utf8)
        .sum();
    if n > 0 {
        n
    } else {
        rest.chars().next().map_or(0, char::len_utf8)
    }
}

fn json_str(s: &str) -> String {
    let mut o = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => o.push_str("\\\""),
            '\\' => o.push_str("\\\\"),
            '\n' => o.push_str("\\n"),
            '\r' => o.push_str("\\r"),
            '\t' => o.push_str("\\t"),
            c if (c as u32) < 0x20 => o.push_str(&format!("\\u{:04x}", c as u32)),
            c => o.push(c),
        }
    }
    o.push('"');
    o
}

/// Render `d` (locations refer to `sources` by unit name).
pub fn render_diagnostics(d: &[Diagnostic], sources: &[SourceUnit], format: ErrorFormat) -> String {
    match format {
        ErrorFormat::Gnu => {
            let mut out = String::new();
            for x in d {
                match &x.location {
                    Some(l) => out.push_str(&format!(
                        "{}:{}:{}: {}: {}\n",
                        l.unit,
                        l.line,
                        l.column,
                        sev_name(x.severity),
                        x.message
                    )),
                    None => out.push_str(&format!("{}: {}\n", sev_name(x.severity), x.message)),
                }
                for n in &x.notes {
                    out.push_str(&format!("  note: {n}\n"));
                }
            }
            out
        }
        ErrorFormat::Json => {
            let items: Vec<String> = d
                .iter()
                .map(|x| {
                    let loc = match &x.location {
                        Some(l) => format!(
                            "{{\"file\":{},\"line\":{},\"column\":{}}}",
                            json_str(&l.unit),
                            l.line,
                            l.column
                        ),
                        None => "null".into(),
                    };
                    let notes: Vec<String> = x.notes.iter().map(|n| json_str(n)).collect();
                    format!(
                        "{{\"severity\":\"{}\",\"message\":{},\"location\":{},\"notes\":[{}]}}",
                        sev_name(x.severity),
                        json_str(&x.message),
                        loc,
                        notes.join(",")
                    )
                })
                .collect();
            format!("[{}]\n", items.join(",\n"))
        }
        ErrorFormat::Human => {
            let mut files = SimpleFiles::new();
            let ids: Vec<(String, usize)> = sources
                .iter()
                .map(|s| (s.name.clone(), files.add(s.name.clone(), s.text.clone())))
                .collect();
            let config = term::Config::default();
            let mut out = String::new();
            for x in d {
                let cs = match x.severity {
                    Severity::Warning => CsDiag::warning(),
                    Severity::Error => CsDiag::error(),
                }
                .with_message(x.message.clone())
                .with_notes(x.notes.clone());
                let cs = match &x.location {
                    Some(l) => match ids.iter().find(|(n, _)| *n == l.unit) {
                        Some(&(_, id)) => {
                            let text = &sources
                                .iter()
                                .find(|s| s.name == l.unit)
                                .map_or("", |s| s.text.as_str());
                            let off = offset_of(text, l.line, l.column);
                            let end = off + token_len(text, off);
                            cs.with_labels(vec![Label::primary(id, off..end)])
                        }
                        None => {
                            cs.with_notes(vec![format!("at {}:{}:{}", l.unit, l.line, l.column)])
                        }
                    },
                    None => cs,
                };
                match term::emit_into_string(&config, &files, &cs) {
                    Ok(s) => out.push_str(&s),
                    Err(_) => out.push_str(&render_diagnostics(
                        std::slice::from_ref(x),
                        sources,
                        ErrorFormat::Gnu,
                    )),
                }
            }
            out
        }
    }
}
