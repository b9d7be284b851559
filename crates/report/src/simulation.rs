//! A closed-loop simulation as files: `signals.csv` (every signal, one row per control tick),
//! the SVG charts (position, planned shapes, compensation, shape tracking) and the summary
//! JSON (`simulate --json`).

use crate::csv::Writer;
use crate::doc::SimulationSummary;
use crate::table::AXES;
use crate::{File, ReportError};
use nalgebra::DMatrix;
use serde_json::{Value, json};
use shapeplan_plot::{Chart, Series};
use shapeplan_results::{Simulated, SystemInfo};
use shapeplan_sim::SimStatus;

/// What a simulation is compared with: a figure of the paper, or nothing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reference {
    /// The paper's figure, `-` if none.
    pub figure: &'static str,
    /// The RMSE the paper reports, m, where it does.
    pub rmse_m: Option<f64>,
    /// The paper's other figures, as text.
    pub note: &'static str,
}

impl Reference {
    /// A problem of the user's own: nothing in the paper to compare with.
    pub const NONE: Reference = Reference {
        figure: "-",
        rmse_m: None,
        note: "no paper figure (a scenario file's own problem)",
    };
}

/// The column names of [`signals`]: `t`; per world axis desired, planned, simulated; per
/// coordinate its value, rate and plan; per shape the raw and applied compensation and the
/// desired shape; per input its torque; `saturated` ([`signal_columns`] of the run's system).
pub fn columns(s: &Simulated) -> Vec<String> {
    signal_columns(&s.system, s.signals.world.ncols())
}

/// The header of `signals.csv` for `system` with `world_axes` world axes: the writer and
/// `animate`'s reader both name the columns through this.
pub fn signal_columns(system: &SystemInfo, world_axes: usize) -> Vec<String> {
    let names: Vec<&str> = system.coordinates.iter().map(|c| c.name).collect();
    let mut columns = vec!["t".to_string()];
    for a in AXES.iter().take(world_axes) {
        columns.push(format!("{a}_desired"));
        columns.push(format!("{a}_planned"));
        columns.push(format!("{a}_sim"));
    }
    for n in &names {
        columns.push(n.to_string());
        columns.push(format!("{n}_dot"));
        columns.push(format!("{n}_planned"));
    }
    for n in system.shapes() {
        columns.push(format!("{n}_comp_raw"));
        columns.push(format!("{n}_comp"));
        columns.push(format!("{n}_desired"));
    }
    for n in system.inputs() {
        columns.push(format!("tau_{n}"));
    }
    columns.push("saturated".into());
    columns
}

/// Every signal, one row per control tick, in the order of [`columns`].
pub fn signals(s: &Simulated) -> Vec<Vec<f64>> {
    let g = &s.signals;
    (0..g.t.len())
        .map(|k| {
            let mut row = vec![g.t[k]];
            for i in 0..g.world.ncols() {
                row.extend([
                    g.world_desired[(k, i)],
                    g.world_planned[(k, i)],
                    g.world[(k, i)],
                ]);
            }
            for i in 0..g.q.ncols() {
                row.extend([g.q[(k, i)], g.qd[(k, i)], g.q_planned[(k, i)]]);
            }
            for i in 0..g.qs_c.ncols() {
                row.extend([g.qs_c_raw[(k, i)], g.qs_c[(k, i)], g.qs_d[(k, i)]]);
            }
            row.extend(g.tau.row(k).iter().copied());
            row.push(if g.saturated[k] { 1.0 } else { 0.0 });
            row
        })
        .collect()
}

/// `signals.csv`, every `stride`-th tick (≥ 1), values as `%.6e`.
pub fn signals_csv(s: &Simulated, stride: usize) -> File {
    let head = columns(s);
    let rows = signals(s);
    let mut csv = Writer::new(&head).reserve(rows.len() / stride.max(1) + 1, 14 * head.len());
    for r in rows.iter().step_by(stride.max(1)) {
        csv.row(r.iter().map(|v| format!("{v:.6e}")));
    }
    File::new("signals.csv", csv.finish())
}

/// The charts, titled with `name` (the scenario's): `position.svg` and, when a shape moves
/// (planned or compensated), `shapes.svg`, `compensation.svg` and `tracking.svg` (up to six
/// shapes each). At most ~1000 points per line keep the SVGs small; the CSV keeps every tick.
pub fn charts(s: &Simulated, name: &str) -> Vec<(String, Chart)> {
    let g = &s.signals;
    let (m, nx) = (g.t.len(), g.world.ncols());
    let shapes = s.system.shapes();
    let stride = m.div_ceil(1000).max(1);
    let t: Vec<f64> = g.t.iter().step_by(stride).copied().collect();
    let col = |f: &dyn Fn(usize) -> f64| -> Vec<f64> { (0..m).step_by(stride).map(f).collect() };
    let deg = |x: &DMatrix<f64>, c: usize| col(&|k| x[(k, c)].to_degrees());
    let mut pos = Vec::new();
    for (i, axis) in AXES.iter().enumerate().take(nx) {
        pos.push(Series::new(
            &format!("{axis} desired"),
            &t,
            &col(&|k| g.world_desired[(k, i)]),
        ));
        pos.push(Series::new(
            &format!("{axis} planned"),
            &t,
            &col(&|k| g.world_planned[(k, i)]),
        ));
        pos.push(Series::new(
            &format!("{axis} simulated"),
            &t,
            &col(&|k| g.world[(k, i)]),
        ));
    }
    let moving: Vec<usize> = (0..shapes.len())
        .filter(|&i| {
            (0..m).any(|k| g.q_planned[(k, nx + i)].abs() > 1e-5 || g.qs_c[(k, i)].abs() > 1e-5)
        })
        .collect();
    let (mut planned, mut comp, mut err) = (Vec::new(), Vec::new(), Vec::new());
    for &i in moving.iter().take(6) {
        planned.push(Series::new(
            &format!("{} planned", shapes[i]),
            &t,
            &deg(&g.q_planned, nx + i),
        ));
        comp.push(Series::new(
            &format!("{} compensation", shapes[i]),
            &t,
            &deg(&g.qs_c, i),
        ));
        err.push(Series::new(
            &format!("{} desired - actual", shapes[i]),
            &t,
            &col(&|k| (g.qs_d[(k, i)] - g.q[(k, nx + i)]).to_degrees()),
        ));
    }
    let chart = |file: &str, title: String, y: &str, series: Vec<Series>| {
        (
            file.to_string(),
            Chart {
                title,
                x_label: "t (s)".into(),
                y_label: y.into(),
                series,
            },
        )
    };
    let mut charts = vec![chart(
        "position.svg",
        format!("{name}: ball position, desired / planned / simulated"),
        "position (m)",
        pos,
    )];
    if !planned.is_empty() {
        charts.push(chart(
            "shapes.svg",
            format!("{name}: planned shapes"),
            "angle (deg)",
            planned,
        ));
        charts.push(chart(
            "compensation.svg",
            format!("{name}: compensation shapes q_s^c"),
            "angle (deg)",
            comp,
        ));
        charts.push(chart(
            "tracking.svg",
            format!("{name}: shape tracking error q_s^d - q_s"),
            "angle (deg)",
            err,
        ));
    }
    charts
}

/// `signals.csv` (every `stride`-th tick) and the charts, titled with `name`.
pub fn files(s: &Simulated, name: &str, stride: usize) -> Result<Vec<File>, ReportError> {
    let mut out = vec![signals_csv(s, stride)];
    for (file, chart) in charts(s, name) {
        out.push(File::new(file, chart.to_svg()?));
    }
    Ok(out)
}

/// A run that completed is *degraded* when more than this share of its replans failed: it
/// tracked stale plans most of the time (docs/replanning.md), so its "completed" would
/// overstate it.
pub const DEGRADED_SHARE: f64 = 0.5;

/// Whether `s` replanned and more than [`DEGRADED_SHARE`] of its replans failed.
pub fn degraded(s: &Simulated) -> bool {
    s.metrics
        .replan
        .as_ref()
        .is_some_and(|r| degraded_share(r.replans, r.failures))
}

/// Whether `failures` of `replans` is beyond [`DEGRADED_SHARE`] (never without replans).
///
/// ```
/// use shapeplan_report::simulation::degraded_share;
/// assert!(!degraded_share(0, 0));
/// assert!(!degraded_share(300, 150)); // half: still tracking fresh plans half the time
/// assert!(degraded_share(300, 151));
/// assert!(degraded_share(300, 300)); // every replan failed (a run that is not replanning)
/// ```
pub fn degraded_share(replans: usize, failures: usize) -> bool {
    replans > 0 && failures as f64 > DEGRADED_SHARE * replans as f64
}

/// The status as JSON: `{"status": "completed"}`, with `t` and `lean_deg` for a fall, `t`
/// and `reason` for a failure.
pub fn status_json(status: &SimStatus) -> Value {
    match status {
        SimStatus::Completed => json!({"status": "completed"}),
        SimStatus::Fell { t, lean_deg } => json!({"status": "fell", "t": t, "lean_deg": lean_deg}),
        SimStatus::Failed { t, reason } => json!({"status": "failed", "t": t, "reason": reason}),
    }
}

/// The summary (what `simulate --json` prints and `summary.json` holds) of a run called
/// `name`, next to what the paper reports.
pub fn summary(s: &Simulated, name: &str, paper: &Reference) -> Value {
    let mut doc = summary_without_replan(s, name, paper);
    // A completed run whose replans mostly failed is reported as degraded, not completed.
    if matches!(s.status, SimStatus::Completed) && degraded(s) {
        doc["outcome"] = json!({"status": "degraded", "degraded_share": DEGRADED_SHARE});
    }
    // Only runs that replanned carry the section, so the other summaries stay as they were.
    if let Some(r) = &s.metrics.replan {
        doc["replan"] = json!({
            "replans": r.replans,
            "deadline_misses": r.deadline_misses,
            "failures": r.failures,
            "out_of_range": r.out_of_range,
            "time_median_s": r.time_quantile(0.5),
            "time_p95_s": r.time_quantile(0.95),
            "time_max_s": r.time_quantile(1.0),
        });
    }
    // A rate chosen from the model because the default one is unstable (docs/simulation.md,
    // "Checked before they run"); runs at their own rate carry no section.
    if let Some(r) = &s.rate {
        doc["control_rate"] = json!({
            "control_hz": r.control_hz,
            "default_hz": r.default_hz,
            "default_radius": r.default_radius,
            "radius": r.radius,
        });
    }
    doc
}

/// A [`Tracking`](shapeplan_results::simulation::Tracking) as summary.json has it.
fn tracking(t: &shapeplan_results::simulation::Tracking) -> Value {
    json!({"rmse_m": t.rmse, "max_m": t.max, "final_m": t.last})
}

fn summary_without_replan(s: &Simulated, name: &str, paper: &Reference) -> Value {
    serde_json::to_value(summary_doc(s, name, paper)).unwrap_or(Value::Null)
}

/// The typed summary of a run called `name` (without its replanning section).
pub fn summary_doc(s: &Simulated, name: &str, paper: &Reference) -> SimulationSummary {
    let m = &s.metrics;
    let strings = |v: Vec<&str>| v.into_iter().map(str::to_string).collect::<Vec<_>>();
    SimulationSummary {
        scenario: name.to_string(),
        system: s.system.name.to_string(),
        preset: Some(s.system.preset.clone()),
        outcome: status_json(&s.status),
        plan: json!({"status": s.plan.status, "rmse_vs_desired_m": s.plan.rmse}),
        rmse_world_m: m.rmse_world,
        vs_desired: tracking(&s.vs_desired),
        vs_first_plan: s.vs_first_plan.as_ref().map(tracking),
        max_error_m: m.max_error,
        final_error_m: m.final_error,
        max_excursion_m: s.max_excursion(),
        max_lean_deg: m.max_lean_deg,
        mean_lean_deg: s.mean_lean_deg.clone(),
        shapes: strings(s.system.shapes()),
        peak_planned_deg: s.plan.peak_deg.clone(),
        peak_shape_deg: s.peak_shape_deg(),
        shape_bound_deg: s.plan.bound_deg.clone(),
        peak_compensation_deg: m.peak_compensation_deg.clone(),
        peak_shape_error_deg: m.peak_shape_error_deg.clone(),
        inputs: strings(s.system.inputs()),
        peak_torque_nm: m.peak_torque.clone(),
        saturated_ticks: m.saturated_ticks as u64,
        ticks: m.ticks as u64,
        paper: json!({"figure": paper.figure, "rmse_m": paper.rmse_m, "note": paper.note}),
        replan: None,
    }
}
