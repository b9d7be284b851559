//! The visual geometry derived from each system's body description (`appearance`, used by
//! `shapeplan animate`) against the system's own parameters: the shapes are where the
//! parameters put them, with no drawing code in any system.

use shapeplan_ballbot::Ballbot;
use shapeplan_ballbot_arms::BallbotArms;
use shapeplan_cart_pole::CartPole;
use shapeplan_core::{Appearance, Shape, ShapeAcceleratedSystem};
use shapeplan_planar_ballbot::PlanarBallbot;
use shapeplan_two_wheeled::TwoWheeled;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-6 * b.abs().max(1.0)
}

fn link(look: &Appearance, body: usize) -> ([f64; 3], [f64; 3]) {
    let v = look.visuals.iter().find(|v| v.body == body).unwrap();
    match v.shape {
        Shape::Link { from, to, .. } => (from, to),
        other => panic!("body {body}: expected a link, got {other:?}"),
    }
}

#[test]
fn ballbot_is_a_ball_and_a_rod_from_its_centre() {
    let sys = Ballbot::default();
    let p = sys.params().clone();
    let look = sys.appearance();
    assert_eq!(look.visuals.len(), 2, "{look:?}");
    assert_eq!(look.visuals[0].shape, Shape::Sphere { radius: p.r_w });
    assert!(close(look.floor_z, -p.r_w), "{}", look.floor_z);
    // The body's pivot is the ball's centre, ℓ_b below its centre of mass; the rod is uniform.
    let (from, to) = link(&look, 1);
    assert!(
        close(from[2], -p.l_b) && close(to[2], p.l_b),
        "{from:?} {to:?}"
    );
    assert!(from[0].abs() < 1e-6 && from[1].abs() < 1e-6);
}

#[test]
fn planar_ballbot_pivots_on_its_ball_too() {
    let sys = PlanarBallbot::default();
    let p = sys.params().clone();
    let look = sys.appearance();
    let (from, _) = link(&look, 1);
    assert!(close(from[2], -p.l_b), "{from:?}");
    assert!(close(look.floor_z, -p.r_w));
}

#[test]
fn arms_hang_from_their_shoulders() {
    let sys = BallbotArms::default();
    let p = sys.params().clone();
    let look = sys.appearance();
    assert_eq!(look.visuals.len(), 4, "{look:?}");
    for (body, side) in [(2, 1.0), (3, -1.0)] {
        // The arm's centre of mass is ℓ_a below the shoulder at (0, ±d_ay, d_az).
        let (from, to) = link(&look, body);
        assert!(
            close(from[2], p.l_a) && close(to[2], -p.l_a),
            "{from:?} {to:?}"
        );
        assert!(from[1].abs() < 1e-6, "side {side}: {from:?}");
    }
}

#[test]
fn cart_pole_is_a_box_and_a_pole_from_the_cart() {
    let sys = CartPole::default();
    let p = sys.params().clone();
    let look = sys.appearance();
    assert!(matches!(look.visuals[0].shape, Shape::Box { .. }));
    let (from, to) = link(&look, 1);
    assert!(
        close(from[2], -p.l_p) && close(to[2], p.l_p),
        "{from:?} {to:?}"
    );
}

#[test]
fn two_wheeled_wheels_have_the_rolling_radius_and_no_rotor_is_drawn() {
    let sys = TwoWheeled::default();
    let p = sys.params().clone();
    let look = sys.appearance();
    let wheels: Vec<_> = look
        .visuals
        .iter()
        .filter_map(|v| match v.shape {
            Shape::Cylinder { radius, .. } => Some(radius),
            _ => None,
        })
        .collect();
    assert_eq!(wheels.len(), 2, "{look:?}");
    assert!(wheels.iter().all(|r| close(*r, p.r_w)), "{wheels:?}");
    // Bodies 1 and 3 are the massless rotors.
    assert!(look.visuals.iter().all(|v| v.body != 1 && v.body != 3));
    assert!(close(look.floor_z, -p.r_w));
    let (from, _) = link(&look, sys.lean_body());
    assert!(close(from[2], -p.l_b), "{from:?}");
}
