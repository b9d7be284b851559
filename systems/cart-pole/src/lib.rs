//! # shapeplan-cart-pole
//!
//! The planar cart-pole as a shape-accelerated balancing system: `q = [x, φ]`, the cart
//! position `x` actuated (a force on the cart), the pole angle `φ` (from vertical, positive
//! tipping towards +x) unactuated. The pole's centre of mass is at `(x + ℓ_p sin φ, ℓ_p cos φ)`.
//!
//! ```
//! use nalgebra::SVector;
//! use shapeplan_cart_pole::CartPole;
//! use shapeplan_core::ShapeAcceleratedSystem;
//!
//! let sys = CartPole::default();
//! // K⁰_qs (Eq. 16) of a cart-pole is g, whatever the masses: Γ'(φ) = g tan φ.
//! let k0 = sys.k0_qs().unwrap();
//! assert!((k0[(0, 0)] - 9.81).abs() < 1e-12);
//! let g = sys.gamma_static(&SVector::<f64, 1>::new(0.2)).unwrap();
//! assert!((g[0] - 9.81 * 0.2_f64.tan()).abs() < 1e-12);
//! ```

#![warn(missing_docs)]

use nalgebra::{Matrix3, SVector, Vector3};
use shapeplan_core::{
    Body, Mechanism, ModelError, Scalar, ShapeAcceleratedSystem, lit, rot_y, singular,
};

shapeplan_core::parameters! {
    /// Cart-pole parameters. The pole is the body that leans (its mass, CoM distance and
    /// inertia are the "body" parameters that mismatch and Monte Carlo studies perturb).
    pub struct Params for "cart-pole" {
        m_c: "kg",     "cart mass",                  Positive,    Other;
        m_p: "kg",     "pole mass",                  Positive,    BodyMass;
        l_p: "m",      "pivot to pole CoM",          Positive,    BodyComHeight;
        /// 0: a point mass.
        I_p: "kg m^2", "pole inertia about its CoM", NonNegative, BodyInertia;
        g:   "m/s^2",  "gravity",                    Positive,    Other;
    }
    presets {
        default "default" => DEFAULT,
    }
}

/// Preset `default`: `m_c = m_p = 1 kg`, `ℓ_p = 0.5 m`, `I_p = 0` (illustrative values).
pub const DEFAULT: Params = Params {
    m_c: 1.0,
    m_p: 1.0,
    l_p: 0.5,
    I_p: 0.0,
    g: shapeplan_core::G,
};

shapeplan_core::system_struct! {
    /// The planar cart-pole, `q = [x, φ]`.
    pub struct CartPole(Params);
}

impl Mechanism<2> for CartPole {
    fn gravity(&self) -> f64 {
        self.params.g
    }

    fn for_each_body<S: Scalar, F: FnMut(Body<S>)>(&self, q: &SVector<S, 2>, mut visit: F) {
        let p = &self.params;
        let cart = Vector3::new(q[0], S::zero(), S::zero());
        visit(Body::Point {
            mass: p.m_c,
            position: cart,
        });
        // Ry(φ)·[0, 0, ℓ_p] = (ℓ_p sin φ, 0, ℓ_p cos φ).
        let r = rot_y(q[1]);
        visit(Body::Rigid {
            mass: p.m_p,
            inertia: Matrix3::from_diagonal(&Vector3::new(p.I_p, p.I_p, 0.0)),
            position: cart + r * Vector3::new(S::zero(), S::zero(), lit(p.l_p)),
            rotation: r,
        });
    }
}

impl ShapeAcceleratedSystem<1, 1, 2> for CartPole {
    type Params = Params;
    const COORDINATES: [(&'static str, &'static str); 2] = [("x", "m"), ("phi", "rad")];

    fn params(&self) -> &Params {
        &self.params
    }
    fn from_params(params: Params) -> Result<Self, ModelError> {
        Self::new(params)
    }

    /// Closed form of Eq. 9 (a fast path; the conformance kit checks it against the derived Γ):
    /// the pole row `m_p ℓ_p cos φ ẍ + (m_p ℓ_p² + I_p) φ̈ − m_p g ℓ_p sin φ = 0` solved for ẍ.
    fn gamma<S: Scalar>(
        &self,
        qs: &SVector<S, 1>,
        _qsd: &SVector<S, 1>,
        qsdd: &SVector<S, 1>,
    ) -> Result<SVector<S, 1>, ModelError> {
        let p = &self.params;
        let (s, c) = qs[0].sin_cos();
        let den = c * lit::<S>(p.m_p * p.l_p);
        if den.re().abs() < 1e-12 * p.m_p * p.l_p {
            return Err(singular(qs));
        }
        let num =
            s * lit::<S>(p.m_p * p.g * p.l_p) - qsdd[0] * lit::<S>(p.m_p * p.l_p * p.l_p + p.I_p);
        Ok(SVector::<S, 1>::new(num / den))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, Vector2};
    use proptest::prelude::*;
    use shapeplan_core::ParameterSet;

    shapeplan_conformance::conformance_tests!(
        CartPole::new(Params {
            I_p: 0.02,
            ..Params::default_preset()
        })
        .unwrap()
    );

    // Textbook cart-pole (independent closed form): M = [[m_c+m_p, m_p l cos φ],
    // [m_p l cos φ, m_p l² + I_p]], C q̇ = [−m_p l sin φ φ̇², 0], G = [0, −m_p g l sin φ].
    proptest! {
        #[test]
        fn closed_form(phi in -1.0..1.0f64, x in -5.0..5.0f64, xd in -2.0..2.0f64, phid in -3.0..3.0f64, ip in 0.0..0.1f64) {
            let sys = CartPole::new(Params { I_p: ip, ..Params::default_preset() }).unwrap();
            let p = sys.params().clone();
            let q = Vector2::new(x, phi);
            let qd = Vector2::new(xd, phid);
            let (s, c) = phi.sin_cos();
            let ml = p.m_p * p.l_p;
            let m = Matrix2::new(p.m_c + p.m_p, ml * c, ml * c, p.m_p * p.l_p * p.l_p + ip);
            prop_assert!((sys.mass_matrix(&q) - m).abs().max() < 1e-12);
            let cq = Vector2::new(-ml * s * phid * phid, 0.0);
            prop_assert!((sys.coriolis(&q, &qd) - cq).abs().max() < 1e-12);
            let g = Vector2::new(0.0, -ml * p.g * s);
            prop_assert!((sys.gravity_forces(&q) - g).abs().max() < 1e-12);
        }
    }

    #[test]
    fn gamma_static_is_g_tan_phi() {
        let sys = CartPole::default();
        for phi in [-0.5, -0.1, 0.0, 0.3, 0.7] {
            let g = sys.gamma_static(&SVector::<f64, 1>::new(phi)).unwrap()[0];
            assert!((g - 9.81 * f64::tan(phi)).abs() < 1e-12, "φ = {phi}: {g}");
        }
    }

    #[test]
    fn rejects_bad_parameters() {
        let mut p = Params::default_preset();
        assert!(matches!(
            p.set("m_c", -1.0),
            Err(ModelError::InvalidParameter { .. })
        ));
        assert!(matches!(
            p.set("m_c", f64::NAN),
            Err(ModelError::NonFinite { .. })
        ));
        assert!(matches!(
            p.set("m_b", 1.0),
            Err(ModelError::UnknownParameter { .. })
        ));
        assert!(p.set("I_p", 0.0).is_ok());
        assert!(matches!(
            Params::preset("ijrr2013"),
            Err(ModelError::UnknownPreset { .. })
        ));
    }
}
