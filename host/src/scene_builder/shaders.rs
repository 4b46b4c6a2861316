//! The built-in surface and light shaders, their RISpec default parameters,
//! and the active light list (`LightSource`, `Illuminate`).
//!
//! With shaders on, every request also makes an RSL instance (`rsl.rs`):
//! the built-in value stays the pipeline's "no shader" baseline (plastic,
//! matte, constant, defaultsurface; ambient, distant and point lights, a
//! spotlight as a point light), and any other shader is `defaultsurface` or
//! a light approximated from its `from`/`to`/`intensity`/`lightcolor`.

use super::SceneBuilder;
use crate::diag::{Diagnostic, Location, RiResult};
use crate::rib::{LightHandle, ParamList};
use glam::{DMat4, DVec3};
use reyes_pipeline::{Light, ShaderKind, Surface};
use std::collections::HashMap;

/// A built-in shader's parameters: name and number of floats.
type Known = &'static [(&'static str, usize)];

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

impl SceneBuilder {
    /// Checks `params` against a built-in shader's; unknown names warn once.
    fn shader_params(&mut self, shader: &str, params: &ParamList, known: Known) -> RiResult<Given> {
        let mut given = HashMap::new();
        for p in &params.params {
            let Some(&(name, n)) = known.iter().find(|(k, _)| *k == p.name) else {
                self.warn_once(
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

    pub(super) fn surface_request(
        &mut self,
        at: &Location,
        name: &str,
        params: &ParamList,
    ) -> RiResult {
        self.state.surface = match name {
            "plastic" => {
                let g = self.shader_params(name, params, PLASTIC)?;
                Surface::Plastic {
                    ka: g.scalar("Ka", 1.0) as f32,
                    kd: g.scalar("Kd", 0.5) as f32,
                    ks: g.scalar("Ks", 0.5) as f32,
                    roughness: g.scalar("roughness", 0.1) as f32,
                    specular_color: f32x3(g.triple("specularcolor", [1.0; 3])),
                }
            }
            "matte" => {
                let g = self.shader_params(name, params, MATTE)?;
                Surface::Matte {
                    ka: g.scalar("Ka", 1.0) as f32,
                    kd: g.scalar("Kd", 1.0) as f32,
                }
            }
            "constant" => {
                self.shader_params(name, params, &[])?;
                Surface::Constant
            }
            "defaultsurface" => {
                self.shader_params(name, params, &[])?;
                Surface::DefaultSurface
            }
            other => {
                if self.shading.is_none() {
                    self.warn_once(
                        format!("surface {other}"),
                        at,
                        format!(
                            "unknown surface shader {other:?}: using \"defaultsurface\" (built-ins: plastic, matte, constant, defaultsurface; reported once)"
                        ),
                    );
                }
                Surface::DefaultSurface
            }
        };
        if self.shading.is_none() || self.ignoring_world {
            return Ok(());
        }
        let fallback = "using \"defaultsurface\"";
        self.state.surface_shader =
            match self.rsl_instance(at, "Surface", name, params, ShaderKind::Surface, fallback)? {
                Some(made) => Some(made.index),
                None => self.default_surface_instance(at)?,
            };
        Ok(())
    }

    pub(super) fn light_source_request(
        &mut self,
        at: &Location,
        name: &str,
        handle: &LightHandle,
        params: &ParamList,
    ) -> RiResult {
        if self.ignoring_world {
            return Ok(());
        }
        let known = match name {
            "ambientlight" => Some(AMBIENT),
            "distantlight" => Some(DISTANT),
            "pointlight" => Some(POINT),
            "spotlight" => Some(SPOT),
            _ => None,
        };
        if known.is_none() && self.shading.is_none() {
            self.warn_once(
                format!("light {name}"),
                at,
                format!(
                    "unknown light shader {name:?} ignored (built-ins: ambientlight, distantlight, pointlight, spotlight; reported once)"
                ),
            );
            self.light_handles.insert(handle.clone(), None);
            return Ok(());
        }
        // Built-in values first: their errors read as before.
        let builtin = match known {
            Some(k) => Some(self.builtin_light(at, name, params, k)?),
            None => None,
        };
        let made = self.rsl_instance(
            at,
            "LightSource",
            name,
            params,
            ShaderKind::Light,
            "the light is skipped",
        )?;
        // A built-in light whose RSL shader failed (warned) stays, with no
        // shader: the baseline still sees it.
        let (light, from, to) = match (builtin, &made) {
            (Some(b), _) => b,
            (None, Some(m)) => self.approximate_light(at, m)?,
            (None, None) => {
                self.light_handles.insert(handle.clone(), None);
                return Ok(());
            }
        };
        let camera_fixed = !self.in_world();
        if let Some(world) = &mut self.world {
            world.push_light(&self.state.ctm, from, to, camera_fixed);
        }
        let index = self.scene.lights.len() as u32;
        self.scene.lights.push(light);
        self.scene.light_shaders.push(made.map(|m| m.index));
        self.light_handles.insert(handle.clone(), Some(index));
        self.state.set_light(index, true);
        Ok(())
    }

    /// `AreaLightSource`: not supported as an area light; the shader runs
    /// as a `LightSource` at its shader-space position (point-sampled), and
    /// the geometry that follows renders as ordinary geometry.
    pub(super) fn area_light_source_request(
        &mut self,
        at: &Location,
        name: &str,
        handle: &LightHandle,
        params: &ParamList,
    ) -> RiResult {
        self.warn_once(
            "AreaLightSource".into(),
            at,
            "area lights are not supported: `AreaLightSource` is treated as a `LightSource` (point-sampled at its position); its geometry renders as ordinary geometry (reported once)".into(),
        );
        self.light_source_request(at, name, handle, params)
    }

    /// A built-in light from its parameters, and its object-space `from`
    /// and `to` (for the world-space copy).
    fn builtin_light(
        &mut self,
        at: &Location,
        name: &str,
        params: &ParamList,
        known: Known,
    ) -> RiResult<(Light, [f64; 3], [f64; 3])> {
        let g = self.shader_params(name, params, known)?;
        let intensity = g.scalar("intensity", 1.0) as f32;
        let color = f32x3(g.triple("lightcolor", [1.0; 3]));
        // Positions are in the current space at the LightSource call.
        let m = self.object_to_camera(at, "a light source")?;
        let from_obj = g.triple("from", [0.0; 3]);
        let to_obj = g.triple("to", [0.0, 0.0, 1.0]);
        let from = camera_point(at, &m, from_obj)?;
        let light = match name {
            "ambientlight" => Light::Ambient { intensity, color },
            "distantlight" => {
                let to = camera_point(at, &m, to_obj)?;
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
    /// ambient shader, distant for `solar` with `from` and `to`, else a
    /// point light at `from` (or the shader-space origin); intensity and
    /// colour from `intensity` and `lightcolor` when the shader has them.
    fn approximate_light(
        &mut self,
        at: &Location,
        made: &super::rsl::Made,
    ) -> RiResult<(Light, [f64; 3], [f64; 3])> {
        let (e, f) = (&made.entry, &made.filled);
        let intensity = f.float(e, "intensity").unwrap_or(1.0);
        let color = f.triple(e, "lightcolor", "color").unwrap_or([1.0; 3]);
        let m = self.object_to_camera(at, "a light source")?;
        let from = match f.triple(e, "from", "point") {
            Some(p) => p,
            None => camera_point(at, &m, [0.0; 3])?,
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

    pub(super) fn illuminate_request(
        &mut self,
        at: &Location,
        handle: &LightHandle,
        on: bool,
    ) -> RiResult {
        if self.ignoring_world {
            return Ok(());
        }
        match self.light_handles.get(handle) {
            Some(Some(index)) => {
                let index = *index;
                self.state.set_light(index, on);
            }
            Some(None) => {}
            None => self.warnings.push(Diagnostic::warning(
                at,
                format!("`Illuminate`: no light source has the handle {handle}; ignored"),
            )),
        }
        Ok(())
    }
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
