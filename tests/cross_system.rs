//! Checks that relate two system crates.

use nalgebra::{SVector, Vector2, Vector4};
use proptest::prelude::*;
use shapeplan_ballbot::{Ballbot, Params as BallbotParams};
use shapeplan_core::{ParameterSet, ShapeAcceleratedSystem};
use shapeplan_planar_ballbot::{Params as PlanarParams, PlanarBallbot};
use shapeplan_two_wheeled::{Params as TwoWheeledParams, TwoWheeled};

fn pair(preset: &str) -> (Ballbot, PlanarBallbot) {
    (
        Ballbot::new(BallbotParams::preset(preset).unwrap()).unwrap(),
        PlanarBallbot::new(PlanarParams::preset(preset).unwrap()).unwrap(),
    )
}

proptest! {
    /// With φx = 0 (and no sideways motion) the 3D ballbot's (θx, φy) dynamics are the planar
    /// ballbot's: M, C q̇, G and Γ agree.
    #[test]
    fn ballbot_3d_at_zero_roll_is_planar(theta in -10.0..10.0f64, phi in -0.6..0.6f64,
                                         td in -2.0..2.0f64, pd in -2.0..2.0f64, pdd in -3.0..3.0f64,
                                         preset in prop::sample::select(vec!["ijrr2013", "ijrr2014"])) {
        let (b3, b2) = pair(preset);
        let q3 = Vector4::new(theta, 0.0, 0.0, phi);
        let qd3 = Vector4::new(td, 0.0, 0.0, pd);
        let q2 = Vector2::new(theta, phi);
        let qd2 = Vector2::new(td, pd);
        let idx = [0, 3];
        let (m3, m2) = (b3.mass_matrix(&q3), b2.mass_matrix(&q2));
        let (c3, c2) = (b3.coriolis(&q3, &qd3), b2.coriolis(&q2, &qd2));
        let (g3, g2) = (b3.gravity_forces(&q3), b2.gravity_forces(&q2));
        for (i, &a) in idx.iter().enumerate() {
            for (j, &b) in idx.iter().enumerate() {
                prop_assert!((m3[(a, b)] - m2[(i, j)]).abs() < 1e-12 * m2.abs().max());
            }
            prop_assert!((c3[a] - c2[i]).abs() < 1e-11);
            prop_assert!((g3[a] - g2[i]).abs() < 1e-11);
        }
        let gamma3 = b3.gamma(&Vector2::new(0.0, phi), &Vector2::new(0.0, pd), &Vector2::new(0.0, pdd)).unwrap();
        let gamma2 = b2.gamma(&SVector::<f64, 1>::new(phi), &SVector::<f64, 1>::new(pd), &SVector::<f64, 1>::new(pdd)).unwrap();
        prop_assert!((gamma3[0] - gamma2[0]).abs() < 1e-12 * gamma2[0].abs().max(1.0));
        prop_assert!(gamma3[1].abs() < 1e-12, "no sideways acceleration: {}", gamma3[1]);
    }
}

#[test]
fn planar_k0_is_the_3d_pitch_entry() {
    for preset in ["ijrr2013", "ijrr2014"] {
        let (b3, b2) = pair(preset);
        let k3 = b3.k0_qs().unwrap();
        let k2 = b2.k0_qs().unwrap();
        assert!((k3[(0, 1)] - k2[(0, 0)]).abs() < 1e-12 * k2[(0, 0)]);
    }
}

/// A planar ballbot whose ball has the mass and axle inertia of the two wheels together, and
/// a two-wheeled robot without rotor inertia: in the plane a rolling wheel is a rolling ball
/// (`Body::Rigid` turning by θ + φ versus `Body::RollingBall`), so the two must agree.
fn wheels_as_a_ball(preset: &str) -> (PlanarBallbot, TwoWheeled) {
    let ball = PlanarParams::preset(preset).unwrap();
    let wheels = TwoWheeledParams {
        r_w: ball.r_w,
        m_w: ball.m_w / 2.0,
        I_w: ball.I_w / 2.0,
        m_b: ball.m_b,
        l_b: ball.l_b,
        Iyy_b: ball.Iyy_b,
        J_m: 0.0,
        n_g: 1.0,
        g: ball.g,
    };
    (
        PlanarBallbot::new(ball).unwrap(),
        TwoWheeled::new(wheels).unwrap(),
    )
}

proptest! {
    #[test]
    fn two_wheeled_without_rotors_is_the_planar_ballbot(theta in -10.0..10.0f64, phi in -0.6..0.6f64,
                                                        td in -2.0..2.0f64, pd in -2.0..2.0f64, pdd in -3.0..3.0f64,
                                                        preset in prop::sample::select(vec!["ijrr2013", "ijrr2014"])) {
        let (ball, wheels) = wheels_as_a_ball(preset);
        let q = Vector2::new(theta, phi);
        let qd = Vector2::new(td, pd);
        let (mb, mw) = (ball.mass_matrix(&q), wheels.mass_matrix(&q));
        prop_assert!((mb - mw).abs().max() < 1e-12 * mb.abs().max(), "{} vs {}", mb, mw);
        prop_assert!((ball.coriolis(&q, &qd) - wheels.coriolis(&q, &qd)).abs().max() < 1e-11);
        prop_assert!((ball.gravity_forces(&q) - wheels.gravity_forces(&q)).abs().max() < 1e-11);
        let s = |x: f64| SVector::<f64, 1>::new(x);
        let gb = ball.gamma(&s(phi), &s(pd), &s(pdd)).unwrap()[0];
        let gw = wheels.gamma(&s(phi), &s(pd), &s(pdd)).unwrap()[0];
        prop_assert!((gb - gw).abs() < 1e-12 * gb.abs().max(1.0), "Γ {} vs {}", gb, gw);
        let (xb, xw) = (ball.world_position(&s(theta), &s(phi)), wheels.world_position(&s(theta), &s(phi)));
        prop_assert_eq!(xb, xw);
    }
}

#[test]
fn two_wheeled_without_rotors_has_the_planar_ballbot_k0() {
    for preset in ["ijrr2013", "ijrr2014"] {
        let (ball, wheels) = wheels_as_a_ball(preset);
        let (kb, kw) = (
            ball.k0_qs().unwrap()[(0, 0)],
            wheels.k0_qs().unwrap()[(0, 0)],
        );
        assert!((kb - kw).abs() < 1e-12 * kb, "{kb} vs {kw}");
    }
}
