//! How to run one simulation: the plant's mismatch against the model, the plant options and
//! the simulation settings, for any system.

use crate::SimError;
use crate::closed_loop::LoopSettings;
use crate::plant::{PlantOptions, finite};
use shapeplan_core::{ParamKind, ParameterSet, ShapeAcceleratedSystem};

/// Relative parameter mismatch of the plant against the controller's (and planner's) model:
/// every parameter the system marks as its lean body's mass ([`ParamKind::BodyMass`]) is
/// `(1 + mass)` times the model's, every body centre-of-mass height
/// ([`ParamKind::BodyComHeight`]) `(1 + com_height)` times, every body inertia
/// ([`ParamKind::BodyInertia`]) `(1 + inertia)` times. On the ballbots these are `m_b`, `ℓ_b`
/// and the body's `I^b`; on the cart-pole the pole's `m_p`, `ℓ_p`, `I_p`.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Mismatch {
    /// Relative body-mass error, e.g. 0.1 for +10 %.
    pub mass: f64,
    /// Relative CoM-height error.
    pub com_height: f64,
    /// Relative body-inertia error.
    pub inertia: f64,
}

impl Mismatch {
    /// Checks the fields (each in (−0.9, 9)).
    pub fn validate(&self) -> Result<(), SimError> {
        for (field, v) in [
            ("mismatch.mass", self.mass),
            ("mismatch.com_height", self.com_height),
            ("mismatch.inertia", self.inertia),
        ] {
            finite(field, v)?;
            if v <= -0.9 || v >= 9.0 {
                return Err(SimError::Setting {
                    field,
                    reason: format!(
                        "relative error must be in (-0.9, 9), got {}",
                        shapeplan_core::error::number(v)
                    ),
                });
            }
        }
        Ok(())
    }

    /// The plant: `model` with its body parameters scaled (checked, and validated by the
    /// system as any parameter set is).
    pub fn plant<Sys, const NX: usize, const NS: usize, const N: usize>(
        &self,
        model: &Sys,
    ) -> Result<Sys, SimError>
    where
        Sys: ShapeAcceleratedSystem<NX, NS, N>,
    {
        self.validate()?;
        let mut p = model.params().clone();
        for spec in <Sys::Params as ParameterSet>::SPECS {
            let rel = match spec.kind {
                ParamKind::BodyMass => self.mass,
                ParamKind::BodyComHeight => self.com_height,
                ParamKind::BodyInertia => self.inertia,
                ParamKind::Other => continue,
            };
            if let Some(v) = p.slot(spec.name) {
                *v *= 1.0 + rel;
            }
        }
        Ok(Sys::from_params(p)?)
    }
}

/// Everything one closed-loop run takes besides the system and the plan: the plant's mismatch,
/// what the plant adds (friction, push, noise, offset), and the simulation settings (the
/// controllers' contribution ratios are replaced by the plan's).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Setup {
    /// Plant/model mismatch.
    pub mismatch: Mismatch,
    /// Plant options.
    pub plant: PlantOptions,
    /// Simulation settings.
    pub settings: LoopSettings,
}

impl Setup {
    /// Checks every part.
    pub fn validate(&self) -> Result<(), SimError> {
        self.mismatch.validate()?;
        self.plant.validate()?;
        self.settings.validate().map(|_| ())
    }
}
