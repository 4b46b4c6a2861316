//! The predefined variables of each shader type and their access rules
//! (RISpec 3.2, section 15 tables "Predefined Surface/Light/... Shader
//! Variables").

use super::types::{Base, Type, Var};
use crate::ast::ShaderKind;

#[derive(Clone, Copy, Debug)]
pub struct Global {
    pub name: &'static str,
    pub base: Base,
    pub var: Var,
    pub writable: bool,
}

const fn g(name: &'static str, base: Base, var: Var, writable: bool) -> Global {
    Global {
        name,
        base,
        var,
        writable,
    }
}

use Base::{Color as C, Float as F, Normal as N, Point as P, Vector as V};
use Var::{Uniform as U, Varying as Y};

const SURFACE: &[Global] = &[
    g("Cs", C, Y, false),
    g("Os", C, Y, false),
    g("P", P, Y, true),
    g("dPdu", V, Y, false),
    g("dPdv", V, Y, false),
    g("N", N, Y, true),
    g("Ng", N, Y, false),
    g("u", F, Y, false),
    g("v", F, Y, false),
    g("du", F, Y, false),
    g("dv", F, Y, false),
    g("s", F, Y, false),
    g("t", F, Y, false),
    g("L", V, Y, false),
    g("Cl", C, Y, false),
    g("Ol", C, Y, false),
    g("E", P, U, false),
    g("I", V, Y, false),
    g("ncomps", F, U, false),
    g("time", F, U, false),
    g("dtime", F, U, false),
    g("dPdtime", V, Y, false),
    g("Ci", C, Y, true),
    g("Oi", C, Y, true),
];

const LIGHT: &[Global] = &[
    g("P", P, Y, false),
    g("dPdu", V, Y, false),
    g("dPdv", V, Y, false),
    g("N", N, Y, false),
    g("Ng", N, Y, false),
    g("u", F, Y, false),
    g("v", F, Y, false),
    g("du", F, Y, false),
    g("dv", F, Y, false),
    g("s", F, Y, false),
    g("t", F, Y, false),
    // Written by ambient lights (`L = 0`), set by illuminate/solar.
    g("L", V, Y, true),
    g("Ps", P, Y, false),
    // the normal at Ps (prman's and Aqsis's; COMPAT.md)
    g("Ns", N, Y, false),
    g("E", P, U, false),
    g("ncomps", F, U, false),
    g("time", F, U, false),
    g("dtime", F, U, false),
    g("Cl", C, Y, true),
    g("Ol", C, Y, true),
];

const DISPLACEMENT: &[Global] = &[
    g("P", P, Y, true),
    g("dPdu", V, Y, false),
    g("dPdv", V, Y, false),
    g("N", N, Y, true),
    g("Ng", N, Y, false),
    g("I", V, Y, false),
    g("E", P, U, false),
    g("u", F, Y, false),
    g("v", F, Y, false),
    g("du", F, Y, false),
    g("dv", F, Y, false),
    g("s", F, Y, false),
    g("t", F, Y, false),
    g("ncomps", F, U, false),
    g("time", F, U, false),
    g("dtime", F, U, false),
];

const VOLUME: &[Global] = &[
    g("P", P, Y, false),
    g("I", V, Y, false),
    g("E", P, U, false),
    g("Ci", C, Y, true),
    g("Oi", C, Y, true),
    g("L", V, Y, false),
    g("Cl", C, Y, false),
    g("Ol", C, Y, false),
    g("ncomps", F, U, false),
    g("time", F, U, false),
    g("dtime", F, U, false),
];

const IMAGER: &[Global] = &[
    g("P", P, Y, false),
    // the pixel centre, as Aqsis gives imagers (COMPAT.md)
    g("s", F, Y, false),
    g("t", F, Y, false),
    g("Ci", C, Y, true),
    g("Oi", C, Y, true),
    g("alpha", F, Y, true),
    g("ncomps", F, U, false),
    g("time", F, U, false),
    g("dtime", F, U, false),
];

/// Constants visible everywhere.
pub const CONSTANTS: &[Global] = &[g("PI", F, U, false)];

pub fn for_kind(kind: ShaderKind) -> &'static [Global] {
    match kind {
        ShaderKind::Surface => SURFACE,
        ShaderKind::Light => LIGHT,
        ShaderKind::Displacement => DISPLACEMENT,
        ShaderKind::Volume => VOLUME,
        ShaderKind::Imager => IMAGER,
    }
}

/// Looks a global up for `kind`. Functions are not tied to one shader type
/// (`kind` is `None`): they see the union of all globals, writable where
/// any shader type may write them. Checking each call site against its
/// shader type is left to the back end, which specialises functions.
pub fn lookup(kind: Option<ShaderKind>, name: &str) -> Option<Global> {
    if let Some(c) = CONSTANTS.iter().find(|g| g.name == name) {
        return Some(*c);
    }
    match kind {
        Some(k) => for_kind(k).iter().find(|g| g.name == name).copied(),
        None => {
            let all = [SURFACE, LIGHT, DISPLACEMENT, VOLUME, IMAGER];
            let mut found: Option<Global> = None;
            for g in all.iter().flat_map(|t| t.iter()).filter(|g| g.name == name) {
                found = Some(match found {
                    None => *g,
                    Some(f) => Global {
                        writable: f.writable || g.writable,
                        ..f
                    },
                });
            }
            found
        }
    }
}

pub fn ty(g: &Global) -> Type {
    Type::scalar(g.base)
}
