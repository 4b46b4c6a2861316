//! `Geometry`: the renderers' built-in geometry. `"teapot"` is the Newell
//! teapot as PRMan and Aqsis give it (z up, its foot on z = 0, the spout
//! along +x, about 6.5 long and 3.15 high): its 32 bicubic Bezier patches
//! (`teapot_data.rs`) in the current object space, with the current
//! attributes, through the Bezier path as any `Patch "bicubic"`. Other
//! names are warned about and skipped.

use super::patches::to_camera;
use super::teapot_data::{PATCHES, VERTICES};
use super::Primitive;
use crate::diag::{Location, RiResult};
use crate::rib::ParamList;
use reyes_pipeline::BezierPatch;

/// The teapot's patches in object space, 16 control points each (u
/// fastest).
pub fn teapot_patches() -> impl Iterator<Item = [[f64; 3]; 16]> {
    PATCHES
        .iter()
        .map(|patch| patch.map(|i| VERTICES[usize::from(i)]))
}

impl Primitive<'_> {
    /// `Geometry name`.
    pub fn geometry(&mut self, name: &str, name_at: &Location, params: &ParamList) -> RiResult {
        self.require_world("`Geometry`")?;
        if name != "teapot" {
            self.out.warn_once(
                format!("geometry {name}"),
                name_at,
                format!(
                    "`Geometry {name:?}` is not built in here (\"teapot\" is); skipped (reported once)"
                ),
            );
            return Ok(());
        }
        for p in &params.params {
            self.out.warn_once(
                format!("teapot {}", p.name),
                &p.loc,
                format!(
                    "`Geometry \"teapot\"` takes no primitive variables; {:?} ignored (reported once)",
                    p.name
                ),
            );
        }
        let m = self.object_to_camera("the teapot")?;
        let attributes = self.attributes(self.state.color, self.state.opacity, &m)?;
        for control in teapot_patches() {
            let points = to_camera(self.at, &m, &control)?;
            if let Some(world) = &mut self.out.world {
                world.push_patch(&self.state.ctm, &control);
            }
            self.out.scene.patches.push(BezierPatch {
                points,
                attributes,
                uv: [0.0, 1.0, 0.0, 1.0],
                st: None,
                cs: None,
                n: None,
                weights: None,
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::teapot_patches;
    use glam::DVec3;
    use reyes_pipeline::cpu::bezier::Patch;

    /// The patch's point and partial derivatives at (u, v).
    fn bezier(p: &[[f64; 3]; 16], u: f64, v: f64) -> (DVec3, DVec3, DVec3) {
        let patch = Patch::new(*p);
        (patch.eval(u, v), patch.dpdu(u, v), patch.dpdv(u, v))
    }

    #[test]
    fn the_teapot_has_its_published_extent() {
        // the control hull's box (Aqsis bounds its teapot by the same)
        let (mut lo, mut hi) = (DVec3::splat(f64::MAX), DVec3::splat(f64::MIN));
        for p in teapot_patches() {
            for c in p {
                lo = lo.min(DVec3::from(c));
                hi = hi.max(DVec3::from(c));
            }
        }
        assert_eq!(lo, DVec3::new(-3.0, -2.0, 0.0));
        assert_eq!(hi, DVec3::new(3.525, 2.0, 3.15));
    }

    #[test]
    fn patches_meet_their_neighbours_edge_to_edge() {
        // every patch edge that is not collapsed to a point (the lid's top,
        // the bottom's centre) nor an open end (the handle's and spout's,
        // which meet the body), is another patch's edge: no crack
        let patches: Vec<_> = teapot_patches().collect();
        let edges = |p: &[[f64; 3]; 16]| -> [[[f64; 3]; 4]; 4] {
            [
                [p[0], p[1], p[2], p[3]],
                [p[12], p[13], p[14], p[15]],
                [p[0], p[4], p[8], p[12]],
                [p[3], p[7], p[11], p[15]],
            ]
        };
        let same = |a: &[[f64; 3]; 4], b: &[[f64; 3]; 4]| {
            let mut r = *b;
            r.reverse();
            *a == *b || *a == r
        };
        let mut shared = 0;
        for (i, p) in patches.iter().enumerate() {
            for e in edges(p) {
                let collapsed = e.iter().all(|c| *c == e[0]);
                let matched = patches
                    .iter()
                    .enumerate()
                    .any(|(j, q)| j != i && edges(q).iter().any(|f| same(&e, f)));
                if matched {
                    shared += 1;
                } else {
                    // open ends: the handle's and spout's (x beyond the
                    // body's r = 2 or at its wall), or the lid's and rim's
                    // loose rings
                    assert!(
                        collapsed || (12..20).contains(&i) || (20..28).contains(&i) || i < 4,
                        "patch {i} edge {e:?} is loose"
                    );
                }
            }
        }
        assert!(shared >= 100, "{shared} shared edges");
    }

    #[test]
    fn normals_point_out_as_renderman_orients_them() {
        // dPdu x dPdv points out of the body of revolution (as a Sphere's
        // does), so `Sides 1` shows the outside; and the signed volume of
        // the whole is positive
        let patches: Vec<_> = teapot_patches().collect();
        let mut volume = 0.0;
        let n = 24;
        for (i, p) in patches.iter().enumerate() {
            let mut outward = 0.0;
            for a in 0..n {
                for b in 0..n {
                    let (u, v) = ((a as f64 + 0.5) / n as f64, (b as f64 + 0.5) / n as f64);
                    let (pt, pu, pv) = bezier(p, u, v);
                    let normal = pu.cross(pv);
                    volume += pt.dot(normal) / 3.0 / (n * n) as f64;
                    let out = match i {
                        // the rim's top faces up, the lid's up and out
                        0..4 => DVec3::Z,
                        28..32 => -DVec3::Z,
                        12..20 => continue,
                        _ => DVec3::new(pt.x, pt.y, 0.0),
                    };
                    outward += normal.dot(out).signum();
                }
            }
            if !(12..20).contains(&i) {
                assert!(outward > 0.0, "patch {i} faces in ({outward})");
            }
        }
        assert!(volume > 10.0, "signed volume {volume}");
    }
}
