//! One grid point's outcome, and the one table of its columns: the CSV, the JSON rows and
//! the Python package's per-column arrays are all made from [`COLUMNS`].

use crate::sweep::Sweep;
use serde_json::{Value as Json, json};

/// One grid point's outcome (a row of `sweep.csv`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PointRow {
    /// The varied settings' values at this point, as written.
    pub settings: Vec<String>,
    /// The system planned on.
    pub system: String,
    /// The desired motion's duration, s.
    pub duration: Option<f64>,
    /// Its start-to-end distance, m.
    pub distance: Option<f64>,
    /// `converged`, `max_iterations`, `failed`, or `error` when no plan was made.
    pub status: String,
    /// Why no plan was made (empty otherwise).
    pub error: String,
    /// Iterations.
    pub iterations: Option<u64>,
    /// The objective J.
    pub j: Option<f64>,
    /// World-position RMSE, m.
    pub rmse_world: Option<f64>,
    /// r_w·θ RMSE, m.
    pub rmse_theta: Option<f64>,
    /// Largest body (unactuated shape) angle, degrees.
    pub peak_lean_deg: Option<f64>,
    /// Largest arm (actuated shape) angle, degrees; none without arms.
    pub peak_arm_deg: Option<f64>,
    /// Largest planned acceleration, m/s².
    pub peak_acceleration: Option<f64>,
    /// Whether the plan is executable.
    pub feasible: Option<bool>,
    /// Planning time, s (measured: differs on every run).
    pub wall_time_s: Option<f64>,
}

/// `e` and its causes, as one line (`outer: inner`).
fn chain(e: &dyn std::error::Error) -> String {
    let mut s = e.to_string();
    let mut cause = e.source();
    while let Some(c) = cause {
        s.push_str(": ");
        s.push_str(&c.to_string());
        cause = c.source();
    }
    s
}

impl PointRow {
    /// Plans grid point `g` of `sweep`; every failure becomes the row's error.
    pub fn of(sweep: &Sweep, g: &[usize]) -> PointRow {
        let mut row = PointRow {
            settings: sweep.point(g).iter().map(|v| v.to_string()).collect(),
            system: sweep.base.system.entry.name.to_string(),
            ..PointRow::default()
        };
        let fail = |mut row: PointRow, e: String| {
            row.status = "error".into();
            row.error = e;
            row
        };
        let problem = match sweep.problem(g) {
            Ok(p) => p,
            Err(e) => return fail(row, e),
        };
        row.system = problem.system.entry.name.to_string();
        if let Ok(desired) = problem.desired() {
            let dur = desired.duration();
            row.duration = Some(dur);
            row.distance = Some((desired.eval(dur).d[0] - desired.eval(0.0).d[0]).norm());
        }
        let planned = match problem.plan() {
            Ok(p) => p,
            Err(e) => return fail(row, chain(&e)),
        };
        let plan = &planned.plan;
        let peak = |actuated: bool| {
            planned
                .system
                .shape_sets
                .iter()
                .filter(|s| s.actuated == actuated)
                .flat_map(|s| s.indices.iter())
                .map(|&i| plan.peak_shape[i].to_degrees())
                .reduce(f64::max)
        };
        row.status = plan.status.as_str().into();
        row.iterations = Some(plan.iterations);
        row.j = Some(plan.j);
        row.rmse_world = Some(plan.rmse_world);
        row.rmse_theta = Some(plan.rmse_theta);
        row.peak_lean_deg = peak(false);
        row.peak_arm_deg = peak(true);
        row.peak_acceleration = plan.peak_acceleration.iter().copied().reduce(f64::max);
        row.feasible = Some(plan.feasible);
        row.wall_time_s = Some(plan.wall_time.as_secs_f64());
        row
    }
}

/// How a column reads its value from a [`PointRow`] (`None`: an empty cell, JSON null).
#[derive(Clone, Copy, Debug)]
pub enum Column {
    /// A name or free text.
    Text(fn(&PointRow) -> Option<&str>),
    /// A number.
    Number(fn(&PointRow) -> Option<f64>),
    /// A count.
    Whole(fn(&PointRow) -> Option<u64>),
    /// Yes or no.
    Flag(fn(&PointRow) -> Option<bool>),
}

/// The columns of a row after the varied settings' (`vary_<setting>`), in order.
pub const COLUMNS: [(&str, Column); 14] = [
    ("system", Column::Text(|r| Some(&r.system))),
    ("duration_s", Column::Number(|r| r.duration)),
    ("distance_m", Column::Number(|r| r.distance)),
    ("status", Column::Text(|r| Some(&r.status))),
    (
        "error",
        Column::Text(|r| (!r.error.is_empty()).then_some(&r.error)),
    ),
    ("iterations", Column::Whole(|r| r.iterations)),
    ("j", Column::Number(|r| r.j)),
    ("rmse_world_m", Column::Number(|r| r.rmse_world)),
    ("rmse_theta_m", Column::Number(|r| r.rmse_theta)),
    ("peak_lean_deg", Column::Number(|r| r.peak_lean_deg)),
    ("peak_arm_deg", Column::Number(|r| r.peak_arm_deg)),
    (
        "peak_acceleration_mps2",
        Column::Number(|r| r.peak_acceleration),
    ),
    ("feasible", Column::Flag(|r| r.feasible)),
    ("wall_time_s", Column::Number(|r| r.wall_time_s)),
];

impl Column {
    /// The CSV cell (RFC 4180 quoting for text).
    pub fn cell(&self, r: &PointRow) -> String {
        let plain = |v: Option<String>| v.unwrap_or_default();
        match self {
            Column::Text(f) => f(r).map_or_else(String::new, quote),
            Column::Number(f) => plain(f(r).map(|v| v.to_string())),
            Column::Whole(f) => plain(f(r).map(|v| v.to_string())),
            Column::Flag(f) => plain(f(r).map(|v| v.to_string())),
        }
    }

    /// The JSON value.
    pub fn json(&self, r: &PointRow) -> Json {
        match self {
            Column::Text(f) => json!(f(r)),
            Column::Number(f) => json!(f(r)),
            Column::Whole(f) => json!(f(r)),
            Column::Flag(f) => json!(f(r)),
        }
    }
}

/// RFC 4180 quoting for a free-text cell.
fn quote(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

impl Sweep {
    /// The header of `sweep.csv`: `vary_<setting>` per varied setting, then [`COLUMNS`].
    pub fn header(&self) -> Vec<String> {
        self.axes
            .iter()
            .map(|a| format!("vary_{}", a.setting.name()))
            .chain(COLUMNS.iter().map(|(n, _)| n.to_string()))
            .collect()
    }

    /// `sweep.csv`.
    pub fn csv(&self, rows: &[PointRow]) -> String {
        let mut out = self.header().join(",");
        out.push('\n');
        for r in rows {
            let cells: Vec<String> = r
                .settings
                .iter()
                .map(|s| quote(s))
                .chain(COLUMNS.iter().map(|(_, c)| c.cell(r)))
                .collect();
            out.push_str(&cells.join(","));
            out.push('\n');
        }
        out
    }

    /// What `shapeplan sweep --json` prints: the varied settings and one object per row.
    pub fn json(&self, rows: &[PointRow]) -> Json {
        json!({
            "vary": self.axes.iter().map(|a| a.setting.name()).collect::<Vec<_>>(),
            "rows": rows.iter().map(|r| {
                let mut o = serde_json::Map::new();
                o.insert("settings".into(), json!(r.settings));
                for (name, c) in &COLUMNS {
                    o.insert(name.to_string(), c.json(r));
                }
                Json::Object(o)
            }).collect::<Vec<_>>(),
        })
    }
}
