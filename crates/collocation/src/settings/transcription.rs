//! [`Transcription`]: how the dynamics are enforced between two collocation points.

/// How the dynamics `ẋ = f(x, u)` are enforced between two collocation points.
///
/// With the `serde` feature it (de)serialises as `trapezoidal` / `hermite-simpson`, the names
/// of [`Transcription::as_str`] and of scenario files.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "kebab-case")
)]
pub enum Transcription {
    /// Trapezoidal rule: `x_{k+1} − x_k − h/2 (f_k + f_{k+1}) = 0` (second order).
    #[default]
    Trapezoidal,
    /// Compressed Hermite–Simpson: `x_{k+1} − x_k − h/6 (f_k + 4 f_c + f_{k+1}) = 0` with the
    /// Hermite midpoint `x_c = (x_k + x_{k+1})/2 + h/8 (f_k − f_{k+1})` and the input
    /// interpolated linearly, `u_c = (u_k + u_{k+1})/2` (fourth order in the state).
    HermiteSimpson,
}

impl Transcription {
    /// `trapezoidal` or `hermite-simpson`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Transcription::Trapezoidal => "trapezoidal",
            Transcription::HermiteSimpson => "hermite-simpson",
        }
    }
}
