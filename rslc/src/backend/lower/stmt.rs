//! Statements: declarations, predicated `if` and loops, `break`,
//! `continue`, `return`.

use super::*;

/// A loop's condition or step: RSL to lower, or WGSL made here.
enum Code<'a> {
    Rsl(&'a Expr),
    Wgsl(String),
}

/// Whether a `return` comes anywhere but as the block's last statement
/// (nested functions aside: they are inlined on their own).
pub(super) fn has_nonfinal_return(b: &Block) -> bool {
    struct Returns(bool);
    impl Visit<'_> for Returns {
        fn visit_stmt(&mut self, s: &Stmt) {
            self.0 |= matches!(s.kind, StmtKind::Return(_));
            walk_stmt(self, s);
        }
        fn visit_expr(&mut self, _: &Expr) {}
        fn visit_function(&mut self, _: &Function) {}
    }
    let n = b.stmts.len();
    b.stmts.iter().enumerate().any(|(i, s)| {
        if i + 1 == n && matches!(s.kind, StmtKind::Return(_)) {
            false
        } else {
            let mut r = Returns(false);
            r.visit_stmt(s);
            r.0
        }
    })
}

impl<'a> Lower<'a> {
    pub(super) fn stmt(&mut self, s: &'a Stmt) {
        if self.depth >= MAX_DEPTH {
            if !self.too_deep {
                self.too_deep = true;
                self.error(
                    s.span,
                    format!(
                        "nested more than {MAX_DEPTH} levels deep: too deep for the WGSL back end"
                    ),
                );
            }
            return;
        }
        // Statements count more: each level indents and adds masks.
        self.depth += 8;
        stacker::maybe_grow(64 * 1024, 1024 * 1024, || self.stmt_inner(s));
        self.depth -= 8;
    }

    pub(super) fn block(&mut self, b: &'a Block) {
        self.push_scope(false);
        for s in &b.stmts {
            self.stmt(s);
        }
        self.scopes.pop();
    }

    pub(super) fn scoped(&mut self, s: &'a Stmt) {
        self.push_scope(false);
        self.stmt(s);
        self.scopes.pop();
    }

    pub(super) fn stmt_inner(&mut self, s: &'a Stmt) {
        match &s.kind {
            StmtKind::Decl(d) => self.decl(d),
            StmtKind::Expr(e) => {
                let v = self.expr(e);
                // Calls with effects were emitted as statements already;
                // anything left is a pure value.
                let _ = v;
            }
            StmtKind::Block(b) => self.block(b),
            StmtKind::If {
                cond,
                then,
                otherwise,
            } => self.if_stmt(cond, then, otherwise.as_deref()),
            StmtKind::While { cond, body } => self.loop_stmt(s.span, None, Some(cond), None, body),
            StmtKind::For {
                init,
                cond,
                step,
                body,
            } => self.loop_stmt(s.span, init.as_ref(), cond.as_ref(), step.as_ref(), body),
            StmtKind::Illuminance { args, body } => self.illuminance(args, body, s.span),
            StmtKind::Gather { args, miss, .. } => self.gather(args, miss.as_deref(), s.span),
            StmtKind::Illuminate { args, body } => self.illuminate(args, body, false),
            StmtKind::Solar { args, body } => self.illuminate(args, body, true),
            StmtKind::Break(n) => self.leave(n.unwrap_or(1), false),
            StmtKind::Continue(n) => self.leave(n.unwrap_or(1), true),
            StmtKind::Return(v) => self.return_stmt(v.as_ref()),
            StmtKind::Function(f) => {
                if let Some(sc) = self.scopes.last_mut() {
                    sc.fns.entry(f.name.name.clone()).or_default().push(f);
                }
            }
            StmtKind::Empty | StmtKind::Error => {}
        }
    }

    pub(super) fn decl(&mut self, d: &'a VarDecl) {
        for v in &d.vars {
            let ty = Type {
                base: d.ty.base,
                array: v.array.as_ref().map(|a| a.len.unwrap_or(0)),
            };
            if d.is_extern {
                // Inside an illuminance body, L, Cl and Ol are the light's
                // (the loop sets those globals: `extern vector L` in a
                // function's light loop, Advanced RenderMan's LocIllum*)
                let light_global =
                    !self.light_loops.is_empty() && matches!(&*v.name.name, "L" | "Cl" | "Ol");
                let from_loop = light_global.then(|| self.lookup(&v.name.name)).flatten();
                let b = from_loop
                    .or_else(|| self.lookup_extern(&v.name.name))
                    .or_else(|| {
                        self.global(&v.name.name, v.name.span, false)
                            .map(|g| Binding {
                                code: g.code,
                                ty: g.ty,
                                param: None,
                                konst: None,
                            })
                    });
                if let Some(b) = b {
                    // Writes through an extern global are recorded at use.
                    if let Some(g) = b.code.strip_prefix("(*ctx).") {
                        self.info.globals_written.insert(g.to_string());
                    }
                    self.bind(&v.name.name, b);
                }
                continue;
            }
            let name = self.fresh(&format!("l_{}", v.name.name));
            let init = match &v.init {
                Some(Expr {
                    kind: ExprKind::Array(items),
                    ..
                }) => {
                    let parts: Vec<String> = items
                        .iter()
                        .map(|i| {
                            let x = self.expr(i);
                            self.coerce(&x, ty.element())
                        })
                        .collect();
                    Some(format!("{}({})", wgsl_type(ty), parts.join(", ")))
                }
                Some(e) => {
                    let x = self.expr(e);
                    Some(self.coerce(&x, ty))
                }
                None => None,
            };
            match init {
                Some(i) => self.line(format!("var {name}: {} = {i};", wgsl_type(ty))),
                None => self.line(format!("var {name}: {};", wgsl_type(ty))),
            }
            let konst = match (&v.init, ty.base, ty.array) {
                (Some(e), Base::String, None) if !self.assigned.contains(&v.name.name) => {
                    self.const_str(e)
                }
                _ => None,
            };
            self.bind(
                &v.name.name,
                Binding {
                    code: name,
                    ty,
                    param: None,
                    konst,
                },
            );
        }
    }

    pub(super) fn if_stmt(&mut self, cond: &'a Expr, then: &'a Stmt, otherwise: Option<&'a Stmt>) {
        let uniform = self
            .checked
            .type_of(cond.id)
            .is_some_and(|t| t.1 == crate::sema::types::Var::Uniform);
        let c = self.expr(cond);
        let c = self.cond(&c);
        let c = self.hoist(Val::new(c, BOOL)).code;
        if uniform {
            // A uniform condition is a plain branch, unless a barrier
            // inside needs the whole workgroup (then it is masked too: lanes
            // that left a loop may hold stale uniform values).
            let (tb, tbar) = self.capture(|s| s.scoped(then));
            let eb = otherwise.map(|o| self.capture(|s| s.scoped(o)));
            let ebar = eb.as_ref().is_some_and(|e| e.1);
            if !tbar && !ebar {
                self.line(format!("if {c} {{"));
                self.out.push_str(&tb);
                if let Some((eb, _)) = eb {
                    self.line("} else {");
                    self.out.push_str(&eb);
                }
                self.line("}");
                return;
            }
        }
        let outer = self.mask_or_active();
        for (branch, negate) in [(Some(then), false), (otherwise, true)] {
            let Some(branch) = branch else { continue };
            let m = self.fresh("m");
            let cc = if negate { format!("!{c}") } else { c.clone() };
            self.line(format!("var {m} = {outer} & {cc};"));
            self.masks.push(Mask {
                var: m.clone(),
                kind: MaskKind::If,
            });
            let (body, bar) = self.capture(|s| s.scoped(branch));
            self.masks.pop();
            if bar {
                self.line(format!("if rsl_wg_any(ctx, {m}) {{"));
            } else {
                self.line(format!("if {m} {{"));
            }
            self.out.push_str(&body);
            self.line("}");
        }
    }

    /// A loop, guarded: a lane whose invocation has run more loop
    /// iterations than the device allows (`rsl_loop_over`, the pipeline's
    /// budget) leaves it and reports the loop (`rsl_loop_cut`, by its index
    /// in [`super::ShaderInfo::loops`]), rather than being stopped by the
    /// driver mid-grid.
    pub(super) fn loop_stmt(
        &mut self,
        span: crate::span::Span,
        init: Option<&'a Expr>,
        cond: Option<&'a Expr>,
        step: Option<&'a Expr>,
        body: &'a Stmt,
    ) {
        if let Some(i) = init {
            self.expr(i);
        }
        self.guarded_loop(span, cond.map(Code::Rsl), step.map(Code::Rsl), body);
    }

    /// `gather`: this renderer traces no rays, so none hits anything: the
    /// `else` statement runs once per sample (the ray-hit statement and
    /// the output parameters are left alone), warned once per shader.
    pub(super) fn gather(
        &mut self,
        args: &'a [Expr],
        miss: Option<&'a Stmt>,
        span: crate::span::Span,
    ) {
        if self.fallbacks_warned.insert("gather".to_string()) {
            self.warn(
                span,
                "gather() is not supported by this renderer (it traces rays): no ray hits anything, so its else statement runs once per sample",
            );
        }
        let (Some(miss), Some(samples)) = (miss, args.get(4)) else {
            return;
        };
        let n = self.expr(samples);
        let n = self.f(&n);
        let (k, count) = (self.fresh("gk"), self.fresh("gn"));
        self.line(format!("let {count} = {n};"));
        self.line(format!("var {k} = 0.0;"));
        self.guarded_loop(
            span,
            Some(Code::Wgsl(format!("({k} < {count})"))),
            Some(Code::Wgsl(format!("{k} = {k} + 1.0;"))),
            miss,
        );
    }

    /// A loop (condition, step, body) with the loop guard.
    fn guarded_loop(
        &mut self,
        span: crate::span::Span,
        cond: Option<Code<'a>>,
        step: Option<Code<'a>>,
        body: &'a Stmt,
    ) {
        let lm = self.fresh("lm");
        let cm = self.fresh("cm");
        let id = match self.info.loops.iter().position(|l| *l == span) {
            Some(k) => k,
            None => {
                self.info.loops.push(span);
                self.info.loops.len() - 1
            }
        };
        let outer = self.mask_or_active();
        self.line(format!("var {lm} = {outer};"));
        self.masks.push(Mask {
            var: lm.clone(),
            kind: MaskKind::Loop,
        });
        let (inner, bar) = self.capture(|s| {
            match cond {
                Some(Code::Rsl(c)) => {
                    let v = s.expr(c);
                    let c = s.cond(&v);
                    s.line(format!("{lm} = {lm} & {c};"));
                }
                Some(Code::Wgsl(c)) => s.line(format!("{lm} = {lm} & {c};")),
                None => {}
            }
            s.line("if rsl_loop_over(ctx) {");
            s.line(format!("    if {lm} {{ rsl_loop_cut(ctx, {id}u); }}"));
            s.line(format!("    {lm} = false;"));
            s.line("}");
            s.line("@EXIT@");
            s.line(format!("var {cm} = {lm};"));
            s.masks.push(Mask {
                var: cm.clone(),
                kind: MaskKind::LoopCont,
            });
            s.scoped(body);
            s.masks.pop();
            match step {
                Some(Code::Rsl(st)) => {
                    s.expr(st);
                }
                Some(Code::Wgsl(st)) => s.line(st),
                None => {}
            }
            s.line("(*ctx).iterations += 1u;");
        });
        self.masks.pop();
        let exit = if bar {
            format!("if !rsl_wg_any(ctx, {lm}) {{ break; }}")
        } else {
            format!("if !{lm} {{ break; }}")
        };
        let inner = inner.replace("@EXIT@", &exit);
        self.line("loop {");
        self.out.push_str(&inner);
        self.line("}");
    }

    /// break / continue `levels` loops: the current lanes leave every mask
    /// up to that loop (for continue, up to its iteration mask).
    pub(super) fn leave(&mut self, levels: u32, cont: bool) {
        let Some(cur) = self.mask() else { return };
        let mut found = 0;
        let mut stop = None;
        for (i, m) in self.masks.iter().enumerate().rev() {
            if m.kind == MaskKind::Live {
                break;
            }
            if m.kind == MaskKind::Loop {
                found += 1;
                if found == levels {
                    stop = Some(if cont { i + 1 } else { i });
                    break;
                }
            }
        }
        let Some(stop) = stop else { return };
        let b = self.fresh("b");
        self.line(format!("let {b} = {cur};"));
        let vars: Vec<String> = self.masks[stop..].iter().map(|m| m.var.clone()).collect();
        for v in vars {
            self.line(format!("{v} = {v} & !{b};"));
        }
    }

    pub(super) fn return_stmt(&mut self, value: Option<&'a Expr>) {
        let (ret, needs_live) = match self.frames.last() {
            Some(f) => (f.ret.clone(), f.needs_live),
            None => return,
        };
        if let (Some(e), Some((r, t))) = (value, ret) {
            let v = self.expr(e);
            let code = self.coerce(&v, t);
            self.store(&r, t, &code);
        }
        if !needs_live {
            return;
        }
        let Some(cur) = self.mask() else { return };
        let Some(live) = self.masks.iter().rposition(|m| m.kind == MaskKind::Live) else {
            return;
        };
        let b = self.fresh("b");
        self.line(format!("let {b} = {cur};"));
        let vars: Vec<String> = self.masks[live..].iter().map(|m| m.var.clone()).collect();
        for v in vars {
            self.line(format!("{v} = {v} & !{b};"));
        }
    }
}
