//! Every command line README.md and docs/*.md show is run (issue 22, item 7): a documented
//! example cannot fail unnoticed. The command lines are the fenced code blocks' lines that
//! start with `shapeplan ` or `cargo run --release -- ` (continuations joined); each runs, in
//! the order of its page, through `sh` in a scratch folder per page (with `examples/` linked),
//! and must exit 0 (or 1 where [`EXIT_1`] says the docs say so). A command too long for the test command, or one that names the reader's
//! own files, is listed in [`INSTEAD`] with what runs in its place and why; an entry that no
//! longer matches a documented command fails the test, so the list stays in step with the
//! docs.

use std::path::{Path, PathBuf};
use std::process::Command;

/// Documented commands (as the page writes them, comment cut) that run differently here: the
/// replacement (`shapeplan` is the binary under test; `None`: not run) and why.
const INSTEAD: &[(&str, Option<&str>, &str)] = &[
    (
        "cargo run --release -- experiments --out docs/results",
        None,
        "minutes of CPU; tests/golden.rs runs `experiments` and compares docs/results",
    ),
    (
        "cargo run --release -- table2",
        Some("shapeplan table2 --runs 1 --points 21"),
        "five timed runs of four collocations: one run of a coarse grid here",
    ),
    (
        "cargo run --release -- montecarlo --trials 100 --out out/mc",
        Some("shapeplan montecarlo --trials 2 --out out/mc"),
        "100 trials: 2 here",
    ),
    (
        "shapeplan montecarlo --to 1,1 --duration 4 --trials 1000 --out out/mc",
        Some("shapeplan montecarlo --to 1,1 --duration 4 --trials 2 --out out/mc"),
        "1000 trials: 2 here",
    ),
    (
        "shapeplan montecarlo --scenario examples/scenarios/montecarlo-body-arms.toml --trials 100",
        None,
        "the body-arms replans take tens of seconds a trial",
    ),
    (
        "shapeplan montecarlo --trials 1000 --shard 3/8 --out shards/3",
        Some(
            "for k in 1 2 3 4 5 6 7 8; do shapeplan montecarlo --trials 8 --shard $k/8 \
             --out shards/$k || exit 1; done",
        ),
        "every shard of 8 trials, so that the merge below has them all",
    ),
    (
        "shapeplan --limit monte-carlo-trials=\"$trials\" montecarlo --to 1,1 --duration 4 \
         --trials \"$trials\" --seed 1 --shard \"$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT\" \
         --out \"shards/$SLURM_ARRAY_TASK_ID\"",
        None,
        "a Slurm array job's line (its variables are the job's; tools/slurm, which CI submits)",
    ),
    (
        "shapeplan --limit monte-carlo-trials=\"$1\" montecarlo merge shards/* --out study",
        None,
        "the Slurm merge job's line (`$1` is the job's argument)",
    ),
    (
        "shapeplan --limit monte-carlo-trials=1000000 montecarlo",
        None,
        "the first line of a Kubernetes job's command list",
    ),
    (
        "shapeplan --limit monte-carlo-trials=1000000 montecarlo merge /results/shards/* --out \
         /results/study",
        None,
        "a cluster job's folders",
    ),
    (
        "shapeplan plan --scenario my.toml",
        None,
        "my.toml is the reader's own file",
    ),
    (
        "cargo run --release -- animate plan.csv --system cart-pole",
        Some("cp out/cp/plan.csv plan.csv && shapeplan animate plan.csv --system cart-pole"),
        "a plan.csv alone: the one `plan --out out/cp` wrote above",
    ),
];

/// Documented commands that end with exit 1 by design, and where the docs say so.
const EXIT_1: &[(&str, &str)] = &[
    (
        "cargo run --release -- sweep --vary duration=2:10:17 --vary system=cart-pole,ballbot,ballbot-arms",
        "docs/sweeps.md: the short durations leave the linear region; the sweep writes its CSV and exits 1",
    ),
    (
        "shapeplan sweep --vary duration=2:10:17 --vary system=cart-pole,ballbot,ballbot-arms",
        "docs/sweeps.md, as above",
    ),
    (
        "shapeplan sweep --system ballbot-arms --vary body-share=1,0.9,0.5",
        "docs/sweeps.md: the body-only point leaves the linear region",
    ),
    (
        "shapeplan sweep --vary duration=2:10:17 --vary \
         system=cart-pole,planar-ballbot,ballbot,ballbot-arms,two-wheeled --out out/flagship",
        "docs/sweeps.md, as above",
    ),
];

/// The documented command lines of one page, in order.
fn commands(page: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut fenced = false;
    let mut pending: Option<String> = None;
    for line in page.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if !fenced {
            continue;
        }
        let text = line.trim();
        let text = text.strip_prefix("$ ").unwrap_or(text);
        let start = pending.is_some()
            || text.starts_with("shapeplan ")
            || text.starts_with("cargo run --release -- ");
        if !start {
            continue;
        }
        let part = text.trim_end_matches('\\').trim_end();
        let joined = match pending.take() {
            Some(p) => format!("{p} {part}"),
            None => part.to_string(),
        };
        if text.ends_with('\\') {
            pending = Some(joined);
        } else {
            out.push(cut_comment(&joined));
        }
    }
    out
}

/// The command without its trailing `# comment`.
fn cut_comment(line: &str) -> String {
    match line.find(" #") {
        Some(i) => line[..i].trim_end().to_string(),
        None => line.trim_end().to_string(),
    }
}

/// The pages: README.md and docs/*.md.
fn pages(root: &Path) -> Vec<PathBuf> {
    let mut p: Vec<PathBuf> = std::fs::read_dir(root.join("docs"))
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    p.sort();
    p.insert(0, root.join("README.md"));
    p
}

#[test]
fn every_command_line_of_the_docs_runs() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let bin = env!("CARGO_BIN_EXE_shapeplan");
    let scratch = std::env::temp_dir().join(format!("shapeplan-docs-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&scratch);
    let mut used = vec![false; INSTEAD.len()];
    let mut used_exit = vec![false; EXIT_1.len()];
    let mut jobs = Vec::new();
    for page in pages(root) {
        let cmds = commands(&std::fs::read_to_string(&page).unwrap());
        if cmds.is_empty() {
            continue;
        }
        let mut run = Vec::new();
        for c in cmds {
            if let Some(i) = EXIT_1.iter().position(|(d, _)| *d == c) {
                used_exit[i] = true;
            }
            match INSTEAD.iter().position(|(doc, _, _)| *doc == c) {
                Some(i) => {
                    used[i] = true;
                    if let Some(r) = INSTEAD[i].1 {
                        run.push((c, r.to_string()));
                    }
                }
                None => run.push((c.clone(), c)),
            }
        }
        let dir = scratch.join(page.file_stem().unwrap());
        std::fs::create_dir_all(&dir).unwrap();
        std::os::unix::fs::symlink(root.join("examples"), dir.join("examples")).unwrap();
        jobs.push((page, dir, run));
    }
    let stale: Vec<&str> = INSTEAD
        .iter()
        .zip(&used)
        .filter(|(_, u)| !**u)
        .map(|(e, _)| e.0)
        .collect();
    assert!(
        stale.is_empty(),
        "INSTEAD lists commands no page shows: {stale:?}"
    );
    let stale: Vec<&str> = EXIT_1
        .iter()
        .zip(&used_exit)
        .filter(|(_, u)| !**u)
        .map(|(e, _)| e.0)
        .collect();
    assert!(
        stale.is_empty(),
        "EXIT_1 lists commands no page shows: {stale:?}"
    );
    // One thread per page (a page's commands in order: later ones read what earlier wrote).
    let failures: Vec<String> = std::thread::scope(|s| {
        let handles: Vec<_> = jobs
            .iter()
            .map(|(page, dir, run)| {
                s.spawn(move || {
                    let mut bad = Vec::new();
                    for (doc, line) in run {
                        let line = line
                            .replace("cargo run --release -- ", "shapeplan ")
                            .replace("shapeplan ", &format!("{bin} "));
                        let out = Command::new("sh")
                            .args(["-c", &line])
                            .current_dir(dir)
                            .output()
                            .unwrap();
                        let want = if EXIT_1.iter().any(|(d, _)| d == doc) {
                            1
                        } else {
                            0
                        };
                        if out.status.code() != Some(want) {
                            bad.push(format!(
                                "{}: `{doc}` failed ({:?}): {}",
                                page.display(),
                                out.status.code(),
                                String::from_utf8_lossy(&out.stderr).trim()
                            ));
                        }
                    }
                    bad
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect()
    });
    let _ = std::fs::remove_dir_all(&scratch);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn the_command_extraction_joins_continuations_and_cuts_comments() {
    let page = "text\n```sh\nshapeplan plan --a \\\n    --b   # why\n$ cargo run --release -- x\n```\nshapeplan outside\n";
    assert_eq!(
        commands(page),
        ["shapeplan plan --a --b", "cargo run --release -- x"]
    );
}
