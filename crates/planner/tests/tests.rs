//! The integration tests of shapeplan-planner, one binary; each file is a module.

mod moving_start;
mod planner;
mod replan_drift;
mod warm_start;
