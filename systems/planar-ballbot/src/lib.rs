//! # shapeplan-planar-ballbot
//!
//! The planar ballbot (motion in the x–z plane): `q = [θ, φ]` with the ball position
//! `x_w = r_w (θ + φ)` (θ is the ball angle relative to the body, as measured by the ball
//! encoders), the body lean `φ` unactuated. Ball kinetic energy `½ m_w ẋ_w² + ½ I_w (ẋ_w/r_w)²`;
//! body centre of mass at `x_w + ℓ_b sin φ`, `ℓ_b cos φ` above the ball centre; body pitch
//! inertia `I^b_yy`.
//!
//! ```
//! use shapeplan_planar_ballbot::{PlanarBallbot, Params};
//! use shapeplan_core::{ParameterSet, ShapeAcceleratedSystem};
//!
//! let sys = PlanarBallbot::new(Params::preset("ijrr2014").unwrap()).unwrap();
//! let p = sys.params();
//! // Eq. 22 (planar): K⁰_qs = η3 / (η1 + η2).
//! let b = &p.body;
//! let (eta1, eta2, eta3) = (b.i_w + (b.m_b + b.m_w) * b.r_w.powi(2), b.m_b * b.l_b * b.r_w, b.m_b * p.g * b.l_b);
//! assert!((sys.k0_qs().unwrap()[(0, 0)] - eta3 / (eta1 + eta2)).abs() < 1e-9);
//! ```

#![warn(missing_docs)]

use nalgebra::{Matrix3, SVector, Vector3};
use shapeplan_core::paper::specs::*;
use shapeplan_core::{
    Body, Coordinate, Mechanism, ModelError, ParamSpec, ParameterSet, Role, Scalar,
    ShapeAcceleratedSystem, ShapeSet, lit, paper, rot_y, singular,
};

/// Planar ballbot parameters: the ball and body of a ballbot preset, of which the planar model
/// uses all but the roll and yaw inertias, and gravity.
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    /// Ball and body (`ixx_b`, `izz_b` are not used by the planar model and cannot be set).
    pub body: paper::BallbotBody,
    /// Gravity, m/s².
    pub g: f64,
}

impl ParameterSet for Params {
    const SYSTEM: &'static str = "planar-ballbot";
    const SPECS: &'static [ParamSpec] = &[R_W, M_W, I_W, M_B, L_B, IYY_B, G];
    const PRESETS: &'static [&'static str] = paper::BALLBOT_PRESETS;
    const DEFAULT_PRESET: &'static str = "ijrr2014";

    fn preset(name: &str) -> Result<Self, ModelError> {
        let body = paper::ballbot_body(name).ok_or_else(|| Self::unknown_preset(name))?;
        Ok(Self { body, g: paper::G })
    }
    fn slot(&mut self, name: &str) -> Option<&mut f64> {
        match name {
            "g" => Some(&mut self.g),
            // Motion in the x–z plane: roll and yaw inertias play no part.
            "Ixx_b" | "Izz_b" => None,
            _ => self.body.slot(name),
        }
    }
}

/// The planar ballbot, `q = [θ, φ]`.
#[derive(Clone, Debug)]
pub struct PlanarBallbot {
    params: Params,
}

impl Default for PlanarBallbot {
    /// Preset `ijrr2014`.
    fn default() -> Self {
        Self {
            params: Params::default_preset(),
        }
    }
}

impl PlanarBallbot {
    /// A planar ballbot with validated parameters.
    pub fn new(params: Params) -> Result<Self, ModelError> {
        params.validate()?;
        Ok(Self { params })
    }
}

impl Mechanism<2> for PlanarBallbot {
    fn gravity(&self) -> f64 {
        self.params.g
    }

    fn for_each_body<S: Scalar, F: FnMut(Body<S>)>(&self, q: &SVector<S, 2>, mut visit: F) {
        let p = &self.params;
        let (theta, phi) = (q[0], q[1]);
        let center = Vector3::new((theta + phi) * lit::<S>(p.body.r_w), S::zero(), S::zero());
        visit(Body::RollingBall {
            mass: p.body.m_w,
            inertia: p.body.i_w,
            radius: p.body.r_w,
            center,
        });
        let r = rot_y(phi);
        visit(Body::Rigid {
            mass: p.body.m_b,
            inertia: Matrix3::from_diagonal(&Vector3::new(0.0, p.body.iyy_b, 0.0)),
            position: center + r * Vector3::new(S::zero(), S::zero(), lit(p.body.l_b)),
            rotation: r,
        });
    }
}

impl ShapeAcceleratedSystem<1, 1, 2> for PlanarBallbot {
    type Params = Params;

    fn name(&self) -> &'static str {
        "planar-ballbot"
    }
    fn coordinates(&self) -> [Coordinate; 2] {
        [
            Coordinate {
                name: "theta",
                unit: "rad",
                role: Role::Position,
            },
            Coordinate {
                name: "phi",
                unit: "rad",
                role: Role::UnactuatedShape,
            },
        ]
    }
    fn shape_sets(&self) -> &'static [ShapeSet] {
        &[ShapeSet {
            name: "body",
            indices: &[0],
            actuated: false,
        }]
    }
    fn params(&self) -> &Params {
        &self.params
    }
    fn from_params(params: Params) -> Result<Self, ModelError> {
        Self::new(params)
    }
    /// `x_w = r_w (θ + φ)`.
    fn world_position(&self, qx: &SVector<f64, 1>, qs: &SVector<f64, 1>) -> SVector<f64, 1> {
        (qx + qs) * self.params.body.r_w
    }
    /// `θ = x_w / r_w`.
    fn position_at_rest(&self, p: &SVector<f64, 1>) -> SVector<f64, 1> {
        p / self.params.body.r_w
    }

    /// Closed form of Eq. 9 (a fast path; the conformance kit checks it against the derived Γ):
    /// the body row `(α + β cos φ) θ̈ + (α + γ + 2β cos φ) φ̈ − β sin φ φ̇² − m_b g ℓ_b sin φ = 0`
    /// solved for θ̈, with `α = I_w + (m_w + m_b) r_w²`, `β = m_b r_w ℓ_b`, `γ = I_yy + m_b ℓ_b²`.
    fn gamma<S: Scalar>(
        &self,
        qs: &SVector<S, 1>,
        qsd: &SVector<S, 1>,
        qsdd: &SVector<S, 1>,
    ) -> Result<SVector<S, 1>, ModelError> {
        let p = &self.params;
        let alpha = p.body.i_w + (p.body.m_w + p.body.m_b) * p.body.r_w * p.body.r_w;
        let beta = p.body.m_b * p.body.r_w * p.body.l_b;
        let gamma = p.body.iyy_b + p.body.m_b * p.body.l_b * p.body.l_b;
        let (s, c) = qs[0].sin_cos();
        let den = c * lit::<S>(beta) + lit::<S>(alpha);
        if den.re().abs() < 1e-12 * alpha {
            return Err(singular(qs));
        }
        let num = s * (lit::<S>(p.body.m_b * p.g * p.body.l_b) + qsd[0] * qsd[0] * lit::<S>(beta))
            - qsdd[0] * (c * lit::<S>(2.0 * beta) + lit::<S>(alpha + gamma));
        Ok(SVector::<S, 1>::new(num / den))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, Vector2};
    use proptest::prelude::*;
    use shapeplan_conformance::rel;

    shapeplan_conformance::conformance_tests!(PlanarBallbot::default());

    // The published closed form: α = I_w + (m_w + m_b) r_w², β = m_b r_w ℓ_b,
    // γ = I_yy + m_b ℓ_b².
    proptest! {
        #[test]
        fn published_closed_form(phi in -0.8..0.8f64, theta in -20.0..20.0f64, td in -3.0..3.0f64, phid in -3.0..3.0f64, preset in prop::sample::select(vec!["ijrr2013", "ijrr2014"])) {
            let sys = PlanarBallbot::new(Params::preset(preset).unwrap()).unwrap();
            let p = sys.params().clone();
            let alpha = p.body.i_w + (p.body.m_w + p.body.m_b) * p.body.r_w * p.body.r_w;
            let beta = p.body.m_b * p.body.r_w * p.body.l_b;
            let gamma = p.body.iyy_b + p.body.m_b * p.body.l_b * p.body.l_b;
            let (s, c) = phi.sin_cos();
            let q = Vector2::new(theta, phi);
            let qd = Vector2::new(td, phid);
            let m = Matrix2::new(alpha, alpha + beta * c, alpha + beta * c, alpha + gamma + 2.0 * beta * c);
            prop_assert!((sys.mass_matrix(&q) - m).abs().max() < 1e-12 * m.abs().max());
            let cq = Vector2::new(-beta * s * phid * phid, -beta * s * phid * phid);
            prop_assert!((sys.coriolis(&q, &qd) - cq).abs().max() < 1e-11);
            let g = Vector2::new(0.0, -p.body.m_b * p.g * p.body.l_b * s);
            prop_assert!((sys.gravity_forces(&q) - g).abs().max() < 1e-11);
        }
    }

    #[test]
    fn k0_and_gamma_static_closed_form() {
        for preset in ["ijrr2013", "ijrr2014"] {
            let sys = PlanarBallbot::new(Params::preset(preset).unwrap()).unwrap();
            let p = sys.params();
            let eta1 = p.body.i_w + (p.body.m_b + p.body.m_w) * p.body.r_w * p.body.r_w;
            let eta2 = p.body.m_b * p.body.l_b * p.body.r_w;
            let eta3 = p.body.m_b * p.g * p.body.l_b;
            // Eq. 22 in the plane: θ̈ = η3/(η1+η2) φ (positive lean, positive acceleration).
            assert!(rel(sys.k0_qs().unwrap()[(0, 0)], eta3 / (eta1 + eta2)) < 1e-9);
            for phi in [-0.4, 0.1, 0.3] {
                let g = sys.gamma_static(&SVector::<f64, 1>::new(phi)).unwrap()[0];
                let want = eta3 * f64::sin(phi) / (eta1 + eta2 * f64::cos(phi));
                assert!(rel(g, want) < 1e-12, "φ = {phi}: {g} vs {want}");
            }
        }
    }

    #[test]
    fn presets() {
        let p13 = Params::preset("ijrr2013").unwrap();
        let p14 = Params::preset("ijrr2014").unwrap();
        assert_eq!((p13.body.m_b, p13.body.l_b), (70.3, 0.87));
        assert_eq!((p14.body.m_b, p14.body.l_b), (51.66, 0.69));
        assert_eq!(PlanarBallbot::default().params(), &p14);
        assert!(matches!(
            Params::preset("x"),
            Err(ModelError::UnknownPreset { .. })
        ));
    }
}
