//! Warm starts ([`Request::with_warm_start`], docs/replanning.md "Warm start and an iteration
//! cap"): the optimum as a start ends at once on the same plan, a worse start is ignored, the
//! warm start pays under an iteration cap, and bad gains are setting errors.

use nalgebra::{DMatrix, Vector2};
use shapeplan_ballbot::Ballbot;
use shapeplan_ballbot_arms::BallbotArms;
use shapeplan_core::Contributions;
use shapeplan_planner::*;
use shapeplan_trajectory::Trajectory;

fn line(to: f64) -> Trajectory {
    Trajectory::line(Vector2::zeros(), Vector2::new(to, 0.0), 5.0).unwrap()
}

fn warm(k: &DMatrix<f64>) -> Request {
    Request::default().with_warm_start(Some(k.clone())).unwrap()
}

#[test]
fn the_optimum_as_a_warm_start_ends_at_once_on_the_same_plan() {
    let sys = Ballbot::default();
    let cold = plan(&sys, &line(2.0), &Request::default()).unwrap();
    let again = plan(&sys, &line(2.0), &warm(&cold.k)).unwrap();
    assert!(
        matches!(again.status, Status::Converged(_)),
        "{:?}",
        again.status
    );
    // It starts where the cold plan ended and cannot end worse.
    assert!(
        (again.j_history[0] - cold.j).abs() <= 1e-12 * cold.j,
        "{:?}",
        again.j_history
    );
    assert!(again.j <= cold.j, "{} vs {}", again.j, cold.j);
    assert!((again.rmse_world - cold.rmse_world).abs() < 1e-9);
    assert!(
        again.evaluations.jacobians < cold.evaluations.jacobians,
        "{:?} vs {:?}",
        again.evaluations,
        cold.evaluations
    );
    // K⁰ is still the paper's initial gain, whatever the start.
    assert_eq!(again.k0, cold.k0);
}

#[test]
fn a_warm_start_worse_than_k0_is_ignored_but_for_its_pass() {
    let sys = Ballbot::default();
    let cold = plan(&sys, &line(2.0), &Request::default()).unwrap();
    let bad = plan(&sys, &line(2.0), &warm(&(&cold.k0 * 50.0))).unwrap();
    assert_eq!(bad.k, cold.k, "the same optimisation from K⁰");
    assert_eq!(bad.j_history, cold.j_history);
    assert_eq!(bad.evaluations.jacobians, cold.evaluations.jacobians);
    assert_eq!(
        bad.evaluations.residuals,
        cold.evaluations.residuals + 1,
        "one pass to reject the warm start"
    );
}

/// One LM iteration on a goal moved by 5 cm (a replan's problem is close to the previous one),
/// from K⁰ and from the previous optimum: (cold, warm).
fn one_iteration_after_a_move<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
    req: &Request,
) -> (Plan, Plan)
where
    Sys: shapeplan_core::ShapeAcceleratedSystem<NX, NS, N>,
{
    let previous = plan(sys, &line(2.0), req).unwrap();
    let one = req.clone().with_max_iters(1).unwrap();
    let cold = plan(sys, &line(2.05), &one).unwrap();
    let warm = one.with_warm_start(Some(previous.k)).unwrap();
    (cold, plan(sys, &line(2.05), &warm).unwrap())
}

#[test]
fn under_an_iteration_cap_a_nearby_optimum_beats_k0() {
    let arms = Request::default().with_contributions(Contributions::new([
        ("body", 0.9),
        ("left-arm", 0.06),
        ("right-arm", 0.04),
    ]));
    for (name, (cold, warm)) in [
        (
            "ballbot",
            one_iteration_after_a_move(&Ballbot::default(), &Request::default()),
        ),
        (
            "ballbot-arms",
            one_iteration_after_a_move(&BallbotArms::default(), &arms),
        ),
    ] {
        assert_eq!(cold.status, Status::MaxIterations, "{name}");
        assert_eq!((cold.iterations, warm.iterations), (1, 1), "{name}");
        assert!(
            warm.j < cold.j,
            "{name}: warm {} vs cold {}",
            warm.j,
            cold.j
        );
    }
}

#[test]
fn bad_warm_starts_are_setting_errors_naming_the_field() {
    let e = Request::default()
        .with_warm_start(Some(DMatrix::from_element(2, 2, f64::NAN)))
        .unwrap_err();
    assert!(
        matches!(
            e,
            PlanError::Setting {
                field: "warm_start",
                ..
            }
        ),
        "{e}"
    );
    // The size is the system's n_s × n_x: 2 × 2 on the ballbot.
    let e = plan(
        &Ballbot::default(),
        &line(2.0),
        &warm(&DMatrix::zeros(4, 2)),
    )
    .unwrap_err();
    match e {
        PlanError::Setting { field, reason } => {
            assert_eq!(field, "warm_start");
            assert!(reason.contains("4×2") && reason.contains("2×2"), "{reason}");
        }
        other => panic!("{other}"),
    }
}
