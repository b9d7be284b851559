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
use crate::map::Map;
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
    let (tw, p0, v0) = warning_state(run, mover)?;
    disc_unavoidable(p0, v0, tw, mover, accel, run.inner_radius)
}

/// The module's test from position `p0` and velocity `v0` at `tw` (s), the ball's radius
/// `inner`: the first time at which the whole disc of reachable positions is inside the
/// mover grown by the ball, s.
pub fn disc_unavoidable(
    p0: [f64; 2],
    v0: [f64; 2],
    tw: f64,
    mover: &Mover,
    accel: f64,
    inner: f64,
) -> Option<f64> {
    let reach = mover.radius + inner;
    let steps = (LOOK_S / STEP_S) as usize;
    (0..=steps).find_map(|j| {
        let tau = j as f64 * STEP_S;
        let c = mover.position(tw + tau);
        let centre = [p0[0] + v0[0] * tau, p0[1] + v0[1] * tau];
        let spread = 0.5 * accel * tau * tau;
        ((centre[0] - c[0]).hypot(centre[1] - c[1]) + spread < reach).then_some(tw + tau)
    })
}

/// How far past the warning the reachable-set test ([`unavoidable_among`]) looks, s.
pub const REACH_S: f64 = 3.0;
/// The reachable-set test's time step, s.
pub const REACH_STEP_S: f64 = 0.01;
/// The reachable-set test's cells at most (the cell grows where the region is larger).
pub const REACH_CELLS: usize = 250_000;

/// [`unavoidable_at`] tightened by where the robot may be (docs/navigation.md, "Which
/// collisions are avoidable"): the same robot (a point of the ball's disc, accelerating at
/// once in any direction at up to `accel`), but its position at `τ` must also be reachable
/// **without passing through** the mover or the map. Over a grid of cells, the cells that may
/// hold a position the robot reaches collision-free at `τ` are kept, every
/// [`REACH_STEP_S`]: a cell is dropped where it lies wholly outside the disc of
/// [`unavoidable_at`], wholly inside the mover grown by the ball, wholly where the ball
/// meets the map ([`crate::field::Field::upper_clearance`] less than the ball's radius), or
/// farther than one step at the greatest speed (`|v0| + accel τ`) from every cell kept at
/// the step before. Each rule drops only cells no such motion can be in, so the kept cells
/// hold every position of every collision-free motion: if none is left, there is none. The
/// first such time, s; `None` where cells remain up to [`REACH_S`] (or the mover never
/// moves).
pub fn unavoidable_among(run: &Driven, mover: &Mover, accel: f64, map: &Map) -> Option<f64> {
    let (tw, p0, v0) = warning_state(run, mover)?;
    reachable_empty(p0, v0, tw, mover, accel, run.inner_radius, Some(map))
}

/// The state at the warning: its time, the simulated position and velocity then.
fn warning_state(run: &Driven, mover: &Mover) -> Option<(f64, [f64; 2], [f64; 2])> {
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
    Some((tw, p0, v0))
}

/// The reachable-set test of [`unavoidable_among`] from position `p0` and velocity `v0` at
/// `tw` (s), the ball's radius `inner`, the map if any: the first time at which no cell is
/// left, s.
pub fn reachable_empty(
    p0: [f64; 2],
    v0: [f64; 2],
    tw: f64,
    mover: &Mover,
    accel: f64,
    inner: f64,
    map: Option<&Map>,
) -> Option<f64> {
    let speed0 = v0[0].hypot(v0[1]);
    let far = speed0 * REACH_S + 0.5 * accel * REACH_S * REACH_S;
    let (mut lo, mut hi) = ([p0[0] - far, p0[1] - far], [p0[0] + far, p0[1] + far]);
    if let Some(m) = map {
        // Off the map is the map's edge, a wall: nothing reachable there.
        let (o, u) = (m.grid().origin(), m.grid().upper());
        lo = [lo[0].max(o[0]), lo[1].max(o[1])];
        hi = [hi[0].min(u[0]), hi[1].min(u[1])];
    }
    let (wx, wy) = (hi[0] - lo[0], hi[1] - lo[1]);
    if !(wx > 0.0 && wy > 0.0) {
        return None;
    }
    let h = (0.02_f64).max((wx * wy / REACH_CELLS as f64).sqrt());
    let (nx, ny) = ((wx / h).ceil() as usize, (wy / h).ceil() as usize);
    let half = h * std::f64::consts::FRAC_1_SQRT_2;
    let centre = |i: usize, j: usize| [lo[0] + (i as f64 + 0.5) * h, lo[1] + (j as f64 + 0.5) * h];
    let cell = |p: [f64; 2]| {
        let i = ((p[0] - lo[0]) / h).floor();
        let j = ((p[1] - lo[1]) / h).floor();
        (i >= 0.0 && j >= 0.0 && (i as usize) < nx && (j as usize) < ny)
            .then_some((i as usize, j as usize))
    };
    let (i0, j0) = cell(p0)?;
    // Cells wholly where the ball meets the map, once.
    let blocked: Vec<bool> = match map {
        Some(m) => (0..nx * ny)
            .map(|k| {
                let c = centre(k % nx, k / nx);
                m.field().upper_clearance(c) + half < inner
            })
            .collect(),
        None => vec![false; nx * ny],
    };
    let mut cur = vec![false; nx * ny];
    cur[j0 * nx + i0] = true;
    let (mut tmp, mut next) = (vec![false; nx * ny], vec![false; nx * ny]);
    // The dilation's distance buffers, one row and one column, reused every step.
    let (mut near_x, mut near_y) = (vec![0; nx], vec![0; ny]);
    let steps = (REACH_S / REACH_STEP_S).round() as usize;
    let grown = mover.radius + inner;
    for s in 1..=steps {
        let tau = s as f64 * REACH_STEP_S;
        // One step at the greatest speed, between cell centres (each end within `half`).
        let reach = (speed0 + accel * tau) * REACH_STEP_S + 2.0 * half;
        let k = (reach / h).ceil() as usize;
        // Square dilation by `k` cells (a superset of the disc), rows then columns.
        for j in 0..ny {
            let row = &cur[j * nx..(j + 1) * nx];
            nearest_on(|i| row[i], &mut near_x);
            for (t, &d) in tmp[j * nx..(j + 1) * nx].iter_mut().zip(&near_x) {
                *t = d <= k;
            }
        }
        let c = [p0[0] + v0[0] * tau, p0[1] + v0[1] * tau];
        let spread = 0.5 * accel * tau * tau;
        let m = mover.position(tw + tau);
        let mut any = false;
        for i in 0..nx {
            nearest_on(|j| tmp[j * nx + i], &mut near_y);
            for (j, &d) in near_y.iter().enumerate() {
                let idx = j * nx + i;
                let keep = d <= k && !blocked[idx] && {
                    let q = centre(i, j);
                    let in_disc = (q[0] - c[0]).hypot(q[1] - c[1]) <= spread + half;
                    let in_mover = (q[0] - m[0]).hypot(q[1] - m[1]) + half < grown;
                    in_disc && !in_mover
                };
                next[idx] = keep;
                any |= keep;
            }
        }
        if !any {
            return Some(tw + tau);
        }
        std::mem::swap(&mut cur, &mut next);
    }
    None
}

/// For every index of `near` (a row or a column of cells), the distance in cells to the
/// nearest `on` index (`usize::MAX` where none is): a square dilation's one-dimensional pass,
/// forward then backward.
fn nearest_on(on: impl Fn(usize) -> bool, near: &mut [usize]) {
    let mut last: Option<usize> = None;
    for (i, d) in near.iter_mut().enumerate() {
        if on(i) {
            last = Some(i);
        }
        *d = last.map_or(usize::MAX, |l| i - l);
    }
    last = None;
    for i in (0..near.len()).rev() {
        if on(i) {
            last = Some(i);
        }
        near[i] = last.map_or(usize::MAX, |l| l - i).min(near[i]);
    }
}
