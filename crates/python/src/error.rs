//! Rust errors as `shapeplan.Error` (a `ValueError`): the message is the one the CLI prints
//! after `error: `, and the `field` attribute names the field it is about (`set.m_b`,
//! `trajectory.to`, `planner.dt`, `qs`, …; `None` where the error is about no one field).

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use shapeplan_collocation::CollocationError;
use shapeplan_core::ModelError;
use shapeplan_planner::PlanError;
use shapeplan_problem::ProblemError;
use shapeplan_problem::limits::LimitError;
use shapeplan_scenario::ScenarioError;
use shapeplan_sim::SimError;
use shapeplan_trajectory::TrajectoryError;

pyo3::create_exception!(
    shapeplan,
    Error,
    PyValueError,
    "Bad input or a problem the library refuses. `str(e)` is the CLI's message; `e.field` \
     names the field (dotted as in scenario files, e.g. `set.m_b`, `trajectory.to`), or is \
     None when the error is about no single field."
);

/// A message and the field it names, before it becomes a Python exception (kept `Send` so a
/// worker thread can hand it back).
#[derive(Debug, Clone)]
pub struct Failure {
    /// The message, as the CLI prints it.
    pub message: String,
    /// The field, where one is named.
    pub field: Option<String>,
}

impl Failure {
    /// A failure about `field`: the message is `field: reason`, as the CLI's are.
    pub fn at(field: impl Into<String>, reason: impl std::fmt::Display) -> Self {
        let field = field.into();
        Self {
            message: format!("{field}: {reason}"),
            field: Some(field),
        }
    }

    /// The Python exception.
    pub fn into_py(self, py: Python<'_>) -> PyErr {
        let err = Error::new_err(self.message);
        // Setting an attribute on a fresh exception instance cannot fail in practice; if it
        // did, the exception without its field is still the right exception to raise.
        let _ = err.value(py).setattr("field", self.field);
        err
    }
}

impl From<Failure> for PyErr {
    fn from(f: Failure) -> Self {
        Python::attach(|py| f.into_py(py))
    }
}

/// The field a model error names.
fn model_field(e: &ModelError) -> Option<String> {
    Some(match e {
        ModelError::WrongLength { field, .. }
        | ModelError::NonFinite { field, .. }
        | ModelError::Parse { field, .. } => field.clone(),
        ModelError::UnknownSystem { .. } => "system".into(),
        ModelError::UnknownParameter { name, .. } | ModelError::InvalidParameter { name, .. } => {
            format!("set.{name}")
        }
        ModelError::UnknownPreset { .. } => "preset".into(),
        ModelError::UnknownShapeSet { .. }
        | ModelError::DuplicateShapeSet { .. }
        | ModelError::NegativeContribution { .. }
        | ModelError::ContributionSum { .. }
        | ModelError::RankDeficient { .. } => "contributions".into(),
        ModelError::SingularMsux { .. } => "qs".into(),
        ModelError::SingularMass { .. } => "q".into(),
    })
}

/// The field a planner error names.
fn plan_field(e: &PlanError) -> Option<String> {
    match e {
        PlanError::Model(m) => model_field(m),
        PlanError::Setting { field, .. } => Some(format!("planner.{field}")),
        // The sampling step is the planner's setting, though the trajectory checks it.
        PlanError::Trajectory(TrajectoryError::DtNotDividing { .. }) => Some("planner.dt".into()),
        PlanError::Trajectory(_) | PlanError::NotPlanar { .. } => Some("trajectory".into()),
        PlanError::OutsideLinearRegion { .. } => Some("trajectory".into()),
        PlanError::Constraint { .. } | PlanError::AllSetsConstrained => Some("constrain".into()),
        PlanError::ConstrainedSetContributes { .. } => Some("contributions".into()),
        _ => None,
    }
}

impl From<&ModelError> for Failure {
    fn from(e: &ModelError) -> Self {
        Self {
            message: e.to_string(),
            field: model_field(e),
        }
    }
}

impl From<&ProblemError> for Failure {
    fn from(e: &ProblemError) -> Self {
        let field = match e {
            ProblemError::Spec(s) => Some(s.field.clone()),
            ProblemError::Model(m) => model_field(m),
            ProblemError::Plan(p) => plan_field(p),
            ProblemError::Collocation(c) => match c {
                CollocationError::Setting { field, .. } => Some(format!("collocation.{field}")),
                CollocationError::Guess { field, .. } => Some(format!("init.{field}")),
                CollocationError::Model(m) => model_field(m),
                CollocationError::Trajectory(_) | CollocationError::NotPlanar { .. } => {
                    Some("trajectory".into())
                }
                _ => None,
            },
            ProblemError::Sim(s) => match s {
                SimError::Setting { field, .. } => Some(format!("simulation.{field}")),
                SimError::Model(m) => model_field(m),
                SimError::Plan(p) => plan_field(p),
                SimError::Trajectory(_) => Some("trajectory".into()),
                _ => None,
            },
            ProblemError::Infeasible { .. } => None,
            ProblemError::Limit(l) => match l {
                LimitError::Count { field, .. }
                | LimitError::Memory { field, .. }
                | LimitError::TooFew { field, .. } => Some(field.clone()),
                _ => None,
            },
        };
        Self {
            message: e.to_string(),
            field,
        }
    }
}

impl Failure {
    /// A scenario error. `located`: keep `file:line:column:` (a file or TOML text the user
    /// wrote); a dict (`<dict>`) has no lines, so its message starts at the field.
    pub fn from_scenario(e: &ScenarioError, located: bool) -> Self {
        let located = located
            && !matches!(e, ScenarioError::At { file, .. } | ScenarioError::File { file, .. } if file == "<dict>");
        match e {
            ScenarioError::At { field, reason, .. } => Self {
                message: if located {
                    e.to_string()
                } else {
                    format!("{field}: {reason}")
                },
                field: Some(field.clone()),
            },
            // A keyword given on top of the document: the message and the field name it as
            // written (`noise.rate_deg_s` of `noise=`).
            ScenarioError::Given { given, part, .. } => Self {
                message: e.to_string(),
                field: Some(match part {
                    Some(p) if p.starts_with('[') => format!("{given}{p}"),
                    Some(p) => format!("{given}.{p}"),
                    None => given.clone(),
                }),
            },
            ScenarioError::File { reason, .. } => Self {
                message: if located {
                    e.to_string()
                } else {
                    reason.clone()
                },
                field: None,
            },
        }
    }
}
