//! Friction a system declares on its coordinates
//! ([`ShapeAcceleratedSystem::friction`](crate::ShapeAcceleratedSystem::friction)): what the
//! real robot has and the model does not. The simulator's plant applies it; the planner and the
//! controllers never see it.

use crate::error::ModelError;

/// Friction on one coordinate: the generalised force `τ_f = −(c tanh(q̇/ε) + b q̇)`.
///
/// Units follow the coordinate's (see [`FrictionUnits::of`]): on an angle (rad) `c` is a torque
/// (N·m), `b` N·m·s/rad and `ε` rad/s; on a length (m) `c` is a force (N), `b` N·s/m and `ε` m/s.
/// The Coulomb term is smoothed by `tanh` over `ε` so that the right-hand side stays Lipschitz
/// for a fixed-step integrator (a sign function would make RK4 chatter at `q̇ = 0`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Friction {
    /// Coulomb force or torque `c` (N or N·m), ≥ 0.
    pub coulomb: f64,
    /// Viscous coefficient `b` (N·s/m or N·m·s/rad), ≥ 0.
    pub viscous: f64,
    /// Smoothing rate `ε` of the Coulomb term (m/s or rad/s), > 0.
    pub smoothing: f64,
}

impl Friction {
    /// The friction force on a coordinate moving at `rate`.
    #[inline]
    pub fn force(&self, rate: f64) -> f64 {
        -(self.coulomb * (rate / self.smoothing).tanh() + self.viscous * rate)
    }

    /// Checks the fields (`c`, `b` finite and ≥ 0, `ε` finite and > 0); errors name
    /// `friction.<field>`.
    pub fn validate(&self) -> Result<(), ModelError> {
        let bad = |name: &str, value: f64, reason: &str| ModelError::InvalidParameter {
            name: format!("friction.{name}"),
            value,
            reason: reason.to_string(),
        };
        for (name, v) in [("coulomb", self.coulomb), ("viscous", self.viscous)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(bad(name, v, "must be non-negative and finite"));
            }
        }
        if !(self.smoothing.is_finite() && self.smoothing > 0.0) {
            return Err(bad(
                "smoothing",
                self.smoothing,
                "must be positive and finite",
            ));
        }
        Ok(())
    }
}

/// The units of a [`Friction`]'s fields on a coordinate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FrictionUnits {
    /// Of `coulomb`.
    pub coulomb: &'static str,
    /// Of `viscous`.
    pub viscous: &'static str,
    /// Of `smoothing`.
    pub smoothing: &'static str,
}

impl FrictionUnits {
    /// The units on a coordinate measured in `unit` (`"rad"` or `"m"`, as
    /// [`ShapeAcceleratedSystem::COORDINATES`](crate::ShapeAcceleratedSystem::COORDINATES)
    /// names them); `None` for any other unit, where no friction can be declared.
    pub fn of(unit: &str) -> Option<Self> {
        match unit {
            "rad" => Some(Self {
                coulomb: "N·m",
                viscous: "N·m·s/rad",
                smoothing: "rad/s",
            }),
            "m" => Some(Self {
                coulomb: "N",
                viscous: "N·s/m",
                smoothing: "m/s",
            }),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn force_opposes_the_motion_and_is_smooth_at_rest() {
        let f = Friction {
            coulomb: 2.0,
            viscous: 0.5,
            smoothing: 0.05,
        };
        assert_eq!(f.force(0.0), 0.0);
        assert!(f.force(1.0) < -2.0 && f.force(-1.0) > 2.0);
        assert!((f.force(1.0) + 2.0 * (20.0f64).tanh() + 0.5).abs() < 1e-15);
        assert!(f.validate().is_ok());
        let e = Friction { viscous: -1.0, ..f }.validate().unwrap_err();
        assert!(e.to_string().contains("friction.viscous"), "{e}");
        let e = Friction {
            smoothing: 0.0,
            ..f
        }
        .validate()
        .unwrap_err();
        assert!(e.to_string().contains("friction.smoothing"), "{e}");
        assert_eq!(FrictionUnits::of("m").unwrap().coulomb, "N");
        assert_eq!(FrictionUnits::of("rad").unwrap().viscous, "N·m·s/rad");
        assert!(FrictionUnits::of("kg").is_none());
    }
}
