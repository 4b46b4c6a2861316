//! Macro definitions: parsing `#define` lines and substituting bodies.
//!
//! Expansion follows the C model (Prosser's algorithm) in simplified form:
//! every token carries a *hide set* of macro names it was produced by, and a
//! name in its own hide set is not expanded again. That is what makes
//! self-referential macros terminate; the preprocessor additionally warns
//! about them, because in shader code they are almost always a mistake.

use crate::diag::Diagnostic;
use crate::span::Span;
use crate::token::{Sym, Tok, Token};
use std::rc::Rc;

/// Names of the macros a token was produced by.
#[derive(Clone, Debug, Default)]
pub struct HideSet(Option<Rc<Vec<Sym>>>);

impl HideSet {
    pub fn contains(&self, name: &str) -> bool {
        self.0
            .as_ref()
            .is_some_and(|v| v.iter().any(|s| &**s == name))
    }

    pub fn with(&self, name: &Sym) -> HideSet {
        if self.contains(name) {
            return self.clone();
        }
        let mut v = self.0.as_ref().map_or_else(Vec::new, |v| (**v).clone());
        v.push(name.clone());
        HideSet(Some(Rc::new(v)))
    }

    pub fn union(&self, other: &HideSet) -> HideSet {
        match (&self.0, &other.0) {
            (None, _) => other.clone(),
            (_, None) => self.clone(),
            (Some(_), Some(o)) => o.iter().fold(self.clone(), |acc, n| acc.with(n)),
        }
    }
}

/// A token in flight through the expander.
#[derive(Clone, Debug)]
pub struct PTok {
    pub t: Token,
    pub hide: HideSet,
}

impl PTok {
    pub fn new(t: Token) -> Self {
        PTok {
            t,
            hide: HideSet::default(),
        }
    }
}

#[derive(Debug)]
pub struct Macro {
    pub name: Sym,
    /// `None` for object-like macros.
    pub params: Option<Vec<Sym>>,
    pub body: Vec<Token>,
    /// The macro name in its `#define`, for "previous definition" notes.
    pub def_span: Span,
}

impl Macro {
    /// Token-wise equality of definitions (C allows identical redefinition).
    pub fn same_definition(&self, other: &Macro) -> bool {
        self.params == other.params
            && self.body.len() == other.body.len()
            && self
                .body
                .iter()
                .zip(&other.body)
                .all(|(a, b)| a.tok == b.tok)
    }

    fn param_index(&self, t: &Tok) -> Option<usize> {
        let name = t.ident_text()?;
        self.params.as_ref()?.iter().position(|p| &**p == name)
    }
}

/// Parses the tokens of a `#define` after the directive name. `line` must
/// not be empty (the caller reports a missing name).
pub fn parse_define(line: &[Token], diags: &mut Vec<Diagnostic>) -> Option<Macro> {
    let name_tok = line.first()?;
    let Some(name) = name_tok.tok.ident_text() else {
        diags.push(Diagnostic::error(
            name_tok.span,
            "macro names must be identifiers",
        ));
        return None;
    };
    if name == "defined" {
        diags.push(Diagnostic::error(
            name_tok.span,
            "'defined' cannot be used as a macro name",
        ));
        return None;
    }
    let name: Sym = name.into();
    let mut rest = &line[1..];
    // Function-like only when '(' touches the name: `#define f (x)` is an
    // object-like macro whose body starts with a parenthesis.
    let mut params = None;
    if let Some(lp) = rest.first() {
        if lp.tok == Tok::LParen
            && lp.span.file == name_tok.span.file
            && lp.span.start == name_tok.span.end
        {
            let mut ps: Vec<Sym> = Vec::new();
            let mut i = 1;
            let mut expect_name = true;
            loop {
                let Some(t) = rest.get(i) else {
                    diags.push(Diagnostic::error(
                        lp.span,
                        "missing ')' in macro parameter list",
                    ));
                    return None;
                };
                match (&t.tok, expect_name) {
                    (Tok::RParen, _) if !expect_name || ps.is_empty() => break,
                    (Tok::Comma, false) => expect_name = true,
                    (tok, true) if tok.ident_text().is_some() => {
                        let p: Sym = tok.ident_text().unwrap_or_default().into();
                        if ps.contains(&p) {
                            diags.push(Diagnostic::error(
                                t.span,
                                format!("duplicate macro parameter '{p}'"),
                            ));
                            return None;
                        }
                        ps.push(p);
                        expect_name = false;
                    }
                    _ => {
                        diags.push(Diagnostic::error(
                            t.span,
                            format!("unexpected {} in macro parameter list", t.tok),
                        ));
                        return None;
                    }
                }
                i += 1;
            }
            rest = &rest[i + 1..];
            params = Some(ps);
        }
    }
    let body: Vec<Token> = rest
        .iter()
        .cloned()
        .map(|mut t| {
            t.line_start = false;
            t
        })
        .collect();
    let m = Macro {
        name,
        params,
        body,
        def_span: name_tok.span,
    };
    // Check the operators now so every use does not re-report them.
    if let Some(first) = m.body.first().filter(|t| t.tok == Tok::HashHash) {
        diags.push(Diagnostic::error(
            first.span,
            "'##' cannot appear at either end of a macro expansion",
        ));
        return None;
    }
    if let Some(last) = m.body.last().filter(|t| t.tok == Tok::HashHash) {
        diags.push(Diagnostic::error(
            last.span,
            "'##' cannot appear at either end of a macro expansion",
        ));
        return None;
    }
    if m.params.is_some() {
        for (i, t) in m.body.iter().enumerate() {
            if t.tok == Tok::Hash
                && m.body
                    .get(i + 1)
                    .and_then(|n| m.param_index(&n.tok))
                    .is_none()
            {
                diags.push(Diagnostic::error(
                    t.span,
                    "'#' is not followed by a macro parameter",
                ));
                return None;
            }
        }
    }
    Some(m)
}

/// One element of a substitution result; placemarkers stand for empty
/// arguments so that `a ## EMPTY ## b` pastes correctly (C11 6.10.3.3).
enum Item {
    Tok(PTok),
    Placemarker,
}

/// What the expander needs from its owner during substitution.
pub trait Expand {
    /// Fully macro-expands an argument in isolation.
    fn expand_arg(&mut self, arg: &[PTok]) -> Vec<PTok>;
    /// Reports a diagnostic.
    fn report(&mut self, d: Diagnostic);
}

/// Substitutes `args` into `m`'s body. Body tokens are re-homed to
/// `call_site` (so diagnostics point at the user's code) and marked with
/// `expn`; argument tokens keep their own locations.
pub fn substitute(
    m: &Macro,
    args: &[Vec<PTok>],
    call_site: Span,
    hide: &HideSet,
    expn: crate::token::ExpnId,
    cx: &mut dyn Expand,
) -> Vec<PTok> {
    let hide = hide.with(&m.name);
    let body_tok = |t: &Token| {
        let mut t = t.clone();
        t.span = call_site;
        t.expn = Some(expn);
        t.line_start = false;
        PTok {
            t,
            hide: hide.clone(),
        }
    };
    let mut out: Vec<Item> = Vec::new();
    let body = &m.body;
    let mut i = 0;
    while i < body.len() {
        let t = &body[i];
        let pasting = i > 0 && body[i - 1].tok == Tok::HashHash;
        let next_is_paste = body.get(i + 1).is_some_and(|n| n.tok == Tok::HashHash);
        // The operand of this step: a list of items.
        let mut operand: Vec<Item> = Vec::new();
        if t.tok == Tok::HashHash {
            i += 1;
            continue;
        } else if t.tok == Tok::Hash && m.params.is_some() {
            // Stringize; parse_define guaranteed a parameter follows.
            let idx = body
                .get(i + 1)
                .and_then(|n| m.param_index(&n.tok))
                .unwrap_or(0);
            let text = stringize(args.get(idx).map_or(&[][..], |a| a.as_slice()));
            let mut s = body_tok(t);
            s.t.tok = Tok::Str(text.into());
            operand.push(Item::Tok(s));
            i += 1;
        } else if let Some(idx) = m.param_index(&t.tok) {
            let arg = args.get(idx).map_or(&[][..], |a| a.as_slice());
            // Operands of ## are used unexpanded; others fully expanded.
            let toks = if pasting || next_is_paste {
                arg.to_vec()
            } else {
                cx.expand_arg(arg)
            };
            if toks.is_empty() {
                operand.push(Item::Placemarker);
            }
            operand.extend(toks.into_iter().map(|mut p| {
                p.hide = p.hide.union(&hide);
                Item::Tok(p)
            }));
        } else {
            operand.push(Item::Tok(body_tok(t)));
        }
        i += 1;
        if pasting {
            let lhs = out.pop();
            let mut rest = operand.into_iter();
            match (lhs, rest.next()) {
                (Some(Item::Tok(l)), Some(Item::Tok(r))) => {
                    match paste(&l, &r, cx) {
                        Some(p) => out.push(Item::Tok(p)),
                        // Keep both tokens so the parser sees something sensible.
                        None => out.extend([Item::Tok(l), Item::Tok(r)]),
                    }
                }
                (Some(Item::Placemarker) | None, Some(r)) => out.push(r),
                (Some(l), Some(Item::Placemarker) | None) => out.push(l),
                (None, None) => {}
            }
            out.extend(rest);
        } else {
            out.extend(operand);
        }
    }
    out.into_iter()
        .filter_map(|it| match it {
            Item::Tok(t) => Some(t),
            Item::Placemarker => None,
        })
        .collect()
}

/// Pastes two tokens; the result must lex as exactly one token.
fn paste(l: &PTok, r: &PTok, cx: &mut dyn Expand) -> Option<PTok> {
    let text = format!("{}{}", l.t.tok.spelling(), r.t.tok.spelling());
    let toks = crate::lexer::lex(l.t.span.file, &text);
    match toks.as_slice() {
        [one] if !matches!(one.tok, Tok::Error(_)) => {
            let mut p = l.clone();
            p.t.tok = one.tok.clone();
            p.hide = l.hide.union(&r.hide);
            Some(p)
        }
        _ => {
            cx.report(Diagnostic::error(
                l.t.span,
                format!(
                    "pasting \"{}\" and \"{}\" does not give a valid preprocessing token",
                    l.t.tok.spelling(),
                    r.t.tok.spelling()
                ),
            ));
            None
        }
    }
}

/// `#arg`: the argument's spelling with single spaces where the source had
/// whitespace.
fn stringize(arg: &[PTok]) -> String {
    let mut s = String::new();
    for (i, p) in arg.iter().enumerate() {
        if i > 0 {
            let prev = &arg[i - 1].t.span;
            let cur = &p.t.span;
            if prev.file != cur.file || prev.end != cur.start {
                s.push(' ');
            }
        }
        s.push_str(&p.t.tok.spelling());
    }
    s
}
