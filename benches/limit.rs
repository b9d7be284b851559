//! `limit/<system>/<problem>/…`: the Table II plan and one replan (the `replan` bench's)
//! against their compute limit, in one run (issue 13, issue 24; docs/benchmarks.md "Compute
//! limit").
//!
//! The limit is what the plan cannot do without: for each pass over the samples the plan made
//! ([`shapeplan_planner::Evaluations`]), the system's own Γ calls on those samples, nothing
//! else. A residual pass is one `gamma` per sample, a Jacobian pass one `gamma_directional`
//! per sample with the directions the planner hands it there (one per active gain entry,
//! [`PlanResiduals::directions`]): the call the planner makes, whatever the system runs in it
//! (one `Dual64` pass per direction by default; ballbot-arms' generated closed-form Jacobian).
//! Both are timed as bare loops over the plan's own inputs (the shapes of its final gain at
//! every sample, computed beforehand), so their cost is Γ's on the values the plan meets:
//!
//! `limit = R · t_Γpass + J · t_∂Γpass`,  `ratio = t_plan / limit`.
//!
//! Everything else the plan does (the trajectory's samples, the shapes `K·q̈_net`, the
//! directions, the least-squares algebra, the integration, building the result) is overhead
//! over the limit. After criterion's own report, the bench prints one table with the medians
//! of its measurements. The Γ passes are single-threaded; run with `RAYON_NUM_THREADS=1` to
//! compare the plan on one thread as well (the table says how many threads the plan had).
//!
//! Run: `RAYON_NUM_THREADS=1 cargo bench --bench limit`.

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion};
use nalgebra::{SMatrix, SVector};
use shapeplan_ballbot::Ballbot;
use shapeplan_ballbot_arms::BallbotArms;
use shapeplan_benches::{replan_problem, table2};
use shapeplan_cart_pole::CartPole;
use shapeplan_core::ShapeAcceleratedSystem;
use shapeplan_planar_ballbot::PlanarBallbot;
use shapeplan_planner::{Evaluations, PlanResiduals, Request, plan, prepare};
use shapeplan_two_wheeled::TwoWheeled;
use std::hint::black_box;
use std::time::{Duration, Instant};

/// Criterion's samples per measurement; the table's medians are over these.
const SAMPLES: usize = 20;

/// One system's row of the table.
struct Row {
    name: &'static str,
    /// `plan` (Table II's) or `replan` (the `replan` bench's).
    what: &'static str,
    samples: usize,
    /// Gain entries moved per Jacobian sample (the directions handed to `gamma_directional`).
    active: usize,
    evaluations: Evaluations,
    /// One bare pass of Γ values over the samples, s.
    t_value: f64,
    /// One bare pass of `gamma_directional` over the samples, s.
    t_jacobian: f64,
    t_plan: f64,
}

impl Row {
    fn limit(&self) -> f64 {
        self.evaluations.residuals as f64 * self.t_value
            + self.evaluations.jacobians as f64 * self.t_jacobian
    }
}

/// Benchmarks `f` as `id` and returns the median time per call over criterion's measured
/// samples (the warm-up's calls come first and are dropped).
fn timed(g: &mut BenchmarkGroup<'_, WallTime>, id: &str, mut f: impl FnMut()) -> f64 {
    let mut per_call = Vec::new();
    g.bench_function(id, |b| {
        b.iter_custom(|iters| {
            let start = Instant::now();
            for _ in 0..iters {
                f();
            }
            let d = start.elapsed();
            per_call.push(d.as_secs_f64() / iters as f64);
            d
        })
    });
    let last = per_call.split_off(per_call.len().saturating_sub(SAMPLES));
    shapeplan_core::numeric::quantile_of(&last, 0.5).unwrap_or(f64::NAN)
}

fn one<Sys, const NX: usize, const NS: usize, const N: usize>(
    c: &mut Criterion,
    sys: &Sys,
    replan: bool,
) -> Vec<Row>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let mut problems = vec![("plan", (table2(), Request::default()))];
    if replan {
        problems.push(("replan", replan_problem(sys)));
    }
    let mut rows = Vec::new();
    for (what, (line, req)) in problems {
        let mut g = c.benchmark_group(format!("limit/{}/{what}", sys.name()));
        g.sample_size(SAMPLES)
            .measurement_time(Duration::from_secs(4));
        // The passes are the same on every run of the same problem (the optimiser is
        // deterministic); the test `evaluations_count_the_passes_over_the_samples` pins them.
        let reference = plan(sys, &line, &req).unwrap();
        let (prep, _) = prepare::<Sys, NX, NS, N>(sys, &line, &req).unwrap();
        let problem = PlanResiduals { sys, prep: &prep };
        let k = SMatrix::<f64, NS, NX>::from_column_slice(reference.k.as_slice());
        let m = prep.net.len();
        let inputs: Vec<[SVector<f64, NS>; 3]> = (0..m).map(|i| prep.shapes(&k, i)).collect();
        let active = problem.active_params();
        let directions: Vec<Vec<[SVector<f64, NS>; 3]>> = (0..m)
            .map(|i| {
                let mut d = Vec::new();
                problem.directions(i, &active, &mut d);
                d
            })
            .collect();
        let mut out = vec![SVector::<f64, NX>::zeros(); active.len()];
        let t_value = timed(&mut g, "gamma-pass", || {
            for [q, qd, qdd] in black_box(&inputs) {
                black_box(sys.gamma(q, qd, qdd).unwrap());
            }
        });
        let t_jacobian = timed(&mut g, "gamma-directional-pass", || {
            for (x, d) in black_box(&inputs).iter().zip(&directions) {
                black_box(sys.gamma_directional(x, d, &mut out).unwrap());
                black_box(&out);
            }
        });
        let t_plan = timed(&mut g, "plan", || {
            black_box(plan(sys, black_box(&line), &req).unwrap());
        });
        g.finish();
        rows.push(Row {
            name: sys.name(),
            what,
            samples: m,
            active: active.len(),
            evaluations: reference.evaluations,
            t_value,
            t_jacobian,
            t_plan,
        });
    }
    rows
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    let rows = [
        one::<_, 1, 1, 2>(&mut c, &CartPole::default(), true),
        one::<_, 1, 1, 2>(&mut c, &PlanarBallbot::default(), true),
        one::<_, 2, 2, 4>(&mut c, &Ballbot::default(), true),
        one::<_, 2, 6, 8>(&mut c, &BallbotArms::default(), true),
        // The `replan` bench's perturbed start takes the two-wheeled robot's lean past its
        // linear region (10.3° against 10°): Table II's plan only, as in that bench.
        one::<_, 1, 1, 2>(&mut c, &TwoWheeled::default(), false),
    ];
    c.final_summary();
    let rows: Vec<Row> = rows.into_iter().flatten().collect();
    let threads = std::env::var("RAYON_NUM_THREADS").unwrap_or_else(|_| "all cores".into());
    println!(
        "\nTable II plan and one replan against their compute limit (plan threads: {threads}; medians)"
    );
    println!(
        "| system | problem | samples m | directions | residual passes R | Jacobian passes J | Γ, ns/sample | ∂Γ, ns/sample | limit, µs | plan, µs | plan / limit |"
    );
    println!("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for r in &rows {
        println!(
            "| {} | {} | {} | {} | {} | {} | {:.1} | {:.1} | {:.1} | {:.1} | {:.2} |",
            r.name,
            r.what,
            r.samples,
            r.active,
            r.evaluations.residuals,
            r.evaluations.jacobians,
            r.t_value / r.samples as f64 * 1e9,
            r.t_jacobian / r.samples as f64 * 1e9,
            r.limit() * 1e6,
            r.t_plan * 1e6,
            r.t_plan / r.limit()
        );
    }
}
