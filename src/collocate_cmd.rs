//! `shapeplan collocate`: the direct-collocation baseline on one problem, from the same options
//! (and scenario files) as `shapeplan plan`.

use crate::plan_cmd::{self, ProblemArgs};
use crate::{rows, seed};
use anyhow::{Context, Result, bail};
use serde_json::{Value, json};
use shapeplan_collocation::{InitialGuess, Settings, Solution, Status, Transcription};
use shapeplan_scenario::InitSpec;
use std::fmt::Write as _;
use std::io::IsTerminal;
use std::path::PathBuf;

/// Arguments of `shapeplan collocate`: the problem as for `plan` (system, parameters,
/// trajectory, scenario file, `--out`, `--json`), and the baseline's settings; flags override
/// the file's `[collocation]` table.
#[derive(clap::Args)]
pub struct CollocateArgs {
    #[command(flatten)]
    problem: ProblemArgs,
    /// Write collocation.csv (one row per point) and collocation.json (everything) into this
    /// folder (default: the scenario's `[output] dir`).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print the JSON to stdout instead of a summary (and no progress on stderr).
    #[arg(long)]
    json: bool,
    /// Also write SVG figures (collocation_position.svg, collocation_lean.svg,
    /// collocation_inputs.svg, collocation_history.svg) into the output folder (`--out`, else
    /// the scenario's `[output] dir`, else `out/`).
    #[arg(long)]
    plot: bool,
    /// Collocation points on [0, T]. Default 101.
    #[arg(long)]
    points: Option<usize>,
    /// `trapezoidal` (default) or `hermite-simpson`.
    #[arg(long)]
    transcription: Option<String>,
    /// Input weight ε of the objective. Default 1e-4.
    #[arg(long, allow_hyphen_values = true)]
    epsilon: Option<f64>,
    /// Bound on the body lean, degrees. Default 30.
    #[arg(long, allow_hyphen_values = true)]
    lean_limit_deg: Option<f64>,
    /// Bound on every input (N·m, or N for the cart). Default none.
    #[arg(long, allow_hyphen_values = true)]
    torque_limit: Option<f64>,
    /// Require rest at the end of the path.
    #[arg(long)]
    rest_at_end: bool,
    /// SQP iteration limit. Default 100.
    #[arg(long)]
    sqp_iters: Option<usize>,
    /// Initial guess: `zeros` (default, as in the paper) or `plan` (the shape planner's plan).
    #[arg(long)]
    init: Option<String>,
}

/// Runs `shapeplan collocate`.
pub fn run(a: &CollocateArgs) -> Result<()> {
    let r = plan_cmd::resolve(&a.problem)?;
    let file = a
        .problem
        .scenario
        .as_deref()
        .map(shapeplan_scenario::Scenario::read)
        .transpose()?;
    let spec = file.map(|f| f.spec.collocation).unwrap_or_default();
    let mut s = Settings::default();
    if let Some(n) = a.points.or(spec.points) {
        s = s.with_points(n)?;
    }
    let transcription = match (a.transcription.as_deref(), spec.transcription) {
        (Some("trapezoidal"), _) | (None, Some(Transcription::Trapezoidal)) => {
            Transcription::Trapezoidal
        }
        (Some("hermite-simpson"), _) | (None, Some(Transcription::HermiteSimpson)) => {
            Transcription::HermiteSimpson
        }
        (Some(other), _) => {
            bail!("--transcription: unknown `{other}`; allowed: trapezoidal, hermite-simpson")
        }
        (None, None) => s.transcription(),
    };
    s = s.with_transcription(transcription);
    if let Some(e) = a.epsilon.or(spec.epsilon) {
        s = s.with_epsilon(e)?;
    }
    if let Some(l) = a.lean_limit_deg.or(spec.lean_limit_deg) {
        s = s.with_lean_limit_deg(l)?;
    }
    if let Some(t) = a.torque_limit.or(spec.torque_limit) {
        s = s.with_torque_limit(Some(t))?;
    }
    s = s.with_rest_at_end(a.rest_at_end || spec.rest_at_end.unwrap_or(false));
    if let Some(n) = a.sqp_iters.or(spec.max_iters) {
        s = s.with_max_iters(n)?;
    }
    // Progress (iteration, objective, violation) on a terminal, never with --json.
    s = s.with_verbose(!a.json && std::io::stderr().is_terminal());
    let init = match (a.init.as_deref(), spec.init) {
        (Some("plan"), _) | (None, Some(InitSpec::Plan)) => "plan",
        (Some("zeros"), _) | (None, Some(InitSpec::Zeros)) | (None, None) => "zeros",
        (Some(other), _) => bail!("--init: unknown `{other}`; allowed: zeros, plan"),
    };
    let guess = if init == "plan" {
        let p = (r.entry.plan)(r.preset.as_deref(), &r.sets, &r.desired, &r.request)
            .context("planning the warm start")?;
        seed::from_plan(&p)
    } else {
        InitialGuess::Zero
    };
    let sol = (r.entry.collocate)(r.preset.as_deref(), &r.sets, &r.desired, &guess, &s)?;
    let preset = r.preset.as_deref().unwrap_or(r.entry.default_preset);
    let names: Vec<&str> = r.sys.coordinates().iter().map(|c| c.name).collect();
    let doc = to_json(&sol, r.sys.name(), preset, init, &names);
    let plot = a.plot || r.plot;
    let out_dir = a
        .out
        .clone()
        .or(r.out.clone())
        .or_else(|| plot.then(|| PathBuf::from("out")));
    if let Some(dir) = &out_dir {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        let csv = dir.join("collocation.csv");
        std::fs::write(&csv, to_csv(&sol, &names))
            .with_context(|| format!("writing {}", csv.display()))?;
        let js = dir.join("collocation.json");
        std::fs::write(&js, serde_json::to_string_pretty(&doc)?)
            .with_context(|| format!("writing {}", js.display()))?;
        if plot {
            for f in crate::figures::collocation_figures(&sol, &r, s.lean_limit_deg(), dir)? {
                if !a.json {
                    eprintln!("wrote {}", f.display());
                }
            }
        }
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&doc)?);
    } else {
        println!(
            "system {} (preset {preset}), {} points, {}, init {init}",
            r.sys.name(),
            sol.t.len(),
            sol.transcription.as_str()
        );
        let detail = match &sol.status {
            Status::Failed(why) => format!(" ({why})"),
            _ => String::new(),
        };
        println!("status      {}{detail}", sol.status.as_str());
        println!("iterations  {}", sol.iterations);
        println!(
            "objective   {:.6e} (tracking {:.6e} m²)",
            sol.objective, sol.tracking
        );
        println!("violation   {:.3e}, KKT {:.3e}", sol.violation, sol.kkt);
        println!("RMSE world  {:.4} m", sol.rmse_world);
        println!("peak lean   {:.2}°", sol.peak_lean_deg);
        println!("time        {:.3} ms", sol.wall_time.as_secs_f64() * 1e3);
        if let Some(dir) = &out_dir {
            println!(
                "wrote       {}/collocation.csv, {}/collocation.json",
                dir.display(),
                dir.display()
            );
        }
    }
    // A solve that did not succeed is reported, and is a non-zero exit for scripts.
    match sol.status {
        Status::Solved => Ok(()),
        _ => bail!("collocation ended with status {}", sol.status.as_str()),
    }
}

fn to_json(s: &Solution, system: &str, preset: &str, init: &str, names: &[&str]) -> Value {
    json!({
        "system": system,
        "preset": preset,
        "init": init,
        "status": s.status.as_str(),
        "status_detail": format!("{:?}", s.status),
        "iterations": s.iterations,
        "objective": s.objective,
        "tracking": s.tracking,
        "violation": s.violation,
        "kkt": s.kkt,
        "rmse_world": s.rmse_world,
        "peak_lean_deg": s.peak_lean_deg,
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

fn to_csv(s: &Solution, names: &[&str]) -> String {
    let axes = ["x", "y"];
    let mut head = vec!["t".to_string()];
    for a in &axes[..s.world.ncols()] {
        head.push(format!("world_{a}_desired"));
        head.push(format!("world_{a}"));
    }
    for n in names {
        head.push(n.to_string());
        head.push(format!("{n}_dot"));
    }
    for c in 0..s.tau.ncols() {
        head.push(format!("tau_{}", names.get(c).copied().unwrap_or("u")));
    }
    let mut out = head.join(",");
    out.push('\n');
    for (k, t) in s.t.iter().enumerate() {
        let _ = write!(out, "{t}");
        for c in 0..s.world.ncols() {
            let _ = write!(out, ",{},{}", s.world_desired[(k, c)], s.world[(k, c)]);
        }
        for c in 0..s.q.ncols() {
            let _ = write!(out, ",{},{}", s.q[(k, c)], s.qd[(k, c)]);
        }
        for c in 0..s.tau.ncols() {
            let _ = write!(out, ",{}", s.tau[(k, c)]);
        }
        out.push('\n');
    }
    out
}
