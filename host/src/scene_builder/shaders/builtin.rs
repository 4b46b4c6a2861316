//! The built-in surface and light shaders and their RISpec default
//! parameters: the pipeline's "no shader" baseline (plastic, matte,
//! constant, defaultsurface; ambient, distant and point lights, a
//! spotlight as a point light), and the built-in stand-in of an RSL light.

use super::rsl::Made;
use crate::diag::{Diagnostic, Location, RiResult};
use crate::rib::ParamList;
use crate::scene_builder::output::Output;
use glam::{DMat4, DVec3};
use reyes_pipeline::{Light, Surface};
use std::collections::HashMap;

/// A built-in shader's parameters: name and number of floats.
pub(super) type Known = &'static [(&'static str, usize)];

const PLASTIC: Known = &[
    ("Ka", 1),
    ("Kd", 1),
    ("Ks", 1),
    ("roughness", 1),
    ("specularcolor", 3),
];
const MATTE: Known = &[("Ka", 1), ("Kd", 1)];
const AMBIENT: Known = &[("intensity", 1), ("lightcolor", 3)];
const DISTANT: Known = &[("intensity", 1), ("lightcolor", 3), ("from", 3), ("to", 3)];
const POINT: Known = &[("intensity", 1), ("lightcolor", 3), ("from", 3)];
/// Built in as a point light at `from` (the cone is the RSL shader's).
const SPOT: Known = &[
    ("intensity", 1),
    ("lightcolor", 3),
    ("from", 3),
    ("to", 3),
    ("coneangle", 1),
    ("conedeltaangle", 1),
    ("beamdistribution", 1),
];

/// The parameters of the built-in light `name`, if it is one.
pub(super) fn known_light(name: &str) -> Option<Known> {
    match name {
        "ambientlight" => Some(AMBIENT),
        "distantlight" => Some(DISTANT),
        "pointlight" => Some(POINT),
        "spotlight" => Some(SPOT),
        _ => None,
    }
}

/// The values given for a built-in shader's parameters; the RISpec
/// defaults are the fallbacks passed to `scalar` and `triple`.
struct Given(HashMap<&'static str, Vec<f64>>);

impl Given {
    fn scalar(&self, name: &str, default: f64) -> f64 {
        self.0.get(name).map_or(default, |v| v[0])
    }

    fn triple(&self, name: &str, default: [f64; 3]) -> [f64; 3] {
        self.0.get(name).map_or(default, |v| [v[0], v[1], v[2]])
    }
}

fn f32x3(v: [f64; 3]) -> [f32; 3] {
    v.map(|x| x as f32)
}

/// Checks `params` against a built-in shader's; unknown names warn once.
fn shader_params(
    shader: &str,
    params: &ParamList,
    known: Known,
    out: &mut Output,
) -> RiResult<Given> {
    let mut given = HashMap::new();
    for p in &params.params {
        let Some(&(name, n)) = known.iter().find(|(k, _)| *k == p.name) else {
            out.warn_once(
                format!("param {shader} {}", p.name),
                &p.loc,
                format!(
                    "shader {shader:?} has no parameter {:?}; ignored (reported once)",
                    p.name
                ),
            );
            continue;
        };
        match p.floats() {
            Some(v) if v.len() == n => {
                given.insert(name, v);
            }
            _ => {
                let what = if n == 1 {
                    "1 number".to_string()
                } else {
                    format!("{n} numbers")
                };
                return Err(Diagnostic::error(
                    &p.loc,
                    format!(
                        "parameter {:?} of shader {shader:?} takes {what}, got {} ({})",
                        p.name,
                        p.values.len(),
                        p.decl
                    ),
                ));
            }
        }
    }
    Ok(Given(given))
}

/// The built-in surface `name` with `params`; `None` for any other shader.
pub(super) fn surface(
    name: &str,
    params: &ParamList,
    out: &mut Output,
) -> RiResult<Option<Surface>> {
    Ok(Some(match name {
        "plastic" => {
            let g = shader_params(name, params, PLASTIC, out)?;
            Surface::Plastic {
                ka: g.scalar("Ka", 1.0) as f32,
                kd: g.scalar("Kd", 0.5) as f32,
                ks: g.scalar("Ks", 0.5) as f32,
                roughness: g.scalar("roughness", 0.1) as f32,
                specular_color: f32x3(g.triple("specularcolor", [1.0; 3])),
            }
        }
        "matte" => {
            let g = shader_params(name, params, MATTE, out)?;
            Surface::Matte {
                ka: g.scalar("Ka", 1.0) as f32,
                kd: g.scalar("Kd", 1.0) as f32,
            }
        }
        "constant" => {
            shader_params(name, params, &[], out)?;
            Surface::Constant
        }
        "defaultsurface" => {
            shader_params(name, params, &[], out)?;
            Surface::DefaultSurface
        }
        _ => return Ok(None),
    }))
}

/// A light and its object-space `from` and `to` (for the world-space copy).
pub(super) type Placed = (Light, [f64; 3], [f64; 3]);

/// A built-in light from its parameters; `space` gives its space to
/// camera (after the parameters are checked: their errors come first).
pub(super) fn light(
    at: &Location,
    name: &str,
    params: &ParamList,
    known: Known,
    space: impl FnOnce() -> RiResult<DMat4>,
    out: &mut Output,
) -> RiResult<Placed> {
    let g = shader_params(name, params, known, out)?;
    let m = &space()?;
    let intensity = g.scalar("intensity", 1.0) as f32;
    let color = f32x3(g.triple("lightcolor", [1.0; 3]));
    // Positions are in the current space at the LightSource call.
    let from_obj = g.triple("from", [0.0; 3]);
    let to_obj = g.triple("to", [0.0, 0.0, 1.0]);
    let from = camera_point(at, m, from_obj)?;
    let light = match name {
        "ambientlight" => Light::Ambient { intensity, color },
        "distantlight" => {
            let to = camera_point(at, m, to_obj)?;
            if from == to {
                return Err(Diagnostic::error(
                    at,
                    "distantlight \"from\" and \"to\" are the same point",
                ));
            }
            Light::Distant {
                intensity,
                color,
                from,
                to,
            }
        }
        _ => Light::Point {
            intensity,
            color,
            from,
        },
    };
    Ok((light, from_obj, to_obj))
}

/// The built-in stand-in of an RSL light that has none: ambient for an
/// ambient shader, distant for `solar` with `from` and `to`, else a point
/// light at `from` (or the shader-space origin); intensity and colour from
/// `intensity` and `lightcolor` when the shader has them. `m` is the
/// light's space to camera.
pub(super) fn approximate_light(at: &Location, made: &Made, m: &DMat4) -> RiResult<Placed> {
    let (e, f) = (&made.entry, &made.filled);
    let intensity = f.float(e, "intensity").unwrap_or(1.0);
    let color = f.triple(e, "lightcolor", "color").unwrap_or([1.0; 3]);
    let from = match f.triple(e, "from", "point") {
        Some(p) => p,
        None => camera_point(at, m, [0.0; 3])?,
    };
    let to = f.triple(e, "to", "point");
    let light = match (e.light_type.as_deref(), to) {
        (Some("ambient"), _) => Light::Ambient { intensity, color },
        (Some("solar"), Some(to)) if to != from => Light::Distant {
            intensity,
            color,
            from,
            to,
        },
        _ => Light::Point {
            intensity,
            color,
            from,
        },
    };
    // Back to object space for the world-space copy.
    let to_object = |p: [f32; 3]| {
        m.inverse()
            .project_point3(DVec3::from(p.map(f64::from)))
            .to_array()
    };
    Ok((light, to_object(from), to_object(to.unwrap_or(from))))
}

/// `p` in the space of `m`, in camera space; errors outside f32 range.
fn camera_point(at: &Location, m: &DMat4, p: [f64; 3]) -> RiResult<[f32; 3]> {
    let c = m
        .transform_point3(DVec3::from(p))
        .to_array()
        .map(|x| x as f32);
    if c.iter().all(|x| x.is_finite()) {
        Ok(c)
    } else {
        Err(Diagnostic::error(
            at,
            "light position is out of range in camera space",
        ))
    }
}
