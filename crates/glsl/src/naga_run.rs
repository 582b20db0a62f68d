//! naga parse and validation of lowered text, with every error mapped back to the user's
//! `unit:line:col` and demangled. A panic inside naga becomes an "internal compiler error"
//! diagnostic (naga has known panics on malformed input).

use std::panic::{AssertUnwindSafe, catch_unwind};

use naga::valid::{Capabilities, ValidationFlags, Validator};

use crate::diag::{Diagnostic, Severity};
use crate::lower::Lowered;
use crate::names::demangle;
use crate::pp::{Tok, location};
use crate::{SourceUnit, Stage};

pub(crate) struct Mapper<'a> {
    pub(crate) lowered: &'a Lowered,
    pub(crate) toks: &'a [Tok],
    pub(crate) units: &'a [SourceUnit],
}

impl Mapper<'_> {
    /// The user location of byte `at` of the lowered text (`None` inside the prelude).
    pub(crate) fn locate(&self, at: u32) -> Option<crate::SourceLocation> {
        if (at as usize) < self.lowered.prelude_len {
            return None;
        }
        let segs = &self.lowered.segs;
        let k = segs.partition_point(|s| s.out <= at).checked_sub(1)?;
        let t = self.toks.get(segs[k].tok)?;
        Some(location(self.units.get(t.unit)?, t.start))
    }

    fn diag(&self, msg: String, span: Option<naga::Span>) -> Diagnostic {
        let loc = span
            .filter(|s| s.is_defined())
            .and_then(|s| self.locate(s.to_range()?.start as u32));
        let mut notes = vec![];
        let in_prelude = span.is_some_and(|s| s.is_defined()) && loc.is_none();
        if in_prelude {
            notes.push(
                "reported inside the built-in prelude (internal: likely a vitrail bug)".into(),
            );
        }
        Diagnostic {
            severity: Severity::Error,
            message: demangle(&msg),
            location: loc,
            notes,
        }
    }
}

thread_local! {
    /// Set while this crate runs naga, so the panic hook stays quiet for panics we catch.
    static IN_NAGA: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Run `f` (a naga call) catching panics; the default hook's message is suppressed for them
/// (the panic becomes a diagnostic), every other panic is reported as usual.
fn guarded<T>(f: impl FnOnce() -> T) -> std::thread::Result<T> {
    static HOOK: std::sync::Once = std::sync::Once::new();
    HOOK.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !IN_NAGA.with(|c| c.get()) {
                previous(info);
            }
        }));
    });
    IN_NAGA.with(|c| c.set(true));
    let r = catch_unwind(AssertUnwindSafe(f));
    IN_NAGA.with(|c| c.set(false));
    r
}

fn panic_text(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// Parse and validate; errors are mapped through `m`.
pub(crate) fn parse_validate(
    stage: Stage,
    m: &Mapper<'_>,
) -> Result<(naga::Module, naga::valid::ModuleInfo), Vec<Diagnostic>> {
    let text = m.lowered.text.as_str();
    let ns = match stage {
        Stage::Vertex => naga::ShaderStage::Vertex,
        Stage::Fragment => naga::ShaderStage::Fragment,
    };
    let parsed = guarded(|| {
        let mut fe = naga::front::glsl::Frontend::default();
        fe.parse(&naga::front::glsl::Options::from(ns), text)
    });
    let module = match parsed {
        Err(p) => return Err(vec![internal(&panic_text(&*p), "parsing")]),
        Ok(Err(errs)) => {
            let mut out: Vec<Diagnostic> = errs
                .errors
                .iter()
                .map(|e| m.diag(parse_message(&e.kind), Some(e.meta)))
                .collect();
            out.dedup();
            return Err(out);
        }
        Ok(Ok(module)) => module,
    };
    let flags = ValidationFlags::all()
        - ValidationFlags::STRUCT_LAYOUTS
        - ValidationFlags::CONTROL_FLOW_UNIFORMITY;
    let validated = guarded(|| Validator::new(flags, Capabilities::all()).validate(&module));
    match validated {
        Err(p) => Err(vec![internal(&panic_text(&*p), "validation")]),
        Ok(Err(e)) => {
            let mut msg = e.as_inner().to_string();
            let mut src = std::error::Error::source(e.as_inner());
            while let Some(s) = src {
                msg.push_str(": ");
                msg.push_str(&s.to_string());
                src = s.source();
            }
            // The innermost span that lies in user code.
            let span = e
                .spans()
                .map(|(s, _)| *s)
                .filter(|s| {
                    s.to_range()
                        .is_some_and(|r| m.locate(r.start as u32).is_some())
                })
                .last()
                .or_else(|| e.spans().next().map(|(s, _)| *s));
            let (msg, notes) = validation_message(&msg);
            let mut d = m.diag(msg, span);
            d.notes.extend(notes);
            Err(vec![d])
        }
        Ok(Ok(info)) => Ok((module, info)),
    }
}

fn internal(msg: &str, phase: &str) -> Diagnostic {
    Diagnostic {
        severity: Severity::Error,
        message: format!("internal compiler error during {phase}: {}", demangle(msg)),
        location: None,
        notes: vec!["the shader was rejected instead of crashing; please report it".into()],
    }
}

/// naga's parse messages, reworded where they would confuse a GLSL 1.10 user.
fn parse_message(kind: &naga::front::glsl::ErrorKind) -> String {
    let s = kind.to_string();
    if let Some(rest) = s.strip_prefix("Unknown variable: ") {
        return format!("undeclared identifier `{rest}`");
    }
    if s.contains("Unknown function") {
        return format!("{s} (no function with this name takes these argument types)");
    }
    s
}

/// naga's validation messages speak of IR handles (`Function [0] 'main' is invalid: Expression
/// [14] is invalid: …`); keep the reason, say which function in a note, and reword the common
/// type errors the way a GLSL compiler reports them.
fn validation_message(raw: &str) -> (String, Vec<String>) {
    let mut notes = Vec::new();
    let mut rest = raw;
    if let Some(r) = rest.strip_prefix("Function [")
        && let Some((head, tail)) = r.split_once(" is invalid: ")
    {
        if let Some(name) = head.split('\'').nth(1) {
            notes.push(format!("in function `{}`", demangle(name)));
        }
        rest = tail;
    }
    // Drop `Expression [N] is invalid: ` and similar handle-only prefixes.
    while let Some(pos) = rest.find("] is invalid: ") {
        if !(rest[..pos].contains('[') && rest[..pos].len() < 40) {
            break;
        }
        rest = &rest[pos + "] is invalid: ".len()..];
    }
    let msg = if rest.contains("doesn't match the type stored in") {
        "type mismatch: the value does not have the type of the variable it is assigned to"
            .to_string()
    } else if rest.contains("Initializer doesn't match the variable type") {
        "type mismatch: the initialiser does not have the declared type".to_string()
    } else if rest.contains("does not match the declared return type")
        || rest.contains("The `return` value")
    {
        "type mismatch: the returned value does not have the function's return type".to_string()
    } else if rest.contains("has not been processed yet") {
        notes.push("naga orders functions by first use and fails on some prototype chains (gfx-rs/naga#2225)".into());
        "internal compiler error: function call order not supported".to_string()
    } else {
        rest.to_string()
    };
    (msg, notes)
}
