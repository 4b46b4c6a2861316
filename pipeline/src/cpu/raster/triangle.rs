//! Point-sampling one triangle into the coverage and depth buffers.
//!
//! Samples are pixel centres. Edges are evaluated with their endpoints in a
//! canonical order and tested inclusively, so a centre exactly on an edge
//! shared by two triangles is never missed by both; either winding counts
//! (both sides of a surface are visible).

use glam::DVec2;

/// A grid vertex: raster position, camera z, and whether it may be drawn
/// (in front of the near plane and projectable).
#[derive(Clone, Copy, Debug)]
pub(super) struct Vertex {
    pub raster: DVec2,
    pub z: f64,
    pub visible: bool,
}

/// The frame's sample buffers.
pub(super) struct Buffers {
    pub width: u32,
    pub height: u32,
    pub mask: Vec<bool>,
    pub depth: Option<Vec<f64>>,
    /// Interpolate 1/z (perspective) rather than z (orthographic): that is
    /// what is linear in screen space.
    pub perspective: bool,
    /// Samples beyond this camera z are rejected.
    pub far: f64,
}

impl Buffers {
    /// Samples triangle `a b c` (all vertices visible) at the pixel centres
    /// inside it.
    pub fn triangle(&mut self, a: &Vertex, b: &Vertex, c: &Vertex) {
        let lo = a.raster.min(b.raster).min(c.raster);
        let hi = a.raster.max(b.raster).max(c.raster);
        // Pixel x's centre is x + 0.5: the centres inside [lo, hi].
        let x0 = (lo.x - 0.5).ceil().max(0.0);
        let y0 = (lo.y - 0.5).ceil().max(0.0);
        let x1 = (hi.x - 0.5).floor().min(f64::from(self.width) - 1.0);
        let y1 = (hi.y - 0.5).floor().min(f64::from(self.height) - 1.0);
        // Most triangles are far smaller than a pixel and hold no centre.
        if x0 > x1 || y0 > y1 {
            return;
        }
        let area = edge(a.raster, b.raster, c.raster);
        if area == 0.0 || !area.is_finite() {
            return;
        }
        let attr = |v: &Vertex| if self.perspective { 1.0 / v.z } else { v.z };
        let (za, zb, zc) = (attr(a), attr(b), attr(c));
        let width = self.width as usize;
        for y in y0 as usize..=y1 as usize {
            for x in x0 as usize..=x1 as usize {
                let p = DVec2::new(x as f64 + 0.5, y as f64 + 0.5);
                let wa = edge(b.raster, c.raster, p);
                let wb = edge(c.raster, a.raster, p);
                let wc = edge(a.raster, b.raster, p);
                let inside = if area > 0.0 {
                    wa >= 0.0 && wb >= 0.0 && wc >= 0.0
                } else {
                    wa <= 0.0 && wb <= 0.0 && wc <= 0.0
                };
                if !inside {
                    continue;
                }
                let t = (wa * za + wb * zb + wc * zc) / area;
                let z = if self.perspective { 1.0 / t } else { t };
                if z > self.far {
                    continue;
                }
                let index = y * width + x;
                if let Some(depth) = &mut self.depth {
                    if z >= depth[index] {
                        continue;
                    }
                    depth[index] = z;
                }
                self.mask[index] = true;
            }
        }
    }
}

/// Twice the signed area of triangle `(a, b, p)`, i.e. which side of the
/// edge `a → b` the point `p` is on. The endpoints are put in a canonical
/// order first, so the triangles on either side of a shared edge compute
/// exactly negated values and cannot both reject a point on it.
fn edge(a: DVec2, b: DVec2, p: DVec2) -> f64 {
    let raw = |a: DVec2, b: DVec2| (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
    if (a.x, a.y) <= (b.x, b.y) {
        raw(a, b)
    } else {
        -raw(b, a)
    }
}
