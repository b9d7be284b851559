//! A system's physical scale, from its body description: its mass, its weight and the height
//! of its centre of mass above the pivot (the ball's centre, the axle, the cart) at the
//! upright rest state, and the pendulum rate that height gives. What a study's defaults scale
//! with (docs/montecarlo.md, "Defaults that scale with the robot"), so a LEGO-sized robot is not
//! pushed as a 50 kg one is.

use nalgebra::SVector;
use shapeplan_core::{Mechanism, ShapeAcceleratedSystem};

/// A system's physical scale at its upright rest state (`q = 0`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scale {
    /// Total mass of every body, kg.
    pub mass_kg: f64,
    /// Gravity, m/s².
    pub gravity: f64,
    /// Height of the whole robot's centre of mass above the pivot (the world frame's `z = 0`:
    /// the ball's centre, the wheels' axle, the cart), m; positive for a balancing robot.
    pub com_height_m: f64,
}

impl Scale {
    /// The scale of a built system.
    pub fn of<S, const NX: usize, const NS: usize, const N: usize>(sys: &S) -> Self
    where
        S: ShapeAcceleratedSystem<NX, NS, N>,
    {
        let (mut m, mut mz) = (0.0, 0.0);
        Mechanism::<N>::for_each_body::<f64, _>(sys, &SVector::zeros(), |b| {
            m += b.mass();
            mz += b.mass() * b.position()[2];
        });
        Self {
            mass_kg: m,
            gravity: sys.gravity(),
            com_height_m: if m > 0.0 { mz / m } else { 0.0 },
        }
    }

    /// The weight `m g`, N.
    pub fn weight_n(&self) -> f64 {
        self.mass_kg * self.gravity
    }

    /// The pendulum rate `ω = √(g / h)` of the centre-of-mass height `h`, rad/s (the rate at
    /// which the robot's lean grows when nothing balances it; 0 for a height that is not
    /// positive).
    pub fn pendulum_rate(&self) -> f64 {
        if self.com_height_m > 0.0 {
            (self.gravity / self.com_height_m).sqrt()
        } else {
            0.0
        }
    }
}
