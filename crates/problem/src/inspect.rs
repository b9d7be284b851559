//! A system's linearisation and Γ at a given shape state ([`SystemChoice::inspect`](crate::SystemChoice::inspect)): in
//! `shapeplan-results`, re-exported at its former path.

pub use shapeplan_results::inspect::*;
