//! Visual geometry: how a system looks, for viewers (`shapeplan animate`).
//!
//! A [`Visual`] attaches a simple [`Shape`] (sphere, cylinder, box, link) to one body of the
//! description ([`Mechanism::for_each_body`]), in that body's frame about its centre of mass,
//! so a viewer draws any system from its bodies' poses without drawing code of its own.
//! [`derive_appearance`] derives the shapes from the body description itself (the default of
//! [`ShapeAcceleratedSystem::appearance`]); a system may override it. The conformance kit
//! checks whichever is in use.

use crate::body::Body;
use crate::engine::Mechanism;
use crate::system::ShapeAcceleratedSystem;
use nalgebra::{Matrix3, SVector, Vector3};

/// A simple solid, in the frame of the body it is attached to, about the body's centre of
/// mass (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    /// A sphere centred on the body's centre (a ball).
    Sphere {
        /// Radius, m.
        radius: f64,
    },
    /// A cylinder centred on the body's centre with its axis along the body's y axis (a wheel
    /// turning in pitch).
    Cylinder {
        /// Radius, m.
        radius: f64,
        /// Half its length along the axis, m.
        half_length: f64,
    },
    /// A box centred on the body's centre, aligned with the body's axes (a cart).
    Box {
        /// Half the side lengths along x, y, z, m.
        half_extents: [f64; 3],
    },
    /// A rod between two points of the body (a pole, a chassis, an arm).
    Link {
        /// One end, body frame relative to the centre of mass, m.
        from: [f64; 3],
        /// The other end, m.
        to: [f64; 3],
        /// Half its thickness, m.
        radius: f64,
    },
}

impl Shape {
    /// The shape's own sizes (radii, lengths), for the checks that they are finite and > 0.
    pub fn sizes(&self) -> Vec<f64> {
        match *self {
            Shape::Sphere { radius } => vec![radius],
            Shape::Cylinder {
                radius,
                half_length,
            } => vec![radius, half_length],
            Shape::Box { half_extents } => half_extents.to_vec(),
            Shape::Link { from, to, radius } => {
                let len = (Vector3::from(to) - Vector3::from(from)).norm();
                vec![radius, len]
            }
        }
    }

    /// The points a viewer needs to draw the shape on a body at `position` (its centre of
    /// mass) turned by `rotation`, world frame: a sphere its centre; a cylinder its centre, the
    /// end of its half axis and a point on its rim (to show it turning); a box its centre and
    /// the ends of its three half axes; a link its two ends.
    pub fn world_points(
        &self,
        position: &Vector3<f64>,
        rotation: &Matrix3<f64>,
    ) -> Vec<Vector3<f64>> {
        let at = |v: Vector3<f64>| position + rotation * v;
        match *self {
            Shape::Sphere { .. } => vec![*position],
            Shape::Cylinder {
                radius,
                half_length,
            } => vec![
                *position,
                at(Vector3::new(0.0, half_length, 0.0)),
                at(Vector3::new(radius, 0.0, 0.0)),
            ],
            Shape::Box { half_extents: h } => vec![
                *position,
                at(Vector3::new(h[0], 0.0, 0.0)),
                at(Vector3::new(0.0, h[1], 0.0)),
                at(Vector3::new(0.0, 0.0, h[2])),
            ],
            Shape::Link { from, to, .. } => vec![at(from.into()), at(to.into())],
        }
    }

    /// The lowest height (world z) the shape reaches on a body at `position` turned by
    /// `rotation`.
    pub fn lowest(&self, position: &Vector3<f64>, rotation: &Matrix3<f64>) -> f64 {
        let p = self.world_points(position, rotation);
        match *self {
            Shape::Sphere { radius } => position.z - radius,
            // The lower end's rim: half the length along the axis, then −z with the axis'
            // direction removed, scaled to the radius.
            Shape::Cylinder {
                radius,
                half_length,
            } => {
                let axis = (p[1] - p[0]).normalize();
                let down = -Vector3::z() + axis * axis.z;
                position.z - half_length * axis.z.abs() - radius * down.norm()
            }
            Shape::Box { .. } => {
                let (a, b, c) = (p[1] - p[0], p[2] - p[0], p[3] - p[0]);
                position.z - a.z.abs() - b.z.abs() - c.z.abs()
            }
            Shape::Link { radius, .. } => p[0].z.min(p[1].z) - radius,
        }
    }
}

/// One shape on one body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Visual {
    /// Index of the body, in the order [`Mechanism::for_each_body`] visits them.
    pub body: usize,
    /// The shape, in the body's frame.
    pub shape: Shape,
}

/// How a system looks: its shapes and the floor's height.
#[derive(Clone, Debug, PartialEq)]
pub struct Appearance {
    /// The shapes, any number per body (none on a massless body such as a motor rotor).
    pub visuals: Vec<Visual>,
    /// Height of the floor (world z, m): where the ball, wheel or cart touches it at rest.
    pub floor_z: f64,
}

/// The bodies of `sys` at configuration `q`, in visiting order.
pub fn bodies_at<M: Mechanism<N> + ?Sized, const N: usize>(
    sys: &M,
    q: &SVector<f64, N>,
) -> Vec<Body<f64>> {
    let mut out = Vec::new();
    sys.for_each_body(q, |b| out.push(b));
    out
}

/// A body's rotation (identity for a point or a ball, whose orientation is not modelled).
pub fn rotation_of(body: &Body<f64>) -> Matrix3<f64> {
    match body {
        Body::Rigid { rotation, .. } => *rotation,
        _ => Matrix3::identity(),
    }
}

/// Step of the finite differences below. The body positions are smooth in `q` and the
/// differences only pick pivots and radii for drawing, so 1e-6 (errors ~1e-6 relative) is
/// ample.
const EPS: f64 = 1e-6;

/// Angular velocity (per unit of the perturbation) of a rotation going from `r0` to `r1`
/// over [`EPS`]: the axial vector of `(r1 r0ᵀ − I) / ε`.
fn spin(r0: &Matrix3<f64>, r1: &Matrix3<f64>) -> Vector3<f64> {
    let w = (r1 * r0.transpose() - Matrix3::identity()) / EPS;
    Vector3::new(
        w[(2, 1)] - w[(1, 2)],
        w[(0, 2)] - w[(2, 0)],
        w[(1, 0)] - w[(0, 1)],
    ) / 2.0
}

/// The shapes of a system derived from its body description alone, at `q = 0`:
///
/// - a rolling ball is a sphere of its radius;
/// - a point mass (a cart) is a box sized from the lean body's centre-of-mass height `h`;
/// - a rigid body with mass that sits on the ground reference (the first body) is a wheel: a
///   cylinder whose radius is the rolling radius, how far the reference moves per radian the
///   body turns when `q_x` changes;
/// - any other rigid body with mass is a rod from its pivot through its centre of mass to
///   twice that distance (a uniform rod): the pivot is the point the body turns about when the
///   shape coordinate that turns the fewest bodies moves with the ground reference held
///   still (the ballbot's body turns about the ball's centre, an arm about its shoulder);
/// - massless bodies (motor rotors) are not drawn.
///
/// The floor is where the ball, wheel or cart touches down (else the lowest shape).
pub fn derive_appearance<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
) -> Appearance
where
    Sys: ShapeAcceleratedSystem<NX, NS, N> + ?Sized,
{
    let zero = SVector::<f64, N>::zeros();
    let rest = bodies_at(sys, &zero);
    let reference = rest.first().map_or(Vector3::zeros(), |b| *b.position());
    let lean = sys.lean_body().min(rest.len().saturating_sub(1));
    let h = rest
        .get(lean)
        .map_or(0.0, |b| (b.position() - reference).norm())
        .max(0.05);
    // Each shape coordinate moved with the ground reference held still (q_x compensating
    // through the inverse world map): which bodies turn, and how.
    let moves: Vec<Vec<Body<f64>>> = (0..NS)
        .map(|j| {
            let mut qs = SVector::<f64, NS>::zeros();
            qs[j] = EPS;
            let drift = sys.world_position(&SVector::zeros(), &qs);
            let qx = -sys.position_at_rest(&drift);
            bodies_at(sys, &crate::system::join::<f64, NX, NS, N>(&qx, &qs))
        })
        .collect();
    let turns = |j: usize, i: usize| spin(&rotation_of(&rest[i]), &rotation_of(&moves[j][i]));
    let turned = |j: usize| {
        (0..rest.len())
            .filter(|&i| rest[i].mass() > 0.0 && turns(j, i).norm() > 1e-3)
            .count()
    };
    let mut visuals = Vec::new();
    let mut floor: Option<f64> = None;
    let mut touch = |z: f64| floor = Some(floor.map_or(z, |f: f64| f.min(z)));
    for (i, body) in rest.iter().enumerate() {
        if body.mass() <= 0.0 {
            continue;
        }
        let c = *body.position();
        let shape = match body {
            Body::RollingBall { radius, .. } => {
                touch(c.z - radius);
                Shape::Sphere { radius: *radius }
            }
            Body::Point { .. } => {
                let half_extents = [0.4 * h, 0.25 * h, 0.15 * h];
                touch(c.z - half_extents[2]);
                Shape::Box { half_extents }
            }
            Body::Rigid { rotation, .. } if i != lean && (c - reference).norm() < 1e-9 => {
                // Rolling: the reference moves r per radian the wheel turns as q_x changes.
                let mut qx = SVector::<f64, NX>::zeros();
                qx[0] = EPS;
                let q = crate::system::join::<f64, NX, NS, N>(&qx, &SVector::zeros());
                let moved = bodies_at(sys, &q);
                let w = spin(rotation, &rotation_of(&moved[i])).norm();
                let v = (moved[i].position() - c).norm() / EPS;
                let radius = if w > 1e-6 { v / w } else { 0.2 * h };
                touch(c.z - radius);
                Shape::Cylinder {
                    radius,
                    half_length: 0.1 * h,
                }
            }
            Body::Rigid { rotation, .. } => {
                let pick = (0..NS)
                    .filter(|&j| turns(j, i).norm() > 1e-3)
                    .min_by_key(|&j| turned(j));
                match pick {
                    Some(j) => {
                        // v = ω × (c − P) with c − P ⟂ ω, so P = c + ω × v / |ω|².
                        let w = turns(j, i);
                        let v = (moves[j][i].position() - c) / EPS;
                        let pivot = c + w.cross(&v) / w.norm_squared();
                        let arm = rotation.transpose() * (pivot - c);
                        let radius = if i == lean { 0.1 * h } else { 0.05 * h };
                        Shape::Link {
                            from: arm.into(),
                            to: (-arm).into(),
                            radius,
                        }
                    }
                    None => Shape::Sphere { radius: 0.1 * h },
                }
            }
        };
        visuals.push(Visual { body: i, shape });
    }
    let floor_z = floor.unwrap_or_else(|| {
        visuals
            .iter()
            .map(|v| {
                let b = &rest[v.body];
                v.shape.lowest(b.position(), &rotation_of(b))
            })
            .fold(f64::INFINITY, f64::min)
    });
    Appearance { visuals, floor_z }
}
