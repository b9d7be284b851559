//! The designed loops checked before they run (issue 23, item 4): at the chosen control rate
//! the balancing controller, the outer loop and the arms' controllers, as
//! [`Controller`] computes them, are put in closed loop with the nominal
//! model linearised at the upright rest state and discretised at the control period by zero-order
//! hold; the run goes ahead only when every closed-loop eigenvalue is inside the unit circle.
//!
//! Why a check at all: the gains come from an LQR on a model with the arms locked, and the
//! arms (and anything else the design does not see) run their own loops at the same rate. On a
//! robot with a heavy torso on a hip held that way, the design was unstable at 500 Hz: the
//! control sign flipped every tick and the robot fell 0.1 s into an undisturbed run (a robot a
//! user added by following docs/adding-a-system.md; the test-only system of
//! `crates/sim/tests/stability.rs` reproduces it, and shows this check refusing that design).
//!
//! The linear closed loop: the plant `M(0) q̈ + (∂G/∂q) q = τ` (`C q̇` is of second order at
//! rest; friction, pushes and noise are the plant's, not the design's) as
//! `x_{k+1} = Φ x_k + Γ τ_k`, `x = [q, q̇]`, and the controller's tick `τ_k = T z_k`,
//! `c_{k+1} = U z_k`, `z = [x, c]` with `c` the controller's own state (the arms' error
//! integrals and filtered compensation). `T` and `U` are the derivatives of
//! [`Controller::update`](crate::Controller::update) itself at rest (central differences of
//! the very code that runs; it is affine there but for `M(q)` and `C q̇` in the computed
//! torque, whose second-order terms the differences cancel), so the check cannot drift from
//! the controller. Without the outer loop nothing holds the position: `q_x` and `q̇_x` are then
//! free integrators (eigenvalues 1 of a block of their own, as the dynamics do not depend on
//! them) and are left out, as are the arm filters the outer loop feeds.

use crate::SimError;
use crate::closed_loop::LoopSettings;
use crate::control::{ControlSettings, Controller, RefState, linear_model};
use nalgebra::{DMatrix, SVector};
use shapeplan_core::ShapeAcceleratedSystem;

/// How far above the integration rate [`needed_rate`] looks for a stable rate: up to this
/// many times `integration_hz`.
pub const MAX_RATE_FACTOR: usize = 16;

/// A control rate chosen from the model because the default one is unstable.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RateChoice {
    /// The rate run, Hz.
    pub control_hz: f64,
    /// The default rate it replaces, Hz.
    pub default_hz: f64,
    /// The closed loop's spectral radius at the default rate (≥ 1).
    pub default_radius: f64,
    /// The closed loop's spectral radius at the chosen rate (< 1).
    pub radius: f64,
}

/// Spectral radius of the designed closed loop (see the module doc) at `control`'s rate on
/// `model`'s linearisation at rest. `< 1`: stable.
pub fn closed_loop_radius<Sys, const NX: usize, const NS: usize, const N: usize>(
    model: &Sys,
    control: &ControlSettings,
) -> Result<f64, SimError>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let cl = closed_loop_transition::<Sys, NX, NS, N>(model, control)?;
    let nz = cl.matrix.nrows();
    let (n, na) = (2 * N, cl.arms.len());
    // Without position feedback (the outer loop off, or on with no share that feeds the
    // position back: the arms' share off under replanning on an arms-only plan) the positions
    // are the plan's to hold, and their modes (a double integrator) are left out, as open loop.
    let keep: Vec<usize> = if control.outer_loop && cl.position_feedback {
        (0..nz).collect()
    } else {
        (0..nz)
            .filter(|&i| !(i < NX || (N..N + NX).contains(&i) || i >= n + na))
            .collect()
    };
    let sub = DMatrix::from_fn(keep.len(), keep.len(), |r, c| cl.matrix[(keep[r], keep[c])]);
    Ok(sub
        .complex_eigenvalues()
        .iter()
        .fold(0.0_f64, |m, z| m.max(z.norm())))
}

/// The designed closed loop over one control tick (the module doc): `z_{k+1} = matrix · z_k`,
/// `z = [q − q^p, q̇ − q̇^p, ∫e_arms, filtered_arms]`, the deviation from the plan and the
/// controllers' own state on the arms of `arms` (shape indices, in this order), on the nominal
/// model linearised at rest and discretised by zero-order hold at `control`'s rate. The
/// replanning loop predicts the state at a hand-over with it ([`crate::Prediction`]).
pub struct ClosedLoop {
    /// The transition matrix, `2N + 2·arms` square.
    pub matrix: DMatrix<f64>,
    /// The arms' shape indices (into `q_s`), the order of the controller-state rows.
    pub arms: Vec<usize>,
    /// Whether the controllers feed the position error `q_x − q_x^p` back at all.
    pub position_feedback: bool,
    /// The plant alone over one tick, `x_{k+1} = plant · x_k` with the torques held at zero
    /// (`Φ` of the module doc, `2N` square).
    pub plant: DMatrix<f64>,
}

/// [`ClosedLoop`] for `control` on `model`.
pub fn closed_loop_transition<Sys, const NX: usize, const NS: usize, const N: usize>(
    model: &Sys,
    control: &ControlSettings,
) -> Result<ClosedLoop, SimError>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let mut ctl = Controller::<Sys, NX, NS, N>::new(model, control)?;
    let dt = 1.0 / control.control_hz;
    // The plant, x = [q, q̇], τ on every coordinate; ZOH by the augmented exponential.
    let (m, dg) = linear_model::<Sys, NX, NS, N>(model);
    let m_inv = m.try_inverse().ok_or_else(|| SimError::Design {
        reason: "mass matrix singular at rest".into(),
    })?;
    let n = 2 * N;
    let mut aug = DMatrix::<f64>::zeros(n + N, n + N);
    let minv_dg = &m_inv * &dg;
    for i in 0..N {
        aug[(i, N + i)] = 1.0;
        for j in 0..N {
            aug[(N + i, j)] = -minv_dg[(i, j)];
            aug[(N + i, n + j)] = m_inv[(i, j)];
        }
    }
    let e = (aug * dt).exp();
    let phi = e.view((0, 0), (n, n)).into_owned();
    let gamma = e.view((0, n), (n, N)).into_owned();
    // The controller's own state: the arms' integrals and filters.
    let arms: Vec<usize> = (0..NS - NX).filter(|&i| ctl.is_arm(i)).collect();
    let na = arms.len();
    let nz = n + 2 * na;
    let rest = RefState {
        q: SVector::zeros(),
        qd: SVector::zeros(),
        qdd: SVector::zeros(),
    };
    // One tick from z: (τ, the controller's next state), as one vector.
    let mut tick = |z: &DMatrix<f64>| -> DMatrix<f64> {
        let q = SVector::<f64, N>::from_fn(|i, _| z[i]);
        let qd = SVector::<f64, N>::from_fn(|i, _| z[N + i]);
        let mut integral = SVector::<f64, NS>::zeros();
        let mut filtered = SVector::<f64, NS>::zeros();
        for (k, &a) in arms.iter().enumerate() {
            integral[a] = z[n + k];
            filtered[a] = z[n + na + k];
        }
        ctl.set_state(integral, filtered);
        let c = ctl.update(&q, &qd, &rest);
        let (integral, filtered) = ctl.state();
        let mut out = DMatrix::<f64>::zeros(N + 2 * na, 1);
        for i in 0..N {
            out[i] = c.tau[i];
        }
        for (k, &a) in arms.iter().enumerate() {
            out[N + k] = integral[a];
            out[N + na + k] = filtered[a];
        }
        out
    };
    let h = 1e-6;
    let mut jac = DMatrix::<f64>::zeros(N + 2 * na, nz);
    for j in 0..nz {
        let mut up = DMatrix::<f64>::zeros(nz, 1);
        up[j] = h;
        let down = -&up;
        let d = (tick(&up) - tick(&down)) / (2.0 * h);
        jac.set_column(j, &d.column(0));
    }
    let t = jac.rows(0, N).into_owned();
    let mut cl = DMatrix::<f64>::zeros(nz, nz);
    cl.view_mut((0, 0), (n, nz)).copy_from(&(&gamma * &t));
    let plant = cl.view((0, 0), (n, n)) + &phi;
    cl.view_mut((0, 0), (n, n)).copy_from(&plant);
    cl.view_mut((n, 0), (2 * na, nz))
        .copy_from(&jac.rows(N, 2 * na));
    let position_feedback = jac.columns(0, NX).iter().any(|x| x.abs() > 1e-9);
    Ok(ClosedLoop {
        matrix: cl,
        arms,
        position_feedback,
        plant: phi,
    })
}

/// `settings` with the control rate `hz` (and, above the integration rate, the integration
/// rate with it), if that is a valid set of settings.
fn at_rate(settings: &LoopSettings, hz: f64) -> Option<LoopSettings> {
    let mut s = settings.clone();
    s.control.control_hz = hz;
    if hz > s.integration_hz {
        s.integration_hz = hz;
    }
    s.validate().ok().map(|_| s)
}

/// Whether `hz` is written exactly with 3 decimals (as a user can give it back as
/// `control_hz`, which must divide the integration rate to 1e-9): 1000 and 31.25, not 2000/3.
fn typeable(hz: f64) -> bool {
    let written = (hz * 1000.0).round() / 1000.0;
    (written - hz).abs() <= 1e-12 * hz
}

/// The lowest control rate above `settings`' at which the designed loops are stable, with its
/// spectral radius: first the rates the integration rate is a whole multiple of (and the
/// replanning rate divides), then whole multiples of the integration rate up to
/// [`MAX_RATE_FACTOR`] times it (which need `integration_hz` raised too); only rates written
/// exactly with 3 decimals, so that the rate reported can be given back. `None` if there is
/// none.
pub fn needed_rate<Sys, const NX: usize, const NS: usize, const N: usize>(
    model: &Sys,
    settings: &LoopSettings,
) -> Option<(f64, f64)>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let (from, fast) = (settings.control.control_hz, settings.integration_hz);
    let below = (1..=(fast / from).floor().max(1.0) as usize)
        .rev()
        .map(|k| fast / k as f64);
    let above = (2..=MAX_RATE_FACTOR).map(|k| fast * k as f64);
    below
        .chain(above)
        .filter(|&hz| hz > from && typeable(hz))
        .filter_map(|hz| at_rate(settings, hz))
        .find_map(|s| {
            let r = closed_loop_radius::<Sys, NX, NS, N>(model, &s.control).ok()?;
            (r < 1.0).then_some((s.control.control_hz, r))
        })
}

/// Checks the designed loops at `settings`' control rate: the spectral radius when stable,
/// else [`SimError::Unstable`] with the rate that would be ([`needed_rate`]).
pub fn require_stable<Sys, const NX: usize, const NS: usize, const N: usize>(
    model: &Sys,
    settings: &LoopSettings,
) -> Result<f64, SimError>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let radius = closed_loop_radius::<Sys, NX, NS, N>(model, &settings.control)?;
    if radius < 1.0 {
        return Ok(radius);
    }
    Err(SimError::Unstable {
        control_hz: settings.control.control_hz,
        integration_hz: settings.integration_hz,
        radius,
        needed: needed_rate::<Sys, NX, NS, N>(model, settings).map(|(hz, _)| hz),
    })
}

/// The settings to run: `settings` when its loops are stable; when they are not and the rate
/// is the default ([`DEFAULT_CONTROL_HZ`](crate::control::DEFAULT_CONTROL_HZ), written or
/// not: another rate is the user's choice, and refused), the same at the
/// lowest stable rate the integration rate allows ([`needed_rate`]), with what was chosen.
/// Otherwise [`SimError::Unstable`], naming the rate needed.
pub fn resolve_rate<Sys, const NX: usize, const NS: usize, const N: usize>(
    model: &Sys,
    settings: &LoopSettings,
) -> Result<(LoopSettings, Option<RateChoice>), SimError>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    settings.validate()?;
    let err = match require_stable::<Sys, NX, NS, N>(model, settings) {
        Ok(_) => return Ok((settings.clone(), None)),
        Err(e) => e,
    };
    let SimError::Unstable {
        radius,
        needed: Some(hz),
        ..
    } = err
    else {
        return Err(err);
    };
    let default = settings.control.control_hz == crate::control::DEFAULT_CONTROL_HZ;
    if !default || hz > settings.integration_hz {
        return Err(err);
    }
    let mut s = settings.clone();
    s.control.control_hz = hz;
    let chosen = closed_loop_radius::<Sys, NX, NS, N>(model, &s.control)?;
    Ok((
        s,
        Some(RateChoice {
            control_hz: hz,
            default_hz: settings.control.control_hz,
            default_radius: radius,
            radius: chosen,
        }),
    ))
}

/// The share of a mode's deviation that the designed loop must remove within one replan period
/// for [`crate::Prediction::FastModes`] to count the mode as settled by the hand-over: a mode
/// of the period's transition `Φ_cl^P` with eigenvalue `|μ| <` this (95 % of its deviation
/// gone within the period, `e⁻³`).
pub const SETTLED: f64 = 0.049_787_068_367_863_944;

/// Points of the contour integral of [`fast_mode_correction`].
const CONTOUR_POINTS: usize = 256;

/// With `phi_p` the designed closed loop's transition over one replan period (`Φ_cl^P`): the
/// correction `(Φ_cl^P − I) Π_f` that, added to a deviation `z` held over the period, carries
/// the part of `z` on the fast modes (those with `|μ| <` [`SETTLED`]: the loop removes them
/// within the period) through the closed loop and holds the rest. `Π_f` is the spectral
/// projector on the fast modes, the resolvent's contour integral on a circle between the fast
/// and the slow eigenvalues (trapezoid rule, whose error falls as the gap's ratio to the power
/// of the points; every mode fast: `Π_f = I`, the closed loop's prediction). `None` when no mode is fast, so the
/// prediction is the held error, bit for bit.
pub fn fast_mode_correction(phi_p: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    use nalgebra::Complex;
    let n = phi_p.nrows();
    let ident = DMatrix::<f64>::identity(n, n);
    let mags: Vec<f64> = phi_p
        .complex_eigenvalues()
        .iter()
        .map(|z| z.norm())
        .collect();
    let fast = mags
        .iter()
        .copied()
        .filter(|&m| m < SETTLED)
        .fold(None, |a: Option<f64>, m| Some(a.map_or(m, |a| a.max(m))))?;
    let slow = mags
        .iter()
        .copied()
        .filter(|&m| m >= SETTLED)
        .fold(f64::INFINITY, f64::min);
    if !slow.is_finite() {
        return Some(phi_p - ident);
    }
    // A circle between the two groups (in ratio), not too near zero for the resolvent.
    let r = (fast.max(1e-3 * SETTLED) * slow).sqrt();
    let a = phi_p.map(|x| Complex::new(x, 0.0));
    let mut proj = DMatrix::<Complex<f64>>::zeros(n, n);
    for k in 0..CONTOUR_POINTS {
        let th = 2.0 * std::f64::consts::PI * (k as f64 + 0.5) / CONTOUR_POINTS as f64;
        let z = Complex::from_polar(r, th);
        let shifted = DMatrix::<Complex<f64>>::identity(n, n) * z - &a;
        let inv = shifted.try_inverse()?;
        proj += inv * z;
    }
    let proj = proj.map(|c| c.re / CONTOUR_POINTS as f64);
    Some((phi_p - ident) * proj)
}
