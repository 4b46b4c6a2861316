//! Expression typing, overload resolution and storage-class propagation.

use super::builtins;
use super::check::Checker;
use super::globals;
use super::scope::{FnSig, Symbol, VarInfo, VarKind};
use super::types::{conversion_cost, convertible, Base, Type, Var};
use crate::ast::*;
use crate::diag::Diagnostic;
use crate::span::Span;

const FLOAT: Type = Type::scalar(Base::Float);
const STRING: Type = Type::scalar(Base::String);

/// An overload candidate, built-in or user-defined.
struct Candidate {
    /// A built-in (user functions are resolved again by the lowering).
    builtin: bool,
    ret: Type,
    params: Vec<Type>,
    outputs: Vec<bool>,
    variadic: bool,
    always_varying: bool,
    ret_detail: Option<Var>,
}

impl From<&builtins::Builtin> for Candidate {
    fn from(b: &builtins::Builtin) -> Self {
        Candidate {
            builtin: true,
            ret: b.ret,
            params: b.params.clone(),
            outputs: b.outputs.clone(),
            variadic: b.variadic,
            always_varying: b.always_varying,
            ret_detail: None,
        }
    }
}

impl From<&FnSig> for Candidate {
    fn from(f: &FnSig) -> Self {
        Candidate {
            builtin: false,
            ret: f.ret,
            params: f.params.iter().map(|p| p.0).collect(),
            outputs: f.params.iter().map(|p| p.1).collect(),
            variadic: false,
            always_varying: false,
            ret_detail: f.ret_detail,
        }
    }
}

fn describe(types: &[Type]) -> String {
    types
        .iter()
        .map(Type::to_string)
        .collect::<Vec<_>>()
        .join(", ")
}

impl Checker {
    /// Types a condition; relations and floats are accepted.
    pub(super) fn condition(&mut self, e: &Expr) -> Var {
        let (t, v) = self.expr(e, None);
        if !(matches!(t.base, Base::Bool | Base::Float | Base::Error) && t.array.is_none()) {
            self.error(
                e.span,
                format!("condition must be a relation or a float, not {t}"),
            );
        }
        v
    }

    /// Types an initializer, which may be an array literal.
    pub(super) fn init_expr(&mut self, e: &Expr, target: Type) -> (Type, Var) {
        let ExprKind::Array(items) = &e.kind else {
            return self.expr(e, Some(target.base));
        };
        let Some(len) = target.array else {
            self.error(
                e.span,
                format!("array initializer for a variable of type {target}"),
            );
            return (Type::ERROR, Var::Uniform);
        };
        let mut var = Var::Uniform;
        for item in items {
            let (t, v) = self.expr(item, Some(target.base));
            var = var.join(v);
            self.expect_convertible(t, target.element(), item.span, "array element");
        }
        if len != 0 && items.len() as u64 != u64::from(len) {
            self.error(
                e.span,
                format!(
                    "array of {len} elements initialized with {} values",
                    items.len()
                ),
            );
        }
        (target, var)
    }

    /// Types `e`. `want` is the base type the context expects, used to pick
    /// overloads by return type and to type triples.
    pub(super) fn expr(&mut self, e: &Expr, want: Option<Base>) -> (Type, Var) {
        // Expressions nest as deep as the parser allows; grow the stack
        // rather than overflow it.
        let r = stacker::maybe_grow(64 * 1024, 1024 * 1024, || self.expr_inner(e, want));
        self.record(e, r);
        r
    }

    fn expr_inner(&mut self, e: &Expr, want: Option<Base>) -> (Type, Var) {
        match &e.kind {
            ExprKind::Number(value) => {
                // Shading runs in f32: a literal that does not survive the
                // conversion changes the program's meaning.
                let single = *value as f32;
                if value.is_finite() && single.is_infinite() {
                    self.report(Diagnostic::warning(
                        e.span,
                        format!("lossy conversion: {value:e} is out of range for a 32-bit float and becomes infinity"),
                    ));
                } else if *value != 0.0 && single == 0.0 {
                    self.report(Diagnostic::warning(
                        e.span,
                        format!("lossy conversion: {value:e} is too small for a 32-bit float and becomes 0"),
                    ));
                }
                (FLOAT, Var::Uniform)
            }
            ExprKind::Str(_) => (STRING, Var::Uniform),
            ExprKind::Ident(name) => self.read_var(name, e.span),
            ExprKind::Index { base, index } => {
                let (bt, bv) = self.expr(base, None);
                let (it, iv) = self.expr(index, Some(Base::Float));
                self.expect_convertible(it, FLOAT, index.span, "array index");
                if bt.array.is_none() && !bt.is_error() {
                    self.error(base.span, format!("cannot index a value of type {bt}"));
                    return (Type::ERROR, bv.join(iv));
                }
                (bt.element(), bv.join(iv))
            }
            ExprKind::Call { name, args } => self.call(e.id, name, args, want, e.span),
            ExprKind::Texture {
                kind,
                name,
                channel,
                args,
            } => {
                let (nt, _) = self.expr(name, Some(Base::String));
                self.expect_convertible(
                    nt,
                    STRING,
                    name.span,
                    &format!("file name of {}", kind.name()),
                );
                if let Some(c) = channel {
                    let (ct, _) = self.expr(c, Some(Base::Float));
                    self.expect_convertible(ct, FLOAT, c.span, "channel");
                }
                for a in args {
                    self.expr(a, None);
                }
                // a colour where the context wants one; a float elsewhere,
                // points included (a float converts to a point, a colour
                // does not: `P += Km * texture(map) * N`)
                let ret = match (kind, want) {
                    (TextureKind::Shadow, _) => Base::Float,
                    (_, Some(Base::Color)) => Base::Color,
                    _ => Base::Float,
                };
                (Type::scalar(ret), Var::Varying)
            }
            ExprKind::Tuple(items) => {
                let mut var = Var::Uniform;
                for item in items {
                    let (t, v) = self.expr(item, Some(Base::Float));
                    var = var.join(v);
                    self.expect_convertible(t, FLOAT, item.span, "tuple element");
                }
                let base = if items.len() == 16 {
                    Base::Matrix
                } else {
                    match want {
                        Some(w) if w.is_triple() => w,
                        _ => Base::Point,
                    }
                };
                (Type::scalar(base), var)
            }
            ExprKind::Array(_) => {
                self.error(
                    e.span,
                    "array initializers are only allowed in declarations",
                );
                (Type::ERROR, Var::Uniform)
            }
            ExprKind::Cast { ty, space, expr } => {
                let to: Base = *ty;
                if let Some((s, sp)) = space {
                    if !(to.is_triple() || to == Base::Matrix) {
                        self.error(
                            *sp,
                            format!("a {} cannot have a coordinate system \"{s}\"", to.name()),
                        );
                    }
                }
                // a texture cast to a triple (`vector texture(map)`) is
                // the colour lookup, its components copied
                let hint = match &expr.kind {
                    ExprKind::Texture { .. } if to.is_triple() => Base::Color,
                    _ => to,
                };
                let (from, v) = self.expr(expr, Some(hint));
                // Explicit casts between triples copy the components: a
                // point-like cast to color (`color(N)`, the debugging idiom)
                // and back, as other RenderMan compilers allow (COMPAT.md);
                // implicit conversions stay within their family.
                let ok = from.is_error()
                    || (from.array.is_none()
                        && (from.base == to
                            || from.base == Base::Float && to.is_numeric()
                            || from.base.is_triple() && to.is_triple()));
                if !ok {
                    self.error(e.span, format!("cannot cast {from} to {}", to.name()));
                }
                (Type::scalar(to), v)
            }
            ExprKind::Unary { op, expr } => {
                let (t, v) = self.expr(expr, want);
                match op {
                    UnaryOp::Neg if t.is_error() || t.array.is_none() && t.base.is_numeric() => {
                        (t, v)
                    }
                    UnaryOp::Not
                        if t.is_error()
                            || t.array.is_none() && matches!(t.base, Base::Bool | Base::Float) =>
                    {
                        (Type::scalar(Base::Bool), v)
                    }
                    _ => {
                        let sym = if *op == UnaryOp::Neg { "-" } else { "!" };
                        self.error(e.span, format!("cannot apply unary '{sym}' to {t}"));
                        (Type::ERROR, v)
                    }
                }
            }
            ExprKind::Binary { op, lhs, rhs } => self.binary(*op, lhs, rhs, want, e.span),
            ExprKind::Ternary {
                cond,
                then,
                otherwise,
            } => {
                let cv = self.condition(cond);
                let (a, av) = self.expr(then, want);
                let (b, bv) = self.expr(otherwise, want);
                let t = if conversion_cost(b, a) == Some(0) || b.is_error() {
                    a
                } else if a.is_error() || convertible(a, b) && a.base == Base::Float {
                    b
                } else if convertible(b, a) {
                    a
                } else {
                    self.error(
                        e.span,
                        format!("the branches of '?:' have incompatible types {a} and {b}"),
                    );
                    Type::ERROR
                };
                (t, cv.join(av).join(bv))
            }
            ExprKind::Assign { op, target, value } => self.assign(*op, target, value, e.span),
            ExprKind::Error => (Type::ERROR, Var::Uniform),
        }
    }

    fn lookup_var(&mut self, name: &str) -> Option<VarInfo> {
        let info = self.frame().find_var_mut(name)?;
        info.used = true;
        Some(info.clone())
    }

    fn read_var(&mut self, name: &str, span: Span) -> (Type, Var) {
        if let Some(info) = self.lookup_var(name) {
            let v = self.storage(&info);
            // Polymorphic parameters read as uniform: the lenient choice
            // that never rejects a valid call.
            return (info.ty, v);
        }
        if let Some(g) = globals::lookup(self.kind, name) {
            return (globals::ty(&g), g.var);
        }
        if matches!(self.frame().find(name), Some(Symbol::Func(_)))
            || self.file_fns.contains_key(name)
        {
            self.error(span, format!("function '{name}' used as a variable"));
        } else {
            let mut d = Diagnostic::error(span, format!("undeclared variable '{name}'"));
            if let Some(kind) = self.kind {
                if globals::lookup(None, name).is_some() {
                    d = d.with_note(format!(
                        "'{name}' is not available in {} shaders",
                        kind.name()
                    ));
                }
            }
            self.report(d);
        }
        (Type::ERROR, Var::Uniform)
    }

    /// Candidates for a call: the innermost user functions of that name
    /// (nested, then file level) hide built-ins.
    fn candidates(&self, name: &str) -> Vec<Candidate> {
        for frame in self.frames.iter().rev() {
            if let Some(Symbol::Func(list)) = frame.find(name) {
                return list.iter().map(Candidate::from).collect();
            }
        }
        if let Some(list) = self.file_fns.get(name) {
            return list.iter().map(Candidate::from).collect();
        }
        builtins::lookup(name).iter().map(Candidate::from).collect()
    }

    fn call(
        &mut self,
        id: ExprId,
        name: &Ident,
        args: &[Expr],
        want: Option<Base>,
        span: Span,
    ) -> (Type, Var) {
        let cands = self.candidates(&name.name);
        // Arguments are typed with the parameter type as context when all
        // candidates agree on it, so `diffuse(noise(P))` picks the right
        // noise.
        let mut arg_types = Vec::with_capacity(args.len());
        let mut var = Var::Uniform;
        for (i, a) in args.iter().enumerate() {
            let hint = cands
                .first()
                .and_then(|c| c.params.get(i))
                .map(|t| t.base)
                .filter(|b| {
                    cands
                        .iter()
                        .all(|c| c.params.get(i).is_none_or(|t| t.base == *b))
                });
            let (t, v) = self.expr(a, hint);
            arg_types.push(t);
            var = var.join(v);
        }
        if cands.is_empty() {
            self.error(
                name.span,
                format!("call to undeclared function '{}'", name.name),
            );
            return (Type::ERROR, var);
        }
        // Cheapest conversions win; among equals, the return type the
        // context wants; otherwise table order (float first).
        let scored: Vec<(u32, &Candidate)> = cands
            .iter()
            .filter_map(|c| {
                let arity_ok = if c.variadic {
                    args.len() >= c.params.len()
                } else {
                    args.len() == c.params.len()
                };
                if !arity_ok {
                    return None;
                }
                let mut cost = 0;
                for (i, (a, p)) in arg_types.iter().zip(&c.params).enumerate() {
                    // An output is written through: its variable must hold
                    // the parameter's type (point, vector and normal share
                    // one), no promotion.
                    let output = c.outputs.get(i).copied().unwrap_or(false);
                    let same_kind = a.base == p.base
                        || (a.base.is_spatial() && p.base.is_spatial())
                        || a.is_error();
                    if output && (!same_kind || a.array != p.array) {
                        return None;
                    }
                    cost += conversion_cost(*a, *p)?;
                }
                Some((cost, c))
            })
            .collect();
        let Some(best_cost) = scored.iter().map(|s| s.0).min() else {
            let mut d = Diagnostic::error(
                span,
                format!(
                    "no overload of '{}' takes ({})",
                    name.name,
                    describe(&arg_types)
                ),
            );
            for c in cands.iter().take(4) {
                d = d.with_note(format!(
                    "candidate: {} {}({}{})",
                    c.ret,
                    name.name,
                    describe(&c.params),
                    if c.variadic { ", ..." } else { "" }
                ));
            }
            if cands.len() > 4 {
                d = d.with_note(format!("and {} more", cands.len() - 4));
            }
            self.report(d);
            return (Type::ERROR, var);
        };
        let best: Vec<&Candidate> = scored
            .iter()
            .filter(|s| s.0 == best_cost)
            .map(|s| s.1)
            .collect();
        let chosen = want
            .and_then(|w| {
                best.iter().find(|c| c.ret.base == w).or_else(|| {
                    best.iter()
                        .find(|c| convertible(c.ret, Type::scalar(w)) && c.ret.base != Base::Float)
                })
            })
            .or(best.first())
            .copied();
        let Some(c) = chosen else {
            return (Type::ERROR, var);
        };
        if c.builtin {
            self.record_call(id, &c.params);
        }
        // Output arguments must be assignable and receive the result.
        for (i, a) in args.iter().enumerate() {
            if c.outputs.get(i).copied().unwrap_or(false) {
                self.write_target(a, Var::Varying, "an output argument");
            }
        }
        // (under a varying condition the variable turns varying, and a
        // grid sequence advanced by some points only would drift apart)
        let uniform_random =
            self.uniform_context && &*name.name == "random" && self.frame().varying == 0;
        let v = if c.always_varying && !uniform_random {
            Var::Varying
        } else {
            c.ret_detail.map_or(var, |d| d.join(var))
        };
        (c.ret, v)
    }

    fn binary(
        &mut self,
        op: BinaryOp,
        lhs: &Expr,
        rhs: &Expr,
        want: Option<Base>,
        span: Span,
    ) -> (Type, Var) {
        use BinaryOp::*;
        let arith = matches!(op, Add | Sub | Mul | Div);
        let hint = if arith { want } else { None };
        let (a, av) = self.expr(lhs, hint);
        let (b, bv) = self.expr(rhs, hint);
        let v = av.join(bv);
        if a.is_error() || b.is_error() {
            let t = if matches!(op, Eq | Ne | Lt | Le | Gt | Ge | And | Or) {
                Type::scalar(Base::Bool)
            } else {
                Type::ERROR
            };
            return (t, v);
        }
        let bad = |c: &mut Checker| {
            c.error(
                span,
                format!("cannot apply '{}' to {a} and {b}", op.symbol()),
            );
            (Type::ERROR, v)
        };
        if a.array.is_some() || b.array.is_some() {
            return bad(self);
        }
        // in arithmetic a relation is the float 1 or 0 (COMPAT.md)
        let as_float = |t: Base| {
            if arith && t == Base::Bool {
                Base::Float
            } else {
                t
            }
        };
        let (x, y) = (as_float(a.base), as_float(b.base));
        let result = match op {
            Add | Sub | Mul | Div => match (x, y) {
                (Base::Float, Base::Float) => Base::Float,
                (Base::Matrix, Base::Matrix)
                | (Base::Float, Base::Matrix)
                | (Base::Matrix, Base::Float)
                    if matches!(op, Mul | Div) =>
                {
                    Base::Matrix
                }
                (Base::Float, t) | (t, Base::Float) if t.is_triple() => t,
                (Base::Color, Base::Color) => Base::Color,
                // point - point is the vector between them.
                (Base::Point, Base::Point) if op == Sub => Base::Vector,
                (Base::Point, t) | (t, Base::Point)
                    if t.is_spatial() && matches!(op, Add | Sub) =>
                {
                    Base::Point
                }
                (p, q) if p.is_spatial() && q.is_spatial() => p,
                _ => return bad(self),
            },
            Dot if x.is_spatial() && y.is_spatial() => Base::Float,
            Cross if x.is_spatial() && y.is_spatial() => Base::Vector,
            Eq | Ne
                if x == y && x != Base::Void && x != Base::Bool
                    || convertible(a, b)
                    || convertible(b, a) =>
            {
                Base::Bool
            }
            Lt | Le | Gt | Ge if x == Base::Float && y == Base::Float => Base::Bool,
            And | Or
                if matches!(x, Base::Bool | Base::Float)
                    && matches!(y, Base::Bool | Base::Float) =>
            {
                Base::Bool
            }
            _ => return bad(self),
        };
        (Type::scalar(result), v)
    }

    fn assign(&mut self, op: AssignOp, target: &Expr, value: &Expr, span: Span) -> (Type, Var) {
        let (tt, _) = self.peek_target(target);
        let uniform = self.declared_uniform(target);
        let saved = std::mem::replace(&mut self.uniform_context, uniform);
        let (vt, vv) = self.expr(value, if tt.is_error() { None } else { Some(tt.base) });
        self.uniform_context = saved;
        let result = match op {
            AssignOp::Assign => vt,
            _ => {
                let bop = match op {
                    AssignOp::Add => BinaryOp::Add,
                    AssignOp::Sub => BinaryOp::Sub,
                    AssignOp::Mul => BinaryOp::Mul,
                    _ => BinaryOp::Div,
                };
                if tt.is_error() || vt.is_error() {
                    Type::ERROR
                } else {
                    // Reuse the operator rules on the already-typed operands.
                    let ok = tt.array.is_none()
                        && vt.array.is_none()
                        && (tt.base == vt.base
                            || vt.base == Base::Float
                            || tt.base.is_spatial() && vt.base.is_spatial()
                            || tt.base == Base::Matrix
                                && matches!(bop, BinaryOp::Mul | BinaryOp::Div)
                                && vt.base == Base::Matrix);
                    if !ok || !tt.base.is_numeric() {
                        self.error(
                            span,
                            format!("cannot apply '{}' to {tt} and {vt}", op.symbol()),
                        );
                        Type::ERROR
                    } else {
                        tt
                    }
                }
            }
        };
        if !convertible(result, tt) {
            self.error(
                value.span,
                format!("cannot assign {result} to a variable of type {tt}"),
            );
        }
        self.write_target(target, vv, "assignment");
        (tt, vv)
    }

    /// The type of an assignment target without marking it used.
    /// Whether `target` is (an element of) a variable declared `uniform`.
    fn declared_uniform(&mut self, target: &Expr) -> bool {
        match &target.kind {
            ExprKind::Ident(name) => matches!(
                self.frame().find(name),
                Some(Symbol::Var(v)) if v.detail == Some(Var::Uniform)
            ),
            ExprKind::Index { base, .. } => self.declared_uniform(base),
            _ => false,
        }
    }

    fn peek_target(&mut self, target: &Expr) -> (Type, Var) {
        match &target.kind {
            ExprKind::Ident(name) => match self.frame().find(name) {
                Some(Symbol::Var(v)) => (v.ty, Var::Uniform),
                _ => match globals::lookup(self.kind, name) {
                    Some(g) => (globals::ty(&g), g.var),
                    None => (Type::ERROR, Var::Uniform),
                },
            },
            ExprKind::Index { base, .. } => {
                let (t, v) = self.peek_target(base);
                (
                    if t.array.is_some() {
                        t.element()
                    } else {
                        Type::ERROR
                    },
                    v,
                )
            }
            _ => (Type::ERROR, Var::Uniform),
        }
    }

    /// Checks that `target` may be written with a value of storage `value`.
    pub(super) fn write_target(&mut self, target: &Expr, value: Var, what: &str) {
        let (name, span, index_var) = match &target.kind {
            ExprKind::Ident(n) => (n.clone(), target.span, Var::Uniform),
            ExprKind::Index { base, index } => {
                let iv = self.expr(index, Some(Base::Float)).1;
                match &base.kind {
                    ExprKind::Ident(n) => (n.clone(), base.span, iv),
                    _ => return,
                }
            }
            ExprKind::Error => return,
            // Not assignable: the parser has already reported it.
            _ => return,
        };
        let value = value.join(index_var);
        // "cannot assign to 'x'" / "cannot pass 'x' as output argument".
        let verb = if what == "assignment" {
            format!("cannot assign to '{name}'")
        } else {
            format!("cannot pass '{name}' as {what}")
        };
        if let Some(info) = self.frame().find_var_mut(&name).map(|v| v.clone()) {
            if !info.writable {
                let why = if info.kind == VarKind::FuncParam {
                    format!("{verb}: the parameter is not declared output")
                } else {
                    verb
                };
                self.report(
                    Diagnostic::error(span, why)
                        .with_related(info.decl, format!("'{name}' is declared here")),
                );
                return;
            }
            self.flow_into(&info, value, &name, span);
            return;
        }
        match globals::lookup(self.kind, &name) {
            Some(g) if !g.writable => {
                let kind = self
                    .kind
                    .map_or("this".to_string(), |k| format!("a {}", k.name()));
                self.error(
                    span,
                    format!("cannot assign to '{name}': it is read-only in {kind} shader"),
                );
            }
            Some(_) => {}
            None => {
                self.read_var(&name, span);
            }
        }
    }
}
