//! The parser's and the conversion's tests: every error names the file, the line and the
//! field.

use crate::Scenario;
use nalgebra::Vector2;
use proptest::prelude::*;
use shapeplan_planner::{Method, Objective};
use shapeplan_problem::{Init, ShapeProfile};

fn err(text: &str) -> String {
    Scenario::parse("f.toml", text).unwrap_err().to_string()
}

#[test]
fn unknown_fields_are_errors_with_line_and_allowed_names() {
    let e = err("system = \"ballbot\"\n\n[planner]\ndt = 0.01\nsteps = 3\n");
    assert!(e.starts_with("f.toml:5:1: steps:"), "{e}");
    assert!(
        e.contains("unknown field") && e.contains("max_iters"),
        "{e}"
    );
    let e = err("[trajectory]\nkind = \"circle\"\n");
    assert!(
        e.contains("f.toml:2:") && e.contains("circle") && e.contains("bezier43"),
        "{e}"
    );
    let e = err("[trajectory]\nkind = \"line\"\nto = [2.0]\nduration = 5\nspeed = 1\n");
    assert!(
        e.starts_with("f.toml:5:1: speed:") && e.contains("offset"),
        "{e}"
    );
}

#[test]
fn wrong_types_and_non_finite_numbers_name_the_field() {
    let e = err("[planner]\ndt = \"fast\"\n");
    assert!(e.starts_with("f.toml:2:") && e.contains("dt"), "{e}");
    let e = err("[set]\nm_b = nan\n");
    assert!(
        e.starts_with("f.toml:2:") && e.contains("set.m_b") && e.contains("finite"),
        "{e}"
    );
    let s = Scenario::parse(
        "f.toml",
        "[trajectory]\nkind = \"line\"\nto = [2.0, 1.0, 3.0]\nduration = 5\n",
    )
    .unwrap();
    let e2 = s.problem().unwrap_err().to_string();
    assert!(
        e2.contains("trajectory.to") && e2.contains("3 values"),
        "{e2}"
    );
    // inf parses as TOML; the trajectory refuses it with the field's name, at the key's line
    // (not the table's: issue 12).
    let s = Scenario::parse(
        "f.toml",
        "[trajectory]\nkind = \"line\"\nto = [2.0, inf]\nduration = 5\n",
    )
    .unwrap();
    let e3 = s.problem().unwrap_err().to_string();
    assert!(
        e3.starts_with("f.toml:3:1:") && e3.contains("trajectory.to") && e3.contains("finite"),
        "{e3}"
    );
}

#[test]
fn malformed_toml_is_an_error_with_a_line() {
    let e = err("system = \"ballbot\"\n[planner\n");
    assert!(e.starts_with("f.toml:2:"), "{e}");
}

#[test]
fn sequences_join_and_report_the_join_that_is_not_c4() {
    let ok = "[trajectory]\nkind = \"sequence\"\n\
              [[trajectory.segments]]\nkind = \"line\"\nto = [1.0, 0.0]\nduration = 3\n\
              [[trajectory.segments]]\nkind = \"hold\"\nduration = 1\n\
              [[trajectory.segments]]\nkind = \"line\"\nto = [1.0, 1.0]\nduration = 3\n";
    let t = Scenario::parse("f.toml", ok)
        .unwrap()
        .problem()
        .unwrap()
        .desired()
        .unwrap();
    assert_eq!(t.duration(), 7.0);
    assert!((t.eval(7.0).d[0] - Vector2::new(1.0, 1.0)).norm() < 1e-12);
    // A hold somewhere else than where the line ended jumps: not C⁴ (not even C⁰).
    let bad = ok.replace(
        "kind = \"hold\"\nduration = 1",
        "kind = \"hold\"\nat = [0.5, 0.0]\nduration = 1",
    );
    let e = Scenario::parse("f.toml", &bad)
        .unwrap()
        .problem()
        .unwrap_err()
        .to_string();
    assert!(e.contains("join 0") && e.contains("not C4"), "{e}");
}

#[test]
fn constraints_resolve_names_and_profiles() {
    let text = "system = \"ballbot-arms\"\n[trajectory]\nkind = \"hold\"\nduration = 8\n\
                [[constrain]]\nshape = \"alpha_ly\"\n\
                profile = { kind = \"pulse\", deg = -90, start = 1, rise = 2, hold = 2, fall = 2 }\n\
                [[constrain]]\nshape = \"alpha_zz\"\nprofile = { kind = \"hold\", deg = 10 }\n";
    let e = Scenario::parse("f.toml", text)
        .unwrap()
        .problem()
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("f.toml:8:")
            && e.contains("constrain[1].shape")
            && e.contains("alpha_zz")
            && e.contains("allowed: alpha_lx, alpha_ly"),
        "{e}"
    );
    let s = Scenario::parse("f.toml", &text.replace("alpha_zz", "alpha_ry")).unwrap();
    let p = s.problem().unwrap();
    assert_eq!(p.constraints.len(), 2);
    let shapes = p.system.info().unwrap().shapes();
    let r = p.request_for(&shapes, 8.0).unwrap();
    let c = r.constraints();
    assert_eq!((c[0].shape, c[1].shape), (1, 3));
    assert!((c[0].profile.eval(4.0).d[0].x - (-90f64).to_radians()).abs() < 1e-12);
    assert!(c[0].profile.eval(8.0).d[0].x.abs() < 1e-12);
    // The short form parses to the same profile.
    assert_eq!(
        ShapeProfile::parse("pulse:-90:1:2:2:2").unwrap(),
        s.spec.constrain[0].get_ref().profile
    );
}

#[test]
fn goals_profile_reaches_each_goal_at_rest() {
    let p = ShapeProfile::parse("goals:2@45:4@-30:6@0").unwrap();
    let t = p.trajectory(8.0).unwrap();
    for (tg, dg) in [(2.0, 45.0), (4.0, -30.0), (6.0, 0.0)] {
        let j = t.eval(tg);
        assert!((j.d[0].x - f64::to_radians(dg)).abs() < 1e-12);
        assert!(j.d[1].x.abs() < 1e-12);
    }
    assert!(
        ShapeProfile::parse("goals:2@45:1@0")
            .unwrap()
            .trajectory(8.0)
            .is_err()
    );
    assert!(ShapeProfile::parse("wave:1").is_err());
    assert!(ShapeProfile::parse("hold:nan").is_err());
}

#[test]
fn the_planner_table_is_validated_and_points_at_its_key() {
    let s = Scenario::parse(
        "f.toml",
        "[planner]\nobjective = \"acceleration\"\nmethod = \"k0\"\nmax_iters = 7\n",
    )
    .unwrap();
    let r = s.problem().unwrap().planner;
    assert_eq!(
        (r.objective(), r.method(), r.max_iters()),
        (Objective::Acceleration, Method::K0Only, 7)
    );
    let s = Scenario::parse("f.toml", "system = \"ballbot\"\n[planner]\nmax_iters = 0\n").unwrap();
    let e = s.problem().unwrap_err().to_string();
    assert!(
        e.starts_with("f.toml:3:1: planner.max_iters: must be >= 1"),
        "{e}"
    );
    let e = Scenario::parse("f.toml", "[planner]\ndt = -0.5\n")
        .unwrap()
        .problem()
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("f.toml:2:1: planner.dt:"), "{e}");
    let e = err("[planner]\ndt = nan\n");
    assert!(
        e.starts_with("f.toml:2:1: planner.dt:") && e.contains("finite"),
        "{e}"
    );
    let e = err("[planner]\nmethod = \"newton\"\n");
    assert!(e.contains("newton") && e.contains("nelder-mead"), "{e}");
}

/// `validate` checks what `collocate` and `simulate` would: their tables' settings are
/// errors at the key's line.
#[test]
fn collocation_and_simulation_tables_are_checked_at_their_keys() {
    let e = Scenario::parse("f.toml", "[collocation]\npoints = 2\n")
        .unwrap()
        .problem()
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("f.toml:2:1: collocation.points:"), "{e}");
    let e = Scenario::parse(
        "f.toml",
        "[simulation]\ncontrol_hz = 500.0\nintegration_hz = 1234.0\n",
    )
    .unwrap()
    .problem()
    .unwrap_err()
    .to_string();
    assert!(
        e.starts_with("f.toml:3:1: simulation.integration_hz:"),
        "{e}"
    );
    let e = Scenario::parse(
        "f.toml",
        "[simulation]\npush = { force = [0.0, 20.0], start = 1.0, duration = -1.0 }\n",
    )
    .unwrap()
    .problem()
    .unwrap_err()
    .to_string();
    assert!(
        e.starts_with("f.toml:2:44: simulation.push.duration:"),
        "{e}"
    );
    let e = Scenario::parse("f.toml", "[simulation]\noffset = [1.0, 2.0, 3.0]\n")
        .unwrap()
        .problem()
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("f.toml:2:1: simulation.offset:") && e.contains("3 values"),
        "{e}"
    );
    let p = Scenario::parse(
        "f.toml",
        "[collocation]\npoints = 21\ninit = \"plan\"\n[simulation]\nopen_loop = true\nmismatch = { mass = 0.1 }\n",
    )
    .unwrap()
    .problem()
    .unwrap();
    assert_eq!((p.collocation.points(), p.init), (21, Init::Plan));
    assert!(!p.simulation.settings.control.outer_loop);
    assert_eq!(p.simulation.mismatch.mass, 0.1);
}

proptest! {
    // Arbitrary text never panics the parser (the fuzz target does the same at length).
    #[test]
    fn arbitrary_text_never_panics(text in "\\PC{0,200}") {
        let _ = Scenario::parse("f.toml", &text).map(|s| s.problem());
    }

    // Valid files with one byte replaced never panic either, and every error has a place.
    #[test]
    fn mutated_files_never_panic(pos in 0usize..400, byte in 0u8..128) {
        let base = include_str!("../../../examples/scenarios/arms-raised.toml");
        let mut b = base.as_bytes().to_vec();
        let p = pos % b.len();
        b[p] = byte;
        if let Ok(text) = String::from_utf8(b) {
            match Scenario::parse("f.toml", &text) {
                Ok(s) => { let _ = s.problem(); }
                Err(e) => prop_assert!(e.to_string().starts_with("f.toml:")),
            }
        }
    }
}

#[test]
fn output_animate_is_read_and_checked_at_its_key() {
    let s = Scenario::parse("f.toml", "[output]\ndir = \"out/a\"\nanimate = true\n").unwrap();
    let p = s.problem().unwrap();
    assert!(p.output.animate && !p.output.plot);
    let p = Scenario::parse("f.toml", "[output]\ndir = \"out/a\"\n")
        .unwrap()
        .problem()
        .unwrap();
    assert!(!p.output.animate, "off unless asked for");
    let e = err("[output]\nanimate = 1\n");
    assert!(e.starts_with("f.toml:2:11: animate:"), "{e}");
    let e = err("[output]\nanimation = true\n");
    assert!(
        e.starts_with("f.toml:2:1: animation:") && e.contains("animate"),
        "{e}"
    );
}

/// A flag of `key` laid onto `doc` as the CLI lays it.
fn flag(doc: &mut crate::Document, key: &str, text: &str) -> Result<(), crate::ScenarioError> {
    let s = crate::settings::by_key(key).unwrap_or_else(|| panic!("{key}"));
    doc.flag(s, text)
}

#[test]
fn a_flag_replaces_the_files_value_and_its_errors_name_the_flag() {
    let text = "[planner]\ndt = 0.02\n[simulation]\nnoise = { angle_deg = 0.1 }\n";
    let mut doc = crate::Document::parse("f.toml", text).unwrap();
    flag(&mut doc, "planner.dt", "0.05").unwrap();
    let p = doc.clone().scenario().unwrap().problem().unwrap();
    assert_eq!(p.planner.dt(), 0.05);
    // The file's own value, wrong, is the file's error; a flag's is the flag's.
    flag(&mut doc, "simulation.noise", "0.1,-2").unwrap();
    let e = doc.scenario().unwrap().problem().unwrap_err().to_string();
    assert_eq!(
        e,
        "--noise: rate_deg_s: must be non-negative and finite, got -2"
    );
    let bad = crate::Document::parse("f.toml", "[simulation]\nnoise = { rate_deg_s = -2.0 }\n")
        .unwrap()
        .scenario()
        .unwrap()
        .problem()
        .unwrap_err()
        .to_string();
    assert!(
        bad.starts_with("f.toml:2:") && bad.contains("simulation.noise.rate_deg_s"),
        "{bad}"
    );
}

#[test]
fn a_key_given_twice_is_refused_and_lists_replace_the_files() {
    let mut doc = crate::Document::new();
    flag(&mut doc, "set", "m_b=60").unwrap();
    flag(&mut doc, "set", "l_b=0.7").unwrap();
    let e = flag(&mut doc, "set", "m_b=61").unwrap_err().to_string();
    assert_eq!(e, "--set m_b: given more than once");
    let text = "system = \"ballbot-arms\"\n[trajectory]\nkind = \"hold\"\nduration = 8.0\n\
                [[constrain]]\nshape = \"alpha_lx\"\nprofile = { kind = \"hold\", deg = 5.0 }\n";
    let mut doc = crate::Document::parse("f.toml", text).unwrap();
    flag(&mut doc, "constrain", "alpha_ly=hold:3").unwrap();
    flag(&mut doc, "constrain", "alpha_ry=hold:4").unwrap();
    let p = doc.scenario().unwrap().problem().unwrap();
    let shapes: Vec<&str> = p.constraints.iter().map(|c| c.shape.as_str()).collect();
    assert_eq!(shapes, ["alpha_ly", "alpha_ry"]);
}

#[test]
fn a_trajectory_flag_describes_the_whole_trajectory() {
    let text = "[trajectory]\nkind = \"hold\"\nat = [1.0]\nduration = 3.0\n";
    let mut doc = crate::Document::parse("f.toml", text).unwrap();
    flag(&mut doc, "trajectory.duration", "6").unwrap();
    let p = doc.scenario().unwrap().problem().unwrap();
    // The file's hold is gone: a line with the defaults and the flag's duration.
    assert_eq!(
        p.trajectory,
        shapeplan_problem::TrajectorySpec::Line {
            from: None,
            to: vec![2.0, 0.0],
            duration: 6.0,
            offset: None
        }
    );
    // The same defaults in a file.
    let p = Scenario::parse("f.toml", "[trajectory]\nduration = 6.0\n")
        .unwrap()
        .problem()
        .unwrap();
    assert_eq!(p.trajectory.duration_setting(), Some(6.0));
}

#[test]
fn what_a_command_does_not_use_is_refused_at_its_key() {
    use crate::{Cmd, check_uses};
    let text = "system = \"cart-pole\"\n[simulation]\ncontrol_hz = 500.0\npush = { force = [1.0], start = 0.5, duration = 0.1 }\n";
    let s = Scenario::parse("f.toml", text).unwrap();
    check_uses(&s, Cmd::Simulate).unwrap();
    // `plan` does not read [simulation]: another command's table.
    check_uses(&s, Cmd::Plan).unwrap();
    let e = check_uses(&s, Cmd::Montecarlo).unwrap_err().to_string();
    assert!(
        e.starts_with("f.toml:4:1: simulation.push: not used by `shapeplan montecarlo`"),
        "{e}"
    );
    let e = check_uses(&s, Cmd::Table2).unwrap_err().to_string();
    assert!(e.contains("not used by `shapeplan table2`"), "{e}");
}

#[test]
fn the_study_and_table2_settings_are_read_with_their_defaults() {
    let text = "[montecarlo]\ntrials = 7\nseed = \"18446744073709551615\"\nnoise = \"off\"\n\
                friction = \"off\"\nshard = \"2/3\"\n[table2]\nruns = 2\nwrite = false\n\
                [collocation]\npoints = 21\n";
    let s = Scenario::parse("f.toml", text).unwrap();
    let st = s.study().unwrap();
    assert_eq!((st.study.trials, st.study.seed), (7, u64::MAX));
    assert_eq!(st.shard.to_string(), "2/3");
    let r = &st.study.ranges;
    assert!(!r.friction && r.noise_angle_deg == 0.0 && r.noise_rate_deg_s == 0.0);
    assert_eq!(st.study.replan_hz, 50.0, "the study's default rate");
    let t = s.table2().unwrap();
    assert_eq!((t.runs, t.collocation.points(), t.out), (2, 21, None));
    let e = Scenario::parse("f.toml", "[montecarlo]\nseed = -1\n")
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("f.toml:2:8: seed:") && e.contains("a seed"),
        "{e}"
    );
}
