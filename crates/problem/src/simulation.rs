//! A finished closed-loop simulation as front ends see it ([`Simulated`]): in
//! `shapeplan-results`, re-exported at its former path.

pub use shapeplan_results::simulation::*;
