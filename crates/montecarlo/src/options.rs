//! A study's defaults where a front end gives no value: the trial count and the seed. The
//! settings themselves are keys of the scenario document's `[montecarlo]` table, turned into a
//! [`Study`](crate::Study) by the one converter (`shapeplan_scenario::Scenario::study`), so the
//! CLI's flags and the Python package's keywords make the same study with the same checks.

/// Trials of a study when none is asked for (`montecarlo.trials`, `--trials`).
pub const DEFAULT_TRIALS: usize = 100;

/// A study's seed when none is given (`montecarlo.seed`, `--seed`).
pub const DEFAULT_SEED: u64 = 1;
