//! The planner against Table II, optimality, an independent LM, constraints and bad input.

use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt as MinpackLm};
use nalgebra::{DMatrix, DVector, Dyn, Owned, SMatrix, SVector, Vector2};
use num_dual::Dual64;
use shapeplan_ballbot::Ballbot;
use shapeplan_ballbot_arms::BallbotArms;
use shapeplan_cart_pole::CartPole;
use shapeplan_core::{Contributions, ParameterSet, ShapeAcceleratedSystem};
use shapeplan_planar_ballbot::PlanarBallbot;
use shapeplan_planner::*;
use shapeplan_trajectory::{Segment, Trajectory};
use std::f64::consts::FRAC_PI_2;

fn table2() -> Trajectory {
    Trajectory::line(Vector2::zeros(), Vector2::new(2.0, 0.0), 5.0).unwrap()
}

fn within(value: f64, want: f64, rel: f64) -> bool {
    (value - want).abs() <= rel * want.abs()
}

#[test]
fn table2_cart_pole() {
    let p = plan(&CartPole::default(), &table2(), &Request::default()).unwrap();
    assert!(matches!(p.status, Status::Converged(_)), "{:?}", p.status);
    assert!(
        within(p.rmse_world, 0.0211, 0.02),
        "cart-pole RMSE {}",
        p.rmse_world
    );
    assert_eq!(
        p.rmse_world, p.rmse_theta,
        "a cart's q_x is its world position"
    );
    assert_eq!(p.t.len(), 501);
}

#[test]
fn table2_ballbot_and_planar_agree() {
    let b3 = plan(&Ballbot::default(), &table2(), &Request::default()).unwrap();
    assert!(
        within(b3.rmse_world, 0.0478, 0.02),
        "ballbot RMSE {}",
        b3.rmse_world
    );
    let b2 = plan(&PlanarBallbot::default(), &table2(), &Request::default()).unwrap();
    assert!(
        (b2.rmse_world - b3.rmse_world).abs() < 1e-9,
        "{} vs {}",
        b2.rmse_world,
        b3.rmse_world
    );
    assert!(
        (b2.k[(0, 0)] - b3.k[(1, 0)]).abs() < 1e-9 * b2.k[(0, 0)].abs(),
        "K: φ = K θ̈ ↔ φy = K θ̈x"
    );
    assert!(b3.k[(0, 0)].abs() < 1e-12, "no roll for a motion along x");
}

/// What we get for the rows of Table II we do not match (see docs/planner.md).
#[test]
fn table2_rows_recorded_in_docs() {
    let arms = plan(&BallbotArms::default(), &table2(), &Request::default()).unwrap();
    assert!(
        within(arms.rmse_world, 0.04893, 0.002),
        "ballbot-arms {}",
        arms.rmse_world
    );
    let p13 =
        PlanarBallbot::new(shapeplan_planar_ballbot::Params::preset("ijrr2013").unwrap()).unwrap();
    let planar = plan(&p13, &table2(), &Request::default()).unwrap();
    assert!(
        within(planar.rmse_world, 0.04924, 0.002),
        "planar ijrr2013 {}",
        planar.rmse_world
    );
}

fn optimality<Sys, const NX: usize, const NS: usize, const N: usize>(sys: &Sys)
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let req = Request::default();
    let p = plan(sys, &table2(), &req).unwrap();
    let (prep, _) = prepare::<Sys, NX, NS, N>(sys, &table2(), &req).unwrap();
    let (j0, g0) = cost_and_gradient::<Sys, NX, NS, N>(sys, &prep, &p.k0);
    let (j, g) = cost_and_gradient::<Sys, NX, NS, N>(sys, &prep, &p.k);
    assert!(
        j < j0,
        "{}: J {j} does not improve on J(K0) = {j0}",
        sys.name()
    );
    assert!(
        g.amax() < 1e-6 * g0.amax(),
        "{}: gradient {} at K vs {} at K0",
        sys.name(),
        g.amax(),
        g0.amax()
    );
    assert_eq!(p.j_history[0], j0);
}

#[test]
fn optimum_is_a_local_minimum_better_than_k0() {
    optimality(&CartPole::default());
    optimality(&Ballbot::default());
}

/// The independent implementation: MINPACK-style LM from the `levenberg-marquardt` crate on the
/// same residuals and Jacobian.
struct Minpack<'a, Sys, const NX: usize, const NS: usize, const N: usize> {
    problem: ArgminProblem<'a, Sys, NX, NS, N>,
    p: DVector<f64>,
}

impl<Sys, const NX: usize, const NS: usize, const N: usize> LeastSquaresProblem<f64, Dyn, Dyn>
    for Minpack<'_, Sys, NX, NS, N>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;
    fn set_params(&mut self, x: &DVector<f64>) {
        self.p = x.clone();
    }
    fn params(&self) -> DVector<f64> {
        self.p.clone()
    }
    fn residuals(&self) -> Option<DVector<f64>> {
        Some(self.problem.residuals(&self.p))
    }
    fn jacobian(&self) -> Option<DMatrix<f64>> {
        Some(self.problem.jacobian_at(&self.p))
    }
}

fn cross_check<Sys, const NX: usize, const NS: usize, const N: usize>(sys: &Sys, req: &Request)
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let ours = plan(sys, &table2(), req).unwrap();
    let (prep, k0) = prepare::<Sys, NX, NS, N>(sys, &table2(), req).unwrap();
    let problem = ArgminProblem::<Sys, NX, NS, N>(PlanResiduals { sys, prep: &prep });
    let start = Minpack {
        p: prep.params_from(&k0),
        problem,
    };
    let (done, report) = MinpackLm::new().with_tol(1e-12).minimize(start);
    assert!(
        report.termination.was_successful(),
        "{:?}",
        report.termination
    );
    let theirs = prep.k_from(&done.p);
    let j_theirs = done.problem.residuals(&done.p).norm_squared();
    assert!(
        within(ours.j, j_theirs, 1e-8),
        "{}: J {} vs {}",
        sys.name(),
        ours.j,
        j_theirs
    );
    for r in 0..NS {
        for c in 0..NX {
            let (a, b) = (ours.k[(r, c)], theirs[(r, c)]);
            assert!(
                (a - b).abs() <= 1e-5 * b.abs().max(1e-3),
                "{}: K[{r},{c}] {a} vs {b}",
                sys.name()
            );
        }
    }
}

#[test]
fn optimum_agrees_with_the_levenberg_marquardt_crate() {
    cross_check(&CartPole::default(), &Request::default());
    cross_check(&Ballbot::default(), &Request::default());
    cross_check(&BallbotArms::default(), &Request::default());
}

#[test]
fn ad_jacobian_matches_finite_differences() {
    let sys = BallbotArms::default();
    // Along x only the x column of K moves q_s (the y column's derivatives are skipped as zero);
    // along a diagonal every column is live.
    let diagonal = Trajectory::line(Vector2::zeros(), Vector2::new(1.2, -0.7), 5.0).unwrap();
    for (objective, desired) in [
        (Objective::Position, table2()),
        (Objective::Acceleration, table2()),
        (Objective::Position, diagonal.clone()),
        (Objective::Acceleration, diagonal),
    ] {
        let req = Request::default()
            .with_objective(objective)
            .with_contributions(Contributions::new([
                ("body", 0.9),
                ("left-arm", 0.06),
                ("right-arm", 0.04),
            ]));
        let (prep, k0) = prepare::<_, 2, 6, 8>(&sys, &desired, &req).unwrap();
        let problem = ArgminProblem::<_, 2, 6, 8>(PlanResiduals {
            sys: &sys,
            prep: &prep,
        });
        let p = prep.params_from(&k0) * 1.1;
        let jac = problem.jacobian_at(&p);
        assert_eq!(jac.ncols(), 12);
        for c in 0..p.len() {
            let h = 1e-6 * p[c].abs().max(1e-3);
            let mut pp = p.clone();
            pp[c] += h;
            let mut pm = p.clone();
            pm[c] -= h;
            let fd = (problem.residuals(&pp) - problem.residuals(&pm)) / (2.0 * h);
            let scale = fd.amax().max(1e-9);
            if desired.eval(1.0).d[0].y != 0.0 {
                assert!(
                    fd.amax() > 1e-6,
                    "{objective:?} column {c} is live on a diagonal"
                );
            }
            assert!(
                (jac.column(c) - &fd).amax() < 1e-5 * scale,
                "{objective:?} column {c}: {}",
                (jac.column(c) - &fd).amax() / scale
            );
        }
    }
}

#[test]
fn arms_pushed_out_of_their_linear_region_are_flagged() {
    // A little arm contribution passes the K0 check, but the optimiser then uses the arms far
    // beyond 55°: the plan is returned, flagged infeasible with the reason.
    let req = Request::default().with_contributions(Contributions::new([
        ("body", 0.98),
        ("left-arm", 0.01),
        ("right-arm", 0.01),
    ]));
    let p = plan(&BallbotArms::default(), &table2(), &req).unwrap();
    let arm_peak = p.peak_shape[..4]
        .iter()
        .fold(0.0_f64, |a, b| a.max(*b))
        .to_degrees();
    // Measured: the arms swing through about 830° (J falls from 1.44 to 0.025 m²).
    assert!(arm_peak > 360.0, "arm peak {arm_peak}°");
    assert!(
        !p.feasible && p.warnings.iter().any(|w| w.contains("linear region")),
        "{:?}",
        p.warnings
    );
}

/// The figures behind the default initial damping (docs/planner.md): τ = 1e-3 crawls, 1e-9
/// converges in 3 iterations, both to the same optimum.
#[test]
fn initial_damping_figures() {
    let run = |tau: f64| {
        plan(
            &Ballbot::default(),
            &table2(),
            &Request::default().with_lm_damping(tau).unwrap(),
        )
        .unwrap()
    };
    let (slow, mid, fast) = (run(1e-3), run(1e-6), run(1e-9));
    assert_eq!(
        (slow.iterations, mid.iterations, fast.iterations),
        (14, 8, 3)
    );
    assert!(within(slow.j, fast.j, 1e-9) && within(mid.j, fast.j, 1e-9));
    let e = Request::default().with_lm_damping(0.0).unwrap_err();
    assert!(
        matches!(
            e,
            PlanError::Setting {
                field: "lm_damping",
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn nelder_mead_alternative_reaches_the_optimum() {
    let lm = plan(&CartPole::default(), &table2(), &Request::default()).unwrap();
    let nm = plan(
        &CartPole::default(),
        &table2(),
        &Request::default().with_method(Method::NelderMead),
    )
    .unwrap();
    assert!(within(nm.j, lm.j, 1e-6), "NM J {} vs LM J {}", nm.j, lm.j);
}

#[test]
fn acceleration_objective_shrinks_k_and_tracks_position_worse() {
    // The reason `position` is the default (docs/planner.md).
    let acc = plan(
        &CartPole::default(),
        &table2(),
        &Request::default().with_objective(Objective::Acceleration),
    )
    .unwrap();
    assert!(
        acc.k[(0, 0)] < acc.k0[(0, 0)],
        "K {} vs K0 {}",
        acc.k[(0, 0)],
        acc.k0[(0, 0)]
    );
    let k0_only = plan(
        &CartPole::default(),
        &table2(),
        &Request::default()
            .with_max_iters(1)
            .unwrap()
            .with_j_tolerance(1e300)
            .unwrap(),
    )
    .unwrap();
    let (prep, _) =
        prepare::<_, 1, 1, 2>(&CartPole::default(), &table2(), &Request::default()).unwrap();
    let (j_pos_at_k0, _) = cost_and_gradient::<_, 1, 1, 2>(&CartPole::default(), &prep, &acc.k0);
    let (j_pos_at_kacc, _) = cost_and_gradient::<_, 1, 1, 2>(&CartPole::default(), &prep, &acc.k);
    assert!(
        j_pos_at_kacc > j_pos_at_k0,
        "position error {j_pos_at_kacc} with the acceleration optimum vs {j_pos_at_k0} with K0"
    );
    assert!(acc.rmse_world > k0_only.rmse_world.min(0.03));
}

/// Both arms raised forward to 90° and back while the ball is asked to stay still.
fn arms_raised(sign: NetSign, method: Method) -> Plan {
    let up = -FRAC_PI_2;
    let seg = |a: f64, b: f64, t: f64| {
        Segment::nonic(Vector2::new(a, 0.0), Vector2::new(b, 0.0), t).unwrap()
    };
    let hold = |a: f64, t: f64| Segment::hold(Vector2::new(a, 0.0), t).unwrap();
    let profile = Trajectory::sequence(vec![
        hold(0.0, 1.0),
        seg(0.0, up, 2.0),
        hold(up, 2.0),
        seg(up, 0.0, 2.0),
        hold(0.0, 1.0),
    ])
    .unwrap();
    let req = Request::default()
        .with_constraints(vec![
            ShapeConstraint {
                shape: 1,
                profile: profile.clone(),
            },
            ShapeConstraint { shape: 3, profile },
        ])
        .with_net_sign(sign)
        .with_method(method);
    plan(
        &BallbotArms::default(),
        &Trajectory::hold(Vector2::zeros(), 8.0).unwrap(),
        &req,
    )
    .unwrap()
}

#[test]
fn constrained_arms_keep_the_ball_still_with_eq35() {
    let p = arms_raised(NetSign::Eq35, Method::LevenbergMarquardt);
    let k0 = arms_raised(NetSign::Eq35, Method::K0Only);
    assert!(
        k0.world.column(0).amax() < 0.05,
        "K0 alone keeps the ball within 5 cm"
    );
    let drift = p.world.column(0).amax().max(p.world.column(1).amax());
    assert!(drift < 0.05, "ball drifts {drift} m");
    // Arms forward move the CoM forward; the body leans back (φy < 0) by about 1°.
    let mid = p.t.iter().position(|&t| (t - 4.0).abs() < 1e-9).unwrap();
    let lean = p.qs[0][(mid, 5)].to_degrees();
    assert!(
        (-1.5..-0.5).contains(&lean),
        "body lean at t = 4 s: {lean}°"
    );
    // The arms follow their profiles exactly.
    assert!(
        (p.qs[0][(mid, 1)] + FRAC_PI_2).abs() < 1e-12
            && (p.qs[0][(mid, 3)] + FRAC_PI_2).abs() < 1e-12
    );
}

#[test]
fn algorithm1_step4_plus_sign_drifts_metres() {
    // Planning with K0 (Algorithm 1 step 5) on q̈_net = q̈_d + q̈_ac: the body leans the wrong way.
    let p = arms_raised(NetSign::AsPrintedInAlgorithm1, Method::K0Only);
    let drift = p.world.column(0).amax();
    assert!(
        drift > 1.0,
        "with '+' the ball should drift metres, got {drift} m"
    );
    // The optimiser can only repair it by flipping the sign of K against the physics.
    let opt = arms_raised(NetSign::AsPrintedInAlgorithm1, Method::LevenbergMarquardt);
    let right = arms_raised(NetSign::Eq35, Method::LevenbergMarquardt);
    assert!(
        opt.k[(5, 0)] * right.k[(5, 0)] < 0.0,
        "K_phi_y {} vs {}",
        opt.k[(5, 0)],
        right.k[(5, 0)]
    );
}

#[test]
fn equal_thirds_on_a_fast_move_are_caught_not_optimised() {
    let req = Request::default().with_contributions(
        Contributions::parse(
            "body=0.3333333333333333,left-arm=0.3333333333333333,right-arm=0.3333333333333334",
        )
        .unwrap(),
    );
    let e = plan(&BallbotArms::default(), &table2(), &req).unwrap_err();
    match &e {
        PlanError::OutsideLinearRegion {
            set,
            peak_deg,
            bound_deg,
            ..
        } => {
            assert!(
                set.ends_with("-arm") && *peak_deg > 150.0 && *bound_deg == 55.0,
                "{e}"
            );
        }
        other => panic!("expected OutsideLinearRegion, got {other}"),
    }
}

#[test]
fn body_beyond_30_degrees_is_infeasible() {
    let fast = Trajectory::line(Vector2::zeros(), Vector2::new(2.0, 0.0), 1.5).unwrap();
    let req = Request::default().with_allow_nonlinear(true);
    let p = plan(&Ballbot::default(), &fast, &req).unwrap();
    assert!(
        !p.feasible && p.warnings[0].contains("phi_y"),
        "{:?} peak {:?}",
        p.warnings,
        p.peak_shape
    );
    let strict = plan(&Ballbot::default(), &fast, &Request::default()).unwrap_err();
    assert!(
        matches!(strict, PlanError::OutsideLinearRegion { .. }),
        "{strict}"
    );
}

#[test]
fn bad_input_is_typed() {
    let sys = BallbotArms::default();
    let line = table2();
    let e = plan(&sys, &line, &Request::default().with_dt(0.03).unwrap()).unwrap_err();
    assert!(matches!(e, PlanError::Trajectory(_)), "{e}");
    // Out-of-range settings are refused by their setters, naming the field as the message
    // shows it.
    let d = Request::default;
    let refused = [
        ("dt", d().with_dt(f64::NAN).unwrap_err()),
        ("dt", d().with_dt(0.0).unwrap_err()),
        ("max_iters", d().with_max_iters(0).unwrap_err()),
        ("j_tolerance", d().with_j_tolerance(-1.0).unwrap_err()),
        (
            "step_tolerance",
            d().with_step_tolerance(f64::INFINITY).unwrap_err(),
        ),
        ("target_j", d().with_target_j(-1e-3).unwrap_err()),
        ("lm_damping", d().with_lm_damping(0.0).unwrap_err()),
        (
            "limits.body_deg",
            d().with_limits(LinearLimits {
                body_deg: -10.0,
                ..LinearLimits::default()
            })
            .unwrap_err(),
        ),
        (
            "limits.arm_deg",
            d().with_limits(LinearLimits {
                arm_deg: f64::NAN,
                ..LinearLimits::default()
            })
            .unwrap_err(),
        ),
        (
            "limits.floor_contact_deg",
            d().with_limits(LinearLimits {
                floor_contact_deg: 0.0,
                ..LinearLimits::default()
            })
            .unwrap_err(),
        ),
    ];
    for (want, e) in refused {
        assert!(
            matches!(e, PlanError::Setting { field, .. } if field == want)
                && e.to_string().starts_with(&format!("setting `{want}`: ")),
            "{want}: {e}"
        );
    }
    assert_eq!(
        d().with_dt(0.0).unwrap_err().to_string(),
        "setting `dt`: 0 must be finite and > 0"
    );
    assert_eq!(
        d().with_max_iters(0).unwrap_err().to_string(),
        "setting `max_iters`: must be >= 1"
    );
    let e = plan(
        &sys,
        &line,
        &Request::default().with_contributions(Contributions::new([("body", 0.5)])),
    )
    .unwrap_err();
    assert!(matches!(e, PlanError::Model(_)), "{e}");
    let hold = |s| ShapeConstraint {
        shape: s,
        profile: Trajectory::hold(Vector2::zeros(), 5.0).unwrap(),
    };
    let e = plan(
        &sys,
        &line,
        &Request::default().with_constraints((0..6).map(hold).collect()),
    )
    .unwrap_err();
    assert_eq!(e, PlanError::AllSetsConstrained);
    let e = plan(
        &sys,
        &line,
        &Request::default().with_constraints(vec![hold(4)]),
    )
    .unwrap_err();
    assert!(
        matches!(e, PlanError::ConstrainedSetContributes { .. }),
        "{e}"
    );
    let e = plan(
        &sys,
        &line,
        &Request::default().with_constraints(vec![hold(7)]),
    )
    .unwrap_err();
    assert!(matches!(e, PlanError::Constraint { shape: 7, .. }), "{e}");
    let diagonal = Trajectory::line(Vector2::zeros(), Vector2::new(1.0, 1.0), 5.0).unwrap();
    let e = plan(&CartPole::default(), &diagonal, &Request::default()).unwrap_err();
    assert!(matches!(e, PlanError::NotPlanar { .. }), "{e}");
    let _ = SVector::<f64, 1>::zeros();
}

/// The plan's pass counts (its compute limit, docs/benchmarks.md): LM evaluates one Jacobian
/// per iteration and at least one trial step's residuals, besides K⁰'s residuals; the final plan
/// reuses the accelerations of the best point's residual pass, so without optimisation only
/// K⁰'s pass happens.
#[test]
fn evaluations_count_the_passes_over_the_samples() {
    let lm = plan(&Ballbot::default(), &table2(), &Request::default()).unwrap();
    let e = lm.evaluations;
    assert!(lm.iterations >= 2, "{lm:?}");
    assert_eq!(e.jacobians, lm.iterations, "{e:?}");
    // Table II converges without a rejected step: K⁰'s pass and one per iteration.
    assert_eq!(e.residuals, lm.iterations + 1, "{e:?}");
    let k0 = plan(
        &Ballbot::default(),
        &table2(),
        &Request::default().with_method(Method::K0Only),
    )
    .unwrap();
    assert_eq!(
        k0.evaluations,
        Evaluations {
            residuals: 1,
            jacobians: 0
        }
    );
    // The plan built from the reused pass is its gain's, bit for bit.
    let sys = Ballbot::default();
    let (prep, _) = prepare::<_, 2, 2, 4>(&sys, &table2(), &Request::default()).unwrap();
    let k = SMatrix::<f64, 2, 2>::from_column_slice(lm.k.as_slice());
    let acc = PlanResiduals {
        sys: &sys,
        prep: &prep,
    }
    .accelerations::<4>(&k)
    .unwrap();
    for (i, a) in acc.iter().enumerate() {
        assert_eq!(
            (a[0], a[1]),
            (lm.qx_ddot[(i, 0)], lm.qx_ddot[(i, 1)]),
            "sample {i}"
        );
    }
}

/// The Jacobian pass's default ([`shapeplan_core::gamma_directional_ad`]) carries up to four
/// directions per pass on `Lanes`; each tangent must be the one `Dual64` pass along it gives,
/// bit for bit (the plans, and their golden outputs, depend on every bit), and so must Γ.
fn lanes_match<Sys, const NX: usize, const NS: usize, const N: usize>(sys: &Sys)
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let mut seed = 0x2545_f491_4f6c_dd1d_u64;
    let mut next = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    for n in 1..=9 {
        let x: [SVector<f64, NS>; 3] =
            std::array::from_fn(|o| SVector::from_fn(|_, _| next() * [0.3, 1.0, 4.0][o]));
        let dirs: Vec<[SVector<f64, NS>; 3]> = (0..n)
            .map(|_| std::array::from_fn(|_| SVector::from_fn(|_, _| next())))
            .collect();
        let mut out = vec![SVector::<f64, NX>::zeros(); n];
        let value = shapeplan_core::gamma_directional_ad(sys, &x, &dirs, &mut out).unwrap();
        for (d, got) in dirs.iter().zip(&out) {
            let dual = |v: &SVector<f64, NS>, t: &SVector<f64, NS>| {
                SVector::<Dual64, NS>::from_fn(|r, _| Dual64::new(v[r], t[r]))
            };
            let g = sys
                .gamma(
                    &dual(&x[0], &d[0]),
                    &dual(&x[1], &d[1]),
                    &dual(&x[2], &d[2]),
                )
                .unwrap();
            for r in 0..NX {
                assert_eq!(
                    got[r].to_bits(),
                    g[r].eps.to_bits(),
                    "{}: {n} directions",
                    sys.name()
                );
                assert_eq!(value[r].to_bits(), g[r].re.to_bits(), "{}", sys.name());
            }
        }
    }
}

#[test]
fn lanes_match_dual64_passes_bit_for_bit() {
    lanes_match(&CartPole::default());
    lanes_match(&PlanarBallbot::default());
    lanes_match(&Ballbot::default());
    lanes_match(&BallbotArms::default());
}
