//! The replan start's state estimate (`shapeplan_sim::estimate`): exact on the linear loop it
//! assumes, a filter of the noise, offset-free under a constant disturbance, refused when too
//! slow for the plant, and continuous across a hand-over.

use nalgebra::{DVector, SVector};
use shapeplan_ballbot_arms::BallbotArms;
use shapeplan_cart_pole::CartPole;
use shapeplan_core::ShapeAcceleratedSystem;
use shapeplan_sim::control::{ControlSettings, RefState};
use shapeplan_sim::estimate::Estimate;
use shapeplan_sim::stability::closed_loop_transition;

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
    run_pushed(sys, sigma, 0.0).0
}

/// [`run`] with a constant disturbance acceleration `push` on the first coordinate (a push,
/// the friction the model does not have) from tick 500 on; also returns the estimate's
/// largest error over the last 500 ticks (positions and rates).
fn run_pushed<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
    sigma: f64,
    push: f64,
) -> (f64, f64)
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
    let (mut err2, mut noise2, mut late) = (0.0, 0.0, 0.0_f64);
    let dt = 1.0 / control.control_hz;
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
        if k >= 1500 {
            late = late.max((qe - q).norm() + (qde - qd).norm());
        }
        if sigma == 0.0 && push == 0.0 {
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
        if k >= 500 {
            next[0] += push * dt * dt / 2.0;
            next[N] += push * dt;
        }
        z = next;
    }
    let ratio = if noise2 > 0.0 {
        (err2 / noise2).sqrt()
    } else {
        0.0
    };
    (ratio, late)
}

/// The disturbance estimate makes the observer offset-free: a constant unmodelled
/// acceleration (0.5 m/s² on the cart, 0.5 rad/s² on the ballbot's ball) leaves no lasting
/// error, where the prediction alone would lag it by about `a τ` in the rate.
#[test]
fn a_constant_disturbance_leaves_no_lasting_error() {
    let (_, cart) = run_pushed(&CartPole::default(), 0.0, 0.5);
    let (_, arms) = run_pushed(&BallbotArms::default(), 0.0, 0.5);
    for late in [cart, arms] {
        assert!(late < 1e-4, "error {late} 2 s after the disturbance began");
    }
}

#[test]
fn the_estimate_is_exact_on_the_designed_loop_and_filters_noise() {
    assert_eq!(run(&CartPole::default(), 0.0), 0.0);
    assert_eq!(run(&BallbotArms::default(), 0.0), 0.0);
    // α = 1 − exp(−0.002/0.05) ≈ 0.039: white noise through a plain filter with that gain
    // keeps √(α/(2 − α)) ≈ 0.14 of its size; the plant's own modes keep a little more.
    for ratio in [
        run(&CartPole::default(), 0.01),
        run(&BallbotArms::default(), 0.01),
    ] {
        assert!(
            ratio > 0.0 && ratio < 0.3,
            "estimate error / noise = {ratio}"
        );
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
