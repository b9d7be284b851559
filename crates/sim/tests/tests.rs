//! The integration tests of shapeplan-sim, one binary; each file is a module.

mod alloc;
mod estimate;
mod replan;
mod sim;
mod stability;
