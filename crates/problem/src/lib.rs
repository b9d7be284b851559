//! # shapeplan-problem
//!
//! One typed problem and one way to run code on a system chosen at run time, under every
//! front end (the CLI, scenario files, Python):
//!
//! - [`registry`]: the systems, one line each, with what front ends list (name, dimensions,
//!   presets, parameters); the only place outside the system crates that names a system;
//! - [`SystemVisitor`]: generic code run on the chosen system ([`VisitEntry::visit`],
//!   [`Visit::visit`]): commands are written once, generic over
//!   [`ShapeAcceleratedSystem`](shapeplan_core::ShapeAcceleratedSystem), and work on every
//!   system;
//! - [`Problem`]: system choice, desired trajectory ([`TrajectorySpec`]), constrained shapes
//!   ([`ConstraintSpec`]), the planner's request (contributions included), the collocation
//!   baseline's settings and initial guess, the simulation set-up, outputs; with
//!   [`Problem::plan`], [`Problem::collocate`] and [`Problem::simulate`];
//! - [`Scale`]: a system's mass, centre-of-mass height and pendulum rate from its body
//!   description ([`SystemChoice::scale`]), what a Monte Carlo study's defaults scale with.
//!
//! The result types, the system handles ([`Entry`], [`SystemChoice`], [`SystemVisitor`]), the
//! caps, the reader and the errors live in `shapeplan-results`, below the systems (so the
//! report and the view do not rebuild when a system changes); they are re-exported here at
//! their former paths.
//!
//! With the `serde` feature the problem's own types (and the planner's and collocation's
//! enums) deserialize, which is how scenario files (`shapeplan-scenario`) are read.
//!
//! ```
//! use shapeplan_problem::{Problem, SystemChoice, TrajectorySpec, registry};
//!
//! // Table II's problem on the cart-pole instead of the ballbot.
//! let mut problem = Problem {
//!     system: SystemChoice::new(registry::CART_POLE),
//!     ..Problem::default()
//! };
//! let planned = problem.plan().unwrap();
//! assert_eq!(planned.plan.status.as_str(), "converged");
//! assert!((planned.plan.rmse_world - 0.0211).abs() < 0.0211 * 0.02); // Table II
//!
//! // Typed fields, not strings: twice the time, a gentler motion, a smaller error.
//! problem.trajectory.set_duration(10.0).unwrap();
//! assert!(problem.plan().unwrap().plan.rmse_world < planned.plan.rmse_world);
//!
//! // The same problem on every system, without naming one.
//! for entry in registry::SYSTEMS {
//!     let p = Problem { system: SystemChoice::new(entry), ..Problem::default() };
//!     assert!(p.plan().unwrap().plan.feasible, "{}", entry.name);
//! }
//! ```

#![warn(missing_docs)]

pub mod choice;
pub mod error;
pub mod fmt;
pub mod input;
pub mod inspect;
pub mod limits;
pub mod prepared;
pub mod problem;
pub mod profile;
pub mod registry;
pub mod run;
pub mod scale;
pub mod simulation;
pub mod trajectory;
pub mod visitor;
pub mod warm_start;

pub use choice::{SystemChoice, SystemInfo, info_of};
pub use error::{ProblemError, SpecError};
pub use inspect::{Inspection, ShapeState};
pub use limits::{LimitError, Limits};
pub use prepared::PlannedOnce;
pub use problem::{Init, Output, Problem};
pub use profile::{ConstraintSpec, ShapeProfile};
pub use registry::{Dims, Entry};
pub use registry::{Visit, VisitEntry};
pub use run::{Collocated, Planned};
pub use scale::Scale;
pub use shapeplan_results::{Part, Placed, Placement};
pub use shapeplan_results::{PlannedStudy, StudyProblem};
pub use simulation::{PlanSummary, Signals, Simulated, Tracking};
pub use trajectory::{SegmentSpec, TrajectorySpec};
pub use visitor::SystemVisitor;
