//! Reading a file a user names, safely: the one way every reader of shapeplan opens its inputs
//! (scenario files, the plan and simulation files `animate` reads back, a study's shard files
//! that `montecarlo merge` reads; docs/reliability.md, "Inputs").
//!
//! [`read`] refuses anything but a regular file *without blocking*: the path is opened with
//! `O_NONBLOCK` (so opening a FIFO with no writer returns at once instead of waiting for one)
//! and the opened descriptor is checked with `fstat` (so the file checked is the file read,
//! whatever the path names meanwhile). A FIFO, a device (`/dev/zero`, `/dev/tty`), a socket or
//! a folder is one error naming the path. Then at most the cap of the file's [`Kind`] plus one
//! byte is read, so a huge file, or a file that grows while it is read, is refused before
//! its contents are parsed: memory is bounded by the cap, not by the file.
//!
//! ```
//! use shapeplan_results::input::{self, Kind};
//! use shapeplan_results::limits::Limits;
//!
//! let e = input::read(std::path::Path::new("/dev/zero"), Kind::Scenario, &Limits::default()).unwrap_err();
//! assert_eq!(e.to_string(), "/dev/zero: a character device, not a regular file");
//! let e = input::read(std::path::Path::new("/"), Kind::Scenario, &Limits::default()).unwrap_err();
//! assert!(e.to_string().starts_with("/: a folder, not a file"), "{e}");
//! ```

use crate::limits::Limits;
use std::io::Read as _;
use std::path::Path;
use thiserror::Error;

/// What a file is read as; each kind has its own size cap ([`Kind::cap`], docs/reliability.md).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A scenario file (TOML): [`Limits::input_bytes`], 1 MiB by default.
    Scenario,
    /// A shard's `manifest.json` or a study's `summary.json`: [`Limits::input_bytes`] too
    /// (a few kB when written by shapeplan).
    Manifest,
    /// A plan written by `plan --out` (`plan.json`, `plan.csv`): [`Limits::read_bytes`].
    Plan,
    /// A simulation's `signals.csv` (and the `summary.json` beside it is a
    /// [`Kind::Manifest`]): [`Limits::read_bytes`].
    Signals,
    /// A study's `trials.csv` or `timing.csv`: [`Limits::read_bytes`] (and `merge` checks the
    /// row count against the manifest's).
    Trials,
    /// A map's YAML file and its occupancy image (PGM or PNG), read by the navigation crate:
    /// [`Limits::read_bytes`] (a 4096 × 4096 grey PGM is 16 MiB).
    Map,
}

impl Kind {
    /// The cap in force for this kind, bytes, and the `--limit` name that raises it.
    pub fn cap(self, l: &Limits) -> (u64, &'static str) {
        match self {
            Kind::Scenario | Kind::Manifest => (l.input_bytes, "input-bytes"),
            Kind::Plan | Kind::Signals | Kind::Trials | Kind::Map => (l.read_bytes, "read-bytes"),
        }
    }
}

/// Why a file could not be read: the path and the reason, one line.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("{path}: {reason}")]
pub struct InputError {
    /// The path, as given.
    pub path: String,
    /// What is wrong.
    pub reason: String,
}

/// The reason of a path that names nothing.
pub const NOT_FOUND: &str = "cannot read: it does not exist";

fn error(path: &Path, reason: impl Into<String>) -> InputError {
    InputError {
        path: path.display().to_string(),
        reason: reason.into(),
    }
}

/// What a file type is called in errors, or `None` for a regular file.
fn not_regular(t: std::fs::FileType) -> Option<&'static str> {
    if t.is_file() {
        return None;
    }
    if t.is_dir() {
        return Some("a folder, not a file");
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt as _;
        if t.is_fifo() {
            return Some("a FIFO (named pipe), not a regular file");
        }
        if t.is_char_device() {
            return Some("a character device, not a regular file");
        }
        if t.is_block_device() {
            return Some("a block device, not a regular file");
        }
        if t.is_socket() {
            return Some("a socket, not a regular file");
        }
    }
    Some("not a regular file")
}

/// Opens `path` for reading without blocking on a FIFO, and checks that the opened file is a
/// regular file.
fn open_regular(path: &Path) -> Result<std::fs::File, InputError> {
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt as _;
        options.custom_flags(libc::O_NONBLOCK | libc::O_NOCTTY);
    }
    let file = options.open(path).map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound => error(path, NOT_FOUND),
        std::io::ErrorKind::PermissionDenied => error(path, "cannot be read (permission denied)"),
        _ => error(path, format!("cannot be opened: {e}")),
    })?;
    let meta = file
        .metadata()
        .map_err(|e| error(path, format!("cannot be examined: {e}")))?;
    if let Some(what) = not_regular(meta.file_type()) {
        let what = if meta.is_dir() {
            "a folder, not a file (name a file in it)"
        } else {
            what
        };
        return Err(error(path, what));
    }
    Ok(file)
}

/// Reads the regular file `path` as UTF-8 text of at most `kind`'s cap in `limits`
/// ([`Kind::cap`]). FIFOs, devices, sockets and folders are refused without blocking.
pub fn read(path: &Path, kind: Kind, limits: &Limits) -> Result<String, InputError> {
    let (cap, name) = kind.cap(limits);
    read_capped(path, cap, name)
}

/// [`read`] under an explicit cap; `name` is the `--limit` name that raises it.
pub fn read_capped(path: &Path, cap: u64, name: &str) -> Result<String, InputError> {
    let bytes = read_bytes_capped(path, cap, name)?;
    String::from_utf8(bytes).map_err(|e| error(path, format!("not UTF-8 text ({e})")))
}

/// Reads the regular file `path` as bytes (an image) of at most `kind`'s cap, refusing what
/// [`read`] refuses.
pub fn read_binary(path: &Path, kind: Kind, limits: &Limits) -> Result<Vec<u8>, InputError> {
    let (cap, name) = kind.cap(limits);
    read_bytes_capped(path, cap, name)
}

fn read_bytes_capped(path: &Path, cap: u64, name: &str) -> Result<Vec<u8>, InputError> {
    let file = open_regular(path)?;
    let mut bytes = Vec::new();
    file.take(cap.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(|e| error(path, format!("cannot be read: {e}")))?;
    if bytes.len() as u64 > cap {
        return Err(error(
            path,
            format!("larger than the input cap of {cap} bytes; raise it with `--limit {name}=N`"),
        ));
    }
    Ok(bytes)
}

/// Whether `path` names an existing regular file (following links), without opening it: for
/// choosing among candidate files of a folder. Use [`read`] to read it.
pub fn is_regular(path: &Path) -> bool {
    std::fs::metadata(path).is_ok_and(|m| m.is_file())
}

#[cfg(test)]
mod tests {
    use super::*;

    const L: Limits = Limits::DEFAULT;

    fn tmp(name: &str) -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("shapeplan-input-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn a_regular_file_under_its_cap_is_read() {
        let d = tmp("ok");
        let f = d.join("a.toml");
        std::fs::write(&f, "system = \"ballbot\"\n").unwrap();
        assert_eq!(
            read(&f, Kind::Scenario, &L).unwrap(),
            "system = \"ballbot\"\n"
        );
        let e = read_capped(&f, 5, "input-bytes").unwrap_err();
        assert_eq!(
            e.reason,
            "larger than the input cap of 5 bytes; raise it with `--limit input-bytes=N`"
        );
        std::fs::write(&f, [0xff, 0xfe]).unwrap();
        assert_eq!(read_binary(&f, Kind::Map, &L).unwrap(), [0xff, 0xfe]);
        assert!(
            read_bytes_capped(&f, 1, "read-bytes")
                .unwrap_err()
                .reason
                .starts_with("larger than the input cap of 1 bytes")
        );
        assert!(
            read(&f, Kind::Scenario, &L)
                .unwrap_err()
                .reason
                .starts_with("not UTF-8")
        );
        assert_eq!(
            read(&d.join("missing"), Kind::Plan, &L).unwrap_err().reason,
            NOT_FOUND
        );
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn a_fifo_a_device_and_a_folder_are_refused_without_blocking() {
        let d = tmp("fifo");
        let fifo = d.join("plan.json");
        let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
        // SAFETY: a valid NUL-terminated path; mkfifo only creates a file.
        assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
        let t = std::time::Instant::now();
        let e = read(&fifo, Kind::Plan, &L).unwrap_err();
        assert!(t.elapsed().as_secs() < 5);
        assert_eq!(e.reason, "a FIFO (named pipe), not a regular file");
        assert_eq!(
            read(Path::new("/dev/null"), Kind::Plan, &L)
                .unwrap_err()
                .reason,
            "a character device, not a regular file"
        );
        assert!(
            read(&d, Kind::Trials, &L)
                .unwrap_err()
                .reason
                .starts_with("a folder")
        );
        std::fs::remove_dir_all(&d).unwrap();
    }
}
