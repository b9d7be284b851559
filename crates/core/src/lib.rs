//! # shapeplan-core
//!
//! The core of shapeplan: the [`ShapeAcceleratedSystem`] trait over the quantities of
//! Nagarajan & Hollis, *Shape space planner for shape-accelerated balancing mobile robots*
//! (IJRR 2013), and the engine that derives a system's equations of motion from a description
//! of its bodies by automatic differentiation (num-dual over nalgebra).
//!
//! A system says what its bodies are (positions and orientations as functions of `q`, masses,
//! inertias); the core derives `M`, `C q̇`, `G` (Eq. 2), the unactuated rows (Eq. 6), Γ (Eq. 9),
//! Γ' (Eq. 15), K⁰_qs (Eq. 16) and K⁰_qx (Eqs. 19, 24). Everything is generic over the
//! [`Scalar`], so the same code yields values on `f64` and exact derivatives on dual numbers.
//!
//! ## Example: a cart-pole in a dozen lines of physics
//!
//! [`parameters!`] writes each parameter once (struct field, `--set` name, unit, constraint,
//! kind); [`system_struct!`] the struct holding them, with `new` (validating) and `Default`.
//! The physics is the body description; the coordinates' roles follow from the sizes.
//!
//! ```
//! use nalgebra::{SVector, Vector3, Matrix3};
//! use shapeplan_core::{Body, Mechanism, ModelError, ParameterSet, Scalar,
//!     ShapeAcceleratedSystem, lit, rot_y};
//!
//! shapeplan_core::parameters! {
//!     /// A cart-pole's parameters.
//!     pub struct Params for "tiny-cart-pole" {
//!         m_c: "kg", "cart mass", Positive, Other;
//!         m_p: "kg", "pole mass", Positive, BodyMass;
//!         l_p: "m", "pole CoM", Positive, BodyComHeight;
//!     }
//!     presets { default "default" => Params { m_c: 1.0, m_p: 1.0, l_p: 0.5 } }
//! }
//! shapeplan_core::system_struct! {
//!     /// The cart-pole, `q = [x, φ]`.
//!     pub struct CartPole(Params);
//! }
//!
//! impl Mechanism<2> for CartPole {
//!     fn gravity(&self) -> f64 { shapeplan_core::G }
//!     fn for_each_body<S: Scalar, F: FnMut(Body<S>)>(&self, q: &SVector<S, 2>, mut visit: F) {
//!         let (x, phi, p) = (q[0], q[1], &self.params);
//!         let cart = Vector3::new(x, S::zero(), S::zero());
//!         visit(Body::Point { mass: p.m_c, position: cart });
//!         // Pole CoM at (x + l sin φ, 0, l cos φ) = cart + Ry(φ)·[0, 0, l].
//!         let r = rot_y(phi);
//!         let pole = cart + r * Vector3::new(S::zero(), S::zero(), lit(p.l_p));
//!         visit(Body::Rigid { mass: p.m_p, inertia: Matrix3::zeros(), position: pole, rotation: r });
//!     }
//! }
//! impl ShapeAcceleratedSystem<1, 1, 2> for CartPole {
//!     type Params = Params;
//!     // Roles follow from the sizes: x is q_x, φ is q_su; the one shape set is `body`.
//!     const COORDINATES: [(&'static str, &'static str); 2] = [("x", "m"), ("phi", "rad")];
//!     fn params(&self) -> &Params { &self.params }
//!     fn from_params(p: Params) -> Result<Self, ModelError> { Self::new(p) }
//! }
//!
//! let sys = CartPole::default();
//! assert_eq!(sys.name(), "tiny-cart-pole");
//! // A pole held at a constant lean φ accelerates the cart by g·tan φ (Γ', Eq. 15) ...
//! let phi = 0.1_f64;
//! let a = sys.gamma_static(&SVector::<f64, 1>::new(phi)).unwrap();
//! assert!((a[0] - 9.81 * phi.tan()).abs() < 1e-12);
//! // ... so K⁰_qs (Eq. 16) is g, by automatic differentiation.
//! assert!((sys.k0_qs().unwrap()[(0, 0)] - 9.81).abs() < 1e-12);
//! ```

#![warn(missing_docs)]

pub mod body;
pub mod contributions;
pub mod coordinates;
pub mod dynamics;
pub mod engine;
pub mod error;
pub mod friction;
pub mod jacobian;
pub mod lanes;
pub mod numeric;
pub mod params;
pub mod scalar;
pub mod system;
pub mod visual;

/// Gravitational acceleration used throughout (every preset), m/s².
pub const G: f64 = 9.81;

pub use body::Body;
pub use contributions::Contributions;
pub use coordinates::{Coordinate, Role, ShapeSet, body_set, with_roles};
pub use dynamics::{Cholesky, Linearized};
pub use engine::{MAX_BODIES, Mechanism};
pub use error::{ModelError, check_finite, check_vector};
pub use friction::{Friction, FrictionUnits};
pub use jacobian::{GammaJacobian, gamma_directional_ad, moved_shapes};
pub use lanes::{Lanes, Lanes64};
pub use params::{Constraint, ParamKind, ParamSpec, ParameterSet, build_params};
pub use scalar::{Scalar, lit, re, rot_x, rot_y, sin_cos, vee};
pub use system::{ShapeAcceleratedSystem, UnactuatedRows, derived_gamma, join, lift, singular};
pub use visual::{Appearance, Shape, Visual, derive_appearance};
