//! The closed loop: plant integration at the integration rate, controllers at the control rate
//! (zero-order hold in between), logging at every control tick.

use crate::SimError;
use crate::control::{Command, ControlSettings, Controller, RefState};
use crate::dynamics::{body_jacobian, forward_dynamics};
use crate::integrator::Integrator;
use crate::plant::{PlantOptions, Rng, nonneg, positive};
use nalgebra::{SVector, Vector3};
use shapeplan_core::ShapeAcceleratedSystem;
use shapeplan_core::numeric::cumulative_trapezoid;
use shapeplan_planner::Plan;

/// Simulation settings. Plain struct with documented defaults; [`LoopSettings::validate`] runs
/// before a simulation.
#[derive(Clone, Debug, PartialEq)]
pub struct LoopSettings {
    /// The controllers.
    pub control: ControlSettings,
    /// Integration rate, Hz; a whole multiple of the control rate. Default 2000.
    pub integration_hz: f64,
    /// Integrator. Default RK4.
    pub integrator: Integrator,
    /// Time simulated after the plan ends (holding its final state), s. Default 2.
    pub tail: f64,
    /// A body lean beyond this ends the run as a fall, degrees. Default 30 (floor contact).
    pub fall_deg: f64,
    /// Replan in the loop from the measured state (docs/replanning.md). Default `None`: the
    /// plan made before the run is tracked to the end, as in the paper.
    pub replan: Option<crate::replan::Replan>,
}

impl Default for LoopSettings {
    fn default() -> Self {
        Self {
            control: ControlSettings::default(),
            integration_hz: 2000.0,
            integrator: Integrator::Rk4,
            tail: 2.0,
            fall_deg: 30.0,
            replan: None,
        }
    }
}

impl LoopSettings {
    /// Checks the settings; returns the number of integration steps per control tick.
    pub fn validate(&self) -> Result<usize, SimError> {
        self.control.validate()?;
        positive("integration_hz", self.integration_hz)?;
        nonneg("tail", self.tail)?;
        positive("fall_deg", self.fall_deg)?;
        if let Some(r) = &self.replan {
            r.validate(self.control.control_hz)?;
        }
        whole_multiple(
            "integration_hz",
            self.integration_hz,
            self.control.control_hz,
            || {
                format!(
                    "must be a whole multiple of control_hz ({}), got {}",
                    self.control.control_hz, self.integration_hz
                )
            },
        )
    }
}

/// `fast / slow` if it is a whole number ≥ 1 (to 1e-9), else a setting error for `field`.
pub(crate) fn whole_multiple(
    field: &'static str,
    fast: f64,
    slow: f64,
    reason: impl FnOnce() -> String,
) -> Result<usize, SimError> {
    let ratio = fast / slow;
    let n = ratio.round();
    if n < 1.0 || (ratio - n).abs() > 1e-9 * ratio {
        return Err(SimError::Setting {
            field,
            reason: reason(),
        });
    }
    Ok(n as usize)
}

/// A plan as a reference signal: `q^p, q̇^p, q̈^p` on the plan's sample grid, linearly
/// interpolated in between (the plan is sampled at 100 Hz from C⁴ signals, so the interpolation
/// error is ~h²/8·|q⃛| ≪ the tracking errors) and held at rest after the end.
#[derive(Clone, Debug)]
pub struct PlanReference<const NX: usize, const NS: usize, const N: usize> {
    dt: f64,
    states: Vec<RefState<N>>,
    start: f64,
}

impl<const NX: usize, const NS: usize, const N: usize> PlanReference<NX, NS, N> {
    /// From a plan. `q̇_x^p` is the trapezoidal integral of `q̈_x^p` (the planner's own
    /// integration scheme for the velocity), starting at rest.
    pub fn from_plan(plan: &Plan) -> Result<Self, SimError> {
        Self::from_plan_moving(plan, &SVector::zeros())
    }

    /// The plan of a phase that starts moving at `q̇_x(0) = v0` (as the planner integrates it).
    pub fn from_plan_moving(plan: &Plan, v0: &SVector<f64, NX>) -> Result<Self, SimError> {
        let n = plan.t.len();
        if n < 2 || plan.qx.ncols() != NX || plan.qs[0].ncols() != NS {
            return Err(SimError::Setting {
                field: "plan",
                reason: format!(
                    "expected ≥ 2 samples of {NX} positions and {NS} shapes, got {} × ({}, {})",
                    n,
                    plan.qx.ncols(),
                    plan.qs[0].ncols()
                ),
            });
        }
        let dt = plan.t[1] - plan.t[0];
        let mut states = Vec::with_capacity(n);
        let vx: [Vec<f64>; NX] = std::array::from_fn(|i| {
            cumulative_trapezoid(n, v0[i], |_| dt, |k| plan.qx_ddot[(k, i)])
        });
        for k in 0..n {
            let v = SVector::<f64, NX>::from_fn(|i, _| vx[i][k]);
            let pick = |x: &SVector<f64, NX>, s: &nalgebra::DMatrix<f64>| {
                SVector::<f64, N>::from_fn(|i, _| if i < NX { x[i] } else { s[(k, i - NX)] })
            };
            let qx = SVector::<f64, NX>::from_fn(|i, _| plan.qx[(k, i)]);
            let ax = SVector::<f64, NX>::from_fn(|i, _| plan.qx_ddot[(k, i)]);
            states.push(RefState {
                q: pick(&qx, &plan.qs[0]),
                qd: pick(&v, &plan.qs[1]),
                qdd: pick(&ax, &plan.qs[2]),
            });
        }
        Ok(Self {
            dt,
            states,
            start: 0.0,
        })
    }

    /// The same reference starting at `start` s of the run (a plan made in the loop: its
    /// sample 0 is the instant it was measured at).
    pub fn starting_at(mut self, start: f64) -> Self {
        self.start = start;
        self
    }

    /// This plan followed by `next` (same sample step; `next`'s first sample replaces this
    /// one's last, they describe the same instant).
    pub fn then(mut self, next: Self) -> Result<Self, SimError> {
        if (next.dt - self.dt).abs() > 1e-12 * self.dt {
            return Err(SimError::Setting {
                field: "plan",
                reason: format!("phases sampled at {} and {} s", self.dt, next.dt),
            });
        }
        self.states.pop();
        self.states.extend(next.states);
        Ok(self)
    }

    /// Duration of the plan, s.
    pub fn duration(&self) -> f64 {
        self.dt * (self.states.len() - 1) as f64
    }

    /// The run's time at which the plan ends, s (its start plus [`Self::duration`]).
    pub fn end(&self) -> f64 {
        self.start + self.duration()
    }

    /// The reference at time `t` of the run (interpolated; after the end: the last
    /// configuration at rest).
    pub fn at(&self, t: f64) -> RefState<N> {
        let last = self.states.len() - 1;
        let s = ((t - self.start) / self.dt).max(0.0);
        let k = s.floor() as usize;
        if k >= last {
            let mut r = self.states[last];
            r.qd = SVector::zeros();
            r.qdd = SVector::zeros();
            return r;
        }
        let f = s - k as f64;
        let (a, b) = (&self.states[k], &self.states[k + 1]);
        RefState {
            q: a.q * (1.0 - f) + b.q * f,
            qd: a.qd * (1.0 - f) + b.qd * f,
            qdd: a.qdd * (1.0 - f) + b.qdd * f,
        }
    }
}

/// One logged control tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample<const NX: usize, const NS: usize, const N: usize> {
    /// Time, s.
    pub t: f64,
    /// True configuration.
    pub q: SVector<f64, N>,
    /// True velocity.
    pub qd: SVector<f64, N>,
    /// Planned configuration.
    pub q_planned: SVector<f64, N>,
    /// Simulated world position, m.
    pub world: SVector<f64, NX>,
    /// Planned world position, m.
    pub world_planned: SVector<f64, NX>,
    /// The controller's command (inputs, compensation, desired shapes).
    pub command: Command<NS, N>,
}

/// How a run ended (not an error: a fall is a result).
#[derive(Clone, Debug, PartialEq)]
pub enum SimStatus {
    /// Ran to the end.
    Completed,
    /// The body leaned past the fall angle.
    Fell {
        /// When, s.
        t: f64,
        /// The lean, degrees.
        lean_deg: f64,
    },
    /// The dynamics could not be evaluated (state left the model's domain).
    Failed {
        /// When, s.
        t: f64,
        /// Why.
        reason: String,
    },
}

impl SimStatus {
    /// `completed`, `fell` or `failed`.
    pub fn as_str(&self) -> &'static str {
        match self {
            SimStatus::Completed => "completed",
            SimStatus::Fell { .. } => "fell",
            SimStatus::Failed { .. } => "failed",
        }
    }
}

/// Summary figures of a run. Angles in degrees, positions in metres.
#[derive(Clone, Debug, PartialEq)]
pub struct Metrics {
    /// RMS of `‖world − world^p‖` over every tick, m.
    pub rmse_world: f64,
    /// Largest `‖world − world^p‖`, m.
    pub max_error: f64,
    /// `‖world − world^p‖` at the last tick, m.
    pub final_error: f64,
    /// Peak `|q_s^c|` per shape (applied), degrees.
    pub peak_compensation_deg: Vec<f64>,
    /// Peak `|q_s^d − q_s|` per shape, degrees.
    pub peak_shape_error_deg: Vec<f64>,
    /// Peak `|τ|` per actuated coordinate (`q_x` then `q_sa`), N·m.
    pub peak_torque: Vec<f64>,
    /// Largest body lean `max |φ|`, degrees.
    pub max_lean_deg: f64,
    /// Control ticks with a clipped compensation.
    pub saturated_ticks: usize,
    /// Control ticks in total.
    pub ticks: usize,
    /// The replanning's figures, when the run replanned.
    pub replan: Option<crate::replan::ReplanStats>,
}

/// A finished run.
#[derive(Clone, Debug)]
pub struct SimResult<const NX: usize, const NS: usize, const N: usize> {
    /// How it ended.
    pub status: SimStatus,
    /// Every control tick.
    pub samples: Vec<Sample<NX, NS, N>>,
    /// The summary.
    pub metrics: Metrics,
}

/// Simulates the closed loop of Fig. 4: `plant` is integrated, `model` is what the controllers
/// were designed on (they may differ: parameter mismatch), the plan's `reference` is tracked.
/// The hot loop allocates nothing: the log is reserved up front, everything else is fixed-size.
pub fn simulate<Sys, const NX: usize, const NS: usize, const N: usize>(
    plant: &Sys,
    model: &Sys,
    reference: &PlanReference<NX, NS, N>,
    options: &PlantOptions,
    settings: &LoopSettings,
) -> Result<SimResult<NX, NS, N>, SimError>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    run_loop(
        plant,
        model,
        reference.duration(),
        &reference.at(0.0),
        options,
        settings,
        |_, t, _, _, _| reference.at(t),
    )
}

/// The loop of [`simulate`], its reference given per tick by `reference(tick, t, q_measured,
/// q̇_measured, controller_state)` (the replanning loop makes new plans there;
/// `controller_state` is the controllers' own state before this tick's update, the arms' error
/// integrals and filtered compensation, [`Controller::state`]); the run lasts `duration` plus
/// the tail and starts at `r0` (plus the initial offset).
pub(crate) fn run_loop<Sys, const NX: usize, const NS: usize, const N: usize>(
    plant: &Sys,
    model: &Sys,
    duration: f64,
    r0: &RefState<N>,
    options: &PlantOptions,
    settings: &LoopSettings,
    mut reference: impl FnMut(
        usize,
        f64,
        &SVector<f64, N>,
        &SVector<f64, N>,
        &(SVector<f64, NS>, SVector<f64, NS>),
    ) -> RefState<N>,
) -> Result<SimResult<NX, NS, N>, SimError>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let sub = settings.validate()?;
    options.validate()?;
    let friction = crate::plant::declared_friction(plant, options)?;
    let mut ctl = Controller::<Sys, NX, NS, N>::new(model, &settings.control)?;
    // The designed loops at this rate, on the nominal model: refused when unstable.
    crate::stability::require_stable::<Sys, NX, NS, N>(model, settings)?;
    let dt_c = 1.0 / settings.control.control_hz;
    let h = dt_c / sub as f64;
    let total = duration + settings.tail;
    let ticks = (total / dt_c).round() as usize;
    let mut q = r0.q;
    let offset = SVector::<f64, NX>::from_fn(|i, _| options.initial_offset[i.min(1)]);
    let dq0 = plant.position_at_rest(&offset);
    for i in 0..NX {
        q[i] += dq0[i];
    }
    let mut qd = r0.qd;
    let mut rng = options.noise.map(|n| (Rng::new(n.seed), n));
    let mut samples = Vec::with_capacity(ticks + 1);
    let mut status = SimStatus::Completed;
    let fall = settings.fall_deg.to_radians();
    let split = |q: &SVector<f64, N>| {
        (
            SVector::<f64, NX>::from_fn(|i, _| q[i]),
            SVector::<f64, NS>::from_fn(|i, _| q[NX + i]),
        )
    };
    for k in 0..=ticks {
        let t = k as f64 * dt_c;
        let (mut qm, mut qdm) = (q, qd);
        if let Some((g, n)) = rng.as_mut() {
            for i in 0..N {
                qm[i] += n.angle_std * g.normal();
                qdm[i] += n.rate_std * g.normal();
            }
        }
        let r = reference(k, t, &qm, &qdm, &ctl.state());
        let command = ctl.update(&qm, &qdm, &r);
        let (qx, qs) = split(&q);
        let (px, ps) = split(&r.q);
        samples.push(Sample {
            t,
            q,
            qd,
            q_planned: r.q,
            world: plant.world_position(&qx, &qs),
            world_planned: model.world_position(&px, &ps),
            command,
        });
        let lean = (N - NX..N).fold(0.0_f64, |m, i| m.max(q[i].abs()));
        if lean > fall {
            status = SimStatus::Fell {
                t,
                lean_deg: lean.to_degrees(),
            };
            break;
        }
        if k == ticks {
            break;
        }
        for j in 0..sub {
            let ts = t + j as f64 * h;
            // External forces are held over each integration step (sampled at its start), so
            // the RK4 stages see a smooth right-hand side.
            let push = options.push.filter(|p| p.active(ts));
            let step = settings.integrator.step(&mut q, &mut qd, h, |q, v| {
                let mut f = command.tau;
                crate::plant::add_friction(&friction, v, &mut f);
                if let Some(p) = &push {
                    let body = plant.lean_body();
                    let j = body_jacobian::<Sys, NX, NS, N>(plant, q, body).ok_or(
                        SimError::Setting {
                            field: "push",
                            reason: format!("the system has no lean body with index {body}"),
                        },
                    )?;
                    f += j.transpose() * Vector3::new(p.force[0], p.force[1], 0.0);
                }
                forward_dynamics::<Sys, NX, NS, N>(plant, q, v, &f)
            });
            if let Err(e) = step {
                if matches!(e, SimError::Setting { .. }) {
                    return Err(e);
                }
                status = SimStatus::Failed {
                    t: ts,
                    reason: e.to_string(),
                };
                break;
            }
        }
        if matches!(status, SimStatus::Failed { .. }) {
            break;
        }
    }
    let metrics = metrics(&samples);
    Ok(SimResult {
        status,
        samples,
        metrics,
    })
}

fn metrics<const NX: usize, const NS: usize, const N: usize>(s: &[Sample<NX, NS, N>]) -> Metrics {
    let err = |x: &Sample<NX, NS, N>| (x.world - x.world_planned).norm();
    let n = s.len().max(1) as f64;
    let mut peak_c = vec![0.0_f64; NS];
    let mut peak_e = vec![0.0_f64; NS];
    let mut peak_t = vec![0.0_f64; N - NX];
    let mut max_lean = 0.0_f64;
    for x in s {
        for i in 0..NS {
            peak_c[i] = peak_c[i].max(x.command.qs_c[i].abs().to_degrees());
            peak_e[i] = peak_e[i].max((x.command.qs_d[i] - x.q[NX + i]).abs().to_degrees());
        }
        for i in 0..N - NX {
            peak_t[i] = peak_t[i].max(x.command.tau[i].abs());
        }
        for i in N - NX..N {
            max_lean = max_lean.max(x.q[i].abs().to_degrees());
        }
    }
    Metrics {
        rmse_world: (s.iter().map(|x| err(x).powi(2)).sum::<f64>() / n).sqrt(),
        max_error: s.iter().map(err).fold(0.0, f64::max),
        final_error: s.last().map(err).unwrap_or(0.0),
        peak_compensation_deg: peak_c,
        peak_shape_error_deg: peak_e,
        peak_torque: peak_t,
        max_lean_deg: max_lean,
        saturated_ticks: s.iter().filter(|x| x.command.saturated).count(),
        ticks: s.len(),
        replan: None,
    }
}
