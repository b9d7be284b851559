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
//! ```
//! use nalgebra::{SVector, Vector3, Matrix3};
//! use shapeplan_core::{Body, Coordinate, Mechanism, ModelError, ParamSpec, ParameterSet,
//!     Role, Scalar, ShapeAcceleratedSystem, ShapeSet, lit, rot_y, Constraint};
//!
//! #[derive(Clone, Debug)]
//! struct P { m_c: f64, m_p: f64, l_p: f64 }
//! impl ParameterSet for P {
//!     const SYSTEM: &'static str = "tiny-cart-pole";
//!     const SPECS: &'static [ParamSpec] = &[
//!         ParamSpec { name: "m_c", unit: "kg", doc: "cart mass", constraint: Constraint::Positive },
//!         ParamSpec { name: "m_p", unit: "kg", doc: "pole mass", constraint: Constraint::Positive },
//!         ParamSpec { name: "l_p", unit: "m", doc: "pole CoM", constraint: Constraint::Positive },
//!     ];
//!     const PRESETS: &'static [&'static str] = &["default"];
//!     const DEFAULT_PRESET: &'static str = "default";
//!     fn preset(name: &str) -> Result<Self, ModelError> {
//!         match name { "default" => Ok(P { m_c: 1.0, m_p: 1.0, l_p: 0.5 }),
//!                      _ => Err(Self::unknown_preset(name)) }
//!     }
//!     fn slot(&mut self, n: &str) -> Option<&mut f64> {
//!         match n { "m_c" => Some(&mut self.m_c), "m_p" => Some(&mut self.m_p),
//!                   "l_p" => Some(&mut self.l_p), _ => None }
//!     }
//! }
//!
//! struct CartPole(P);
//! impl Mechanism<2> for CartPole {
//!     fn gravity(&self) -> f64 { 9.81 }
//!     fn for_each_body<S: Scalar, F: FnMut(Body<S>)>(&self, q: &SVector<S, 2>, mut visit: F) {
//!         let (x, phi) = (q[0], q[1]);
//!         let cart = Vector3::new(x, S::zero(), S::zero());
//!         visit(Body::Point { mass: self.0.m_c, position: cart });
//!         // Pole CoM at (x + l sin φ, 0, l cos φ) = cart + Ry(φ)·[0, 0, l].
//!         let r = rot_y(phi);
//!         let pole = cart + r * Vector3::new(S::zero(), S::zero(), lit(self.0.l_p));
//!         visit(Body::Rigid { mass: self.0.m_p, inertia: Matrix3::zeros(), position: pole, rotation: r });
//!     }
//! }
//! impl ShapeAcceleratedSystem<1, 1, 2> for CartPole {
//!     type Params = P;
//!     fn name(&self) -> &'static str { "tiny-cart-pole" }
//!     fn coordinates(&self) -> [Coordinate; 2] {
//!         [Coordinate { name: "x", unit: "m", role: Role::Position },
//!          Coordinate { name: "phi", unit: "rad", role: Role::UnactuatedShape }]
//!     }
//!     fn shape_sets(&self) -> &'static [ShapeSet] {
//!         &[ShapeSet { name: "body", indices: &[0], actuated: false }]
//!     }
//!     fn params(&self) -> &P { &self.0 }
//!     fn from_params(p: P) -> Result<Self, ModelError> { Ok(CartPole(p)) }
//! }
//!
//! let sys = CartPole(P::default_preset());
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
pub mod dynsys;
pub mod engine;
pub mod error;
pub mod paper;
pub mod params;
pub mod scalar;
pub mod system;

pub use body::Body;
pub use contributions::Contributions;
pub use coordinates::{Coordinate, Role, ShapeSet};
pub use dynsys::{Dims, DynSystem, Erased, build_params};
pub use engine::{MAX_BODIES, Mechanism};
pub use error::{ModelError, check_finite, check_vector};
pub use params::{Constraint, ParamSpec, ParameterSet};
pub use scalar::{Scalar, lit, re, rot_x, rot_y, vee};
pub use system::{ShapeAcceleratedSystem, UnactuatedRows, derived_gamma, join, lift, singular};
