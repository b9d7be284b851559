//! What a view shows: a motion of one system over time, from a plan or a simulation.

use crate::error::ViewError;
use nalgebra::DMatrix;
use shapeplan_planner::LinearLimits;
use shapeplan_report::doc::ObstacleDoc;
use shapeplan_results::{Collocated, Entry, Planned, Simulated, SystemChoice, SystemInfo, entry};

/// Whether the motion was planned or simulated (a simulation has an actual path, compensation
/// shapes and torques).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A plan (Algorithm 1 or the collocation baseline).
    Plan,
    /// A closed-loop simulation (Fig. 4).
    Simulation,
}

/// A motion of one system: every sample's configuration, the paths, and for simulations the
/// controller's signals. Rows are samples.
#[derive(Clone, Debug)]
pub struct Motion {
    /// Shown as the page's title.
    pub title: String,
    /// The system, preset and parameters (rebuilt to draw it).
    pub system: SystemChoice,
    /// Plan or simulation.
    pub kind: Kind,
    /// Sample times, s, increasing.
    pub t: Vec<f64>,
    /// The configuration drawn, `q = [q_x, q_sa, q_su]` (samples × n): the plan's, or the
    /// simulated one.
    pub q: DMatrix<f64>,
    /// Desired world position (samples × n_x), m.
    pub world_desired: DMatrix<f64>,
    /// Planned world position (samples × n_x), m.
    pub world_planned: DMatrix<f64>,
    /// Simulated world position (samples × n_x), m; simulations only.
    pub world_actual: Option<DMatrix<f64>>,
    /// Compensation shapes `q_s^c` (samples × n_s), rad; simulations only.
    pub compensation: Option<DMatrix<f64>>,
    /// Inputs on `[q_x, q_sa]` (samples × (n − n_x)); simulations only.
    pub torque: Option<DMatrix<f64>>,
    /// The linear-region and floor-contact bounds shown beside the angles (Sec. IV-E).
    pub limits: LinearLimits,
    /// The map's obstacles the motion moves among (a navigation's `map.json`), drawn in the
    /// top view and, by height, in the side view; none for other motions.
    pub obstacles: Vec<ObstacleDoc>,
}

/// The choice that rebuilds a system exactly as `info` describes it: its entry among
/// `systems` (the registry's, `shapeplan_problem::registry::SYSTEMS`), its preset, and every
/// parameter's value as an override.
pub fn choice_of(info: &SystemInfo, systems: &[&'static Entry]) -> Result<SystemChoice, ViewError> {
    Ok(SystemChoice {
        entry: entry::find(systems, info.name)?,
        preset: Some(info.preset.clone()),
        overrides: info
            .parameters
            .iter()
            .map(|(n, v)| (n.to_string(), *v))
            .collect(),
    })
}

impl Motion {
    /// The motion of a plan: `q = [q_x, q_s]` as planned; its system found among `systems`
    /// (the registry's).
    pub fn from_planned(
        planned: &Planned,
        title: &str,
        systems: &[&'static Entry],
    ) -> Result<Self, ViewError> {
        let p = &planned.plan;
        let (m, nx, ns) = (p.t.len(), p.qx.ncols(), p.qs[0].ncols());
        let q = DMatrix::from_fn(m, nx + ns, |k, i| {
            if i < nx {
                p.qx[(k, i)]
            } else {
                p.qs[0][(k, i - nx)]
            }
        });
        Ok(Self {
            title: title.to_string(),
            system: choice_of(&planned.system, systems)?,
            kind: Kind::Plan,
            t: p.t.clone(),
            q,
            world_desired: p.world_desired.clone(),
            world_planned: p.world.clone(),
            world_actual: None,
            compensation: None,
            torque: None,
            limits: planned.request.limits(),
            obstacles: Vec::new(),
        })
    }

    /// The motion of a simulation: the simulated `q`, all three paths, compensation and
    /// torques, at every logged tick; its system found among `systems` (the registry's).
    pub fn from_simulated(
        sim: &Simulated,
        title: &str,
        systems: &[&'static Entry],
    ) -> Result<Self, ViewError> {
        let g = &sim.signals;
        Ok(Self {
            title: title.to_string(),
            system: choice_of(&sim.system, systems)?,
            kind: Kind::Simulation,
            t: g.t.clone(),
            q: g.q.clone(),
            world_desired: g.world_desired.clone(),
            world_planned: g.world_planned.clone(),
            world_actual: Some(g.world.clone()),
            compensation: Some(g.qs_c.clone()),
            torque: Some(g.tau.clone()),
            limits: LinearLimits::default(),
            obstacles: Vec::new(),
        })
    }

    /// The motion of a collocation solution: its `q` at the collocation points, the solved
    /// world position as the planned path, and its inputs; its system found among `systems`
    /// (the registry's).
    pub fn from_collocated(
        c: &Collocated,
        title: &str,
        systems: &[&'static Entry],
    ) -> Result<Self, ViewError> {
        let s = &c.solution;
        Ok(Self {
            title: title.to_string(),
            system: choice_of(&c.system, systems)?,
            kind: Kind::Plan,
            t: s.t.clone(),
            q: s.q.clone(),
            world_desired: s.world_desired.clone(),
            world_planned: s.world.clone(),
            world_actual: None,
            compensation: None,
            torque: Some(s.tau.clone()),
            limits: LinearLimits::default(),
            obstacles: Vec::new(),
        })
    }

    /// Every `stride`-th sample (≥ 1), the last one always kept, for a smaller page.
    pub fn every(&self, stride: usize) -> Self {
        let n = self.t.len();
        let mut keep: Vec<usize> = (0..n).step_by(stride.max(1)).collect();
        if n > 0 && keep.last() != Some(&(n - 1)) {
            keep.push(n - 1);
        }
        let pick =
            |m: &DMatrix<f64>| DMatrix::from_fn(keep.len(), m.ncols(), |k, i| m[(keep[k], i)]);
        Self {
            title: self.title.clone(),
            system: self.system.clone(),
            kind: self.kind,
            t: keep.iter().map(|&k| self.t[k]).collect(),
            q: pick(&self.q),
            world_desired: pick(&self.world_desired),
            world_planned: pick(&self.world_planned),
            world_actual: self.world_actual.as_ref().map(pick),
            compensation: self.compensation.as_ref().map(pick),
            torque: self.torque.as_ref().map(pick),
            limits: self.limits,
            obstacles: self.obstacles.clone(),
        }
    }
}
