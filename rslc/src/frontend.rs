//! The front-end driver: source text to AST, with all diagnostics.

use crate::ast::TranslationUnit;
use crate::diag::Diagnostics;
use crate::parser;
use crate::pp::{self, Loader, Options};
use crate::source::SourceMap;
use crate::span::{FileId, Span};

/// The result of running the front end over one file.
#[derive(Debug)]
pub struct Parsed {
    pub file: FileId,
    pub unit: TranslationUnit,
}

/// Preprocesses and parses `text`, registered in `sources` as `name`.
/// Diagnostics are appended to `diags` in source order. Never panics.
pub fn parse_source(
    name: &str,
    text: &str,
    opts: &Options,
    loader: &dyn Loader,
    sources: &mut SourceMap,
    diags: &mut Diagnostics,
) -> Parsed {
    let file = sources.add(name, text);
    let mut local = Diagnostics::new();
    let pp_out = pp::preprocess(sources, file, opts, loader, &mut local);
    let len = sources.text(file).len();
    let eof = Span::new(file, len, len);
    let (mut unit, errors) = parser::parse(&pp_out, sources, eof);
    crate::ast::number_exprs(&mut unit);
    for e in errors {
        local.push(e);
    }
    local.sort();
    diags.extend(local);
    Parsed { file, unit }
}

/// Reads `path` through `loader` and runs [`parse_source`]; `None` (with
/// an error reported) when the file cannot be read.
pub fn parse_file(
    path: &str,
    opts: &Options,
    loader: &dyn Loader,
    sources: &mut SourceMap,
    diags: &mut Diagnostics,
) -> Option<Parsed> {
    match loader.load(std::path::Path::new(path)) {
        Some(text) => Some(parse_source(path, &text, opts, loader, sources, diags)),
        None => {
            // There is no location to point at; attribute it to an empty
            // pseudo-file named after the path so the message still reads
            // `path:1:1: error: ...`.
            let f = sources.add(path, "");
            diags.error(Span::new(f, 0, 0), format!("cannot read '{path}'"));
            None
        }
    }
}
