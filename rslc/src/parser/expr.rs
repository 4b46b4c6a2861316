//! Expression grammar.
//!
//! Precedence, loosest first (as in the BMRT/Aqsis grammars; the thesis
//! grammar agrees on the order but is right-recursive, which would make
//! `a - b - c` mean `a - (b - c)`):
//!
//! assignment (right) < `?:` (right) < `||` < `&&` < `== !=` <
//! `< <= > >=` < `+ -` < `^` < `* /` < `.` < unary `- !` < typecast <
//! postfix `[]` < primary.

use super::{Extra, In, Spans};
use crate::ast::*;
use crate::token::Tok;
use chumsky::prelude::*;

pub(super) fn base_type<'a>() -> impl Parser<'a, In<'a>, Base, Extra<'a>> + Clone {
    select! {
        Tok::Float => Base::Float,
        Tok::String => Base::String,
        Tok::Color => Base::Color,
        Tok::Point => Base::Point,
        Tok::Vector => Base::Vector,
        Tok::Normal => Base::Normal,
        Tok::Matrix => Base::Matrix,
        Tok::Void => Base::Void,
    }
    .labelled("type")
}

/// An identifier. The shader kinds (`light`, `surface`, ...) are
/// contextual keywords, names anywhere but at the start of a shader
/// definition, as in other RenderMan compilers (`float light = ...`, the
/// message-passing `surface("Kd", k)`).
pub(super) fn ident<'a>(sp: Spans<'a>) -> impl Parser<'a, In<'a>, Ident, Extra<'a>> + Clone {
    select! {
        Tok::Ident(s) => s,
        Tok::Surface => "surface".into(),
        Tok::Light => "light".into(),
        Tok::Displacement => "displacement".into(),
        Tok::Volume => "volume".into(),
        Tok::Imager => "imager".into(),
    }
    .map_with(move |name, e| Ident {
        name,
        span: sp.get(e.span()),
    })
    .labelled("identifier")
}

/// Parses a numeric literal's spelling; hex is accepted because the
/// preprocessor allows it in `#if` and macros may carry it here.
pub(super) fn number_value(text: &str) -> Option<f64> {
    if let Some(hex) = text.strip_prefix("0x").or_else(|| text.strip_prefix("0X")) {
        let hex = hex.trim_end_matches(['u', 'U', 'l', 'L']);
        return u64::from_str_radix(hex, 16).ok().map(|v| v as f64);
    }
    // C's suffixes (token.rs) change nothing
    let digits = text.trim_end_matches(['f', 'F', 'l', 'L', 'u', 'U']);
    digits.parse::<f64>().ok().filter(|v| v.is_finite())
}

fn binary<'a, P, O>(
    sp: Spans<'a>,
    operand: P,
    op: O,
) -> impl Parser<'a, In<'a>, Expr, Extra<'a>> + Clone
where
    P: Parser<'a, In<'a>, Expr, Extra<'a>> + Clone + 'a,
    O: Parser<'a, In<'a>, BinaryOp, Extra<'a>> + Clone + 'a,
{
    operand
        .clone()
        .foldl_with(op.then(operand).repeated(), move |lhs, (op, rhs), e| {
            Expr::new(
                ExprKind::Binary {
                    op,
                    lhs: Box::new(lhs),
                    rhs: Box::new(rhs),
                },
                sp.get(e.span()),
            )
        })
        .boxed()
}

/// The full expression parser (assignment level).
pub(super) fn expr<'a>(sp: Spans<'a>) -> impl Parser<'a, In<'a>, Expr, Extra<'a>> + Clone {
    recursive(move |expr| {
        let number = select! { Tok::Number(n) => n }.try_map_with(move |text, e| {
            number_value(&text)
                .map(ExprKind::Number)
                .ok_or_else(|| Rich::custom(e.span(), format!("invalid number '{text}'")))
        });
        let string = select! { Tok::Str(s) => ExprKind::Str(s) };

        let args = expr
            .clone()
            .separated_by(just(Tok::Comma))
            .collect::<Vec<_>>();

        // texture/environment/shadow take an optional channel selector
        // right after the file name: texture("map"[1], s, t). The name is
        // parsed as an ordinary expression, so the selector arrives as an
        // index of it; the outermost index is the channel (an array of
        // names can still be indexed inside: names[i][1]).
        let texture_kind = select! {
            Tok::Ident(n) if &*n == "texture" => TextureKind::Texture,
            Tok::Ident(n) if &*n == "environment" => TextureKind::Environment,
            Tok::Ident(n) if &*n == "shadow" => TextureKind::Shadow,
        };
        let texture = texture_kind
            .then_ignore(just(Tok::LParen))
            .then(expr.clone())
            .then(
                just(Tok::Comma)
                    .ignore_then(expr.clone())
                    .repeated()
                    .collect::<Vec<_>>(),
            )
            .then_ignore(just(Tok::RParen))
            .map(
                |((kind, mut name), args): ((TextureKind, Expr), Vec<Expr>)| {
                    let span = name.span;
                    let (name, channel) = match std::mem::replace(&mut name.kind, ExprKind::Error) {
                        ExprKind::Index { base, index } => (base, Some(index)),
                        other => (Box::new(Expr::new(other, span)), None),
                    };
                    ExprKind::Texture {
                        kind,
                        name,
                        channel,
                        args,
                    }
                },
            );

        let call = ident(sp)
            .then(
                args.clone()
                    .delimited_by(just(Tok::LParen), just(Tok::RParen)),
            )
            .map(|(name, args)| ExprKind::Call { name, args });

        // (e) is grouping, (a,b,c) a triple, 16 elements a matrix.
        let paren = expr
            .clone()
            .separated_by(just(Tok::Comma))
            .at_least(1)
            .collect::<Vec<_>>()
            .delimited_by(just(Tok::LParen), just(Tok::RParen))
            .validate(|mut items: Vec<Expr>, e, emitter| match items.len() {
                1 => items.pop().map_or(ExprKind::Error, |mut x| std::mem::replace(&mut x.kind, ExprKind::Error)),
                3 | 16 => ExprKind::Tuple(items),
                n => {
                    emitter.emit(Rich::custom(
                        e.span(),
                        format!("a parenthesised list must have 3 (triple) or 16 (matrix) elements, not {n}"),
                    ));
                    ExprKind::Error
                }
            });

        let atom = choice((
            number,
            string,
            texture,
            call,
            ident(sp).map(|i| ExprKind::Ident(i.name)),
            paren,
        ))
        .map_with(move |kind, e| Expr::new(kind, sp.get(e.span())))
        .recover_with(via_parser(nested_delimiters(
            Tok::LParen,
            Tok::RParen,
            [(Tok::LBracket, Tok::RBracket), (Tok::LBrace, Tok::RBrace)],
            move |s| Expr::new(ExprKind::Error, sp.get(s)),
        )))
        .labelled("expression")
        .boxed();

        let postfix = atom
            .foldl_with(
                expr.clone()
                    .delimited_by(just(Tok::LBracket), just(Tok::RBracket))
                    .repeated(),
                move |base, index, e| {
                    Expr::new(
                        ExprKind::Index {
                            base: Box::new(base),
                            index: Box::new(index),
                        },
                        sp.get(e.span()),
                    )
                },
            )
            .boxed();

        let unary = recursive(|unary| {
            let op = select! { Tok::Minus => UnaryOp::Neg, Tok::Bang => UnaryOp::Not };
            let prefixed = op.then(unary.clone()).map_with(move |(op, x), e| {
                Expr::new(
                    ExprKind::Unary {
                        op,
                        expr: Box::new(x),
                    },
                    sp.get(e.span()),
                )
            });
            let space = select! { Tok::Str(s) => s }.map_with(move |s, e| (s, sp.get(e.span())));
            let cast = base_type().then(space.or_not()).then(unary).map_with(
                move |((ty, space), x), e| {
                    Expr::new(
                        ExprKind::Cast {
                            ty,
                            space,
                            expr: Box::new(x),
                        },
                        sp.get(e.span()),
                    )
                },
            );
            super::grow_stack(choice((prefixed, cast, postfix)).boxed())
        });

        let dot = binary(sp, unary, just(Tok::Dot).to(BinaryOp::Dot));
        let mul = binary(
            sp,
            dot,
            select! { Tok::Star => BinaryOp::Mul, Tok::Slash => BinaryOp::Div },
        );
        let cross = binary(sp, mul, just(Tok::Caret).to(BinaryOp::Cross));
        let add = binary(
            sp,
            cross,
            select! { Tok::Plus => BinaryOp::Add, Tok::Minus => BinaryOp::Sub },
        );
        let rel = binary(
            sp,
            add,
            select! { Tok::Lt => BinaryOp::Lt, Tok::Le => BinaryOp::Le, Tok::Gt => BinaryOp::Gt, Tok::Ge => BinaryOp::Ge },
        );
        let eq = binary(
            sp,
            rel,
            select! { Tok::EqEq => BinaryOp::Eq, Tok::NotEq => BinaryOp::Ne },
        );
        let and = binary(sp, eq, just(Tok::AndAnd).to(BinaryOp::And));
        let or = binary(sp, and, just(Tok::OrOr).to(BinaryOp::Or));

        let ternary = recursive(|ternary| {
            or.clone()
                .then(
                    just(Tok::Question)
                        .ignore_then(expr.clone())
                        .then_ignore(just(Tok::Colon))
                        .then(ternary)
                        .or_not(),
                )
                .map_with(move |(cond, rest), e| match rest {
                    None => cond,
                    Some((then, otherwise)) => Expr::new(
                        ExprKind::Ternary {
                            cond: Box::new(cond),
                            then: Box::new(then),
                            otherwise: Box::new(otherwise),
                        },
                        sp.get(e.span()),
                    ),
                })
                .boxed()
        });

        let assign_op = select! {
            Tok::Assign => AssignOp::Assign,
            Tok::PlusAssign => AssignOp::Add,
            Tok::MinusAssign => AssignOp::Sub,
            Tok::StarAssign => AssignOp::Mul,
            Tok::SlashAssign => AssignOp::Div,
        };
        ternary
            .map_with(|x, e| (x, e.span()))
            .then(assign_op.then(expr).or_not())
            .validate(move |((lhs, lhs_span), rest), e, emitter| match rest {
                None => lhs,
                Some((op, value)) => {
                    if !is_lvalue(&lhs) {
                        emitter.emit(Rich::custom(
                            lhs_span,
                            format!("cannot assign to this expression with '{}'", op.symbol()),
                        ));
                    }
                    Expr::new(
                        ExprKind::Assign {
                            op,
                            target: Box::new(lhs),
                            value: Box::new(value),
                        },
                        sp.get(e.span()),
                    )
                }
            })
            .boxed()
    })
}

/// Assignable: a variable or an element of an array variable.
fn is_lvalue(e: &Expr) -> bool {
    match &e.kind {
        ExprKind::Ident(_) | ExprKind::Error => true,
        ExprKind::Index { base, .. } => matches!(base.kind, ExprKind::Ident(_) | ExprKind::Error),
        _ => false,
    }
}
