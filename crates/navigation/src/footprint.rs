//! The robot's footprint: the floor projection of every body at a state, derived from the
//! appearance the view draws ([`ShapeAcceleratedSystem::appearance`], by default
//! [`derive_appearance`](shapeplan_core::visual::derive_appearance)), so no system writes
//! footprint code.
//!
//! Every shape projects into a [`Capsule`] (a segment on the floor swept by a disc): a ball is
//! a disc of its radius under its centre; a rod (the leaning body, an arm) is the segment
//! between its ends' projections, widened by its radius, so a body leaning by `φ` reaches
//! `ℓ sin φ` past its pivot (`ℓ` its length) and a raised arm sweeps its own area; a wheel is
//! its axle's projection widened by its radius; a box its longest projected half axis
//! widened by the other two. Each projection contains the shape's true one (a lower bound of
//! clearance), and carries the lowest height the shape reaches, so an obstacle lower than a
//! part passes under it (crate::map).

use nalgebra::{SVector, Vector3};
use shapeplan_core::visual::{Appearance, bodies_at, rotation_of};
use shapeplan_core::{Shape, ShapeAcceleratedSystem};

/// A floor region: the points within `radius` of the segment `a b` (m), of a part whose lowest
/// point is at height `lowest` above the floor (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Capsule {
    /// One end of the segment, world x, y.
    pub a: [f64; 2],
    /// The other end.
    pub b: [f64; 2],
    /// Half its width, m.
    pub radius: f64,
    /// The lowest height above the floor the part reaches, m.
    pub lowest: f64,
}

impl Capsule {
    /// The farthest horizontal distance from `p` the capsule reaches.
    pub fn reach_from(&self, p: [f64; 2]) -> f64 {
        let d = |q: [f64; 2]| (q[0] - p[0]).hypot(q[1] - p[1]);
        d(self.a).max(d(self.b)) + self.radius
    }
}

fn xy(v: &Vector3<f64>) -> [f64; 2] {
    [v.x, v.y]
}

/// The footprint of `sys` (looking like `look`, its appearance) at configuration `q`, into
/// `out` (cleared first): one capsule per shape.
pub fn footprint_into<S, const NX: usize, const NS: usize, const N: usize>(
    sys: &S,
    look: &Appearance,
    q: &SVector<f64, N>,
    out: &mut Vec<Capsule>,
) where
    S: ShapeAcceleratedSystem<NX, NS, N> + ?Sized,
{
    out.clear();
    let bodies = bodies_at(sys, q);
    for v in &look.visuals {
        let body = &bodies[v.body];
        let (c, r) = (*body.position(), rotation_of(body));
        let lowest = v.shape.lowest(&c, &r) - look.floor_z;
        let p = v.shape.world_points(&c, &r);
        let cap = match v.shape {
            Shape::Sphere { radius } => Capsule {
                a: xy(&c),
                b: xy(&c),
                radius,
                lowest,
            },
            Shape::Cylinder { radius, .. } => {
                // The axle from end to end, widened by the rim.
                let half = p[1] - p[0];
                Capsule {
                    a: xy(&(c - half)),
                    b: xy(&(c + half)),
                    radius,
                    lowest,
                }
            }
            Shape::Box { .. } => {
                let mut axes = [p[1] - p[0], p[2] - p[0], p[3] - p[0]];
                let len = |a: &Vector3<f64>| a.x.hypot(a.y);
                axes.sort_by(|x, y| len(y).total_cmp(&len(x)));
                Capsule {
                    a: xy(&(c - axes[0])),
                    b: xy(&(c + axes[0])),
                    radius: len(&axes[1]) + len(&axes[2]),
                    lowest,
                }
            }
            Shape::Link { radius, .. } => Capsule {
                a: xy(&p[0]),
                b: xy(&p[1]),
                radius,
                lowest,
            },
        };
        out.push(cap);
    }
}

/// [`footprint_into`] into a new vector.
pub fn footprint<S, const NX: usize, const NS: usize, const N: usize>(
    sys: &S,
    look: &Appearance,
    q: &SVector<f64, N>,
) -> Vec<Capsule>
where
    S: ShapeAcceleratedSystem<NX, NS, N> + ?Sized,
{
    let mut out = Vec::new();
    footprint_into(sys, look, q, &mut out);
    out
}

/// The radius of the smallest disc about the ground reference (the first body) holding the
/// footprint at rest (`q = 0`): the route search's inflation ([`mod@crate::search`]).
pub fn radius_at_rest<S, const NX: usize, const NS: usize, const N: usize>(sys: &S) -> f64
where
    S: ShapeAcceleratedSystem<NX, NS, N> + ?Sized,
{
    let q = SVector::<f64, N>::zeros();
    let look = sys.appearance();
    let centre = bodies_at(sys, &q)
        .first()
        .map_or([0.0; 2], |b| xy(b.position()));
    footprint(sys, &look, &q)
        .iter()
        .map(|c| c.reach_from(centre))
        .fold(0.0, f64::max)
}
