//! Message passing in the generated WGSL (rslc/ABI.md, "Message
//! passing"): one slot per (kind of shader, parameter name) that some
//! shader of the scene reads with `lightsource()`, `surface()`,
//! `displacement()` or `atmosphere()`, and the functions the shaders and
//! the glue call to fill and read the slots.
//!
//! A slot is a private `vec4`: the value in `xyz` (a string's hash bits in
//! `x`) and its `RSL_MSG_*` type in `w`, 0 while nothing offered it. The
//! slots live for one grid point's shading (`rsl_message_reset` in
//! `shade_grid_rsl`); the light slots are cleared before each light runs,
//! so `lightsource()` reads the light of the current illuminance
//! iteration. Every shader offers its parameters as its body starts and
//! the changed ones at its end (rslc), so a surface reads what the
//! displacement computed and a light what the surface was given. The
//! atmosphere runs after the surface: its slots are filled from its
//! instance's parameter values before the surface runs.
//!
//! A scene whose shaders read no message gets empty functions, which the
//! driver removes with every call to them.

use super::link::{rename, LinkMode};
use crate::shading::string_hash;
use crate::shading::{ParamSpace, ParamType, ShaderKind, ShaderLibrary};
use reyes_shaderlibs::abi;
use std::collections::BTreeSet;
use std::fmt::Write;

/// The `RSL_LOOKUP_*` selector that reads messages of shaders of `kind`.
fn lookup_of(kind: ShaderKind) -> u32 {
    match kind {
        ShaderKind::Light => abi::LOOKUP_LIGHTSOURCE,
        ShaderKind::Surface => abi::LOOKUP_SURFACE,
        ShaderKind::Displacement => abi::LOOKUP_DISPLACEMENT,
        ShaderKind::Volume | ShaderKind::Imager => abi::LOOKUP_ATMOSPHERE,
    }
}

/// The slots of `library`: every message some shader reads, in a fixed
/// order.
pub fn slots(library: &ShaderLibrary) -> Vec<(ShaderKind, String)> {
    let set: BTreeSet<(u32, &str)> = library
        .shaders
        .iter()
        .flat_map(|c| c.messages.iter())
        .map(|(k, n)| (lookup_of(*k), n.as_str()))
        .collect();
    let kind = |w: u32| match w {
        abi::LOOKUP_LIGHTSOURCE => ShaderKind::Light,
        abi::LOOKUP_SURFACE => ShaderKind::Surface,
        abi::LOOKUP_DISPLACEMENT => ShaderKind::Displacement,
        _ => ShaderKind::Volume,
    };
    set.into_iter()
        .map(|(w, n)| (kind(w), n.to_string()))
        .collect()
}

/// The `RSL_MSG_*` type of a parameter slot (none for matrices).
fn message_type(ty: ParamType, space: ParamSpace) -> Option<u32> {
    match (ty, space) {
        (ParamType::Float, _) => Some(abi::MSG_FLOAT),
        (ParamType::Triple, ParamSpace::None) => Some(abi::MSG_COLOR),
        (ParamType::Triple, _) => Some(abi::MSG_POINT),
        (ParamType::String, _) => Some(abi::MSG_STRING),
        (ParamType::Matrix, _) => None,
    }
}

/// The message-passing WGSL of `library` in `mode`.
pub fn generate(library: &ShaderLibrary, mode: LinkMode) -> String {
    let slots = slots(library);
    let mut out = String::from("// ---- message passing (gpu/link_messages.rs)\n");
    let _ = writeln!(out, "const RSL_MSG_SLOTS: u32 = {}u;", slots.len());
    let _ = writeln!(
        out,
        "var<private> rsl_msg: array<vec4<f32>, {}>;\n",
        slots.len().max(1)
    );
    let test = |k: ShaderKind, n: &str| {
        format!(
            "kind == {}u && name == {:#010x}u",
            lookup_of(k),
            string_hash(n)
        )
    };
    out.push_str(
        "fn rsl_message_out(ctx: ptr<function, ShadingContext>, kind: u32, name: u32, ty: u32, value: vec3<f32>) {\n",
    );
    if !slots.is_empty() {
        out.push_str("    if !(*ctx).is_active {\n        return;\n    }\n");
    }
    for (i, (k, n)) in slots.iter().enumerate() {
        let _ = writeln!(
            out,
            "    if {} {{\n        rsl_msg[{i}] = vec4<f32>(value, f32(ty));\n    }}",
            test(*k, n)
        );
    }
    out.push_str("}\n\n");
    out.push_str("fn rsl_message_slot(kind: u32, name: u32) -> u32 {\n");
    for (i, (k, n)) in slots.iter().enumerate() {
        let _ = writeln!(
            out,
            "    if {} {{\n        return {i}u;\n    }}",
            test(*k, n)
        );
    }
    out.push_str("    return RSL_MSG_SLOTS;\n}\n\n");
    out.push_str("fn rsl_message_reset() {\n");
    if !slots.is_empty() {
        let _ = writeln!(out, "    rsl_msg = array<vec4<f32>, {}>();", slots.len());
    }
    out.push_str("}\n\n");
    out.push_str("fn rsl_message_clear_lights() {\n");
    for (i, (k, _)) in slots.iter().enumerate() {
        if *k == ShaderKind::Light {
            let _ = writeln!(out, "    rsl_msg[{i}] = vec4<f32>(0.0);");
        }
    }
    out.push_str("}\n\n");
    out.push_str(&atmosphere_preload(library, mode, &slots));
    out
}

/// `rsl_message_atmosphere(inst)`: the atmosphere slots from the parameter
/// values of atmosphere instance `inst` (its accessors: a primitive
/// variable bound to the parameter gives its value here too).
fn atmosphere_preload(
    library: &ShaderLibrary,
    mode: LinkMode,
    slots: &[(ShaderKind, String)],
) -> String {
    let mut cases = String::new();
    let mut case = |label: String, code: u32, entry: String| {
        let c = &library.shaders[code as usize];
        let mut body = String::new();
        for (i, (k, n)) in slots.iter().enumerate() {
            if *k != ShaderKind::Volume {
                continue;
            }
            let Some(p) = c
                .params
                .iter()
                .find(|p| &p.name == n && p.array_length.is_none())
            else {
                continue;
            };
            let Some(ty) = message_type(p.ty, p.space) else {
                continue;
            };
            let acc = rename(&p.accessor, &c.entry, &entry);
            let value = match p.ty {
                ParamType::String => {
                    format!("vec3<f32>(bitcast<f32>({acc}(r.params)), 0.0, 0.0)")
                }
                _ => format!("vec3<f32>({acc}(r.params))"),
            };
            let _ = writeln!(
                body,
                "            rsl_msg[{i}] = vec4<f32>({value}, {ty}.0);"
            );
        }
        if !body.is_empty() {
            let _ = write!(cases, "        case {label}: {{\n{body}        }}\n");
        }
    };
    let selector = match mode {
        LinkMode::Link => {
            for (id, c) in library.shaders.iter().enumerate() {
                if c.kind == ShaderKind::Volume {
                    case(format!("{id}u"), id as u32, format!("{}_c{id}", c.entry));
                }
            }
            "r.code"
        }
        LinkMode::Inline => {
            for (k, inst) in library.instances.iter().enumerate() {
                let c = &library.shaders[inst.code as usize];
                if c.kind == ShaderKind::Volume {
                    case(format!("{k}u"), inst.code, format!("{}_i{k}", c.entry));
                }
            }
            "inst"
        }
    };
    let mut out = String::from("fn rsl_message_atmosphere(inst: u32) {\n");
    if !cases.is_empty() {
        let _ = write!(
            out,
            "    if inst == INSTANCE_NONE {{\n        return;\n    }}\n    \
             let r = shader_instances[inst];\n    switch {selector} {{\n{cases}        \
             default: {{}}\n    }}\n"
        );
    }
    out.push_str("}\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shading::{ParamSlot, ShaderCode, ShaderInstance, IDENTITY};

    fn code(name: &str, kind: ShaderKind, messages: Vec<(ShaderKind, String)>) -> ShaderCode {
        ShaderCode {
            name: name.into(),
            kind,
            entry: format!("sh_{name}"),
            wgsl: String::new(),
            params: vec![ParamSlot {
                name: "density".into(),
                accessor: format!("sh_{name}__p_density"),
                ty: ParamType::Float,
                array_length: None,
                offset: 0,
                output: false,
                space: ParamSpace::None,
            }],
            param_words: 1,
            globals_read: vec![],
            needs_derivatives: false,
            source_hash: String::new(),
            loops: vec![],
            messages,
            attributes: vec![],
        }
    }

    #[test]
    fn one_slot_per_message_and_atmospheres_preloaded() {
        let lib = ShaderLibrary {
            runtime: String::new(),
            shaders: vec![
                code(
                    "s",
                    ShaderKind::Surface,
                    vec![
                        (ShaderKind::Volume, "density".into()),
                        (ShaderKind::Light, "__nonspecular".into()),
                    ],
                ),
                code("fog", ShaderKind::Volume, vec![]),
                code(
                    "l",
                    ShaderKind::Light,
                    vec![(ShaderKind::Light, "__nonspecular".into())],
                ),
            ],
            instances: vec![ShaderInstance {
                code: 1,
                params: vec![0],
                shader_to_camera: IDENTITY,
                categories: vec![],
                primvar_params: vec![],
            }],
        };
        assert_eq!(slots(&lib).len(), 2);
        let link = generate(&lib, LinkMode::Link);
        assert!(link.contains("const RSL_MSG_SLOTS: u32 = 2u;"), "{link}");
        assert!(link.contains("sh_fog_c1__p_density(r.params)"), "{link}");
        let inline = generate(&lib, LinkMode::Inline);
        assert!(
            inline.contains("sh_fog_i0__p_density(r.params)"),
            "{inline}"
        );
        // no messages: empty functions
        let none = generate(&ShaderLibrary::default(), LinkMode::Link);
        assert!(none.contains("const RSL_MSG_SLOTS: u32 = 0u;"));
        assert!(!none.contains("rsl_msg[0]"));
    }
}
