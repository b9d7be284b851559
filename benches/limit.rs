//! `limit/<system>/…`: the Table II plan and one replan (the `replan` bench's) against their
//! compute limit, in one run (issue 13, docs/benchmarks.md "Compute limit").
//!
//! The limit is what the plan cannot do without: `m` samples times, for each pass over the
//! samples the plan made ([`shapeplan_planner::Evaluations`]), one Γ evaluation (`R` residual
//! passes × `gamma-value`) or one Γ Jacobian (`J` Jacobian passes × `gamma-jacobian`, the full
//! forward-mode Jacobian of the `gamma` bench):
//!
//! `limit = m · (R · t_Γ + J · t_∂Γ)`,  `ratio = t_plan / limit`.
//!
//! Everything else the plan does (the trajectory's samples, the least-squares algebra, the
//! integration, building the result) is overhead over the limit. After criterion's own
//! report, the bench prints one table with the medians of its measurements. The Γ timings are
//! single-threaded; run with `RAYON_NUM_THREADS=1` to compare the plan on one thread as well
//! (the table says how many threads the plan had).
//!
//! Run: `RAYON_NUM_THREADS=1 cargo bench --bench limit`.

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion};
use shapeplan_ballbot::Ballbot;
use shapeplan_ballbot_arms::BallbotArms;
use shapeplan_benches::{gamma_jacobian, replan_problem, state, table2};
use shapeplan_cart_pole::CartPole;
use shapeplan_core::ShapeAcceleratedSystem;
use shapeplan_planar_ballbot::PlanarBallbot;
use shapeplan_planner::{Evaluations, Request, plan};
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
    evaluations: Evaluations,
    t_value: f64,
    t_jacobian: f64,
    t_plan: f64,
}

impl Row {
    fn limit(&self) -> f64 {
        self.samples as f64
            * (self.evaluations.residuals as f64 * self.t_value
                + self.evaluations.jacobians as f64 * self.t_jacobian)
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
    let mut last = per_call.split_off(per_call.len().saturating_sub(SAMPLES));
    last.sort_by(f64::total_cmp);
    last.get(last.len() / 2).copied().unwrap_or(f64::NAN)
}

fn one<Sys, const NX: usize, const NS: usize, const N: usize, const D: usize>(
    c: &mut Criterion,
    sys: &Sys,
    replan: bool,
) -> Vec<Row>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let x = state::<NS>();
    let mut g = c.benchmark_group(format!("limit/{}", sys.name()));
    g.sample_size(SAMPLES)
        .measurement_time(Duration::from_secs(4));
    let t_value = timed(&mut g, "gamma-value", || {
        black_box(
            sys.gamma(black_box(&x[0]), black_box(&x[1]), black_box(&x[2]))
                .unwrap(),
        );
    });
    let t_jacobian = timed(&mut g, "gamma-jacobian", || {
        black_box(gamma_jacobian::<Sys, NX, NS, N, D>(sys, black_box(&x)));
    });
    let mut problems = vec![("plan", (table2(), Request::default()))];
    if replan {
        problems.push(("replan", replan_problem(sys)));
    }
    let rows = problems.into_iter().map(|(what, (line, req))| {
        // The passes are the same on every run of the same problem (the optimiser is
        // deterministic); the test `evaluations_count_the_passes_over_the_samples` pins them.
        let reference = plan(sys, &line, &req).unwrap();
        let t_plan = timed(&mut g, what, || {
            black_box(plan(sys, black_box(&line), &req).unwrap());
        });
        Row {
            name: sys.name(),
            what,
            samples: reference.t.len(),
            evaluations: reference.evaluations,
            t_value,
            t_jacobian,
            t_plan,
        }
    });
    let rows = rows.collect();
    g.finish();
    rows
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    let rows = [
        one::<_, 1, 1, 2, 3>(&mut c, &CartPole::default(), true),
        one::<_, 1, 1, 2, 3>(&mut c, &PlanarBallbot::default(), true),
        one::<_, 2, 2, 4, 6>(&mut c, &Ballbot::default(), true),
        one::<_, 2, 6, 8, 18>(&mut c, &BallbotArms::default(), true),
        // The `replan` bench's perturbed start takes the two-wheeled robot's lean past its
        // linear region (10.3° against 10°): Table II's plan only, as in that bench.
        one::<_, 1, 1, 2, 3>(&mut c, &TwoWheeled::default(), false),
    ];
    c.final_summary();
    let rows: Vec<Row> = rows.into_iter().flatten().collect();
    let threads = std::env::var("RAYON_NUM_THREADS").unwrap_or_else(|_| "all cores".into());
    println!(
        "\nTable II plan and one replan against their compute limit (plan threads: {threads}; medians)"
    );
    println!(
        "| system | problem | samples m | residual passes R | Jacobian passes J | Γ value, ns | Γ Jacobian, ns | limit, µs | plan, µs | plan / limit |"
    );
    println!("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|");
    for r in &rows {
        println!(
            "| {} | {} | {} | {} | {} | {:.1} | {:.1} | {:.1} | {:.1} | {:.2} |",
            r.name,
            r.what,
            r.samples,
            r.evaluations.residuals,
            r.evaluations.jacobians,
            r.t_value * 1e9,
            r.t_jacobian * 1e9,
            r.limit() * 1e6,
            r.t_plan * 1e6,
            r.t_plan / r.limit()
        );
    }
}
