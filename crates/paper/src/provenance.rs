//! Where a generated report came from: the machine, the commit, the date.
//!
//! A plain value that the caller gathers and passes in (the CLI does, at the edge:
//! `src/provenance.rs` runs `git` and reads the clock). This crate runs no program and reads
//! no file for it, so a report is a function of its inputs, and a test can give a fixed one.

/// The machine, commit and date a report names.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Provenance {
    /// The CPU, the cores available and the OS, e.g. `AMD EPYC 7B13, 2 cores available, linux`.
    pub machine: String,
    /// The commit, e.g. `73ba372` or `73ba372 (with uncommitted changes)`.
    pub commit: String,
    /// The date and time, e.g. `2025-01-31 12:00 UTC`.
    pub date: String,
}

impl Provenance {
    /// Every field `unknown`: for a caller that cannot or will not say.
    pub fn unknown() -> Self {
        Self {
            machine: "unknown".into(),
            commit: "unknown".into(),
            date: "unknown".into(),
        }
    }
}
