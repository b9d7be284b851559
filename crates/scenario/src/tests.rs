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
        (Objective::Acceleration, Method::InitialGuess, 7)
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
