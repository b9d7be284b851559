//! SVG figures of a plan (`shapeplan plan --plot`): position over time, the top-down path,
//! the shape trajectories against the linear-region bounds, and the J history.

use crate::plan_cmd::Resolved;
use anyhow::{Context, Result};
use shapeplan_planner::{Objective, Plan};
use shapeplan_plot::{Chart, Figure, HLine, LegendPosition, LineStyle, Series, Style};
use std::path::{Path, PathBuf};

fn column(m: &nalgebra::DMatrix<f64>, c: usize) -> Vec<f64> {
    m.column(c).iter().copied().collect()
}

/// Desired (dashed) against actual (solid) world position per axis, one colour per axis: the
/// series and their styles.
fn desired_vs_actual(
    t: &[f64],
    desired: &nalgebra::DMatrix<f64>,
    actual: &nalgebra::DMatrix<f64>,
    actual_name: &str,
) -> (Vec<Series>, Vec<LineStyle>) {
    let axes = ["x", "y"];
    let (mut series, mut lines) = (Vec::new(), Vec::new());
    for (a, axis) in axes.iter().enumerate().take(actual.ncols()) {
        series.push(Series::new(
            &format!("{axis} desired"),
            t,
            &column(desired, a),
        ));
        series.push(Series::new(
            &format!("{axis} {actual_name}"),
            t,
            &column(actual, a),
        ));
        lines.push(LineStyle {
            colour: a,
            dashed: true,
        });
        lines.push(LineStyle {
            colour: a,
            dashed: false,
        });
    }
    (series, lines)
}

/// A writer of figures into `dir` that records the paths written.
fn writer<'a>(
    dir: &'a Path,
    written: &'a mut Vec<PathBuf>,
) -> impl FnMut(&str, Figure) -> Result<()> + 'a {
    move |name, fig| {
        let path = dir.join(name);
        fig.write(&path)
            .with_context(|| format!("drawing {}", path.display()))?;
        written.push(path);
        Ok(())
    }
}

/// Writes the figures of `plan` into `dir` and returns their paths.
pub fn plan_figures(plan: &Plan, r: &Resolved, dir: &Path) -> Result<Vec<PathBuf>> {
    let system = r.sys.name();
    let what = format!("{system}, {:.3} s", r.desired.duration());
    let nx = plan.world.ncols();
    let mut written = Vec::new();
    let mut write = writer(dir, &mut written);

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
    let limits = r.request.limits();
    let sets = r.sys.shape_sets();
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
                Series::new(r.shapes[i], &plan.t, &deg)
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
    drop(write);
    Ok(written)
}

/// Writes the figures of a collocation solve into `dir` and returns their paths:
/// `collocation_position.svg` (desired vs collocation, per world axis),
/// `collocation_lean.svg` (body lean against its bound), `collocation_inputs.svg` (the
/// torques, or the cart's force) and `collocation_history.svg` (objective and violation per
/// SQP iteration).
pub fn collocation_figures(
    sol: &shapeplan_collocation::Solution,
    r: &Resolved,
    lean_limit_deg: f64,
    dir: &Path,
) -> Result<Vec<PathBuf>> {
    let what = format!(
        "{}, {:.3} s, {} points",
        r.sys.name(),
        r.desired.duration(),
        sol.t.len()
    );
    let mut written = Vec::new();
    let mut write = writer(dir, &mut written);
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
    let names: Vec<&str> = r.sys.coordinates().iter().map(|c| c.name).collect();
    let nx_q = r.positions.len();
    let lean: Vec<Series> = r
        .sys
        .shape_sets()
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
    drop(write);
    Ok(written)
}
