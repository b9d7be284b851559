//! The planner alone in a replanning loop on an ideal plant (docs/replanning.md, "The arms'
//! outer loop under replanning"): every replan starts exactly at the current plan's state, with
//! gentle replanning's errors (against the current plan, drift gain 0.1) and hand-over (the
//! current plan's shape accelerations), every 0.02 s on arms-forward's request (the arms alone
//! move the ballbot 2 m in 16 s). Whatever the plans do here is the replan map's own doing.

use nalgebra::{SVector, Vector2};
use shapeplan_ballbot_arms::BallbotArms;
use shapeplan_core::{Contributions, ShapeAcceleratedSystem};
use shapeplan_planner::*;
use shapeplan_trajectory::Trajectory;

/// A plan in the loop: the plan, its start time in the run, the start it was made from (for
/// the offset it carries) and `q̇_x` per sample.
struct Current {
    plan: Plan,
    t0: f64,
    start: Option<Start>,
    vx: Vec<[f64; 2]>,
}

impl Current {
    fn new(plan: Plan, t0: f64, start: Option<Start>, v0: [f64; 2]) -> Self {
        let dt = plan.t[1] - plan.t[0];
        let mut vx = vec![v0];
        for k in 1..plan.t.len() {
            let prev = vx[k - 1];
            vx.push(std::array::from_fn(|c| {
                prev[c] + 0.5 * dt * (plan.qx_ddot[(k - 1, c)] + plan.qx_ddot[(k, c)])
            }));
        }
        Self {
            plan,
            t0,
            start,
            vx,
        }
    }

    /// `(q, q̇, q̈_s)` at run time `t` (on the plan's sample grid).
    fn state(&self, t: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let dt = self.plan.t[1] - self.plan.t[0];
        let k = (((t - self.t0) / dt).round() as usize).min(self.plan.t.len() - 1);
        let ns = self.plan.qs[0].ncols();
        let shapes = |o: usize| (0..ns).map(move |c| self.plan.qs[o][(k, c)]);
        let q = (0..2)
            .map(|c| self.plan.qx[(k, c)])
            .chain(shapes(0))
            .collect();
        let qd = self.vx[k].iter().copied().chain(shapes(1)).collect();
        (q, qd, shapes(2).collect())
    }
}

/// Runs the ideal loop to `until` s with the measured state moved by `dq` at every replan
/// (after the errors are taken from the unmoved one); returns the largest departure of
/// `alpha_ly` from the first plan's and the number of replans whose arms leave 55° (not
/// executed, as in the loop).
fn ideal_loop(dq: &[f64; 8], until: f64) -> (f64, usize) {
    ideal_loop_of(
        Contributions::new([("left-arm", 0.5), ("right-arm", 0.5)]),
        Correction::Shared,
        dq,
        until,
    )
}

/// [`ideal_loop`] with the contributions and the correction's carrier given.
fn ideal_loop_of(
    contributions: Contributions,
    correction: Correction,
    dq: &[f64; 8],
    until: f64,
) -> (f64, usize) {
    let sys = BallbotArms::default();
    let desired = Trajectory::line(Vector2::zeros(), Vector2::new(2.0, 0.0), 16.0).unwrap();
    let req = Request::default()
        .with_contributions(contributions)
        .with_allow_nonlinear(true);
    let first = plan(&sys, &desired, &req).unwrap();
    let reference = Current::new(first.clone(), 0.0, None, [0.0; 2]);
    let mut current = Current::new(first, 0.0, None, [0.0; 2]);
    let (period, blend, drift, end) = (0.02, 2.0, 0.1, 16.0);
    let to_qx = |w: &Vector2<f64>| sys.position_at_rest(&SVector::<f64, 2>::from_fn(|i, _| w[i]));
    let (mut departure, mut out_of_range) = (0.0_f64, 0);
    for n in 1..=(until / period).round() as usize {
        let tp = n as f64 * period;
        let (q, qd, qdd) = current.state(tp);
        let (off0, off1) = current
            .start
            .as_ref()
            .and_then(|c| c.offset_at(tp - c.time()))
            .unwrap_or((vec![0.0; 2], vec![0.0; 2]));
        let jet = desired.eval(tp);
        let (dx, dv) = (to_qx(&jet.d[0]), to_qx(&jet.d[1]));
        let e0 = (0..2)
            .map(|i| off0[i] + drift * (q[i] - dx[i] - off0[i]))
            .collect();
        let e1 = (0..2)
            .map(|i| off1[i] + drift * (qd[i] - dv[i] - off1[i]))
            .collect();
        let moved = q.iter().zip(dq).map(|(a, b)| a + b).collect();
        let horizon = if end - tp > blend { end - tp } else { blend };
        let s = Start::new(tp, horizon, moved, qd.clone())
            .and_then(|s| s.with_blend(blend))
            .and_then(|s| s.with_kind(BlendKind::Responsive { shape_blend: 0.5 }))
            .and_then(|s| s.with_errors(e0, e1))
            .and_then(|s| s.with_shape_acceleration(qdd))
            .unwrap()
            .with_correction(correction);
        let p = plan(&sys, &desired, &req.clone().with_start(Some(s.clone()))).unwrap();
        if p.peak_shape[..4].iter().any(|x| x.to_degrees() > 55.0) {
            out_of_range += 1;
        } else {
            current = Current::new(p, tp, Some(s), [qd[0], qd[1]]);
        }
        let (now, want) = (current.state(tp).0[3], reference.state(tp).0[3]);
        departure = departure.max((now - want).abs());
    }
    (departure, out_of_range)
}

/// On an ideal plant gentle replanning's arms stay on the first plan: over the first 3 s (150
/// replans; the first plan's `alpha_ly` reaches −0.29 rad) they depart from it by under 0.01
/// rad and no replan leaves the arms' range. In the closed loop with the arms' share of the
/// outer loop the same plans reach −0.92 rad by 3 s and most replans fail out of range
/// (docs/replanning.md): the drift is not the replan map's own.
#[test]
fn on_an_ideal_plant_gentle_replans_keep_the_arms_on_the_first_plan() {
    let (departure, out_of_range) = ideal_loop(&[0.0; 8], 3.0);
    eprintln!("ideal: alpha_ly departs {departure:.5} rad, {out_of_range} out of range");
    assert_eq!(out_of_range, 0);
    assert!(departure < 0.01, "alpha_ly departs {departure} rad");
}

/// What the arms cannot absorb: a lean error of 1 mrad (0.057°) at every replan, which the
/// body's balancing holds in the loop, sends arms-forward's replanned arms out of their range
/// (the arms carry about 1/130 of the body's authority, docs/replanning.md); the same error
/// in the arms' own angles does not.
#[test]
fn a_small_lean_error_at_every_replan_drives_the_arms_out_of_range() {
    let mut lean = [0.0; 8];
    lean[7] = 1e-3;
    let (departure, out_of_range) = ideal_loop(&lean, 1.0);
    eprintln!("lean error: alpha_ly departs {departure:.5} rad, {out_of_range} out of range");
    assert!(out_of_range > 10, "{out_of_range} replans out of range");
    assert!(departure > 0.1, "alpha_ly departs {departure} rad");
    let mut arm = [0.0; 8];
    arm[3] = 1e-3;
    let (departure, out_of_range) = ideal_loop(&arm, 1.0);
    eprintln!("arm error: alpha_ly departs {departure:.5} rad, {out_of_range} out of range");
    assert_eq!(out_of_range, 0);
    assert!(departure < 0.01, "alpha_ly departs {departure} rad");
}

/// The body-arms request (the body 0.5, each arm 0.25): the same 1 mrad lean error at every
/// replan sends the replanned arms out of range where they share the correction by the
/// contribution ratios, and not where the body carries it (`Correction::Body`,
/// docs/replanning.md, "The correction by the body").
#[test]
fn with_the_body_carrying_the_correction_a_lean_error_leaves_the_arms_alone() {
    let shared = || Contributions::new([("body", 0.5), ("left-arm", 0.25), ("right-arm", 0.25)]);
    let mut lean = [0.0; 8];
    lean[7] = 1e-3;
    let (d_shared, out_shared) = ideal_loop_of(shared(), Correction::Shared, &lean, 1.0);
    let (d_body, out_body) = ideal_loop_of(shared(), Correction::Body, &lean, 1.0);
    eprintln!(
        "shared: departs {d_shared:.5} rad, {out_shared} out; body: {d_body:.5} rad, {out_body} out"
    );
    assert!(out_shared > 10, "{out_shared} replans out of range");
    assert_eq!(out_body, 0);
    assert!(d_body < 0.25 * d_shared, "{d_body} against {d_shared}");
    let (d0, out0) = ideal_loop_of(shared(), Correction::Body, &[0.0; 8], 3.0);
    let (d1, out1) = ideal_loop_of(shared(), Correction::Shared, &[0.0; 8], 3.0);
    eprintln!("ideal body: {d0:.5} rad, {out0} out; shared {d1:.5}, {out1}");
}
