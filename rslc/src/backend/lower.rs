//! Lowering of one shader to WGSL with grid-SIMD semantics (see ABI.md).
//!
//! A shader runs over a whole grid at once. Every invocation of the
//! workgroup calls the generated function together, so control flow is
//! predicated: a conditional computes a mask (`m = outer & cond`), both
//! branches run, and every assignment under a mask is a `select`. A branch
//! or loop is a real WGSL branch as well, to skip work: per invocation
//! (`if m`) when nothing inside needs a barrier, else workgroup-wide
//! (`if rsl_wg_any(ctx, m)`), so barriers (derivatives, nested loops) are
//! always reached by the whole workgroup. `break`, `continue` and `return`
//! clear the lanes they leave from every enclosing mask. User functions are
//! inlined (RSL has no recursion), which gives each call site its own
//! storage classes, output parameters by reference and `extern` access.

use super::consts;
use super::hash::fnv1a32;
use crate::ast::*;
use crate::diag::Diagnostic;
use crate::sema::globals;
use crate::sema::types::{Base, Type};
use crate::sema::Checked;
use crate::span::Span;
use crate::token::Sym;
use crate::visit::{grow, walk_expr, walk_stmt, Visit};
use reyes_shaderlibs::abi;
use std::collections::{BTreeSet, HashMap};

/// One parameter of a shader's parameter block.
#[derive(Clone, Debug)]
pub struct ParamInfo {
    pub name: String,
    pub ty: Type,
    pub storage: &'static str,
    pub default: consts::Const,
    pub output: bool,
    pub offset: u32,
    pub words: u32,
    pub accessor: String,
}

/// What the manifest says about one shader.
#[derive(Clone, Debug, Default)]
pub struct ShaderInfo {
    pub params: Vec<ParamInfo>,
    pub param_words: u32,
    pub globals_read: BTreeSet<String>,
    pub globals_written: BTreeSet<String>,
    /// (kind, name) of lookups whose file name is a constant string.
    pub textures: BTreeSet<(String, String)>,
    /// Parameters used as texture names.
    pub texture_params: BTreeSet<String>,
    pub needs_derivatives: bool,
    pub light_categories: Vec<String>,
    pub light_type: Option<&'static str>,
}

pub struct ShaderOut {
    pub name: String,
    pub kind: ShaderKind,
    pub entry: String,
    pub wgsl: String,
    pub info: ShaderInfo,
}

/// The prefix of generated entry points: `sh_<shader>`.
pub const NAMESPACE: &str = "sh";

const FLOAT: Type = Type::scalar(Base::Float);
const BOOL: Type = Type::scalar(Base::Bool);
const STRING: Type = Type::scalar(Base::String);
const COLOR: Type = Type::scalar(Base::Color);
const POINT: Type = Type::scalar(Base::Point);
const VECTOR: Type = Type::scalar(Base::Vector);
const MATRIX: Type = Type::scalar(Base::Matrix);
const VOID: Type = Type::scalar(Base::Void);

#[derive(Clone, Debug)]
struct Val {
    code: String,
    ty: Type,
}

impl Val {
    fn new(code: impl Into<String>, ty: Type) -> Val {
        Val {
            code: code.into(),
            ty,
        }
    }
}

#[derive(Clone, Debug)]
struct Binding {
    code: String,
    ty: Type,
    /// The value of a string local that is never assigned after its
    /// constant initializer (string functions fold through it).
    konst: Option<String>,
    /// The shader parameter it is (for the manifest's texture parameters).
    param: Option<String>,
}

struct Scope<'a> {
    vars: HashMap<Sym, Binding>,
    fns: HashMap<Sym, Vec<&'a Function>>,
    /// The first scope of a shader or function body.
    frame: bool,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum MaskKind {
    If,
    Loop,
    LoopCont,
    Live,
}

struct Mask {
    var: String,
    kind: MaskKind,
}

struct FnFrame {
    ret: Option<(String, Type)>,
    needs_live: bool,
}

pub fn wgsl_type(t: Type) -> String {
    let e = match t.base {
        Base::Float | Base::Error => "f32",
        Base::String => "u32",
        Base::Bool => "bool",
        Base::Matrix => "mat4x4<f32>",
        Base::Void => "void",
        Base::Color | Base::Point | Base::Vector | Base::Normal => "vec3<f32>",
    };
    match t.array {
        Some(n) => format!("array<{e}, {n}>"),
        None => e.to_string(),
    }
}

/// Words one value of `t` takes in a parameter block.
pub fn words(t: Type) -> u32 {
    let e = match t.base {
        Base::Matrix => abi::MATRIX_WORDS,
        b if b.is_triple() => abi::TRIPLE_WORDS,
        _ => abi::SCALAR_WORDS,
    };
    e * t.array.unwrap_or(1).max(1)
}

pub fn num(x: f64) -> String {
    let f = x as f32;
    if !f.is_finite() {
        return if f > 0.0 {
            "3.4e38".into()
        } else {
            "(-3.4e38)".into()
        };
    }
    let s = format!("{f:?}");
    if f < 0.0 || s.starts_with('-') {
        format!("({s})")
    } else {
        s
    }
}

/// A string constant: its hash, with the text in a comment when that is
/// safe to print.
pub fn hash_lit(s: &str) -> String {
    let h = fnv1a32(s.as_bytes());
    let printable = s.len() <= 40
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || " _-.,:+".contains(c));
    if printable {
        format!("{h:#010x}u /* \"{s}\" */")
    } else {
        format!("{h:#010x}u")
    }
}

fn zero(t: Type) -> String {
    match (t.array, t.base) {
        (Some(_), _) => format!("{}()", wgsl_type(t)),
        (_, Base::Float | Base::Error) => "0.0".into(),
        (_, Base::String) => "0u".into(),
        (_, Base::Bool) => "false".into(),
        (_, Base::Matrix) => "rsl_mat_scalar(0.0)".into(),
        (_, Base::Void) => "0.0".into(),
        _ => "vec3<f32>(0.0)".into(),
    }
}

/// Globals that live in the shading context, by RSL name.
fn ctx_field(name: &str) -> bool {
    abi::CONTEXT_GLOBALS.contains(&name)
}

/// Whether a `return` comes anywhere but as the block's last statement
/// (nested functions aside: they are inlined on their own).
fn has_nonfinal_return(b: &Block) -> bool {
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

/// Whether the block (nested functions aside) has `illuminate` (`.0`) and
/// `solar` (`.1`) statements.
fn light_constructs(b: &Block, found: &mut (bool, bool)) {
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

pub struct Lower<'a> {
    checked: &'a Checked,
    kind: ShaderKind,
    file_fns: &'a HashMap<Sym, Vec<&'a Function>>,
    out: String,
    indent: usize,
    names: HashMap<String, u32>,
    scopes: Vec<Scope<'a>>,
    masks: Vec<Mask>,
    frames: Vec<FnFrame>,
    /// Light index variables of the enclosing illuminance loops.
    light_loops: Vec<String>,
    inlining: Vec<*const Function>,
    barriers: u32,
    /// Light shaders run inside the pipeline's light dispatch, which may
    /// be non-uniform: no barriers there.
    barriers_allowed: bool,
    diags: Vec<Diagnostic>,
    info: ShaderInfo,
    span: Span,
    /// Names that may be written after their declaration (assignment
    /// targets, call arguments): never constant.
    assigned: std::collections::HashSet<Sym>,
    /// Nesting depth of expressions and statements, bounded by MAX_DEPTH.
    depth: u32,
    too_deep: bool,
}

/// Deeper code is rejected: naga's parser and the drivers recurse too.
const MAX_DEPTH: u32 = 256;

impl<'a> Lower<'a> {
    fn error(&mut self, span: Span, msg: impl Into<String>) {
        self.diags.push(Diagnostic::error(span, msg));
    }

    fn warn(&mut self, span: Span, msg: impl Into<String>) {
        self.diags.push(Diagnostic::warning(span, msg));
    }

    fn line(&mut self, s: impl AsRef<str>) {
        for _ in 0..self.indent {
            self.out.push_str("    ");
        }
        self.out.push_str(s.as_ref());
        self.out.push('\n');
    }

    fn fresh(&mut self, base: &str) -> String {
        let n = self.names.entry(base.to_string()).or_insert(0);
        *n += 1;
        if *n == 1 {
            base.to_string()
        } else {
            format!("{base}_{}", *n - 1)
        }
    }

    /// Emits `let t = code;` and returns `t`.
    fn hoist(&mut self, v: Val) -> Val {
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
    fn capture(&mut self, f: impl FnOnce(&mut Self)) -> (String, bool) {
        let saved = std::mem::take(&mut self.out);
        let before = self.barriers;
        self.indent += 1;
        f(self);
        self.indent -= 1;
        let body = std::mem::replace(&mut self.out, saved);
        (body, self.barriers != before)
    }

    fn barrier(&mut self, span: Span, what: &str) -> bool {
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

    fn deriv(&mut self, span: Span, what: &str) -> bool {
        self.info.needs_derivatives = true;
        self.barrier(span, what)
    }

    fn mask(&self) -> Option<String> {
        self.masks.last().map(|m| m.var.clone())
    }

    /// The current mask, or "the invocation is active" at the top level.
    fn mask_or_active(&self) -> String {
        self.mask()
            .unwrap_or_else(|| "(*ctx).is_active".to_string())
    }

    fn ty(&self, e: &Expr) -> Type {
        self.checked
            .type_of(e.id)
            .map(|t| t.0)
            .unwrap_or(Type::ERROR)
    }

    // ---- conversions -------------------------------------------------------

    fn coerce(&self, v: &Val, to: Type) -> String {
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

    fn cond(&self, v: &Val) -> String {
        self.coerce(v, BOOL)
    }

    fn f(&self, v: &Val) -> String {
        self.coerce(v, FLOAT)
    }

    fn v3(&self, v: &Val) -> String {
        self.coerce(v, VECTOR)
    }

    /// Assigns `value` to `lv` (of type `ty`) under `mask`.
    fn store_masked(&mut self, lv: &str, ty: Type, value: &str, mask: Option<&str>) {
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

    fn store(&mut self, lv: &str, ty: Type, value: &str) {
        let m = self.mask();
        self.store_masked(lv, ty, value, m.as_deref());
    }

    // ---- names -------------------------------------------------------------

    fn lookup(&self, name: &str) -> Option<Binding> {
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

    fn lookup_extern(&self, name: &str) -> Option<Binding> {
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

    fn bind(&mut self, name: &Sym, b: Binding) {
        if let Some(s) = self.scopes.last_mut() {
            s.vars.insert(name.clone(), b);
        }
    }

    fn push_scope(&mut self, frame: bool) {
        self.scopes.push(Scope {
            vars: HashMap::new(),
            fns: HashMap::new(),
            frame,
        });
    }

    fn global(&mut self, name: &str, span: Span, write: bool) -> Option<Val> {
        if name == "PI" && !write {
            return Some(Val::new("RSL_PI", FLOAT));
        }
        let g = globals::lookup(Some(self.kind), name)?;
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

    fn read_var(&mut self, name: &str, span: Span) -> Val {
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
    fn lvalue(&mut self, e: &Expr) -> Option<(String, Type)> {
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

    fn index(&mut self, i: &Val, arr: Type) -> String {
        let n = arr.array.unwrap_or(1).max(1);
        let code = format!("min(u32(max({}, 0.0)), {}u)", self.f(i), n - 1);
        self.hoist(Val::new(code, FLOAT)).code
    }

    // ---- expressions -------------------------------------------------------

    fn expr(&mut self, e: &Expr) -> Val {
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

    fn expr_inner(&mut self, e: &Expr) -> Val {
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

    fn paren_cond(&self, v: &Val) -> String {
        let c = self.cond(v);
        if c.starts_with('(') || c.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            c
        } else {
            format!("({c})")
        }
    }

    fn binop(&mut self, op: BinaryOp, a: Val, b: Val, ty: Type) -> Val {
        use BinaryOp::*;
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
    fn space_code(&mut self, v: &Val, constant: Option<&str>) -> String {
        match constant {
            Some("current") | Some("camera") => "0u".into(),
            Some(s) => hash_lit(s),
            None => v.code.clone(),
        }
    }

    fn space_cast(&mut self, code: &str, to: Type, space: &str, span: Span) -> Val {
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

    fn const_value(&self, e: &Expr) -> Option<consts::Value> {
        let env = |n: &str| self.lookup(n)?.konst.map(consts::Value::Str);
        consts::value_in(e, &env)
    }

    fn const_str(&self, e: &Expr) -> Option<String> {
        match self.const_value(e)? {
            consts::Value::Str(s) => Some(s),
            _ => None,
        }
    }

    // ---- calls -------------------------------------------------------------

    fn find_user_fn(&self, name: &str) -> Option<Vec<&'a Function>> {
        for s in self.scopes.iter().rev() {
            if let Some(f) = s.fns.get(name) {
                return Some(f.clone());
            }
        }
        self.file_fns.get(name).cloned()
    }

    fn call(&mut self, id: ExprId, name: &Ident, args: &[Expr], ty: Type, span: Span) -> Val {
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

    fn inline_call(&mut self, f: &'a Function, args: &[Expr], span: Span) -> Val {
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

    fn args(&mut self, args: &[Expr]) -> Vec<Val> {
        args.iter().map(|a| self.expr(a)).collect()
    }

    /// The arguments of a built-in call converted to the parameter types of
    /// the overload the checker chose for it (`Checked::call_params`): a
    /// float passed where a point, vector, normal, colour or matrix is
    /// expected is promoted in the WGSL, as RSL promotes it. Other arguments
    /// pass unchanged (triples share one WGSL type).
    fn promote_to_signature(&self, id: ExprId, args: Vec<Val>) -> Vec<Val> {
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

    fn builtin(&mut self, id: ExprId, name: &str, args: &[Expr], ty: Type, span: Span) -> Val {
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
        let at = |i: usize| a.get(i).map_or(Type::ERROR, |v| v.ty);
        let triple_ret = ty.base.is_triple();
        let call1 = |s: &Self, f: &str| {
            // RSL's names that WGSL spells otherwise.
            let f = if f == "inversesqrt" { "inverseSqrt" } else { f };
            Val::new(format!("{f}({})", s.f(&a[0])), FLOAT)
        };
        let v = match (name, a.len()) {
            (
                "sin" | "cos" | "tan" | "asin" | "acos" | "atan" | "radians" | "degrees" | "sqrt"
                | "inversesqrt" | "exp" | "log" | "abs" | "sign" | "floor" | "ceil" | "round",
                1,
            ) => call1(self, name),
            ("atan", 2) => Val::new(
                format!("atan2({}, {})", self.f(&a[0]), self.f(&a[1])),
                FLOAT,
            ),
            ("log", 2) => Val::new(
                format!("rsl_log_base({}, {})", self.f(&a[0]), self.f(&a[1])),
                FLOAT,
            ),
            ("pow", 2) => Val::new(format!("pow({}, {})", self.f(&a[0]), self.f(&a[1])), FLOAT),
            ("mod", 2) => Val::new(
                format!("rsl_mod({}, {})", self.f(&a[0]), self.f(&a[1])),
                FLOAT,
            ),
            ("min" | "max" | "clamp", _) => {
                let parts: Vec<String> = a.iter().map(|v| self.coerce(v, ty)).collect();
                Val::new(format!("{name}({})", parts.join(", ")), ty)
            }
            ("mix", 3) => Val::new(
                format!(
                    "mix({}, {}, {})",
                    self.coerce(&a[0], ty),
                    self.coerce(&a[1], ty),
                    self.f(&a[2])
                ),
                ty,
            ),
            ("step", 2) => Val::new(format!("step({}, {})", self.f(&a[0]), self.f(&a[1])), FLOAT),
            ("smoothstep", 3) => Val::new(
                format!(
                    "rsl_smoothstep({}, {}, {})",
                    self.f(&a[0]),
                    self.f(&a[1]),
                    self.f(&a[2])
                ),
                FLOAT,
            ),
            ("filterstep", n) if n >= 2 => {
                let two = n >= 3 && at(2).base == Base::Float;
                let mut width = "1.0".to_string();
                let first_opt = if two { 3 } else { 2 };
                for pair in args[first_opt.min(n)..].chunks(2) {
                    match (self.const_str(&pair[0]), pair.get(1)) {
                        (Some(s), Some(_)) if s == "width" => {
                            let i = first_opt + 1;
                            width = self.f(&a[i.min(n - 1)]);
                        }
                        _ => self.warn(pair[0].span, "filterstep option ignored"),
                    }
                }
                if two {
                    Val::new(
                        format!(
                            "rsl_filterstep2({}, {}, {})",
                            self.f(&a[0]),
                            self.f(&a[1]),
                            self.f(&a[2])
                        ),
                        FLOAT,
                    )
                } else {
                    self.deriv(span, "filterstep");
                    Val::new(
                        format!(
                            "rsl_filterstep(ctx, {}, {}, {width})",
                            self.f(&a[0]),
                            self.f(&a[1])
                        ),
                        FLOAT,
                    )
                }
            }
            ("filterwidth", 1) => {
                self.deriv(span, "filterwidth");
                Val::new(format!("rsl_filterwidth(ctx, {})", self.f(&a[0])), FLOAT)
            }
            ("xcomp" | "ycomp" | "zcomp", 1) => {
                let c = &name[..1];
                Val::new(format!("({}).{c}", a[0].code), FLOAT)
            }
            ("setxcomp" | "setycomp" | "setzcomp", 2) => {
                let i = match &name[3..4] {
                    "x" => "0.0",
                    "y" => "1.0",
                    _ => "2.0",
                };
                if let Some((lv, lt)) = self.lvalue(&args[0]) {
                    let value = format!("rsl_setcomp({lv}, {i}, {})", self.f(&a[1]));
                    self.store(&lv, lt, &value);
                }
                Val::new("0.0", VOID)
            }
            ("length", 1) => Val::new(format!("length({})", a[0].code), FLOAT),
            ("normalize", 1) => Val::new(format!("normalize({})", a[0].code), ty),
            ("distance", 2) => Val::new(format!("distance({}, {})", a[0].code, a[1].code), FLOAT),
            ("ptlined", 3) => Val::new(
                format!("rsl_ptlined({}, {}, {})", a[0].code, a[1].code, a[2].code),
                FLOAT,
            ),
            ("faceforward", 2) => {
                self.info.globals_read.insert("Ng".into());
                Val::new(
                    format!("rsl_faceforward({}, {}, (*ctx).Ng)", a[0].code, a[1].code),
                    ty,
                )
            }
            ("faceforward", 3) => Val::new(
                format!(
                    "rsl_faceforward({}, {}, {})",
                    a[0].code, a[1].code, a[2].code
                ),
                ty,
            ),
            ("reflect", 2) => Val::new(format!("reflect({}, {})", a[0].code, a[1].code), VECTOR),
            ("refract", 3) => Val::new(
                format!("refract({}, {}, {})", a[0].code, a[1].code, self.f(&a[2])),
                VECTOR,
            ),
            ("fresnel", 5 | 7) => {
                let fr = self.fresh("fr");
                self.line(format!(
                    "let {fr} = rsl_fresnel({}, {}, {});",
                    a[0].code,
                    a[1].code,
                    self.f(&a[2])
                ));
                let fields = ["kr", "kt", "r", "t"];
                for (i, field) in fields.iter().enumerate().take(a.len() - 3) {
                    if let Some((lv, lt)) = self.lvalue(&args[3 + i]) {
                        self.store(&lv, lt, &format!("{fr}.{field}"));
                    }
                }
                Val::new("0.0", VOID)
            }
            ("transform" | "vtransform" | "ntransform", n) => {
                let x = match name {
                    "transform" => "rsl_xform_point",
                    "vtransform" => "rsl_xform_vector",
                    _ => "rsl_xform_normal",
                };
                let last = &a[n - 1];
                let cs: Vec<Option<String>> = args.iter().map(|e| self.const_str(e)).collect();
                let m = match (n, at(0).base, at(1).base) {
                    (2, Base::String, _) => {
                        let to = self.space_code(&a[0], cs[0].as_deref());
                        if to == "0u" {
                            None
                        } else {
                            Some(format!("rsl_space_to_space(ctx, 0u, {to})"))
                        }
                    }
                    (2, _, _) => Some(a[0].code.clone()),
                    (3, Base::String, Base::String) => {
                        let from = self.space_code(&a[0], cs[0].as_deref());
                        let to = self.space_code(&a[1], cs[1].as_deref());
                        if from == "0u" && to == "0u" {
                            None
                        } else {
                            Some(format!("rsl_space_to_space(ctx, {from}, {to})"))
                        }
                    }
                    _ => {
                        let from = self.space_code(&a[0], cs[0].as_deref());
                        Some(format!(
                            "({} * rsl_space_to_space(ctx, {from}, 0u))",
                            a[1].code
                        ))
                    }
                };
                match m {
                    None => Val::new(last.code.clone(), ty),
                    Some(m) => Val::new(format!("{x}({m}, {})", last.code), ty),
                }
            }
            ("depth", 1) => Val::new(format!("rsl_depth(ctx, {})", a[0].code), FLOAT),
            ("calculatenormal", 1) => {
                self.deriv(span, "calculatenormal");
                Val::new(format!("rsl_calculatenormal(ctx, {})", a[0].code), ty)
            }
            ("area", 1) => {
                self.deriv(span, "area");
                Val::new(format!("rsl_area(ctx, {})", a[0].code), FLOAT)
            }
            ("rotate", 4) => Val::new(
                format!(
                    "rsl_rotate_point({}, {}, {}, {})",
                    a[0].code,
                    self.f(&a[1]),
                    a[2].code,
                    a[3].code
                ),
                POINT,
            ),
            ("rotate", 3) => Val::new(
                format!(
                    "rsl_rotate({}, {}, {})",
                    a[0].code,
                    self.f(&a[1]),
                    a[2].code
                ),
                MATRIX,
            ),
            ("translate", 2) => Val::new(
                format!("rsl_translate({}, {})", a[0].code, self.v3(&a[1])),
                MATRIX,
            ),
            ("scale", 2) => Val::new(
                format!("rsl_scale({}, {})", a[0].code, self.v3(&a[1])),
                MATRIX,
            ),
            ("determinant", 1) => Val::new(format!("determinant({})", a[0].code), FLOAT),
            ("comp", 2) => Val::new(format!("rsl_comp({}, {})", a[0].code, self.f(&a[1])), FLOAT),
            ("comp", 3) => Val::new(
                format!(
                    "rsl_mcomp({}, {}, {})",
                    a[0].code,
                    self.f(&a[1]),
                    self.f(&a[2])
                ),
                FLOAT,
            ),
            ("setcomp", 3 | 4) => {
                if let Some((lv, lt)) = self.lvalue(&args[0]) {
                    let value = if a.len() == 3 {
                        format!("rsl_setcomp({lv}, {}, {})", self.f(&a[1]), self.f(&a[2]))
                    } else {
                        format!(
                            "rsl_setmcomp({lv}, {}, {}, {})",
                            self.f(&a[1]),
                            self.f(&a[2]),
                            self.f(&a[3])
                        )
                    };
                    self.store(&lv, lt, &value);
                }
                Val::new("0.0", VOID)
            }
            ("ctransform", 2 | 3) => {
                let mut codes = Vec::new();
                for e in &args[..a.len() - 1] {
                    match self.const_str(e).as_deref().map(consts::color_space_code) {
                        Some(Some(c)) => codes.push(format!("{c}u")),
                        Some(None) => {
                            self.error(e.span, "unknown colour space");
                            codes.push("0u".into());
                        }
                        None => {
                            self.error(e.span, "the colour space must be a constant string");
                            codes.push("0u".into());
                        }
                    }
                }
                let (from, to) = if codes.len() == 2 {
                    (codes[0].clone(), codes[1].clone())
                } else {
                    ("0u".to_string(), codes[0].clone())
                };
                Val::new(
                    format!("rsl_ctransform({from}, {to}, {})", a[a.len() - 1].code),
                    COLOR,
                )
            }
            ("Du" | "Dv", 1) => {
                self.deriv(span, name);
                if at(0).base == Base::Float {
                    Val::new(format!("rsl_{name}_f(ctx, {})", a[0].code), FLOAT)
                } else {
                    Val::new(format!("rsl_{name}_v(ctx, {})", a[0].code), ty)
                }
            }
            ("Deriv", 2) => {
                self.deriv(span, name);
                if at(0).base == Base::Float {
                    Val::new(
                        format!("rsl_Deriv_f(ctx, {}, {})", a[0].code, self.f(&a[1])),
                        FLOAT,
                    )
                } else {
                    Val::new(
                        format!("rsl_Deriv_v(ctx, {}, {})", a[0].code, self.f(&a[1])),
                        ty,
                    )
                }
            }
            ("noise" | "pnoise" | "cellnoise", _) => self.noise(name, &a, ty),
            ("random", 0) => {
                if triple_ret {
                    Val::new("rsl_random_v(ctx)", ty)
                } else {
                    Val::new("rsl_random_f(ctx)", FLOAT)
                }
            }
            ("spline", _) => self.spline(args, &a, ty, span),
            ("ambient" | "diffuse" | "specular" | "phong", _) => {
                if self.kind == ShaderKind::Light {
                    self.error(span, format!("{name}() is not available in light shaders"));
                    return Val::new(zero(COLOR), COLOR);
                }
                self.info.globals_read.insert("P".into());
                let mut parts = vec!["ctx".to_string()];
                for (i, v) in a.iter().enumerate() {
                    parts.push(if i == 2 && matches!(name, "specular" | "phong") {
                        self.f(v)
                    } else {
                        v.code.clone()
                    });
                }
                Val::new(format!("rsl_{name}({})", parts.join(", ")), COLOR)
            }
            ("specularbrdf", 4) => Val::new(
                format!(
                    "vec3<f32>(rsl_specularbrdf({}, {}, {}, {}))",
                    a[0].code,
                    a[1].code,
                    a[2].code,
                    self.f(&a[3])
                ),
                COLOR,
            ),
            ("trace", 2) => {
                self.warn(span, "trace() is not supported: it returns black");
                Val::new("vec3<f32>(0.0)", COLOR)
            }
            (
                "lightsource" | "surface" | "displacement" | "atmosphere" | "incident" | "opposite"
                | "attribute" | "option" | "rendererinfo" | "textureinfo",
                _,
            ) => self.lookup_call(name, args, &a, span),
            _ => {
                self.error(
                    span,
                    format!("the built-in function '{name}' is not supported by the WGSL back end"),
                );
                Val::new(zero(ty), ty)
            }
        };
        v
    }

    fn noise(&mut self, name: &str, a: &[Val], ty: Type) -> Val {
        let triple = |t: Type| t.base.is_triple();
        let periodic = name == "pnoise";
        // (position components, dims) and periods
        let n = a.len();
        let (p, per, dims) = match (periodic, n) {
            (false, 1) if !triple(a[0].ty) => {
                (format!("vec4<f32>({}, 0.0, 0.0, 0.0)", a[0].code), None, 1)
            }
            (false, 1) => (format!("vec4<f32>({}, 0.0)", a[0].code), None, 3),
            (false, 2) if !triple(a[0].ty) => (
                format!("vec4<f32>({}, {}, 0.0, 0.0)", a[0].code, self.f(&a[1])),
                None,
                2,
            ),
            (false, _) => (
                format!("vec4<f32>({}, {})", a[0].code, self.f(&a[1])),
                None,
                4,
            ),
            (true, 2) if !triple(a[0].ty) => (
                format!("vec4<f32>({}, 0.0, 0.0, 0.0)", a[0].code),
                Some(format!("vec4<f32>({}, 0.0, 0.0, 0.0)", self.f(&a[1]))),
                1,
            ),
            (true, 2) => (
                format!("vec4<f32>({}, 0.0)", a[0].code),
                Some(format!("vec4<f32>({}, 0.0)", a[1].code)),
                3,
            ),
            (true, _) if !triple(a[0].ty) => (
                format!("vec4<f32>({}, {}, 0.0, 0.0)", a[0].code, self.f(&a[1])),
                Some(format!(
                    "vec4<f32>({}, {}, 0.0, 0.0)",
                    self.f(&a[2]),
                    self.f(&a[3])
                )),
                2,
            ),
            (true, _) => (
                format!("vec4<f32>({}, {})", a[0].code, self.f(&a[1])),
                Some(format!("vec4<f32>({}, {})", a[2].code, self.f(&a[3]))),
                4,
            ),
        };
        let suffix = if triple(ty) { "v" } else { "f" };
        let rt = if triple(ty) { ty } else { FLOAT };
        if name == "cellnoise" {
            return Val::new(format!("rsl_cellnoise_{suffix}({p})"), rt);
        }
        let per = per.unwrap_or_else(|| "vec4<f32>(0.0)".into());
        Val::new(format!("rsl_noise_{suffix}({p}, {per}, {dims}u)"), rt)
    }

    fn spline(&mut self, args: &[Expr], a: &[Val], ty: Type, span: Span) -> Val {
        let mut i = 0;
        let mut basis = 0u32;
        if a.first().is_some_and(|v| v.ty.base == Base::String) {
            basis = match self.const_str(&args[0]).as_deref() {
                Some("catmull-rom") | Some("catmullrom") => 0,
                Some("bezier") => 1,
                Some("bspline") | Some("b-spline") => 2,
                Some("linear") => 3,
                Some(other) => {
                    self.error(
                        args[0].span,
                        format!("unsupported spline basis \"{other}\""),
                    );
                    0
                }
                None => {
                    self.error(args[0].span, "the spline basis must be a constant string");
                    0
                }
            };
            i = 1;
        }
        let Some(x) = a.get(i) else {
            self.error(span, "spline needs a parameter value");
            return Val::new(zero(ty), ty);
        };
        let x = self.f(x);
        let knots = &a[i + 1..];
        let et = if ty.base.is_triple() { ty } else { FLOAT };
        let (arr, n) = if knots.len() == 1 && knots[0].ty.array.is_some() {
            (knots[0].code.clone(), knots[0].ty.array.unwrap_or(0))
        } else {
            let parts: Vec<String> = knots.iter().map(|k| self.coerce(k, et)).collect();
            let kn = self.fresh("knots");
            self.line(format!(
                "var {kn} = array<{}, {}>({});",
                wgsl_type(et),
                parts.len(),
                parts.join(", ")
            ));
            (kn, parts.len() as u32)
        };
        if n < 4 {
            self.error(span, "a spline needs at least four values");
            return Val::new(zero(ty), ty);
        }
        let at = self.fresh("sp");
        let w = self.fresh("w");
        self.line(format!("let {at} = rsl_spline_at({basis}u, {x}, {n}u);"));
        self.line(format!("let {w} = rsl_spline_weights({basis}u, {at}.t);"));
        let k = |j: u32| format!("{arr}[min({at}.first + {j}u, {}u)]", n - 1);
        Val::new(
            format!(
                "({w}.x * {} + {w}.y * {} + {w}.z * {} + {w}.w * {})",
                k(0),
                k(1),
                k(2),
                k(3)
            ),
            et,
        )
    }

    /// attribute(), option(), lightsource(), ...: the pipeline's rsl_lookup
    /// fills up to 16 floats; the output argument is written when found.
    fn lookup_call(&mut self, name: &str, args: &[Expr], a: &[Val], span: Span) -> Val {
        let what = match name {
            "attribute" => 0,
            "option" => 1,
            "rendererinfo" => 2,
            "textureinfo" => 3,
            "lightsource" => 4,
            "surface" => 5,
            "displacement" => 6,
            "atmosphere" => 7,
            "incident" => 8,
            _ => 9,
        };
        let (name1, name2, out) = if name == "textureinfo" {
            if a.len() < 3 {
                return Val::new("0.0", FLOAT);
            }
            (&a[0], Some(&a[1]), 2)
        } else {
            if a.len() < 2 {
                return Val::new("0.0", FLOAT);
            }
            (&a[0], None, 1)
        };
        let k = if name == "lightsource" {
            match self.light_loops.last() {
                Some(k) => k.clone(),
                None => {
                    self.warn(span, "lightsource() outside illuminance always fails");
                    return Val::new("0.0", FLOAT);
                }
            }
        } else {
            "0u".into()
        };
        let buf = self.fresh("lk");
        let found = self.fresh("found");
        self.line(format!("var {buf}: array<f32, 16>;"));
        self.line(format!(
            "let {found} = rsl_lookup(ctx, {what}u, {k}, {}, {}, &{buf});",
            name1.code,
            name2.map_or("0u".to_string(), |v| v.code.clone())
        ));
        if let Some((lv, lt)) = self.lvalue(&args[out]) {
            let value = match lt.base {
                _ if lt.array.is_some() => {
                    self.error(
                        args[out].span,
                        format!("{name}() into an array is not supported"),
                    );
                    return Val::new(found, FLOAT);
                }
                Base::Float => format!("{buf}[0]"),
                Base::String => format!("bitcast<u32>({buf}[0])"),
                Base::Matrix => format!(
                    "mat4x4<f32>({})",
                    (0..16)
                        .map(|i| format!("{buf}[{i}]"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
                _ => format!("vec3<f32>({buf}[0], {buf}[1], {buf}[2])"),
            };
            let m = match self.mask() {
                Some(m) => format!("{m} & ({found} != 0.0)"),
                None => format!("{found} != 0.0"),
            };
            self.store_masked(&lv, lt, &value, Some(&m));
        }
        Val::new(found, FLOAT)
    }

    fn texture(
        &mut self,
        kind: TextureKind,
        name: &Expr,
        channel: Option<&Expr>,
        args: &[Expr],
        ty: Type,
        span: Span,
    ) -> Val {
        let nv = self.expr(name);
        match self.const_str(name) {
            Some(s) => {
                self.info.textures.insert((kind.name().to_string(), s));
            }
            None => {
                if let ExprKind::Ident(n) = &name.kind {
                    if let Some(Binding { param: Some(p), .. }) = self.lookup(n) {
                        self.info.texture_params.insert(p);
                    }
                }
            }
        }
        let ch = match channel {
            Some(c) => {
                let v = self.expr(c);
                format!("u32(max({}, 0.0))", self.f(&v))
            }
            None => "0u".into(),
        };
        let npos = args
            .iter()
            .position(|a| self.ty(a).base == Base::String)
            .unwrap_or(args.len());
        let pos = self.args(&args[..npos]);
        let opts = self.fresh("opts");
        self.line(format!("var {opts} = rsl_tex_opts();"));
        for pair in args[npos..].chunks(2) {
            let Some(value) = pair.get(1) else { break };
            let v = self.expr(value);
            let field = match self.const_str(&pair[0]).as_deref() {
                Some("blur") => Some(("blur", format!("vec2<f32>({})", self.f(&v)))),
                Some("sblur") => Some(("blur.x", self.f(&v))),
                Some("tblur") => Some(("blur.y", self.f(&v))),
                Some("width") => Some(("width", format!("vec2<f32>({})", self.f(&v)))),
                Some("swidth") => Some(("width.x", self.f(&v))),
                Some("twidth") => Some(("width.y", self.f(&v))),
                Some("samples") => Some(("samples", self.f(&v))),
                Some("bias") => Some(("bias", self.f(&v))),
                Some("fill") => Some(("fill", self.f(&v))),
                Some("filter") => Some(("filter_name", v.code.clone())),
                Some(other) => {
                    self.warn(
                        pair[0].span,
                        format!("unknown {} parameter \"{other}\" ignored", kind.name()),
                    );
                    None
                }
                None => {
                    self.error(
                        pair[0].span,
                        "texture parameter names must be constant strings",
                    );
                    None
                }
            };
            if let Some((f, code)) = field {
                self.line(format!("{opts}.{f} = {code};"));
            }
        }
        let deriv = |s: &mut Self| s.barriers_allowed && s.deriv(span, kind.name());
        let (func, footprint) = match kind {
            TextureKind::Texture => {
                let q = match pos.len() {
                    8 => format!(
                        "RslQuad(vec4<f32>({}, {}, {}, {}), vec4<f32>({}, {}, {}, {}))",
                        self.f(&pos[0]),
                        self.f(&pos[2]),
                        self.f(&pos[4]),
                        self.f(&pos[6]),
                        self.f(&pos[1]),
                        self.f(&pos[3]),
                        self.f(&pos[5]),
                        self.f(&pos[7])
                    ),
                    n => {
                        let (s, t) = if n >= 2 {
                            (self.f(&pos[0]), self.f(&pos[1]))
                        } else {
                            self.info.globals_read.insert("s".into());
                            self.info.globals_read.insert("t".into());
                            ("(*ctx).s".to_string(), "(*ctx).t".to_string())
                        };
                        if deriv(self) {
                            format!("rsl_st_quad(ctx, {s}, {t})")
                        } else {
                            format!("RslQuad(vec4<f32>({s}), vec4<f32>({t}))")
                        }
                    }
                };
                ("rsl_texture", q)
            }
            TextureKind::Environment | TextureKind::Shadow => {
                let q = if pos.len() >= 4 {
                    format!(
                        "RslDirQuad({}, {}, {}, {})",
                        pos[0].code, pos[1].code, pos[2].code, pos[3].code
                    )
                } else {
                    let Some(d) = pos.first() else {
                        self.error(span, format!("{} needs a direction or point", kind.name()));
                        return Val::new(zero(ty), ty);
                    };
                    let d = self.v3(d);
                    if deriv(self) {
                        format!("rsl_dir_quad(ctx, {d})")
                    } else {
                        format!("RslDirQuad({d}, {d}, {d}, {d})")
                    }
                };
                if kind == TextureKind::Shadow {
                    ("rsl_shadow", q)
                } else {
                    ("rsl_environment", q)
                }
            }
        };
        let call = format!("{func}(ctx, {}, {ch}, {footprint}, {opts})", nv.code);
        if kind == TextureKind::Shadow {
            Val::new(call, FLOAT)
        } else if ty.base.is_triple() {
            Val::new(format!("{call}.xyz"), COLOR)
        } else {
            Val::new(format!("{call}.x"), FLOAT)
        }
    }

    // ---- statements --------------------------------------------------------

    fn stmt(&mut self, s: &'a Stmt) {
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

    fn block(&mut self, b: &'a Block) {
        self.push_scope(false);
        for s in &b.stmts {
            self.stmt(s);
        }
        self.scopes.pop();
    }

    fn scoped(&mut self, s: &'a Stmt) {
        self.push_scope(false);
        self.stmt(s);
        self.scopes.pop();
    }

    fn stmt_inner(&mut self, s: &'a Stmt) {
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
            StmtKind::While { cond, body } => self.loop_stmt(None, Some(cond), None, body),
            StmtKind::For {
                init,
                cond,
                step,
                body,
            } => self.loop_stmt(init.as_ref(), cond.as_ref(), step.as_ref(), body),
            StmtKind::Illuminance { args, body } => self.illuminance(args, body, s.span),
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

    fn decl(&mut self, d: &'a VarDecl) {
        for v in &d.vars {
            let ty = Type {
                base: d.ty.base,
                array: v.array.as_ref().map(|a| a.len.unwrap_or(0)),
            };
            if d.is_extern {
                let b = self.lookup_extern(&v.name.name).or_else(|| {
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

    fn if_stmt(&mut self, cond: &'a Expr, then: &'a Stmt, otherwise: Option<&'a Stmt>) {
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

    fn loop_stmt(
        &mut self,
        init: Option<&'a Expr>,
        cond: Option<&'a Expr>,
        step: Option<&'a Expr>,
        body: &'a Stmt,
    ) {
        if let Some(i) = init {
            self.expr(i);
        }
        let lm = self.fresh("lm");
        let cm = self.fresh("cm");
        let outer = self.mask_or_active();
        self.line(format!("var {lm} = {outer};"));
        self.masks.push(Mask {
            var: lm.clone(),
            kind: MaskKind::Loop,
        });
        let (inner, bar) = self.capture(|s| {
            if let Some(c) = cond {
                let v = s.expr(c);
                let c = s.cond(&v);
                s.line(format!("{lm} = {lm} & {c};"));
            }
            s.line("@EXIT@");
            s.line(format!("var {cm} = {lm};"));
            s.masks.push(Mask {
                var: cm.clone(),
                kind: MaskKind::LoopCont,
            });
            s.scoped(body);
            s.masks.pop();
            if let Some(st) = step {
                s.expr(st);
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
    fn leave(&mut self, levels: u32, cont: bool) {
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

    fn return_stmt(&mut self, value: Option<&'a Expr>) {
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

    fn category_test(&mut self, e: &Expr, k: &str) -> String {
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
    fn illuminance(&mut self, args: &'a [Expr], body: &'a Stmt, span: Span) {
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
    fn illuminate(&mut self, args: &'a [Expr], body: &'a Stmt, solar: bool) {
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

/// Lowers one shader. `file_fns` are the file's top-level functions.
pub fn lower_shader<'a>(
    sh: &'a Shader,
    file_fns: &'a HashMap<Sym, Vec<&'a Function>>,
    checked: &'a Checked,
) -> Result<(ShaderOut, Vec<Diagnostic>), Vec<Diagnostic>> {
    if matches!(sh.kind, ShaderKind::Volume | ShaderKind::Imager) {
        return Err(vec![Diagnostic::error(
            sh.name.span,
            format!(
                "{} shaders are not supported: rslc compiles surface, displacement and light shaders",
                sh.kind.name()
            ),
        )]);
    }
    let entry = format!("{NAMESPACE}_{}", sh.name.name);
    let mut l = Lower {
        checked,
        kind: sh.kind,
        file_fns,
        out: String::new(),
        indent: 1,
        names: HashMap::new(),
        scopes: Vec::new(),
        masks: Vec::new(),
        frames: Vec::new(),
        light_loops: Vec::new(),
        inlining: Vec::new(),
        barriers: 0,
        barriers_allowed: sh.kind != ShaderKind::Light,
        diags: Vec::new(),
        info: ShaderInfo::default(),
        span: sh.name.span,
        assigned: assigned_names(sh, file_fns),
        depth: 0,
        too_deep: false,
    };
    // Parameter block layout and accessors.
    let mut accessors = String::new();
    let mut offset = 0u32;
    l.push_scope(true);
    for p in &sh.params {
        let ty = Type {
            base: p.ty.base,
            array: p.array.as_ref().map(|a| a.len.unwrap_or(0)),
        };
        if ty.array == Some(0) {
            l.error(
                p.name.span,
                "shader parameters must have a fixed array size",
            );
            continue;
        }
        let default = match p.default.as_ref().and_then(consts::eval) {
            Some(c) => normalize_default(c, ty),
            None => None,
        };
        let default = default.unwrap_or_else(|| {
            let span = p.default.as_ref().map_or(p.name.span, |d| d.span);
            l.error(
                span,
                format!(
                    "the default value of parameter '{}' must be a constant expression",
                    p.name.name
                ),
            );
            // Carry on (the shader is not emitted) so later uses resolve.
            consts::Const {
                value: consts::Value::Float(0.0),
                space: None,
            }
        });
        let w = words(ty);
        let acc = format!("{entry}__p_{}", p.name.name);
        let et = ty.element();
        let read = |at: &str| match et.base {
            Base::Float => format!("rsl_param_f32({at})"),
            Base::String => format!("rsl_params[{at}]"),
            Base::Matrix => format!("rsl_param_mat4({at})"),
            _ => format!("rsl_param_vec3({at})"),
        };
        let local = l.fresh(&format!("p_{}", p.name.name));
        match ty.array {
            Some(n) => {
                let ew = words(et);
                accessors.push_str(&format!(
                    "fn {acc}(params: u32, i: u32) -> {} {{\n    return {};\n}}\n\n",
                    wgsl_type(et),
                    read(&format!("params + {offset}u + i * {ew}u"))
                ));
                let items: Vec<String> = (0..n).map(|i| format!("{acc}(params, {i}u)")).collect();
                l.line(format!(
                    "var {local}: {} = {}({});",
                    wgsl_type(ty),
                    wgsl_type(ty),
                    items.join(", ")
                ));
            }
            None => {
                accessors.push_str(&format!(
                    "fn {acc}(params: u32) -> {} {{\n    return {};\n}}\n\n",
                    wgsl_type(ty),
                    read(&format!("params + {offset}u"))
                ));
                l.line(format!("var {local}: {} = {acc}(params);", wgsl_type(ty)));
            }
        }
        if p.name.name.as_ref() == "__category" {
            if let consts::Value::Str(s) = &default.value {
                l.info.light_categories = s
                    .split(',')
                    .map(|c| c.trim().to_string())
                    .filter(|c| !c.is_empty())
                    .collect();
            }
        }
        l.info.params.push(ParamInfo {
            name: p.name.name.to_string(),
            ty,
            storage: match p.ty.detail {
                Some(Var::Varying) => "varying",
                _ => "uniform",
            },
            default,
            output: p.output,
            offset,
            words: w,
            accessor: acc,
        });
        l.bind(
            &p.name.name,
            Binding {
                code: local,
                ty,
                param: Some(p.name.name.to_string()),
                konst: None,
            },
        );
        offset += w;
    }
    l.info.param_words = offset;
    if sh.kind == ShaderKind::Light {
        let mut found = (false, false);
        light_constructs(&sh.body, &mut found);
        l.info.light_type = Some(match found {
            (false, false) => "ambient",
            (true, false) => "illuminate",
            (false, true) => "solar",
            (true, true) => "mixed",
        });
    }
    let needs_live = has_nonfinal_return(&sh.body);
    if needs_live {
        let live = l.fresh("live");
        l.line(format!("var {live} = (*ctx).is_active;"));
        l.masks.push(Mask {
            var: live,
            kind: MaskKind::Live,
        });
    }
    l.frames.push(FnFrame {
        ret: None,
        needs_live,
    });
    for s in &sh.body.stmts {
        l.stmt(s);
    }
    let _ = l.span;
    if l.diags
        .iter()
        .any(|d| d.severity == crate::diag::Severity::Error)
    {
        return Err(l.diags);
    }
    let mut wgsl = String::new();
    wgsl.push_str(&format!(
        "// {} shader '{}'\n\n",
        sh.kind.name(),
        sh.name.name
    ));
    wgsl.push_str(&accessors);
    wgsl.push_str(&format!(
        "fn {entry}(ctx: ptr<function, ShadingContext>, params: u32) {{\n"
    ));
    wgsl.push_str(&l.out);
    wgsl.push_str("}\n");
    let out = ShaderOut {
        name: sh.name.name.to_string(),
        kind: sh.kind,
        entry,
        wgsl,
        info: l.info,
    };
    Ok((out, l.diags))
}

/// Every name assigned or passed to a function anywhere in the shader or
/// the file's functions (a conservative "may be written" set).
fn assigned_names(
    sh: &Shader,
    file_fns: &HashMap<Sym, Vec<&Function>>,
) -> std::collections::HashSet<Sym> {
    /// The names assignments and calls (output arguments, conservatively
    /// every plain name passed to a call but the pure string functions)
    /// may write.
    struct Assigned(std::collections::HashSet<Sym>);
    impl Visit<'_> for Assigned {
        fn visit_expr(&mut self, e: &Expr) {
            grow(|| match &e.kind {
                ExprKind::Assign { target, value, .. } => {
                    let mut t: &Expr = target;
                    while let ExprKind::Index { base, index } = &t.kind {
                        self.visit_expr(index);
                        t = base;
                    }
                    if let ExprKind::Ident(n) = &t.kind {
                        self.0.insert(n.clone());
                    }
                    self.visit_expr(value);
                }
                ExprKind::Call { name, args } => {
                    let pure = matches!(&*name.name, "concat" | "format" | "match" | "printf");
                    for a in args {
                        if let (ExprKind::Ident(n), false) = (&a.kind, pure) {
                            self.0.insert(n.clone());
                        }
                        self.visit_expr(a);
                    }
                }
                _ => walk_expr(self, e),
            })
        }
        // A nested function's parameter defaults write nothing.
        fn visit_function(&mut self, f: &Function) {
            self.visit_block(&f.body);
        }
    }
    let mut out = Assigned(std::collections::HashSet::new());
    out.visit_block(&sh.body);
    for f in file_fns.values().flatten() {
        out.visit_block(&f.body);
    }
    out.0
}

/// Converts a folded default to the parameter's type (floats promote).
fn normalize_default(c: consts::Const, ty: Type) -> Option<consts::Const> {
    use consts::Value;
    let conv = |v: Value, base: Base| -> Option<Value> {
        Some(match (base, v) {
            (Base::Float, v @ Value::Float(_)) => v,
            (Base::String, v @ Value::Str(_)) => v,
            (Base::Matrix, Value::Float(f)) => {
                let mut m = [0.0; 16];
                for i in 0..4 {
                    m[i * 5] = f;
                }
                Value::Matrix(m)
            }
            (Base::Matrix, v @ Value::Matrix(_)) => v,
            (b, v) if b.is_triple() => Value::Triple(v.triple()?),
            _ => return None,
        })
    };
    let value = match (ty.array, c.value) {
        (Some(n), Value::Array(items)) if items.len() as u32 == n => Value::Array(
            items
                .into_iter()
                .map(|v| conv(v, ty.base))
                .collect::<Option<_>>()?,
        ),
        (Some(_), _) => return None,
        (None, v) => conv(v, ty.base)?,
    };
    Some(consts::Const {
        value,
        space: c.space,
    })
}
