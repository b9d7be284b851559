//! The one CSV writer and reader of the workspace: every table shapeplan writes (`plan.csv`,
//! `collocation.csv`, `signals.csv`, a study's `trials.csv` and `timing.csv`) is made by
//! [`Writer`], and every table it reads back (`animate`, `montecarlo merge`) is read by
//! [`Table::parse`], which refuses what the writer never makes: a duplicated column, a row
//! with another field count, a cut-off last line, an empty table.
//!
//! Fields that hold a comma, a quote or a line break are quoted (`"a,b"`, quotes doubled), as
//! RFC 4180 says; shapeplan's own tables hold none (numbers and plain names), so their bytes
//! are the plain join.
//!
//! ```
//! use shapeplan_report::csv::{Table, Writer};
//!
//! let mut w = Writer::new(["t", "x"]);
//! w.row([0.0, 1.5]);
//! w.row([0.5, 2.0]);
//! let text = w.finish();
//! assert_eq!(text, "t,x\n0,1.5\n0.5,2\n");
//! let table = Table::parse("plan.csv", &text).unwrap();
//! assert_eq!(table.numbers("x").unwrap(), [1.5, 2.0]);
//! let e = Table::parse("plan.csv", "t,x,t\n0,1,2\n").unwrap_err();
//! assert_eq!(e.to_string(), "plan.csv: header: column `t` is given twice (columns 1 and 3)");
//! ```

use std::fmt::Display;
use std::fmt::Write as _;
use thiserror::Error;

/// A table being written: the header, then one row at a time.
#[derive(Clone, Debug)]
pub struct Writer {
    out: String,
    columns: usize,
}

/// A field as it goes into a line: quoted only when it must be.
fn field(out: &mut String, value: &dyn Display) {
    let start = out.len();
    let _ = write!(out, "{value}");
    if out[start..].contains([',', '"', '\n', '\r']) {
        let text = out.split_off(start);
        out.push('"');
        out.push_str(&text.replace('"', "\"\""));
        out.push('"');
    }
}

impl Writer {
    /// A table with these column names.
    pub fn new<S: Display>(header: impl IntoIterator<Item = S>) -> Self {
        let mut w = Self {
            out: String::new(),
            columns: 0,
        };
        for (i, h) in header.into_iter().enumerate() {
            if i > 0 {
                w.out.push(',');
            }
            field(&mut w.out, &h);
            w.columns += 1;
        }
        w.out.push('\n');
        w
    }

    /// With room reserved for `rows` rows of about `bytes` bytes each.
    pub fn reserve(mut self, rows: usize, bytes: usize) -> Self {
        self.out.reserve(rows.saturating_mul(bytes));
        self
    }

    /// One row: its fields in the header's order, each by its `Display` form. The writer's
    /// callers make rows from the same column lists as the header, so a count that differs
    /// is a bug (checked in debug builds).
    pub fn row<S: Display>(&mut self, fields: impl IntoIterator<Item = S>) {
        let mut n = 0;
        for (i, f) in fields.into_iter().enumerate() {
            if i > 0 {
                self.out.push(',');
            }
            field(&mut self.out, &f);
            n += 1;
        }
        debug_assert_eq!(
            n, self.columns,
            "a CSV row of another width than its header"
        );
        self.out.push('\n');
    }

    /// The table's text.
    pub fn finish(self) -> String {
        self.out
    }
}

/// Why a table could not be read: the file, where in it, and what is wrong.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("{file}: {at}: {reason}")]
pub struct CsvError {
    /// The file, as given.
    pub file: String,
    /// Where: `header`, `line 12`, `line 12, column x`, `end`.
    pub at: String,
    /// What is wrong.
    pub reason: String,
}

/// A table read back: its header and its rows of fields (as text).
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    /// The file, for errors.
    pub file: String,
    /// The column names.
    pub header: Vec<String>,
    /// The rows' fields.
    pub rows: Vec<Vec<String>>,
}

/// Splits one line into fields (RFC 4180 quoting); `None` for an unterminated quote.
fn split(line: &str) -> Option<Vec<String>> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut chars = line.chars().peekable();
    let mut quoted = false;
    while let Some(c) = chars.next() {
        match (quoted, c) {
            (false, ',') => out.push(std::mem::take(&mut cur)),
            (false, '"') if cur.is_empty() => quoted = true,
            (true, '"') if chars.peek() == Some(&'"') => {
                chars.next();
                cur.push('"');
            }
            (true, '"') => quoted = false,
            (_, c) => cur.push(c),
        }
    }
    (!quoted).then(|| {
        out.push(cur);
        out
    })
}

impl Table {
    /// Parses `text` (named `file` in errors): a header of distinct names, then rows of as
    /// many fields, every line ending with a newline, at least one row.
    pub fn parse(file: &str, text: &str) -> Result<Self, CsvError> {
        let err = |at: String, reason: String| CsvError {
            file: file.to_string(),
            at,
            reason,
        };
        if text.is_empty() {
            return Err(err("header".into(), "empty file".into()));
        }
        if !text.ends_with('\n') {
            return Err(err(
                "end".into(),
                "the last line is cut off (truncated file)".into(),
            ));
        }
        let mut lines = text.lines();
        let header = lines
            .next()
            .filter(|h| !h.trim().is_empty())
            .and_then(split)
            .ok_or_else(|| err("header".into(), "missing or malformed".into()))?;
        let header: Vec<String> = header.into_iter().map(|h| h.trim().to_string()).collect();
        for (i, h) in header.iter().enumerate() {
            if let Some(j) = header[..i].iter().position(|g| g == h) {
                return Err(err(
                    "header".into(),
                    format!(
                        "column `{}` is given twice (columns {} and {})",
                        shapeplan_results::fmt::text(h),
                        j + 1,
                        i + 1
                    ),
                ));
            }
        }
        let mut rows = Vec::new();
        for (k, line) in lines.enumerate() {
            let at = || format!("line {}", k + 2);
            let fields = split(line).ok_or_else(|| err(at(), "an unterminated quote".into()))?;
            if fields.len() != header.len() {
                return Err(err(
                    at(),
                    format!(
                        "{} fields, the header has {} (truncated?)",
                        fields.len(),
                        header.len()
                    ),
                ));
            }
            rows.push(fields);
        }
        if rows.is_empty() {
            return Err(err("rows".into(), "no rows after the header".into()));
        }
        Ok(Self {
            file: file.to_string(),
            header,
            rows,
        })
    }

    /// The index of column `name`.
    pub fn index(&self, name: &str) -> Result<usize, CsvError> {
        self.header
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| CsvError {
                file: self.file.clone(),
                at: format!("column {name}"),
                reason: "missing (a file of another system?)".into(),
            })
    }

    /// Column `name` as finite numbers.
    pub fn numbers(&self, name: &str) -> Result<Vec<f64>, CsvError> {
        let i = self.index(name)?;
        self.rows
            .iter()
            .enumerate()
            .map(|(k, r)| {
                let f = r[i].trim();
                f.parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| CsvError {
                        file: self.file.clone(),
                        at: format!("line {}, column {name}", k + 2),
                        reason: format!(
                            "`{}` is not a finite number",
                            shapeplan_results::fmt::text(f)
                        ),
                    })
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_with_commas_or_quotes_are_quoted_and_read_back() {
        let mut w = Writer::new(["name", "x"]);
        w.row(["a,b", "1"]);
        w.row(["say \"hi\"", "2"]);
        let text = w.finish();
        assert_eq!(text, "name,x\n\"a,b\",1\n\"say \"\"hi\"\"\",2\n");
        let t = Table::parse("f.csv", &text).unwrap();
        assert_eq!(t.rows[0][0], "a,b");
        assert_eq!(t.rows[1][0], "say \"hi\"");
    }

    #[test]
    fn what_the_writer_never_makes_is_refused_naming_the_file_and_place() {
        for (text, want) in [
            ("", "f.csv: header: empty file"),
            (
                "t,x\n0,1",
                "f.csv: end: the last line is cut off (truncated file)",
            ),
            ("t,x\n", "f.csv: rows: no rows after the header"),
            (
                "t,x\n0\n",
                "f.csv: line 2: 1 fields, the header has 2 (truncated?)",
            ),
            ("t,x\n\"0,1\n", "f.csv: line 2: an unterminated quote"),
        ] {
            assert_eq!(Table::parse("f.csv", text).unwrap_err().to_string(), want);
        }
        let t = Table::parse("f.csv", "t,x\n0,nan\n").unwrap();
        assert_eq!(
            t.numbers("x").unwrap_err().to_string(),
            "f.csv: line 2, column x: `nan` is not a finite number"
        );
        assert!(t.numbers("y").is_err());
    }
}
