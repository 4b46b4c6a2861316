//! `Displacement` and `Attribute "displacementbound"`: the displacement
//! instance and how far it may move points, as a camera-space distance.

use super::SceneBuilder;
use crate::diag::{Diagnostic, Location, RiResult};
use crate::rib::{ParamList, Values};
use glam::DMat4;
use reyes_pipeline::ShaderKind;

/// The standard spaces a bound may be given in (named ones come from
/// `CoordinateSystem`).
const STANDARD: [&str; 5] = ["object", "shader", "camera", "current", "world"];

/// The largest factor by which `m` scales a unit axis: a sphere of radius
/// `r` in `m`'s space fits in one of radius `r * axis_scale(m)` (for the
/// axis-aligned and uniformly scaled transforms scenes use; a sheared one
/// may stretch a diagonal further).
pub(super) fn axis_scale(m: &DMat4) -> f64 {
    [m.x_axis, m.y_axis, m.z_axis]
        .iter()
        .map(|c| c.truncate().length())
        .fold(0.0, f64::max)
}

impl SceneBuilder {
    pub(super) fn displacement_request(
        &mut self,
        at: &Location,
        name: &str,
        params: &ParamList,
    ) -> RiResult {
        if self.ignoring_world {
            return Ok(());
        }
        if name.is_empty() || name == "null" {
            self.state.displacement = None;
            return Ok(());
        }
        if self.shading.is_none() {
            self.warn_once(
                "displacement off".into(),
                at,
                "`Displacement` is ignored: RSL shaders are off (reported once)".into(),
            );
            return Ok(());
        }
        let made = self.rsl_instance(
            at,
            "Displacement",
            name,
            params,
            ShaderKind::Displacement,
            "no displacement",
        )?;
        let shader_space = self.current_to_camera();
        self.state.displacement = made.map(|m| (m.index, shader_space));
        Ok(())
    }

    /// `Attribute "displacementbound" "sphere" [r] "coordinatesystem" [s]`.
    pub(super) fn displacement_bound_request(
        &mut self,
        _at: &Location,
        params: &ParamList,
    ) -> RiResult {
        let mut bound = self.state.displacement_bound.clone();
        for p in &params.params {
            match (p.name.as_str(), &p.values) {
                ("sphere", _) => match p.floats().as_deref() {
                    Some([r]) if *r >= 0.0 && r.is_finite() => bound.0 = *r,
                    _ => {
                        return Err(Diagnostic::error(
                            &p.loc,
                            "\"sphere\" takes one non-negative number (the displacement bound)",
                        ))
                    }
                },
                ("coordinatesystem", Values::Strings(v)) if v.len() == 1 => {
                    let space = &v[0];
                    if STANDARD.contains(&space.as_str()) || self.named_spaces.contains_key(space)
                    {
                        bound.1 = space.clone();
                    } else {
                        self.warnings.push(Diagnostic::warning(
                            &p.loc,
                            format!(
                                "unknown coordinate system {space:?} for the displacement bound; using \"object\""
                            ),
                        ));
                        bound.1 = "object".into();
                    }
                }
                ("coordinatesystem", _) => {
                    return Err(Diagnostic::error(
                        &p.loc,
                        "\"coordinatesystem\" takes one string",
                    ))
                }
                (other, _) => self.warn_once(
                    format!("displacementbound {other}"),
                    &p.loc,
                    format!("`Attribute \"displacementbound\"` has no parameter {other:?}; ignored (reported once)"),
                ),
            }
        }
        self.state.displacement_bound = bound;
        Ok(())
    }

    /// The bound of the current state as a camera-space distance, for a
    /// primitive whose object space is `object_to_camera`.
    pub(super) fn displacement_bound(&self, object_to_camera: &DMat4) -> f32 {
        let (r, space) = &self.state.displacement_bound;
        if *r == 0.0 {
            return 0.0;
        }
        let m = match space.as_str() {
            "object" => *object_to_camera,
            "shader" => self
                .state
                .displacement
                .map_or(*object_to_camera, |(_, m)| m),
            "camera" | "current" => DMat4::IDENTITY,
            "world" => self.world_to_camera,
            named => self
                .named_spaces
                .get(named)
                .copied()
                .unwrap_or(*object_to_camera),
        };
        (r * axis_scale(&m)) as f32
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    #[test]
    fn axis_scale_is_the_longest_scaled_axis() {
        let m = DMat4::from_translation(DVec3::new(5.0, 0.0, 0.0))
            * DMat4::from_scale(DVec3::new(2.0, 3.0, 0.5));
        assert!((axis_scale(&m) - 3.0).abs() < 1e-12);
        let r = DMat4::from_axis_angle(DVec3::Z, 0.7) * DMat4::from_scale(DVec3::splat(4.0));
        assert!((axis_scale(&r) - 4.0).abs() < 1e-12);
    }
}
