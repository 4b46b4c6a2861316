//! The bundle manifest (`manifest.json`): what the pipeline needs to bind
//! and call the generated shaders. Field order is fixed by the structs, so
//! the JSON is deterministic. It also deserializes, so that a host can load
//! prebuilt bundles (optional fields may be absent).

use super::consts::Value;
use super::lower::{ParamInfo, ShaderOut};
use serde::{Deserialize, Serialize};

pub use reyes_shaderlibs::abi::ABI_VERSION;

/// The `compiler` field of the manifests this build writes: `rslc <version>`.
pub fn compiler_version() -> String {
    format!("rslc {}", env!("CARGO_PKG_VERSION"))
}

#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
pub struct Manifest {
    pub compiler: String,
    pub abi_version: u32,
    /// How strings are passed: "fnv1a32" of the UTF-8 bytes.
    pub string_hash: String,
    /// The runtime library file of the bundle.
    pub runtime: String,
    pub sources: Vec<SourceEntry>,
    pub shaders: Vec<ShaderEntry>,
}

#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
pub struct SourceEntry {
    pub path: String,
    /// "fnv1a64:<16 hex digits>" of the file's bytes.
    pub hash: String,
}

#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
pub struct ShaderEntry {
    pub name: String,
    pub kind: String,
    /// Index into `sources`.
    pub source: usize,
    pub wgsl: String,
    pub entry: String,
    pub parameters: Vec<ParamEntry>,
    pub param_block_words: u32,
    pub globals_read: Vec<String>,
    pub globals_written: Vec<String>,
    pub textures: Vec<TextureEntry>,
    pub texture_parameters: Vec<String>,
    /// The texture parameters `shadow()` reads (a subset of
    /// `texture_parameters`), so the renderer can say when one names an
    /// image rather than a shadow map.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub shadow_parameters: Vec<String>,
    /// The parameters that name textures `textureinfo()` asks about (a
    /// texture is loaded for it, and a missing one is no fault).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub probed_parameters: Vec<String>,
    pub needs_derivatives: bool,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub light_type: Option<String>,
    pub light_categories: Vec<String>,
    /// Where each loop of the shader is (`file:line:col`), by the index
    /// its guard reports when the renderer cuts it.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub loops: Vec<String>,
    /// The other shaders' parameters it reads by message passing
    /// (`lightsource()`, `surface()`, `displacement()`, `atmosphere()`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub messages: Vec<MessageEntry>,
    /// The names it asks `attribute()` for.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub attributes: Vec<String>,
}

#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
pub struct MessageEntry {
    /// The lookup: `"lightsource"`, `"surface"`, `"displacement"` or
    /// `"atmosphere"`.
    pub from: String,
    /// The parameter's name.
    pub name: String,
}

#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
pub struct TextureEntry {
    pub kind: String,
    pub name: String,
}

#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
pub struct ParamEntry {
    pub name: String,
    #[serde(rename = "type")]
    pub ty: String,
    pub storage: String,
    pub output: bool,
    pub array_length: Option<u32>,
    /// Word offset in the parameter block, and size in words.
    pub offset: u32,
    pub words: u32,
    /// Numbers (one per word) or strings.
    pub default: serde_json::Value,
    /// The coordinate system the default is written in (`"shader"`); the
    /// pipeline transforms it to current space. Absent: current space.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub default_space: Option<String>,
    pub accessor: String,
}

fn flatten(v: &Value, out: &mut Vec<serde_json::Value>) {
    let num = |x: f64| serde_json::Value::from(x as f32 as f64);
    match v {
        Value::Float(f) => out.push(num(*f)),
        Value::Triple(t) => out.extend(t.iter().map(|x| num(*x))),
        Value::Matrix(m) => out.extend(m.iter().map(|x| num(*x))),
        Value::Str(s) => out.push(serde_json::Value::from(s.clone())),
        Value::Array(items) => items.iter().for_each(|i| flatten(i, out)),
    }
}

fn param(p: &ParamInfo) -> ParamEntry {
    let mut d = Vec::new();
    flatten(&p.default.value, &mut d);
    ParamEntry {
        name: p.name.clone(),
        ty: p.ty.element().to_string(),
        storage: p.storage.to_string(),
        output: p.output,
        array_length: p.ty.array,
        offset: p.offset,
        words: p.words,
        default: serde_json::Value::Array(d),
        default_space: p.default.space.clone(),
        accessor: p.accessor.clone(),
    }
}

/// `loops`: where each of `s.info.loops` is, as `file:line:col`.
pub fn shader_entry(s: &ShaderOut, source: usize, loops: Vec<String>) -> ShaderEntry {
    ShaderEntry {
        name: s.name.clone(),
        kind: s.kind.name().to_string(),
        source,
        wgsl: format!("{}.wgsl", s.entry),
        entry: s.entry.clone(),
        parameters: s.info.params.iter().map(param).collect(),
        param_block_words: s.info.param_words,
        globals_read: s.info.globals_read.iter().cloned().collect(),
        globals_written: s.info.globals_written.iter().cloned().collect(),
        textures: s
            .info
            .textures
            .iter()
            .map(|(k, n)| TextureEntry {
                kind: k.clone(),
                name: n.clone(),
            })
            .collect(),
        texture_parameters: s.info.texture_params.iter().cloned().collect(),
        shadow_parameters: s.info.shadow_params.iter().cloned().collect(),
        probed_parameters: s.info.probed_params.iter().cloned().collect(),
        needs_derivatives: s.info.needs_derivatives,
        light_type: s.info.light_type.map(str::to_string),
        light_categories: s.info.light_categories.clone(),
        loops,
        messages: s
            .info
            .messages
            .iter()
            .map(|(from, name)| MessageEntry {
                from: from.clone(),
                name: name.clone(),
            })
            .collect(),
        attributes: s.info.attributes.iter().cloned().collect(),
    }
}

impl Manifest {
    pub fn to_json(&self) -> String {
        let mut s = serde_json::to_string_pretty(self).unwrap_or_default();
        s.push('\n');
        s
    }
}
