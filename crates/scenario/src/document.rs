//! The scenario document: a file's text (or none) with values given on top of it, by
//! command-line flags or Python keywords, each at a key of the document.
//!
//! A given value is TOML value text (a flag's text is turned into it by its setting's
//! [`Grammar`](crate::settings::Grammar)), parsed by the same TOML parser as the file and laid
//! into the file's table at its key, so the one deserializer and the one converter read file
//! and flags alike: same defaults, same checks, same messages. Each given value is placed, for
//! its spans, after the file's text in one *virtual source* (the file, then each value on a
//! line of its own), so any error's span tells whether it is about the file (line and column)
//! or about a flag or keyword (named as the user wrote it).

use crate::ScenarioError;
use crate::spans::{key_on_line, line_column};
use shapeplan_problem::limits::Limits;
use std::borrow::Cow;
use std::ops::Range;
use std::path::Path;
use toml::Spanned;
use toml::de::{DeArray, DeTable, DeValue};

/// Where a given value came from, as the user wrote it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Origin {
    /// A command-line flag, e.g. `--noise` (or `--set m_b`).
    Flag(String),
    /// A keyword argument of a Python function, e.g. `noise`.
    Keyword(String),
}

impl std::fmt::Display for Origin {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Origin::Flag(s) | Origin::Keyword(s) => f.write_str(s),
        }
    }
}

/// One value given on top of the file.
#[derive(Clone, Debug)]
struct Given {
    /// Its key, e.g. `["simulation", "noise"]`.
    key: Vec<String>,
    /// TOML value text.
    value: String,
    /// Who gave it.
    origin: Origin,
    /// One entry of a list (`--constrain`, `--vary`): the list's entries given on top of the
    /// file replace the file's list.
    entry: bool,
}

/// A place a span points at.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Place<'a> {
    /// In the file, 1-based line and column.
    File(usize, usize),
    /// In a given value: its origin and key.
    Given(&'a Origin, &'a [String]),
}

/// A scenario document: the file's text and the values given on top of it.
#[derive(Clone, Debug, Default)]
pub struct Document {
    file: String,
    text: String,
    given: Vec<Given>,
    /// Top-level keys of the file that given values replace as a whole (the trajectory, when
    /// a trajectory flag describes it).
    cleared: Vec<String>,
    /// The caps in force for the run this document describes: handed to its problem, study
    /// and sweep ([`Limits::default`] unless a front end raised one, the CLI's `--limit`).
    limits: Limits,
}

impl Document {
    /// A document with no file (every value given, or the defaults).
    pub fn new() -> Self {
        Self::default()
    }

    /// Reads a regular file of at most the input cap of `limits`
    /// ([`Limits::input_bytes`], 1 MiB by default), through
    /// [`shapeplan_problem::input::read`]: at most cap + 1 bytes are read, so a huge file is an
    /// error, not a memory exhaustion, and a FIFO or a device (`/dev/zero`) is refused without
    /// blocking. The document keeps `limits` for its run ([`Document::limits`]).
    pub fn read(path: &Path, limits: &Limits) -> Result<Self, ScenarioError> {
        let text =
            shapeplan_problem::input::read(path, shapeplan_problem::input::Kind::Scenario, limits)
                .map_err(|e| ScenarioError::File {
                    file: e.path,
                    reason: e.reason,
                })?;
        Ok(Self::parse(&path.display().to_string(), &text)?.with_limits(*limits))
    }

    /// The document with `limits` as the caps of its run.
    pub fn with_limits(mut self, limits: Limits) -> Self {
        self.limits = limits;
        self
    }

    /// The caps of the run this document describes.
    pub fn limits(&self) -> &Limits {
        &self.limits
    }

    /// The document of `text` (named `file` in errors); its TOML syntax is checked here.
    pub fn parse(file: &str, text: &str) -> Result<Self, ScenarioError> {
        let doc = Self {
            file: file.to_string(),
            text: text.to_string(),
            ..Self::default()
        };
        if let Err(e) = DeTable::parse(text) {
            return Err(doc.toml_error(&e));
        }
        Ok(doc)
    }

    /// The file's name as given (empty without a file).
    pub fn file(&self) -> &str {
        &self.file
    }

    /// The file's text (empty without a file).
    pub fn text(&self) -> &str {
        &self.text
    }

    /// Whether anything is given on top of the file at `key` or below it.
    pub fn gives(&self, key: &str) -> bool {
        let path: Vec<&str> = key.split('.').collect();
        self.given.iter().any(|g| {
            g.key
                .iter()
                .map(String::as_str)
                .take(path.len())
                .eq(path.iter().copied())
        })
    }

    /// The origins of the values given, in order, with their keys (dotted).
    pub fn given(&self) -> impl Iterator<Item = (String, &Origin)> {
        self.given.iter().map(|g| (g.key.join("."), &g.origin))
    }

    /// Gives `value` (TOML value text) at `key` (dotted), replacing the file's value there.
    /// A key given twice on top of the file is an error naming both: which one was meant is
    /// not ours to guess.
    pub fn set(&mut self, key: &str, value: String, origin: Origin) -> Result<(), ScenarioError> {
        let key: Vec<String> = key.split('.').map(str::to_string).collect();
        if let Some(g) = self.given.iter().find(|g| g.key == key && !g.entry) {
            return Err(ScenarioError::Given {
                given: origin.to_string(),
                field: key.join("."),
                part: None,
                reason: if g.origin == origin {
                    "given more than once".to_string()
                } else {
                    format!("given more than once (also as {})", g.origin)
                },
            });
        }
        self.given.push(Given {
            key,
            value,
            origin,
            entry: false,
        });
        Ok(())
    }

    /// Gives one entry of the list at `key` (`constrain`, `sweep.vary`); the entries given on
    /// top of the file replace the file's list.
    pub fn push(&mut self, key: &str, value: String, origin: Origin) {
        self.given.push(Given {
            key: key.split('.').map(str::to_string).collect(),
            value,
            origin,
            entry: true,
        });
    }

    /// Drops the file's top-level `key` (a table) before the given values are laid on: they
    /// describe it whole.
    pub fn clear(&mut self, key: &str) {
        if !self.cleared.iter().any(|k| k == key) {
            self.cleared.push(key.to_string());
        }
    }

    /// Where the given value `i` starts in the virtual source.
    fn base(&self, i: usize) -> usize {
        self.text.len()
            + 1
            + self.given[..i]
                .iter()
                .map(|g| g.value.len() + 1)
                .sum::<usize>()
    }

    /// The place of byte `offset` of the virtual source.
    pub(crate) fn place(&self, offset: usize) -> Place<'_> {
        if offset <= self.text.len() || self.given.is_empty() {
            let (line, column) = line_column(&self.text, offset);
            return Place::File(line, column);
        }
        let mut start = self.text.len() + 1;
        for g in &self.given {
            let end = start + g.value.len() + 1;
            if offset < end {
                return Place::Given(&g.origin, &g.key);
            }
            start = end;
        }
        let g = self.given.last().expect("not empty");
        Place::Given(&g.origin, &g.key)
    }

    /// An error at `span`, about `field` (dotted; `None`: the key written on the file's line,
    /// or the given value's key). Errors from the libraries often start with the field's name
    /// already; it is not repeated.
    pub(crate) fn error_at(
        &self,
        span: Range<usize>,
        field: Option<&str>,
        reason: impl Into<String>,
    ) -> ScenarioError {
        let reason = reason.into();
        match self.place(span.start) {
            Place::File(line, column) => {
                if self.text.is_empty() && self.given.is_empty() {
                    return ScenarioError::File {
                        file: self.file.clone(),
                        reason: match field {
                            Some(f) => format!("{f}: {reason}"),
                            None => reason,
                        },
                    };
                }
                let field = field
                    .map(str::to_string)
                    .or_else(|| key_on_line(&self.text, span.start))
                    .unwrap_or_else(|| "(file)".into());
                let reason = match reason.strip_prefix(&format!("{field}: ")) {
                    Some(rest) => rest.to_string(),
                    None => reason,
                };
                ScenarioError::At {
                    file: self.file.clone(),
                    line,
                    column,
                    field,
                    reason,
                }
            }
            Place::Given(origin, key) => {
                let key = key.join(".");
                let field = field.map_or_else(|| key.clone(), str::to_string);
                let reason = match reason.strip_prefix(&format!("{field}: ")) {
                    Some(rest) => rest.to_string(),
                    None => reason,
                };
                // Nor the given key's own name (`--duration: duration: …`).
                let last = key.rsplit('.').next().unwrap_or(&key);
                let reason = match reason.strip_prefix(&format!("{last}: ")) {
                    Some(rest) => rest.to_string(),
                    None => reason,
                };
                // The part of the field below the given key names what in the value is wrong.
                let part = field
                    .strip_prefix(&format!("{key}."))
                    .or_else(|| field.strip_prefix(&key).filter(|r| r.starts_with('[')))
                    .map(str::to_string);
                let reason = match field.strip_prefix(&format!("{key}.")) {
                    Some(rest) => format!("{rest}: {reason}"),
                    None => reason,
                };
                ScenarioError::Given {
                    given: origin.to_string(),
                    field,
                    part,
                    reason,
                }
            }
        }
    }

    /// A TOML parse or deserialization error, placed.
    pub(crate) fn toml_error(&self, e: &toml::de::Error) -> ScenarioError {
        let mut span = e.span().unwrap_or(0..0);
        let message = e.message().trim().to_string();
        if let Place::Given(origin, key) = self.place(span.start) {
            // An unknown key is reported at its table: the given value that is that key is
            // the one to name (`--duration` with `--trajectory bezier43`).
            let (origin, key) = message
                .strip_prefix("unknown field `")
                .and_then(|m| m.split('`').next())
                .and_then(|name| {
                    self.given
                        .iter()
                        .find(|g| g.key.last().is_some_and(|k| k == name))
                })
                .map_or((origin, key), |g| (&g.origin, g.key.as_slice()));
            let reason = if message.starts_with("unknown field `") {
                format!("does not apply here ({message})")
            } else if let Some(name) = message
                .strip_prefix("missing field `")
                .and_then(|m| m.split('`').next())
            {
                // A key given below a table that needs another (`--replan-horizon` without
                // `--replan`): the flag of the missing key, if it has one.
                let table = &key[..key.len().saturating_sub(1)];
                let missing = format!("{}.{name}", table.join("."));
                match crate::settings::by_key(&missing).and_then(|s| s.flag) {
                    Some(flag) => format!("{message}: give --{flag} too"),
                    None => message,
                }
            } else {
                message
            };
            return ScenarioError::Given {
                given: origin.to_string(),
                field: key.join("."),
                part: None,
                reason,
            };
        }
        // Inside tagged tables (trajectory kinds, profiles) toml reports the table, not the
        // key: find the unknown key's own line after the table's start.
        if let Some(name) = message
            .strip_prefix("unknown field `")
            .and_then(|m| m.split('`').next())
        {
            let mut offset = 0;
            for l in self.text.split_inclusive('\n') {
                let key = l.split_once('=').map(|(k, _)| k.trim());
                if offset >= span.start && key == Some(name) {
                    span = offset..offset;
                    break;
                }
                offset += l.len();
            }
        }
        let field = key_on_line(&self.text, span.start)
            .or_else(|| {
                // `unknown field `x`` / `missing field `x``: the field is in the message.
                message.split('`').nth(1).map(str::to_string)
            })
            .unwrap_or_else(|| "(file)".into());
        let (line, column) = line_column(&self.text, span.start);
        ScenarioError::At {
            file: self.file.clone(),
            line,
            column,
            field,
            reason: message,
        }
    }

    /// The file's table with every given value laid on, spans in the virtual source.
    pub(crate) fn merged(&self) -> Result<Spanned<DeTable<'_>>, ScenarioError> {
        let mut root = DeTable::parse(&self.text).map_err(|e| self.toml_error(&e))?;
        for k in &self.cleared {
            root.get_mut().remove(k.as_str());
        }
        // Lists given on top of the file replace the file's list: cleared at their first entry.
        let mut lists: Vec<&[String]> = Vec::new();
        for (i, g) in self.given.iter().enumerate() {
            let base = self.base(i);
            let value = DeValue::parse(&g.value).map_err(|e| ScenarioError::Given {
                given: g.origin.to_string(),
                field: g.key.join("."),
                part: None,
                reason: format!("`{}`: {}", g.value, e.message().trim()),
            })?;
            let value = shift(value, base);
            let fresh = g.entry && !lists.contains(&g.key.as_slice());
            if fresh {
                lists.push(&g.key);
            }
            insert(root.get_mut(), &g.key, value, g.entry, fresh, base);
        }
        trajectory_defaults(root.get_mut());
        Ok(root)
    }

    /// Whether the document (file and given values) has the key `path` (dotted).
    pub fn has(&self, path: &str) -> bool {
        let Ok(root) = self.merged() else {
            return false;
        };
        let mut table = root.get_ref();
        let parts: Vec<&str> = path.split('.').collect();
        for (i, part) in parts.iter().enumerate() {
            match (table.get(*part).map(|x| x.get_ref()), i + 1 == parts.len()) {
                (Some(_), true) => return true,
                (Some(DeValue::Table(t)), false) => table = t,
                _ => return false,
            }
        }
        false
    }

    /// The spans of the key `path` (dotted) in the merged table and of its value, if given:
    /// the deepest key of the path that is there.
    pub(crate) fn key_span(&self, path: &str) -> Option<(Range<usize>, Range<usize>)> {
        let root = self.merged().ok()?;
        let mut table = root.get_ref();
        let mut found = None;
        for part in path.split('.') {
            let (part, index) = match part.split_once('[') {
                Some((p, i)) => (p, i.trim_end_matches(']').parse::<usize>().ok()),
                None => (part, None),
            };
            let Some((k, v)) = table.get_key_value(part) else {
                break;
            };
            found = Some((k.span(), v.span()));
            let v = match (v.get_ref(), index) {
                (DeValue::Array(a), Some(i)) => match a.get(i) {
                    Some(x) => {
                        found = Some((x.span(), x.span()));
                        x
                    }
                    None => break,
                },
                _ => v,
            };
            match v.get_ref() {
                DeValue::Table(t) => table = t,
                _ => break,
            }
        }
        found
    }
}

/// The trajectory's defaults where the document leaves them out (kind `line`; a line's `to`
/// and `duration`, a hold's `duration`: Table II's 2 m in 5 s), as the flags' defaults are, so
/// that a file and the flags mean the same by what they do not say. They are placed at the
/// trajectory's key.
fn trajectory_defaults(root: &mut DeTable<'_>) {
    let Some(t) = root.get_mut("trajectory") else {
        return;
    };
    let at = t.span();
    let DeValue::Table(t) = t.get_mut() else {
        return;
    };
    let put = |t: &mut DeTable<'_>, k: &'static str, v: &'static str| {
        if !t.contains_key(k)
            && let Ok(v) = DeValue::parse(v)
        {
            t.insert(
                Spanned::new(at.start..at.start, Cow::Borrowed(k)),
                Spanned::new(at.start..at.start, v.into_inner()),
            );
        }
    };
    put(t, "kind", "\"line\"");
    let kind = t
        .get("kind")
        .and_then(|k| k.get_ref().as_str().map(str::to_string));
    match kind.as_deref() {
        Some("line") => {
            put(t, "to", "[2.0, 0.0]");
            put(t, "duration", "5.0");
        }
        Some("hold") => put(t, "duration", "5.0"),
        _ => {}
    }
}

/// `value` with every span moved `by` bytes (from its own text into the virtual source).
fn shift(value: Spanned<DeValue<'_>>, by: usize) -> Spanned<DeValue<'_>> {
    let span = value.span();
    let inner = match value.into_inner() {
        DeValue::Array(a) => {
            let mut out = DeArray::new();
            for x in a {
                out.push(shift(x, by));
            }
            DeValue::Array(out)
        }
        DeValue::Table(t) => {
            let mut out = DeTable::new();
            for (k, x) in t {
                let ks = k.span();
                out.insert(
                    Spanned::new(ks.start + by..ks.end + by, k.into_inner()),
                    shift(x, by),
                );
            }
            DeValue::Table(out)
        }
        other => other,
    };
    Spanned::new(span.start + by..span.end + by, inner)
}

/// Lays `value` at `key` into `table`, making the tables on the way (spanned at `base`, the
/// given value's place). `entry`: push onto the list there (`fresh`: replacing the file's).
fn insert<'i>(
    table: &mut DeTable<'i>,
    key: &[String],
    value: Spanned<DeValue<'i>>,
    entry: bool,
    fresh: bool,
    base: usize,
) {
    fn spanned<T>(base: usize, v: T) -> Spanned<T> {
        Spanned::new(base..base, v)
    }
    let name = Cow::Owned::<str>(key[0].clone());
    if key.len() > 1 {
        let sub = table
            .entry(spanned(base, name.clone()))
            .or_insert_with(|| spanned(base, DeValue::Table(DeTable::new())));
        if !matches!(sub.get_ref(), DeValue::Table(_)) {
            *sub = spanned(base, DeValue::Table(DeTable::new()));
        }
        if let DeValue::Table(t) = sub.get_mut() {
            insert(t, &key[1..], value, entry, fresh, base);
        }
        return;
    }
    if !entry {
        // `insert` keeps an existing key's span; the value's place is the given one.
        table.remove(key[0].as_str());
        table.insert(spanned(base, name), value);
        return;
    }
    let list = table
        .entry(spanned(base, name))
        .or_insert_with(|| spanned(base, DeValue::Array(DeArray::new())));
    if fresh || !matches!(list.get_ref(), DeValue::Array(_)) {
        *list = spanned(base, DeValue::Array(DeArray::new()));
    }
    if let DeValue::Array(a) = list.get_mut() {
        a.push(value);
    }
}
