//! The lean-aware gap case (docs/navigation.md, "Lean-aware"): a door the ball passes at the
//! linear region's fastest timing, but where the leaning body (and the arms it carries) comes
//! nearer than the margin, is passed more slowly, and the lean at the door is smaller.

use crate::*;
use shapeplan_problem::Limits;
use std::path::Path;

/// examples/maps/lean-door.toml, read as the CLI reads it.
fn lean_door() -> (NavFile, Map, shapeplan_problem::Problem) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/maps/lean-door.toml");
    let file = path.to_string_lossy().into_owned();
    let (nf, map) = load(&path, &Limits::DEFAULT).unwrap();
    let problem = problem(&nf, &file, &Limits::DEFAULT).unwrap();
    (nf, map, problem)
}

/// The largest body lean, degrees, of `n`'s plan over the samples whose planned ground position
/// is within `reach` m of the door's wall (x = 3): the lean is the last two shapes, φx and φy
/// (checked by name).
fn lean_at_door(n: &Navigated, reach: f64) -> f64 {
    let shapes = n.planned.system.shapes();
    let k = shapes.len();
    assert_eq!(&shapes[k - 2..], &["phi_x", "phi_y"], "{shapes:?}");
    let plan = &n.planned.plan;
    (0..plan.t.len())
        .filter(|&i| (plan.world[(i, 0)] - 3.0).abs() <= reach)
        .map(|i| {
            let (a, b) = (plan.qs[0][(i, k - 2)], plan.qs[0][(i, k - 1)]);
            a.hypot(b).to_degrees()
        })
        .fold(0.0, f64::max)
}

#[test]
fn a_door_the_ball_passes_but_the_leaning_body_does_not_is_passed_more_slowly() {
    let (nf, map, problem) = lean_door();
    let nav = &nf.navigation;
    // The lean ignored: the timing checked on the ball alone (the route the same, for the
    // footprint at rest). It is the linear region's fastest, and its ball clears the door by
    // far, but the whole body (the right arm, carried by the leaning body) comes nearer
    // than the margin there.
    let ball = navigate_parts(&problem, &map, nav, "lean-door.toml", Parts::Ground).unwrap();
    let ball_least = ball
        .ground_clearance
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    assert!(ball_least >= 2.0 * nav.margin, "{ball_least}");
    let (k, body_least) =
        ball.clearance
            .iter()
            .copied()
            .enumerate()
            .fold(
                (0, f64::INFINITY),
                |a, (k, c)| if c < a.1 { (k, c) } else { a },
            );
    assert!(body_least < nav.margin, "{body_least}");
    // At the door, and by a part above the ball: the ball there is far clearer.
    let at = [
        ball.planned.plan.world[(k, 0)],
        ball.planned.plan.world[(k, 1)],
    ];
    assert!((at[0] - 3.0).abs() < 0.4, "{at:?}");
    assert!(ball.ground_clearance[k] > body_least + 2.0 * nav.margin);
    // Its timing was set by the linear region: 1 % faster is outside it.
    let faster = ball
        .tries
        .iter()
        .filter(|t| t.scale < ball.scale)
        .max_by(|a, b| a.scale.total_cmp(&b.scale))
        .unwrap();
    assert!(
        matches!(faster.verdict, Verdict::Infeasible(_)),
        "{faster:?}"
    );

    // The navigation: the same route, passed more slowly, clear by the margin for every part
    // at every plan sample, and leaning less at the door.
    let n = navigate(&problem, &map, nav, "lean-door.toml").unwrap();
    assert_eq!(n.route.points, ball.route.points);
    assert!(n.scale > ball.scale * 1.02, "{} vs {}", n.scale, ball.scale);
    assert!(n.planned.desired.duration() > ball.planned.desired.duration());
    assert!(n.planned.plan.feasible);
    assert!(n.min_clearance() >= nav.margin, "{}", n.min_clearance());
    let touch = n.repair.retimed.expect("the timing was set by a touch");
    assert!(touch.by_body(), "{touch:?}");
    assert!(touch.clearance < nav.margin && touch.ground_clearance > nav.margin);
    let (slow, fast) = (lean_at_door(&n, 0.3), lean_at_door(&ball, 0.3));
    assert!(slow < fast - 0.5, "{slow}° vs {fast}°");
    // navigation.json says what touched.
    let j = files::summary(&n);
    assert_eq!(j["repair"]["touch"]["part"], "body");
}
