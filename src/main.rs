//! `shapeplan`: the command-line front end. It parses argv (flags built from the one table of
//! settings, [`shapeplan_scenario::settings`]), calls the libraries and prints; every run is
//! described by one scenario document (docs/scenarios.md).
//!
//! ```text
//! shapeplan systems [--json]
//! shapeplan inspect --system NAME [--preset P] [--set name=value]... [--contributions ..]
//!                   [--qs v,..] [--qs-dot v,..] [--qs-ddot v,..] [--json]
//! shapeplan plan [--scenario NAME|FILE] [problem flags] [--out DIR] [--plot] [--animate] [--json]
//! shapeplan validate NAME|FILE
//! shapeplan collocate [--scenario NAME|FILE] [problem flags] [--points N] [--transcription T] ..
//! shapeplan simulate [--scenario NAME|FILE] [problem flags] [--mismatch ..] [--push ..]
//!                    [--friction ..] [--noise ..] [--seed S] [--offset X[,Y]] [--replan HZ] ..
//! shapeplan sweep --vary SETTING=A:B:N|v1,v2,.. [--vary ..] [problem flags] [--out DIR] [--json]
//! shapeplan montecarlo [--scenario NAME|FILE] [problem flags] [--trials N] [--seed S]
//!                      [--shard K/N] [--mismatch-max R] [--push-max F] .. [--out DIR] [--json]
//! shapeplan montecarlo merge DIR... --out DIR [--json]
//! shapeplan table2 [--runs R] [--points N] [--transcription T] [--out FILE.md] [--no-write]
//! shapeplan experiments [--out docs/results]
//! shapeplan animate PATH [--system NAME] [--preset P] [--set ..] [--out FILE.html]
//! shapeplan navigate FILE [--out DIR] [--json] [--simulate [--no-replan] | --crossings N [--seed S]]
//! ```

// First, so that its macros (`outln!`, `out!`, `note!`) are in scope in every module.
#[macro_use]
mod output;

mod animate_cmd;
mod cli;
mod collocate_cmd;
mod drive_cmd;
mod info_cmd;
mod montecarlo_cmd;
mod nav_scenario;
mod navigate_cmd;
mod plan_cmd;
mod progress;
mod provenance;
mod sim_cmd;
mod sweep_cmd;
mod table2_cmd;

use anyhow::Result;
use clap::ArgMatches;

fn run(m: &ArgMatches) -> Result<()> {
    let (name, sub) = m.subcommand().expect("a subcommand is required");
    // `--limit` checked before any work; each command reads it again where it needs it.
    cli::limits(sub)?;
    match name {
        "systems" => info_cmd::systems(cli::json(sub)),
        "inspect" => info_cmd::inspect(sub),
        "plan" => plan_cmd::run(sub),
        "validate" => plan_cmd::validate(
            sub.get_one::<String>("file").expect("required"),
            &cli::limits(sub)?,
        ),
        "collocate" => collocate_cmd::run(sub),
        "simulate" => sim_cmd::simulate(sub),
        "experiments" => sim_cmd::experiments(sub),
        "sweep" => sweep_cmd::run(sub),
        "montecarlo" => montecarlo_cmd::run(sub),
        "table2" => table2_cmd::run(sub),
        "animate" => animate_cmd::run(sub),
        "navigate" => navigate_cmd::run(sub),
        other => unreachable!("no command {other}"),
    }
}

fn main() -> std::process::ExitCode {
    // SIGPIPE stays ignored (Rust's default), so a closed pipe is an `io::Error` like any
    // other: on stdout it ends the command quietly (below), on stderr it is ignored and the
    // work and its files go on (docs/reliability.md, "Streams").
    let matches = cli::command().get_matches();
    // A result still buffered must reach stdout too: a failed flush is a failed run.
    match run(&matches).and_then(|()| Ok(output::flush()?)) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) if output::is_broken_pipe(&e) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            // Never `eprintln!`: with stderr full or closed it would panic (exit 101).
            note!("error: {}", output::one_line(&e));
            std::process::ExitCode::FAILURE
        }
    }
}
