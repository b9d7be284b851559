//! Why a problem could not be built or run: [`SpecError`], [`ProblemError`] (in
//! `shapeplan-results`, re-exported at their former path).

pub use shapeplan_results::error::*;
