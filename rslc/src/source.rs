//! The set of source files of one compilation.
//!
//! Files are appended as the preprocessor opens them and are never removed,
//! so a [`FileId`] stays valid for the whole run. Each file remembers the
//! `#include` directive that opened it so diagnostics can print the
//! "In file included from" chain the way C compilers do.

use crate::span::{FileId, Span};
use codespan_reporting::files::{Error as FilesError, Files};
use std::ops::Range;

/// One source text with its precomputed line table.
#[derive(Debug)]
pub struct SourceFile {
    /// The name shown in diagnostics (the path as given or as resolved).
    pub name: String,
    pub text: String,
    /// Byte offset of the first character of every line.
    line_starts: Vec<usize>,
    /// The `#include` directive that opened this file, if any.
    pub included_from: Option<Span>,
}

/// 1-based line and column (column counted in characters, as editors do).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LineCol {
    pub line: usize,
    pub col: usize,
}

/// All files of a compilation.
#[derive(Debug, Default)]
pub struct SourceMap {
    files: Vec<SourceFile>,
}

impl SourceMap {
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a file. Texts longer than `u32::MAX` bytes are truncated because
    /// spans store 32-bit offsets; no shader comes near that.
    pub fn add(&mut self, name: impl Into<String>, text: impl Into<String>) -> FileId {
        self.add_included(name, text, None)
    }

    pub fn add_included(
        &mut self,
        name: impl Into<String>,
        text: impl Into<String>,
        included_from: Option<Span>,
    ) -> FileId {
        let mut text = text.into();
        if text.len() > u32::MAX as usize {
            let mut cut = u32::MAX as usize;
            while !text.is_char_boundary(cut) {
                cut -= 1;
            }
            text.truncate(cut);
        }
        let line_starts = codespan_reporting::files::line_starts(&text).collect();
        let id = FileId(u32::try_from(self.files.len()).unwrap_or(u32::MAX));
        self.files.push(SourceFile {
            name: name.into(),
            text,
            line_starts,
            included_from,
        });
        id
    }

    pub fn get(&self, id: FileId) -> Option<&SourceFile> {
        self.files.get(id.0 as usize)
    }

    pub fn text(&self, id: FileId) -> &str {
        self.get(id).map_or("", |f| f.text.as_str())
    }

    pub fn name(&self, id: FileId) -> &str {
        self.get(id).map_or("<unknown>", |f| f.name.as_str())
    }

    pub fn len(&self) -> usize {
        self.files.len()
    }

    /// 0-based index of the line containing `byte`.
    pub fn line_index_of(&self, id: FileId, byte: usize) -> usize {
        let Some(f) = self.get(id) else { return 0 };
        match f.line_starts.binary_search(&byte) {
            Ok(i) => i,
            Err(i) => i.saturating_sub(1),
        }
    }

    /// Byte range of line `line` (0-based) without its line terminator.
    pub fn line_text_range(&self, id: FileId, line: usize) -> Range<usize> {
        let Some(f) = self.get(id) else { return 0..0 };
        let start = f.line_starts.get(line).copied().unwrap_or(f.text.len());
        let mut end = f.line_starts.get(line + 1).copied().unwrap_or(f.text.len());
        let bytes = f.text.as_bytes();
        while end > start && matches!(bytes[end - 1], b'\n' | b'\r') {
            end -= 1;
        }
        start..end
    }

    /// Line and column of a byte offset; offsets past the end or inside a
    /// UTF-8 sequence are clamped rather than rejected.
    pub fn line_col(&self, id: FileId, byte: usize) -> LineCol {
        let text = self.text(id);
        let byte = floor_char_boundary(text, byte.min(text.len()));
        let line = self.line_index_of(id, byte);
        let start = self
            .get(id)
            .and_then(|f| f.line_starts.get(line).copied())
            .unwrap_or(0);
        let col = text.get(start..byte).map_or(0, |s| s.chars().count()) + 1;
        LineCol {
            line: line + 1,
            col,
        }
    }
}

/// Largest char boundary `<= i` (stable replacement for the unstable std fn).
pub(crate) fn floor_char_boundary(s: &str, mut i: usize) -> usize {
    if i >= s.len() {
        return s.len();
    }
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// Lets codespan-reporting's renderers read our files directly.
impl<'a> Files<'a> for SourceMap {
    type FileId = FileId;
    type Name = &'a str;
    type Source = &'a str;

    fn name(&'a self, id: FileId) -> Result<&'a str, FilesError> {
        self.get(id)
            .map(|f| f.name.as_str())
            .ok_or(FilesError::FileMissing)
    }

    fn source(&'a self, id: FileId) -> Result<&'a str, FilesError> {
        self.get(id)
            .map(|f| f.text.as_str())
            .ok_or(FilesError::FileMissing)
    }

    fn line_index(&'a self, id: FileId, byte_index: usize) -> Result<usize, FilesError> {
        self.get(id).ok_or(FilesError::FileMissing)?;
        Ok(self.line_index_of(id, byte_index))
    }

    fn line_range(&'a self, id: FileId, line_index: usize) -> Result<Range<usize>, FilesError> {
        let f = self.get(id).ok_or(FilesError::FileMissing)?;
        let start = *f
            .line_starts
            .get(line_index)
            .ok_or(FilesError::LineTooLarge {
                given: line_index,
                max: f.line_starts.len().saturating_sub(1),
            })?;
        let end = f
            .line_starts
            .get(line_index + 1)
            .copied()
            .unwrap_or(f.text.len());
        Ok(start..end)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_col_basic() {
        let mut sm = SourceMap::new();
        let f = sm.add("a.sl", "ab\ncdé\n\nx");
        assert_eq!(sm.line_col(f, 0), LineCol { line: 1, col: 1 });
        assert_eq!(sm.line_col(f, 4), LineCol { line: 2, col: 2 });
        // 'é' is two bytes; the column after it counts one character.
        assert_eq!(sm.line_col(f, 7), LineCol { line: 2, col: 4 });
        assert_eq!(sm.line_col(f, 9), LineCol { line: 4, col: 1 });
        assert_eq!(sm.line_col(f, 999), LineCol { line: 4, col: 2 });
        assert_eq!(sm.line_text_range(f, 1), 3..7);
    }

    #[test]
    fn crlf_line_text() {
        let mut sm = SourceMap::new();
        let f = sm.add("a.sl", "ab\r\ncd");
        assert_eq!(&sm.text(f)[sm.line_text_range(f, 0)], "ab");
    }
}
