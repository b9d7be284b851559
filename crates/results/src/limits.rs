//! Resource limits: every size a user can ask for, capped in one place (docs/reliability.md).
//!
//! A request that is valid but would run for minutes or take gigabytes (`plan --dt 1e-6`:
//! 5 000 001 samples, 5.7 GB; `collocate --points 18446744073709551615`: a capacity overflow)
//! is refused *before* anything is allocated, with a [`LimitError`] naming the field, the value,
//! the cap and how to raise it. The caps are a value, [`Limits`] (the `MAX_*` constants by
//! default), passed down with the run rather than held by the process: a front end raises them
//! on the value it gives (the CLI's `--limit NAME=VALUE` onto the scenario document, which
//! hands them to its `Problem`, study and sweep), and every check is a method
//! of the value in force, so two runs in one process (Python, a test harness) never see each
//! other's caps.
//!
//! The big allocations (plan samples, collocation points) are also checked against a memory
//! estimate ([`Limits::memory_bytes`]), so raising a count cap alone cannot ask for more memory
//! than the memory cap allows.
//!
//! ```
//! use shapeplan_results::limits::Limits;
//!
//! let limits = Limits::default(); // no front end raised a cap
//! assert!(limits.check_samples(5.0, 0.01).is_ok()); // Table II: 501 samples
//! let e = limits.check_samples(5.0, 1e-6).unwrap_err();
//! assert!(e.to_string().starts_with("planner.samples: 5000001 exceeds the cap of"), "{e}");
//! assert!(e.to_string().contains("--limit samples="), "{e}");
//! let mut raised = limits;
//! raised.set("samples", 5_000_001).unwrap();
//! assert!(raised.check_samples(5.0, 1e-6).is_err()); // the memory estimate still caps it
//! raised.set("memory-bytes", 8 << 30).unwrap();
//! assert!(raised.check_samples(5.0, 1e-6).is_ok());
//! ```

use thiserror::Error;

/// Plan samples, `round(duration / dt) + 1` (Table II: 501). On the ballbot 500 001 samples
/// took 3.6 s and 255 MB (`plan --dt 1e-5 --limit samples=500001`), 5 000 001 took 49 s and
/// 5.7 GB; the cap keeps a plan to about a second.
pub const MAX_SAMPLES: usize = 200_000;
/// Collocation points `N` (Table II: 101). The SQP's sparse KKT system grows with `N`;
/// 1 601 points took 2.2 s and 46 MB on the ballbot (`collocate --points 1601`).
pub const MAX_COLLOCATION_POINTS: usize = 2_000;
/// Bézier control points (degree + 1). The paper's curve has 44; evaluating a curve costs
/// `O(points²)` per sample, so thousands of points make even `validate` take seconds.
pub const MAX_BEZIER_POINTS: usize = 200;
/// Integration steps of one simulation, `(duration + tail) · integration_hz` (Section V's
/// experiments: about 30 000). Each step is logged, so this bounds the log too.
pub const MAX_SIMULATION_STEPS: u64 = 5_000_000;
/// Grid points of one sweep (all axes together); each is a plan.
pub const MAX_SWEEP_POINTS: usize = 10_000;
/// Trials of one Monte Carlo study.
pub const MAX_MONTE_CARLO_TRIALS: usize = 100_000;
/// Bytes of one input file (scenario files are a few hundred bytes; the cap stops
/// `validate /dev/zero` from reading until memory runs out).
pub const MAX_INPUT_BYTES: u64 = 1 << 20;
/// Bytes of one output file read back (`animate`'s plan.json, plan.csv and signals.csv,
/// `montecarlo merge`'s trials.csv and timing.csv; docs/reliability.md, "Inputs"). 64 MiB holds
/// a plan of about 100 000 samples as plan.json, a 2 h simulation's signals.csv at 500 Hz
/// on the ballbot, or 50 000 trials' rows; reading it costs at most about 10 times the file
/// in memory while it is parsed.
pub const MAX_READ_BYTES: u64 = 64 << 20;
/// Estimated memory of one plan or collocation solve, bytes (4 GiB).
pub const MAX_MEMORY_BYTES: u64 = 4 << 30;

/// Estimated peak memory per plan sample, bytes (measured: `plan --dt 1e-6` on the ballbot,
/// 5 000 001 samples, 5.7 GB).
pub const PLAN_BYTES_PER_SAMPLE: u64 = 1_200;
/// Estimated peak memory per collocation point, bytes (measured on the ballbot: 7.8 MB at 101
/// points, 46 MB at 1 601, about 26 kB a point; rounded up for the larger systems).
pub const COLLOCATION_BYTES_PER_POINT: u64 = 40_000;

/// The caps in force. `Limits::default()` holds the `MAX_*` constants.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limits {
    /// [`MAX_SAMPLES`].
    pub samples: usize,
    /// [`MAX_COLLOCATION_POINTS`].
    pub collocation_points: usize,
    /// [`MAX_BEZIER_POINTS`].
    pub bezier_points: usize,
    /// [`MAX_SIMULATION_STEPS`].
    pub simulation_steps: u64,
    /// [`MAX_SWEEP_POINTS`].
    pub sweep_points: usize,
    /// [`MAX_MONTE_CARLO_TRIALS`].
    pub monte_carlo_trials: usize,
    /// [`MAX_INPUT_BYTES`].
    pub input_bytes: u64,
    /// [`MAX_READ_BYTES`].
    pub read_bytes: u64,
    /// [`MAX_MEMORY_BYTES`].
    pub memory_bytes: u64,
}

impl Limits {
    /// The `MAX_*` constants: [`Limits::default`], usable in constant contexts.
    pub const DEFAULT: Limits = Limits {
        samples: MAX_SAMPLES,
        collocation_points: MAX_COLLOCATION_POINTS,
        bezier_points: MAX_BEZIER_POINTS,
        simulation_steps: MAX_SIMULATION_STEPS,
        sweep_points: MAX_SWEEP_POINTS,
        monte_carlo_trials: MAX_MONTE_CARLO_TRIALS,
        input_bytes: MAX_INPUT_BYTES,
        read_bytes: MAX_READ_BYTES,
        memory_bytes: MAX_MEMORY_BYTES,
    };
}

impl Default for Limits {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// The names [`Limits::set`] accepts, as `--limit NAME=VALUE` spells them.
pub const NAMES: [&str; 9] = [
    "samples",
    "collocation-points",
    "bezier-points",
    "simulation-steps",
    "sweep-points",
    "monte-carlo-trials",
    "input-bytes",
    "read-bytes",
    "memory-bytes",
];

impl Limits {
    /// Sets the cap `name` (one of [`NAMES`]) to `value` (at least 1).
    pub fn set(&mut self, name: &str, value: u64) -> Result<(), LimitError> {
        let bad = |reason: String| LimitError::Setting {
            name: name.to_string(),
            reason,
        };
        if value == 0 {
            return Err(bad("a cap must be at least 1".into()));
        }
        let size = || usize::try_from(value).map_err(|_| bad(format!("{value} is too large")));
        match name {
            "samples" => self.samples = size()?,
            "collocation-points" => self.collocation_points = size()?,
            "bezier-points" => self.bezier_points = size()?,
            "simulation-steps" => self.simulation_steps = value,
            "sweep-points" => self.sweep_points = size()?,
            "monte-carlo-trials" => self.monte_carlo_trials = size()?,
            "input-bytes" => self.input_bytes = value,
            "read-bytes" => self.read_bytes = value,
            "memory-bytes" => self.memory_bytes = value,
            _ => {
                return Err(bad(format!("unknown limit; allowed: {}", NAMES.join(", "))));
            }
        }
        Ok(())
    }
}

/// A request beyond a cap, or a bad cap setting.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum LimitError {
    /// A count beyond its cap.
    #[error("{field}: {value} exceeds the cap of {cap}; raise it with `--limit {name}=N`")]
    Count {
        /// The field asked (`planner.samples`, `collocation.points`, …).
        field: String,
        /// The value asked (saturated at `u64::MAX`).
        value: u64,
        /// The cap in force.
        cap: u64,
        /// The limit's name in `--limit NAME=N`.
        name: &'static str,
    },
    /// The estimated memory is beyond the memory cap.
    #[error(
        "{field}: {value} would need about {estimate_mb} MB, beyond the memory cap of {cap_mb} MB; \
         raise it with `--limit memory-bytes=N`"
    )]
    Memory {
        /// The field asked.
        field: String,
        /// The value asked.
        value: u64,
        /// The estimate, MB.
        estimate_mb: u64,
        /// The cap, MB.
        cap_mb: u64,
    },
    /// Too few for the request to mean anything.
    #[error("{field}: {value} is too few; at least {min} are needed (a smaller dt)")]
    TooFew {
        /// The field.
        field: String,
        /// The value asked.
        value: u64,
        /// The least allowed.
        min: u64,
    },
    /// `--limit NAME=VALUE` is not a known limit or not a valid value.
    #[error("--limit {name}: {reason}")]
    Setting {
        /// The name given.
        name: String,
        /// What is wrong.
        reason: String,
    },
}

/// An error when `value` is beyond `cap`, for the cap called `name` in `--limit`.
pub fn check_named(
    field: &str,
    value: u64,
    cap: u64,
    name: &'static str,
) -> Result<(), LimitError> {
    if value > cap {
        return Err(LimitError::Count {
            field: field.to_string(),
            value,
            cap,
            name,
        });
    }
    Ok(())
}

/// Plans need at least this many samples: with fewer than 10 intervals the objective sees
/// hardly more than the endpoints, which every plan matches, so "converged" would say
/// nothing (`plan --dt 5` on a 5 s line: 2 samples, J at K⁰ already optimal).
pub const MIN_SAMPLES: u64 = 11;

/// The number of samples `round(duration / dt) + 1` (as the trajectory's sampler counts
/// them), saturated: never overflows, whatever the inputs.
pub fn sample_count(duration: f64, dt: f64) -> u64 {
    let n = (duration / dt).round() + 1.0;
    if n.is_finite() && n < u64::MAX as f64 {
        n.max(0.0) as u64
    } else {
        u64::MAX
    }
}

/// The longest planning window a replan can ask for, s: its fixed `horizon`, or (without
/// one) the rest of the reference, at most `duration`, at least the blend time near the
/// reference's end, and after its end the hold's blend time (docs/replanning.md).
pub fn replan_horizon_max(replan: &shapeplan_sim::Replan, duration: f64) -> f64 {
    replan
        .horizon
        .unwrap_or(duration.max(replan.blend).max(replan.hold_blend))
}

/// The shortest planning window a replan can be given, s: its fixed `horizon`, or the shorter
/// of the blend times (the window near the reference's end, and after it).
pub fn replan_horizon_min(replan: &shapeplan_sim::Replan) -> f64 {
    replan
        .horizon
        .unwrap_or(replan.blend.min(replan.hold_blend))
}

/// The key that sets a replan's longest window ([`replan_horizon_max`], `longest`) or its
/// shortest ([`replan_horizon_min`]): `horizon` where one is fixed, else that blend time's.
fn replan_window_key(replan: &shapeplan_sim::Replan, longest: bool) -> &'static str {
    match replan.horizon {
        Some(_) => "horizon",
        None if (replan.hold_blend > replan.blend) == longest => "hold_blend",
        None => "blend",
    }
}

/// The checks, each against the caps of this value.
impl Limits {
    /// An error when `value` units of `bytes_each` would exceed the memory cap.
    pub fn check_memory(&self, field: &str, value: u64, bytes_each: u64) -> Result<(), LimitError> {
        let cap = self.memory_bytes;
        let estimate = value.saturating_mul(bytes_each);
        if estimate > cap {
            return Err(LimitError::Memory {
                field: field.to_string(),
                value,
                estimate_mb: estimate / 1_000_000,
                cap_mb: cap / 1_000_000,
            });
        }
        Ok(())
    }

    /// Checks a plan of `duration` s sampled every `dt` s: the sample cap, then the memory
    /// estimate.
    pub fn check_samples(&self, duration: f64, dt: f64) -> Result<(), LimitError> {
        let n = sample_count(duration, dt);
        if n < MIN_SAMPLES {
            return Err(LimitError::TooFew {
                field: "planner.samples".into(),
                value: n,
                min: MIN_SAMPLES,
            });
        }
        check_named("planner.samples", n, self.samples as u64, "samples")?;
        self.check_memory("planner.samples", n, PLAN_BYTES_PER_SAMPLE)
    }

    /// Checks a collocation of `points` points: the cap, then the memory estimate.
    pub fn check_collocation_points(&self, points: usize) -> Result<(), LimitError> {
        let n = points as u64;
        check_named(
            "collocation.points",
            n,
            self.collocation_points as u64,
            "collocation-points",
        )?;
        self.check_memory("collocation.points", n, COLLOCATION_BYTES_PER_POINT)
    }

    /// Checks a Bézier curve of `points` control points.
    pub fn check_bezier_points(&self, field: &str, points: usize) -> Result<(), LimitError> {
        check_named(
            field,
            points as u64,
            self.bezier_points as u64,
            "bezier-points",
        )
    }

    /// Checks a simulation of `seconds` s integrated at `hz`.
    pub fn check_simulation_steps(&self, seconds: f64, hz: f64) -> Result<(), LimitError> {
        let steps = sample_count(seconds * hz, 1.0);
        check_named(
            "simulation.steps",
            steps,
            self.simulation_steps,
            "simulation-steps",
        )
    }

    /// Checks a Monte Carlo study of `trials` trials.
    pub fn check_monte_carlo_trials(&self, trials: usize) -> Result<(), LimitError> {
        check_named(
            "monte-carlo.trials",
            trials as u64,
            self.monte_carlo_trials as u64,
            "monte-carlo-trials",
        )
    }

    /// Checks a Monte Carlo study's merged trial count (every shard's rows together) against the
    /// trial cap: `montecarlo merge` honours `--limit monte-carlo-trials` as a run does.
    pub fn check_merged_trials(&self, trials: usize) -> Result<(), LimitError> {
        self.check_monte_carlo_trials(trials)
    }

    /// Every size and count a simulation of a `duration` s reference derives from the user's
    /// settings, checked before anything is allocated (docs/reliability.md, "Limits"): the
    /// integration steps, and with replanning the samples of each replan (its horizon over the
    /// planner's `dt`; at least [`MIN_SAMPLES`], at most the sample cap and memory estimate),
    /// the blend times against one planner step, and a replan period that fits in the run (else
    /// the run would be reported as replanning with no replan at all). Errors name the key
    /// (`simulation.replan.horizon`, …).
    pub fn check_simulation(
        &self,
        settings: &shapeplan_sim::LoopSettings,
        duration: f64,
        dt: f64,
    ) -> Result<(), crate::ProblemError> {
        self.check_simulation_steps(duration + settings.tail, settings.integration_hz)?;
        let Some(r) = &settings.replan else {
            return Ok(());
        };
        let spec = |field: &str, reason: String| {
            crate::ProblemError::Spec(crate::SpecError::new(
                format!("simulation.replan.{field}"),
                reason,
            ))
        };
        let field = replan_window_key(r, true);
        let most = sample_count(replan_horizon_max(r, duration), dt);
        let key = format!("simulation.replan.{field}");
        check_named(&key, most, self.samples as u64, "samples")?;
        self.check_memory(&key, most, PLAN_BYTES_PER_SAMPLE)?;
        let least = sample_count(replan_horizon_min(r), dt);
        if least < MIN_SAMPLES {
            return Err(spec(
                replan_window_key(r, false),
                format!(
                    "a window of {} s is {least} plan samples at dt = {} s; a replan needs at least \
                     {MIN_SAMPLES} (a window of at least {} s)",
                    crate::fmt::number(replan_horizon_min(r)),
                    crate::fmt::number(dt),
                    crate::fmt::number((MIN_SAMPLES - 1) as f64 * dt)
                ),
            ));
        }
        // Every blend time at least one plan step.
        let shape_blend = match r.kind {
            shapeplan_planner::BlendKind::Responsive { shape_blend } => Some(shape_blend),
            shapeplan_planner::BlendKind::Smooth => None,
        };
        for (field, t) in [
            ("blend", Some(r.blend)),
            ("hold_blend", Some(r.hold_blend)),
            ("shape_blend", shape_blend),
        ] {
            if let Some(t) = t
                && t < dt
            {
                return Err(spec(
                    field,
                    format!(
                        "{} s is shorter than one plan step (dt = {} s)",
                        crate::fmt::number(t),
                        crate::fmt::number(dt)
                    ),
                ));
            }
        }
        let run = duration + settings.tail;
        if r.hz.is_finite() && r.hz > 0.0 && 1.0 / r.hz >= run {
            return Err(spec(
                "hz",
                format!(
                    "a replan period of {} s is not shorter than the run ({} s): no replan would happen",
                    crate::fmt::number(1.0 / r.hz),
                    crate::fmt::number(run)
                ),
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const L: Limits = Limits::DEFAULT;

    #[test]
    fn counts_beyond_a_cap_are_refused_with_field_value_cap_and_remedy() {
        let e = L.check_samples(5.0, 1e-9).unwrap_err();
        assert_eq!(
            e.to_string(),
            "planner.samples: 5000000001 exceeds the cap of 200000; raise it with `--limit samples=N`"
        );
        assert!(L.check_samples(5.0, 0.01).is_ok());
        let e = L.check_collocation_points(usize::MAX).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("collocation.points: 18446744073709551615 exceeds the cap of 2000"),
            "{e}"
        );
        assert!(L.check_bezier_points("trajectory.points", 201).is_err());
        assert!(L.check_bezier_points("trajectory.points", 44).is_ok());
        assert!(L.check_simulation_steps(10.0, 1e9).is_err());
        assert!(L.check_simulation_steps(15.0, 2000.0).is_ok());
        assert!(
            L.check_monte_carlo_trials(MAX_MONTE_CARLO_TRIALS + 1)
                .is_err()
        );
        assert!(L.check_merged_trials(MAX_MONTE_CARLO_TRIALS + 1).is_err());
    }

    #[test]
    fn replans_are_checked_before_the_run_allocates() {
        use shapeplan_sim::{LoopSettings, Replan};
        let with = |r: Replan| LoopSettings {
            replan: Some(r),
            ..LoopSettings::default()
        };
        assert!(
            L.check_simulation(&with(Replan::at(50.0)), 5.0, 0.01)
                .is_ok()
        );
        let huge = Replan {
            horizon: Some(1e12),
            ..Replan::at(50.0)
        };
        let e = L
            .check_simulation(&with(huge), 5.0, 0.01)
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("simulation.replan.horizon: 100000000000001 exceeds the cap"),
            "{e}"
        );
        let blend = Replan {
            blend: 1e15,
            ..Replan::at(50.0)
        };
        let e = L
            .check_simulation(&with(blend), 5.0, 0.01)
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("simulation.replan.blend: "), "{e}");
        let short = Replan {
            horizon: Some(0.001),
            ..Replan::at(50.0)
        };
        let e = L
            .check_simulation(&with(short), 5.0, 0.01)
            .unwrap_err()
            .to_string();
        assert!(e.contains("a replan needs at least 11"), "{e}");
        let tiny = Replan {
            blend: 1e-300,
            horizon: Some(2.0),
            ..Replan::at(50.0)
        };
        let e = L
            .check_simulation(&with(tiny), 5.0, 0.01)
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "simulation.replan.blend: 1e-300 s is shorter than one plan step (dt = 0.01 s)"
        );
        let slow = Replan::at(0.1);
        let e = L
            .check_simulation(&with(slow), 5.0, 0.01)
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with(
                "simulation.replan.hz: a replan period of 10 s is not shorter than the run (7 s)"
            ),
            "{e}"
        );
    }

    #[test]
    fn sample_count_saturates_instead_of_overflowing() {
        assert_eq!(sample_count(5.0, 0.01), 501);
        assert_eq!(sample_count(5.0, 0.0), u64::MAX);
        assert_eq!(sample_count(f64::INFINITY, 1.0), u64::MAX);
        assert_eq!(sample_count(1e300, 1e-300), u64::MAX);
    }

    #[test]
    fn setting_a_cap_checks_name_and_value() {
        let mut l = Limits::default();
        l.set("samples", 20).unwrap();
        assert_eq!(l.samples, 20);
        // The value is the cap in force: 51 samples pass the defaults, not this one.
        assert!(l.check_samples(5.0, 0.1).is_err());
        assert!(Limits::default().check_samples(5.0, 0.1).is_ok());
        assert!(l.set("samples", 0).is_err());
        let e = l.set("sample", 3).unwrap_err().to_string();
        assert!(
            e.starts_with("--limit sample: unknown limit; allowed: samples,"),
            "{e}"
        );
    }

    #[test]
    fn the_memory_estimate_binds_when_a_count_cap_is_raised() {
        let e = L
            .check_memory("planner.samples", 5_000_001, PLAN_BYTES_PER_SAMPLE)
            .unwrap_err();
        assert!(e.to_string().contains("would need about 6000 MB"), "{e}");
    }
}
