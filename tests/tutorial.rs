//! docs/adding-a-system.md quotes the real crate. Every `rust` or `toml` block in it must follow
//! a `<!-- quote: PATH -->` line and appear verbatim in `PATH` (relative to the repository
//! root), and the figures it quotes from runs must be what the code gives now. So a change to
//! the code that the tutorial does not follow, or the other way round, fails here.

use nalgebra::Vector2;
use shapeplan_core::ShapeAcceleratedSystem;
use shapeplan_planner::{Request, plan};
use shapeplan_trajectory::Trajectory;
use shapeplan_two_wheeled::TwoWheeled;
use std::path::Path;

const DOC: &str = include_str!("../docs/adding-a-system.md");
const MARKER: (&str, &str) = ("<!-- quote: ", " -->");

/// One fenced code block: its language, the file it quotes (if marked), its text and the line
/// of its opening fence.
#[derive(Debug)]
struct Block {
    lang: String,
    quote: Option<String>,
    body: String,
    line: usize,
}

fn blocks(doc: &str) -> Vec<Block> {
    let mut out = Vec::new();
    let mut lines = doc.lines().enumerate();
    let mut previous: Option<&str> = None;
    while let Some((i, line)) = lines.next() {
        if let Some(lang) = line.strip_prefix("```") {
            let quote = previous
                .and_then(|p| p.strip_prefix(MARKER.0))
                .and_then(|p| p.strip_suffix(MARKER.1))
                .map(str::to_string);
            let mut body = Vec::new();
            for (_, l) in lines.by_ref() {
                if l == "```" {
                    break;
                }
                body.push(l);
            }
            out.push(Block {
                lang: lang.trim().to_string(),
                quote,
                body: body.join("\n"),
                line: i + 1,
            });
            previous = None;
        } else if !line.trim().is_empty() {
            previous = Some(line);
        }
    }
    out
}

/// Every problem with the quotes of `doc`, read against files under `root`.
fn problems(doc: &str, root: &Path) -> Vec<String> {
    let mut found = Vec::new();
    for b in blocks(doc) {
        let must_quote = matches!(b.lang.as_str(), "rust" | "toml");
        match (&b.quote, must_quote) {
            (None, true) => found.push(format!(
                "line {}: a `{}` block without a `<!-- quote: PATH -->` line before it",
                b.line, b.lang
            )),
            (Some(path), _) => match std::fs::read_to_string(root.join(path)) {
                Err(e) => found.push(format!("line {}: cannot read `{path}`: {e}", b.line)),
                Ok(src) if !src.contains(&b.body) => found.push(format!(
                    "line {}: the block is not verbatim in `{path}`:\n{}",
                    b.line, b.body
                )),
                Ok(_) => {}
            },
            (None, false) => {}
        }
    }
    found
}

#[test]
fn every_quoted_block_is_verbatim_in_the_source() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let quoted = blocks(DOC).iter().filter(|b| b.quote.is_some()).count();
    assert!(quoted >= 15, "the tutorial quotes {quoted} blocks");
    let found = problems(DOC, root);
    assert!(
        found.is_empty(),
        "docs/adding-a-system.md:\n{}",
        found.join("\n")
    );
}

/// The checker itself can fail: drift, a missing file and an unmarked block are all caught.
#[test]
fn the_quote_check_catches_drift() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let good = "<!-- quote: Cargo.toml -->\n```toml\n[workspace]\n```\n";
    assert!(
        problems(good, root).is_empty(),
        "{:?}",
        problems(good, root)
    );
    let drift = "<!-- quote: Cargo.toml -->\n```toml\n[workspace ]\n```\n";
    assert!(problems(drift, root)[0].contains("not verbatim"));
    let missing = "<!-- quote: src/nowhere.rs -->\n```rust\nfn main() {}\n```\n";
    assert!(problems(missing, root)[0].contains("cannot read"));
    let unmarked = "Some text.\n\n```toml\n[package]\n```\n";
    assert!(problems(unmarked, root)[0].contains("without a"));
    let shell = "```sh\ncargo test\n```\n";
    assert!(
        problems(shell, root).is_empty(),
        "shell blocks are free text"
    );
}

/// K⁰ of Yamamoto's model on the preset: `m_b g ℓ_b / (α + β)`.
fn yamamoto_k0() -> f64 {
    let p = shapeplan_two_wheeled::NXTWAY_GS;
    let alpha = 2.0 * p.I_w + (2.0 * p.m_w + p.m_b) * p.r_w * p.r_w;
    p.m_b * p.g * p.l_b / (alpha + p.m_b * p.r_w * p.l_b)
}

/// The numbers the tutorial quotes from runs are what the code gives.
#[test]
fn quoted_figures_are_current() {
    let sys = TwoWheeled::default();
    let k0 = sys.k0_qs().unwrap()[(0, 0)];
    let line = Trajectory::line(Vector2::zeros(), Vector2::new(2.0, 0.0), 5.0).unwrap();
    let p = plan(&sys, &line, &Request::default()).unwrap();
    for want in [
        format!("{k0:.6}"),
        format!("{:.6}", 1.0 / k0),
        format!("iterations  {}", p.iterations),
        format!("RMSE world  {:.4} m", p.rmse_world),
        format!("phi {:.2}°", p.peak_shape[0].to_degrees()),
        format!("{} iterations", p.iterations),
        // Step 8: Yamamoto's rotor model cancels the rotor terms in K⁰.
        format!("{:.2} vs {:.2}", yamamoto_k0(), k0),
    ] {
        assert!(
            DOC.contains(&want),
            "docs/adding-a-system.md does not contain `{want}`"
        );
    }
}

/// The counts of step 6 are what the kit and the crate have: one line per check of
/// `conformance_tests!` in the output shown, "N checks", "M tests of the crate's own" and the
/// total `cargo test` prints (the kit runs twice, on the preset and the geared set).
#[test]
fn conformance_counts_are_current() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let kit = std::fs::read_to_string(root.join("crates/conformance/src/lib.rs")).unwrap();
    let kit = &kit[kit.find("macro_rules! conformance_tests").unwrap()..];
    let mut checks = Vec::new();
    let mut lines = kit.lines();
    while let Some(l) = lines.next() {
        if l.trim() == "#[test]" {
            let f = lines.next().unwrap().trim();
            let name = f.strip_prefix("fn ").unwrap().split('(').next().unwrap();
            checks.push(name.to_string());
        }
    }
    assert!(checks.len() >= 14, "{checks:?}");
    for c in &checks {
        let want = format!("test tests::conformance::{c} ... ok");
        assert!(
            DOC.contains(&want),
            "docs/adding-a-system.md lacks `{want}`"
        );
    }
    let crate_src = std::fs::read_to_string(root.join("systems/two-wheeled/src/lib.rs")).unwrap();
    let own = crate_src.matches("#[test]").count();
    let capital = |w: &str| w[..1].to_uppercase() + &w[1..];
    for want in [
        format!(
            "({} checks on each",
            capital(crate::tidy::count_word(checks.len()))
        ),
        format!(
            "plus {} tests of the crate's own",
            crate::tidy::count_word(own)
        ),
        format!("test result: ok. {} passed", 2 * checks.len() + own),
    ] {
        assert!(
            DOC.contains(&want),
            "docs/adding-a-system.md does not contain `{want}`"
        );
    }
}
