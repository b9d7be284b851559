//! `plan --plot` (and `[output] plot = true`) write readable SVG figures.

use crate::cli::{run, run_ok};
use std::path::{Path, PathBuf};

fn scratch(name: &str) -> PathBuf {
    crate::cli::scratch("plot", name)
}

pub fn svg(dir: &Path, file: &str) -> String {
    let text = std::fs::read_to_string(dir.join(file))
        .unwrap_or_else(|e| panic!("{file} not written: {e}"));
    assert!(
        text.starts_with("<svg") && text.trim_end().ends_with("</svg>"),
        "{file}"
    );
    text
}

/// Points in the longest `<polyline points="x,y x,y ..">` of an SVG.
pub fn longest_polyline(svg: &str) -> usize {
    svg.split("points=\"")
        .skip(1)
        .map(|rest| {
            rest.split('"')
                .next()
                .unwrap_or("")
                .split_whitespace()
                .count()
        })
        .max()
        .unwrap_or(0)
}

pub fn has_all(file: &str, text: &str, labels: &[&str]) {
    for l in labels {
        assert!(text.contains(l), "{file} lacks `{l}`");
    }
}

#[test]
fn plan_plot_writes_the_four_figures_with_titles_labels_and_legends() {
    let dir = scratch("arms");
    let out = run_ok(&[
        "plan",
        "--system",
        "ballbot",
        "--to",
        "2,1",
        "--duration",
        "6",
        "--plot",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    let p = svg(&dir, "position.svg");
    has_all(
        "position.svg",
        &p,
        &[
            "Desired vs planned position (ballbot",
            "time t (s)",
            "world position (m)",
            "x desired",
            "x planned",
            "y desired",
            "y planned",
        ],
    );
    let path = svg(&dir, "path.svg");
    has_all(
        "path.svg",
        &path,
        &[
            "Top-down path (ballbot",
            "x (m)",
            "y (m)",
            "desired",
            "planned",
        ],
    );
    let s = svg(&dir, "shapes.svg");
    has_all(
        "shapes.svg",
        &s,
        &[
            "Planned body shapes (ballbot",
            "body angle (deg)",
            "phi_x",
            "phi_y",
            "linear region ±10° (body)",
            "floor contact ±30°",
        ],
    );
    // The curves are drawn, not just the frame: the longest polyline has a point per sample.
    assert!(longest_polyline(&s) >= 500, "{}", longest_polyline(&s));
    assert!(longest_polyline(&p) >= 500, "{}", longest_polyline(&p));
    let j = svg(&dir, "j_history.svg");
    has_all(
        "j_history.svg",
        &j,
        &[
            "Objective J per iteration (ballbot",
            "iteration (0 = K⁰)",
            "J (m²)",
        ],
    );
    assert!(j.lines().any(|l| l.trim() == "J"), "legend entry J");
    assert!(j.contains("<circle"), "one marker per iteration");
    for f in ["position.svg", "path.svg", "shapes.svg", "j_history.svg"] {
        assert!(
            stdout.contains(&format!("figure      {}", dir.join(f).display())),
            "{stdout}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn arms_get_their_own_panel_and_straight_planar_moves_no_path() {
    let dir = scratch("cart");
    run_ok(&[
        "plan",
        "--system",
        "ballbot-arms",
        "--max-iters",
        "3",
        "--plot",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let s = svg(&dir, "shapes.svg");
    has_all(
        "shapes.svg",
        &s,
        &[
            "Planned body shapes (ballbot-arms",
            "Planned arm shapes (ballbot-arms",
            "arm angle (deg)",
            "alpha_lx",
            "alpha_ry",
            "linear region ±55° (arms)",
        ],
    );
    // A move along x only has no top-down figure.
    assert!(!dir.join("path.svg").exists());
    assert!(dir.join("position.svg").exists() && dir.join("j_history.svg").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn scenario_output_plot_turns_plotting_on() {
    let dir = scratch("scenario");
    std::fs::create_dir_all(&dir).unwrap();
    let out_dir = dir.join("figs");
    let file = dir.join("s.toml");
    std::fs::write(
        &file,
        format!(
            "system = \"cart-pole\"\n[trajectory]\nkind = \"line\"\nto = [1.0, 0.0]\nduration = 4.0\n\
             [output]\ndir = \"{}\"\nplot = true\n",
            out_dir.display()
        ),
    )
    .unwrap();
    run_ok(&["plan", "--scenario", file.to_str().unwrap()]);
    let p = svg(&out_dir, "position.svg");
    has_all(
        "position.svg",
        &p,
        &["(cart-pole, 4.000 s", "x desired", "x planned"],
    );
    assert!(!p.contains("y planned"), "one axis for the cart-pole");
    assert!(out_dir.join("plan.csv").exists());
    // Without plot = true: no figures.
    std::fs::write(
        &file,
        format!(
            "system = \"cart-pole\"\n[output]\ndir = \"{}\"\n",
            dir.join("nofigs").display()
        ),
    )
    .unwrap();
    let out = run(&["plan", "--scenario", file.to_str().unwrap()]);
    assert!(out.status.success());
    assert!(dir.join("nofigs/plan.csv").exists() && !dir.join("nofigs/position.svg").exists());
    let _ = std::fs::remove_dir_all(&dir);
}
