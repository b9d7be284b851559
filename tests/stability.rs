//! Controllers checked before they run, on every registered system (issue 23, item 4): at the
//! default control rate the designed balancing and outer loops are stable on the nominal
//! linearised model (`shapeplan_sim::stability`), so no rate is chosen in their place, and
//! each system completes its pushed scenario: Table II's line with the Monte Carlo study's
//! largest push (a fraction of the robot's balancing weight, docs/montecarlo.md), a 10 % heavier plant
//! with a 10 % higher centre of mass, and its own friction. The heavy-torso robot whose 500 Hz
//! loop was unstable, and the refusal of a rate too low, are `crates/sim/tests/stability.rs`.

use shapeplan_montecarlo::study::PUSH_WEIGHT_FRACTION;
use shapeplan_problem::prepared::check_control_rate;
use shapeplan_problem::{Problem, SystemChoice, registry};
use shapeplan_sim::{LoopSettings, Mismatch, PlantFriction, Push};

#[test]
fn every_system_s_default_loop_is_stable_and_completes_its_pushed_scenario() {
    for entry in registry::SYSTEMS {
        let choice = SystemChoice::new(entry);
        let radius = check_control_rate(&choice, &LoopSettings::default())
            .unwrap_or_else(|e| panic!("{}: {e}", entry.name));
        let mut open = LoopSettings::default();
        open.control.outer_loop = false;
        let open_radius = check_control_rate(&choice, &open)
            .unwrap_or_else(|e| panic!("{} without the outer loop: {e}", entry.name));
        let scale = choice.scale().unwrap();
        let push = PUSH_WEIGHT_FRACTION * scale.balancing_weight_n;
        let mut problem = Problem {
            system: choice,
            ..Problem::default()
        };
        let sim = &mut problem.simulation;
        sim.mismatch = Mismatch {
            mass: 0.1,
            com_height: 0.1,
            inertia: 0.0,
        };
        sim.plant.friction = PlantFriction::Own;
        sim.plant.push = Some(Push {
            force: [push, 0.0],
            start: 1.0,
            duration: 0.5,
        });
        let out = problem
            .simulate()
            .unwrap_or_else(|e| panic!("{}: {e}", entry.name));
        eprintln!(
            "{}: radius {radius:.6} (open loop {open_radius:.6}), push {push:.3} N: {}, final error {:.4} m, peak lean {:.2}°",
            entry.name,
            out.status.as_str(),
            out.metrics.final_error,
            out.metrics.max_lean_deg
        );
        assert!(radius < 1.0 && open_radius < 1.0, "{}", entry.name);
        assert_eq!(out.rate, None, "{}: the default rate ran", entry.name);
        assert_eq!(out.status.as_str(), "completed", "{}", entry.name);
        assert!(
            out.metrics.final_error < 0.05,
            "{}: final error {} m",
            entry.name,
            out.metrics.final_error
        );
    }
}

/// A user's rate at which the loops are unstable is refused before any work, naming the
/// setting as written and the rate that works (the ballbot with arms at 25 Hz: its arms'
/// computed-torque loops of 20 rad/s need more).
#[test]
fn a_user_s_unstable_rate_is_refused_naming_control_hz() {
    let out = crate::cli::run(&[
        "simulate",
        "--system",
        "ballbot-arms",
        "--control-hz",
        "25",
        "--integration-hz",
        "2000",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.starts_with("error: --control-hz: the controllers designed at 25 Hz are unstable")
            && err.contains(" Hz is stable"),
        "{err}"
    );
}
