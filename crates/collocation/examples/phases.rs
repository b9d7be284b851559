//! Where a Table II solve spends its time (QP solves against the rest), per system.
//!
//! Run: `cargo run --release -p shapeplan-collocation --features measure --example phases`.

use nalgebra::Vector2;
use shapeplan_collocation::{CollocationSettings, InitialGuess, collocate};
use shapeplan_core::ShapeAcceleratedSystem;
use shapeplan_trajectory::Trajectory;

fn one<Sys, const NX: usize, const NS: usize, const N: usize>(sys: &Sys)
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let line = Trajectory::line(Vector2::zeros(), Vector2::new(2.0, 0.0), 5.0).unwrap();
    let st = CollocationSettings::default();
    let _ = collocate(sys, &line, &InitialGuess::Zero, &st).unwrap();
    let s = collocate(sys, &line, &InitialGuess::Zero, &st).unwrap();
    let qp: f64 = s.history.iter().map(|h| h.qp_seconds).sum();
    let ipm: u32 = s.history.iter().map(|h| h.qp_iterations).sum();
    println!(
        "{:<16} total {:>8.2} ms, QPs logged {:>8.2} ms ({} steps, {} interior-point iterations)",
        sys.name(),
        s.wall_time.as_secs_f64() * 1e3,
        qp * 1e3,
        s.history.len(),
        ipm
    );
}

fn main() {
    one(&shapeplan_cart_pole::CartPole::default());
    one(&shapeplan_planar_ballbot::PlanarBallbot::default());
    one(&shapeplan_ballbot::Ballbot::default());
    one(&shapeplan_ballbot_arms::BallbotArms::default());
}
