//! Bezier patches of any degree up to [`MAX_NET_DEGREE`] in each direction
//! (the knot spans of a `NuPatch` of order above 4), polynomial or
//! rational: the scene's record, the f64 reference evaluation, and the
//! tables that carry them through the GPU's table-patch path
//! (`subdiv.wgsl`) exactly. The control net is the patch's ring, and the
//! dice rows are the Bernstein weights and their derivatives at the grid's
//! points, as the subdivision configurations have them. A child is a de
//! Casteljau quarter of its parent, computed separably on the GPU
//! (`bezier_net.wgsl`, mirrored by [`split_quarter`]): each row halved
//! along s, then each column along t, in units of bounded cost, so a net
//! of high order splits over several steps. Rational nets go through in
//! homogeneous coordinates.
//!
//! Ring order of a (p, q) net: its corners (0, 0), (p, 0), (p, q), (0, q)
//! first (the table path sizes a patch by them), then the other points row
//! by row, i fastest. A child at its parent's own corner c has its own
//! (s, t) turned c quarter turns (as subdivision children do), so an odd
//! child of a (p, q) net is a (q, p) net.

use crate::layout::PATCH_TABLE_BEZIER;
use crate::subdiv_gpu::tables::{
    push_point_row, PointRows, Row, CFG_BEZIER, CFG_CHILD, CFG_DICE, CFG_KIND, CFG_N, CFG_ROWS,
    CFG_WORDS, NO_TABLE, TABLE_DICE_POINTS,
};
use std::collections::BTreeMap;

/// The highest degree a net may have in a direction (order 32): the
/// shading glue keeps a lane's Bernstein weights of a net's primitive
/// variables in 32 + 32 private floats (`rsl_glue.wgsl`). Splits cost
/// O(n³) per child, in steps of bounded cost, so they set no limit.
pub const MAX_NET_DEGREE: u32 = 31;

/// A Bezier patch of degrees `degree` over its control net.
#[derive(Clone, Debug, PartialEq)]
pub struct BezierNet {
    /// Degrees along u and v, 1 to [`MAX_NET_DEGREE`].
    pub degree: [u32; 2],
    /// (degree u + 1) x (degree v + 1) control points in camera space, u
    /// fastest, with their weights (1 everywhere for a polynomial patch):
    /// the surface is `Σ B w P / Σ B w`.
    pub points: Vec<[f32; 4]>,
    /// Index into `Scene::attributes`.
    pub attributes: u32,
    /// The patch's (u, v) range within its primitive: `[u0, u1, v0, v1]`.
    pub uv: [f32; 4],
    /// (s, t) and Cs at the corners (u0 v0, u1 v0, u0 v1, u1 v1), as
    /// `BezierPatch` has them; `None`: s = u, t = v, and the attributes'
    /// Color.
    pub st: Option<[[f32; 2]; 4]>,
    pub cs: Option<[[f32; 3]; 4]>,
}

impl BezierNet {
    /// Whether the degrees and the point count agree and every weight is
    /// positive and every value finite.
    pub fn check(&self) -> Result<(), String> {
        let [p, q] = self.degree;
        if !(1..=MAX_NET_DEGREE).contains(&p) || !(1..=MAX_NET_DEGREE).contains(&q) {
            return Err(format!("degrees {p} x {q} (1 to {MAX_NET_DEGREE})"));
        }
        if self.points.len() != ((p + 1) * (q + 1)) as usize {
            return Err(format!(
                "{} points for degrees {p} x {q}",
                self.points.len()
            ));
        }
        if !self
            .points
            .iter()
            .all(|c| c.iter().all(|x| x.is_finite()) && c[3] > 0.0)
        {
            return Err("a NaN or infinite point, or a weight that is not positive".into());
        }
        Ok(())
    }

    /// The surface point at (s, t) of the patch's own [0, 1]² (f64,
    /// rational de Casteljau).
    pub fn eval(&self, s: f64, t: f64) -> [f64; 3] {
        let [p, q] = self.degree.map(|d| d as usize);
        let h: Vec<[f64; 4]> = self
            .points
            .iter()
            .map(|c| {
                let w = c[3] as f64;
                [c[0] as f64 * w, c[1] as f64 * w, c[2] as f64 * w, w]
            })
            .collect();
        let rows: Vec<[f64; 4]> = (0..=q)
            .map(|j| casteljau(&h[j * (p + 1)..(j + 1) * (p + 1)], s))
            .collect();
        let r = casteljau(&rows, t);
        [r[0] / r[3], r[1] / r[3], r[2] / r[3]]
    }
}

fn casteljau(points: &[[f64; 4]], t: f64) -> [f64; 4] {
    let mut d = points.to_vec();
    for k in 1..d.len() {
        for i in 0..d.len() - k {
            d[i] = std::array::from_fn(|c| (1.0 - t) * d[i][c] + t * d[i + 1][c]);
        }
    }
    d[0]
}

/// The (i, j) net positions in ring order (see the module doc).
pub fn ring_order(p: usize, q: usize) -> Vec<(usize, usize)> {
    let corners = [(0, 0), (p, 0), (p, q), (0, q)];
    let mut order = corners.to_vec();
    for j in 0..=q {
        for i in 0..=p {
            if !corners.contains(&(i, j)) {
                order.push((i, j));
            }
        }
    }
    order
}

/// The net's points for `subdiv_points`, in ring order, homogeneous
/// (x w, y w, z w, w).
pub fn ring_points(net: &BezierNet) -> Vec<[f32; 4]> {
    let p = net.degree[0] as usize;
    ring_order(p, net.degree[1] as usize)
        .into_iter()
        .map(|(i, j)| {
            let c = net.points[j * (p + 1) + i];
            [c[0] * c[3], c[1] * c[3], c[2] * c[3], c[3]]
        })
        .collect()
}

/// Bernstein polynomials of degree `n` at `t` and their derivatives.
fn bernstein(n: usize, t: f64) -> (Vec<f64>, Vec<f64>) {
    let value = |n: usize| -> Vec<f64> {
        let mut b = vec![1.0];
        for _ in 0..n {
            let mut next = vec![0.0; b.len() + 1];
            for (i, x) in b.iter().enumerate() {
                next[i] += (1.0 - t) * x;
                next[i + 1] += t * x;
            }
            b = next;
        }
        b
    };
    let b = value(n);
    let lower = value(n - 1);
    let d = (0..=n)
        .map(|i| {
            let left = if i > 0 { lower[i - 1] } else { 0.0 };
            let right = if i < n { lower[i] } else { 0.0 };
            n as f64 * (left - right)
        })
        .collect();
    (b, d)
}

/// Own (s, t) of a child turned `c` quarter turns, in its quadrant of the
/// parent's own square (`subdiv.wgsl`'s `own_to_box`).
#[cfg(test)]
fn turned(c: usize, s: f64, t: f64) -> (f64, f64) {
    match c % 4 {
        1 => (1.0 - t, s),
        2 => (1.0 - s, 1.0 - t),
        3 => (t, 1.0 - s),
        _ => (s, t),
    }
}

/// Ring index of point (i, j) of a (p, q) net (`bezier_net.wgsl`'s
/// `net_ring_index`; the inverse of [`ring_order`]).
fn ring_index(p: usize, q: usize, i: usize, j: usize) -> usize {
    if (i == 0 || i == p) && (j == 0 || j == q) {
        return match (i == p, j == q) {
            (false, false) => 0,
            (true, false) => 1,
            (true, true) => 2,
            (false, true) => 3,
        };
    }
    let l = j * (p + 1) + i;
    let before = 1 + usize::from(l > p) + usize::from(l > q * (p + 1));
    4 + l - before
}

/// Where child `c` of a (p, q) net keeps point (a, b) of its quadrant, in
/// the parent's own frame (`net_child_index`).
fn child_index(p: usize, q: usize, c: usize, a: usize, b: usize) -> usize {
    match c {
        1 => ring_index(q, p, b, p - a),
        2 => ring_index(p, q, p - a, q - b),
        3 => ring_index(q, p, q - b, a),
        _ => ring_index(p, q, a, b),
    }
}

/// Child `c`'s ring (homogeneous, ring order) from its parent's: the CPU
/// version of `bezier_net.wgsl`'s split, the same f32 operations in the
/// same order (rows halved along s, then columns along t, relative to the
/// parent's first point).
pub fn split_quarter(ring: &[[f32; 4]], p: usize, q: usize, c: usize) -> Vec<[f32; 4]> {
    let origin = ring[0];
    let sub = |x: [f32; 4], y: [f32; 4]| -> [f32; 4] { std::array::from_fn(|k| x[k] - y[k]) };
    let mid =
        |x: [f32; 4], y: [f32; 4]| -> [f32; 4] { std::array::from_fn(|k| 0.5 * (x[k] + y[k])) };
    let mut out = vec![[0.0; 4]; ring.len()];
    let at = |a: usize, b: usize| child_index(p, q, c, a, b);
    for j in 0..=q {
        for a in 0..=p {
            out[at(a, j)] = sub(ring[ring_index(p, q, a, j)], origin);
        }
        for k in 1..=p {
            if c == 1 || c == 2 {
                for a in 0..=p - k {
                    out[at(a, j)] = mid(out[at(a, j)], out[at(a + 1, j)]);
                }
            } else {
                for a in (k..=p).rev() {
                    out[at(a, j)] = mid(out[at(a - 1, j)], out[at(a, j)]);
                }
            }
        }
    }
    for i in 0..=p {
        for k in 1..=q {
            if c >= 2 {
                for b in 0..=q - k {
                    out[at(i, b)] = mid(out[at(i, b)], out[at(i, b + 1)]);
                }
            } else {
                for b in (k..=q).rev() {
                    out[at(i, b)] = mid(out[at(i, b - 1)], out[at(i, b)]);
                }
            }
        }
        for b in 0..=q {
            out[at(i, b)] = std::array::from_fn(|k| out[at(i, b)][k] + origin[k]);
        }
    }
    out
}

/// Position, ∂/∂s, ∂/∂t rows at (s, t) of a (p, q) net, over its ring.
fn point_rows(p: usize, q: usize, s: f64, t: f64) -> PointRows {
    let (bs, ds) = bernstein(p, s);
    let (bt, dt) = bernstein(q, t);
    let ring = ring_order(p, q);
    let row =
        |f: &dyn Fn(usize, usize) -> f64| -> Row { ring.iter().map(|&(i, j)| f(i, j)).collect() };
    [
        row(&|i, j| bs[i] * bt[j]),
        row(&|i, j| ds[i] * bt[j]),
        row(&|i, j| bs[i] * dt[j]),
    ]
}

/// The configurations of the nets of `degrees` (and their transposes) as
/// packed table words placed at word `base` of `subdiv_tables`, and each
/// degree pair's header offset.
pub fn net_tables(degrees: &[[u32; 2]], base: u32) -> (Vec<u32>, BTreeMap<[u32; 2], u32>) {
    let mut configs: Vec<[u32; 2]> = degrees
        .iter()
        .flat_map(|&[p, q]| [[p, q], [q, p]])
        .collect();
    configs.sort();
    configs.dedup();
    let offset: BTreeMap<[u32; 2], u32> = configs
        .iter()
        .enumerate()
        .map(|(i, &d)| (d, base + (i * CFG_WORDS) as u32))
        .collect();
    let mut w = vec![NO_TABLE; configs.len() * CFG_WORDS];
    let at = |w: &Vec<u32>| base + w.len() as u32;
    for (k, &[p, q]) in configs.iter().enumerate() {
        let (p, q) = (p as usize, q as usize);
        let h = k * CFG_WORDS;
        w[h + CFG_N] = ((p + 1) * (q + 1)) as u32;
        w[h + CFG_KIND] = PATCH_TABLE_BEZIER;
        for (d, &points) in TABLE_DICE_POINTS.iter().enumerate() {
            w[h + CFG_DICE + d] = at(&w);
            let table = w.len();
            w.resize(table + points * points, 0);
            let f = (points - 1) as f64;
            for g in 0..points * points {
                w[table + g] = at(&w);
                let rows = point_rows(p, q, (g % points) as f64 / f, (g / points) as f64 / f);
                push_point_row(&mut w, &rows);
            }
        }
        // no child rows: bezier_net.wgsl splits a net by its degrees
        w[h + CFG_ROWS] = (p | q << 16) as u32;
        for c in 0..4 {
            let child = if c % 2 == 1 { [q, p] } else { [p, q] };
            w[h + CFG_CHILD + c] = offset[&child.map(|d| d as u32)];
            w[h + CFG_BEZIER + c] = NO_TABLE;
        }
    }
    (w, offset)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn net(p: u32, q: u32, seed: u32) -> BezierNet {
        let mut x = seed;
        let mut next = || {
            x = x.wrapping_mul(1664525).wrapping_add(1013904223);
            (x >> 8) as f32 / 16777216.0
        };
        let points = (0..(p + 1) * (q + 1))
            .map(|k| {
                let (i, j) = (k % (p + 1), k / (p + 1));
                [
                    i as f32 + next(),
                    j as f32 + next(),
                    3.0 * next(),
                    0.5 + next(),
                ]
            })
            .collect();
        BezierNet {
            degree: [p, q],
            points,
            attributes: 0,
            uv: [0.0, 1.0, 0.0, 1.0],
            st: None,
            cs: None,
        }
    }

    /// Applies rows to homogeneous ring points.
    fn apply(row: &[f64], ring: &[[f32; 4]]) -> [f64; 4] {
        let mut out = [0.0; 4];
        for (w, p) in row.iter().zip(ring) {
            for c in 0..4 {
                out[c] += w * p[c] as f64;
            }
        }
        out
    }

    fn project(h: [f64; 4]) -> [f64; 3] {
        [h[0] / h[3], h[1] / h[3], h[2] / h[3]]
    }

    #[test]
    fn dice_rows_evaluate_the_rational_surface() {
        for (p, q) in [(4, 2), (5, 5), (7, 1)] {
            let n = net(p, q, p * 7 + q);
            n.check().unwrap();
            let ring = ring_points(&n);
            for (s, t) in [(0.0, 0.0), (0.3, 0.8), (1.0, 0.5), (0.71, 0.13)] {
                let rows = point_rows(p as usize, q as usize, s, t);
                let got = project(apply(&rows[0], &ring));
                let want = n.eval(s, t);
                for c in 0..3 {
                    assert!((got[c] - want[c]).abs() < 1e-5, "{p}x{q} at {s},{t}");
                }
                // ∂/∂s of the rational surface against a central difference
                let h = apply(&rows[0], &ring);
                let dh = apply(&rows[1], &ring);
                let e = 1e-5;
                let (a, b) = (n.eval((s - e).max(0.0), t), n.eval((s + e).min(1.0), t));
                let span = (s + e).min(1.0) - (s - e).max(0.0);
                for c in 0..3 {
                    let d = (dh[c] - project(h)[c] * dh[3]) / h[3];
                    assert!((d - (b[c] - a[c]) / span).abs() < 1e-3, "{p}x{q} d/ds");
                }
            }
        }
    }

    /// Each child's ring is the net of its quarter, in its own turned frame:
    /// evaluating the child at its own (s, t) gives the parent's surface at
    /// the matching point, for low and high orders (order 32 along u).
    #[test]
    fn children_are_the_quarters_in_their_turned_frames() {
        for (p, q) in [(5u32, 3u32), (12, 9), (31, 2)] {
            let n = net(p, q, 11 + p);
            let ring = ring_points(&n);
            for c in 0..4 {
                let (pc, qc) = if c % 2 == 1 { (q, p) } else { (p, q) };
                let child_ring = split_quarter(&ring, p as usize, q as usize, c);
                // the child's ring as a net of its own, u fastest
                let mut points = vec![[0.0f32; 4]; child_ring.len()];
                for (k, &(i, j)) in ring_order(pc as usize, qc as usize).iter().enumerate() {
                    let h = child_ring[k];
                    points[j * (pc as usize + 1) + i] =
                        [h[0] / h[3], h[1] / h[3], h[2] / h[3], h[3]];
                }
                let child = BezierNet {
                    degree: [pc, qc],
                    points,
                    ..net(pc, qc, 1)
                };
                for (s, t) in [(0.0, 0.0), (0.25, 0.6), (1.0, 1.0), (0.9, 0.1)] {
                    let got = child.eval(s, t);
                    let corner = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)][c];
                    let (x, y) = turned(c, s, t);
                    let want = n.eval(0.5 * (corner.0 + x), 0.5 * (corner.1 + y));
                    for k in 0..3 {
                        assert!(
                            (got[k] - want[k]).abs() < 1e-4,
                            "{p}x{q} child {c} at {s},{t}: {got:?} {want:?}"
                        );
                    }
                }
            }
        }
    }

    /// Siblings share their edges bit for bit (no cracks between them).
    #[test]
    fn siblings_share_their_edges_exactly() {
        let (p, q) = (9usize, 6usize);
        let ring = ring_points(&net(p as u32, q as u32, 5));
        let kids: Vec<_> = (0..4).map(|c| split_quarter(&ring, p, q, c)).collect();
        // children 0 and 1 meet at s = 1/2: child 0's (p, b), child 1's (0, b)
        for b in 0..=q {
            assert_eq!(
                kids[0][child_index(p, q, 0, p, b)],
                kids[1][child_index(p, q, 1, 0, b)]
            );
            assert_eq!(
                kids[3][child_index(p, q, 3, p, b)],
                kids[2][child_index(p, q, 2, 0, b)]
            );
        }
        for a in 0..=p {
            assert_eq!(
                kids[0][child_index(p, q, 0, a, q)],
                kids[3][child_index(p, q, 3, a, 0)]
            );
            assert_eq!(
                kids[1][child_index(p, q, 1, a, q)],
                kids[2][child_index(p, q, 2, a, 0)]
            );
        }
    }

    #[test]
    fn ring_index_inverts_ring_order() {
        for (p, q) in [(1, 1), (4, 2), (7, 7), (31, 3)] {
            for (k, &(i, j)) in ring_order(p, q).iter().enumerate() {
                assert_eq!(ring_index(p, q, i, j), k, "{p}x{q} ({i}, {j})");
            }
        }
    }

    #[test]
    fn tables_link_each_degree_pair_to_its_transpose() {
        let (words, offsets) = net_tables(&[[4, 2]], 100);
        assert_eq!(offsets.len(), 2);
        let h = (offsets[&[4, 2]] - 100) as usize;
        assert_eq!(words[h + CFG_N], 15);
        assert_eq!(words[h + CFG_KIND], PATCH_TABLE_BEZIER);
        assert_eq!(words[h + CFG_CHILD + 1], offsets[&[2, 4]]);
        assert_eq!(words[h + CFG_CHILD + 2], offsets[&[4, 2]]);
        assert_eq!(words[h + CFG_BEZIER], NO_TABLE);
        // bezier_net.wgsl reads the degrees where child rows would be
        assert_eq!(words[h + CFG_ROWS], 4 | 2 << 16);
        let bad = BezierNet {
            degree: [32, 2],
            ..net(4, 2, 1)
        };
        assert!(bad.check().is_err());
    }
}
