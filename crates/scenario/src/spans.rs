//! Places in the file: line and column of a span, the key on a line, and errors that point
//! at the value, the key in a settings table, or the system entry they are about.

use crate::{Scenario, ScenarioError};
use std::ops::Range;

/// 1-based line and column of byte `offset` in `text`.
pub fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    // Spans from toml are on char boundaries; stay safe if one is not.
    let before = text.get(..offset).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

/// The key written at the start of the line containing `offset` (`a` in `a = 1`), if any.
pub(crate) fn key_on_line(text: &str, offset: usize) -> Option<String> {
    let offset = offset.min(text.len());
    let start = text.get(..offset)?.rfind('\n').map_or(0, |i| i + 1);
    let line = text.get(start..)?.lines().next()?;
    let (key, _) = line.split_once('=')?;
    let key = key.trim();
    (!key.is_empty() && !key.starts_with('[') && !key.starts_with('#')).then(|| key.to_string())
}

impl Scenario {
    /// An error at `span` (of the merged document), about `field` (dotted).
    pub fn error_at(
        &self,
        span: Range<usize>,
        field: &str,
        reason: impl Into<String>,
    ) -> ScenarioError {
        self.doc.error_at(span, Some(field), reason)
    }

    /// An error at the key `table.key` (the deepest part of it the document has), about
    /// `table.key`; about the document as a whole if it has no such key.
    pub fn error_at_key(&self, table: &str, key: &str, reason: impl Into<String>) -> ScenarioError {
        self.error_at_key_as(table, key, &format!("{table}.{key}"), reason)
    }

    /// As [`Scenario::error_at_key`], reporting the field as `field` (e.g.
    /// `simulation.push.duration` at the key of `push`).
    pub fn error_at_key_as(
        &self,
        table: &str,
        key: &str,
        field: &str,
        reason: impl Into<String>,
    ) -> ScenarioError {
        self.error_at_path(&format!("{table}.{key}"), field, reason)
    }

    /// An error at the deepest part of the key `path` (dotted, `constrain[1].shape` form) the
    /// document has, about `field`.
    pub fn error_at_path(
        &self,
        path: &str,
        field: &str,
        reason: impl Into<String>,
    ) -> ScenarioError {
        match self.doc.key_span(path) {
            Some((key, _)) => self.error_at(key, field, reason),
            None => ScenarioError::File {
                file: self.doc.file().to_string(),
                reason: format!("{field}: {}", reason.into()),
            },
        }
    }

    /// Wraps an error found while building the system (unknown name, bad parameter) so that it
    /// points at the `system`, `preset` or `[set]` entry it is about.
    pub fn system_error(&self, err: impl std::fmt::Display) -> ScenarioError {
        let msg = err.to_string();
        let place = self
            .spec
            .set
            .iter()
            .find(|(k, _)| msg.contains(k.as_str()))
            .map(|(k, v)| (v.span(), format!("set.{k}")))
            .or_else(|| {
                self.spec
                    .preset
                    .as_ref()
                    .filter(|p| msg.contains(p.get_ref().as_str()))
                    .map(|p| (p.span(), "preset".to_string()))
            })
            .or_else(|| {
                self.spec
                    .system
                    .as_ref()
                    .map(|s| (s.span(), "system".into()))
            });
        match place {
            Some((span, field)) => self.error_at(span, &field, msg),
            None => ScenarioError::File {
                file: self.doc.file().to_string(),
                reason: msg,
            },
        }
    }

    /// A navigation error's message about a field of this document's own `[map]`,
    /// `[navigation]` or `system` (`FILE: FIELD: REASON`, as the navigation crate writes them)
    /// placed at that key, `FILE:LINE:COLUMN: FIELD: REASON`, as the rest of a document's
    /// errors are (at the deepest part of the key the document has); none for a message about
    /// another file (a ROS map's YAML or image) or without a field of the document. One
    /// function for the CLI's navigation scenarios and Python's `Problem` of one.
    pub fn placed(&self, message: &str) -> Option<ScenarioError> {
        let rest = message.strip_prefix(self.file())?.strip_prefix(": ")?;
        let (field, reason) = rest.split_once(": ")?;
        let root = field.split(['.', '[']).next()?;
        if !matches!(root, "map" | "navigation" | "system") || !self.document().has(root) {
            return None;
        }
        Some(self.error_at_path(field, field, reason))
    }
}
