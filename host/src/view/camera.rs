//! The viewer's camera controller: orbit, pan, dolly and fly, in the
//! RenderMan camera conventions (camera space is left-handed: +x right, +y
//! up, +z into the screen).
//!
//! The controller never edits the RIB's world-to-camera matrix `W`. It
//! keeps a rigid motion `M` of the camera in world space, so that the
//! camera-to-world matrix is `M · W⁻¹` and the world-to-camera matrix is
//! `W · M⁻¹`. Any `W` the RIB gives (mirrored by `Scale 1 1 -1`, scaled,
//! ...) keeps its handedness and scale; reset is `M = I` and gives `W`
//! back exactly. All arithmetic is f64.
//!
//! - orbit: turntable about the pivot: yaw about the world axis nearest to
//!   the RIB camera's up (+y) direction, pitch about the camera's x axis;
//!   the signs are chosen from the actual geometry, so "orbit right" moves
//!   the camera towards its own +x in any world handedness;
//! - pan: camera and pivot move along the camera's x and y;
//! - dolly: the camera moves along its +z (the view direction), the pivot
//!   stays;
//! - fly: camera and pivot move along the camera's axes.

use glam::{DMat4, DQuat, DVec3};
use reyes_pipeline::{Projection, Scene};

#[derive(Clone, Debug, PartialEq)]
pub struct CameraController {
    /// The RIB's world-to-camera matrix: what reset returns to.
    rib: DMat4,
    /// The matrix the motion is relative to (the RIB's, or the one before
    /// a reload that kept the user's camera).
    base: DMat4,
    /// World-space rigid motion of the camera.
    motion: DMat4,
    /// Orbit centre in world space, and its RIB value.
    pivot: DVec3,
    rib_pivot: DVec3,
    /// World-space turntable axis.
    up: DVec3,
    /// Scene size in world units, for fly speeds.
    size: f64,
    moved: bool,
}

/// The world axis (±x, ±y or ±z) closest to `v`.
fn nearest_axis(v: DVec3) -> DVec3 {
    let a = v.abs();
    let axis = if a.x >= a.y && a.x >= a.z {
        DVec3::X * v.x.signum()
    } else if a.y >= a.z {
        DVec3::Y * v.y.signum()
    } else {
        DVec3::Z * v.z.signum()
    };
    if axis.is_finite() && axis != DVec3::ZERO {
        axis
    } else {
        DVec3::Z
    }
}

/// Bounds of the scene's camera-space control points (and quadrics' boxes): the distance from the
/// eye to the centre along +z (at least `fallback`'s tenth) and the size.
pub fn scene_extent(scene: &Scene) -> (f64, f64) {
    let mut lo = DVec3::splat(f64::INFINITY);
    let mut hi = DVec3::splat(f64::NEG_INFINITY);
    let points = scene.patches.iter().flat_map(|p| p.points.iter());
    let points = points.chain(
        scene
            .subdivision_meshes
            .iter()
            .flat_map(|m| m.positions.iter()),
    );
    let points = points.map(|p| p.map(f64::from));
    let points = points.chain(scene.quadrics.iter().flat_map(|q| q.camera_corners()));
    for p in points {
        let p = DVec3::from(p);
        lo = lo.min(p);
        hi = hi.max(p);
    }
    if !lo.is_finite() || !hi.is_finite() {
        return (5.0, 10.0);
    }
    let size = (hi - lo).length().max(1e-6);
    let centre = (lo + hi) * 0.5;
    let distance = if centre.z > 0.0 { centre.z } else { size * 0.5 };
    (distance, size)
}

impl CameraController {
    /// A controller at the RIB camera `world_to_camera`, orbiting the point
    /// `pivot_distance` ahead of the eye; `size` scales the fly speed.
    pub fn new(world_to_camera: DMat4, pivot_distance: f64, size: f64) -> CameraController {
        let mut c = CameraController {
            rib: world_to_camera,
            base: world_to_camera,
            motion: DMat4::IDENTITY,
            pivot: DVec3::ZERO,
            rib_pivot: DVec3::ZERO,
            up: DVec3::Z,
            size: size.max(1e-6),
            moved: false,
        };
        c.set_pivot_distance(pivot_distance);
        c.up = nearest_axis(c.axis(1));
        c
    }

    fn set_pivot_distance(&mut self, distance: f64) {
        let eye = self.eye();
        let pivot = eye + self.axis(2) * distance.max(1e-6);
        self.pivot = if pivot.is_finite() { pivot } else { eye };
        self.rib_pivot = self.pivot;
    }

    /// The matrix to render with.
    pub fn world_to_camera(&self) -> DMat4 {
        self.base * self.motion.inverse()
    }

    pub fn camera_to_world(&self) -> DMat4 {
        self.motion * self.base.inverse()
    }

    /// The RIB's matrix (reset's target).
    pub fn rib(&self) -> DMat4 {
        self.rib
    }

    /// Whether the user moved the camera since the last reset.
    pub fn moved(&self) -> bool {
        self.moved
    }

    pub fn pivot(&self) -> DVec3 {
        self.pivot
    }

    /// The eye in world space.
    pub fn eye(&self) -> DVec3 {
        self.camera_to_world().transform_point3(DVec3::ZERO)
    }

    /// Camera axis `i` (0 x right, 1 y up, 2 z view) as a world-space unit
    /// vector.
    pub fn axis(&self, i: usize) -> DVec3 {
        let mut v = DVec3::ZERO;
        v[i] = 1.0;
        self.camera_to_world()
            .transform_vector3(v)
            .normalize_or_zero()
    }

    /// Distance from the eye to the pivot.
    pub fn pivot_distance(&self) -> f64 {
        (self.pivot - self.eye()).length()
    }

    /// Scene size in world units.
    pub fn size(&self) -> f64 {
        self.size
    }

    fn apply(&mut self, m: DMat4) {
        self.motion = m * self.motion;
        self.moved = true;
    }

    /// Rotation about `axis` through the pivot by `angle`, with the sign
    /// that moves the eye towards `towards` for a positive angle.
    fn rotate_about_pivot(&mut self, axis: DVec3, angle: f64, towards: DVec3) {
        if angle == 0.0 || axis == DVec3::ZERO {
            return;
        }
        let offset = self.eye() - self.pivot;
        let sign = if axis.cross(offset).dot(towards) < 0.0 {
            -1.0
        } else {
            1.0
        };
        let r = DMat4::from_quat(DQuat::from_axis_angle(axis, sign * angle));
        let about = DMat4::from_translation(self.pivot) * r * DMat4::from_translation(-self.pivot);
        self.apply(about);
    }

    /// Orbits the pivot: `right` radians about the turntable axis (positive
    /// moves the camera towards its +x), then `up` radians about the
    /// camera's x axis (positive moves it towards its +y).
    pub fn orbit(&mut self, right: f64, up: f64) {
        let x = self.axis(0);
        self.rotate_about_pivot(self.up, right, x);
        let (x, y) = (self.axis(0), self.axis(1));
        self.rotate_about_pivot(x, up, y);
    }

    /// Moves camera and pivot by `dx`, `dy` world units along the camera's
    /// x and y axes.
    pub fn pan(&mut self, dx: f64, dy: f64) {
        let t = self.axis(0) * dx + self.axis(1) * dy;
        self.pivot += t;
        self.apply(DMat4::from_translation(t));
    }

    /// Moves the camera `d` world units along its +z (towards what it looks
    /// at); the pivot stays.
    pub fn dolly(&mut self, d: f64) {
        self.apply(DMat4::from_translation(self.axis(2) * d));
    }

    /// Dollies by a fraction of the distance to the pivot (`steps` > 0
    /// moves in; each step covers 15 % of the remaining distance, so the
    /// camera never passes the pivot).
    pub fn dolly_steps(&mut self, steps: f64) {
        let d = self.pivot_distance();
        self.dolly(d * (1.0 - 0.85f64.powf(steps)));
    }

    /// Flies camera and pivot by `v` world units in camera axes
    /// (x right, y up, z forward).
    pub fn fly(&mut self, v: DVec3) {
        if v == DVec3::ZERO {
            return;
        }
        let t = self.axis(0) * v.x + self.axis(1) * v.y + self.axis(2) * v.z;
        self.pivot += t;
        self.apply(DMat4::from_translation(t));
    }

    /// Back to the RIB camera, exactly.
    pub fn reset(&mut self) {
        self.base = self.rib;
        self.motion = DMat4::IDENTITY;
        self.pivot = self.rib_pivot;
        self.moved = false;
    }

    /// After a reload: the new RIB camera becomes reset's target; the view
    /// switches to it unless the user has moved the camera, whose view then
    /// stays as it is.
    pub fn rebase(&mut self, world_to_camera: DMat4, pivot_distance: f64, size: f64) {
        let fresh = CameraController::new(world_to_camera, pivot_distance, size);
        if self.moved {
            self.rib = fresh.rib;
            self.rib_pivot = fresh.rib_pivot;
            self.size = fresh.size;
        } else {
            *self = fresh;
        }
    }
}

/// World units per pixel at the pivot's depth, for panning with the mouse.
pub fn pan_scale(
    projection: Projection,
    screen_window: [f32; 4],
    height: u32,
    distance: f64,
) -> f64 {
    let h = f64::from(height.max(1));
    let window_h = f64::from((screen_window[3] - screen_window[2]).abs()).max(1e-9);
    match projection {
        // screen y = y / z / tan(fov/2) over the shorter side: the window's
        // height spans `window_h * tan(fov/2) * z` at depth z.
        Projection::Perspective { fov_degrees } => {
            let t = (f64::from(fov_degrees).to_radians() * 0.5).tan();
            window_h * t * distance / h
        }
        Projection::Orthographic => window_h / h,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The default scene's RIB camera: `Translate 0 -0.4 9`, `Rotate -110
    /// 1 0 0`, `Rotate 30 0 0 1` (premultiplied: points rotate about z
    /// first).
    fn rib_camera() -> DMat4 {
        DMat4::from_translation(DVec3::new(0.0, -0.4, 9.0))
            * DMat4::from_axis_angle(DVec3::X, (-110f64).to_radians())
            * DMat4::from_axis_angle(DVec3::Z, 30f64.to_radians())
    }

    fn close(a: DMat4, b: DMat4, eps: f64) -> bool {
        a.to_cols_array()
            .iter()
            .zip(b.to_cols_array())
            .all(|(x, y)| (x - y).abs() <= eps)
    }

    #[test]
    fn up_axis_is_world_z_for_the_default_scene() {
        let c = CameraController::new(rib_camera(), 9.0, 10.0);
        assert_eq!(c.up, DVec3::Z);
        assert!(!c.moved());
        assert_eq!(c.world_to_camera(), rib_camera());
    }

    #[test]
    fn orbit_by_360_degrees_returns_to_the_start() {
        for (right, up) in [(1.0, 0.0), (0.0, 1.0)] {
            let mut c = CameraController::new(rib_camera(), 9.0, 10.0);
            let step = std::f64::consts::TAU / 36.0;
            for _ in 0..36 {
                c.orbit(right * step, up * step);
            }
            assert!(
                close(c.world_to_camera(), rib_camera(), 1e-9),
                "{right} {up}: {:?}",
                c.world_to_camera()
            );
            assert!(c.moved());
        }
    }

    #[test]
    fn orbit_keeps_the_pivot_centred_and_moves_towards_camera_x() {
        let mut c = CameraController::new(rib_camera(), 9.0, 10.0);
        let eye = c.eye();
        let x = c.axis(0);
        let y = c.axis(1);
        c.orbit(0.3, 0.0);
        assert!(
            (c.eye() - eye).dot(x) > 0.0,
            "orbit right moves the camera right"
        );
        let p = c.world_to_camera().transform_point3(c.pivot());
        assert!(
            p.x.abs() < 1e-9 && p.y.abs() < 1e-9 && (p.z - 9.0).abs() < 1e-9,
            "{p}"
        );
        let mut c = CameraController::new(rib_camera(), 9.0, 10.0);
        c.orbit(0.0, 0.2);
        assert!((c.eye() - eye).dot(y) > 0.0, "orbit up moves the camera up");
    }

    #[test]
    fn orbit_direction_holds_in_a_mirrored_camera() {
        // `Scale 1 1 -1` before the camera transform: a right-handed RIB.
        let w = DMat4::from_scale(DVec3::new(1.0, 1.0, -1.0))
            * DMat4::from_translation(DVec3::new(0.0, 0.0, -5.0));
        let mut c = CameraController::new(w, 5.0, 2.0);
        let eye = c.eye();
        let x = c.axis(0);
        c.orbit(0.1, 0.0);
        assert!((c.eye() - eye).dot(x) > 0.0);
        // The camera still looks at the pivot.
        let p = c.world_to_camera().transform_point3(c.pivot());
        assert!(p.x.abs() < 1e-9 && p.y.abs() < 1e-9 && p.z > 0.0, "{p}");
    }

    #[test]
    fn dolly_moves_along_camera_plus_z() {
        let mut c = CameraController::new(rib_camera(), 9.0, 10.0);
        let world = DVec3::new(0.3, -0.2, 0.5);
        let before = c.world_to_camera().transform_point3(world);
        c.dolly(2.0);
        let after = c.world_to_camera().transform_point3(world);
        let d = after - before;
        assert!(
            (d.z + 2.0).abs() < 1e-9 && d.x.abs() < 1e-9 && d.y.abs() < 1e-9,
            "{d}"
        );
        // Steps never pass the pivot.
        c.dolly_steps(100.0);
        assert!(c.world_to_camera().transform_point3(c.pivot()).z > 0.0);
    }

    #[test]
    fn pan_and_fly_move_along_camera_axes() {
        let mut c = CameraController::new(rib_camera(), 9.0, 10.0);
        let world = DVec3::new(1.0, 2.0, 0.0);
        let before = c.world_to_camera().transform_point3(world);
        c.pan(0.5, -0.25);
        let d = c.world_to_camera().transform_point3(world) - before;
        assert!((d - DVec3::new(-0.5, 0.25, 0.0)).length() < 1e-9, "{d}");
        let before = c.world_to_camera().transform_point3(world);
        c.fly(DVec3::new(0.0, 0.0, 1.5));
        let d = c.world_to_camera().transform_point3(world) - before;
        assert!((d - DVec3::new(0.0, 0.0, -1.5)).length() < 1e-9, "{d}");
        // The pivot moved with the camera.
        assert!((c.pivot_distance() - 9.0).abs() < 1e-9);
    }

    #[test]
    fn reset_restores_the_rib_matrix_exactly() {
        let mut c = CameraController::new(rib_camera(), 9.0, 10.0);
        c.orbit(0.7, -0.3);
        c.pan(1.0, 2.0);
        c.dolly(3.0);
        c.fly(DVec3::ONE);
        assert!(!close(c.world_to_camera(), rib_camera(), 1e-3));
        c.reset();
        assert_eq!(c.world_to_camera(), rib_camera());
        assert!(!c.moved());
    }

    #[test]
    fn rebase_keeps_a_moved_camera_and_follows_an_unmoved_one() {
        let other = DMat4::from_translation(DVec3::new(0.0, 0.0, 4.0));
        let mut c = CameraController::new(rib_camera(), 9.0, 10.0);
        c.rebase(other, 4.0, 1.0);
        assert_eq!(c.world_to_camera(), other);
        let mut c = CameraController::new(rib_camera(), 9.0, 10.0);
        c.orbit(0.5, 0.0);
        let view = c.world_to_camera();
        c.rebase(other, 4.0, 1.0);
        assert_eq!(c.world_to_camera(), view);
        c.reset();
        assert_eq!(c.world_to_camera(), other);
    }

    #[test]
    fn pan_scale_matches_the_perspective_frustum() {
        // fov 90: at depth 1 the unit-high window spans 2 units over 100 px.
        let s = pan_scale(
            Projection::Perspective { fov_degrees: 90.0 },
            [-1.0, 1.0, -1.0, 1.0],
            100,
            1.0,
        );
        assert!((s - 0.02).abs() < 1e-12);
    }
}
