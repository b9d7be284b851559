//! A plan as files: `plan.csv` (one row per sample), `plan.json` (everything, `plan --json`)
//! and the SVG figures of `plan --plot`.

use crate::csv::Writer;
use crate::doc::{PlanDoc, PlanSamples};
use crate::figure::{desired_vs_actual, svg};
use crate::table::{AXES, column, rows};
use crate::{File, ReportError};
use serde_json::Value;
use shapeplan_planner::{Objective, Status};
use shapeplan_plot::{Chart, Figure, HLine, LegendPosition, LineStyle, Series, Style};
use shapeplan_results::Planned;

/// The table's name.
pub const CSV: &str = "plan.csv";
/// The document's name.
pub const JSON: &str = "plan.json";
/// Every file a plan's set may hold: the table, the document and the figures.
pub const NAMES: [&str; 6] = [
    CSV,
    JSON,
    "position.svg",
    "path.svg",
    "shapes.svg",
    "j_history.svg",
];

/// `plan.csv` and `plan.json`, and with `plot` the figures ([`figures`]).
pub fn files(planned: &Planned, plot: bool) -> Result<Vec<File>, ReportError> {
    let mut out = vec![
        File::new(CSV, csv(planned)),
        File::json(JSON, &json(planned))?,
    ];
    if plot {
        out.extend(figures(planned)?);
    }
    Ok(out)
}

/// The reason of a status, for people (`iteration limit` for the limit).
pub fn status_detail(status: &Status) -> &str {
    match status {
        Status::Converged(w) | Status::Failed(w) => w.as_str(),
        Status::MaxIterations => "iteration limit",
    }
}

/// The plan's status line: the optimiser's status and why it stopped, and, when the result is
/// physically absurd (outside the linear region, lean beyond floor contact: the plan is not
/// feasible), that too, with the planner's warnings. "converged" says the optimiser
/// converged, never that the motion is possible; every output says both.
pub fn status_line(plan: &shapeplan_planner::Plan) -> String {
    let base = format!("{} ({})", plan.status.as_str(), status_detail(&plan.status));
    if plan.feasible {
        base
    } else {
        format!(
            "{base}, but physically absurd: {}",
            plan.warnings.join("; ")
        )
    }
}

/// The plan as one JSON document (what `plan --json` prints): status, iterations, J, RMSEs,
/// K, peaks, feasibility, warnings, and the sampled trajectories under `samples`
/// ([`PlanDoc`], the type `animate` reads it back with).
pub fn json(planned: &Planned) -> Value {
    serde_json::to_value(doc(planned)).unwrap_or(Value::Null)
}

/// The plan as the typed document of `plan.json`.
pub fn doc(planned: &Planned) -> PlanDoc {
    let (p, sys) = (&planned.plan, &planned.system);
    let strings = |v: Vec<&str>| v.into_iter().map(str::to_string).collect::<Vec<_>>();
    PlanDoc {
        system: sys.name.to_string(),
        preset: Some(sys.preset.clone()),
        status: p.status.as_str().to_string(),
        // The optimiser's status, plus the absurdity of an infeasible result (status_line).
        status_detail: if p.feasible {
            format!("{:?}", p.status)
        } else {
            format!(
                "{:?}, but physically absurd: {}",
                p.status,
                p.warnings.join("; ")
            )
        },
        iterations: p.iterations,
        objective: match p.objective {
            Objective::Position => "position",
            Objective::Acceleration => "acceleration",
        }
        .to_string(),
        j: p.j,
        j_history: p.j_history.clone(),
        rmse_world: p.rmse_world,
        rmse_theta: p.rmse_theta,
        wall_time_s: p.wall_time.as_secs_f64(),
        position: strings(sys.positions()),
        shape: strings(sys.shapes()),
        k: rows(&p.k),
        k0: rows(&p.k0),
        peak_shape_deg: p.peak_shape.iter().map(|x| x.to_degrees()).collect(),
        shape_bound_deg: p.shape_bound_deg.clone(),
        peak_acceleration: p.peak_acceleration.clone(),
        feasible: p.feasible,
        warnings: p.warnings.clone(),
        samples: PlanSamples {
            t: p.t.clone(),
            world: rows(&p.world),
            world_desired: rows(&p.world_desired),
            qx: rows(&p.qx),
            qx_desired: rows(&p.qx_desired),
            qx_ddot: rows(&p.qx_ddot),
            qs: rows(&p.qs[0]),
            qs_dot: rows(&p.qs[1]),
            qs_ddot: rows(&p.qs[2]),
        },
    }
}

/// The column names of `plan.csv` for a system with these position and shape coordinates
/// (and as many world axes as positions): `t`; per world axis `world_A_desired`, `world_A`;
/// per position `N_desired`, `N`, `N_ddot`; per shape `N`, `N_dot`, `N_ddot`. The writer
/// and `animate`'s reader both name the columns through this.
pub fn csv_columns(positions: &[&str], shapes: &[&str]) -> Vec<String> {
    let mut head = vec!["t".to_string()];
    for a in &AXES[..positions.len().min(AXES.len())] {
        head.push(format!("world_{a}_desired"));
        head.push(format!("world_{a}"));
    }
    for n in positions {
        head.push(format!("{n}_desired"));
        head.push(n.to_string());
        head.push(format!("{n}_ddot"));
    }
    for n in shapes {
        head.push(n.to_string());
        head.push(format!("{n}_dot"));
        head.push(format!("{n}_ddot"));
    }
    head
}

/// One row per sample: time, world position desired and planned, `q_x` desired, planned and
/// its acceleration, every shape with its rate and acceleration ([`csv_columns`]).
pub fn csv(planned: &Planned) -> String {
    let (p, sys) = (&planned.plan, &planned.system);
    let (positions, shapes) = (sys.positions(), sys.shapes());
    let cols: Vec<Vec<f64>> = {
        let mut c = Vec::new();
        for i in 0..positions.len() {
            c.push(column(&p.world_desired, i));
            c.push(column(&p.world, i));
        }
        for i in 0..positions.len() {
            c.push(column(&p.qx_desired, i));
            c.push(column(&p.qx, i));
            c.push(column(&p.qx_ddot, i));
        }
        for i in 0..shapes.len() {
            for o in 0..3 {
                c.push(column(&p.qs[o], i));
            }
        }
        c
    };
    let mut out =
        Writer::new(csv_columns(&positions, &shapes)).reserve(p.t.len(), 20 * (cols.len() + 1));
    for (k, t) in p.t.iter().enumerate() {
        out.row(std::iter::once(*t).chain(cols.iter().map(|c| c[k])));
    }
    out.finish()
}

/// The figures of a plan: `position.svg` (desired vs planned per world axis), `path.svg`
/// (top-down, for planar desired motions), `shapes.svg` (degrees, one panel per kind of shape
/// set, with the linear-region and floor-contact bounds) and `j_history.svg`.
pub fn figures(planned: &Planned) -> Result<Vec<File>, ReportError> {
    let (plan, sys) = (&planned.plan, &planned.system);
    let shapes = sys.shapes();
    let what = format!("{}, {:.3} s", sys.name, planned.desired.duration());
    let nx = plan.world.ncols();
    let mut out = Vec::new();
    let mut write = |name: &str, fig: Figure| -> Result<(), ReportError> {
        out.push(svg(name, fig)?);
        Ok(())
    };

    // Position over time, per world axis: desired dashed, planned solid, one colour per axis.
    let (series, lines) = desired_vs_actual(&plan.t, &plan.world_desired, &plan.world, "planned");
    let position = Chart {
        title: format!(
            "Desired vs planned position ({what}; RMSE {:.1} cm)",
            plan.rmse_world * 100.0
        ),
        x_label: "time t (s)".into(),
        y_label: "world position (m)".into(),
        series,
    };
    let style = Style {
        lines,
        legend: LegendPosition::LowerRight,
        ..Style::default()
    };
    write(
        "position.svg",
        Figure {
            panels: vec![(position, style)],
        },
    )?;

    // Top-down path when the desired motion is planar (not along the x axis only).
    if nx == 2 && plan.world_desired.column(1).iter().any(|y| *y != 0.0) {
        let path = Chart {
            title: format!("Top-down path ({what})"),
            x_label: "x (m)".into(),
            y_label: "y (m)".into(),
            series: vec![
                Series::new(
                    "desired",
                    &column(&plan.world_desired, 0),
                    &column(&plan.world_desired, 1),
                ),
                Series::new("planned", &column(&plan.world, 0), &column(&plan.world, 1)),
            ],
        };
        let style = Style {
            lines: vec![
                LineStyle {
                    colour: 0,
                    dashed: true,
                },
                LineStyle {
                    colour: 3,
                    dashed: false,
                },
            ],
            equal_axes: true,
            legend: LegendPosition::UpperLeft,
            ..Style::default()
        };
        write(
            "path.svg",
            Figure {
                panels: vec![(path, style)],
            },
        )?;
    }

    // Shapes in degrees, one panel per kind of shape set, with that kind's bounds.
    let limits = planned.request.limits();
    let sets = sys.shape_sets;
    let mut panels = Vec::new();
    for actuated in [false, true] {
        let idx: Vec<usize> = sets
            .iter()
            .filter(|s| s.actuated == actuated)
            .flat_map(|s| s.indices.iter().copied())
            .collect();
        if idx.is_empty() {
            continue;
        }
        let series = idx
            .iter()
            .map(|&i| {
                let deg: Vec<f64> = plan.qs[0]
                    .column(i)
                    .iter()
                    .map(|v| v.to_degrees())
                    .collect();
                Series::new(shapes[i], &plan.t, &deg)
            })
            .collect();
        let (kind, hlines) = if actuated {
            (
                "arm",
                vec![HLine {
                    name: format!("linear region ±{}° (arms)", limits.arm_deg),
                    y: limits.arm_deg,
                    symmetric: true,
                }],
            )
        } else {
            (
                "body",
                vec![
                    HLine {
                        name: format!("linear region ±{}° (body)", limits.body_deg),
                        y: limits.body_deg,
                        symmetric: true,
                    },
                    HLine {
                        name: format!("floor contact ±{}°", limits.floor_contact_deg),
                        y: limits.floor_contact_deg,
                        symmetric: true,
                    },
                ],
            )
        };
        panels.push((
            Chart {
                title: format!("Planned {kind} shapes ({what})"),
                x_label: "time t (s)".into(),
                y_label: format!("{kind} angle (deg)"),
                series,
            },
            Style {
                hlines,
                legend: LegendPosition::LowerRight,
                ..Style::default()
            },
        ));
    }
    write("shapes.svg", Figure { panels })?;

    // J per iteration (log scale when every value is positive).
    let its: Vec<f64> = (0..plan.j_history.len()).map(|i| i as f64).collect();
    let unit = match plan.objective {
        Objective::Position => "m²",
        Objective::Acceleration => "(m/s²)²",
    };
    let log_y = plan.j_history.iter().all(|&j| j > 0.0);
    let history = Chart {
        title: format!(
            "Objective J per iteration ({what}; {})",
            plan.status.as_str()
        ),
        x_label: "iteration (0 = K⁰)".into(),
        y_label: format!("J ({unit})"),
        series: vec![Series::new("J", &its, &plan.j_history)],
    };
    write(
        "j_history.svg",
        Figure {
            panels: vec![(
                history,
                Style {
                    log_y,
                    markers: true,
                    integer_x: true,
                    ..Style::default()
                },
            )],
        },
    )?;
    Ok(out)
}
