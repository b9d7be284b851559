//! A study's results do not depend on the thread count or on how its trials are split.

use shapeplan_montecarlo::{Shard, Study};
use shapeplan_problem::Problem;

/// Six trials of a 0.5 m line in 2 s on the planar ballbot (a fifth of the ballbot's cost;
/// which system does not matter to the order of the trials).
fn study() -> Study<Problem> {
    let mut problem = Problem {
        system: shapeplan_problem::SystemChoice::new(shapeplan_problem::registry::PLANAR_BALLBOT),
        trajectory: shapeplan_problem::TrajectorySpec::Line {
            from: None,
            to: vec![0.5, 0.0],
            duration: 2.0,
            offset: None,
        },
        ..Problem::default()
    };
    problem.simulation.settings.tail = 0.5;
    let mut s = Study::new(problem, 6, 11).unwrap();
    s.ranges.push_max = 30.0;
    s
}

#[test]
fn one_thread_two_threads_and_three_shards_give_the_same_rows() {
    let s = study();
    let on = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| s.run(0..s.trials, &|| {}).unwrap())
    };
    let one = on(1);
    let two = on(2);
    assert_eq!(one.rows, two.rows);
    assert_eq!(one.rows.len(), 6 * 4);
    let mut parts = Vec::new();
    for k in 1..=3 {
        parts.extend(
            s.run(Shard::new(k, 3).unwrap().range(6), &|| {})
                .unwrap()
                .rows,
        );
    }
    assert_eq!(parts, one.rows);
    // The trials differ from one another (the draws are not all the same).
    assert_ne!(one.rows[0].outcome, one.rows[4].outcome);
    // And the seed matters.
    let mut other = study();
    other.seed = 12;
    assert_ne!(
        other.run(0..2, &|| {}).unwrap().rows,
        one.rows[..8].to_vec()
    );
}

#[test]
fn a_stopped_study_ends_early_with_stopped() {
    use std::sync::atomic::{AtomicUsize, Ordering};
    let s = study();
    let (asked, done) = (AtomicUsize::new(0), AtomicUsize::new(0));
    // Stop once four runs (one trial's architectures) have started: the study does not run
    // its other trials and says it was stopped, not that it failed.
    let got = s.run_until(
        0..s.trials,
        &|| {
            done.fetch_add(1, Ordering::SeqCst);
        },
        &|| asked.fetch_add(1, Ordering::SeqCst) >= 4,
    );
    assert!(
        matches!(got, Err(shapeplan_montecarlo::StudyError::Stopped)),
        "{got:?}"
    );
    assert!(done.load(Ordering::SeqCst) < s.trials);
    // Never stopped, it is `run` (the measured replan times aside).
    assert_eq!(
        s.run_until(0..2, &|| {}, &|| false).unwrap().rows,
        s.run(0..2, &|| {}).unwrap().rows
    );
}

/// The settings fingerprint covers replanning's defaults: where the problem gives no
/// replanning settings the replanning architectures run `Replan::at(replan_hz)`, so its every
/// field is in the description (a change of a default, e.g. the hold's blend, changes the
/// hash and two such shards do not merge), and the rate changes the hash.
#[test]
fn the_settings_hash_covers_replanning_s_defaults() {
    let s = study();
    assert!(s.problem.simulation.settings.replan.is_none());
    let d = s.description();
    let defaults = format!("{:?}", shapeplan_sim::Replan::at(s.replan_hz));
    assert!(defaults.contains("hold_blend: 2.5"), "{defaults}");
    assert!(d.contains(&defaults), "{d}");
    let mut faster = study();
    faster.replan_hz = 25.0;
    assert_ne!(s.settings_hash(), faster.settings_hash());
}
