//! [`Globalization`]: how the SQP accepts a step length.

/// How a step length is accepted.
///
/// With the `serde` feature it (de)serialises as `l1-merit` / `filter`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "kebab-case")
)]
pub enum Globalization {
    /// Backtracking on the exact ℓ1 merit `f + μ ‖c‖₁` (Armijo), `μ` kept above the largest
    /// equality multiplier.
    L1Merit,
    /// Backtracking filter line search (Wächter & Biegler 2006, IPOPT's constants): a trial
    /// point is accepted when it improves the violation `θ = ‖c‖₁` or the objective enough and
    /// is not dominated by the filter. It accepts full steps that the merit function rejects
    /// for trading a little violation for a large objective decrease (a Maratos-type effect;
    /// docs/collocation.md, "Decisions where the spec was open": step acceptance).
    #[default]
    Filter,
}
