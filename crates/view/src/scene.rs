//! The scene: every sample's drawing points, computed on the system itself: its own body
//! description ([`Mechanism::for_each_body`](shapeplan_core::Mechanism::for_each_body)) and
//! appearance place every shape at every sample ([`Placement`], which the motion's
//! [`SystemChoice::place`](shapeplan_results::SystemChoice::place) computes without the
//! registry), so no system has drawing code. [`SceneOf`] is the same as a [`SystemVisitor`],
//! for generic code that holds the system.

use crate::error::ViewError;
use crate::motion::Motion;
use shapeplan_core::{Role, Shape, ShapeAcceleratedSystem};
pub use shapeplan_results::Part;
use shapeplan_results::{Dims, Placement, SystemVisitor};

/// One drawn shape and its points at every sample.
#[derive(Clone, Debug)]
pub struct Drawn {
    /// The shape (sizes in the body frame).
    pub shape: Shape,
    /// Which part it is.
    pub part: Part,
    /// Its world points per sample ([`Shape::world_points`]): `points[k][p]`.
    pub points: Vec<Vec<[f64; 3]>>,
}

/// One coordinate as the readouts show it.
#[derive(Clone, Debug, PartialEq)]
pub struct Readout {
    /// Coordinate name.
    pub name: &'static str,
    /// Its unit.
    pub unit: &'static str,
    /// Its role.
    pub role: Role,
    /// Linear-region bound (Sec. IV-E) of its shape set, degrees; none for positions.
    pub bound_deg: Option<f64>,
    /// Floor-contact lean, degrees; unactuated (body) shapes only.
    pub floor_deg: Option<f64>,
}

/// The scene of a motion.
#[derive(Clone, Debug)]
pub struct Scene {
    /// Machine name of the system.
    pub system: &'static str,
    /// `n_x`.
    pub nx: usize,
    /// Height of the floor, m.
    pub floor_z: f64,
    /// The shapes.
    pub drawn: Vec<Drawn>,
    /// The coordinates with their bounds.
    pub readouts: Vec<Readout>,
    /// Names of the inputs (`[q_x, q_sa]`).
    pub inputs: Vec<&'static str>,
}

/// The visitor that builds a motion's [`Scene`] on its system.
pub struct SceneOf<'a>(pub &'a Motion);

fn mismatch(field: &str, reason: String) -> ViewError {
    ViewError::Motion {
        field: field.to_string(),
        reason,
    }
}

/// The motion's arrays against the system's sizes: a motion of another system does not fit,
/// and the error says which field and how.
pub(crate) fn check(m: &Motion, name: &str, d: Dims) -> Result<(), ViewError> {
    let rows = m.t.len();
    let check = |field: &str, r: usize, c: usize, want: usize| {
        if r != rows || c != want {
            Err(mismatch(
                field,
                format!("{r} × {c} values, but {name} needs {rows} × {want}"),
            ))
        } else {
            Ok(())
        }
    };
    check("q", m.q.nrows(), m.q.ncols(), d.n)?;
    check(
        "world_desired",
        m.world_desired.nrows(),
        m.world_desired.ncols(),
        d.nx,
    )?;
    check(
        "world_planned",
        m.world_planned.nrows(),
        m.world_planned.ncols(),
        d.nx,
    )?;
    if let Some(w) = &m.world_actual {
        check("world_actual", w.nrows(), w.ncols(), d.nx)?;
    }
    if let Some(c) = &m.compensation {
        check("compensation", c.nrows(), c.ncols(), d.ns)?;
    }
    if let Some(u) = &m.torque {
        check("torque", u.nrows(), u.ncols(), d.n - d.nx)?;
    }
    Ok(())
}

/// The scene of motion `m` from its system's placement at `m.q` (checked by [`check`]).
pub(crate) fn scene_of(m: &Motion, p: Placement) -> Scene {
    let lim = m.limits;
    let nx = p.nx;
    let readouts = p
        .coordinates
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let set = (i >= nx)
                .then(|| p.shape_sets.iter().find(|s| s.indices.contains(&(i - nx))))
                .flatten();
            Readout {
                name: c.name,
                unit: c.unit,
                role: c.role,
                bound_deg: set.map(|s| {
                    if s.actuated {
                        lim.arm_deg
                    } else {
                        lim.body_deg
                    }
                }),
                floor_deg: (c.role == Role::UnactuatedShape).then_some(lim.floor_contact_deg),
            }
        })
        .collect();
    let inputs = p
        .coordinates
        .iter()
        .filter(|c| c.role != Role::UnactuatedShape)
        .map(|c| c.name)
        .collect();
    Scene {
        system: p.system,
        nx,
        floor_z: p.floor_z,
        drawn: p
            .placed
            .into_iter()
            .map(|d| Drawn {
                shape: d.shape,
                part: d.part,
                points: d.points,
            })
            .collect(),
        readouts,
        inputs,
    }
}

impl SystemVisitor for SceneOf<'_> {
    type Output = Result<Scene, ViewError>;

    fn visit<S, const NX: usize, const NS: usize, const N: usize>(self, sys: &S) -> Self::Output
    where
        S: ShapeAcceleratedSystem<NX, NS, N>,
    {
        let m = self.0;
        let dims = Dims {
            n: N,
            nx: NX,
            ns: NS,
            nsa: NS - NX,
        };
        check(m, sys.name(), dims)?;
        Ok(scene_of(m, Placement::of(sys, &m.q)?))
    }
}
