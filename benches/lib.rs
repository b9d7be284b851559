//! The criterion benchmarks of shapeplan live in this package's `[[bench]]` targets
//! (`gamma.rs`, `planner.rs`, `collocation.rs`, `sim.rs`); this library is empty. Run them from
//! the workspace root: `cargo bench --bench planner`.
