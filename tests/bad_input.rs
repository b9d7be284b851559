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
        want: "m_b: value NaN is not finite",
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
        want: "--to[1]: value inf is not finite",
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
        want: "--to: expected X or X,Y, got 3 values",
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
        want: "--objective: unknown `speed`; allowed: position, acceleration",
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
        want: "setting `epsilon`: NaN must be finite and >= 0",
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
