//! Source locations.
//!
//! Every token and AST node carries a [`Span`]: a byte range inside one file
//! of the [`SourceMap`](crate::source::SourceMap). Spans always point into
//! text the user wrote (macro bodies are attributed to the invocation site by
//! the preprocessor), so diagnostics can quote real source lines.

/// Index of a file in the [`SourceMap`](crate::source::SourceMap).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub struct FileId(pub u32);

/// A half-open byte range `start..end` in one file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub struct Span {
    pub file: FileId,
    pub start: u32,
    pub end: u32,
}

impl Span {
    pub fn new(file: FileId, start: usize, end: usize) -> Span {
        // Files are capped well below 4 GiB by the source map, so the
        // narrowing is lossless; saturate anyway rather than wrap.
        let clamp = |v: usize| u32::try_from(v).unwrap_or(u32::MAX);
        let (start, end) = (clamp(start), clamp(end));
        Span {
            file,
            start,
            end: end.max(start),
        }
    }

    /// The smallest span covering both. Spans from different files cannot
    /// be merged meaningfully (a construct whose tokens come from two files
    /// via `#include`); the first one wins so the report still points at
    /// where the construct began.
    pub fn to(self, other: Span) -> Span {
        if self.file != other.file {
            return self;
        }
        Span {
            file: self.file,
            start: self.start.min(other.start),
            end: self.end.max(other.end),
        }
    }

    /// Empty span at the start of `self`.
    pub fn shrink_to_start(self) -> Span {
        Span {
            end: self.start,
            ..self
        }
    }

    /// Empty span at the end of `self`.
    pub fn shrink_to_end(self) -> Span {
        Span {
            start: self.end,
            ..self
        }
    }

    #[cfg(test)]
    pub fn range(self) -> std::ops::Range<usize> {
        self.start as usize..self.end as usize
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn merge_same_file() {
        let a = Span::new(FileId(0), 3, 5);
        let b = Span::new(FileId(0), 10, 12);
        assert_eq!(a.to(b), Span::new(FileId(0), 3, 12));
        assert_eq!(b.to(a), Span::new(FileId(0), 3, 12));
    }

    #[test]
    fn merge_across_files_keeps_first() {
        let a = Span::new(FileId(0), 3, 5);
        let b = Span::new(FileId(1), 10, 12);
        assert_eq!(a.to(b), a);
    }

    #[test]
    fn inverted_range_is_normalised() {
        let s = Span::new(FileId(0), 9, 2);
        assert_eq!((s.start, s.end), (9, 9));
    }
}
