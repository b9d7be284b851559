//! The state estimate a replan starts from ([`Replan::estimate`](crate::Replan::estimate);
//! docs/replanning.md, "A state estimate for the replan start").
//!
//! Why: every replan blends its start's deviation out over the blend, and a system whose arms
//! have little authority (body-arms: about 1/130 of the body's) magnifies each start's error into
//! arm motion, so sensor noise handed to every start drives the arms out of range (measured:
//! `--noise 0.05,0.5` alone fails 342 of 800 replans on the body-arms study's scenario). The
//! controllers still act on the measurement; only the replans' starts are filtered.
//!
//! The estimate is of the deviation from the current plan, `d = [q − q^p, q̇ − q̇^p]`, which is
//! slow where the plan is followed, rather than of the state itself, which moves with the plan.
//! Each control tick predicts it from the last estimate and the torques the controllers
//! actually commanded (they act on the measurement `d_k`, noise included, and the robot moves
//! with what they command), on the nominal model linearised at rest (the designed loop of
//! [`crate::stability`] over one tick: `Φ` the plant, `Φ_cl` the closed loop, `c_k` the
//! controllers' own state, their arms' integrals and filters):
//!
//! ```text
//! d̂⁻_{k+1} = Φ d̂_k + (Φ_cl,dd − Φ) d_k + Φ_cl,dc c_k + G ŵ_k     (τ_k = T [d_k, c_k] drives the plant)
//! d̂_{k+1}  = d̂⁻_{k+1} + α (d_{k+1} − d̂⁻_{k+1}),   α = 1 − exp(−Δt_c/τ)
//! ŵ_{k+1}  = ŵ_k + (β/Δt_c) (q̇_{k+1} − q̇̂⁻_{k+1}),  β = 2 − α − 2√(1 − α)
//! ```
//!
//! `ŵ` is a disturbance acceleration on every coordinate (`G ŵ` adds `Δt²/2 ŵ` to the
//! positions, `Δt ŵ` to the rates): what the nominal model does not have (friction, a push, a
//! mismatched plant) would otherwise bias the estimate by about `a τ` in the rates. `β` makes
//! the pair critically damped on a free coordinate (a double root `√(1 − α)`). With the input
//! known, the estimate's error evolves by the plant alone (noise aside), not by the
//! controllers' gains (the arms' servos are stiff, and would carry an angle's error into the
//! rates); the error's one-tick matrix is built and its spectral radius must be below 1, else
//! the run is refused naming `replan.estimate` ([`Estimate::new`]: roughly `τ` must be shorter
//! than the pendulum's `1/λ`). At a hand-over the deviation is re-expressed against the new plan
//! (`d̂ += r_old(t) − r_new(t)`), so the estimate of the state itself does not jump.
//!
//! Measured (docs/replanning.md, "A state estimate for the replan start"): on the body-arms
//! study's scenario with sensor noise alone it halves the failed replans and more, but with the
//! ball's friction it fails far more of them than the raw measurement (the arms magnify the
//! estimate's transient errors at each change of the friction's sign), so it is off by default.

use crate::SimError;
use crate::control::{ControlSettings, RefState};
use crate::stability::ClosedLoop;
use nalgebra::{DMatrix, DVector, SVector};

/// The constant-gain observer of the module doc.
pub struct Estimate<const N: usize, const NS: usize> {
    /// `Φ`, the plant over one tick.
    plant: DMatrix<f64>,
    /// `[Φ_cl,dd − Φ, Φ_cl,dc]`: what the commanded torques add, from `[d_k, c_k]`.
    input: DMatrix<f64>,
    arms: Vec<usize>,
    alpha: f64,
    /// The disturbance's gain `β` (module doc).
    beta: f64,
    dt: f64,
    /// `d̂` at the last tick.
    d: DVector<f64>,
    /// `ŵ`, the estimated disturbance acceleration on every coordinate.
    w: DVector<f64>,
    /// `[d_k, c_k]` measured at the last tick, the torques' input.
    z: DVector<f64>,
    /// The prediction (a buffer: nothing is allocated per tick).
    next: DVector<f64>,
    started: bool,
}

impl<const N: usize, const NS: usize> Estimate<N, NS> {
    /// The observer with time constant `tau` (> 0) at `control`'s rate on the designed loop
    /// `one` (one control tick). An error naming `replan.estimate` where `tau` is not below
    /// `1/λ`, the time constant of the plant's fastest unstable mode (the estimate would
    /// diverge, module doc).
    pub fn new(one: &ClosedLoop, control: &ControlSettings, tau: f64) -> Result<Self, SimError> {
        let n = 2 * N;
        let nz = one.matrix.nrows();
        let dt = 1.0 / control.control_hz;
        let alpha = 1.0 - (-dt / tau).exp();
        // A critically damped pair with the disturbance (module doc).
        let beta = 2.0 - alpha - 2.0 * (1.0 - alpha).sqrt();
        // The estimate's error over one tick, [e, ε] (noise aside).
        let mut err = DMatrix::<f64>::zeros(n + N, n + N);
        for r in 0..n {
            for c in 0..n {
                err[(r, c)] = (1.0 - alpha) * one.plant[(r, c)];
            }
        }
        for i in 0..N {
            err[(i, n + i)] = (1.0 - alpha) * dt * dt / 2.0;
            err[(N + i, n + i)] = (1.0 - alpha) * dt;
            for c in 0..n {
                err[(n + i, c)] = -beta / dt * one.plant[(N + i, c)];
            }
            err[(n + i, n + i)] = 1.0 - beta;
        }
        let radius = err
            .complex_eigenvalues()
            .iter()
            .fold(0.0_f64, |m, z| m.max(z.norm()));
        if radius >= 1.0 {
            return Err(SimError::Setting {
                field: "replan.estimate",
                reason: format!(
                    "{tau} s is too slow for this system: the estimate's error grows by {radius:.4} per control tick (the plant's unstable mode at rest is faster than it)"
                ),
            });
        }
        let mut input = one.matrix.rows(0, n).into_owned();
        let dd = input.view((0, 0), (n, n)) - &one.plant;
        input.view_mut((0, 0), (n, n)).copy_from(&dd);
        Ok(Self {
            plant: one.plant.clone(),
            input,
            arms: one.arms.clone(),
            alpha,
            beta,
            dt,
            d: DVector::zeros(n),
            w: DVector::zeros(N),
            z: DVector::zeros(nz),
            next: DVector::zeros(n),
            started: false,
        })
    }

    /// One control tick: the measured `qm`, `qdm`, the current plan's reference `now` at this
    /// tick, `before` the previous plan's reference at this tick where the plan was handed
    /// over at this tick, and the controllers' state before this tick's update.
    pub fn update(
        &mut self,
        (qm, qdm): (&SVector<f64, N>, &SVector<f64, N>),
        now: &RefState<N>,
        before: Option<&RefState<N>>,
        (integral, filtered): &(SVector<f64, NS>, SVector<f64, NS>),
    ) {
        if self.started {
            // The prediction from the last tick: d̂⁻ = Φ d̂ + input · [d, c].
            self.next.gemv(1.0, &self.plant, &self.d, 0.0);
            self.next.gemv(1.0, &self.input, &self.z, 1.0);
            for i in 0..N {
                self.next[i] += self.w[i] * self.dt * self.dt / 2.0;
                self.next[N + i] += self.w[i] * self.dt;
            }
            if let Some(b) = before {
                for i in 0..N {
                    self.next[i] += b.q[i] - now.q[i];
                    self.next[N + i] += b.qd[i] - now.qd[i];
                }
            }
        }
        for i in 0..N {
            let (m, v) = (qm[i] - now.q[i], qdm[i] - now.qd[i]);
            self.z[i] = m;
            self.z[N + i] = v;
            if self.started {
                self.d[i] = self.next[i] + self.alpha * (m - self.next[i]);
                self.d[N + i] = self.next[N + i] + self.alpha * (v - self.next[N + i]);
                self.w[i] += self.beta / self.dt * (v - self.next[N + i]);
            } else {
                self.d[i] = m;
                self.d[N + i] = v;
            }
        }
        self.started = true;
        let na = self.arms.len();
        for (j, &a) in self.arms.iter().enumerate() {
            self.z[2 * N + j] = integral[a];
            self.z[2 * N + na + j] = filtered[a];
        }
    }

    /// The estimated configuration and velocity at this tick (after [`Self::update`]), the
    /// current plan's `now` plus the estimated deviation.
    pub fn state(&self, now: &RefState<N>) -> (SVector<f64, N>, SVector<f64, N>) {
        (
            SVector::from_fn(|i, _| now.q[i] + self.d[i]),
            SVector::from_fn(|i, _| now.qd[i] + self.d[N + i]),
        )
    }
}
