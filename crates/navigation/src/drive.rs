//! Closed-loop navigation among moving obstacles (issue 25 item 5; docs/navigation.md,
//! "Moving obstacles and the closed loop"): the navigation's plan ([`mod@crate::navigate`]) is
//! simulated on the full model with Fig. 4's controllers ([`shapeplan_sim::simulate_driven`]),
//! and at [`Avoidance::check_hz`] the remaining *planned* footprint is checked against the
//! static map and each mover's predicted position over [`Avoidance::horizon`]. When the
//! predicted clearance falls below the margin, the robot replans from the measured state:
//! it stops on its route and waits ([`WAITS`]), the least wait whose motion is predicted
//! clear; where no wait holds, it takes a new route round the movers' swept region
//! ([`mod@crate::reroute`]), steps aside or backs off ([`DODGES`], [`ESCAPES`]) or, moving,
//! swerves ([`SWERVES`], [`HARD_SWERVES`]) or swerves and keeps moving ([`PASSES`]); where no
//! candidate passes the cheap screen and the robot moves at [`FALLBACK_SPEED`] or more, the
//! best of them by the screen's clearance; planned by the shape planner from the moving start ([`shapeplan_planner::Start`])
//! and handed over to the loop one check period later (planned for that instant from the
//! measured state moved on by the current plan, as `simulate_replanning`'s budget timing).
//!
//! Movers are predicted at constant velocity from where they are and how fast they move at
//! the check (what a robot can measure), not along their scripted future.

use crate::footprint::{Capsule, footprint_into};
use crate::map::Map;
use crate::movers::{Mover, clearance_at, clearance_to};
use crate::navigate::{NavError, Navigated, Navigation, navigate};
use crate::reroute::swept_route;
use crate::smooth::leg_duration;
use nalgebra::{SVector, Vector2};
use serde::Deserialize;
use shapeplan_core::ShapeAcceleratedSystem;
use shapeplan_planner::{BlendKind, Start};
use shapeplan_problem::{PlanSummary, Problem, ProblemError, Simulated, SystemVisitor, info_of};
// The registry's visit of a choice (a trait: the choice is a type below the systems).
use shapeplan_problem::Visit as _;
use shapeplan_sim::PlanReference;
use shapeplan_trajectory::{Jet, Segment, Trajectory};
use std::time::Instant;

/// The waits tried at a replan, s, least first: the robot stops on its route, stands this
/// long and goes on.
pub const WAITS: [f64; 14] = [
    0.0, 0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0,
];
/// The sidesteps tried at a replan, m across the route's leg (positive: to its left), none
/// first: where waiting on the route is not enough (a person walking along it), the robot
/// steps aside, waits, and comes back.
pub const DODGES: [f64; 5] = [0.0, 0.6, -0.6, 1.2, -1.2];
/// The escapes tried after the waits on the route, the new route round the movers' swept
/// region and [`DODGES`]: steps from the stop of a distance (m) at an angle from the leg's
/// direction (degrees; 180: backing off along the route, positive: to its left), the wait
/// there and back. Where a person walks along the route towards the robot (a route turning
/// round a partition in short legs), neither waiting nor stepping across the leg gets out
/// of their way; backing off, or stepping aside and back, does.
pub const ESCAPES: [(f64, f64); 13] = [
    (180.0, 0.6),
    (180.0, 1.2),
    (135.0, 0.8),
    (-135.0, 0.8),
    (180.0, 2.0),
    (135.0, 1.6),
    (-135.0, 1.6),
    (90.0, 2.0),
    (-90.0, 2.0),
    (45.0, 0.8),
    (-45.0, 0.8),
    (45.0, 1.6),
    (-45.0, 1.6),
];
/// The swerves tried last, m across the velocity (positive: to its left): the stop ends
/// this far aside of where it would, reached within the linear region's acceleration bound
/// (not the timing's), then the wait there and back.
pub const SWERVES: [f64; 6] = [0.6, -0.6, 1.2, -1.2, 1.8, -1.8];
/// The hard stops tried with the swerves, m across the velocity: the stop on the route
/// reached at the linear region's bound (0), and ending this far aside of it.
pub const HARD_SWERVES: [f64; 5] = [0.0, 0.6, -0.6, 1.2, -1.2];
/// The speed from which a replan whose candidates all fail the screen plans the best of
/// them all the same, m/s: a robot this fast whose stop already comes within the screen's
/// disc of a person (one who steps out late). Slower (at a corner, a person walking into
/// the robot where it stands), the plan is kept as before: a greedy choice among candidates
/// that all come near made things worse there (the room's trial 86 of seed 1).
pub const FALLBACK_SPEED: f64 = 0.5;
/// The swerves that keep moving, tried with the swerves: m across the velocity (positive:
/// to its left) and the fraction of the speed kept while passing.
pub const PASSES: [(f64, f64); 8] = [
    (0.6, 1.0),
    (-0.6, 1.0),
    (1.2, 1.0),
    (-1.2, 1.0),
    (0.6, 0.5),
    (-0.6, 0.5),
    (1.2, 0.5),
    (-1.2, 0.5),
];
/// Shape plans a replan makes at most (candidates that pass the cheap screen of the desired
/// path, each verified on its planned footprint).
pub const MAX_PLANS: usize = 3;
/// The step at which a motion's predicted clearance is sampled, s.
pub const PREDICTION_STEP: f64 = 0.05;
/// The blend time of a replan's position errors, s (docs/replanning.md's default).
pub const BLEND: f64 = shapeplan_sim::BLEND;
/// The blend time of a replan's shapes, s (docs/replanning.md's default).
pub const SHAPE_BLEND: f64 = shapeplan_sim::SHAPE_BLEND;

/// The `[avoidance]` table: the closed loop's checks and replans.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Avoidance {
    /// How often the predicted clearance is checked (and a replan may start), Hz; the control
    /// rate must be a whole multiple of it. Default 20.
    pub check_hz: f64,
    /// The prediction window, s. Default 5.
    pub horizon: f64,
    /// Replan when the predicted clearance falls below the margin. Default `true`; `false`
    /// tracks the plan made before the run (the control case).
    pub replan: bool,
    /// Time the run may take beyond the plan's duration, s. Default 20.
    pub max_delay: f64,
    /// The goal is reached within this distance, m. Default 0.1.
    pub goal_tolerance: f64,
}

impl Default for Avoidance {
    fn default() -> Self {
        Self {
            check_hz: 20.0,
            horizon: 5.0,
            replan: true,
            max_delay: 20.0,
            goal_tolerance: 0.1,
        }
    }
}

impl Avoidance {
    /// Checks the settings; errors name `avoidance.<field>` of `file`.
    pub fn validate(&self, file: &str) -> Result<(), NavError> {
        let bad = |f: &str, v: f64, what: &str| {
            crate::MapError::new(
                crate::ErrorKind::Invalid,
                file,
                format!("avoidance.{f}"),
                format!("{} must be {what}", shapeplan_core::error::number(v)),
            )
        };
        let pos = |v: f64| v.is_finite() && v > 0.0;
        if !pos(self.check_hz) || self.check_hz > 1000.0 {
            return Err(bad("check_hz", self.check_hz, "in (0, 1000] Hz").into());
        }
        if !pos(self.horizon) || self.horizon > 60.0 {
            return Err(bad("horizon", self.horizon, "in (0, 60] s").into());
        }
        if !(self.max_delay.is_finite() && (0.0..=600.0).contains(&self.max_delay)) {
            return Err(bad("max_delay", self.max_delay, "in [0, 600] s").into());
        }
        if !pos(self.goal_tolerance) {
            return Err(bad("goal_tolerance", self.goal_tolerance, "a finite length > 0").into());
        }
        Ok(())
    }
}

/// One replan of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct Replan {
    /// When the check that started it ran, s.
    pub t: f64,
    /// The predicted clearance that started it, m.
    pub predicted: f64,
    /// The wait chosen, s (`None`: no candidate was accepted; the plan was kept).
    pub wait: Option<f64>,
    /// The sidestep chosen, m across the route (0: none; `None` as for `wait`); of an
    /// [`ESCAPES`] step, its component across the leg.
    pub dodge: Option<f64>,
    /// The step aside chosen (across the leg or back along the route), m in the world
    /// frame, from the stop and back after the wait (`None`: none).
    pub aside: Option<[f64; 2]>,
    /// The new route chosen round the movers' swept region ([`crate::reroute`]), from the
    /// stop to the goal (`None`: the route was kept).
    pub reroute: Option<Vec<[f64; 2]>>,
    /// Whether the step aside was a swerve: the stop itself ending aside ([`SWERVES`]),
    /// not a stop on the route and a step from there.
    pub swerve: bool,
    /// The accepted motion's predicted clearance, m.
    pub clearance: Option<f64>,
    /// Shape plans made.
    pub plans: usize,
    /// Wall time of the replan, s.
    pub time_s: f64,
}

/// A simulated navigation.
#[derive(Clone, Debug)]
pub struct Driven {
    /// The navigation planned before the run (on the static map).
    pub navigated: Navigated,
    /// The run, as `simulate` logs it (the signals' desired path is the first plan's).
    pub simulated: Simulated,
    /// The simulated footprint's clearance to the static map at each tick, m.
    pub static_clearance: Vec<f64>,
    /// The simulated footprint's clearance to the movers (where they are) at each tick, m.
    pub mover_clearance: Vec<f64>,
    /// Every replan.
    pub replans: Vec<Replan>,
    /// The first time the robot is within the goal tolerance, s.
    pub time_to_goal: Option<f64>,
    /// The margin kept, m.
    pub margin: f64,
    /// The radius of the disc about the world position that the footprint holds at the
    /// run's start (the ball: a capsule of one point there), m; 0 where there is none
    /// ([`crate::avoidable`]).
    pub inner_radius: f64,
}

impl Driven {
    /// The least clearance of the simulated footprint to anything, m.
    pub fn min_clearance(&self) -> f64 {
        self.static_clearance
            .iter()
            .chain(&self.mover_clearance)
            .copied()
            .fold(f64::INFINITY, f64::min)
    }

    /// The least clearance to the static map, m.
    pub fn min_static_clearance(&self) -> f64 {
        self.static_clearance
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min)
    }

    /// The least clearance to the movers, m (infinite without movers).
    pub fn min_mover_clearance(&self) -> f64 {
        self.mover_clearance
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min)
    }

    /// Whether the simulated footprint touched an obstacle or a mover (clearance < 0; the
    /// static map's clearance is a lower bound, so this errs on the side of a collision).
    pub fn collided(&self) -> bool {
        self.min_clearance() < 0.0
    }

    /// Whether the run reached the goal, did not collide and did not fall.
    pub fn succeeded(&self) -> bool {
        self.time_to_goal.is_some()
            && !self.collided()
            && self.simulated.status == shapeplan_sim::SimStatus::Completed
    }

    /// Replans that found no candidate.
    pub fn failed_replans(&self) -> usize {
        self.replans.iter().filter(|r| r.wait.is_none()).count()
    }
}

/// Navigates `nav` on `map` ([`navigate`]) and simulates the run closed loop among `movers`,
/// replanning as `avoid` says. `file` names the navigation file in errors.
pub fn drive(
    problem: &Problem,
    map: &Map,
    nav: &Navigation,
    movers: &[Mover],
    avoid: &Avoidance,
    file: &str,
) -> Result<Driven, NavError> {
    avoid.validate(file)?;
    let navigated = navigate(problem, map, nav, file)?;
    drive_navigated(problem, map, &navigated, movers, avoid, file)
}

/// [`drive`] from a navigation already planned (a Monte Carlo plans it once).
pub fn drive_navigated(
    problem: &Problem,
    map: &Map,
    navigated: &Navigated,
    movers: &[Mover],
    avoid: &Avoidance,
    file: &str,
) -> Result<Driven, NavError> {
    match visit(problem, map, navigated, movers, avoid, file, None)? {
        Out::Driven(d) => Ok(*d),
        Out::Replanned(_) => unreachable!("a run returns its run"),
    }
}

/// One replan as the closed loop makes it, at the check of `t` s, with the robot exactly on
/// the plan made before the run (its planned state at `t`, moving): the predicted clearance
/// of that plan among `movers`, the candidates screened, planned and verified. For the
/// benchmark of one replan (`benches/navigation.rs`); includes the replanner's set-up (the
/// screen's reach over the plan's samples).
pub fn replan_at(
    problem: &Problem,
    map: &Map,
    navigated: &Navigated,
    movers: &[Mover],
    avoid: &Avoidance,
    t: f64,
    file: &str,
) -> Result<Replan, NavError> {
    match visit(problem, map, navigated, movers, avoid, file, Some(t))? {
        Out::Replanned(r) => Ok(r),
        Out::Driven(_) => unreachable!("one replan returns its record"),
    }
}

/// What the visitor returns: a run, or the one replan it was asked for.
enum Out {
    Driven(Box<Driven>),
    Replanned(Replan),
}

fn visit(
    problem: &Problem,
    map: &Map,
    navigated: &Navigated,
    movers: &[Mover],
    avoid: &Avoidance,
    file: &str,
    replan_at: Option<f64>,
) -> Result<Out, NavError> {
    avoid.validate(file)?;
    problem
        .system
        .visit(DriveOn {
            problem,
            map,
            navigated,
            movers,
            avoid,
            file,
            replan_at,
        })
        .map_err(ProblemError::from)?
}

struct DriveOn<'a> {
    problem: &'a Problem,
    map: &'a Map,
    navigated: &'a Navigated,
    /// Only one replan, at this time (no run).
    replan_at: Option<f64>,
    movers: &'a [Mover],
    avoid: &'a Avoidance,
    file: &'a str,
}

/// The world position at rest of `qx` (the desired motion's coordinates: the planner maps the
/// desired path to `q_x` by `position_at_rest`, whose inverse this is).
fn world_of<S, const NX: usize, const NS: usize, const N: usize>(
    sys: &S,
    v: &SVector<f64, N>,
) -> [f64; 2]
where
    S: ShapeAcceleratedSystem<NX, NS, N>,
{
    let qx = SVector::<f64, NX>::from_fn(|i, _| v[i]);
    let w = sys.world_position(&qx, &SVector::zeros());
    [w[0], w[1.min(NX - 1)]]
}

/// How a replan's candidate leaves the stop.
enum Via {
    /// On along the route (after the wait).
    Route,
    /// A step aside by this offset (m), the wait there, and back to the route.
    Aside(Vector2<f64>),
    /// The wait, then this new route (from the stop to the goal).
    Reroute(Vec<[f64; 2]>),
    /// A stop that swerves: this segment from the moving jet to rest at the given point
    /// aside of the stop (within the linear region's acceleration bound), the wait there,
    /// and back to the stop and the route.
    Swerve(Segment, Vector2<f64>),
    /// A swerve that keeps moving ([`PASSES`]): these segments from the moving jet, aside of
    /// the route while still travelling, then to rest at the first point (aside), the wait
    /// there, and back to the route at the second.
    Pass(Vec<Segment>, Vector2<f64>, Vector2<f64>),
}

/// A replan's plan, waiting for its hand-over: the reference, the desired motion it tracks and
/// when that starts, s.
struct Next<const NX: usize, const NS: usize, const N: usize> {
    reference: PlanReference<NX, NS, N>,
    desired: Trajectory,
    start: f64,
}

/// Everything a replan needs that does not change over a run.
struct Replanner<'a, S> {
    sys: &'a S,
    look: shapeplan_core::visual::Appearance,
    map: &'a Map,
    movers: &'a [Mover],
    route: &'a [[f64; 2]],
    margin: f64,
    horizon: f64,
    /// The acceleration bound at the navigation's timing, m/s².
    accel: f64,
    accel0: f64,
    scale: f64,
    dt: f64,
    /// The planned footprint's reach from the desired position, m (the screen's disc).
    reach: f64,
    /// The route's inflation (footprint radius at rest + margin), m.
    inflation: f64,
    request: shapeplan_planner::Request,
}

impl<S> Replanner<'_, S> {
    /// The least predicted clearance over the window from `now` of a reference, m: its
    /// footprint against the static map and against the movers predicted from `now`.
    fn predict<const NX: usize, const NS: usize, const N: usize>(
        &self,
        reference: &PlanReference<NX, NS, N>,
        now: f64,
        from: f64,
        caps: &mut Vec<Capsule>,
    ) -> f64
    where
        S: ShapeAcceleratedSystem<NX, NS, N>,
    {
        let (map, movers) = self.predict_parts(reference, now, from, caps);
        map.min(movers)
    }

    /// [`Self::predict`]'s two parts: the least predicted clearance to the static map and to
    /// the movers, m.
    fn predict_parts<const NX: usize, const NS: usize, const N: usize>(
        &self,
        reference: &PlanReference<NX, NS, N>,
        now: f64,
        from: f64,
        caps: &mut Vec<Capsule>,
    ) -> (f64, f64)
    where
        S: ShapeAcceleratedSystem<NX, NS, N>,
    {
        let steps = (self.horizon / PREDICTION_STEP).ceil() as usize;
        let (mut map, mut movers) = (f64::INFINITY, f64::INFINITY);
        for j in 0..=steps {
            let t = from + j as f64 * PREDICTION_STEP;
            let q = reference.at(t).q;
            footprint_into(self.sys, &self.look, &q, caps);
            map = map.min(self.map.footprint_clearance(caps));
            for m in self.movers {
                movers = movers.min(clearance_to(caps, m.predicted(now, t), m.radius));
            }
        }
        (map, movers)
    }

    /// The stop a replan's candidates start with, from the current desired motion's jet
    /// `jet` at the hand-over: the stop segment (none at rest) and where it ends.
    /// Where the current desired motion (`desired`, from its start, s) is at `tp` s comes to
    /// rest sooner than the stop would, or nearer (a corner of the route ahead), the stop is
    /// at that corner: the stop's Bézier ends there, not past it along the velocity, so the robot
    /// stops on its route, as far from the map as the route is.
    fn stop_of(
        &self,
        jet: &Jet,
        desired: &(Trajectory, f64),
        tp: f64,
    ) -> Option<(Option<Segment>, Vector2<f64>)> {
        let moving = jet.d[1].norm() > 1e-3 || jet.d[2].norm() > 1e-3;
        if !moving {
            return Some((None, jet.d[0]));
        }
        // At the timing's bound, or at the jet's own acceleration where that is more (a
        // replan at the linear region's bound being tracked): a stop can never keep a bound
        // its start exceeds, and would grow to tens of seconds trying.
        let bound = self.accel.max(jet.d[2].norm() * 1.1);
        let (seg, stop) = stop_segment(jet, bound, self.dt)?;
        let dir = jet.d[1].normalize();
        if let Some((corner, left)) = rest_ahead(&desired.0, tp - desired.1)
            && (left < seg.duration() || (stop - corner).dot(&dir) > 0.0)
            && let Some(at_corner) = stop_at(jet, corner, left, bound, self.dt)
        {
            return Some((Some(at_corner), corner));
        }
        Some((Some(seg), stop))
    }

    /// The desired motion of a replan that takes over from the current desired motion at
    /// its jet (position and derivatives 1–4, so the new desired motion is C⁴ with the old
    /// one and the measured errors stay tracking errors): the stop `stop` ([`Self::stop_of`]:
    /// a Bézier of degree 11 whose first five control points continue the jet and whose last
    /// seven are the stop, lengthened until its acceleration keeps the timing's bound), then
    /// as `via` says a wait of `wait` s and the rest of the route from the stop, or a step
    /// aside, the wait there and back, or a wait and a new route, rest to rest at the
    /// navigation's timing.
    fn candidate(
        &self,
        stop: &(Option<Segment>, Vector2<f64>),
        wait: f64,
        via: &Via,
    ) -> Option<Trajectory> {
        let mut segs: Vec<Segment> = match via {
            Via::Swerve(seg, _) => vec![seg.clone()],
            Via::Pass(p, _, _) => p.clone(),
            _ => stop.0.iter().cloned().collect(),
        };
        let mut stop = stop.1;
        let rest: &[[f64; 2]] = match via {
            Via::Pass(_, aside, back) => {
                if wait > 0.0 {
                    segs.push(Segment::hold(*aside, wait).ok()?);
                }
                if (aside - back).norm() > 1e-3 {
                    let dur = leg_duration((aside - back).norm(), self.accel0, self.scale, self.dt);
                    segs.push(Segment::nonic(*aside, *back, dur).ok()?);
                }
                stop = *back;
                let k = nearest_leg(self.route, [stop[0], stop[1]]);
                &self.route[k + 1..]
            }
            Via::Swerve(_, aside) => {
                if wait > 0.0 {
                    segs.push(Segment::hold(*aside, wait).ok()?);
                }
                let dur = leg_duration((aside - stop).norm(), self.accel0, self.scale, self.dt);
                segs.push(Segment::nonic(*aside, stop, dur).ok()?);
                let k = nearest_leg(self.route, [stop[0], stop[1]]);
                &self.route[k + 1..]
            }
            Via::Route => {
                if wait > 0.0 {
                    segs.push(Segment::hold(stop, wait).ok()?);
                }
                let k = nearest_leg(self.route, [stop[0], stop[1]]);
                &self.route[k + 1..]
            }
            Via::Aside(off) => {
                // Aside (across the leg, or back along the route), and back after the wait.
                let aside = stop + off;
                let dur = leg_duration(off.norm(), self.accel0, self.scale, self.dt);
                segs.push(Segment::nonic(stop, aside, dur).ok()?);
                if wait > 0.0 {
                    segs.push(Segment::hold(aside, wait).ok()?);
                }
                segs.push(Segment::nonic(aside, stop, dur).ok()?);
                let k = nearest_leg(self.route, [stop[0], stop[1]]);
                &self.route[k + 1..]
            }
            Via::Reroute(points) => {
                if wait > 0.0 {
                    segs.push(Segment::hold(stop, wait).ok()?);
                }
                &points[1..]
            }
        };
        let mut from = stop;
        for q in rest {
            let to = Vector2::new(q[0], q[1]);
            let len = (to - from).norm();
            if len < 1e-3 {
                continue;
            }
            let dur = leg_duration(len, self.accel0, self.scale, self.dt);
            segs.push(Segment::nonic(from, to, dur).ok()?);
            from = to;
        }
        if segs.is_empty() {
            segs.push(Segment::hold(stop, 1.0).ok()?);
        }
        Trajectory::sequence(segs).ok()
    }

    /// The candidates' ways from the stop besides the route: the new route round the movers'
    /// swept region over the window from `now` ([`crate::reroute`]), then the escapes.
    fn alternatives(
        &self,
        jet: &Jet,
        stop: Option<&(Option<Segment>, Vector2<f64>)>,
        now: f64,
    ) -> Vec<Via> {
        let Some(stop) = stop else {
            return Vec::new();
        };
        let mut vias = Vec::new();
        let from = [stop.1[0], stop.1[1]];
        let goal = *self.route.last().expect("a route has a goal");
        let res = self.map.grid().resolution();
        // From a stop nearer the map than the inflation (a stop past a corner), the route
        // keeps what the stop has (the planned footprint is verified against the map anyway).
        let inflation = self
            .inflation
            .min(self.map.field().clearance(from) - res / 2.0);
        let keep = self.inflation + 2.0 * res;
        if inflation > 0.0
            && let Some(r) = swept_route(
                self.map,
                self.movers,
                now,
                self.horizon,
                from,
                goal,
                inflation,
                keep,
                "reroute",
            )
        {
            vias.push(Via::Reroute(r.points));
        }
        vias.extend(self.escapes(stop.1).into_iter().map(Via::Aside));
        // Moving: the stop itself swerves aside, across the velocity, at the linear region's
        // bound (a late person, whom stopping on the route cannot avoid).
        if let Some(seg) = &stop.0 {
            let v = jet.d[1];
            if v.norm() > 1e-3 {
                let left = Vector2::new(-v[1], v[0]) / v.norm();
                for d in SWERVES {
                    let aside = stop.1 + left * d;
                    if !self.segment_clear(stop.1, aside) {
                        continue;
                    }
                    if let Some(sw) =
                        stop_at(jet, aside, seg.duration() * 0.5, self.accel0, self.dt)
                    {
                        vias.push(Via::Swerve(sw, aside));
                    }
                }
                vias.extend(self.passes(jet));
                // The hard stop: on the route at the linear region's bound (timing factor
                // 1, not the timing's), and swerves aside of it.
                if let Some((hard, at)) = stop_segment(jet, self.accel0, self.dt)
                    && (at - stop.1).dot(&v) < 0.0
                {
                    for d in HARD_SWERVES {
                        let aside = at + left * d;
                        if d == 0.0 {
                            vias.push(Via::Swerve(hard.clone(), at));
                        } else if self.segment_clear(at, aside)
                            && let Some(sw) =
                                stop_at(jet, aside, hard.duration(), self.accel0, self.dt)
                        {
                            vias.push(Via::Swerve(sw, aside));
                        }
                    }
                }
            }
        }
        vias
    }

    /// The swerves that keep moving from `jet` ([`PASSES`]): for each offset `d` across the
    /// velocity and speed fraction `f`, a Bézier of degree [`STOP_DEGREE`] from the jet to
    /// the state `d` m aside of the route, moving along it at `f` times the speed (C⁴ at both
    /// ends), as short as the linear region's bound allows; then the stop from there at that
    /// bound, and back across to the route. Those whose straight steps keep the route's
    /// inflation from the map.
    fn passes(&self, jet: &Jet) -> Vec<Via> {
        let v = jet.d[1];
        let speed = v.norm();
        let mut out = Vec::new();
        if speed < FALLBACK_SPEED {
            return out;
        }
        let u = v / speed;
        let left = Vector2::new(-u[1], u[0]);
        let n = STOP_DEGREE as f64;
        let k = nearest_leg(self.route, [jet.d[0][0], jet.d[0][1]]);
        let (a, b) = (self.route[k], self.route[k + 1]);
        let (a, b) = (Vector2::new(a[0], a[1]), Vector2::new(b[0], b[1]));
        for &(d, f) in &PASSES {
            let mut tt = (4.0 * d.abs() / self.accel0).sqrt().max(0.4);
            let mut made = None;
            for _ in 0..12 {
                tt = (tt / self.dt - 1e-9).ceil() * self.dt;
                let end = jet.d[0] + u * (speed * tt * (1.0 + f) / 2.0) + left * d;
                let mut back = Jet::at_rest(end);
                back.d[1] = -u * (speed * f);
                let head = jet_points(jet, tt, n);
                let tail = jet_points(&back, tt, n);
                let mut pts = head.to_vec();
                pts.push(head[4] + (tail[4] - head[4]) / 3.0);
                pts.push(head[4] + (tail[4] - head[4]) * (2.0 / 3.0));
                pts.extend(tail.iter().rev());
                let Ok(seg) = Segment::bezier(pts, tt) else {
                    break;
                };
                let peak = (0..=50)
                    .map(|i| seg.eval(tt * i as f64 / 50.0).d[2].norm())
                    .fold(0.0, f64::max);
                if peak <= self.accel0 * 1.05 {
                    made = Some((seg, end));
                    break;
                }
                tt *= 1.2;
            }
            let Some((seg, end)) = made else { continue };
            let mut moving = seg.eval(seg.duration());
            for dk in moving.d.iter_mut().skip(2) {
                *dk = Vector2::zeros();
            }
            let Some((halt, aside)) = stop_segment(&moving, self.accel0, self.dt) else {
                continue;
            };
            // Back to the route: the foot of `aside` on the leg.
            let ab = b - a;
            let s = ((aside - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
            let foot = a + ab * s;
            if self.segment_clear(jet.d[0], end)
                && self.segment_clear(end, aside)
                && self.segment_clear(aside, foot)
            {
                out.push(Via::Pass(vec![seg, halt], aside, foot));
            }
        }
        out
    }

    /// The escapes from the stop `stop`, as offsets (m, world): [`DODGES`] across the leg it
    /// is on, then [`ESCAPES`] (angles from the leg's direction), those whose straight step
    /// keeps the route's inflation from the static map.
    fn escapes(&self, stop: Vector2<f64>) -> Vec<Vector2<f64>> {
        let k = nearest_leg(self.route, [stop[0], stop[1]]);
        let (a, b) = (self.route[k], self.route[k + 1]);
        let along = Vector2::new(b[0] - a[0], b[1] - a[1]);
        let len = along.norm();
        if len <= 0.0 {
            return Vec::new();
        }
        let u = along / len;
        let left = Vector2::new(-u[1], u[0]);
        let dodges = DODGES.iter().filter(|d| **d != 0.0).map(|d| left * *d);
        let more = ESCAPES.iter().map(|&(deg, dist)| {
            let (s, c) = deg.to_radians().sin_cos();
            (u * c + left * s) * dist
        });
        dodges
            .chain(more)
            .filter(|off| self.segment_clear(stop, stop + off))
            .collect()
    }

    /// Whether the straight segment `a b` keeps the route's inflation from the static map, or
    /// where `a` is nearer than that (a stop past a corner), `a`'s clearance (sampled every
    /// half cell, each sample with half the spacing more).
    fn segment_clear(&self, a: Vector2<f64>, b: Vector2<f64>) -> bool {
        let f = self.map.field();
        let step = self.map.grid().resolution() / 2.0;
        let n = ((b - a).norm() / step).ceil().max(1.0) as usize;
        let s = (b - a).norm() / n as f64;
        let need = self
            .inflation
            .min(f.clearance([a[0], a[1]]) - s / 2.0 - 1e-9);
        (0..=n).all(|k| {
            let p = a + (b - a) * (k as f64 / n as f64);
            f.clearance([p[0], p[1]]) >= need + s / 2.0
        })
    }

    /// One replan at the check of `t` (s), the measured state `qm`, `qdm`, the current plan
    /// `current` tracking `desired` (from its start, s) predicted at `worst` (m), or `short` of
    /// the goal: the candidates ([`WAITS`] on the route, then with a reroute, [`DODGES`],
    /// [`ESCAPES`] and [`SWERVES`]) screened on their desired path, the
    /// first [`MAX_PLANS`] that pass planned from the moving start and verified on their
    /// planned footprint. The record, and the plan to hand over one period on, if any.
    #[allow(clippy::too_many_arguments)]
    fn replan<const NX: usize, const NS: usize, const N: usize>(
        &self,
        current: &PlanReference<NX, NS, N>,
        current_desired: &(Trajectory, f64),
        t: f64,
        period: f64,
        qm: &SVector<f64, N>,
        qdm: &SVector<f64, N>,
        worst: f64,
        short: bool,
        caps: &mut Vec<Capsule>,
    ) -> Result<(Replan, Option<Next<NX, NS, N>>), NavError>
    where
        S: ShapeAcceleratedSystem<NX, NS, N>,
    {
        let clock = Instant::now();
        // The current plan's clearance to the map alone: a replan may not come nearer to it.
        let (current_map, _) = self.predict_parts(current, t, t, caps);
        // Planned for the hand-over, one check period on, from the measured state
        // moved on by the current plan meanwhile.
        let tp = t + period;
        let (then, now) = (current.at(tp), current.at(t));
        let q0 = qm + (then.q - now.q);
        let qd0 = qdm + (then.qd - now.qd);
        let jet = if short {
            let here = world_of(self.sys, qm);
            Jet::at_rest(Vector2::new(here[0], here[1]))
        } else {
            current_desired.0.eval(tp - current_desired.1)
        };
        let mut plans = 0;
        let mut best: Option<(f64, usize, f64, Next<NX, NS, N>)> = None;
        let stop = self.stop_of(&jet, current_desired, tp);
        let mut vias = vec![Via::Route];
        // The waits on the route first; only where none holds, the new route round the
        // movers' swept region and the escapes (a search on the swept map costs more).
        let mut v = 0;
        let mut w = 0;
        let mut done = false;
        while !done && plans < MAX_PLANS {
            if w == WAITS.len() {
                (v, w) = (v + 1, 0);
                if v == 1 {
                    vias.extend(self.alternatives(&jet, stop.as_ref(), t));
                }
                if v >= vias.len() {
                    break;
                }
            }
            let wait = WAITS[w];
            w += 1;
            let Some(stop) = &stop else { break };
            let Some(traj) = self.candidate(stop, wait, &vias[v]) else {
                continue;
            };
            if !self.screen(&traj, t, tp) {
                continue;
            }
            plans += 1;
            if let Some((c, next)) = self.attempt(&traj, &q0, &qd0, t, tp, current_map, caps)? {
                if best.as_ref().is_none_or(|b| c > b.2) {
                    best = Some((wait, v, c, next));
                }
                done = c >= self.margin;
            }
        }
        // No candidate passed the screen (a person who steps out late, already within the
        // screen's disc of every candidate's stop): the best of each way by the screen's
        // clearance, the best ways first, are planned and verified all the same.
        if plans == 0
            && jet.d[1].norm() >= FALLBACK_SPEED
            && let Some(stop) = &stop
        {
            if vias.len() == 1 {
                vias.extend(self.alternatives(&jet, Some(stop), t));
            }
            let mut ranked: Vec<(f64, usize, f64, Trajectory)> = Vec::new();
            for (v, via) in vias.iter().enumerate() {
                let mut top: Option<(f64, usize, f64, Trajectory)> = None;
                for wait in WAITS {
                    let Some(traj) = self.candidate(stop, wait, via) else {
                        continue;
                    };
                    let value = self.screen_value(&traj, t, tp);
                    if top.as_ref().is_none_or(|b| value > b.0) {
                        top = Some((value, v, wait, traj));
                    }
                }
                ranked.extend(top);
            }
            ranked.sort_by(|a, b| b.0.total_cmp(&a.0));
            for (_value, v, wait, traj) in ranked.into_iter().take(MAX_PLANS) {
                plans += 1;
                if let Some((c, next)) = self.attempt(&traj, &q0, &qd0, t, tp, current_map, caps)? {
                    if best.as_ref().is_none_or(|b| c > b.2) {
                        best = Some((wait, v, c, next));
                    }
                    if c >= self.margin {
                        break;
                    }
                }
            }
        }
        let took = clock.elapsed().as_secs_f64();
        // A candidate is used when it keeps the margin, or at least does better than
        // the plan it replaces (or the plan ended short).
        let accepted = best.filter(|b| b.2 >= self.margin || b.2 > worst || short);
        let via = accepted.as_ref().map(|b| &vias[b.1]);
        let (dodge, aside, reroute) = match (via, &stop) {
            (None, _) | (_, None) => (None, None, None),
            (Some(Via::Route), _) => (Some(0.0), None, None),
            (Some(Via::Aside(off)), Some(stop)) | (Some(Via::Swerve(_, off)), Some(stop)) => {
                let off = match via {
                    Some(Via::Swerve(_, aside)) => aside - stop.1,
                    _ => *off,
                };
                let k = nearest_leg(self.route, [stop.1[0], stop.1[1]]);
                let (a, b) = (self.route[k], self.route[k + 1]);
                let along = Vector2::new(b[0] - a[0], b[1] - a[1]).normalize();
                let across = along[0] * off[1] - along[1] * off[0];
                (Some(across), Some([off[0], off[1]]), None)
            }
            (Some(Via::Reroute(p)), _) => (Some(0.0), None, Some(p.clone())),
            (Some(Via::Pass(_, aside, back)), _) => {
                let off = aside - back;
                let k = nearest_leg(self.route, [back[0], back[1]]);
                let (a, b) = (self.route[k], self.route[k + 1]);
                let along = Vector2::new(b[0] - a[0], b[1] - a[1]).normalize();
                let across = along[0] * off[1] - along[1] * off[0];
                (Some(across), Some([off[0], off[1]]), None)
            }
        };
        let record = Replan {
            t,
            predicted: worst,
            wait: accepted.as_ref().map(|b| b.0),
            dodge,
            aside,
            reroute,
            swerve: matches!(via, Some(Via::Swerve(..) | Via::Pass(..))),
            clearance: accepted.as_ref().map(|b| b.2),
            plans,
            time_s: took,
        };
        Ok((record, accepted.map(|b| b.3)))
    }

    /// The shape plan of the candidate `traj` from the moving start `q0`, `qd0` at the
    /// hand-over `tp` (s), verified on its planned footprint against the map and the movers
    /// predicted at `t`: its predicted clearance and the plan to hand over, or `None` where
    /// it fails to plan, is infeasible or comes nearer the map than the margin or than the
    /// current plan does (`current_map`, m).
    #[allow(clippy::too_many_arguments)]
    fn attempt<const NX: usize, const NS: usize, const N: usize>(
        &self,
        traj: &Trajectory,
        q0: &SVector<f64, N>,
        qd0: &SVector<f64, N>,
        t: f64,
        tp: f64,
        current_map: f64,
        caps: &mut Vec<Capsule>,
    ) -> Result<Option<(f64, Next<NX, NS, N>)>, NavError>
    where
        S: ShapeAcceleratedSystem<NX, NS, N>,
    {
        let made = Start::new(
            0.0,
            traj.duration(),
            q0.as_slice().to_vec(),
            qd0.as_slice().to_vec(),
        )
        .and_then(|s| s.with_blend(BLEND))
        .and_then(|s| {
            s.with_kind(BlendKind::Responsive {
                shape_blend: SHAPE_BLEND,
            })
        })
        .and_then(|s| {
            shapeplan_planner::plan(self.sys, traj, &self.request.clone().with_start(Some(s)))
        });
        let Ok(p) = made else { return Ok(None) };
        if !p.feasible {
            return Ok(None);
        }
        let v0x = SVector::<f64, NX>::from_fn(|i, _| qd0[i]);
        let r = match PlanReference::from_plan_moving(&p, &v0x) {
            Ok(r) => r.starting_at(tp),
            Err(e) => return Err(ProblemError::from(e).into()),
        };
        let (cs, cm) = self.predict_parts(&r, t, tp, caps);
        // Not nearer the map than the margin, or than the current plan comes.
        if cs < self.margin.min(current_map) {
            return Ok(None);
        }
        Ok(Some((
            cs.min(cm),
            Next {
                reference: r,
                desired: traj.clone(),
                start: tp,
            },
        )))
    }

    /// Whether the desired path of `traj` (from `from` s of the run), as a disc of the
    /// planned footprint's reach, keeps the margin from the movers predicted at `now`.
    fn screen(&self, traj: &Trajectory, now: f64, from: f64) -> bool {
        self.screen_value(traj, now, from) >= self.margin
    }

    /// The least predicted clearance of `traj`'s desired path (from `from` s of the run), as a
    /// disc of the planned footprint's reach, to the movers predicted at `now`, m.
    fn screen_value(&self, traj: &Trajectory, now: f64, from: f64) -> f64 {
        let steps = (self.horizon.min(traj.duration()) / PREDICTION_STEP).ceil() as usize;
        let mut least = f64::INFINITY;
        for j in 0..=steps {
            let tau = j as f64 * PREDICTION_STEP;
            let d = traj.position(tau);
            for m in self.movers {
                let c = m.predicted(now, from + tau);
                least = least.min((d[0] - c[0]).hypot(d[1] - c[1]) - self.reach - m.radius);
            }
        }
        least
    }
}

/// Degree of the stop's Bézier.
const STOP_DEGREE: usize = 11;

/// The stop from `jet`: a Bézier of degree [`STOP_DEGREE`] whose first five control points
/// give the jet's position and derivatives 1–4 at its start and whose last seven are the stop
/// (at rest there, derivatives 1–4 zero), the stop `|v| T / n` past the fifth point along the
/// velocity; its duration (a multiple of `dt`, at least 0.5 s) grows by 20 % until its
/// sampled acceleration keeps `accel` (at most 12 times). The segment and the stop.
fn stop_segment(jet: &Jet, accel: f64, dt: f64) -> Option<(Segment, Vector2<f64>)> {
    let n = STOP_DEGREE as f64;
    let speed = jet.d[1].norm();
    let mut t = (2.602 * speed / accel).max(0.5);
    let mut last = None;
    for _ in 0..12 {
        let tt = (t / dt - 1e-9).ceil() * dt;
        let [p0, p1, p2, p3, p4] = jet_points(jet, tt, n);
        let dir = if speed > 1e-9 {
            jet.d[1] / speed
        } else {
            Vector2::zeros()
        };
        // Past the fifth point by one more step at the start's speed, along the velocity.
        let along = (p4 - p0).dot(&dir).max(0.0) + speed * tt / n;
        let stop = p0 + dir * along;
        let mut pts = vec![p0, p1, p2, p3, p4];
        pts.extend(std::iter::repeat_n(stop, STOP_DEGREE - 4));
        let seg = Segment::bezier(pts, tt).ok()?;
        let peak = (0..=50)
            .map(|i| seg.eval(tt * i as f64 / 50.0).d[2].norm())
            .fold(0.0, f64::max);
        let ok = peak <= accel * 1.05;
        // Where no length keeps the bound (a start of large jerk, whose share of the
        // acceleration grows with the length), the try of least peak, not the longest.
        if last
            .as_ref()
            .is_none_or(|l: &(f64, Segment, Vector2<f64>)| peak < l.0)
            || ok
        {
            last = Some((peak, seg, stop));
        }
        if ok {
            break;
        }
        t = tt * 1.2;
    }
    last.map(|(_, seg, stop)| (seg, stop))
}

/// Where the segment of `desired` at `t` s ends, if the motion is at rest there (a corner
/// of a route of rest-to-rest legs), and the time left to it, s.
fn rest_ahead(desired: &Trajectory, t: f64) -> Option<(Vector2<f64>, f64)> {
    let segs = desired.segments();
    let total: f64 = segs.iter().map(Segment::duration).sum();
    let mut end = desired.duration() - total;
    for seg in segs {
        end += seg.duration();
        if end > t + 1e-9 {
            let last = seg.eval(seg.duration());
            let at_rest = (1..=4).all(|k| last.d[k].norm() < 1e-9);
            return at_rest.then_some((last.d[0], end - t));
        }
    }
    None
}

/// The stop from `jet` at `to`: a Bézier of degree [`STOP_DEGREE`] whose first five control
/// points give the jet and whose last seven are `to`, of at least `least` s (a multiple of
/// `dt`), lengthened by 20 % until its sampled acceleration keeps `accel` (at most 12 times;
/// `None` if it never does).
fn stop_at(jet: &Jet, to: Vector2<f64>, least: f64, accel: f64, dt: f64) -> Option<Segment> {
    let n = STOP_DEGREE as f64;
    let mut t = least.max(dt);
    for _ in 0..12 {
        let tt = (t / dt - 1e-9).ceil() * dt;
        let pts = jet_points(jet, tt, n);
        let mut all = pts.to_vec();
        all.extend(std::iter::repeat_n(to, STOP_DEGREE - 4));
        let seg = Segment::bezier(all, tt).ok()?;
        let peak = (0..=50)
            .map(|i| seg.eval(tt * i as f64 / 50.0).d[2].norm())
            .fold(0.0, f64::max);
        if peak <= accel * 1.05 {
            return Some(seg);
        }
        t = tt * 1.2;
    }
    None
}

/// The first five control points of a Bézier of degree `n` and duration `tt` that start with
/// `jet` (position and derivatives 1–4).
fn jet_points(jet: &Jet, tt: f64, n: f64) -> [Vector2<f64>; 5] {
    let p0 = jet.d[0];
    let p1 = p0 + jet.d[1] * (tt / n);
    let p2 = p1 * 2.0 - p0 + jet.d[2] * (tt * tt / (n * (n - 1.0)));
    let p3 = p2 * 3.0 - p1 * 3.0 + p0 + jet.d[3] * (tt.powi(3) / (n * (n - 1.0) * (n - 2.0)));
    let p4 = p3 * 4.0 - p2 * 6.0 + p1 * 4.0 - p0
        + jet.d[4] * (tt.powi(4) / (n * (n - 1.0) * (n - 2.0) * (n - 3.0)));
    [p0, p1, p2, p3, p4]
}

/// The index of the route's leg nearest to `p`.
fn nearest_leg(route: &[[f64; 2]], p: [f64; 2]) -> usize {
    let mut best = (f64::INFINITY, 0);
    for (k, w) in route.windows(2).enumerate() {
        let d = crate::movers::segment_distance(w[0], w[1], p);
        if d < best.0 - 1e-9 {
            best = (d, k);
        }
    }
    best.1
}

impl SystemVisitor for DriveOn<'_> {
    type Output = Result<Out, NavError>;
    fn visit<S, const NX: usize, const NS: usize, const N: usize>(self, sys: &S) -> Self::Output
    where
        S: ShapeAcceleratedSystem<NX, NS, N>,
    {
        let file = self.file;
        if NX != 2 {
            return Err(NavError::Planar {
                file: file.into(),
                system: sys.name().into(),
            });
        }
        let n = self.navigated;
        let planned = &n.planned;
        let plan = &planned.plan;
        let desired = &planned.desired;
        let first = PlanReference::<NX, NS, N>::from_plan(plan).map_err(ProblemError::from)?;
        let setup = &self.problem.simulation;
        setup.mismatch.validate().map_err(ProblemError::from)?;
        let plant = setup.mismatch.plant(sys).map_err(ProblemError::from)?;
        let mut settings = setup.settings.clone();
        settings.replan = None;
        settings.control.contributions = planned.request.contributions().clone();
        settings.validate().map_err(ProblemError::from)?;
        let duration = desired.duration() + self.avoid.max_delay;
        let dt = planned.request.dt();
        self.problem
            .limits
            .check_simulation(&settings, duration, dt)?;
        let (settings, rate) = shapeplan_sim::stability::resolve_rate(sys, &settings)
            .map_err(|e| shapeplan_problem::run::control_rate_error(e, &settings))?;
        let control_hz = settings.control.control_hz;
        let ratio = control_hz / self.avoid.check_hz;
        if (ratio - ratio.round()).abs() > 1e-9 * ratio || ratio.round() < 1.0 {
            return Err(crate::MapError::new(
                crate::ErrorKind::Invalid,
                file,
                "avoidance.check_hz",
                format!(
                    "the control rate ({control_hz} Hz) must be a whole multiple of it, got {}",
                    self.avoid.check_hz
                ),
            )
            .into());
        }
        let every = ratio.round() as usize;
        let period = every as f64 / control_hz;
        let look = sys.appearance();
        // The planned footprint's reach from the desired position, over the first plan.
        let mut caps = Vec::new();
        let mut reach = 0.0_f64;
        for k in 0..plan.t.len() {
            let q = first.at(plan.t[k]).q;
            footprint_into(sys, &look, &q, &mut caps);
            let d = desired.position(plan.t[k]);
            for c in &caps {
                reach = reach.max(c.reach_from([d[0], d[1]]));
            }
        }
        let rp = Replanner {
            sys,
            look: look.clone(),
            map: self.map,
            movers: self.movers,
            route: &n.route.points,
            margin: n.margin,
            horizon: self.avoid.horizon,
            accel: n.acceleration / (n.scale * n.scale),
            accel0: n.acceleration,
            scale: n.scale,
            dt,
            reach,
            inflation: n.route.inflation,
            request: planned.request.clone().with_allow_nonlinear(true),
        };
        if let Some(t) = self.replan_at {
            let r = first.at(t);
            let worst = rp.predict(&first, t, t, &mut caps);
            let (record, _) = rp.replan(
                &first,
                &(desired.clone(), 0.0),
                t,
                period,
                &r.q,
                &r.qd,
                worst,
                false,
                &mut caps,
            )?;
            return Ok(Out::Replanned(record));
        }
        let mut current = first.clone();
        // The desired motion the current plan tracks and when it started, s.
        let mut current_desired = (desired.clone(), 0.0_f64);
        let mut pending: Option<(usize, Next<NX, NS, N>)> = None;
        let mut replans = Vec::new();
        let mut error: Option<NavError> = None;
        let goal = *n.route.points.last().expect("a route has a goal");
        let tolerance = self.avoid.goal_tolerance;
        let run = shapeplan_sim::simulate_driven(
            &plant,
            sys,
            duration,
            &first.at(0.0),
            &setup.plant,
            &settings,
            |k, t, qm, qdm| {
                if let Some((from, _)) = &pending
                    && k >= *from
                    && let Some((_, next)) = pending.take()
                {
                    current = next.reference;
                    current_desired = (next.desired, next.start);
                }
                if !(self.avoid.replan && k % every == 0 && pending.is_none() && error.is_none()) {
                    return current.at(t);
                }
                let worst = rp.predict(&current, t, t, &mut caps);
                // A motion that ended short of the goal (a plan from a moving start that did
                // not converge onto its end) is replanned from where the robot stands.
                let here = world_of(sys, qm);
                let end = current_desired.1 + current_desired.0.duration();
                let short =
                    t > end + 1.0 && (here[0] - goal[0]).hypot(here[1] - goal[1]) > tolerance;
                if worst >= rp.margin && !short {
                    return current.at(t);
                }
                let (record, next) = match rp.replan(
                    &current,
                    &current_desired,
                    t,
                    period,
                    qm,
                    qdm,
                    worst,
                    short,
                    &mut caps,
                ) {
                    Ok(x) => x,
                    Err(e) => {
                        error = Some(e);
                        return current.at(t);
                    }
                };
                replans.push(record);
                if let Some(next) = next {
                    pending = Some((k + every, next));
                }
                current.at(t)
            },
        )
        .map_err(|e| shapeplan_problem::run::control_rate_error(e, &settings))?;
        if let Some(e) = error {
            return Err(e);
        }
        let mut static_clearance = Vec::with_capacity(run.samples.len());
        let mut mover_clearance = Vec::with_capacity(run.samples.len());
        let mut time_to_goal = None;
        for s in &run.samples {
            footprint_into(&plant, &look, &s.q, &mut caps);
            static_clearance.push(self.map.footprint_clearance(&caps));
            mover_clearance.push(clearance_at(&caps, self.movers, s.t));
            if time_to_goal.is_none()
                && (s.world[0] - goal[0]).hypot(s.world[1.min(NX - 1)] - goal[1])
                    <= self.avoid.goal_tolerance
            {
                time_to_goal = Some(s.t);
            }
        }
        let world_first = |t: f64| {
            let q = first.at(t).q;
            let (px, ps) = (
                SVector::<f64, NX>::from_fn(|i, _| q[i]),
                SVector::<f64, NS>::from_fn(|i, _| q[NX + i]),
            );
            sys.world_position(&px, &ps)
        };
        let info = info_of(sys, self.problem.system.preset_name().to_string());
        let mut simulated = Simulated::from_run(
            info,
            desired,
            PlanSummary::of(plan, desired.duration()),
            &run,
            Some(&world_first),
        );
        simulated.rate = rate;
        let margin = n.margin;
        // The ball: a capsule of one point at the world position.
        let q0 = first.at(0.0).q;
        footprint_into(sys, &look, &q0, &mut caps);
        let w0 = world_first(0.0);
        let inner_radius = caps
            .iter()
            .filter(|c| {
                let d = |p: [f64; 2]| (p[0] - w0[0]).hypot(p[1] - w0[1.min(NX - 1)]);
                d(c.a) < 1e-6 && d(c.b) < 1e-6
            })
            .map(|c| c.radius)
            .fold(0.0, f64::max);
        Ok(Out::Driven(Box::new(Driven {
            navigated: self.navigated.clone(),
            simulated,
            static_clearance,
            mover_clearance,
            replans,
            time_to_goal,
            margin,
            inner_radius,
        })))
    }
}
