//! Replanning in the closed loop (docs/replanning.md).

use nalgebra::Vector2;
use shapeplan_ballbot::Ballbot;
use shapeplan_planner::{Request, plan};
use shapeplan_sim::*;
use shapeplan_trajectory::Trajectory;

fn run(replan: Option<Replan>, options: &PlantOptions) -> SimResult<2, 2, 4> {
    let sys = Ballbot::default();
    let line = Trajectory::line(Vector2::zeros(), Vector2::new(1.0, 0.0), 4.0).unwrap();
    let req = Request::default();
    let p = plan(&sys, &line, &req).unwrap();
    let reference = PlanReference::<2, 2, 4>::from_plan(&p).unwrap();
    let settings = Settings {
        replan,
        tail: 1.0,
        ..Default::default()
    };
    simulate_replanning(&sys, &sys, &reference, &line, &req, options, &settings).unwrap()
}

#[test]
fn without_replanning_it_is_the_plain_simulation() {
    let sys = Ballbot::default();
    let line = Trajectory::line(Vector2::zeros(), Vector2::new(1.0, 0.0), 4.0).unwrap();
    let p = plan(&sys, &line, &Request::default()).unwrap();
    let reference = PlanReference::<2, 2, 4>::from_plan(&p).unwrap();
    let settings = Settings {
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
    let replan = Replan {
        timing: Timing::Budget,
        ..Replan::at(1.0)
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
        let s = Settings {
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
}
