//! The parser: preprocessed tokens to a spanned [`ast`](crate::ast).
//!
//! chumsky runs over the bare token kinds (`&[Tok]`), so its spans are
//! token index ranges. [`Spans`] maps them back to source [`Span`]s; doing
//! it this way lets tokens come from several files (includes) without
//! chumsky having to understand cross-file spans.

mod expr;
mod stmt;

use crate::ast::TranslationUnit;
use crate::diag::Diagnostic;
use crate::pp::PpOutput;
use crate::source::SourceMap;
use crate::span::Span;
use crate::token::Tok;
use chumsky::error::{RichPattern, RichReason};
use chumsky::prelude::*;

type In<'a> = &'a [Tok];
type Extra<'a> = extra::Err<Rich<'a, Tok>>;

/// Token index ranges to source spans.
#[derive(Clone, Copy)]
struct Spans<'a> {
    spans: &'a [Span],
    eof: Span,
}

impl Spans<'_> {
    fn get(&self, s: SimpleSpan) -> Span {
        let Some(first) = self.spans.get(s.start) else {
            return self.eof;
        };
        if s.end <= s.start {
            return first.shrink_to_start();
        }
        let last = self.spans.get(s.end - 1).copied().unwrap_or(*first);
        first.to(last)
    }
}

/// Runs `p` with at least 256 KiB of stack left, growing it on the heap
/// when needed. chumsky grows the stack at each `recursive` too, but with
/// a 64 KiB red zone that one level of this grammar can exceed in debug
/// builds; statement chains (`while (1) while (1) ...`) are as deep as the
/// input is long.
fn grow_stack<'a, O, P>(p: P) -> impl Parser<'a, In<'a>, O, Extra<'a>> + Clone
where
    P: Parser<'a, In<'a>, O, Extra<'a>> + Clone,
{
    custom(move |inp| stacker::maybe_grow(256 * 1024, 4 * 1024 * 1024, || inp.parse(&p)))
}

/// Deepest bracket nesting accepted (clang's default limit too).
const MAX_BRACKET_DEPTH: usize = 256;
/// Most operators in one statement. Every later pass (checker, dumper,
/// even dropping the tree) recurses over expression depth, and a chain of
/// N operators is N deep; the limit keeps all of them well inside a
/// thread's default stack for any input.
const MAX_OPERATORS_PER_STATEMENT: usize = 1024;

/// Rejects inputs nested beyond what the recursive passes can take.
fn nesting_guard(tokens: &[crate::token::Token]) -> Option<Diagnostic> {
    let mut depth = 0usize;
    let mut ops = 0usize;
    for t in tokens {
        match t.tok {
            Tok::LParen | Tok::LBracket | Tok::LBrace => depth += 1,
            Tok::RParen | Tok::RBracket | Tok::RBrace => depth = depth.saturating_sub(1),
            _ => {}
        }
        if depth > MAX_BRACKET_DEPTH {
            return Some(Diagnostic::error(
                t.span,
                format!("brackets nested more than {MAX_BRACKET_DEPTH} deep"),
            ));
        }
        use Tok::*;
        match t.tok {
            Semi | LBrace | RBrace => ops = 0,
            // Operators and typecasts each add a level to an expression.
            Plus | Minus | Star | Slash | Caret | Bang | Dot | Assign | PlusAssign
            | MinusAssign | StarAssign | SlashAssign | EqEq | NotEq | Lt | Le | Gt | Ge
            | AndAnd | OrOr | Question | Float | Color | Point | Vector | Normal | Matrix
            | String => ops += 1,
            _ => {}
        }
        if ops > MAX_OPERATORS_PER_STATEMENT {
            return Some(Diagnostic::error(
                t.span,
                format!("statement has more than {MAX_OPERATORS_PER_STATEMENT} operators"),
            ));
        }
    }
    None
}

/// Parses a preprocessed token stream. Always returns a tree (with
/// `Error` nodes where recovery happened) plus the syntax errors.
pub fn parse(pp: &PpOutput, sources: &SourceMap, eof: Span) -> (TranslationUnit, Vec<Diagnostic>) {
    if let Some(d) = nesting_guard(&pp.tokens) {
        return (TranslationUnit { items: Vec::new() }, vec![d]);
    }
    let kinds: Vec<Tok> = pp.tokens.iter().map(|t| t.tok.clone()).collect();
    let spans: Vec<Span> = pp.tokens.iter().map(|t| t.span).collect();
    let sp = Spans { spans: &spans, eof };
    let (tu, errors) = stmt::translation_unit(sp)
        .parse(kinds.as_slice())
        .into_output_errors();
    let diags = errors
        .into_iter()
        .map(|e| convert(e, pp, sources, sp))
        .collect();
    (tu.unwrap_or(TranslationUnit { items: Vec::new() }), diags)
}

fn pattern(p: &RichPattern<'_, Tok>) -> String {
    match p {
        RichPattern::Token(t) => t.to_string(),
        RichPattern::Label(l) => l.to_string(),
        RichPattern::Identifier(s) => format!("'{s}'"),
        RichPattern::Any => "any token".into(),
        RichPattern::SomethingElse => "something else".into(),
        RichPattern::EndOfInput => "end of file".into(),
    }
}

fn convert(e: Rich<'_, Tok>, pp: &PpOutput, sources: &SourceMap, sp: Spans<'_>) -> Diagnostic {
    let at = e.span().start;
    let mut span = sp.get(*e.span());
    let message = match e.reason() {
        RichReason::Custom(m) => m.clone(),
        RichReason::ExpectedFound { expected, found } => {
            let found_text = found
                .as_deref()
                .map_or_else(|| "end of file".to_string(), Tok::to_string);
            let mut exp: Vec<String> = expected
                .iter()
                .filter(|p| !matches!(p, RichPattern::SomethingElse | RichPattern::Any))
                .map(pattern)
                .collect();
            exp.sort();
            exp.dedup();
            // A typecast can start an expression, but "expected expression
            // or type" only confuses.
            if exp.iter().any(|x| x == "expression") {
                exp.retain(|x| x != "type");
            }
            // A missing ';' is best reported after the previous token, the
            // way C compilers do: the next token is often on another line.
            if exp.iter().any(|x| x == "';'") && at > 0 {
                if let Some(prev) = pp.tokens.get(at - 1) {
                    let next_line = found.is_none()
                        || sources
                            .line_col(prev.span.file, prev.span.end as usize)
                            .line
                            != sources.line_col(span.file, span.start as usize).line
                        || prev.span.file != span.file;
                    if next_line {
                        span = prev.span.shrink_to_end();
                    }
                }
            }
            match exp.len() {
                0 => format!("unexpected {found_text}"),
                // Long lists read badly; a missing terminator or closing
                // delimiter is what users need to hear about.
                n if n > 5 => match ["';'", "')'", "']'"]
                    .iter()
                    .find(|d| exp.iter().any(|x| x == *d))
                {
                    Some(d) => format!("expected {d}, found {found_text}"),
                    None => format!("unexpected {found_text}"),
                },
                _ => format!("expected {}, found {found_text}", join_or(&exp)),
            }
        }
    };
    let expn = pp.tokens.get(at).and_then(|t| t.expn);
    pp.explain(Diagnostic::error(span, message), expn)
}

fn join_or(items: &[String]) -> String {
    match items {
        [] => String::new(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} or {last}", init.join(", ")),
    }
}

#[cfg(test)]
mod tests;
