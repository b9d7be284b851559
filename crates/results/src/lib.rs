//! # shapeplan-results
//!
//! What the readers and writers of shapeplan's runs need, below the systems: this crate
//! depends on the core and the engines (trajectory, planner, collocation, simulator) and on no
//! system (`tests/tidy.rs` checks it), so the report, the view and the Monte Carlo study, which
//! need only what is here, are not rebuilt when a system changes.
//!
//! - the run's results: [`Planned`], [`Collocated`] (and its [`Init`]), [`Simulated`] (with
//!   [`Signals`], [`PlanSummary`], [`Tracking`]), [`Inspection`] (at a [`ShapeState`]), the
//!   system as front ends list it ([`SystemInfo`]), its physical [`Scale`], its appearance
//!   placed at a motion's samples ([`Placement`]);
//! - the system handles they name: a registered system's [`Entry`] (built by the registry,
//!   `shapeplan_problem::registry`, with [`Entry::of`]), a [`SystemChoice`] of one, and the
//!   [`SystemVisitor`] trait (the visit itself is the registry's, `shapeplan_problem::Visit`);
//! - what every reader shares: the caps ([`limits`], [`Limits`]), the one file reader
//!   ([`input`]), values echoed in errors ([`fmt`]), the problem's errors ([`ProblemError`],
//!   [`SpecError`]);
//! - what a Monte Carlo study needs of its problem ([`StudyProblem`], [`PlannedStudy`]), so
//!   the study names neither the problem's crate nor a system.
//!
//! `shapeplan-problem` re-exports every item at its former path (`shapeplan_problem::Simulated`,
//! `shapeplan_problem::limits::Limits`, …).

#![warn(missing_docs)]

pub mod choice;
pub mod entry;
pub mod error;
pub mod fmt;
pub mod input;
pub mod inspect;
pub mod limits;
pub mod placement;
pub mod run;
pub mod scale;
pub mod simulation;
pub mod study;
pub mod visitor;

pub use choice::{SystemChoice, SystemInfo, info_of};
pub use entry::{Dims, Entry};
pub use error::{ProblemError, SpecError};
pub use inspect::{Inspection, ShapeState};
pub use limits::{LimitError, Limits};
pub use placement::{Part, Placed, Placement};
pub use run::{Collocated, Init, Planned};
pub use scale::Scale;
pub use simulation::{PlanSummary, Signals, Simulated, Tracking};
pub use study::{PlannedStudy, StudyProblem};
pub use visitor::SystemVisitor;
