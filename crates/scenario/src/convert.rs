//! From the file to the typed [`Problem`]: every check the run would make, each error pointing
//! at the key it is about.

use crate::{Scenario, ScenarioError};
use shapeplan_collocation::{CollocationError, CollocationSettings};
use shapeplan_core::Contributions;
use shapeplan_planner::{PlanError, Request};
use shapeplan_problem::{Output, Problem, SystemChoice, TrajectorySpec, registry};
use shapeplan_sim::{Mismatch, Noise, PlantFriction, Push, SimError};

use crate::schema::{FrictionSetting, NoiseSetting};

/// The seed of a run's sensor noise when none is given.
pub const DEFAULT_SEED: u64 = 1;

impl Scenario {
    /// The problem the file describes, checked as the run would check it: the system (name,
    /// preset, parameters), the trajectory, the constrained shapes (names and profiles), the
    /// contribution ratios against the system's shape sets, and every setting of the
    /// `[planner]`, `[collocation]` and `[simulation]` tables. What the file leaves out takes
    /// the defaults of [`Problem::default`].
    pub fn problem(&self) -> Result<Problem, ScenarioError> {
        let system = self.system_choice()?;
        let info = system.info().map_err(|e| self.system_error(e))?;
        let trajectory = match &self.spec.trajectory {
            Some(t) => t.get_ref().clone(),
            None => TrajectorySpec::default(),
        };
        let total = trajectory
            .build(self.doc.limits())
            .map_err(|e| {
                // At the offending key (`to = [1, 2, 3]`) when the document has it, else at
                // the trajectory.
                let key = e
                    .field
                    .strip_prefix("trajectory.")
                    .map(|k| k.split(['[', '.']).next().unwrap_or(k));
                let span = match key.and_then(|k| self.doc.key_span(&format!("trajectory.{k}"))) {
                    Some((k, _)) => k,
                    None => self.spec.trajectory.as_ref().map_or(0..0, |t| t.span()),
                };
                self.error_at(span, &e.field, e.reason)
            })?
            .duration();
        let shapes = info.shapes();
        let constraints = self
            .spec
            .constrain
            .iter()
            .enumerate()
            .map(|(i, c)| {
                c.get_ref()
                    .resolve(&shapes, total)
                    .map_err(|(field, reason)| {
                        let field = match field {
                            "shape" => format!("constrain[{i}].shape"),
                            _ => format!("constrain[{i}]"),
                        };
                        self.error_at(c.span(), &field, reason)
                    })?;
                Ok(c.get_ref().clone())
            })
            .collect::<Result<Vec<_>, ScenarioError>>()?;
        let planner = self.planner()?;
        if let Some(c) = &self.spec.contributions
            && let Err(e) = planner.contributions().ratios_for(info.shape_sets)
        {
            return Err(self.error_at(c.span(), "contributions", e.to_string()));
        }
        let (collocation, init) = self.collocation()?;
        let simulation = self.simulation(&info)?;
        // A rate other than the default is checked here, before any work, so that a refusal
        // names the setting as written (`--control-hz` or `simulation.control_hz`); the default
        // rate is the run's to replace (docs/simulation.md, "Checked before they run").
        if simulation.settings.control.control_hz != shapeplan_sim::control::DEFAULT_CONTROL_HZ {
            let why = |reason: String| {
                self.error_at_path("simulation.control_hz", "simulation.control_hz", reason)
            };
            match shapeplan_problem::prepared::check_control_rate(&system, &simulation.settings) {
                Ok(_) => {}
                Err(shapeplan_problem::ProblemError::Sim(e @ SimError::Unstable { .. })) => {
                    return Err(why(e.to_string().replacen("setting `control_hz`: ", "", 1)));
                }
                Err(shapeplan_problem::ProblemError::Sim(SimError::Design { reason })) => {
                    return Err(why(format!(
                        "the balancing controller cannot be designed at {} Hz ({reason}); the default is 500 Hz",
                        shapeplan_problem::fmt::number(simulation.settings.control.control_hz)
                    )));
                }
                Err(e) => return Err(self.system_error(e)),
            }
        }
        // A state estimate too slow for the plant, named as written (the run would refuse it
        // only once it starts).
        match shapeplan_problem::prepared::check_estimate(&system, &simulation.settings) {
            Ok(()) => {}
            Err(shapeplan_problem::ProblemError::Sim(SimError::Setting { reason, .. })) => {
                let key = "simulation.replan.estimate";
                return Err(self.error_at_path(key, key, reason));
            }
            Err(e) => return Err(self.system_error(e)),
        }
        // An empty folder would write into the working directory, unasked.
        if self
            .spec
            .output
            .dir
            .as_ref()
            .is_some_and(|d| d.as_os_str().is_empty())
        {
            return Err(self.error_at_key(
                "output",
                "dir",
                "must name a folder (`.` for the working directory), got an empty string",
            ));
        }
        Ok(Problem {
            system,
            trajectory,
            constraints,
            planner,
            collocation,
            init,
            simulation,
            output: Output {
                dir: self.spec.output.dir.clone(),
                plot: self.spec.output.plot.unwrap_or(false),
                animate: self.spec.output.animate.unwrap_or(false),
            },
            limits: *self.doc.limits(),
        })
    }

    /// The system, preset and overrides of the file (the registry's default system when it
    /// names none).
    pub(crate) fn system_choice(&self) -> Result<SystemChoice, ScenarioError> {
        let entry = match &self.spec.system {
            Some(name) => registry::find(name.get_ref()).map_err(|e| self.system_error(e))?,
            None => registry::DEFAULT,
        };
        Ok(SystemChoice {
            entry,
            preset: self.spec.preset.as_ref().map(|p| p.get_ref().clone()),
            overrides: self
                .spec
                .set
                .iter()
                .map(|(k, v)| (k.clone(), *v.get_ref()))
                .collect(),
        })
    }

    /// The planner request: `[planner]` over `Request::default()`, and the contributions,
    /// each setting through the request's validating setter (in the order the planner checks
    /// them), an error pointing at its key.
    pub(crate) fn planner(&self) -> Result<Request, ScenarioError> {
        let p = &self.spec.planner;
        let mut req = Request::default();
        if let Some(a) = p.allow_nonlinear {
            req = req.with_allow_nonlinear(a);
        }
        if let Some(o) = p.objective {
            req = req.with_objective(o);
        }
        if let Some(m) = p.method {
            req = req.with_method(m);
        }
        if let Some(c) = &self.spec.contributions {
            req = req.with_contributions(Contributions::new(
                c.get_ref().iter().map(|(k, v)| (k.clone(), *v)),
            ));
        }
        let at = |e: PlanError| match &e {
            PlanError::Setting { field, reason } => {
                self.error_at_key("planner", field, reason.clone())
            }
            _ => ScenarioError::File {
                file: self.doc.file().to_string(),
                reason: format!("[planner] {e}"),
            },
        };
        if let Some(dt) = p.dt {
            req = req.with_dt(dt).map_err(at)?;
        }
        if let Some(t) = p.j_tolerance {
            req = req.with_j_tolerance(t).map_err(at)?;
        }
        if let Some(t) = p.step_tolerance {
            req = req.with_step_tolerance(t).map_err(at)?;
        }
        if let Some(n) = p.max_iters {
            req = req.with_max_iters(n).map_err(at)?;
        }
        Ok(req)
    }

    /// The collocation settings: `[collocation]` over `CollocationSettings::default()` through their
    /// validating setters (an error pointing at its key), and the initial guess.
    pub(crate) fn collocation(
        &self,
    ) -> Result<(CollocationSettings, shapeplan_problem::Init), ScenarioError> {
        let c = &self.spec.collocation;
        let at = |e: CollocationError| match &e {
            CollocationError::Setting { field, reason } => {
                self.error_at_key("collocation", field, reason.clone())
            }
            _ => ScenarioError::File {
                file: self.doc.file().to_string(),
                reason: format!("[collocation] {e}"),
            },
        };
        let mut s = CollocationSettings::default();
        if let Some(n) = c.points {
            s = s.with_points(n).map_err(at)?;
        }
        if let Some(t) = c.transcription {
            s = s.with_transcription(t);
        }
        if let Some(e) = c.epsilon {
            s = s.with_epsilon(e).map_err(at)?;
        }
        if let Some(l) = c.lean_limit_deg {
            s = s.with_lean_limit_deg(l).map_err(at)?;
        }
        if let Some(t) = c.torque_limit {
            s = s.with_torque_limit(Some(t)).map_err(at)?;
        }
        if let Some(r) = c.rest_at_end {
            s = s.with_rest_at_end(r);
        }
        if let Some(n) = c.max_iters {
            s = s.with_max_iters(n).map_err(at)?;
        }
        Ok((s, c.init.unwrap_or_default()))
    }

    /// The simulation set-up: `[simulation]` over the simulator's defaults, for the system
    /// `info` (a component it has no coordinate for, a y offset or push on a planar system, is
    /// an error, not ignored).
    fn simulation(
        &self,
        info: &shapeplan_problem::SystemInfo,
    ) -> Result<shapeplan_sim::Setup, ScenarioError> {
        let f = &self.spec.simulation;
        let mut o = shapeplan_sim::Setup::default();
        let planar = info.positions().len() == 1;
        let no_y = |key: &str, what: &str, v: f64| {
            if planar && v != 0.0 {
                Err(self.error_at_key_as(
                    "simulation",
                    key,
                    &format!("simulation.{key}"),
                    format!(
                        "{} has one position coordinate ({}): {what} along y is {v}, it must be 0 or left out",
                        info.name,
                        info.positions().join(", ")
                    ),
                ))
            } else {
                Ok(())
            }
        };
        if let Some(m) = f.mismatch {
            o.mismatch = Mismatch {
                mass: m.mass,
                com_height: m.com,
                inertia: m.inertia,
            };
        }
        let xy = |key: &str, v: &[f64], unit: &str| -> Result<[f64; 2], ScenarioError> {
            match v[..] {
                [x] => Ok([x, 0.0]),
                [x, y] => Ok([x, y]),
                _ => Err(self.error_at_key(
                    "simulation",
                    key,
                    format!("expected [x] or [x, y] ({unit}), got {} values", v.len()),
                )),
            }
        };
        if let Some(p) = &f.push {
            let force = xy("push", &p.force, "N")?;
            no_y("push", "the force", force[1])?;
            o.plant.push = Some(Push {
                force,
                start: p.start,
                duration: p.duration,
            });
        }
        o.plant.friction = self.friction(f.friction, "simulation")?;
        let seed = f.seed.map(|s| s.0);
        match f.noise {
            Some(NoiseSetting::On(n)) => {
                self.check_noise("simulation", n)?;
                o.plant.noise = Some(Noise {
                    seed: seed.unwrap_or(DEFAULT_SEED),
                    angle_std: n.angle_deg.to_radians(),
                    rate_std: n.rate_deg_s.to_radians(),
                });
            }
            // A seed for nothing random would be dropped without a word.
            _ if seed.is_some() => {
                return Err(self.error_at_key(
                    "simulation",
                    "seed",
                    "seeds the sensor noise, which is off: give noise too",
                ));
            }
            _ => {}
        }
        if let Some(off) = &f.offset {
            o.plant.initial_offset = xy("offset", off, "metres")?;
            no_y("offset", "the offset", o.plant.initial_offset[1])?;
        }
        o.settings.control.outer_loop = f.open_loop != Some(true);
        if let Some(hz) = f.control_hz {
            o.settings.control.control_hz = hz;
        }
        if let Some(hz) = f.integration_hz {
            o.settings.integration_hz = hz;
        }
        // The simulator's errors name the setting; the document's key is its first part.
        let in_file = |e: SimError| self.sim_error(e);
        if let Some(r) = f.replan {
            // Prediction acts on budget-timed replans only: asking for it otherwise would be
            // a setting that silently does nothing. The error stands at the prediction's own
            // key, so a flag is named as written (`--replan-prediction`), not `--replan`.
            if r.predict.is_some() && r.timing != Some(crate::schema::ReplanTiming::Budget) {
                return Err(self.error_at_path(
                    "simulation.replan.predict",
                    "simulation.replan.predict",
                    "applies to timing = \"budget\" only (measured replans take over when they are computed)",
                ));
            }
            if r.prediction.is_some() && r.timing != Some(crate::schema::ReplanTiming::Budget) {
                return Err(self.error_at_path(
                    "simulation.replan.prediction",
                    "simulation.replan.prediction",
                    "applies to timing = \"budget\" only (measured replans take over when they are computed)",
                ));
            }
            if r.shape_penalty.is_none()
                && (r.shape_penalty_to.is_some() || r.shape_penalty_on.is_some())
            {
                let key = if r.shape_penalty_to.is_some() {
                    "simulation.replan.shape_penalty_to"
                } else {
                    "simulation.replan.shape_penalty_on"
                };
                return Err(self.error_at_path(key, key, "applies with shape_penalty only"));
            }
            let base = shapeplan_sim::Replan::at(r.hz);
            let replan = shapeplan_sim::Replan {
                horizon: r.horizon,
                blend: r.blend.unwrap_or(base.blend),
                hold_blend: r.hold_blend.unwrap_or(base.hold_blend),
                predict: r.predict.unwrap_or(base.predict),
                warm_start: r.warm_start.unwrap_or(base.warm_start),
                max_iters: r.max_iters.or(base.max_iters),
                timing: match r.timing {
                    Some(crate::schema::ReplanTiming::Budget) => shapeplan_sim::Timing::Budget,
                    Some(crate::schema::ReplanTiming::Measured) => shapeplan_sim::Timing::Measured,
                    None => base.timing,
                },
                prediction: match r.prediction {
                    Some(crate::schema::ReplanPrediction::ClosedLoop) => {
                        shapeplan_sim::Prediction::ClosedLoop
                    }
                    Some(crate::schema::ReplanPrediction::FastModes) => {
                        shapeplan_sim::Prediction::FastModes
                    }
                    Some(crate::schema::ReplanPrediction::ErrorHeld) => {
                        shapeplan_sim::Prediction::ErrorHeld
                    }
                    None => base.prediction,
                },
                arm_outer_loop: r.arm_outer_loop.unwrap_or(base.arm_outer_loop),
                estimate: r.estimate.unwrap_or(base.estimate),
                correction: match r.correction {
                    Some(crate::schema::ReplanCorrection::Body) => {
                        shapeplan_planner::Correction::Body
                    }
                    Some(crate::schema::ReplanCorrection::Shared) | None => base.correction,
                },
                shape_anchor: r.shape_penalty.map(|weight| shapeplan_sim::ShapeAnchor {
                    weight,
                    to: match r.shape_penalty_to {
                        Some(crate::schema::ReplanPenaltyTo::FirstPlan) => {
                            shapeplan_sim::AnchorPlan::FirstPlan
                        }
                        Some(crate::schema::ReplanPenaltyTo::Plan) | None => {
                            shapeplan_sim::AnchorPlan::CurrentPlan
                        }
                    },
                    shapes: match r.shape_penalty_on {
                        Some(crate::schema::ReplanPenaltyOn::All) => {
                            shapeplan_sim::AnchoredShapes::All
                        }
                        Some(crate::schema::ReplanPenaltyOn::Actuated) | None => {
                            shapeplan_sim::AnchoredShapes::Actuated
                        }
                    },
                }),
                ..base
            };
            let replan = match r.anchor {
                Some(crate::schema::ReplanAnchor::Plan) => replan.gentle(),
                Some(crate::schema::ReplanAnchor::Desired) => replan.from_desired(),
                None => replan,
            };
            let smooth = r.kind.map(|k| k == crate::schema::ReplanKind::Smooth);
            o.settings.replan = Some(
                replan
                    .with_blend_kind(smooth, r.shape_blend)
                    .map_err(in_file)?,
            );
        }
        o.validate().map_err(in_file)?;
        Ok(o)
    }

    /// A simulator error at the document's key it is about.
    pub(crate) fn sim_error(&self, e: SimError) -> ScenarioError {
        match &e {
            SimError::Setting { field, reason } => {
                // The simulator's names where the document's differ.
                let field = match *field {
                    "mismatch.com_height" => "mismatch.com",
                    f if f.starts_with("initial_offset") => "offset",
                    f => f.split('[').next().unwrap_or(f),
                };
                let key = format!("simulation.{field}");
                self.error_at_path(&key, &key, reason.clone())
            }
            _ => ScenarioError::File {
                file: self.doc.file().to_string(),
                reason: format!("[simulation] {e}"),
            },
        }
    }

    /// The friction of `table`'s `friction` (the system's own when not given, as the study's:
    /// issue 21 item 6): `own` is the plant system's own declaration
    /// (`ShapeAcceleratedSystem::friction`, docs/model.md "Friction"), values go on the position
    /// coordinates.
    pub(crate) fn friction(
        &self,
        f: Option<FrictionSetting>,
        table: &str,
    ) -> Result<PlantFriction, ScenarioError> {
        Ok(match f {
            Some(FrictionSetting::Off) => PlantFriction::Off,
            None | Some(FrictionSetting::Own) => PlantFriction::Own,
            Some(FrictionSetting::Values(v)) => {
                for (k, x) in [("coulomb", v.coulomb), ("viscous", v.viscous)] {
                    if !(x.is_finite() && x >= 0.0) {
                        return Err(self.error_at_key_as(
                            table,
                            "friction",
                            &format!("{table}.friction.{k}"),
                            format!("must be finite and >= 0, got {x}"),
                        ));
                    }
                }
                PlantFriction::Position {
                    coulomb: v.coulomb,
                    viscous: v.viscous,
                }
            }
        })
    }

    /// The noise's standard deviations, in the user's degrees: finite and >= 0.
    pub(crate) fn check_noise(
        &self,
        table: &str,
        n: crate::schema::NoiseTable,
    ) -> Result<(), ScenarioError> {
        for (k, x) in [("angle_deg", n.angle_deg), ("rate_deg_s", n.rate_deg_s)] {
            if !(x.is_finite() && x >= 0.0) {
                return Err(self.error_at_path(
                    &format!("{table}.noise.{k}"),
                    &format!("{table}.noise.{k}"),
                    format!("must be non-negative and finite, got {x}"),
                ));
            }
        }
        Ok(())
    }

    /// Non-finite numbers anywhere in the settings are errors (TOML allows `nan` and `inf`).
    pub(crate) fn check_numbers(&self) -> Result<(), ScenarioError> {
        for (k, v) in &self.spec.set {
            if !v.get_ref().is_finite() {
                return Err(self.error_at(
                    v.span(),
                    &format!("set.{k}"),
                    "must be a finite number",
                ));
            }
        }
        if let Some(c) = &self.spec.contributions {
            for (k, v) in c.get_ref() {
                if !v.is_finite() {
                    return Err(self.error_at(
                        c.span(),
                        &format!("contributions.{k}"),
                        format!("{v} must be a finite number"),
                    ));
                }
            }
        }
        let p = &self.spec.planner;
        for (name, v) in [
            ("dt", p.dt),
            ("j_tolerance", p.j_tolerance),
            ("step_tolerance", p.step_tolerance),
        ] {
            if let Some(v) = v.filter(|v| !v.is_finite()) {
                return Err(self.error_at_key(
                    "planner",
                    name,
                    format!("{v} must be a finite number"),
                ));
            }
        }
        Ok(())
    }
}
