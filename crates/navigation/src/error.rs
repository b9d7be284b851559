//! Map and navigation errors: one line naming the file, the field and the reason.

use thiserror::Error;

/// The class of a [`MapError`], for callers (and tests) that act on the kind of fault.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ErrorKind {
    /// A file could not be read (missing image, not a regular file, over the cap).
    Read,
    /// A required field is absent.
    Missing,
    /// A field's value is malformed or out of its range.
    Invalid,
    /// Fields that disagree with each other (thresholds, image sizes, bounds).
    Inconsistent,
    /// A point (start, goal, waypoint) inside an obstacle.
    Blocked,
    /// A point off the map.
    OffMap,
    /// No route reaches the goal.
    Unreachable,
}

/// A bad map or an impossible request on a map.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
#[error("{file}: {field}: {reason}")]
pub struct MapError {
    /// The class of the fault.
    pub kind: ErrorKind,
    /// The file it is about (a map's YAML or image, a scenario file), as the user named it.
    pub file: String,
    /// The field, as the user wrote it (`image`, `occupied_thresh`, `map.circles[1].radius`,
    /// `navigation.goal`).
    pub field: String,
    /// What is wrong.
    pub reason: String,
}

impl MapError {
    /// An error of `kind` about `field` of `file`.
    pub fn new(
        kind: ErrorKind,
        file: impl Into<String>,
        field: impl Into<String>,
        reason: impl Into<String>,
    ) -> Self {
        Self {
            kind,
            file: file.into(),
            field: field.into(),
            reason: reason.into(),
        }
    }
}
