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
    /// Parameters used as names of textures `textureinfo()` asks about.
    pub probed_params: BTreeSet<String>,
    /// Those of `texture_params` that `shadow()` reads.
    pub shadow_params: BTreeSet<String>,
    pub needs_derivatives: bool,
    pub light_categories: Vec<String>,
    pub light_type: Option<&'static str>,
    /// The shader's loops (`for`, `while`), by their index in the code's
    /// loop guards (`rsl_loop_over` / `rsl_loop_cut`).
    pub loops: Vec<crate::span::Span>,
    /// The messages the shader reads: (`"lightsource"`, `"surface"`,
    /// `"displacement"` or `"atmosphere"`, the parameter's name).
    pub messages: BTreeSet<(String, String)>,
    /// The names `attribute()` asks for (constant strings).
    pub attributes: BTreeSet<String>,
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

mod builtin;
mod call;
mod expr;
mod light;
mod shader;
mod state;
mod stmt;
mod texture;
mod wgsl;

use light::light_constructs;
pub use shader::lower_shader;
use stmt::has_nonfinal_return;
use wgsl::{ctx_field, zero};
pub use wgsl::{hash_lit, num, wgsl_type, words};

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
    /// The unsupported built-ins already warned about in this shader.
    fallbacks_warned: std::collections::HashSet<String>,
}

/// Deeper code is rejected: naga's parser and the drivers recurse too.
const MAX_DEPTH: u32 = 256;
