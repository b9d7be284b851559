//! Body descriptions: what a system tells the core about itself.
//!
//! A system describes each of its bodies once, as functions of the configuration `q`, generic
//! over the scalar type. The core differentiates these descriptions to obtain velocities,
//! accelerations, the mass matrix and all generalised forces, so a system needs no hand algebra.

use nalgebra::{Matrix3, Vector3};

/// One body of a mechanism, evaluated at a configuration.
#[derive(Clone, Copy, Debug)]
pub enum Body<S> {
    /// A point mass (no rotational inertia).
    Point {
        /// Mass in kg.
        mass: f64,
        /// Position in the world frame, m.
        position: Vector3<S>,
    },
    /// A rigid body with rotational inertia.
    Rigid {
        /// Mass in kg.
        mass: f64,
        /// Inertia tensor about the centre of mass, in the body frame, kg·m².
        inertia: Matrix3<f64>,
        /// Centre of mass in the world frame, m.
        position: Vector3<S>,
        /// Rotation from the body frame to the world frame.
        rotation: Matrix3<S>,
    },
    /// A ball rolling without slip on a level floor with no spin about the vertical: its angular
    /// velocity is `ẑ × v / r` (for the ballbot `[−ẏ_w, ẋ_w, 0]/r_w`), so its kinetic energy is
    /// `½ m |v|² + ½ I |v_xy|² / r²`. Its orientation is not a coordinate of the model.
    RollingBall {
        /// Mass in kg.
        mass: f64,
        /// Moment of inertia about any axis through the centre, kg·m².
        inertia: f64,
        /// Radius in m.
        radius: f64,
        /// Centre in the world frame, m.
        center: Vector3<S>,
    },
}

impl<S> Body<S> {
    /// Mass of the body in kg.
    pub fn mass(&self) -> f64 {
        match self {
            Body::Point { mass, .. }
            | Body::Rigid { mass, .. }
            | Body::RollingBall { mass, .. } => *mass,
        }
    }

    /// Position of the centre of mass in the world frame.
    pub fn position(&self) -> &Vector3<S> {
        match self {
            Body::Point { position, .. } | Body::Rigid { position, .. } => position,
            Body::RollingBall { center, .. } => center,
        }
    }
}
