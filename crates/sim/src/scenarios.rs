//! The experiments of Section V as named scenarios: plan on the nominal model, simulate the
//! closed loop on a (possibly mismatched, disturbed) plant, and report what the paper reported.
//!
//! This is the only module of the crate that names concrete systems (the ballbot and the
//! ballbot with arms); the simulator itself is generic.

use crate::closed_loop::{Metrics, PlanReference, Settings, SimResult, SimStatus, simulate};
use crate::plant::PlantOptions;
use crate::{SimError, plant::finite};
use nalgebra::Vector2;
use shapeplan_ballbot::Ballbot;
use shapeplan_ballbot_arms::BallbotArms;
use shapeplan_core::{Contributions, ParamKind, ParameterSet, ShapeAcceleratedSystem};
use shapeplan_planner::{Plan, Request, ShapeConstraint, plan};
use shapeplan_plot::{Chart, Series};
use shapeplan_trajectory::{Segment, Trajectory};
use std::fmt::Write as _;
use std::path::Path;

/// A Section V experiment.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scenario {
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
    /// A scenario file's own problem (`shapeplan simulate --scenario FILE.toml`), run by
    /// [`run_custom`]; not one of the paper's experiments.
    Custom,
}

/// Every scenario, in the paper's order.
pub const ALL: &[Scenario] = &[
    Scenario::BodyLine,
    Scenario::BodyBezier,
    Scenario::ArmsForward,
    Scenario::ArmsLateral,
    Scenario::BodyArms,
    Scenario::ArmsWaving,
    Scenario::Carry,
];

/// Duration of `arms-forward`, s. With 1 kg arms a 2 m nonic in 10 s is refused (70° arms),
/// 12 s peaks at 53.7° and 16 s at 28.2°, which leaves the 20° compensation limit inside the
/// arms' 55° linear region (docs/simulation.md).
pub const ARMS_FORWARD_DURATION: f64 = 16.0;
/// Duration of each of the two phases of `arms-lateral`, s.
pub const ARMS_LATERAL_PHASE: f64 = 10.0;
/// Duration of the 2 m line of `body-arms`, s.
pub const BODY_ARMS_DURATION: f64 = 14.0;

/// What the paper reports for an experiment (hardware).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PaperRow {
    /// The paper's figure.
    pub figure: &'static str,
    /// RMSE of the ball position vs plan, m, where reported.
    pub rmse_m: Option<f64>,
    /// The other reported figures, as text.
    pub note: &'static str,
}

impl Scenario {
    /// CLI name.
    pub fn name(self) -> &'static str {
        match self {
            Scenario::BodyLine => "body-line",
            Scenario::BodyBezier => "body-bezier",
            Scenario::ArmsForward => "arms-forward",
            Scenario::ArmsLateral => "arms-lateral",
            Scenario::BodyArms => "body-arms",
            Scenario::ArmsWaving => "arms-waving",
            Scenario::Carry => "carry",
            Scenario::Custom => "custom",
        }
    }

    /// The scenario called `name`.
    pub fn parse(name: &str) -> Result<Self, SimError> {
        ALL.iter()
            .copied()
            .find(|s| s.name() == name)
            .ok_or_else(|| SimError::UnknownScenario {
                name: name.to_string(),
                allowed: ALL.iter().map(|s| s.name()).collect::<Vec<_>>().join(", "),
            })
    }

    /// One-line description.
    pub fn about(self) -> &'static str {
        match self {
            Scenario::BodyLine => "ballbot (no arms), 1.414 m diagonal in 4 s, body only",
            Scenario::BodyBezier => "ballbot-arms, Eq. 37 Bezier (degree 43, 10 s), body only",
            Scenario::ArmsForward => "ballbot-arms, 2 m forward in 16 s, arms only (50/50)",
            Scenario::ArmsLateral => {
                "ballbot-arms, 1 m to the right in 2 x 10 s, right arm accelerates, left arm brakes"
            }
            Scenario::BodyArms => "ballbot-arms, 2 m in 14 s, body 50 % + arms 25 % each",
            Scenario::ArmsWaving => "ballbot-arms, arms through 4 goals, ball held still",
            Scenario::Carry => "ballbot-arms, 2 m with both arms held forward at 90 deg",
            Scenario::Custom => "the problem of a scenario file",
        }
    }

    /// The paper's figures for this experiment.
    pub fn paper(self) -> PaperRow {
        match self {
            Scenario::BodyLine => PaperRow {
                figure: "Figs. 6-7",
                rmse_m: Some(0.018),
                note: "body compensation within ±0.15°",
            },
            Scenario::BodyBezier => PaperRow {
                figure: "Figs. 9-10",
                rmse_m: None,
                note: "body compensation within ±0.15°",
            },
            Scenario::ArmsForward => PaperRow {
                figure: "Figs. 11-12",
                rmse_m: Some(0.035),
                note: "arm compensation within ±5°, body within ±0.05°",
            },
            Scenario::ArmsLateral => PaperRow {
                figure: "Figs. 14-16",
                rmse_m: None,
                note: "arm compensation within ±5°, body within ±0.05°",
            },
            Scenario::BodyArms => PaperRow {
                figure: "Figs. 17-19",
                rmse_m: Some(0.04),
                note: "body compensation within ±0.06°, arms within ±5°",
            },
            Scenario::ArmsWaving => PaperRow {
                figure: "Figs. 20-23",
                rmse_m: None,
                note: "ball within ±0.04 m of its start",
            },
            Scenario::Carry => PaperRow {
                figure: "Figs. 24-26",
                rmse_m: Some(0.027),
                note: "body leans back to balance the arms",
            },
            Scenario::Custom => PaperRow {
                figure: "-",
                rmse_m: None,
                note: "no paper figure (a scenario file's own problem)",
            },
        }
    }
}

/// Relative parameter mismatch of the plant against the controller's (and planner's) model:
/// the plant's body mass is `m_b (1 + mass)` and its centre-of-mass height `ℓ_b (1 + com_height)`.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Mismatch {
    /// Relative body-mass error, e.g. 0.1 for +10 %.
    pub mass: f64,
    /// Relative CoM-height error.
    pub com_height: f64,
}

impl Mismatch {
    /// Checks the fields (each in (−0.9, 9)).
    pub fn validate(&self) -> Result<(), SimError> {
        for (field, v) in [
            ("mismatch.mass", self.mass),
            ("mismatch.com_height", self.com_height),
        ] {
            finite(field, v)?;
            if v <= -0.9 || v >= 9.0 {
                return Err(SimError::Setting {
                    field,
                    reason: format!("relative error must be in (-0.9, 9), got {v}"),
                });
            }
        }
        Ok(())
    }

    /// Scales the body mass and centre-of-mass height of any system's parameters, found by
    /// their [`ParamKind`] (`m_b`, `ℓ_b` on the ballbots; the pole's `m_p`, `ℓ_p` on a
    /// cart-pole).
    pub fn apply<P: ParameterSet>(&self, params: &mut P) {
        for spec in P::SPECS {
            let factor = match spec.kind {
                ParamKind::BodyMass => 1.0 + self.mass,
                ParamKind::BodyComHeight => 1.0 + self.com_height,
                ParamKind::BodyInertia | ParamKind::Other => continue,
            };
            // Every spec names a field of its own set, so the slot exists.
            if let Some(v) = params.slot(spec.name) {
                *v *= factor;
            }
        }
    }
}

/// How to run a scenario.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    /// Plant/model mismatch.
    pub mismatch: Mismatch,
    /// Plant options (friction, push, noise, offset).
    pub plant: PlantOptions,
    /// Simulation settings (the contributions are replaced by the scenario's).
    pub settings: Settings,
}

/// A finished scenario: metrics, every signal, and the charts.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The scenario.
    pub scenario: Scenario,
    /// The system simulated.
    pub system: &'static str,
    /// How the run ended.
    pub status: SimStatus,
    /// The simulation's metrics.
    pub metrics: Metrics,
    /// RMSE of the plan against the desired trajectory (planner), m.
    pub plan_rmse: f64,
    /// Planner status.
    pub plan_status: String,
    /// Shape names, in `q_s` order.
    pub shapes: Vec<&'static str>,
    /// Actuated coordinate names (`q_x`, `q_sa`), the columns of `peak_torque`.
    pub inputs: Vec<&'static str>,
    /// Signal names, the columns of `rows`.
    pub columns: Vec<String>,
    /// One row per control tick.
    pub rows: Vec<Vec<f64>>,
    /// Charts by file name (`position.svg`, …).
    pub charts: Vec<(String, Chart)>,
    /// Peak planned shape per shape, degrees.
    pub peak_planned_deg: Vec<f64>,
    /// Mean body lean over the middle of the run, degrees (`φx, φy`): negative `φy` leans back.
    pub mean_lean_deg: [f64; 2],
}

fn at(deg: f64) -> Vector2<f64> {
    Vector2::new(deg.to_radians(), 0.0)
}

/// A shape profile through `goals` (degrees) every `step` s from 0, rest to rest, holding the
/// last goal until `total` s.
fn through(goals: &[f64], step: f64, total: f64) -> Result<Trajectory, SimError> {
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
pub fn lateral_phases() -> Result<[Segment; 2], SimError> {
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
pub fn problem(s: Scenario) -> Result<(Trajectory, Request), SimError> {
    let req = Request::default();
    Ok(match s {
        Scenario::BodyLine => (
            Trajectory::line(Vector2::zeros(), Vector2::new(1.0, 1.0), 4.0)?,
            req,
        ),
        Scenario::BodyBezier => (Trajectory::bezier43(), req),
        Scenario::ArmsForward => (
            Trajectory::line(
                Vector2::zeros(),
                Vector2::new(2.0, 0.0),
                ARMS_FORWARD_DURATION,
            )?,
            req.with_contributions(contributions(&[("left-arm", 0.5), ("right-arm", 0.5)])),
        ),
        Scenario::ArmsLateral => (
            Trajectory::sequence(lateral_phases()?.to_vec())?,
            req.with_contributions(contributions(&[("left-arm", 0.5), ("right-arm", 0.5)])),
        ),
        Scenario::BodyArms => (
            Trajectory::line(Vector2::zeros(), Vector2::new(2.0, 0.0), BODY_ARMS_DURATION)?,
            req.with_contributions(contributions(&[
                ("body", 0.5),
                ("left-arm", 0.25),
                ("right-arm", 0.25),
            ])),
        ),
        Scenario::ArmsWaving => {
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
        Scenario::Custom => {
            return Err(SimError::Setting {
                field: "scenario",
                reason: "`custom` is a scenario file's problem: use run_custom".into(),
            });
        }
        Scenario::Carry => {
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

/// Plans `desired` with `request` on `system` (`ballbot` or `ballbot-arms`, the systems the
/// controllers are designed for; parameters from `preset` and `overrides`) and simulates it as
/// [`run`] does a named scenario. This is `shapeplan simulate --scenario FILE.toml`.
pub fn run_custom(
    system: &str,
    preset: Option<&str>,
    overrides: &[(String, f64)],
    desired: &Trajectory,
    request: &Request,
    opts: &RunOptions,
) -> Result<Outcome, SimError> {
    opts.mismatch.validate()?;
    let s = Scenario::Custom;
    match system {
        "ballbot" => {
            let model = Ballbot::new(shapeplan_core::build_params(preset, overrides)?)?;
            let mut p = model.params().clone();
            opts.mismatch.apply(&mut p);
            let plant = Ballbot::new(p)?;
            run_on::<_, 2, 2, 4>(s, &model, &plant, desired, request, opts)
        }
        "ballbot-arms" => {
            let model = BallbotArms::new(shapeplan_core::build_params(preset, overrides)?)?;
            let mut p = model.params().clone();
            opts.mismatch.apply(&mut p);
            let plant = BallbotArms::new(p)?;
            run_on::<_, 2, 6, 8>(s, &model, &plant, desired, request, opts)
        }
        other => Err(SimError::Setting {
            field: "system",
            reason: format!(
                "the simulator's controllers are designed for ballbot and ballbot-arms, not `{other}`"
            ),
        }),
    }
}

/// Plans and simulates a scenario.
pub fn run(s: Scenario, opts: &RunOptions) -> Result<Outcome, SimError> {
    opts.mismatch.validate()?;
    let (desired, request) = problem(s)?;
    match s {
        Scenario::BodyLine => {
            let model = Ballbot::default();
            let mut p = model.params().clone();
            opts.mismatch.apply(&mut p);
            let plant = Ballbot::new(p)?;
            run_on::<_, 2, 2, 4>(s, &model, &plant, &desired, &request, opts)
        }
        _ => {
            let model = BallbotArms::default();
            let mut p = model.params().clone();
            opts.mismatch.apply(&mut p);
            let plant = BallbotArms::new(p)?;
            if s == Scenario::ArmsLateral {
                run_lateral(&model, &plant, &desired, &request, opts)
            } else {
                run_on::<_, 2, 6, 8>(s, &model, &plant, &desired, &request, opts)
            }
        }
    }
}

fn run_on<Sys, const NX: usize, const NS: usize, const N: usize>(
    s: Scenario,
    model: &Sys,
    plant: &Sys,
    desired: &Trajectory,
    request: &Request,
    opts: &RunOptions,
) -> Result<Outcome, SimError>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let p = checked(s, plan(model, desired, request)?)?;
    let reference = PlanReference::<NX, NS, N>::from_plan(&p)?;
    let mut settings = opts.settings.clone();
    settings.control.contributions = request.contributions().clone();
    let r = simulate(plant, model, &reference, &opts.plant, &settings)?;
    let summary = PlanSummary {
        duration: desired.duration(),
        rmse: p.rmse_world,
        status: p.status.as_str().to_string(),
        peak_deg: p.peak_shape.iter().map(|x| x.to_degrees()).collect(),
    };
    Ok(outcome(s, model, desired, &summary, &r))
}

/// What the outcome reports about the plan(s).
struct PlanSummary {
    duration: f64,
    rmse: f64,
    status: String,
    peak_deg: Vec<f64>,
}

fn checked(s: Scenario, p: Plan) -> Result<Plan, SimError> {
    if p.feasible {
        Ok(p)
    } else {
        Err(SimError::Infeasible {
            scenario: s.name().into(),
            warnings: p.warnings.join("; "),
        })
    }
}

/// `arms-lateral`: the acceleration phase planned on the right arm, the deceleration phase on
/// the left arm (Sec. V-B), simulated as one reference. The compensation is shared by both arms.
fn run_lateral(
    model: &BallbotArms,
    plant: &BallbotArms,
    desired: &Trajectory,
    request: &Request,
    opts: &RunOptions,
) -> Result<Outcome, SimError> {
    let s = Scenario::ArmsLateral;
    let [first, second] = lateral_phases()?;
    let phase = |seg: Segment, arm: &str| -> Result<Plan, SimError> {
        let r = Request::default().with_contributions(contributions(&[(arm, 1.0)]));
        checked(s, plan(model, &Trajectory::sequence(vec![seg])?, &r)?)
    };
    let v_join = second.eval(0.0).d[1];
    let p1 = phase(first, "right-arm")?;
    let p2 = phase(second, "left-arm")?;
    let v0 = model.position_at_rest(&v_join);
    let reference = PlanReference::<2, 6, 8>::from_plan(&p1)?
        .then(PlanReference::from_plan_moving(&p2, &v0)?)?;
    let mut settings = opts.settings.clone();
    settings.control.contributions = request.contributions().clone();
    let r = simulate(plant, model, &reference, &opts.plant, &settings)?;
    let n1 = p1.t.len() as f64;
    let n2 = p2.t.len() as f64;
    let summary = PlanSummary {
        duration: desired.duration(),
        rmse: ((p1.rmse_world.powi(2) * n1 + p2.rmse_world.powi(2) * n2) / (n1 + n2)).sqrt(),
        status: format!("{} + {}", p1.status.as_str(), p2.status.as_str()),
        peak_deg: p1
            .peak_shape
            .iter()
            .zip(&p2.peak_shape)
            .map(|(a, b)| a.max(*b).to_degrees())
            .collect(),
    };
    Ok(outcome(s, model, desired, &summary, &r))
}

fn outcome<Sys, const NX: usize, const NS: usize, const N: usize>(
    s: Scenario,
    sys: &Sys,
    desired: &Trajectory,
    p: &PlanSummary,
    r: &SimResult<NX, NS, N>,
) -> Outcome
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let coords = sys.coordinates();
    let names: Vec<&'static str> = coords.iter().map(|c| c.name).collect();
    let shapes: Vec<&'static str> = names[NX..].to_vec();
    let inputs: Vec<&'static str> = names[..N - NX].to_vec();
    let axes = ["x", "y"];
    let mut columns = vec!["t".to_string()];
    for i in 0..NX {
        columns.push(format!("{}_desired", axes[i]));
        columns.push(format!("{}_planned", axes[i]));
        columns.push(format!("{}_sim", axes[i]));
    }
    for n in &names {
        columns.push(n.to_string());
        columns.push(format!("{n}_dot"));
        columns.push(format!("{n}_planned"));
    }
    for n in &shapes {
        columns.push(format!("{n}_comp_raw"));
        columns.push(format!("{n}_comp"));
        columns.push(format!("{n}_desired"));
    }
    for n in &inputs {
        columns.push(format!("tau_{n}"));
    }
    columns.push("saturated".into());
    let mut rows = Vec::with_capacity(r.samples.len());
    for x in &r.samples {
        let d = desired.eval(x.t);
        let mut row = vec![x.t];
        for i in 0..NX {
            row.extend([d.d[0][i], x.world_planned[i], x.world[i]]);
        }
        for i in 0..N {
            row.extend([x.q[i], x.qd[i], x.q_planned[i]]);
        }
        for i in 0..NS {
            row.extend([x.command.qs_c_raw[i], x.command.qs_c[i], x.command.qs_d[i]]);
        }
        for i in 0..N - NX {
            row.push(x.command.tau[i]);
        }
        row.push(if x.command.saturated { 1.0 } else { 0.0 });
        rows.push(row);
    }
    // Charts keep at most ~1000 points per line (SVG size); the CSV keeps every tick.
    let stride = r.samples.len().div_ceil(1000).max(1);
    let t: Vec<f64> = r.samples.iter().step_by(stride).map(|x| x.t).collect();
    let col = |f: &dyn Fn(&crate::Sample<NX, NS, N>) -> f64| -> Vec<f64> {
        r.samples.iter().step_by(stride).map(f).collect()
    };
    let mut pos = Vec::new();
    for i in 0..NX {
        pos.push(Series::new(
            &format!("{} desired", axes[i]),
            &t,
            &col(&|x| desired.eval(x.t).d[0][i]),
        ));
        pos.push(Series::new(
            &format!("{} planned", axes[i]),
            &t,
            &col(&|x| x.world_planned[i]),
        ));
        pos.push(Series::new(
            &format!("{} simulated", axes[i]),
            &t,
            &col(&|x| x.world[i]),
        ));
    }
    // Shapes that move (planned or compensated), up to six per chart.
    let moving: Vec<usize> = (0..NS)
        .filter(|&i| {
            r.samples
                .iter()
                .any(|x| x.q_planned[NX + i].abs() > 1e-5 || x.command.qs_c[i].abs() > 1e-5)
        })
        .collect();
    let mut shape_series = Vec::new();
    let mut comp_series = Vec::new();
    let mut err_series = Vec::new();
    for &i in moving.iter().take(6) {
        shape_series.push(Series::new(
            &format!("{} planned", shapes[i]),
            &t,
            &col(&|x| x.q_planned[NX + i].to_degrees()),
        ));
        comp_series.push(Series::new(
            &format!("{} compensation", shapes[i]),
            &t,
            &col(&|x| x.command.qs_c[i].to_degrees()),
        ));
        err_series.push(Series::new(
            &format!("{} desired - actual", shapes[i]),
            &t,
            &col(&|x| (x.command.qs_d[i] - x.q[NX + i]).to_degrees()),
        ));
    }
    let chart = |file: &str, title: String, y: &str, series: Vec<Series>| {
        (
            file.to_string(),
            Chart {
                title,
                x_label: "t (s)".into(),
                y_label: y.into(),
                series,
            },
        )
    };
    let mut charts = vec![chart(
        "position.svg",
        format!("{}: ball position, desired / planned / simulated", s.name()),
        "position (m)",
        pos,
    )];
    if !shape_series.is_empty() {
        charts.push(chart(
            "shapes.svg",
            format!("{}: planned shapes", s.name()),
            "angle (deg)",
            shape_series,
        ));
        charts.push(chart(
            "compensation.svg",
            format!("{}: compensation shapes q_s^c", s.name()),
            "angle (deg)",
            comp_series,
        ));
        charts.push(chart(
            "tracking.svg",
            format!("{}: shape tracking error q_s^d - q_s", s.name()),
            "angle (deg)",
            err_series,
        ));
    }
    let mid: Vec<_> = r
        .samples
        .iter()
        .filter(|x| x.t > 0.3 * p.duration && x.t < 0.7 * p.duration)
        .collect();
    let mean =
        |i: usize| mid.iter().map(|x| x.q[i].to_degrees()).sum::<f64>() / mid.len().max(1) as f64;
    Outcome {
        scenario: s,
        system: sys.name(),
        status: r.status.clone(),
        metrics: r.metrics.clone(),
        plan_rmse: p.rmse,
        plan_status: p.status.clone(),
        shapes,
        inputs,
        columns,
        rows,
        charts,
        peak_planned_deg: p.peak_deg.clone(),
        mean_lean_deg: [mean(N - NX), mean(N - 1)],
    }
}

impl Outcome {
    /// Writes `signals.csv` (every signal, one row per control tick) and the SVG charts into
    /// `dir` (created if needed).
    pub fn write(&self, dir: &Path) -> Result<(), SimError> {
        self.write_every(dir, 1)
    }

    /// As [`Outcome::write`], keeping every `stride`-th row of the CSV (≥ 1).
    pub fn write_every(&self, dir: &Path, stride: usize) -> Result<(), SimError> {
        let io = |path: &Path, source| SimError::Io {
            path: path.display().to_string(),
            source,
        };
        std::fs::create_dir_all(dir).map_err(|e| io(dir, e))?;
        let mut csv = self.columns.join(",");
        csv.push('\n');
        for r in self.rows.iter().step_by(stride.max(1)) {
            let line: Vec<String> = r.iter().map(|v| format!("{v:.6e}")).collect();
            csv.push_str(&line.join(","));
            csv.push('\n');
        }
        let path = dir.join("signals.csv");
        std::fs::write(&path, csv).map_err(|e| io(&path, e))?;
        for (file, chart) in &self.charts {
            chart.write(&dir.join(file))?;
        }
        Ok(())
    }

    /// Peak compensation over the body shapes (the last `n_x` = 2), degrees.
    pub fn peak_body_compensation_deg(&self) -> f64 {
        let n = self.shapes.len();
        self.metrics.peak_compensation_deg[n - 2..]
            .iter()
            .fold(0.0, |m: f64, x| m.max(*x))
    }

    /// Peak compensation over the arm shapes (0 if none), degrees.
    pub fn peak_arm_compensation_deg(&self) -> f64 {
        let n = self.shapes.len();
        self.metrics.peak_compensation_deg[..n - 2]
            .iter()
            .fold(0.0, |m: f64, x| m.max(*x))
    }

    /// Largest distance of the ball from where it started, m.
    pub fn max_excursion(&self) -> f64 {
        let (x, y) = (
            self.columns.iter().position(|c| c == "x_sim"),
            self.columns.iter().position(|c| c == "y_sim"),
        );
        let (Some(x), Some(y)) = (x, y) else {
            return 0.0;
        };
        let (x0, y0) = (self.rows[0][x], self.rows[0][y]);
        self.rows
            .iter()
            .map(|r| ((r[x] - x0).powi(2) + (r[y] - y0).powi(2)).sqrt())
            .fold(0.0, f64::max)
    }
}

/// The experiments table (Markdown): one row per outcome, ours next to the paper's.
pub fn markdown_table(outcomes: &[Outcome]) -> String {
    let mut s = String::from(
        "| scenario | system | status | RMSE sim vs plan (m) | paper RMSE (m) | final error (m) | max excursion (m) | peak body comp. (°) | peak arm comp. (°) | peak ball torque (N·m) | peak arm torque (N·m) | saturated ticks | paper's other figures |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for o in outcomes {
        let m = &o.metrics;
        let ball = m.peak_torque[..2].iter().fold(0.0_f64, |a, b| a.max(*b));
        let arm = m.peak_torque[2..].iter().fold(0.0_f64, |a, b| a.max(*b));
        let paper = o.scenario.paper();
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:.4} | {} | {:.4} | {:.4} | {:.3} | {} | {:.2} | {} | {}/{} | {} ({}) |",
            o.scenario.name(),
            o.system,
            o.status.as_str(),
            m.rmse_world,
            paper.rmse_m.map_or("—".to_string(), |v| format!("{v}")),
            m.final_error,
            o.max_excursion(),
            o.peak_body_compensation_deg(),
            if o.shapes.len() > 2 {
                format!("{:.3}", o.peak_arm_compensation_deg())
            } else {
                "—".into()
            },
            ball,
            if m.peak_torque.len() > 2 {
                format!("{arm:.2}")
            } else {
                "—".into()
            },
            m.saturated_ticks,
            m.ticks,
            paper.note,
            paper.figure,
        );
    }
    s
}
