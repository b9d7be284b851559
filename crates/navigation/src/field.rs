//! Clearance: the distance from a point to the nearest obstacle, from an exact Euclidean
//! distance transform of the grid (Felzenszwalb & Huttenlocher, "Distance transforms of
//! sampled functions", Theory of Computing 8, 2012: the lower envelope of parabolas, O(cells)).
//!
//! The transform gives, for every cell centre `c`, the distance `D(c)` to the nearest obstacle
//! cell's centre. Every obstacle lies inside its cells (crate::shapes), so the distance from a
//! point `p` in the cell of centre `c` to the obstacle is at least
//!
//! `d(p) ≥ D(c) − r/√2 − |p − c|`   (r the resolution; the distance is 1-Lipschitz),
//!
//! and [`Field::clearance`] returns that bound (conservative by at most `r √2`), capped by the
//! distance to the map's edge: the edge of the map is a wall.

use crate::grid::Grid;

/// The distance field of a grid's obstacles taller than a level.
#[derive(Clone, Debug)]
pub struct Field {
    width: usize,
    height: usize,
    resolution: f64,
    origin: [f64; 2],
    upper: [f64; 2],
    /// Distance from each cell centre to the nearest obstacle cell centre, m (∞ without one).
    distance: Vec<f64>,
}

/// The 1-D squared distance transform of `f` into `d` (Felzenszwalb & Huttenlocher, Alg. 1);
/// `v`, `z` are scratch of `f.len()` and `f.len() + 1`.
fn transform_1d(f: &[f64], d: &mut [f64], v: &mut [usize], z: &mut [f64]) {
    let n = f.len();
    let mut k = 0;
    v[0] = 0;
    z[0] = f64::NEG_INFINITY;
    z[1] = f64::INFINITY;
    let mut first = f.iter().position(|x| x.is_finite());
    let Some(q0) = first.take() else {
        d.fill(f64::INFINITY);
        return;
    };
    v[0] = q0;
    for q in q0 + 1..n {
        if !f[q].is_finite() {
            continue;
        }
        loop {
            let p = v[k];
            let s =
                ((f[q] + (q * q) as f64) - (f[p] + (p * p) as f64)) / (2.0 * (q as f64 - p as f64));
            if s <= z[k] {
                if k == 0 {
                    // The new parabola dominates the whole envelope so far.
                    v[0] = q;
                    z[1] = f64::INFINITY;
                    break;
                }
                k -= 1;
            } else {
                k += 1;
                v[k] = q;
                z[k] = s;
                z[k + 1] = f64::INFINITY;
                break;
            }
        }
    }
    let mut k = 0;
    for (q, dq) in d.iter_mut().enumerate() {
        while z[k + 1] < q as f64 {
            k += 1;
        }
        let p = v[k];
        *dq = (q as f64 - p as f64).powi(2) + f[p];
    }
}

impl Field {
    /// The field of the obstacles of `grid` taller than `level` (m): the parts of the robot at
    /// or above `level` pass over lower ones.
    pub fn new(grid: &Grid, level: f64) -> Self {
        let (w, h) = (grid.width(), grid.height());
        let mut sq: Vec<f64> = grid
            .heights()
            .iter()
            .map(|&c| {
                if f64::from(c) > level {
                    0.0
                } else {
                    f64::INFINITY
                }
            })
            .collect();
        let n = w.max(h);
        let (mut f, mut d) = (vec![0.0; n], vec![0.0; n]);
        let (mut v, mut z) = (vec![0usize; n], vec![0.0; n + 1]);
        for i in 0..w {
            for j in 0..h {
                f[j] = sq[j * w + i];
            }
            transform_1d(&f[..h], &mut d[..h], &mut v, &mut z);
            for j in 0..h {
                sq[j * w + i] = d[j];
            }
        }
        for j in 0..h {
            let row = &mut sq[j * w..(j + 1) * w];
            f[..w].copy_from_slice(row);
            transform_1d(&f[..w], &mut d[..w], &mut v, &mut z);
            row.copy_from_slice(&d[..w]);
        }
        let r = grid.resolution();
        Self {
            width: w,
            height: h,
            resolution: r,
            origin: grid.origin(),
            upper: grid.upper(),
            distance: sq.into_iter().map(|s| s.sqrt() * r).collect(),
        }
    }

    /// A lower bound of the distance from `p` to the nearest obstacle or the map's edge, m
    /// (negative inside an obstacle or off the map).
    pub fn clearance(&self, p: [f64; 2]) -> f64 {
        match self.cell_of(p) {
            Err(edge) => edge,
            // Inside an obstacle cell: how deep is not measured; −(half a cell) marks it.
            Ok((_, 0.0, _)) => -self.resolution / 2.0,
            Ok((edge, d, off)) => {
                edge.min(d - self.resolution * std::f64::consts::FRAC_1_SQRT_2 - off)
            }
        }
    }

    /// An upper bound of the distance from `p` to the nearest obstacle or the map's edge, m
    /// (at most 0 off the map): the nearest obstacle cell holds some obstacle point, which is
    /// within half its diagonal of its centre, so the distance is at most `D(c) + r/√2 + |p − c|`
    /// (`c` the centre of `p`'s cell), and the edge's distance is exact.
    pub fn upper_clearance(&self, p: [f64; 2]) -> f64 {
        match self.cell_of(p) {
            Err(edge) => edge,
            Ok((edge, d, off)) => {
                edge.min(d + self.resolution * std::f64::consts::FRAC_1_SQRT_2 + off)
            }
        }
    }

    /// What both bounds read at `p`: the distance to the map's edge, the distance transform
    /// `D(c)` at the centre `c` of `p`'s cell and `|p − c|`; the edge's distance (at most 0)
    /// as the error when `p` is off the map.
    fn cell_of(&self, p: [f64; 2]) -> Result<(f64, f64, f64), f64> {
        let edge = (p[0] - self.origin[0])
            .min(self.upper[0] - p[0])
            .min(p[1] - self.origin[1])
            .min(self.upper[1] - p[1]);
        if edge <= 0.0 {
            return Err(edge);
        }
        let r = self.resolution;
        let i = (((p[0] - self.origin[0]) / r) as usize).min(self.width - 1);
        let j = (((p[1] - self.origin[1]) / r) as usize).min(self.height - 1);
        let c = [
            self.origin[0] + (i as f64 + 0.5) * r,
            self.origin[1] + (j as f64 + 0.5) * r,
        ];
        let off = ((p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2)).sqrt();
        Ok((edge, self.distance[j * self.width + i], off))
    }

    /// The distance from cell `(i, j)`'s centre to the nearest obstacle cell's centre, m.
    pub fn at(&self, i: usize, j: usize) -> f64 {
        self.distance[j * self.width + i]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_transform_is_the_brute_force_distance() {
        let mut g = Grid::free(23, 17, 0.1, [0.0, 0.0], "t", "t").unwrap();
        // A deterministic scatter of obstacles, some low.
        let mut s = 12345u64;
        let mut obstacles = Vec::new();
        for _ in 0..25 {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let (i, j) = ((s >> 33) as usize % 23, (s >> 13) as usize % 17);
            let h: f32 = if s.is_multiple_of(3) { 0.3 } else { 2.0 };
            g.raise(i, j, h);
            obstacles.push((i, j, h));
        }
        for level in [0.0, 0.5] {
            let f = Field::new(&g, level);
            for j in 0..17 {
                for i in 0..23 {
                    let brute = obstacles
                        .iter()
                        .filter(|o| f64::from(o.2) > level)
                        .map(|&(a, b, _)| {
                            0.1 * (((a as f64 - i as f64).powi(2) + (b as f64 - j as f64).powi(2))
                                .sqrt())
                        })
                        .fold(f64::INFINITY, f64::min);
                    assert!(
                        (f.at(i, j) - brute).abs() < 1e-12,
                        "({i}, {j}) at {level}: {} vs {brute}",
                        f.at(i, j)
                    );
                }
            }
        }
    }

    #[test]
    fn clearance_is_a_lower_bound_and_the_edge_is_a_wall() {
        // One obstacle cell at (10, 10) of a 0.1 m grid: the square [1.0, 1.1]².
        let mut g = Grid::free(30, 30, 0.1, [0.0, 0.0], "t", "t").unwrap();
        g.raise(10, 10, f32::INFINITY);
        let f = Field::new(&g, 0.0);
        let mut worst: f64 = 0.0;
        for k in 0..200 {
            let p = [0.5 + 0.0123 * k as f64, 1.6 - 0.0041 * k as f64];
            let dx = (1.0 - p[0]).max(p[0] - 1.1).max(0.0);
            let dy = (1.0 - p[1]).max(p[1] - 1.1).max(0.0);
            let truth = (dx * dx + dy * dy)
                .sqrt()
                .min(p[0])
                .min(p[1])
                .min(3.0 - p[0])
                .min(3.0 - p[1]);
            let c = f.clearance(p);
            assert!(c <= truth + 1e-12, "{p:?}: {c} > {truth}");
            worst = worst.max(truth - c);
        }
        // Conservative by at most a cell diagonal.
        assert!(worst <= 0.1 * std::f64::consts::SQRT_2 + 1e-12, "{worst}");
        assert!((f.clearance([0.05, 2.0]) - 0.05).abs() < 1e-12);
        assert!(f.clearance([-0.1, 2.0]) < 0.0);
        assert!(f.clearance([1.05, 1.05]) < 0.0);
    }
}
