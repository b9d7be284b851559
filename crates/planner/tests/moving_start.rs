//! Planning from a moving start (docs/replanning.md): continuity at the start, the rest-to-rest
//! case unchanged, and a plan from a moving, perturbed state that reaches the goal.

use nalgebra::{SVector, Vector2};
use shapeplan_ballbot::Ballbot;
use shapeplan_ballbot_arms::BallbotArms;
use shapeplan_cart_pole::CartPole;
use shapeplan_core::{Contributions, ShapeAcceleratedSystem};
use shapeplan_planner::*;
use shapeplan_trajectory::Trajectory;

fn table2() -> Trajectory {
    Trajectory::line(Vector2::zeros(), Vector2::new(2.0, 0.0), 5.0).unwrap()
}

/// The rest-to-rest plan's state at sample `i`, perturbed by `dq`, `dqd` (full coordinates).
fn state_of(p: &Plan, i: usize, dq: &[f64], dqd: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let nx = p.qx.ncols();
    let ns = p.qs[0].ncols();
    // q̇_x from the plan's accelerations (trapezoid, as the planner integrates them).
    let mut v = vec![0.0; nx];
    for k in 1..=i {
        for (c, vc) in v.iter_mut().enumerate() {
            *vc += 0.5 * p.t[1] * (p.qx_ddot[(k - 1, c)] + p.qx_ddot[(k, c)]);
        }
    }
    let q = (0..nx + ns)
        .map(|c| if c < nx { p.qx[(i, c)] } else { p.qs[0][(i, c - nx)] } + dq[c])
        .collect();
    let qd = (0..nx + ns)
        .map(|c| if c < nx { v[c] } else { p.qs[1][(i, c - nx)] } + dqd[c])
        .collect();
    (q, qd)
}

/// How far the plan ends from Table II's goal (2 m along x).
fn goal_error(p: &Plan) -> f64 {
    let last = p.t.len() - 1;
    (p.world[(last, 0)] - 2.0).hypot(p.world[(last, 1)])
}

fn check_continuity(p: &Plan, q: &[f64], qd: &[f64]) {
    let nx = p.qx.ncols();
    for (c, want) in q.iter().enumerate().skip(nx) {
        let got = p.qs[0][(0, c - nx)];
        assert!((got - want).abs() < 1e-12, "shape {c}: {got} vs {want}");
        let rate = p.qs[1][(0, c - nx)];
        assert!(
            (rate - qd[c]).abs() < 1e-12,
            "rate {c}: {rate} vs {}",
            qd[c]
        );
    }
    for c in 0..nx {
        assert!((p.qx[(0, c)] - q[c]).abs() < 1e-12, "position {c}");
    }
}

#[test]
fn a_start_at_rest_prepares_the_rest_to_rest_data_bit_for_bit() {
    // The blend and the drift compensation vanish exactly at rest; only the prior on K
    // (docs/replanning.md) is added, and the plan lands where the rest-to-rest one does.
    let sys = Ballbot::default();
    let start = Start::new(0.0, 5.0, vec![0.0; 4], vec![0.0; 4]).unwrap();
    let moving = Request::default().with_start(Some(start));
    let (a, ka) = prepare::<_, 2, 2, 4>(&sys, &table2(), &Request::default()).unwrap();
    let (b, kb) = prepare::<_, 2, 2, 4>(&sys, &table2(), &moving).unwrap();
    assert_eq!((a.net, a.constrained), (b.net, b.constrained));
    assert_eq!((a.pos_desired, a.vel0, ka), (b.pos_desired, b.vel0, kb));
    assert!(a.prior.is_none() && b.prior.is_some());
    let base = plan(&sys, &table2(), &Request::default()).unwrap();
    let p = plan(&sys, &table2(), &moving).unwrap();
    assert!(
        (p.rmse_world - base.rmse_world).abs() < 0.01 * base.rmse_world,
        "{} vs {}",
        p.rmse_world,
        base.rmse_world
    );
}

#[test]
fn a_moving_start_is_continuous_and_reaches_the_goal() {
    let sys = Ballbot::default();
    let base = plan(&sys, &table2(), &Request::default()).unwrap();
    let r_w = sys.world_position(&SVector::from([1.0, 0.0]), &SVector::zeros())[0];
    // 1.5 s in: 5 cm behind (θx), 0.1 m/s slow, body 1° off its plan, a 5°/s rate error.
    let dq = [-0.05 / r_w, 0.0, 0.0, 1f64.to_radians()];
    let dqd = [-0.1 / r_w, 0.0, 0.0, 5f64.to_radians()];
    let (q, qd) = state_of(&base, 150, &dq, &dqd);
    let start = Start::new(1.5, 3.5, q.clone(), qd.clone()).unwrap();
    let p = plan(&sys, &table2(), &Request::default().with_start(Some(start))).unwrap();
    assert!(matches!(p.status, Status::Converged(_)), "{:?}", p.status);
    assert!(p.feasible, "{:?}", p.warnings);
    assert_eq!(p.t.len(), 351);
    check_continuity(&p, &q, &qd);
    // The goal: the end of the desired motion, 2 m along x. As close as the rest-to-rest plan
    // ends (a constant K leaves ~5 cm on Table II's line).
    let (goal_err, base_err) = (goal_error(&p), goal_error(&base));
    assert!(
        goal_err < base_err + 0.01,
        "ends {goal_err} m from the goal, the rest-to-rest plan {base_err} m"
    );
    // And it tracks the (blended) desired about as well as the rest-to-rest plan does.
    assert!(p.rmse_world < 2.0 * base.rmse_world, "{}", p.rmse_world);
}

#[test]
fn a_moving_start_with_arms_is_continuous_in_every_shape() {
    let sys = BallbotArms::default();
    // Body only: the arms' rows of K are zero, so the arms are carried by the blend alone
    // (from their measured angles and rates back to their plan).
    let req = Request::default().with_contributions(Contributions::body_only());
    let base = plan(&sys, &table2(), &req).unwrap();
    let dq = [0.1, -0.05, 0.005, -0.003, 0.004, 0.0, 0.01, -0.005];
    let dqd = [0.2, 0.1, -0.01, 0.01, 0.0, 0.005, 0.05, -0.03];
    let (q, qd) = state_of(&base, 100, &dq, &dqd);
    let start = Start::new(1.0, 2.0, q.clone(), qd.clone()).unwrap();
    let p = plan(&sys, &table2(), &req.with_start(Some(start))).unwrap();
    assert!(matches!(p.status, Status::Converged(_)), "{:?}", p.status);
    check_continuity(&p, &q, &qd);
}

/// A replan whose optimum is reached to round-off (the cart-pole, 1 s into Table II's line,
/// 2 cm behind and slow): the step after it makes J rise by round-off. Levenberg–Marquardt
/// then stops on that rejected step, which is within the step tolerance, instead of trying 40
/// ever more damped steps (one pass over the samples each; 44 passes before, docs/benchmarks.md
/// "Rejected steps"), and the plan is the optimum: J's gradient vanishes there.
#[test]
fn a_converged_replan_stops_at_its_first_rejected_step() {
    let sys = CartPole::default();
    let base = plan(&sys, &table2(), &Request::default()).unwrap();
    let (q, qd) = state_of(
        &base,
        100,
        &[-0.02, 0.5f64.to_radians()],
        &[-0.05, 2f64.to_radians()],
    );
    let req = Request::default().with_start(Some(Start::new(1.0, 2.0, q, qd).unwrap()));
    let p = plan(&sys, &table2(), &req).unwrap();
    assert_eq!(p.status, Status::Converged("step tolerance".into()));
    let e = p.evaluations;
    // K⁰'s pass, one accepted step per iteration but the last, and the one rejected step.
    assert_eq!(
        (e.jacobians, e.residuals),
        (p.iterations, p.iterations + 1),
        "{e:?}"
    );
    let (prep, _) = prepare::<_, 1, 1, 2>(&sys, &table2(), &req).unwrap();
    let (_, g0) = cost_and_gradient::<_, 1, 1, 2>(&sys, &prep, &p.k0);
    let (j, g) = cost_and_gradient::<_, 1, 1, 2>(&sys, &prep, &p.k);
    assert!(
        g.amax() < 1e-8 * g0.amax(),
        "gradient {} vs {} at K0",
        g.amax(),
        g0.amax()
    );
    assert_eq!(j, p.j);
}

const RESPONSIVE: BlendKind = BlendKind::Responsive { shape_blend: 0.5 };

/// The first planned shape acceleration `q̈_s(0)` for gain `K⁰`, from a ballbot state 1.5 s into
/// Table II's line with a position error of `ex` (m along x) and blend `kind`.
fn first_shape_acceleration(kind: BlendKind, ex: f64) -> SVector<f64, 2> {
    let sys = Ballbot::default();
    let base = plan(&sys, &table2(), &Request::default()).unwrap();
    let r_w = sys.world_position(&SVector::from([1.0, 0.0]), &SVector::zeros())[0];
    let (q, qd) = state_of(&base, 150, &[ex / r_w, 0.0, 0.0, 0.0], &[0.0; 4]);
    let start = Start::new(1.5, 3.5, q, qd)
        .unwrap()
        .with_kind(kind)
        .unwrap();
    // The gain-K⁰ plan of a 2 cm error is at the 10° linear region; only its start matters.
    let req = Request::default()
        .with_allow_nonlinear(true)
        .with_start(Some(start));
    let (prep, k0) = prepare::<_, 2, 2, 4>(&sys, &table2(), &req).unwrap();
    prep.shapes(&k0, 0)[2]
}

#[test]
fn the_smooth_blend_gives_no_feedback_and_the_responsive_one_does() {
    // The diagnosis of docs/replanning.md ("A blend with feedback"): with the smooth blend, a
    // plan's first shape acceleration (what the torque feedforward follows when the plan
    // starts at the measured state) is the same whatever the position error.
    let smooth = [0.0, 0.02, -0.02].map(|e| first_shape_acceleration(BlendKind::Smooth, e));
    for s in &smooth[1..] {
        assert!((s - smooth[0]).norm() < 1e-9, "{s} vs {}", smooth[0]);
    }
    // The responsive blend's reacts, linearly in the error (whether it feeds back with the
    // right sign over a loop is what the closed-loop test in crates/sim/tests/replan.rs and
    // the study of docs/replanning.md measure: its sign at t = 0 alone depends on T_s/T_b).
    let r = [0.0, 0.02, -0.02].map(|e| first_shape_acceleration(RESPONSIVE, e));
    let (up, down) = (r[1] - r[0], r[2] - r[0]);
    assert!(up.norm() > 1e-3, "{up}");
    assert!((up + down).norm() < 1e-6 * up.norm(), "{up} vs {down}");
}

#[test]
fn a_responsive_moving_start_is_continuous_and_reaches_the_goal() {
    let sys = Ballbot::default();
    let base = plan(&sys, &table2(), &Request::default()).unwrap();
    let r_w = sys.world_position(&SVector::from([1.0, 0.0]), &SVector::zeros())[0];
    let dq = [
        -0.05 / r_w,
        0.02 / r_w,
        0.5f64.to_radians(),
        1f64.to_radians(),
    ];
    let dqd = [-0.1 / r_w, 0.0, 0.0, 5f64.to_radians()];
    let (q, qd) = state_of(&base, 150, &dq, &dqd);
    let start = Start::new(1.5, 3.5, q.clone(), qd.clone())
        .unwrap()
        .with_kind(RESPONSIVE)
        .unwrap();
    let p = plan(&sys, &table2(), &Request::default().with_start(Some(start))).unwrap();
    assert!(matches!(p.status, Status::Converged(_)), "{:?}", p.status);
    assert!(p.feasible, "{:?}", p.warnings);
    check_continuity(&p, &q, &qd);
    let (goal_err, base_err) = (goal_error(&p), goal_error(&base));
    // A single responsive plan from this large error ends up to 2 cm further than the
    // rest-to-rest plan (measured 1.5 cm); the loop's next replans remove it.
    assert!(
        goal_err < base_err + 0.02,
        "ends {goal_err} m from the goal, the rest-to-rest plan {base_err} m"
    );
    // The errors are gone by the end of the blend (1 s): the plan is back on the desired line
    // to within the rest-to-rest plan's own tracking error.
    let i = 150;
    let off = (p.world[(i, 0)] - p.world_desired[(i, 0)])
        .hypot(p.world[(i, 1)] - p.world_desired[(i, 1)]);
    assert!(
        off < 2.0 * base.rmse_world + 0.01,
        "{off} m off at t = 1.5 s"
    );
}

#[test]
fn a_start_of_the_wrong_size_names_its_field() {
    let start = Start::new(0.0, 1.0, vec![0.0; 3], vec![0.0; 4]).unwrap();
    let e = plan(
        &Ballbot::default(),
        &table2(),
        &Request::default().with_start(Some(start)),
    )
    .unwrap_err();
    assert!(
        matches!(
            e,
            PlanError::Setting {
                field: "start.q",
                ..
            }
        ),
        "{e}"
    );
}

/// Issue 23, item 1: a plan from a moving start at `t₀` keeps the constrained shapes on their
/// profiles from `t₀` on (`c(t₀ + t)`), as the plan from rest has them from 0. Started exactly
/// on the rest-to-rest plan's state (no difference to blend out, `Δ = 0`), the replan's
/// constrained rows are the profile to round-off; evaluated from 0 instead (the bug), they
/// would restart the arms' rise.
#[test]
fn a_moving_start_keeps_the_constrained_shapes_on_their_profiles() {
    let sys = BallbotArms::default();
    // Both arms raised forward by 1.2 rad over the 5 s of the line, the body compensating.
    let profile = Trajectory::line(Vector2::zeros(), Vector2::new(-1.2, 0.0), 5.0).unwrap();
    let constraints = [1, 3]
        .map(|shape| ShapeConstraint {
            shape,
            profile: profile.clone(),
        })
        .to_vec();
    let req = Request::default()
        .with_contributions(Contributions::body_only())
        .with_constraints(constraints);
    let base = plan(&sys, &table2(), &req).unwrap();
    let (i0, ns) = (150, base.qs[0].ncols());
    let (q, qd) = state_of(&base, i0, &[0.0; 8], &[0.0; 8]);
    let t0 = base.t[i0];
    let start = Start::new(t0, 5.0 - t0, q, qd).unwrap();
    let p = plan(&sys, &table2(), &req.with_start(Some(start))).unwrap();
    assert!(p.feasible, "{:?}", p.warnings);
    let mut worst = 0.0_f64;
    for (j, &t) in p.t.iter().enumerate() {
        let want = profile.eval(t0 + t).d[0].x;
        for shape in [1, 3] {
            worst = worst.max((p.qs[0][(j, shape)] - want).abs());
        }
    }
    assert!(ns == 6 && worst < 1e-9, "{worst} rad off the profile");
}

/// Gentle replanning's two additions to a moving start (docs/replanning.md, "Gentle
/// replanning"): given shape accelerations are the plan's first ones whatever `K` (the
/// hand-over is continuous in them) while shapes and rates still start at the measured ones,
/// and given errors replace the deviation from the desired motion as what the blend returns,
/// while the plan still starts at the measured position and velocity. On the ballbot from the
/// Table II plan's own state at 1.5 s, perturbed.
#[test]
fn given_shape_accelerations_and_errors_shape_the_start() {
    let sys = Ballbot::default();
    let base = plan(&sys, &table2(), &Request::default()).unwrap();
    let r_w = sys.world_position(&SVector::from([1.0, 0.0]), &SVector::zeros())[0];
    let dq = [-0.02 / r_w, 0.0, 0.0, 0.5f64.to_radians()];
    let dqd = [-0.05 / r_w, 0.0, 0.0, 2f64.to_radians()];
    let (q, qd) = state_of(&base, 150, &dq, &dqd);
    let responsive = BlendKind::Responsive { shape_blend: 0.5 };
    let start = || {
        Start::new(1.5, 3.5, q.clone(), qd.clone())
            .and_then(|s| s.with_blend(2.0))
            .and_then(|s| s.with_kind(responsive))
            .unwrap()
    };
    let qdd = vec![0.3, -0.7];
    let with_acc = start().with_shape_acceleration(qdd.clone()).unwrap();
    let req = |s: Start| Request::default().with_start(Some(s));
    let plain = plan(&sys, &table2(), &req(start())).unwrap();
    let p = plan(&sys, &table2(), &req(with_acc.clone())).unwrap();
    assert!(p.feasible, "{:?}", p.warnings);
    check_continuity(&p, &q, &qd);
    // The fixed part starts at the given accelerations; the plan at them plus K n̈(0), the
    // responsive blend's feedback.
    let (prep, _) = prepare::<_, 2, 2, 4>(&sys, &table2(), &req(with_acc)).unwrap();
    let k = nalgebra::SMatrix::<f64, 2, 2>::from_fn(|r, c| p.k[(r, c)]);
    let feedback = k * prep.net[0][2];
    for (c, want) in qdd.iter().enumerate() {
        let fixed = prep.constrained[0][2][c];
        assert!((fixed - want).abs() < 1e-12, "shape {c}: {fixed} vs {want}");
        let got = p.qs[2][(0, c)];
        assert!((got - want - feedback[c]).abs() < 1e-9, "shape {c}: {got}");
        // Without it the first accelerations follow from the blend (and differ).
        assert!((plain.qs[2][(0, c)] - got).abs() > 1e-3);
    }
    // Given errors of zero: the desired motion is the user's from the start on, the plan still
    // starts at the measured position and velocity (the blended one would start there too).
    let zero = start().with_errors(vec![0.0; 2], vec![0.0; 2]).unwrap();
    assert_eq!(zero.offset_at(0.3), Some((vec![0.0; 2], vec![0.0; 2])));
    let (prep, _) = prepare::<_, 2, 2, 4>(&sys, &table2(), &req(zero)).unwrap();
    let d = table2().eval(1.5).d[0].x / r_w;
    assert!(
        (prep.pos_desired[0][0] - d).abs() < 1e-12,
        "the user's desired motion"
    );
    assert!((prep.pos0[0] - q[0]).abs() < 1e-12 && (prep.vel0[0] - qd[0]).abs() < 1e-12);
    // A start's offset is its errors blended out: e₀ at 0, nothing after the blend.
    let e = start().with_errors(vec![0.1, 0.0], vec![0.0, 0.2]).unwrap();
    let (v0, r0) = e.offset_at(0.0).unwrap();
    assert_eq!((v0, r0), (vec![0.1, 0.0], vec![0.0, 0.2]));
    assert_eq!(e.offset_at(2.5), Some((vec![0.0; 2], vec![0.0; 2])));
    // Bad sizes and values name their field.
    let field = |s: Start| match plan(&sys, &table2(), &req(s)) {
        Err(PlanError::Setting { field, .. }) => field,
        other => panic!("{other:?}"),
    };
    assert_eq!(
        field(start().with_shape_acceleration(vec![0.0]).unwrap()),
        "start.shape_acceleration"
    );
    assert_eq!(
        field(start().with_errors(vec![0.0], vec![0.0]).unwrap()),
        "start.errors"
    );
    assert!(
        start()
            .with_errors(vec![f64::NAN, 0.0], vec![0.0; 2])
            .is_err()
    );
    assert!(
        start()
            .with_shape_acceleration(vec![f64::INFINITY, 0.0])
            .is_err()
    );
}

/// The shape penalty of [`Start::with_shape_reference`] (docs/replanning.md, "A penalty on
/// departing from reference shapes"): its rows' Jacobian is exact (central differences on the
/// ballbot with arms, arms and body free, from a moving start), a weight pulls the plan's
/// shapes towards the reference, zero weights leave the plan bit for bit, and bad sizes name
/// their field.
#[test]
fn a_shape_penalty_pulls_the_plan_towards_its_reference_with_an_exact_jacobian() {
    let sys = BallbotArms::default();
    let req = Request::default()
        .with_allow_nonlinear(true)
        .with_contributions(Contributions::new([
            ("body", 0.9),
            ("left-arm", 0.06),
            ("right-arm", 0.04),
        ]));
    let base = plan(
        &sys,
        &table2(),
        &Request::default().with_contributions(Contributions::body_only()),
    )
    .unwrap();
    let (q, qd) = state_of(&base, 100, &[0.0; 8], &[0.0; 8]);
    let start = Start::new(1.0, 2.0, q, qd).unwrap();
    // The reference: every shape at zero over the first second (101 samples of 201).
    let reference = |w: f64| ShapeReference {
        samples: vec![vec![0.0; 6]; 101],
        weights: vec![w, w, w, w, 0.0, 0.0],
    };
    let with = |r: Option<ShapeReference>| {
        let s = match r {
            Some(r) => start.clone().with_shape_reference(r).unwrap(),
            None => start.clone(),
        };
        req.clone().with_start(Some(s))
    };
    let (prep, k0) = prepare::<_, 2, 6, 8>(&sys, &table2(), &with(Some(reference(0.05)))).unwrap();
    let pen = prep
        .shape_penalty
        .as_ref()
        .expect("the arms are free and weighted");
    assert_eq!(
        (pen.shapes.as_slice(), pen.reference.len()),
        (&[0, 1, 2, 3][..], 101)
    );
    let problem = ArgminProblem::<_, 2, 6, 8>(PlanResiduals {
        sys: &sys,
        prep: &prep,
    });
    let p = prep.params_from(&k0) * 1.1;
    let jac = problem.jacobian_at(&p);
    let r = problem.residuals(&p);
    assert_eq!(jac.nrows(), r.len());
    let first = r.len() - pen.rows();
    for c in 0..p.len() {
        let h = 1e-6 * p[c].abs().max(1e-3);
        let (mut pp, mut pm) = (p.clone(), p.clone());
        pp[c] += h;
        pm[c] -= h;
        let fd = (problem.residuals(&pp) - problem.residuals(&pm)) / (2.0 * h);
        for row in first..r.len() {
            let (a, b) = (jac[(row, c)], fd[row]);
            assert!(
                (a - b).abs() <= 1e-6 * a.abs().max(1e-6),
                "row {row}, column {c}: {a} vs {b}"
            );
        }
    }
    // Zero weights (or a reference over no free shape) add nothing: the same plan.
    let free = plan(&sys, &table2(), &with(None)).unwrap();
    let zero = plan(&sys, &table2(), &with(Some(reference(0.0)))).unwrap();
    assert_eq!((&free.k, &free.qs), (&zero.k, &zero.qs));
    // A weight pulls the arms towards the reference (zero) over the first second.
    let arms = |p: &Plan| {
        (0..101)
            .flat_map(|i| (0..4).map(move |c| (i, c)))
            .map(|(i, c)| p.qs[0][(i, c)].powi(2))
            .sum::<f64>()
    };
    let pulled = plan(&sys, &table2(), &with(Some(reference(1.0)))).unwrap();
    assert!(
        arms(&pulled) < 0.5 * arms(&free),
        "{} vs {}",
        arms(&pulled),
        arms(&free)
    );
    // Sizes are checked when planning, values when given.
    let short = ShapeReference {
        samples: vec![vec![0.0; 6]],
        weights: vec![1.0; 5],
    };
    let e = plan(&sys, &table2(), &with(Some(short))).unwrap_err();
    assert!(
        matches!(
            e,
            PlanError::Setting {
                field: "start.shape_reference.weights",
                ..
            }
        ),
        "{e}"
    );
    let bad = ShapeReference {
        samples: vec![vec![0.0; 6]],
        weights: vec![-1.0; 6],
    };
    assert!(matches!(
        start.clone().with_shape_reference(bad),
        Err(PlanError::Setting {
            field: "start.shape_reference.weights",
            ..
        })
    ));
}

/// `Correction::Body` splits the net signal exactly: on the body-arms request from a moving
/// start (the first plan's state 3 s in, 1 mrad of lean and 2 cm of position off), the
/// desired motion's part `n_d` plus the correction `n_c` is the shared formulation's signal on
/// every sample, the lean rows carry `n_c` times 1/0.5 and the arms' rows `n_d` alone, and the
/// plan still starts at the measured shapes and rates (the fixed part is untouched).
#[test]
fn the_body_s_correction_splits_the_net_signal_exactly() {
    let sys = BallbotArms::default();
    let desired = Trajectory::line(Vector2::zeros(), Vector2::new(2.0, 0.0), 14.0).unwrap();
    let req = Request::default()
        .with_contributions(Contributions::new([
            ("body", 0.5),
            ("left-arm", 0.25),
            ("right-arm", 0.25),
        ]))
        .with_allow_nonlinear(true);
    let first = plan(&sys, &desired, &req).unwrap();
    let r_w = sys.world_position(&SVector::from([1.0, 0.0]), &SVector::zeros())[0];
    let mut dq = [0.0; 8];
    dq[0] = 0.02 / r_w;
    dq[7] = 1e-3;
    let (q, qd) = state_of(&first, 300, &dq, &[0.0; 8]);
    let start = Start::new(3.0, 4.0, q.clone(), qd.clone()).unwrap();
    let shared = req.clone().with_start(Some(start.clone()));
    let body = req.with_start(Some(start.with_correction(Correction::Body)));
    let (a, _) = prepare::<_, 2, 6, 8>(&sys, &desired, &shared).unwrap();
    let (b, _) = prepare::<_, 2, 6, 8>(&sys, &desired, &body).unwrap();
    assert!(a.correction.is_none());
    let (corr, factor) = b.correction.as_ref().expect("the split is made");
    // The lean set (phi_x, phi_y) carries 1/0.5, the arms nothing.
    assert_eq!(factor.as_slice(), &[0.0, 0.0, 0.0, 0.0, 2.0, 2.0]);
    let mut largest = 0.0_f64;
    for i in 0..a.net.len() {
        for o in 0..3 {
            let sum = b.net[i][o] + corr[i][o];
            assert!(
                (sum - a.net[i][o]).norm() <= 1e-9 * (1.0 + a.net[i][o].norm()),
                "sample {i}"
            );
            largest = largest.max(corr[i][o].norm());
        }
        // The arms' rows multiply the desired motion's part only.
        assert_eq!(b.net_of(i, 1), b.net[i]);
    }
    assert!(largest > 0.0, "the start's errors give a correction");
    assert_eq!(a.constrained, b.constrained);
    let p = plan(&sys, &desired, &body).unwrap();
    check_continuity(&p, &q, &qd);
}

/// Where the lean body is the only contributing set, `Correction::Body` changes nothing: the
/// same prepared data, bit for bit.
#[test]
fn the_body_s_correction_is_the_shared_one_where_the_body_moves_alone() {
    let sys = Ballbot::default();
    let base = plan(&sys, &table2(), &Request::default()).unwrap();
    let (q, qd) = state_of(&base, 150, &[0.0, 0.0, 0.0, 1e-3], &[0.0; 4]);
    let start = Start::new(1.5, 3.5, q, qd).unwrap();
    let shared = Request::default().with_start(Some(start.clone()));
    let body = Request::default().with_start(Some(start.with_correction(Correction::Body)));
    let (a, _) = prepare::<_, 2, 2, 4>(&sys, &table2(), &shared).unwrap();
    let (b, _) = prepare::<_, 2, 2, 4>(&sys, &table2(), &body).unwrap();
    assert!(b.correction.is_none());
    assert_eq!((a.net, a.constrained), (b.net, b.constrained));
}
