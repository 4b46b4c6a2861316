//! Token kinds shared by the preprocessor and the parser.
//!
//! The same token set serves both: C-preprocessor punctuators that RSL has
//! no use for (`%`, `<<`, `&`, ...) are still tokens so that `#if`
//! expressions work, and the parser reports them as unexpected.

use crate::span::Span;
use logos::Logos;
use std::fmt;
use std::sync::Arc;

/// Interned-ish text: cheap to clone while macros copy tokens around.
pub type Sym = Arc<str>;

/// Lexical errors are carried as tokens so that errors inside `#if 0`
/// blocks can be ignored by the preprocessor, as C does.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub enum LexError {
    #[default]
    UnexpectedChar,
    UnterminatedString,
    UnterminatedComment,
}

impl fmt::Display for LexError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            LexError::UnexpectedChar => "unexpected character",
            LexError::UnterminatedString => "unterminated string literal",
            LexError::UnterminatedComment => "unterminated /* comment",
        })
    }
}

/// Skips a block comment; the callback (rather than a regex) lets an
/// unterminated comment become a precise error instead of a stray `/`.
fn block_comment(lex: &mut logos::Lexer<Tok>) -> logos::FilterResult<(), LexError> {
    match lex.remainder().find("*/") {
        Some(i) => {
            lex.bump(i + 2);
            logos::FilterResult::Skip
        }
        None => {
            lex.bump(lex.remainder().len());
            logos::FilterResult::Error(LexError::UnterminatedComment)
        }
    }
}

fn unterminated_string(_: &mut logos::Lexer<Tok>) -> Result<(), LexError> {
    Err(LexError::UnterminatedString)
}

/// Decodes the escapes of a string literal (the slice includes the quotes).
fn string_value(lex: &mut logos::Lexer<Tok>) -> Sym {
    let s = lex.slice();
    let inner = s.get(1..s.len().saturating_sub(1)).unwrap_or("");
    unescape(inner).into()
}

fn unescape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let mut chars = s.chars();
    while let Some(c) = chars.next() {
        if c != '\\' {
            out.push(c);
            continue;
        }
        match chars.next() {
            Some('n') => out.push('\n'),
            Some('t') => out.push('\t'),
            Some('r') => out.push('\r'),
            Some('\\') => out.push('\\'),
            Some('"') => out.push('"'),
            Some('\'') => out.push('\''),
            // Unknown escapes keep the backslash so that e.g. Windows paths
            // in texture names survive.
            Some(other) => {
                out.push('\\');
                out.push(other);
            }
            None => out.push('\\'),
        }
    }
    out
}

/// Re-escapes a string value into literal spelling.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            '\r' => out.push_str("\\r"),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

#[derive(Logos, Clone, Debug, PartialEq)]
#[logos(error = LexError)]
#[logos(skip r"[ \t\r\n\f\v\u{FEFF}]+")]
#[logos(skip r"\\\r?\n")]
#[logos(skip r"//[^\n]*")]
pub enum Tok {
    #[token("/*", block_comment)]
    BlockComment,

    // Literals. Numbers keep their spelling: the preprocessor needs it for
    // `#` and `##`, `#if` reads them as integers, the parser as floats.
    // C's suffixes are accepted as aqsl accepts them (COMPAT.md): `f`, `F`,
    // `l`, `L` on floats, `u`, `U`, `l`, `L` on integers; they change
    // nothing (`number_value`).
    #[regex(r"[0-9]+[uUlL]*", |l| Sym::from(l.slice()))]
    #[regex(r"[0-9]+\.[0-9]*([eE][+-]?[0-9]+)?[fFlL]?", |l| Sym::from(l.slice()))]
    #[regex(r"[0-9]+[eE][+-]?[0-9]+[fFlL]?", |l| Sym::from(l.slice()))]
    #[regex(r"\.[0-9]+([eE][+-]?[0-9]+)?[fFlL]?", |l| Sym::from(l.slice()))]
    #[regex(r"0[xX][0-9a-fA-F]+[uUlL]*", |l| Sym::from(l.slice()))]
    Number(Sym),
    #[regex(r#""([^"\\\n]|\\[^\n])*""#, string_value)]
    Str(Sym),
    #[regex(r#""([^"\\\n]|\\[^\n])*"#, unterminated_string)]
    UnterminatedStr,
    #[regex(r"[A-Za-z_][A-Za-z0-9_]*", priority = 1, callback = |l| Sym::from(l.slice()))]
    Ident(Sym),

    // Types.
    #[token("float")]
    Float,
    #[token("string")]
    String,
    #[token("color")]
    Color,
    #[token("point")]
    Point,
    #[token("vector")]
    Vector,
    #[token("normal")]
    Normal,
    #[token("matrix")]
    Matrix,
    #[token("void")]
    Void,

    // Shader kinds.
    #[token("surface")]
    Surface,
    #[token("light")]
    Light,
    #[token("displacement")]
    Displacement,
    #[token("volume")]
    Volume,
    #[token("imager")]
    Imager,

    // Qualifiers.
    #[token("uniform")]
    Uniform,
    #[token("varying")]
    Varying,
    #[token("output")]
    Output,
    #[token("extern")]
    Extern,

    // Statements.
    #[token("if")]
    If,
    #[token("else")]
    Else,
    #[token("while")]
    While,
    #[token("for")]
    For,
    #[token("return")]
    Return,
    #[token("break")]
    Break,
    #[token("continue")]
    Continue,
    #[token("illuminance")]
    Illuminance,
    #[token("illuminate")]
    Illuminate,
    #[token("solar")]
    Solar,

    // Punctuation.
    #[token("(")]
    LParen,
    #[token(")")]
    RParen,
    #[token("{")]
    LBrace,
    #[token("}")]
    RBrace,
    #[token("[")]
    LBracket,
    #[token("]")]
    RBracket,
    #[token(",")]
    Comma,
    #[token(";")]
    Semi,
    #[token(":")]
    Colon,
    #[token("?")]
    Question,
    #[token(".")]
    Dot,
    #[token("+")]
    Plus,
    #[token("-")]
    Minus,
    #[token("*")]
    Star,
    #[token("/")]
    Slash,
    #[token("^")]
    Caret,
    #[token("!")]
    Bang,
    #[token("=")]
    Assign,
    #[token("+=")]
    PlusAssign,
    #[token("-=")]
    MinusAssign,
    #[token("*=")]
    StarAssign,
    #[token("/=")]
    SlashAssign,
    #[token("==")]
    EqEq,
    #[token("!=")]
    NotEq,
    #[token("<")]
    Lt,
    #[token("<=")]
    Le,
    #[token(">")]
    Gt,
    #[token(">=")]
    Ge,
    #[token("&&")]
    AndAnd,
    #[token("||")]
    OrOr,

    // Preprocessor-only punctuation (also valid in `#if`).
    #[token("#")]
    Hash,
    #[token("##")]
    HashHash,
    #[token("%")]
    Percent,
    #[token("~")]
    Tilde,
    #[token("&")]
    Amp,
    #[token("|")]
    Pipe,
    #[token("<<")]
    Shl,
    #[token(">>")]
    Shr,

    /// A lexical error, reported by the preprocessor when in live code.
    Error(LexError),
}

impl Tok {
    /// The identifier text of identifiers and keywords: the preprocessor
    /// treats keywords as identifiers (they can be macro names).
    pub fn ident_text(&self) -> Option<&str> {
        match self {
            Tok::Ident(s) => Some(s),
            t if t.is_keyword() => Some(t.fixed_spelling()),
            _ => None,
        }
    }

    pub fn is_keyword(&self) -> bool {
        use Tok::*;
        matches!(
            self,
            Float
                | String
                | Color
                | Point
                | Vector
                | Normal
                | Matrix
                | Void
                | Surface
                | Light
                | Displacement
                | Volume
                | Imager
                | Uniform
                | Varying
                | Output
                | Extern
                | If
                | Else
                | While
                | For
                | Return
                | Break
                | Continue
                | Illuminance
                | Illuminate
                | Solar
        )
    }

    /// Spelling of tokens whose text is fixed; empty for the others.
    fn fixed_spelling(&self) -> &'static str {
        use Tok::*;
        match self {
            Float => "float",
            String => "string",
            Color => "color",
            Point => "point",
            Vector => "vector",
            Normal => "normal",
            Matrix => "matrix",
            Void => "void",
            Surface => "surface",
            Light => "light",
            Displacement => "displacement",
            Volume => "volume",
            Imager => "imager",
            Uniform => "uniform",
            Varying => "varying",
            Output => "output",
            Extern => "extern",
            If => "if",
            Else => "else",
            While => "while",
            For => "for",
            Return => "return",
            Break => "break",
            Continue => "continue",
            Illuminance => "illuminance",
            Illuminate => "illuminate",
            Solar => "solar",
            LParen => "(",
            RParen => ")",
            LBrace => "{",
            RBrace => "}",
            LBracket => "[",
            RBracket => "]",
            Comma => ",",
            Semi => ";",
            Colon => ":",
            Question => "?",
            Dot => ".",
            Plus => "+",
            Minus => "-",
            Star => "*",
            Slash => "/",
            Caret => "^",
            Bang => "!",
            Assign => "=",
            PlusAssign => "+=",
            MinusAssign => "-=",
            StarAssign => "*=",
            SlashAssign => "/=",
            EqEq => "==",
            NotEq => "!=",
            Lt => "<",
            Le => "<=",
            Gt => ">",
            Ge => ">=",
            AndAnd => "&&",
            OrOr => "||",
            Hash => "#",
            HashHash => "##",
            Percent => "%",
            Tilde => "~",
            Amp => "&",
            Pipe => "|",
            Shl => "<<",
            Shr => ">>",
            BlockComment | Number(_) | Str(_) | UnterminatedStr | Ident(_) | Error(_) => "",
        }
    }

    /// Source spelling, as needed for `#` stringizing and `##` pasting.
    pub fn spelling(&self) -> std::string::String {
        match self {
            Tok::Number(s) | Tok::Ident(s) => s.to_string(),
            Tok::Str(s) => escape(s),
            Tok::UnterminatedStr | Tok::Error(_) | Tok::BlockComment => std::string::String::new(),
            t => t.fixed_spelling().to_string(),
        }
    }
}

/// How tokens are named in parse errors ("expected ';', found 'x'").
impl fmt::Display for Tok {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Tok::Ident(s) => write!(f, "identifier '{s}'"),
            Tok::Number(s) => write!(f, "number '{s}'"),
            Tok::Str(s) => write!(f, "string {}", escape(s)),
            Tok::Error(e) => write!(f, "{e}"),
            Tok::UnterminatedStr | Tok::BlockComment => f.write_str("invalid token"),
            t => write!(f, "'{}'", t.fixed_spelling()),
        }
    }
}

/// A token with its location.
#[derive(Clone, Debug)]
pub struct Token {
    pub tok: Tok,
    /// Where to report this token: its spelling in user text, or the
    /// invocation of the macro whose body produced it.
    pub span: Span,
    /// First token on its source line (directives start only there).
    pub line_start: bool,
    /// The macro expansion this token came from, if any.
    pub expn: Option<ExpnId>,
}

/// Index into the preprocessor's table of macro expansions.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ExpnId(pub u32);
