//! The RISpec quadrics (Sphere, Cone, Cylinder, Hyperboloid, Paraboloid,
//! Disk, Torus) as the GPU evaluates them: exact surfaces of revolution,
//! parameterised as the RISpec 3.2 (§5.3) gives them, u and v in 0..1 over
//! the partial sweep (u = θ / thetamax around z, v along the profile), so
//! `s`, `t`, `dPdu` and `dPdv` are what RSL shaders expect.
//!
//! Every shape is one profile point (px, py, z)(v) swept around z by
//! θ = u · thetamax; [`Quadric::evaluate`] is the f64 reference of
//! `quadric.wgsl`'s `quadric_object`, from the same [`QuadricShape::gpu`]
//! parameters.

use std::f64::consts::FRAC_PI_2;

/// A quadric's shape with its RIB parameters (angles in degrees).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum QuadricShape {
    Sphere {
        radius: f64,
        zmin: f64,
        zmax: f64,
        thetamax: f64,
    },
    Cone {
        height: f64,
        radius: f64,
        thetamax: f64,
    },
    Cylinder {
        radius: f64,
        zmin: f64,
        zmax: f64,
        thetamax: f64,
    },
    Hyperboloid {
        point1: [f64; 3],
        point2: [f64; 3],
        thetamax: f64,
    },
    Paraboloid {
        rmax: f64,
        zmin: f64,
        zmax: f64,
        thetamax: f64,
    },
    Disk {
        height: f64,
        radius: f64,
        thetamax: f64,
    },
    Torus {
        major_radius: f64,
        minor_radius: f64,
        phimin: f64,
        phimax: f64,
        thetamax: f64,
    },
}

/// `quadric.wgsl`'s `QUADRIC_*` shape ids (the patch record's `config`).
pub const QUADRIC_SPHERE: u32 = 0;
pub const QUADRIC_CONE: u32 = 1;
pub const QUADRIC_CYLINDER: u32 = 2;
pub const QUADRIC_HYPERBOLOID: u32 = 3;
pub const QUADRIC_PARABOLOID: u32 = 4;
pub const QUADRIC_DISK: u32 = 5;
pub const QUADRIC_TORUS: u32 = 6;

/// The parameters the GPU evaluates a shape from: its id, seven shape
/// numbers and thetamax in radians (see `quadric.wgsl`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GpuQuadricParams {
    pub shape: u32,
    pub a: [f64; 7],
    pub thetamax: f64,
}

impl QuadricShape {
    /// The request's name.
    pub fn name(&self) -> &'static str {
        match self {
            QuadricShape::Sphere { .. } => "Sphere",
            QuadricShape::Cone { .. } => "Cone",
            QuadricShape::Cylinder { .. } => "Cylinder",
            QuadricShape::Hyperboloid { .. } => "Hyperboloid",
            QuadricShape::Paraboloid { .. } => "Paraboloid",
            QuadricShape::Disk { .. } => "Disk",
            QuadricShape::Torus { .. } => "Torus",
        }
    }

    /// The sweep angle in degrees.
    pub fn thetamax(&self) -> f64 {
        match *self {
            QuadricShape::Sphere { thetamax, .. }
            | QuadricShape::Cone { thetamax, .. }
            | QuadricShape::Cylinder { thetamax, .. }
            | QuadricShape::Hyperboloid { thetamax, .. }
            | QuadricShape::Paraboloid { thetamax, .. }
            | QuadricShape::Disk { thetamax, .. }
            | QuadricShape::Torus { thetamax, .. } => thetamax,
        }
    }

    /// The GPU parameters. Angles become radians; a sphere's zmin and zmax
    /// become its latitudes (RISpec: φmin = asin(zmin / r), or -90° where
    /// zmin ≤ -r; φmax likewise, clamped to ±90°).
    pub fn gpu(&self) -> GpuQuadricParams {
        let rad = f64::to_radians;
        let (shape, a) = match *self {
            QuadricShape::Sphere {
                radius, zmin, zmax, ..
            } => {
                let lat = |z: f64| {
                    if radius == 0.0 {
                        0.0
                    } else {
                        (z / radius).clamp(-1.0, 1.0).asin()
                    }
                };
                let (lo, hi) = (lat(zmin), lat(zmax));
                let lo = if zmin <= -radius.abs() {
                    -FRAC_PI_2
                } else {
                    lo
                };
                let hi = if zmax >= radius.abs() { FRAC_PI_2 } else { hi };
                (QUADRIC_SPHERE, [radius, lo, hi, 0.0, 0.0, 0.0, 0.0])
            }
            QuadricShape::Cone { height, radius, .. } => {
                (QUADRIC_CONE, [height, radius, 0.0, 0.0, 0.0, 0.0, 0.0])
            }
            QuadricShape::Cylinder {
                radius, zmin, zmax, ..
            } => (QUADRIC_CYLINDER, [radius, zmin, zmax, 0.0, 0.0, 0.0, 0.0]),
            QuadricShape::Hyperboloid { point1, point2, .. } => (
                QUADRIC_HYPERBOLOID,
                [
                    point1[0], point1[1], point1[2], point2[0], point2[1], point2[2], 0.0,
                ],
            ),
            QuadricShape::Paraboloid {
                rmax, zmin, zmax, ..
            } => (QUADRIC_PARABOLOID, [rmax, zmin, zmax, 0.0, 0.0, 0.0, 0.0]),
            QuadricShape::Disk { height, radius, .. } => {
                (QUADRIC_DISK, [height, radius, 0.0, 0.0, 0.0, 0.0, 0.0])
            }
            QuadricShape::Torus {
                major_radius,
                minor_radius,
                phimin,
                phimax,
                ..
            } => (
                QUADRIC_TORUS,
                [
                    major_radius,
                    minor_radius,
                    rad(phimin),
                    rad(phimax),
                    0.0,
                    0.0,
                    0.0,
                ],
            ),
        };
        GpuQuadricParams {
            shape,
            a,
            thetamax: rad(self.thetamax()),
        }
    }

    /// The profile point (px, py, z) at v and its derivative in v, from the
    /// GPU parameters (as `quadric.wgsl`'s `quadric_profile`).
    fn profile(g: &GpuQuadricParams, v: f64) -> ([f64; 3], [f64; 3]) {
        let a = g.a;
        let mix = |x: f64, y: f64| x + v * (y - x);
        match g.shape {
            QUADRIC_SPHERE => {
                let (phi, d) = (mix(a[1], a[2]), a[2] - a[1]);
                (
                    [a[0] * phi.cos(), 0.0, a[0] * phi.sin()],
                    [-a[0] * phi.sin() * d, 0.0, a[0] * phi.cos() * d],
                )
            }
            QUADRIC_CONE => ([a[1] * (1.0 - v), 0.0, v * a[0]], [-a[1], 0.0, a[0]]),
            QUADRIC_CYLINDER => ([a[0], 0.0, mix(a[1], a[2])], [0.0, 0.0, a[2] - a[1]]),
            QUADRIC_HYPERBOLOID => {
                let p = [mix(a[0], a[3]), mix(a[1], a[4]), mix(a[2], a[5])];
                (p, [a[3] - a[0], a[4] - a[1], a[5] - a[2]])
            }
            QUADRIC_PARABOLOID => {
                let (z, dz) = (mix(a[1], a[2]), a[2] - a[1]);
                let q = if a[2] != 0.0 {
                    (z / a[2]).max(0.0)
                } else {
                    0.0
                };
                let r = a[0] * q.sqrt();
                // dr/dv = r dz / (2 z); the apex (z = 0) has none
                let dr = if z > 0.0 { 0.5 * r * dz / z } else { 0.0 };
                ([r, 0.0, z], [dr, 0.0, dz])
            }
            QUADRIC_DISK => ([a[1] * (1.0 - v), 0.0, a[0]], [-a[1], 0.0, 0.0]),
            _ => {
                let (phi, d) = (mix(a[2], a[3]), a[3] - a[2]);
                (
                    [a[0] + a[1] * phi.cos(), 0.0, a[1] * phi.sin()],
                    [-a[1] * phi.sin() * d, 0.0, a[1] * phi.cos() * d],
                )
            }
        }
    }
}

/// A quadric placed in the scene (camera space by its matrix).
#[derive(Clone, Debug, PartialEq)]
pub struct Quadric {
    pub shape: QuadricShape,
    /// Object space to camera space (column-vector convention, as
    /// [`crate::Attributes::object_to_camera`]); affine.
    pub object_to_camera: [[f32; 4]; 4],
    /// Index into [`crate::Scene::attributes`].
    pub attributes: u32,
    /// (s, t) at the (u, v) corners 00, 10, 01, 11; `None`: s = u, t = v.
    pub st: Option<[[f32; 2]; 4]>,
    /// Colour (Cs) at the same corners; `None`: the attributes' `Color`.
    pub cs: Option<[[f32; 3]; 4]>,
}

/// A point of a surface with its partial derivatives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfacePoint {
    pub p: [f64; 3],
    pub dpdu: [f64; 3],
    pub dpdv: [f64; 3],
}

impl QuadricShape {
    /// The surface at (u, v) in object space, in f64.
    pub fn evaluate(&self, u: f64, v: f64) -> SurfacePoint {
        let g = self.gpu();
        let (p, d) = Self::profile(&g, v);
        let (c, s) = ((u * g.thetamax).cos(), (u * g.thetamax).sin());
        let rot = |q: [f64; 3]| [q[0] * c - q[1] * s, q[0] * s + q[1] * c, q[2]];
        SurfacePoint {
            p: rot(p),
            dpdu: [
                g.thetamax * (-p[0] * s - p[1] * c),
                g.thetamax * (p[0] * c - p[1] * s),
                0.0,
            ],
            dpdv: rot(d),
        }
    }

    /// An object-space box containing the whole surface (min, max).
    pub fn object_bound(&self) -> [[f64; 3]; 2] {
        let g = self.gpu();
        // the profile's radius and height over v (dense enough for the
        // sphere's and torus's arcs: the box is widened by their sag)
        let (mut rmax, mut zlo, mut zhi) = (0.0f64, f64::MAX, f64::MIN);
        const N: usize = 64;
        for k in 0..=N {
            let (p, _) = Self::profile(&g, k as f64 / N as f64);
            rmax = rmax.max(p[0].hypot(p[1]));
            zlo = zlo.min(p[2]);
            zhi = zhi.max(p[2]);
        }
        let sag = match g.shape {
            QUADRIC_SPHERE => g.a[0].abs() * (1.0 - (std::f64::consts::PI / N as f64).cos()),
            QUADRIC_TORUS => g.a[1].abs() * (1.0 - (std::f64::consts::TAU / N as f64).cos()),
            _ => 0.0,
        };
        let (r, zlo, zhi) = (rmax + sag, zlo - sag, zhi + sag);
        [[-r, -r, zlo], [r, r, zhi]]
    }
}

impl Quadric {
    /// The surface at (u, v) in camera space, in f64.
    pub fn evaluate(&self, u: f64, v: f64) -> SurfacePoint {
        let m = glam::DMat4::from_cols_array_2d(&self.object_to_camera.map(|c| c.map(f64::from)));
        let o = self.shape.evaluate(u, v);
        let point = |p: [f64; 3]| m.transform_point3(glam::DVec3::from(p)).to_array();
        let vector = |p: [f64; 3]| m.transform_vector3(glam::DVec3::from(p)).to_array();
        SurfacePoint {
            p: point(o.p),
            dpdu: vector(o.dpdu),
            dpdv: vector(o.dpdv),
        }
    }

    /// The corners of a camera-space box containing the surface.
    pub fn camera_corners(&self) -> [[f64; 3]; 8] {
        let m = glam::DMat4::from_cols_array_2d(&self.object_to_camera.map(|c| c.map(f64::from)));
        let [lo, hi] = self.shape.object_bound();
        std::array::from_fn(|k| {
            let p = [
                if k & 1 == 0 { lo[0] } else { hi[0] },
                if k & 2 == 0 { lo[1] } else { hi[1] },
                if k & 4 == 0 { lo[2] } else { hi[2] },
            ];
            m.transform_point3(glam::DVec3::from(p)).to_array()
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn len(v: [f64; 3]) -> f64 {
        (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
    }

    /// dPdu and dPdv against central differences of P, for every shape.
    #[test]
    fn derivatives_are_those_of_the_surface() {
        let shapes = [
            QuadricShape::Sphere {
                radius: 1.5,
                zmin: -1.0,
                zmax: 1.2,
                thetamax: 300.0,
            },
            QuadricShape::Cone {
                height: 2.0,
                radius: 0.7,
                thetamax: 360.0,
            },
            QuadricShape::Cylinder {
                radius: 0.8,
                zmin: -0.5,
                zmax: 1.0,
                thetamax: -200.0,
            },
            QuadricShape::Hyperboloid {
                point1: [0.4, -0.6, 0.0],
                point2: [0.9, 0.6, 1.4],
                thetamax: 310.0,
            },
            QuadricShape::Paraboloid {
                rmax: 1.0,
                zmin: 0.2,
                zmax: 1.4,
                thetamax: 300.0,
            },
            QuadricShape::Disk {
                height: 0.2,
                radius: 1.0,
                thetamax: 290.0,
            },
            QuadricShape::Torus {
                major_radius: 0.8,
                minor_radius: 0.3,
                phimin: 0.0,
                phimax: 270.0,
                thetamax: 300.0,
            },
        ];
        let h = 1e-6;
        for shape in shapes {
            for &(u, v) in &[(0.3, 0.4), (0.9, 0.1), (0.05, 0.8)] {
                let sp = shape.evaluate(u, v);
                let d = |a: SurfacePoint, b: SurfacePoint| {
                    std::array::from_fn::<f64, 3, _>(|k| (a.p[k] - b.p[k]) / (2.0 * h))
                };
                let du = d(shape.evaluate(u + h, v), shape.evaluate(u - h, v));
                let dv = d(shape.evaluate(u, v + h), shape.evaluate(u, v - h));
                for k in 0..3 {
                    assert!(
                        (du[k] - sp.dpdu[k]).abs() < 1e-5,
                        "{shape:?} dPdu {du:?} {:?}",
                        sp.dpdu
                    );
                    assert!(
                        (dv[k] - sp.dpdv[k]).abs() < 1e-5,
                        "{shape:?} dPdv {dv:?} {:?}",
                        sp.dpdv
                    );
                }
                let [lo, hi] = shape.object_bound();
                assert!((0..3).all(|k| lo[k] - 1e-12 <= sp.p[k] && sp.p[k] <= hi[k] + 1e-12));
            }
        }
    }

    /// The RISpec's parameterisation pinned at known points: a sphere's
    /// u runs from +x towards +y, v from zmin to zmax; a torus's v from
    /// phimin on the outer equator; a cone's apex at v = 1.
    #[test]
    fn parameterisation_follows_the_rispec() {
        let sphere = QuadricShape::Sphere {
            radius: 2.0,
            zmin: -2.0,
            zmax: 2.0,
            thetamax: 360.0,
        };
        let close = |a: [f64; 3], b: [f64; 3]| (0..3).all(|k| (a[k] - b[k]).abs() < 1e-12);
        assert!(close(sphere.evaluate(0.0, 0.5).p, [2.0, 0.0, 0.0]));
        assert!(close(sphere.evaluate(0.25, 0.5).p, [0.0, 2.0, 0.0]));
        assert!(close(sphere.evaluate(0.3, 0.0).p, [0.0, 0.0, -2.0]));
        assert!(close(sphere.evaluate(0.3, 1.0).p, [0.0, 0.0, 2.0]));
        let half = QuadricShape::Sphere {
            radius: 2.0,
            zmin: 0.0,
            zmax: 1.0,
            thetamax: 90.0,
        };
        assert!(close(half.evaluate(1.0, 1.0).p, [0.0, 3f64.sqrt(), 1.0]));
        let cone = QuadricShape::Cone {
            height: 3.0,
            radius: 1.0,
            thetamax: 360.0,
        };
        assert!(close(cone.evaluate(0.7, 1.0).p, [0.0, 0.0, 3.0]));
        assert!(close(cone.evaluate(0.0, 0.0).p, [1.0, 0.0, 0.0]));
        let torus = QuadricShape::Torus {
            major_radius: 3.0,
            minor_radius: 1.0,
            phimin: 90.0,
            phimax: 360.0,
            thetamax: 360.0,
        };
        assert!(close(torus.evaluate(0.0, 0.0).p, [3.0, 0.0, 1.0]));
        let disk = QuadricShape::Disk {
            height: 0.5,
            radius: 1.0,
            thetamax: 360.0,
        };
        assert!(close(disk.evaluate(0.5, 1.0).p, [0.0, 0.0, 0.5]));
        // the outward normal dPdu x dPdv on the sphere
        let sp = sphere.evaluate(0.1, 0.5);
        let n = [
            sp.dpdu[1] * sp.dpdv[2] - sp.dpdu[2] * sp.dpdv[1],
            sp.dpdu[2] * sp.dpdv[0] - sp.dpdu[0] * sp.dpdv[2],
            sp.dpdu[0] * sp.dpdv[1] - sp.dpdu[1] * sp.dpdv[0],
        ];
        let dot: f64 = (0..3).map(|k| n[k] * sp.p[k]).sum();
        assert!(dot > 0.99 * len(n) * len(sp.p));
    }
}
