//! A sweep: a base problem, one or two varied settings, and their grid, checked before
//! anything is planned; each grid point's problem is the base with the varied settings set as
//! typed fields, planned in parallel.

use crate::axis::{Axis, Setting, Value, systems_of};
use crate::error::SweepError;
use crate::row::PointRow;
use rayon::prelude::*;
use shapeplan_core::Contributions;
use shapeplan_problem::{Problem, TrajectorySpec, limits};

/// A checked sweep.
#[derive(Clone, Debug)]
pub struct Sweep {
    /// The problem every grid point changes.
    pub base: Problem,
    /// The varied settings, first outermost.
    pub axes: Vec<Axis>,
    /// The grid: per point, the index of its value on each axis, first axis outermost.
    pub grid: Vec<Vec<usize>>,
}

impl Sweep {
    /// The sweep of `base` over `vary` (`SETTING=A:B:N` or `SETTING=v1,v2,..`, one or two):
    /// each setting known and its grid well formed, the same setting not twice, duration and
    /// distance only on a trajectory that has them, and the grid within the sweep-points cap.
    pub fn new(base: Problem, vary: &[String]) -> Result<Self, SweepError> {
        let axis = |index: usize, reason: String| SweepError::Axis {
            index,
            text: vary[index].clone(),
            reason,
        };
        match vary.len() {
            0 => {
                return Err(SweepError::Spec {
                    reason: "no setting given; a sweep varies one or two".into(),
                });
            }
            n if n > 2 => {
                return Err(axis(
                    2,
                    format!("{n} settings given; a sweep varies one or two"),
                ));
            }
            _ => {}
        }
        let systems = systems_of(vary, base.system.entry).map_err(|(i, e)| axis(i, e))?;
        let axes = vary
            .iter()
            .enumerate()
            .map(|(i, v)| Axis::parse(v, &systems, &base.limits).map_err(|e| axis(i, e)))
            .collect::<Result<Vec<_>, _>>()?;
        // Duration and distance change the line (duration also a hold); any other trajectory
        // would ignore them and the sweep would repeat one plan.
        let kind = base.trajectory.kind();
        for (i, a) in axes.iter().enumerate() {
            let fits = match a.setting {
                Setting::Duration => kind == "line" || kind == "hold",
                Setting::Distance => kind == "line",
                _ => true,
            };
            if !fits {
                return Err(axis(
                    i,
                    format!(
                        "`{}` cannot be varied on a `{kind}` trajectory (allowed on: line{})",
                        a.setting.name(),
                        if a.setting == Setting::Duration {
                            ", hold"
                        } else {
                            ""
                        }
                    ),
                ));
            }
        }
        if axes.len() == 2 && axes[0].setting == axes[1].setting {
            return Err(axis(
                1,
                format!("`{}` varied twice", axes[0].setting.name()),
            ));
        }
        let points = axes.iter().map(|a| a.values.len() as u64).product::<u64>();
        let cap = base.limits.sweep_points as u64;
        limits::check_named("points", points, cap, "sweep-points").map_err(|e| {
            SweepError::Spec {
                reason: e.to_string().replacen("points: ", "the grid's ", 1),
            }
        })?;
        let mut grid: Vec<Vec<usize>> = vec![vec![]];
        for a in &axes {
            grid = grid
                .into_iter()
                .flat_map(|g| {
                    (0..a.values.len()).map(move |i| {
                        let mut g = g.clone();
                        g.push(i);
                        g
                    })
                })
                .collect();
        }
        Ok(Self { base, axes, grid })
    }

    /// The values of grid point `g`.
    pub fn point(&self, g: &[usize]) -> Vec<&Value> {
        self.axes
            .iter()
            .zip(g)
            .map(|(a, &i)| &a.values[i])
            .collect()
    }

    /// The problem at grid point `g`: the base with the varied settings set.
    pub fn problem(&self, g: &[usize]) -> Result<Problem, String> {
        let point = self.point(g);
        let mut p = self.base.clone();
        for (axis, v) in self.axes.iter().zip(&point) {
            match (&axis.setting, v) {
                (Setting::System, Value::System(e)) => p.system.entry = e,
                (Setting::Duration, Value::Number(x)) => {
                    p.trajectory.set_duration(*x).map_err(|e| e.to_string())?
                }
                (Setting::Parameter(name), Value::Number(x)) => {
                    p.system.overrides.push((name.clone(), *x));
                }
                _ => {}
            }
        }
        for (axis, v) in self.axes.iter().zip(&point) {
            match (&axis.setting, v) {
                (Setting::Distance, Value::Number(d)) => {
                    if let TrajectorySpec::Line { from, to, .. } = &mut p.trajectory {
                        let f = from
                            .as_deref()
                            .map_or([0.0, 0.0], |f| [f[0], f.get(1).copied().unwrap_or(0.0)]);
                        let (dx, dy) = (to[0] - f[0], to.get(1).copied().unwrap_or(0.0) - f[1]);
                        let len = dx.hypot(dy);
                        let (ux, uy) = if len > 0.0 {
                            (dx / len, dy / len)
                        } else {
                            (1.0, 0.0)
                        };
                        *to = vec![f[0] + d * ux, f[1] + d * uy];
                    }
                }
                (Setting::BodyShare, Value::Number(s)) => {
                    let info = p.system.info().map_err(|e| e.to_string())?;
                    let others: Vec<&str> = info
                        .shape_sets
                        .iter()
                        .map(|s| s.name)
                        .filter(|n| *n != "body")
                        .collect();
                    let mut pairs = vec![("body".to_string(), *s)];
                    for o in &others {
                        pairs.push((o.to_string(), (1.0 - s) / others.len() as f64));
                    }
                    p.planner = std::mem::take(&mut p.planner)
                        .with_contributions(Contributions::new(pairs));
                }
                _ => {}
            }
        }
        Ok(p)
    }

    /// Plans every grid point in parallel (rayon; rows in grid order); `progress` is called
    /// once per planned point, from any thread. A point that cannot be planned is a row with
    /// status `error` and the reason, never an abort: a sweep is for finding such limits.
    pub fn run(&self, progress: &(dyn Fn(&PointRow) + Sync)) -> Vec<PointRow> {
        self.run_until(progress, &|| false)
            .expect("a sweep that is never stopped finishes")
    }

    /// [`Sweep::run`], stopped once `stop` returns true (asked before each point is planned,
    /// from any thread): `None` then. The Python package's Ctrl-C stops a sweep this way.
    pub fn run_until(
        &self,
        progress: &(dyn Fn(&PointRow) + Sync),
        stop: &(dyn Fn() -> bool + Sync),
    ) -> Option<Vec<PointRow>> {
        self.grid
            .par_iter()
            .map(|g| {
                if stop() {
                    return None;
                }
                let row = PointRow::of(self, g);
                progress(&row);
                Some(row)
            })
            .collect()
    }
}
