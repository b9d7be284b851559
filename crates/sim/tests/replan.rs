//! Replanning in the closed loop (docs/replanning.md).

use nalgebra::Vector2;
use shapeplan_ballbot::Ballbot;
use shapeplan_planner::{Request, plan};
use shapeplan_sim::*;
use shapeplan_trajectory::Trajectory;

/// The ballbot along a line from the origin to `goal` in 4 s, planned from rest, simulated with
/// `replan` and a `tail` s tail.
fn line_run(
    goal: Vector2<f64>,
    tail: f64,
    replan: Option<Replan>,
    options: &PlantOptions,
) -> SimResult<2, 2, 4> {
    line_run_on(&Ballbot::default(), goal, tail, replan, options)
}

/// [`line_run`] on `plant` (the model is the default ballbot).
fn line_run_on(
    plant: &Ballbot,
    goal: Vector2<f64>,
    tail: f64,
    replan: Option<Replan>,
    options: &PlantOptions,
) -> SimResult<2, 2, 4> {
    let sys = Ballbot::default();
    let line = Trajectory::line(Vector2::zeros(), goal, 4.0).unwrap();
    let req = Request::default();
    let p = plan(&sys, &line, &req).unwrap();
    let reference = PlanReference::<2, 2, 4>::from_plan(&p).unwrap();
    let settings = LoopSettings {
        replan,
        tail,
        ..Default::default()
    };
    simulate_replanning(plant, &sys, &reference, &line, &req, options, &settings).unwrap()
}

fn run(replan: Option<Replan>, options: &PlantOptions) -> SimResult<2, 2, 4> {
    line_run(Vector2::new(1.0, 0.0), 1.0, replan, options)
}

#[test]
fn without_replanning_it_is_the_plain_simulation() {
    let sys = Ballbot::default();
    let line = Trajectory::line(Vector2::zeros(), Vector2::new(1.0, 0.0), 4.0).unwrap();
    let p = plan(&sys, &line, &Request::default()).unwrap();
    let reference = PlanReference::<2, 2, 4>::from_plan(&p).unwrap();
    let settings = LoopSettings {
        tail: 1.0,
        ..Default::default()
    };
    let a = simulate(&sys, &sys, &reference, &PlantOptions::default(), &settings).unwrap();
    let b = run(None, &PlantOptions::default());
    assert_eq!(a.samples, b.samples);
    assert_eq!(b.metrics.replan, None);
}

#[test]
fn budget_timing_replans_reproducibly_and_recovers_an_offset() {
    let options = PlantOptions {
        initial_offset: [-0.05, 0.0],
        ..Default::default()
    };
    // A 1 s blend, and no prediction: a prediction a whole second ahead assumes the tracking
    // error constant for that second (measured: the run then ends 3.7 cm from the goal, against
    // under 2 cm without; docs/replanning.md).
    let replan = Replan {
        timing: Timing::Budget,
        blend: 1.0,
        predict: false,
        ..Replan::at(1.0).from_desired()
    };
    let a = run(Some(replan.clone()), &options);
    let b = run(Some(replan), &options);
    assert_eq!(a.samples, b.samples, "budget timing is deterministic");
    let stats = a.metrics.replan.as_ref().unwrap();
    // 5 s of run, a replan every second after t = 0.
    assert_eq!(stats.replans, 5);
    assert_eq!(stats.failures, 0);
    assert_eq!(stats.times_s.len(), 5);
    assert!(stats.time_quantile(1.0) >= stats.time_quantile(0.5));
    assert_eq!(a.status, SimStatus::Completed);
    // The last plan started from the measured state and was tracked to the goal.
    let last = a.samples.last().unwrap();
    let goal = (last.world - Vector2::new(1.0, 0.0)).norm();
    assert!(goal < 0.02, "{goal} m from the goal");
}

#[test]
fn replan_settings_are_checked() {
    let bad = |r: Replan| {
        let s = LoopSettings {
            replan: Some(r),
            ..Default::default()
        };
        match s.validate() {
            Err(SimError::Setting { field, .. }) => field,
            other => panic!("{other:?}"),
        }
    };
    assert_eq!(bad(Replan::at(0.0)), "replan.hz");
    assert_eq!(bad(Replan::at(f64::NAN)), "replan.hz");
    assert_eq!(bad(Replan::at(300.0)), "replan.hz"); // 500 Hz is no multiple of it
    assert_eq!(
        bad(Replan {
            horizon: Some(-1.0),
            ..Replan::at(50.0)
        }),
        "replan.horizon"
    );
    assert_eq!(
        bad(Replan {
            blend: 0.0,
            ..Replan::at(50.0)
        }),
        "replan.blend"
    );
    assert_eq!(
        bad(Replan {
            kind: BlendKind::Responsive { shape_blend: -0.1 },
            ..Replan::at(50.0)
        }),
        "replan.shape_blend"
    );
    assert_eq!(
        bad(Replan {
            max_iters: Some(0),
            ..Replan::at(50.0)
        }),
        "replan.max_iters"
    );
    for drift in [-0.1, 1.5, f64::NAN] {
        assert_eq!(
            bad(Replan {
                errors: ReplanErrors::CurrentPlan { drift },
                ..Replan::at(50.0)
            }),
            "replan.errors.drift"
        );
    }
    // Gentle replanning (docs/replanning.md): errors against the current plan, continuous
    // shape accelerations at a hand-over, without the arms' share of the outer loop: the
    // defaults; `from_desired` is the formulation before it.
    let plain = Replan::at(50.0);
    assert_eq!(plain.errors, ReplanErrors::CurrentPlan { drift: DRIFT });
    assert!(plain.continuous_acceleration);
    assert!(!plain.arm_outer_loop);
    let gentle = plain.clone().gentle();
    assert_eq!(gentle, plain);
    let desired = Replan::at(50.0).from_desired();
    assert_eq!(desired.errors, ReplanErrors::Desired);
    assert!(!desired.continuous_acceleration);
    assert_eq!(desired.clone().gentle(), plain);
    // The hand-over prediction is a setting of its own: the error held but for the modes the
    // designed loop settles within the period, by default, and gentle replanning leaves it
    // (docs/replanning.md, "Predicting the modes that settle").
    assert_eq!(plain.prediction, Prediction::FastModes);
    assert_eq!(gentle.prediction, Prediction::FastModes);
    assert_eq!(Prediction::default(), Prediction::FastModes);
    // Parts as a file or the flags give them: a shape blend on the smooth blend is refused.
    let e = Replan::at(50.0).with_blend_kind(Some(true), Some(0.3));
    assert!(
        matches!(
            e,
            Err(SimError::Setting {
                field: "replan.shape_blend",
                ..
            })
        ),
        "{e:?}"
    );
    let smooth = Replan::at(50.0).with_blend_kind(Some(true), None).unwrap();
    assert_eq!(smooth.kind, BlendKind::Smooth);
    // No kind given: the kind is kept; a shape blend alone makes it responsive.
    assert_eq!(
        smooth.clone().with_blend_kind(None, None).unwrap().kind,
        BlendKind::Smooth
    );
    assert_eq!(
        smooth.with_blend_kind(None, Some(0.3)).unwrap().kind,
        BlendKind::Responsive { shape_blend: 0.3 }
    );
}

/// body-line (Sec. V-A: the ballbot 1.414 m along the diagonal in 4 s, 2 s tail) on the ideal
/// plant; returns the run and its final distance from the goal.
fn body_line(replan: Option<Replan>) -> (SimResult<2, 2, 4>, f64) {
    body_line_with(replan, &PlantOptions::default())
}

/// [`body_line`] with plant `options`.
fn body_line_with(replan: Option<Replan>, options: &PlantOptions) -> (SimResult<2, 2, 4>, f64) {
    let goal = Vector2::new(1.0, 1.0);
    let r = line_run(goal, 2.0, replan, options);
    let off = (r.samples.last().unwrap().world - goal).norm();
    (r, off)
}

#[test]
fn replanning_at_50_hz_feeds_back_with_the_responsive_blend_only() {
    // docs/replanning.md, "A blend with feedback". The plan alone (Fig. 4) ends where the
    // rest-to-rest plan ends, ~5 cm short of the goal (a constant K).
    let (fig4, fig4_off) = body_line(None);
    assert_eq!(fig4.status, SimStatus::Completed);
    assert!(fig4_off > 0.03, "{fig4_off}");
    // The formulation before gentle replanning (`--replan-anchor desired`), which this test
    // and its figures in docs/replanning.md measured.
    let at50 = |kind| Replan {
        timing: Timing::Budget,
        kind,
        ..Replan::at(50.0).from_desired()
    };
    // The default (responsive) blend: every replan succeeds, and the loop brings the robot to
    // the goal, well inside the plan's own terminal error, with little lean.
    let (r, off) = body_line(Some(at50(Replan::at(50.0).kind)));
    let stats = r.metrics.replan.as_ref().unwrap();
    assert_eq!((stats.replans, stats.failures), (300, 0));
    assert_eq!(r.status, SimStatus::Completed);
    assert!(
        off < 0.2 * fig4_off,
        "{off} m from the goal, Fig. 4 {fig4_off} m"
    );
    assert!(r.metrics.max_lean_deg < 8.0, "{}", r.metrics.max_lean_deg);
    // The smooth blend (no feedback at the start of each plan): many replans fail, and the
    // run ends far from the goal or falls.
    let (s, s_off) = body_line(Some(at50(BlendKind::Smooth)));
    let stats = s.metrics.replan.as_ref().unwrap();
    assert!(
        stats.failures > 30 || s.status != SimStatus::Completed || s_off > fig4_off,
        "smooth: {} failures, {:?}, {s_off} m",
        stats.failures,
        s.status
    );
}

#[test]
fn budget_replans_plan_for_the_instant_they_take_over() {
    // From a 5 cm initial offset at 25 Hz: planned from the one-period-old measured state,
    // every hand-over is a jump and the loop rings about the goal (docs/replanning.md:
    // 14 cm off at the end); planned from the predicted state, it settles.
    let options = PlantOptions {
        initial_offset: [-0.05, 0.0],
        ..Default::default()
    };
    let at25 = |predict| Replan {
        timing: Timing::Budget,
        predict,
        ..Replan::at(25.0).from_desired()
    };
    let (stale, stale_off) = body_line_with(Some(at25(false)), &options);
    let (r, off) = body_line_with(Some(at25(true)), &options);
    assert_eq!(r.metrics.replan.as_ref().unwrap().failures, 0);
    assert!(off < 0.01, "predicted: {off} m from the goal");
    assert!(
        stale_off > 5.0 * off,
        "stale: {stale_off} m, predicted {off} m"
    );
    let peak = |r: &SimResult<2, 2, 4>| r.metrics.peak_torque.iter().copied().fold(0.0, f64::max);
    assert!(peak(&r) < peak(&stale), "{} vs {}", peak(&r), peak(&stale));
}

#[test]
fn one_warm_started_iteration_per_replan_tracks_like_converged_replans() {
    // docs/replanning.md, "Warm start and an iteration cap": the optimisation run to its
    // tolerances, one LM iteration from the previous plan's gain, and one from K⁰, on trial 12
    // of the 40-trial study (the one where single cold iterations failed most replans): body
    // mass -19.6 %, CoM +14.9 %, inertia +2.9 %, a 43 N push at 0.03 s, noise, friction.
    let plant = Mismatch {
        mass: -0.19577915501787002,
        com_height: 0.14948830122772802,
        inertia: 0.028924843551695334,
    }
    .plant(&Ballbot::default())
    .unwrap();
    let (s, c) = 329.4795796150577f64.to_radians().sin_cos();
    let options = PlantOptions {
        push: Some(Push {
            force: [43.10197477141975 * c, 43.10197477141975 * s],
            start: 0.027550101619453482,
            duration: 0.5,
        }),
        friction: PlantFriction::Own,
        noise: Some(Noise {
            seed: 11666444760485407087,
            angle_std: 0.05f64.to_radians(),
            rate_std: 0.5f64.to_radians(),
        }),
        initial_offset: [-0.004884918052326111, -0.013778498370232506],
    };
    let run = |max_iters, warm_start| {
        let replan = Replan {
            timing: Timing::Budget,
            max_iters,
            warm_start,
            // The formulation the study of docs/replanning.md measured (`--replan-anchor desired`).
            ..Replan::at(50.0).from_desired()
        };
        line_run_on(&plant, Vector2::new(1.0, 1.0), 2.0, Some(replan), &options)
    };
    let (full, warm, cold) = (run(None, false), run(Some(1), true), run(Some(1), false));
    let failures = |r: &SimResult<2, 2, 4>| r.metrics.replan.as_ref().unwrap().failures;
    let torque = |r: &SimResult<2, 2, 4>| r.metrics.peak_torque.iter().copied().fold(0.0, f64::max);
    // Converged and warm: every replan succeeds, with the lean and torque of a converged loop
    // (measured: 7.9° both, 101 and 116 N·m).
    for (name, r) in [("full", &full), ("warm", &warm)] {
        assert_eq!(failures(r), 0, "{name}");
        assert!(
            r.metrics.max_lean_deg < 9.0,
            "{name}: {}",
            r.metrics.max_lean_deg
        );
    }
    assert!(
        torque(&warm) < 1.3 * torque(&full),
        "{} vs {}",
        torque(&warm),
        torque(&full)
    );
    // From K⁰, one iteration is not enough after the push: replans fail and the robot swings
    // (measured: 86 failed replans, 25.9°, 443 N·m).
    assert!(failures(&cold) > 40, "{}", failures(&cold));
    assert!(
        cold.metrics.max_lean_deg > 20.0,
        "{}",
        cold.metrics.max_lean_deg
    );
}
