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
//! let (eta1, eta2, eta3) = (p.I_w + (p.m_b + p.m_w) * p.r_w.powi(2), p.m_b * p.l_b * p.r_w, p.m_b * p.g * p.l_b);
//! assert!((sys.k0_qs().unwrap()[(0, 0)] - eta3 / (eta1 + eta2)).abs() < 1e-9);
//! ```

#![warn(missing_docs)]

use nalgebra::{Matrix3, SVector, Vector3};
use shapeplan_core::{
    Body, Mechanism, ModelError, Scalar, ShapeAcceleratedSystem, lit, rot_y, singular,
};

shapeplan_core::parameters! {
    /// Planar ballbot parameters: the ball and body of the 3D ballbot (rows and preset values
    /// declared in `shapeplan_ballbot`), of which the planar model uses all but the roll and
    /// yaw inertias (which are therefore not parameters), and gravity.
    pub struct Params for "planar-ballbot" {
        ..shapeplan_ballbot::Params { r_w, m_w, I_w, m_b, l_b, Iyy_b }
        g: "m/s^2", "gravity", Positive, Other;
    }
    presets {
        "ijrr2013" => in_the_plane(shapeplan_ballbot::IJRR2013),
        default "ijrr2014" => in_the_plane(shapeplan_ballbot::IJRR2014),
    }
}

/// The planar model of a 3D ballbot preset (`shapeplan_ballbot::IJRR2013`, `IJRR2014`): its
/// ball, body mass, CoM height and pitch inertia (motion in the x–z plane turns the body about
/// y only).
pub const fn in_the_plane(b: shapeplan_ballbot::Params) -> Params {
    Params {
        r_w: b.r_w,
        m_w: b.m_w,
        I_w: b.I_w,
        m_b: b.m_b,
        l_b: b.l_b,
        Iyy_b: b.Iyy_b,
        g: b.g,
    }
}

shapeplan_core::system_struct! {
    /// The planar ballbot, `q = [θ, φ]`.
    pub struct PlanarBallbot(Params);
}

impl Mechanism<2> for PlanarBallbot {
    fn gravity(&self) -> f64 {
        self.params.g
    }

    fn for_each_body<S: Scalar, F: FnMut(Body<S>)>(&self, q: &SVector<S, 2>, mut visit: F) {
        let p = &self.params;
        let (theta, phi) = (q[0], q[1]);
        let center = Vector3::new((theta + phi) * lit::<S>(p.r_w), S::zero(), S::zero());
        visit(Body::RollingBall {
            mass: p.m_w,
            inertia: p.I_w,
            radius: p.r_w,
            center,
        });
        let r = rot_y(phi);
        visit(Body::Rigid {
            mass: p.m_b,
            inertia: Matrix3::from_diagonal(&Vector3::new(0.0, p.Iyy_b, 0.0)),
            position: center + r * Vector3::new(S::zero(), S::zero(), lit(p.l_b)),
            rotation: r,
        });
    }
}

impl ShapeAcceleratedSystem<1, 1, 2> for PlanarBallbot {
    type Params = Params;
    const COORDINATES: [(&'static str, &'static str); 2] = [("theta", "rad"), ("phi", "rad")];

    fn params(&self) -> &Params {
        &self.params
    }
    fn from_params(params: Params) -> Result<Self, ModelError> {
        Self::new(params)
    }
    /// `x_w = r_w (θ + φ)`.
    fn world_position(&self, qx: &SVector<f64, 1>, qs: &SVector<f64, 1>) -> SVector<f64, 1> {
        (qx + qs) * self.params.r_w
    }
    /// `θ = x_w / r_w`.
    fn position_at_rest(&self, p: &SVector<f64, 1>) -> SVector<f64, 1> {
        p / self.params.r_w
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
        let alpha = p.I_w + (p.m_w + p.m_b) * p.r_w * p.r_w;
        let beta = p.m_b * p.r_w * p.l_b;
        let gamma = p.Iyy_b + p.m_b * p.l_b * p.l_b;
        let (s, c) = qs[0].sin_cos();
        let den = c * lit::<S>(beta) + lit::<S>(alpha);
        if den.re().abs() < 1e-12 * alpha {
            return Err(singular(qs));
        }
        let num = s * (lit::<S>(p.m_b * p.g * p.l_b) + qsd[0] * qsd[0] * lit::<S>(beta))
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
    use shapeplan_core::ParameterSet;

    shapeplan_conformance::conformance_tests!(PlanarBallbot::default());

    // The published closed form: α = I_w + (m_w + m_b) r_w², β = m_b r_w ℓ_b,
    // γ = I_yy + m_b ℓ_b².
    proptest! {
        #[test]
        fn published_closed_form(phi in -0.8..0.8f64, theta in -20.0..20.0f64, td in -3.0..3.0f64, phid in -3.0..3.0f64, preset in prop::sample::select(vec!["ijrr2013", "ijrr2014"])) {
            let sys = PlanarBallbot::new(Params::preset(preset).unwrap()).unwrap();
            let p = sys.params().clone();
            let alpha = p.I_w + (p.m_w + p.m_b) * p.r_w * p.r_w;
            let beta = p.m_b * p.r_w * p.l_b;
            let gamma = p.Iyy_b + p.m_b * p.l_b * p.l_b;
            let (s, c) = phi.sin_cos();
            let q = Vector2::new(theta, phi);
            let qd = Vector2::new(td, phid);
            let m = Matrix2::new(alpha, alpha + beta * c, alpha + beta * c, alpha + gamma + 2.0 * beta * c);
            prop_assert!((sys.mass_matrix(&q) - m).abs().max() < 1e-12 * m.abs().max());
            let cq = Vector2::new(-beta * s * phid * phid, -beta * s * phid * phid);
            prop_assert!((sys.coriolis(&q, &qd) - cq).abs().max() < 1e-11);
            let g = Vector2::new(0.0, -p.m_b * p.g * p.l_b * s);
            prop_assert!((sys.gravity_forces(&q) - g).abs().max() < 1e-11);
        }
    }

    #[test]
    fn k0_and_gamma_static_closed_form() {
        for preset in ["ijrr2013", "ijrr2014"] {
            let sys = PlanarBallbot::new(Params::preset(preset).unwrap()).unwrap();
            let p = sys.params();
            let eta1 = p.I_w + (p.m_b + p.m_w) * p.r_w * p.r_w;
            let eta2 = p.m_b * p.l_b * p.r_w;
            let eta3 = p.m_b * p.g * p.l_b;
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
        assert_eq!((p13.m_b, p13.l_b), (70.3, 0.87));
        assert_eq!((p14.m_b, p14.l_b), (51.66, 0.69));
        // The 3D ballbot's values, but for the roll and yaw inertias the plane does not see.
        assert_eq!(p13.Iyy_b, shapeplan_ballbot::IJRR2013.Iyy_b);
        let mut p = p14.clone();
        assert!(matches!(
            p.set("Ixx_b", 1.0),
            Err(ModelError::UnknownParameter { .. })
        ));
        assert_eq!(PlanarBallbot::default().params(), &p14);
        assert!(matches!(
            Params::preset("x"),
            Err(ModelError::UnknownPreset { .. })
        ));
    }
}
