//! A system's appearance placed at every sample of a motion: the world points of each of its
//! shapes ([`Appearance`](shapeplan_core::Appearance)), from its own body description
//! ([`Mechanism::for_each_body`](shapeplan_core::Mechanism::for_each_body)), so no system has
//! drawing code. What the animated view draws (`shapeplan-view`), computed here, below the
//! systems, so the view reaches the chosen system through [`SystemChoice::place`] and not
//! through the registry.
//!
//! [`SystemChoice::place`]: crate::SystemChoice::place

use nalgebra::{DMatrix, SVector};
use shapeplan_core::Shape;
use shapeplan_core::visual::{bodies_at, rotation_of};
use shapeplan_core::{Coordinate, ModelError, ShapeAcceleratedSystem, ShapeSet};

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

/// One shape and its world points at every sample.
#[derive(Clone, Debug)]
pub struct Placed {
    /// The shape (sizes in the body frame).
    pub shape: Shape,
    /// Which part it is.
    pub part: Part,
    /// Its world points per sample ([`Shape::world_points`]): `points[k][p]`.
    pub points: Vec<Vec<[f64; 3]>>,
}

/// A system's shapes placed at every sample, with what the view labels them by.
#[derive(Clone, Debug)]
pub struct Placement {
    /// Machine name of the system.
    pub system: &'static str,
    /// `n_x`.
    pub nx: usize,
    /// The coordinates in the order of `q`.
    pub coordinates: Vec<Coordinate>,
    /// The shape sets.
    pub shape_sets: &'static [ShapeSet],
    /// Height of the floor, m.
    pub floor_z: f64,
    /// The shapes.
    pub placed: Vec<Placed>,
}

impl Placement {
    /// `sys`'s appearance at every row of `q` (samples × `n`; another column count is an
    /// error naming `q`).
    pub fn of<S, const NX: usize, const NS: usize, const N: usize>(
        sys: &S,
        q: &DMatrix<f64>,
    ) -> Result<Self, ModelError>
    where
        S: ShapeAcceleratedSystem<NX, NS, N>,
    {
        if q.ncols() != N {
            return Err(ModelError::WrongLength {
                field: "q".to_string(),
                expected: N,
                got: q.ncols(),
            });
        }
        let rows = q.nrows();
        let look = sys.appearance();
        let rest = bodies_at(sys, &SVector::<f64, N>::zeros());
        let reference = rest.first().map(|b| *b.position()).unwrap_or_default();
        let lean = sys.lean_body();
        let mut placed: Vec<Placed> = look
            .visuals
            .iter()
            .map(|v| Placed {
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
            let q = SVector::<f64, N>::from_fn(|i, _| q[(k, i)]);
            let bodies = bodies_at(sys, &q);
            for (d, v) in placed.iter_mut().zip(&look.visuals) {
                let b = &bodies[v.body];
                let pts = v.shape.world_points(b.position(), &rotation_of(b));
                d.points.push(pts.iter().map(|p| [p.x, p.y, p.z]).collect());
            }
        }
        Ok(Self {
            system: sys.name(),
            nx: NX,
            coordinates: sys.coordinates().to_vec(),
            shape_sets: sys.shape_sets(),
            floor_z: look.floor_z,
            placed,
        })
    }
}
