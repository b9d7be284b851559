//! Running a study's trials on its system (any registered system: the problem plans once and
//! simulates each trial, [`PlannedStudy`]; the typed problem's is `shapeplan_problem::PlannedOnce`),
//! in parallel over trials. The trials run in `run_planned`, which is not generic, so it is
//! compiled here once and not in every caller of the generic [`Study::run`].

use crate::draw::Draw;
use crate::error::StudyError;
use crate::outcome::{Outcome, Timing, TrialRow};
use crate::study::{Architecture, Ranges, Study};
use rayon::prelude::*;
use shapeplan_results::{PlannedStudy, StudyProblem};
use shapeplan_sim::{LoopSettings, Replan, Setup};
use std::ops::Range;

/// The trials of a study (or of one shard of it): one row per trial and architecture, in trial
/// then [`Architecture::ALL`] order, and the measured replan times of each row.
#[derive(Clone, Debug, PartialEq)]
pub struct Trials {
    /// The trial indices run.
    pub range: Range<usize>,
    /// One per trial and architecture.
    pub rows: Vec<TrialRow>,
    /// The measured planning times, one per row.
    pub timing: Vec<Timing>,
    /// The system's position coordinates (1 or 2): with the study's seed, ranges and the
    /// duration, what each trial's draw depends on (recorded in the manifest).
    pub positions: usize,
    /// The desired motion's duration, s.
    pub duration: f64,
}

impl<P: StudyProblem> Study<P> {
    /// Runs trials `range` (within `0..trials`) under every architecture: the problem is
    /// planned once on the nominal model, then each trial's plant (mismatch, push, noise,
    /// friction, offset, [`Draw`]) runs each architecture. The problem's own mismatch and
    /// plant options are replaced by each trial's; its simulation settings are kept, with the
    /// outer loop and replanning set per architecture. Replanning charges the reproducible
    /// budget timing ([`shapeplan_sim::Timing::Budget`]), so results do not depend on the
    /// machine's load. `progress` is called once per finished trial (from any thread).
    pub fn run(
        &self,
        range: Range<usize>,
        progress: &(dyn Fn() + Sync),
    ) -> Result<Trials, StudyError> {
        self.run_until(range, progress, &|| false)
    }

    /// [`Study::run`], stopped with [`StudyError::Stopped`] once `stop` returns true: it is
    /// asked before each trial's run of each architecture (from any thread), so a stop takes
    /// effect within one simulation. The Python package's Ctrl-C stops a study this way; the
    /// CLI needs no such hook, a SIGINT ends the process and its outputs are written
    /// atomically (docs/reliability.md).
    pub fn run_until(
        &self,
        range: Range<usize>,
        progress: &(dyn Fn() + Sync),
        stop: &(dyn Fn() -> bool + Sync),
    ) -> Result<Trials, StudyError> {
        self.validate()?;
        if range.end > self.trials || range.start > range.end {
            return Err(StudyError::field(
                "range",
                format!("{range:?} is not within 0..{}", self.trials),
            ));
        }
        if range.is_empty() {
            return Err(StudyError::field(
                "shard",
                format!(
                    "this part holds none of the study's {} trials (more parts than trials)",
                    self.trials
                ),
            ));
        }
        // Planned once on the nominal model; each trial simulates that plan on its own plant
        // through the problem crate (which compiles the simulator for every system once).
        let prepared = self.problem.plan_once()?;
        run_planned(
            &Trialled {
                seed: self.seed,
                ranges: &self.ranges,
                replan_hz: self.replan_hz,
                settings: self.problem.loop_settings(),
            },
            &prepared,
            range,
            progress,
            stop,
        )
    }
}

/// What the trials need of a study besides its planned problem.
struct Trialled<'a> {
    seed: u64,
    ranges: &'a Ranges,
    replan_hz: f64,
    settings: &'a LoopSettings,
}

/// The trials `range` of a study (`study`) on its problem planned once (`prepared`), under
/// every architecture ([`Study::run_until`], whose checks have run).
fn run_planned(
    study: &Trialled<'_>,
    prepared: &dyn PlannedStudy,
    range: Range<usize>,
    progress: &(dyn Fn() + Sync),
    stop: &(dyn Fn() -> bool + Sync),
) -> Result<Trials, StudyError> {
    let desired = prepared.desired();
    let nx = prepared.system().positions().len();
    // One settings value per architecture, checked before any trial runs.
    let settings: Vec<LoopSettings> = Architecture::ALL
        .iter()
        .map(|a| {
            let mut s = study.settings.clone();
            s.control.contributions = prepared.request().contributions().clone();
            s.control.outer_loop = a.outer_loop();
            s.replan = a.replans().then(|| {
                let base = s
                    .replan
                    .clone()
                    .unwrap_or_else(|| Replan::at(study.replan_hz));
                Replan {
                    hz: study.replan_hz,
                    timing: shapeplan_sim::Timing::Budget,
                    ..base
                }
            });
            s.validate()?;
            Ok(s)
        })
        .collect::<Result<_, StudyError>>()?;
    for s in &settings {
        prepared
            .limits()
            .check_simulation(s, desired.duration(), prepared.request().dt())?;
    }
    // Trials in parallel; `collect` keeps index order, and each trial depends on its
    // index only, so the rows are the same whatever the thread count.
    let per_trial: Vec<Vec<(TrialRow, Timing)>> = range
        .clone()
        .into_par_iter()
        .map(|i| {
            let draw = Draw::of(study.seed, study.ranges, i, nx, desired.duration());
            let plant = draw.plant(study.ranges);
            let rows = Architecture::ALL
                .iter()
                .zip(&settings)
                .map(|(&architecture, s)| {
                    if stop() {
                        return Err(StudyError::Stopped);
                    }
                    let run = prepared.simulate(&Setup {
                        mismatch: draw.mismatch,
                        plant,
                        settings: s.clone(),
                    })?;
                    let (outcome, timing) = Outcome::of(&run);
                    Ok((
                        TrialRow {
                            draw,
                            architecture,
                            outcome,
                        },
                        timing,
                    ))
                })
                .collect::<Result<Vec<_>, StudyError>>()?;
            progress();
            Ok(rows)
        })
        .collect::<Result<_, StudyError>>()?;
    let (rows, timing) = per_trial.into_iter().flatten().unzip();
    Ok(Trials {
        range,
        rows,
        timing,
        positions: nx,
        duration: desired.duration(),
    })
}
