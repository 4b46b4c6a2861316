//! Diagnostics: collection and rendering.
//!
//! The primary format is the one compiler users grep for and editors parse:
//!
//! ```text
//! In file included from shader.sl:3:
//! lib.h:2:5: error: expected ';'
//!     2 |     x = 1
//!       |          ^ here
//! ```
//!
//! It is rendered here (over codespan-reporting's [`Files`] abstraction, which
//! [`SourceMap`] implements) because codespan's own "rich" layout puts the
//! location on a second line.

use crate::source::{floor_char_boundary, SourceMap};
use crate::span::{FileId, Span};
#[cfg(test)]
use codespan_reporting::diagnostic as cs;
use std::fmt::Write as _;

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Severity {
    Warning,
    Error,
}

impl Severity {
    fn as_str(self) -> &'static str {
        match self {
            Severity::Warning => "warning",
            Severity::Error => "error",
        }
    }
}

/// One report: a located message, an optional text under the caret, located
/// follow-up notes ("previous definition is here") and free-text notes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagnostic {
    pub severity: Severity,
    pub message: String,
    pub span: Span,
    /// Printed after the carets of the primary span.
    pub label: Option<String>,
    /// Located notes, each rendered with its own source snippet.
    pub related: Vec<(Span, String)>,
    /// Unlocated notes, rendered as `= note: ...` lines.
    pub notes: Vec<String>,
}

impl Diagnostic {
    pub fn new(severity: Severity, span: Span, message: impl Into<String>) -> Self {
        Diagnostic {
            severity,
            message: message.into(),
            span,
            label: None,
            related: Vec::new(),
            notes: Vec::new(),
        }
    }

    pub fn error(span: Span, message: impl Into<String>) -> Self {
        Self::new(Severity::Error, span, message)
    }

    pub fn warning(span: Span, message: impl Into<String>) -> Self {
        Self::new(Severity::Warning, span, message)
    }

    pub fn with_label(mut self, label: impl Into<String>) -> Self {
        self.label = Some(label.into());
        self
    }

    pub fn with_related(mut self, span: Span, message: impl Into<String>) -> Self {
        self.related.push((span, message.into()));
        self
    }

    pub fn with_note(mut self, note: impl Into<String>) -> Self {
        self.notes.push(note.into());
        self
    }

    /// Converts to codespan-reporting's diagnostic for its rich renderer
    /// (the tests check that both renderings agree on locations).
    #[cfg(test)]
    pub fn to_codespan(&self) -> cs::Diagnostic<FileId> {
        let sev = match self.severity {
            Severity::Warning => cs::Severity::Warning,
            Severity::Error => cs::Severity::Error,
        };
        let mut primary = cs::Label::primary(self.span.file, self.span.range());
        if let Some(l) = &self.label {
            primary = primary.with_message(l);
        }
        let mut labels = vec![primary];
        labels.extend(
            self.related
                .iter()
                .map(|(s, m)| cs::Label::secondary(s.file, s.range()).with_message(m)),
        );
        cs::Diagnostic::new(sev)
            .with_message(&self.message)
            .with_labels(labels)
            .with_notes(self.notes.clone())
    }

    /// Renders in `file:line:col: severity: message` form with source
    /// snippets; never fails, whatever the spans (stale or out of range
    /// spans are clamped to the file).
    pub fn render(&self, sources: &SourceMap) -> String {
        let mut out = String::new();
        render_include_chain(&mut out, sources, self.span.file);
        render_located(
            &mut out,
            sources,
            self.span,
            self.severity.as_str(),
            &self.message,
            self.label.as_deref(),
        );
        for (span, msg) in &self.related {
            render_located(&mut out, sources, *span, "note", msg, None);
        }
        for note in &self.notes {
            let _ = writeln!(out, "  = note: {note}");
        }
        out
    }
}

fn render_include_chain(out: &mut String, sources: &SourceMap, file: FileId) {
    let mut chain = Vec::new();
    let mut cur = sources.get(file).and_then(|f| f.included_from);
    // The chain is finite because each file is added after its includer,
    // but bound the walk anyway in case of a corrupted map.
    while let Some(site) = cur {
        if chain.len() > 256 {
            break;
        }
        chain.push(site);
        cur = sources.get(site.file).and_then(|f| f.included_from);
    }
    for (i, site) in chain.iter().enumerate() {
        let lc = sources.line_col(site.file, site.start as usize);
        let lead = if i == 0 {
            "In file included from"
        } else {
            "                 from"
        };
        let end = if i + 1 == chain.len() { ':' } else { ',' };
        let _ = writeln!(out, "{lead} {}:{}{end}", sources.name(site.file), lc.line);
    }
}

fn render_located(
    out: &mut String,
    sources: &SourceMap,
    span: Span,
    severity: &str,
    message: &str,
    label: Option<&str>,
) {
    let text = sources.text(span.file);
    let start = floor_char_boundary(text, span.start as usize);
    let end = floor_char_boundary(text, (span.end as usize).max(start));
    let lc = sources.line_col(span.file, start);
    let _ = writeln!(
        out,
        "{}:{}:{}: {severity}: {message}",
        sources.name(span.file),
        lc.line,
        lc.col
    );
    if sources.get(span.file).is_none() {
        return;
    }
    let line_idx = lc.line - 1;
    let range = sources.line_text_range(span.file, line_idx);
    let line = &text[range.clone()];
    let gutter = lc.line.to_string().len().max(4) + 1;
    let _ = writeln!(out, "{:>gutter$} | {}", lc.line, line.trim_end());
    // Keep tabs from the source line in the padding so the caret lines up
    // in any terminal's tab width.
    let prefix_end = start.clamp(range.start, range.end) - range.start;
    let pad: String = line[..prefix_end]
        .chars()
        .map(|c| if c == '\t' { '\t' } else { ' ' })
        .collect();
    // Underline to the end of the span or of the line, whichever is first;
    // an empty span (end of file, missing token) still gets one caret.
    let under_end = end.min(range.end).max(start);
    let width = text
        .get(start..under_end)
        .map_or(0, |s| s.chars().count())
        .max(1);
    let mut marks = String::from("^");
    marks.extend(std::iter::repeat_n('~', width - 1));
    let _ = write!(out, "{:>gutter$} | {pad}{marks}", "");
    if let Some(l) = label {
        let _ = write!(out, " {l}");
    }
    out.push('\n');
}

/// An ordered collection of diagnostics produced by one compilation.
#[derive(Clone, Debug, Default)]
pub struct Diagnostics {
    items: Vec<Diagnostic>,
}

impl Diagnostics {
    pub fn new() -> Self {
        Self::default()
    }

    pub fn push(&mut self, d: Diagnostic) {
        self.items.push(d);
    }

    pub fn error(&mut self, span: Span, message: impl Into<String>) {
        self.push(Diagnostic::error(span, message));
    }

    pub fn extend(&mut self, other: Diagnostics) {
        self.items.extend(other.items);
    }

    #[cfg(test)]
    pub fn iter(&self) -> impl Iterator<Item = &Diagnostic> {
        self.items.iter()
    }

    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }

    pub fn error_count(&self) -> usize {
        self.items
            .iter()
            .filter(|d| d.severity == Severity::Error)
            .count()
    }

    pub fn has_errors(&self) -> bool {
        self.error_count() > 0
    }

    /// Orders reports by file and position so that phases that run one after
    /// the other (preprocessor, parser) still read top to bottom. Stable, so
    /// reports at the same place keep their emission order.
    pub fn sort(&mut self) {
        self.items.sort_by_key(|d| (d.span.file, d.span.start));
    }

    /// Renders all diagnostics, then a summary line when there are errors
    /// or warnings.
    pub fn render(&self, sources: &SourceMap) -> String {
        let mut out = String::new();
        for d in &self.items {
            out.push_str(&d.render(sources));
        }
        let errors = self.error_count();
        let warnings = self
            .items
            .iter()
            .filter(|d| d.severity == Severity::Warning)
            .count();
        if errors + warnings > 0 {
            let plural = |n: usize, w: &str| format!("{n} {w}{}", if n == 1 { "" } else { "s" });
            let mut parts = Vec::new();
            if errors > 0 {
                parts.push(plural(errors, "error"));
            }
            if warnings > 0 {
                parts.push(plural(warnings, "warning"));
            }
            let _ = writeln!(out, "{} generated.", parts.join(" and "));
        }
        out
    }
}

impl IntoIterator for Diagnostics {
    type Item = Diagnostic;
    type IntoIter = std::vec::IntoIter<Diagnostic>;
    fn into_iter(self) -> Self::IntoIter {
        self.items.into_iter()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn map(text: &str) -> (SourceMap, FileId) {
        let mut sm = SourceMap::new();
        let f = sm.add("shader.sl", text);
        (sm, f)
    }

    #[test]
    fn renders_location_line_and_caret() {
        let (sm, f) = map("surface s() {\n    x = 1\n}\n");
        let d = Diagnostic::error(Span::new(f, 18, 19), "undeclared variable 'x'")
            .with_label("not found");
        assert_eq!(
            d.render(&sm),
            "shader.sl:2:5: error: undeclared variable 'x'\n    2 |     x = 1\n      |     ^ not found\n"
        );
    }

    #[test]
    fn underlines_whole_span_and_keeps_tabs() {
        let (sm, f) = map("\tfoo(bar);\n");
        let d = Diagnostic::warning(Span::new(f, 5, 8), "unused");
        assert_eq!(
            d.render(&sm),
            "shader.sl:1:6: warning: unused\n    1 | \tfoo(bar);\n      | \t    ^~~\n"
        );
    }

    #[test]
    fn multi_line_span_underlines_first_line_only() {
        let (sm, f) = map("a = b +\n  c;\n");
        let d = Diagnostic::error(Span::new(f, 4, 11), "bad");
        assert_eq!(
            d.render(&sm),
            "shader.sl:1:5: error: bad\n    1 | a = b +\n      |     ^~~\n"
        );
    }

    #[test]
    fn empty_span_at_eof_gets_one_caret() {
        let (sm, f) = map("x");
        let d = Diagnostic::error(Span::new(f, 1, 1), "unexpected end of file");
        assert_eq!(
            d.render(&sm),
            "shader.sl:1:2: error: unexpected end of file\n    1 | x\n      |  ^\n"
        );
    }

    #[test]
    fn out_of_range_span_is_clamped() {
        let (sm, f) = map("é\n");
        let d = Diagnostic::error(Span::new(f, 1, 500), "x");
        let r = d.render(&sm);
        assert!(r.starts_with("shader.sl:1:1: error: x\n"), "{r}");
    }

    #[test]
    fn include_chain_and_notes() {
        let mut sm = SourceMap::new();
        let main = sm.add("main.sl", "#include \"a.h\"\n");
        let a = sm.add_included("a.h", "#include \"b.h\"\n", Some(Span::new(main, 0, 14)));
        let b = sm.add_included("b.h", "oops\n", Some(Span::new(a, 0, 14)));
        let d = Diagnostic::error(Span::new(b, 0, 4), "bad token")
            .with_related(Span::new(main, 10, 13), "see here")
            .with_note("try again");
        assert_eq!(
            d.render(&sm),
            "In file included from a.h:1,\n                 from main.sl:1:\n\
             b.h:1:1: error: bad token\n    1 | oops\n      | ^~~~\n\
             main.sl:1:11: note: see here\n    1 | #include \"a.h\"\n      |           ^~~\n\
             \x20 = note: try again\n"
        );
    }

    #[test]
    fn summary_line() {
        let (sm, f) = map("x\n");
        let mut ds = Diagnostics::new();
        ds.error(Span::new(f, 0, 1), "e1");
        ds.push(Diagnostic::warning(Span::new(f, 0, 1), "w1"));
        ds.error(Span::new(f, 0, 1), "e2");
        assert!(ds
            .render(&sm)
            .ends_with("2 errors and 1 warning generated.\n"));
        assert_eq!(ds.error_count(), 2);
    }

    #[test]
    fn codespan_conversion_renders() {
        use codespan_reporting::term;
        let (sm, f) = map("abc\n");
        let d = Diagnostic::error(Span::new(f, 0, 3), "msg").with_label("lbl");
        let mut s = String::new();
        term::emit_to_string(&mut s, &term::Config::default(), &sm, &d.to_codespan()).unwrap();
        assert!(
            s.contains("error: msg") && s.contains("shader.sl:1:1"),
            "{s}"
        );
    }
}
