//! `shapeplan plan`: the shape trajectory planner from the command line.

use crate::registry;
use crate::{parse_set, parse_vector};
use anyhow::{Context, Result, bail};
use nalgebra::{DMatrix, Vector2};
use serde_json::{Value, json};
use shapeplan_core::{Contributions, Role};
use shapeplan_planner::{Method, Objective, Plan, Request, ShapeConstraint};
use shapeplan_trajectory::{Segment, Trajectory};
use std::fmt::Write as _;
use std::path::PathBuf;

/// Arguments of `shapeplan plan`. With none, it plans Table II's problem on the ballbot.
#[derive(clap::Args)]
pub struct PlanArgs {
    /// System name (see `shapeplan systems`).
    #[arg(long, default_value = "ballbot")]
    system: String,
    /// Parameter preset (default: the system's own).
    #[arg(long)]
    preset: Option<String>,
    /// Override a parameter, e.g. `--set m_b=60`. Repeatable.
    #[arg(long = "set", value_name = "NAME=VALUE", allow_hyphen_values = true)]
    sets: Vec<String>,
    /// Desired trajectory: `line` (nonic, rest to rest), `bezier43` (Eq. 37, 10 s) or `hold`.
    #[arg(long, default_value = "line")]
    trajectory: String,
    /// Start of the line, `X[,Y]` in metres.
    #[arg(long, default_value = "0", allow_hyphen_values = true)]
    from: String,
    /// End of the line, `X[,Y]` in metres.
    #[arg(long, default_value = "2", allow_hyphen_values = true)]
    to: String,
    /// Duration of the line or hold, s.
    #[arg(long, default_value_t = 5.0, allow_hyphen_values = true)]
    duration: f64,
    /// Sampling step, s (must divide the duration).
    #[arg(long, default_value_t = 0.01, allow_hyphen_values = true)]
    dt: f64,
    /// `position` (Σ‖q_x^p − q_x^d‖², default) or `acceleration` (Eq. 33).
    #[arg(long, default_value = "position")]
    objective: String,
    /// `lm` (Levenberg–Marquardt, default), `nelder-mead`, or `k0` (no optimisation).
    #[arg(long, default_value = "lm")]
    method: String,
    /// Contribution ratios, e.g. `body=0.5,left-arm=0.25,right-arm=0.25` (default body=1).
    #[arg(long, allow_hyphen_values = true)]
    contributions: Option<String>,
    /// Hold a shape to a profile: `SHAPE=hold:DEG`, `SHAPE=ramp:DEG:START:RISE` (nonic from 0 to
    /// DEG starting at START s over RISE s, then held) or `SHAPE=pulse:DEG:START:RISE:HOLD:FALL`
    /// (there and back). Repeatable.
    #[arg(
        long = "constrain",
        value_name = "SHAPE=PROFILE",
        allow_hyphen_values = true
    )]
    constrain: Vec<String>,
    /// Plan even if the initial plan leaves the linear region (Sec. IV-E).
    #[arg(long)]
    allow_nonlinear: bool,
    /// Iteration limit.
    #[arg(long, default_value_t = 100)]
    max_iters: u64,
    /// Write plan.csv (one row per sample) and plan.json (everything) into this folder.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print the JSON to stdout instead of a summary.
    #[arg(long)]
    json: bool,
}

fn point(field: &str, text: &str) -> Result<Vector2<f64>> {
    let v = parse_vector(field, text)?;
    match v.as_slice() {
        [x] => Ok(Vector2::new(*x, 0.0)),
        [x, y] => Ok(Vector2::new(*x, *y)),
        _ => bail!("{field}: expected X or X,Y, got {} values", v.len()),
    }
}

fn desired(a: &PlanArgs) -> Result<Trajectory> {
    Ok(match a.trajectory.as_str() {
        "line" => Trajectory::line(point("--from", &a.from)?, point("--to", &a.to)?, a.duration)?,
        "bezier43" => Trajectory::bezier43(),
        "hold" => Trajectory::hold(point("--from", &a.from)?, a.duration)?,
        other => bail!("--trajectory: unknown `{other}`; allowed: line, bezier43, hold"),
    })
}

/// Parses one `--constrain` profile into a trajectory covering at least `total` s.
fn profile(text: &str, total: f64) -> Result<Trajectory> {
    let mut parts = text.split(':');
    let kind = parts.next().unwrap_or_default();
    let nums: Vec<f64> = parts
        .enumerate()
        .map(|(i, t)| {
            t.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .with_context(|| {
                    format!(
                        "--constrain `{text}`: field {} `{t}` is not a finite number",
                        i + 1
                    )
                })
        })
        .collect::<Result<_>>()?;
    let at = |deg: f64| Vector2::new(deg.to_radians(), 0.0);
    let mut segs = Vec::new();
    let mut t = 0.0;
    let mut push = |s: Segment, t: &mut f64| {
        *t += s.duration();
        segs.push(s);
    };
    match (kind, nums.as_slice()) {
        ("hold", [deg]) => push(Segment::hold(at(*deg), total)?, &mut t),
        ("ramp", [deg, start, rise]) => {
            if *start > 0.0 {
                push(Segment::hold(at(0.0), *start)?, &mut t);
            }
            push(Segment::nonic(at(0.0), at(*deg), *rise)?, &mut t);
            push(Segment::hold(at(*deg), (total - t).max(1e-3))?, &mut t);
        }
        ("pulse", [deg, start, rise, hold, fall]) => {
            if *start > 0.0 {
                push(Segment::hold(at(0.0), *start)?, &mut t);
            }
            push(Segment::nonic(at(0.0), at(*deg), *rise)?, &mut t);
            push(Segment::hold(at(*deg), *hold)?, &mut t);
            push(Segment::nonic(at(*deg), at(0.0), *fall)?, &mut t);
            push(Segment::hold(at(0.0), (total - t).max(1e-3))?, &mut t);
        }
        _ => bail!(
            "--constrain: profile `{text}` not understood; use hold:DEG, ramp:DEG:START:RISE or pulse:DEG:START:RISE:HOLD:FALL"
        ),
    }
    Ok(Trajectory::sequence(segs)?)
}

fn rows(m: &DMatrix<f64>) -> Value {
    json!(
        m.row_iter()
            .map(|r| r.iter().copied().collect::<Vec<_>>())
            .collect::<Vec<_>>()
    )
}

fn column(m: &DMatrix<f64>, c: usize) -> Vec<f64> {
    m.column(c).iter().copied().collect()
}

/// Runs `shapeplan plan`.
pub fn run(a: &PlanArgs) -> Result<()> {
    let entry = registry::find(&a.system)?;
    let sets = a
        .sets
        .iter()
        .map(|s| parse_set(s))
        .collect::<Result<Vec<_>, _>>()?;
    let sys = (entry.build)(a.preset.as_deref(), &sets)?;
    let traj = desired(a)?;
    let coords = sys.coordinates();
    let shapes: Vec<&str> = coords
        .iter()
        .filter(|c| c.role != Role::Position)
        .map(|c| c.name)
        .collect();
    let positions: Vec<&str> = coords
        .iter()
        .filter(|c| c.role == Role::Position)
        .map(|c| c.name)
        .collect();
    let mut constraints = Vec::new();
    for c in &a.constrain {
        let (name, prof) = c
            .split_once('=')
            .with_context(|| format!("--constrain `{c}`: expected SHAPE=PROFILE"))?;
        let shape = shapes
            .iter()
            .position(|s| *s == name.trim())
            .with_context(|| {
                format!(
                    "--constrain: unknown shape `{}`; allowed: {}",
                    name.trim(),
                    shapes.join(", ")
                )
            })?;
        constraints.push(ShapeConstraint {
            shape,
            profile: profile(prof, traj.duration())?,
        });
    }
    let request = Request {
        dt: a.dt,
        objective: match a.objective.as_str() {
            "position" => Objective::Position,
            "acceleration" => Objective::Acceleration,
            o => bail!("--objective: unknown `{o}`; allowed: position, acceleration"),
        },
        method: match a.method.as_str() {
            "lm" => Method::LevenbergMarquardt,
            "nelder-mead" => Method::NelderMead,
            "k0" => Method::InitialGuess,
            m => bail!("--method: unknown `{m}`; allowed: lm, nelder-mead, k0"),
        },
        contributions: match &a.contributions {
            Some(t) => Contributions::parse(t)?,
            None => Contributions::body_only(),
        },
        constraints,
        max_iters: a.max_iters,
        allow_nonlinear: a.allow_nonlinear,
        ..Request::default()
    };
    let plan = (entry.plan)(a.preset.as_deref(), &sets, &traj, &request)?;
    let preset = a.preset.as_deref().unwrap_or(entry.default_preset);
    let doc = to_json(&plan, sys.name(), preset, &positions, &shapes);
    if let Some(dir) = &a.out {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        let csv = to_csv(&plan, &positions, &shapes);
        std::fs::write(dir.join("plan.csv"), csv)
            .with_context(|| format!("writing {}", dir.join("plan.csv").display()))?;
        std::fs::write(dir.join("plan.json"), serde_json::to_string_pretty(&doc)?)
            .with_context(|| format!("writing {}", dir.join("plan.json").display()))?;
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&doc)?);
        return Ok(());
    }
    println!(
        "system {} (preset {preset}), {} samples, dt = {} s",
        sys.name(),
        plan.t.len(),
        a.dt
    );
    println!(
        "status      {} ({})",
        plan.status.as_str(),
        match &plan.status {
            shapeplan_planner::Status::Converged(w) | shapeplan_planner::Status::Failed(w) =>
                w.as_str(),
            shapeplan_planner::Status::MaxIterations => "iteration limit",
        }
    );
    println!("iterations  {}", plan.iterations);
    println!(
        "J           {:.6e} (from {:.6e} at K0; {:?} objective)",
        plan.j, plan.j_history[0], plan.objective
    );
    println!("RMSE world  {:.4} m", plan.rmse_world);
    println!("RMSE r_w·θ  {:.4} m", plan.rmse_theta);
    println!("time        {:.3} ms", plan.wall_time.as_secs_f64() * 1e3);
    let peaks: Vec<String> = shapes
        .iter()
        .zip(&plan.peak_shape)
        .map(|(n, p)| format!("{n} {:.2}°", p.to_degrees()))
        .collect();
    println!("peak shape  {}", peaks.join(", "));
    for w in &plan.warnings {
        println!("warning     {w}");
    }
    if let Some(dir) = &a.out {
        println!(
            "wrote       {}/plan.csv, {}/plan.json",
            dir.display(),
            dir.display()
        );
    }
    Ok(())
}

fn to_json(p: &Plan, system: &str, preset: &str, positions: &[&str], shapes: &[&str]) -> Value {
    json!({
        "system": system,
        "preset": preset,
        "status": p.status.as_str(),
        "status_detail": format!("{:?}", p.status),
        "iterations": p.iterations,
        "objective": match p.objective { Objective::Position => "position", Objective::Acceleration => "acceleration" },
        "j": p.j,
        "j_history": p.j_history,
        "rmse_world": p.rmse_world,
        "rmse_theta": p.rmse_theta,
        "wall_time_s": p.wall_time.as_secs_f64(),
        "position": positions,
        "shape": shapes,
        "k": rows(&p.k),
        "k0": rows(&p.k0),
        "peak_shape_deg": p.peak_shape.iter().map(|x| x.to_degrees()).collect::<Vec<_>>(),
        "peak_acceleration": p.peak_acceleration,
        "feasible": p.feasible,
        "warnings": p.warnings,
        "samples": {
            "t": p.t,
            "world": rows(&p.world),
            "world_desired": rows(&p.world_desired),
            "qx": rows(&p.qx),
            "qx_desired": rows(&p.qx_desired),
            "qx_ddot": rows(&p.qx_ddot),
            "qs": rows(&p.qs[0]),
            "qs_dot": rows(&p.qs[1]),
            "qs_ddot": rows(&p.qs[2]),
        },
    })
}

fn to_csv(p: &Plan, positions: &[&str], shapes: &[&str]) -> String {
    let axes = ["x", "y"];
    let mut head = vec!["t".to_string()];
    for a in &axes[..positions.len()] {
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
    let mut out = head.join(",");
    out.push('\n');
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
    for (k, t) in p.t.iter().enumerate() {
        let _ = write!(out, "{t}");
        for c in &cols {
            let _ = write!(out, ",{}", c[k]);
        }
        out.push('\n');
    }
    out
}
