//! `shapeplan montecarlo`: shards merged equal one run byte for byte; merges of parts of
//! different studies, missing or partial shards are refused with one line naming the field,
//! and write no summary.

use crate::cli::{run, scratch};
use std::path::Path;

/// A short study: 8 trials of a 0.5 m line in 2 s on the planar ballbot (a fifth of the
/// ballbot's cost; which system does not matter to sharding).
const STUDY: &[&str] = &[
    "montecarlo",
    "--system",
    "planar-ballbot",
    "--to",
    "0.5",
    "--duration",
    "2",
    "--trials",
    "8",
    "--push-max",
    "20",
];

fn ok(args: &[&str]) {
    let out = run(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn study(extra: &[&str], out: &Path) {
    let mut args = STUDY.to_vec();
    args.extend_from_slice(extra);
    let o = out.to_str().unwrap();
    args.extend_from_slice(&["--out", o]);
    ok(&args);
}

fn fails(args: &[&str], want: &str, out: &Path) {
    let o = run(args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
    assert!(
        err.starts_with("error: ") && err.lines().count() == 1 && err.contains(want),
        "{args:?}: `{err}`, wanted `{want}`"
    );
    assert!(!out.join("summary.json").exists(), "a summary was written");
}

#[test]
fn four_shards_merged_are_byte_identical_to_one_run_and_bad_merges_are_refused() {
    let dir = scratch("montecarlo", "shards");
    let single = dir.join("single");
    study(&[], &single);
    let shards: Vec<_> = (1..=4).map(|k| dir.join(format!("s{k}"))).collect();
    for (k, s) in shards.iter().enumerate() {
        study(&["--shard", &format!("{}/4", k + 1)], s);
        assert!(!s.join("summary.json").exists(), "a shard is not a summary");
    }
    let merged = dir.join("merged");
    let mut args = vec!["montecarlo", "merge"];
    // Given out of order on purpose: the merge orders by shard index.
    let names: Vec<String> = shards
        .iter()
        .rev()
        .map(|s| s.to_str().unwrap().to_string())
        .collect();
    args.extend(names.iter().map(String::as_str));
    args.extend(["--out", merged.to_str().unwrap()]);
    ok(&args);
    for f in [
        "summary.json",
        "summary.md",
        "trials.csv",
        "manifest.json",
        "final_error_cdf.svg",
        "survival.svg",
    ] {
        let a = std::fs::read(single.join(f)).unwrap();
        let b = std::fs::read(merged.join(f)).unwrap();
        assert!(a == b, "{f} differs between one run and 4 shards merged");
    }
    // The summary reads back through the writer's type, to the byte.
    let text = std::fs::read_to_string(single.join("summary.json")).unwrap();
    let typed = shapeplan_montecarlo::files::SummaryDoc::read("summary.json", &text).unwrap();
    assert_eq!(serde_json::to_string_pretty(&typed).unwrap(), text);
    // A summary that is not one is refused, naming the part: an unknown field, a missing
    // architecture, a missing metric.
    {
        use shapeplan_montecarlo::files::SummaryDoc;
        let extra = text.replacen("\"seed\"", "\"sneaky\": 1,\n  \"seed\"", 1);
        assert_ne!(extra, text, "the summary names its seed");
        let e = SummaryDoc::read("summary.json", &extra).unwrap_err();
        assert!(e.to_string().contains("sneaky"), "{e}");
        let mut short = typed.clone();
        short.architectures.pop();
        let e =
            SummaryDoc::read("summary.json", &serde_json::to_string(&short).unwrap()).unwrap_err();
        assert!(e.to_string().contains("architectures"), "{e}");
        let mut odd = typed.clone();
        odd.architectures[0].metrics.remove("final_error_m");
        let e =
            SummaryDoc::read("summary.json", &serde_json::to_string(&odd).unwrap()).unwrap_err();
        assert!(e.to_string().contains("metrics"), "{e}");
    }
    // The summary is not empty: 8 trials under each of the 4 architectures.
    let summary: serde_json::Value = serde_json::from_str(&text).unwrap();
    let archs = summary["architectures"].as_array().unwrap();
    assert_eq!(archs.len(), 4);
    assert!(archs.iter().all(|a| a["trials"] == 8));

    let s = |k: usize| shards[k - 1].to_str().unwrap();
    let bad_out = dir.join("bad");
    let b = bad_out.to_str().unwrap();
    // Shards 1–3 and `fourth` in place of shard 4 must be refused with `want`.
    let with_fourth = |fourth: &Path, want: &str| {
        let f = fourth.to_str().unwrap();
        fails(
            &["montecarlo", "merge", s(1), s(2), s(3), f, "--out", b],
            want,
            &bad_out,
        );
    };
    // A missing shard.
    fails(
        &["montecarlo", "merge", s(1), s(2), s(3), "--out", b],
        "shard: shard 4/4 is missing",
        &bad_out,
    );
    // A shard twice.
    fails(
        &["montecarlo", "merge", s(1), s(2), s(3), s(3), "--out", b],
        "shard: shard 3/4 is given 2 times",
        &bad_out,
    );
    // A shard of a study with another seed.
    let other = dir.join("other-seed");
    study(&["--shard", "4/4", "--seed", "2"], &other);
    with_fourth(&other, "manifest.seed: ");
    // A shard of a study with other settings.
    let other = dir.join("other-settings");
    study(&["--shard", "4/4", "--mismatch-max", "0.1"], &other);
    with_fourth(&other, "manifest.settings_hash: ");
    // A shard of another version.
    let other = dir.join("other-version");
    copy_dir(&shards[3], &other);
    let m = std::fs::read_to_string(other.join("manifest.json")).unwrap();
    let version = format!("\"version\": \"{}\"", env!("CARGO_PKG_VERSION"));
    assert!(m.contains(&version), "{m}");
    std::fs::write(
        other.join("manifest.json"),
        m.replace(&version, "\"version\": \"0.0.0-other\""),
    )
    .unwrap();
    with_fourth(&other, "manifest.version: ");
    // A partial shard: its table cut short.
    let partial = dir.join("partial");
    copy_dir(&shards[3], &partial);
    let t = std::fs::read_to_string(partial.join("trials.csv")).unwrap();
    let cut: Vec<&str> = t.lines().take(3).collect();
    std::fs::write(partial.join("trials.csv"), cut.join("\n") + "\n").unwrap();
    with_fourth(
        &partial,
        "trials.csv: expected 8 rows for trials 6..8 in order, got 2",
    );
    // A folder that is no shard.
    let empty = dir.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    fails(
        &[
            "montecarlo",
            "merge",
            s(1),
            empty.to_str().unwrap(),
            "--out",
            b,
        ],
        "manifest.json: cannot read",
        &bad_out,
    );
    let _ = std::fs::remove_dir_all(&dir);
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap().flatten() {
        std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
    }
}

/// The study's trials run through `Problem::plan_once` and `PlannedOnce::simulate`: simulating a
/// prepared problem is simulating the problem, the same run bit for bit. (Here, not in the
/// problem crate's unit tests: those would compile the simulator for every system once more.)
#[test]
fn a_prepared_problem_simulates_as_the_problem_does() {
    use shapeplan_problem::{Problem, TrajectorySpec};
    let mut problem = Problem {
        trajectory: TrajectorySpec::Line {
            from: None,
            to: vec![0.5, 0.0],
            duration: 2.0,
            offset: None,
        },
        ..Problem::default()
    };
    problem.simulation.settings.tail = 0.5;
    problem.simulation.plant.initial_offset = [0.02, -0.01];
    let direct = problem.simulate().unwrap();
    let prepared = problem.plan_once().unwrap();
    let again = prepared.simulate(&problem.simulation).unwrap();
    assert_eq!(again.signals.world, direct.signals.world);
    assert_eq!(again.signals.tau, direct.signals.tau);
    assert_eq!(again.metrics, direct.metrics);
    assert_eq!(prepared.plan().rmse_world, direct.plan.rmse);
}

/// `montecarlo --system S` at its defaults is a meaningful study on every registered system
/// (issue 23, item 5; docs/montecarlo.md, "Defaults that scale with the robot"): the ranges the
/// manifest records are the rule's for the robot's scale (a push of a tenth of its balancing
/// weight, an offset of 3 % of its pendulum length, rate noise of 2.5 pendulum rates of the
/// angle noise), Fig. 4 survives at least 95 % of the trials, and the disturbances matter: without
/// the outer loop the robot ends at least 5 times farther from the goal than with it. A few
/// trials each, seeded, so the test is quick; docs/montecarlo.md has 100 trials of each.
#[test]
fn every_system_s_default_study_is_meaningful() {
    use shapeplan_montecarlo::{
        NOISE_ANGLE_DEG, NOISE_RATE_PER_PENDULUM_RATE, OFFSET_HEIGHT_FRACTION, PUSH_WEIGHT_FRACTION,
    };
    use shapeplan_problem::{SystemChoice, registry};
    let dir = scratch("montecarlo", "systems");
    for entry in registry::SYSTEMS {
        let scale = SystemChoice::new(entry).scale().unwrap();
        let out = dir.join(entry.name);
        let v = crate::cli::json(&[
            "montecarlo",
            "--system",
            entry.name,
            "--trials",
            "4",
            "--json",
            "--out",
            out.to_str().unwrap(),
        ]);
        let manifest: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap())
                .unwrap();
        let r = &manifest["ranges"];
        let near = |key: &str, want: f64| {
            let got = r[key].as_f64().unwrap();
            // Rounded to 3 significant digits.
            assert!(
                (got - want).abs() <= 5e-3 * want,
                "{}: {key} {got}, the rule gives {want}",
                entry.name
            );
        };
        near(
            "push_max_n",
            PUSH_WEIGHT_FRACTION * scale.balancing_weight_n,
        );
        near(
            "offset_m",
            OFFSET_HEIGHT_FRACTION * scale.pendulum_length_m(),
        );
        near(
            "noise_rate_deg_s",
            NOISE_RATE_PER_PENDULUM_RATE * scale.pendulum_rate() * NOISE_ANGLE_DEG,
        );
        assert_eq!(r["noise_angle_deg"].as_f64(), Some(NOISE_ANGLE_DEG));
        let arch = |name: &str| {
            v["architectures"]
                .as_array()
                .unwrap()
                .iter()
                .find(|a| a["architecture"] == name)
                .unwrap()
                .clone()
        };
        let (fig4, open) = (arch("fig4"), arch("open-loop"));
        let final_error = |a: &serde_json::Value| a["metrics"]["final_error_m"]["median"].as_f64();
        eprintln!(
            "{}: m {:.4} kg, h {:.4} m, lambda {:.4} 1/s, l {:.4} m, W {:.4} N; push up to {} N, offset {} m, rate noise {} °/s; fig4 success {}, final error {:?} m, largest shape / bound {}; open loop {:?} m",
            entry.name,
            scale.mass_kg,
            scale.com_height_m,
            scale.unstable_rate,
            scale.pendulum_length_m(),
            scale.balancing_weight_n,
            r["push_max_n"],
            r["offset_m"],
            r["noise_rate_deg_s"],
            fig4["success_rate"],
            final_error(&fig4),
            fig4["metrics"]["shape_bound_share"]["max"],
            final_error(&open)
        );
        assert!(
            fig4["success_rate"].as_f64().unwrap() >= 0.95,
            "{}: {fig4}",
            entry.name
        );
        let (f, o) = (final_error(&fig4).unwrap(), final_error(&open).unwrap());
        assert!(o >= 5.0 * f, "{}: open loop {o} m, fig4 {f} m", entry.name);
        // Every shape against its own bound (issue 23, item 3): at the study's defaults, Fig. 4
        // keeps every shape of every robot (arms and hips as well as the body) inside its
        // linear region, and the share is a real figure (a lean is always drawn).
        let share = fig4["metrics"]["shape_bound_share"]["max"]
            .as_f64()
            .unwrap();
        assert!(
            share > 0.0 && share < 1.0,
            "{}: fig4's largest shape / bound {share}",
            entry.name
        );
    }
}

/// A system's scale is read from its bodies: the cart-pole's mass is its cart's and pole's, its
/// centre-of-mass height the pole's share of it (the cart is at the pivot), from the parameter
/// values the system reports. (Its pendulum rate is not `√(g/h)` of that height: the next
/// tests.)
#[test]
fn the_scale_is_the_bodies_mass_and_centre_of_mass() {
    use shapeplan_problem::{SystemChoice, registry};
    let choice = SystemChoice::new(registry::CART_POLE);
    let p: std::collections::HashMap<_, _> =
        choice.info().unwrap().parameters.into_iter().collect();
    let s = choice.scale().unwrap();
    let m = p["m_c"] + p["m_p"];
    assert!((s.mass_kg - m).abs() < 1e-12, "{s:?}");
    assert!(
        (s.com_height_m - p["m_p"] * p["l_p"] / m).abs() < 1e-12,
        "{s:?}"
    );
    assert!((s.weight_n() - m * p["g"]).abs() < 1e-9, "{s:?}");
}

/// The parameters of a system choice, by name.
fn params_of(
    choice: &shapeplan_problem::SystemChoice,
) -> std::collections::HashMap<&'static str, f64> {
    choice.info().unwrap().parameters.into_iter().collect()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The pendulum rate is the rate at which the lean grows when nothing balances it, the
/// unstable eigenvalue of the undriven dynamics linearised at rest, against closed forms
/// (docs/montecarlo.md, "Defaults that scale with the robot"): the cart-pole with a free cart,
/// `λ² = g (m_c + m_p) m_p ℓ / ((m_c + m_p)(m_p ℓ² + I_p) − m_p² ℓ²)`, whatever the cart's
/// mass; for a point-mass pole `g (1 + m_p / m_c) / ℓ`, and under a cart a million times the
/// pole's, the simple pendulum's `g / ℓ`. The balancing weight (the steady push per radian of
/// lean) is the pole's weight `m_p g`, not the robot's.
#[test]
fn the_pendulum_rate_is_the_free_cart_pole_s_unstable_eigenvalue() {
    use shapeplan_problem::{SystemChoice, registry};
    for (m_c, m_p, l_p, i_p) in [
        (1.0, 1.0, 0.5, 0.0),
        (2.0, 1.0, 0.5, 0.0),
        (0.3, 1.2, 0.8, 0.05),
        (5.0, 0.2, 0.3, 0.01),
        (1.0e6, 1.0, 0.5, 0.0),
    ] {
        let mut choice = SystemChoice::new(registry::CART_POLE);
        choice.overrides = vec![
            ("m_c".into(), m_c),
            ("m_p".into(), m_p),
            ("l_p".into(), l_p),
            ("I_p".into(), i_p),
        ];
        let g = params_of(&choice)["g"];
        let s = choice.scale().unwrap();
        let m = m_c + m_p;
        let want = g * m * m_p * l_p / (m * (m_p * l_p * l_p + i_p) - (m_p * l_p).powi(2));
        let got = s.pendulum_rate().powi(2);
        assert!(rel(got, want) < 1e-9, "{choice:?}: λ² {got}, want {want}");
        assert!(rel(s.pendulum_length_m(), g / want) < 1e-9, "{s:?}");
        if i_p == 0.0 {
            let point = g * (1.0 + m_p / m_c) / l_p;
            assert!(
                rel(got, point) < 1e-9,
                "{choice:?}: λ² {got}, point mass {point}"
            );
            if m_c > 1e5 {
                assert!(rel(got, g / l_p) < 1e-5, "{choice:?}: λ² {got}, g/ℓ");
                assert!(rel(s.pendulum_length_m(), l_p) < 1e-5, "{s:?}");
            }
        }
        assert!(rel(s.balancing_weight_n, m_p * g) < 1e-9, "{s:?}");
    }
}

/// The ballbots' pendulum rate against the paper's planar model (Sec. III, the `η` of
/// Eqs. 20–23: `η1 = I_w + (m_b + m_w) r_w²`, `η2 = m_b ℓ_b r_w`, `η3 = m_b g ℓ_b`, and the
/// body's `η4 = I_b + m_b ℓ_b²`): with `θ` the ball angle relative to the body, `M` at rest is
/// `[[η1, η1 + η2], [η1 + η2, η1 + 2η2 + η4]]` and `∂G/∂q = diag(0, −η3)`, so with no ball
/// torque `λ² = η1 η3 / (η1 η4 − η2²)`. The 3D ballbot's is the faster of its pitch (`I_yy`)
/// and roll (`I_xx`) planes. The balancing weight: a steady push `F` on the body holds it at
/// `φ = F (r_w + ℓ_b) / (m_b g ℓ_b)` (moments about the contact point).
#[test]
fn the_ballbots_pendulum_rate_is_the_paper_s_planar_model_s() {
    use shapeplan_problem::{SystemChoice, registry};
    for (entry, preset) in [
        (registry::PLANAR_BALLBOT, "ijrr2013"),
        (registry::PLANAR_BALLBOT, "ijrr2014"),
        (registry::BALLBOT, "ijrr2013"),
        (registry::BALLBOT, "ijrr2014"),
    ] {
        let mut choice = SystemChoice::new(entry);
        choice.preset = Some(preset.into());
        let p = params_of(&choice);
        let s = choice.scale().unwrap();
        let eta1 = p["I_w"] + (p["m_b"] + p["m_w"]) * p["r_w"].powi(2);
        let eta2 = p["m_b"] * p["l_b"] * p["r_w"];
        let eta3 = p["m_b"] * p["g"] * p["l_b"];
        let lambda2 = |inertia: f64| {
            let eta4 = inertia + p["m_b"] * p["l_b"].powi(2);
            eta1 * eta3 / (eta1 * eta4 - eta2 * eta2)
        };
        let want = match p.get("Ixx_b") {
            Some(ixx) => lambda2(*ixx).max(lambda2(p["Iyy_b"])),
            None => lambda2(p["Iyy_b"]),
        };
        let got = s.pendulum_rate().powi(2);
        assert!(
            rel(got, want) < 1e-9,
            "{} {preset}: λ² {got}, want {want}",
            entry.name
        );
        let weight = eta3 / (p["r_w"] + p["l_b"]);
        assert!(
            rel(s.balancing_weight_n, weight) < 1e-9,
            "{} {preset}: {s:?}, want W {weight}",
            entry.name
        );
    }
}

/// `x` rounded to 4 significant digits, as docs/montecarlo.md's table of defaults writes it.
fn sig4(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let p = 10f64.powi(3 - x.abs().log10().floor() as i32);
    format!("{}", (x * p).round() / p)
}

/// docs/montecarlo.md's table of the defaults that scale with the robot is the rule's, on every
/// registered system and on nothing else: each row is the system's scale (`m`, `h`, `λ`,
/// `g/λ²`, `W`, to 4 significant digits) and the ranges `montecarlo --system S` uses
/// (`Ranges::for_system`). A system added without its row, or a rule changed without the
/// table, fails here, and the message gives the rows to paste.
#[test]
fn the_table_of_defaults_is_the_rule_s_on_every_system() {
    use shapeplan_montecarlo::Ranges;
    use shapeplan_problem::{SystemChoice, registry};
    let want: Vec<String> = registry::SYSTEMS
        .iter()
        .map(|entry| {
            let choice = SystemChoice::new(entry);
            let s = choice.scale().unwrap();
            let r = Ranges::for_system(&choice).unwrap();
            format!(
                "| {} | {} | {} | {} | {} | {} | {} | {} | {}, {} |",
                entry.name,
                sig4(s.mass_kg),
                sig4(s.com_height_m),
                sig4(s.unstable_rate),
                sig4(s.pendulum_length_m()),
                sig4(s.balancing_weight_n),
                r.push_max,
                r.offset,
                r.noise_angle_deg,
                r.noise_rate_deg_s
            )
        })
        .collect();
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let doc = std::fs::read_to_string(root.join("docs/montecarlo.md")).unwrap();
    let header = "| system | `m` (kg) | `h` (m) | `λ` (1/s) | `g/λ²` (m) | `W` (N) |";
    let at = doc
        .find(header)
        .expect("docs/montecarlo.md: the table of defaults");
    let got: Vec<&str> = doc[at..]
        .lines()
        .skip(2)
        .take_while(|l| l.starts_with('|'))
        .collect();
    assert_eq!(
        got,
        want,
        "docs/montecarlo.md's table of defaults (\"Defaults that scale with the robot\"); the rule's rows:\n{}",
        want.join("\n")
    );
}
