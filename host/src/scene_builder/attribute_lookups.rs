//! What RSL's `attribute(name, var)` finds for a primitive: the values of
//! its graphics state under the RISpec's names, for the names the scene's
//! shaders ask for (their manifests' `attributes`), so that primitives
//! whose shaders ask nothing keep sharing attribute entries.
//!
//! Names: `"ShadingRate"`, `"Sides"` and `"Matte"` (floats),
//! `"GeometricApproximation:<type>"` (float), and `"<category>:<name>"`
//! for every value an `Attribute` request gave (`"identifier:name"`,
//! `"user:..."`, `"displacementbound:sphere"`, ...; integers as floats,
//! strings by hash, points, vectors and normals from the primitive's
//! object space to camera space). The type a shader's variable asks for
//! must be the value's (`rsl_lookup`); a float array takes the first
//! floats of a float array. `option()` finds the `Option` values the same
//! way ([`options`]).

use super::state::GraphicsState;
use crate::rib::{ParamList, Type, Values};
use glam::{DMat4, DVec3};
use reyes_pipeline::{string_hash, LookupValue, ShaderLibrary};
use std::collections::BTreeSet;

/// The `RSL_MSG_*` type words (shaderlibs/wgsl/context.wgsl).
const FLOAT: u32 = 1;
const COLOR: u32 = 2;
const POINT: u32 = 3;
const STRING: u32 = 4;
const MATRIX: u32 = 5;

/// The names `library`'s shaders ask `attribute()` for.
pub(super) fn requested(library: &ShaderLibrary) -> BTreeSet<&str> {
    library
        .shaders
        .iter()
        .flat_map(|c| c.attributes.iter().map(String::as_str))
        .collect()
}

/// The values of `state` under the `requested` names, for a primitive
/// whose object space is `object_to_camera`.
pub(super) fn lookups(
    requested: &BTreeSet<&str>,
    state: &GraphicsState,
    object_to_camera: &DMat4,
) -> Vec<LookupValue> {
    let mut out = Vec::new();
    for &name in requested {
        if let Some((ty, words)) = value(name, state, object_to_camera) {
            out.push(LookupValue {
                ty,
                name: string_hash(name),
                words,
            });
        }
    }
    out
}

fn floats(v: impl IntoIterator<Item = f64>) -> Vec<u32> {
    v.into_iter().map(|x| (x as f32).to_bits()).collect()
}

fn value(name: &str, state: &GraphicsState, object_to_camera: &DMat4) -> Option<(u32, Vec<u32>)> {
    match name {
        "ShadingRate" => return Some((FLOAT, floats([state.shading_rate]))),
        "Sides" => return Some((FLOAT, floats([f64::from(state.sides)]))),
        "Matte" => return Some((FLOAT, floats([f64::from(u8::from(state.matte))]))),
        _ => {}
    }
    let (category, key) = name.split_once(':')?;
    if category == "GeometricApproximation" {
        let (_, v) = state
            .approximation
            .iter()
            .rev()
            .find(|(t, _)| t.eq_ignore_ascii_case(key))?;
        return Some((FLOAT, floats([*v])));
    }
    let (_, list) = state.user.iter().find(|(c, _)| c == category)?;
    param_value(list.get(key)?, object_to_camera)
}

/// What `option()` finds of the `Option` values `options` (category,
/// values): each as `<category>:<name>`, points as given (camera space).
/// PRMan's `"shadow" "bias0"`/`"bias1"` range gives `"shadow:bias"` its
/// middle where no `"bias"` is given.
pub(super) fn options(options: &[(String, ParamList)]) -> Vec<LookupValue> {
    let mut out: Vec<LookupValue> = Vec::new();
    let mut put = |name: String, ty: u32, words: Vec<u32>| {
        let name = string_hash(&name);
        out.retain(|l| l.name != name);
        out.push(LookupValue { ty, name, words });
    };
    for (category, list) in options {
        for p in &list.params {
            if let Some((ty, words)) = param_value(p, &DMat4::IDENTITY) {
                put(format!("{category}:{}", p.name), ty, words);
            }
        }
    }
    let one = |name: &str| {
        options
            .iter()
            .rev()
            .filter(|(c, _)| c == "shadow")
            .find_map(|(_, l)| l.get(name).and_then(|p| p.floats()))
            .and_then(|v| v.first().copied())
    };
    if let (None, Some(b0), Some(b1)) = (one("bias"), one("bias0"), one("bias1")) {
        put("shadow:bias".into(), FLOAT, floats([(b0 + b1) / 2.0]));
    }
    out
}

/// One `Attribute` or `Option` value as a lookup's type and words.
fn param_value(p: &crate::rib::Param, object_to_camera: &DMat4) -> Option<(u32, Vec<u32>)> {
    let ty = p.decl.ty;
    let words = match &p.values {
        Values::Strings(s) => {
            return (ty == Type::String && s.len() == 1).then(|| (STRING, vec![string_hash(&s[0])]))
        }
        Values::Floats(v) => v.clone(),
        Values::Integers(v) => v.iter().map(|&i| f64::from(i)).collect(),
    };
    let triple = |w: &[f64]| DVec3::new(w[0], w[1], w[2]);
    Some(match ty {
        Type::Float | Type::Integer => (FLOAT, floats(words)),
        Type::Color if words.len() == 3 => (COLOR, floats(words)),
        Type::Point if words.len() == 3 => {
            let p = object_to_camera.transform_point3(triple(&words));
            (POINT, floats(p.to_array()))
        }
        Type::Vector if words.len() == 3 => {
            let v = object_to_camera.transform_vector3(triple(&words));
            (POINT, floats(v.to_array()))
        }
        Type::Normal if words.len() == 3 => {
            let m = object_to_camera.inverse().transpose();
            let n = m.transform_vector3(triple(&words));
            (POINT, floats(n.to_array()))
        }
        // RSL matrices are row-major words (rslc/ABI.md), as RIB writes them
        Type::Matrix if words.len() == 16 => (MATRIX, floats(words)),
        _ => return None,
    })
}
