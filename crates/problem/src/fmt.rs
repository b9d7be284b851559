//! Values echoed in error messages (in `shapeplan-results`, re-exported at its former path).

pub use shapeplan_results::fmt::*;
