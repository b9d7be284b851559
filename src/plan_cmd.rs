//! `shapeplan plan`: the shape trajectory planner from the command line.

use crate::registry;
use crate::{parse_set, parse_vector, rows};
use anyhow::{Context, Result, bail};
use nalgebra::{DMatrix, Vector2};
use serde_json::{Value, json};
use shapeplan_core::{Contributions, Role};
use shapeplan_planner::{Method, Objective, Plan, Request, ShapeConstraint};
use shapeplan_trajectory::{Segment, Trajectory};
use std::fmt::Write as _;
use std::path::PathBuf;

/// Arguments of `shapeplan plan`. With none, it plans Table II's problem on the ballbot.
/// Every option can also come from a TOML scenario file (`--scenario`), with the same names;
/// options on the command line override the file.
#[derive(clap::Args)]
pub struct PlanArgs {
    /// Read the options from a TOML file (same names as the flags; see docs/planner.md).
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// System name (see `shapeplan systems`). Default `ballbot`.
    #[arg(long)]
    system: Option<String>,
    /// Parameter preset (default: the system's own).
    #[arg(long)]
    preset: Option<String>,
    /// Override a parameter, e.g. `--set m_b=60`. Repeatable.
    #[arg(long = "set", value_name = "NAME=VALUE", allow_hyphen_values = true)]
    sets: Vec<String>,
    /// Desired trajectory: `line` (nonic, rest to rest; default), `bezier43` (Eq. 37, 10 s) or
    /// `hold`.
    #[arg(long)]
    trajectory: Option<String>,
    /// Start of the line (or the hold position), `X[,Y]` in metres. Default 0.
    #[arg(long, allow_hyphen_values = true)]
    from: Option<String>,
    /// End of the line, `X[,Y]` in metres. Default 2.
    #[arg(long, allow_hyphen_values = true)]
    to: Option<String>,
    /// Duration of the line or hold, s. Default 5.
    #[arg(long, allow_hyphen_values = true)]
    duration: Option<f64>,
    /// Sampling step, s (must divide the duration). Default 0.01.
    #[arg(long, allow_hyphen_values = true)]
    dt: Option<f64>,
    /// `position` (Σ‖q_x^p − q_x^d‖², default) or `acceleration` (Eq. 33).
    #[arg(long)]
    objective: Option<String>,
    /// `lm` (Levenberg–Marquardt, default), `nelder-mead`, or `k0` (no optimisation).
    #[arg(long)]
    method: Option<String>,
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
    /// Iteration limit. Default 100.
    #[arg(long)]
    max_iters: Option<u64>,
    /// Write plan.csv (one row per sample) and plan.json (everything) into this folder.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print the JSON to stdout instead of a summary.
    #[arg(long)]
    json: bool,
}

/// A scenario file: the options of `shapeplan plan` as TOML. Unknown keys are errors.
#[derive(serde::Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct Scenario {
    system: Option<String>,
    preset: Option<String>,
    /// Parameter overrides, e.g. `[set]` / `m_b = 60.0`.
    set: Option<std::collections::BTreeMap<String, f64>>,
    trajectory: Option<String>,
    from: Option<Vec<f64>>,
    to: Option<Vec<f64>>,
    duration: Option<f64>,
    dt: Option<f64>,
    objective: Option<String>,
    method: Option<String>,
    /// Ratios by set, e.g. `[contributions]` / `body = 1.0`.
    contributions: Option<std::collections::BTreeMap<String, f64>>,
    /// `["alpha_ly=pulse:-90:1:2:2:2", …]`.
    constrain: Option<Vec<String>>,
    allow_nonlinear: Option<bool>,
    max_iters: Option<u64>,
    out: Option<PathBuf>,
}

/// The options after merging the command line over the scenario file over the defaults.
struct Options {
    system: String,
    preset: Option<String>,
    sets: Vec<(String, f64)>,
    trajectory: String,
    from: Vector2<f64>,
    to: Vector2<f64>,
    duration: f64,
    dt: f64,
    objective: String,
    method: String,
    contributions: Contributions,
    constrain: Vec<String>,
    allow_nonlinear: bool,
    max_iters: u64,
    out: Option<PathBuf>,
}

fn xy(field: &str, v: &[f64]) -> Result<Vector2<f64>> {
    shapeplan_core::check_finite(field, v)?;
    match v {
        [x] => Ok(Vector2::new(*x, 0.0)),
        [x, y] => Ok(Vector2::new(*x, *y)),
        _ => bail!("{field}: expected X or X,Y, got {} values", v.len()),
    }
}

fn merge(a: &PlanArgs) -> Result<Options> {
    let file = match &a.scenario {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("reading {}", path.display()))?;
            toml::from_str::<Scenario>(&text)
                .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?
        }
        None => Scenario::default(),
    };
    let mut sets: Vec<(String, f64)> = file.set.unwrap_or_default().into_iter().collect();
    for s in &a.sets {
        sets.push(parse_set(s)?);
    }
    let point = |cli: &Option<String>,
                 file: Option<Vec<f64>>,
                 field: &str,
                 default: f64|
     -> Result<Vector2<f64>> {
        match (cli, file) {
            (Some(t), _) => xy(field, &parse_vector(field, t)?),
            (None, Some(v)) => xy(field, &v),
            (None, None) => Ok(Vector2::new(default, 0.0)),
        }
    };
    let contributions = match (&a.contributions, file.contributions) {
        (Some(t), _) => Contributions::parse(t)?,
        (None, Some(m)) => Contributions::new(m),
        (None, None) => Contributions::body_only(),
    };
    let mut constrain = file.constrain.unwrap_or_default();
    constrain.extend(a.constrain.iter().cloned());
    Ok(Options {
        system: a
            .system
            .clone()
            .or(file.system)
            .unwrap_or_else(|| "ballbot".into()),
        preset: a.preset.clone().or(file.preset),
        sets,
        trajectory: a
            .trajectory
            .clone()
            .or(file.trajectory)
            .unwrap_or_else(|| "line".into()),
        from: point(&a.from, file.from, "--from", 0.0)?,
        to: point(&a.to, file.to, "--to", 2.0)?,
        duration: a.duration.or(file.duration).unwrap_or(5.0),
        dt: a.dt.or(file.dt).unwrap_or(shapeplan_trajectory::DEFAULT_DT),
        objective: a
            .objective
            .clone()
            .or(file.objective)
            .unwrap_or_else(|| "position".into()),
        method: a
            .method
            .clone()
            .or(file.method)
            .unwrap_or_else(|| "lm".into()),
        contributions,
        constrain,
        allow_nonlinear: a.allow_nonlinear || file.allow_nonlinear.unwrap_or(false),
        max_iters: a.max_iters.or(file.max_iters).unwrap_or(100),
        out: a.out.clone().or(file.out),
    })
}

fn desired(a: &Options) -> Result<Trajectory> {
    Ok(match a.trajectory.as_str() {
        "line" => Trajectory::line(a.from, a.to, a.duration)?,
        "bezier43" => Trajectory::bezier43(),
        "hold" => Trajectory::hold(a.from, a.duration)?,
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

fn column(m: &DMatrix<f64>, c: usize) -> Vec<f64> {
    m.column(c).iter().copied().collect()
}

/// Runs `shapeplan plan`.
pub fn run(args: &PlanArgs) -> Result<()> {
    let a = &merge(args)?;
    let entry = registry::find(&a.system)?;
    let sets = a.sets.clone();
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
        contributions: a.contributions.clone(),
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
    if args.json {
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
