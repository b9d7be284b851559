//! The collocation baseline: Table II's problem on all four systems, the planner-seeded warm
//! start, what ε does, the bounds, and bad input.

use nalgebra::{DMatrix, Vector2};
use shapeplan_ballbot::Ballbot;
use shapeplan_ballbot_arms::BallbotArms;
use shapeplan_cart_pole::CartPole;
use shapeplan_collocation::*;
use shapeplan_core::numeric::cumulative_trapezoid;
use shapeplan_core::{ModelError, ShapeAcceleratedSystem};
use shapeplan_planar_ballbot::PlanarBallbot;
use shapeplan_planner::{Plan, Request, plan};
use shapeplan_trajectory::Trajectory;

fn table2() -> Trajectory {
    Trajectory::line(Vector2::zeros(), Vector2::new(2.0, 0.0), 5.0).unwrap()
}

/// The planner-seeded start: the plan's states (q̇_x integrated from q̈_x as the planner does).
fn seed<const NX: usize, const NS: usize, const N: usize>(p: &Plan) -> InitialGuess {
    let m = p.t.len();
    let dt = p.t[1] - p.t[0];
    let mut vx = DMatrix::zeros(m, NX);
    for j in 0..NX {
        let v = cumulative_trapezoid(m, 0.0, |_| dt, |i| p.qx_ddot[(i, j)]);
        vx.set_column(j, &nalgebra::DVector::from_vec(v));
    }
    let q = DMatrix::from_fn(m, N, |i, j| {
        if j < NX {
            p.qx[(i, j)]
        } else {
            p.qs[0][(i, j - NX)]
        }
    });
    let qd = DMatrix::from_fn(m, N, |i, j| {
        if j < NX {
            vx[(i, j)]
        } else {
            p.qs[1][(i, j - NX)]
        }
    });
    InitialGuess::States {
        t: p.t.clone(),
        q,
        qd,
    }
}

/// One full-size (N = 101) zero-initialised solve per system, and the seeded start on a
/// coarser grid (N = 26) against zeros on the same grid.
fn table2_row<Sys, const NX: usize, const NS: usize, const N: usize>(sys: &Sys, rmse_max: f64)
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let full = collocate(
        sys,
        &table2(),
        &InitialGuess::Zero,
        &CollocationSettings::default(),
    )
    .unwrap();
    assert_eq!(full.status, Status::Solved, "{}", sys.name());
    assert!(full.violation <= 1e-6 && full.kkt <= 1e-6);
    assert_eq!(full.t.len(), 101);
    assert!(
        full.rmse_world < rmse_max,
        "{} RMSE {}",
        sys.name(),
        full.rmse_world
    );
    assert!(full.peak_lean_deg <= 30.0 + 1e-9);
    // Start at rest on the path.
    assert!(full.qd.row(0).amax() <= 1e-6 && full.world[(0, 0)].abs() <= 1e-6);

    let p = plan(sys, &table2(), &Request::default()).unwrap();
    let coarse = CollocationSettings::default().with_points(26).unwrap();
    let zero = collocate(sys, &table2(), &InitialGuess::Zero, &coarse).unwrap();
    let seeded = collocate(sys, &table2(), &seed::<NX, NS, N>(&p), &coarse).unwrap();
    assert_eq!(zero.status, Status::Solved);
    assert_eq!(seeded.status, Status::Solved);
    // Both starts reach the same optimum (the problem is nearly convex at these leans).
    assert!(
        (zero.objective - seeded.objective).abs() <= 1e-6 * zero.objective.max(1e-3),
        "{}: {} vs {}",
        sys.name(),
        zero.objective,
        seeded.objective
    );
    // The seed starts far closer (objective and violation of its first iterate) ...
    assert!(seeded.history[0].objective < 0.01 * zero.history[0].objective);
    // ... but does not save iterations: recorded in docs/collocation.md.
    assert!(seeded.iterations + 2 >= zero.iterations);
    // The filter (default) never needs more steps than the l1 merit here.
    let merit = collocate(
        sys,
        &table2(),
        &seed::<NX, NS, N>(&p),
        &coarse.with_globalization(Globalization::L1Merit),
    )
    .unwrap();
    eprintln!(
        "{} N=26: zero {} it, seeded {} it (filter), {} it (l1 merit)",
        sys.name(),
        zero.iterations,
        seeded.iterations,
        merit.iterations
    );
    assert_eq!(merit.status, Status::Solved);
    assert!(seeded.iterations <= merit.iterations);
}

#[test]
fn table2_cart_pole() {
    table2_row(&CartPole::default(), 0.0211);
}

#[test]
fn table2_planar_ballbot() {
    table2_row(&PlanarBallbot::default(), 0.0479);
}

#[test]
fn table2_ballbot() {
    table2_row(&Ballbot::default(), 0.0479);
}

#[test]
fn table2_ballbot_arms() {
    table2_row(&BallbotArms::default(), 0.0489);
}

/// Why the planner's seed does not save SQP iterations on Table II's problem (issue 4's
/// target, docs/collocation.md "The warm start"), pinned on the planar ballbot at N = 101:
///
/// - free end: both starts take 3 steps; after the first step both iterates are equally
///   infeasible, and the worst defect sits in the last tenth of the horizon, where the
///   collocation optimum lets the body fall (≈ 8°, 37°/s at T) while the plan, like zeros, is
///   at rest, so the seed carries no information where convergence is decided;
/// - rest at the end (that region gone): both take 2 steps; the seed's first iterate is closer
///   (violation ~3× lower), but still hundreds of times above the tolerance, so the second,
///   correcting step is needed from both;
/// - a damped model (δ = 1e-3, linear convergence) does not favour the seed either.
#[test]
fn the_seed_does_not_save_iterations_and_why() {
    let sys = PlanarBallbot::default();
    let p = plan(&sys, &table2(), &Request::default()).unwrap();
    let seed = seed::<1, 1, 2>(&p);
    let run = |g: &InitialGuess, st: &CollocationSettings| {
        let s = collocate(&sys, &table2(), g, st).unwrap();
        assert_eq!(s.status, Status::Solved);
        s
    };
    let (h, t_end) = (0.05, 5.0);

    let free = CollocationSettings::default();
    let (zero, seeded) = (run(&InitialGuess::Zero, &free), run(&seed, &free));
    eprintln!(
        "free end: zero {} it, seeded {} it; after step 1: violation {:.3e} at t = {:.3} s vs \
         {:.3e} at t = {:.3} s",
        zero.iterations,
        seeded.iterations,
        zero.history[1].violation,
        zero.history[1].worst_time,
        seeded.history[1].violation,
        seeded.history[1].worst_time
    );
    assert_eq!((zero.iterations, seeded.iterations), (3, 3));
    // The seed starts far closer ...
    assert!(seeded.history[0].objective < 0.01 * zero.history[0].objective);
    // ... zeros are a feasible rest state, so no row is violated (reported at t = 0) ...
    assert_eq!(zero.history[0].violation, 0.0);
    assert_eq!(zero.history[0].worst_time, 0.0);
    for s in [&zero, &seeded] {
        let w = s.history[1].worst_time;
        // ... the worst defect after the first step is an interval's midpoint near the end ...
        assert!(w >= 0.9 * t_end, "worst defect at {w} s");
        let k = w / h - 0.5;
        assert!((k - k.round()).abs() < 1e-9, "{w} s is not a midpoint");
    }
    // ... and equally large from both starts.
    let (v0, v1) = (zero.history[1].violation, seeded.history[1].violation);
    assert!((v0 - v1).abs() <= 0.1 * v0, "{v0} vs {v1}");
    // The collocation optimum ends leaning and falling; the plan ends upright at rest.
    let last = zero.t.len() - 1;
    assert!(zero.q[(last, 1)].to_degrees() > 5.0 && zero.qd[(last, 1)].to_degrees() > 20.0);
    assert!(p.qs[0][(p.t.len() - 1, 0)].abs() < 1e-9);

    let rest = CollocationSettings::default().with_rest_at_end(true);
    let (zero, seeded) = (run(&InitialGuess::Zero, &rest), run(&seed, &rest));
    eprintln!(
        "rest at end: zero {} it, seeded {} it; after step 1: violation {:.3e} vs {:.3e}",
        zero.iterations, seeded.iterations, zero.history[1].violation, seeded.history[1].violation
    );
    assert_eq!((zero.iterations, seeded.iterations), (2, 2));
    // From zeros the end position (2 m away) is the worst row, reported at T.
    assert_eq!(zero.history[0].worst_time, t_end);
    assert!(seeded.history[1].violation < 0.5 * zero.history[1].violation);
    assert!(seeded.history[1].violation > 100.0 * rest.violation_tol());

    let damped = CollocationSettings::default()
        .with_regularization(1e-3)
        .unwrap();
    let (zero, seeded) = (run(&InitialGuess::Zero, &damped), run(&seed, &damped));
    eprintln!(
        "damped (δ = 1e-3): zero {} it, seeded {} it",
        zero.iterations, seeded.iterations
    );
    assert!(seeded.iterations >= zero.iterations);
}

/// Σ_k (τ_{k+1} − τ_k)², the roughness of the inputs.
fn roughness(tau: &DMatrix<f64>) -> f64 {
    (1..tau.nrows())
        .map(|k| (tau.row(k) - tau.row(k - 1)).norm_squared())
        .sum()
}

/// What ε does: with a tiny ε the inputs chatter from point to point (the states barely
/// constrain them at this resolution); ε = 1e-4 smooths them at a small cost in tracking.
#[test]
fn epsilon_smooths_the_inputs() {
    let sys = Ballbot::default();
    let run = |epsilon| {
        let st = CollocationSettings::default()
            .with_points(51)
            .and_then(|s| s.with_epsilon(epsilon))
            .unwrap();
        let s = collocate(&sys, &table2(), &InitialGuess::Zero, &st).unwrap();
        assert_eq!(s.status, Status::Solved);
        s
    };
    let (rough0, smooth) = (run(1e-6), run(1e-4));
    let (r0, r1) = (roughness(&rough0.tau), roughness(&smooth.tau));
    eprintln!(
        "eps 1e-6: roughness {r0:.4e} rmse {:.5}; eps 1e-4: roughness {r1:.4e} rmse {:.5}",
        rough0.rmse_world, smooth.rmse_world
    );
    assert!(r1 < 0.1 * r0, "roughness {r1} vs {r0}");
    assert!(smooth.rmse_world >= rough0.rmse_world);
}

/// A motion that needs more lean than allowed: the bound holds and the solve still converges.
#[test]
fn lean_bound_is_active_and_respected() {
    let fast = Trajectory::line(Vector2::zeros(), Vector2::new(2.0, 0.0), 2.0).unwrap();
    let st = CollocationSettings::default().with_points(41).unwrap();
    let free = collocate(&PlanarBallbot::default(), &fast, &InitialGuess::Zero, &st).unwrap();
    let bounded = collocate(
        &PlanarBallbot::default(),
        &fast,
        &InitialGuess::Zero,
        &st.clone().with_lean_limit_deg(10.0).unwrap(),
    )
    .unwrap();
    eprintln!(
        "free lean {:.3}° rmse {:.4}; bounded lean {:.3}° rmse {:.4}",
        free.peak_lean_deg, free.rmse_world, bounded.peak_lean_deg, bounded.rmse_world
    );
    assert_eq!(free.status, Status::Solved);
    assert_eq!(bounded.status, Status::Solved);
    assert!(free.peak_lean_deg > 10.5);
    assert!(bounded.peak_lean_deg <= 10.0 + 1e-9);
    assert!(bounded.rmse_world > free.rmse_world);
}

/// Rest at the end: stops at the goal, upright; an active torque bound holds.
#[test]
fn rest_at_end_and_torque_bound() {
    let st = CollocationSettings::default()
        .with_points(26)
        .unwrap()
        .with_rest_at_end(true)
        .with_transcription(Transcription::HermiteSimpson);
    let free = collocate(&Ballbot::default(), &table2(), &InitialGuess::Zero, &st).unwrap();
    let limit = 0.8 * free.tau.amax();
    let s = collocate(
        &Ballbot::default(),
        &table2(),
        &InitialGuess::Zero,
        &st.with_torque_limit(Some(limit)).unwrap(),
    )
    .unwrap();
    eprintln!(
        "rest: free peak torque {:.4} rmse {:.5}; bounded {:?} it {} rmse {:.5}",
        free.tau.amax(),
        free.rmse_world,
        s.status,
        s.iterations,
        s.rmse_world
    );
    for r in [&free, &s] {
        assert_eq!(r.status, Status::Solved);
        let last = r.t.len() - 1;
        assert!(r.qd.row(last).amax() <= 1e-6);
        assert!((r.world[(last, 0)] - 2.0).abs() <= 1e-6 && r.world[(last, 1)].abs() <= 1e-6);
        assert!(r.q[(last, 2)].abs() <= 1e-6 && r.q[(last, 3)].abs() <= 1e-6);
    }
    assert!(s.tau.amax() <= limit + 1e-9);
    assert!(s.rmse_world > free.rmse_world);
}

/// Bounds that cannot be met (2 m at rest with a millinewton-metre of torque): `infeasible`.
#[test]
fn infeasible_bounds_are_a_status() {
    let st = CollocationSettings::default()
        .with_points(21)
        .and_then(|s| s.with_rest_at_end(true).with_torque_limit(Some(1e-3)))
        .unwrap();
    let s = collocate(
        &PlanarBallbot::default(),
        &table2(),
        &InitialGuess::Zero,
        &st,
    )
    .unwrap();
    assert_eq!(s.status, Status::Infeasible);
    assert!(
        s.tau.amax() <= 1e-3 + 1e-12,
        "best iterate is within the bounds"
    );
}

/// The iteration limit stops the solve and returns the best iterate seen.
#[test]
fn iteration_limit_returns_the_best_iterate() {
    let st = CollocationSettings::default()
        .with_points(21)
        .and_then(|s| s.with_max_iters(1))
        .unwrap();
    let s = collocate(&Ballbot::default(), &table2(), &InitialGuess::Zero, &st).unwrap();
    assert_eq!(s.status, Status::MaxIterations);
    assert_eq!(s.iterations, 1);
    // The only feasible iterate seen is the (feasible) zero start; it is the best one.
    assert!(s.violation.is_finite());
    let min_viol = s
        .history
        .iter()
        .map(|h| h.violation)
        .fold(f64::INFINITY, f64::min);
    assert!(min_viol <= 1e-6);
    assert!(s.q.amax() == 0.0);
    assert!(
        s.violation <= 1e-6,
        "the violation is the returned iterate's"
    );
}

#[test]
fn bad_input_is_a_typed_error() {
    let sys = CartPole::default();
    // A bad setting is refused where it is set, naming the field (every field and message:
    // the settings module's unit tests).
    let bad = |st: Result<CollocationSettings, CollocationError>, field: &str| match st {
        Err(CollocationError::Setting { field: f, .. }) => assert_eq!(f, field),
        other => panic!("{field}: {other:?}"),
    };
    let d = CollocationSettings::default;
    bad(d().with_points(2), "points");
    bad(d().with_epsilon(f64::NAN), "epsilon");
    bad(d().with_lean_limit_deg(95.0), "lean_limit_deg");
    bad(d().with_torque_limit(Some(-1.0)), "torque_limit");
    bad(d().with_max_iters(0), "max_iters");
    bad(d().with_kkt_tol(0.0), "kkt_tol");
    bad(d().with_armijo(0.7), "armijo");
    // Non-finite guess.
    let mut q = DMatrix::zeros(3, 2);
    q[(1, 1)] = f64::NAN;
    let g = InitialGuess::States {
        t: vec![0.0, 2.5, 5.0],
        q,
        qd: DMatrix::zeros(3, 2),
    };
    assert!(matches!(
        collocate(&sys, &table2(), &g, &CollocationSettings::default()),
        Err(CollocationError::Model(ModelError::NonFinite { .. }))
    ));
    // Wrong shape, short coverage, non-increasing time.
    let g = InitialGuess::States {
        t: vec![0.0, 5.0],
        q: DMatrix::zeros(2, 3),
        qd: DMatrix::zeros(2, 2),
    };
    assert!(matches!(
        collocate(&sys, &table2(), &g, &CollocationSettings::default()),
        Err(CollocationError::Guess { field, .. }) if field == "q"
    ));
    for t in [vec![0.0, 4.0], vec![0.0, 0.0]] {
        let g = InitialGuess::States {
            t,
            q: DMatrix::zeros(2, 2),
            qd: DMatrix::zeros(2, 2),
        };
        assert!(matches!(
            collocate(&sys, &table2(), &g, &CollocationSettings::default()),
            Err(CollocationError::Guess { field, .. }) if field == "t"
        ));
    }
    // A sideways path for a planar system.
    let diag = Trajectory::line(Vector2::zeros(), Vector2::new(1.0, 1.0), 5.0).unwrap();
    assert!(matches!(
        collocate(
            &sys,
            &diag,
            &InitialGuess::Zero,
            &CollocationSettings::default()
        ),
        Err(CollocationError::NotPlanar { .. })
    ));
}
