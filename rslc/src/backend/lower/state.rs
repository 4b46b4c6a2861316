//! The lowering's working state: diagnostics, output lines and fresh
//! names, buffers captured for branches, barriers, masks and their stores,
//! scopes and bindings, globals, lvalues.

use super::*;

impl<'a> Lower<'a> {
    pub(super) fn error(&mut self, span: Span, msg: impl Into<String>) {
        self.diags.push(Diagnostic::error(span, msg));
    }

    pub(super) fn warn(&mut self, span: Span, msg: impl Into<String>) {
        self.diags.push(Diagnostic::warning(span, msg));
    }

    pub(super) fn line(&mut self, s: impl AsRef<str>) {
        for _ in 0..self.indent {
            self.out.push_str("    ");
        }
        self.out.push_str(s.as_ref());
        self.out.push('\n');
    }

    pub(super) fn fresh(&mut self, base: &str) -> String {
        let n = self.names.entry(base.to_string()).or_insert(0);
        *n += 1;
        if *n == 1 {
            base.to_string()
        } else {
            format!("{base}_{}", *n - 1)
        }
    }

    /// Emits `let t = code;` and returns `t`.
    pub(super) fn hoist(&mut self, v: Val) -> Val {
        if v.code
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_')
        {
            return v;
        }
        let t = self.fresh("t");
        self.line(format!("let {t} = {};", v.code));
        Val::new(t, v.ty)
    }

    /// Runs `f` into a separate buffer one level deeper; returns the code
    /// and whether it contains a barrier.
    pub(super) fn capture(&mut self, f: impl FnOnce(&mut Self)) -> (String, bool) {
        let saved = std::mem::take(&mut self.out);
        let before = self.barriers;
        self.indent += 1;
        f(self);
        self.indent -= 1;
        let body = std::mem::replace(&mut self.out, saved);
        (body, self.barriers != before)
    }

    pub(super) fn barrier(&mut self, span: Span, what: &str) -> bool {
        if !self.barriers_allowed {
            self.error(
                span,
                format!(
                    "{what} needs grid neighbours, which {} shaders do not have",
                    self.kind.name()
                ),
            );
            return false;
        }
        self.barriers += 1;
        true
    }

    pub(super) fn deriv(&mut self, span: Span, what: &str) -> bool {
        self.info.needs_derivatives = true;
        self.barrier(span, what)
    }

    pub(super) fn mask(&self) -> Option<String> {
        self.masks.last().map(|m| m.var.clone())
    }

    /// The current mask, or "the invocation is active" at the top level.
    pub(super) fn mask_or_active(&self) -> String {
        self.mask()
            .unwrap_or_else(|| "(*ctx).is_active".to_string())
    }

    pub(super) fn ty(&self, e: &Expr) -> Type {
        self.checked
            .type_of(e.id)
            .map(|t| t.0)
            .unwrap_or(Type::ERROR)
    }

    // ---- conversions -------------------------------------------------------

    pub(super) fn coerce(&self, v: &Val, to: Type) -> String {
        if to.array.is_some() || v.ty.array.is_some() || to.is_error() || v.ty.is_error() {
            return v.code.clone();
        }
        match (v.ty.base, to.base) {
            (a, b) if a == b => v.code.clone(),
            (a, b) if a.is_triple() && b.is_triple() => v.code.clone(),
            (Base::Float, b) if b.is_triple() => format!("vec3<f32>({})", v.code),
            (Base::Float, Base::Matrix) => format!("rsl_mat_scalar({})", v.code),
            (Base::Bool, Base::Float) => format!("rsl_bool_f({})", v.code),
            (Base::Float, Base::Bool) => format!("({} != 0.0)", v.code),
            _ => v.code.clone(),
        }
    }

    pub(super) fn cond(&self, v: &Val) -> String {
        self.coerce(v, BOOL)
    }

    pub(super) fn f(&self, v: &Val) -> String {
        self.coerce(v, FLOAT)
    }

    pub(super) fn v3(&self, v: &Val) -> String {
        self.coerce(v, VECTOR)
    }

    /// Assigns `value` to `lv` (of type `ty`) under `mask`.
    pub(super) fn store_masked(&mut self, lv: &str, ty: Type, value: &str, mask: Option<&str>) {
        let Some(m) = mask else {
            self.line(format!("{lv} = {value};"));
            return;
        };
        if let Some(n) = ty.array {
            let t = self.fresh("t");
            let i = self.fresh("i");
            self.line(format!("var {t} = {value};"));
            let sel = if ty.base == Base::Matrix {
                format!("rsl_mat_select({lv}[{i}], {t}[{i}], {m})")
            } else {
                format!("select({lv}[{i}], {t}[{i}], {m})")
            };
            self.line(format!(
                "for (var {i} = 0u; {i} < {n}u; {i}++) {{ {lv}[{i}] = {sel}; }}"
            ));
            return;
        }
        if ty.base == Base::Matrix {
            self.line(format!("{lv} = rsl_mat_select({lv}, {value}, {m});"));
        } else {
            self.line(format!("{lv} = select({lv}, {value}, {m});"));
        }
    }

    pub(super) fn store(&mut self, lv: &str, ty: Type, value: &str) {
        let m = self.mask();
        self.store_masked(lv, ty, value, m.as_deref());
    }

    // ---- names -------------------------------------------------------------

    pub(super) fn lookup(&self, name: &str) -> Option<Binding> {
        for s in self.scopes.iter().rev() {
            if let Some(b) = s.vars.get(name) {
                return Some(b.clone());
            }
            if s.frame {
                break;
            }
        }
        None
    }

    pub(super) fn lookup_extern(&self, name: &str) -> Option<Binding> {
        // Skip the current frame: externs name enclosing variables.
        let mut in_current = true;
        for s in self.scopes.iter().rev() {
            if !in_current {
                if let Some(b) = s.vars.get(name) {
                    return Some(b.clone());
                }
            }
            if s.frame {
                in_current = false;
            }
        }
        None
    }

    pub(super) fn bind(&mut self, name: &Sym, b: Binding) {
        if let Some(s) = self.scopes.last_mut() {
            s.vars.insert(name.clone(), b);
        }
    }

    pub(super) fn push_scope(&mut self, frame: bool) {
        self.scopes.push(Scope {
            vars: HashMap::new(),
            fns: HashMap::new(),
            frame,
        });
    }

    pub(super) fn global(&mut self, name: &str, span: Span, write: bool) -> Option<Val> {
        if name == "PI" && !write {
            return Some(Val::new("RSL_PI", FLOAT));
        }
        let g = globals::lookup(Some(self.kind), name)?;
        // a light's Ns is the surface normal at Ps: the context's N there
        let name = if name == "Ns" && !write { "N" } else { name };
        if !ctx_field(name) {
            self.error(
                span,
                format!("the global '{name}' is not supported by the WGSL back end"),
            );
            return Some(Val::new(zero(globals::ty(&g)), globals::ty(&g)));
        }
        if write {
            self.info.globals_written.insert(name.to_string());
        } else {
            self.info.globals_read.insert(name.to_string());
        }
        Some(Val::new(format!("(*ctx).{name}"), globals::ty(&g)))
    }

    pub(super) fn read_var(&mut self, name: &str, span: Span) -> Val {
        if let Some(b) = self.lookup(name) {
            return Val::new(b.code, b.ty);
        }
        if let Some(v) = self.global(name, span, false) {
            return v;
        }
        self.error(span, format!("internal: unresolved name '{name}'"));
        Val::new("0.0", Type::ERROR)
    }

    /// An assignable place: (WGSL lvalue, type).
    pub(super) fn lvalue(&mut self, e: &Expr) -> Option<(String, Type)> {
        match &e.kind {
            ExprKind::Ident(name) => {
                if let Some(b) = self.lookup(name) {
                    return Some((b.code, b.ty));
                }
                match self.global(name, e.span, true) {
                    Some(v) => Some((v.code, v.ty)),
                    None => {
                        self.error(e.span, format!("internal: unresolved name '{name}'"));
                        None
                    }
                }
            }
            ExprKind::Index { base, index } => {
                let (b, bt) = self.lvalue(base)?;
                let i = self.expr(index);
                let idx = self.index(&i, bt);
                Some((format!("{b}[{idx}]"), bt.element()))
            }
            _ => {
                self.error(e.span, "this expression cannot be assigned to");
                None
            }
        }
    }

    pub(super) fn index(&mut self, i: &Val, arr: Type) -> String {
        let n = arr.array.unwrap_or(1).max(1);
        let code = format!("min(u32(max({}, 0.0)), {}u)", self.f(i), n - 1);
        self.hoist(Val::new(code, FLOAT)).code
    }

    // ---- expressions -------------------------------------------------------
}
