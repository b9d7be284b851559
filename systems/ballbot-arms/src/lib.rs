//! # shapeplan-ballbot-arms
//!
//! The 3D ballbot with two 2-DOF arms (Sec. III-C, Fig. 3, Table I):
//! `q = [θx, θy, α_lx, α_ly, α_rx, α_ry, φx, φy]`, so `q_s = [α^l, α^r, φ]` in the column
//! order of Eq. 26. Ball and body as in `shapeplan-ballbot`. The left arm's joint is at
//! `(0, +d^y_a, d^z_a)`, the right's at `(0, −d^y_a, d^z_a)`, in the body frame from the ball
//! centre; arm frame `R_b·Ry(α_y)·Rx(α_x)`; massless link with the arm mass `m_a` a point at
//! `joint + R_arm·[0, 0, −ℓ_a]` (hanging down at α = 0) carrying the Table I arm inertias in
//! the arm frame. So `α_y > 0` swings the hand backwards, and "arm raised forward 90°" is
//! `α_y = −π/2`.
//!
//! ```
//! use shapeplan_ballbot_arms::BallbotArms;
//! use shapeplan_core::{Contributions, ShapeAcceleratedSystem};
//!
//! let sys = BallbotArms::default(); // Table I
//! let k0 = sys.k0_qs().unwrap();    // 2 × 6, Eq. 26
//! assert_eq!(k0.shape(), (2, 6));
//! // Equal shares of body, left arm and right arm (Eqs. 27–30):
//! let c = Contributions::parse("body=0.3333333333333333,left-arm=0.3333333333333333,right-arm=0.3333333333333334").unwrap();
//! let kx = sys.k0_qx(&c).unwrap();  // 6 × 2, Eq. 24
//! assert!((k0 * kx - nalgebra::Matrix2::identity()).abs().max() < 1e-12);
//! ```

#![warn(missing_docs)]

mod eom;
mod fast;

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};
use shapeplan_core::{
    Body, Friction, Mechanism, ModelError, Scalar, ShapeAcceleratedSystem, ShapeSet, lit,
    moved_shapes, rot_x, rot_y,
};

shapeplan_core::parameters! {
    /// Parameters of the ballbot with arms (Table I) and gravity. The ball and body rows are
    /// the 3D ballbot's (`shapeplan_ballbot::Params`), declared there, and so are the values of
    /// the presets; the arm rows are this crate's own. The arms are not the body: their
    /// parameters are `Other` for generic perturbations.
    pub struct Params for "ballbot-arms" {
        ..shapeplan_ballbot::Params { r_w, m_w, I_w, m_b, l_b, Ixx_b, Iyy_b, Izz_b }
        m_a:   "kg",     "arm mass (each arm)",                    Positive,    Other;
        l_a:   "m",      "arm length",                             Positive,    Other;
        d_ay:  "m",      "arm joint offset along body y",          NonNegative, Other;
        d_az:  "m",      "arm joint height above the ball centre", Positive,    Other;
        Ixx_a: "kg m^2", "arm roll inertia about its CoM",         NonNegative, Other;
        Iyy_a: "kg m^2", "arm pitch inertia about its CoM",        NonNegative, Other;
        Izz_a: "kg m^2", "arm yaw inertia about its CoM",          NonNegative, Other;
        g:     "m/s^2",  "gravity",                                Positive,    Other;
    }
    presets {
        default "ijrr2013" => with_arms(shapeplan_ballbot::IJRR2013),
        "ijrr2014" => with_arms(shapeplan_ballbot::IJRR2014),
    }
}

/// A ballbot preset (`shapeplan_ballbot::IJRR2013`: Table I; `IJRR2014`: that paper's ball and
/// body, whose robot had no arms) with the two arms of Table I: `m_a` 1 kg, `ℓ_a` 0.55 m,
/// joints at `d^y_a` 0.18415 m, `d^z_a` 1.3 m, inertias 0.0016, 0.0016, 0.0010 kg·m².
pub const fn with_arms(b: shapeplan_ballbot::Params) -> Params {
    Params {
        r_w: b.r_w,
        m_w: b.m_w,
        I_w: b.I_w,
        m_b: b.m_b,
        l_b: b.l_b,
        Ixx_b: b.Ixx_b,
        Iyy_b: b.Iyy_b,
        Izz_b: b.Izz_b,
        m_a: 1.0,
        l_a: 0.55,
        d_ay: 0.18415,
        d_az: 1.3,
        Ixx_a: 0.0016,
        Iyy_a: 0.0016,
        Izz_a: 0.0010,
        g: b.g,
    }
}

shapeplan_core::system_struct! {
    /// The ballbot with two 2-DOF arms, `q = [θx, θy, α_lx, α_ly, α_rx, α_ry, φx, φy]`.
    pub struct BallbotArms(Params);
}

impl Mechanism<8> for BallbotArms {
    fn gravity(&self) -> f64 {
        self.params.g
    }

    fn for_each_body<S: Scalar, F: FnMut(Body<S>)>(&self, q: &SVector<S, 8>, mut visit: F) {
        let p = &self.params;
        let (tx, ty, px, py) = (q[0], q[1], q[6], q[7]);
        let r = lit::<S>(p.r_w);
        let center = Vector3::new((tx + py) * r, (ty - px) * r, S::zero());
        visit(Body::RollingBall {
            mass: p.m_w,
            inertia: p.I_w,
            radius: p.r_w,
            center,
        });
        let rb = rot_y(py) * rot_x(px);
        let z = S::zero();
        visit(Body::Rigid {
            mass: p.m_b,
            inertia: Matrix3::from_diagonal(&Vector3::new(p.Ixx_b, p.Iyy_b, p.Izz_b)),
            position: center + rb * Vector3::new(z, z, lit(p.l_b)),
            rotation: rb,
        });
        let arm_inertia = Matrix3::from_diagonal(&Vector3::new(p.Ixx_a, p.Iyy_a, p.Izz_a));
        // Left arm (α_lx, α_ly) at +d_ay, right arm (α_rx, α_ry) at −d_ay.
        for (side, ax, ay) in [(1.0, q[2], q[3]), (-1.0, q[4], q[5])] {
            let joint = center + rb * Vector3::new(z, lit(side * p.d_ay), lit(p.d_az));
            let ra = rb * rot_y(ay) * rot_x(ax);
            visit(Body::Rigid {
                mass: p.m_a,
                inertia: arm_inertia,
                position: joint + ra * Vector3::new(z, z, lit(-p.l_a)),
                rotation: ra,
            });
        }
    }
}

impl ShapeAcceleratedSystem<2, 6, 8> for BallbotArms {
    type Params = Params;
    const COORDINATES: [(&'static str, &'static str); 8] = [
        ("theta_x", "rad"),
        ("theta_y", "rad"),
        ("alpha_lx", "rad"),
        ("alpha_ly", "rad"),
        ("alpha_rx", "rad"),
        ("alpha_ry", "rad"),
        ("phi_x", "rad"),
        ("phi_y", "rad"),
    ];

    fn shape_sets(&self) -> &'static [ShapeSet] {
        &[
            ShapeSet {
                name: "left-arm",
                indices: &[0, 1],
                actuated: true,
            },
            ShapeSet {
                name: "right-arm",
                indices: &[2, 3],
                actuated: true,
            },
            ShapeSet {
                name: "body",
                indices: &[4, 5],
                actuated: false,
            },
        ]
    }
    /// Both arms' four joints: they track their plans by computed torque and share the
    /// compensation through the slower arm loop (docs/simulation.md), as on the CMU ballbot.
    fn arm_shapes(&self) -> &'static [usize] {
        &[0, 1, 2, 3]
    }
    fn params(&self) -> &Params {
        &self.params
    }
    fn from_params(params: Params) -> Result<Self, ModelError> {
        Self::new(params)
    }
    /// `x_w = r_w (θx + φy)`, `y_w = r_w (θy − φx)` (Fig. 3); the arms do not move the ball.
    fn world_position(&self, qx: &SVector<f64, 2>, qs: &SVector<f64, 6>) -> SVector<f64, 2> {
        SVector::<f64, 2>::new(qx[0] + qs[5], qx[1] - qs[4]) * self.params.r_w
    }
    /// `θ = x_w / r_w`.
    fn position_at_rest(&self, p: &SVector<f64, 2>) -> SVector<f64, 2> {
        p / self.params.r_w
    }
    /// The CMU ballbot's ball-drive friction ([`shapeplan_ballbot::CMU_FRICTION`]) on `θx` and
    /// `θy`; none on the arm joints (not published).
    fn friction(&self) -> [Option<Friction>; 8] {
        let f = Some(shapeplan_ballbot::CMU_FRICTION);
        [f, f, None, None, None, None, None, None]
    }

    /// Closed-form equations of motion (Eq. 2), generated by sympy from this body description
    /// (`src/eom.rs`): the simulator's plant and the collocation baseline run them (forward
    /// dynamics and its dual-number derivatives); the conformance kit checks them against the
    /// AD engine and the independent Lagrangian derivation.
    fn mass_and_bias<S: Scalar>(
        &self,
        q: &SVector<S, 8>,
        qd: &SVector<S, 8>,
    ) -> (SMatrix<S, 8, 8>, SVector<S, 8>) {
        eom::mass_and_bias(&self.params, q, qd)
    }
    /// `M(q)` of the closed form (`src/eom.rs`).
    fn mass_matrix<S: Scalar>(&self, q: &SVector<S, 8>) -> SMatrix<S, 8, 8> {
        eom::mass_and_bias(&self.params, q, &SVector::zeros()).0
    }
    /// `M q̈ + C q̇ + G` of the closed form (`src/eom.rs`).
    fn residual<S: Scalar>(
        &self,
        q: &SVector<S, 8>,
        qd: &SVector<S, 8>,
        qdd: &SVector<S, 8>,
    ) -> SVector<S, 8> {
        let (m, b) = eom::mass_and_bias(&self.params, q, qd);
        m * qdd + b
    }

    /// Closed-form Γ (Eq. 9), generated by sympy from this body description (`src/fast.rs`); a
    /// fast path that the conformance kit checks against the derived Γ.
    fn gamma<S: Scalar>(
        &self,
        qs: &SVector<S, 6>,
        qsd: &SVector<S, 6>,
        qsdd: &SVector<S, 6>,
    ) -> Result<SVector<S, 2>, ModelError> {
        fast::gamma(&self.params, qs, qsd, qsdd)
    }

    /// Γ's closed-form Jacobian, generated with Γ (`src/fast.rs`), once per call, then applied
    /// to each direction: the planner's Jacobian pass without one dual pass per direction
    /// (docs/benchmarks.md, "The Γ-Jacobian pass"). Only the body's two columns when no
    /// direction moves an arm (the planner's default, body-only contributions). Checked
    /// against AD by the conformance kit.
    fn gamma_directional(
        &self,
        x: &[SVector<f64, 6>; 3],
        directions: &[[SVector<f64, 6>; 3]],
        out: &mut [SVector<f64, 2>],
    ) -> Result<SVector<f64, 2>, ModelError> {
        let body_only = !moved_shapes(directions)[..4].contains(&true);
        let jac = fast::gamma_jacobian(&self.params, &x[0], &x[1], &x[2], body_only)?;
        Ok(jac.along_each(directions, out))
    }
}

/// `(χ1, χ2, χ3)` of Eq. 26.
pub fn chis(p: &Params) -> (f64, f64, f64) {
    let (g, h) = (p.g, p.d_az - p.l_a);
    (
        p.m_a * g * p.l_a,
        p.m_b * g * p.l_b + 2.0 * p.m_a * g * h,
        p.I_w
            + (2.0 * p.m_a + p.m_b + p.m_w) * p.r_w * p.r_w
            + p.m_b * p.l_b * p.r_w
            + 2.0 * p.m_a * h * p.r_w,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, SMatrix};
    use shapeplan_conformance::rel;
    use shapeplan_core::{Contributions, ParameterSet};

    shapeplan_conformance::conformance_tests!(BallbotArms::default());

    #[test]
    fn presets_are_the_ballbot_s_with_table_i_arms() {
        for (name, body) in [
            ("ijrr2013", shapeplan_ballbot::IJRR2013),
            ("ijrr2014", shapeplan_ballbot::IJRR2014),
        ] {
            let p = Params::preset(name).unwrap();
            let ball_and_body = [p.r_w, p.m_w, p.I_w, p.m_b, p.l_b, p.Ixx_b, p.Iyy_b, p.Izz_b];
            let want = [
                body.r_w, body.m_w, body.I_w, body.m_b, body.l_b, body.Ixx_b, body.Iyy_b,
                body.Izz_b,
            ];
            assert_eq!(ball_and_body, want, "{name}");
            assert_eq!((p.m_a, p.l_a, p.d_ay, p.d_az), (1.0, 0.55, 0.18415, 1.3));
        }
        assert_eq!(
            BallbotArms::default().params(),
            &with_arms(shapeplan_ballbot::IJRR2013)
        );
    }

    #[test]
    fn k0_qs_is_eq26_entry_by_entry() {
        for preset in ["ijrr2013", "ijrr2014"] {
            let sys = BallbotArms::new(Params::preset(preset).unwrap()).unwrap();
            let (c1, c2, c3) = chis(sys.params());
            #[rustfmt::skip]
            let want = [
                [0.0, -c1, 0.0, -c1, 0.0, c2],
                [c1, 0.0, c1, 0.0, -c2, 0.0],
            ];
            let k0 = sys.k0_qs().unwrap();
            for (r, row) in want.iter().enumerate() {
                for (c, w) in row.iter().enumerate() {
                    let w = w / c3;
                    if w == 0.0 {
                        assert!(k0[(r, c)].abs() < 1e-15, "[{r},{c}] {k0}");
                    } else {
                        assert!(
                            rel(k0[(r, c)], w) < 1e-9,
                            "[{r},{c}]: {} vs {w}",
                            k0[(r, c)]
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn weight_matrix_is_eqs_28_to_30() {
        let sys = BallbotArms::default();
        let (c1, c2, c3) = chis(sys.params());
        let (cl, cr, cb) = (0.2, 0.3, 0.5);
        let c = Contributions::new([("left-arm", cl), ("right-arm", cr), ("body", cb)]);
        let w = sys.weight_matrix(&c).unwrap();
        let diag = [
            c3 / c1 * f64::sqrt(cl),
            c3 / c1 * f64::sqrt(cl),
            c3 / c1 * f64::sqrt(cr),
            c3 / c1 * f64::sqrt(cr),
            c3 / c2 * f64::sqrt(cb),
            c3 / c2 * f64::sqrt(cb),
        ];
        for i in 0..6 {
            for j in 0..6 {
                if i == j {
                    assert!(
                        rel(w[(i, j)], diag[i]) < 1e-9,
                        "W[{i}] {} vs {}",
                        w[(i, j)],
                        diag[i]
                    );
                } else {
                    assert_eq!(w[(i, j)], 0.0);
                }
            }
        }
    }

    #[test]
    fn pure_body_and_pure_arm_contributions() {
        let sys = BallbotArms::default();
        let k0 = sys.k0_qs().unwrap();
        let body = sys.k0_qx(&Contributions::body_only()).unwrap();
        // Body only: arm rows are zero, body rows are the 3D ballbot's Eq. 23 with χ's.
        for r in 0..4 {
            assert_eq!(body.row(r).abs().max(), 0.0);
        }
        let (_, c2, c3) = chis(sys.params());
        assert!(rel(body[(4, 1)], -c3 / c2) < 1e-9 && rel(body[(5, 0)], c3 / c2) < 1e-9);
        let left = sys.k0_qx(&Contributions::new([("left-arm", 1.0)])).unwrap();
        for r in 2..6 {
            assert_eq!(left.row(r).abs().max(), 0.0);
        }
        assert!((k0 * left - Matrix2::identity()).abs().max() < 1e-12);
    }

    #[test]
    fn arm_sign_conventions() {
        // Raising the left arm forward (α_ly < 0) moves the arm mass to +x: the CoM shifts
        // forward and, held still, the robot accelerates forward (+θx), as Eq. 26's −χ1 says.
        let sys = BallbotArms::default();
        let mut qs = SVector::<f64, 6>::zeros();
        qs[1] = -0.3;
        let a = sys.gamma_static(&qs).unwrap();
        assert!(a[0] > 0.0 && a[1].abs() < 1e-3 * a[0], "{a}");
    }

    #[test]
    fn contributions_rejected() {
        let sys = BallbotArms::default();
        let bad = [
            ("body=0.5,left-arm=0.6", "sum"),
            ("body=1.2,left-arm=-0.2", "negative"),
            ("torso=1", "unknown"),
            ("body=0.5,body=0.5", "duplicate"),
            ("body=NaN", "finite"),
        ];
        for (text, why) in bad {
            let c = Contributions::parse(text).unwrap();
            let e = sys.k0_qx(&c).unwrap_err();
            let ok = matches!(
                (&e, why),
                (ModelError::ContributionSum { .. }, "sum")
                    | (ModelError::NegativeContribution { .. }, "negative")
                    | (ModelError::UnknownShapeSet { .. }, "unknown")
                    | (ModelError::DuplicateShapeSet { .. }, "duplicate")
                    | (ModelError::NonFinite { .. }, "finite")
            );
            assert!(ok, "{text}: {e}");
        }
    }

    /// `fast::gamma_jacobian` against `Dual64` AD of the derived Γ at random states (including
    /// large angles and rates), column by column, relative to each column's size; and its
    /// body-only variant equal to AD in the body's columns and zero in the arms'.
    #[test]
    fn closed_form_jacobian_is_ad_of_the_derived_gamma() {
        use num_dual::Dual64;
        use proptest::prelude::*;
        use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
        use shapeplan_core::derived_gamma;
        let sys = BallbotArms::default();
        let mut runner = TestRunner::new_with_rng(
            Config {
                cases: 64,
                failure_persistence: None,
                ..Config::default()
            },
            TestRng::deterministic_rng(RngAlgorithm::ChaCha),
        );
        let v = |r: f64| proptest::array::uniform6(-r..r).prop_map(SVector::<f64, 6>::from);
        let strat = (v(1.2), v(3.0), v(10.0));
        let worst = std::cell::Cell::new(0.0f64);
        runner
            .run(&strat, |(q, qd, qdd)| {
                let all = fast::gamma_jacobian(&sys.params, &q, &qd, &qdd, false).unwrap();
                let body = fast::gamma_jacobian(&sys.params, &q, &qd, &qdd, true).unwrap();
                let g = derived_gamma(&sys, &q, &qd, &qdd).unwrap();
                let err = (all.value - g).abs().max() / g.abs().max().max(1e-300);
                prop_assert!(err < 1e-10, "Γ {} vs {g}", all.value);
                let err = (body.value - g).abs().max() / g.abs().max().max(1e-300);
                prop_assert!(err < 1e-10, "Γ (body only) {} vs {g}", body.value);
                for (o, m) in [all.d_qs, all.d_qsd, all.d_qsdd].iter().enumerate() {
                    let ad =
                        SMatrix::<f64, 2, 6>::from_columns(&std::array::from_fn::<_, 6, _>(|j| {
                            let seed = |w: usize, x: &SVector<f64, 6>| {
                                SVector::<Dual64, 6>::from_fn(|r, _| {
                                    Dual64::new(x[r], f64::from(w == o && r == j))
                                })
                            };
                            derived_gamma(&sys, &seed(0, &q), &seed(1, &qd), &seed(2, &qdd))
                                .unwrap()
                                .map(|x| x.eps)
                        }));
                    // Relative to the column, or to the block where a column is (about) zero.
                    let block = ad.abs().max();
                    for j in 0..6 {
                        let (col, want_col) = (m.column(j), ad.column(j));
                        let scale = want_col.abs().max().max(1e-6 * block).max(1e-300);
                        let err = (col - want_col).abs().max() / scale;
                        worst.set(worst.get().max(err));
                        prop_assert!(err < 1e-9, "order {o} column {j}: {col} vs AD {want_col}");
                        let part = [body.d_qs, body.d_qsd, body.d_qsdd][o]
                            .column(j)
                            .into_owned();
                        if j >= 4 {
                            let err = (part - want_col).abs().max() / scale;
                            worst.set(worst.get().max(err));
                            prop_assert!(err < 1e-9, "body only, {o}/{j}: {part} vs {want_col}");
                        } else {
                            prop_assert_eq!(part, SVector::<f64, 2>::zeros());
                        }
                    }
                }
                Ok(())
            })
            .unwrap();
        eprintln!("worst relative column error {:.1e}", worst.get());
    }
}
