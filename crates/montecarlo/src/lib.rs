//! # shapeplan-montecarlo
//!
//! A Monte Carlo robustness study of the control architectures of Nagarajan & Hollis (IJRR
//! 2013) on any registered system (docs/montecarlo.md): `N` trials of a scenario, each with a
//! seeded random plant mismatch (body mass, CoM height, inertia within ±R, relative), a push (random
//! time, direction and magnitude up to F N for D s), sensor noise, friction and an initial
//! offset, run under four architectures on the same trials: open loop (the plan only), the
//! paper's Fig. 4 (plan + outer-loop PD), and replanning from the measured state with and
//! without the outer loop.
//!
//! - [`Study`], [`Ranges`], [`Architecture`]: what is run;
//! - [`Draw`]: a trial's disturbances, from `(seed, trial index)` only ([`trial_seed`]), so
//!   results are identical whatever the thread count or sharding;
//! - [`DEFAULT_TRIALS`], [`DEFAULT_SEED`]: the defaults of a front end (the settings are the
//!   scenario document's `[montecarlo]` keys, read by `shapeplan_scenario::Scenario::study`);
//! - [`Study::run`]: trials in parallel (rayon), each a simulation of the problem's plan on
//!   the trial's plant ([`PlannedStudy`](shapeplan_results::PlannedStudy), the typed
//!   problem's `shapeplan_problem::PlannedOnce`; [`Study::run_until`]: the same, stoppable
//!   between trials);
//! - the problem is any [`StudyProblem`](shapeplan_results::StudyProblem) (the front ends':
//!   `Study<shapeplan_problem::Problem>`), so this crate depends on `shapeplan-results` and
//!   on no system: editing a system does not rebuild it (`tests/tidy.rs`);
//! - [`Outcome`], [`TrialRow`]: per-trial metrics; [`Summary`]: per architecture;
//! - [`Shard`], [`files`](files::files), [`merge`](merge::merge): shards and their merge into
//!   a summary byte-identical to a single run's.
//!
//! ```
//! use shapeplan_montecarlo::{Architecture, Shard, Study, Summary};
//! use shapeplan_problem::{Problem, TrajectorySpec};
//!
//! // Two trials of a 0.5 m line in 2 s on the ballbot (the default system).
//! let mut problem = Problem::default();
//! problem.trajectory = TrajectorySpec::Line { from: None, to: vec![0.5, 0.0], duration: 2.0, offset: None };
//! problem.simulation.settings.tail = 0.5;
//! let mut study = Study::new(problem, 2, 1).unwrap();
//! study.ranges.push_max = 10.0;
//! let trials = study.run(Shard::WHOLE.range(2), &|| {}).unwrap();
//! assert_eq!(trials.rows.len(), 2 * Architecture::ALL.len());
//! let summary = Summary::of(&trials.rows);
//! assert_eq!(summary[1].architecture, Architecture::Fig4);
//! assert_eq!(summary[1].trials, 2);
//! ```

#![warn(missing_docs)]

pub mod draw;
pub mod error;
pub mod files;
pub mod merge;
pub mod options;
pub mod outcome;
pub mod run;
pub mod shard;
pub mod study;
pub mod summary;

pub use draw::{Draw, trial_seed};
pub use error::StudyError;
pub use files::{Manifest, files};
pub use merge::merge;
pub use options::{DEFAULT_SEED, DEFAULT_TRIALS};
pub use outcome::{Outcome, Timing, TrialRow};
pub use run::Trials;
pub use shard::Shard;
pub use study::{
    Architecture, NOISE_ANGLE_DEG, NOISE_RATE_PER_PENDULUM_RATE, OFFSET_HEIGHT_FRACTION,
    PUSH_WEIGHT_FRACTION, Ranges, Study,
};
pub use summary::{Quantiles, Summary};
