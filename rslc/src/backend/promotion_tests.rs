//! Every built-in called with every argument the checker accepts through
//! promotion (a float where a point, vector, normal, colour or matrix is
//! expected) lowers to WGSL that naga validates: the checker and the
//! lowering agree on conversions, so no shader the checker accepts can
//! reach an internal compiler error this way.

use crate::pp::{Loader, Options};
use crate::sema::builtins::{self, Builtin};
use crate::sema::types::Base;
use std::path::Path;

/// The shader text, whatever path is asked for.
struct OneFile(String);

impl Loader for OneFile {
    fn load(&self, _path: &Path) -> Option<String> {
        Some(self.0.clone())
    }
}

/// A local variable of each type the calls take; strings are a space name
/// (`ctransform`'s a colour space, the others' a coordinate system).
fn var(name: &str, base: Base) -> Option<&'static str> {
    Some(match base {
        Base::String if name == "ctransform" => "\"hsv\"",
        Base::String => "\"world\"",
        Base::Float => "f",
        Base::Color => "c",
        Base::Point => "p",
        Base::Vector => "v",
        Base::Normal => "n",
        Base::Matrix => "m",
        _ => return None,
    })
}

/// Calls of `b` with exact arguments (first), then with each promotable
/// parameter given a float instead; `None` when a parameter type has no
/// value here.
fn calls(name: &str, b: &Builtin) -> Option<Vec<String>> {
    let exact: Vec<&str> = b
        .params
        .iter()
        .map(|p| var(name, p.base))
        .collect::<Option<_>>()?;
    let mut variants = vec![exact.clone()];
    for (i, p) in b.params.iter().enumerate() {
        if p.base != Base::Float && p.base != Base::String {
            let mut v = exact.clone();
            v[i] = "f";
            variants.push(v);
        }
    }
    let target = match b.ret.base {
        Base::Void => None,
        other => Some(other.name()),
    };
    Some(
        variants
            .into_iter()
            .map(|args| {
                let call = format!("{name}({})", args.join(", "));
                match target {
                    Some(t) => format!("{{ {t} r = {call}; }}"),
                    None => format!("{call};"),
                }
            })
            .collect(),
    )
}

/// Compiles `text` as `gen.sl`; the rendered diagnostics.
fn compile(text: &str) -> String {
    super::bundle::compile(
        &["gen.sl".to_string()],
        &Options::default(),
        &OneFile(text.to_string()),
    )
    .diagnostics
}

#[test]
fn a_float_view_vector_is_promoted() {
    // Issue 20's report: `v` is the float surface parameter, passed where
    // specular() takes a vector.
    let out = compile("surface t(float r = 0.1) { Ci = specular(normalize(N), v, r); }\n");
    assert_eq!(out, "");
    let out = compile("surface t() { float kr; float f = 1; fresnel(I, N, 0.7, kr, f, f, f); }\n");
    assert!(
        out.contains("gen.sl:1:") && out.contains("no overload of 'fresnel'"),
        "{out}"
    );
}

#[test]
fn promoted_builtin_arguments_lower_to_valid_wgsl() {
    let decls = "float f = u; color c = Cs; point p = P; vector v = I; normal n = N; \
                 matrix m = 1;";
    let mut checked = 0;
    let mut failures = Vec::new();
    let mut rejected_outputs = 0;
    for name in builtins::names() {
        for b in builtins::lookup(name).iter().filter(|b| !b.variadic) {
            let Some(calls) = calls(name, b) else {
                continue;
            };
            for (k, call) in calls.into_iter().enumerate() {
                let text = format!("surface gen() {{ {decls} {call} Ci = c; }}\n");
                let out = compile(&text);
                checked += 1;
                if out.contains("internal compiler error") {
                    failures.push(format!("{text}{out}"));
                } else if k == 0 && out.contains("error:") {
                    // Exact arguments always compile.
                    failures.push(format!("exact arguments rejected:\n{text}{out}"));
                } else if out.contains("error:") {
                    // Only a float passed to an output may be refused.
                    let output_call = b.outputs.iter().any(|&o| o);
                    if output_call && out.contains("no overload") {
                        rejected_outputs += 1;
                    } else {
                        failures.push(format!("promotion rejected:\n{text}{out}"));
                    }
                }
            }
        }
    }
    assert!(
        rejected_outputs > 0,
        "no float passed to an output was refused"
    );
    assert!(checked > 200, "only {checked} calls generated");
    assert!(
        failures.is_empty(),
        "{} of {checked} calls fail (an internal compiler error, or a rejected legal call):\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// Operators, assignments, conditionals and user-function calls over every
/// pair of operand types: whatever the checker accepts lowers to WGSL that
/// naga validates.
#[test]
fn mixed_operands_lower_to_valid_wgsl() {
    const VARS: [(&str, &str); 6] = [
        ("float", "f"),
        ("color", "c"),
        ("point", "p"),
        ("vector", "v"),
        ("normal", "n"),
        ("matrix", "m"),
    ];
    let decls = "float f = u; color c = Cs; point p = P; vector v = I; normal n = N; \
                 matrix m = 1;";
    let functions = "float takes_vector(vector a) { return 1; } \
                     color takes_colour(color a) { return a; }";
    let mut statements = Vec::new();
    for (_, x) in VARS {
        for (_, y) in VARS {
            for op in ["+", "-", "*", "/", "^", ".", "==", "!=", "<"] {
                for target in ["float", "color", "point", "matrix"] {
                    statements.push(format!("{{ {target} r = {x} {op} {y}; }}"));
                }
            }
            for op in ["=", "+=", "-=", "*=", "/="] {
                statements.push(format!("{{ {x} {op} {y}; }}"));
            }
            for target in ["float", "color", "point", "matrix"] {
                statements.push(format!("{{ {target} r = u > 0.5 ? {x} : {y}; }}"));
            }
        }
        statements.push(format!("{{ float r = takes_vector({x}); }}"));
        statements.push(format!("{{ color r = takes_colour({x}); }}"));
    }
    let mut accepted = 0;
    let mut failures = Vec::new();
    for s in &statements {
        let text = format!("{functions}\nsurface gen() {{ {decls} {s} Ci = c; }}\n");
        let out = compile(&text);
        if out.contains("internal compiler error") {
            failures.push(format!("{text}{out}"));
        } else if !out.contains("error:") {
            accepted += 1;
        }
    }
    // Each operand pair fits about one of the four targets; a checker
    // that rejected everything would make this test pass for nothing
    // (253 of 1,632 are accepted today).
    assert!(
        accepted >= 200,
        "only {accepted} of {} accepted",
        statements.len()
    );
    assert!(
        failures.is_empty(),
        "{} of {} statements reach an internal compiler error:\n{}",
        failures.len(),
        statements.len(),
        failures.join("\n")
    );
}
