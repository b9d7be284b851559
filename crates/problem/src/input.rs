//! The one way any reader opens a file (in `shapeplan-results`, re-exported at its former
//! path).

pub use shapeplan_results::input::*;
