//! From a route to the framework's desired trajectory: one rest-to-rest nonic (C⁴, the
//! trajectory crate's `line`) along each leg of the route, joined into a checked C⁴ sequence
//! (docs/navigation.md, "Smoothing").
//!
//! The desired path is then exactly the route, so the route's clearance is the desired
//! footprint's at rest; the robot stops (and stands upright) at each corner, which the string
//! pulling of [`mod@crate::search`] keeps few. A leg of length `L` and duration `T` peaks at the
//! acceleration `c L / T²` with `c = max |s''(τ)|` of the nonic ([`NONIC_PEAK`]), so the
//! duration that keeps the linear region's acceleration bound `a` is `T = √(c L / a)`; the
//! timing ([`mod@crate::navigate`]) scales every leg's duration by one factor.

use crate::search::Route;
use shapeplan_problem::{SegmentSpec, TrajectorySpec};

/// `max |s''(τ)|` over `τ ∈ [0, 1]` of the nonic `s(τ) = 126τ⁵ − 420τ⁶ + 540τ⁷ − 315τ⁸ + 70τ⁹`
/// (checked against the trajectory crate's in the tests).
pub const NONIC_PEAK: f64 = 9.371_976_216_962_821;

/// The shortest leg, s: a leg of a few millimetres still spans many planner samples.
pub const MIN_LEG_S: f64 = 0.5;

/// The linear region's acceleration bound, m/s², of a body lean bound (degrees): the
/// steady lean of an inverted pendulum accelerating at `a` is `atan(a / g)`.
pub fn acceleration_bound(body_deg: f64) -> f64 {
    shapeplan_core::G * body_deg.to_radians().tan()
}

/// The duration of a leg of `length` m at peak acceleration `accel` m/s², times `scale`
/// (at least [`MIN_LEG_S`]), rounded up to a whole number of samples of `dt` s (the planner
/// samples every `dt`, which must divide each duration).
pub fn leg_duration(length: f64, accel: f64, scale: f64, dt: f64) -> f64 {
    let t = ((NONIC_PEAK * length / accel).sqrt() * scale).max(MIN_LEG_S);
    (t / dt - 1e-9).ceil() * dt
}

/// The desired trajectory along `route`: each leg a rest-to-rest nonic of duration
/// [`leg_duration`] for the acceleration bound `accel` (m/s², > 0) scaled by `scale`, on the
/// planner's sample period `dt` (s).
pub fn desired(route: &Route, accel: f64, scale: f64, dt: f64) -> TrajectorySpec {
    desired_in(route, accel, scale, dt, 2)
}

/// [`desired`] for a system of `nx` position coordinates: the route's first `nx` (1: x, on a
/// line map; 2: x, y) are the trajectory's.
pub fn desired_in(route: &Route, accel: f64, scale: f64, dt: f64, nx: usize) -> TrajectorySpec {
    let nx = nx.clamp(1, 2);
    let segments = route
        .points
        .windows(2)
        .map(|w| {
            let length = (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]);
            SegmentSpec::Line {
                from: Some(w[0][..nx].to_vec()),
                to: w[1][..nx].to_vec(),
                duration: leg_duration(length, accel, scale, dt),
            }
        })
        .collect();
    TrajectorySpec::Sequence {
        segments,
        offset: None,
    }
}
