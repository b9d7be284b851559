//! The experiments of Section V as named, runnable experiments: plan on the nominal model,
//! simulate the closed loop (Fig. 4) on a (possibly mismatched, disturbed) plant, and report
//! what the paper reported next to it.

use crate::PaperError;
use nalgebra::Vector2;
use shapeplan_core::Contributions;
use shapeplan_planner::{Request, ShapeConstraint};
use shapeplan_problem::run::{simulate_phases, simulate_plan};
use shapeplan_problem::{Limits, Simulated, SystemChoice, registry};
use shapeplan_report::simulation::Reference;
use shapeplan_sim::Setup;
use shapeplan_trajectory::{Segment, Trajectory};

/// A Section V experiment.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Experiment {
    /// Sec. V-A, Fig. 6: ballbot without arms, 1.414 m diagonal in 4 s.
    BodyLine,
    /// Sec. V-A, Figs. 9–10: the degree-43 Bézier curve of Eq. 37, 10 s, body only.
    BodyBezier,
    /// Sec. V-B, Figs. 11–12: 2 m forward with the arms only.
    ArmsForward,
    /// Sec. V-B, Figs. 14–16: 1 m sideways with the arms only, right arm accelerating, left
    /// arm decelerating (two planned phases).
    ArmsLateral,
    /// Sec. V-C, Figs. 17–19: 2 m with body and arms sharing 50/50.
    BodyArms,
    /// Sec. V-D, Figs. 20–23: arms through four goal configurations, ball kept still.
    ArmsWaving,
    /// Sec. V-D, Figs. 24–26: 2 m with both arms held forward at 90°.
    Carry,
}

/// Every scenario, in the paper's order.
pub const ALL: &[Experiment] = &[
    Experiment::BodyLine,
    Experiment::BodyBezier,
    Experiment::ArmsForward,
    Experiment::ArmsLateral,
    Experiment::BodyArms,
    Experiment::ArmsWaving,
    Experiment::Carry,
];

/// Duration of `arms-forward`, s. With 1 kg arms a 2 m nonic in 10 s is refused (70° arms),
/// 12 s peaks at 53.7° and 16 s at 28.2°, which leaves the 20° compensation limit inside the
/// arms' 55° linear region (docs/simulation.md).
pub const ARMS_FORWARD_DURATION: f64 = 16.0;
/// Duration of each of the two phases of `arms-lateral`, s.
pub const ARMS_LATERAL_PHASE: f64 = 10.0;
/// Duration of the 2 m line of `body-arms`, s.
pub const BODY_ARMS_DURATION: f64 = 14.0;

impl Experiment {
    /// CLI name.
    pub fn name(self) -> &'static str {
        match self {
            Experiment::BodyLine => "body-line",
            Experiment::BodyBezier => "body-bezier",
            Experiment::ArmsForward => "arms-forward",
            Experiment::ArmsLateral => "arms-lateral",
            Experiment::BodyArms => "body-arms",
            Experiment::ArmsWaving => "arms-waving",
            Experiment::Carry => "carry",
        }
    }

    /// The scenario called `name`.
    pub fn parse(name: &str) -> Result<Self, PaperError> {
        ALL.iter()
            .copied()
            .find(|s| s.name() == name)
            .ok_or_else(|| PaperError::UnknownExperiment {
                name: name.to_string(),
                allowed: ALL.iter().map(|s| s.name()).collect::<Vec<_>>().join(", "),
            })
    }

    /// One-line description.
    pub fn about(self) -> &'static str {
        match self {
            Experiment::BodyLine => "ballbot (no arms), 1.414 m diagonal in 4 s, body only",
            Experiment::BodyBezier => "ballbot-arms, Eq. 37 Bezier (degree 43, 10 s), body only",
            Experiment::ArmsForward => "ballbot-arms, 2 m forward in 16 s, arms only (50/50)",
            Experiment::ArmsLateral => {
                "ballbot-arms, 1 m to the right in 2 x 10 s, right arm accelerates, left arm brakes"
            }
            Experiment::BodyArms => "ballbot-arms, 2 m in 14 s, body 50 % + arms 25 % each",
            Experiment::ArmsWaving => "ballbot-arms, arms through 4 goals, ball held still",
            Experiment::Carry => "ballbot-arms, 2 m with both arms held forward at 90 deg",
        }
    }

    /// The paper's figures for this experiment.
    pub fn paper(self) -> Reference {
        match self {
            Experiment::BodyLine => Reference {
                figure: "Figs. 6-7",
                rmse_m: Some(0.018),
                note: "body compensation within ±0.15°",
            },
            Experiment::BodyBezier => Reference {
                figure: "Figs. 9-10",
                rmse_m: None,
                note: "body compensation within ±0.15°",
            },
            Experiment::ArmsForward => Reference {
                figure: "Figs. 11-12",
                rmse_m: Some(0.035),
                note: "arm compensation within ±5°, body within ±0.05°",
            },
            Experiment::ArmsLateral => Reference {
                figure: "Figs. 14-16",
                rmse_m: None,
                note: "arm compensation within ±5°, body within ±0.05°",
            },
            Experiment::BodyArms => Reference {
                figure: "Figs. 17-19",
                rmse_m: Some(0.04),
                note: "body compensation within ±0.06°, arms within ±5°",
            },
            Experiment::ArmsWaving => Reference {
                figure: "Figs. 20-23",
                rmse_m: None,
                note: "ball within ±0.04 m of its start",
            },
            Experiment::Carry => Reference {
                figure: "Figs. 24-26",
                rmse_m: Some(0.027),
                note: "body leans back to balance the arms",
            },
        }
    }
}

fn at(deg: f64) -> Vector2<f64> {
    Vector2::new(deg.to_radians(), 0.0)
}

/// A shape profile through `goals` (degrees) every `step` s from 0, rest to rest, holding the
/// last goal until `total` s.
fn through(goals: &[f64], step: f64, total: f64) -> Result<Trajectory, PaperError> {
    let mut segs = Vec::new();
    let mut t = 0.0;
    for w in goals.windows(2) {
        segs.push(if w[0] == w[1] {
            Segment::hold(at(w[0]), step)?
        } else {
            Segment::nonic(at(w[0]), at(w[1]), step)?
        });
        t += step;
    }
    if total > t {
        segs.push(Segment::hold(at(*goals.last().unwrap_or(&0.0)), total - t)?);
    }
    Ok(Trajectory::sequence(segs)?)
}

fn contributions(pairs: &[(&str, f64)]) -> Contributions {
    Contributions::new(pairs.iter().map(|(n, v)| (n.to_string(), *v)))
}

/// The two phases of `arms-lateral`: degree-20 Bézier curves along −y (to the robot's right),
/// the first accelerating from rest to a cruise (control points 0 for i ≤ 10, then equally
/// spaced up to 0.5 m), the second its mirror image decelerating to rest at 1 m. Moving right,
/// each arm only swings outwards (right arm to −y to accelerate, left arm to +y to brake), which
/// is why the paper splits the motion between the arms (no self-collision). Equally spaced end points make every
/// derivative above the velocity vanish at the junction, so the phases join C⁴ and each can be
/// planned on its own with its own arm.
pub fn lateral_phases() -> Result<[Segment; 2], PaperError> {
    let n = 20;
    let p: Vec<f64> = (0..=n)
        .map(|i| {
            if i <= n / 2 {
                0.0
            } else {
                0.5 * (i - n / 2) as f64 / (n / 2) as f64
            }
        })
        .collect();
    let first = p.iter().map(|y| Vector2::new(0.0, -*y)).collect();
    let second = p.iter().rev().map(|y| Vector2::new(0.0, y - 1.0)).collect();
    Ok([
        Segment::bezier(first, ARMS_LATERAL_PHASE)?,
        Segment::bezier(second, ARMS_LATERAL_PHASE)?,
    ])
}

/// The desired trajectory and planning request of a scenario (for `arms-lateral`, the whole
/// motion with the compensation sharing of both arms; its phases come from [`lateral_phases`]).
pub fn problem(s: Experiment) -> Result<(Trajectory, Request), PaperError> {
    let req = Request::default();
    Ok(match s {
        Experiment::BodyLine => (
            Trajectory::line(Vector2::zeros(), Vector2::new(1.0, 1.0), 4.0)?,
            req,
        ),
        Experiment::BodyBezier => (Trajectory::bezier43(), req),
        Experiment::ArmsForward => (
            Trajectory::line(
                Vector2::zeros(),
                Vector2::new(2.0, 0.0),
                ARMS_FORWARD_DURATION,
            )?,
            req.with_contributions(contributions(&[("left-arm", 0.5), ("right-arm", 0.5)])),
        ),
        Experiment::ArmsLateral => (
            Trajectory::sequence(lateral_phases()?.to_vec())?,
            req.with_contributions(contributions(&[("left-arm", 0.5), ("right-arm", 0.5)])),
        ),
        Experiment::BodyArms => (
            Trajectory::line(Vector2::zeros(), Vector2::new(2.0, 0.0), BODY_ARMS_DURATION)?,
            req.with_contributions(contributions(&[
                ("body", 0.5),
                ("left-arm", 0.25),
                ("right-arm", 0.25),
            ])),
        ),
        Experiment::ArmsWaving => {
            // One row per arm shape (α_lx, α_ly, α_rx, α_ry): its angle at t = 0, 2, …, 10 s, so the
            // four asymmetric goal configurations are the columns at 2, 4, 6 and 8 s.
            let goals = [
                [0.0, 20.0, 0.0, 30.0, 0.0, 0.0],
                [0.0, -40.0, -60.0, 0.0, 20.0, 0.0],
                [0.0, -10.0, -30.0, -50.0, 10.0, 0.0],
                [0.0, 10.0, 0.0, -20.0, -40.0, 0.0],
            ];
            let total = 12.0;
            let mut constraints = Vec::new();
            for (shape, g) in goals.iter().enumerate() {
                constraints.push(ShapeConstraint {
                    shape,
                    profile: through(g, 2.0, total)?,
                });
            }
            (
                Trajectory::hold(Vector2::zeros(), total)?,
                req.with_constraints(constraints),
            )
        }
        Experiment::Carry => {
            // Arms up 0 → −90° (forward) in 2 s, held while the ball moves 2 m in 6 s, down again.
            let desired = Trajectory::sequence(vec![
                Segment::hold(Vector2::zeros(), 2.5)?,
                Segment::nonic(Vector2::zeros(), Vector2::new(2.0, 0.0), 6.0)?,
                Segment::hold(Vector2::new(2.0, 0.0), 4.0)?,
            ])?;
            let arm = through(&[0.0, -90.0, -90.0, -90.0, -90.0, -90.0, 0.0], 2.0, 12.5)?;
            (
                desired,
                req.with_constraints(vec![
                    ShapeConstraint {
                        shape: 1,
                        profile: arm.clone(),
                    },
                    ShapeConstraint {
                        shape: 3,
                        profile: arm,
                    },
                ]),
            )
        }
    })
}

impl Experiment {
    /// The robot of the experiment: the 3D ballbot (IJRR 2014 values) for `body-line`, the
    /// ballbot with arms (Table I) for the others.
    pub fn system(self) -> SystemChoice {
        SystemChoice::new(match self {
            Experiment::BodyLine => registry::BALLBOT,
            _ => registry::BALLBOT_ARMS,
        })
    }

    /// Plans and simulates the experiment with `setup` (mismatch, plant options, settings;
    /// the controllers share the compensation by the experiment's contributions), its sizes
    /// checked against `limits`.
    pub fn run(self, setup: &Setup, limits: &Limits) -> Result<Simulated, PaperError> {
        setup.mismatch.validate()?;
        let (desired, request) = problem(self)?;
        let system = self.system();
        Ok(if self == Experiment::ArmsLateral {
            // The acceleration phase planned on the right arm, the deceleration phase on the
            // left arm (Sec. V-B), simulated as one reference; the compensation is shared by
            // both arms (the experiment's request).
            let [first, second] = lateral_phases()?;
            let arm = |a: &str| Request::default().with_contributions(contributions(&[(a, 1.0)]));
            let phases = [(first, arm("right-arm")), (second, arm("left-arm"))];
            simulate_phases(&system, &desired, &phases, &request, setup, limits)?
        } else {
            simulate_plan(&system, &desired, &request, setup, limits)?
        })
    }
}
