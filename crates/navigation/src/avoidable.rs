//! Whether a collision with a mover could have been avoided at all (issue 25 item 5: "the
//! robot never collides where avoiding the obstacle is possible"; docs/navigation.md,
//! "Which collisions are avoidable"). A sufficient test of *un*avoidability, generous to the
//! robot everywhere:
//!
//! - the robot is seen from the **warning** on (the first instant the mover moves, not the
//!   first check after it) at its simulated position `p0` and velocity `v0` then;
//! - it is a point that may accelerate at once in any direction at up to the linear region's
//!   acceleration bound `a` (the bound at timing factor 1, larger than the timing's own; no
//!   lean to build first, no map to stay clear of), so at `τ` s later it is somewhere in the
//!   disc of centre `p0 + v0 τ` and radius `a τ² / 2`;
//! - the footprint holds at least the disc of `inner` m about that point (the ball).
//!
//! If at some `τ` that whole disc lies inside the mover's disc grown by `inner`
//! (`|p0 + v0 τ − c(τ)| + a τ²/2 < r + inner`, `c` where the mover really is), then every
//! motion the robot could make meets the mover: the collision is **unavoidable**. A collision
//! that fails the test is counted as possibly avoidable (the test says nothing of it).

use crate::drive::Driven;
use crate::movers::Mover;

/// How far past the warning the test looks, s.
pub const LOOK_S: f64 = 10.0;
/// The test's time step, s.
pub const STEP_S: f64 = 0.005;

/// The first logged time at which `mover` moves (its warning), s; `None` if it never does.
pub fn warning(run: &Driven, mover: &Mover) -> Option<f64> {
    run.simulated.signals.t.iter().copied().find(|&t| {
        let v = mover.velocity(t);
        v[0].hypot(v[1]) > 0.0
    })
}

/// When no motion from the state at the warning within acceleration `accel` (m/s²) keeps
/// the robot's inner disc off `mover` (the module's test): the first such time, s; `None`
/// where the test does not show the collision unavoidable (or the mover never moves).
pub fn unavoidable_at(run: &Driven, mover: &Mover, accel: f64) -> Option<f64> {
    let g = &run.simulated.signals;
    let tw = warning(run, mover)?;
    let k = g.t.iter().position(|&t| t >= tw)?;
    let (k0, k1) = (k.saturating_sub(1), (k + 1).min(g.t.len() - 1));
    if k1 == k0 || g.world.ncols() < 2 {
        return None;
    }
    let dt = g.t[k1] - g.t[k0];
    let p0 = [g.world[(k, 0)], g.world[(k, 1)]];
    let v0 = [
        (g.world[(k1, 0)] - g.world[(k0, 0)]) / dt,
        (g.world[(k1, 1)] - g.world[(k0, 1)]) / dt,
    ];
    let reach = mover.radius + run.inner_radius;
    let steps = (LOOK_S / STEP_S) as usize;
    (0..=steps).find_map(|j| {
        let tau = j as f64 * STEP_S;
        let c = mover.position(tw + tau);
        let centre = [p0[0] + v0[0] * tau, p0[1] + v0[1] * tau];
        let spread = 0.5 * accel * tau * tau;
        ((centre[0] - c[0]).hypot(centre[1] - c[1]) + spread < reach).then_some(tw + tau)
    })
}
