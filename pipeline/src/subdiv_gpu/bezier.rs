//! Uniform bicubic B-spline patches as Bezier patches (the exact
//! conversion a regular subdivision face takes).

use glam::DVec3;

/// Uniform cubic B-spline to Bezier, per axis: `bezier = M * bspline`.
const BSPLINE_TO_BEZIER: [[f64; 4]; 4] = [
    [1.0 / 6.0, 4.0 / 6.0, 1.0 / 6.0, 0.0],
    [0.0, 4.0 / 6.0, 2.0 / 6.0, 0.0],
    [0.0, 2.0 / 6.0, 4.0 / 6.0, 0.0],
    [0.0, 1.0 / 6.0, 4.0 / 6.0, 1.0 / 6.0],
];

/// The 16 Bezier control points (u fastest) of the uniform B-spline patch
/// `grid[j][i]` (i along u): the exact conversion `M G Mᵀ`.
pub fn bezier_points(grid: &[[DVec3; 4]; 4]) -> [DVec3; 16] {
    let m = &BSPLINE_TO_BEZIER;
    let mut rows = [[DVec3::ZERO; 4]; 4];
    for j in 0..4 {
        for a in 0..4 {
            rows[j][a] = (0..4).map(|i| m[a][i] * grid[j][i]).sum();
        }
    }
    std::array::from_fn(|k| {
        let (a, b) = (k % 4, k / 4);
        (0..4).map(|j| m[b][j] * rows[j][a]).sum()
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cpu::bezier::Patch;
    use crate::cpu::subdiv::eval::eval_bspline;

    #[test]
    fn bspline_to_bezier_is_exact() {
        let mut grid = [[DVec3::ZERO; 4]; 4];
        for (j, row) in grid.iter_mut().enumerate() {
            for (i, p) in row.iter_mut().enumerate() {
                *p = DVec3::new(
                    i as f64 + 0.3 * (j * i) as f64,
                    j as f64,
                    ((i * 7 + j * 3) % 5) as f64 * 0.2,
                );
            }
        }
        let points = bezier_points(&grid).map(|p| [p.x as f32, p.y as f32, p.z as f32]);
        let b = Patch::from_f32(&points);
        for (u, v) in [(0.0, 0.0), (0.25, 0.5), (1.0, 0.75), (0.6, 1.0)] {
            let want = eval_bspline(&grid, u, v).position;
            assert!((b.eval(u, v) - want).length() < 1e-5, "({u}, {v})");
        }
    }
}
