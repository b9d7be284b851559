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

use nalgebra::{Matrix3, SVector, Vector3};
use shapeplan_core::paper::specs::*;
use shapeplan_core::{
    Body, Coordinate, Mechanism, ModelError, ParamSpec, ParameterSet, Role, Scalar,
    ShapeAcceleratedSystem, ShapeSet, lit, paper, rot_x, rot_y,
};

/// 3D ballbot parameters: the ball and body rows of Table I, and gravity.
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    /// Ball and body.
    pub body: paper::BallbotBody,
    /// Gravity, m/s².
    pub g: f64,
}

impl ParameterSet for Params {
    const SYSTEM: &'static str = "ballbot";
    const SPECS: &'static [ParamSpec] = &[R_W, M_W, I_W, M_B, L_B, IXX_B, IYY_B, IZZ_B, G];
    const PRESETS: &'static [&'static str] = paper::BALLBOT_PRESETS;
    const DEFAULT_PRESET: &'static str = "ijrr2014";

    fn preset(name: &str) -> Result<Self, ModelError> {
        let body = paper::ballbot_body(name).ok_or_else(|| Self::unknown_preset(name))?;
        Ok(Self { body, g: paper::G })
    }
    fn slot(&mut self, name: &str) -> Option<&mut f64> {
        match name {
            "g" => Some(&mut self.g),
            _ => self.body.slot(name),
        }
    }
}

/// The 3D ballbot, `q = [θx, θy, φx, φy]`.
#[derive(Clone, Debug)]
pub struct Ballbot {
    params: Params,
}

impl Default for Ballbot {
    /// Preset `ijrr2014`.
    fn default() -> Self {
        Self {
            params: Params::default_preset(),
        }
    }
}

impl Ballbot {
    /// A ballbot with validated parameters.
    pub fn new(params: Params) -> Result<Self, ModelError> {
        params.validate()?;
        Ok(Self { params })
    }
}

impl Mechanism<4> for Ballbot {
    fn gravity(&self) -> f64 {
        self.params.g
    }

    fn for_each_body<S: Scalar, F: FnMut(Body<S>)>(&self, q: &SVector<S, 4>, mut visit: F) {
        let p = &self.params.body;
        let (tx, ty, px, py) = (q[0], q[1], q[2], q[3]);
        let r = lit::<S>(p.r_w);
        let center = Vector3::new((tx + py) * r, (ty - px) * r, S::zero());
        visit(Body::RollingBall {
            mass: p.m_w,
            inertia: p.i_w,
            radius: p.r_w,
            center,
        });
        let rb = rot_y(py) * rot_x(px);
        visit(Body::Rigid {
            mass: p.m_b,
            inertia: Matrix3::from_diagonal(&Vector3::new(p.ixx_b, p.iyy_b, p.izz_b)),
            position: center + rb * Vector3::new(S::zero(), S::zero(), lit(p.l_b)),
            rotation: rb,
        });
    }
}

impl ShapeAcceleratedSystem<2, 2, 4> for Ballbot {
    type Params = Params;

    fn name(&self) -> &'static str {
        "ballbot"
    }
    fn coordinates(&self) -> [Coordinate; 4] {
        [
            Coordinate {
                name: "theta_x",
                unit: "rad",
                role: Role::Position,
            },
            Coordinate {
                name: "theta_y",
                unit: "rad",
                role: Role::Position,
            },
            Coordinate {
                name: "phi_x",
                unit: "rad",
                role: Role::UnactuatedShape,
            },
            Coordinate {
                name: "phi_y",
                unit: "rad",
                role: Role::UnactuatedShape,
            },
        ]
    }
    fn shape_sets(&self) -> &'static [ShapeSet] {
        &[ShapeSet {
            name: "body",
            indices: &[0, 1],
            actuated: false,
        }]
    }
    fn params(&self) -> &Params {
        &self.params
    }
    /// `x_w = r_w (θx + φy)`, `y_w = r_w (θy − φx)` (Fig. 3).
    fn world_position(&self, qx: &SVector<f64, 2>, qs: &SVector<f64, 2>) -> SVector<f64, 2> {
        SVector::<f64, 2>::new(qx[0] + qs[1], qx[1] - qs[0]) * self.params.body.r_w
    }
    /// `θ = x_w / r_w`.
    fn position_at_rest(&self, p: &SVector<f64, 2>) -> SVector<f64, 2> {
        p / self.params.body.r_w
    }
}

/// `(η1, η2, η3)` of Eqs. 21–23: `η1 = I_w + (m_b + m_w) r_w²`, `η2 = m_b ℓ_b r_w`,
/// `η3 = m_b g ℓ_b`.
pub fn etas(p: &Params) -> (f64, f64, f64) {
    let b = &p.body;
    (
        b.i_w + (b.m_b + b.m_w) * b.r_w * b.r_w,
        b.m_b * b.l_b * b.r_w,
        b.m_b * p.g * b.l_b,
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
