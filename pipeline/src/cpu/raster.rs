//! A reference coverage and depth renderer: every patch of a [`Scene`]
//! tessellated densely in f64 and its triangles point-sampled at pixel
//! centres on the CPU. Polynomial Bezier patches only: rational patches,
//! quadrics and subdivision meshes are held against their own references
//! (exact surfaces and silhouettes in their tests; [`render_triangles`]).
//!
//! This is what the GPU silhouette is held against, so it trades speed for
//! being plainly right:
//! - Patches are split (De Casteljau, [`Patch::split_u`]/[`Patch::split_v`])
//!   until their raster size allows a grid of at most
//!   [`RasterOptions::max_grid`] segments a side whose edges are all shorter
//!   than [`RasterOptions::max_edge`] pixels; sub-patches wholly off screen,
//!   behind the near plane or beyond the far plane are dropped on the way
//!   (the convex hull property makes that exact).
//! - Grid vertices are evaluated on the exact surface and projected exactly;
//!   only the flat triangles between them approximate it, by far less than a
//!   pixel.
//! - A sample is the pixel centre `(x + 0.5, y + 0.5)`. Both sides of a
//!   surface count (scenes carry no `Sides`). A triangle with any vertex at
//!   `z <= near` is dropped whole rather than clipped (counted in
//!   [`Coverage::near_clipped`]), which moves the clipped boundary by less
//!   than one small triangle; samples beyond the far plane are rejected.
//! - Within a grid, shared edges cannot lose a pixel centre (see
//!   `triangle`). Adjacent patches are tessellated independently, so where
//!   their grids differ their common boundary is two polylines a chord
//!   error apart (around 1e-3 pixel); only a centre inside that sliver, with
//!   nothing behind it, could be missed.

mod triangle;

use super::bezier::{bernstein, Patch};
use super::camera::Projector;
use crate::scene::{Camera, Scene};
use glam::{DVec2, DVec3};
use triangle::{Buffers, Vertex};

/// How finely [`render_coverage`] tessellates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RasterOptions {
    /// Longest allowed raster-space grid edge, in pixels. The bound used is
    /// conservative (3 × the longest control-polygon edge, the Bezier speed
    /// bound), so real edges are shorter still.
    pub max_edge: f64,
    /// Most grid segments along one side of a patch; bigger patches are
    /// split first. Keeps grids small and lets off-screen parts be culled.
    pub max_grid: u32,
    /// How often a patch crossing the near plane is split before its
    /// remaining near-plane-crossing pieces are tessellated as they are
    /// (their triangles at or in front of the plane then being skipped).
    pub max_eye_splits: u32,
    /// Also produce the depth buffer ([`Coverage::depth`]).
    pub depth: bool,
}

impl Default for RasterOptions {
    fn default() -> Self {
        RasterOptions {
            max_edge: 0.25,
            max_grid: 64,
            max_eye_splits: 12,
            depth: false,
        }
    }
}

/// The result of [`render_coverage`].
#[derive(Clone, Debug, PartialEq)]
pub struct Coverage {
    pub width: u32,
    pub height: u32,
    /// `width * height`, rows top to bottom: whether any surface covers the
    /// pixel centre.
    pub mask: Vec<bool>,
    /// With [`RasterOptions::depth`]: the camera-space z of the nearest
    /// surface at each pixel centre, `f64::INFINITY` where none.
    pub depth: Option<Vec<f64>>,
    /// Triangles rasterized.
    pub triangles: u64,
    /// Triangles skipped for having a vertex at `z <= near`.
    pub near_clipped: u64,
}

impl Coverage {
    pub fn covered(&self, x: u32, y: u32) -> bool {
        self.mask[y as usize * self.width as usize + x as usize]
    }

    /// How many pixels are covered.
    pub fn count(&self) -> usize {
        self.mask.iter().filter(|&&m| m).count()
    }
}

/// Renders the coverage (and optionally depth) of every patch in `scene`.
pub fn render_coverage(scene: &Scene, options: &RasterOptions) -> Coverage {
    let [width, height] = scene.camera.resolution;
    let pixels = width as usize * height as usize;
    let projector = Projector::new(&scene.camera);
    let near = if projector.is_perspective() {
        projector.near().max(0.0)
    } else {
        projector.near()
    };
    let mut target = Target {
        projector,
        near,
        buffers: Buffers {
            width,
            height,
            mask: vec![false; pixels],
            depth: options.depth.then(|| vec![f64::INFINITY; pixels]),
            perspective: projector.is_perspective(),
            far: projector.far(),
        },
        triangles: 0,
        near_clipped: 0,
        grid: Vec::new(),
    };
    for patch in &scene.patches {
        target.patch(Patch::from_f32(&patch.points), options);
    }
    Coverage {
        width,
        height,
        mask: target.buffers.mask,
        depth: target.buffers.depth,
        triangles: target.triangles,
        near_clipped: target.near_clipped,
    }
}

/// Renders the coverage (and optionally depth) of camera-space triangles
/// (e.g. a [`super::subdiv::Tessellation`]) with the same sampling rules as
/// [`render_coverage`]: pixel centres, both sides, triangles with a vertex
/// at or in front of the near plane dropped whole.
pub fn render_triangles(
    camera: &Camera,
    points: &[DVec3],
    triangles: &[[u32; 3]],
    depth: bool,
) -> Coverage {
    let [width, height] = camera.resolution;
    let pixels = width as usize * height as usize;
    let projector = Projector::new(camera);
    let near = if projector.is_perspective() {
        projector.near().max(0.0)
    } else {
        projector.near()
    };
    let mut target = Target {
        projector,
        near,
        buffers: Buffers {
            width,
            height,
            mask: vec![false; pixels],
            depth: depth.then(|| vec![f64::INFINITY; pixels]),
            perspective: projector.is_perspective(),
            far: projector.far(),
        },
        triangles: 0,
        near_clipped: 0,
        grid: Vec::new(),
    };
    let vertices: Vec<Vertex> = points
        .iter()
        .map(|&p| {
            let raster = projector.raster(p);
            Vertex {
                raster: raster.unwrap_or(DVec2::ZERO),
                z: p.z,
                visible: raster.is_some() && p.z > near && p.is_finite(),
            }
        })
        .collect();
    for tri in triangles {
        let [a, b, c] = tri.map(|i| vertices[i as usize]);
        target.triangle(&a, &b, &c);
    }
    Coverage {
        width,
        height,
        mask: target.buffers.mask,
        depth: target.buffers.depth,
        triangles: target.triangles,
        near_clipped: target.near_clipped,
    }
}

/// The frame being rendered, plus a reused grid buffer.
struct Target {
    projector: Projector,
    /// Points at or in front of this camera z are not drawn: the near
    /// plane, or the eye plane for perspective if the near plane is behind
    /// it (where nothing projects).
    near: f64,
    buffers: Buffers,
    triangles: u64,
    near_clipped: u64,
    grid: Vec<Vertex>,
}

/// What to do with a (sub-)patch.
enum Plan {
    Cull,
    Dice(u32, u32),
    /// Halve in u (`true`) or in v.
    Split {
        in_u: bool,
    },
}

/// A safety net: no sane patch needs this many halvings (2^-40 of its
/// size), so reaching it means non-finite or absurd coordinates.
const MAX_SPLIT_DEPTH: u32 = 40;

impl Target {
    /// Splits `root` as needed and dices the pieces.
    fn patch(&mut self, root: Patch, options: &RasterOptions) {
        // (patch, splits so far, splits while crossing the near plane)
        let mut stack = vec![(root, 0u32, 0u32)];
        while let Some((patch, depth, eye_depth)) = stack.pop() {
            match self.plan(&patch, depth, eye_depth, options) {
                Plan::Cull => {}
                Plan::Dice(nu, nv) => self.dice(&patch, nu, nv),
                Plan::Split { in_u } => {
                    let eye_depth = eye_depth + u32::from(self.crosses_near(&patch));
                    let (a, b) = if in_u {
                        patch.split_u(0.5)
                    } else {
                        patch.split_v(0.5)
                    };
                    stack.push((a, depth + 1, eye_depth));
                    stack.push((b, depth + 1, eye_depth));
                }
            }
        }
    }

    /// Whether some control point is at or in front of the near plane (and
    /// so, for perspective, possibly unprojectable).
    fn crosses_near(&self, patch: &Patch) -> bool {
        patch.bounds().0.z <= self.near
    }

    fn plan(&self, patch: &Patch, depth: u32, eye_depth: u32, options: &RasterOptions) -> Plan {
        let (lo, hi) = patch.bounds();
        if !(lo.is_finite() && hi.is_finite()) || hi.z <= self.near || lo.z > self.projector.far() {
            return Plan::Cull;
        }
        let max_grid = options.max_grid.max(1);
        if lo.z <= self.near {
            // Crossing the near plane: its raster size is unbounded, so split
            // in the direction of the longer camera-space extent, which
            // shrinks the crossing part, until the split budget runs out.
            if eye_depth < options.max_eye_splits && depth < MAX_SPLIT_DEPTH {
                let (lu, lv) = control_runs(&patch.points.map(DVec3::from));
                return Plan::Split { in_u: lu >= lv };
            }
            // Size what is left from its control points moved onto the near
            // plane (a rough size; the pieces in front are skipped anyway).
            let near = self.near;
            let moved = patch
                .points
                .map(|[x, y, z]| self.project(DVec3::new(x, y, z.max(near))));
            let (nu, nv) = self.segments(control_runs(&moved.map(|r| r.extend(0.0))), options);
            return Plan::Dice(nu.min(max_grid), nv.min(max_grid));
        }
        // Wholly in front of the near plane: the projected control points
        // bound the projected surface (perspective maps the convex hull to
        // the hull of the projections), so their raster box decides culling.
        let raster = patch.points.map(|p| self.project(p.into()));
        let (rlo, rhi) = raster.iter().fold(
            (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
            |(lo, hi), &r| (lo.min(r), hi.max(r)),
        );
        let (w, h) = (
            f64::from(self.buffers.width),
            f64::from(self.buffers.height),
        );
        if rhi.x < 0.5 || rhi.y < 0.5 || rlo.x > w - 0.5 || rlo.y > h - 0.5 {
            return Plan::Cull;
        }
        let (nu, nv) = self.segments(control_runs(&raster.map(|r| r.extend(0.0))), options);
        if (nu <= max_grid && nv <= max_grid) || depth >= MAX_SPLIT_DEPTH {
            Plan::Dice(nu.min(max_grid), nv.min(max_grid))
        } else {
            Plan::Split { in_u: nu >= nv }
        }
    }

    /// Raster position of a camera-space point known to be projectable
    /// (z > near > 0 for perspective).
    fn project(&self, p: DVec3) -> DVec2 {
        self.projector
            .raster(p)
            .unwrap_or(DVec2::splat(f64::INFINITY))
    }

    /// Grid segments in u and v for longest control edges `lu`, `lv`: a
    /// cubic's speed is at most 3 × its longest control edge, so steps of
    /// `1/n` move at most `3 · l / n`.
    fn segments(&self, (lu, lv): (f64, f64), options: &RasterOptions) -> (u32, u32) {
        let n = |l: f64| {
            let n = (3.0 * l / options.max_edge).ceil();
            // `as` saturates (and maps NaN to 0), which the caps then handle.
            (n as u32).max(1)
        };
        (n(lu), n(lv))
    }

    /// Tessellates `patch` into an `nu × nv` grid and rasterizes it.
    fn dice(&mut self, patch: &Patch, nu: u32, nv: u32) {
        let (nu, nv) = (nu as usize, nv as usize);
        let bu: Vec<[f64; 4]> = (0..=nu).map(|k| bernstein(k as f64 / nu as f64)).collect();
        let near = self.near;
        let mut grid = std::mem::take(&mut self.grid);
        grid.clear();
        for j in 0..=nv {
            let bv = bernstein(j as f64 / nv as f64);
            // Collapse v first: four points whose u cubic is this grid row,
            // so each vertex costs 4 terms instead of 16.
            let column: [DVec3; 4] =
                std::array::from_fn(|i| (0..4).map(|jj| bv[jj] * patch.control(i, jj)).sum());
            for w in &bu {
                let p: DVec3 = (0..4).map(|i| w[i] * column[i]).sum();
                let raster = self.projector.raster(p);
                grid.push(Vertex {
                    raster: raster.unwrap_or(DVec2::ZERO),
                    z: p.z,
                    visible: raster.is_some() && p.z > near,
                });
            }
        }
        let row = nu + 1;
        for j in 0..nv {
            for i in 0..nu {
                let a = grid[j * row + i];
                let b = grid[j * row + i + 1];
                let c = grid[(j + 1) * row + i + 1];
                let d = grid[(j + 1) * row + i];
                self.triangle(&a, &b, &c);
                self.triangle(&a, &c, &d);
            }
        }
        self.grid = grid;
    }

    fn triangle(&mut self, a: &Vertex, b: &Vertex, c: &Vertex) {
        if a.visible && b.visible && c.visible {
            self.triangles += 1;
            self.buffers.triangle(a, b, c);
        } else {
            self.near_clipped += 1;
        }
    }
}

/// The longest control-polygon edge along u and along v of a control net
/// (`net[v * 4 + u]`, in camera or raster space).
fn control_runs(net: &[DVec3; 16]) -> (f64, f64) {
    let (mut lu, mut lv) = (0.0f64, 0.0f64);
    for j in 0..4 {
        for i in 0..4 {
            let p = net[j * 4 + i];
            if i < 3 {
                lu = lu.max(p.distance(net[j * 4 + i + 1]));
            }
            if j < 3 {
                lv = lv.max(p.distance(net[(j + 1) * 4 + i]));
            }
        }
    }
    (lu, lv)
}

#[cfg(test)]
mod tests;
