//! Symbol tables: lexical scopes inside function frames.
//!
//! Each shader or function body is a *frame*; a nested function gets a new
//! frame and sees the enclosing frames' variables only through `extern`
//! declarations, as RSL specifies. Functions themselves are ordinary
//! symbols of the scope they are defined in, so a nested function is
//! visible only in its block.

use super::types::{Type, Var};
use crate::span::Span;
use crate::token::Sym;
use std::collections::HashMap;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarKind {
    Local,
    ShaderParam,
    FuncParam,
    Extern,
}

#[derive(Clone, Debug)]
pub struct VarInfo {
    pub ty: Type,
    /// Storage class as written; `None` means inferred (locals) or
    /// polymorphic (function parameters).
    pub detail: Option<Var>,
    pub kind: VarKind,
    pub writable: bool,
    /// The declaration; also the key of inferred storage classes, shared
    /// by `extern` aliases.
    pub decl: Span,
    pub used: bool,
}

/// A user function signature.
#[derive(Clone, Debug)]
pub struct FnSig {
    pub ret: Type,
    pub ret_detail: Option<Var>,
    pub params: Vec<(Type, bool)>,
    pub span: Span,
}

#[derive(Clone, Debug)]
pub enum Symbol {
    Var(VarInfo),
    Func(Vec<FnSig>),
}

pub type Scope = HashMap<Sym, Symbol>;

#[derive(Debug)]
pub struct Frame {
    pub scopes: Vec<Scope>,
    /// `None` for a shader body, the declared type for a function.
    pub ret: Option<Type>,
    pub loops: u32,
    /// Depth of control flow that depends on varying values.
    pub varying: u32,
}

impl Frame {
    pub fn new(ret: Option<Type>) -> Frame {
        Frame {
            scopes: vec![Scope::new()],
            ret,
            loops: 0,
            varying: 0,
        }
    }

    pub fn find_var_mut(&mut self, name: &str) -> Option<&mut VarInfo> {
        self.scopes
            .iter_mut()
            .rev()
            .find_map(|s| match s.get_mut(name) {
                Some(Symbol::Var(v)) => Some(v),
                _ => None,
            })
    }

    pub fn find(&self, name: &str) -> Option<&Symbol> {
        self.scopes.iter().rev().find_map(|s| s.get(name))
    }
}
