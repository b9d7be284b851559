//! The one progress reporter of the long commands (sweep, montecarlo, experiments, table2):
//! a counter on stderr, updated in place, only on a terminal and never with `--json`. A
//! failed write is ignored: progress that cannot be shown must not stop the work or its
//! files (docs/reliability.md).

use std::io::Write as _;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

/// A counter of `total` items of work.
pub struct Progress {
    label: String,
    unit: &'static str,
    total: usize,
    done: AtomicUsize,
    failed: AtomicUsize,
    /// Whether failures are counted on the line.
    count_failures: bool,
    show: bool,
    lock: Mutex<()>,
}

impl Progress {
    /// A counter `label: n/total unit done`; shown only on a terminal and without `--json`.
    pub fn new(label: impl Into<String>, unit: &'static str, total: usize, json: bool) -> Self {
        Self {
            label: label.into(),
            unit,
            total,
            done: AtomicUsize::new(0),
            failed: AtomicUsize::new(0),
            count_failures: false,
            show: !json && crate::output::stderr_is_terminal(),
            lock: Mutex::new(()),
        }
    }

    /// The same counter with `, k failed` on its line.
    pub fn counting_failures(mut self) -> Self {
        self.count_failures = true;
        self
    }

    /// One item done (`failed`: it failed), `what` it was if there is a name for it.
    pub fn tick(&self, failed: bool, what: Option<&str>) {
        let n = self.done.fetch_add(1, Ordering::SeqCst) + 1;
        if failed {
            self.failed.fetch_add(1, Ordering::SeqCst);
        }
        if !self.show {
            return;
        }
        let _g = self.lock.lock();
        let mut line = format!("\r{}: {n}/{} {} done", self.label, self.total, self.unit);
        if self.count_failures {
            line.push_str(&format!(", {} failed", self.failed.load(Ordering::SeqCst)));
        }
        if let Some(w) = what {
            line.push_str(&format!(" ({w})"));
        }
        // Clear what a longer earlier line left.
        line.push_str("\x1b[K");
        let mut err = std::io::stderr().lock();
        let _ = err.write_all(line.as_bytes()).and_then(|()| err.flush());
    }

    /// Ends the counter's line.
    pub fn finish(&self) {
        if self.show {
            note!();
        }
    }
}
