//! The scene: every sample's drawing points, computed on the system itself. [`SceneOf`] is a
//! [`SystemVisitor`]: the registry builds the motion's system, whose own body description
//! ([`Mechanism::for_each_body`](shapeplan_core::Mechanism::for_each_body)) and appearance
//! place every shape at every sample, so no system has drawing code.

use crate::error::ViewError;
use crate::motion::Motion;
use nalgebra::SVector;
use shapeplan_core::visual::{bodies_at, rotation_of};
use shapeplan_core::{Role, Shape, ShapeAcceleratedSystem};
use shapeplan_problem::SystemVisitor;

/// What a shape is to the viewer: on the ground reference (ball, wheel, cart), the lean body,
/// or another body (an arm).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Part {
    /// On a body at the ground reference.
    Ground,
    /// On the lean body.
    Lean,
    /// On any other body.
    Other,
}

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

impl SystemVisitor for SceneOf<'_> {
    type Output = Result<Scene, ViewError>;

    fn visit<S, const NX: usize, const NS: usize, const N: usize>(self, sys: &S) -> Self::Output
    where
        S: ShapeAcceleratedSystem<NX, NS, N>,
    {
        let m = self.0;
        let rows = m.t.len();
        let name = sys.name();
        // A motion of another system does not fit: say which field and how.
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
        check("q", m.q.nrows(), m.q.ncols(), N)?;
        check(
            "world_desired",
            m.world_desired.nrows(),
            m.world_desired.ncols(),
            NX,
        )?;
        check(
            "world_planned",
            m.world_planned.nrows(),
            m.world_planned.ncols(),
            NX,
        )?;
        if let Some(w) = &m.world_actual {
            check("world_actual", w.nrows(), w.ncols(), NX)?;
        }
        if let Some(c) = &m.compensation {
            check("compensation", c.nrows(), c.ncols(), NS)?;
        }
        if let Some(u) = &m.torque {
            check("torque", u.nrows(), u.ncols(), N - NX)?;
        }
        let look = sys.appearance();
        let rest = bodies_at(sys, &SVector::<f64, N>::zeros());
        let reference = rest.first().map(|b| *b.position()).unwrap_or_default();
        let lean = sys.lean_body();
        let mut drawn: Vec<Drawn> = look
            .visuals
            .iter()
            .map(|v| Drawn {
                shape: v.shape,
                part: if v.body == lean {
                    Part::Lean
                } else if (rest[v.body].position() - reference).norm() < 1e-9 {
                    Part::Ground
                } else {
                    Part::Other
                },
                points: Vec::with_capacity(rows),
            })
            .collect();
        for k in 0..rows {
            let q = SVector::<f64, N>::from_fn(|i, _| m.q[(k, i)]);
            let bodies = bodies_at(sys, &q);
            for (d, v) in drawn.iter_mut().zip(&look.visuals) {
                let b = &bodies[v.body];
                let pts = v.shape.world_points(b.position(), &rotation_of(b));
                d.points.push(pts.iter().map(|p| [p.x, p.y, p.z]).collect());
            }
        }
        let lim = m.limits;
        let readouts = sys
            .coordinates()
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let set = (i >= NX)
                    .then(|| {
                        sys.shape_sets()
                            .iter()
                            .find(|s| s.indices.contains(&(i - NX)))
                    })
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
        let inputs = sys
            .coordinates()
            .iter()
            .filter(|c| c.role != Role::UnactuatedShape)
            .map(|c| c.name)
            .collect();
        Ok(Scene {
            system: name,
            nx: NX,
            floor_z: look.floor_z,
            drawn,
            readouts,
            inputs,
        })
    }
}
