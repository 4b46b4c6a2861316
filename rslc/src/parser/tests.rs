//! Parser unit tests: spans and error recovery (the grammar itself is
//! covered by the golden tests in `tests/in`).

use crate::ast::*;
use crate::diag::Diagnostics;
use crate::frontend::parse_source;
use crate::pp::{FsLoader, Options};
use crate::source::SourceMap;

fn parse(src: &str) -> (TranslationUnit, SourceMap, Diagnostics) {
    let mut sm = SourceMap::new();
    let mut diags = Diagnostics::new();
    let p = parse_source(
        "t.sl",
        src,
        &Options::default(),
        &FsLoader,
        &mut sm,
        &mut diags,
    );
    (p.unit, sm, diags)
}

/// The first statement of the first shader's body.
fn first_stmt(tu: &TranslationUnit) -> &Stmt {
    match &tu.items[0] {
        Item::Shader(s) => &s.body.stmts[0],
        Item::Function(f) => &f.body.stmts[0],
    }
}

fn text(sm: &SourceMap, span: crate::span::Span) -> &str {
    &sm.text(span.file)[span.range()]
}

#[test]
fn expression_spans_cover_operands() {
    let (tu, sm, d) = parse("surface s() { Ci = (a + b) * c; }");
    assert!(d.is_empty());
    let StmtKind::Expr(e) = &first_stmt(&tu).kind else {
        panic!("not an expression")
    };
    assert_eq!(text(&sm, e.span), "Ci = (a + b) * c");
    let ExprKind::Assign { value, .. } = &e.kind else {
        panic!("not an assignment")
    };
    assert_eq!(text(&sm, value.span), "(a + b) * c");
    let ExprKind::Binary { lhs, .. } = &value.kind else {
        panic!("not binary")
    };
    // A parenthesised expression's span includes the parentheses.
    assert_eq!(text(&sm, lhs.span), "(a + b)");
}

#[test]
fn statement_and_item_spans() {
    let (tu, sm, _) = parse("float f(float x) { return x; }\nsurface s() { Ci = 1; }");
    let Item::Function(f) = &tu.items[0] else {
        panic!()
    };
    assert_eq!(text(&sm, f.span), "float f(float x) { return x; }");
    assert_eq!(text(&sm, f.params[0].span), "float x");
    assert_eq!(text(&sm, first_stmt(&tu).span), "return x;");
}

#[test]
fn macro_tokens_get_invocation_span() {
    let (tu, sm, d) = parse("#define ONE (0 + 1)\nsurface s() { Ci = ONE; }");
    assert!(d.is_empty());
    let StmtKind::Expr(e) = &first_stmt(&tu).kind else {
        panic!()
    };
    let ExprKind::Assign { value, .. } = &e.kind else {
        panic!()
    };
    assert_eq!(text(&sm, value.span), "ONE");
}

#[test]
fn recovers_and_reports_each_error() {
    let src = "surface s() {\n  a = ;\n  b = 1 +;\n  c = 2;\n  d = (1,2);\n}\nfloat g( { }\nlight l() { Cl = 1; }";
    let (tu, _, d) = parse(src);
    assert_eq!(
        d.error_count(),
        4,
        "{:?}",
        d.iter().map(|d| &d.message).collect::<Vec<_>>()
    );
    // The light after the broken function still parses.
    assert!(tu
        .items
        .iter()
        .any(|i| matches!(i, Item::Shader(s) if s.kind == ShaderKind::Light)));
    // The good statement between broken ones survives.
    let Item::Shader(s) = &tu.items[0] else {
        panic!()
    };
    assert!(s.body.stmts.iter().any(
        |st| matches!(&st.kind, StmtKind::Expr(e) if matches!(&e.kind, ExprKind::Assign { .. }))
    ));
}

#[test]
fn dangling_else_binds_to_inner_if() {
    let (tu, _, d) = parse("surface s() { if (a) if (b) x = 1; else x = 2; }");
    assert!(d.is_empty());
    let StmtKind::If {
        then, otherwise, ..
    } = &first_stmt(&tu).kind
    else {
        panic!()
    };
    assert!(otherwise.is_none());
    assert!(matches!(
        &then.kind,
        StmtKind::If {
            otherwise: Some(_),
            ..
        }
    ));
}

#[test]
fn empty_input_is_an_empty_unit() {
    let (tu, _, d) = parse("");
    assert!(tu.items.is_empty() && d.is_empty());
}
