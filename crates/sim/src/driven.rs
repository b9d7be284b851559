//! A closed loop whose reference the caller drives: the hook for loops whose *desired
//! trajectory itself* changes during the run (closed-loop navigation among moving obstacles,
//! `shapeplan_navigation::drive`), where [`simulate_replanning`](crate::simulate_replanning)
//! replans one fixed desired motion. The simulator stays generic: it knows nothing of maps or
//! obstacles, the caller returns the reference to track at every control tick.

use crate::SimError;
use crate::closed_loop::{LoopSettings, SimResult, run_loop};
use crate::control::RefState;
use crate::plant::PlantOptions;
use nalgebra::SVector;
use shapeplan_core::ShapeAcceleratedSystem;

/// Simulates the closed loop of Fig. 4 for `duration` s (plus the settings' tail), starting at
/// `r0` (plus the initial offset), tracking the reference `reference(tick, t, q_measured,
/// q̇_measured)` returns at each control tick (from the measured, noisy state: what a
/// replanning caller plans from). `settings.replan` is not used (the caller replans).
///
/// Given a fixed plan's reference, it is [`simulate`](crate::simulate), bit for bit:
///
/// ```
/// use nalgebra::Vector2;
/// use shapeplan_planar_ballbot::PlanarBallbot;
/// use shapeplan_planner::{plan, Request};
/// use shapeplan_sim::{simulate, simulate_driven, PlanReference, PlantOptions, LoopSettings};
/// use shapeplan_trajectory::Trajectory;
///
/// let sys = PlanarBallbot::default();
/// let line = Trajectory::line(Vector2::zeros(), Vector2::new(0.5, 0.0), 2.5).unwrap();
/// let r = PlanReference::<1, 1, 2>::from_plan(&plan(&sys, &line, &Request::default()).unwrap()).unwrap();
/// let (o, s) = (PlantOptions::default(), LoopSettings { tail: 0.5, ..LoopSettings::default() });
/// let a = simulate(&sys, &sys, &r, &o, &s).unwrap();
/// let b = simulate_driven(&sys, &sys, r.duration(), &r.at(0.0), &o, &s, |_, t, _, _| r.at(t)).unwrap();
/// assert_eq!(a.samples, b.samples);
/// ```
pub fn simulate_driven<Sys, const NX: usize, const NS: usize, const N: usize>(
    plant: &Sys,
    model: &Sys,
    duration: f64,
    r0: &RefState<N>,
    options: &PlantOptions,
    settings: &LoopSettings,
    reference: impl FnMut(usize, f64, &SVector<f64, N>, &SVector<f64, N>) -> RefState<N>,
) -> Result<SimResult<NX, NS, N>, SimError>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    if !(duration.is_finite() && duration >= 0.0) {
        return Err(SimError::Setting {
            field: "duration",
            reason: format!("{duration} s must be finite and >= 0"),
        });
    }
    run_loop(plant, model, duration, r0, options, settings, reference)
}
