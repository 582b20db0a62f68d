//! Diagnostics that point into the user's own sources.

/// How bad a diagnostic is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Severity {
    Warning,
    Error,
}

/// A position in a user's source unit (1-based line and column, column in characters).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct SourceLocation {
    /// The unit's [`crate::SourceUnit::name`].
    pub unit: String,
    pub line: u32,
    pub column: u32,
}

/// One message. `location` is `None` only for program-wide link messages that have no place
/// (e.g. "no `main` in the vertex stage").
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagnostic {
    pub severity: Severity,
    pub message: String,
    pub location: Option<SourceLocation>,
    /// Extra lines (notes: "the vertex stage declares it here", "in expansion of macro …").
    pub notes: Vec<String>,
}

/// All the diagnostics of a failed compile or link (errors first-to-last, warnings included).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Diagnostics {
    pub items: Vec<Diagnostic>,
}

impl std::fmt::Display for Diagnostics {
    /// The `gnu` form, one line per diagnostic: `unit:line:col: error: message`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        for d in &self.items {
            let sev = match d.severity {
                Severity::Warning => "warning",
                Severity::Error => "error",
            };
            match &d.location {
                Some(l) => writeln!(
                    f,
                    "{}:{}:{}: {sev}: {}",
                    l.unit, l.line, l.column, d.message
                )?,
                None => writeln!(f, "{sev}: {}", d.message)?,
            }
        }
        Ok(())
    }
}

impl std::error::Error for Diagnostics {}
