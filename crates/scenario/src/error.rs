//! What is wrong with a scenario file.

use thiserror::Error;

/// What is wrong with a scenario file.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ScenarioError {
    /// An error at a place in the file.
    #[error("{file}:{line}:{column}: {field}: {reason}")]
    At {
        /// File name as given.
        file: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The field (dotted path where known).
        field: String,
        /// What is wrong and what is allowed.
        reason: String,
    },
    /// An error about a value given on the command line or as a Python keyword.
    #[error("{given}: {reason}")]
    Given {
        /// The flag or keyword as written (`--noise`, `--set m_b`, `noise`).
        given: String,
        /// The document's key it is about (dotted).
        field: String,
        /// The part of the given value it is about, below the given key (`rate_deg_s` of
        /// `--noise`), if it is about a part.
        part: Option<String>,
        /// What is wrong and what is allowed.
        reason: String,
    },
    /// An error about the file as a whole (unreadable, or no place known).
    #[error("{file}: {reason}")]
    File {
        /// File name as given.
        file: String,
        /// What is wrong.
        reason: String,
    },
}
