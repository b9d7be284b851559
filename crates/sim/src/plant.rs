//! Plant options: what the real robot has and the model does not (friction, pushes, sensor
//! noise, initial offsets). Friction is the system's own declaration
//! ([`ShapeAcceleratedSystem::friction`], in each coordinate's units) or given values,
//! chosen here ([`PlantFriction`]). Parameter mismatch is the plant being built from different
//! parameters than the controller's model (see [`crate::Mismatch`]).

use crate::SimError;
use nalgebra::SVector;
pub use shapeplan_core::Friction;
use shapeplan_core::ShapeAcceleratedSystem;

/// Which friction the plant applies ([`PlantOptions::friction`]).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum PlantFriction {
    /// None (the default: an ideal plant).
    #[default]
    Off,
    /// The plant system's own declaration ([`ShapeAcceleratedSystem::friction`], per coordinate
    /// and in its units: the ballbots' CMU ball-drive friction on `θ`, the cart-pole's cart on
    /// its track and its pole's pivot, the two-wheeled robot's motors; docs/model.md).
    Own,
    /// These values on every position coordinate `q_x` instead, in that coordinate's units
    /// (N·m and N·m·s/rad on an angle, N and N·s/m on a length); the Coulomb smoothing is the
    /// system's own on that coordinate where it declares one, else [`DEFAULT_SMOOTHING_RAD`]
    /// or [`DEFAULT_SMOOTHING_M`].
    Position {
        /// Coulomb force or torque `c`, ≥ 0.
        coulomb: f64,
        /// Viscous coefficient `b`, ≥ 0.
        viscous: f64,
    },
}

/// The Coulomb smoothing of [`PlantFriction::Position`] on an angle without its own: the CMU
/// value, 0.05 rad/s.
pub const DEFAULT_SMOOTHING_RAD: f64 = 0.05;

/// The Coulomb smoothing of [`PlantFriction::Position`] on a length without its own: 5 mm/s
/// (about the CMU value's ball surface speed, 0.05 rad/s on its 0.106 m ball; the cart-pole's
/// own).
pub const DEFAULT_SMOOTHING_M: f64 = 0.005;

/// The friction the plant applies, per coordinate (see [`PlantFriction`]), validated; every
/// entry `None` when friction is off.
pub fn declared_friction<Sys, const NX: usize, const NS: usize, const N: usize>(
    plant: &Sys,
    options: &PlantOptions,
) -> Result<[Option<Friction>; N], SimError>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let chosen = match options.friction {
        PlantFriction::Off => return Ok([None; N]),
        PlantFriction::Own => plant.friction(),
        PlantFriction::Position { coulomb, viscous } => {
            let own = plant.friction();
            let mut f = [None; N];
            for (i, (_, unit)) in Sys::COORDINATES.iter().enumerate().take(NX) {
                let smoothing = match (own[i], *unit) {
                    (Some(o), _) => o.smoothing,
                    (None, "m") => DEFAULT_SMOOTHING_M,
                    (None, _) => DEFAULT_SMOOTHING_RAD,
                };
                f[i] = Some(Friction {
                    coulomb,
                    viscous,
                    smoothing,
                });
            }
            f
        }
    };
    for f in chosen.iter().flatten() {
        f.validate()?;
    }
    Ok(chosen)
}

/// Adds the friction forces `τ_f,i = −(c_i tanh(q̇_i/ε_i) + b_i q̇_i)` at the rates `v` to the
/// generalised forces `tau`, on the coordinates that have friction.
#[inline]
pub fn add_friction<const N: usize>(
    friction: &[Option<Friction>; N],
    v: &SVector<f64, N>,
    tau: &mut SVector<f64, N>,
) {
    for i in 0..N {
        if let Some(f) = &friction[i] {
            tau[i] += f.force(v[i]);
        }
    }
}

/// A horizontal push on the centre of mass of the system's lean body
/// ([`ShapeAcceleratedSystem::lean_body`]:
/// the ballbot's body, the cart-pole's pole), constant over `[start, start + duration)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Push {
    /// World force `(F_x, F_y)`, N.
    pub force: [f64; 2],
    /// Start time, s.
    pub start: f64,
    /// Duration, s.
    pub duration: f64,
}

impl Push {
    /// Whether the push acts at time `t`.
    #[inline]
    pub fn active(&self, t: f64) -> bool {
        t >= self.start && t < self.start + self.duration
    }

    /// Checks the fields.
    pub fn validate(&self) -> Result<(), SimError> {
        finite("push.force[0]", self.force[0])?;
        finite("push.force[1]", self.force[1])?;
        nonneg("push.start", self.start)?;
        positive("push.duration", self.duration)
    }
}

/// Gaussian sensor noise on every measured coordinate and rate, from a seeded generator (the
/// same seed gives the same run).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Noise {
    /// Seed.
    pub seed: u64,
    /// Standard deviation on every angle, rad.
    pub angle_std: f64,
    /// Standard deviation on every angular rate, rad/s.
    pub rate_std: f64,
}

impl Noise {
    /// Checks the fields.
    pub fn validate(&self) -> Result<(), SimError> {
        nonneg("noise.angle_std", self.angle_std)?;
        nonneg("noise.rate_std", self.rate_std)
    }
}

/// Everything the plant adds to the model. Default: an ideal plant (no friction, push, noise
/// or offset).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct PlantOptions {
    /// Friction: off (the default), the plant system's own, or given values on the position
    /// coordinates ([`PlantFriction`]; applied as [`declared_friction`] says).
    pub friction: PlantFriction,
    /// An external push.
    pub push: Option<Push>,
    /// Sensor noise.
    pub noise: Option<Noise>,
    /// Initial world-position offset from the plan's start, m (`x, y`; only the first `n_x`
    /// entries are used).
    pub initial_offset: [f64; 2],
}

impl PlantOptions {
    /// Checks every option.
    pub fn validate(&self) -> Result<(), SimError> {
        if let Some(p) = &self.push {
            p.validate()?;
        }
        if let Some(n) = &self.noise {
            n.validate()?;
        }
        finite("initial_offset[0]", self.initial_offset[0])?;
        finite("initial_offset[1]", self.initial_offset[1])
    }
}

/// A small seeded Gaussian generator: SplitMix64 for uniform bits, Box–Muller for normals. Hand
/// written (20 lines) rather than pulling `rand` + `rand_distr` into the build for one normal
/// draw; its statistics are tested.
#[derive(Clone, Debug)]
pub struct Rng {
    state: u64,
    spare: Option<f64>,
}

impl Rng {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Self {
        Self {
            state: seed,
            spare: None,
        }
    }

    /// A uniform draw in `(0, 1]`.
    pub fn uniform(&mut self) -> f64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        ((z >> 11) as f64 + 1.0) / (1u64 << 53) as f64
    }

    /// A standard normal draw.
    pub fn normal(&mut self) -> f64 {
        if let Some(s) = self.spare.take() {
            return s;
        }
        let (u1, u2) = (self.uniform(), self.uniform());
        let r = (-2.0 * u1.ln()).sqrt();
        let (s, c) = (std::f64::consts::TAU * u2).sin_cos();
        self.spare = Some(r * s);
        r * c
    }
}

pub(crate) fn finite(field: &'static str, v: f64) -> Result<(), SimError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(SimError::Setting {
            field,
            reason: format!("must be finite, got {}", shapeplan_core::error::number(v)),
        })
    }
}

pub(crate) fn positive(field: &'static str, v: f64) -> Result<(), SimError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(SimError::Setting {
            field,
            reason: format!(
                "must be positive and finite, got {}",
                shapeplan_core::error::number(v)
            ),
        })
    }
}

pub(crate) fn nonneg(field: &'static str, v: f64) -> Result<(), SimError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(SimError::Setting {
            field,
            reason: format!(
                "must be non-negative and finite, got {}",
                shapeplan_core::error::number(v)
            ),
        })
    }
}
