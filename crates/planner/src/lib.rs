//! # shapeplan-planner
//!
//! The shape trajectory planner of Nagarajan & Hollis (IJRR 2013), Algorithm 1: a constant gain
//! `K` maps the net desired acceleration `q̈_x^net(t)` to planned shapes
//! `q_s^p = K q̈_net`, `q̇_s^p = K q⃛_net`, `q̈_s^p = K q⁗_net` (Eq. 31); the resulting
//! `q̈_x^p = Γ(q_s, q̇_s, q̈_s)` (Eq. 32, on the combined constrained + planned shapes) is
//! compared with the desired motion, and `K` is optimised from `K⁰_qx` (Eqs. 19/24) by
//! Levenberg–Marquardt on exact Jacobians from automatic differentiation (or Nelder–Mead).
//!
//! ```
//! use nalgebra::Vector2;
//! use shapeplan_cart_pole::CartPole;
//! use shapeplan_planner::{plan, Request, Status};
//! use shapeplan_trajectory::Trajectory;
//!
//! // Table II: 2 m in 5 s, nonic, dt = 0.01 s, position objective.
//! let line = Trajectory::line(Vector2::zeros(), Vector2::new(2.0, 0.0), 5.0).unwrap();
//! let p = plan(&CartPole::default(), &line, &Request::default()).unwrap();
//! assert!(matches!(p.status, Status::Converged(_)));
//! assert!(p.j <= p.j_history[0]);            // improves on K⁰
//! assert!((p.rmse_world - 0.0211).abs() < 0.0211 * 0.02); // Table II's 0.0211 m
//! ```
//!
//! Layout: [`Request`] (settings, with validated `with_*` setters), [`LinearLimits`] (Sec. IV-E),
//! [`prepare`] (steps 1–5), [`Start`] (planning from a moving start, docs/replanning.md), [`problem`] (residuals and exact Jacobian), [`lm`] (the optimiser),
//! [`plan`] (the driver), [`Plan`] and [`Status`] (the result), [`PlanError`].
//!
//! Cargo feature `serde`: `Serialize`/`Deserialize` on [`Method`] (`lm`, `nelder-mead`, `k0`),
//! [`Objective`] (`position`, `acceleration`) and [`NetSign`] (`eq35`,
//! `as-printed-in-algorithm1`), the names scenario files use.

#![warn(missing_docs)]

mod error;
mod limits;
pub mod lm;
mod prepare;
pub mod problem;
mod request;
mod result;
mod solve;
mod start;

pub use error::PlanError;
pub use limits::LinearLimits;
pub use lm::LevenbergMarquardt;
pub use prepare::prepare;
pub use problem::{
    ArgminProblem, Objective, PlanResiduals, Prepared, ShapePenalty, cost_and_gradient, integrate,
};
pub use request::{Method, NetSign, Request, ShapeConstraint};
pub use result::{Evaluations, Plan, Status};
pub use solve::plan;
pub use start::{BlendKind, Correction, ShapeReference, Start};

#[cfg(all(test, feature = "serde"))]
mod serde_names {
    use super::{Method, NetSign, Objective};
    use serde::{Deserialize, Serialize, de::DeserializeOwned};

    #[derive(Serialize, Deserialize)]
    struct Field<T> {
        v: T,
    }

    /// `v = "name"` reads as `value` and `value` writes as `v = "name"`.
    fn round_trip<T>(name: &str, value: T)
    where
        T: Serialize + DeserializeOwned + PartialEq + std::fmt::Debug + Copy,
    {
        let text = format!("v = \"{name}\"\n");
        let read: Field<T> = toml::from_str(&text).unwrap();
        assert_eq!(read.v, value, "{name}");
        assert_eq!(toml::to_string(&Field { v: value }).unwrap(), text);
    }

    #[test]
    fn names_match_the_scenario_files() {
        round_trip("lm", Method::LevenbergMarquardt);
        round_trip("nelder-mead", Method::NelderMead);
        round_trip("k0", Method::K0Only);
        round_trip("position", Objective::Position);
        round_trip("acceleration", Objective::Acceleration);
        round_trip("eq35", NetSign::Eq35);
        round_trip("as-printed-in-algorithm1", NetSign::AsPrintedInAlgorithm1);
        assert!(toml::from_str::<Field<Method>>("v = \"levenberg-marquardt\"").is_err());
    }
}
