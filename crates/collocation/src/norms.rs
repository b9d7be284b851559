//! Vector norms used by the SQP and the solution report.

/// `‖v‖∞` (0 for an empty `v`).
pub(crate) fn inf_norm(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// `‖v‖∞` and the first index attaining it (0 for an empty or all-zero `v`).
pub(crate) fn inf_norm_at(v: &[f64]) -> (f64, usize) {
    v.iter().enumerate().fold(
        (0.0, 0),
        |(m, at), (i, x)| {
            if x.abs() > m { (x.abs(), i) } else { (m, at) }
        },
    )
}

/// `‖v‖₁`.
pub(crate) fn l1_norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x.abs()).sum()
}
