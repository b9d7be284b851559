//! # shapeplan-two-wheeled
//!
//! A planar two-wheeled balancing robot (Segway-like), the system built step by step in
//! `docs/adding-a-system.md`. Motion in the x–z plane, `q = [θ, φ]`:
//!
//! - `θ` (position): the wheels' angle relative to the body, what the motor encoders measure.
//!   The motors act between body and wheels, so their torque is a generalised force on `θ`
//!   alone (the default actuation map);
//! - `φ` (unactuated shape): the body pitch from vertical, positive leaning towards +x.
//!
//! The wheels roll without slip on level ground. They turn by `θ + φ` in the world, so the axle
//! is at `x_w = r_w (θ + φ)`. Bodies: two wheels (mass `m_w`, axle inertia `I_w` each), two
//! motor rotors (inertia `J_m` each, turning by `φ + n_g θ`: they sit in the body and are geared
//! to the wheels; their mass is part of `m_b`), and the body (mass `m_b`, centre of mass `ℓ_b`
//! above the axle, pitch inertia `I^b_yy` about it).
//!
//! K⁰_qs (Eq. 16), derived by hand in `docs/adding-a-system.md`:
//! `m_b g ℓ_b / (2 I_w + (2 m_w + m_b) r_w² + m_b r_w ℓ_b + 2 n_g J_m)`.
//!
//! ```
//! use nalgebra::SVector;
//! use shapeplan_core::ShapeAcceleratedSystem;
//! use shapeplan_two_wheeled::TwoWheeled;
//!
//! let sys = TwoWheeled::default(); // preset `nxtway-gs`
//! let p = sys.params();
//! let den = 2.0 * p.I_w + (2.0 * p.m_w + p.m_b) * p.r_w.powi(2) + p.m_b * p.r_w * p.l_b
//!     + 2.0 * p.n_g * p.J_m;
//! let k0 = sys.k0_qs().unwrap()[(0, 0)];
//! assert!((k0 - p.m_b * p.g * p.l_b / den).abs() < 1e-9 * k0);
//! // Leaning forward accelerates the wheels forward; the axle accelerates at r_w θ̈.
//! let a = sys.gamma_static(&SVector::<f64, 1>::new(0.05)).unwrap()[0] * p.r_w;
//! assert!(a > 0.0 && a < 9.81 * 0.05_f64.tan());
//! ```

#![warn(missing_docs)]

mod eom;

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};
use shapeplan_core::{
    Body, Friction, Mechanism, ModelError, Scalar, ShapeAcceleratedSystem, lit, rot_y, sin_cos,
    singular,
};

shapeplan_core::parameters! {
    /// Two-wheeled robot parameters (SI units). Per-wheel and per-motor values, as data sheets
    /// give them; the robot has two of each.
    pub struct Params for "two-wheeled" {
        r_w:   "m",      "wheel radius",                            Positive,    Other;
        m_w:   "kg",     "mass of each wheel",                      Positive,    Other;
        I_w:   "kg m^2", "axle inertia of each wheel",              NonNegative, Other;
        m_b:   "kg",     "body mass (motors included)",             Positive,    BodyMass;
        l_b:   "m",      "body CoM height above the axle",          Positive,    BodyComHeight;
        Iyy_b: "kg m^2", "body pitch inertia about its CoM",        NonNegative, BodyInertia;
        J_m:   "kg m^2", "rotor inertia of each motor",             NonNegative, Other;
        n_g:   "1",      "gear ratio (rotor turns per wheel turn)", Positive,    Other;
        g:     "m/s^2",  "gravity",                                 Positive,    Other;
    }
    presets {
        default "nxtway-gs" => NXTWAY_GS,
    }
}

/// Preset `nxtway-gs`: the LEGO Mindstorms NXT robot of Y. Yamamoto, *NXTway-GS Model-Based
/// Design — Control of self-balancing two-wheeled robot built with LEGO Mindstorms NXT*
/// (Cybernet Systems, 2008), its parameter table: wheel `m = 0.03 kg`, `R = 0.04 m`,
/// `J_w = m R²/2`; body `M = 0.6 kg`, height `H = 0.144 m`, `L = H/2`, `J_ψ = M L²/3`; motor
/// `J_m = 1e-5 kg·m²`, `n = 1`. Yamamoto estimates `J_w`, `L` and `J_ψ` from the geometry (they
/// are not measured), and so does this preset: `I_w = 2.4e-5`, `ℓ_b = 0.072`,
/// `I^b_yy = 1.0368e-3`.
pub const NXTWAY_GS: Params = Params {
    r_w: 0.04,
    m_w: 0.03,
    I_w: 2.4e-5,
    m_b: 0.6,
    l_b: 0.072,
    Iyy_b: 1.0368e-3,
    J_m: 1e-5,
    n_g: 1.0,
    g: shapeplan_core::G,
};

shapeplan_core::system_struct! {
    /// The planar two-wheeled balancing robot, `q = [θ, φ]`.
    pub struct TwoWheeled(Params);
}

impl Mechanism<2> for TwoWheeled {
    fn gravity(&self) -> f64 {
        self.params.g
    }

    fn for_each_body<S: Scalar, F: FnMut(Body<S>)>(&self, q: &SVector<S, 2>, mut visit: F) {
        let p = &self.params;
        let (theta, phi) = (q[0], q[1]);
        // θ is measured from the body, so the wheels turn by θ + φ in the world, and rolling
        // without slip puts the axle at r_w (θ + φ).
        let wheel = theta + phi;
        let axle = Vector3::new(wheel * lit::<S>(p.r_w), S::zero(), S::zero());
        // Planar motion turns everything about y only, so only the y inertias matter.
        let about_y = |i: f64| Matrix3::from_diagonal(&Vector3::new(0.0, i, 0.0));
        // Both sides alike (the track width plays no part in pitch). The first body visited is
        // the ground reference: the conformance kit checks `world_position` against it.
        for _side in 0..2 {
            visit(Body::Rigid {
                mass: p.m_w,
                inertia: about_y(p.I_w),
                position: axle,
                rotation: rot_y(wheel),
            });
            // The rotor sits in the body (its mass is in m_b) and turns n_g θ relative to it.
            visit(Body::Rigid {
                mass: 0.0,
                inertia: about_y(p.J_m),
                position: axle,
                rotation: rot_y(phi + theta * lit::<S>(p.n_g)),
            });
        }
        let r = rot_y(phi);
        visit(Body::Rigid {
            mass: p.m_b,
            inertia: about_y(p.Iyy_b),
            position: axle + r * Vector3::new(S::zero(), S::zero(), lit(p.l_b)),
            rotation: r,
        });
    }
}

impl ShapeAcceleratedSystem<1, 1, 2> for TwoWheeled {
    type Params = Params;
    const COORDINATES: [(&'static str, &'static str); 2] = [("theta", "rad"), ("phi", "rad")];

    fn params(&self) -> &Params {
        &self.params
    }
    fn from_params(params: Params) -> Result<Self, ModelError> {
        Self::new(params)
    }
    /// Bodies are visited wheel, rotor, wheel, rotor, body.
    fn lean_body(&self) -> usize {
        4
    }
    /// The axle: `x_w = r_w (θ + φ)`.
    fn world_position(&self, qx: &SVector<f64, 1>, qs: &SVector<f64, 1>) -> SVector<f64, 1> {
        (qx + qs) * self.params.r_w
    }
    /// `θ = x_w / r_w`.
    fn position_at_rest(&self, p: &SVector<f64, 1>) -> SVector<f64, 1> {
        p / self.params.r_w
    }
    /// The NXTway-GS model's friction (Yamamoto 2008, the preset's source): `f_m = 0.0022`
    /// N·m·s/rad of viscous friction between body and each motor, so `2 f_m` on `θ` (the
    /// wheels' angle relative to the body, which the motors turn); none between wheels and
    /// floor (`f_W = 0`). docs/model.md, "Friction".
    fn friction(&self) -> [Option<Friction>; 2] {
        [
            Some(Friction {
                coulomb: 0.0,
                viscous: 2.0 * 0.0022,
                smoothing: 0.05,
            }),
            None,
        ]
    }

    /// Closed-form equations of motion (Eq. 2), generated by sympy from this body description
    /// (`src/eom.rs`): the simulator's plant and the collocation baseline run them (forward
    /// dynamics and its dual-number derivatives); the conformance kit checks them against the
    /// AD engine and the independent Lagrangian derivation.
    fn mass_and_bias<S: Scalar>(
        &self,
        q: &SVector<S, 2>,
        qd: &SVector<S, 2>,
    ) -> (SMatrix<S, 2, 2>, SVector<S, 2>) {
        eom::mass_and_bias(&self.params, q, qd)
    }
    /// `M(q)` of the closed form (`src/eom.rs`).
    fn mass_matrix<S: Scalar>(&self, q: &SVector<S, 2>) -> SMatrix<S, 2, 2> {
        eom::mass_and_bias(&self.params, q, &SVector::zeros()).0
    }
    /// `M q̈ + C q̇ + G` of the closed form (`src/eom.rs`).
    fn residual<S: Scalar>(
        &self,
        q: &SVector<S, 2>,
        qd: &SVector<S, 2>,
        qdd: &SVector<S, 2>,
    ) -> SVector<S, 2> {
        let (m, b) = eom::mass_and_bias(&self.params, q, qd);
        m * qdd + b
    }

    /// Closed form of Eq. 9 (a fast path; the conformance kit checks it against the derived Γ):
    /// the body row `(α + β cos φ + ρ n_g) θ̈ + (α + γ + ρ + 2β cos φ) φ̈ − β sin φ φ̇²
    /// − m_b g ℓ_b sin φ = 0` solved for θ̈, with `α = 2 I_w + (2 m_w + m_b) r_w²`,
    /// `β = m_b r_w ℓ_b`, `γ = I^b_yy + m_b ℓ_b²`, `ρ = 2 J_m` (docs/adding-a-system.md).
    fn gamma<S: Scalar>(
        &self,
        qs: &SVector<S, 1>,
        qsd: &SVector<S, 1>,
        qsdd: &SVector<S, 1>,
    ) -> Result<SVector<S, 1>, ModelError> {
        let p = &self.params;
        let alpha = 2.0 * p.I_w + (2.0 * p.m_w + p.m_b) * p.r_w * p.r_w;
        let beta = p.m_b * p.r_w * p.l_b;
        let gamma = p.Iyy_b + p.m_b * p.l_b * p.l_b;
        let rho = 2.0 * p.J_m;
        let (s, c) = sin_cos(qs[0]);
        // Zero only with the body below the horizontal (cos φ = −(α + ρ n_g)/β).
        let den = c * lit::<S>(beta) + lit::<S>(alpha + rho * p.n_g);
        if den.re().abs() < 1e-12 * alpha {
            return Err(singular(qs));
        }
        let num = s * (lit::<S>(p.m_b * p.g * p.l_b) + qsd[0] * qsd[0] * lit::<S>(beta))
            - qsdd[0] * (c * lit::<S>(2.0 * beta) + lit::<S>(alpha + gamma + rho));
        Ok(SVector::<S, 1>::new(num / den))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, Vector2};
    use proptest::prelude::*;
    use shapeplan_conformance::rel;
    use shapeplan_core::{ParameterSet, derived_gamma};

    shapeplan_conformance::conformance_tests!(TwoWheeled::default());

    /// A parameter set away from the preset (heavier rotors, a real gearbox), so that no term
    /// of the closed forms hides behind a small number.
    fn geared() -> Params {
        Params {
            J_m: 2e-3,
            n_g: 5.0,
            I_w: 0.01,
            ..NXTWAY_GS
        }
    }

    mod geared_conformance {
        use super::*;
        shapeplan_conformance::conformance_tests!(TwoWheeled::new(geared()).unwrap());
    }

    fn strategy() -> impl Strategy<Value = Params> {
        (
            0.02..0.3f64,
            0.01..5.0f64,
            0.0..0.1f64,
            0.1..80.0f64,
            0.02..1.0f64,
            0.0..10.0f64,
            0.0..1e-3f64,
            0.5..30.0f64,
        )
            .prop_map(|(r_w, m_w, i_w, m_b, l_b, iyy_b, j_m, n_g)| Params {
                r_w,
                m_w,
                I_w: i_w,
                m_b,
                l_b,
                Iyy_b: iyy_b,
                J_m: j_m,
                n_g,
                g: 9.81,
            })
    }

    proptest! {
        /// K⁰_qs by AD through the body descriptions equals the hand derivation
        /// `m_b g ℓ_b / (α + β + ρ n_g)` (docs/adding-a-system.md), for any parameters.
        #[test]
        fn k0_closed_form(p in strategy()) {
            let sys = TwoWheeled::new(p.clone()).unwrap();
            let alpha = 2.0 * p.I_w + (2.0 * p.m_w + p.m_b) * p.r_w * p.r_w;
            let beta = p.m_b * p.r_w * p.l_b;
            let want = p.m_b * p.g * p.l_b / (alpha + beta + 2.0 * p.J_m * p.n_g);
            let k0 = sys.k0_qs().unwrap()[(0, 0)];
            prop_assert!(rel(k0, want) < 1e-12, "K⁰ {} vs closed form {}", k0, want);
            // The same slope from the Γ the engine derives (not the fast path), by differences.
            let (h, z) = (1e-6, SVector::<f64, 1>::zeros());
            let e = SVector::<f64, 1>::new(h);
            let up = derived_gamma(&sys, &e, &z, &z).unwrap()[0];
            let down = derived_gamma(&sys, &-e, &z, &z).unwrap()[0];
            let fd = (up - down) / (2.0 * h);
            prop_assert!(rel(fd, want) < 1e-7, "derived Γ' slope {} vs {}", fd, want);
        }
    }

    proptest! {
        /// `M`, `C q̇`, `G` equal the hand-derived Lagrangian of the docs: `T = ½ α ψ̇² +
        /// β cos φ ψ̇ φ̇ + ½ γ φ̇² + ½ ρ (n_g θ̇ + φ̇)²` with `ψ = θ + φ`, `V = m_b g ℓ_b cos φ`.
        #[test]
        fn equations_of_motion_closed_form(p in strategy(), theta in -20.0..20.0f64, phi in -0.8..0.8f64,
                                           td in -3.0..3.0f64, phid in -3.0..3.0f64) {
            let sys = TwoWheeled::new(p.clone()).unwrap();
            let alpha = 2.0 * p.I_w + (2.0 * p.m_w + p.m_b) * p.r_w * p.r_w;
            let beta = p.m_b * p.r_w * p.l_b;
            let gamma = p.Iyy_b + p.m_b * p.l_b * p.l_b;
            let (rho, n) = (2.0 * p.J_m, p.n_g);
            let (s, c) = phi.sin_cos();
            let q = Vector2::new(theta, phi);
            let qd = Vector2::new(td, phid);
            let m12 = alpha + beta * c + rho * n;
            let m22 = alpha + 2.0 * beta * c + gamma + rho;
            let m = Matrix2::new(alpha + rho * n * n, m12, m12, m22);
            prop_assert!((sys.mass_matrix(&q) - m).abs().max() < 1e-12 * m.abs().max());
            let cq = Vector2::new(-beta * s * phid * phid, -beta * s * phid * phid);
            prop_assert!((sys.coriolis(&q, &qd) - cq).abs().max() < 1e-11 * (1.0 + cq.abs().max()));
            let g = Vector2::new(0.0, -p.m_b * p.g * p.l_b * s);
            prop_assert!((sys.gravity_forces(&q) - g).abs().max() < 1e-11 * (1.0 + g.abs().max()));
        }
    }

    /// An independent, published derivation: Yamamoto's NXTway-GS model (the preset's source)
    /// in its own coordinates `(θ_Y, ψ)`, the wheel angle from the world vertical and the body
    /// pitch, with inertia matrix
    /// `E = [[(2m + M)R² + 2J_w, M L R cos ψ], [M L R cos ψ, M L² + J_ψ]]`
    /// (the motor terms aside: Yamamoto's rotor turns by `n (θ_Y − ψ)` in the world, ignoring
    /// the body's own rotation, so we compare with `J_m = 0`). Our `θ = θ_Y − ψ`, so
    /// `q = T q_Y` with `T = [[1, −1], [0, 1]]` and `E = Tᵀ M T`, `G_Y = Tᵀ G`.
    #[test]
    fn yamamoto_model_without_rotors() {
        let p = Params {
            J_m: 0.0,
            ..NXTWAY_GS
        };
        let sys = TwoWheeled::new(p.clone()).unwrap();
        let (m, r, l) = (p.m_w, p.r_w, p.l_b);
        let t = Matrix2::new(1.0, -1.0, 0.0, 1.0);
        for psi in [-0.3, 0.0, 0.2, 0.6] {
            let q = Vector2::new(1.7, psi);
            let e = Matrix2::new(
                (2.0 * m + p.m_b) * r * r + 2.0 * p.I_w,
                p.m_b * l * r * f64::cos(psi),
                p.m_b * l * r * f64::cos(psi),
                p.m_b * l * l + p.Iyy_b,
            );
            let ours = t.transpose() * sys.mass_matrix(&q) * t;
            assert!((ours - e).abs().max() < 1e-15, "ψ = {psi}: {ours} vs {e}");
            let g = t.transpose() * sys.gravity_forces(&q);
            let want = Vector2::new(0.0, -p.m_b * p.g * l * f64::sin(psi));
            assert!((g - want).abs().max() < 1e-14, "ψ = {psi}: {g} vs {want}");
        }
    }

    #[test]
    fn preset_and_bad_parameters() {
        let p = Params::preset("nxtway-gs").unwrap();
        assert_eq!(p, NXTWAY_GS);
        assert_eq!(TwoWheeled::default().params(), &p);
        assert_eq!((p.r_w, p.m_b, p.l_b, p.n_g), (0.04, 0.6, 0.072, 1.0));
        // The values Yamamoto derives from the geometry.
        assert!(rel(p.I_w, p.m_w * p.r_w * p.r_w / 2.0) < 1e-12);
        assert!(rel(p.l_b, 0.144 / 2.0) < 1e-12);
        assert!(rel(p.Iyy_b, p.m_b * p.l_b * p.l_b / 3.0) < 1e-12);
        assert!(matches!(
            Params::preset("segway"),
            Err(ModelError::UnknownPreset { .. })
        ));
        let mut q = p.clone();
        assert!(matches!(
            q.set("n_g", 0.0),
            Err(ModelError::InvalidParameter { .. })
        ));
        assert!(matches!(
            q.set("J_m", f64::INFINITY),
            Err(ModelError::NonFinite { .. })
        ));
        assert!(matches!(
            q.set("m_c", 1.0),
            Err(ModelError::UnknownParameter { .. })
        ));
        q.m_b = -1.0;
        assert!(matches!(
            TwoWheeled::new(q),
            Err(ModelError::InvalidParameter { .. })
        ));
    }

    #[test]
    fn gamma_singular_with_the_body_below_the_axle() {
        // β = m_b r_w ℓ_b exceeds α + ρ n_g for the preset, so den vanishes at some φ > π/2.
        let p = NXTWAY_GS;
        let alpha = 2.0 * p.I_w + (2.0 * p.m_w + p.m_b) * p.r_w * p.r_w;
        let beta = p.m_b * p.r_w * p.l_b;
        let phi = f64::acos(-(alpha + 2.0 * p.J_m * p.n_g) / beta);
        let sys = TwoWheeled::default();
        let z = SVector::<f64, 1>::zeros();
        assert!(matches!(
            sys.gamma(&SVector::<f64, 1>::new(phi), &z, &z),
            Err(ModelError::SingularMsux { .. })
        ));
    }
}
