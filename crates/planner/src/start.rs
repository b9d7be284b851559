//! Planning from a moving start (docs/replanning.md): the measured state a plan begins at, and
//! the smooth blend that makes the planned shapes start exactly at the measured shapes and
//! shape rates while the desired motion starts at the measured position and velocity.
//!
//! With `w(t) = 1 − S(t/T_b)` (`S` the nonic smoothstep: `S(0) = 0`, `S(1) = 1`, derivatives
//! 1–4 zero at both ends) and `v(t) = t·w(t)`:
//!
//! - the desired motion becomes `q_x^d(t₀ + t) + (e₀ + e₁ t) w(t)`, `e₀ = q_x(t₀) − q_x^d(t₀)`,
//!   `e₁ = q̇_x(t₀) − q̇_x^d(t₀)` (position and velocity start at the measured ones; C⁴, so the
//!   net accelerations of Eq. 35 stay defined);
//! - the planned shapes become `q_s(t) = K (a(t) − w a(0) − v ȧ(0)) + c(t) + w (q_s⁰ − c(0)) +
//!   v (q̇_s⁰ − ċ(0))`, `a = q̈_x^net`, `c` the constrained shapes: at `t = 0`, `q_s = q_s⁰` and
//!   `q̇_s = q̇_s⁰` for *every* `K`, and the plan is still linear in `K`, so the optimiser and its
//!   exact Jacobian are unchanged.
//!
//! That smooth blend ([`BlendKind::Smooth`]) is flat at `t = 0`, so a plan's first shape
//! accelerations (and the torques they feed forward) do not depend on the measured errors: a
//! replanning loop built on it has no feedback. [`BlendKind::Responsive`] replaces `w` and `v`
//! by `a(s) = (1 − s)⁵ (1 + 5s)` and `b(t) = t (1 − s)⁵` (`a(0) = 1`, `ȧ(0) = 0`, `ä(0) =
//! −30/T²`; `b(0) = 0`, `ḃ(0) = 1`, `b̈(0) = −10/T`; both C⁴ into zero at `s = 1`), blends the
//! shapes over a shorter time `T_s` and leaves out the blend's `C Δ̈` coupling (docs/replanning.md,
//! "A blend with feedback").

use crate::PlanError;

/// The state a plan starts from, when it is not at rest at the start of the desired motion.
/// Built with [`Start::new`] (checked), [`Start::with_blend`] and [`Start::with_kind`].
///
/// ```
/// use shapeplan_planner::{BlendKind, PlanError, Start};
///
/// // 1 s into the desired motion, 2 s horizon, state of a 4-coordinate system.
/// let s = Start::new(1.0, 2.0, vec![0.1, 0.0, 0.0, 0.02], vec![0.3, 0.0, 0.0, 0.01])?;
/// assert_eq!((s.time(), s.horizon(), s.blend()), (1.0, 2.0, 1.0));
/// let e = Start::new(-1.0, 2.0, vec![0.0; 4], vec![0.0; 4]).unwrap_err();
/// assert!(matches!(e, PlanError::Setting { field: "start.time", .. }));
/// let r = s.with_kind(BlendKind::Responsive { shape_blend: 0.4 })?;
/// assert_eq!(r.kind(), BlendKind::Responsive { shape_blend: 0.4 });
/// let e = r.with_kind(BlendKind::Responsive { shape_blend: 0.0 }).unwrap_err();
/// assert!(matches!(e, PlanError::Setting { field: "start.shape_blend", .. }));
/// # Ok::<(), PlanError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Start {
    time: f64,
    horizon: f64,
    q: Vec<f64>,
    qd: Vec<f64>,
    blend: f64,
    kind: BlendKind,
    errors: Option<(Vec<f64>, Vec<f64>)>,
    shape_acceleration: Option<Vec<f64>>,
    shape_reference: Option<ShapeReference>,
    correction: Correction,
}

/// Which shapes carry a moving start's correction, the part of the plan that blends its errors
/// out ([`Start::with_correction`]; docs/replanning.md, "The correction by the body").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Correction {
    /// Every contributing shape set, by the contribution ratios, as the desired motion (the
    /// default): the plan is `K n + c + Δ` with one `n`.
    #[default]
    Shared,
    /// The lean body's set alone: `n = n_d + n_c` is split into the desired motion's part `n_d`
    /// (as a plan with no errors and no shape offsets) and the correction `n_c`, and the plan
    /// is `K n_d + S K n_c + c + Δ`, `S` scaling the lean set's rows by the inverse of its
    /// contribution ratio and zeroing the others. Why: a set with little authority (the arms,
    /// about 1/130 of the body's on the ballbot) turns its share of a small lean error into a
    /// large arm motion. No effect where the lean set is the only contributing one, or does not
    /// contribute.
    Body,
}

/// Reference shapes a plan from a moving start is penalised for departing from
/// ([`Start::with_shape_reference`]; docs/replanning.md, "A penalty on departing from reference
/// shapes").
#[derive(Clone, Debug, PartialEq)]
pub struct ShapeReference {
    /// `q_s` per plan sample from the plan's start on (one entry per shape each; fewer samples
    /// than the plan's: the penalty covers only these, the overlap).
    pub samples: Vec<Vec<f64>>,
    /// Weight per shape, m/rad (finite, ≥ 0; 0 leaves the shape out): a departure of 1 rad at
    /// every sample costs as much as `weight` m of position error at every sample. Only shapes
    /// whose rows of `K` are free are penalised (the others do not depend on `K`).
    pub weights: Vec<f64>,
}

/// How a plan from a moving start blends from the measured state into the desired motion
/// (docs/replanning.md).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum BlendKind {
    /// `w = 1 − S(t/T_b)`, `v = t w` for both the position errors and the shape offsets: flat at
    /// the start, so the first shape accelerations do not depend on the errors (the default;
    /// what earlier versions did, kept bit for bit).
    #[default]
    Smooth,
    /// The position errors blend out along `a`, `b` (module doc), which start curving at once
    /// against the error, over `T_b`; the shape offsets along the same pair over
    /// `T_s = min(shape_blend, T_b)` s, without their `C Δ̈` coupling. Gives a replanning loop
    /// feedback from the measured position, velocity and lean.
    Responsive {
        /// Shape blend time `T_s`, s (finite, > 0).
        shape_blend: f64,
    },
}

fn check(field: &'static str, v: f64, positive: bool) -> Result<f64, PlanError> {
    let ok = v.is_finite() && if positive { v > 0.0 } else { v >= 0.0 };
    if ok {
        Ok(v)
    } else {
        let bound = if positive { "> 0" } else { ">= 0" };
        Err(PlanError::setting(
            field,
            format!("{v} must be finite and {bound}"),
        ))
    }
}

impl Start {
    /// Starts `time` s into the desired motion (finite, ≥ 0) and plans `horizon` s ahead
    /// (finite and positive; the plan has `round(horizon/dt) + 1` samples) from the measured
    /// configuration `q` and velocity `qd` (`[q_x, q_s]` in the system's order; every entry
    /// finite; the lengths are checked against the system when planning).
    pub fn new(time: f64, horizon: f64, q: Vec<f64>, qd: Vec<f64>) -> Result<Self, PlanError> {
        check("start.time", time, false)?;
        check("start.horizon", horizon, true)?;
        for (field, v) in [("start.q", &q), ("start.qd", &qd)] {
            if let Some(x) = v.iter().find(|x| !x.is_finite()) {
                return Err(PlanError::setting(field, format!("{x} is not finite")));
            }
        }
        Ok(Self {
            time,
            horizon,
            q,
            qd,
            blend: 1.0,
            kind: BlendKind::Smooth,
            errors: None,
            shape_acceleration: None,
            shape_reference: None,
            correction: Correction::Shared,
        })
    }

    /// Blends out these position and velocity errors `e₀`, `e₁` (`q_x` units, one entry per
    /// position coordinate, every entry finite; the lengths are checked when planning) instead
    /// of the start's deviation from the desired motion: the plan's desired motion becomes
    /// `q_x^d(t₀ + t) + e₀ a(t) + e₁ b(t)` (the blend's pair) while the plan still starts at
    /// the measured state. A replanning loop passes the deviation from the *current plan* plus
    /// the offset that plan is still blending out ([`Start::offset_at`]), so a replan from the
    /// state the current plan predicted continues that plan's correction instead of
    /// correcting the plan's own, feasible deviation from the desired motion
    /// (docs/replanning.md, "Errors against the current plan").
    pub fn with_errors(mut self, e0: Vec<f64>, e1: Vec<f64>) -> Result<Self, PlanError> {
        for (field, v) in [("start.errors", &e0), ("start.errors", &e1)] {
            if let Some(x) = v.iter().find(|x| !x.is_finite()) {
                return Err(PlanError::setting(field, format!("{x} is not finite")));
            }
        }
        self.errors = Some((e0, e1));
        Ok(self)
    }

    /// Starts the fixed part of the planned shapes (`c + Δ`, docs/replanning.md) at these
    /// accelerations `q̈_s(0)` (one entry per shape, every entry finite; the length is checked
    /// when planning) as well as at the measured shapes and rates; the plan starts at them
    /// plus `K n̈(0)`, the responsive blend's feedback (zero on the smooth blend and on rows
    /// without gain). A replanning loop passes the current plan's commanded shape
    /// accelerations, so a hand-over keeps them and adds only that feedback, instead of the
    /// blend's own `ä(0) δ₀ + b̈(0) δ₁` (docs/replanning.md, "Gentle replanning"). Default: not
    /// given (the first accelerations follow from the blend).
    pub fn with_shape_acceleration(mut self, qdd: Vec<f64>) -> Result<Self, PlanError> {
        if let Some(x) = qdd.iter().find(|x| !x.is_finite()) {
            return Err(PlanError::setting(
                "start.shape_acceleration",
                format!("{x} is not finite"),
            ));
        }
        self.shape_acceleration = Some(qdd);
        Ok(self)
    }

    /// Adds to the planner's least-squares objective (Eq. 33) one residual row per reference
    /// sample and penalised shape, `weight_r (q_s^p[r](t_i) − reference_i[r])`: the plan is
    /// penalised for departing from the reference shapes over the samples given (a replanning
    /// loop passes the current plan's shapes over the overlap of the new horizon, or the first
    /// plan's). `q_s^p` is linear in `K`, so these rows are linear in the parameters, and the
    /// Jacobian gets them exactly. Every sample needs one finite entry per shape and `weights`
    /// one finite, non-negative entry per shape (the lengths are checked when planning).
    /// Default: no penalty.
    pub fn with_shape_reference(mut self, reference: ShapeReference) -> Result<Self, PlanError> {
        if let Some(x) = reference.samples.iter().flatten().find(|x| !x.is_finite()) {
            return Err(PlanError::setting(
                "start.shape_reference",
                format!("{x} is not finite"),
            ));
        }
        if let Some(w) = reference
            .weights
            .iter()
            .find(|w| !(w.is_finite() && **w >= 0.0))
        {
            return Err(PlanError::setting(
                "start.shape_reference.weights",
                format!("{w} must be finite and >= 0"),
            ));
        }
        self.shape_reference = Some(reference);
        Ok(self)
    }

    /// Which shapes carry the correction (default [`Correction::Shared`]).
    pub fn with_correction(mut self, correction: Correction) -> Self {
        self.correction = correction;
        self
    }

    /// The correction's shapes given by [`Start::with_correction`].
    pub fn correction(&self) -> Correction {
        self.correction
    }

    /// The reference shapes given by [`Start::with_shape_reference`], if any.
    pub fn shape_reference(&self) -> Option<&ShapeReference> {
        self.shape_reference.as_ref()
    }

    /// The shape accelerations given by [`Start::with_shape_acceleration`], if any.
    pub fn shape_acceleration(&self) -> Option<&[f64]> {
        self.shape_acceleration.as_deref()
    }

    /// The errors given by [`Start::with_errors`], if any.
    pub fn errors(&self) -> Option<(&[f64], &[f64])> {
        self.errors
            .as_ref()
            .map(|(a, b)| (a.as_slice(), b.as_slice()))
    }

    /// The offset of this plan's desired motion from the user's, `t` s after the plan's start,
    /// and its rate: `e₀ a(t) + e₁ b(t)` and its derivative for the errors of
    /// [`Start::with_errors`] (`(e₀ + e₁ t) w(t)` on the smooth blend; the blend time capped
    /// by the horizon as when planning); `None` without them.
    pub fn offset_at(&self, t: f64) -> Option<(Vec<f64>, Vec<f64>)> {
        let (e0, e1) = self.errors.as_ref()?;
        let tb = self.blend.min(self.horizon);
        let (a, b) = match self.kind {
            BlendKind::Responsive { .. } => responsive_weights(t, tb),
            BlendKind::Smooth => {
                let w = blend_weight(t, tb);
                (w, rate_weight(t, &w))
            }
        };
        let value = e0
            .iter()
            .zip(e1)
            .map(|(x, v)| x * a[0] + v * b[0])
            .collect();
        let rate = e0
            .iter()
            .zip(e1)
            .map(|(x, v)| x * a[1] + v * b[1])
            .collect();
        Some((value, rate))
    }

    /// Sets the blend time `T_b`, s (finite, > 0). Default 1 s. Where the horizon is shorter,
    /// the blend ends with the horizon (`T_b = min(T_b, horizon)`, docs/replanning.md).
    pub fn with_blend(mut self, blend: f64) -> Result<Self, PlanError> {
        self.blend = check("start.blend", blend, true)?;
        Ok(self)
    }

    /// Sets how the blend responds to the measured errors. Default [`BlendKind::Smooth`];
    /// `shape_blend` is checked (finite, > 0; field `start.shape_blend`).
    pub fn with_kind(mut self, kind: BlendKind) -> Result<Self, PlanError> {
        if let BlendKind::Responsive { shape_blend } = kind {
            check("start.shape_blend", shape_blend, true)?;
        }
        self.kind = kind;
        Ok(self)
    }

    /// Time into the desired motion at which the plan starts, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Planning horizon, s.
    pub fn horizon(&self) -> f64 {
        self.horizon
    }

    /// Measured configuration `[q_x, q_s]`.
    pub fn q(&self) -> &[f64] {
        &self.q
    }

    /// Measured velocity `[q̇_x, q̇_s]`.
    pub fn qd(&self) -> &[f64] {
        &self.qd
    }

    /// Blend time `T_b`, s.
    pub fn blend(&self) -> f64 {
        self.blend
    }

    /// How the blend responds to the measured errors.
    pub fn kind(&self) -> BlendKind {
        self.kind
    }
}

/// `w(t)` and its derivatives up to the 4th order for blend time `tb`: `1 − S(t/tb)` on
/// `[0, tb]`, zero after.
pub(crate) fn blend_weight(t: f64, tb: f64) -> [f64; 5] {
    // −S(s), S(s) = 126 s⁵ − 420 s⁶ + 540 s⁷ − 315 s⁸ + 70 s⁹, then 1 added to the value (in
    // this order: the smooth blend's plans stay bit-identical to earlier versions').
    let s_coeffs = [0.0, 0.0, 0.0, 0.0, 0.0, 126.0, -420.0, 540.0, -315.0, 70.0];
    let mut out = poly_jet(s_coeffs, t, tb, -1.0);
    if t < tb {
        out[0] += 1.0;
    }
    out
}

/// `c(s) · factor`, `s = t/tb`, for the polynomial `c` (coefficients by power), and its first
/// four derivatives in `t`, on `[0, tb]`; zero after.
fn poly_jet<const P: usize>(mut c: [f64; P], t: f64, tb: f64, factor: f64) -> [f64; 5] {
    if t >= tb {
        return [0.0; 5];
    }
    let s = (t / tb).max(0.0);
    let mut out = [0.0; 5];
    let mut scale = factor;
    for slot in &mut out {
        // Horner on the current derivative's coefficients.
        *slot = c.iter().rev().fold(0.0, |acc, &a| acc * s + a) * scale;
        for p in 0..P - 1 {
            c[p] = c[p + 1] * (p + 1) as f64;
        }
        c[P - 1] = 0.0;
        scale /= tb;
    }
    out
}

/// The responsive pair and their derivatives up to the 4th order for blend time `tb`:
/// `a = (1 − s)⁵ (1 + 5s)` and `b = t (1 − s)⁵`, `s = t/tb` (module doc).
pub(crate) fn responsive_weights(t: f64, tb: f64) -> ([f64; 5], [f64; 5]) {
    let a = poly_jet([1.0, 0.0, -15.0, 40.0, -45.0, 24.0, -5.0], t, tb, 1.0);
    let b = poly_jet([0.0, 1.0, -5.0, 10.0, -10.0, 5.0, -1.0], t, tb, tb);
    (a, b)
}

/// The acceleration weight `c₂ = t²/2 (1 − s)⁵`, `s = t/tb`, and its derivatives up to the 4th
/// order (`c₂(0) = ċ₂(0) = 0`, `c̈₂(0) = 1`; C⁴ into zero at `s = 1`, zero after).
pub(crate) fn acceleration_weight(t: f64, tb: f64) -> [f64; 5] {
    poly_jet([0.0, 0.0, 0.5, -2.5, 5.0, -5.0, 2.5, -0.5], t, tb, tb * tb)
}

/// `v = t·w` and its derivatives up to the 4th order from `w`'s (`v⁽ᵏ⁾ = t w⁽ᵏ⁾ + k w⁽ᵏ⁻¹⁾`).
pub(crate) fn rate_weight(t: f64, w: &[f64; 5]) -> [f64; 5] {
    std::array::from_fn(|k| t * w[k] + if k > 0 { k as f64 * w[k - 1] } else { 0.0 })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blend_is_one_to_zero_and_flat_at_both_ends() {
        let tb = 0.8;
        let w0 = blend_weight(0.0, tb);
        assert_eq!(w0[0], 1.0);
        assert!(w0[1..].iter().all(|d| d.abs() < 1e-12), "{w0:?}");
        let w1 = blend_weight(tb * (1.0 - 1e-12), tb);
        assert!(w1.iter().all(|d| d.abs() < 1e-6), "{w1:?}");
        // Each derivative is the central difference of the one below it.
        let (t, h) = (0.3, 1e-5);
        let (a, b, m) = (
            blend_weight(t - h, tb),
            blend_weight(t + h, tb),
            blend_weight(t, tb),
        );
        for k in 1..5 {
            let fd = (b[k - 1] - a[k - 1]) / (2.0 * h);
            assert!(
                (fd - m[k]).abs() < 1e-4 * m[k].abs().max(1.0),
                "order {k}: {fd} vs {}",
                m[k]
            );
        }
        let v = rate_weight(0.0, &w0);
        assert_eq!((v[0], v[1], v[2]), (0.0, 1.0, 0.0));
    }

    #[test]
    fn responsive_pair_curves_at_once_and_ends_flat() {
        let tb = 0.7;
        let (a, b) = responsive_weights(0.0, tb);
        let close = |x: f64, y: f64| (x - y).abs() < 1e-9 * y.abs().max(1.0);
        assert_eq!((a[0], b[0]), (1.0, 0.0));
        assert!(close(a[1], 0.0) && close(b[1], 1.0), "{a:?} {b:?}");
        // The curvature that gives a replanning loop its feedback (module doc).
        assert!(close(a[2], -30.0 / (tb * tb)), "{}", a[2]);
        assert!(close(b[2], -10.0 / tb), "{}", b[2]);
        // C⁴ into zero at the end (the 4th derivative goes as 1 − s), and zero after.
        let (a1, b1) = responsive_weights(tb * (1.0 - 1e-9), tb);
        assert!(
            a1.iter().chain(&b1).all(|d| d.abs() < 1e-4),
            "{a1:?} {b1:?}"
        );
        assert_eq!(responsive_weights(tb, tb), ([0.0; 5], [0.0; 5]));
        // Each derivative is the central difference of the one below it, and the closed forms
        // (1 − s)⁵ (1 + 5s), t (1 − s)⁵ hold.
        let (t, h) = (0.25, 1e-5);
        let (lo, hi, m) = (
            responsive_weights(t - h, tb),
            responsive_weights(t + h, tb),
            responsive_weights(t, tb),
        );
        let s = t / tb;
        assert!(close(m.0[0], (1.0 - s).powi(5) * (1.0 + 5.0 * s)));
        assert!(close(m.1[0], t * (1.0 - s).powi(5)));
        for k in 1..5 {
            for (l, u, c) in [(&lo.0, &hi.0, &m.0), (&lo.1, &hi.1, &m.1)] {
                let fd = (u[k - 1] - l[k - 1]) / (2.0 * h);
                assert!(
                    (fd - c[k]).abs() < 1e-4 * c[k].abs().max(1.0),
                    "order {k}: {fd} vs {}",
                    c[k]
                );
            }
        }
    }

    #[test]
    fn acceleration_weight_starts_with_unit_curvature_and_ends_flat() {
        let tb = 0.6;
        let c = acceleration_weight(0.0, tb);
        assert_eq!((c[0], c[1]), (0.0, 0.0));
        assert!((c[2] - 1.0).abs() < 1e-12, "{c:?}");
        let end = acceleration_weight(tb * (1.0 - 1e-9), tb);
        assert!(end.iter().all(|d| d.abs() < 1e-4), "{end:?}");
        assert_eq!(acceleration_weight(tb, tb), [0.0; 5]);
        let (t, h) = (0.2, 1e-5);
        let m = acceleration_weight(t, tb);
        assert!((m[0] - t * t / 2.0 * (1.0 - t / tb).powi(5)).abs() < 1e-12);
        let (lo, hi) = (
            acceleration_weight(t - h, tb),
            acceleration_weight(t + h, tb),
        );
        for k in 1..5 {
            let fd = (hi[k - 1] - lo[k - 1]) / (2.0 * h);
            assert!((fd - m[k]).abs() < 1e-4 * m[k].abs().max(1.0), "order {k}");
        }
    }

    #[test]
    fn bad_settings_name_their_field() {
        let f = |r: Result<Start, PlanError>| match r {
            Err(PlanError::Setting { field, .. }) => field,
            other => panic!("{other:?}"),
        };
        assert_eq!(f(Start::new(0.0, 0.0, vec![], vec![])), "start.horizon");
        assert_eq!(f(Start::new(f64::NAN, 1.0, vec![], vec![])), "start.time");
        assert_eq!(
            f(Start::new(0.0, 1.0, vec![f64::INFINITY], vec![])),
            "start.q"
        );
        assert_eq!(f(Start::new(0.0, 1.0, vec![], vec![f64::NAN])), "start.qd");
        let s = Start::new(0.0, 1.0, vec![], vec![]).unwrap();
        assert_eq!(f(s.clone().with_blend(-1.0)), "start.blend");
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let kind = BlendKind::Responsive { shape_blend: bad };
            assert_eq!(f(s.clone().with_kind(kind)), "start.shape_blend");
        }
    }
}
