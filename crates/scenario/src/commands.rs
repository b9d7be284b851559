//! What a command uses of a document: every key of a table the command reads is either one of
//! its settings or an error naming the key (a setting the command does not use is refused,
//! never dropped without a word). Keys of tables a command does not read are another
//! command's (a file can hold `[collocation]` for `collocate` and `[simulation]` for
//! `simulate`); `validate` checks those too.

use crate::settings::{self, Cmd};
use crate::{Scenario, ScenarioError};
use std::borrow::Cow;
use toml::de::{DeTable, DeValue};

/// Why `cmd` does not use `key`, where there is more to say than that it does not.
fn hint(cmd: Cmd, key: &str) -> &'static str {
    match (cmd, key) {
        (Cmd::Montecarlo, "simulation.mismatch") => {
            "each trial's mismatch is drawn within montecarlo.mismatch_max"
        }
        (Cmd::Montecarlo, "simulation.push") => {
            "each trial's push is drawn from montecarlo.push_max and montecarlo.push_duration"
        }
        (Cmd::Montecarlo, "simulation.offset") => {
            "each trial's offset is drawn within montecarlo.offset_max"
        }
        (Cmd::Montecarlo, "simulation.noise") => "the study's noise is montecarlo.noise",
        (Cmd::Montecarlo, "simulation.friction") => "the study's friction is montecarlo.friction",
        (Cmd::Montecarlo, "simulation.seed") => "the study's seed is montecarlo.seed",
        (Cmd::Montecarlo, "simulation.open_loop") => {
            "the study runs every architecture, with and without the outer loop"
        }
        (Cmd::Montecarlo | Cmd::Sweep, "output.plot") => "its figures are always written",
        (Cmd::Montecarlo | Cmd::Sweep, "output.animate") => "it writes no animation",
        (Cmd::Table2, _) => "Table II's problems are the paper's",
        _ => "",
    }
}

/// Checks that `cmd` uses every key the document gives in the tables it reads
/// ([`Cmd::reads`]); the first key it does not use is an error at its place.
pub fn check_uses(s: &Scenario, cmd: Cmd) -> Result<(), ScenarioError> {
    let root = s.doc.merged()?;
    check_navigation(s, cmd, root.get_ref())?;
    walk(s, cmd, root.get_ref(), "")
}

/// The navigation tables (docs/navigation.md, "Navigation scenarios"): `[map]` and
/// `[navigation]` are read whole by `simulate` and `montecarlo` (the navigation crate checks
/// their fields) and give the run's desired trajectory, so a `[trajectory]` beside them is
/// refused, as is one without the other; every other command that reads documents refuses
/// them, and `[[movers]]` and `[avoidance]` are `navigate --simulate`'s.
fn check_navigation(s: &Scenario, cmd: Cmd, root: &DeTable<'_>) -> Result<(), ScenarioError> {
    let has = |key: &str| root.get(key).is_some();
    if !cmd.reads_documents()
        || !(has("map") || has("navigation") || has("movers") || has("avoidance"))
    {
        return Ok(());
    }
    let runs = matches!(cmd, Cmd::Simulate | Cmd::Montecarlo);
    for key in ["map", "navigation"] {
        if has(key) && !runs {
            return Err(at(
                s,
                root,
                key,
                format!(
                    "not used by `shapeplan {}` (a navigation runs under `shapeplan navigate`, `simulate` and `montecarlo`)",
                    cmd.as_str()
                ),
            ));
        }
    }
    tables(s, root, &format!("`shapeplan {}`", cmd.as_str()))
}

/// The navigation tables' checks for a run that navigates a document (`simulate`,
/// `montecarlo`, a Python `Problem`), `user` naming it in the messages (``"`shapeplan
/// simulate`"``): `[[movers]]` and `[avoidance]` are refused (only `shapeplan navigate FILE
/// --simulate` runs them), as are `[map]` without `[navigation]` or the other way round, and
/// a `[trajectory]` beside them. Each error is at its key.
pub fn check_navigation_tables(s: &Scenario, user: &str) -> Result<(), ScenarioError> {
    let root = s.doc.merged()?;
    tables(s, root.get_ref(), user)
}

/// An error at the top-level key `key` of `root`, or about the file if it has none.
fn at(s: &Scenario, root: &DeTable<'_>, key: &str, reason: String) -> ScenarioError {
    match root.get_key_value(key) {
        Some((k, _)) => s.doc.error_at(k.span(), Some(key), reason),
        None => ScenarioError::File {
            file: s.doc.file().to_string(),
            reason: format!("{key}: {reason}"),
        },
    }
}

fn tables(s: &Scenario, root: &DeTable<'_>, user: &str) -> Result<(), ScenarioError> {
    let has = |key: &str| root.get(key).is_some();
    for key in ["movers", "avoidance"] {
        if has(key) {
            return Err(at(
                s,
                root,
                key,
                format!(
                    "not used by {user} (moving obstacles are `shapeplan navigate FILE --simulate`'s)"
                ),
            ));
        }
    }
    match (has("map"), has("navigation")) {
        (true, false) => {
            return Err(at(
                s,
                root,
                "map",
                "a map needs a [navigation] table (start, goal)".into(),
            ));
        }
        (false, true) => {
            return Err(at(
                s,
                root,
                "navigation",
                "a navigation needs a [map] table".into(),
            ));
        }
        _ => {}
    }
    if has("trajectory") && has("map") {
        return Err(at(
            s,
            root,
            "trajectory",
            "a navigation's desired trajectory is its route's: give [map] and [navigation], or a [trajectory]".into(),
        ));
    }
    Ok(())
}

fn walk(s: &Scenario, cmd: Cmd, table: &DeTable<'_>, prefix: &str) -> Result<(), ScenarioError> {
    for (k, v) in table.iter() {
        let name: &Cow<'_, str> = k.get_ref();
        let key = if prefix.is_empty() {
            name.to_string()
        } else {
            format!("{prefix}.{name}")
        };
        if prefix.is_empty() && (!cmd.reads(&key) || matches!(key.as_str(), "map" | "navigation")) {
            // The navigation tables: check_navigation.
            continue;
        }
        let row = settings::by_key(&key);
        if row.is_none()
            && let DeValue::Table(t) = v.get_ref()
        {
            walk(s, cmd, t, &key)?;
            continue;
        }
        let used = settings::covering(&key).is_some_and(|r| r.commands.contains(&cmd));
        if !used {
            let why = hint(cmd, &key);
            let reason = format!(
                "not used by `shapeplan {}`{}",
                cmd.as_str(),
                if why.is_empty() {
                    String::new()
                } else {
                    format!(" ({why})")
                }
            );
            return Err(s.doc.error_at(k.span(), Some(&key), reason));
        }
    }
    Ok(())
}
