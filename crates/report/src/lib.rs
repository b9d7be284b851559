//! # shapeplan-report
//!
//! What shapeplan writes, for every front end: a plan ([`plan`]), a collocation solution
//! ([`collocation`]) and a closed-loop simulation ([`simulation`]) as CSV tables, JSON
//! documents and SVG figures. Each function returns [`File`]s (a name and its contents);
//! [`write_files`] puts a set of them into a folder, so what is written and where stay
//! separate; it is the one way shapeplan writes output, and it replaces a set atomically
//! ([`atomic`]).
//!
//! ```
//! use shapeplan_problem::Problem;
//!
//! let planned = Problem::default().plan().unwrap(); // Table II on the ballbot
//! let files = shapeplan_report::plan::files(&planned, true).unwrap();
//! let names: Vec<&str> = files.iter().map(|f| f.name.as_str()).collect();
//! assert_eq!(names, ["plan.csv", "plan.json", "position.svg", "shapes.svg", "j_history.svg"]);
//! let doc = shapeplan_report::plan::json(&planned);
//! assert_eq!(doc["system"], "ballbot");
//! assert_eq!(doc["samples"]["t"].as_array().unwrap().len(), 501);
//! ```

#![warn(missing_docs)]

pub mod atomic;
pub mod collocation;
pub mod csv;
pub mod doc;
mod figure;
pub mod inspect;
pub mod plan;
pub mod simulation;
pub mod svg;
mod table;

use std::path::{Path, PathBuf};
use thiserror::Error;

/// Why a report could not be made or written.
#[derive(Debug, Error)]
pub enum ReportError {
    /// A figure could not be drawn.
    #[error(transparent)]
    Plot(#[from] shapeplan_plot::PlotError),
    /// A document could not be serialised.
    #[error("serialising {name}: {source}")]
    Json {
        /// The file.
        name: String,
        /// The cause.
        source: serde_json::Error,
    },
    /// An output folder or file that cannot be used, found before any work
    /// ([`atomic::check_output`]): the path and why.
    #[error("{}", located(.path, .reason))]
    Output {
        /// The path (empty when none was given).
        path: String,
        /// What is wrong.
        reason: String,
    },
    /// A file or folder could not be written.
    #[error("writing {path}: {source}")]
    Io {
        /// The path.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
}

fn located(path: &str, reason: &str) -> String {
    if path.is_empty() {
        reason.to_string()
    } else {
        format!("{path}: {reason}")
    }
}

/// One output file: its name (relative to the output folder) and contents.
#[derive(Clone, Debug, PartialEq)]
pub struct File {
    /// File name, e.g. `plan.csv`.
    pub name: String,
    /// The contents.
    pub contents: String,
}

impl File {
    /// A file called `name` holding `contents`.
    pub fn new(name: impl Into<String>, contents: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            contents: contents.into(),
        }
    }

    /// A JSON document, pretty-printed.
    pub fn json(name: &str, doc: &impl serde::Serialize) -> Result<Self, ReportError> {
        let contents = serde_json::to_string_pretty(doc).map_err(|source| ReportError::Json {
            name: name.to_string(),
            source,
        })?;
        Ok(Self::new(name, contents))
    }
}

/// Writes `files` into `dir` (created if needed, as are the sub-folders that names like
/// `body-line/signals.csv` give) and returns their paths, in order.
///
/// The set is replaced as a set ([`atomic`]): under a lock on the folder, every file is
/// written to a staging folder first and renamed into place only when all are written, so an
/// interrupted or failed run leaves the previous complete set, and two runs into one folder
/// cannot interleave. Files of the folder that are not in the set are left alone.
pub fn write_files(dir: &Path, files: &[File]) -> Result<Vec<PathBuf>, ReportError> {
    atomic::replace_set(dir, files)
}

/// `files` with every name put under the folder `prefix` (`prefix/name`).
pub fn under(prefix: &str, files: Vec<File>) -> Vec<File> {
    files
        .into_iter()
        .map(|f| File::new(format!("{prefix}/{}", f.name), f.contents))
        .collect()
}
