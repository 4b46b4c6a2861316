//! Evaluation of `#if` / `#elif` expressions.
//!
//! By the time tokens get here `defined X` has been replaced by `0`/`1`,
//! macros have been expanded and remaining identifiers replaced by `0`, as
//! the C standard prescribes. What is left is integer arithmetic with C
//! precedence, evaluated on `i64` with wrapping so no input can overflow.

use crate::span::Span;
use crate::token::{Tok, Token};

/// Why an expression could not be evaluated; the preprocessor turns this
/// into a diagnostic and treats the condition as false.
#[derive(Debug, PartialEq, Eq)]
pub struct CondError {
    pub span: Span,
    pub message: String,
}

/// Evaluates `toks`; `end` is the span to blame when the expression stops
/// early (usually the directive's last token).
pub fn eval(toks: &[Token], end: Span) -> Result<i64, CondError> {
    if toks.is_empty() {
        return Err(CondError {
            span: end,
            message: "#if with no expression".into(),
        });
    }
    let mut p = Eval {
        toks,
        pos: 0,
        end,
        depth: 0,
    };
    let v = p.ternary()?;
    if let Some(t) = toks.get(p.pos) {
        return Err(CondError {
            span: t.span,
            message: format!("unexpected {} in #if expression", t.tok),
        });
    }
    Ok(v)
}

struct Eval<'a> {
    toks: &'a [Token],
    pos: usize,
    end: Span,
    depth: u32,
}

/// Nesting bound for parentheses, `?:` and unary operators; each level costs
/// a dozen stack frames, so keep it modest (real conditions nest 2 or 3).
const MAX_DEPTH: u32 = 64;

/// Binary operators by precedence level, loosest first.
const LEVELS: &[&[Tok]] = &[
    &[Tok::OrOr],
    &[Tok::AndAnd],
    &[Tok::Pipe],
    &[Tok::Caret],
    &[Tok::Amp],
    &[Tok::EqEq, Tok::NotEq],
    &[Tok::Lt, Tok::Le, Tok::Gt, Tok::Ge],
    &[Tok::Shl, Tok::Shr],
    &[Tok::Plus, Tok::Minus],
    &[Tok::Star, Tok::Slash, Tok::Percent],
];

impl Eval<'_> {
    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.pos).map(|t| &t.tok)
    }

    fn here(&self) -> Span {
        self.toks.get(self.pos).map_or(self.end, |t| t.span)
    }

    fn err<T>(&self, message: impl Into<String>) -> Result<T, CondError> {
        Err(CondError {
            span: self.here(),
            message: message.into(),
        })
    }

    fn expect(&mut self, t: Tok) -> Result<(), CondError> {
        if self.peek() == Some(&t) {
            self.pos += 1;
            Ok(())
        } else {
            self.err(format!("expected {t} in #if expression"))
        }
    }

    fn ternary(&mut self) -> Result<i64, CondError> {
        // Parentheses and ?: recurse; bound the depth so hostile input
        // cannot overflow the stack.
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return self.err("#if expression nested too deeply");
        }
        let c = self.binary(0)?;
        let r = if self.peek() == Some(&Tok::Question) {
            self.pos += 1;
            let a = self.ternary()?;
            self.expect(Tok::Colon)?;
            let b = self.ternary()?;
            if c != 0 {
                a
            } else {
                b
            }
        } else {
            c
        };
        self.depth -= 1;
        Ok(r)
    }

    fn binary(&mut self, level: usize) -> Result<i64, CondError> {
        let Some(ops) = LEVELS.get(level) else {
            return self.unary();
        };
        let mut lhs = self.binary(level + 1)?;
        while let Some(op) = self.peek().filter(|t| ops.contains(t)).cloned() {
            let op_span = self.here();
            self.pos += 1;
            let rhs = self.binary(level + 1)?;
            lhs = match op {
                Tok::OrOr => i64::from(lhs != 0 || rhs != 0),
                Tok::AndAnd => i64::from(lhs != 0 && rhs != 0),
                Tok::Pipe => lhs | rhs,
                Tok::Caret => lhs ^ rhs,
                Tok::Amp => lhs & rhs,
                Tok::EqEq => i64::from(lhs == rhs),
                Tok::NotEq => i64::from(lhs != rhs),
                Tok::Lt => i64::from(lhs < rhs),
                Tok::Le => i64::from(lhs <= rhs),
                Tok::Gt => i64::from(lhs > rhs),
                Tok::Ge => i64::from(lhs >= rhs),
                Tok::Shl => lhs.wrapping_shl((rhs & 63) as u32),
                Tok::Shr => lhs.wrapping_shr((rhs & 63) as u32),
                Tok::Plus => lhs.wrapping_add(rhs),
                Tok::Minus => lhs.wrapping_sub(rhs),
                Tok::Star => lhs.wrapping_mul(rhs),
                Tok::Slash | Tok::Percent if rhs == 0 => {
                    return Err(CondError {
                        span: op_span,
                        message: "division by zero in #if".into(),
                    })
                }
                Tok::Slash => lhs.wrapping_div(rhs),
                _ => lhs.wrapping_rem(rhs),
            };
        }
        Ok(lhs)
    }

    fn unary(&mut self) -> Result<i64, CondError> {
        let Some(tok) = self.peek().cloned() else {
            return self.err("expected value in #if expression");
        };
        match tok {
            Tok::Minus | Tok::Plus | Tok::Bang | Tok::Tilde => {
                self.depth += 1;
                if self.depth > MAX_DEPTH {
                    return self.err("#if expression nested too deeply");
                }
                self.pos += 1;
                let v = self.unary()?;
                self.depth -= 1;
                Ok(match tok {
                    Tok::Minus => v.wrapping_neg(),
                    Tok::Plus => v,
                    Tok::Bang => i64::from(v == 0),
                    _ => !v,
                })
            }
            Tok::LParen => {
                self.pos += 1;
                let v = self.ternary()?;
                self.expect(Tok::RParen)?;
                Ok(v)
            }
            Tok::Number(text) => {
                let v = parse_int(&text).ok_or_else(|| CondError {
                    span: self.here(),
                    message: format!("'{text}' is not an integer constant in #if"),
                })?;
                self.pos += 1;
                Ok(v)
            }
            other => self.err(format!("unexpected {other} in #if expression")),
        }
    }
}

fn parse_int(text: &str) -> Option<i64> {
    // C's integer suffixes (token.rs) change nothing
    let text = text.trim_end_matches(['u', 'U', 'l', 'L']);
    if let Some(hex) = text.strip_prefix("0x").or_else(|| text.strip_prefix("0X")) {
        return u64::from_str_radix(hex, 16).ok().map(|v| v as i64);
    }
    text.parse::<u64>().ok().map(|v| v as i64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lexer::lex;
    use crate::span::FileId;

    fn ev(s: &str) -> Result<i64, String> {
        let toks = lex(FileId(0), s);
        eval(&toks, Span::default()).map_err(|e| e.message)
    }

    #[test]
    fn precedence_and_ops() {
        assert_eq!(ev("1 + 2 * 3"), Ok(7));
        assert_eq!(ev("(1 + 2) * 3"), Ok(9));
        assert_eq!(ev("1 || 0 && 0"), Ok(1));
        assert_eq!(ev("!0 + ~0"), Ok(0));
        assert_eq!(ev("1 << 4 | 1"), Ok(17));
        assert_eq!(ev("10 % 4 == 2 ? 5 : 6"), Ok(5));
        assert_eq!(ev("0x10 >= 16"), Ok(1));
        assert_eq!(ev("-3 / 2"), Ok(-1));
    }

    #[test]
    fn errors() {
        assert_eq!(ev("1 / 0"), Err("division by zero in #if".into()));
        assert_eq!(
            ev("1.5"),
            Err("'1.5' is not an integer constant in #if".into())
        );
        assert_eq!(ev("(1"), Err("expected ')' in #if expression".into()));
        assert_eq!(
            ev("1 2"),
            Err("unexpected number '2' in #if expression".into())
        );
        assert_eq!(ev(""), Err("#if with no expression".into()));
        assert!(ev(&"(".repeat(10_000)).is_err());
        assert!(ev(&"-".repeat(10_000)).is_err());
    }
}
