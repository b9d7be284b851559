//! `shapeplan`: the command-line front end.
//!
//! ```text
//! shapeplan systems [--json]
//! shapeplan inspect --system NAME [--preset P] [--set name=value]... [--contributions ..]
//!                   [--qs v,..] [--qs-dot v,..] [--qs-ddot v,..] [--json]
//! shapeplan plan [--system NAME] [--trajectory line|bezier43|hold] [--to X[,Y]] [--duration T]
//!                [--dt DT] [--objective position|acceleration] [--method lm|nelder-mead|k0]
//!                [--contributions ..] [--constrain SHAPE=PROFILE].. [--scenario FILE] [--out DIR]
//!                [--plot] [--json]
//! shapeplan sweep --vary SETTING=A:B:N|v1,v2,.. [--vary ..] [plan's problem options]
//!                 [--out DIR] [--json]
//! shapeplan validate FILE
//! shapeplan simulate --scenario NAME [--mismatch mass=R,com=R] [--push FX,FY,T0,DT] [--friction]
//!                [--noise SEED[,DEG,DEG_S]] [--offset X[,Y]] [--open-loop] [--out DIR] [--json]
//! shapeplan experiments [--out docs/results]
//! shapeplan collocate [plan's problem options] [--points N] [--transcription T] [--epsilon E]
//!                  [--lean-limit-deg D] [--torque-limit U] [--rest-at-end] [--init zeros|plan]
//! shapeplan table2 [--runs R] [--points N] [--transcription trapezoidal|hermite-simpson]
//!                  [--out FILE.md] [--no-write] [--json]
//! shapeplan montecarlo [plan's problem options] [--trials N] [--seed S] [--shard K/N]
//!                  [--mismatch P] [--push-max F] [--push-duration D] [--noise DEG,DEG_S]
//!                  [--friction on|off] [--offset M] [--replan-hz HZ] [--out DIR] [--json]
//! shapeplan montecarlo merge DIR... --out DIR [--json]
//! ```

// First, so that its macros (`outln!`, `out!`, `note!`) are in scope in every module.
#[macro_use]
mod output;

mod animate_cmd;
mod args;
mod collocate_cmd;
mod montecarlo_cmd;
mod plan_cmd;
mod sim_cmd;
mod sweep_cmd;
mod table2_cmd;

use anyhow::{Context, Result};
use args::{parse_set, parse_vector};
use clap::{Parser, Subcommand};
use nalgebra::DMatrix;
use serde_json::json;
use shapeplan_core::Contributions;
use shapeplan_problem::{ShapeState, SystemChoice, registry};

/// Shape-space trajectory planning for shape-accelerated balancing robots
/// (Nagarajan & Hollis, IJRR 2013).
#[derive(Parser)]
#[command(name = "shapeplan", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Raise (or lower) a resource cap for this run, e.g. `--limit samples=1000000`; names:
    /// samples, collocation-points, bezier-points, simulation-steps, sweep-points, monte-carlo-trials,
    /// input-bytes, memory-bytes (defaults in docs/reliability.md). Repeatable.
    #[arg(long = "limit", value_name = "NAME=N", global = true)]
    limits: Vec<String>,
}

#[derive(Subcommand)]
enum Command {
    /// List the systems with their dimensions, coordinates, shape sets and presets.
    Systems {
        /// Print one JSON object instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Print a system's K⁰_qs (Eq. 16), K⁰_qx (Eqs. 19/24) and, given a state, Γ (Eq. 9) and Γ' (Eq. 15).
    Inspect(InspectArgs),
    /// Plan shape trajectories for a desired motion (Algorithm 1). With no arguments: Table II's
    /// problem (2 m in 5 s, nonic) on the ballbot.
    Plan(plan_cmd::PlanArgs),
    /// Plan over a grid of one or two settings (duration, distance, body share, system, a
    /// parameter) in parallel; writes sweep.csv and sweep.svg (docs/sweeps.md).
    Sweep(sweep_cmd::SweepArgs),
    /// Check a scenario file (docs/scenarios.md) without running it: every error names the
    /// file, line and field.
    Validate {
        /// The TOML scenario file.
        file: std::path::PathBuf,
    },
    /// Simulate a Section V scenario closed loop (Fig. 4) on the full nonlinear model.
    Simulate(sim_cmd::SimulateArgs),
    /// Run every Section V scenario and write experiments.md, plots and CSVs.
    Experiments(sim_cmd::ExperimentsArgs),
    /// The direct-collocation baseline (full dynamics, SQP with clarabel) on one problem: the
    /// same problem options and scenario files as `plan`, plus the baseline's settings.
    Collocate(collocate_cmd::CollocateArgs),
    /// Table II side by side: the shape planner against the direct-collocation baseline
    /// (SQP with clarabel, full dynamics) on the four systems; writes docs/results/table2.md.
    Table2(table2_cmd::Table2Args),
    /// Write the animated view of a plan or simulation (an output folder, plan.json,
    /// plan.csv or signals.csv) as one self-contained HTML file (docs/animation.md).
    Animate(animate_cmd::AnimateArgs),
    /// A Monte Carlo robustness study: N seeded trials (mismatch, push, noise, friction,
    /// offset) under open loop, Fig. 4 and replanning; `--shard K/N` and `montecarlo merge`
    /// split it across machines (docs/montecarlo.md).
    Montecarlo(montecarlo_cmd::MonteCarloArgs),
}

#[derive(clap::Args)]
struct InspectArgs {
    /// System name (see `shapeplan systems`).
    #[arg(long)]
    system: String,
    /// Parameter preset (default: the system's own).
    #[arg(long)]
    preset: Option<String>,
    /// Override a parameter, e.g. `--set m_b=60`. Repeatable.
    #[arg(long = "set", value_name = "NAME=VALUE", allow_hyphen_values = true)]
    sets: Vec<String>,
    /// Contribution ratios per shape set, e.g. `body=0.5,left-arm=0.25,right-arm=0.25`
    /// (default: body=1).
    #[arg(long, allow_hyphen_values = true)]
    contributions: Option<String>,
    /// Shape configuration q_s, comma-separated (rad).
    #[arg(long, allow_hyphen_values = true)]
    qs: Option<String>,
    /// Shape velocities q̇_s (rad/s).
    #[arg(long = "qs-dot", allow_hyphen_values = true)]
    qs_dot: Option<String>,
    /// Shape accelerations q̈_s (rad/s²).
    #[arg(long = "qs-ddot", allow_hyphen_values = true)]
    qs_ddot: Option<String>,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
}

fn main() -> std::process::ExitCode {
    // SIGPIPE stays ignored (Rust's default), so a closed pipe is an `io::Error` like any
    // other: on stdout it ends the command quietly (below), on stderr it is ignored and the
    // work and its files go on (docs/reliability.md, "Streams").
    let cli = Cli::parse();
    let outcome = args::set_limits(&cli.limits).and_then(|()| match cli.command {
        Command::Systems { json } => systems(json),
        Command::Inspect(args) => inspect(&args),
        Command::Plan(args) => plan_cmd::run(&args),
        Command::Sweep(args) => sweep_cmd::run(&args),
        Command::Validate { file } => plan_cmd::validate(&file),
        Command::Simulate(args) => sim_cmd::simulate(&args),
        Command::Experiments(args) => sim_cmd::experiments(&args),
        Command::Table2(args) => table2_cmd::run(&args),
        Command::Collocate(args) => collocate_cmd::run(&args),
        Command::Animate(args) => animate_cmd::run(&args),
        Command::Montecarlo(args) => montecarlo_cmd::run(&args),
    });
    // A result still buffered must reach stdout too: a failed flush is a failed run.
    match outcome.and_then(|()| Ok(output::flush()?)) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) if output::is_broken_pipe(&e) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            // Never `eprintln!`: with stderr full or closed it would panic (exit 101).
            note!("error: {}", output::one_line(&e));
            std::process::ExitCode::FAILURE
        }
    }
}

fn systems(json: bool) -> Result<()> {
    let mut out = Vec::new();
    for e in registry::SYSTEMS {
        let info = SystemChoice::new(e)
            .info()
            .with_context(|| format!("building {}", e.name))?;
        let d = e.dims;
        out.push(shapeplan_report::inspect::system_json(e, &info));
        if json {
            continue;
        }
        outln!("{}  ({})", e.name, e.about)?;
        outln!(
            "  n = {}, n_x = {}, n_s = {} (n_sa = {})",
            d.n,
            d.nx,
            d.ns,
            d.nsa
        )?;
        let coords: Vec<String> = info
            .coordinates
            .iter()
            .map(|c| format!("{} [{}]", c.name, c.unit))
            .collect();
        outln!("  coordinates: {}", coords.join(", "))?;
        let sets: Vec<String> = info
            .shape_sets
            .iter()
            .map(|s| {
                format!(
                    "{}{}",
                    s.name,
                    if s.actuated { "" } else { " (unactuated)" }
                )
            })
            .collect();
        outln!("  shape sets:  {}", sets.join(", "))?;
        outln!(
            "  presets:     {} (default {})",
            e.presets.join(", "),
            e.default_preset
        )?;
        outln!(
            "  parameters:  {}",
            e.params
                .iter()
                .map(|p| p.name)
                .collect::<Vec<_>>()
                .join(", ")
        )?;
        outln!()?;
    }
    if json {
        outln!(
            "{}",
            serde_json::to_string_pretty(&json!({ "systems": out }))?
        )?;
    }
    Ok(())
}

fn print_matrix(
    title: &str,
    row_names: &[&str],
    col_names: &[&str],
    m: &DMatrix<f64>,
) -> Result<()> {
    outln!("{title}")?;
    out!("{:>12}", "")?;
    for c in col_names {
        out!("{c:>14}")?;
    }
    outln!()?;
    for (r, name) in m.row_iter().zip(row_names) {
        out!("{name:>12}")?;
        for &v in r.iter() {
            // Print an exact zero as 0, not -0 (AD yields signed zeros).
            let v = if v == 0.0 { 0.0 } else { v };
            out!("{v:>14.6}")?;
        }
        outln!()?;
    }
    outln!()?;
    Ok(())
}

fn inspect(a: &InspectArgs) -> Result<()> {
    let choice = SystemChoice {
        entry: registry::find(&a.system)?,
        preset: a.preset.clone(),
        overrides: a
            .sets
            .iter()
            .map(|s| parse_set(s))
            .collect::<Result<Vec<_>, _>>()?,
    };
    let contributions = match &a.contributions {
        Some(text) => Contributions::parse(text)?,
        None => Contributions::body_only(),
    };
    let ns = choice.entry.dims.ns;
    let state = if a.qs.is_some() || a.qs_dot.is_some() || a.qs_ddot.is_some() {
        let get = |field: &str, v: &Option<String>| -> Result<Vec<f64>> {
            Ok(v.as_deref()
                .map_or_else(|| Ok(vec![0.0; ns]), |t| parse_vector(field, t))?)
        };
        Some(ShapeState {
            qs: get("qs", &a.qs)?,
            qs_dot: get("qs_dot", &a.qs_dot)?,
            qs_ddot: get("qs_ddot", &a.qs_ddot)?,
        })
    } else {
        None
    };
    let r = choice.inspect(&contributions, state.as_ref())?;
    let sys = &r.system;
    let (position, shape) = (sys.positions(), sys.shapes());
    if a.json {
        let obj = shapeplan_report::inspect::inspection_json(&r, &contributions, state.as_ref());
        outln!("{}", serde_json::to_string_pretty(&obj)?)?;
        return Ok(());
    }
    outln!("system {} (preset {})", sys.name, sys.preset)?;
    let params: Vec<String> = sys
        .parameters
        .iter()
        .map(|(k, v)| format!("{k} = {v}"))
        .collect();
    outln!("parameters: {}\n", params.join(", "))?;
    print_matrix(
        "K0_qs (Eq. 16): q̈_x = K0_qs q_s",
        &position,
        &shape,
        &r.k0_qs,
    )?;
    let contrib: Vec<String> = contributions
        .pairs()
        .iter()
        .map(|(k, v)| format!("{k}={v}"))
        .collect();
    print_matrix(
        &format!(
            "K0_qx (Eqs. 19/24), contributions {}: q_s = K0_qx q̈_x",
            contrib.join(",")
        ),
        &shape,
        &position,
        &r.k0_qx,
    )?;
    if let (Some(st), Some(gamma), Some(gamma_static)) = (&state, &r.gamma, &r.gamma_static) {
        outln!(
            "at q_s = {:?}, q̇_s = {:?}, q̈_s = {:?}:",
            st.qs,
            st.qs_dot,
            st.qs_ddot
        )?;
        for (i, name) in position.iter().enumerate() {
            outln!(
                "  Γ[{name}] = {:.9} rad/s²   Γ'[{name}] = {:.9} rad/s²",
                gamma[i],
                gamma_static[i]
            )?;
        }
    }
    Ok(())
}
