//! # shapeplan-ballbot
//!
//! The 3D ballbot without arms: `q = [θx, θy, φx, φy]`, ball position
//! `x_w = r_w (θx + φy)`, `y_w = r_w (θy − φx)` (Fig. 3), rolling without slip and without yaw
//! (ball angular velocity `[−ẏ_w, ẋ_w, 0]/r_w`); body rotation `R_b = Ry(φy)·Rx(φx)`, body
//! centre of mass at `R_b·[0, 0, ℓ_b]` from the ball centre, inertia
//! `diag(I^b_xx, I^b_yy, I^b_zz)` in the body frame.
//!
//! ```
//! use nalgebra::Vector2;
//! use shapeplan_ballbot::Ballbot;
//! use shapeplan_core::ShapeAcceleratedSystem;
//!
//! let sys = Ballbot::default(); // preset ijrr2014
//! let k0 = sys.k0_qs().unwrap();
//! // Eq. 22: leaning forward (φy > 0) accelerates +θx; leaning right (φx > 0) accelerates −θy.
//! assert!(k0[(0, 1)] > 0.0 && k0[(1, 0)] < 0.0);
//! assert!(k0[(0, 0)].abs() < 1e-12 && k0[(1, 1)].abs() < 1e-12);
//! let a = sys.gamma_static(&Vector2::new(0.0, 0.05)).unwrap();
//! assert!(a[0] > 0.0);
//! ```

#![warn(missing_docs)]

mod eom;
mod fast;

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};
use shapeplan_core::{
    Body, Friction, Mechanism, ModelError, Scalar, ShapeAcceleratedSystem, lit, rot_x, rot_y,
};

shapeplan_core::parameters! {
    /// 3D ballbot parameters: the ball and body rows of Table I, and gravity. The planar ballbot
    /// and the ballbot with arms build their presets from this crate's [`IJRR2013`] and
    /// [`IJRR2014`], so the published values are written once.
    pub struct Params for "ballbot" {
        r_w:   "m",      "ball radius",                           Positive,    Other;
        m_w:   "kg",     "ball mass",                             Positive,    Other;
        I_w:   "kg m^2", "ball moment of inertia",                NonNegative, Other;
        m_b:   "kg",     "body mass",                             Positive,    BodyMass;
        l_b:   "m",      "body CoM height above the ball centre", Positive,    BodyComHeight;
        Ixx_b: "kg m^2", "body roll inertia about its CoM",       NonNegative, BodyInertia;
        Iyy_b: "kg m^2", "body pitch inertia about its CoM",      NonNegative, BodyInertia;
        Izz_b: "kg m^2", "body yaw inertia about its CoM",        NonNegative, BodyInertia;
        g:     "m/s^2",  "gravity",                               Positive,    Other;
    }
    presets {
        "ijrr2013" => IJRR2013,
        default "ijrr2014" => IJRR2014,
    }
}

/// Preset `ijrr2013`: Table I of Nagarajan & Hollis, IJRR 2013, the ball and body rows (the
/// ballbot with arms).
pub const IJRR2013: Params = Params {
    r_w: 0.1058,
    m_w: 2.44,
    I_w: 0.0174,
    m_b: 70.3,
    l_b: 0.87,
    Ixx_b: 12.59,
    Iyy_b: 12.48,
    Izz_b: 0.66,
    g: shapeplan_core::G,
};

/// Preset `ijrr2014`: the arm-less ballbot of Nagarajan et al., IJRR 2014: the same ball,
/// `m_b` 51.66 kg, `ℓ_b` 0.69 m, body inertias as Table I.
pub const IJRR2014: Params = Params {
    m_b: 51.66,
    l_b: 0.69,
    ..IJRR2013
};

/// The friction measured on the CMU ballbot's ball drive (Coulomb 3.82 N·m, viscous
/// 3.68 N·m·s/rad), on each ball angle `θ`; the Coulomb term smoothed over 0.05 rad/s (5 mm/s
/// of the 0.1 m ball). Declared by every ballbot here (this one, the planar ballbot, the
/// ballbot with arms); docs/model.md, "Friction".
pub const CMU_FRICTION: Friction = Friction {
    coulomb: 3.82,
    viscous: 3.68,
    smoothing: 0.05,
};

shapeplan_core::system_struct! {
    /// The 3D ballbot, `q = [θx, θy, φx, φy]`.
    pub struct Ballbot(Params);
}

impl Mechanism<4> for Ballbot {
    fn gravity(&self) -> f64 {
        self.params.g
    }

    fn for_each_body<S: Scalar, F: FnMut(Body<S>)>(&self, q: &SVector<S, 4>, mut visit: F) {
        let p = &self.params;
        let (tx, ty, px, py) = (q[0], q[1], q[2], q[3]);
        let r = lit::<S>(p.r_w);
        let center = Vector3::new((tx + py) * r, (ty - px) * r, S::zero());
        visit(Body::RollingBall {
            mass: p.m_w,
            inertia: p.I_w,
            radius: p.r_w,
            center,
        });
        let rb = rot_y(py) * rot_x(px);
        visit(Body::Rigid {
            mass: p.m_b,
            inertia: Matrix3::from_diagonal(&Vector3::new(p.Ixx_b, p.Iyy_b, p.Izz_b)),
            position: center + rb * Vector3::new(S::zero(), S::zero(), lit(p.l_b)),
            rotation: rb,
        });
    }
}

impl ShapeAcceleratedSystem<2, 2, 4> for Ballbot {
    type Params = Params;
    const COORDINATES: [(&'static str, &'static str); 4] = [
        ("theta_x", "rad"),
        ("theta_y", "rad"),
        ("phi_x", "rad"),
        ("phi_y", "rad"),
    ];

    fn params(&self) -> &Params {
        &self.params
    }
    fn from_params(params: Params) -> Result<Self, ModelError> {
        Self::new(params)
    }
    /// `x_w = r_w (θx + φy)`, `y_w = r_w (θy − φx)` (Fig. 3).
    fn world_position(&self, qx: &SVector<f64, 2>, qs: &SVector<f64, 2>) -> SVector<f64, 2> {
        SVector::<f64, 2>::new(qx[0] + qs[1], qx[1] - qs[0]) * self.params.r_w
    }
    /// `θ = x_w / r_w`.
    fn position_at_rest(&self, p: &SVector<f64, 2>) -> SVector<f64, 2> {
        p / self.params.r_w
    }
    /// [`CMU_FRICTION`] on `θx` and `θy`.
    fn friction(&self) -> [Option<Friction>; 4] {
        [Some(CMU_FRICTION), Some(CMU_FRICTION), None, None]
    }

    /// Closed-form equations of motion (Eq. 2), generated by sympy from this body description
    /// (`src/eom.rs`): the simulator's plant and the collocation baseline run them (forward
    /// dynamics and its dual-number derivatives); the conformance kit checks them against the
    /// AD engine and the independent Lagrangian derivation.
    fn mass_and_bias<S: Scalar>(
        &self,
        q: &SVector<S, 4>,
        qd: &SVector<S, 4>,
    ) -> (SMatrix<S, 4, 4>, SVector<S, 4>) {
        eom::mass_and_bias(&self.params, q, qd)
    }
    /// `M(q)` of the closed form (`src/eom.rs`).
    fn mass_matrix<S: Scalar>(&self, q: &SVector<S, 4>) -> SMatrix<S, 4, 4> {
        eom::mass_and_bias(&self.params, q, &SVector::zeros()).0
    }
    /// `M q̈ + C q̇ + G` of the closed form (`src/eom.rs`).
    fn residual<S: Scalar>(
        &self,
        q: &SVector<S, 4>,
        qd: &SVector<S, 4>,
        qdd: &SVector<S, 4>,
    ) -> SVector<S, 4> {
        let (m, b) = eom::mass_and_bias(&self.params, q, qd);
        m * qdd + b
    }

    /// Closed-form Γ (Eq. 9), generated by sympy from this body description (`src/fast.rs`); a
    /// fast path that the conformance kit checks against the derived Γ.
    fn gamma<S: Scalar>(
        &self,
        qs: &SVector<S, 2>,
        qsd: &SVector<S, 2>,
        qsdd: &SVector<S, 2>,
    ) -> Result<SVector<S, 2>, ModelError> {
        fast::gamma(&self.params, qs, qsd, qsdd)
    }

    /// Γ's closed-form Jacobian, generated with Γ (`src/fast.rs`), once per call, then applied
    /// to each direction: the planner's Jacobian pass without one dual pass per direction
    /// (docs/benchmarks.md, "The Γ-Jacobian pass"), as the ballbot with arms does. Checked
    /// against AD by the conformance kit.
    fn gamma_directional(
        &self,
        x: &[SVector<f64, 2>; 3],
        directions: &[[SVector<f64, 2>; 3]],
        out: &mut [SVector<f64, 2>],
    ) -> Result<SVector<f64, 2>, ModelError> {
        let jac = fast::gamma_jacobian(&self.params, &x[0], &x[1], &x[2])?;
        Ok(jac.along_each(directions, out))
    }
}

/// `(η1, η2, η3)` of Eqs. 21–23: `η1 = I_w + (m_b + m_w) r_w²`, `η2 = m_b ℓ_b r_w`,
/// `η3 = m_b g ℓ_b`.
pub fn etas(p: &Params) -> (f64, f64, f64) {
    (
        p.I_w + (p.m_b + p.m_w) * p.r_w * p.r_w,
        p.m_b * p.l_b * p.r_w,
        p.m_b * p.g * p.l_b,
    )
}

/// Γ'(q_s) of Eq. 21 *as corrected*: the printed second component lacks a factor
/// `1/(η1 + η2 cos φx)` (see docs/model.md). `qs = [φx, φy]`.
pub fn gamma_static_eq21(p: &Params, phi_x: f64, phi_y: f64) -> [f64; 2] {
    let (e1, e2, e3) = etas(p);
    let (sx, cx) = phi_x.sin_cos();
    let (sy, cy) = phi_y.sin_cos();
    let f = e3 / (e1 + e2 * cx * cy);
    [f * cx * sy, -f * sx * (e1 * cy + e2 * cx) / (e1 + e2 * cx)]
}

/// Γ' exactly as Eq. 21 is printed (kept to pin the typo with a test).
pub fn gamma_static_eq21_as_printed(p: &Params, phi_x: f64, phi_y: f64) -> [f64; 2] {
    let (e1, e2, e3) = etas(p);
    let (sx, cx) = phi_x.sin_cos();
    let (sy, cy) = phi_y.sin_cos();
    let f = e3 / (e1 + e2 * cx * cy);
    [f * cx * sy, -f * sx * (e1 * cy + e2 * cx)]
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;
    use proptest::prelude::*;
    use shapeplan_conformance::rel;
    use shapeplan_core::ParameterSet;

    shapeplan_conformance::conformance_tests!(Ballbot::default());

    #[test]
    fn k0_qs_is_eq22_entry_by_entry() {
        for preset in ["ijrr2013", "ijrr2014"] {
            let sys = Ballbot::new(Params::preset(preset).unwrap()).unwrap();
            let (e1, e2, e3) = etas(sys.params());
            let k = e3 / (e1 + e2);
            let k0 = sys.k0_qs().unwrap();
            assert_eq!(k0[(0, 0)], 0.0);
            assert_eq!(k0[(1, 1)], 0.0);
            assert!(rel(k0[(0, 1)], k) < 1e-9, "{k0}");
            assert!(rel(k0[(1, 0)], -k) < 1e-9, "{k0}");
            // Eq. 23: K⁰_qx = (η1+η2)/η3 [[0, −1], [1, 0]].
            let kx = sys.k0_qx(&Default::default()).unwrap();
            assert!(
                rel(kx[(0, 1)], -1.0 / k) < 1e-9 && rel(kx[(1, 0)], 1.0 / k) < 1e-9,
                "{kx}"
            );
            assert!(kx[(0, 0)].abs() < 1e-15 && kx[(1, 1)].abs() < 1e-15);
        }
    }

    proptest! {
        // Γ' equals the corrected Eq. 21 at random leans up to 25°.
        #[test]
        fn gamma_static_is_corrected_eq21(px in -25.0..25.0f64, py in -25.0..25.0f64) {
            let sys = Ballbot::default();
            let (px, py) = (px.to_radians(), py.to_radians());
            let g = sys.gamma_static(&Vector2::new(px, py)).unwrap();
            let want = gamma_static_eq21(sys.params(), px, py);
            prop_assert!((g[0] - want[0]).abs() <= 1e-12 * want[0].abs().max(1.0), "{g} vs {want:?}");
            prop_assert!((g[1] - want[1]).abs() <= 1e-12 * want[1].abs().max(1.0), "{g} vs {want:?}");
        }
    }

    #[test]
    fn eq21_as_printed_is_wrong() {
        // Pins the typo decision: at a 20° roll the printed second component is off by the
        // factor (η1 + η2 cos φx) ≈ 4, far beyond any rounding.
        let sys = Ballbot::default();
        let (px, py) = (0.35, 0.1);
        let g = sys.gamma_static(&Vector2::new(px, py)).unwrap();
        let printed = gamma_static_eq21_as_printed(sys.params(), px, py);
        assert!(
            rel(printed[1], g[1]) > 1.0,
            "printed {printed:?} vs derived {g}"
        );
        assert!(rel(printed[0], g[0]) < 1e-12);
    }
}
