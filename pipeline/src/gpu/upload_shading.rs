//! Scene → GPU data for RSL shading: the parameter word buffer, the
//! instance records, the space matrices (fixed spaces, then one object
//! space per material, one shader space per instance, then named systems).

use super::layout::*;
use crate::scene::{Camera, Scene};
use crate::shading::ShaderKind;
use crate::RenderError;
use glam::{DMat4, DVec4};

pub struct ShadingData {
    /// Parameter blocks, then light categories, then the named-space table.
    pub params: Vec<u32>,
    pub instances: Vec<GpuShaderInstance>,
    pub matrices: Vec<[[f32; 4]; 4]>,
    /// Word offset and count of the (hash, matrix) pairs in `params`.
    pub named_spaces: (u32, u32),
    /// Index of material `i`'s object space in `matrices`.
    pub object_spaces: Vec<u32>,
    /// Word offset in `params` of material `i`'s `attribute()` table
    /// ([`lookup_table`]); equal tables are stored once.
    pub attribute_lookups: Vec<u32>,
}

fn finite(m: &[[f32; 4]; 4]) -> bool {
    m.as_flattened().iter().all(|v| v.is_finite())
}

fn to_f32(m: DMat4) -> [[f32; 4]; 4] {
    m.to_cols_array_2d().map(|c| c.map(|x| x as f32))
}

/// The answers of `option()` and `rendererinfo()` (RISpec 3.2 §15.8),
/// the same for the whole frame, as a [`lookup_table`]: the camera's
/// options, the renderer's name and version, and `options` (the scene's
/// `Option` values; the camera's names win).
pub fn frame_lookups(camera: &Camera, options: &[crate::LookupValue]) -> Vec<u32> {
    use reyes_shaderlibs::abi::{LOOKUP_OPTION as OPTION, LOOKUP_RENDERERINFO as RENDERERINFO};
    use reyes_shaderlibs::hash::string_hash;
    let [w, h] = camera.resolution.map(|x| x as f32);
    let format = vec![w, h, camera.pixel_aspect];
    let text = |s: &str| f32::from_bits(string_hash(s));
    let version: Vec<f32> = env!("CARGO_PKG_VERSION")
        .split('.')
        .map(|p| p.parse::<f32>().unwrap_or(0.0))
        .chain(std::iter::repeat(0.0))
        .take(4)
        .collect();
    let entries: Vec<(u32, &str, Vec<f32>)> = vec![
        (OPTION, "Format", format.clone()),
        (OPTION, "DeviceResolution", format),
        (
            OPTION,
            "FrameAspectRatio",
            vec![w * camera.pixel_aspect / h],
        ),
        (OPTION, "Clipping", camera.clipping.to_vec()),
        (
            OPTION,
            "PixelSamples",
            camera.pixel_samples.map(|x| x as f32).to_vec(),
        ),
        (RENDERERINFO, "renderer", vec![text("reyes")]),
        (RENDERERINFO, "version", version),
        (
            RENDERERINFO,
            "versionstring",
            vec![text(env!("CARGO_PKG_VERSION"))],
        ),
    ];
    let known: Vec<(u32, u32, Vec<u32>)> = entries
        .into_iter()
        .map(|(what, name, values)| {
            (
                what,
                string_hash(name),
                values.iter().map(|v| v.to_bits()).collect(),
            )
        })
        .collect();
    let given = options
        .iter()
        .filter(|o| !known.iter().any(|k| k.1 == o.name))
        .map(|o| (OPTION, o.name, o.words.clone()));
    let given: Vec<_> = given.collect();
    lookup_table(known.into_iter().chain(given))
}

/// A lookup value's words in camera space: a point, vector or normal
/// moved from object space by `object_to_camera` (column-stored).
fn to_camera(l: &crate::LookupValue, object_to_camera: &[[f32; 4]; 4]) -> Vec<u32> {
    use crate::ParamSpace;
    if l.space == ParamSpace::None || l.words.len() != 3 {
        return l.words.clone();
    }
    let m = glam::DMat4::from_cols_array_2d(&object_to_camera.map(|c| c.map(f64::from)));
    let v = glam::DVec3::from_array([0, 1, 2].map(|i| f64::from(f32::from_bits(l.words[i]))));
    let moved = match l.space {
        ParamSpace::Point => m.transform_point3(v),
        ParamSpace::Normal => m.inverse().transpose().transform_vector3(v),
        _ => m.transform_vector3(v),
    };
    moved
        .to_array()
        .iter()
        .map(|x| (*x as f32).to_bits())
        .collect()
}

/// A table `rsl_lookup` searches (rsl_glue.wgsl `rsl_lookup_table`): the
/// entry count, then per entry its selector word (`RSL_LOOKUP_*`, with an
/// attribute's `RSL_MSG_*` type in bits 8..16), the name's hash, the word
/// count and the words.
pub fn lookup_table(entries: impl IntoIterator<Item = (u32, u32, Vec<u32>)>) -> Vec<u32> {
    let mut out = vec![0];
    for (what, name, words) in entries {
        out[0] += 1;
        out.extend([what, name, words.len() as u32]);
        out.extend(words);
    }
    out
}

/// Screen → NDC (x right, y down, 0..1 over the screen window) and NDC →
/// raster (pixels).
pub(super) fn screen_to_ndc(camera: &Camera) -> (DMat4, DMat4) {
    let [l, r, b, t] = camera.screen_window.map(f64::from);
    let ndc = DMat4::from_cols(
        DVec4::new(1.0 / (r - l), 0.0, 0.0, 0.0),
        DVec4::new(0.0, -1.0 / (t - b), 0.0, 0.0),
        DVec4::Z,
        DVec4::new(-l / (r - l), t / (t - b), 0.0, 1.0),
    );
    let [w, h] = camera.resolution.map(f64::from);
    let raster = DMat4::from_scale(glam::DVec3::new(w, h, 1.0));
    (ndc, raster)
}

pub fn shading_data(scene: &Scene) -> Result<ShadingData, RenderError> {
    let bad = |m: String| Err(RenderError::Scene(m));
    let lib = &scene.shaders;
    let screen = scene.camera.to_screen();
    let (ndc, raster) = screen_to_ndc(&scene.camera);
    let mut matrices = vec![
        scene.spaces.world_to_camera,
        to_f32(screen.inverse()),
        to_f32((ndc * screen).inverse()),
        to_f32((raster * ndc * screen).inverse()),
    ];
    debug_assert_eq!(matrices.len() as u32, FIXED_SPACES);
    let mut object_spaces = Vec::with_capacity(scene.attributes.len());
    for a in &scene.attributes {
        object_spaces.push(matrices.len() as u32);
        matrices.push(a.object_to_camera);
    }
    let mut params = Vec::new();
    let mut instances = Vec::with_capacity(lib.instances.len());
    for (i, inst) in lib.instances.iter().enumerate() {
        let Some(code) = lib.shaders.get(inst.code as usize) else {
            return bad(format!(
                "shader instance {i} names shader {} of {}",
                inst.code,
                lib.shaders.len()
            ));
        };
        if inst.params.len() != code.param_words as usize {
            return bad(format!(
                "shader instance {i} ({}) has {} parameter words, the shader needs {}",
                code.name,
                inst.params.len(),
                code.param_words
            ));
        }
        let start = params.len() as u32;
        params.extend_from_slice(&inst.params);
        let categories = params.len() as u32;
        params.extend_from_slice(&inst.categories);
        instances.push(GpuShaderInstance {
            code: inst.code,
            params: start,
            space: matrices.len() as u32,
            categories,
            category_count: inst.categories.len() as u32,
            kind: match code.kind {
                ShaderKind::Surface => 0,
                ShaderKind::Displacement => 1,
                ShaderKind::Light => 2,
                ShaderKind::Volume => 3,
                ShaderKind::Imager => 4,
            },
            pad: [0; 2],
        });
        matrices.push(inst.shader_to_camera);
    }
    let named_start = params.len() as u32;
    for (hash, m) in &scene.spaces.named {
        params.push(*hash);
        params.push(matrices.len() as u32);
        matrices.push(*m);
    }
    if let Some(i) = matrices.iter().position(|m| !finite(m)) {
        return bad(format!("coordinate system {i} has a NaN or infinite entry"));
    }
    let named_spaces = (named_start, scene.spaces.named.len() as u32);
    // right after the named spaces (rsl_glue.wgsl rsl_lookup finds it there)
    params.extend(frame_lookups(&scene.camera, &scene.option_lookups));
    // each attribute set's attribute() table, equal ones shared
    let mut tables: std::collections::HashMap<Vec<u32>, u32> = Default::default();
    let mut attribute_lookups = Vec::with_capacity(scene.attributes.len());
    for a in &scene.attributes {
        let table = lookup_table(
            a.lookups
                .iter()
                .map(|l| (l.ty << 8, l.name, to_camera(l, &a.object_to_camera))),
        );
        let at = *tables.entry(table).or_insert_with_key(|t| {
            let at = params.len() as u32;
            params.extend_from_slice(t);
            at
        });
        attribute_lookups.push(at);
    }
    // Storage bindings may not be empty.
    if params.is_empty() {
        params.push(0);
    }
    if instances.is_empty() {
        instances.push(GpuShaderInstance::zeroed());
    }
    Ok(ShadingData {
        params,
        instances,
        matrices,
        named_spaces,
        object_spaces,
        attribute_lookups,
    })
}

use bytemuck::Zeroable;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Projection;

    #[test]
    fn raster_space_maps_to_camera_space() {
        let camera = Camera {
            jitter: true,
            resolution: [640, 480],
            projection: Projection::Perspective { fov_degrees: 90.0 },
            clipping: [0.1, 100.0],
            ..Default::default()
        };
        let screen = camera.to_screen();
        let (ndc, raster) = screen_to_ndc(&camera);
        let m = raster * ndc * screen;
        // a point on the optical axis lands at the image centre
        let c = m.project_point3(glam::DVec3::new(0.0, 0.0, 10.0));
        assert!(
            (c.x - 320.0).abs() < 1e-9 && (c.y - 240.0).abs() < 1e-9,
            "{c}"
        );
        // screen y up is raster y down; near maps to z = 0, far to 1
        let top = m.project_point3(glam::DVec3::new(0.0, 1.0, 1.0));
        assert!(top.y < 240.0);
        assert!(
            screen
                .project_point3(glam::DVec3::new(0.0, 0.0, 0.1f32 as f64))
                .z
                .abs()
                < 1e-12
        );
        assert!((screen.project_point3(glam::DVec3::new(0.0, 0.0, 100.0)).z - 1.0).abs() < 1e-12);
        // the inverse takes raster back to camera space
        let back = m.inverse().project_point3(c);
        assert!(
            (back - glam::DVec3::new(0.0, 0.0, 10.0)).length() < 1e-9,
            "{back}"
        );
    }
}

#[cfg(test)]
mod lookup_tests {
    /// texture.wgsl's RSL_HASH_* constants are the hashes of their names.
    #[test]
    fn lookup_hashes_are_the_strings() {
        let glue = super::super::link::TEXTURE_WGSL;
        for (constant, text) in [
            ("RSL_HASH_RESOLUTION", "resolution"),
            ("RSL_HASH_CHANNELS", "channels"),
            ("RSL_HASH_TYPE", "type"),
            ("RSL_HASH_EXISTS", "exists"),
            ("RSL_HASH_TEXTURE", "texture"),
            ("RSL_HASH_SHADOW", "shadow"),
            ("RSL_HASH_SHADOW_BIAS", "shadow:bias"),
        ] {
            let want = format!(
                "const {constant}: u32 = {:#010x}u;",
                reyes_shaderlibs::hash::string_hash(text)
            );
            assert!(glue.contains(&want), "{want}");
        }
    }
}
