//! `Attribute "displacementbound"`: how far the displacement shader may
//! move points, and that distance in camera space for a primitive.

use crate::diag::{Diagnostic, RiResult};
use crate::rib::{ParamList, Values};
use crate::scene_builder::output::Output;
use crate::scene_builder::state::GraphicsState;
use glam::DMat4;
use std::collections::HashMap;

/// The standard spaces a bound may be given in (named ones come from
/// `CoordinateSystem`).
const STANDARD: [&str; 5] = ["object", "shader", "camera", "current", "world"];

/// The largest factor by which `m` scales a unit axis: a sphere of radius
/// `r` in `m`'s space fits in one of radius `r * axis_scale(m)` (for the
/// axis-aligned and uniformly scaled transforms scenes use; a sheared one
/// may stretch a diagonal further).
fn axis_scale(m: &DMat4) -> f64 {
    [m.x_axis, m.y_axis, m.z_axis]
        .iter()
        .map(|c| c.truncate().length())
        .fold(0.0, f64::max)
}

/// `Attribute "displacementbound" "sphere" [r] "coordinatesystem" [s]`
/// into `state`; `named` are the `CoordinateSystem`s defined so far.
pub(super) fn displacement_bound_attribute(
    params: &ParamList,
    state: &mut GraphicsState,
    named: &HashMap<String, DMat4>,
    out: &mut Output,
) -> RiResult {
    let mut bound = state.displacement_bound.clone();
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
                if STANDARD.contains(&space.as_str()) || named.contains_key(space)
                {
                    bound.1 = space.clone();
                } else {
                    out.warnings.push(Diagnostic::warning(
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
            (other, _) => out.warn_once(
                format!("displacementbound {other}"),
                &p.loc,
                format!("`Attribute \"displacementbound\"` has no parameter {other:?}; ignored (reported once)"),
            ),
        }
    }
    state.displacement_bound = bound;
    Ok(())
}

/// The bound of `state` as a camera-space distance, for a primitive
/// whose object space is `object_to_camera`.
pub(in crate::scene_builder) fn displacement_bound(
    state: &GraphicsState,
    world_to_camera: &DMat4,
    named: &HashMap<String, DMat4>,
    object_to_camera: &DMat4,
) -> f32 {
    let (r, space) = &state.displacement_bound;
    if *r == 0.0 {
        return 0.0;
    }
    let m = match space.as_str() {
        "object" => *object_to_camera,
        "shader" => state.displacement.map_or(*object_to_camera, |(_, m)| m),
        "camera" | "current" => DMat4::IDENTITY,
        "world" => *world_to_camera,
        name => named.get(name).copied().unwrap_or(*object_to_camera),
    };
    (r * axis_scale(&m)) as f32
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
