//! Golden outputs: the numbers the CLI prints must not change unless we mean them to.
//!
//! `plan --json` on Table II's problem for every system (samples included), `collocate --json`
//! on the four paper systems, `table2 --json` (its RMSE, iteration, status and violation
//! columns) are compared, bit for bit, with the files under `tests/golden/`, once the fields
//! that measure time are removed. `experiments` is compared with what is committed under
//! `docs/results/` (every CSV and SVG, and experiments.md but for the line that names the
//! output folder), which also keeps those figures reproducible; and `navigate`'s map.svg of
//! examples/maps/room.toml with docs/figures/navigation-room.svg.
//!
//! After an intended change, regenerate with `SHAPEPLAN_BLESS=1 cargo test --release --test
//! tests golden` and review the diff (`git diff --stat tests/golden docs/results`). A new
//! system's file (`plan-NAME.json`) is written, and nothing else rewritten, by
//! `SHAPEPLAN_BLESS=missing cargo test --release --test tests golden` (docs/adding-a-system.md,
//! step 12): files that exist are still compared, so a change to their numbers still fails.
//! Without `SHAPEPLAN_BLESS` a missing file fails, so a fresh clone cannot pass by writing them.

use crate::cli::{run, run_ok, scratch};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// Fields that measure time (they differ on every run).
const VOLATILE: &[&str] = &["wall_time_s", "time_s", "speed_factor"];

fn strip(v: &mut Value) {
    match v {
        Value::Object(m) => {
            m.retain(|k, _| !VOLATILE.contains(&k.as_str()));
            m.values_mut().for_each(strip);
        }
        Value::Array(a) => a.iter_mut().for_each(strip),
        _ => {}
    }
}

fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

/// What `SHAPEPLAN_BLESS` asks for.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Bless {
    /// Unset: compare every file; a missing one fails.
    No,
    /// `missing`: write the files that do not exist yet (a new system's), compare the rest.
    Missing,
    /// Any other value: rewrite every file.
    All,
}

fn bless() -> Bless {
    match std::env::var_os("SHAPEPLAN_BLESS") {
        None => Bless::No,
        Some(v) if v == "missing" => Bless::Missing,
        Some(_) => Bless::All,
    }
}

/// Whether `path` is to be written rather than compared.
fn writes(path: &Path) -> bool {
    writes_in(bless(), path)
}

fn writes_in(mode: Bless, path: &Path) -> bool {
    match mode {
        Bless::No => false,
        Bless::Missing => !path.exists(),
        Bless::All => true,
    }
}

/// The message of a golden file that does not exist.
fn missing(path: &Path, e: std::io::Error) -> String {
    format!(
        "{}: {e} (a new system's golden file: write the missing ones with \
         `SHAPEPLAN_BLESS=missing cargo test --release --test tests golden`)",
        path.display()
    )
}

/// Runs the CLI, strips the volatile fields and compares with (or, blessing, writes)
/// `tests/golden/NAME.json`.
fn check(name: &str, args: &[&str]) {
    let out = run(args);
    assert!(
        out.status.success(),
        "{args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut got: Value = serde_json::from_slice(&out.stdout).expect("valid JSON");
    strip(&mut got);
    let path = golden_dir().join(format!("{name}.json"));
    let text = serde_json::to_string(&got).unwrap() + "\n";
    if writes(&path) {
        std::fs::create_dir_all(golden_dir()).unwrap();
        std::fs::write(&path, text).unwrap();
        return;
    }
    let want = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}", missing(&path, e)));
    if text != want {
        let want: Value = serde_json::from_str(&want).unwrap();
        panic!(
            "{args:?} differs from {}: first difference at {}",
            path.display(),
            first_difference(&got, &want, String::new())
        );
    }
}

/// The JSON path of the first difference between `a` and `b`, with both values.
fn first_difference(a: &Value, b: &Value, at: String) -> String {
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            for (k, v) in x {
                match y.get(k) {
                    Some(w) if w == v => {}
                    Some(w) => return first_difference(v, w, format!("{at}.{k}")),
                    None => return format!("{at}.{k} (only in the output)"),
                }
            }
            format!("{at} (keys only in the golden file)")
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => x
            .iter()
            .zip(y)
            .enumerate()
            .find(|(_, (v, w))| v != w)
            .map(|(i, (v, w))| first_difference(v, w, format!("{at}[{i}]")))
            .unwrap_or(at),
        _ => format!("{at}: output {a}, golden {b}"),
    }
}

/// Every system the CLI knows, by `shapeplan systems --json`.
fn systems() -> Vec<String> {
    let v: Value = serde_json::from_slice(&run(&["systems", "--json"]).stdout).unwrap();
    v["systems"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["name"].as_str().unwrap().to_string())
        .collect()
}

#[test]
fn golden_plan_on_every_system() {
    let systems = systems();
    assert!(systems.len() >= 5, "{systems:?}");
    for s in &systems {
        check(&format!("plan-{s}"), &["plan", "--system", s, "--json"]);
    }
}

#[test]
fn golden_collocate_on_the_paper_systems() {
    for s in ["cart-pole", "planar-ballbot", "ballbot", "ballbot-arms"] {
        check(
            &format!("collocate-{s}"),
            &["collocate", "--system", s, "--json"],
        );
    }
}

#[test]
fn golden_table2() {
    check("table2", &["table2", "--json", "--no-write", "--runs", "1"]);
}

/// `SHAPEPLAN_BLESS=missing` writes a new file only: an existing golden file is compared.
#[test]
fn blessing_missing_files_leaves_the_others_compared() {
    let existing = golden_dir().join("table2.json");
    let new = golden_dir().join("plan-no-such-system.json");
    assert!(existing.is_file() && !new.exists());
    assert!(!writes_in(Bless::No, &existing) && !writes_in(Bless::No, &new));
    assert!(!writes_in(Bless::Missing, &existing) && writes_in(Bless::Missing, &new));
    assert!(writes_in(Bless::All, &existing) && writes_in(Bless::All, &new));
}

/// Every file under `dir`, relative to it, sorted.
fn files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push(p.strip_prefix(dir).unwrap().to_path_buf());
            }
        }
    }
    out.sort();
    out
}

/// experiments.md names the folder it was written to; the committed one says docs/results.
fn normalise(text: &str, out: &Path) -> String {
    text.replace(&out.display().to_string(), "docs/results")
}

#[test]
fn golden_experiments_match_docs_results() {
    let dir = scratch("golden", "experiments");
    run_ok(&["experiments", "--out", dir.to_str().unwrap()]);
    let docs = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/results");
    let generated = files(&dir);
    assert!(generated.len() > 20, "{generated:?}");
    for f in &generated {
        let got = normalise(&std::fs::read_to_string(dir.join(f)).unwrap(), &dir);
        let path = docs.join(f);
        if writes(&path) {
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(&path, got).unwrap();
            continue;
        }
        let want = std::fs::read_to_string(&path)
            .unwrap_or_else(|e| panic!("{}: {e} (`experiments` writes it)", path.display()));
        if got != want {
            let line = got
                .lines()
                .zip(want.lines())
                .position(|(a, b)| a != b)
                .map_or("(length)".to_string(), |i| format!("line {}", i + 1));
            panic!(
                "experiments: {} differs from docs/results at {line}",
                f.display()
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// docs/figures/navigation-room.svg (the README's navigation figure) is what
/// `shapeplan navigate examples/maps/room.toml --out DIR` writes as `DIR/map.svg`.
#[test]
fn golden_navigation_figure_matches_docs_figures() {
    let dir = scratch("golden", "navigation-room");
    run_ok(&[
        "navigate",
        "examples/maps/room.toml",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let got = std::fs::read_to_string(dir.join("map.svg")).unwrap();
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/figures/navigation-room.svg");
    if writes(&path) {
        std::fs::write(&path, &got).unwrap();
    } else {
        let want = std::fs::read_to_string(&path)
            .unwrap_or_else(|e| panic!("{}: {e} (`navigate --out` writes it)", path.display()));
        let line = got
            .lines()
            .zip(want.lines())
            .position(|(a, b)| a != b)
            .map_or("(length)".to_string(), |i| format!("line {}", i + 1));
        assert!(
            got == want,
            "map.svg differs from {} at {line}",
            path.display()
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
