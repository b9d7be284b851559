//! Bad input, all together: one table across the CLI's flags and scenario files. Every row must
//! exit with status 1, print one `error:` line containing the expected text (which names the
//! field, or the file, line and field), and never panic.

use crate::cli::run;

/// A row: what is wrong, the arguments (`{FILE}` is replaced by the path of a scenario file
/// holding `file`), the file's text (if any), and what the error must say.
struct Row {
    what: &'static str,
    args: &'static [&'static str],
    file: Option<&'static str>,
    want: &'static str,
}

const ROWS: &[Row] = &[
    // The animation's switch in a scenario file.
    Row {
        what: "animate of the wrong type (file)",
        args: &["plan", "--scenario", "{FILE}"],
        file: Some("[output]\nanimate = \"yes\"\n"),
        want: ":2:11: animate: invalid type: string \"yes\", expected a boolean",
    },
    // Non-finite numbers.
    Row {
        what: "non-finite parameter (flag)",
        args: &["plan", "--set", "m_b=nan"],
        file: None,
        want: "--set m_b: must be a finite number",
    },
    Row {
        what: "non-finite parameter (file)",
        args: &["plan", "--scenario", "{FILE}"],
        file: Some("[set]\nm_b = inf\n"),
        want: ":2:7: set.m_b: must be a finite number",
    },
    Row {
        what: "non-finite target (flag)",
        args: &["plan", "--to", "2,inf"],
        file: None,
        want: "--to: inf is not a finite number",
    },
    Row {
        what: "non-finite target (file)",
        args: &["plan", "--scenario", "{FILE}"],
        file: Some("[trajectory]\nkind = \"line\"\nto = [2.0, nan]\nduration = 5.0\n"),
        want: "trajectory.to: NaN is not a finite number",
    },
    Row {
        what: "non-finite duration (flag)",
        args: &["plan", "--duration", "inf"],
        file: None,
        want: "duration",
    },
    // Wrong lengths.
    Row {
        what: "shape vector of the wrong length",
        args: &["inspect", "--system", "ballbot", "--qs", "0.1,0.2,0.3"],
        file: None,
        want: "qs: expected 2 values, got 3",
    },
    Row {
        what: "point of the wrong length (flag)",
        args: &["plan", "--to", "1,2,3"],
        file: None,
        want: "--to: expected [x] or [x, y] (metres), got 3 values",
    },
    Row {
        what: "point of the wrong length (file)",
        args: &["plan", "--scenario", "{FILE}"],
        file: Some("[trajectory]\nkind = \"line\"\nto = [1.0, 2.0, 3.0]\nduration = 5.0\n"),
        want: "trajectory.to: expected [x] or [x, y] (metres), got 3 values",
    },
    Row {
        what: "2D motion on a planar system",
        args: &["plan", "--system", "cart-pole", "--to", "1,1"],
        file: None,
        want: "moves along y (max |y| = 1 m) but cart-pole has one position variable",
    },
    // Unknown names.
    Row {
        what: "unknown system (flag)",
        args: &["plan", "--system", "segway"],
        file: None,
        want: "unknown system `segway`; allowed:",
    },
    Row {
        what: "unknown system (file)",
        args: &["validate", "{FILE}"],
        file: Some("system = \"segway\"\n"),
        want: ":1:10: system: unknown system `segway`; allowed:",
    },
    Row {
        what: "unknown preset",
        args: &["plan", "--preset", "ijrr2099"],
        file: None,
        want: "unknown preset `ijrr2099`",
    },
    Row {
        what: "unknown parameter (file)",
        args: &["validate", "{FILE}"],
        file: Some("[set]\nm_a = 1.0\n"),
        want: ":2:7: set.m_a: unknown parameter `m_a`",
    },
    Row {
        what: "unknown shape set",
        args: &["plan", "--contributions", "legs=1"],
        file: None,
        want: "unknown shape set `legs`",
    },
    Row {
        what: "unknown constrained shape (flag)",
        args: &["plan", "--constrain", "alpha_ly=hold:5"],
        file: None,
        want: "unknown shape `alpha_ly`; allowed: phi_x, phi_y",
    },
    Row {
        what: "unknown trajectory kind (file)",
        args: &["validate", "{FILE}"],
        file: Some("[trajectory]\nkind = \"circle\"\n"),
        want: ":2:8: kind: unknown variant `circle`",
    },
    Row {
        what: "unknown objective (flag)",
        args: &["plan", "--objective", "speed"],
        file: None,
        want: "--objective: unknown variant `speed`, expected `acceleration` or `position`",
    },
    // Ratios that do not sum to 1, or are negative.
    Row {
        what: "ratios not summing to 1 (flag)",
        args: &[
            "plan",
            "--system",
            "ballbot-arms",
            "--contributions",
            "body=0.5,left-arm=0.2",
        ],
        file: None,
        want: "sum to 0.7",
    },
    Row {
        what: "ratios not summing to 1 (file)",
        args: &["validate", "{FILE}"],
        file: Some("system = \"ballbot-arms\"\n[contributions]\nbody = 0.4\n"),
        want: ":2:1: contributions: ratios sum to 0.4, they must sum to 1",
    },
    Row {
        what: "negative ratio (flag)",
        args: &[
            "plan",
            "--system",
            "ballbot-arms",
            "--contributions",
            "body=1.5,left-arm=-0.5",
        ],
        file: None,
        want: "`left-arm` is -0.5; ratios must be >= 0",
    },
    // Joins that are not C⁴.
    Row {
        what: "sequence with a jump (file)",
        args: &["validate", "{FILE}"],
        file: Some(
            "[trajectory]\nkind = \"sequence\"\n\
             [[trajectory.segments]]\nkind = \"line\"\nto = [1.0]\nduration = 3.0\n\
             [[trajectory.segments]]\nkind = \"hold\"\nat = [0.5]\nduration = 1.0\n",
        ),
        want: "join 0 (between segments 0 and 1) is not C4",
    },
    Row {
        what: "Bézier of too low a degree (file)",
        args: &["validate", "{FILE}"],
        file: Some(
            "[trajectory]\nkind = \"bezier\"\npoints = [[0.0], [1.0], [2.0]]\nduration = 5.0\n",
        ),
        want: "degree 2 < 10",
    },
    // Accelerations beyond the linear region.
    Row {
        what: "too fast for the body's linear region (flag)",
        args: &["plan", "--to", "2", "--duration", "1"],
        file: None,
        want: "beyond its linear region of 10°",
    },
    Row {
        what: "too fast for the arms' linear region (file)",
        args: &["validate", "{FILE}"],
        file: Some(
            "system = \"ballbot-arms\"\n[contributions]\nbody = 0.3334\nleft-arm = 0.3333\nright-arm = 0.3333\n",
        ),
        want: "beyond its linear region of 55°",
    },
    // Bounds that cannot be met: the collocation's QP is infeasible, a status and exit 1.
    Row {
        what: "infeasible bounds (collocation, flags)",
        args: &[
            "collocate",
            "--points",
            "21",
            "--rest-at-end",
            "--torque-limit",
            "0.001",
        ],
        file: None,
        want: "collocation ended with status infeasible",
    },
    Row {
        what: "infeasible bounds (collocation, file)",
        args: &["collocate", "--scenario", "{FILE}"],
        file: Some("[collocation]\npoints = 21\nrest_at_end = true\ntorque_limit = 0.001\n"),
        want: "collocation ended with status infeasible",
    },
    Row {
        what: "unknown collocation setting (file)",
        args: &["collocate", "--scenario", "{FILE}"],
        file: Some("[collocation]\nnodes = 21\n"),
        want: ":2:1: nodes: unknown field `nodes`, expected one of",
    },
    Row {
        what: "non-finite collocation weight (flag)",
        args: &["collocate", "--epsilon", "nan"],
        file: None,
        want: "--epsilon: NaN must be finite and >= 0",
    },
    // Sampling that does not fit.
    Row {
        what: "dt not dividing the duration",
        args: &["plan", "--dt", "0.03"],
        file: None,
        want: "does not divide the duration",
    },
    Row {
        what: "zero iteration limit (file)",
        args: &["validate", "{FILE}"],
        file: Some("[planner]\nmax_iters = 0\n"),
        want: ":2:1: planner.max_iters: must be >= 1",
    },
    // Malformed TOML and unknown fields.
    Row {
        what: "malformed TOML",
        args: &["validate", "{FILE}"],
        file: Some("system = \"ballbot\"\n[planner\n"),
        want: ":2:",
    },
    Row {
        what: "unknown top-level field",
        args: &["validate", "{FILE}"],
        file: Some("system = \"ballbot\"\nspeed = 3\n"),
        want: ":2:1: speed: unknown field `speed`, expected one of",
    },
    Row {
        what: "unknown field inside a trajectory",
        args: &["validate", "{FILE}"],
        file: Some("[trajectory]\nkind = \"line\"\nto = [2.0]\nduration = 5.0\nspeed = 1.0\n"),
        want: ":5:1: speed: unknown field `speed`, expected one of `from`, `to`, `duration`, `offset`",
    },
    Row {
        what: "wrong type",
        args: &["validate", "{FILE}"],
        file: Some("[planner]\ndt = \"fast\"\n"),
        want: ":2:6: dt:",
    },
    Row {
        what: "missing file",
        args: &["validate", "/nonexistent/scenario.toml"],
        file: None,
        want: "/nonexistent/scenario.toml: cannot read",
    },
];

#[test]
fn every_bad_input_is_a_typed_error_with_exit_1_and_no_panic() {
    let dir = std::env::temp_dir().join(format!("shapeplan-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut failures = Vec::new();
    for (i, row) in ROWS.iter().enumerate() {
        let path = dir.join(format!("row{i}.toml"));
        if let Some(text) = row.file {
            std::fs::write(&path, text).unwrap();
        }
        let path_text = path.to_str().unwrap().to_string();
        let args: Vec<&str> = row
            .args
            .iter()
            .map(|a| {
                if *a == "{FILE}" {
                    path_text.as_str()
                } else {
                    a
                }
            })
            .collect();
        let out = run(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        let ok = out.status.code() == Some(1)
            && err.starts_with("error: ")
            && err.contains(row.want)
            && !err.contains("panicked");
        if !ok {
            failures.push(format!(
                "{} ({:?}): exit {:?}, stderr `{}`, wanted `{}`",
                row.what,
                row.args,
                out.status.code(),
                err.trim(),
                row.want
            ));
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// What a hostile row must leave in its output folder (`{OUT}`, seeded with an old complete
/// set `plan.csv` = `plan.json` = `old` before the run).
#[derive(Clone, Copy, Debug, PartialEq)]
enum Folder {
    /// The row writes no folder: `{OUT}` is not used.
    Unused,
    /// The old set, byte for byte, and nothing else (no temp files, no journal, no lock).
    Old,
    /// The named file exists (a failed sweep still writes its CSV).
    Has(&'static str),
}

/// One hostile case (issue 12): the arguments (`{FILE}`: a scenario file holding `file`;
/// `{OUT}`: the seeded output folder), the exit code, how the first line of stderr starts,
/// and the folder's state afterwards.
struct Hostile {
    what: &'static str,
    args: Vec<&'static str>,
    file: Option<String>,
    code: i32,
    first_line: &'static str,
    folder: Folder,
}

fn hostile(
    what: &'static str,
    args: &[&'static str],
    file: Option<String>,
    first_line: &'static str,
    folder: Folder,
) -> Hostile {
    Hostile {
        what,
        args: args.to_vec(),
        file,
        code: 1,
        first_line,
        folder,
    }
}

/// A 100 000-character name (issue 22: echoed input is cut).
static LONG_NAME: std::sync::LazyLock<&'static str> =
    std::sync::LazyLock::new(|| Box::leak("z".repeat(100_000).into_boxed_str()));

/// The table: every class of issue 12 (crashes, limits, silent nonsense), with its examples.
fn hostile_cases() -> Vec<Hostile> {
    use Folder::*;
    let bezier = |n: usize| {
        let pts: Vec<String> = (0..n).map(|i| format!("[{}.0, 0.0]", i)).collect();
        format!(
            "[trajectory]\nkind = \"bezier\"\npoints = [{}]\nduration = 10.0\n",
            pts.join(", ")
        )
    };
    vec![
        // Crashes: counts checked before allocating.
        hostile(
            "huge collocation point count",
            &["collocate", "--points", "18446744073709551615", "--out", "{OUT}"],
            None,
            "error: --points: `18446744073709551615` is too large (at most 9223372036854775807)",
            Old,
        ),
        hostile(
            "plan asking for 40 GB",
            &["plan", "--dt", "1e-9", "--out", "{OUT}"],
            None,
            "error: planner.samples: 5000000001 exceeds the cap of 200000; raise it with `--limit samples=N`",
            Old,
        ),
        // Limits, typed, with the remedy.
        hostile(
            "plan taking 49 s and 5.7 GB",
            &["plan", "--dt", "1e-6"],
            None,
            "error: planner.samples: 5000001 exceeds the cap of 200000",
            Unused,
        ),
        hostile(
            "raised sample cap, memory estimate still binds",
            &["plan", "--dt", "1e-6", "--limit", "samples=10000000", "--out", "{OUT}"],
            None,
            "error: planner.samples: 5000001 would need about 6000 MB, beyond the memory cap",
            Old,
        ),
        hostile(
            "endless input file (a device, refused unread)",
            &["validate", "/dev/zero"],
            None,
            "error: /dev/zero: a character device, not a regular file",
            Unused,
        ),
        hostile(
            "input file over a lowered cap",
            &["validate", "--limit", "input-bytes=10", "{FILE}"],
            Some("system = \"ballbot\"\n".into()),
            "error: {FILE}: larger than the input cap of 10 bytes; raise it with `--limit input-bytes=N`",
            Unused,
        ),
        hostile(
            "Bézier curve of thousands of points",
            &["validate", "{FILE}"],
            Some(bezier(5000)),
            "error: {FILE}:3:1: trajectory.points: 5000 exceeds the cap of 200; raise it with `--limit bezier-points=N`",
            Unused,
        ),
        hostile(
            "simulation at 1 GHz",
            &["simulate", "--scenario", "body-line", "--integration-hz", "1e9", "--out", "{OUT}"],
            None,
            "error: simulation.steps: 6000000001 exceeds the cap of 5000000",
            Old,
        ),
        hostile(
            "sweep of 2^64 points",
            &["sweep", "--vary", "duration=2:10:18446744073709551615", "--out", "{OUT}"],
            None,
            "error: --vary duration=2:10:18446744073709551615: 18446744073709551615 exceeds the cap of 10000",
            Old,
        ),
        hostile(
            "unknown limit",
            &["plan", "--limit", "speed=3"],
            None,
            "error: --limit speed: unknown limit; allowed: samples,",
            Unused,
        ),
        hostile(
            "zero limit",
            &["plan", "--limit", "samples=0"],
            None,
            "error: --limit samples: a cap must be at least 1",
            Unused,
        ),
        // No silent nonsense.
        hostile(
            "constrained profile past the trajectory's end",
            &[
                "plan", "--system", "ballbot-arms", "--trajectory", "hold", "--duration", "2",
                "--constrain", "alpha_ly=pulse:-90:1:2:2:2", "--out", "{OUT}",
            ],
            None,
            "error: --constrain alpha_ly=pulse:-90:1:2:2:2: the profile moves until t = 7 s, after the trajectory ends at 2 s",
            Old,
        ),
        hostile(
            "constrained profile past the trajectory's end (file)",
            &["validate", "{FILE}"],
            Some("system = \"ballbot-arms\"\n[trajectory]\nkind = \"hold\"\nduration = 2.0\n[[constrain]]\nshape = \"alpha_ly\"\nprofile = { kind = \"ramp\", deg = -90.0, start = 1.0, rise = 2.0 }\n".into()),
            "error: {FILE}:5:1: constrain[0]: the profile moves until t = 3 s, after the trajectory ends at 2 s",
            Unused,
        ),
        hostile(
            "--duration with bezier43",
            &["plan", "--trajectory", "bezier43", "--duration", "3"],
            None,
            "error: --duration: does not apply here (unknown field `duration`, expected `offset`)",
            Unused,
        ),
        hostile(
            "--to with a hold",
            &["plan", "--trajectory", "hold", "--to", "3"],
            None,
            "error: --to: does not apply here (unknown field `to`, expected one of `at`, `duration`, `offset`)",
            Unused,
        ),
        hostile(
            "extra vector component in a scenario file",
            &["validate", "{FILE}"],
            Some("[trajectory]\nkind = \"hold\"\nat = [1.0, 2.0, 3.0]\nduration = 5.0\n".into()),
            "error: {FILE}:3:1: trajectory.at: expected [x] or [x, y] (metres), got 3 values",
            Unused,
        ),
        hostile(
            "duplicate key in --mismatch",
            &["simulate", "--scenario", "body-line", "--mismatch", "mass=0.1,mass=0.2"],
            None,
            "error: --mismatch: `mass` is given more than once",
            Unused,
        ),
        hostile(
            "duplicate key in --contributions",
            &["plan", "--contributions", "body=0.5,body=0.5"],
            None,
            "error: --contributions: `body` is given more than once",
            Unused,
        ),
        hostile(
            "duplicate value in a sweep list",
            &["sweep", "--vary", "duration=2,2", "--out", "{OUT}"],
            None,
            "error: --vary duration=2,2: `2` is given more than once",
            Old,
        ),
        hostile(
            "validate checks [collocation] at its key",
            &["validate", "{FILE}"],
            Some("system = \"ballbot\"\n\n[collocation]\npoints = 2\n".into()),
            "error: {FILE}:4:1: collocation.points: 2 must be >= 3",
            Unused,
        ),
        hostile(
            "validate checks [simulation] at its key",
            &["validate", "{FILE}"],
            Some("system = \"ballbot\"\n[simulation]\n\nintegration_hz = -5\n".into()),
            "error: {FILE}:4:1: simulation.integration_hz: must be positive and finite, got -5",
            Unused,
        ),
        hostile(
            "two-sample plan",
            &["plan", "--dt", "5", "--out", "{OUT}"],
            None,
            "error: planner.samples: 2 is too few; at least 11 are needed",
            Old,
        ),
        hostile(
            "empty [output] dir",
            &["plan", "--scenario", "{FILE}"],
            Some("system = \"ballbot\"\n[output]\ndir = \"\"\n".into()),
            "error: {FILE}:3:1: output.dir: must name a folder (`.` for the working directory), got an empty string",
            Unused,
        ),
        hostile(
            "Γ evaluates to NaN",
            &["inspect", "--system", "ballbot", "--qs", "1e200,0", "--qs-dot", "1e200,0"],
            None,
            "error: gamma[0]: value NaN is not finite",
            Unused,
        ),
        hostile(
            "sweep with a failed point: exit 1, CSV written",
            &["sweep", "--system", "cart-pole", "--vary", "duration=2,5", "--out", "{OUT}"],
            None,
            "error: sweep: 1 of 2 grid points failed",
            Has("sweep.csv"),
        ),
        // Monte Carlo studies (issue 13): every check before a trial runs, no summary written.
        hostile(
            "montecarlo shard 0/4",
            &["montecarlo", "--shard", "0/4", "--out", "{OUT}"],
            None,
            "error: --shard: K must be in 1..=4, got 0",
            Old,
        ),
        hostile(
            "montecarlo shard 5/4",
            &["montecarlo", "--shard", "5/4", "--out", "{OUT}"],
            None,
            "error: --shard: K must be in 1..=4, got 5",
            Old,
        ),
        hostile(
            "montecarlo shard of non-numbers",
            &["montecarlo", "--shard", "a/b", "--out", "{OUT}"],
            None,
            "error: --shard: expected K/N with whole numbers 1 ≤ K ≤ N, got `a/b`",
            Old,
        ),
        hostile(
            "montecarlo shard N = 0",
            &["montecarlo", "--shard", "1/0", "--out", "{OUT}"],
            None,
            "error: --shard: N must be at least 1, got 0",
            Old,
        ),
        hostile(
            "montecarlo with no trials",
            &["montecarlo", "--trials", "0", "--out", "{OUT}"],
            None,
            "error: --trials: must be at least 1, got 0",
            Old,
        ),
        hostile(
            "montecarlo trials beyond the cap",
            &["montecarlo", "--trials", "1000000", "--out", "{OUT}"],
            None,
            "error: --trials: 1000000 exceeds the cap of 100000; raise it with `--limit monte-carlo-trials=N`",
            Old,
        ),
        hostile(
            "montecarlo negative push magnitude",
            &["montecarlo", "--push-max", "-5", "--out", "{OUT}"],
            None,
            "error: --push-max: must be non-negative and finite, got -5",
            Old,
        ),
        hostile(
            "montecarlo non-finite mismatch",
            &["montecarlo", "--mismatch-max", "nan", "--out", "{OUT}"],
            None,
            "error: --mismatch-max: must be in [0, 0.9), got NaN",
            Old,
        ),
        hostile(
            "montecarlo negative noise",
            &["montecarlo", "--noise", "0.05,-1", "--out", "{OUT}"],
            None,
            "error: --noise: rate_deg_s: must be non-negative and finite, got -1",
            Old,
        ),
        hostile(
            "montecarlo merge of a folder that is no shard",
            &["montecarlo", "merge", "{OUT}", "--out", "{OUT}/merged"],
            None,
            "error: {OUT}/manifest.json: cannot read",
            Old,
        ),
        // Issue 22 (helper `safe`): the loop, the study's files and every reader. Kept together;
        // the FIFO, device and tampered-shard cases that need a prepared folder are in
        // `issue_22_*` below, and tools/hostile-attack.py runs 200 more.
        hostile(
            "replan horizon of 1e12 s",
            &["simulate", "--scenario", "body-line", "--replan", "50", "--replan-horizon", "1e12", "--out", "{OUT}"],
            None,
            "error: simulation.replan.horizon: 100000000000001 exceeds the cap of 200000; raise it with `--limit samples=N`",
            Old,
        ),
        hostile(
            "replan blend of 1e15 s",
            &["simulate", "--scenario", "body-line", "--replan", "50", "--replan-blend", "1e15", "--out", "{OUT}"],
            None,
            "error: simulation.replan.blend: 100000000000000000 exceeds the cap",
            Old,
        ),
        hostile(
            "replan hold blend of 1e15 s",
            &["simulate", "--scenario", "body-line", "--replan", "50", "--replan-hold-blend", "1e15", "--out", "{OUT}"],
            None,
            "error: simulation.replan.hold_blend: 100000000000000000 exceeds the cap",
            Old,
        ),
        hostile(
            "validate a file whose every run would abort on its replan horizon",
            &["validate", "{FILE}"],
            Some("[simulation]\nreplan = { hz = 50.0, horizon = 1e12 }\n".into()),
            "error: simulation.replan.horizon: 100000000000001 exceeds the cap",
            Unused,
        ),
        hostile(
            "validate collocation points 99999999999",
            &["validate", "{FILE}"],
            Some("[collocation]\npoints = 99999999999\n".into()),
            "error: collocation.points: 99999999999 exceeds the cap of 2000",
            Unused,
        ),
        hostile(
            "replan period longer than the run",
            &["simulate", "--scenario", "body-line", "--replan", "0.05", "--out", "{OUT}"],
            None,
            "error: simulation.replan.hz: a replan period of 20 s is not shorter than the run (6 s): no replan would happen",
            Old,
        ),
        hostile(
            "a 1 ms replan horizon",
            &["simulate", "--scenario", "body-line", "--replan", "50", "--replan-horizon", "0.001"],
            None,
            "error: simulation.replan.horizon: a window of 0.001 s is 1 plan samples at dt = 0.01 s; a replan needs at least 11",
            Unused,
        ),
        hostile(
            "a 1e-300 s blend",
            &["simulate", "--scenario", "body-line", "--replan", "50", "--replan-horizon", "2", "--replan-blend", "1e-300"],
            None,
            "error: simulation.replan.blend: 1e-300 s is shorter than one plan step (dt = 0.01 s)",
            Unused,
        ),
        hostile(
            "a 1e-300 s hold blend",
            &["simulate", "--scenario", "body-line", "--replan", "50", "--replan-horizon", "2", "--replan-hold-blend", "1e-300"],
            None,
            "error: simulation.replan.hold_blend: 1e-300 s is shorter than one plan step (dt = 0.01 s)",
            Unused,
        ),
        hostile(
            "prediction under measured timing",
            &["validate", "{FILE}"],
            Some("[simulation]\nreplan = { hz = 50.0, predict = true }\n".into()),
            "error: {FILE}:2:23: simulation.replan.predict: applies to timing = \"budget\" only",
            Unused,
        ),
        hostile(
            "a shape held at 1e6 degrees",
            &["plan", "--constrain", "phi_x=hold:1e6", "--out", "{OUT}"],
            None,
            "error: --constrain phi_x=hold:1e6: deg = 1000000° is beyond a shape's range of ±180°",
            Old,
        ),
        hostile(
            "a ramp with rise = 0 names the rise",
            &["plan", "--system", "ballbot-arms", "--constrain", "alpha_ly=ramp:10:0:0"],
            None,
            "error: --constrain alpha_ly=ramp:10:0:0: rise = 0 s must be finite and > 0",
            Unused,
        ),
        hostile(
            "study offsets of 1000 km",
            &["montecarlo", "--offset-max", "1e6", "--out", "{OUT}"],
            None,
            "error: --offset-max: must be at most 10 m (an initial offset beyond the study's scale), got 1000000",
            Old,
        ),
        hostile(
            "a 0.001 Hz control rate names control_hz",
            &["simulate", "--scenario", "body-line", "--control-hz", "0.001", "--integration-hz", "2"],
            None,
            "error: --control-hz: the balancing controller cannot be designed at 0.001 Hz",
            Unused,
        ),
        hostile(
            "an --out that is a file",
            &["plan", "--out", "{OUT}/plan.csv"],
            None,
            "error: {OUT}/plan.csv: is a file, not a folder: outputs go into a folder",
            Old,
        ),
        hostile(
            "an --out under a device, found before any trial",
            &["montecarlo", "--trials", "1000", "--out", "/dev/full/x"],
            None,
            "error: /dev/full: is a character device, not a folder",
            Unused,
        ),
        hostile(
            "a sweep's --out under a device, found before any plan",
            &["sweep", "--vary", "duration=2:10:400", "--out", "/dev/full/x"],
            None,
            "error: /dev/full: is a character device, not a folder",
            Unused,
        ),
        hostile(
            "table2's --out under a device, found before any solve",
            &["table2", "--out", "/dev/full/x/table2.md"],
            None,
            "error: /dev/full: is a character device, not a folder",
            Unused,
        ),
        hostile(
            "animate --out a device node",
            &["animate", "{OUT}/clash/plan.json", "--out", "/dev/full"],
            None,
            "error: /dev/full: a character device is where this output file must go",
            Old,
        ),
        hostile(
            "merge --out one of its inputs",
            &["montecarlo", "merge", "{OUT}", "--out", "{OUT}"],
            None,
            "error: --out: {OUT} is one of the shard folders being merged",
            Old,
        ),
        hostile(
            "a 100 000-character system name is cut",
            &["plan", "--system", *LONG_NAME],
            None,
            "error: --system: unknown system `zzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzz… (100000 characters)`",
            Unused,
        ),
        hostile(
            "a scenario file that is a folder",
            &["validate", "{OUT}"],
            None,
            "error: {OUT}: a folder, not a file (name a file in it)",
            Old,
        ),
        // Issue 21's "Why": one description of a run, nothing given dropped without a word
        // (each with a Python twin in crates/python/tests/test_issue21.py).
        hostile(
            "issue 21: montecarlo refuses the file's [simulation] push",
            &["montecarlo", "--scenario", "{FILE}", "--out", "{OUT}"],
            Some("system = \"cart-pole\"\n[simulation]\npush = { force = [20.0], start = 1.0, duration = 0.5 }\n".into()),
            "error: {FILE}:3:1: simulation.push: not used by `shapeplan montecarlo` (each trial's push is drawn from montecarlo.push_max and montecarlo.push_duration)",
            Old,
        ),
        hostile(
            "issue 21: montecarlo refuses the file's [simulation] mismatch",
            &["montecarlo", "--scenario", "{FILE}", "--out", "{OUT}"],
            Some("[simulation]\nmismatch = { mass = 0.1 }\n".into()),
            "error: {FILE}:2:1: simulation.mismatch: not used by `shapeplan montecarlo` (each trial's mismatch is drawn within montecarlo.mismatch_max)",
            Old,
        ),
        hostile(
            "issue 21: montecarlo refuses the file's [simulation] noise",
            &["montecarlo", "--scenario", "{FILE}", "--out", "{OUT}"],
            Some("[simulation]\nnoise = {}\n".into()),
            "error: {FILE}:2:1: simulation.noise: not used by `shapeplan montecarlo` (the study's noise is montecarlo.noise)",
            Old,
        ),
        hostile(
            "issue 21: montecarlo refuses the file's [simulation] offset",
            &["montecarlo", "--scenario", "{FILE}", "--out", "{OUT}"],
            Some("[simulation]\noffset = [0.05, 0.0]\n".into()),
            "error: {FILE}:2:1: simulation.offset: not used by `shapeplan montecarlo` (each trial's offset is drawn within montecarlo.offset_max)",
            Old,
        ),
        hostile(
            "issue 21: montecarlo refuses the file's [simulation] open_loop",
            &["montecarlo", "--scenario", "{FILE}", "--out", "{OUT}"],
            Some("[simulation]\nopen_loop = true\n".into()),
            "error: {FILE}:2:1: simulation.open_loop: not used by `shapeplan montecarlo` (the study runs every architecture, with and without the outer loop)",
            Old,
        ),
        hostile(
            "issue 21: montecarlo refuses measured replan timing",
            &["montecarlo", "--scenario", "{FILE}", "--out", "{OUT}"],
            Some("[simulation]\nreplan = { hz = 10.0, timing = \"measured\" }\n".into()),
            "error: {FILE}:2:23: simulation.replan.timing: montecarlo charges every replan the budget",
            Old,
        ),
        hostile(
            "issue 21: montecarlo refuses an output it does not write",
            &["montecarlo", "--scenario", "{FILE}", "--out", "{OUT}"],
            Some("[output]\nanimate = true\n".into()),
            "error: {FILE}:2:1: output.animate: not used by `shapeplan montecarlo` (it writes no animation)",
            Old,
        ),
        hostile(
            "issue 21: the phased scenario is no document",
            &["montecarlo", "--scenario", "arms-lateral", "--out", "{OUT}"],
            None,
            "error: arms-lateral: is planned in two phases, one per arm (Sec. V-B), which no scenario document describes",
            Old,
        ),
        hostile(
            "issue 21: simulate's noise in the old SEED form",
            &["simulate", "--scenario", "body-line", "--noise", "1", "--out", "{OUT}"],
            None,
            "error: --noise: expected off or ANGLE_DEG,RATE_DEG_S, got 1 values",
            Old,
        ),
        Hostile {
            code: 2,
            ..hostile(
                "issue 21: friction is a value, not a switch",
                &["montecarlo", "--out", "{OUT}", "--friction"],
                None,
                "error: a value is required for '--friction <own|off|COULOMB,VISCOUS>'",
                Old,
            )
        },
        hostile(
            "issue 21: a seed that is no u64",
            &["simulate", "--scenario", "body-line", "--noise", "0.05,0.5", "--seed", "18446744073709551616"],
            None,
            "error: --seed: `18446744073709551616` is not a seed (a whole number from 0 to 18446744073709551615)",
            Unused,
        ),
        hostile(
            "issue 21: a seed without noise",
            &["simulate", "--scenario", "body-line", "--seed", "3"],
            None,
            "error: --seed: seeds the sensor noise, which is off: give noise too",
            Unused,
        ),
        hostile(
            "issue 21: a y offset on a planar system (file)",
            &["validate", "{FILE}"],
            Some("system = \"cart-pole\"\n[simulation]\noffset = [0.0, 5.0]\n".into()),
            "error: {FILE}:3:1: simulation.offset: cart-pole has one position coordinate (x): the offset along y is 5, it must be 0 or left out",
            Unused,
        ),
        hostile(
            "issue 21: a y push on a planar system (flag)",
            &["simulate", "--system", "cart-pole", "--to", "1", "--push", "0,20,1,0.5"],
            None,
            "error: --push: cart-pole has one position coordinate (x): the force along y is 20, it must be 0 or left out",
            Unused,
        ),
        hostile(
            "issue 21: animate --preset without --system",
            &["animate", "{OUT}", "--preset", "bogus", "--set", "m_b=-5"],
            None,
            "error: --preset: applies to the system --system names; give --system too",
            Old,
        ),
        hostile(
            "issue 21: animate checks the system it is given",
            &["animate", "{OUT}", "--system", "ballbot", "--set", "m_b=-5"],
            None,
            "error: --set m_b: parameter `m_b` = -5: must be > 0",
            Old,
        ),
        hostile(
            "issue 21: table2 --out with --no-write",
            &["table2", "--out", "{OUT}/table2.md", "--no-write"],
            None,
            "error: --out: names a file that is not written (table2.write = false, `--no-write`)",
            Old,
        ),
        hostile(
            "issue 21: a parameter set twice",
            &["plan", "--set", "m_b=1", "--set", "m_b=2", "--out", "{OUT}"],
            None,
            "error: --set m_b: given more than once",
            Old,
        ),
        hostile(
            "issue 21: a limit raised twice",
            &["plan", "--limit", "samples=10", "--limit", "samples=100000", "--out", "{OUT}"],
            None,
            "error: --limit samples: given more than once",
            Old,
        ),
        Hostile {
            code: 2,
            ..hostile(
                "issue 21: a one-value flag given twice",
                &["plan", "--dt", "0.01", "--dt", "0.02", "--out", "{OUT}"],
                None,
                "error: the argument '--dt <X>' cannot be used multiple times",
                Old,
            )
        },
        hostile(
            "issue 21: the mismatch bound in the user's units",
            &["montecarlo", "--mismatch-max", "90", "--out", "{OUT}"],
            None,
            "error: --mismatch-max: must be in [0, 0.9), got 90",
            Old,
        ),
        hostile(
            "issue 21: the noise in the user's degrees",
            &["simulate", "--scenario", "body-line", "--noise", "1,-1", "--out", "{OUT}"],
            None,
            "error: --noise: rate_deg_s: must be non-negative and finite, got -1",
            Old,
        ),
        // Outputs: a write failing halfway leaves the old set.
        hostile(
            "a folder where an output file must go",
            &["plan", "--out", "{OUT}/clash"],
            None,
            "error: {OUT}/clash/plan.csv: a folder is where this output file must go",
            Unused,
        ),
    ]
}

#[test]
fn every_hostile_case_has_its_exit_code_first_stderr_line_and_folder_state() {
    let dir = std::env::temp_dir().join(format!("shapeplan-hostile-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let mut failures = Vec::new();
    for (i, row) in hostile_cases().into_iter().enumerate() {
        let case = dir.join(format!("case{i}"));
        let out_dir = case.join("out");
        std::fs::create_dir_all(&out_dir).unwrap();
        for f in ["plan.csv", "plan.json"] {
            std::fs::write(out_dir.join(f), "old").unwrap();
        }
        // For the clash row: `clash/plan.csv` is a folder.
        std::fs::create_dir_all(out_dir.join("clash/plan.csv")).unwrap();
        std::fs::write(out_dir.join("clash/plan.json"), "old").unwrap();
        let file = case.join("scenario.toml");
        if let Some(text) = &row.file {
            std::fs::write(&file, text).unwrap();
        }
        let (file_s, out_s) = (
            file.to_str().unwrap().to_string(),
            out_dir.to_str().unwrap().to_string(),
        );
        let args: Vec<String> = row
            .args
            .iter()
            .map(|a| a.replace("{FILE}", &file_s).replace("{OUT}", &out_s))
            .collect();
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let out = run(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        let first = err.lines().next().unwrap_or("");
        let mut wrong = Vec::new();
        if out.status.code() != Some(row.code) {
            wrong.push(format!("exit {:?}, wanted {}", out.status.code(), row.code));
        }
        let want = row
            .first_line
            .replace("{FILE}", &file_s)
            .replace("{OUT}", &out_s);
        if !first.starts_with(&want) || err.contains("panicked") {
            wrong.push(format!("stderr `{}`, wanted `{want}…`", err.trim()));
        }
        let mut names: Vec<String> = std::fs::read_dir(&out_dir)
            .unwrap()
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n != "clash")
            .collect();
        names.sort();
        let old = names == ["plan.csv", "plan.json"]
            && ["plan.csv", "plan.json"]
                .iter()
                .all(|f| std::fs::read_to_string(out_dir.join(f)).unwrap() == "old");
        let clash_old = std::fs::read_to_string(out_dir.join("clash/plan.json")).unwrap() == "old"
            && std::fs::read_dir(out_dir.join("clash")).unwrap().count() == 2;
        let folder_ok = match row.folder {
            Folder::Unused | Folder::Old => old && clash_old,
            Folder::Has(f) => out_dir.join(f).is_file(),
        };
        if !folder_ok {
            wrong.push(format!(
                "output folder holds {names:?} (clash intact: {clash_old})"
            ));
        }
        if !wrong.is_empty() {
            failures.push(format!(
                "{} ({:?}): {}",
                row.what,
                row.args,
                wrong.join("; ")
            ));
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn a_full_stdout_is_one_error_line_and_exit_1_and_a_full_stderr_stops_nothing() {
    use std::process::{Command, Stdio};
    let full = || {
        std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap()
    };
    // Results that cannot be delivered: a failed run, one line on stderr, no panic.
    let out = Command::new(env!("CARGO_BIN_EXE_shapeplan"))
        .args(["plan"])
        .stdout(Stdio::from(full()))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert_eq!(
        err,
        "error: writing the results to stdout: No space left on device (os error 28)\n"
    );
    // Notes that cannot be written: the sweep still runs, writes its CSV and succeeds.
    let dir = std::env::temp_dir().join(format!("shapeplan-fullerr-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = Command::new(env!("CARGO_BIN_EXE_shapeplan"))
        .args([
            "sweep",
            "--vary",
            "duration=4,5",
            "--out",
            dir.to_str().unwrap(),
        ])
        .stderr(Stdio::from(full()))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    assert!(dir.join("sweep.csv").is_file());
    let _ = std::fs::remove_dir_all(&dir);
    // A reader that stops early: a quiet stop, exit 0, nothing on stderr.
    let mut child = Command::new(env!("CARGO_BIN_EXE_shapeplan"))
        .args(["plan", "--json"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Issue 22 (helper `safe`): FIFOs and devices where a file is read are refused at once, by
/// every reader (scenario files, animate's files, a shard's files); and tampered shards are
/// refused naming the shard's file and the field.
#[test]
fn issue_22_fifos_devices_and_tampered_shards_are_refused_at_once_naming_the_file() {
    use std::time::{Duration, Instant};
    let dir = std::env::temp_dir().join(format!("shapeplan-issue22-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let fifo = |p: &std::path::Path| {
        let c = std::ffi::CString::new(p.to_str().unwrap()).unwrap();
        // SAFETY: a valid NUL-terminated path; mkfifo only creates a file.
        assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
    };
    let d = |p: &str| dir.join(p).to_str().unwrap().to_string();
    let check = |args: &[&str], want: &str| {
        let t = Instant::now();
        let out = run(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            t.elapsed() < Duration::from_secs(60),
            "{args:?} took {:?}",
            t.elapsed()
        );
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(
            err.lines().count() == 1 && err.starts_with("error: ") && err.contains(want),
            "{args:?}: `{err}`, wanted `{want}`"
        );
    };
    fifo(&dir.join("f.toml"));
    for cmd in [
        &["validate"][..],
        &["plan", "--scenario"],
        &["simulate", "--scenario"],
    ] {
        let mut args = cmd.to_vec();
        let f = d("f.toml");
        args.push(&f);
        check(&args, "f.toml: a FIFO (named pipe), not a regular file");
    }
    // navigate (issue 25): its file, and its output checked before the search and the plans.
    check(
        &["navigate", &d("f.toml")],
        "f.toml: (file): a FIFO (named pipe), not a regular file",
    );
    let room = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/maps/room.toml");
    check(
        &["navigate", room, "--out", "/dev/full/x"],
        "error: /dev/full: is a character device, not a folder",
    );
    fifo(&dir.join("plan.json"));
    check(
        &["animate", &d("plan.json")],
        "plan.json: file: a FIFO (named pipe)",
    );
    check(
        &["validate", "/dev/urandom"],
        "/dev/urandom: a character device, not a regular file",
    );
    // A study of 2 trials in 2 shards, then tampered copies.
    let small = [
        "--to",
        "0.5",
        "--duration",
        "2",
        "--trials",
        "2",
        "--push-max",
        "10",
    ];
    for k in 1..=2 {
        let mut args = vec!["montecarlo"];
        args.extend(small);
        let (shard, out) = (format!("{k}/2"), d(&format!("s{k}")));
        args.extend(["--shard", &shard, "--out", &out]);
        let o = run(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let (s1, s2, whole) = (d("s1"), d("s2"), d("whole"));
    let merge: [&str; 6] = ["montecarlo", "merge", &s1, &s2, "--out", &whole];
    let edit = |file: &str, f: &dyn Fn(String) -> String| {
        let p = dir.join("s2").join(file);
        let text = std::fs::read_to_string(&p).unwrap();
        std::fs::write(&p, f(text.clone())).unwrap();
        text
    };
    let restore =
        |file: &str, text: String| std::fs::write(dir.join("s2").join(file), text).unwrap();
    // A negative final error (column 15 of row 2).
    let t = edit("trials.csv", &|t| {
        let mut lines: Vec<String> = t.lines().map(str::to_string).collect();
        let mut f: Vec<&str> = lines[1].split(',').collect();
        f[14] = "-0.5";
        lines[1] = f.join(",");
        lines.join("\n") + "\n"
    });
    check(
        &merge,
        "s2/trials.csv:2: final_error_m: -0.5 is outside [0, inf]",
    );
    restore("trials.csv", t);
    // Two rows swapped.
    let t = edit("trials.csv", &|t| {
        let mut lines: Vec<&str> = t.lines().collect();
        lines.swap(1, 2);
        lines.join("\n") + "\n"
    });
    check(
        &merge,
        "s2/trials.csv:2: trial 1 under fig4 where trial 1 under open-loop belongs (rows out of order?)",
    );
    restore("trials.csv", t);
    // An edit that keeps every number in range is caught by the hash.
    let t = edit("trials.csv", &|t| t.replacen(",completed,", ",fell,", 1));
    check(
        &merge,
        "s2/trials.csv: its content differs from the hash manifest.json records",
    );
    restore("trials.csv", t);
    // NaN timings.
    let t = edit("timing.csv", &|t| {
        let mut lines: Vec<String> = t.lines().map(str::to_string).collect();
        let mut f: Vec<&str> = lines[3].split(',').collect();
        f[3] = "NaN";
        lines[3] = f.join(",");
        lines.join("\n") + "\n"
    });
    check(
        &merge,
        "s2/timing.csv:4: replan_max_ms: expected a finite time >= 0, got `NaN`",
    );
    restore("timing.csv", t);
    // Another system's name, changed settings.
    let m = edit("manifest.json", &|m| {
        m.replace("\"system\": \"ballbot\"", "\"system\": \"ballbot-arms\"")
    });
    check(
        &merge,
        "s2/manifest.json: system: `ballbot-arms` is not the system of the study's settings",
    );
    restore("manifest.json", m);
    let m = edit("manifest.json", &|m| m.replacen("trials=2", "trials=3", 1));
    check(
        &merge,
        "s2/manifest.json: settings: do not match settings_hash",
    );
    restore("manifest.json", m);
    // The trial cap is honoured.
    let mut args = merge.to_vec();
    args.extend(["--limit", "monte-carlo-trials=1"]);
    check(&args, "monte-carlo.trials: 2 exceeds the cap of 1");
    // A FIFO where a shard's table should be.
    std::fs::remove_file(dir.join("s2/timing.csv")).unwrap();
    fifo(&dir.join("s2/timing.csv"));
    check(
        &merge,
        "s2/timing.csv: a FIFO (named pipe), not a regular file",
    );
    assert!(!dir.join("whole/summary.json").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Issue 22: the documented `shapeplan animate sim/signals.csv --out carry.html` (a bare file
/// name: the working directory) works, and an animate of a folder a killed run left
/// mid-commit finishes the commit first.
#[test]
fn issue_22_animate_with_a_bare_out_and_of_a_folder_mid_commit() {
    let dir = std::env::temp_dir().join(format!("shapeplan-issue22-anim-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let bin = env!("CARGO_BIN_EXE_shapeplan");
    let ok = |args: &[&str]| {
        let o = std::process::Command::new(bin)
            .args(args)
            .current_dir(&dir)
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    };
    ok(&["plan", "--system", "cart-pole", "--out", "cp"]);
    ok(&["simulate", "--scenario", "body-line", "--out", "sim"]);
    ok(&["animate", "sim/signals.csv", "--out", "carry.html"]);
    assert!(dir.join("carry.html").is_file());
    // A journal left by a SIGKILL after the commit point: finished, then read.
    let commit = dir.join("cp").join(shapeplan_report::atomic::COMMIT);
    std::fs::create_dir_all(&commit).unwrap();
    std::fs::copy(dir.join("cp/plan.json"), commit.join("plan.json")).unwrap();
    ok(&["animate", "cp"]);
    assert!(!commit.exists(), "the unfinished commit was not finished");
    std::fs::remove_dir_all(&dir).unwrap();
}
