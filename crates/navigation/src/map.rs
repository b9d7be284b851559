//! A map ready for clearance queries: its grid and one distance field per obstacle height
//! (parts of the robot above an obstacle pass over it).

use crate::error::{ErrorKind, MapError};
use crate::field::Field;
use crate::footprint::Capsule;
use crate::grid::Grid;
use crate::line::LineSpec;

/// Distinct obstacle heights of one map at most (each is one distance field).
pub const MAX_HEIGHT_LEVELS: usize = 16;

/// Cells of all of a map's distance fields together at most (8 bytes each: 512 MiB), checked
/// before they are built: a map at the grid's cell cap has room for one field and a second.
pub const MAX_FIELD_CELLS: usize = 1 << 26;

/// A grid and its distance fields.
#[derive(Clone, Debug)]
pub struct Map {
    grid: Grid,
    /// The finite obstacle heights, ascending.
    heights: Vec<f64>,
    /// `fields[0]`: every obstacle; `fields[k]`: those taller than `heights[k − 1]`.
    fields: Vec<Field>,
    /// The line of a line map (crate::line), none on a 2D map.
    line: Option<LineSpec>,
}

impl Map {
    /// The map of `grid`; `file` names it in errors.
    pub fn new(grid: Grid, file: &str) -> Result<Self, MapError> {
        let mut heights: Vec<f64> = grid
            .heights()
            .iter()
            .filter(|h| **h > 0.0 && h.is_finite())
            .map(|&h| f64::from(h))
            .collect();
        heights.sort_by(f64::total_cmp);
        heights.dedup();
        if heights.len() > MAX_HEIGHT_LEVELS {
            return Err(MapError::new(
                ErrorKind::Invalid,
                file,
                "height",
                format!(
                    "{} distinct obstacle heights; at most {MAX_HEIGHT_LEVELS} are measured",
                    heights.len()
                ),
            ));
        }
        let cells = grid.width() * grid.height();
        if cells.saturating_mul(heights.len() + 1) > MAX_FIELD_CELLS {
            return Err(MapError::new(
                ErrorKind::Invalid,
                file,
                "height",
                format!(
                    "{cells} cells and {} distinct obstacle heights need {} distance fields,                      more than the cap of {MAX_FIELD_CELLS} cells of fields (fewer heights or                      a coarser map)",
                    heights.len(),
                    heights.len() + 1
                ),
            ));
        }
        let mut fields = vec![Field::new(&grid, 0.0)];
        fields.extend(heights.iter().map(|&h| Field::new(&grid, h)));
        Ok(Self {
            grid,
            heights,
            fields,
            line: None,
        })
    }

    /// This map as the grid of a line map's corridor (`line`; none: a 2D map).
    pub fn on_line(mut self, line: Option<LineSpec>) -> Self {
        self.line = line;
        self
    }

    /// The line, on a line map (crate::line).
    pub fn line(&self) -> Option<&LineSpec> {
        self.line.as_ref()
    }

    /// The grid.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// The field of the obstacles that a part whose lowest point is at height `z` meets
    /// (those taller than `z`).
    pub fn field_for(&self, z: f64) -> &Field {
        let k = self.heights.partition_point(|&h| h <= z);
        &self.fields[k]
    }

    /// How far below the true clearance [`Map::footprint_clearance`] may be, m: the field's
    /// bound at a point is within `(3/√2) r` of the true distance (the obstacle cell's half
    /// diagonal, and twice the point's offset from its cell's centre; crate::field), and a
    /// capsule's sampling adds a quarter cell. A route searched with this much more clearance
    /// than the footprint needs is measured clear along it (crate::navigate).
    pub fn slack(&self) -> f64 {
        self.grid.resolution() * (3.0 * std::f64::consts::FRAC_1_SQRT_2 + 0.25)
    }

    /// The field of every obstacle.
    pub fn field(&self) -> &Field {
        &self.fields[0]
    }

    /// A lower bound of the clearance of a capsule, m (negative: it may touch): the field
    /// sampled along its segment every half cell, less its radius and the half spacing
    /// (the field is 1-Lipschitz).
    pub fn capsule_clearance(&self, c: &Capsule) -> f64 {
        let f = self.field_for(c.lowest);
        let len = (c.b[0] - c.a[0]).hypot(c.b[1] - c.a[1]);
        let step = self.grid.resolution() / 2.0;
        let n = (len / step).ceil().max(1.0) as usize;
        let spacing = len / n as f64;
        let mut best = f64::INFINITY;
        for k in 0..=n {
            let t = k as f64 / n as f64;
            let p = [
                c.a[0] + t * (c.b[0] - c.a[0]),
                c.a[1] + t * (c.b[1] - c.a[1]),
            ];
            best = best.min(f.clearance(p));
        }
        best - c.radius - spacing / 2.0
    }

    /// The clearance of a footprint: its least capsule clearance, m.
    pub fn footprint_clearance(&self, footprint: &[Capsule]) -> f64 {
        footprint
            .iter()
            .map(|c| self.capsule_clearance(c))
            .fold(f64::INFINITY, f64::min)
    }
}
