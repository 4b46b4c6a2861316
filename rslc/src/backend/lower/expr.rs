//! Expressions: operators, casts between spaces, folded constants.

use super::*;

impl<'a> Lower<'a> {
    pub(super) fn expr(&mut self, e: &Expr) -> Val {
        if self.depth >= MAX_DEPTH {
            if !self.too_deep {
                self.too_deep = true;
                self.error(
                    e.span,
                    format!(
                        "nested more than {MAX_DEPTH} levels deep: too deep for the WGSL back end"
                    ),
                );
            }
            return Val::new("0.0", Type::ERROR);
        }
        self.depth += 1;
        let v = stacker::maybe_grow(64 * 1024, 1024 * 1024, || self.expr_inner(e));
        self.depth -= 1;
        v
    }

    pub(super) fn expr_inner(&mut self, e: &Expr) -> Val {
        let ty = self.ty(e);
        match &e.kind {
            ExprKind::Number(n) => Val::new(num(*n), FLOAT),
            ExprKind::Str(s) => Val::new(hash_lit(s), STRING),
            ExprKind::Ident(name) => self.read_var(name, e.span),
            ExprKind::Index { base, index } => {
                let b = self.expr(base);
                let i = self.expr(index);
                let idx = self.index(&i, b.ty);
                Val::new(format!("{}[{idx}]", b.code), b.ty.element())
            }
            ExprKind::Call { name, args } => self.call(e.id, name, args, ty, e.span),
            ExprKind::Texture {
                kind,
                name,
                channel,
                args,
            } => self.texture(*kind, name, channel.as_deref(), args, ty, e.span),
            ExprKind::Tuple(items) => {
                let parts: Vec<String> = items
                    .iter()
                    .map(|i| {
                        let v = self.expr(i);
                        self.f(&v)
                    })
                    .collect();
                if ty.base == Base::Matrix {
                    Val::new(format!("mat4x4<f32>({})", parts.join(", ")), MATRIX)
                } else {
                    Val::new(format!("vec3<f32>({})", parts.join(", ")), ty)
                }
            }
            ExprKind::Array(_) => {
                self.error(e.span, "internal: array literal outside a declaration");
                Val::new("0.0", Type::ERROR)
            }
            ExprKind::Cast {
                ty: to,
                space,
                expr,
            } => {
                let to_t = Type::scalar(*to);
                let v = self.expr(expr);
                let code = self.coerce(&v, to_t);
                match space {
                    None => Val::new(code, to_t),
                    Some((s, sp)) => self.space_cast(&code, to_t, s, *sp),
                }
            }
            ExprKind::Unary { op, expr } => {
                let v = self.expr(expr);
                match op {
                    UnaryOp::Neg => Val::new(format!("(-{})", v.code), v.ty),
                    UnaryOp::Not => Val::new(format!("!{}", self.paren_cond(&v)), BOOL),
                }
            }
            ExprKind::Binary { op, lhs, rhs } => {
                let a = self.expr(lhs);
                let b = self.expr(rhs);
                self.binop(*op, a, b, ty)
            }
            ExprKind::Ternary {
                cond,
                then,
                otherwise,
            } => {
                let c = self.expr(cond);
                let c = self.cond(&c);
                let a = self.expr(then);
                let b = self.expr(otherwise);
                let (a, b) = (self.coerce(&a, ty), self.coerce(&b, ty));
                if ty.array.is_some() {
                    self.error(e.span, "'?:' on arrays is not supported");
                    return Val::new(a, ty);
                }
                if ty.base == Base::Matrix {
                    Val::new(format!("rsl_mat_select({b}, {a}, {c})"), ty)
                } else {
                    Val::new(format!("select({b}, {a}, {c})"), ty)
                }
            }
            ExprKind::Assign { op, target, value } => {
                let v = self.expr(value);
                let Some((lv, lt)) = self.lvalue(target) else {
                    return Val::new(zero(ty), ty);
                };
                let result = match op {
                    AssignOp::Assign => self.coerce(&v, lt),
                    _ => {
                        let bop = match op {
                            AssignOp::Add => BinaryOp::Add,
                            AssignOp::Sub => BinaryOp::Sub,
                            AssignOp::Mul => BinaryOp::Mul,
                            _ => BinaryOp::Div,
                        };
                        let r = self.binop(bop, Val::new(lv.clone(), lt), v, lt);
                        self.coerce(&r, lt)
                    }
                };
                self.store(&lv, lt, &result);
                Val::new(lv, lt)
            }
            ExprKind::Error => Val::new("0.0", Type::ERROR),
        }
    }

    pub(super) fn paren_cond(&self, v: &Val) -> String {
        let c = self.cond(v);
        if c.starts_with('(') || c.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            c
        } else {
            format!("({c})")
        }
    }

    pub(super) fn binop(&mut self, op: BinaryOp, a: Val, b: Val, ty: Type) -> Val {
        use BinaryOp::*;
        // in arithmetic a relation is the float 1 or 0 (COMPAT.md)
        let (a, b) = match op {
            Add | Sub | Mul | Div => {
                let float = |s: &Self, v: Val| match v.ty.base {
                    Base::Bool => Val::new(s.f(&v), FLOAT),
                    _ => v,
                };
                (float(self, a), float(self, b))
            }
            _ => (a, b),
        };
        let (x, y) = (a.ty.base, b.ty.base);
        match op {
            Add | Sub | Mul | Div => {
                let sym = op.symbol();
                if x == Base::Matrix || y == Base::Matrix {
                    let code = match (op, x, y) {
                        // RSL row vectors: A * B is WGSL B * A.
                        (Mul, Base::Matrix, Base::Matrix) => format!("({} * {})", b.code, a.code),
                        (Div, Base::Matrix, Base::Matrix) => {
                            format!("(rsl_inverse({}) * {})", b.code, a.code)
                        }
                        (Div, Base::Matrix, _) => format!("({} * (1.0 / {}))", a.code, b.code),
                        (Div, _, Base::Matrix) => {
                            format!("({} * rsl_inverse({}))", a.code, b.code)
                        }
                        // A float added to a matrix is the float times the
                        // identity (RSL's promotion); WGSL has no mat + f32.
                        (Add | Sub, _, _) => format!(
                            "({} {sym} {})",
                            self.coerce(&a, MATRIX),
                            self.coerce(&b, MATRIX)
                        ),
                        _ => format!("({} {sym} {})", a.code, b.code),
                    };
                    return Val::new(code, MATRIX);
                }
                Val::new(format!("({} {sym} {})", a.code, b.code), ty)
            }
            Dot => Val::new(format!("dot({}, {})", a.code, b.code), FLOAT),
            Cross => Val::new(format!("cross({}, {})", a.code, b.code), VECTOR),
            Eq | Ne => {
                let eq = op == Eq;
                let code = if x == Base::Matrix || y == Base::Matrix {
                    let c = format!(
                        "rsl_mat_eq({}, {})",
                        self.coerce(&a, MATRIX),
                        self.coerce(&b, MATRIX)
                    );
                    if eq {
                        c
                    } else {
                        format!("!{c}")
                    }
                } else if x.is_triple() || y.is_triple() {
                    let (p, q) = (self.v3(&a), self.v3(&b));
                    if eq {
                        format!("all({p} == {q})")
                    } else {
                        format!("any({p} != {q})")
                    }
                } else if x == Base::Bool || y == Base::Bool {
                    let (p, q) = (self.cond(&a), self.cond(&b));
                    format!("({p} {} {q})", op.symbol())
                } else {
                    format!("({} {} {})", a.code, op.symbol(), b.code)
                };
                Val::new(code, BOOL)
            }
            Lt | Le | Gt | Ge => Val::new(format!("({} {} {})", a.code, op.symbol(), b.code), BOOL),
            // Not short-circuiting: both sides may hold barriers, and RSL
            // expressions have no side effects that depend on the order.
            And => Val::new(format!("({} & {})", self.cond(&a), self.cond(&b)), BOOL),
            Or => Val::new(format!("({} | {})", self.cond(&a), self.cond(&b)), BOOL),
        }
    }

    /// The code of a space name for rsl_space_to_space: 0u for current.
    pub(super) fn space_code(&mut self, v: &Val, constant: Option<&str>) -> String {
        match constant {
            Some("current") | Some("camera") => "0u".into(),
            Some(s) => hash_lit(s),
            None => v.code.clone(),
        }
    }

    pub(super) fn space_cast(&mut self, code: &str, to: Type, space: &str, span: Span) -> Val {
        if to.base == Base::Color {
            return match consts::color_space_code(space) {
                Some(0) => Val::new(code, to),
                Some(c) => Val::new(format!("rsl_color_to_rgb({c}u, {code})"), to),
                None => {
                    self.error(span, format!("unknown colour space \"{space}\""));
                    Val::new(code, to)
                }
            };
        }
        if space == "current" || space == "camera" {
            return Val::new(code, to);
        }
        let m = format!("rsl_space_matrix(ctx, {})", hash_lit(space));
        let code = match to.base {
            Base::Point => format!("rsl_xform_point({m}, {code})"),
            Base::Vector => format!("rsl_xform_vector({m}, {code})"),
            Base::Normal => format!("rsl_xform_normal({m}, {code})"),
            _ => format!("({m} * {code})"),
        };
        Val::new(code, to)
    }

    pub(super) fn const_value(&self, e: &Expr) -> Option<consts::Value> {
        let env = |n: &str| self.lookup(n)?.konst.map(consts::Value::Str);
        consts::value_in(e, &env)
    }

    pub(super) fn const_str(&self, e: &Expr) -> Option<String> {
        match self.const_value(e)? {
            consts::Value::Str(s) => Some(s),
            _ => None,
        }
    }

    // ---- calls -------------------------------------------------------------
}
