//! Replanning in the closed loop (docs/replanning.md): every replan period the planner runs on
//! the nominal model from the measured (noisy) state, over a horizon to the end of the
//! reference (or a fixed window), and the balancing controller tracks the newest plan. The
//! measured planning time is charged against the period: a replan that overruns it is a
//! deadline miss, counted, and the previous plan is kept.

use crate::SimError;
use crate::closed_loop::{LoopSettings, PlanReference, SimResult, run_loop, whole_multiple};
use crate::plant::{PlantOptions, nonneg, positive};
use nalgebra::{DMatrix, DVector, SVector};
use shapeplan_core::ShapeAcceleratedSystem;
use shapeplan_planner::{BlendKind, Correction, Request, Start};
use shapeplan_trajectory::Trajectory;
use std::time::Instant;

/// How a new plan's computing time is charged.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Timing {
    /// Real time on this machine (the default): a plan is used from the first control tick
    /// after its measured computing time; one that takes longer than the replan period is a
    /// deadline miss and is dropped. Results depend on the machine's load.
    #[default]
    Measured,
    /// Deterministic: every plan is charged the whole period (used from the next replan tick
    /// on), so a run is reproducible bit for bit; the measured times and misses are still
    /// recorded, but a missed plan is used anyway. The Monte Carlo study uses it.
    Budget,
}

/// Replanning settings. Plain struct with documented defaults; checked by
/// [`LoopSettings::validate`](crate::LoopSettings::validate).
#[derive(Clone, Debug, PartialEq)]
pub struct Replan {
    /// Replan rate, Hz (finite, > 0, and the control rate a whole multiple of it). E.g. 50.
    pub hz: f64,
    /// Planning window, s. `None` (the default): to the end of the reference (after its end, a
    /// window of the blend time holding the goal).
    pub horizon: Option<f64>,
    /// Blend time `T_b` from the measured state into the plan, s, for the replans made while
    /// the desired motion runs. Default [`BLEND`] (2 s).
    pub blend: f64,
    /// Blend time `T_b` of the replans made once the desired motion has ended (their start at
    /// or after its end: the goal held), s; like [`Self::blend`], at most a fixed
    /// [`Self::horizon`]. Default [`HOLD_BLEND`] (2.5 s): measured, a plan
    /// from a measured state lags its blend, and under replanning only each plan's first
    /// period runs, so a longer blend once nothing moves brings the robot to its goal sooner
    /// (docs/replanning.md, "The blend once the motion has ended").
    pub hold_blend: f64,
    /// How each plan blends from the measured state: default
    /// [`BlendKind::Responsive`] with a shape blend of [`SHAPE_BLEND`] s (the smooth blend
    /// gives the loop no feedback: docs/replanning.md, "A blend with feedback").
    pub kind: BlendKind,
    /// How planning time is charged. Default [`Timing::Measured`].
    pub timing: Timing,
    /// Where the new plan's shapes start. Default [`ShapeStart::Measured`].
    pub shapes_from: ShapeStart,
    /// With [`Timing::Budget`]: plan for the instant the plan takes over (one period after the
    /// measurement), from the measured state plus the current plan's change over that period
    /// (the usual delay compensation; without it the one-period-old start makes every hand-over
    /// a jump, docs/replanning.md). Default `true`; no effect with [`Timing::Measured`], whose
    /// plans take over as soon as they are computed.
    pub predict: bool,
    /// Start each replan's optimisation from the newest feasible plan's gain
    /// ([`Request::with_warm_start`](shapeplan_planner::Request::with_warm_start)) as well as
    /// from `K⁰_qx` (the planner keeps whichever has the lower J). Default `false`: with the
    /// optimisation run to its tolerances it saves about 4 % of the Jacobians and costs a pass;
    /// it pays with [`Self::max_iters`] capped (docs/replanning.md, "Warm start and an
    /// iteration cap").
    pub warm_start: bool,
    /// The optimiser's iteration limit for replans (≥ 1), in place of the request's (which the
    /// plan before the run keeps). Default `None`: the request's.
    pub max_iters: Option<u64>,
    /// Which errors a replan blends out of its desired motion. Default
    /// [`ReplanErrors::CurrentPlan`] with a drift gain of [`DRIFT`] (gentle replanning,
    /// [`Replan::gentle`]); [`Replan::from_desired`] sets [`ReplanErrors::Desired`], the
    /// formulation before issue 23 item 2 (docs/replanning.md, "Gentle replanning").
    pub errors: ReplanErrors,
    /// Start each replan's shapes at the current plan's commanded shape accelerations as well
    /// as at the measured shapes and rates
    /// ([`Start::with_shape_acceleration`](shapeplan_planner::Start::with_shape_acceleration)),
    /// so the commanded shape accelerations, and the torques fed forward from them, do not jump
    /// at a hand-over. Default `true` (gentle replanning); `false` with
    /// [`Replan::from_desired`] (docs/replanning.md, "Gentle replanning").
    pub continuous_acceleration: bool,
    /// With [`Self::predict`] on budget timing: how the state at the hand-over is predicted.
    /// Default [`Prediction::FastModes`] (the held error on a system whose designed loop has no
    /// mode that settles within the period; docs/replanning.md, "Predicting the modes that
    /// settle").
    pub prediction: Prediction,
    /// A penalty in each replan's objective on departing from reference shapes
    /// ([`Start::with_shape_reference`](shapeplan_planner::Start::with_shape_reference);
    /// docs/replanning.md, "A penalty on departing from reference shapes"). Default `None`.
    pub shape_anchor: Option<ShapeAnchor>,
    /// Keep the arms' share of the outer position loop while replanning
    /// ([`ControlSettings::arm_outer_loop`](crate::ControlSettings::arm_outer_loop)). Default
    /// `false`: the arms track each plan only, the body keeps its share, and the replans are
    /// the arms' position feedback; `true` keeps Fig. 4's controllers (the runs without
    /// replanning keep them either way). Measured: with the arms' share
    /// the plans run away on every experiment whose arms share the motion (the outer loop's arm
    /// compensation, which no plan contains, and the replans that restart from its result feed
    /// each other), without it they do not (docs/replanning.md, "The arms' outer loop under
    /// replanning").
    pub arm_outer_loop: bool,
    /// Time constant `τ`, s (finite, ≥ 0), of the state estimate each replan starts from, in
    /// place of the raw (noisy) measurement: the deviation from the current plan carried from
    /// tick to tick by the nominal model linearised at rest, driven by the torques the
    /// controllers commanded and by an estimated disturbance acceleration, and pulled towards
    /// each measured deviation by `α = 1 − exp(−Δt_c/τ)` per control tick (a constant-gain
    /// observer; docs/replanning.md, "A state estimate for the replan start"). A `τ` too slow
    /// for the plant's unstable mode is refused at the run's start. `0` starts every replan at
    /// the measurement itself, bit for bit. The controllers always act on the measurement.
    /// Default `0`: measured, it helps against sensor noise alone and fails more replans where
    /// the ball's friction acts.
    pub estimate: f64,
    /// Which shapes carry each replan's correction (the part that blends its start's errors
    /// out): [`Correction::Shared`] by the contribution ratios (the default) or
    /// [`Correction::Body`], the lean body alone (docs/replanning.md, "The correction by the
    /// body").
    pub correction: Correction,
}

/// A replan's penalty on its shapes departing from a reference plan's over the new horizon.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShapeAnchor {
    /// Weight, m/rad (finite, > 0): 1 rad of departure at every sample costs as much as
    /// `weight` m of position error at every sample.
    pub weight: f64,
    /// Which plan's shapes are the reference.
    pub to: AnchorPlan,
    /// Which shapes are penalised (only those whose rows of `K` are free count).
    pub shapes: AnchoredShapes,
}

/// The plan whose shapes a [`ShapeAnchor`] penalises departing from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum AnchorPlan {
    /// The current plan, over the overlap of its samples with the new horizon.
    #[default]
    CurrentPlan,
    /// The plan made from rest before the run (held at its end after it), so a drift from
    /// plan to plan cannot accumulate.
    FirstPlan,
}

/// The shapes a [`ShapeAnchor`] penalises.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum AnchoredShapes {
    /// The actuated shapes (`q_sa`, the first `n_s − n_x`: arms, hips), not the lean.
    #[default]
    Actuated,
    /// Every shape.
    All,
}

/// How a budget-timed replan predicts the state at the instant it takes over, one period after
/// the measurement (docs/replanning.md, "Prediction from the designed closed loop").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Prediction {
    /// The current plan's state there plus the measured deviation from it, as if the tracking
    /// error stayed constant over the period (the usual MPC delay compensation; the default
    /// before issue 23 item 2's two-wheeled row, docs/replanning.md).
    ErrorHeld,
    /// The shapes and all rates: the current plan's state there plus the measured deviation
    /// (and the controllers' own state) carried over the period by the designed closed loop,
    /// the balancing and outer loops' discrete transition on the nominal model linearised at
    /// rest (the matrix the stability check builds, [`crate::stability`]) raised to the
    /// period's control ticks; the positions `q_x` keep their measured deviation, as with
    /// [`Prediction::ErrorHeld`] (the outer loop's slow mode, which friction and pushes hold
    /// where the model would remove it: measured, predicting them too leaves the pushed,
    /// frictional ballbot 10 cm from the goal). On a robot whose balancing loop removes the
    /// error within the period, "the error stays" starts every plan at an error the robot no
    /// longer has, and the controllers kick the other way at each hand-over (measured: a
    /// period-two cycle on the two-wheeled robot, which this removes).
    ClosedLoop,
    /// The held error ([`Prediction::ErrorHeld`]) but for the part the designed closed loop
    /// removes within the period: the measured deviation (and the controllers' own state) split
    /// into the closed loop's modes over one period ([`ClosedLoop`](Prediction::ClosedLoop)'s
    /// transition `Φ_cl^P`), the fast ones (`|μ| <`
    /// [`SETTLED`](crate::stability::SETTLED)) carried through the loop, the others held. A
    /// system whose loop has no such mode at the replan rate (the ballbots at 50 Hz) predicts
    /// exactly as with the held error; on one whose balancing loop settles a deviation within
    /// the period (the two-wheeled robot's wheel) the plan no longer starts at an error the
    /// robot does not have (docs/replanning.md, "Predicting the modes that settle"). The
    /// default.
    #[default]
    FastModes,
}

/// Which position and velocity errors a replan blends out of its desired motion
/// (docs/replanning.md, "Gentle replanning").
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ReplanErrors {
    /// The measured deviation from the desired motion (what replanning did before issue 23
    /// item 2). It also "corrects" the current plan's own, feasible deviation (a balancing
    /// robot first moves backwards to go forwards), so replans from the very state the current
    /// plan predicted bend it anew every period: measured, this loop swings the ballbot to 26°
    /// undisturbed.
    Desired,
    /// The measured deviation from the *current plan*, plus what that plan is still blending
    /// out ([`Start::offset_at`](shapeplan_planner::Start::offset_at)), plus `drift` (0..=1)
    /// times the current plan's own deviation from its desired motion: a replan from the state
    /// the current plan predicted continues that plan, and the plan's drift from the desired
    /// path is returned a fraction `drift` per replan.
    CurrentPlan {
        /// The share of the current plan's own deviation from its desired motion each replan
        /// blends out (finite, 0..=1).
        drift: f64,
    },
}

/// The drift gain of [`Replan::gentle`] (docs/replanning.md, "Gentle replanning": 0.3 swings
/// the ballbot runs again, 0 leaves the plans' own drift uncorrected).
pub const DRIFT: f64 = 0.1;

/// Where a replan's shapes (and shape rates) start; its position and velocity always start at
/// the measured ones.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ShapeStart {
    /// At the measured shapes and rates (the formulation; the default).
    #[default]
    Measured,
    /// At the shapes and rates the controllers are commanded now (the current plan's): no jump
    /// in the commanded shapes, and the balancing controller keeps the lean error it is
    /// correcting (compared in docs/replanning.md).
    Commanded,
}

/// The default blend time `T_b` of a replan, s (docs/replanning.md, "Choosing the blend
/// times": 2 s against 1 s and 1.5 s halved the p95 of the largest deviation from the desired
/// path in a 40-trial study at 50 Hz).
pub const BLEND: f64 = 2.0;

/// The default shape blend time `T_s` of a replan, s: short against [`BLEND`] (the lean must
/// settle before the position does; `T_s/T_b = 0.4` already fails replans on the ballbot at
/// 50 Hz, docs/replanning.md).
pub const SHAPE_BLEND: f64 = 0.5;

/// The default blend time of the replans made once the desired motion has ended, s
/// ([`Replan::hold_blend`]; docs/replanning.md, "The blend once the motion has ended": on item
/// 2's table every hold blend from 2.25 s to 3 s meets the four criteria on all thirteen rows,
/// 2 s misses body-arms' final error and 4 s body-line-pushed's; 2.5 s is the middle).
pub const HOLD_BLEND: f64 = 2.5;

impl Replan {
    /// Replanning at `hz` with the other defaults: gentle replanning ([`Self::gentle`]) without
    /// the arms' share of the outer loop, the hand-over predicted on the designed loop's fast
    /// modes ([`Prediction::FastModes`]), the setting measured safest on every system and
    /// experiment (docs/replanning.md, "Replanning's defaults").
    pub fn at(hz: f64) -> Self {
        Self {
            hz,
            horizon: None,
            blend: BLEND,
            hold_blend: HOLD_BLEND,
            kind: BlendKind::Responsive {
                shape_blend: SHAPE_BLEND,
            },
            timing: Timing::Measured,
            shapes_from: ShapeStart::Measured,
            predict: true,
            warm_start: false,
            max_iters: None,
            // Set by `gentle` below, which holds gentle replanning's values in one place.
            errors: ReplanErrors::Desired,
            continuous_acceleration: false,
            prediction: Prediction::FastModes,
            shape_anchor: None,
            arm_outer_loop: false,
            estimate: 0.0,
            correction: Correction::Shared,
        }
        .gentle()
    }

    /// These settings with gentle replanning (docs/replanning.md, "Gentle replanning"): errors
    /// against the current plan ([`ReplanErrors::CurrentPlan`] with [`DRIFT`]) and a hand-over
    /// continuous in the shape accelerations (`continuous_acceleration`); the prediction is
    /// left as it is. The default of [`Self::at`].
    pub fn gentle(mut self) -> Self {
        self.errors = ReplanErrors::CurrentPlan { drift: DRIFT };
        self.continuous_acceleration = true;
        self
    }

    /// These settings with the formulation before gentle replanning: errors against the
    /// desired motion ([`ReplanErrors::Desired`]) and no hand-over continuity in the shape
    /// accelerations (`--replan-anchor desired`; docs/replanning.md, "Gentle replanning").
    pub fn from_desired(mut self) -> Self {
        self.errors = ReplanErrors::Desired;
        self.continuous_acceleration = false;
        self
    }

    /// Sets the blend's kind from the parts a scenario file or the command line gives:
    /// `smooth` (`Some(true)` the smooth blend, `Some(false)` the responsive one, `None` keep the
    /// kind unless a shape blend is given) and `shape_blend` (the responsive blend's `T_s`; where
    /// `None`, the current one, else [`SHAPE_BLEND`]). A shape blend on the smooth blend is an
    /// error naming `replan.shape_blend` (the value itself is checked by [`Self::validate`]).
    pub fn with_blend_kind(
        mut self,
        smooth: Option<bool>,
        shape_blend: Option<f64>,
    ) -> Result<Self, SimError> {
        let current = match self.kind {
            BlendKind::Responsive { shape_blend } => Some(shape_blend),
            BlendKind::Smooth => None,
        };
        self.kind = match (smooth, shape_blend) {
            (Some(true), Some(_)) => {
                return Err(SimError::Setting {
                    field: "replan.shape_blend",
                    reason: "applies to the responsive blend only".into(),
                });
            }
            (Some(true), None) => BlendKind::Smooth,
            (None, None) => self.kind,
            (_, ts) => BlendKind::Responsive {
                shape_blend: ts.or(current).unwrap_or(SHAPE_BLEND),
            },
        };
        Ok(self)
    }

    /// Checks the settings against the control rate; returns control ticks per replan.
    pub fn validate(&self, control_hz: f64) -> Result<usize, SimError> {
        positive("replan.hz", self.hz)?;
        positive("replan.blend", self.blend)?;
        positive("replan.hold_blend", self.hold_blend)?;
        if let BlendKind::Responsive { shape_blend } = self.kind {
            positive("replan.shape_blend", shape_blend)?;
        }
        if let Some(h) = self.horizon {
            positive("replan.horizon", h)?;
        }
        if let ReplanErrors::CurrentPlan { drift } = self.errors
            && !(drift.is_finite() && (0.0..=1.0).contains(&drift))
        {
            return Err(SimError::Setting {
                field: "replan.errors.drift",
                reason: format!("{drift} must be finite and in 0..=1"),
            });
        }
        if let Some(a) = self.shape_anchor {
            positive("replan.shape_penalty", a.weight)?;
        }
        nonneg("replan.estimate", self.estimate)?;
        if self.max_iters == Some(0) {
            return Err(SimError::Setting {
                field: "replan.max_iters",
                reason: "must be >= 1".into(),
            });
        }
        whole_multiple("replan.hz", control_hz, self.hz, || {
            format!(
                "the control rate ({control_hz} Hz) must be a whole multiple of it, got {}",
                self.hz
            )
        })
    }
}

/// What the replanning did over a run.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ReplanStats {
    /// Plans attempted.
    pub replans: usize,
    /// Plans that took longer than the replan period.
    pub deadline_misses: usize,
    /// Plans the planner refused or found not executable (the previous plan was kept).
    pub failures: usize,
    /// Of [`Self::failures`]: plans that sent an actuated shape (an arm) beyond its bound, the
    /// plan's `shape_bound_deg` (docs/replanning.md, "The arms under replanning").
    pub out_of_range: usize,
    /// Measured planning time of each attempt, s.
    pub times_s: Vec<f64>,
}

impl ReplanStats {
    /// The `p`-quantile (0..=1, nearest rank) of the planning times, s; 0 without replans.
    pub fn time_quantile(&self, p: f64) -> f64 {
        shapeplan_core::numeric::quantile_of(&self.times_s, p).unwrap_or(0.0)
    }
}

/// Simulates the closed loop with replanning: `reference` (planned from rest before the run)
/// is tracked until the first replan; then every `settings.replan` period the planner plans
/// `desired` with `request` on `model` from the measured state. Without
/// `settings.replan` this is [`simulate`](crate::simulate).
pub fn simulate_replanning<Sys, const NX: usize, const NS: usize, const N: usize>(
    plant: &Sys,
    model: &Sys,
    reference: &PlanReference<NX, NS, N>,
    desired: &Trajectory,
    request: &Request,
    options: &PlantOptions,
    settings: &LoopSettings,
) -> Result<SimResult<NX, NS, N>, SimError>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    settings.validate()?;
    let Some(replan) = settings.replan.clone() else {
        return crate::simulate(plant, model, reference, options, settings);
    };
    let every = replan.validate(settings.control.control_hz)?;
    // The arms' share of the outer loop, as the replan settings ask.
    let mut owned = settings.clone();
    owned.control.arm_outer_loop &= replan.arm_outer_loop;
    let settings = &owned;
    let dt_c = 1.0 / settings.control.control_hz;
    let period = every as f64 * dt_c;
    let end = desired.duration();
    let mut current = reference.clone();
    let mut pending: Option<(usize, PlanReference<NX, NS, N>, Option<Start>)> = None;
    // The start the current plan was made from (its errors, blended out along its desired
    // motion); `None` for the plan made from rest.
    let mut carried: Option<Start> = None;
    let mut stats = ReplanStats::default();
    // A replan from a pushed state may need more lean than the linear region of Sec. IV-E
    // allows; refusing it would leave the robot on a stale plan exactly when it needs a new
    // one, so replans only refuse floor contact (the plan's `feasible`).
    let request = request.clone().with_allow_nonlinear(true);
    let request = match replan.max_iters {
        Some(n) => request.with_max_iters(n).map_err(|e| SimError::Setting {
            field: "replan.max_iters",
            reason: e.to_string(),
        })?,
        None => request,
    };
    let mut error = None;
    // With the closed-loop prediction: the designed loop's transition over one period.
    let predict = replan.predict && replan.timing == Timing::Budget;
    // The designed loop over one control tick, built once for whatever needs it: the
    // closed-loop and fast modes' predictions (over a period) and the estimate (per tick).
    let closed_predict = predict
        && matches!(
            replan.prediction,
            Prediction::ClosedLoop | Prediction::FastModes
        );
    let one = if closed_predict || replan.estimate > 0.0 {
        Some(crate::stability::closed_loop_transition::<Sys, NX, NS, N>(
            model,
            &settings.control,
        )?)
    } else {
        None
    };
    let over_period =
        |one: &crate::stability::ClosedLoop| (period_transition(one, every), one.arms.clone());
    let transition = match (&one, replan.prediction) {
        (Some(one), Prediction::ClosedLoop) if predict => Some(over_period(one)),
        _ => None,
    };
    // With the fast modes' prediction: the correction to the held error, `None` without a
    // fast mode (the held error, bit for bit).
    let fast = match (&one, replan.prediction) {
        (Some(one), Prediction::FastModes) if predict => {
            let (m, arms) = over_period(one);
            crate::stability::fast_mode_correction(&m).map(|g| (g, arms))
        }
        _ => None,
    };
    // With `estimate`: the replans start from the observer's state, not the measurement's.
    let mut estimate = match &one {
        Some(one) if replan.estimate > 0.0 => Some(crate::estimate::Estimate::<N, NS>::new(
            one,
            &settings.control,
            replan.estimate,
        )?),
        _ => None,
    };
    // With `warm_start`: the newest feasible plan's gain, the next replan's start.
    let mut last_k = None;
    let mut result = run_loop(
        plant,
        model,
        reference.duration(),
        &reference.at(0.0),
        options,
        settings,
        |k, t, qm, qdm, controller| {
            let (integral, filtered) = controller;
            let mut before = None;
            if let Some((from, _, _)) = &pending
                && k >= *from
                && let Some((_, next, start)) = pending.take()
            {
                if estimate.is_some() {
                    before = Some(current.at(t));
                }
                current = next;
                carried = start;
            }
            // The current plan now (what this tick tracks; the replan below only sets `pending`).
            let now = current.at(t);
            let (qm, qdm) = match estimate.as_mut() {
                Some(e) => {
                    e.update((qm, qdm), &now, before.as_ref(), controller);
                    e.state(&now)
                }
                None => (*qm, *qdm),
            };
            let (qm, qdm) = (&qm, &qdm);
            if k > 0 && k % every == 0 && error.is_none() {
                // Budget timing hands the plan over one period later: plan for that instant,
                // from the measured state moved on by what the current plan does meanwhile.
                let tp = if predict { t + period } else { t };
                // Once the desired motion has ended, the hold's own (longer) blend.
                let blend = if tp >= end {
                    replan.hold_blend
                } else {
                    replan.blend
                };
                let horizon =
                    replan
                        .horizon
                        .unwrap_or(if end - tp > blend { end - tp } else { blend });
                let clock = Instant::now();
                let (mut q0, mut qd0) = (*qm, *qdm);
                // The current plan at the new plan's start.
                let then = current.at(tp);
                if predict {
                    match &transition {
                        None => {
                            q0 += then.q - now.q;
                            qd0 += then.qd - now.qd;
                            if let Some((g, arms)) = &fast {
                                // The fast modes' part carried through the loop.
                                let c = g * deviation(qm, qdm, &now, arms, integral, filtered);
                                for i in 0..N {
                                    q0[i] += c[i];
                                    qd0[i] += c[N + i];
                                }
                            }
                        }
                        Some((m, arms)) => {
                            // z = [q − q^p, q̇ − q̇^p, ∫e, filtered] carried over the period.
                            let z = m * deviation(qm, qdm, &now, arms, integral, filtered);
                            // Shapes and every rate from the closed loop; the positions
                            // keep their measured error (the outer loop's slow mode, which
                            // friction and pushes hold where the model would remove it).
                            for i in 0..N {
                                if i >= NX {
                                    q0[i] = then.q[i] + z[i];
                                }
                                qd0[i] = then.qd[i] + z[N + i];
                            }
                            for i in 0..NX {
                                q0[i] += then.q[i] - now.q[i];
                            }
                        }
                    }
                }
                if replan.shapes_from == ShapeStart::Commanded {
                    for i in NX..N {
                        q0[i] = then.q[i];
                        qd0[i] = then.qd[i];
                    }
                }
                let made = Start::new(tp, horizon, q0.as_slice().to_vec(), qd0.as_slice().to_vec())
                    .and_then(|s| s.with_blend(blend))
                    .and_then(|s| s.with_kind(replan.kind))
                    .map(|s| s.with_correction(replan.correction))
                    .and_then(|s| match replan.errors {
                        ReplanErrors::Desired => Ok(s),
                        ReplanErrors::CurrentPlan { drift } => {
                            let (e0, e1) = plan_errors(
                                model,
                                desired,
                                carried.as_ref(),
                                tp,
                                drift,
                                (&q0, &qd0),
                                &then,
                            );
                            s.with_errors(e0, e1)
                        }
                    })
                    .and_then(|s| {
                        if replan.continuous_acceleration {
                            s.with_shape_acceleration((NX..N).map(|i| then.qdd[i]).collect())
                        } else {
                            Ok(s)
                        }
                    })
                    .and_then(|s| match replan.shape_anchor {
                        None => Ok(s),
                        Some(anchor) => {
                            let source = match anchor.to {
                                AnchorPlan::CurrentPlan => &current,
                                AnchorPlan::FirstPlan => reference,
                            };
                            s.with_shape_reference(shape_reference::<NX, NS, N>(
                                source,
                                anchor,
                                tp,
                                horizon,
                                request.dt(),
                            ))
                        }
                    })
                    .and_then(|s| {
                        let start = s.clone();
                        shapeplan_planner::plan(
                            model,
                            desired,
                            &request
                                .clone()
                                .with_start(Some(s))
                                .with_warm_start(last_k.clone())?,
                        )
                        .map(|p| (p, start))
                    });
                let took = clock.elapsed().as_secs_f64();
                stats.replans += 1;
                stats.times_s.push(took);
                let missed = took > period;
                stats.deadline_misses += usize::from(missed);
                match made {
                    // A plan that sends an arm beyond its bound is a failed replan, not
                    // executed (the previous plan is kept).
                    Ok((p, _))
                        if p.feasible
                            && !arms_within_bounds(NS - NX, &p.peak_shape, &p.shape_bound_deg) =>
                    {
                        stats.failures += 1;
                        stats.out_of_range += 1;
                    }
                    Ok((p, start)) if p.feasible => {
                        if replan.warm_start {
                            last_k = Some(p.k.clone());
                        }
                        let v0 = SVector::<f64, NX>::from_fn(|i, _| qd0[i]);
                        match PlanReference::from_plan_moving(&p, &v0) {
                            Ok(r) => {
                                let r = r.starting_at(tp);
                                let from = match replan.timing {
                                    Timing::Budget => Some(k + every),
                                    Timing::Measured if missed => None,
                                    Timing::Measured => {
                                        Some(k + ((took / dt_c).ceil() as usize).max(1))
                                    }
                                };
                                if let Some(from) = from {
                                    pending = Some((from, r, Some(start)));
                                }
                            }
                            Err(e) => error = Some(e),
                        }
                    }
                    _ => stats.failures += 1,
                }
            }
            now
        },
    )?;
    if let Some(e) = error {
        return Err(e);
    }
    result.metrics.replan = Some(stats);
    Ok(result)
}

/// The designed closed loop's transition over one replan period of `every` control ticks
/// (`Φ_cl^P`), from its transition over one tick ([`crate::stability::closed_loop_transition`]).
fn period_transition(one: &crate::stability::ClosedLoop, every: usize) -> DMatrix<f64> {
    let mut m = DMatrix::<f64>::identity(one.matrix.nrows(), one.matrix.ncols());
    for _ in 0..every {
        m = &one.matrix * m;
    }
    m
}

/// The closed loop's state `z = [q − q^p, q̇ − q̇^p, ∫e_arms, filtered_arms]`: the measured
/// deviation from the plan at `now` and the controllers' own state on `arms`.
fn deviation<const NS: usize, const N: usize>(
    qm: &SVector<f64, N>,
    qdm: &SVector<f64, N>,
    now: &crate::control::RefState<N>,
    arms: &[usize],
    integral: &SVector<f64, NS>,
    filtered: &SVector<f64, NS>,
) -> DVector<f64> {
    let na = arms.len();
    let mut z = DVector::<f64>::zeros(2 * N + 2 * na);
    for i in 0..N {
        z[i] = qm[i] - now.q[i];
        z[N + i] = qdm[i] - now.qd[i];
    }
    for (j, &a) in arms.iter().enumerate() {
        z[2 * N + j] = integral[a];
        z[2 * N + na + j] = filtered[a];
    }
    z
}

/// The errors a replan at `tp` blends out with [`ReplanErrors::CurrentPlan`]: the start's
/// deviation from the current plan (`then`, the current plan at `tp`), plus the offset the
/// current plan's desired motion still carries at `tp` (`carried`, the start it was made from;
/// none for the plan from rest), plus `drift` times the current plan's deviation from that
/// desired motion (`q_x` units; positions and velocities).
fn plan_errors<Sys, const NX: usize, const NS: usize, const N: usize>(
    model: &Sys,
    desired: &Trajectory,
    carried: Option<&Start>,
    tp: f64,
    drift: f64,
    (q0, qd0): (&SVector<f64, N>, &SVector<f64, N>),
    then: &crate::control::RefState<N>,
) -> (Vec<f64>, Vec<f64>)
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let (off0, off1) = carried
        .and_then(|c| c.offset_at(tp - c.time()))
        .unwrap_or_else(|| (vec![0.0; NX], vec![0.0; NX]));
    let jet = desired.eval(tp);
    let to_qx = |w: &nalgebra::Vector2<f64>| {
        model.position_at_rest(&SVector::<f64, NX>::from_fn(|i, _| w[i]))
    };
    let (dx, dv) = (to_qx(&jet.d[0]), to_qx(&jet.d[1]));
    let e0 = (0..NX)
        .map(|i| q0[i] - then.q[i] + off0[i] + drift * (then.q[i] - dx[i] - off0[i]))
        .collect();
    let e1 = (0..NX)
        .map(|i| qd0[i] - then.qd[i] + off1[i] + drift * (then.qd[i] - dv[i] - off1[i]))
        .collect();
    (e0, e1)
}

/// The reference shapes of a [`ShapeAnchor`] for a plan starting at `tp` over `horizon` s at
/// step `dt`: `source`'s shapes at each sample (the current plan's over its overlap with the
/// horizon; the first plan's over the whole horizon, held at its end), and the anchor's weight
/// on the shapes it names.
fn shape_reference<const NX: usize, const NS: usize, const N: usize>(
    source: &PlanReference<NX, NS, N>,
    anchor: ShapeAnchor,
    tp: f64,
    horizon: f64,
    dt: f64,
) -> shapeplan_planner::ShapeReference {
    let steps = (horizon / dt).round() as usize;
    let last = match anchor.to {
        AnchorPlan::CurrentPlan => steps.min(((source.end() - tp) / dt + 1e-9).floor() as usize),
        AnchorPlan::FirstPlan => steps,
    };
    let samples = (0..=last)
        .map(|i| {
            let q = source.at(tp + i as f64 * dt).q;
            (NX..N).map(|j| q[j]).collect()
        })
        .collect();
    let weights = (0..NS)
        .map(|r| match anchor.shapes {
            AnchoredShapes::All => anchor.weight,
            AnchoredShapes::Actuated if r < NS - NX => anchor.weight,
            AnchoredShapes::Actuated => 0.0,
        })
        .collect();
    shapeplan_planner::ShapeReference { samples, weights }
}

/// Whether every actuated, unconstrained shape of a plan (an arm: `q_s = [q_sa, q_su]`, so the
/// first `actuated` shapes) peaks within its bound: `peak` the plan's peak |q_s| per shape, rad,
/// `bound_deg` its `shape_bound_deg` (the arm set's linear region; `None` on a constrained shape,
/// which follows its profile). Replans plan with `allow_nonlinear`, whose feasibility checks the
/// body's floor contact only, so without this a plan that sends the arms round and round is
/// executed (docs/replanning.md, "The arms under replanning").
fn arms_within_bounds(actuated: usize, peak: &[f64], bound_deg: &[Option<f64>]) -> bool {
    (0..actuated).all(|i| match bound_deg.get(i).copied().flatten() {
        Some(bound) => peak.get(i).is_none_or(|x| x.to_degrees() <= bound),
        None => true,
    })
}

#[cfg(test)]
mod tests {
    use super::arms_within_bounds;

    #[test]
    fn an_arm_beyond_its_bound_fails_the_plan_and_a_constrained_or_body_shape_does_not() {
        let deg = f64::to_radians;
        let bounds = [Some(55.0), None, Some(10.0)];
        // Two actuated shapes (the first bounded, the second constrained) and the body.
        assert!(arms_within_bounds(
            2,
            &[deg(54.9), deg(90.0), deg(25.0)],
            &bounds
        ));
        assert!(!arms_within_bounds(
            2,
            &[deg(55.1), deg(0.0), deg(0.0)],
            &bounds
        ));
        // The body's lean is the floor-contact check's, not this one's.
        assert!(arms_within_bounds(0, &[deg(25.0)], &[Some(10.0)]));
    }
}
