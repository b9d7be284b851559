//! Running generic code on a system chosen at run time: the [`SystemVisitor`] trait (in
//! `shapeplan-results`, re-exported at its former path) and the registry's visit of an entry
//! or a choice ([`Visit`], [`VisitEntry`]).
//!
//! ```
//! use shapeplan_core::ShapeAcceleratedSystem;
//! use shapeplan_problem::{SystemVisitor, VisitEntry, registry};
//!
//! /// The number of shape variables of a system.
//! struct ShapeCount;
//! impl SystemVisitor for ShapeCount {
//!     type Output = usize;
//!     fn visit<S, const NX: usize, const NS: usize, const N: usize>(self, _: &S) -> usize
//!     where
//!         S: ShapeAcceleratedSystem<NX, NS, N>,
//!     {
//!         NS
//!     }
//! }
//! assert_eq!(registry::BALLBOT_ARMS.visit(None, &[], ShapeCount).unwrap(), 6);
//! ```

pub use crate::registry::{Visit, VisitEntry};
pub use shapeplan_results::visitor::*;
