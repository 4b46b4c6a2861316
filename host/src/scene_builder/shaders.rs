//! The built-in surface and light shaders, their RISpec default parameters,
//! and the active light list (`LightSource`, `Illuminate`).

use super::SceneBuilder;
use crate::diag::{Diagnostic, Location, RiResult};
use crate::rib::{LightHandle, ParamList};
use glam::DVec3;
use reyes_pipeline::{Light, Surface};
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
                self.warn_once(
                    format!("surface {other}"),
                    at,
                    format!(
                        "unknown surface shader {other:?}: using \"defaultsurface\" (built-ins: plastic, matte, constant, defaultsurface; reported once)"
                    ),
                );
                Surface::DefaultSurface
            }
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
            "ambientlight" => AMBIENT,
            "distantlight" => DISTANT,
            "pointlight" => POINT,
            other => {
                self.warn_once(
                    format!("light {other}"),
                    at,
                    format!(
                        "unknown light shader {other:?} ignored (built-ins: ambientlight, distantlight, pointlight; reported once)"
                    ),
                );
                self.light_handles.insert(handle.clone(), None);
                return Ok(());
            }
        };
        let g = self.shader_params(name, params, known)?;
        let intensity = g.scalar("intensity", 1.0) as f32;
        let color = f32x3(g.triple("lightcolor", [1.0; 3]));
        // Positions are in the current space at the LightSource call.
        let m = self.object_to_camera(at, "a light source")?;
        let point = |p: [f64; 3]| -> RiResult<[f32; 3]> {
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
        };
        let from = point(g.triple("from", [0.0; 3]))?;
        let light = match name {
            "ambientlight" => Light::Ambient { intensity, color },
            "distantlight" => {
                let to = point(g.triple("to", [0.0, 0.0, 1.0]))?;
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
        let camera_fixed = !self.in_world();
        if let Some(world) = &mut self.world {
            let to = g.triple("to", [0.0, 0.0, 1.0]);
            world.push_light(
                &self.state.ctm,
                g.triple("from", [0.0; 3]),
                to,
                camera_fixed,
            );
        }
        let index = self.scene.lights.len() as u32;
        self.scene.lights.push(light);
        self.light_handles.insert(handle.clone(), Some(index));
        self.state.set_light(index, true);
        Ok(())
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
