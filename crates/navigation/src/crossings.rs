//! A Monte Carlo study of random crossings (issue 25 item 5; docs/navigation.md, "Random
//! crossings"; results in docs/results/navigation.md): the navigation is planned once on the
//! static map, and each trial simulates it closed loop ([`mod@crate::drive`]) with one person
//! crossing the route, drawn from `(seed, trial)` only, so a study is deterministic per seed
//! and a trial can be rerun alone ([`draw`]).
//!
//! A trial's person (a disc of [`Crossings::radius`]) walks at constant velocity across the
//! route at a point drawn along it, at a drawn speed and angle, timed to be there when the
//! plan made before the run is nearest to it, give or take a drawn offset: without replanning
//! most trials collide (the control case, [`Avoidance::replan`](crate::drive::Avoidance::replan) off).

use crate::drive::{Avoidance, Driven, drive_navigated};
use crate::map::Map;
use crate::movers::Mover;
use crate::navigate::{NavError, Navigated, Navigation, navigate};
use shapeplan_problem::Problem;
use shapeplan_sim::Rng;

/// Trials of one study at most.
pub const MAX_TRIALS: usize = 10_000;

/// The range of `appear_m` of `--appear`, m: a person who steps out 1.5 to 3 m from the route.
pub const APPEAR_M: [f64; 2] = [1.5, 3.0];

/// A study's settings.
#[derive(Clone, Debug, PartialEq)]
pub struct Crossings {
    /// Trials (1 to [`MAX_TRIALS`]).
    pub trials: usize,
    /// The seed every draw comes from.
    pub seed: u64,
    /// The person's radius, m. Default 0.3.
    pub radius: f64,
    /// The person's speed range, m/s. Default 0.5 to 1.5.
    pub speed: [f64; 2],
    /// The largest angle of the crossing from the route's normal, degrees. Default 30.
    pub angle_deg: f64,
    /// Where along the route the person crosses, as fractions of its length. Default 0.3 to 0.7.
    pub at: [f64; 2],
    /// The largest offset of the person's arrival at the crossing from the plan's, s.
    /// Default 0.5.
    pub offset_s: f64,
    /// How far from the crossing point the person stands until they start walking, m (drawn
    /// in this range; they walk on as far past it). `None`: they walk from `t = 0` on, seen
    /// from the first check (the default). [`APPEAR_M`]: the robot sees them only when they
    /// set off (`--appear`).
    pub appear_m: Option<[f64; 2]>,
}

impl Crossings {
    /// `trials` trials from `seed`, the other settings their defaults.
    pub fn new(trials: usize, seed: u64) -> Self {
        Self {
            trials,
            seed,
            radius: 0.3,
            speed: [0.5, 1.5],
            angle_deg: 30.0,
            at: [0.3, 0.7],
            offset_s: 0.5,
            appear_m: None,
        }
    }
}

/// One trial's draws.
#[derive(Clone, Debug, PartialEq)]
pub struct Draw {
    /// Where along the route the person crosses, as a fraction of its length.
    pub at: f64,
    /// The person's speed, m/s.
    pub speed: f64,
    /// The crossing's angle from the route's normal, degrees (the sign: from which side).
    pub angle_deg: f64,
    /// The side the person comes from (+1: the route's left, −1: its right).
    pub side: f64,
    /// The person's arrival at the crossing point less the plan's, s.
    pub offset_s: f64,
    /// How far from the crossing point they stand until they set off, m (`None`: walking
    /// from `t = 0`).
    pub appear_m: Option<f64>,
}

/// One trial.
#[derive(Clone, Debug, PartialEq)]
pub struct Trial {
    /// Its index.
    pub index: usize,
    /// Its draws.
    pub draw: Draw,
    /// The person.
    pub mover: Mover,
    /// Whether it reached the goal without collision or fall.
    pub succeeded: bool,
    /// Whether the simulated footprint touched the person or the map.
    pub collided: bool,
    /// The least clearance of the simulated footprint to anything, m.
    pub min_clearance: f64,
    /// The least clearance to the person, m.
    pub min_mover_clearance: f64,
    /// The time to the goal, s.
    pub time_to_goal: Option<f64>,
    /// Replans.
    pub replans: usize,
    /// Replans that found no motion.
    pub failed_replans: usize,
    /// Each replan's wall time, s.
    pub replan_times_s: Vec<f64>,
    /// How the run ended (`completed`, `fell`, `failed`).
    pub status: String,
    /// Of a collision with the person: whether no motion from the state at the warning
    /// could have avoided it ([`crate::avoidable`]); `None` without a collision with them.
    pub unavoidable: Option<bool>,
    /// The person's warning: when they start to move, s ([`crate::avoidable::warning`]).
    pub warning_s: Option<f64>,
}

/// A study.
#[derive(Clone, Debug)]
pub struct Study {
    /// The settings.
    pub settings: Crossings,
    /// Whether the trials replanned.
    pub replan: bool,
    /// The navigation planned before the runs.
    pub navigated: Navigated,
    /// The trials, in order.
    pub trials: Vec<Trial>,
}

impl Study {
    /// Trials that succeeded.
    pub fn successes(&self) -> usize {
        self.trials.iter().filter(|t| t.succeeded).count()
    }

    /// Trials that collided.
    pub fn collisions(&self) -> usize {
        self.trials.iter().filter(|t| t.collided).count()
    }

    /// Collisions with the person shown unavoidable ([`crate::avoidable`]).
    pub fn unavoidable(&self) -> usize {
        self.trials
            .iter()
            .filter(|t| t.unavoidable == Some(true))
            .count()
    }
}

/// The draws of trial `i` of `c`: from `(c.seed, i)` only.
pub fn draw(c: &Crossings, i: usize) -> Draw {
    let mut g = Rng::new(c.seed ^ (i as u64 + 1).wrapping_mul(0xD1B5_4A32_D192_ED03));
    let mut u = |lo: f64, hi: f64| lo + (hi - lo) * g.uniform();
    Draw {
        at: u(c.at[0], c.at[1]),
        speed: u(c.speed[0], c.speed[1]),
        angle_deg: u(-c.angle_deg, c.angle_deg),
        side: if u(0.0, 1.0) < 0.5 { 1.0 } else { -1.0 },
        offset_s: u(-c.offset_s, c.offset_s),
        appear_m: c.appear_m.map(|r| u(r[0], r[1])),
    }
}

/// The person of `d` for the navigation `n`: the crossing point on the route at `d.at` of its
/// length, the plan's nearest time to it, the velocity across the route there.
pub fn person(n: &Navigated, d: &Draw, radius: f64) -> Mover {
    let pts = &n.route.points;
    let goal = n.route.length() * d.at;
    let (mut c, mut dir) = (pts[0], [1.0, 0.0]);
    let mut walked = 0.0;
    for w in pts.windows(2) {
        let len = (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]);
        if len <= 0.0 {
            continue;
        }
        dir = [(w[1][0] - w[0][0]) / len, (w[1][1] - w[0][1]) / len];
        if walked + len >= goal {
            let f = (goal - walked) / len;
            c = [
                w[0][0] + f * (w[1][0] - w[0][0]),
                w[0][1] + f * (w[1][1] - w[0][1]),
            ];
            break;
        }
        walked += len;
        c = w[1];
    }
    // The plan's time nearest to the crossing point.
    let plan = &n.planned.plan;
    let mut tc = (f64::INFINITY, 0.0);
    for k in 0..plan.t.len() {
        let d2 = (plan.world[(k, 0)] - c[0]).hypot(plan.world[(k, 1)] - c[1]);
        if d2 < tc.0 {
            tc = (d2, plan.t[k]);
        }
    }
    // Across the route: its left normal, turned by the angle, from the drawn side.
    let normal = [-dir[1], dir[0]];
    let (s, co) = d.angle_deg.to_radians().sin_cos();
    let across = [normal[0] * co + dir[0] * s, normal[1] * co + dir[1] * s];
    // Coming from side `side`, it moves against it.
    let v = [-d.side * across[0] * d.speed, -d.side * across[1] * d.speed];
    let at = tc.1 + d.offset_s;
    match d.appear_m {
        None => {
            let start = [c[0] - v[0] * at, c[1] - v[1] * at];
            Mover::constant("person", radius, start, v)
        }
        Some(dist) => {
            // Standing `dist` before the crossing point until they set off, then on as far.
            let walk = dist / d.speed;
            let (ux, uy) = (v[0] / d.speed, v[1] / d.speed);
            let from = [at - walk, c[0] - ux * dist, c[1] - uy * dist];
            let to = [at + walk, c[0] + ux * dist, c[1] + uy * dist];
            Mover::path("person", radius, vec![from, to]).expect("two increasing times")
        }
    }
}

/// Runs the study `c` of the navigation `nav` on `map`: planned once, each trial simulated
/// with its person, replanning as `avoid` says. `file` names the navigation file in errors.
pub fn crossings(
    problem: &Problem,
    map: &Map,
    nav: &Navigation,
    avoid: &Avoidance,
    c: &Crossings,
    file: &str,
) -> Result<Study, NavError> {
    let bad = |f: &str, reason: String| {
        NavError::Map(crate::MapError::new(
            crate::ErrorKind::Invalid,
            file,
            f.to_string(),
            reason,
        ))
    };
    if c.trials == 0 || c.trials > MAX_TRIALS {
        return Err(bad(
            "crossings",
            format!("{} trials; give 1 to {MAX_TRIALS}", c.trials),
        ));
    }
    let fin = |x: f64| x.is_finite();
    let radius_ok = fin(c.radius) && c.radius >= 0.0;
    let speed_ok =
        fin(c.speed[0]) && fin(c.speed[1]) && 0.0 < c.speed[0] && c.speed[0] <= c.speed[1];
    let angle_ok = fin(c.angle_deg) && (0.0..90.0).contains(&c.angle_deg);
    let at_ok =
        fin(c.at[0]) && fin(c.at[1]) && 0.0 <= c.at[0] && c.at[0] <= c.at[1] && c.at[1] <= 1.0;
    let offset_ok = fin(c.offset_s) && c.offset_s >= 0.0;
    let appear_ok = c
        .appear_m
        .is_none_or(|r| fin(r[0]) && fin(r[1]) && 0.0 <= r[0] && r[0] <= r[1]);
    if !(radius_ok && speed_ok && angle_ok && at_ok && offset_ok && appear_ok) {
        return Err(bad(
            "crossings",
            format!(
                "out of range: {c:?} (radius ≥ 0, 0 < speed, angle in [0, 90), at in [0, 1], offset ≥ 0, appear in [0, ∞))"
            ),
        ));
    }
    avoid.validate(file)?;
    let navigated = navigate(problem, map, nav, file)?;
    let mut trials = Vec::with_capacity(c.trials);
    for i in 0..c.trials {
        let d = draw(c, i);
        let m = person(&navigated, &d, c.radius);
        let run: Driven = drive_navigated(
            problem,
            map,
            &navigated,
            std::slice::from_ref(&m),
            avoid,
            file,
        )?;
        // Either test shows it (each is sound; the reachable set's cells can miss a disc
        // that only just fits inside the mover).
        let unavoidable = (run.min_mover_clearance() < 0.0).then(|| {
            crate::avoidable::unavoidable_at(&run, &m, navigated.acceleration).is_some()
                || crate::avoidable::unavoidable_among(&run, &m, navigated.acceleration, map)
                    .is_some()
        });
        let warning_s = crate::avoidable::warning(&run, &m);
        trials.push(Trial {
            index: i,
            draw: d,
            mover: m,
            succeeded: run.succeeded(),
            collided: run.collided(),
            min_clearance: run.min_clearance(),
            min_mover_clearance: run.min_mover_clearance(),
            time_to_goal: run.time_to_goal,
            replans: run.replans.len(),
            failed_replans: run.failed_replans(),
            replan_times_s: run.replans.iter().map(|r| r.time_s).collect(),
            status: run.simulated.status.as_str().to_string(),
            unavoidable,
            warning_s,
        });
    }
    Ok(Study {
        settings: c.clone(),
        replan: avoid.replan,
        navigated,
        trials,
    })
}
