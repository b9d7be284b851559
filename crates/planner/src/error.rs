//! Why a plan could not be made.

use shapeplan_core::ModelError;
use shapeplan_trajectory::TrajectoryError;
use thiserror::Error;

/// Why a plan could not be made.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PlanError {
    /// The desired or a constraint trajectory is invalid.
    #[error("trajectory: {0}")]
    Trajectory(#[from] TrajectoryError),
    /// The model refused an input (contributions, …).
    #[error(transparent)]
    Model(#[from] ModelError),
    /// A setting is out of range.
    #[error("setting `{field}`: {reason}")]
    Setting {
        /// The setting.
        field: &'static str,
        /// Why.
        reason: String,
    },
    /// A constraint names a shape that does not exist or is constrained twice.
    #[error("constraint on shape {shape}: {reason}")]
    Constraint {
        /// Index given.
        shape: usize,
        /// Why.
        reason: String,
    },
    /// No whole shape set is left free to plan with.
    #[error(
        "constraints: every shape set has a constrained shape; at least one whole shape set must stay free"
    )]
    AllSetsConstrained,
    /// A constrained set was given a contribution.
    #[error(
        "contributions: shape set `{set}` is constrained, its ratio must be 0 (give the motion to a free set)"
    )]
    ConstrainedSetContributes {
        /// The set.
        set: String,
    },
    /// A planar system was asked to move sideways.
    #[error(
        "desired trajectory moves along y (max |y| = {max_y} m) but {system} has one position variable"
    )]
    NotPlanar {
        /// The system.
        system: String,
        /// Largest |y|.
        max_y: f64,
    },
    /// The initial plan leaves the linear region (Sec. IV-E).
    #[error(
        "the desired motion needs {shape} = {peak_deg:.1}° (set `{set}`), beyond its linear region of {bound_deg}°; slow the motion down, change the contributions, or opt in with allow_nonlinear"
    )]
    OutsideLinearRegion {
        /// Shape set.
        set: String,
        /// Shape coordinate.
        shape: String,
        /// Peak angle of the initial plan, degrees.
        peak_deg: f64,
        /// The limit, degrees.
        bound_deg: f64,
    },
    /// The model is singular along the initial plan.
    #[error("Γ is undefined along the initial plan (M_sux singular)")]
    Singular,
}

impl PlanError {
    /// A [`PlanError::Setting`] for `field`.
    pub(crate) fn setting(field: &'static str, reason: impl Into<String>) -> Self {
        PlanError::Setting {
            field,
            reason: reason.into(),
        }
    }
}
