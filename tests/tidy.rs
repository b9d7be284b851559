//! Invariants of the layout that the compiler does not check (docs/ARCHITECTURE.md), checked on
//! the source text, as rust-analyzer's tidy tests do.

use std::path::{Path, PathBuf};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Every `.rs` file under `dir`, recursively.
fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

/// The library and CLI code of `path`: comments (doc examples included) and what follows the
/// first `#[cfg(test)]` (test modules sit at the end of a file) left out.
fn code_lines(path: &Path) -> Vec<(usize, String)> {
    let text = std::fs::read_to_string(path).unwrap();
    text.lines()
        .enumerate()
        .take_while(|(_, l)| l.trim() != "#[cfg(test)]")
        .filter(|(_, l)| !l.trim_start().starts_with("//"))
        .map(|(i, l)| (i + 1, l.to_string()))
        .collect()
}

/// "Which system?" is answered in one place: no system name is written as a string literal in
/// the CLI or a library crate, except in the registry (and in the system crates themselves).
#[test]
fn no_system_name_outside_the_registry() {
    let names = shapeplan_problem::registry::names();
    assert!(names.len() >= 5);
    let registry = root().join("crates/problem/src/registry.rs");
    let mut files = rust_files(&root().join("src"));
    for krate in std::fs::read_dir(root().join("crates")).unwrap().flatten() {
        files.extend(rust_files(&krate.path().join("src")));
    }
    let mut found = Vec::new();
    for f in files.iter().filter(|f| **f != registry) {
        // A file of tests is test code throughout.
        if f.file_name().is_some_and(|n| n == "tests.rs") {
            continue;
        }
        for (line, text) in code_lines(f) {
            for n in &names {
                if text.contains(&format!("\"{n}\"")) {
                    found.push(format!("{}:{line}: \"{n}\"", f.display()));
                }
            }
        }
    }
    assert!(
        found.is_empty(),
        "system names outside the registry (use registry::NAME or a visitor):\n{}",
        found.join("\n")
    );
}

/// Every system crate is registered, under its folder's name (`systems/NAME`, the crate
/// `shapeplan-NAME`, `ParameterSet::SYSTEM = "NAME"`), and the registry holds nothing else: a
/// folder added without its registry line fails here, naming the step that is missing.
#[test]
fn every_system_folder_is_registered() {
    let mut folders: Vec<String> = std::fs::read_dir(root().join("systems"))
        .unwrap()
        .flatten()
        .filter(|e| e.path().join("Cargo.toml").is_file())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    folders.sort();
    let mut names = shapeplan_problem::registry::names();
    names.sort();
    assert_eq!(
        folders, names,
        "systems/* against the registry: a system is its folder, one line in the root \
         [workspace.dependencies], one in crates/problem/Cargo.toml and one in `registry!` \
         (crates/problem/src/registry.rs; docs/adding-a-system.md, step 10), all of one name"
    );
}

/// Library crates do no I/O of their own (docs/ARCHITECTURE.md, invariants): no printing, no
/// programs run, no stdout/stderr; files are read by `shapeplan_results::input` and written by
/// `shapeplan_report::atomic` only, whose job it is. The Python crate is a front end, like
/// `src/`, and is not a library here.
#[test]
fn library_crates_do_no_io_of_their_own() {
    const NEVER: &[&str] = &[
        "println!",
        "eprintln!",
        "print!(",
        "eprint!(",
        "std::io::stdout",
        "std::io::stderr",
        "io::stdout()",
        "io::stderr()",
        "process::Command",
        "Command::new",
    ];
    // The files whose job is I/O, and what else may touch the file system: two
    // `canonicalize` calls that compare an output folder with the inputs (montecarlo merge,
    // the view's reader).
    const FILES_ARE_ITS_JOB: &[&str] =
        &["crates/results/src/input.rs", "crates/report/src/atomic.rs"];
    const CANONICALIZE: &[&str] = &["crates/montecarlo/src/merge.rs", "crates/view/src/read.rs"];
    let mut found = Vec::new();
    for krate in std::fs::read_dir(root().join("crates")).unwrap().flatten() {
        if krate.file_name() == "python" {
            continue;
        }
        for f in rust_files(&krate.path().join("src")) {
            if f.file_name().is_some_and(|n| n == "tests.rs") {
                continue;
            }
            let rel = f
                .strip_prefix(root())
                .unwrap()
                .to_string_lossy()
                .into_owned();
            for (line, text) in code_lines(&f) {
                let fs_ok = FILES_ARE_ITS_JOB.contains(&rel.as_str())
                    || (CANONICALIZE.contains(&rel.as_str())
                        && text.contains("std::fs::canonicalize"));
                let bad = NEVER.iter().find(|n| text.contains(*n)).copied().or((!fs_ok
                    && (text.contains("std::fs") || text.contains("fs::")))
                .then_some("std::fs"));
                if let Some(what) = bad {
                    found.push(format!("{rel}:{line}: {what}"));
                }
            }
        }
    }
    assert!(
        found.is_empty(),
        "I/O in a library crate (give it an observer or a value from the front end):\n{}",
        found.join("\n")
    );
}

/// No library crate holds process-wide mutable state: the caps of `--limit` are a value passed
/// down (`shapeplan_problem::Limits`, issue 21 item 7), not a global a front end sets, so two
/// runs in one process (Python, a test harness) never see each other's settings. The one
/// exception is the signal deferral of the atomic writer, process-wide by nature (a signal
/// handler has no other way to reach the writer).
#[test]
fn library_crates_hold_no_process_wide_state() {
    const KINDS: &[&str] = &[
        "RwLock", "Mutex", "OnceLock", "OnceCell", "LazyLock", "RefCell", "Atomic",
    ];
    const SIGNALS: &str = "crates/report/src/atomic.rs";
    let mut found = Vec::new();
    for dir in ["crates", "systems"] {
        for krate in std::fs::read_dir(root().join(dir)).unwrap().flatten() {
            if krate.file_name() == "python" {
                continue;
            }
            for f in rust_files(&krate.path().join("src")) {
                let rel = f
                    .strip_prefix(root())
                    .unwrap()
                    .to_string_lossy()
                    .into_owned();
                for (line, text) in code_lines(&f) {
                    let t = text.trim_start();
                    let is_static = t.starts_with("static ") || t.starts_with("pub static ");
                    if is_static && KINDS.iter().any(|k| t.contains(k)) && rel != SIGNALS {
                        found.push(format!("{rel}:{line}: {t}"));
                    }
                }
            }
        }
    }
    assert!(
        found.is_empty(),
        "process-wide state in a library crate (pass a value down instead):\n{}",
        found.join("\n")
    );
}

/// The simulator's engine is generic: `shapeplan-sim` depends on the core, the planner and the
/// trajectory crates only (systems are dev-dependencies of its tests).
#[test]
fn the_simulator_depends_on_no_system() {
    let manifest = std::fs::read_to_string(root().join("crates/sim/Cargo.toml")).unwrap();
    let deps = manifest
        .split("[dependencies]")
        .nth(1)
        .unwrap()
        .split("\n[")
        .next()
        .unwrap();
    let internal: Vec<&str> = deps
        .lines()
        .filter_map(|l| l.split_once('.').map(|(k, _)| k.trim()))
        .filter(|k| k.starts_with("shapeplan-"))
        .collect();
    assert_eq!(
        internal,
        [
            "shapeplan-core",
            "shapeplan-trajectory",
            "shapeplan-planner"
        ],
        "{deps}"
    );
}

/// The test checks what it says: a file naming a system is caught.
#[test]
fn the_name_check_catches_a_literal() {
    let dir = std::env::temp_dir().join(format!("shapeplan-tidy-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("x.rs");
    std::fs::write(
        &f,
        "/// \"ballbot\" in a doc is fine\nlet s = \"ballbot\";\n#[cfg(test)]\nlet t = \"ballbot\";\n",
    )
    .unwrap();
    let lines = code_lines(&f);
    assert_eq!(lines.len(), 1);
    assert_eq!(lines[0].0, 2);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// docs/montecarlo.md's Slurm section is what CI runs: its code blocks are the files in
/// `tools/slurm/` that `.ci/run` submits, byte for byte, and `.ci/run` runs them.
#[test]
fn the_slurm_section_is_what_ci_runs() {
    let doc = std::fs::read_to_string(root().join("docs/montecarlo.md")).unwrap();
    let section = doc
        .split("### Slurm job array")
        .nth(1)
        .and_then(|s| s.split("\n### ").next())
        .expect("docs/montecarlo.md has a Slurm job array section");
    // The fenced blocks of the section, in order.
    let blocks: Vec<&str> = section
        .split("```sh\n")
        .skip(1)
        .map(|b| b.split("```").next().unwrap())
        .collect();
    let files = ["montecarlo.sbatch", "merge.sbatch", "submit.sh"];
    assert_eq!(
        blocks.len(),
        files.len(),
        "the Slurm section shows {} blocks, tools/slurm/ has {} files",
        blocks.len(),
        files.len()
    );
    for (block, name) in blocks.iter().zip(files) {
        let file = std::fs::read_to_string(root().join("tools/slurm").join(name)).unwrap();
        assert_eq!(
            *block, file,
            "docs/montecarlo.md's block for {name} differs from tools/slurm/{name}"
        );
    }
    let ci = std::fs::read_to_string(root().join(".ci/run")).unwrap();
    for needed in [
        "tools/slurm/cluster.sh start",
        "tools/slurm/submit.sh\" 4 16",
    ] {
        assert!(ci.contains(needed), ".ci/run does not run `{needed}`");
    }
}

/// The CLI parses argv, calls the libraries and prints (docs/ARCHITECTURE.md): what would make
/// a file of it long (a grammar, a converter, a writer) belongs in a library, so no file under
/// src/ is over 300 lines.
#[test]
fn no_cli_file_is_over_300_lines() {
    let long: Vec<String> = rust_files(&root().join("src"))
        .into_iter()
        .map(|f| (std::fs::read_to_string(&f).unwrap().lines().count(), f))
        .filter(|(n, _)| *n > 300)
        .map(|(n, f)| format!("{}: {n} lines", f.display()))
        .collect();
    assert!(long.is_empty(), "{}", long.join("\n"));
}

/// Every workspace crate's package name and the `shapeplan-*` crates of its `[dependencies]`
/// (not its dev-dependencies: those build only its tests), read from the manifests under
/// `crates/` and `systems/`.
fn internal_dependencies() -> std::collections::BTreeMap<String, Vec<String>> {
    let mut out = std::collections::BTreeMap::new();
    for group in ["crates", "systems"] {
        for dir in std::fs::read_dir(root().join(group)).unwrap().flatten() {
            let Ok(manifest) = std::fs::read_to_string(dir.path().join("Cargo.toml")) else {
                continue;
            };
            let (mut section, mut name, mut deps) = (String::new(), None, Vec::new());
            for line in manifest.lines().map(str::trim) {
                if line.starts_with('[') {
                    section = line.to_string();
                    continue;
                }
                let key = line
                    .split(['.', '=', ' '])
                    .next()
                    .unwrap_or_default()
                    .to_string();
                match section.as_str() {
                    "[package]" if key == "name" => {
                        name = line.split('"').nth(1).map(str::to_string);
                    }
                    "[dependencies]" if key.starts_with("shapeplan-") => deps.push(key),
                    _ => {}
                }
            }
            out.insert(name.expect("every manifest names its package"), deps);
        }
    }
    out
}

/// The crates `krate` depends on, directly or through others (normal dependencies only).
fn reaches(deps: &std::collections::BTreeMap<String, Vec<String>>, krate: &str) -> Vec<String> {
    let mut seen: Vec<String> = Vec::new();
    let mut stack = vec![krate.to_string()];
    while let Some(k) = stack.pop() {
        for d in deps.get(&k).into_iter().flatten() {
            if !seen.contains(d) {
                seen.push(d.clone());
                stack.push(d.clone());
            }
        }
    }
    seen.sort();
    seen
}

/// The result types live below the systems (issue 21, item 7): `shapeplan-results` and its
/// readers, the report, the view and the Monte Carlo study, depend on no system crate, directly
/// or through another crate, so editing a system rebuilds none of them (docs/ARCHITECTURE.md;
/// the study holds any `StudyProblem`, the front ends' typed problem). The registry's
/// crate, `shapeplan-problem`, is the one that reaches every system (and is what the check
/// would catch if one of these depended on it again).
#[test]
fn the_results_and_their_readers_depend_on_no_system() {
    let deps = internal_dependencies();
    let systems: Vec<String> = std::fs::read_dir(root().join("systems"))
        .unwrap()
        .flatten()
        .filter(|e| e.path().join("Cargo.toml").is_file())
        .map(|e| format!("shapeplan-{}", e.file_name().to_string_lossy()))
        .collect();
    assert!(systems.len() >= 5, "{systems:?}");
    for krate in [
        "shapeplan-results",
        "shapeplan-report",
        "shapeplan-view",
        "shapeplan-montecarlo",
    ] {
        assert!(deps.contains_key(krate), "{krate} is a workspace crate");
        let through: Vec<String> = reaches(&deps, krate)
            .into_iter()
            .filter(|d| systems.contains(d) || d == "shapeplan-problem")
            .collect();
        assert!(
            through.is_empty(),
            "{krate} depends on {through:?}: a system change would rebuild it (move what it \
             needs into crates/results, or pass the registry's list in from above)"
        );
    }
    // The check can fail: the registry's crate reaches every system.
    let problem = reaches(&deps, "shapeplan-problem");
    for s in &systems {
        assert!(
            problem.contains(s),
            "shapeplan-problem reaches {s}: {problem:?}"
        );
    }
}

/// `n` as the docs write a count (zero to twenty; "many" above), for tidy's and the
/// tutorial's checks.
pub(crate) fn count_word(n: usize) -> &'static str {
    const WORDS: [&str; 21] = [
        "zero",
        "one",
        "two",
        "three",
        "four",
        "five",
        "six",
        "seven",
        "eight",
        "nine",
        "ten",
        "eleven",
        "twelve",
        "thirteen",
        "fourteen",
        "fifteen",
        "sixteen",
        "seventeen",
        "eighteen",
        "nineteen",
        "twenty",
    ];
    WORDS.get(n).copied().unwrap_or("many")
}

/// The names written between backticks in `text`.
fn backticked(text: &str) -> Vec<String> {
    text.split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_string)
        .collect()
}

/// The systems each page lists (sorted), by page: the code map's `systems/*` row of
/// docs/ARCHITECTURE.md (each `;`-separated entry starts with a name), README.md's
/// "N systems (…)" sentence with N the registry's count in words (the names between
/// backticks), docs/model.md's table under "The systems" (its first column). A page whose list
/// is not found gives a list with the reason in it.
fn listed_systems(
    arch: &str,
    readme: &str,
    model: &str,
    n: usize,
) -> [(&'static str, Vec<String>); 3] {
    let sorted = |mut v: Vec<String>| {
        v.sort();
        v
    };
    let arch = match arch.lines().find(|l| l.starts_with("| `systems/*` |")) {
        Some(row) => sorted(
            row.split(" | ")
                .nth(2)
                .unwrap_or("")
                .split("; ")
                .map(|entry| entry.split_whitespace().next().unwrap_or("").to_string())
                .collect(),
        ),
        None => vec!["(no `systems/*` row)".into()],
    };
    let readme = readme.replace('\n', " ");
    let sentence = format!("{} systems (", count_word(n));
    let readme = match readme.find(&sentence) {
        Some(at) => {
            let list = &readme[at + sentence.len()..];
            sorted(backticked(&list[..list.find(')').unwrap_or(list.len())]))
        }
        None => vec![format!("(no \"{sentence}…)\")")],
    };
    let model = match model.find("## The systems") {
        Some(at) => sorted(
            model[at..]
                .lines()
                .skip_while(|l| !l.starts_with('|'))
                .take_while(|l| l.starts_with('|'))
                .skip(2)
                .map(|l| backticked(l.split(" | ").next().unwrap_or("")).concat())
                .collect(),
        ),
        None => vec!["(no \"## The systems\")".into()],
    };
    [
        ("docs/ARCHITECTURE.md (the `systems/*` row)", arch),
        ("README.md (the \"N systems (…)\" list)", readme),
        ("docs/model.md (the table under \"The systems\")", model),
    ]
}

/// The pages that list the systems name exactly the registry's, so step 12 of
/// docs/adding-a-system.md (the `systems/*` row of the code map in docs/ARCHITECTURE.md, the
/// README's system list and docs/model.md) is checked, not trusted: all from
/// `registry::names()`, no hand count. A system added without its docs, or docs naming one
/// that is gone, fails here, naming the page.
#[test]
fn the_docs_list_exactly_the_registry_s_systems() {
    let mut want = shapeplan_problem::registry::names();
    want.sort();
    let read = |p: &str| std::fs::read_to_string(root().join(p)).unwrap();
    let (arch, readme, model) = (
        read("docs/ARCHITECTURE.md"),
        read("README.md"),
        read("docs/model.md"),
    );
    for (page, got) in listed_systems(&arch, &readme, &model, want.len()) {
        assert_eq!(
            got, want,
            "{page} against the registry (docs/adding-a-system.md, step 12: the docs name every \
             registered system, and the README their count in words)"
        );
    }
}

/// The check above catches each page's list one short, and a README whose count is stale.
#[test]
fn the_system_list_check_catches_a_missing_name() {
    let mut want = shapeplan_problem::registry::names();
    want.sort();
    let read = |p: &str| std::fs::read_to_string(root().join(p)).unwrap();
    let last = want.last().unwrap().to_string();
    let (arch, readme, model) = (
        read("docs/ARCHITECTURE.md"),
        read("README.md"),
        read("docs/model.md"),
    );
    let arch_short = arch.replace(&format!("; {last} "), "; ");
    let readme_short = readme.replace(&format!("`{last}`"), &last);
    let model_short = model.replace(&format!("| `{last}` |"), "| |");
    for (page, got) in listed_systems(&arch_short, &readme_short, &model_short, want.len()) {
        assert_ne!(got, want, "{page}: {last} left out, and not caught");
    }
    let [_, (_, stale), _] = listed_systems(&arch, &readme, &model, want.len() + 1);
    assert_ne!(
        stale, want,
        "a count one more than the registry's is not caught"
    );
}
