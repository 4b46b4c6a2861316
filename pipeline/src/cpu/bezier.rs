//! Bicubic Bezier patches in f64: evaluation, partial derivatives, normals,
//! De Casteljau splitting and sub-patch extraction.
//!
//! Control points are stored like [`crate::BezierPatch`]'s, u varying
//! fastest (`points[v * 4 + u]`), so a patch converts without reordering.
//! These are the reference for the GPU split and dice stages: a split there
//! must produce the same halves as [`Patch::split_u`] / [`Patch::split_v`]
//! to f32 precision.

use glam::DVec3;

/// A bicubic Bezier patch with f64 control points, `points[v * 4 + u]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Patch {
    pub points: [[f64; 3]; 16],
}

/// The four cubic Bernstein polynomials at `t`.
pub fn bernstein(t: f64) -> [f64; 4] {
    let s = 1.0 - t;
    [s * s * s, 3.0 * s * s * t, 3.0 * s * t * t, t * t * t]
}

/// The derivatives d/dt of the four cubic Bernstein polynomials at `t`.
pub fn bernstein_derivative(t: f64) -> [f64; 4] {
    let s = 1.0 - t;
    [
        -3.0 * s * s,
        3.0 * s * (s - 2.0 * t),
        3.0 * t * (2.0 * s - t),
        3.0 * t * t,
    ]
}

/// The cubic's blossom at `(t1, t2, t3)`: De Casteljau with a different
/// parameter at each level. `blossom(p, a, a, b)` etc. give the control
/// points of the curve restricted to `[a, b]`, for any `a` and `b` (even
/// `a > b`, which reverses it), without the division that repeated splits
/// need.
fn blossom(p: [DVec3; 4], t1: f64, t2: f64, t3: f64) -> DVec3 {
    let a = [
        p[0].lerp(p[1], t1),
        p[1].lerp(p[2], t1),
        p[2].lerp(p[3], t1),
    ];
    let b = [a[0].lerp(a[1], t2), a[1].lerp(a[2], t2)];
    b[0].lerp(b[1], t3)
}

/// The control points of the cubic `p` restricted to `[a, b]`.
fn sub_curve(p: [DVec3; 4], a: f64, b: f64) -> [DVec3; 4] {
    [
        blossom(p, a, a, a),
        blossom(p, a, a, b),
        blossom(p, a, b, b),
        blossom(p, b, b, b),
    ]
}

/// De Casteljau split of the cubic `p` at `t` into `[0, t]` and `[t, 1]`.
fn split_curve(p: [DVec3; 4], t: f64) -> ([DVec3; 4], [DVec3; 4]) {
    let a = [p[0].lerp(p[1], t), p[1].lerp(p[2], t), p[2].lerp(p[3], t)];
    let b = [a[0].lerp(a[1], t), a[1].lerp(a[2], t)];
    let c = b[0].lerp(b[1], t);
    ([p[0], a[0], b[0], c], [c, b[1], a[2], p[3]])
}

impl Patch {
    pub fn new(points: [[f64; 3]; 16]) -> Self {
        Patch { points }
    }

    /// Widens a scene patch's f32 control points.
    pub fn from_f32(points: &[[f32; 3]; 16]) -> Self {
        Patch {
            points: points.map(|p| p.map(f64::from)),
        }
    }

    /// Narrows to f32, for handing a reference patch to the GPU code.
    pub fn to_f32(&self) -> [[f32; 3]; 16] {
        self.points.map(|p| p.map(|c| c as f32))
    }

    /// Control point `(i, j)`: `i` along u, `j` along v.
    pub fn control(&self, i: usize, j: usize) -> DVec3 {
        DVec3::from_array(self.points[j * 4 + i])
    }

    /// Row `j` of the control net: the u curve at the `j`th v control point.
    fn row(&self, j: usize) -> [DVec3; 4] {
        std::array::from_fn(|i| self.control(i, j))
    }

    /// Column `i` of the control net: the v curve at the `i`th u control point.
    fn column(&self, i: usize) -> [DVec3; 4] {
        std::array::from_fn(|j| self.control(i, j))
    }

    fn from_rows(rows: [[DVec3; 4]; 4]) -> Self {
        Patch {
            points: std::array::from_fn(|k| rows[k / 4][k % 4].to_array()),
        }
    }

    fn from_columns(columns: [[DVec3; 4]; 4]) -> Self {
        Patch {
            points: std::array::from_fn(|k| columns[k % 4][k / 4].to_array()),
        }
    }

    /// The tensor-product sum of the control points with the basis weights
    /// `wu` (along u) and `wv` (along v). With Bernstein weights this is the
    /// surface point; with derivative weights in one direction, the partial.
    pub fn eval_weights(&self, wu: &[f64; 4], wv: &[f64; 4]) -> DVec3 {
        let mut sum = DVec3::ZERO;
        for (j, &bv) in wv.iter().enumerate() {
            let mut row = DVec3::ZERO;
            for (i, &bu) in wu.iter().enumerate() {
                row += bu * self.control(i, j);
            }
            sum += bv * row;
        }
        sum
    }

    /// The surface point P(u, v).
    pub fn eval(&self, u: f64, v: f64) -> DVec3 {
        self.eval_weights(&bernstein(u), &bernstein(v))
    }

    /// dP/du at (u, v).
    pub fn dpdu(&self, u: f64, v: f64) -> DVec3 {
        self.eval_weights(&bernstein_derivative(u), &bernstein(v))
    }

    /// dP/dv at (u, v).
    pub fn dpdv(&self, u: f64, v: f64) -> DVec3 {
        self.eval_weights(&bernstein(u), &bernstein_derivative(v))
    }

    /// The geometric normal dP/du × dP/dv, unnormalized (RenderMan's Ng).
    /// It is zero where the patch is degenerate (a collapsed edge, as at the
    /// teapot lid's pole); callers that need a direction there must look
    /// nearby.
    pub fn normal(&self, u: f64, v: f64) -> DVec3 {
        self.dpdu(u, v).cross(self.dpdv(u, v))
    }

    /// Splits at `u = t` into the patches covering `[0, t]` and `[t, 1]` in u
    /// (each reparameterized to 0..1).
    pub fn split_u(&self, t: f64) -> (Patch, Patch) {
        let halves: [([DVec3; 4], [DVec3; 4]); 4] =
            std::array::from_fn(|j| split_curve(self.row(j), t));
        (
            Patch::from_rows(halves.map(|h| h.0)),
            Patch::from_rows(halves.map(|h| h.1)),
        )
    }

    /// Splits at `v = t` into the patches covering `[0, t]` and `[t, 1]` in v.
    pub fn split_v(&self, t: f64) -> (Patch, Patch) {
        let halves: [([DVec3; 4], [DVec3; 4]); 4] =
            std::array::from_fn(|i| split_curve(self.column(i), t));
        (
            Patch::from_columns(halves.map(|h| h.0)),
            Patch::from_columns(halves.map(|h| h.1)),
        )
    }

    /// The patch covering `u0..u1` × `v0..v1` of this one, reparameterized
    /// to 0..1 (a reversed range gives a reversed patch).
    pub fn sub_patch(&self, u0: f64, u1: f64, v0: f64, v1: f64) -> Patch {
        let rows: [[DVec3; 4]; 4] = std::array::from_fn(|j| sub_curve(self.row(j), u0, u1));
        let in_u = Patch::from_rows(rows);
        let columns: [[DVec3; 4]; 4] = std::array::from_fn(|i| sub_curve(in_u.column(i), v0, v1));
        Patch::from_columns(columns)
    }

    /// Axis-aligned bounds of the control points, which by the convex hull
    /// property contain the surface.
    pub fn bounds(&self) -> (DVec3, DVec3) {
        let mut lo = DVec3::splat(f64::INFINITY);
        let mut hi = DVec3::splat(f64::NEG_INFINITY);
        for p in &self.points {
            let p = DVec3::from_array(*p);
            lo = lo.min(p);
            hi = hi.max(p);
        }
        (lo, hi)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A non-planar, non-symmetric patch, so that a swapped u/v or a
    /// mis-indexed control point shows.
    fn wavy() -> Patch {
        Patch::new(std::array::from_fn(|k| {
            let (i, j) = ((k % 4) as f64, (k / 4) as f64);
            [
                i + 0.3 * j * j,
                j - 0.2 * i + 0.1 * i * j,
                (i * 1.7).sin() * (j * 0.9 + 0.4).cos() + 0.05 * k as f64,
            ]
        }))
    }

    const PARAMS: [f64; 6] = [0.0, 0.1, 0.37, 0.5, 0.81, 1.0];

    fn close(a: DVec3, b: DVec3, tol: f64) -> bool {
        (a - b).abs().max_element() <= tol
    }

    #[test]
    fn corners_interpolate_control_points() {
        let p = wavy();
        assert_eq!(p.eval(0.0, 0.0), p.control(0, 0));
        assert_eq!(p.eval(1.0, 0.0), p.control(3, 0));
        assert_eq!(p.eval(0.0, 1.0), p.control(0, 3));
        assert_eq!(p.eval(1.0, 1.0), p.control(3, 3));
    }

    #[test]
    fn bernstein_is_a_partition_of_unity() {
        for t in PARAMS {
            assert!((bernstein(t).iter().sum::<f64>() - 1.0).abs() < 1e-15);
            assert!(bernstein_derivative(t).iter().sum::<f64>().abs() < 1e-14);
        }
    }

    #[test]
    fn split_halves_reproduce_the_patch() {
        let p = wavy();
        for t in [0.5, 0.3, 0.77] {
            let (a, b) = p.split_u(t);
            let (c, d) = p.split_v(t);
            for s in PARAMS {
                for r in PARAMS {
                    // Half a covers u in [0, t]; half b covers [t, 1].
                    assert!(close(a.eval(s, r), p.eval(s * t, r), 1e-12));
                    assert!(close(b.eval(s, r), p.eval(t + s * (1.0 - t), r), 1e-12));
                    assert!(close(c.eval(s, r), p.eval(s, r * t), 1e-12));
                    assert!(close(d.eval(s, r), p.eval(s, t + r * (1.0 - t)), 1e-12));
                }
            }
        }
    }

    #[test]
    fn sub_patch_equals_repeated_splits() {
        let p = wavy();
        let (u0, u1, v0, v1) = (0.25, 0.75, 0.125, 0.625);
        // [u0, u1] = right part of the left part: split at u1, then split
        // the left piece at u0 / u1 (its own parameter).
        let (left, _) = p.split_u(u1);
        let (_, in_u) = left.split_u(u0 / u1);
        let (low, _) = in_u.split_v(v1);
        let (_, expected) = low.split_v(v0 / v1);
        let got = p.sub_patch(u0, u1, v0, v1);
        for k in 0..16 {
            let (g, e) = (DVec3::from(got.points[k]), DVec3::from(expected.points[k]));
            assert!(close(g, e, 1e-12), "control point {k}: {g} vs {e}");
        }
        // The whole range is the identity; a reversed range flips.
        let whole = p.sub_patch(0.0, 1.0, 0.0, 1.0);
        let reversed = p.sub_patch(1.0, 0.0, 0.0, 1.0);
        for s in PARAMS {
            for r in PARAMS {
                assert!(close(whole.eval(s, r), p.eval(s, r), 1e-12));
                assert!(close(reversed.eval(s, r), p.eval(1.0 - s, r), 1e-12));
                let q = got.eval(s, r);
                assert!(close(
                    q,
                    p.eval(u0 + s * (u1 - u0), v0 + r * (v1 - v0)),
                    1e-12
                ));
            }
        }
    }

    #[test]
    fn split_matches_sub_patch() {
        let p = wavy();
        let (a, b) = p.split_v(0.4);
        let (ea, eb) = (
            p.sub_patch(0.0, 1.0, 0.0, 0.4),
            p.sub_patch(0.0, 1.0, 0.4, 1.0),
        );
        for k in 0..16 {
            assert!(close(a.points[k].into(), ea.points[k].into(), 1e-12));
            assert!(close(b.points[k].into(), eb.points[k].into(), 1e-12));
        }
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let p = wavy();
        let h = 1e-6;
        for u in [0.1, 0.37, 0.5, 0.81] {
            for v in [0.1, 0.37, 0.5, 0.81] {
                let fu = (p.eval(u + h, v) - p.eval(u - h, v)) / (2.0 * h);
                let fv = (p.eval(u, v + h) - p.eval(u, v - h)) / (2.0 * h);
                // Central differences are O(h^2) ≈ 1e-12 plus rounding
                // ≈ 1e-16 / h = 1e-10.
                assert!(close(p.dpdu(u, v), fu, 1e-8), "dPdu at {u},{v}");
                assert!(close(p.dpdv(u, v), fv, 1e-8), "dPdv at {u},{v}");
            }
        }
    }

    #[test]
    fn normal_of_a_plane() {
        // The bilinear-as-bicubic unit square in the z = 2 plane, x along u
        // and y along v: dPdu × dPdv = +z everywhere, of length 1.
        let p = Patch::new(std::array::from_fn(|k| {
            [(k % 4) as f64 / 3.0, (k / 4) as f64 / 3.0, 2.0]
        }));
        for u in PARAMS {
            for v in PARAMS {
                assert!(close(p.normal(u, v), DVec3::Z, 1e-14));
            }
        }
        let (lo, hi) = p.bounds();
        assert_eq!(
            (lo, hi),
            (DVec3::new(0.0, 0.0, 2.0), DVec3::new(1.0, 1.0, 2.0))
        );
    }

    #[test]
    fn f32_round_trip() {
        let p = Patch::from_f32(&wavy().to_f32());
        assert_eq!(Patch::from_f32(&p.to_f32()), p);
    }
}
