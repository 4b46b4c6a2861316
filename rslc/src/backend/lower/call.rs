//! Calls: user functions (inlined, RSL has no recursion) and the
//! promotion of built-in arguments to the chosen overload.

use super::*;

impl<'a> Lower<'a> {
    pub(super) fn find_user_fn(&self, name: &str) -> Option<Vec<&'a Function>> {
        for s in self.scopes.iter().rev() {
            if let Some(f) = s.fns.get(name) {
                return Some(f.clone());
            }
        }
        self.file_fns.get(name).cloned()
    }

    pub(super) fn call(
        &mut self,
        id: ExprId,
        name: &Ident,
        args: &[Expr],
        ty: Type,
        span: Span,
    ) -> Val {
        if let Some(cands) = self.find_user_fn(&name.name) {
            let arg_types: Vec<Type> = args.iter().map(|a| self.ty(a)).collect();
            let best = cands
                .iter()
                .filter(|f| f.params.len() == args.len())
                .filter_map(|f| {
                    let mut cost = 0;
                    for (p, a) in f.params.iter().zip(&arg_types) {
                        let pt = crate::sema::types::Type {
                            base: p.ty.base,
                            array: p.array.as_ref().map(|d| d.len.unwrap_or(0)),
                        };
                        cost += crate::sema::types::conversion_cost(*a, pt)?;
                    }
                    let rt = f.ret.as_ref().map_or(VOID, |t| Type::scalar(t.base));
                    Some((cost, u32::from(rt != ty), *f))
                })
                .min_by_key(|(c, r, _)| (*c, *r));
            return match best {
                Some((_, _, f)) => self.inline_call(f, args, span),
                None => {
                    self.error(span, format!("internal: no overload of '{}'", name.name));
                    Val::new(zero(ty), ty)
                }
            };
        }
        self.builtin(id, &name.name, args, ty, span)
    }

    pub(super) fn inline_call(&mut self, f: &'a Function, args: &[Expr], span: Span) -> Val {
        let id = f as *const Function;
        if self.inlining.contains(&id) {
            self.error(
                span,
                format!(
                    "recursive call of '{}': RSL functions cannot recurse",
                    f.name.name
                ),
            );
            return Val::new("0.0", Type::ERROR);
        }
        let mut binds = Vec::new();
        for (p, a) in f.params.iter().zip(args) {
            let declared = Type {
                base: p.ty.base,
                array: p.array.as_ref().map(|d| d.len.unwrap_or(0)),
            };
            let at = self.ty(a);
            let pty = if declared.array == Some(0) {
                at
            } else {
                declared
            };
            if p.output {
                if let Some((lv, lt)) = self.lvalue(a) {
                    binds.push((
                        p.name.name.clone(),
                        Binding {
                            code: lv,
                            ty: if lt.array.is_some() { lt } else { pty },
                            param: None,
                            konst: None,
                        },
                    ));
                }
            } else {
                let v = self.expr(a);
                let name = self.fresh(&format!("a_{}", p.name.name));
                let code = self.coerce(&v, pty);
                self.line(format!("var {name}: {} = {code};", wgsl_type(pty)));
                binds.push((
                    p.name.name.clone(),
                    Binding {
                        code: name,
                        ty: pty,
                        param: None,
                        konst: None,
                    },
                ));
            }
        }
        let ret_t = f.ret.as_ref().map_or(VOID, |t| Type::scalar(t.base));
        let ret = if ret_t.base == Base::Void {
            None
        } else {
            let r = self.fresh(&format!("r_{}", f.name.name));
            self.line(format!("var {r}: {};", wgsl_type(ret_t)));
            Some((r, ret_t))
        };
        let needs_live = has_nonfinal_return(&f.body);
        let masks_before = self.masks.len();
        if needs_live {
            let live = self.fresh("live");
            let m = self.mask_or_active();
            self.line(format!("var {live} = {m};"));
            self.masks.push(Mask {
                var: live,
                kind: MaskKind::Live,
            });
        }
        self.inlining.push(id);
        self.frames.push(FnFrame {
            ret: ret.clone(),
            needs_live,
        });
        self.push_scope(true);
        for (n, b) in binds {
            self.bind(&n, b);
        }
        for s in &f.body.stmts {
            self.stmt(s);
        }
        self.scopes.pop();
        self.frames.pop();
        self.inlining.pop();
        self.masks.truncate(masks_before);
        match ret {
            Some((r, t)) => Val::new(r, t),
            None => Val::new("0.0", VOID),
        }
    }

    pub(super) fn args(&mut self, args: &[Expr]) -> Vec<Val> {
        args.iter().map(|a| self.expr(a)).collect()
    }

    /// The arguments of a built-in call converted to the parameter types of
    /// the overload the checker chose for it (`Checked::call_params`): a
    /// float passed where a point, vector, normal, colour or matrix is
    /// expected is promoted in the WGSL, as RSL promotes it. Other arguments
    /// pass unchanged (triples share one WGSL type).
    pub(super) fn promote_to_signature(&self, id: ExprId, args: Vec<Val>) -> Vec<Val> {
        let Some(params) = self.checked.call_params.get(&id) else {
            return args;
        };
        args.into_iter()
            .enumerate()
            .map(|(i, a)| match params.get(i) {
                Some(p)
                    if a.ty.base == Base::Float
                        && p.base != Base::Float
                        && a.ty.array.is_none()
                        && p.array.is_none() =>
                {
                    Val::new(self.coerce(&a, *p), *p)
                }
                _ => a,
            })
            .collect()
    }
}
