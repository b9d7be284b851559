//! `shapeplan plan`: the shape trajectory planner from the command line.

use crate::registry;
use crate::{names, parse_set, parse_vector, rows};
use anyhow::{Context, Result, bail};
use nalgebra::{DMatrix, Vector2};
use serde_json::{Value, json};
use shapeplan_core::{Contributions, DynSystem, Role};
use shapeplan_planner::{Method, Objective, Plan, Request, ShapeConstraint};
use shapeplan_scenario::{Scenario, ShapeProfile};
use shapeplan_trajectory::Trajectory;
use std::fmt::Write as _;
use std::path::PathBuf;

/// Arguments of `shapeplan plan`. With none, it plans Table II's problem on the ballbot.
/// Every option can also come from a TOML scenario file (`--scenario`, docs/scenarios.md);
/// options on the command line override the file.
#[derive(clap::Args, Default)]
pub struct PlanArgs {
    /// The problem (shared with `shapeplan sweep`).
    #[command(flatten)]
    pub problem: ProblemArgs,
    /// Write plan.csv (one row per sample) and plan.json (everything) into this folder.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Also write SVG figures (position.svg, path.svg for 2D motion, shapes.svg,
    /// j_history.svg) into the output folder (`--out`, else the scenario's `[output] dir`,
    /// else `out/`).
    #[arg(long)]
    plot: bool,
    /// Print the JSON to stdout instead of a summary.
    #[arg(long)]
    json: bool,
}

/// What to plan: system, parameters, trajectory, planner settings (everything of
/// `shapeplan plan` but its outputs).
#[derive(clap::Args, Default, Clone)]
pub struct ProblemArgs {
    /// Read the options from a TOML scenario file (schema: docs/scenarios.md).
    #[arg(long)]
    pub(crate) scenario: Option<PathBuf>,
    /// System name (see `shapeplan systems`). Default `ballbot`.
    #[arg(long)]
    pub(crate) system: Option<String>,
    /// Parameter preset (default: the system's own).
    #[arg(long)]
    pub(crate) preset: Option<String>,
    /// Override a parameter, e.g. `--set m_b=60`. Repeatable.
    #[arg(long = "set", value_name = "NAME=VALUE", allow_hyphen_values = true)]
    pub(crate) sets: Vec<String>,
    /// Desired trajectory: `line` (nonic, rest to rest; default), `bezier43` (Eq. 37, 10 s) or
    /// `hold`.
    #[arg(long)]
    pub(crate) trajectory: Option<String>,
    /// Start of the line (or the hold position), `X[,Y]` in metres. Default 0.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) from: Option<String>,
    /// End of the line, `X[,Y]` in metres. Default 2.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) to: Option<String>,
    /// Duration of the line or hold, s. Default 5.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) duration: Option<f64>,
    /// Sampling step, s (must divide the duration). Default 0.01.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) dt: Option<f64>,
    /// `position` (Σ‖q_x^p − q_x^d‖², default) or `acceleration` (Eq. 33).
    #[arg(long)]
    pub(crate) objective: Option<String>,
    /// `lm` (Levenberg–Marquardt, default), `nelder-mead`, or `k0` (no optimisation).
    #[arg(long)]
    pub(crate) method: Option<String>,
    /// Contribution ratios, e.g. `body=0.5,left-arm=0.25,right-arm=0.25` (default body=1).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) contributions: Option<String>,
    /// Hold a shape to a profile: `SHAPE=hold:DEG`, `SHAPE=ramp:DEG:START:RISE` (nonic from 0 to
    /// DEG starting at START s over RISE s, then held) or `SHAPE=pulse:DEG:START:RISE:HOLD:FALL`
    /// (there and back). Repeatable.
    #[arg(
        long = "constrain",
        value_name = "SHAPE=PROFILE",
        allow_hyphen_values = true
    )]
    pub(crate) constrain: Vec<String>,
    /// Plan even if the initial plan leaves the linear region (Sec. IV-E).
    #[arg(long)]
    pub(crate) allow_nonlinear: bool,
    /// Iteration limit. Default 100.
    #[arg(long)]
    pub(crate) max_iters: Option<u64>,
}

/// What `shapeplan plan` runs: the system, the desired trajectory and the request, after
/// merging the command line over the scenario file over the defaults.
pub struct Resolved {
    /// The registry entry.
    pub entry: &'static registry::Entry,
    /// Preset name, if any.
    pub preset: Option<String>,
    /// Parameter overrides.
    pub sets: Vec<(String, f64)>,
    /// The system, built.
    pub sys: Box<dyn DynSystem>,
    /// The desired trajectory.
    pub desired: Trajectory,
    /// The planner request.
    pub request: Request,
    /// Output folder from the scenario file (`[output] dir`).
    pub out: Option<PathBuf>,
    /// The scenario file asks for figures (`[output] plot = true`).
    pub plot: bool,
    /// Position and shape coordinate names.
    pub positions: Vec<&'static str>,
    /// Shape coordinate names.
    pub shapes: Vec<&'static str>,
}

impl ProblemArgs {
    /// The options of a scenario file alone (no flags).
    pub fn from_file(path: &std::path::Path) -> Self {
        ProblemArgs {
            scenario: Some(path.to_path_buf()),
            ..ProblemArgs::default()
        }
    }
}

fn xy(field: &str, v: &[f64]) -> Result<Vector2<f64>> {
    shapeplan_core::check_finite(field, v)?;
    match v {
        [x] => Ok(Vector2::new(*x, 0.0)),
        [x, y] => Ok(Vector2::new(*x, *y)),
        _ => bail!("{field}: expected X or X,Y, got {} values", v.len()),
    }
}

/// The trajectory from the command line's flags (defaults: Table II's line).
fn desired_from_flags(a: &ProblemArgs) -> Result<Trajectory> {
    let point = |cli: &Option<String>, field: &str, default: f64| -> Result<Vector2<f64>> {
        match cli {
            Some(t) => xy(field, &parse_vector(field, t)?),
            None => Ok(Vector2::new(default, 0.0)),
        }
    };
    let from = point(&a.from, "--from", 0.0)?;
    let duration = a.duration.unwrap_or(5.0);
    Ok(match a.trajectory.as_deref().unwrap_or("line") {
        "line" => Trajectory::line(from, point(&a.to, "--to", 2.0)?, duration)?,
        "bezier43" => Trajectory::bezier43(),
        "hold" => Trajectory::hold(from, duration)?,
        other => bail!("--trajectory: unknown `{other}`; allowed: line, bezier43, hold"),
    })
}

/// Merges the command line over the scenario file (if any) over the defaults, and builds the
/// system, the trajectory and the request. Errors about what the file says point into it.
pub fn resolve(a: &ProblemArgs) -> Result<Resolved> {
    let file = a.scenario.as_deref().map(Scenario::read).transpose()?;
    let system = a
        .system
        .clone()
        .or_else(|| file.as_ref().and_then(|f| f.system().map(str::to_string)))
        .unwrap_or_else(|| "ballbot".into());
    let preset = a
        .preset
        .clone()
        .or_else(|| file.as_ref().and_then(|f| f.preset().map(str::to_string)));
    let mut sets = file.as_ref().map(Scenario::overrides).unwrap_or_default();
    for s in &a.sets {
        sets.push(parse_set(s)?);
    }
    // Blame the file for what came from it; the command line for the rest.
    let from_file = |e: anyhow::Error| -> anyhow::Error {
        match &file {
            Some(f) if a.system.is_none() && a.preset.is_none() && a.sets.is_empty() => {
                f.system_error(format!("{e:#}")).into()
            }
            _ => e,
        }
    };
    let entry = registry::find(&system).map_err(|e| from_file(e.into()))?;
    let sys = (entry.build)(preset.as_deref(), &sets).map_err(|e| from_file(e.into()))?;
    let positions = names(sys.as_ref(), |r| r == Role::Position);
    let shapes = names(sys.as_ref(), |r| r != Role::Position);
    // The trajectory comes wholly from the flags if any trajectory flag is given, else from
    // the file, else Table II's line.
    let flags_give_trajectory =
        a.trajectory.is_some() || a.from.is_some() || a.to.is_some() || a.duration.is_some();
    let desired = match (&file, flags_give_trajectory) {
        (Some(f), false) => f.desired()?,
        _ => desired_from_flags(a)?,
    };
    let mut request = match &file {
        Some(f) => f.request(&shapes, desired.duration())?,
        None => Request::default(),
    };
    if let Some(o) = &a.objective {
        request = request.with_objective(match o.as_str() {
            "position" => Objective::Position,
            "acceleration" => Objective::Acceleration,
            o => bail!("--objective: unknown `{o}`; allowed: position, acceleration"),
        });
    }
    if let Some(m) = &a.method {
        request = request.with_method(match m.as_str() {
            "lm" => Method::LevenbergMarquardt,
            "nelder-mead" => Method::NelderMead,
            "k0" => Method::InitialGuess,
            m => bail!("--method: unknown `{m}`; allowed: lm, nelder-mead, k0"),
        });
    }
    if let Some(c) = &a.contributions {
        request = request.with_contributions(Contributions::parse(c)?);
    }
    let allow_nonlinear = request.allow_nonlinear() || a.allow_nonlinear;
    request = request.with_allow_nonlinear(allow_nonlinear);
    let mut constraints = request.constraints().to_vec();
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
        let profile = ShapeProfile::parse(prof)
            .and_then(|p| p.trajectory(desired.duration()))
            .map_err(|e| anyhow::anyhow!("--constrain {c}: {e}"))?;
        constraints.push(ShapeConstraint { shape, profile });
    }
    request = request.with_constraints(constraints);
    // Range-checked settings last: a malformed flag or constraint above is reported first.
    if let Some(dt) = a.dt {
        request = request.with_dt(dt)?;
    }
    if let Some(n) = a.max_iters {
        request = request.with_max_iters(n)?;
    }
    // Contribution ratios from the file are checked here, so the error can point at them.
    if let (Some(f), None, Some(c)) = (
        &file,
        &a.contributions,
        file.as_ref().and_then(|f| f.spec.contributions.as_ref()),
    ) && let Err(e) = request.contributions().ratios_for(sys.shape_sets())
    {
        return Err(f.error_at(c.span(), "contributions", e.to_string()).into());
    }
    let out = file.as_ref().and_then(|f| f.spec.output.dir.clone());
    let plot = file
        .as_ref()
        .and_then(|f| f.spec.output.plot)
        .unwrap_or(false);
    Ok(Resolved {
        entry,
        preset,
        sets,
        sys,
        desired,
        request,
        out,
        plot,
        positions,
        shapes,
    })
}

fn column(m: &DMatrix<f64>, c: usize) -> Vec<f64> {
    m.column(c).iter().copied().collect()
}

/// Runs `shapeplan validate FILE`: everything `plan --scenario FILE` would check, short of
/// optimising: the file's syntax and fields, the system, preset and parameters, the
/// trajectory, contributions, constraints and settings, and the planner's preparation (linear
/// region, constrained sets) by planning with K⁰ only.
pub fn validate(path: &std::path::Path) -> Result<()> {
    let mut r = resolve(&ProblemArgs::from_file(path))?;
    r.request = std::mem::take(&mut r.request).with_method(Method::InitialGuess);
    let plan = (r.entry.plan)(r.preset.as_deref(), &r.sets, &r.desired, &r.request)
        .with_context(|| format!("{}: the planner refuses the scenario", path.display()))?;
    println!(
        "{}: ok (system {}, {:.3} s trajectory, {} constrained shape(s), K0 plan RMSE {:.4} m{})",
        path.display(),
        r.sys.name(),
        r.desired.duration(),
        r.request.constraints().len(),
        plan.rmse_world,
        if plan.feasible {
            ""
        } else {
            "; K0 plan flagged infeasible"
        }
    );
    for w in &plan.warnings {
        println!("warning: {w}");
    }
    Ok(())
}

/// Runs `shapeplan plan`.
pub fn run(args: &PlanArgs) -> Result<()> {
    let r = resolve(&args.problem)?;
    let (entry, sys, positions, shapes) = (r.entry, &r.sys, &r.positions, &r.shapes);
    let plan = (entry.plan)(r.preset.as_deref(), &r.sets, &r.desired, &r.request)?;
    let preset = r.preset.as_deref().unwrap_or(entry.default_preset);
    let doc = to_json(&plan, sys.name(), preset, positions, shapes);
    let plot = args.plot || r.plot;
    // Figures need a folder: the command line's, the file's, else `out/`.
    let out = args
        .out
        .clone()
        .or_else(|| r.out.clone())
        .or_else(|| plot.then(|| PathBuf::from("out")));
    let mut figures = Vec::new();
    if let Some(dir) = &out {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        let csv = to_csv(&plan, positions, shapes);
        std::fs::write(dir.join("plan.csv"), csv)
            .with_context(|| format!("writing {}", dir.join("plan.csv").display()))?;
        std::fs::write(dir.join("plan.json"), serde_json::to_string_pretty(&doc)?)
            .with_context(|| format!("writing {}", dir.join("plan.json").display()))?;
        if plot {
            figures = crate::figures::plan_figures(&plan, &r, dir)?;
        }
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&doc)?);
        return Ok(());
    }
    println!(
        "system {} (preset {preset}), {} samples, dt = {} s",
        sys.name(),
        plan.t.len(),
        r.request.dt()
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
    if let Some(dir) = &out {
        println!(
            "wrote       {}/plan.csv, {}/plan.json",
            dir.display(),
            dir.display()
        );
    }
    for f in &figures {
        println!("figure      {}", f.display());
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
