//! The planner alone in a replanning loop on an ideal plant: every replan starts exactly at the
//! current plan's state (no tracking error, no disturbance), with gentle replanning's errors
//! and hand-over (docs/replanning.md, "The arms under replanning"). Whatever the plans do here
//! is the replan map's own doing.

use nalgebra::Vector2;
use shapeplan_ballbot_arms::BallbotArms;
use shapeplan_core::Contributions;
use shapeplan_planner::*;
use shapeplan_trajectory::Trajectory;

/// A plan in the loop: the plan, its start time in the run, its start (for the offset it
/// carries) and `q̇_x` per sample.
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

    /// Sample index at run time `t` (on the grid).
    fn index(&self, t: f64) -> usize {
        let dt = self.plan.t[1] - self.plan.t[0];
        (((t - self.t0) / dt).round() as usize).min(self.plan.t.len() - 1)
    }

    /// `(q, q̇, q̈_s)` at run time `t`.
    fn state(&self, t: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let k = self.index(t);
        let ns = self.plan.qs[0].ncols();
        let q = (0..2)
            .map(|c| self.plan.qx[(k, c)])
            .chain((0..ns).map(|c| self.plan.qs[0][(k, c)]))
            .collect();
        let qd = (0..2)
            .map(|c| self.vx[k][c])
            .chain((0..ns).map(|c| self.plan.qs[1][(k, c)]))
            .collect();
        let qdd = (0..ns).map(|c| self.plan.qs[2][(k, c)]).collect();
        (q, qd, qdd)
    }
}

/// Runs the ideal loop on arms-forward's request to `until` s, replanning every `period` s;
/// returns (time, replanned arm alpha_ly, first plan's alpha_ly) every 0.5 s and the number of
/// replans whose arms leave 55°.
pub fn ideal_loop(
    tweak: &dyn Fn(Start, &Current, f64) -> Start,
    until: f64,
) -> (Vec<(f64, f64, f64)>, usize) {
    let sys = BallbotArms::default();
    let desired = Trajectory::line(Vector2::zeros(), Vector2::new(2.0, 0.0), 16.0).unwrap();
    let req = Request::default()
        .with_contributions(Contributions::new([("left-arm", 0.5), ("right-arm", 0.5)]))
        .with_allow_nonlinear(true);
    let first = plan(&sys, &desired, &req).unwrap();
    let first_c = Current::new(first.clone(), 0.0, None, [0.0; 2]);
    let mut current = Current::new(first, 0.0, None, [0.0; 2]);
    let (period, blend, drift) = (0.02, 2.0, 0.1);
    let end = 16.0;
    let mut out = vec![];
    let mut oor = 0;
    let mut tp = period;
    while tp <= until + 1e-9 {
        let (q, qd, qdd) = current.state(tp);
        let horizon = if end - tp > blend { end - tp } else { blend };
        let (off0, off1) = current
            .start
            .as_ref()
            .and_then(|c| c.offset_at(tp - c.time()))
            .unwrap_or((vec![0.0; 2], vec![0.0; 2]));
        let jet = desired.eval(tp);
        let r = 0.125_f64; // unused placeholder for the wheel radius (position_at_rest below)
        let _ = r;
        use shapeplan_core::ShapeAcceleratedSystem;
        let dx = sys.position_at_rest(&nalgebra::SVector::<f64, 2>::from_fn(|i, _| jet.d[0][i]));
        let dv = sys.position_at_rest(&nalgebra::SVector::<f64, 2>::from_fn(|i, _| jet.d[1][i]));
        let e0 = (0..2)
            .map(|i| off0[i] + drift * (q[i] - dx[i] - off0[i]))
            .collect();
        let e1 = (0..2)
            .map(|i| off1[i] + drift * (qd[i] - dv[i] - off1[i]))
            .collect();
        let s = Start::new(tp, horizon, q.clone(), qd.clone())
            .and_then(|s| s.with_blend(blend))
            .and_then(|s| s.with_kind(BlendKind::Responsive { shape_blend: 0.5 }))
            .and_then(|s| s.with_errors(e0, e1))
            .and_then(|s| s.with_shape_acceleration(qdd))
            .unwrap();
        let s = tweak(s, &current, tp);
        let p = plan(&sys, &desired, &req.clone().with_start(Some(s.clone()))).unwrap();
        if p.peak_shape[..4].iter().any(|x| x.to_degrees() > 55.0) {
            oor += 1;
        } else {
            let v0 = [qd[0], qd[1]];
            current = Current::new(p, tp, Some(s), v0);
        }
        let k = (tp / 0.5).round();
        if (tp - 0.5 * k).abs() < 1e-9 {
            let (qn, _, _) = current.state(tp);
            let (qf, _, _) = first_c.state(tp);
            out.push((tp, qn[3], qf[3]));
        }
        tp += period;
    }
    (out, oor)
}

#[test]
#[ignore = "diagnostic: prints the ideal loop's drift"]
fn print_the_ideal_loops_drift() {
    let (rows, oor) = ideal_loop(&|s, _, _| s, 4.0);
    for (t, a, f) in rows {
        println!("t {t:.2}  replanned alpha_ly {a:+.5}  first plan {f:+.5}");
    }
    println!("out of range: {oor}");
}

/// `s` with its measured configuration and velocity moved by `dq`, `dqd`.
pub fn perturbed(s: Start, dq: &[f64], dqd: &[f64]) -> Start {
    let q = s.q().iter().zip(dq).map(|(a, b)| a + b).collect();
    let qd = s.qd().iter().zip(dqd).map(|(a, b)| a + b).collect();
    let (e0, e1) = s.errors().map(|(a, b)| (a.to_vec(), b.to_vec())).unwrap();
    let qdd = s.shape_acceleration().unwrap().to_vec();
    Start::new(s.time(), s.horizon(), q, qd)
        .and_then(|n| n.with_blend(s.blend()))
        .and_then(|n| n.with_kind(s.kind()))
        .and_then(|n| n.with_errors(e0, e1))
        .and_then(|n| n.with_shape_acceleration(qdd))
        .unwrap()
}

#[test]
#[ignore = "diagnostic: a small lean error at every replan"]
fn print_the_ideal_loops_drift_with_a_lean_error() {
    for (name, dq, dqd) in [
        (
            "lean 1e-3 rad",
            [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1e-3],
            [0.0; 8],
        ),
        (
            "lean rate 1e-2 rad/s",
            [0.0; 8],
            [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1e-2],
        ),
        (
            "arm 1e-3 rad",
            [0.0, 0.0, 0.0, 1e-3, 0.0, 1e-3, 0.0, 0.0],
            [0.0; 8],
        ),
        (
            "position 1e-3 m/r",
            [1e-3, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [0.0; 8],
        ),
    ] {
        let (rows, oor) = ideal_loop(&|s, _, _| perturbed(s, &dq, &dqd), 3.0);
        println!("{name}: out of range {oor}");
        for (t, a, f) in rows {
            println!("  t {t:.2}  replanned alpha_ly {a:+.5}  first plan {f:+.5}");
        }
    }
}

#[test]
#[ignore = "diagnostic: one replan with a lean error, split into K's change and the fixed part"]
fn print_one_replan_with_a_lean_error() {
    let sys = BallbotArms::default();
    let desired = Trajectory::line(Vector2::zeros(), Vector2::new(2.0, 0.0), 16.0).unwrap();
    let req = Request::default()
        .with_contributions(Contributions::new([("left-arm", 0.5), ("right-arm", 0.5)]))
        .with_allow_nonlinear(true);
    let first = plan(&sys, &desired, &req).unwrap();
    let c = Current::new(first.clone(), 0.0, None, [0.0; 2]);
    for lean in [0.0, 1e-3] {
        let (q, qd, qdd) = c.state(1.0);
        let s = Start::new(1.0, 15.0, q, qd)
            .and_then(|s| s.with_blend(2.0))
            .and_then(|s| s.with_kind(BlendKind::Responsive { shape_blend: 0.5 }))
            .and_then(|s| s.with_errors(vec![0.0; 2], vec![0.0; 2]))
            .and_then(|s| s.with_shape_acceleration(qdd))
            .unwrap();
        let mut dq = [0.0; 8];
        dq[7] = lean;
        let s = perturbed(s, &dq, &[0.0; 8]);
        let r = req.clone().with_start(Some(s));
        let (prep, k0) = prepare::<_, 2, 6, 8>(&sys, &desired, &r).unwrap();
        let p = plan(&sys, &desired, &r).unwrap();
        let k = nalgebra::SMatrix::<f64, 6, 2>::from_column_slice(p.k.as_slice());
        let dev = |kk: &nalgebra::SMatrix<f64, 6, 2>| {
            (0..prep.net.len())
                .map(|i| (prep.shapes(kk, i)[0][1] - first.qs[0][(100 + i, 1)]).abs())
                .fold(0.0, f64::max)
        };
        println!(
            "lean {lean}: K0 ly row {:?}, K ly row {:?}; arm ly's largest departure from the first plan with K0 {:.5} rad, with K {:.5} rad; J {:.3e}",
            [k0[(1, 0)], k0[(1, 1)]],
            [k[(1, 0)], k[(1, 1)]],
            dev(&k0),
            dev(&k),
            p.j
        );
    }
}
