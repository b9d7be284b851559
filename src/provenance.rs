//! Where a report came from, gathered here at the edge (the library takes it as a value,
//! `shapeplan_paper::provenance::Provenance`): the machine from `/proc/cpuinfo`, the commit
//! from `git`, the date from `date -u`. Anything that cannot be found is `unknown`.

use shapeplan_paper::provenance::Provenance;
use std::path::Path;

/// The machine, the commit (`out`, the file being written, is not counted as a change) and the
/// date now.
pub fn gather(out: &Path) -> Provenance {
    Provenance {
        machine: machine(),
        commit: commit(out),
        date: sh("date", &["-u", "+%Y-%m-%d %H:%M UTC"]).unwrap_or_else(|| "unknown".into()),
    }
}

/// `cmd args`' trimmed stdout, if it ran and succeeded.
fn sh(cmd: &str, args: &[&str]) -> Option<String> {
    let out = std::process::Command::new(cmd).args(args).output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

/// The CPU, the cores available and the OS.
fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
    let model = cpu
        .lines()
        .find(|l| l.starts_with("model name"))
        .and_then(|l| l.split(':').nth(1))
        .map(str::trim)
        .unwrap_or("unknown CPU")
        .to_string();
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    format!("{model}, {cores} cores available, {}", std::env::consts::OS)
}

/// The commit, marked when tracked files other than `out` have changed.
fn commit(out: &Path) -> String {
    let hash = sh("git", &["rev-parse", "--short", "HEAD"]).unwrap_or_else(|| "unknown".into());
    let exclude = format!(":(exclude){}", out.display());
    let dirty = sh(
        "git",
        &[
            "status",
            "--porcelain",
            "--untracked-files=no",
            "--",
            ".",
            &exclude,
        ],
    )
    .is_some_and(|s| !s.is_empty());
    if dirty {
        format!("{hash} (with uncommitted changes)")
    } else {
        hash
    }
}
