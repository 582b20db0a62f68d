//! Scene errors with a place: `file:line:column` in the scene file (or a file it names).

use std::fmt;
use std::ops::Range;
use std::path::{Path, PathBuf};

/// A 1-based position in a text file (column counted in characters, as editors do).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Location {
    pub file: PathBuf,
    pub line: u32,
    pub column: u32,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}:{}", self.file.display(), self.line, self.column)
    }
}

/// An error in a scene, a mesh, a texture or a uniform value.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SceneError {
    /// `None` when the error has no place in a text file (e.g. an unreadable scene file).
    pub location: Option<Location>,
    pub message: String,
    /// Extra lines, e.g. "the shader declares `uniform vec3 l;` at phong.vert:3".
    pub notes: Vec<String>,
}

impl SceneError {
    pub fn new(message: impl Into<String>) -> Self {
        SceneError {
            location: None,
            message: message.into(),
            notes: Vec::new(),
        }
    }

    pub fn at(location: Location, message: impl Into<String>) -> Self {
        SceneError {
            location: Some(location),
            message: message.into(),
            notes: Vec::new(),
        }
    }

    pub fn with_note(mut self, note: impl Into<String>) -> Self {
        self.notes.push(note.into());
        self
    }
}

impl fmt::Display for SceneError {
    /// The `gnu` form editors can jump to: `file:line:col: error: message`, then notes.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.location {
            Some(l) => write!(f, "{l}: error: {}", self.message)?,
            None => write!(f, "error: {}", self.message)?,
        }
        for n in &self.notes {
            write!(f, "\n  note: {n}")?;
        }
        Ok(())
    }
}

impl std::error::Error for SceneError {}

/// Maps byte offsets of one text to line and column.
#[derive(Clone, Debug)]
pub(crate) struct SourceMap {
    pub(crate) file: PathBuf,
    pub(crate) text: String,
    line_starts: Vec<usize>,
}

impl SourceMap {
    pub(crate) fn new(file: &Path, text: &str) -> Self {
        let mut line_starts = vec![0];
        line_starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        SourceMap {
            file: file.to_path_buf(),
            text: text.to_owned(),
            line_starts,
        }
    }

    /// The location of byte `offset` (clamped to the text).
    pub(crate) fn location(&self, offset: usize) -> Location {
        let offset = offset.min(self.text.len());
        let line = self.line_starts.partition_point(|&s| s <= offset) - 1;
        let start = self.line_starts[line];
        // Offsets from toml are on char boundaries; be safe if one is not.
        let column = self
            .text
            .get(start..offset)
            .map_or(offset - start, |s| s.chars().count());
        Location {
            file: self.file.clone(),
            line: line as u32 + 1,
            column: column as u32 + 1,
        }
    }

    pub(crate) fn error(&self, span: Range<usize>, message: impl Into<String>) -> SceneError {
        SceneError::at(self.location(span.start), message)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offsets_map_to_one_based_line_and_char_column() {
        let m = SourceMap::new(Path::new("s.toml"), "ab\né=1\n\nx");
        assert_eq!((m.location(0).line, m.location(0).column), (1, 1));
        assert_eq!((m.location(1).line, m.location(1).column), (1, 2));
        // 'é' is two bytes: '=' is byte 5, character column 2.
        assert_eq!((m.location(5).line, m.location(5).column), (2, 2));
        assert_eq!((m.location(8).line, m.location(8).column), (3, 1));
        assert_eq!((m.location(9).line, m.location(9).column), (4, 1));
        assert_eq!(m.location(99).line, 4);
        assert_eq!(m.location(3).to_string(), "s.toml:2:1");
    }
}
