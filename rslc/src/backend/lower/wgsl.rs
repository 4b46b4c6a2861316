//! WGSL text for types, numbers, string hashes and zero values, and which
//! globals are shading-context fields.

use super::*;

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

pub(super) fn zero(t: Type) -> String {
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
pub(super) fn ctx_field(name: &str) -> bool {
    abi::CONTEXT_GLOBALS.contains(&name)
}
