//! Preprocessor unit tests over an in-memory file system.

use super::*;
use std::collections::HashMap;

struct MemFs(HashMap<String, String>);

impl Loader for MemFs {
    fn load(&self, path: &Path) -> Option<String> {
        self.0.get(path.to_str()?).cloned()
    }
}

/// Preprocesses `files[0]`; returns the token spellings joined by spaces
/// and the rendered diagnostics.
fn run_with(files: &[(&str, &str)], opts: &Options) -> (String, String, SourceMap, PpOutput) {
    let fs = MemFs(
        files
            .iter()
            .map(|(n, t)| (n.to_string(), t.to_string()))
            .collect(),
    );
    let mut sm = SourceMap::new();
    let root = sm.add(files[0].0, files[0].1);
    let mut diags = Diagnostics::new();
    let out = preprocess(&mut sm, root, opts, &fs, &mut diags);
    let text = out
        .tokens
        .iter()
        .map(|t| t.tok.spelling())
        .collect::<Vec<_>>()
        .join(" ");
    let rendered = diags.render(&sm);
    (text, rendered, sm, out)
}

fn run(src: &str) -> (String, String) {
    let (t, d, _, _) = run_with(&[("main.sl", src)], &Options::default());
    (t, d)
}

fn ok(src: &str) -> String {
    let (t, d) = run(src);
    assert_eq!(d, "", "unexpected diagnostics for {src:?}");
    t
}

#[test]
fn object_like() {
    assert_eq!(
        ok("#define PI 3.14\nfloat x = PI * 2;"),
        "float x = 3.14 * 2 ;"
    );
}

#[test]
fn function_like_and_nesting() {
    assert_eq!(
        ok("#define SQ(x) ((x)*(x))\n#define TWO 2\nSQ(TWO+1)"),
        "( ( 2 + 1 ) * ( 2 + 1 ) )"
    );
    assert_eq!(ok("#define f(a, b) a b\nf((1,2), [3])"), "( 1 , 2 ) [ 3 ]");
    assert_eq!(ok("#define f() 7\nf() f"), "7 f");
    assert_eq!(ok("#define f (x) x\nf"), "( x ) x");
}

#[test]
fn args_span_lines() {
    assert_eq!(ok("#define f(a,b) b a\nf(1,\n  2)"), "2 1");
}

#[test]
fn stringize_and_paste() {
    assert_eq!(ok("#define S(x) #x\nS(a  +  \"q\")"), r#""a + \"q\"""#);
    assert_eq!(
        ok("#define CAT(a,b) a##b\nCAT(foo, bar) CAT(1, 5) CAT(, x) CAT(y,)"),
        "foobar 15 x y"
    );
    assert_eq!(ok("#define CAT(a,b) a ## b\n#define X 1\nCAT(X, 2)"), "X2");
}

#[test]
fn paste_invalid() {
    let (t, d) = run("#define CAT(a,b) a##b\nCAT(+, /)");
    assert_eq!(t, "+ /");
    assert!(
        d.contains("pasting \"+\" and \"/\" does not give a valid preprocessing token"),
        "{d}"
    );
}

#[test]
fn self_reference_terminates_and_warns() {
    let (t, d) = run("#define foo foo + 1\nfoo");
    assert_eq!(t, "foo + 1");
    assert!(d.contains("warning: macro 'foo' expands to itself"), "{d}");
    let (t, _) = run("#define a b\n#define b a\na b");
    assert_eq!(t, "a b");
}

#[test]
fn exponential_macros_are_cut_off() {
    let mut src = String::from("#define m0 x x\n");
    for i in 1..40 {
        src.push_str(&format!("#define m{i} m{} m{}\n", i - 1, i - 1));
    }
    src.push_str("m39\n");
    let (_, d) = run(&src);
    assert!(d.contains("is too large"), "{d}");
}

#[test]
fn undef_and_redefine() {
    assert_eq!(ok("#define A 1\n#undef A\nA"), "A");
    let (_, d) = run("#define A 1\n#define A 2\n");
    assert!(
        d.contains("warning: macro 'A' redefined")
            && d.contains("note: previous definition is here"),
        "{d}"
    );
    assert_eq!(ok("#define A 1\n#define A 1\nA"), "1");
}

#[test]
fn conditionals() {
    assert_eq!(ok("#ifdef X\na\n#else\nb\n#endif"), "b");
    assert_eq!(ok("#define X\n#ifdef X\na\n#else\nb\n#endif"), "a");
    assert_eq!(ok("#ifndef X\na\n#endif"), "a");
    assert_eq!(
        ok("#define V 3\n#if V == 1\na\n#elif V == 3\nb\n#elif 1\nc\n#else\nd\n#endif"),
        "b"
    );
    assert_eq!(
        ok("#if defined(V) || defined W\na\n#endif\n#if !defined V\nb\n#endif"),
        "b"
    );
    assert_eq!(
        ok("#if 0\n#bogus\n\"unterminated\n#if 1\nx\n#endif\n#else\ny\n#endif"),
        "y"
    );
    assert_eq!(ok("#if UNDEFINED_NAME + 1\na\n#endif"), "a");
}

#[test]
fn conditional_errors() {
    assert!(run("#if 1\na")
        .1
        .contains("unterminated conditional directive"));
    assert!(run("#endif").1.contains("#endif without #if"));
    assert!(run("#else").1.contains("#else without #if"));
    assert!(run("#if 1\n#else\n#else\n#endif")
        .1
        .contains("#else after #else"));
    assert!(run("#if 1 +\n#endif")
        .1
        .contains("expected value in #if expression"));
    assert!(run("#ifdef\n#endif")
        .1
        .contains("macro name missing in #ifdef"));
}

#[test]
fn directive_errors() {
    let (_, d) = run("#frobnicate\n#error stop here\n#warning careful\n#pragma anything\n#line 4\n# 7 \"x.sl\"\n#\n");
    assert!(
        d.contains("main.sl:1:2: error: invalid preprocessing directive #frobnicate"),
        "{d}"
    );
    assert!(d.contains("main.sl:2:1: error: #error stop here"), "{d}");
    assert!(d.contains("main.sl:3:1: warning: #warning careful"), "{d}");
    assert!(d.contains("2 errors and 1 warning generated."), "{d}");
}

#[test]
fn macro_argument_errors() {
    let (_, d) = run("#define f(a,b) a\nf(1)");
    assert!(
        d.contains("error: macro 'f' requires 2 arguments, but 1 given"),
        "{d}"
    );
    let (_, d) = run("#define f(a) a\nf(1, 2");
    assert!(
        d.contains("error: unterminated argument list invoking macro 'f'"),
        "{d}"
    );
    let (_, d) = run("#define f(a, a) a\n");
    assert!(d.contains("duplicate macro parameter 'a'"), "{d}");
    let (_, d) = run("#define f(x) #y\n");
    assert!(
        d.contains("'#' is not followed by a macro parameter"),
        "{d}"
    );
    let (_, d) = run("#define f(x) ## x\n");
    assert!(d.contains("'##' cannot appear at either end"), "{d}");
    let (_, d) = run("#define defined 1\n");
    assert!(
        d.contains("'defined' cannot be used as a macro name"),
        "{d}"
    );
}

#[test]
fn includes_keep_locations() {
    let files = [
        ("dir/main.sl", "#include \"inc.h\"\nA\n"),
        ("dir/inc.h", "#define A from_inc\nfloat q;\n"),
    ];
    let (t, d, sm, out) = run_with(&files, &Options::default());
    assert_eq!(d, "");
    assert_eq!(t, "float q ; from_inc");
    let q = &out.tokens[1];
    assert_eq!(sm.name(q.span.file), "dir/inc.h");
    assert_eq!(sm.line_col(q.span.file, q.span.start as usize).line, 2);
    // The macro body token is reported at its use in main.sl, line 2.
    let a = &out.tokens[3];
    assert_eq!(sm.name(a.span.file), "dir/main.sl");
    assert_eq!(sm.line_col(a.span.file, a.span.start as usize).line, 2);
    assert!(a.expn.is_some());
}

#[test]
fn angle_includes_use_search_path() {
    let files = [("main.sl", "#include <lib/x.h>\n"), ("sys/lib/x.h", "ok")];
    let opts = Options {
        include_dirs: vec!["sys".into()],
        ..Default::default()
    };
    let (t, d, _, _) = run_with(&files, &opts);
    assert_eq!((t.as_str(), d.as_str()), ("ok", ""));
}

#[test]
fn include_errors() {
    let (_, d) = run("#include \"nope.h\"\n#include\n#include <a\n");
    assert!(
        d.contains("main.sl:1:1: error: 'nope.h' file not found"),
        "{d}"
    );
    assert!(
        d.contains("#include expects \"FILENAME\" or <FILENAME>"),
        "{d}"
    );
    assert!(d.contains("missing '>' in #include"), "{d}");
    // A file including itself stops at the depth limit instead of looping.
    let files = [("main.sl", "#include \"main.sl\"\n")];
    let (_, d, _, _) = run_with(&files, &Options::default());
    assert!(d.contains("#include nested too deeply"), "{d}");
}

#[test]
fn errors_in_includes_show_chain() {
    let files = [("main.sl", "#include \"a.h\"\n"), ("a.h", "\n@\n")];
    let (_, d, _, _) = run_with(&files, &Options::default());
    assert_eq!(d, "In file included from main.sl:1:\na.h:2:1: error: unexpected character\n    2 | @\n      | ^\n1 error generated.\n");
}

#[test]
fn command_line_defines() {
    let opts = Options {
        defines: vec![("A".into(), Some("4".into())), ("B".into(), None)],
        ..Default::default()
    };
    let (t, d, _, _) = run_with(&[("main.sl", "A B")], &opts);
    assert_eq!((t.as_str(), d.as_str()), ("4 1", ""));
}

#[test]
fn unterminated_comment_is_reported_even_when_skipped() {
    let (_, d) = run("#if 0\n/* open\n");
    assert!(
        d.contains("main.sl:2:1: error: unterminated /* comment"),
        "{d}"
    );
}

#[test]
fn builtin_line_and_file() {
    assert_eq!(ok("\n__LINE__ __FILE__"), "2 \"main.sl\"");
}

#[test]
fn keywords_can_be_macros() {
    assert_eq!(ok("#define float color\nfloat"), "color");
}

#[test]
fn explain_adds_expansion_note() {
    let (_, _, sm, out) = run_with(&[("main.sl", "#define BAD @x\nBAD")], &Options::default());
    let t = out.tokens.last().unwrap();
    let d = out.explain(Diagnostic::error(t.span, "boom"), t.expn);
    let r = d.render(&sm);
    assert!(
        r.contains("main.sl:1:9: note: in expansion of macro 'BAD'"),
        "{r}"
    );
}
