//! Values echoed in error messages, readably (docs/reliability.md, "Errors"): a number in its
//! shortest form, in scientific notation when it is huge or tiny (`1e300`, not 301 digits),
//! and text a user gave cut to a line's worth (a 100 000-character name is not echoed whole).
//!
//! ```
//! use shapeplan_results::fmt::{number, text};
//!
//! assert_eq!(number(0.01), "0.01");
//! assert_eq!(number(1e300), "1e300");
//! assert_eq!(number(-2.5e-300), "-2.5e-300");
//! assert_eq!(number(2000.0), "2000");
//! assert_eq!(text("ballbot"), "ballbot");
//! let long = "x".repeat(100_000);
//! assert_eq!(text(&long), format!("{}… (100000 characters)", "x".repeat(60)));
//! ```

/// Characters of user text echoed before it is cut.
pub const TEXT_CHARS: usize = shapeplan_core::error::ECHO_CHARS;

/// `x` in its shortest round-trip form; scientific notation outside `[1e-4, 1e15)`
/// ([`shapeplan_core::error::number`]).
pub fn number(x: f64) -> String {
    shapeplan_core::error::number(x)
}

/// `s` as given, or its first [`TEXT_CHARS`] characters and its length when longer; control
/// characters (a newline would break the one-line error) are shown escaped
/// ([`shapeplan_core::error::echo`]).
pub fn text(s: &str) -> String {
    shapeplan_core::error::echo(s)
}
