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
//! object space to camera space when the scene is uploaded). The type a shader's variable asks for
//! must be the value's (`rsl_lookup`); a float array takes the first
//! floats of a float array. `option()` finds the `Option` values the same
//! way ([`options`]).

use super::state::GraphicsState;
use crate::rib::{ParamList, Type, Values};
use reyes_pipeline::{string_hash, LookupValue, ParamSpace, ShaderLibrary};
use std::collections::BTreeSet;

use reyes_shaderlibs::abi::{
    MSG_COLOR as COLOR, MSG_FLOAT as FLOAT, MSG_MATRIX as MATRIX, MSG_POINT as POINT,
    MSG_STRING as STRING,
};

/// The names `library`'s shaders ask `attribute()` for.
pub(super) fn requested(library: &ShaderLibrary) -> BTreeSet<&str> {
    library
        .shaders
        .iter()
        .flat_map(|c| c.attributes.iter().map(String::as_str))
        .collect()
}

/// The values of `state` under the `requested` names (points, vectors and
/// normals in the primitive's object space, tagged: the upload moves them
/// with the attribute entry's object space, instances included).
pub(super) fn lookups(requested: &BTreeSet<&str>, state: &GraphicsState) -> Vec<LookupValue> {
    let mut out = Vec::new();
    for &name in requested {
        if let Some((ty, words, space)) = value(name, state) {
            out.push(LookupValue {
                ty,
                name: string_hash(name),
                words,
                space,
            });
        }
    }
    out
}

fn floats(v: impl IntoIterator<Item = f64>) -> Vec<u32> {
    v.into_iter().map(|x| (x as f32).to_bits()).collect()
}

type Value = (u32, Vec<u32>, ParamSpace);

fn value(name: &str, state: &GraphicsState) -> Option<Value> {
    let plain = |ty, words| Some((ty, words, ParamSpace::None));
    match name {
        "ShadingRate" => return plain(FLOAT, floats([state.shading_rate])),
        "Sides" => return plain(FLOAT, floats([f64::from(state.sides)])),
        "Matte" => return plain(FLOAT, floats([f64::from(u8::from(state.matte))])),
        _ => {}
    }
    let (category, key) = name.split_once(':')?;
    if category == "GeometricApproximation" {
        let (_, v) = state
            .approximation
            .iter()
            .rev()
            .find(|(t, _)| t.eq_ignore_ascii_case(key))?;
        return plain(FLOAT, floats([*v]));
    }
    let (_, list) = state.user.iter().find(|(c, _)| c == category)?;
    param_value(list.get(key)?)
}

/// What `option()` finds of the `Option` values `options` (category,
/// values): each as `<category>:<name>`, points as given.
/// PRMan's `"shadow" "bias0"`/`"bias1"` range gives `"shadow:bias"` its
/// middle where no `"bias"` is given.
pub(super) fn options(options: &[(String, ParamList)]) -> Vec<LookupValue> {
    let mut out: Vec<LookupValue> = Vec::new();
    let mut put = |name: String, ty: u32, words: Vec<u32>| {
        let name = string_hash(&name);
        out.retain(|l| l.name != name);
        out.push(LookupValue {
            ty,
            name,
            words,
            space: ParamSpace::None,
        });
    };
    for (category, list) in options {
        for p in &list.params {
            if let Some((ty, words, _)) = param_value(p) {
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

/// One `Attribute` or `Option` value as a lookup's type, words and space.
fn param_value(p: &crate::rib::Param) -> Option<Value> {
    let ty = p.decl.ty;
    let words = match &p.values {
        Values::Strings(s) => {
            return (ty == Type::String && s.len() == 1)
                .then(|| (STRING, vec![string_hash(&s[0])], ParamSpace::None))
        }
        Values::Floats(v) => v.clone(),
        Values::Integers(v) => v.iter().map(|&i| f64::from(i)).collect(),
    };
    let n = words.len();
    Some(match ty {
        Type::Float | Type::Integer => (FLOAT, floats(words), ParamSpace::None),
        Type::Color if n == 3 => (COLOR, floats(words), ParamSpace::None),
        Type::Point if n == 3 => (POINT, floats(words), ParamSpace::Point),
        Type::Vector if n == 3 => (POINT, floats(words), ParamSpace::Vector),
        Type::Normal if n == 3 => (POINT, floats(words), ParamSpace::Normal),
        // RSL matrices are row-major words (rslc/ABI.md), as RIB writes them
        Type::Matrix if n == 16 => (MATRIX, floats(words), ParamSpace::None),
        _ => return None,
    })
}
