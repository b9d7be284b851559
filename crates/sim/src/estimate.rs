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
//! d̂⁻_{k+1} = Φ d̂_k + (Φ_cl,dd − Φ) d_k + Φ_cl,dc c_k        (the plant driven by τ_k = T [d_k, c_k])
//! d̂_{k+1}  = d̂⁻_{k+1} + α (d_{k+1} − d̂⁻_{k+1}),   α = 1 − exp(−Δt_c/τ)
//! ```
//!
//! With the input known, the estimate's error evolves by the plant alone,
//! `e_{k+1} = (1 − α) Φ e_k − α n_{k+1}`: the controllers' gains (the arms' servos are stiff)
//! do not carry it from the angles into the rates. It is stable when `(1 − α) ρ(Φ) < 1`, i.e.
//! `τ < 1/λ` with `λ` the plant's fastest unstable rate at rest (the pendulum's): a longer `τ`
//! is refused ([`Estimate::new`]). At a hand-over the deviation is re-expressed against the
//! new plan (`d̂ += r_old(t) − r_new(t)`), so the estimate of the state itself does not jump.

use crate::SimError;
use crate::control::{ControlSettings, RefState};
use crate::stability::ClosedLoop;
use nalgebra::{DMatrix, DVector, SVector};

/// The constant-gain observer of the module doc.
pub(crate) struct Estimate<const N: usize, const NS: usize> {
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
    pub(crate) fn new(
        one: &ClosedLoop,
        control: &ControlSettings,
        tau: f64,
    ) -> Result<Self, SimError> {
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
    pub(crate) fn update(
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
    pub(crate) fn state(&self, now: &RefState<N>) -> (SVector<f64, N>, SVector<f64, N>) {
        (
            SVector::from_fn(|i, _| now.q[i] + self.d[i]),
            SVector::from_fn(|i, _| now.qd[i] + self.d[N + i]),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stability::closed_loop_transition;
    use shapeplan_ballbot_arms::BallbotArms;
    use shapeplan_cart_pole::CartPole;
    use shapeplan_core::ShapeAcceleratedSystem;

    /// A deterministic stand-in for Gaussian noise (a fixed LCG, uniform on ±√3 σ: std σ).
    fn noise(seed: &mut u64, sigma: f64) -> f64 {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let u = (*seed >> 11) as f64 / (1u64 << 53) as f64;
        (2.0 * u - 1.0) * 3f64.sqrt() * sigma
    }

    /// The linear loop the observer assumes, run as the real one runs: the controllers act on
    /// the noisy measurement (`σ/10` on angles, `σ` on rates), the plant moves by what they
    /// command. Without noise the estimate is the true deviation at every tick; with noise,
    /// returns the rate estimate's RMS error over the noise's.
    fn run<Sys, const NX: usize, const NS: usize, const N: usize>(sys: &Sys, sigma: f64) -> f64
    where
        Sys: ShapeAcceleratedSystem<NX, NS, N>,
    {
        let control = ControlSettings::default();
        let one = closed_loop_transition::<Sys, NX, NS, N>(sys, &control).unwrap();
        let mut est = Estimate::<N, NS>::new(&one, &control, 0.05).unwrap();
        let (n, nz, na) = (2 * N, one.matrix.nrows(), one.arms.len());
        // The truth: 1 cm and 1° off the plan, rates and controller state zero.
        let mut z = DVector::<f64>::zeros(nz);
        z[0] = 0.01;
        z[N - 1] = 1f64.to_radians();
        let rest = RefState::<N> {
            q: SVector::zeros(),
            qd: SVector::zeros(),
            qdd: SVector::zeros(),
        };
        let mut seed = 7u64;
        let (mut err2, mut noise2) = (0.0, 0.0);
        for k in 0..2000 {
            let q = SVector::<f64, N>::from_fn(|i, _| z[i]);
            let qd = SVector::<f64, N>::from_fn(|i, _| z[N + i]);
            let qm = SVector::<f64, N>::from_fn(|i, _| z[i] + 0.1 * noise(&mut seed, sigma));
            let qdm = SVector::<f64, N>::from_fn(|i, _| z[N + i] + noise(&mut seed, sigma));
            let mut c = (SVector::<f64, NS>::zeros(), SVector::<f64, NS>::zeros());
            for (j, &a) in one.arms.iter().enumerate() {
                c.0[a] = z[n + j];
                c.1[a] = z[n + na + j];
            }
            est.update((&qm, &qdm), &rest, None, &c);
            let (qe, qde) = est.state(&rest);
            if sigma == 0.0 {
                assert!((qe - q).norm() + (qde - qd).norm() < 1e-12, "tick {k}");
            } else if k >= 200 {
                err2 += (qde - qd).norm_squared();
                noise2 += (qdm - qd).norm_squared();
            }
            // The loop's tick from what the controllers saw.
            let mut seen = z.clone();
            for i in 0..N {
                seen[i] = qm[i];
                seen[N + i] = qdm[i];
            }
            let mut next = &one.matrix * &seen;
            let plant = &one.plant * (z.rows(0, n) - seen.rows(0, n));
            for i in 0..n {
                next[i] += plant[i];
            }
            z = next;
        }
        if noise2 > 0.0 {
            (err2 / noise2).sqrt()
        } else {
            0.0
        }
    }

    #[test]
    fn the_estimate_is_exact_on_the_designed_loop_and_filters_noise() {
        assert_eq!(run(&CartPole::default(), 0.0), 0.0);
        assert_eq!(run(&BallbotArms::default(), 0.0), 0.0);
        // α = 1 − exp(−0.002/0.05) ≈ 0.039: white noise through a plain filter with that gain
        // keeps √(α/(2 − α)) ≈ 0.14 of its size; the plant's own modes keep a little more.
        for ratio in [run(&CartPole::default(), 0.01), run(&BallbotArms::default(), 0.01)] {
            assert!(ratio > 0.0 && ratio < 0.3, "estimate error / noise = {ratio}");
        }
    }

    #[test]
    fn a_time_constant_beyond_the_pendulum_s_is_refused() {
        let sys = CartPole::default();
        let control = ControlSettings::default();
        let one = closed_loop_transition::<CartPole, 1, 1, 2>(&sys, &control).unwrap();
        let err = Estimate::<2, 1>::new(&one, &control, 10.0).err().unwrap();
        assert!(err.to_string().contains("replan.estimate"), "{err}");
        assert!(Estimate::<2, 1>::new(&one, &control, 0.05).is_ok());
    }

    #[test]
    fn a_hand_over_re_expresses_the_deviation_without_moving_the_state() {
        let sys = CartPole::default();
        let control = ControlSettings::default();
        let one = closed_loop_transition::<CartPole, 1, 1, 2>(&sys, &control).unwrap();
        let plan = |x: f64| RefState::<2> {
            q: SVector::from([x, 0.02]),
            qd: SVector::from([0.1, 0.0]),
            qdd: SVector::zeros(),
        };
        let c = (SVector::<f64, 1>::zeros(), SVector::<f64, 1>::zeros());
        let (q, qd) = (SVector::from([0.0, 0.0]), SVector::from([0.0, 0.0]));
        // Two ticks on one plan, against the same two ticks with a hand-over at the second to
        // a plan 5 cm on: the same estimated state.
        let mut same = Estimate::<2, 1>::new(&one, &control, 0.05).unwrap();
        same.update((&q, &qd), &plan(0.0), None, &c);
        same.update((&q, &qd), &plan(0.0), None, &c);
        let mut est = Estimate::<2, 1>::new(&one, &control, 0.05).unwrap();
        est.update((&q, &qd), &plan(0.0), None, &c);
        est.update((&q, &qd), &plan(0.05), Some(&plan(0.0)), &c);
        let (a, b) = (est.state(&plan(0.05)), same.state(&plan(0.0)));
        assert!(
            (a.0 - b.0).norm() + (a.1 - b.1).norm() < 1e-15,
            "{a:?} against {b:?}"
        );
    }
}
