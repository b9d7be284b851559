//! A navigation file: the `[map]` table ([`MapSpec`]), the `[navigation]` table
//! ([`Navigation`]) and, optionally, the system by its registry name (docs/navigation.md).
//!
//! ```toml
//! system = "ballbot"
//! [map]
//! bounds = [[0.0, 0.0], [6.0, 4.0]]
//! resolution = 0.05
//! boxes = [{ min = [2.8, 0.0], max = [3.2, 3.0] }]
//! [navigation]
//! start = [1.0, 1.0]
//! goal = [5.0, 1.0]
//! margin = 0.05
//! ```

use crate::drive::Avoidance;
use crate::error::{ErrorKind, MapError};
use crate::map::Map;
use crate::movers::MoverSpec;
use crate::navigate::Navigation;
use crate::shapes::MapSpec;
use serde::Deserialize;
use shapeplan_problem::input::{self, Kind};
use shapeplan_problem::{Limits, Problem, SystemChoice, registry};
use std::path::Path;

/// A navigation file's tables.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NavFile {
    /// The system, by its registry name (default: the registry's default).
    pub system: Option<String>,
    /// The map.
    pub map: MapSpec,
    /// Where from, where to, the margin.
    pub navigation: Navigation,
    /// Moving obstacles (`[[movers]]`, [`mod@crate::movers`]).
    #[serde(default)]
    pub movers: Vec<MoverSpec>,
    /// The closed loop's checks and replans (`[avoidance]`, [`mod@crate::drive`]).
    #[serde(default)]
    pub avoidance: Avoidance,
}

/// A navigation file read and its map built: the tables and the map. A ROS map it names
/// (`map.file`) is read relative to its folder. Both files are read under `limits`' input
/// caps.
pub fn load(path: &Path, limits: &Limits) -> Result<(NavFile, Map), MapError> {
    let name = path.display().to_string();
    let text = input::read(path, Kind::Scenario, limits)
        .map_err(|e| MapError::new(ErrorKind::Read, &name, "(file)", e.reason))?;
    let nav = parse(&text, &name)?;
    let base = path.parent().unwrap_or(Path::new("."));
    let map = nav.map.map(&name, base, limits)?;
    Ok((nav, map))
}

/// The problem a navigation file's run starts from: its system (the registry's default when it
/// names none), its run under `limits`, every other setting the default. An unknown system is
/// a [`MapError`] of `file`'s field `system`.
pub fn problem(nav: &NavFile, file: &str, limits: &Limits) -> Result<Problem, MapError> {
    let system = match nav.system.as_deref() {
        Some(s) => registry::find(s)
            .map_err(|e| MapError::new(ErrorKind::Invalid, file, "system", e.to_string()))?,
        None => registry::DEFAULT,
    };
    Ok(Problem {
        system: SystemChoice::new(system),
        limits: *limits,
        ..Problem::default()
    })
}

/// A navigation file's text parsed; `file` names it in errors. Its points are written as its
/// map takes them ([`crate::line::check_points`]).
pub fn parse(text: &str, file: &str) -> Result<NavFile, MapError> {
    let mut nav: NavFile = parse_tables(text, file)?;
    if let Ok(doc) = text.parse::<toml::Table>() {
        crate::line::check_points(&doc, nav.map.line.is_some(), file)?;
    }
    crate::task::resolve(&mut nav.navigation, file)?;
    Ok(nav)
}

fn parse_tables(text: &str, file: &str) -> Result<NavFile, MapError> {
    toml::from_str(text).map_err(|e| {
        let reason = e.message().trim().to_string();
        let (field, kind) = match (reason.strip_prefix("missing field `"), e.span()) {
            (Some(rest), _) => (
                rest.split('`').next().unwrap_or("").to_string(),
                ErrorKind::Missing,
            ),
            (None, Some(span)) => {
                let line = text[..span.start.min(text.len())].lines().count().max(1);
                (format!("line {line}"), ErrorKind::Invalid)
            }
            (None, None) => ("(toml)".into(), ErrorKind::Invalid),
        };
        MapError::new(kind, file, field, reason)
    })
}
