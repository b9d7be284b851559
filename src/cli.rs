//! The command line, built from the one table of settings
//! ([`shapeplan_scenario::settings::SETTINGS`]): every command's flags, their `--help`, and
//! how the flags given become the scenario document the command runs (each flag laid onto the
//! document at its key, its text read by the same parser as a file's value).

use anyhow::Result;
use clap::{Arg, ArgAction, ArgMatches, Command};
use shapeplan_problem::Limits;
use shapeplan_scenario::settings::{self, Cmd, Setting};
use shapeplan_scenario::{Document, Grammar, Scenario, check_uses};

/// One flag of the table.
fn arg(s: &'static Setting) -> Arg {
    let flag = s.flag.expect("a flag");
    let a = Arg::new(flag).long(flag).help(settings::help(s));
    match s.grammar {
        Grammar::Switch | Grammar::Negated => a.action(ArgAction::SetTrue),
        _ => a
            .value_name(s.value_name())
            .allow_hyphen_values(true)
            // A flag that sets one value, given twice, is refused by clap: which value was
            // meant is not ours to guess.
            .action(if s.repeat {
                ArgAction::Append
            } else {
                ArgAction::Set
            }),
    }
}

/// `c` with the flags of `cmd`.
fn with_flags(c: Command, cmd: Cmd) -> Command {
    c.args(settings::flags_of(cmd).map(arg))
}

/// The whole command line.
pub fn command() -> Command {
    let json = || {
        Arg::new("json")
            .long("json")
            .action(ArgAction::SetTrue)
            .help("Print one JSON object instead of a table")
    };
    let cmd = |c: Cmd, about: &'static str| with_flags(Command::new(c.as_str()).about(about), c);
    Command::new("shapeplan")
        .version(env!("CARGO_PKG_VERSION"))
        .about("Shape-space trajectory planning for shape-accelerated balancing robots (Nagarajan & Hollis, IJRR 2013)")
        .subcommand_required(true)
        .arg_required_else_help(true)
        .arg(
            Arg::new("limit")
                .long("limit")
                .value_name("NAME=N")
                .global(true)
                .action(ArgAction::Append)
                .help("Raise (or lower) a resource cap for this run, e.g. `--limit samples=1000000`; names: samples, collocation-points, bezier-points, simulation-steps, sweep-points, monte-carlo-trials, input-bytes, memory-bytes (defaults in docs/reliability.md). Repeatable, each name once"),
        )
        .subcommand(
            Command::new("systems")
                .about("List the systems with their dimensions, coordinates, shape sets and presets")
                .arg(json()),
        )
        .subcommand(cmd(Cmd::Inspect, "Print a system's K⁰_qs (Eq. 16), K⁰_qx (Eqs. 19/24) and, given a state, Γ (Eq. 9) and Γ' (Eq. 15)").mut_arg("system", |a| a.required(true)))
        .subcommand(cmd(Cmd::Plan, "Plan shape trajectories for a desired motion (Algorithm 1). With no arguments: Table II's problem (2 m in 5 s, nonic) on the ballbot"))
        .subcommand(cmd(Cmd::Sweep, "Plan over a grid of one or two settings (duration, distance, body share, system, a parameter) in parallel; writes sweep.csv and sweep.svg (docs/sweeps.md)"))
        .subcommand(
            Command::new("validate")
                .about("Check a scenario document (docs/scenarios.md) as the runs would, without running them: every error names the file, line and key")
                .arg(Arg::new("file").required(true).value_name("NAME|FILE").help("The scenario: a TOML file or a built-in scenario's name")),
        )
        .subcommand(cmd(Cmd::Simulate, "Plan a problem and simulate it closed loop (Fig. 4) on the full nonlinear model: a Section V scenario by name, a scenario file, or the problem's flags"))
        .subcommand(cmd(Cmd::Experiments, "Run every Section V scenario and write experiments.md, plots and CSVs"))
        .subcommand(cmd(Cmd::Collocate, "The direct-collocation baseline (full dynamics, SQP with clarabel) on one problem: the same problem as `plan`, plus the baseline's settings"))
        .subcommand(cmd(Cmd::Table2, "Table II side by side: the shape planner against the direct-collocation baseline (SQP with clarabel, full dynamics) on the paper's four systems; writes docs/results/table2.md"))
        .subcommand(
            cmd(Cmd::Animate, "Write the animated view of a plan or simulation (an output folder, plan.json, plan.csv or signals.csv) as one self-contained HTML file (docs/animation.md)")
                .arg(Arg::new("path").required(true).value_name("PATH").help("An output folder of `plan --out` or `simulate --out`, or a plan.json, plan.csv or signals.csv file"))
                .arg(Arg::new("out").long("out").value_name("FILE").help("The HTML file to write. Default: animation.html in the input's folder")),
        )
        .subcommand(
            Command::new("navigate")
                .about("Navigate a map (docs/navigation.md): a route that keeps the footprint clear, the desired trajectory along it, and the fastest timing whose planned footprint (leaning body and arms included) clears the map by the margin")
                .arg(Arg::new("file").required(true).value_name("FILE").help("A navigation file: [map] (a ROS map_server YAML file and/or circles, boxes, polygons), [navigation] (start, goal, margin) and optionally system = NAME"))
                .arg(Arg::new("out").long("out").value_name("DIR").help("Write plan.csv, plan.json, route.csv, clearance.csv and navigation.json here"))
                .args(crate::drive_cmd::args())
                .arg(json()),
        )
        .subcommand(
            cmd(Cmd::Montecarlo, "A Monte Carlo robustness study: N seeded trials (mismatch, push, noise, friction, offset) under open loop, Fig. 4 and replanning; `--shard K/N` and `montecarlo merge` split it across machines (docs/montecarlo.md)")
                .args_conflicts_with_subcommands(true)
                .subcommand(
                    Command::new("merge")
                        .about("Combine the shard folders of one study into its summary (byte-identical to a single run's): every shard 1/N … N/N exactly once, same seed, settings and version")
                        .arg(Arg::new("dirs").required(true).num_args(1..).value_name("DIR").help("The shard folders"))
                        .arg(Arg::new("out").long("out").required(true).value_name("DIR").help("Output folder of the whole study"))
                        .arg(json()),
                ),
        )
}

/// The document the flags of `cmd` describe: the `--scenario` document (a file or a built-in
/// scenario) if given, with every flag given laid over it at its key.
pub fn document(cmd: Cmd, m: &ArgMatches) -> Result<Document> {
    let limits = limits(m)?;
    let mut doc = match scenario_flag(m) {
        Some(text) => Document::scenario_named(text, &limits)?,
        None => Document::new().with_limits(limits),
    };
    lay_flags(cmd, m, &mut doc)?;
    Ok(doc)
}

/// Lays the flags of `cmd` given in `m` onto `doc`.
pub fn lay_flags(cmd: Cmd, m: &ArgMatches, doc: &mut Document) -> Result<()> {
    for s in settings::flags_of(cmd).filter(|s| s.key.is_some()) {
        let flag = s.flag.expect("a flag");
        match s.grammar {
            Grammar::Switch | Grammar::Negated => {
                if m.get_flag(flag) {
                    doc.flag(s, "")?;
                }
            }
            _ => {
                for v in m.get_many::<String>(flag).into_iter().flatten() {
                    doc.flag(s, v)?;
                }
            }
        }
    }
    Ok(())
}

/// `--scenario`, if the command takes it and it is given.
pub fn scenario_flag(m: &ArgMatches) -> Option<&String> {
    m.try_get_one::<String>("scenario").ok().flatten()
}

/// The document of `cmd` read, with what `cmd` does not use of it refused.
pub fn scenario(cmd: Cmd, m: &ArgMatches) -> Result<Scenario> {
    let s = document(cmd, m)?.scenario()?;
    check_uses(&s, cmd)?;
    Ok(s)
}

/// Whether `--json` is given.
pub fn json(m: &ArgMatches) -> bool {
    m.try_get_one::<bool>("json")
        .ok()
        .flatten()
        .copied()
        .unwrap_or(false)
}

/// The resource caps of this run ([`shapeplan_problem::limits`]): the defaults with each
/// `--limit NAME=N` flag of `m` laid on; a name given twice is refused. A value passed down
/// with the run (the document, its problem, study and sweep, and each reader), not a process
/// global.
pub fn limits(m: &ArgMatches) -> Result<Limits> {
    let mut limits = Limits::default();
    let mut seen: Vec<String> = Vec::new();
    for f in m.get_many::<String>("limit").into_iter().flatten() {
        let (name, value) = f
            .split_once('=')
            .ok_or_else(|| anyhow::anyhow!("--limit `{f}`: expected NAME=N"))?;
        let name = name.trim();
        if seen.iter().any(|n| n == name) {
            anyhow::bail!("--limit {name}: given more than once");
        }
        seen.push(name.to_string());
        let value: u64 = value.trim().parse().map_err(|_| {
            anyhow::anyhow!("--limit {name}: `{}` is not a whole number", value.trim())
        })?;
        limits.set(name, value)?;
    }
    Ok(limits)
}
