//! A navigation drawn (docs/navigation.md, "Outputs"): `map.svg`, the map's obstacles shaded by
//! height, the desired path (the route), the planned path and the planned footprint, every
//! capsule of it, at intervals along the plan; and `map.json`, the obstacles as rectangles,
//! which the animated view draws (crates/view). Both from the map's grid as the navigation
//! measured it ([`blocks`]: the obstacle cells merged into rectangles), so what is drawn is
//! what was planned against.

use crate::footprint::{Capsule, footprint_into};
use crate::grid::Grid;
use crate::map::Map;
use crate::navigate::Navigated;
use nalgebra::SVector;
use serde_json::Value;
use shapeplan_core::ShapeAcceleratedSystem;
use shapeplan_core::error::ModelError;
use shapeplan_problem::{Planned, SystemChoice, SystemVisitor, registry};
// The registry's visit of a choice (a trait: the choice is a type below the systems).
use shapeplan_problem::Visit as _;
use shapeplan_report::doc::{MapDoc, ObstacleDoc};
use shapeplan_report::svg::{Stroke, Svg};
use shapeplan_report::{File, ReportError};
use std::collections::HashMap;
use thiserror::Error;

/// The figure's file.
pub const FIGURE: &str = "map.svg";
/// The obstacles' file, for the animated view.
pub const MAP: &str = "map.json";
/// Footprints drawn along the plan (evenly spaced in time, the first and last included).
pub const FOOTPRINTS: usize = 25;
/// Points of a drawn path at most (the plan's samples, every few).
pub const PATH_POINTS: usize = 600;
/// The margin round the map, px.
pub const PAD: f64 = 24.0;
/// The figure's width, px (the map's; the margin and captions add to it).
pub const WIDTH: f64 = 720.0;

/// Why a figure could not be made.
#[derive(Debug, Error)]
pub enum FigureError {
    /// The planned system could not be rebuilt to place its footprint.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// A file could not be made.
    #[error(transparent)]
    Report(#[from] ReportError),
}

/// A rectangle of obstacle cells of one height.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Block {
    /// Lower-left corner, m.
    pub min: [f64; 2],
    /// Upper-right corner, m.
    pub max: [f64; 2],
    /// The obstacle's height, m ([`crate::FULL_HEIGHT`], infinite: every part meets it).
    pub height: f32,
}

/// The obstacle cells of `grid` as rectangles: each row's runs of one height, merged with
/// the same run of the rows above. Every obstacle cell is in exactly one rectangle.
pub fn blocks(grid: &Grid) -> Vec<Block> {
    let (w, h, r, o) = (
        grid.width(),
        grid.height(),
        grid.resolution(),
        grid.origin(),
    );
    let block = |i0: usize, i1: usize, j0: usize, j1: usize, height: f32| Block {
        min: [o[0] + i0 as f64 * r, o[1] + j0 as f64 * r],
        max: [o[0] + i1 as f64 * r, o[1] + j1 as f64 * r],
        height,
    };
    let mut out = Vec::new();
    // Open rectangles: (first column, end column, height bits) → first row.
    let mut open: Vec<((usize, usize, u32), usize)> = Vec::new();
    for j in 0..=h {
        let mut runs: Vec<(usize, usize, u32)> = Vec::new();
        if j < h {
            let mut i = 0;
            while i < w {
                let v = grid.at(i, j);
                if v > 0.0 {
                    let i0 = i;
                    while i < w && grid.at(i, j) == v {
                        i += 1;
                    }
                    runs.push((i0, i, v.to_bits()));
                } else {
                    i += 1;
                }
            }
        }
        let continued: HashMap<(usize, usize, u32), ()> = runs.iter().map(|k| (*k, ())).collect();
        let mut still = Vec::new();
        for (key, j0) in open {
            if continued.contains_key(&key) {
                still.push((key, j0));
            } else {
                out.push(block(key.0, key.1, j0, j, f32::from_bits(key.2)));
            }
        }
        for key in runs {
            if !still.iter().any(|(k, _)| *k == key) {
                still.push((key, j));
            }
        }
        open = still;
    }
    out
}

/// `map.json`: the map's bounds, resolution, whether it is a line map, and its obstacles as
/// the rectangles of [`blocks`] (`height`: m, `null` for full height).
pub fn map_doc(map: &Map) -> MapDoc {
    let g = map.grid();
    MapDoc {
        bounds: [g.origin(), g.upper()],
        line: map.line().is_some(),
        obstacles: blocks(g)
            .iter()
            .map(|b| ObstacleDoc {
                height: b.height.is_finite().then_some(f64::from(b.height)),
                max: b.max,
                min: b.min,
            })
            .collect(),
        resolution: g.resolution(),
    }
}

/// [`map_doc`] as a JSON value.
pub fn map_json(map: &Map) -> Value {
    serde_json::to_value(map_doc(map)).unwrap_or(Value::Null)
}

/// The choice that rebuilds the planned system exactly (its preset and every parameter).
fn choice_of(planned: &Planned) -> Result<SystemChoice, ModelError> {
    let info = &planned.system;
    Ok(SystemChoice {
        entry: registry::find(info.name)?,
        preset: Some(info.preset.clone()),
        overrides: info
            .parameters
            .iter()
            .map(|(n, v)| (n.to_string(), *v))
            .collect(),
    })
}

/// The planned footprint at the plan samples `at`.
struct FootprintsAt<'a>(&'a Planned, &'a [usize]);

impl SystemVisitor for FootprintsAt<'_> {
    type Output = Vec<Vec<Capsule>>;
    fn visit<S, const NX: usize, const NS: usize, const N: usize>(self, sys: &S) -> Self::Output
    where
        S: ShapeAcceleratedSystem<NX, NS, N>,
    {
        let (plan, look) = (&self.0.plan, sys.appearance());
        self.1
            .iter()
            .map(|&k| {
                let q = SVector::<f64, N>::from_fn(|i, _| {
                    if i < NX {
                        plan.qx[(k, i)]
                    } else {
                        plan.qs[0][(k, i - NX)]
                    }
                });
                let mut caps = Vec::new();
                footprint_into(sys, &look, &q, &mut caps);
                caps
            })
            .collect()
    }
}

/// The planned footprint at `count` instants evenly spaced along the plan (the first and the
/// last sample included): each instant's time, s, and capsules.
pub fn footprints(planned: &Planned, count: usize) -> Result<Vec<(f64, Vec<Capsule>)>, ModelError> {
    let m = planned.plan.t.len();
    if m == 0 || count == 0 {
        return Ok(Vec::new());
    }
    let count = count.min(m);
    let at: Vec<usize> = (0..count)
        .map(|i| {
            if count == 1 {
                0
            } else {
                (i * (m - 1) + (count - 1) / 2) / (count - 1)
            }
        })
        .collect();
    let caps = choice_of(planned)?.visit(FootprintsAt(planned, &at))?;
    Ok(at.iter().map(|&k| planned.plan.t[k]).zip(caps).collect())
}

/// The fill of an obstacle of `height` among the map's finite heights `levels` (ascending):
/// full height darkest, lower obstacles lighter.
fn shade(height: f32, levels: &[f32]) -> String {
    let grey = if !height.is_finite() {
        0x4d
    } else {
        let (lo, hi) = (levels[0], levels[levels.len() - 1]);
        let t = if hi > lo {
            f64::from((height - lo) / (hi - lo))
        } else {
            1.0
        };
        (0xc8 as f64 - t * (0xc8 - 0x8c) as f64).round() as u32
    };
    format!("#{grey:02x}{grey:02x}{grey:02x}")
}

/// `map.svg`: the map's obstacles by height, the desired and planned paths and the planned
/// footprint at [`FOOTPRINTS`] instants, with captions saying what is what.
pub fn svg(n: &Navigated, map: &Map) -> Result<String, FigureError> {
    let g = map.grid();
    let bounds = [g.origin(), g.upper()];
    let mut s = Svg::new(bounds, WIDTH, PAD);
    let blocks = blocks(g);
    let mut levels: Vec<f32> = blocks
        .iter()
        .map(|b| b.height)
        .filter(|h| h.is_finite())
        .collect();
    levels.sort_by(f32::total_cmp);
    levels.dedup();
    for b in &blocks {
        s.rect(b.min, b.max, &shade(b.height, &levels), None);
    }
    // The map's edge is a wall.
    s.polyline(
        &[
            bounds[0],
            [bounds[1][0], bounds[0][1]],
            bounds[1],
            [bounds[0][0], bounds[1][1]],
            bounds[0],
        ],
        &Stroke::solid("#4d4d4d", 2.0),
    );
    let prints = footprints(&n.planned, FOOTPRINTS)?;
    for (_, caps) in &prints {
        for c in caps {
            s.capsule(c.a, c.b, c.radius, "#ff7f0e", 0.4);
        }
    }
    let plan = &n.planned.plan;
    let xy = |w: &nalgebra::DMatrix<f64>, k: usize| {
        [w[(k, 0)], if w.ncols() > 1 { w[(k, 1)] } else { 0.0 }]
    };
    // At most PATH_POINTS points a path (every few samples, the last included).
    let m = plan.t.len();
    let stride = m.div_ceil(PATH_POINTS).max(1);
    let ks: Vec<usize> = (0..m)
        .step_by(stride)
        .chain((m > 0 && !(m - 1).is_multiple_of(stride)).then(|| m - 1))
        .collect();
    let desired: Vec<[f64; 2]> = ks.iter().map(|&k| xy(&plan.world_desired, k)).collect();
    let planned: Vec<[f64; 2]> = ks.iter().map(|&k| xy(&plan.world, k)).collect();
    s.polyline(&desired, &Stroke::dashed("#555555", 1.5, [6.0, 4.0]));
    s.polyline(&planned, &Stroke::solid("#1f77b4", 2.0));
    for p in &n.route.points {
        s.circle(*p, 3.0 / s.scale(), "#2ca02c", 1.0, None);
    }
    if let (Some(a), Some(b)) = (n.route.points.first(), n.route.points.last()) {
        let (ra, rb) = (6.0 / s.scale(), 5.0 / s.scale());
        s.circle(*a, ra, "#2ca02c", 1.0, None);
        s.circle(*b, rb, "#d62728", 1.0, None);
    }
    let every = match prints.as_slice() {
        [(t0, _), (t1, _), ..] => t1 - t0,
        _ => 0.0,
    };
    let heights = if levels.is_empty() {
        "full height".to_string()
    } else {
        let l: Vec<String> = levels.iter().map(|h| format!("{h:.2} m")).collect();
        format!("full height darkest, lower ones lighter ({})", l.join(", "))
    };
    let lines = [
        format!(
            "{}: a route of {} legs, {:.2} m, in {:.2} s ({:.3} × the linear region's timing);",
            n.planned.system.name,
            n.route.points.len().saturating_sub(1),
            n.route.length(),
            n.planned.desired.duration(),
            n.scale,
        ),
        format!(
            "the planned footprint clears the obstacles by {:.3} m (margin {:.3} m).",
            n.min_clearance(),
            n.margin
        ),
        "grey dashed: the desired path, the route (dots: its vertices; start green, end red);"
            .to_string(),
        format!("blue: the planned path; orange: the planned footprint every {every:.2} s;"),
        format!("obstacles: {heights}."),
    ];
    for (k, l) in lines.iter().enumerate() {
        s.caption(l, if k < 2 { 13.0 } else { 12.0 });
    }
    Ok(s.finish())
}

/// The figure and the obstacles' file of a navigation on `map`.
pub fn files(n: &Navigated, map: &Map) -> Result<Vec<File>, FigureError> {
    Ok(vec![
        File::new(FIGURE, svg(n, map)?),
        File::json(MAP, &map_doc(map))?,
    ])
}
