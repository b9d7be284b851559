//! `navigation/…`: issue 25's speed figure, a 10 m route through a furnished 20 m × 20 m map at
//! 5 cm (docs/navigation.md, "Speed"): the route search alone, one timing (one shape plan and
//! the planned footprint's clearance at every sample), and the whole navigation (search and
//! the timing search, every plan it makes); and `navigation/replan`: one replan of the closed
//! loop around a moving obstacle (issue 25 item 7: within a 50 Hz loop's 20 ms), on the
//! crossing corridor (examples/maps/crossing.toml) at the check where the person's predicted
//! path first meets the plan.
//!
//! Run: `cargo bench --bench navigation`. Prints the route and timings once, then criterion's
//! report (a bench prints, as `limit` does).

use criterion::Criterion;
use shapeplan_navigation::{Map, MapSpec, Navigation, navigate, search, try_timing};
use shapeplan_problem::Problem;
use std::hint::black_box;
use std::path::Path;

/// A 20 m × 20 m room at 5 cm: a partition with a passage, tables, pillars, a sofa.
fn room() -> Map {
    let text = "bounds = [[0.0, 0.0], [20.0, 20.0]]\nresolution = 0.05\n\
        boxes = [{ min = [9.0, 0.0], max = [9.2, 4.0] }, \
                 { min = [4.0, 6.0], max = [6.0, 7.0], height = 0.75 }, \
                 { min = [12.0, 3.0], max = [14.0, 4.0], height = 0.75 }, \
                 { min = [13.0, 9.0], max = [15.0, 10.0], height = 0.75 }]\n\
        circles = [{ center = [3.0, 10.0], radius = 0.3 }, { center = [11.0, 12.0], radius = 0.3 }, \
                   { center = [16.0, 6.0], radius = 0.4 }]\n\
        polygons = [{ points = [[15.0, 15.0], [19.0, 15.0], [19.0, 16.0], [15.0, 16.0]], height = 0.45 }]\n";
    let spec: MapSpec = toml::from_str(text).expect("the bench's map");
    let grid = spec
        .build(
            "bench",
            Path::new("."),
            &shapeplan_problem::Limits::default(),
        )
        .expect("the bench's map");
    Map::new(grid, "bench").expect("the bench's map")
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    let map = room();
    let nav = Navigation::new([5.0, 2.0], [14.0, 2.0]);
    let problem = Problem::default();
    let n = navigate(&problem, &map, &nav, "bench").expect("the bench navigates");
    eprintln!(
        "navigation bench: route {:.2} m, {} legs, {} cells searched; {} timings, {:.2} s motion",
        n.route.length(),
        n.route.points.len() - 1,
        n.route.expanded,
        n.tries.len(),
        n.planned.desired.duration()
    );
    let mut g = c.benchmark_group("navigation");
    g.sample_size(20);
    g.bench_function("search", |b| {
        b.iter(|| search(&map, nav.start, nav.goal, n.route.inflation, "bench").unwrap())
    });
    g.bench_function("one-timing", |b| {
        b.iter(|| try_timing(&problem, &map, &nav, "bench", black_box(n.scale)).unwrap())
    });
    g.bench_function("navigate", |b| {
        b.iter(|| navigate(&problem, &map, black_box(&nav), "bench").unwrap())
    });
    g.bench_function("map", |b| b.iter(room));
    // One replan around a moving obstacle.
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/maps/crossing.toml");
    let (cross, cmap) = shapeplan_navigation::load(&file, &shapeplan_problem::Limits::default())
        .expect("the crossing example");
    let movers = shapeplan_navigation::movers(&cross.movers, "crossing").expect("its movers");
    let cp =
        shapeplan_navigation::problem(&cross, "crossing", &shapeplan_problem::Limits::default())
            .expect("its problem");
    let cn = navigate(&cp, &cmap, &cross.navigation, "crossing").expect("it navigates");
    // The check at which the crossing run first replans (its first replan's time).
    let run = shapeplan_navigation::drive_navigated(
        &cp,
        &cmap,
        &cn,
        &movers,
        &cross.avoidance,
        "crossing",
    )
    .expect("the crossing runs");
    let at = run.replans.first().expect("the crossing replans").t;
    let one =
        shapeplan_navigation::replan_at(&cp, &cmap, &cn, &movers, &cross.avoidance, at, "crossing")
            .expect("one replan");
    eprintln!(
        "replan bench: at {at:.2} s, predicted {:.3} m, wait {:?} s, dodge {:?} m, {} plans, clearance {:?} m",
        one.predicted, one.wait, one.dodge, one.plans, one.clearance
    );
    g.bench_function("replan", |b| {
        b.iter(|| {
            shapeplan_navigation::replan_at(
                &cp,
                &cmap,
                &cn,
                &movers,
                &cross.avoidance,
                black_box(at),
                "crossing",
            )
            .unwrap()
        })
    });
    g.finish();
    c.final_summary();
}
