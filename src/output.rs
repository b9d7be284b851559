//! Writing to the terminal without panicking (docs/reliability.md, "Streams").
//!
//! `println!` panics when stdout cannot be written (`shapeplan plan > /dev/full` used to exit
//! 101). Here every write is fallible:
//!
//! - results go to stdout through `outln!`/`out!`, which return an [`io::Error`] wrapped
//!   as [`StreamError`]; the command stops and `main` prints one line and exits 1, because a
//!   result that could not be delivered is a failed run;
//! - progress and notes go to stderr through `note!`, which ignores a failed write: progress
//!   that cannot be shown must never stop the work or the files it writes;
//! - a closed pipe on stdout (`shapeplan systems | head -1`) ends the command quietly with
//!   exit 0: the reader has all it wanted ([`is_broken_pipe`]);
//! - a descriptor closed at start (`>&-`) is reopened on `/dev/null` by Rust's runtime, so it
//!   behaves as `> /dev/null` (documented in docs/reliability.md as not handled).

use std::fmt;
use std::io::{self, Write};

/// Stdout could not be written: the results of the command did not reach their reader.
#[derive(Debug)]
pub struct StreamError(pub io::Error);

impl fmt::Display for StreamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "writing the results to stdout: {}", self.0)
    }
}

// No `source()`: the message already carries the cause, and `{:#}` would repeat it.
impl std::error::Error for StreamError {}

impl From<io::Error> for StreamError {
    fn from(e: io::Error) -> Self {
        Self(e)
    }
}

/// Writes `args` to stdout, followed by a newline when `newline`.
pub fn stdout(args: fmt::Arguments<'_>, newline: bool) -> Result<(), StreamError> {
    let mut out = io::stdout().lock();
    out.write_fmt(args)?;
    if newline {
        out.write_all(b"\n")?;
    }
    Ok(())
}

/// Flushes stdout (the last buffered line of a command that ended without a newline, or a
/// device that reports "full" only on flush).
pub fn flush() -> Result<(), StreamError> {
    io::stdout().lock().flush()?;
    Ok(())
}

/// Writes `args` and a newline to stderr; a failed write is ignored (progress and notes are
/// not results).
pub fn note(args: fmt::Arguments<'_>) {
    let mut err = io::stderr().lock();
    let _ = err.write_fmt(args).and_then(|()| err.write_all(b"\n"));
}

/// Whether stderr is a terminal (progress lines are shown only there).
pub fn stderr_is_terminal() -> bool {
    use std::io::IsTerminal;
    io::stderr().is_terminal()
}

/// Like `println!` on stdout, but returns `Result<(), StreamError>` instead of panicking.
macro_rules! outln {
    () => { $crate::output::stdout(format_args!(""), true) };
    ($($arg:tt)*) => { $crate::output::stdout(format_args!($($arg)*), true) };
}

/// Like `print!` on stdout, but returns `Result<(), StreamError>` instead of panicking.
macro_rules! out {
    ($($arg:tt)*) => { $crate::output::stdout(format_args!($($arg)*), false) };
}

/// Like `eprintln!`, but a failed write is ignored instead of panicking.
macro_rules! note {
    () => { $crate::output::note(format_args!("")) };
    ($($arg:tt)*) => { $crate::output::note(format_args!($($arg)*)) };
}

/// Whether `e` is stdout's reader having closed the pipe (a quiet stop, not an error).
pub fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<StreamError>()
            .is_some_and(|s| s.0.kind() == io::ErrorKind::BrokenPipe)
    })
}

/// An error and its causes on one line, each cause once: a message that already ends with
/// its cause's text (`writing x: No space left on device`, whose source is that same
/// `io::Error`) does not repeat it.
pub fn one_line(e: &anyhow::Error) -> String {
    let mut line = String::new();
    for cause in e.chain() {
        let text = cause.to_string();
        if line.contains(&text) {
            continue;
        }
        if !line.is_empty() {
            line.push_str(": ");
        }
        line.push_str(&text);
    }
    line
}

/// One shape's peak against its bound, as plan, collocate and simulate print it:
/// `phi_y 4.97° of 10°`, or `alpha_ly 90.00° (constrained)` where no bound applies (a
/// constrained shape follows its profile).
pub fn peak_of(name: &str, peak_deg: f64, bound_deg: Option<f64>) -> String {
    match bound_deg {
        Some(b) => format!("{name} {peak_deg:.2}° of {b}°"),
        None => format!("{name} {peak_deg:.2}° (constrained)"),
    }
}
