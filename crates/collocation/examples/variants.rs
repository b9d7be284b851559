//! Table II's problem on every system with each transcription, step acceptance, regulariser
//! and start: the measurements behind the defaults in docs/collocation.md.
//!
//! Run: `cargo run --release -p shapeplan-collocation --features measure --example variants`.

#[path = "../../problem/src/warm_start.rs"]
mod seed;

use nalgebra::Vector2;
use shapeplan_collocation::{
    CollocationSettings, Globalization, InitialGuess, Transcription, collocate,
};
use shapeplan_core::ShapeAcceleratedSystem;
use shapeplan_planner::{Request, plan};
use shapeplan_trajectory::Trajectory;

fn one<Sys, const NX: usize, const NS: usize, const N: usize>(sys: &Sys)
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let line = Trajectory::line(Vector2::zeros(), Vector2::new(2.0, 0.0), 5.0).unwrap();
    let seeded = seed::from_plan(&plan(sys, &line, &Request::default()).unwrap());
    for tr in [Transcription::Trapezoidal, Transcription::HermiteSimpson] {
        for gl in [Globalization::Filter, Globalization::L1Merit] {
            for delta in [1e-6, 1e-3] {
                for (name, g) in [("zero", &InitialGuess::Zero), ("plan", &seeded)] {
                    let st = CollocationSettings::default()
                        .with_transcription(tr)
                        .with_globalization(gl)
                        .with_regularization(delta)
                        .unwrap();
                    let s = collocate(sys, &line, g, &st).unwrap();
                    let steps: Vec<String> =
                        s.history.iter().map(|h| format!("{}", h.step)).collect();
                    println!(
                        "{:<15} {:<16} {:<8?} δ={delta:<6} {name:<5} {:<8} it {:>3} RMSE {:.5} obj {:.6e} viol {:.1e} kkt {:.1e} {:>7.1} ms steps [{}]",
                        sys.name(),
                        tr.as_str(),
                        gl,
                        s.status.as_str(),
                        s.iterations,
                        s.rmse_world,
                        s.objective,
                        s.violation,
                        s.kkt,
                        s.wall_time.as_secs_f64() * 1e3,
                        steps.join(", ")
                    );
                }
            }
        }
    }
}

fn main() {
    one(&shapeplan_cart_pole::CartPole::default());
    one(&shapeplan_planar_ballbot::PlanarBallbot::default());
    one(&shapeplan_ballbot::Ballbot::default());
    one(&shapeplan_ballbot_arms::BallbotArms::default());
}
