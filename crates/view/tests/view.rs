//! The view's own checks: the encoding round-trips, a motion that does not fit its system or
//! holds a non-finite value is refused by field, and the page is self-contained.

use nalgebra::DMatrix;
use shapeplan_problem::{Problem, SystemChoice, registry};
use shapeplan_view::html::{POSITION, encode};
use shapeplan_view::{Motion, ViewError, animation, scene};

fn decode(s: &str, scale: f64) -> Vec<f64> {
    let mut acc = 0i64;
    s.split(',')
        .map(|d| {
            acc += d.parse::<i64>().unwrap();
            acc as f64 * scale
        })
        .collect()
}

#[test]
fn encoding_round_trips_to_the_quantum() {
    let xs: Vec<f64> = (0..500)
        .map(|k| (k as f64 * 0.013).sin() * 1.7 - 0.3)
        .collect();
    let back = decode(&encode(xs.iter().copied(), POSITION), POSITION);
    assert_eq!(back.len(), xs.len());
    for (a, b) in xs.iter().zip(&back) {
        assert!((a - b).abs() <= POSITION / 2.0 + 1e-12, "{a} vs {b}");
    }
}

fn planned() -> Motion {
    Motion::from_planned(
        &Problem::default().plan().unwrap(),
        "test",
        registry::SYSTEMS,
    )
    .unwrap()
}

#[test]
fn a_motion_of_another_system_is_refused_by_field() {
    let mut m = planned();
    m.system = SystemChoice::new(registry::CART_POLE);
    let e = scene(&m).unwrap_err();
    assert!(
        matches!(e, ViewError::Motion { ref field, .. } if field == "q"),
        "{e}"
    );
    assert!(e.to_string().contains("cart-pole needs"), "{e}");
}

#[test]
fn non_finite_values_and_unordered_times_are_refused_by_field() {
    let mut m = planned();
    m.q[(3, 2)] = f64::NAN;
    assert_eq!(
        scene(&m).unwrap_err().to_string(),
        "q[3][2]: NaN is not finite"
    );
    let mut m = planned();
    m.t[5] = m.t[4];
    assert!(scene(&m).unwrap_err().to_string().starts_with("t[5]:"));
    let mut m = planned();
    m.world_desired = DMatrix::zeros(2, 2);
    assert!(
        scene(&m)
            .unwrap_err()
            .to_string()
            .starts_with("world_desired:")
    );
}

#[test]
fn every_keeps_the_last_sample() {
    let m = planned();
    let n = m.t.len();
    let thin = m.every(7);
    assert_eq!(
        thin.t.len(),
        (n - 1) / 7 + 1 + usize::from(!(n - 1).is_multiple_of(7))
    );
    assert_eq!(thin.t.last(), m.t.last());
    assert_eq!(thin.q.nrows(), thin.t.len());
}

#[test]
fn the_page_is_self_contained_and_holds_every_sample() {
    let m = planned();
    let page = animation(&m).unwrap().contents;
    for outside in ["http://", "https://", "<link", "src=", "import("] {
        assert!(
            !page.contains(outside),
            "the page refers outside: {outside}"
        );
    }
    assert_eq!(shapeplan_view::html::samples_in(&page), Some(m.t.len()));
}
