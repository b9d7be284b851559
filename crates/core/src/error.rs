//! Typed errors of the core.

use thiserror::Error;

/// What can go wrong when a model is built or queried with user input.
///
/// Every variant names the offending field and says why it was refused.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ModelError {
    /// A vector has the wrong number of entries.
    #[error("{field}: expected {expected} values, got {got}")]
    WrongLength {
        /// Which input.
        field: String,
        /// How many entries the system needs.
        expected: usize,
        /// How many were given.
        got: usize,
    },
    /// A number is NaN or infinite.
    #[error("{field}: value {value} is not finite")]
    NonFinite {
        /// Which input.
        field: String,
        /// The value given.
        value: f64,
    },
    /// A system name that is not registered.
    #[error("unknown system `{}`; allowed: {allowed}", echo(.name))]
    UnknownSystem {
        /// The name given.
        name: String,
        /// The systems allowed, comma-separated.
        allowed: String,
    },
    /// A parameter name the system does not have.
    #[error("unknown parameter `{}` for {system}; allowed: {allowed}", echo(.name))]
    UnknownParameter {
        /// The name given.
        name: String,
        /// The system.
        system: String,
        /// The names allowed, comma-separated.
        allowed: String,
    },
    /// A parameter value physics forbids.
    #[error("parameter `{name}` = {value}: {reason}")]
    InvalidParameter {
        /// The parameter.
        name: String,
        /// The value given.
        value: f64,
        /// Why it is refused.
        reason: String,
    },
    /// A preset name the system does not have.
    #[error("unknown preset `{}` for {system}; allowed: {allowed}", echo(.name))]
    UnknownPreset {
        /// The name given.
        name: String,
        /// The system.
        system: String,
        /// The presets allowed, comma-separated.
        allowed: String,
    },
    /// A contribution names a shape set the system does not have.
    #[error("contributions: unknown shape set `{}`; allowed: {allowed}", echo(.name))]
    UnknownShapeSet {
        /// The name given.
        name: String,
        /// The shape sets of the system, comma-separated.
        allowed: String,
    },
    /// A shape set is given twice.
    #[error("contributions: shape set `{name}` is given more than once")]
    DuplicateShapeSet {
        /// The repeated name.
        name: String,
    },
    /// A contribution ratio is negative.
    #[error("contributions: ratio for `{set}` is {value}; ratios must be >= 0")]
    NegativeContribution {
        /// The shape set.
        set: String,
        /// The value given.
        value: f64,
    },
    /// Contribution ratios do not sum to one.
    #[error("contributions: ratios sum to {sum}, they must sum to 1")]
    ContributionSum {
        /// The sum of the ratios given.
        sum: f64,
    },
    /// The weighted linearisation cannot reach every direction of the position space.
    #[error("contributions: K0_qs*W has rank {rank} < {needed}; {reason}")]
    RankDeficient {
        /// Numerical rank found.
        rank: usize,
        /// Rank needed (n_x).
        needed: usize,
        /// Why (which sets carry weight).
        reason: String,
    },
    /// `M_sux` is singular, so Γ (Eq. 9) is not defined at this shape.
    #[error("M_sux is singular at q_s = {at:?}: Γ (Eq. 9) is undefined there")]
    SingularMsux {
        /// The shape configuration (real parts).
        at: Vec<f64>,
    },
    /// The mass matrix could not be factored, or a force or the acceleration is not finite
    /// (forward dynamics, Eq. 2: the state left the model's domain).
    #[error("mass matrix not positive definite (or non-finite forces) at q = {at:?}")]
    SingularMass {
        /// The configuration (real parts).
        at: Vec<f64>,
    },
    /// A textual input could not be parsed.
    #[error("{field}: {reason}")]
    Parse {
        /// Which input.
        field: String,
        /// What was wrong.
        reason: String,
    },
}

/// Checks that every entry of `values` is finite, naming `field` and the index otherwise.
pub fn check_finite(field: &str, values: &[f64]) -> Result<(), ModelError> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(ModelError::NonFinite {
            field: format!("{field}[{i}]"),
            value: values[i],
        }),
    }
}

/// Checks the length of `values`, then that each entry is finite.
pub fn check_vector(field: &str, values: &[f64], expected: usize) -> Result<(), ModelError> {
    if values.len() != expected {
        return Err(ModelError::WrongLength {
            field: field.to_string(),
            expected,
            got: values.len(),
        });
    }
    check_finite(field, values)
}

/// Characters of a user's text echoed in an error before it is cut.
pub const ECHO_CHARS: usize = 60;

/// Text a user gave, as an error echoes it: control characters escaped (a newline would
/// break the one-line error) and, past [`ECHO_CHARS`] characters, cut with its length
/// (a 100 000-character name is not printed whole).
pub fn echo(s: &str) -> String {
    let clean = |s: &str| -> String {
        s.chars()
            .flat_map(char::escape_default_if_control)
            .collect()
    };
    let n = s.chars().count();
    if n <= ECHO_CHARS {
        clean(s)
    } else {
        let head: String = s.chars().take(ECHO_CHARS).collect();
        format!("{}… ({n} characters)", clean(&head))
    }
}

/// A character as echoed: itself, or its escape when it is a control character.
trait EscapeControl {
    fn escape_default_if_control(self) -> Vec<char>;
}

impl EscapeControl for char {
    fn escape_default_if_control(self) -> Vec<char> {
        if self.is_control() {
            self.escape_default().collect()
        } else {
            vec![self]
        }
    }
}

/// A number as an error prints it: its shortest round-trip form, in scientific notation
/// outside `[1e-4, 1e15)` (`1e300`, not 301 digits).
pub fn number(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || !x.is_finite() || (1e-4..1e15).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}
