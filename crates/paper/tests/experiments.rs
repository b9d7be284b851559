//! The Section V experiments, run: robustness of the closed loop, the carry's lean, the ideal
//! plant, the arms' feedback, the lateral move's two phases, and Table II's rows.

use shapeplan_paper::experiments::{self, ALL, Experiment};
use shapeplan_problem::Limits;
use shapeplan_sim::{LoopSettings, Mismatch, PlantFriction, PlantOptions, Push, Setup, SimStatus};

/// The robustness requirement: ±10 % body mass and CoM height, 5 cm initial offset, a 20 N push
/// for 0.5 s and CMU friction. The closed loop balances and finishes on the plan; the same plan
/// replayed open loop (no outer loop) does not.
#[test]
fn feedback_is_what_makes_it_robust() {
    for sign in [1.0, -1.0] {
        let plant = PlantOptions {
            friction: PlantFriction::Own,
            push: Some(Push {
                force: [0.0, 20.0],
                start: 1.0,
                duration: 0.5,
            }),
            noise: None,
            initial_offset: [0.05, 0.0],
        };
        let mut opts = Setup {
            mismatch: Mismatch {
                mass: 0.1 * sign,
                com_height: 0.1 * sign,
                inertia: 0.0,
            },
            plant,
            settings: LoopSettings::default(),
        };
        let closed = Experiment::BodyLine.run(&opts, &Limits::DEFAULT).unwrap();
        opts.settings.control.outer_loop = false;
        let open = Experiment::BodyLine.run(&opts, &Limits::DEFAULT).unwrap();
        let (c, o) = (&closed.metrics, &open.metrics);
        eprintln!(
            "mismatch {:+.0} %: closed {} rmse {:.4} final {:.4} max {:.4} lean {:.2}° comp {:.2}°; open {} rmse {:.4} final {:.4}",
            10.0 * sign,
            closed.status.as_str(),
            c.rmse_world,
            c.final_error,
            c.max_error,
            c.max_lean_deg,
            closed.peak_body_compensation_deg(),
            open.status.as_str(),
            o.rmse_world,
            o.final_error
        );
        assert_eq!(closed.status, SimStatus::Completed);
        assert!(
            c.final_error < 0.03,
            "closed loop final error {}",
            c.final_error
        );
        assert!(
            o.final_error > 0.2,
            "open loop final error {}",
            o.final_error
        );
    }
}

/// Carry (Sec. V-D): with both arms held forward the body leans back (φy < 0) over the move.
#[test]
fn carry_leans_back() {
    let o = Experiment::Carry
        .run(&Setup::default(), &Limits::DEFAULT)
        .unwrap();
    assert_eq!(o.status, SimStatus::Completed);
    assert!(o.mean_lean_deg[1] < -0.5, "{:?}", o.mean_lean_deg);
    assert!(o.metrics.final_error < 0.01, "{:?}", o.metrics);
}

/// On the ideal plant (plant = model) the simulated robot follows the plan to within
/// integration and interpolation error: the plan is dynamically consistent with the full model
/// and the controllers add nothing. A sign or index error anywhere in the loop breaks this.
#[test]
fn ideal_plant_follows_the_plan() {
    for s in [Experiment::BodyLine, Experiment::ArmsForward] {
        let o = s.run(&Setup::default(), &Limits::DEFAULT).unwrap();
        eprintln!("{}: ideal RMSE {:.3e} m", s.name(), o.metrics.rmse_world);
        assert!(o.metrics.rmse_world < 1e-4, "{}: {:?}", s.name(), o.metrics);
        assert_eq!(o.metrics.saturated_ticks, 0);
    }
}

/// The arms' outer loop alone (arms-only plan, body kept upright) removes a 5 cm start offset;
/// open loop keeps it.
#[test]
fn arms_feedback_removes_an_offset() {
    let mut opts = Setup::default();
    opts.plant.initial_offset = [0.05, 0.0];
    let closed = Experiment::ArmsForward
        .run(&opts, &Limits::DEFAULT)
        .unwrap();
    opts.settings.control.outer_loop = false;
    let open = Experiment::ArmsForward
        .run(&opts, &Limits::DEFAULT)
        .unwrap();
    eprintln!(
        "arms-forward, 5 cm offset: closed final {:.4} m (peak arm comp {:.2}°, body {:.3}°), open final {:.4} m",
        closed.metrics.final_error,
        closed.peak_arm_compensation_deg(),
        closed.peak_body_compensation_deg(),
        open.metrics.final_error
    );
    assert!(closed.metrics.final_error < 0.005, "{:?}", closed.metrics);
    assert!(open.metrics.final_error > 0.045, "{:?}", open.metrics);
    assert!(closed.peak_body_compensation_deg() < 1e-9);
}

/// Arms-lateral (Sec. V-B): the right arm alone accelerates, the left arm alone decelerates, and
/// the robot ends 1 m to its right.
#[test]
fn arms_lateral_uses_one_arm_per_phase() {
    let o = Experiment::ArmsLateral
        .run(&Setup::default(), &Limits::DEFAULT)
        .unwrap();
    let columns = shapeplan_report::simulation::columns(&o);
    let rows = shapeplan_report::simulation::signals(&o);
    let col = |n: &str| columns.iter().position(|c| c == n).unwrap();
    let (l, r, t) = (col("alpha_lx_planned"), col("alpha_rx_planned"), col("t"));
    let half = experiments::ARMS_LATERAL_PHASE;
    let peak = |c: usize, first: bool| {
        rows.iter()
            .filter(|row| (row[t] < half) == first)
            .fold(0.0_f64, |m, row| m.max(row[c].abs()))
    };
    assert!(peak(r, true) > 0.2 && peak(l, true) < 1e-9);
    assert!(peak(l, false) > 0.2 && peak(r, false) < 1e-9);
    // Both arms swing outwards only: the right hand to −y (α_rx ≤ 0), the left to +y.
    assert!(rows.iter().all(|row| row[r] <= 1e-12 && row[l] >= -1e-12));
    let y = rows.last().unwrap()[col("y_sim")];
    assert!((y + 1.0).abs() < 0.01, "{y}");
    assert!(o.metrics.rmse_world < 1e-3, "{:?}", o.metrics);
}

/// Every experiment has a name that parses back, a system, and the paper's figure.
#[test]
fn the_catalogue_names_every_experiment() {
    for &e in ALL {
        assert_eq!(Experiment::parse(e.name()).unwrap(), e);
        assert!(e.paper().figure.starts_with("Figs."), "{}", e.name());
        assert!(e.system().info().is_ok());
    }
    let err = Experiment::parse("moonwalk").unwrap_err().to_string();
    assert!(
        err.contains("moonwalk") && err.contains("body-line"),
        "{err}"
    );
    // A mismatch out of range is refused before anything runs.
    let bad = Setup {
        mismatch: Mismatch {
            mass: -1.0,
            ..Mismatch::default()
        },
        ..Setup::default()
    };
    assert!(
        Experiment::BodyLine
            .run(&bad, &Limits::DEFAULT)
            .unwrap_err()
            .to_string()
            .contains("mismatch.mass")
    );
}
