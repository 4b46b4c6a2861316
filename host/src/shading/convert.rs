//! A manifest entry and its WGSL → the pipeline's [`ShaderCode`].

use super::bundle::LoadedBundle;
use reyes_pipeline::{ParamSlot, ParamSpace, ParamType, ShaderCode, ShaderKind};
use rslc::ShaderEntry;

/// The pipeline type of a manifest parameter type (`"float"`, `"color"`, ...).
pub fn param_type(ty: &str) -> Option<ParamType> {
    Some(match ty {
        "float" => ParamType::Float,
        "color" | "point" | "vector" | "normal" => ParamType::Triple,
        "matrix" => ParamType::Matrix,
        "string" => ParamType::String,
        _ => return None,
    })
}

pub fn shader_kind(kind: &str) -> Option<ShaderKind> {
    Some(match kind {
        "surface" => ShaderKind::Surface,
        "displacement" => ShaderKind::Displacement,
        "light" => ShaderKind::Light,
        "volume" => ShaderKind::Volume,
        "imager" => ShaderKind::Imager,
        _ => return None,
    })
}

/// The shader `entry` of `bundle` as the pipeline links it. Errors name
/// what is inconsistent (a hand-edited or foreign manifest).
pub fn shader_code(bundle: &LoadedBundle, entry: &ShaderEntry) -> Result<ShaderCode, String> {
    let kind = shader_kind(&entry.kind)
        .ok_or_else(|| format!("{} shaders are not supported", entry.kind))?;
    let wgsl = bundle
        .wgsl(entry)
        .ok_or_else(|| format!("the bundle has no file {:?}", entry.wgsl))?;
    let mut params = Vec::with_capacity(entry.parameters.len());
    for p in &entry.parameters {
        let ty = param_type(&p.ty)
            .ok_or_else(|| format!("parameter {:?} has unknown type {:?}", p.name, p.ty))?;
        let count = p.array_length.unwrap_or(1);
        if p.words != ty.words() * count || p.offset + p.words > entry.param_block_words {
            return Err(format!(
                "parameter {:?}: {} words at offset {} do not fit a {} block",
                p.name, p.words, p.offset, entry.param_block_words
            ));
        }
        params.push(ParamSlot {
            name: p.name.clone(),
            accessor: p.accessor.clone(),
            ty,
            array_length: p.array_length,
            offset: p.offset,
            output: p.output,
            space: match p.ty.as_str() {
                "point" => ParamSpace::Point,
                "vector" => ParamSpace::Vector,
                "normal" => ParamSpace::Normal,
                "matrix" => ParamSpace::Matrix,
                _ => ParamSpace::None,
            },
        });
    }
    let source = bundle
        .manifest
        .sources
        .get(entry.source)
        .ok_or_else(|| format!("source index {} is out of range", entry.source))?;
    Ok(ShaderCode {
        name: entry.name.clone(),
        kind,
        entry: entry.entry.clone(),
        wgsl: wgsl.to_string(),
        params,
        param_words: entry.param_block_words,
        globals_read: entry.globals_read.clone(),
        needs_derivatives: entry.needs_derivatives,
        source_hash: format!("{} {}", source.hash, bundle.manifest.compiler),
        loops: entry.loops.clone(),
        messages: entry
            .messages
            .iter()
            .map(|m| {
                let kind = match m.from.as_str() {
                    "lightsource" => ShaderKind::Light,
                    "surface" => ShaderKind::Surface,
                    "displacement" => ShaderKind::Displacement,
                    "atmosphere" => ShaderKind::Volume,
                    other => return Err(format!("unknown message source {other:?}")),
                };
                Ok((kind, m.name.clone()))
            })
            .collect::<Result<_, String>>()?,
        attributes: entry.attributes.clone(),
    })
}
