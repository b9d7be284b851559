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
    walk(s, cmd, root.get_ref(), "")
}

fn walk(s: &Scenario, cmd: Cmd, table: &DeTable<'_>, prefix: &str) -> Result<(), ScenarioError> {
    for (k, v) in table.iter() {
        let name: &Cow<'_, str> = k.get_ref();
        let key = if prefix.is_empty() {
            name.to_string()
        } else {
            format!("{prefix}.{name}")
        };
        if prefix.is_empty() && !cmd.reads(&key) {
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
