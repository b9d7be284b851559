//! Navigation end to end (docs/navigation.md): the route ([`mod@crate::search`]) for the
//! footprint at rest plus the margin, the desired trajectory along it ([`crate::smooth`]), and
//! the fastest timing for which the shape plan stays inside the linear region and the planned
//! footprint, leaning bodies and raised arms included ([`mod@crate::footprint`]), clears the map
//! by the margin at every sample.
//!
//! The timing is one factor `λ` on every leg's duration (accelerations scale by `1/λ²`, and
//! with them the lean). From `λ = 1` (the acceleration bound of the linear region, by the
//! steady lean) it steps down by [`STEP`] while the plan holds, or up while it does not, then
//! bisects the bracket to [`TOLERANCE`]: the result holds, and the bracket's other end, at
//! most that much faster, does not. A [`SystemVisitor`], so it runs on every system.

use crate::error::{ErrorKind, MapError};
use crate::footprint::{Capsule, footprint_into, radius_at_rest};
use crate::map::Map;
use crate::search::Route;
use crate::smooth::{acceleration_bound, desired_in};
use nalgebra::SVector;
use serde::Deserialize;
use shapeplan_core::ShapeAcceleratedSystem;
use shapeplan_planner::PlanError;
use shapeplan_problem::{Planned, Problem, ProblemError, SystemVisitor, TrajectorySpec, info_of};
// The registry's visit of a choice (a trait: the choice is a type below the systems).
use shapeplan_problem::Visit as _;
use thiserror::Error;

/// The factor of each step of the bracketing search, down or up.
pub const STEP: f64 = 1.25;
/// The bisection stops when the bracket's ends are this close (ratio − 1): 1 %.
pub const TOLERANCE: f64 = 0.01;
/// The slowest timing tried, as a factor on the linear region's durations.
pub const MAX_SCALE: f64 = 16.0;
/// The fastest timing tried.
pub const MIN_SCALE: f64 = 1.0 / 16.0;
/// The default margin, m.
pub const DEFAULT_MARGIN: f64 = 0.05;

/// The `[navigation]` table: where from, where to, and the clearance to keep.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Navigation {
    /// Start, world x, y (m); the robot is at rest there. On a line map one number, x
    /// (read as `[x, 0]`, crate::line).
    #[serde(deserialize_with = "crate::line::point")]
    pub start: [f64; 2],
    /// Goal, world x, y (m); on a line map one number, x. A surveillance loop
    /// ([`Task::Surveillance`]) ends at its start, which a file without a goal takes as it.
    #[serde(
        default = "crate::task::unset",
        deserialize_with = "crate::line::point"
    )]
    pub goal: [f64; 2],
    /// Clearance every part of the robot keeps from the obstacles, m. Default
    /// [`DEFAULT_MARGIN`].
    #[serde(default = "default_margin")]
    pub margin: f64,
    /// Points visited in order, each at rest, between the start and the goal, or round the
    /// surveillance loop (crate::task). Default none.
    #[serde(default, deserialize_with = "crate::line::points")]
    pub waypoints: Vec<[f64; 2]>,
    /// The task: to the goal ([`Task::Goto`], the default) or a surveillance loop.
    #[serde(default)]
    pub task: Task,
    /// How many times a surveillance loop goes round (default 1, at most
    /// [`crate::task::MAX_LOOPS`]).
    #[serde(default = "crate::task::one_loop")]
    pub loops: usize,
}

pub use crate::task::Task;

impl Navigation {
    /// From `start` to `goal`, the default margin, no waypoints.
    pub fn new(start: [f64; 2], goal: [f64; 2]) -> Self {
        Self {
            start,
            goal,
            margin: DEFAULT_MARGIN,
            waypoints: Vec::new(),
            task: Task::Goto,
            loops: 1,
        }
    }
}

fn default_margin() -> f64 {
    DEFAULT_MARGIN
}

/// Why a navigation failed.
#[derive(Debug, Error)]
pub enum NavError {
    /// The map, the start or the goal, or the route: typed, by file and field.
    #[error(transparent)]
    Map(#[from] MapError),
    /// The problem around it (system, planner settings) or its planning.
    #[error(transparent)]
    Problem(#[from] ProblemError),
    /// A system whose position is one coordinate on a 2D map.
    #[error(
        "{file}: map: {system} moves along a line (n_x = 1); a 2D map needs a system with x and y \
         (a planar system navigates a line map: [map] line = {{ bounds = [x0, x1], walls = [[a, b]] }})"
    )]
    Planar {
        /// The scenario or map file.
        file: String,
        /// The system's name.
        system: String,
    },
    /// A system that moves in x and y on a line map.
    #[error(
        "{file}: map.line: {system} moves in x and y (n_x = 2); a line map is for a system \
         that moves along a line (n_x = 1): give it a 2D map ([map] bounds, resolution, shapes)"
    )]
    LineMap {
        /// The scenario or map file.
        file: String,
        /// The system's name.
        system: String,
    },
    /// No timing up to [`MAX_SCALE`] times the linear region's durations holds.
    #[error(
        "{file}: navigation: no timing holds up to {MAX_SCALE} times the linear region's durations; \
         at the slowest: {last}"
    )]
    NoTiming {
        /// The scenario or map file.
        file: String,
        /// What failed at the slowest timing tried.
        last: String,
    },
}

/// The outcome of one timing.
#[derive(Clone, Debug, PartialEq)]
pub enum Verdict {
    /// The plan is feasible and the footprint clears the map by the margin; its least
    /// clearance, m.
    Holds(f64),
    /// The planner refused the initial plan or marked the plan infeasible (linear region,
    /// floor contact): why.
    Infeasible(String),
    /// The planned footprint comes nearer than the margin: its least clearance, m, and when, s.
    Collides(f64, f64),
}

impl Verdict {
    /// Whether the timing holds.
    pub fn holds(&self) -> bool {
        matches!(self, Verdict::Holds(_))
    }
}

impl std::fmt::Display for Verdict {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Verdict::Holds(c) => write!(f, "holds (least clearance {c:.3} m)"),
            Verdict::Infeasible(why) => write!(f, "infeasible: {why}"),
            Verdict::Collides(c, t) => {
                write!(
                    f,
                    "the footprint comes to {c:.3} m of an obstacle at t = {t:.2} s"
                )
            }
        }
    }
}

/// One timing tried.
#[derive(Clone, Debug, PartialEq)]
pub struct Try {
    /// The factor on the linear region's durations.
    pub scale: f64,
    /// The desired trajectory's duration, s.
    pub duration: f64,
    /// How it went.
    pub verdict: Verdict,
    /// Where the planned footprint came nearest the map, when it came nearer than the margin
    /// ([`Verdict::Collides`]): what the repair tightens the route around.
    pub touch: Option<Touch>,
}

/// Where a plan's footprint came nearest the map.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Touch {
    /// When, s.
    pub t: f64,
    /// The planned ground position then, world x, y (m; y = 0 on a line).
    pub planned: [f64; 2],
    /// The desired position then.
    pub desired: [f64; 2],
    /// The footprint's clearance then, m.
    pub clearance: f64,
    /// The ground body's own clearance then (the ball, the wheel, the cart), m: above
    /// `clearance` when what touched was another part (the leaning body, an arm).
    pub ground_clearance: f64,
}

impl Touch {
    /// Whether the part that came nearest was not the ground body (the ball, the wheel, the
    /// cart) but one above it: the leaning body, an arm.
    pub fn by_body(&self) -> bool {
        self.ground_clearance > self.clearance
    }
}

/// What the repair did (docs/navigation.md, "Repair"): whether the timing was set by the
/// planned footprint touching (a faster timing came nearer than the margin: the motion was
/// *retimed*, passed more slowly), and each re-route tried with the route tightened where it
/// touched.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Repair {
    /// The touch of the fastest timing refused for it, next to the first route's timing (none:
    /// the first timing was set by the linear region, and nothing was repaired).
    pub retimed: Option<Touch>,
    /// The first route's motion's duration, s (the navigation's, unless a re-route was used).
    pub first_duration: f64,
    /// The re-routes tried, in order.
    pub reroutes: Vec<Reroute>,
}

impl Repair {
    /// Whether a re-route's motion was used instead of the first route's.
    pub fn rerouted(&self) -> bool {
        self.reroutes.iter().any(|r| r.used)
    }
}

/// One re-route of the repair.
#[derive(Clone, Debug, PartialEq)]
pub struct Reroute {
    /// The regions kept clearer, every one in effect (each round adds one).
    pub tighten: Vec<crate::search::Tighten>,
    /// What came of it: `"used"`, `"slower"`, `"same route"`, or why no route or timing held.
    pub outcome: String,
    /// Its motion's duration, s, when a timing held.
    pub duration: Option<f64>,
    /// Whether its motion is the navigation's.
    pub used: bool,
}

/// Re-routes the repair tries at most, each tightening one more region.
pub const MAX_REROUTES: usize = 3;

/// A navigation: the route, the timing found, its plan and the footprint's clearance along it.
#[derive(Clone, Debug)]
pub struct Navigated {
    /// The route searched.
    pub route: Route,
    /// The footprint's radius at rest about the ground reference, m.
    pub radius: f64,
    /// The margin kept, m.
    pub margin: f64,
    /// The acceleration bound the durations start from, m/s².
    pub acceleration: f64,
    /// The fastest timing that holds (a factor on the durations at `acceleration`).
    pub scale: f64,
    /// The desired trajectory at that timing, as a scenario would write it.
    pub trajectory: TrajectorySpec,
    /// The plan at that timing.
    pub planned: Planned,
    /// The planned footprint's clearance at each plan sample, m (the plan's `t`).
    pub clearance: Vec<f64>,
    /// The clearance of the ground body's parts alone (the ball, the wheel, the cart) at each
    /// plan sample, m: what the clearance would be if the leaning body and the arms were
    /// ignored (clearance.csv's `ground_clearance_m`).
    pub ground_clearance: Vec<f64>,
    /// Every timing tried, in order (of the route used).
    pub tries: Vec<Try>,
    /// What the repair did ([`Repair`]).
    pub repair: Repair,
    /// The `[navigation]` table navigated: the task, its stops and rounds, the margin.
    pub navigation: Navigation,
}

impl Navigated {
    /// The least clearance of the planned footprint, m.
    pub fn min_clearance(&self) -> f64 {
        self.clearance.iter().copied().fold(f64::INFINITY, f64::min)
    }
}

/// Which parts of the robot a navigation keeps clear of the map.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Parts {
    /// Every body ([`mod@crate::footprint`]): the ground body, the leaning body, the arms.
    /// What [`navigate`] does.
    #[default]
    Every,
    /// The ground body alone (the ball, the wheel, the cart) for the timing and the repair,
    /// the route still searched for the whole footprint at rest: a navigation that ignores
    /// what the leaning body (and what it carries, the arms) sweeps as the robot moves, the
    /// comparison that shows what the lean costs (docs/navigation.md, "Lean-aware"). Its
    /// [`Navigated::clearance`] is still every part's, so what it would touch is seen.
    Ground,
}

/// Navigates `problem`'s system on `map` as `nav` asks; `problem.trajectory` is replaced by the
/// route's and the rest of the problem (system, planner settings, limits) is used as is.
/// `file` names the scenario or map file in errors.
pub fn navigate(
    problem: &Problem,
    map: &Map,
    nav: &Navigation,
    file: &str,
) -> Result<Navigated, NavError> {
    navigate_parts(problem, map, nav, file, Parts::Every)
}

/// [`navigate`] keeping `parts` of the robot clear of the map ([`Parts::Every`]: the
/// navigation; [`Parts::Ground`]: the ball alone, for comparison).
pub fn navigate_parts(
    problem: &Problem,
    map: &Map,
    nav: &Navigation,
    file: &str,
    parts: Parts,
) -> Result<Navigated, NavError> {
    if !(nav.margin.is_finite() && nav.margin >= 0.0) {
        return Err(MapError::new(
            ErrorKind::Invalid,
            file,
            "navigation.margin",
            format!("{} must be a finite length ≥ 0 (m)", nav.margin),
        )
        .into());
    }
    let done = |tight: &[crate::search::Tighten]| -> Result<Navigated, NavError> {
        match visit(problem, map, nav, file, None, tight, parts)? {
            Out::Done(n) => Ok(*n),
            Out::Tried(_) => unreachable!("a search returns its navigation"),
        }
    };
    let mut best = done(&[])?;
    let mut repair = Repair {
        retimed: limiting_touch(&best),
        first_duration: best.planned.desired.duration(),
        reroutes: Vec::new(),
    };
    // Repair: while the timing is set by a touch, keep the route clearer around it (the
    // deficit and a cell more, over the footprint's reach there) and search and time again;
    // a faster motion is used.
    let mut tight = Vec::new();
    let mut touch = repair.retimed;
    let mut route = best.route.clone();
    while let Some(at) = touch {
        if repair.reroutes.len() >= MAX_REROUTES {
            break;
        }
        let off = (at.planned[0] - at.desired[0]).hypot(at.planned[1] - at.desired[1]);
        let extra = nav.margin - at.clearance + map.grid().resolution();
        tight.push(crate::search::Tighten {
            at: at.planned,
            radius: best.route.inflation + off + extra,
            extra,
        });
        touch = None;
        let (outcome, duration, used) = match done(&tight) {
            Err(e) => (e.to_string(), None, false),
            Ok(n) if n.route.points == route.points => (
                "same route".to_string(),
                Some(n.planned.desired.duration()),
                false,
            ),
            Ok(n) => {
                route = n.route.clone();
                let d = n.planned.desired.duration();
                touch = limiting_touch(&n);
                if d < best.planned.desired.duration() {
                    best = n;
                    ("used".to_string(), Some(d), true)
                } else {
                    ("slower".to_string(), Some(d), false)
                }
            }
        };
        if used {
            for r in &mut repair.reroutes {
                r.used = false;
            }
        }
        repair.reroutes.push(Reroute {
            tighten: tight.clone(),
            outcome,
            duration,
            used,
        });
    }
    best.repair = repair;
    Ok(best)
}

/// The touch that set `n`'s timing: that of the fastest timing refused, next to the one
/// found, when it was refused for the footprint coming nearer than the margin.
fn limiting_touch(n: &Navigated) -> Option<Touch> {
    n.tries
        .iter()
        .filter(|t| t.scale < n.scale)
        .max_by(|a, b| a.scale.total_cmp(&b.scale))
        .and_then(|t| t.touch)
}

/// One timing of a navigation, `scale` times the linear region's durations: for tests and
/// for reporting what a faster timing would do. The route is searched as [`navigate`] does.
pub fn try_timing(
    problem: &Problem,
    map: &Map,
    nav: &Navigation,
    file: &str,
    scale: f64,
) -> Result<Try, NavError> {
    match visit(problem, map, nav, file, Some(scale), &[], Parts::Every)? {
        Out::Tried(t) => Ok(t),
        Out::Done(_) => unreachable!("one timing returns its try"),
    }
}

/// [`NavigateOn`] on the problem's system: the search and every timing (`scale: None`), or the
/// one timing `scale`.
fn visit(
    problem: &Problem,
    map: &Map,
    nav: &Navigation,
    file: &str,
    scale: Option<f64>,
    tight: &[crate::search::Tighten],
    parts: Parts,
) -> Result<Out, NavError> {
    problem
        .system
        .visit(NavigateOn {
            problem,
            map,
            nav,
            file,
            scale,
            tight,
            parts,
        })
        .map_err(ProblemError::from)?
}

/// What the visitor returns: a navigation, or the one timing it was asked to try.
enum Out {
    Done(Box<Navigated>),
    Tried(Try),
}

/// A timing's plan and its footprint clearance, of every part and of the ground body's, when
/// the planner made one.
type Made = Option<(Planned, (Vec<f64>, Vec<f64>))>;

struct NavigateOn<'a> {
    problem: &'a Problem,
    map: &'a Map,
    nav: &'a Navigation,
    file: &'a str,
    /// Only this timing (no search).
    scale: Option<f64>,
    /// The regions the route keeps clearer (the repair's re-route).
    tight: &'a [crate::search::Tighten],
    /// The parts kept clear.
    parts: Parts,
}

/// The planned footprint's clearance at every sample of `planned`, m: of every part (the
/// footprint's), and of the ground body's parts alone (the ball, the wheel, the cart: the
/// first body, the ground reference; [`Navigated::ground_clearance`]).
fn clearance_along<S, const NX: usize, const NS: usize, const N: usize>(
    sys: &S,
    map: &Map,
    planned: &Planned,
) -> (Vec<f64>, Vec<f64>)
where
    S: ShapeAcceleratedSystem<NX, NS, N>,
{
    let look = sys.appearance();
    let plan = &planned.plan;
    let mut caps: Vec<Capsule> = Vec::new();
    (0..plan.t.len())
        .map(|k| {
            let mut q = SVector::<f64, N>::zeros();
            for i in 0..NX {
                q[i] = plan.qx[(k, i)];
            }
            for i in 0..NS {
                q[NX + i] = plan.qs[0][(k, i)];
            }
            footprint_into(sys, &look, &q, &mut caps);
            // The capsules are in the appearance's order (one per visual).
            let (mut all, mut ground) = (f64::INFINITY, f64::INFINITY);
            for (cap, v) in caps.iter().zip(&look.visuals) {
                let c = map.capsule_clearance(cap);
                all = all.min(c);
                if v.body == 0 {
                    ground = ground.min(c);
                }
            }
            (all, ground)
        })
        .unzip()
}

/// The touch at sample `k` of `planned`, of clearance `clearance` (the ground body's
/// `ground`).
fn touch_at(planned: &Planned, k: usize, clearance: f64, ground: f64) -> Touch {
    let plan = &planned.plan;
    let xy = |m: &nalgebra::DMatrix<f64>| {
        let y = if m.ncols() > 1 { m[(k, 1)] } else { 0.0 };
        [m[(k, 0)], y]
    };
    Touch {
        t: plan.t.get(k).copied().unwrap_or(0.0),
        planned: xy(&plan.world),
        desired: xy(&plan.world_desired),
        clearance,
        ground_clearance: ground,
    }
}

impl SystemVisitor for NavigateOn<'_> {
    type Output = Result<Out, NavError>;
    fn visit<S, const NX: usize, const NS: usize, const N: usize>(self, sys: &S) -> Self::Output
    where
        S: ShapeAcceleratedSystem<NX, NS, N>,
    {
        let file = self.file;
        match (NX, self.map.line().is_some()) {
            (1, false) => {
                return Err(NavError::Planar {
                    file: file.into(),
                    system: sys.name().into(),
                });
            }
            (2, true) => {
                return Err(NavError::LineMap {
                    file: file.into(),
                    system: sys.name().into(),
                });
            }
            _ => {}
        }
        let radius = radius_at_rest(sys);
        let parts = self.parts;
        let margin = self.nav.margin;
        // The route keeps the footprint at rest clear by the margin as measured (the map's
        // slack over the true distance).
        let route = crate::task::route_tightened(
            self.map,
            self.nav,
            radius + margin + self.map.slack(),
            self.tight,
            file,
        )?;
        let accel = acceleration_bound(self.problem.planner.limits().body_deg);
        let dt = self.problem.planner.dt();
        let info = info_of(sys, self.problem.system.preset_name().to_string());
        let shapes = info.shapes();
        let mut tries = Vec::new();
        // Plans one timing: its verdict, and the plan and clearance when it was made.
        let mut attempt = |scale: f64| -> Result<(bool, Made), NavError> {
            let spec = desired_in(&route, accel, scale, dt, NX);
            let traj = spec
                .build(&self.problem.limits)
                .map_err(ProblemError::from)?;
            let request = self.problem.request_for(&shapes, traj.duration())?;
            self.problem
                .limits
                .check_samples(traj.duration(), request.dt())
                .map_err(ProblemError::from)?;
            let duration = traj.duration();
            let mut touch = None;
            let (verdict, made) =
                match shapeplan_planner::plan(sys, &traj, &request) {
                    Err(e @ PlanError::OutsideLinearRegion { .. }) => {
                        (Verdict::Infeasible(e.to_string()), None)
                    }
                    Err(e) => return Err(ProblemError::from(e).into()),
                    Ok(plan) => {
                        let planned = Planned {
                            system: info.clone(),
                            request,
                            desired: traj,
                            plan,
                        };
                        let (clearance, ground) = clearance_along(sys, self.map, &planned);
                        let judged = match parts {
                            Parts::Every => &clearance,
                            Parts::Ground => &ground,
                        };
                        let (worst, at) = judged.iter().enumerate().fold(
                            (f64::INFINITY, 0),
                            |(c, a), (k, &v)| {
                                if v < c { (v, k) } else { (c, a) }
                            },
                        );
                        let verdict = if !planned.plan.feasible {
                            Verdict::Infeasible(planned.plan.warnings.join("; "))
                        } else if worst < margin {
                            touch = Some(touch_at(&planned, at, worst, ground[at]));
                            Verdict::Collides(worst, planned.plan.t.get(at).copied().unwrap_or(0.0))
                        } else {
                            Verdict::Holds(worst)
                        };
                        (verdict, Some((planned, (clearance, ground))))
                    }
                };
            let holds = verdict.holds();
            tries.push(Try {
                scale,
                duration,
                verdict,
                touch,
            });
            Ok((holds, made))
        };
        let done = |scale: f64, made: Made, tries: Vec<Try>| {
            let (planned, (clearance, ground_clearance)) =
                made.expect("a plan was made at a timing that holds");
            Navigated {
                trajectory: desired_in(&route, accel, scale, dt, NX),
                route: route.clone(),
                radius,
                margin,
                acceleration: accel,
                scale,
                planned,
                clearance,
                ground_clearance,
                tries,
                repair: Repair::default(),
                navigation: self.nav.clone(),
            }
        };
        if let Some(scale) = self.scale {
            attempt(scale)?;
            return Ok(Out::Tried(tries.pop().expect("one timing tried")));
        }
        // Bracket: `hi` holds, `lo` does not.
        let mut s = 1.0;
        let (mut ok, mut made) = attempt(s)?;
        let (mut lo, mut hi, mut best);
        if ok {
            best = made;
            hi = s;
            loop {
                s /= STEP;
                if s < MIN_SCALE {
                    lo = hi;
                    break;
                }
                (ok, made) = attempt(s)?;
                if !ok {
                    lo = s;
                    break;
                }
                hi = s;
                best = made;
            }
        } else {
            lo = s;
            loop {
                s *= STEP;
                if s > MAX_SCALE {
                    return Err(NavError::NoTiming {
                        file: file.into(),
                        last: tries
                            .last()
                            .map_or(String::new(), |t| t.verdict.to_string()),
                    });
                }
                (ok, made) = attempt(s)?;
                if ok {
                    hi = s;
                    best = made;
                    break;
                }
                lo = s;
            }
        }
        while hi / lo > 1.0 + TOLERANCE {
            let mid = (lo * hi).sqrt();
            let (ok, made) = attempt(mid)?;
            if ok {
                hi = mid;
                best = made;
            } else {
                lo = mid;
            }
        }
        Ok(Out::Done(Box::new(done(hi, best, tries))))
    }
}
