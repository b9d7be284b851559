//! A study: the scenario, how many trials, the seed, and the ranges each trial's disturbances
//! are drawn from.

use crate::error::StudyError;
use shapeplan_results::{ProblemError, Scale, StudyProblem, SystemChoice};
use shapeplan_sim::Replan;

/// The ranges trial disturbances are drawn from (uniformly unless said otherwise). Plain struct;
/// its defaults scale with the robot ([`Ranges::scaled`], docs/montecarlo.md, "Defaults that
/// scale with the robot").
#[derive(Clone, Debug, PartialEq)]
pub struct Ranges {
    /// Relative plant mismatch bound `P`: body mass, CoM height and body inertia are each
    /// scaled by `1 + u`, `u` uniform in `[−P, P]`. Default 0.2 (±20 %); in `[0, 0.9)`.
    pub mismatch: f64,
    /// Largest push magnitude `F`, N: each trial is pushed with a magnitude uniform in
    /// `[0, F]`, in a uniform direction, at a uniform time within the desired motion. Default
    /// [`PUSH_WEIGHT_FRACTION`] of the robot's balancing weight ([`Scale::balancing_weight_n`]);
    /// 0 for no push.
    pub push_max: f64,
    /// Push duration `D`, s. Default 0.5; > 0.
    pub push_duration: f64,
    /// Sensor noise standard deviation on every angle, degrees (0: none). Default
    /// [`NOISE_ANGLE_DEG`].
    pub noise_angle_deg: f64,
    /// Sensor noise standard deviation on every rate, degrees/s (0: none). Default
    /// [`NOISE_RATE_PER_PENDULUM_RATE`] × the robot's pendulum rate × the angle noise.
    pub noise_rate_deg_s: f64,
    /// Friction on every trial: the system's own
    /// ([`ShapeAcceleratedSystem::friction`](shapeplan_core::ShapeAcceleratedSystem::friction):
    /// the CMU ball-drive values on the ballbots; docs/model.md).
    /// Default true.
    pub friction: bool,
    /// Largest initial position offset per world coordinate, m (uniform in `[−o, o]`).
    /// Default [`OFFSET_HEIGHT_FRACTION`] of the robot's pendulum length
    /// ([`Scale::pendulum_length_m`]).
    pub offset: f64,
}

/// The default largest push as a fraction of the robot's balancing weight `W`
/// ([`Scale::balancing_weight_n`]: the steady push on its lean body that holds it at a lean of
/// 1 rad): a push long against the robot's time constant leans it by about `F / W` rad whatever
/// its size, so a fraction of `W` is the same push to every robot. `W` is the lean body's
/// weight on a cart-pole, not the robot's: a heavier cart does not help the pole stand a push.
/// 0.1 (the cart-pole's 0.981 N, the ballbot's 43.9 N).
pub const PUSH_WEIGHT_FRACTION: f64 = 0.1;

/// The default largest initial offset as a fraction of the robot's pendulum length
/// `ℓ = g / λ²` ([`Scale::pendulum_length_m`], `λ` the rate at which its lean grows when nothing
/// balances it, [`Scale::unstable_rate`]): recovering from an offset `o` in the robot's own
/// time `1/λ` asks an acceleration of about `o λ²`, so a lean of about `o λ² / g = o / ℓ` rad,
/// the same on every robot. 0.03 (the cart-pole's 7.5 mm).
pub const OFFSET_HEIGHT_FRACTION: f64 = 0.03;

/// The default sensor noise on every angle, degrees: an angle is dimensionless, so the same on
/// every robot. 0.05.
pub const NOISE_ANGLE_DEG: f64 = 0.05;

/// The default rate noise in units of the angle noise per the robot's pendulum time
/// ([`Scale::pendulum_rate`], `λ`: the rate at which its lean grows when nothing balances it):
/// the same noise relative to the robot's own motions, which are faster the smaller it is.
/// 2.5 (the cart-pole's 0.783 °/s).
pub const NOISE_RATE_PER_PENDULUM_RATE: f64 = 2.5;

impl Ranges {
    /// The default ranges for a robot of scale `scale`: ±20 % mismatch, pushes up to
    /// [`PUSH_WEIGHT_FRACTION`] of its balancing weight for 0.5 s, [`NOISE_ANGLE_DEG`] of angle noise
    /// and [`NOISE_RATE_PER_PENDULUM_RATE`] pendulum rates of it on the rates, its own
    /// friction, and offsets up to [`OFFSET_HEIGHT_FRACTION`] of its pendulum length.
    /// Each value is rounded to 3 significant digits, so the manifests and `--help` read plainly.
    pub fn scaled(scale: &Scale) -> Self {
        Self {
            mismatch: 0.2,
            push_max: round3(PUSH_WEIGHT_FRACTION * scale.balancing_weight_n),
            push_duration: 0.5,
            noise_angle_deg: NOISE_ANGLE_DEG,
            noise_rate_deg_s: round3(
                NOISE_RATE_PER_PENDULUM_RATE * scale.pendulum_rate() * NOISE_ANGLE_DEG,
            ),
            friction: true,
            offset: round3(OFFSET_HEIGHT_FRACTION * scale.pendulum_length_m()),
        }
    }

    /// The default ranges of the system `choice` names ([`Ranges::scaled`] of its scale).
    pub fn for_system(choice: &SystemChoice) -> Result<Self, StudyError> {
        let scale = choice.scale().map_err(ProblemError::from)?;
        Ok(Self::scaled(&scale))
    }
}

/// `v` rounded to 3 significant digits (0 and non-finite values as they are).
fn round3(v: f64) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    let digits = 2 - v.abs().log10().floor() as i32;
    let p = 10f64.powi(digits);
    (v * p).round() / p
}

/// One Monte Carlo study: `trials` runs of `problem` (planned once on its nominal model), each
/// with disturbances drawn from `ranges` by a generator seeded from `(seed, trial index)` only,
/// run under every [`Architecture`].
///
/// The problem is any [`StudyProblem`] (in `shapeplan-results`, below the systems): the front
/// ends' is the typed problem, `Study<shapeplan_problem::Problem>`, which plans once and
/// simulates each trial with the code the registry's crate compiles for every system. So this
/// crate depends on no system and on no registry, and editing a system does not rebuild it.
#[derive(Clone, Debug)]
pub struct Study<P: StudyProblem> {
    /// The scenario (system, desired motion, planner request, simulation settings).
    pub problem: P,
    /// Number of trials (≥ 1, at most [`shapeplan_results::limits::MAX_MONTE_CARLO_TRIALS`]
    /// unless raised with `--limit monte-carlo-trials=N`).
    pub trials: usize,
    /// The study's seed.
    pub seed: u64,
    /// The disturbance ranges.
    pub ranges: Ranges,
    /// Replan rate of the replanning architectures, Hz. Default 50.
    pub replan_hz: f64,
}

impl<P: StudyProblem> Study<P> {
    /// A study of `problem` with the default ranges of its system ([`Ranges::for_system`]),
    /// 50 Hz replanning; fails as building the problem's system does.
    pub fn new(problem: P, trials: usize, seed: u64) -> Result<Self, StudyError> {
        let ranges = Ranges::for_system(problem.system())?;
        Ok(Self {
            problem,
            trials,
            seed,
            ranges,
            replan_hz: 50.0,
        })
    }

    /// Checks the study's own fields (the scenario is checked when it is planned).
    pub fn validate(&self) -> Result<(), StudyError> {
        if self.trials == 0 {
            return Err(StudyError::field("trials", "must be at least 1, got 0"));
        }
        self.problem
            .limits()
            .check_monte_carlo_trials(self.trials)?;
        self.ranges.validate()?;
        positive_finite("replan_hz", self.replan_hz)
    }

    /// Everything that decides the trials' results, as text: two folders with the same
    /// description (and version and seed) hold parts of the same study. The typed problem's
    /// `Debug` form is complete (every field), and stable within a version. It also holds
    /// replanning's defaults at the study's rate (`replan_defaults`, [`Replan::at`]), which the
    /// replanning architectures run where the problem gives no replanning settings: a change
    /// of those defaults changes the description, so shards made before and after it do not
    /// merge as one study.
    pub fn description(&self) -> String {
        format!(
            "trials={} replan_hz={} ranges={:?} problem={:?} replan_defaults={:?}",
            self.trials,
            self.replan_hz,
            self.ranges,
            self.problem,
            Replan::at(self.replan_hz)
        )
    }
}

fn positive_finite(field: &str, v: f64) -> Result<(), StudyError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(StudyError::field(
            field,
            format!(
                "must be positive and finite, got {}",
                shapeplan_results::fmt::number(v)
            ),
        ))
    }
}

/// The largest initial offset a study may draw, m: beyond it the robot starts farther from
/// its path than any balancing robot can be asked to recover from (the replans blend an
/// error out over 2 s; docs/montecarlo.md). 10 m.
pub const MAX_OFFSET_M: f64 = 10.0;

/// The largest push a study may draw, N: about 20 times the ballbot's weight-scale push
/// that already topples every architecture (docs/montecarlo.md). 10 kN.
pub const MAX_PUSH_N: f64 = 10_000.0;

impl Ranges {
    /// Checks the ranges: each finite, in its interval, and within physical sense (offsets
    /// up to [`MAX_OFFSET_M`], pushes up to [`MAX_PUSH_N`]).
    pub fn validate(&self) -> Result<(), StudyError> {
        let r = self;
        let check = |field: &str, v: f64, ok: bool, want: &str| {
            if v.is_finite() && ok {
                Ok(())
            } else {
                Err(StudyError::field(
                    field,
                    format!("must be {want}, got {}", shapeplan_results::fmt::number(v)),
                ))
            }
        };
        check(
            "ranges.mismatch",
            r.mismatch,
            (0.0..0.9).contains(&r.mismatch),
            "in [0, 0.9)",
        )?;
        check(
            "ranges.push_max",
            r.push_max,
            r.push_max >= 0.0,
            "non-negative and finite",
        )?;
        check(
            "ranges.push_duration",
            r.push_duration,
            r.push_duration > 0.0,
            "positive and finite",
        )?;
        check(
            "ranges.noise_angle_deg",
            r.noise_angle_deg,
            r.noise_angle_deg >= 0.0,
            "non-negative and finite",
        )?;
        check(
            "ranges.noise_rate_deg_s",
            r.noise_rate_deg_s,
            r.noise_rate_deg_s >= 0.0,
            "non-negative and finite",
        )?;
        check(
            "ranges.offset",
            r.offset,
            r.offset >= 0.0,
            "non-negative and finite",
        )?;
        check(
            "ranges.offset",
            r.offset,
            r.offset <= MAX_OFFSET_M,
            &format!("at most {MAX_OFFSET_M} m (an initial offset beyond the study's scale)"),
        )?;
        check(
            "ranges.push_max",
            r.push_max,
            r.push_max <= MAX_PUSH_N,
            &format!("at most {MAX_PUSH_N} N"),
        )
    }
}

impl<P: StudyProblem> Study<P> {
    /// FNV-1a (64 bit) of [`Study::description`], hex: a short settings fingerprint for
    /// manifests (not a security hash; the description is stored next to it).
    pub fn settings_hash(&self) -> String {
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for b in self.description().bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
        format!("{h:016x}")
    }
}

/// How the robot is controlled in a trial; every trial runs under each.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Architecture {
    /// The plan only: the balancing controller tracks it, no outer position loop.
    OpenLoop,
    /// The paper's Fig. 4: plan + outer-loop PD (compensation shapes, Eq. 36).
    Fig4,
    /// Replanning from the measured state at [`Study::replan_hz`], with the outer loop.
    Replan,
    /// Replanning without the outer loop.
    ReplanOpenLoop,
}

impl Architecture {
    /// Every architecture, in report order.
    pub const ALL: [Architecture; 4] = [
        Architecture::OpenLoop,
        Architecture::Fig4,
        Architecture::Replan,
        Architecture::ReplanOpenLoop,
    ];

    /// The name in files: `open-loop`, `fig4`, `replan`, `replan-open-loop`.
    pub fn as_str(self) -> &'static str {
        match self {
            Architecture::OpenLoop => "open-loop",
            Architecture::Fig4 => "fig4",
            Architecture::Replan => "replan",
            Architecture::ReplanOpenLoop => "replan-open-loop",
        }
    }

    /// From [`Architecture::as_str`]'s names.
    pub fn parse(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|a| a.as_str() == name)
    }

    /// Whether the outer-loop PD runs.
    pub fn outer_loop(self) -> bool {
        matches!(self, Architecture::Fig4 | Architecture::Replan)
    }

    /// Whether the planner runs in the loop.
    pub fn replans(self) -> bool {
        matches!(self, Architecture::Replan | Architecture::ReplanOpenLoop)
    }
}
