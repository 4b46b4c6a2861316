//! The built-in functions of the RISpec (Section 15): the compile-time
//! string functions here, then by family — `math.rs`, `geometry.rs`,
//! `shading.rs` — and the lookups (`texture.rs`).

mod geometry;
mod math;
mod shading;

use super::*;

/// One call of a built-in, its arguments lowered and promoted to the
/// chosen overload.
#[derive(Clone, Copy)]
pub(super) struct BuiltinCall<'c> {
    pub name: &'c str,
    pub args: &'c [Expr],
    pub a: &'c [Val],
    pub ty: Type,
    pub span: Span,
    /// The checker typed the call uniform (`random()` stored in a uniform
    /// variable: one value per grid).
    pub uniform: bool,
}

impl<'a> Lower<'a> {
    pub(super) fn builtin(
        &mut self,
        id: ExprId,
        name: &str,
        args: &[Expr],
        ty: Type,
        span: Span,
    ) -> Val {
        // Compile-time string functions.
        if matches!(name, "concat" | "format" | "match") {
            return match self.const_value(&Expr::new(
                ExprKind::Call {
                    name: Ident {
                        name: name.into(),
                        span,
                    },
                    args: args.to_vec(),
                },
                span,
            )) {
                Some(consts::Value::Str(s)) => Val::new(hash_lit(&s), STRING),
                Some(consts::Value::Float(f)) => Val::new(num(f), FLOAT),
                _ => {
                    self.error(
                        span,
                        format!(
                            "{name}() needs constant arguments: strings are hashes at run time, \
                             so string operations are only evaluated at compile time"
                        ),
                    );
                    Val::new(zero(ty), ty)
                }
            };
        }
        if name == "printf" {
            // printf compiles to nothing (there is no debug buffer yet).
            return Val::new("0.0", VOID);
        }
        let a = self.args(args);
        let a = self.promote_to_signature(id, a);
        let uniform = self
            .checked
            .type_of(id)
            .is_some_and(|(_, v)| v == crate::sema::types::Var::Uniform);
        let call = BuiltinCall {
            name,
            args,
            a: &a,
            ty,
            span,
            uniform,
        };
        if let Some(v) = self.math(&call) {
            return v;
        }
        if let Some(v) = self.geometry(&call) {
            return v;
        }
        if let Some(v) = self.shading(&call) {
            return v;
        }
        match name {
            "lightsource" | "surface" | "displacement" | "atmosphere" | "incident" | "opposite"
            | "attribute" | "option" | "rendererinfo" | "textureinfo" => {
                self.lookup_call(name, args, &a, span)
            }
            _ => {
                self.error(
                    span,
                    format!("the built-in function '{name}' is not supported by the WGSL back end"),
                );
                Val::new(zero(ty), ty)
            }
        }
    }
}
