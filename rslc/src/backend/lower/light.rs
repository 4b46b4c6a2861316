//! The light constructs: `illuminance` in surface shaders, `illuminate`
//! and `solar` in light shaders, light categories.

use super::*;

/// Whether the block (nested functions aside) has `illuminate` (`.0`) and
/// `solar` (`.1`) statements.
pub(super) fn light_constructs(b: &Block, found: &mut (bool, bool)) {
    struct Lights<'f>(&'f mut (bool, bool));
    impl Visit<'_> for Lights<'_> {
        fn visit_stmt(&mut self, s: &Stmt) {
            match s.kind {
                StmtKind::Illuminate { .. } => self.0 .0 = true,
                StmtKind::Solar { .. } => self.0 .1 = true,
                _ => {}
            }
            walk_stmt(self, s);
        }
        fn visit_expr(&mut self, _: &Expr) {}
        fn visit_function(&mut self, _: &Function) {}
    }
    Lights(found).visit_block(b);
}

impl<'a> Lower<'a> {
    pub(super) fn category_test(&mut self, e: &Expr, k: &str) -> String {
        let Some(cat) = self.const_str(e) else {
            self.error(e.span, "the illuminance category must be a constant string");
            return "true".into();
        };
        let mut terms = Vec::new();
        for c in cat.split(',').map(str::trim).filter(|c| !c.is_empty()) {
            match c.strip_prefix('-') {
                Some(n) => terms.push(format!("!rsl_light_matches(ctx, {k}, {})", hash_lit(n))),
                None => terms.push(format!("rsl_light_matches(ctx, {k}, {})", hash_lit(c))),
            }
        }
        if terms.is_empty() {
            "true".into()
        } else {
            format!("({})", terms.join(" | "))
        }
    }

    /// illuminance([category,] P [, axis, angle] [, name, value]...) body:
    /// a loop over the workgroup's largest light count (uniform, so the
    /// body may hold barriers), evaluating light k where the invocation
    /// has it, running the body where the light shines within the cone.
    pub(super) fn illuminance(&mut self, args: &'a [Expr], body: &'a Stmt, span: Span) {
        let mut i = 0;
        let mut category = None;
        if args
            .first()
            .is_some_and(|a| self.ty(a).base == Base::String)
        {
            category = Some(&args[0]);
            i = 1;
        }
        let Some(pos) = args.get(i) else {
            self.error(span, "illuminance needs a position");
            return;
        };
        let pos = self.expr(pos);
        let pos = self.hoist(Val::new(self.v3(&pos), POINT)).code;
        let cone = match (args.get(i + 1), args.get(i + 2)) {
            (Some(ax), Some(an))
                if self.ty(ax).base.is_spatial() && self.ty(an).base == Base::Float =>
            {
                let ax = self.expr(ax);
                let an = self.expr(an);
                let ax = self.hoist(Val::new(self.v3(&ax), VECTOR)).code;
                let an = self.hoist(Val::new(self.f(&an), FLOAT)).code;
                Some((ax, an))
            }
            _ => None,
        };
        let count = self.fresh("nl");
        let total = self.fresh("nlmax");
        let k = self.fresh("k");
        let lm = self.fresh("lm");
        let cm = self.fresh("cm");
        let ls = self.fresh("light");
        let outer = self.mask_or_active();
        self.line(format!(
            "let {count} = select(0u, rsl_light_count(ctx), (*ctx).is_active);"
        ));
        self.barriers += u32::from(self.barriers_allowed);
        self.line(format!("let {total} = rsl_wg_max(ctx, {count});"));
        self.line(format!("var {lm} = {outer};"));
        self.line(format!("var {k} = 0u;"));
        self.line("loop {");
        self.indent += 1;
        self.line(format!("if {k} >= {total} {{ break; }}"));
        self.line(format!(
            "var {ls} = RslLightSample(vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0), RSL_LIGHT_NONE);"
        ));
        self.line(format!("if {lm} & ({k} < {count}) {{"));
        self.line(format!("    {ls} = rsl_light_eval(ctx, {k}, {pos});"));
        self.line("}");
        let lsurf = self.fresh("Lsurf");
        self.line(format!("let {lsurf} = -{ls}.L;"));
        let mut test = format!("{lm} & ({ls}.state == RSL_LIGHT_LIT)");
        if let Some(c) = category {
            let t = self.category_test(c, &k);
            test.push_str(&format!(" & {t}"));
        }
        if let Some((ax, an)) = &cone {
            test.push_str(&format!(" & rsl_in_cone({lsurf}, {ax}, {an})"));
        }
        self.line(format!("var {cm} = {test};"));
        self.masks.push(Mask {
            var: lm.clone(),
            kind: MaskKind::Loop,
        });
        self.masks.push(Mask {
            var: cm.clone(),
            kind: MaskKind::LoopCont,
        });
        self.light_loops.push(k.clone());
        self.push_scope(false);
        for (name, code, t) in [
            ("L", lsurf.clone(), VECTOR),
            ("Cl", format!("{ls}.Cl"), COLOR),
            ("Ol", format!("{ls}.Ol"), COLOR),
        ] {
            self.bind(
                &Sym::from(name),
                Binding {
                    code,
                    ty: t,
                    param: None,
                    konst: None,
                },
            );
        }
        let (b, bar) = self.capture(|s| s.scoped(body));
        if bar {
            self.out.push_str(&b);
        } else {
            self.line(format!("if {cm} {{"));
            self.out.push_str(&b);
            self.line("}");
        }
        self.scopes.pop();
        self.light_loops.pop();
        self.masks.pop();
        self.masks.pop();
        self.line(format!("{k} += 1u;"));
        self.line("(*ctx).iterations += 1u;");
        self.indent -= 1;
        self.line("}");
    }

    /// illuminate(from [, axis, angle]) / solar([axis, angle]) in a light
    /// shader: sets L for the points inside the cone and runs the body there.
    pub(super) fn illuminate(&mut self, args: &'a [Expr], body: &'a Stmt, solar: bool) {
        let vals = self.args(args);
        let outer = self.mask_or_active();
        let m = self.fresh("m");
        let lv = self.fresh("Lv");
        self.info.globals_written.insert("L".into());
        // Not ambient any more, and not lit until inside the cone.
        self.line(format!(
            "(*ctx).light_state = select((*ctx).light_state, RSL_LIGHT_NONE, {outer} & ((*ctx).light_state == RSL_LIGHT_AMBIENT));"
        ));
        if solar {
            let dir = match vals.first() {
                Some(ax) => self.v3(ax),
                None => {
                    self.info.globals_read.insert("N".into());
                    "(-(*ctx).N)".to_string()
                }
            };
            self.line(format!("let {lv} = {dir};"));
            self.line(format!("var {m} = {outer};"));
        } else {
            self.info.globals_read.insert("Ps".into());
            let from = vals
                .first()
                .map_or("vec3<f32>(0.0)".to_string(), |v| self.v3(v));
            self.line(format!("let {lv} = (*ctx).Ps - {from};"));
            let cone = if vals.len() >= 3 {
                format!(
                    " & rsl_in_cone({lv}, {}, {})",
                    self.v3(&vals[1]),
                    self.f(&vals[2])
                )
            } else {
                String::new()
            };
            self.line(format!("var {m} = {outer}{cone};"));
        }
        self.line(format!("(*ctx).L = select((*ctx).L, {lv}, {m});"));
        self.line(format!(
            "(*ctx).light_state = select((*ctx).light_state, RSL_LIGHT_LIT, {m});"
        ));
        self.masks.push(Mask {
            var: m.clone(),
            kind: MaskKind::If,
        });
        let (b, _) = self.capture(|s| s.scoped(body));
        self.masks.pop();
        self.line(format!("if {m} {{"));
        self.out.push_str(&b);
        self.line("}");
    }
}
