//! A navigation as any run's problem (docs/navigation.md, "Navigation scenarios"): a scenario
//! document with `[map]` and `[navigation]` is navigated once ([`mod@crate::navigate`]), and
//! its route's desired trajectory at the timing found becomes the problem's, so `simulate`
//! and `montecarlo` run it with their own settings and outputs like any other problem. The
//! simulated footprint's clearance to the map ([`simulated_clearance`]) is what a run reports
//! of it.

use crate::file::parse;
use crate::footprint::{Capsule, footprint_into};
use crate::map::Map;
use crate::navigate::{NavError, Navigated, navigate};
use nalgebra::{DMatrix, SVector};
use shapeplan_core::ShapeAcceleratedSystem;
use shapeplan_problem::Visit as _;
use shapeplan_problem::{Problem, ProblemError, SystemVisitor};
use std::path::Path;

/// Navigates the navigation file text `text` (`system`, `[map]`, `[navigation]`; `file` names
/// it in errors, a ROS map it names is read relative to `base`) with `problem`'s system and
/// settings, and makes its desired trajectory `problem`'s: the map and the navigation.
pub fn navigate_into(
    problem: &mut Problem,
    text: &str,
    file: &str,
    base: &Path,
) -> Result<(Map, Navigated), NavError> {
    let nav = parse(text, file)?;
    let map = nav.map.map(file, base, &problem.limits)?;
    let n = navigate(problem, &map, &nav.navigation, file)?;
    problem.trajectory = n.trajectory.clone();
    Ok((map, n))
}

/// The footprint's clearance to `map` at every row of `q` (ticks × n: a simulation's true
/// configurations, `Signals::q`), for `problem`'s system, m.
pub fn simulated_clearance(
    problem: &Problem,
    map: &Map,
    q: &DMatrix<f64>,
) -> Result<Vec<f64>, NavError> {
    Ok(problem
        .system
        .visit(Along { map, q })
        .map_err(ProblemError::from)?)
}

struct Along<'a> {
    map: &'a Map,
    q: &'a DMatrix<f64>,
}

impl SystemVisitor for Along<'_> {
    type Output = Vec<f64>;
    fn visit<S, const NX: usize, const NS: usize, const N: usize>(self, sys: &S) -> Vec<f64>
    where
        S: ShapeAcceleratedSystem<NX, NS, N>,
    {
        let look = sys.appearance();
        let mut caps: Vec<Capsule> = Vec::new();
        (0..self.q.nrows())
            .map(|k| {
                let mut q = SVector::<f64, N>::zeros();
                for i in 0..N.min(self.q.ncols()) {
                    q[i] = self.q[(k, i)];
                }
                footprint_into(sys, &look, &q, &mut caps);
                self.map.footprint_clearance(&caps)
            })
            .collect()
    }
}
