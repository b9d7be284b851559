//! The typed problem: everything `plan`, `collocate` and `simulate` need, in one value that
//! scenario files deserialize into, command-line flags override and sweeps change field by
//! field.

use crate::choice::SystemChoice;
use crate::error::{ProblemError, SpecError};
use crate::limits::Limits;
use crate::profile::ConstraintSpec;
use crate::trajectory::TrajectorySpec;
use shapeplan_planner::Request;
use shapeplan_trajectory::Trajectory;
use std::path::PathBuf;

/// The collocation baseline's initial guess.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "kebab-case")
)]
pub enum Init {
    /// All states and inputs zero (as in the paper's Table II).
    #[default]
    Zeros,
    /// The shape planner's plan (its sampled states; the inputs by inverse dynamics).
    Plan,
}

impl Init {
    /// `zeros` or `plan`.
    pub fn as_str(self) -> &'static str {
        match self {
            Init::Zeros => "zeros",
            Init::Plan => "plan",
        }
    }
}

/// Where results go (`[output]` of a scenario file).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Output {
    /// Folder for CSV and JSON (and SVG with `plot`); `None`: only what the command prints.
    pub dir: Option<PathBuf>,
    /// Write SVG figures. Default false.
    pub plot: bool,
    /// Write `animation.html`, the animated view (`shapeplan-view`). Default false.
    pub animate: bool,
}

/// One problem, typed. `Problem::default()` is Table II's: a 2 m nonic line along x in 5 s on
/// the 3D ballbot (preset `ijrr2014`), body only, the planner's and the baseline's defaults.
///
/// The fields are plain and public: each is a typed value that checks itself (the planner's
/// [`Request`] and the collocation's settings through their validating setters, the
/// trajectory and constraints when built).
#[derive(Clone, Debug, Default)]
pub struct Problem {
    /// The system, its preset and parameter overrides.
    pub system: SystemChoice,
    /// The desired position trajectory.
    pub trajectory: TrajectorySpec,
    /// Constrained shapes (Sec. IV-C), by shape name; they replace the planner request's own
    /// constraints when the problem is run.
    pub constraints: Vec<ConstraintSpec>,
    /// The shape planner's settings, contribution ratios included.
    pub planner: Request,
    /// The direct-collocation baseline's settings.
    pub collocation: shapeplan_collocation::CollocationSettings,
    /// The baseline's initial guess.
    pub init: Init,
    /// The closed-loop simulation: mismatch, plant options, settings.
    pub simulation: shapeplan_sim::Setup,
    /// Outputs.
    pub output: Output,
    /// The caps every run of this problem is checked against before it allocates
    /// ([`Limits::default`] unless a front end raised one: the CLI's `--limit`).
    pub limits: Limits,
}

impl Problem {
    /// The desired trajectory, built.
    pub fn desired(&self) -> Result<Trajectory, SpecError> {
        self.trajectory.build(&self.limits)
    }

    /// The planner request for a system whose shape coordinates are `shapes` (in `q_s`
    /// order): [`Problem::planner`] with [`Problem::constraints`] resolved by name, their
    /// profiles covering `total` s (the desired motion's duration).
    pub fn request_for(&self, shapes: &[&str], total: f64) -> Result<Request, ProblemError> {
        let constraints = self
            .constraints
            .iter()
            .enumerate()
            .map(|(i, c)| {
                c.resolve(shapes, total).map_err(|(field, reason)| {
                    let field = match field {
                        "shape" => format!("constrain[{i}].shape"),
                        _ => format!("constrain[{i}]"),
                    };
                    SpecError::new(field, reason)
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(self.planner.clone().with_constraints(constraints))
    }
}
