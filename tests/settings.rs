//! The one table of settings (`shapeplan_scenario::settings::SETTINGS`) against everything
//! made from it or written next to it: every flag has its document key (but the command
//! line's own few), writing a key's documented default changes nothing, `--help` shows every
//! flag with its help and default, docs/scenarios.md's table is the generated one, the
//! enums' names in the docs are the ones the schema takes, and the Python stubs' keywords are
//! the table's. Like rust-analyzer's codegen tests: a stale generated file fails, and
//! `SHAPEPLAN_BLESS=1 cargo test --release --test tests settings` rewrites it.

use crate::cli::run;
use shapeplan_scenario::settings::{self, Cmd, SETTINGS};
use shapeplan_scenario::{Document, Grammar, Origin, Scenario};
use std::path::Path;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The flags that are the command line's own, with no key of the document.
const CLI_ONLY: [&str; 5] = ["scenario", "json", "qs", "qs-dot", "qs-ddot"];

#[test]
fn every_flag_has_its_key_and_no_command_has_a_flag_twice() {
    for s in SETTINGS {
        if s.key.is_none() {
            let flag = s.flag.expect("a row has a key or a flag");
            assert!(CLI_ONLY.contains(&flag), "--{flag} has no key");
        }
        assert!(!s.doc.is_empty() && !s.commands.is_empty(), "{s:?}");
    }
    for cmd in Cmd::ALL {
        let mut flags: Vec<&str> = settings::flags_of(cmd).filter_map(|s| s.flag).collect();
        let n = flags.len();
        flags.sort();
        flags.dedup();
        assert_eq!(flags.len(), n, "{} has a flag twice", cmd.as_str());
    }
    // Every key is one the schema reads: writing it (with the trajectory kind it belongs to)
    // is at worst a value error, never an unknown field.
    for s in SETTINGS.iter().filter(|s| s.key.is_some()) {
        let key = s.key.unwrap();
        let mut doc = Document::new();
        let kind = match key {
            "trajectory.at" => Some("hold"),
            "trajectory.points" => Some("bezier"),
            "trajectory.segments" => Some("sequence"),
            _ => None,
        };
        if let Some(k) = kind {
            doc.set(
                "trajectory.kind",
                format!("\"{k}\""),
                Origin::Keyword("kind".into()),
            )
            .unwrap();
        }
        doc.set(key, "\"\"".into(), Origin::Keyword("test".into()))
            .unwrap();
        if let Err(e) = doc.scenario() {
            let e = e.to_string();
            assert!(!e.contains("unknown field"), "{key}: {e}");
        }
    }
}

/// The converted forms of a document a command reads, as text (every field).
fn converted(doc: Document) -> String {
    let s: Scenario = doc.scenario().unwrap();
    format!(
        "{:?}\n{:?}\n{:?}",
        s.problem().unwrap(),
        s.study().map(|st| format!("{:?} {:?}", st.study, st.shard)),
        s.table2()
            .map(|t| format!("{} {:?} {:?}", t.runs, t.collocation, t.out)),
    )
}

#[test]
fn writing_a_documented_default_changes_nothing() {
    // Keys whose default means something only next to another key.
    let context = |key: &str| match key {
        "simulation.seed" => vec![("simulation.noise", "{}")],
        _ => vec![],
    };
    let mut checked = 0;
    for s in SETTINGS {
        let (Some(key), Some(default)) = (s.key, s.default) else {
            continue;
        };
        let doc = |with_default: bool| {
            let mut d = Document::new();
            for (k, v) in context(key) {
                d.set(k, v.into(), Origin::Keyword("context".into()))
                    .unwrap();
            }
            if with_default {
                d.set(key, default.into(), Origin::Keyword("default".into()))
                    .unwrap();
            }
            d
        };
        assert_eq!(
            converted(doc(true)),
            converted(doc(false)),
            "{key} = {default} is not the default"
        );
        checked += 1;
    }
    assert!(checked >= 30, "{checked}");
}

#[test]
fn help_shows_every_flag_with_its_help_and_default() {
    for cmd in Cmd::ALL {
        let out = run(&[cmd.as_str(), "--help"]);
        assert!(out.status.success(), "{}", cmd.as_str());
        let help = String::from_utf8_lossy(&out.stdout);
        for s in settings::flags_of(cmd) {
            let flag = s.flag.unwrap();
            let usage = match s.grammar {
                Grammar::Switch | Grammar::Negated => format!("--{flag}"),
                _ => format!("--{flag} <{}>", s.value_name()),
            };
            assert!(help.contains(&usage), "{}: {usage}", cmd.as_str());
            assert!(
                help.contains(&settings::help(s)),
                "{} --{flag}: `{}` not in its help",
                cmd.as_str(),
                settings::help(s)
            );
        }
    }
}

/// docs/scenarios.md's generated section.
const BEGIN: &str = "<!-- settings: generated from crates/scenario/src/settings.rs by tests/settings.rs (SHAPEPLAN_BLESS=1 to regenerate) -->\n";
const END: &str = "<!-- settings: end -->";

#[test]
fn docs_table_of_settings_is_the_generated_one() {
    let path = root().join("docs/scenarios.md");
    let text = std::fs::read_to_string(&path).unwrap();
    let start = text.find(BEGIN).expect("the begin marker") + BEGIN.len();
    let end = text.find(END).expect("the end marker");
    let fresh = settings::markdown();
    if text[start..end] != fresh {
        if std::env::var_os("SHAPEPLAN_BLESS").is_some() {
            std::fs::write(&path, format!("{}{fresh}{}", &text[..start], &text[end..])).unwrap();
        } else {
            panic!(
                "docs/scenarios.md's table of settings is stale: run `SHAPEPLAN_BLESS=1 cargo test --release --test tests settings`"
            );
        }
    }
}

/// The names an enum-valued key takes, from the schema's own error for a wrong one.
fn names_taken(key: &str) -> Vec<String> {
    let mut doc = Document::new();
    doc.set(key, "\"zzz\"".into(), Origin::Keyword("test".into()))
        .unwrap();
    let e = doc.scenario().unwrap_err().to_string();
    let expected = e.split("expected").nth(1).unwrap_or_else(|| panic!("{e}"));
    expected
        .split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_string)
        .collect()
}

#[test]
fn the_enums_names_in_the_docs_are_the_schemas() {
    for key in [
        "trajectory.kind",
        "planner.objective",
        "planner.method",
        "collocation.transcription",
        "collocation.init",
        "simulation.replan.kind",
        "simulation.replan.anchor",
        "simulation.replan.prediction",
        "simulation.replan.shape_penalty_to",
        "simulation.replan.shape_penalty_on",
        "simulation.replan.timing",
    ] {
        let s = settings::by_key(key).unwrap();
        let mut documented: Vec<String> = s
            .doc
            .split('`')
            .skip(1)
            .step_by(2)
            .map(str::to_string)
            .collect();
        let mut taken = names_taken(key);
        documented.sort();
        taken.sort();
        assert_eq!(documented, taken, "{key}");
    }
}

/// The keyword parameters of `def name(` in the stubs (but `problem`).
fn stub_keywords(stub: &str, name: &str) -> Vec<String> {
    let start = stub.find(&format!("def {name}(")).unwrap() + name.len() + 5;
    let sig = &stub[start..start + stub[start..].find(") ->").unwrap()];
    // Split at the commas outside brackets (`Union[A, B]` is one parameter's type).
    let (mut depth, mut params, mut part) = (0, Vec::new(), String::new());
    for c in sig.chars() {
        match c {
            '[' => depth += 1,
            ']' => depth -= 1,
            ',' if depth == 0 => {
                params.push(std::mem::take(&mut part));
                continue;
            }
            _ => {}
        }
        part.push(c);
    }
    params.push(part);
    params
        .iter()
        .filter_map(|p| {
            let name = p.split(':').next()?.trim().trim_start_matches('*').trim();
            (!name.is_empty() && name != "problem").then(|| name.to_string())
        })
        .collect()
}

#[test]
fn the_python_stubs_keywords_are_the_tables() {
    let stub =
        std::fs::read_to_string(root().join("crates/python/python/shapeplan/_core.pyi")).unwrap();
    for (function, cmd) in [("montecarlo", Cmd::Montecarlo), ("sweep", Cmd::Sweep)] {
        let mut want: Vec<String> = SETTINGS
            .iter()
            .filter(|s| s.commands.contains(&cmd))
            .filter_map(|s| s.python.map(str::to_string))
            .collect();
        let mut got = stub_keywords(&stub, function);
        want.sort();
        got.sort();
        assert_eq!(got, want, "{function}");
    }
}

/// The built-in scenarios are the Section V experiments: the document's problem, simulated on
/// the ideal plant (`--friction off`), gives the experiment's run bit for bit (so
/// `--scenario body-line` in `montecarlo` or `plan` is the paper's problem, and
/// `simulate --scenario body-line --friction off` the experiment as `experiments` runs it). At
/// its default the document's plant has the system's own friction (issue 21 item 6), the
/// experiment's run with `PlantFriction::Own`.
#[test]
fn builtin_scenarios_are_the_experiments() {
    use shapeplan_paper::experiments::Experiment;
    use shapeplan_scenario::named;
    use shapeplan_sim::PlantFriction;
    for (name, _) in named::NAMED {
        for (friction, plant) in [("\"off\"", PlantFriction::Off), ("", PlantFriction::Own)] {
            let mut doc =
                Document::scenario_named(name, &shapeplan_problem::Limits::default()).unwrap();
            if !friction.is_empty() {
                doc.set(
                    "simulation.friction",
                    friction.to_string(),
                    Origin::Flag("--friction".into()),
                )
                .unwrap();
            }
            let problem = doc.scenario().unwrap().problem().unwrap();
            let ours = problem.simulate().unwrap();
            let mut setup = shapeplan_sim::Setup::default();
            setup.plant.friction = plant;
            let theirs = Experiment::parse(name)
                .unwrap()
                .run(&setup, &problem.limits)
                .unwrap();
            assert_eq!(ours.system.name, theirs.system.name, "{name}");
            assert!(
                ours.signals == theirs.signals,
                "{name} with friction {plant:?}: the runs differ"
            );
        }
    }
    // Every experiment is a built-in scenario, but the one planned in phases.
    for e in shapeplan_paper::experiments::ALL {
        assert_eq!(
            named::named(e.name()).is_some(),
            e.name() != named::PHASED,
            "{}",
            e.name()
        );
    }
}
