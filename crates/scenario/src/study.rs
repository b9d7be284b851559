//! The document's `[montecarlo]` table into a Monte Carlo [`Study`] (with the problem and its
//! `[simulation]` settings), and `[table2]` with `[collocation]`'s points, transcription and
//! end condition into Table II's settings: one conversion for the CLI and the Python package,
//! every error at the key (or flag, or keyword) it is about, in the user's units.

use crate::schema::{FrictionSetting, NoiseSetting, ReplanTiming};
use crate::{Scenario, ScenarioError};
use shapeplan_montecarlo::{DEFAULT_SEED, DEFAULT_TRIALS, Shard, Study, StudyError};
use std::path::PathBuf;

/// A study as a document describes it: the study, and the part of it to run.
#[derive(Clone, Debug)]
pub struct StudySettings {
    /// The study (problem, trials, seed, ranges, replan rate), checked.
    pub study: Study<shapeplan_problem::Problem>,
    /// The part to run (`montecarlo.shard`; the whole study by default).
    pub shard: Shard,
    /// The output folder (`output.dir`), if given. It is not part of the study: shards of
    /// one study are written to different folders.
    pub out: Option<PathBuf>,
}

/// Table II's settings as a document describes them.
#[derive(Clone, Debug)]
pub struct Table2Settings {
    /// Timed runs per solver and system (`table2.runs`, >= 1).
    pub runs: usize,
    /// The collocation baseline's settings (`collocation.points`, `transcription`,
    /// `rest_at_end`; the rest the defaults).
    pub collocation: shapeplan_collocation::CollocationSettings,
    /// The Markdown file to write, `None` with `table2.write = false`.
    pub out: Option<PathBuf>,
}

/// The study's field named by a [`StudyError`] as the document's key.
fn key_of(field: &str) -> &str {
    match field {
        "trials" => "montecarlo.trials",
        "shard" => "montecarlo.shard",
        "ranges.mismatch" => "montecarlo.mismatch_max",
        "ranges.push_max" => "montecarlo.push_max",
        "ranges.push_duration" => "montecarlo.push_duration",
        "ranges.noise_angle_deg" => "montecarlo.noise.angle_deg",
        "ranges.noise_rate_deg_s" => "montecarlo.noise.rate_deg_s",
        "ranges.offset" => "montecarlo.offset_max",
        "replan_hz" => "simulation.replan.hz",
        other => other,
    }
}

impl Scenario {
    /// The Monte Carlo study the document describes: its problem ([`Scenario::problem`]), the
    /// `[montecarlo]` table over the study's defaults, and the replanning architectures'
    /// replanning from `[simulation] replan` (50 Hz and the other defaults when it is not
    /// given), charged the reproducible budget timing. Checked as the run checks it before
    /// any trial: the study's ranges, the shard, the trial cap, each architecture's settings
    /// and the simulation's step cap (what needs the plan is checked when it is planned).
    pub fn study(&self) -> Result<StudySettings, ScenarioError> {
        let mut problem = self.problem()?;
        let out = std::mem::take(&mut problem.output).dir;
        let m = &self.spec.montecarlo;
        let at = |e: StudyError| match e {
            StudyError::Field { field, reason } => {
                let key = key_of(&field);
                self.error_at_path(key, key, reason)
            }
            StudyError::Limit(l) => self.error_at_path(
                "montecarlo.trials",
                "montecarlo.trials",
                l.to_string().replacen("monte-carlo.trials: ", "", 1),
            ),
            other => ScenarioError::File {
                file: self.doc.file().to_string(),
                reason: other.to_string(),
            },
        };
        let shard = match &m.shard {
            Some(text) => Shard::parse(text).map_err(at)?,
            None => Shard::WHOLE,
        };
        let trials = match m.trials {
            Some(n) => usize::try_from(n).unwrap_or(usize::MAX),
            None => DEFAULT_TRIALS,
        };
        let seed = m.seed.map_or(DEFAULT_SEED, |s| s.0);
        // The ranges' defaults scale with the robot (docs/montecarlo.md); the system was
        // built by `problem()` already, so this cannot fail on a system error.
        let mut study = Study::new(problem, trials, seed).map_err(at)?;
        let r = &mut study.ranges;
        if let Some(v) = m.mismatch_max {
            r.mismatch = v;
        }
        if let Some(v) = m.push_max {
            r.push_max = v;
        }
        if let Some(v) = m.push_duration {
            r.push_duration = v;
        }
        match m.noise {
            Some(NoiseSetting::On(n)) => {
                self.check_noise("montecarlo", n)?;
                r.noise_angle_deg = n.angle_deg;
                r.noise_rate_deg_s = n.rate_deg_s;
            }
            Some(NoiseSetting::Off) => {
                r.noise_angle_deg = 0.0;
                r.noise_rate_deg_s = 0.0;
            }
            None => {}
        }
        match m.friction {
            Some(FrictionSetting::Own) => r.friction = true,
            Some(FrictionSetting::Off) => r.friction = false,
            Some(FrictionSetting::Values(_)) => {
                return Err(self.error_at_path(
                    "montecarlo.friction",
                    "montecarlo.friction",
                    "a study takes \"own\" or \"off\", not values",
                ));
            }
            None => {}
        }
        if let Some(v) = m.offset_max {
            r.offset = v;
        }
        let replan = study.problem.simulation.settings.replan.clone();
        if let Some(rp) = &replan {
            // The study charges the budget: measured times would make trials machine-dependent.
            if self.spec.simulation.replan.and_then(|r| r.timing) == Some(ReplanTiming::Measured) {
                return Err(self.error_at_path(
                    "simulation.replan.timing",
                    "simulation.replan.timing",
                    "montecarlo charges every replan the budget (reproducible trials); give \"budget\" or leave it out",
                ));
            }
            study.replan_hz = rp.hz;
            // What runs is what the study describes (its settings hash): budget timing.
            if let Some(r) = study.problem.simulation.settings.replan.as_mut() {
                r.timing = shapeplan_sim::Timing::Budget;
            }
        }
        study.validate().map_err(at)?;
        // Each architecture's settings, as the run makes them, and the step cap.
        let settings = &study.problem.simulation.settings;
        let mut s = settings.clone();
        s.replan = Some(shapeplan_sim::Replan {
            hz: study.replan_hz,
            timing: shapeplan_sim::Timing::Budget,
            ..replan.unwrap_or_else(|| shapeplan_sim::Replan::at(study.replan_hz))
        });
        s.validate().map_err(|e| self.sim_error(e))?;
        let duration = study
            .problem
            .desired()
            .map_err(|e| self.error_at_path("trajectory", &e.field, e.reason))?
            .duration();
        study
            .problem
            .limits
            .check_simulation_steps(duration + settings.tail, settings.integration_hz)
            .map_err(|e| {
                self.error_at_path(
                    "simulation.integration_hz",
                    "simulation.integration_hz",
                    e.to_string(),
                )
            })?;
        Ok(StudySettings { study, shard, out })
    }

    /// Table II's settings: `[table2]` and the collocation settings it takes.
    pub fn table2(&self) -> Result<Table2Settings, ScenarioError> {
        let t = &self.spec.table2;
        let runs = t.runs.unwrap_or(3);
        if runs == 0 {
            return Err(self.error_at_path("table2.runs", "table2.runs", "must be >= 1, got 0"));
        }
        let (collocation, _) = self.collocation()?;
        let write = t.write.unwrap_or(true);
        if !write && t.out.is_some() {
            return Err(self.error_at_path(
                "table2.out",
                "table2.out",
                "names a file that is not written (table2.write = false, `--no-write`)",
            ));
        }
        Ok(Table2Settings {
            runs: usize::try_from(runs).unwrap_or(usize::MAX),
            collocation,
            out: write.then(|| {
                t.out
                    .clone()
                    .unwrap_or_else(|| PathBuf::from("docs/results/table2.md"))
            }),
        })
    }
}

impl Scenario {
    /// The sweep the document describes: its problem ([`Scenario::problem`]) and
    /// `[sweep] vary`, checked before anything is planned; an error is at the varied
    /// setting (the file's entry, or the `--vary` flag) it is about.
    pub fn sweep(&self) -> Result<shapeplan_sweep::Sweep, ScenarioError> {
        let base = self.problem()?;
        let vary = self.spec.sweep.vary.as_deref().unwrap_or_default();
        let texts: Vec<String> = vary.iter().map(|v| v.get_ref().clone()).collect();
        shapeplan_sweep::Sweep::new(base, &texts).map_err(|e| match e {
            shapeplan_sweep::SweepError::Axis { index, reason, .. } => {
                self.error_at(vary[index].span(), &format!("sweep.vary[{index}]"), reason)
            }
            shapeplan_sweep::SweepError::Spec { reason } => {
                self.error_at_path("sweep.vary", "sweep.vary", reason)
            }
        })
    }
}
