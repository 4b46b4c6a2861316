//! The checker's driver: items, declarations and statements.

use super::globals;
use super::scope::{FnSig, Frame, Symbol, VarInfo, VarKind};
use super::types::{convertible, Base, Type, Var};
use crate::ast::*;
use crate::diag::Diagnostic;
use crate::span::Span;
use crate::token::Sym;
use std::collections::{HashMap, HashSet};

/// Upper bound on inference passes over one body; each pass that changes
/// something turns at least one variable varying, so real code needs few.
const MAX_PASSES: usize = 32;

/// What the checker found out about one expression.
pub(super) type Fact = (ExprId, Span, Type, Var);
/// A built-in call and the parameter types of the overload it resolved to.
pub(super) type CallParams = (ExprId, Vec<Type>);

pub struct Checker {
    diags: Vec<Diagnostic>,
    /// Suppresses diagnostics during inference passes.
    quiet: bool,
    pub(super) frames: Vec<Frame>,
    /// The shader type of the body being checked; `None` in functions.
    pub(super) kind: Option<ShaderKind>,
    /// Functions defined at file level (each file is its own namespace).
    pub(super) file_fns: HashMap<Sym, Vec<FnSig>>,
    /// Inferred storage class of locals without `uniform`/`varying`,
    /// keyed by declaration span.
    pub(super) inferred: HashMap<Span, Var>,
    /// Variables declared `uniform` that are assigned under a varying
    /// condition: varying, as other RenderMan compilers make them (with a
    /// warning), unless `strict` (then an error).
    promoted: HashSet<Span>,
    /// rslc's `--strict`: what other compilers accept but the RISpec does
    /// not is an error.
    pub strict: bool,
    changed: bool,
    /// Dedups diagnostics produced by multiple visits of nested functions.
    seen: HashSet<(Span, String)>,
    /// Unused-variable warnings are noise after syntax errors (the use may
    /// be in the statement that failed to parse).
    pub warn_unused: bool,
    /// Type and storage class of every expression, from the final pass.
    pub(super) types: Vec<Fact>,
    /// The parameter types of the built-in overload each call resolved to.
    call_params: Vec<CallParams>,
    /// Checking the value stored in a variable declared `uniform`: there
    /// `random()` is uniform, one number per grid (prman's and aqsl's
    /// `uniform color c = color(random(), random(), random())`; COMPAT.md).
    pub(super) uniform_context: bool,
}

pub(super) fn type_of(ts: &TypeSpec, array: &Option<ArrayDim>) -> Type {
    Type {
        base: ts.base,
        array: array.as_ref().map(|a| a.len.unwrap_or(0)),
    }
}

impl Checker {
    pub fn new() -> Self {
        Checker {
            diags: Vec::new(),
            quiet: false,
            frames: Vec::new(),
            kind: None,
            file_fns: HashMap::new(),
            inferred: HashMap::new(),
            promoted: HashSet::new(),
            strict: false,
            changed: false,
            seen: HashSet::new(),
            warn_unused: true,
            types: Vec::new(),
            call_params: Vec::new(),
            uniform_context: false,
        }
    }

    /// Diagnostics, expression facts, and each built-in call's resolved
    /// parameter types.
    pub fn finish(self) -> (Vec<Diagnostic>, Vec<Fact>, Vec<CallParams>) {
        (self.diags, self.types, self.call_params)
    }

    /// Records which overload's parameters a built-in call resolved to
    /// (the final pass only), so the lowering converts its arguments to
    /// exactly those types.
    pub(super) fn record_call(&mut self, id: ExprId, params: &[Type]) {
        if !self.quiet {
            self.call_params.push((id, params.to_vec()));
        }
    }

    pub(super) fn record(&mut self, e: &Expr, (t, v): (Type, Var)) {
        if !self.quiet {
            self.types.push((e.id, e.span, t, v));
        }
    }

    pub(super) fn report(&mut self, d: Diagnostic) {
        if !self.quiet && self.seen.insert((d.span, d.message.clone())) {
            self.diags.push(d);
        }
    }

    pub(super) fn error(&mut self, span: Span, msg: impl Into<String>) {
        self.report(Diagnostic::error(span, msg));
    }

    pub(super) fn frame(&mut self) -> &mut Frame {
        if self.frames.is_empty() {
            self.frames.push(Frame::new(None));
        }
        let last = self.frames.len() - 1;
        &mut self.frames[last]
    }

    /// Marks that an inferred local must be varying.
    pub(super) fn make_varying(&mut self, decl: Span) {
        if self.inferred.insert(decl, Var::Varying) != Some(Var::Varying) {
            self.changed = true;
        }
    }

    /// The effective storage class of a variable.
    pub(super) fn storage(&self, v: &VarInfo) -> Var {
        if self.promoted.contains(&v.decl) {
            return Var::Varying;
        }
        v.detail
            .unwrap_or_else(|| self.inferred.get(&v.decl).copied().unwrap_or(Var::Uniform))
    }

    pub fn unit(&mut self, unit: &TranslationUnit) {
        // Signatures first: functions may be called before their
        // definition in the file.
        let mut shader_names: HashMap<Sym, Span> = HashMap::new();
        for item in &unit.items {
            match item {
                Item::Function(f) => self.declare_file_fn(f),
                Item::Shader(s) => {
                    if let Some(prev) = shader_names.insert(s.name.name.clone(), s.name.span) {
                        let d = Diagnostic::error(
                            s.name.span,
                            format!("shader '{}' is defined more than once", s.name.name),
                        )
                        .with_related(prev, "previous definition is here");
                        self.report(d);
                    }
                }
            }
        }
        for item in &unit.items {
            match item {
                Item::Function(f) => self.body_with_inference(None, |c| c.function_body(f)),
                Item::Shader(s) => self.body_with_inference(Some(s.kind), |c| c.shader_body(s)),
            }
        }
    }

    /// Runs `f` quietly until inferred storage classes are stable, then
    /// once more reporting diagnostics.
    fn body_with_inference(&mut self, kind: Option<ShaderKind>, f: impl Fn(&mut Checker)) {
        self.kind = kind;
        let outer_quiet = self.quiet;
        self.quiet = true;
        for _ in 0..MAX_PASSES {
            self.changed = false;
            self.frames.clear();
            f(self);
            if !self.changed {
                break;
            }
        }
        self.quiet = outer_quiet;
        self.frames.clear();
        f(self);
    }

    fn signature(f: &Function) -> FnSig {
        FnSig {
            ret: f
                .ret
                .as_ref()
                .map_or(Type::scalar(Base::Void), |t| type_of(t, &None)),
            ret_detail: f.ret.as_ref().and_then(|t| t.detail),
            params: f
                .params
                .iter()
                .map(|p| (type_of(&p.ty, &p.array), p.output))
                .collect(),
            span: f.name.span,
        }
    }

    fn declare_file_fn(&mut self, f: &Function) {
        let sig = Self::signature(f);
        let overloads = self.file_fns.entry(f.name.name.clone()).or_default();
        if let Some(prev) = overloads.iter().find(|o| {
            o.params
                .iter()
                .map(|p| p.0)
                .eq(sig.params.iter().map(|p| p.0))
        }) {
            let d = Diagnostic::error(
                f.name.span,
                format!(
                    "function '{}' is already defined with these parameter types",
                    f.name.name
                ),
            )
            .with_related(prev.span, "previous definition is here");
            self.report(d);
            return;
        }
        overloads.push(sig);
    }

    fn shader_body(&mut self, s: &Shader) {
        self.frames.push(Frame::new(None));
        for p in &s.params {
            let ty = type_of(&p.ty, &p.array);
            match &p.default {
                Some(d) => {
                    let (vt, _) = self.init_expr(d, ty);
                    self.expect_convertible(
                        vt,
                        ty,
                        d.span,
                        &format!("default value of parameter '{}'", p.name.name),
                    );
                }
                None => self.error(
                    p.name.span,
                    format!("shader parameter '{}' needs a default value", p.name.name),
                ),
            }
            let info = VarInfo {
                ty,
                detail: Some(p.ty.detail.unwrap_or(Var::Uniform)),
                kind: VarKind::ShaderParam,
                writable: true,
                decl: p.name.span,
                used: true,
            };
            self.declare(&p.name, Symbol::Var(info));
        }
        self.block_stmts(&s.body);
        self.pop_frame();
    }

    fn function_body(&mut self, f: &Function) {
        let sig = Self::signature(f);
        self.frames.push(Frame::new(Some(sig.ret)));
        for p in &f.params {
            if let Some(d) = &p.default {
                self.error(d.span, "function parameters cannot have default values");
            }
            let info = VarInfo {
                ty: type_of(&p.ty, &p.array),
                detail: p.ty.detail,
                kind: VarKind::FuncParam,
                writable: p.output,
                decl: p.name.span,
                used: true,
            };
            self.declare(&p.name, Symbol::Var(info));
        }
        self.block_stmts(&f.body);
        self.pop_frame();
    }

    fn pop_frame(&mut self) {
        while self.frame().scopes.len() > 1 {
            self.pop_scope();
        }
        self.pop_scope();
        self.frames.pop();
    }

    pub(super) fn push_scope(&mut self) {
        self.frame().scopes.push(HashMap::new());
    }

    fn pop_scope(&mut self) {
        let Some(scope) = self.frame().scopes.pop() else {
            return;
        };
        let mut unused: Vec<(Span, Sym)> = scope
            .into_iter()
            .filter_map(|(name, s)| match s {
                Symbol::Var(v) if !v.used && v.kind == VarKind::Local => Some((v.decl, name)),
                _ => None,
            })
            .collect();
        unused.sort_by_key(|(s, _)| (s.file, s.start));
        if !self.warn_unused {
            return;
        }
        for (span, name) in unused {
            self.report(Diagnostic::warning(
                span,
                format!("unused variable '{name}'"),
            ));
        }
    }

    fn declare(&mut self, name: &Ident, sym: Symbol) {
        let scope = self.frame().scopes.last_mut();
        let Some(scope) = scope else { return };
        if let Some(prev) = scope.get(&name.name) {
            let prev_span = match prev {
                Symbol::Var(v) => v.decl,
                Symbol::Func(f) => f.first().map_or(name.span, |f| f.span),
            };
            let d = Diagnostic::error(name.span, format!("redefinition of '{}'", name.name))
                .with_related(prev_span, "previous definition is here");
            self.report(d);
            return;
        }
        scope.insert(name.name.clone(), sym);
    }

    fn block_stmts(&mut self, b: &Block) {
        for s in &b.stmts {
            self.stmt(s);
        }
    }

    fn stmt(&mut self, s: &Stmt) {
        // Statements nest as deep as the input (`while (1) while (1) ...`).
        stacker::maybe_grow(64 * 1024, 1024 * 1024, || self.stmt_inner(s));
    }

    fn stmt_inner(&mut self, s: &Stmt) {
        match &s.kind {
            StmtKind::Decl(d) => self.var_decl(d),
            StmtKind::Expr(e) => {
                self.expr(e, None);
            }
            StmtKind::Block(b) => {
                self.push_scope();
                self.block_stmts(b);
                self.pop_scope();
            }
            StmtKind::If {
                cond,
                then,
                otherwise,
            } => {
                let v = self.condition(cond);
                self.under(v, false, |c| {
                    c.scoped_stmt(then);
                    if let Some(o) = otherwise {
                        c.scoped_stmt(o);
                    }
                });
            }
            StmtKind::While { cond, body } => {
                let v = self.condition(cond);
                self.under(v, true, |c| c.scoped_stmt(body));
            }
            StmtKind::For {
                init,
                cond,
                step,
                body,
            } => {
                if let Some(i) = init {
                    self.expr(i, None);
                }
                let v = cond.as_ref().map_or(Var::Uniform, |c| self.condition(c));
                self.under(v, true, |c| {
                    c.scoped_stmt(body);
                    if let Some(st) = step {
                        c.expr(st, None);
                    }
                });
            }
            StmtKind::Illuminance { args, body } => {
                if matches!(self.kind, Some(k) if k != ShaderKind::Surface && k != ShaderKind::Volume)
                {
                    self.error(
                        s.span,
                        "illuminance is only allowed in surface and volume shaders",
                    );
                }
                self.light_loop_args("illuminance", args, s.span, true);
                // The body runs per light and per point: varying.
                self.under(Var::Varying, true, |c| c.scoped_stmt(body));
            }
            StmtKind::Gather { args, hit, miss } => {
                self.gather_args(args, s.span);
                // a loop over rays, per point: varying
                self.under(Var::Varying, true, |c| {
                    c.scoped_stmt(hit);
                    if let Some(m) = miss {
                        c.scoped_stmt(m);
                    }
                });
            }
            StmtKind::Illuminate { args, body } | StmtKind::Solar { args, body } => {
                let name = if matches!(s.kind, StmtKind::Illuminate { .. }) {
                    "illuminate"
                } else {
                    "solar"
                };
                if matches!(self.kind, Some(k) if k != ShaderKind::Light) {
                    self.error(s.span, format!("{name} is only allowed in light shaders"));
                }
                self.light_loop_args(name, args, s.span, name == "illuminate");
                self.under(Var::Varying, false, |c| c.scoped_stmt(body));
            }
            StmtKind::Break(n) | StmtKind::Continue(n) => {
                let what = if matches!(s.kind, StmtKind::Break(_)) {
                    "break"
                } else {
                    "continue"
                };
                let levels = n.unwrap_or(1);
                let loops = self.frame().loops;
                if loops == 0 {
                    self.error(s.span, format!("'{what}' outside of a loop"));
                } else if levels > loops {
                    self.error(
                        s.span,
                        format!(
                            "'{what} {levels}' leaves more loops than the {loops} enclosing it"
                        ),
                    );
                }
            }
            StmtKind::Return(value) => self.return_stmt(value.as_ref(), s.span),
            StmtKind::Function(f) => {
                let sig = Self::signature(f);
                // Overloads of a nested function share one symbol.
                let existing = self
                    .frame()
                    .scopes
                    .last_mut()
                    .and_then(|sc| sc.get_mut(&f.name.name));
                match existing {
                    Some(Symbol::Func(list)) => list.push(sig),
                    _ => self.declare(&f.name, Symbol::Func(vec![sig])),
                }
                self.function_body(f);
            }
            StmtKind::Empty | StmtKind::Error => {}
        }
    }

    /// A statement that is the body of a control construct gets its own
    /// scope (`if (x) float y = 1;` declares nothing outside). Only a bare
    /// declaration needs one: blocks open their own, and not stacking
    /// empty scopes keeps lookups cheap in long `else if` chains.
    fn scoped_stmt(&mut self, s: &Stmt) {
        let needs_scope = matches!(s.kind, StmtKind::Decl(_) | StmtKind::Function(_));
        if needs_scope {
            self.push_scope();
        }
        self.stmt(s);
        if needs_scope {
            self.pop_scope();
        }
    }

    /// Runs `f` inside control flow whose condition has storage `v`.
    fn under(&mut self, v: Var, is_loop: bool, f: impl FnOnce(&mut Checker)) {
        let varying = v == Var::Varying;
        {
            let fr = self.frame();
            fr.varying += u32::from(varying);
            fr.loops += u32::from(is_loop);
        }
        f(self);
        let fr = self.frame();
        fr.varying -= u32::from(varying);
        fr.loops -= u32::from(is_loop);
    }

    fn return_stmt(&mut self, value: Option<&Expr>, span: Span) {
        let ret = self.frame().ret;
        match (ret, value) {
            (None, Some(v)) => {
                self.expr(v, None);
                self.error(v.span, "a shader cannot return a value");
            }
            (None, None) => {}
            (Some(t), None) if t.base != Base::Void => {
                self.error(span, format!("missing return value of type {t}"))
            }
            (Some(_), None) => {}
            (Some(t), Some(v)) if t.base == Base::Void => {
                self.expr(v, None);
                self.error(v.span, "a void function cannot return a value");
            }
            (Some(t), Some(v)) => {
                let (vt, _) = self.expr(v, Some(t.base));
                self.expect_convertible(vt, t, v.span, "return value");
            }
        }
    }

    fn var_decl(&mut self, d: &VarDecl) {
        for v in &d.vars {
            let ty = type_of(&d.ty, &v.array);
            if ty.base == Base::Void {
                self.error(
                    v.name.span,
                    format!("variable '{}' declared void", v.name.name),
                );
            }
            if d.is_extern {
                self.extern_decl(v, ty);
                continue;
            }
            if matches!(ty.array, Some(0)) {
                self.error(
                    v.span,
                    format!("local array '{}' needs a size", v.name.name),
                );
            }
            let info = VarInfo {
                ty,
                detail: d.ty.detail,
                kind: VarKind::Local,
                writable: true,
                decl: v.name.span,
                used: false,
            };
            if let Some(init) = &v.init {
                let uniform = d.ty.detail == Some(Var::Uniform);
                let saved = std::mem::replace(&mut self.uniform_context, uniform);
                let (vt, vv) = self.init_expr(init, ty);
                self.uniform_context = saved;
                self.expect_convertible(
                    vt,
                    ty,
                    init.span,
                    &format!("initializer of '{}'", v.name.name),
                );
                self.flow_into(&info, vv, &v.name.name, init.span);
            }
            self.declare(&v.name, Symbol::Var(info));
        }
    }

    /// `extern T x;` names a variable of an enclosing function (or a
    /// global) inside a nested function.
    fn extern_decl(&mut self, v: &Declarator, ty: Type) {
        let name = &v.name.name;
        let outer = self.frames.len().saturating_sub(1);
        let found = self.frames[..outer]
            .iter_mut()
            .rev()
            .find_map(|f| f.find_var_mut(name))
            .map(|info| {
                info.used = true;
                info.clone()
            });
        let info = match found {
            Some(mut info) => {
                if info.ty != ty {
                    let d = Diagnostic::error(
                        v.span,
                        format!(
                            "extern '{name}' declared as {ty} but the variable is {}",
                            info.ty
                        ),
                    )
                    .with_related(info.decl, "variable declared here");
                    self.report(d);
                }
                info.kind = VarKind::Extern;
                info.used = true;
                info
            }
            None => match globals::lookup(self.kind, name) {
                Some(g) => {
                    if globals::ty(&g) != ty {
                        self.error(
                            v.span,
                            format!(
                                "extern '{name}' declared as {ty} but the global is {}",
                                globals::ty(&g)
                            ),
                        );
                    }
                    VarInfo {
                        ty,
                        detail: Some(g.var),
                        kind: VarKind::Extern,
                        writable: g.writable,
                        decl: v.name.span,
                        used: true,
                    }
                }
                // a global of other shader kinds (`extern point Ps` in a
                // surface's helper shared with lights): declaring it is
                // harmless, as in prman; a use is an error that says so
                None if self.kind.is_some() && globals::lookup(None, name).is_some() => {
                    return;
                }
                None => {
                    self.error(
                        v.name.span,
                        format!("extern variable '{name}' is not declared in an enclosing scope"),
                    );
                    VarInfo {
                        ty,
                        detail: Some(Var::Varying),
                        kind: VarKind::Extern,
                        writable: true,
                        decl: v.name.span,
                        used: true,
                    }
                }
            },
        };
        if v.init.is_some() {
            self.error(v.span, "an extern declaration cannot have an initializer");
        }
        self.declare(&v.name, Symbol::Var(info));
    }

    /// Records a value of storage `value` (under the current control flow)
    /// flowing into variable `target`: infers varying-ness or reports a
    /// varying-to-uniform error.
    pub(super) fn flow_into(&mut self, target: &VarInfo, value: Var, name: &str, span: Span) {
        let in_varying_flow = self.frame().varying > 0;
        if value == Var::Uniform && !in_varying_flow {
            return;
        }
        match (target.detail, target.kind) {
            (None, VarKind::Local) | (None, VarKind::Extern) => self.make_varying(target.decl),
            // Function parameters without a storage class are polymorphic.
            (None, _) => {}
            (Some(Var::Varying), _) => {}
            (Some(Var::Uniform), _) if value == Var::Uniform && !self.strict => {
                // A uniform value under a varying condition: the variable
                // differs between points, so it is varying (as prman's and
                // Aqsis's compilers make it), with a warning.
                if self.promoted.insert(target.decl) {
                    self.changed = true;
                }
                let d = Diagnostic::warning(
                    span,
                    format!(
                        "uniform variable '{name}' is assigned under a varying condition: it is varying here \
                         (as other RenderMan compilers make it; rslc --strict makes this an error)"
                    ),
                )
                .with_related(target.decl, format!("'{name}' is declared uniform here"));
                self.report(d);
            }
            (Some(Var::Uniform), _) => {
                let why = if value == Var::Varying {
                    format!("cannot assign a varying value to uniform variable '{name}'")
                } else {
                    format!("cannot assign to uniform variable '{name}' under a varying condition")
                };
                let d = Diagnostic::error(span, why)
                    .with_related(target.decl, format!("'{name}' is declared uniform here"));
                self.report(d);
            }
        }
    }

    pub(super) fn expect_convertible(&mut self, from: Type, to: Type, span: Span, what: &str) {
        if !convertible(from, to) {
            self.error(span, format!("{what}: cannot convert {from} to {to}"));
        }
    }

    /// `gather(category, P, dir, angle, samples [, "name", value ...])`.
    fn gather_args(&mut self, args: &[Expr], span: Span) {
        let types: Vec<(Type, Span)> = args
            .iter()
            .map(|a| (self.expr(a, None).0, a.span))
            .collect();
        if types.len() < 5 {
            self.error(
                span,
                "gather needs a category, a position, a direction, an angle and a sample count",
            );
            return;
        }
        let wanted = [
            (Base::String, "category of gather"),
            (Base::Point, "position of gather"),
            (Base::Vector, "direction of gather"),
            (Base::Float, "angle of gather"),
            (Base::Float, "sample count of gather"),
        ];
        for ((t, sp), (base, what)) in types.iter().zip(wanted) {
            if base == Base::String {
                if t.base != Base::String && !t.is_error() {
                    self.error(*sp, format!("the {what} must be a string, not {t}"));
                }
            } else {
                self.expect_convertible(*t, Type::scalar(base), *sp, what);
            }
        }
        self.name_value_pairs("gather", &types[5..]);
    }

    /// Classifies and checks the arguments of a light loop:
    /// `[category,] [position,] [axis, angle] [, "name", value]...`.
    fn light_loop_args(&mut self, name: &str, args: &[Expr], span: Span, has_position: bool) {
        let mut types: Vec<(Type, Span)> = args
            .iter()
            .map(|a| (self.expr(a, None).0, a.span))
            .collect();
        let mut i = 0;
        if name == "illuminance" && types.first().is_some_and(|t| t.0.base == Base::String) {
            i += 1; // category
        }
        if has_position {
            match types.get(i) {
                Some((t, sp)) => {
                    let (t, sp) = (*t, *sp);
                    self.expect_convertible(
                        t,
                        Type::scalar(Base::Point),
                        sp,
                        &format!("position of {name}"),
                    );
                    i += 1;
                }
                None => {
                    self.error(span, format!("{name} needs a position argument"));
                    return;
                }
            }
        }
        // Optional axis and angle: a spatial value then a float.
        if let (Some((a, _)), Some((b, _))) = (types.get(i), types.get(i + 1)) {
            if a.base.is_spatial() && b.base == Base::Float {
                i += 2;
            }
        }
        let rest = types.split_off(i.min(types.len()));
        if name != "illuminance" && !rest.is_empty() {
            self.error(
                rest[0].1,
                format!("unexpected argument to {name}: expected position, axis and angle"),
            );
            return;
        }
        self.name_value_pairs(name, &rest);
    }

    /// The `"name", value` pairs that end the arguments of `what`.
    fn name_value_pairs(&mut self, what: &str, rest: &[(Type, Span)]) {
        for pair in rest.chunks(2) {
            if pair[0].0.base != Base::String && !pair[0].0.is_error() {
                self.error(
                    pair[0].1,
                    format!(
                        "expected a parameter name (string) in {what}, found {}",
                        pair[0].0
                    ),
                );
            } else if pair.len() == 1 {
                self.error(pair[0].1, format!("parameter name in {what} has no value"));
            }
        }
    }
}
