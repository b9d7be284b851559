//! `shapeplan sweep`: plans over a grid of one or two settings, in parallel, into a CSV table
//! and a figure (docs/sweeps.md).

use crate::args::{ProblemArgs, parse_vector};
use anyhow::Result;
use rayon::prelude::*;
use serde_json::{Value, json};
use shapeplan_core::{Contributions, ModelError};
use shapeplan_planner::LinearLimits;
use shapeplan_plot::{Chart, Figure, HLine, LegendPosition, Series, Style};
use shapeplan_problem::{Entry, Problem, TrajectorySpec, registry};
use std::io::Write as _;
use std::path::PathBuf;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Arguments of `shapeplan sweep`.
#[derive(clap::Args)]
pub struct SweepArgs {
    /// The base problem; each grid point changes the varied settings only.
    #[command(flatten)]
    pub problem: ProblemArgs,
    /// A setting and its grid, `SETTING=A:B:N` (N values from A to B) or `SETTING=v1,v2,..`;
    /// given once or twice (the second gives one line per value in the figure). Settings:
    /// `duration` (s), `distance` (m, along --from → --to, default the x axis), `body-share`
    /// (the body's contribution ratio, the rest split evenly over the other shape sets),
    /// `system` (names, comma-separated) or a parameter name of the system (as for --set).
    #[arg(long = "vary", value_name = "SETTING=GRID", required = true)]
    pub vary: Vec<String>,
    /// Folder for sweep.csv and sweep.svg. Default `out/`.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print the rows as JSON to stdout (no progress, no table).
    #[arg(long)]
    pub json: bool,
}

/// What a setting changes.
#[derive(Clone, Debug, PartialEq)]
enum Setting {
    Duration,
    Distance,
    BodyShare,
    System,
    Parameter(String),
}

impl Setting {
    fn name(&self) -> &str {
        match self {
            Setting::Duration => "duration",
            Setting::Distance => "distance",
            Setting::BodyShare => "body-share",
            Setting::System => "system",
            Setting::Parameter(p) => p,
        }
    }

    fn axis_label(&self) -> String {
        match self {
            Setting::Duration => "duration of the move (s)".into(),
            Setting::Distance => "distance of the move (m)".into(),
            Setting::BodyShare => "body share of the motion (contribution ratio)".into(),
            Setting::System => "system".into(),
            Setting::Parameter(p) => format!("parameter {p}"),
        }
    }
}

/// One value of a setting.
#[derive(Clone, Debug)]
enum Value1 {
    Number(f64),
    System(&'static Entry),
}

impl std::fmt::Display for Value1 {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Value1::Number(v) => write!(f, "{v}"),
            Value1::System(e) => f.write_str(e.name),
        }
    }
}

/// A varied setting and its grid.
#[derive(Clone, Debug)]
struct Axis {
    setting: Setting,
    values: Vec<Value1>,
}

fn bad(field: &str, reason: String) -> anyhow::Error {
    ModelError::Parse {
        field: field.to_string(),
        reason,
    }
    .into()
}

/// Parses `SETTING=GRID`. `systems` are the systems the sweep plans on (to check parameter
/// names).
fn parse_axis(text: &str, systems: &[&'static Entry]) -> Result<Axis> {
    let field = format!("--vary {text}");
    let (name, grid) = text
        .split_once('=')
        .ok_or_else(|| bad(&field, "expected SETTING=A:B:N or SETTING=v1,v2,..".into()))?;
    let (name, grid) = (name.trim(), grid.trim());
    let setting = match name {
        "duration" => Setting::Duration,
        "distance" => Setting::Distance,
        "body-share" => Setting::BodyShare,
        "system" => Setting::System,
        p => {
            if systems.iter().all(|e| e.has_parameter(p)) {
                Setting::Parameter(p.to_string())
            } else {
                let names: Vec<&str> = systems.iter().map(|e| e.name).collect();
                let params: Vec<&str> = systems
                    .iter()
                    .flat_map(|e| e.params.iter().map(|spec| spec.name))
                    .collect();
                return Err(bad(
                    &field,
                    format!(
                        "unknown setting `{p}`; allowed: duration, distance, body-share, system, or a parameter of {} ({})",
                        names.join(", "),
                        params.join(", ")
                    ),
                ));
            }
        }
    };
    if grid.is_empty() {
        return Err(bad(&field, "empty grid".into()));
    }
    let values = if setting == Setting::System {
        grid.split(',')
            .map(|s| {
                let e = registry::find(s.trim()).map_err(|e| bad(&field, e.to_string()))?;
                Ok(Value1::System(e))
            })
            .collect::<Result<Vec<_>>>()?
    } else if let [a, b, n] = grid.split(':').collect::<Vec<_>>()[..] {
        let ends = parse_vector(&field, &format!("{a},{b}"))?;
        let n: usize = n
            .trim()
            .parse()
            .map_err(|_| bad(&field, format!("`{n}` is not a count of grid points")))?;
        // The cap before the grid is allocated (`A:B:18446744073709551615` would overflow).
        shapeplan_problem::limits::check_named(
            &field,
            n as u64,
            shapeplan_problem::limits::current().sweep_points as u64,
            "sweep-points",
        )?;
        match n {
            0 => return Err(bad(&field, "empty grid (0 points)".into())),
            1 => vec![Value1::Number(ends[0])],
            _ => (0..n)
                .map(|i| Value1::Number(ends[0] + (ends[1] - ends[0]) * i as f64 / (n - 1) as f64))
                .collect(),
        }
    } else if grid.contains(':') {
        return Err(bad(&field, format!("`{grid}`: a range is A:B:N")));
    } else {
        parse_vector(&field, grid)?
            .into_iter()
            .map(Value1::Number)
            .collect()
    };
    // A value listed twice would plan one point twice and draw it as two: an error.
    for (i, v) in values.iter().enumerate() {
        if values[..i].iter().any(|w| same_value(w, v)) {
            return Err(bad(&field, format!("`{v}` is given more than once")));
        }
    }
    Ok(Axis { setting, values })
}

/// Whether two grid values are the same point.
fn same_value(a: &Value1, b: &Value1) -> bool {
    match (a, b) {
        (Value1::Number(x), Value1::Number(y)) => x == y,
        (Value1::System(x), Value1::System(y)) => x.name == y.name,
        _ => false,
    }
}

/// One grid point's outcome (a CSV row).
#[derive(Clone, Debug, Default)]
struct Row {
    settings: Vec<String>,
    system: String,
    duration: Option<f64>,
    distance: Option<f64>,
    status: String,
    error: String,
    iterations: Option<u64>,
    j: Option<f64>,
    rmse_world: Option<f64>,
    rmse_theta: Option<f64>,
    peak_lean_deg: Option<f64>,
    peak_arm_deg: Option<f64>,
    peak_acceleration: Option<f64>,
    feasible: Option<bool>,
    wall_time_s: Option<f64>,
}

/// The problem at one grid point: `base` with the varied settings set, as typed fields.
fn point_problem(base: &Problem, axes: &[Axis], point: &[&Value1]) -> Result<Problem> {
    let mut p = base.clone();
    for (axis, v) in axes.iter().zip(point) {
        match (&axis.setting, v) {
            (Setting::System, Value1::System(e)) => p.system.entry = e,
            (Setting::Duration, Value1::Number(x)) => p.trajectory.set_duration(*x)?,
            (Setting::Parameter(name), Value1::Number(x)) => {
                p.system.overrides.push((name.clone(), *x));
            }
            _ => {}
        }
    }
    for (axis, v) in axes.iter().zip(point) {
        match (&axis.setting, v) {
            (Setting::Distance, Value1::Number(d)) => {
                if let TrajectorySpec::Line { from, to, .. } = &mut p.trajectory {
                    let f = from
                        .as_deref()
                        .map_or([0.0, 0.0], |f| [f[0], f.get(1).copied().unwrap_or(0.0)]);
                    let (dx, dy) = (to[0] - f[0], to.get(1).copied().unwrap_or(0.0) - f[1]);
                    let len = dx.hypot(dy);
                    let (ux, uy) = if len > 0.0 {
                        (dx / len, dy / len)
                    } else {
                        (1.0, 0.0)
                    };
                    *to = vec![f[0] + d * ux, f[1] + d * uy];
                }
            }
            (Setting::BodyShare, Value1::Number(s)) => {
                let info = p.system.info()?;
                let others: Vec<&str> = info
                    .shape_sets
                    .iter()
                    .map(|s| s.name)
                    .filter(|n| *n != "body")
                    .collect();
                let mut pairs = vec![("body".to_string(), *s)];
                for o in &others {
                    pairs.push((o.to_string(), (1.0 - s) / others.len() as f64));
                }
                p.planner =
                    std::mem::take(&mut p.planner).with_contributions(Contributions::new(pairs));
            }
            _ => {}
        }
    }
    Ok(p)
}

/// Plans one grid point; every failure becomes the row's error.
fn run_point(base: &Problem, axes: &[Axis], point: &[&Value1]) -> Row {
    let mut row = Row {
        settings: point.iter().map(|v| v.to_string()).collect(),
        system: base.system.entry.name.to_string(),
        ..Row::default()
    };
    let fail = |mut row: Row, e: anyhow::Error| {
        row.status = "error".into();
        row.error = format!("{e:#}");
        row
    };
    let problem = match point_problem(base, axes, point) {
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
        Err(e) => return fail(row, e.into()),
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

fn cell<T: std::fmt::Display>(v: &Option<T>) -> String {
    v.as_ref().map_or_else(String::new, |v| v.to_string())
}

/// RFC 4180 quoting for a free-text cell.
fn quote(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

const COLUMNS: [&str; 14] = [
    "system",
    "duration_s",
    "distance_m",
    "status",
    "error",
    "iterations",
    "j",
    "rmse_world_m",
    "rmse_theta_m",
    "peak_lean_deg",
    "peak_arm_deg",
    "peak_acceleration_mps2",
    "feasible",
    "wall_time_s",
];

fn to_csv(axes: &[Axis], rows: &[Row]) -> String {
    let mut head: Vec<String> = axes
        .iter()
        .map(|a| format!("vary_{}", a.setting.name()))
        .collect();
    head.extend(COLUMNS.iter().map(|c| c.to_string()));
    let mut out = head.join(",");
    out.push('\n');
    for r in rows {
        let mut cells: Vec<String> = r.settings.iter().map(|s| quote(s)).collect();
        cells.extend([
            quote(&r.system),
            cell(&r.duration),
            cell(&r.distance),
            r.status.clone(),
            quote(&r.error),
            cell(&r.iterations),
            cell(&r.j),
            cell(&r.rmse_world),
            cell(&r.rmse_theta),
            cell(&r.peak_lean_deg),
            cell(&r.peak_arm_deg),
            cell(&r.peak_acceleration),
            cell(&r.feasible),
            cell(&r.wall_time_s),
        ]);
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    out
}

fn to_json(axes: &[Axis], rows: &[Row]) -> Value {
    json!({
        "vary": axes.iter().map(|a| a.setting.name()).collect::<Vec<_>>(),
        "rows": rows.iter().map(|r| json!({
            "settings": r.settings,
            "system": r.system,
            "duration_s": r.duration,
            "distance_m": r.distance,
            "status": r.status,
            "error": if r.error.is_empty() { Value::Null } else { json!(r.error) },
            "iterations": r.iterations,
            "j": r.j,
            "rmse_world_m": r.rmse_world,
            "rmse_theta_m": r.rmse_theta,
            "peak_lean_deg": r.peak_lean_deg,
            "peak_arm_deg": r.peak_arm_deg,
            "peak_acceleration_mps2": r.peak_acceleration,
            "feasible": r.feasible,
            "wall_time_s": r.wall_time_s,
        })).collect::<Vec<_>>(),
    })
}

/// The sweep figure: world RMSE and peak lean against the numeric setting, one line per value
/// of the other setting. `None` when no setting is numeric or no point planned.
fn figure(axes: &[Axis], grid: &[Vec<usize>], rows: &[Row]) -> Option<Figure> {
    // The x axis is the first numeric setting; the other (if any) gives the lines.
    let xa = axes.iter().position(|a| a.setting != Setting::System)?;
    let la = (0..axes.len()).find(|&i| i != xa);
    let nlines = la.map_or(1, |l| axes[l].values.len());
    let mut rmse = Vec::new();
    let mut lean = Vec::new();
    for line in 0..nlines {
        let (mut xs, mut r, mut l) = (Vec::new(), Vec::new(), Vec::new());
        for (g, row) in grid.iter().zip(rows) {
            if la.is_some_and(|la| g[la] != line) {
                continue;
            }
            if let (Value1::Number(x), Some(e), Some(p)) =
                (&axes[xa].values[g[xa]], row.rmse_world, row.peak_lean_deg)
            {
                xs.push(*x);
                r.push(e * 100.0);
                l.push(p);
            }
        }
        if xs.is_empty() {
            continue;
        }
        let name = match la {
            Some(la) if axes[la].setting == Setting::System => axes[la].values[line].to_string(),
            Some(la) => format!("{} = {}", axes[la].setting.name(), axes[la].values[line]),
            None => rows[0].system.clone(),
        };
        rmse.push(Series::new(&name, &xs, &r));
        lean.push(Series::new(&name, &xs, &l));
    }
    if rmse.is_empty() {
        return None;
    }
    let failed = rows.iter().filter(|r| r.rmse_world.is_none()).count();
    let note = if failed > 0 {
        format!(
            " ({failed} of {} grid points not planned: see sweep.csv)",
            rows.len()
        )
    } else {
        String::new()
    };
    let x_label = axes[xa].setting.axis_label();
    let limits = LinearLimits::default();
    let style = Style {
        markers: true,
        ..Style::default()
    };
    Some(Figure {
        panels: vec![
            (
                Chart {
                    title: format!(
                        "Position tracking error vs {}{note}",
                        axes[xa].setting.name()
                    ),
                    x_label: x_label.clone(),
                    y_label: "world position RMSE (cm)".into(),
                    series: rmse,
                },
                style.clone(),
            ),
            (
                Chart {
                    title: format!("Peak body lean vs {}", axes[xa].setting.name()),
                    x_label,
                    y_label: "peak body lean (deg)".into(),
                    series: lean,
                },
                Style {
                    hlines: vec![HLine {
                        name: format!("linear region {}° (body)", limits.body_deg),
                        y: limits.body_deg,
                        symmetric: false,
                    }],
                    legend: LegendPosition::UpperRight,
                    ..style
                },
            ),
        ],
    })
}

/// Runs `shapeplan sweep`.
pub fn run(args: &SweepArgs) -> Result<()> {
    if args.vary.len() > 2 {
        return Err(bad(
            "--vary",
            format!(
                "{} settings given; a sweep varies one or two",
                args.vary.len()
            ),
        ));
    }
    // Check the base problem first, so a wrong flag is one error rather than a table of them.
    let base = args.problem.problem()?;
    let mut systems = vec![base.system.entry];
    for v in &args.vary {
        if let Some(list) = v.trim().strip_prefix("system=") {
            systems = list
                .split(',')
                .map(|s| registry::find(s.trim()))
                .collect::<Result<_, _>>()
                .map_err(|e| bad(&format!("--vary {v}"), e.to_string()))?;
        }
    }
    let axes = args
        .vary
        .iter()
        .map(|v| parse_axis(v, &systems))
        .collect::<Result<Vec<_>>>()?;
    // Duration and distance change the line (duration also a hold); any other trajectory
    // would ignore them and the sweep would repeat one plan.
    let kind = base.trajectory.kind();
    for a in &axes {
        let fits = match a.setting {
            Setting::Duration => kind == "line" || kind == "hold",
            Setting::Distance => kind == "line",
            _ => true,
        };
        if !fits {
            return Err(bad(
                "--vary",
                format!(
                    "`{}` cannot be varied with --trajectory {kind} (allowed with: line{})",
                    a.setting.name(),
                    if a.setting == Setting::Duration {
                        ", hold"
                    } else {
                        ""
                    }
                ),
            ));
        }
    }
    if axes.len() == 2 && axes[0].setting == axes[1].setting {
        return Err(bad(
            "--vary",
            format!("`{}` varied twice", axes[0].setting.name()),
        ));
    }
    let points = axes.iter().map(|a| a.values.len() as u64).product::<u64>();
    shapeplan_problem::limits::check_named(
        "--vary",
        points,
        shapeplan_problem::limits::current().sweep_points as u64,
        "sweep-points",
    )?;
    // The grid, first setting outermost.
    let mut grid: Vec<Vec<usize>> = vec![vec![]];
    for a in &axes {
        grid = grid
            .into_iter()
            .flat_map(|g| {
                (0..a.values.len()).map(move |i| {
                    let mut g = g.clone();
                    g.push(i);
                    g
                })
            })
            .collect();
    }
    let total = grid.len();
    let done = AtomicUsize::new(0);
    let failed = AtomicUsize::new(0);
    let stderr = Mutex::new(());
    let show_progress = !args.json && crate::output::stderr_is_terminal();
    let progress = |row: &Row| {
        let n = done.fetch_add(1, Ordering::SeqCst) + 1;
        if row.status == "error" {
            failed.fetch_add(1, Ordering::SeqCst);
        }
        // Progress only on a terminal, and a failed write is ignored: progress that cannot
        // be shown must not stop the sweep or its CSV (docs/reliability.md).
        if show_progress {
            let _g = stderr.lock();
            let mut err = std::io::stderr().lock();
            let _ = write!(
                err,
                "\rsweep: {n}/{total} plans done, {} failed",
                failed.load(Ordering::SeqCst)
            )
            .and_then(|()| err.flush());
        }
    };
    let rows: Vec<Row> = grid
        .par_iter()
        .map(|g| {
            let point: Vec<&Value1> = axes.iter().zip(g).map(|(a, &i)| &a.values[i]).collect();
            let row = run_point(&base, &axes, &point);
            progress(&row);
            row
        })
        .collect();
    if show_progress {
        note!();
    }
    let dir = args.out.clone().unwrap_or_else(|| PathBuf::from("out"));
    let csv = dir.join("sweep.csv");
    let svg = dir.join("sweep.svg");
    let fig = figure(&axes, &grid, &rows);
    // One set, replaced atomically (shapeplan_report::write_files); a sweep without a
    // figure removes no older sweep.svg, as before.
    let mut files = vec![shapeplan_report::File::new(
        "sweep.csv",
        to_csv(&axes, &rows),
    )];
    if let Some(f) = &fig {
        files.push(shapeplan_report::File::new("sweep.svg", f.to_svg()?));
    }
    shapeplan_report::write_files(&dir, &files)?;
    let failed = rows.iter().filter(|r| r.status == "error").count();
    if args.json {
        outln!("{}", serde_json::to_string_pretty(&to_json(&axes, &rows))?)?;
        return all_planned(failed, rows.len(), &csv);
    }
    let names: Vec<&str> = axes.iter().map(|a| a.setting.name()).collect();
    outln!(
        "{:<28} {:<14} {:>10} {:>10} {:>9} {:>8}",
        names.join(" × "),
        "status",
        "RMSE (cm)",
        "lean (°)",
        "feasible",
        "time (ms)"
    )?;
    for r in &rows {
        outln!(
            "{:<28} {:<14} {:>10} {:>10} {:>9} {:>8}",
            r.settings.join(" × "),
            // "converged" is the optimiser's word; an infeasible result says so here too.
            if r.feasible == Some(false) {
                format!("{} (absurd)", r.status)
            } else {
                r.status.clone()
            },
            r.rmse_world
                .map_or_else(String::new, |e| format!("{:.2}", e * 100.0)),
            r.peak_lean_deg
                .map_or_else(String::new, |p| format!("{p:.2}")),
            cell(&r.feasible),
            r.wall_time_s
                .map_or_else(String::new, |t| format!("{:.1}", t * 1e3)),
        )?;
        if !r.error.is_empty() {
            outln!("    error: {}", r.error)?;
        }
    }
    outln!("wrote {}", csv.display())?;
    match fig {
        Some(_) => outln!("figure {}", svg.display())?,
        None => outln!("no figure: no numeric setting varied, or no grid point planned")?,
    }
    all_planned(failed, rows.len(), &csv)
}

/// A sweep with failed grid points is a failed run (exit 1), its CSV written all the same.
fn all_planned(failed: usize, total: usize, csv: &std::path::Path) -> Result<()> {
    if failed > 0 {
        anyhow::bail!(
            "sweep: {failed} of {total} grid points failed (their errors are in {})",
            csv.display()
        );
    }
    Ok(())
}
