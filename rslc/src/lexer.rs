//! Tokenizing one file with logos.
//!
//! The lexer never fails: malformed input becomes [`Tok::Error`] tokens so
//! that the preprocessor can decide whether they are live (and report them)
//! or sit inside a skipped `#if` group (and ignore them). It also records
//! which tokens start a line, which is all the line structure the
//! preprocessor needs.

use crate::span::{FileId, Span};
use crate::token::{Tok, Token};
use logos::Logos;

/// Lexes `text` (the contents of `file`) into tokens.
pub fn lex(file: FileId, text: &str) -> Vec<Token> {
    let mut out = Vec::new();
    let mut lexer = Tok::lexer(text);
    let mut prev_end = 0usize;
    while let Some(res) = lexer.next() {
        let range = lexer.span();
        let tok = match res {
            Ok(t) => t,
            Err(e) => Tok::Error(e),
        };
        let gap = text.get(prev_end..range.start).unwrap_or("");
        let line_start = prev_end == 0 && out.is_empty() || has_line_break(gap);
        prev_end = range.end;
        out.push(Token {
            tok,
            span: Span::new(file, range.start, range.end),
            line_start,
            expn: None,
        });
    }
    out
}

/// True if the skipped text between two tokens ends a line. An escaped
/// newline (`\` line continuation) joins lines and does not count.
fn has_line_break(gap: &str) -> bool {
    let b = gap.as_bytes();
    b.iter().enumerate().any(|(i, &c)| {
        if c != b'\n' {
            return false;
        }
        let mut j = i;
        if j > 0 && b[j - 1] == b'\r' {
            j -= 1;
        }
        !(j > 0 && b[j - 1] == b'\\')
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::token::{LexError, Sym};

    fn kinds(s: &str) -> Vec<Tok> {
        lex(FileId(0), s).into_iter().map(|t| t.tok).collect()
    }

    #[test]
    fn keywords_idents_numbers() {
        assert_eq!(
            kinds("surface foo1 1 1.5 .5 2e3 1.e-2 0x1F"),
            vec![
                Tok::Surface,
                Tok::Ident(Sym::from("foo1")),
                Tok::Number("1".into()),
                Tok::Number("1.5".into()),
                Tok::Number(".5".into()),
                Tok::Number("2e3".into()),
                Tok::Number("1.e-2".into()),
                Tok::Number("0x1F".into()),
            ]
        );
    }

    /// C's number suffixes, as aqsl reads them (COMPAT.md): kept in the
    /// spelling, ignored by the value.
    #[test]
    fn numbers_take_c_suffixes() {
        assert_eq!(
            kinds("0.0f 2.5L .5F 1e3f 7u 3L 0x1Fu"),
            ["0.0f", "2.5L", ".5F", "1e3f", "7u", "3L", "0x1Fu"]
                .map(|n| Tok::Number(n.into()))
                .to_vec()
        );
        // an integer takes no float suffix: `1f` is a number and a name
        assert_eq!(
            kinds("1f"),
            vec![Tok::Number("1".into()), Tok::Ident(Sym::from("f"))]
        );
    }

    #[test]
    fn operators_longest_match() {
        assert_eq!(
            kinds("+= == = ## # . && || <= << >>"),
            vec![
                Tok::PlusAssign,
                Tok::EqEq,
                Tok::Assign,
                Tok::HashHash,
                Tok::Hash,
                Tok::Dot,
                Tok::AndAnd,
                Tok::OrOr,
                Tok::Le,
                Tok::Shl,
                Tok::Shr
            ]
        );
    }

    #[test]
    fn comments_are_skipped() {
        assert_eq!(
            kinds("a // x\n/* y\n z */ b"),
            vec![Tok::Ident("a".into()), Tok::Ident("b".into())]
        );
    }

    #[test]
    fn strings_unescape() {
        assert_eq!(
            kinds(r#""a\"b\n" "c:\x""#),
            vec![Tok::Str("a\"b\n".into()), Tok::Str("c:\\x".into())]
        );
    }

    #[test]
    fn errors_are_tokens() {
        assert_eq!(
            kinds("a /* never closed"),
            vec![
                Tok::Ident("a".into()),
                Tok::Error(LexError::UnterminatedComment)
            ]
        );
        assert_eq!(
            kinds("\"abc\nx"),
            vec![
                Tok::Error(LexError::UnterminatedString),
                Tok::Ident("x".into())
            ]
        );
        assert_eq!(kinds("@"), vec![Tok::Error(LexError::UnexpectedChar)]);
    }

    #[test]
    fn line_starts() {
        let t = lex(FileId(0), "a b\n  c \\\n d\n#");
        let flags: Vec<bool> = t.iter().map(|t| t.line_start).collect();
        assert_eq!(flags, vec![true, false, true, false, true]);
    }

    #[test]
    fn spans() {
        let t = lex(FileId(3), "ab  cd");
        assert_eq!(t[1].span, Span::new(FileId(3), 4, 6));
    }
}
