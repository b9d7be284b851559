//! A collocation solution as files: `collocation.csv` (one row per point),
//! `collocation.json` (everything, `collocate --json`, every SQP iteration under `history`)
//! and the SVG figures of `collocate --plot`.

use crate::csv::Writer;
use crate::figure::{desired_vs_actual, svg};
use crate::table::{AXES, column, rows};
use crate::{File, ReportError};
use serde_json::{Value, json};
use shapeplan_plot::{Chart, Figure, HLine, LegendPosition, Series, Style};
use shapeplan_results::Collocated;

/// The table's name.
pub const CSV: &str = "collocation.csv";
/// The document's name.
pub const JSON: &str = "collocation.json";
/// Every file a solution's set may hold: the table, the document and the figures.
pub const NAMES: [&str; 6] = [
    CSV,
    JSON,
    "collocation_position.svg",
    "collocation_lean.svg",
    "collocation_inputs.svg",
    "collocation_history.svg",
];

/// `collocation.csv` and `collocation.json`, and with `plot` the figures ([`figures`]).
pub fn files(c: &Collocated, plot: bool) -> Result<Vec<File>, ReportError> {
    let mut out = vec![File::new(CSV, csv(c)), File::json(JSON, &json(c))?];
    if plot {
        out.extend(figures(c)?);
    }
    Ok(out)
}

/// The solution as one JSON document (what `collocate --json` prints).
pub fn json(c: &Collocated) -> Value {
    let (s, sys) = (&c.solution, &c.system);
    let names: Vec<&str> = sys.coordinates.iter().map(|c| c.name).collect();
    json!({
        "system": sys.name,
        "preset": sys.preset,
        "init": c.init.as_str(),
        "status": s.status.as_str(),
        "status_detail": format!("{:?}", s.status),
        "iterations": s.iterations,
        "objective": s.objective,
        "tracking": s.tracking,
        "violation": s.violation,
        "kkt": s.kkt,
        "rmse_world": s.rmse_world,
        "peak_lean_deg": s.peak_lean_deg,
        "peak_shape_deg": s.peak_shape_deg,
        "shape_bound_deg": s.shape_bound_deg,
        "wall_time_s": s.wall_time.as_secs_f64(),
        "transcription": s.transcription.as_str(),
        "coordinates": names,
        "history": s.history.iter().map(|h| json!({
            "iteration": h.iteration, "objective": h.objective, "violation": h.violation,
            "worst_time": h.worst_time, "kkt": h.kkt, "step": h.step,
        })).collect::<Vec<_>>(),
        "samples": {
            "t": s.t,
            "q": rows(&s.q),
            "qd": rows(&s.qd),
            "tau": rows(&s.tau),
            "world": rows(&s.world),
            "world_desired": rows(&s.world_desired),
        },
    })
}

/// One row per collocation point: time, world position desired and solved, every
/// coordinate and its rate, every input.
pub fn csv(c: &Collocated) -> String {
    let s = &c.solution;
    let names: Vec<&str> = c.system.coordinates.iter().map(|c| c.name).collect();
    let mut head = vec!["t".to_string()];
    for a in &AXES[..s.world.ncols()] {
        head.push(format!("world_{a}_desired"));
        head.push(format!("world_{a}"));
    }
    for n in &names {
        head.push(n.to_string());
        head.push(format!("{n}_dot"));
    }
    for c in 0..s.tau.ncols() {
        head.push(format!("tau_{}", names.get(c).copied().unwrap_or("u")));
    }
    let mut out = Writer::new(head);
    for (k, t) in s.t.iter().enumerate() {
        let mut row = vec![*t];
        for c in 0..s.world.ncols() {
            row.extend([s.world_desired[(k, c)], s.world[(k, c)]]);
        }
        for c in 0..s.q.ncols() {
            row.extend([s.q[(k, c)], s.qd[(k, c)]]);
        }
        row.extend((0..s.tau.ncols()).map(|c| s.tau[(k, c)]));
        out.row(row);
    }
    out.finish()
}

/// The figures of a collocation solve:
/// `collocation_position.svg` (desired vs collocation, per world axis),
/// `collocation_lean.svg` (body lean against its bound), `collocation_inputs.svg` (the
/// torques, or the cart's force) and `collocation_history.svg` (objective and violation per
/// SQP iteration).
pub fn figures(c: &Collocated) -> Result<Vec<File>, ReportError> {
    let (sol, sys) = (&c.solution, &c.system);
    let lean_limit_deg = c.settings.lean_limit_deg();
    let what = format!(
        "{}, {:.3} s, {} points",
        sys.name,
        c.desired.duration(),
        sol.t.len()
    );
    let mut out = Vec::new();
    let mut write = |name: &str, fig: Figure| -> Result<(), ReportError> {
        out.push(svg(name, fig)?);
        Ok(())
    };
    let (series, lines) = desired_vs_actual(&sol.t, &sol.world_desired, &sol.world, "collocation");
    write(
        "collocation_position.svg",
        Figure {
            panels: vec![(
                Chart {
                    title: format!(
                        "Desired vs collocation position ({what}; RMSE {:.1} cm)",
                        sol.rmse_world * 100.0
                    ),
                    x_label: "time t (s)".into(),
                    y_label: "world position (m)".into(),
                    series,
                },
                Style {
                    lines,
                    legend: LegendPosition::LowerRight,
                    ..Style::default()
                },
            )],
        },
    )?;
    // The unactuated shapes (body lean) against the lean bound of the solve.
    let names: Vec<&str> = sys.coordinates.iter().map(|c| c.name).collect();
    let nx_q = sys.positions().len();
    let lean: Vec<Series> = sys
        .shape_sets
        .iter()
        .filter(|s| !s.actuated)
        .flat_map(|s| s.indices.iter().copied())
        .map(|i| {
            let deg: Vec<f64> = sol
                .q
                .column(nx_q + i)
                .iter()
                .map(|v| v.to_degrees())
                .collect();
            Series::new(names[nx_q + i], &sol.t, &deg)
        })
        .collect();
    write(
        "collocation_lean.svg",
        Figure {
            panels: vec![(
                Chart {
                    title: format!("Body lean of the collocation solution ({what})"),
                    x_label: "time t (s)".into(),
                    y_label: "lean (deg)".into(),
                    series: lean,
                },
                Style {
                    hlines: vec![HLine {
                        name: format!("lean bound ±{lean_limit_deg}°"),
                        y: lean_limit_deg,
                        symmetric: true,
                    }],
                    legend: LegendPosition::LowerRight,
                    ..Style::default()
                },
            )],
        },
    )?;
    let inputs: Vec<Series> = (0..sol.tau.ncols())
        .map(|c| {
            Series::new(
                &format!("τ {}", names.get(c).copied().unwrap_or("u")),
                &sol.t,
                &column(&sol.tau, c),
            )
        })
        .collect();
    write(
        "collocation_inputs.svg",
        Figure {
            panels: vec![(
                Chart {
                    title: format!("Inputs of the collocation solution ({what})"),
                    x_label: "time t (s)".into(),
                    y_label: "torque (N·m; N for a cart)".into(),
                    series: inputs,
                },
                Style {
                    legend: LegendPosition::LowerRight,
                    ..Style::default()
                },
            )],
        },
    )?;
    if !sol.history.is_empty() {
        let its: Vec<f64> = sol.history.iter().map(|h| h.iteration as f64).collect();
        let obj: Vec<f64> = sol.history.iter().map(|h| h.objective).collect();
        let viol: Vec<f64> = sol.history.iter().map(|h| h.violation.max(1e-16)).collect();
        let panel = |title: &str, y: &str, v: Vec<f64>| {
            let log_y = v.iter().all(|&x| x > 0.0);
            (
                Chart {
                    title: title.into(),
                    x_label: "SQP iteration".into(),
                    y_label: y.into(),
                    series: vec![Series::new(y, &its, &v)],
                },
                Style {
                    log_y,
                    markers: true,
                    integer_x: true,
                    ..Style::default()
                },
            )
        };
        write(
            "collocation_history.svg",
            Figure {
                panels: vec![
                    panel(
                        &format!(
                            "Objective per SQP iteration ({what}; {})",
                            sol.status.as_str()
                        ),
                        "objective",
                        obj,
                    ),
                    panel(
                        "Constraint violation per SQP iteration",
                        "violation ‖c‖∞",
                        viol,
                    ),
                ],
            },
        )?;
    }
    Ok(out)
}
