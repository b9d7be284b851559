//! The occupancy grid every map becomes: square cells of one resolution, each free or an
//! obstacle of a height.
//!
//! Cell `(i, j)` (column `i` along x, row `j` along y, from the lower-left corner) covers
//! `[x0 + i r, x0 + (i + 1) r) × [y0 + j r, y0 + (j + 1) r)` where `(x0, y0)` is the origin and
//! `r` the resolution. A cell holds the height of the obstacle in it (m): 0 is free, and a
//! ROS map's occupied and unknown cells are of unbounded height ([`FULL_HEIGHT`]; unknown space
//! is not driven into, as nav2 does by default, docs/navigation.md).

use crate::error::{ErrorKind, MapError};

/// The height of an obstacle without one (a ROS map's occupied or unknown cell, a shape
/// without `height`): every part of the robot meets it.
pub const FULL_HEIGHT: f32 = f32::INFINITY;

/// Cells of one map at most (4096 × 4096, 64 MiB of heights): a 20 m × 20 m room at 5 cm is
/// 160 000 cells; the cap is checked before the grid is allocated.
pub const MAX_CELLS: usize = 1 << 24;

/// An occupancy grid.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    width: usize,
    height: usize,
    resolution: f64,
    origin: [f64; 2],
    /// Row-major from the bottom row: `heights[j * width + i]`.
    heights: Vec<f32>,
}

impl Grid {
    /// An all-free grid of `width × height` cells of side `resolution` (m) with its lower-left
    /// corner at `origin`. `file` and `field` name what the sizes came from, for the error.
    pub fn free(
        width: usize,
        height: usize,
        resolution: f64,
        origin: [f64; 2],
        file: &str,
        field: &str,
    ) -> Result<Self, MapError> {
        if !(resolution.is_finite() && resolution > 0.0) {
            return Err(MapError::new(
                ErrorKind::Invalid,
                file,
                "resolution",
                format!("{resolution} must be a finite length > 0 (m per cell)"),
            ));
        }
        if !(origin[0].is_finite() && origin[1].is_finite()) {
            return Err(MapError::new(
                ErrorKind::Invalid,
                file,
                "origin",
                "must be finite",
            ));
        }
        let cells = width.saturating_mul(height);
        if width == 0 || height == 0 {
            return Err(MapError::new(
                ErrorKind::Invalid,
                file,
                field,
                format!("the map is {width} × {height} cells; it needs at least one"),
            ));
        }
        if cells > MAX_CELLS {
            return Err(MapError::new(
                ErrorKind::Invalid,
                file,
                field,
                format!(
                    "{width} × {height} cells exceeds the cap of {MAX_CELLS} cells of one map \
                     (a coarser resolution or a smaller map)"
                ),
            ));
        }
        Ok(Self {
            width,
            height,
            resolution,
            origin,
            heights: vec![0.0; cells],
        })
    }

    /// Cells along x.
    pub fn width(&self) -> usize {
        self.width
    }
    /// Cells along y.
    pub fn height(&self) -> usize {
        self.height
    }
    /// Side of a cell, m.
    pub fn resolution(&self) -> f64 {
        self.resolution
    }
    /// World position of the lower-left corner of cell `(0, 0)`, m.
    pub fn origin(&self) -> [f64; 2] {
        self.origin
    }
    /// The upper-right corner of the map, m.
    pub fn upper(&self) -> [f64; 2] {
        [
            self.origin[0] + self.width as f64 * self.resolution,
            self.origin[1] + self.height as f64 * self.resolution,
        ]
    }

    /// The obstacle height in cell `(i, j)` (0: free).
    pub fn at(&self, i: usize, j: usize) -> f32 {
        self.heights[j * self.width + i]
    }

    /// Sets the obstacle height in cell `(i, j)`, keeping the taller of two obstacles.
    pub fn raise(&mut self, i: usize, j: usize, h: f32) {
        let c = &mut self.heights[j * self.width + i];
        *c = c.max(h);
    }

    /// All cells' heights, row-major from the bottom row.
    pub fn heights(&self) -> &[f32] {
        &self.heights
    }

    /// The centre of cell `(i, j)`, m.
    pub fn center(&self, i: usize, j: usize) -> [f64; 2] {
        [
            self.origin[0] + (i as f64 + 0.5) * self.resolution,
            self.origin[1] + (j as f64 + 0.5) * self.resolution,
        ]
    }

    /// The cell holding point `p`, or `None` off the map.
    pub fn cell_of(&self, p: [f64; 2]) -> Option<(usize, usize)> {
        let u = (p[0] - self.origin[0]) / self.resolution;
        let v = (p[1] - self.origin[1]) / self.resolution;
        (u >= 0.0 && v >= 0.0 && u < self.width as f64 && v < self.height as f64)
            .then_some((u as usize, v as usize))
    }

    /// Checks that point `p` (the value of `field`, from `file`) is on the map and not inside
    /// an obstacle.
    pub fn check_point(&self, file: &str, field: &str, p: [f64; 2]) -> Result<(), MapError> {
        use shapeplan_core::error::number as n;
        let [lo, hi] = [self.origin, self.upper()];
        let Some((i, j)) = self.cell_of(p) else {
            return Err(MapError::new(
                ErrorKind::OffMap,
                file,
                field,
                format!(
                    "({}, {}) is off the map, which spans x in [{}, {}], y in [{}, {}] m",
                    n(p[0]),
                    n(p[1]),
                    n(lo[0]),
                    n(hi[0]),
                    n(lo[1]),
                    n(hi[1])
                ),
            ));
        };
        if self.at(i, j) > 0.0 {
            return Err(MapError::new(
                ErrorKind::Blocked,
                file,
                field,
                format!(
                    "({}, {}) is inside an obstacle (cell {i}, {j})",
                    n(p[0]),
                    n(p[1])
                ),
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_and_points_agree() {
        let mut g = Grid::free(4, 3, 0.5, [-1.0, 2.0], "m.yaml", "image").unwrap();
        assert_eq!(g.upper(), [1.0, 3.5]);
        assert_eq!(g.cell_of([-1.0, 2.0]), Some((0, 0)));
        assert_eq!(g.cell_of([0.99, 3.49]), Some((3, 2)));
        assert_eq!(g.cell_of([1.0, 3.0]), None);
        assert_eq!(g.center(1, 2), [-0.25, 3.25]);
        g.raise(1, 2, 0.7);
        g.raise(1, 2, 0.3);
        assert_eq!(g.at(1, 2), 0.7);
        let e = g.check_point("m.yaml", "goal", [-0.25, 3.25]).unwrap_err();
        assert_eq!(e.kind, ErrorKind::Blocked);
        assert_eq!(
            e.to_string(),
            "m.yaml: goal: (-0.25, 3.25) is inside an obstacle (cell 1, 2)"
        );
        let e = g.check_point("m.yaml", "start", [5.0, 3.0]).unwrap_err();
        assert_eq!(e.kind, ErrorKind::OffMap);
        assert!(g.check_point("m.yaml", "start", [0.0, 2.1]).is_ok());
    }

    #[test]
    fn sizes_are_capped_before_allocating() {
        let e = Grid::free(1 << 20, 1 << 20, 0.05, [0.0; 2], "big.pgm", "image").unwrap_err();
        assert!(e.reason.contains("exceeds the cap"), "{e}");
        let e = Grid::free(usize::MAX, 3, 0.05, [0.0; 2], "big.pgm", "image").unwrap_err();
        assert!(e.reason.contains("exceeds the cap"), "{e}");
        let e = Grid::free(3, 3, -0.05, [0.0; 2], "m.yaml", "image").unwrap_err();
        assert_eq!(e.field, "resolution");
        assert_eq!(
            Grid::free(0, 3, 0.05, [0.0; 2], "m", "image")
                .unwrap_err()
                .kind,
            ErrorKind::Invalid
        );
    }
}
