//! Scenario documents: one TOML schema, the one description of a run for every command
//! (`plan`, `validate`, `collocate`, `simulate`, `sweep`, `montecarlo`, `table2`), read into
//! the typed [`Problem`] and the study, sweep and table settings around it.
//!
//! A [`Document`] is a file's text (or none) with values given on top of it at its keys, by
//! command-line flags or Python keywords: every flag is a row of the one table of settings
//! ([`settings::SETTINGS`]: key, flag, Python keyword, short form, default, unit, commands),
//! its text turned into the document's value by the row's [`Grammar`] and read by the same
//! deserializer and converter as the file's, so a setting has one format, default, check and
//! message whoever gives it. Errors name the file, line and column, or the flag or keyword as
//! the user wrote it.
//!
//! A scenario names the system (and preset and parameter overrides), the desired trajectory
//! (any kind the trajectory crate has, sequences included), contribution ratios, constrained
//! shapes with their profiles, the planner's, the collocation baseline's and the simulation's
//! settings, and outputs. The schema is documented in `docs/scenarios.md`; the files under
//! `examples/scenarios/` are loaded by the tests.
//!
//! [`Scenario::parse`] checks the syntax, the fields (unknown ones are errors, never ignored)
//! and the numbers; [`Scenario::problem`] checks everything that needs the system (names,
//! parameters, ratios, shapes, profiles, every setting) and returns the problem. Every error
//! names the file, the line and column, the field and what is allowed. Parsing never panics
//! (a `cargo fuzz` target under `fuzz/` and a property test feed it arbitrary text).
//!
//! ```
//! use shapeplan_scenario::Scenario;
//!
//! let text = r#"
//! system = "ballbot"
//! preset = "ijrr2014"
//!
//! [trajectory]
//! kind = "line"
//! to = [2.0, 0.0]
//! duration = 5.0
//!
//! [planner]
//! dt = 0.01
//! "#;
//! let problem = Scenario::parse("table2.toml", text).unwrap().problem().unwrap();
//! assert_eq!(problem.system.entry.name, "ballbot");
//! assert_eq!(problem.desired().unwrap().duration(), 5.0);
//! assert_eq!(problem.planner.dt(), 0.01);
//!
//! // A typo is an error naming file, line and field, with what is allowed.
//! let bad = Scenario::parse("bad.toml", "sytem = \"ballbot\"\n").unwrap_err();
//! let msg = bad.to_string();
//! assert!(msg.starts_with("bad.toml:1:1:"), "{msg}");
//! assert!(msg.contains("sytem") && msg.contains("system"), "{msg}");
//!
//! // A flag is a key: laid onto the document, read as the file's value is.
//! use shapeplan_scenario::{Document, settings};
//! let mut doc = Document::parse("table2.toml", text).unwrap();
//! doc.flag(settings::by_key("planner.dt").unwrap(), "0.02").unwrap();
//! doc.flag(settings::by_key("simulation.noise").unwrap(), "0.05,-1").unwrap();
//! let problem = doc.scenario().unwrap().problem();
//! assert_eq!(
//!     problem.unwrap_err().to_string(),
//!     "--noise: rate_deg_s: must be non-negative and finite, got -1"
//! );
//! ```

#![warn(missing_docs)]

mod commands;
mod convert;
mod document;
mod error;
pub mod grammar;
pub mod named;
pub mod schema;
pub mod settings;
mod spans;
mod study;
#[cfg(test)]
mod tests;

pub use commands::{check_navigation_tables, check_uses};
pub use document::{Document, Origin};
pub use error::ScenarioError;
pub use grammar::Grammar;
pub use schema::Spec;
pub use settings::{Cmd, SETTINGS, Setting};
pub use shapeplan_problem::Problem;
pub use spans::line_column;
pub use study::{StudySettings, Table2Settings};

use serde::Deserialize as _;
use shapeplan_problem::limits::Limits;
use std::path::Path;

/// A parsed scenario document: its [`Spec`], and the document, so that later (semantic)
/// errors can point into the file or at the flag.
#[derive(Debug, Clone)]
pub struct Scenario {
    doc: Document,
    /// The parsed contents.
    pub spec: Spec,
}

impl Scenario {
    /// Reads and parses a file ([`Document::read`]: at most the input cap of `limits`, which
    /// the scenario's problem keeps).
    pub fn read(path: &Path, limits: &Limits) -> Result<Self, ScenarioError> {
        Document::read(path, limits)?.scenario()
    }

    /// Parses `text` (named `file` in errors). Syntax, unknown fields, wrong types and numbers
    /// that are not finite are errors here; what needs a system (names, parameters, ratios)
    /// is checked where the system is known.
    pub fn parse(file: &str, text: &str) -> Result<Self, ScenarioError> {
        Document::parse(file, text)?.scenario()
    }

    /// The file name as given.
    pub fn file(&self) -> &str {
        self.doc.file()
    }

    /// The document read.
    pub fn document(&self) -> &Document {
        &self.doc
    }

    /// The navigation the document describes, as a navigation file's text (`system`, `[map]`,
    /// `[navigation]`: what `shapeplan_navigation::file::parse` reads), when it has `[map]`
    /// and `[navigation]` (docs/navigation.md, "Navigation scenarios"); none otherwise.
    pub fn navigation_text(&self) -> Option<String> {
        let (map, nav) = (self.spec.map.as_ref()?, self.spec.navigation.as_ref()?);
        let mut t = toml::Table::new();
        if let Some(system) = &self.spec.system {
            t.insert(
                "system".into(),
                toml::Value::String(system.get_ref().clone()),
            );
        }
        t.insert("map".into(), map.get_ref().clone());
        t.insert("navigation".into(), nav.get_ref().clone());
        toml::to_string(&t).ok()
    }
}

impl Document {
    /// The document `--scenario text` names: a file (read, [`Document::read`]) or a built-in
    /// scenario ([`named`]), its run under `limits`. The phased scenario (`arms-lateral`) and
    /// unknown names are errors naming what is allowed.
    pub fn scenario_named(text: &str, limits: &Limits) -> Result<Self, ScenarioError> {
        if named::is_file(text) {
            return Self::read(Path::new(text), limits);
        }
        match named::named(text) {
            Some(doc) => Ok(Self::parse(text, doc)?.with_limits(*limits)),
            None if text == named::PHASED => Err(ScenarioError::File {
                file: text.to_string(),
                reason: "is planned in two phases, one per arm (Sec. V-B), which no scenario document describes: only `shapeplan simulate` and `shapeplan experiments` run it".into(),
            }),
            None => Err(ScenarioError::File {
                file: text.to_string(),
                reason: format!(
                    "no such file, and no built-in scenario of that name; built-in: {}",
                    named::names()
                ),
            }),
        }
    }
}

impl Document {
    /// Lays `text`, the value of flag `--NAME` of `setting`, onto the document at the
    /// setting's key, written by its grammar ([`Grammar::write`]); errors name the flag.
    pub fn flag(&mut self, setting: &Setting, text: &str) -> Result<(), ScenarioError> {
        let (Some(key), Some(flag)) = (setting.key, setting.flag) else {
            return Ok(());
        };
        // `--set m_b=heavy` is about `--set m_b`.
        let given = match (setting.grammar, text.split_once('=')) {
            (Grammar::Assign, Some((name, _))) if !name.trim().is_empty() => {
                format!("--{flag} {}", name.trim())
            }
            _ => format!("--{flag}"),
        };
        let written = setting
            .grammar
            .write(text)
            .map_err(|reason| ScenarioError::Given {
                given,
                field: key.to_string(),
                part: None,
                reason,
            })?;
        if setting.trajectory {
            self.clear("trajectory");
        }
        match written.name {
            Some(name) => self.set(
                &format!("{key}.{name}"),
                written.value,
                Origin::Flag(format!("--{flag} {name}")),
            ),
            None if setting.repeat => {
                let origin = match setting.grammar {
                    Grammar::Constrain | Grammar::Text => format!("--{flag} {}", text.trim()),
                    _ => format!("--{flag}"),
                };
                self.push(key, written.value, Origin::Flag(origin));
                Ok(())
            }
            None => self.set(key, written.value, Origin::Flag(format!("--{flag}"))),
        }
    }

    /// The document read: the given values laid over the file, deserialized and its numbers
    /// checked.
    pub fn scenario(self) -> Result<Scenario, ScenarioError> {
        let table = self.merged()?;
        let spec = Spec::deserialize(toml::de::Deserializer::from(table))
            .map_err(|e| self.toml_error(&e))?;
        let s = Scenario { doc: self, spec };
        s.check_numbers()?;
        Ok(s)
    }
}
