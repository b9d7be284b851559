//! `shapeplan animate` and the `--animate` option of `plan`, `collocate` and `simulate`: the
//! animated view of a motion (`shapeplan-view`, docs/animation.md) as one HTML file.

use crate::cli;
use anyhow::{Context, Result, bail};
use clap::ArgMatches;
use shapeplan_report::{File, write_files};
use shapeplan_scenario::Cmd;
use shapeplan_view::{Motion, ViewError, animation, read};
use std::path::PathBuf;

/// The page of a motion, or the error (nothing is written then).
pub fn page(motion: Result<Motion, ViewError>) -> Result<File> {
    animation(&motion?).context("animation")
}

/// Runs `shapeplan animate`.
pub fn run(m: &ArgMatches) -> Result<()> {
    let path = PathBuf::from(m.get_one::<String>("path").expect("required"));
    let s = cli::scenario(Cmd::Animate, m)?;
    let doc = s.document();
    // The files name their own system and preset; a preset or override without `--system`
    // would have nothing to apply to.
    if !doc.gives("system")
        && let Some((_, origin)) = doc
            .given()
            .find(|(k, _)| k == "preset" || k.starts_with("set."))
    {
        bail!("{origin}: applies to the system --system names; give --system too");
    }
    let asked = if doc.gives("system") {
        Some(s.problem()?.system)
    } else {
        None
    };
    let target = m
        .get_one::<String>("out")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            let dir = if path.is_dir() {
                path.clone()
            } else {
                path.parent().map(PathBuf::from).unwrap_or_default()
            };
            dir.join(shapeplan_view::FILE_NAME)
        });
    // A bare file name (`--out carry.html`) goes into the working directory.
    let dir = target
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .map_or_else(|| PathBuf::from("."), PathBuf::from);
    let name = target
        .file_name()
        .with_context(|| format!("--out {}: not a file name", target.display()))?
        .to_string_lossy()
        .into_owned();
    // The output is checked before the input is read (a FIFO or a device is refused).
    shapeplan_report::atomic::check_output(&dir, &[&name])?;
    let file = page(read::motion(
        &path,
        asked.as_ref(),
        shapeplan_problem::registry::SYSTEMS,
        &cli::limits(m)?,
    ))?;
    let written = write_files(&dir, &[File::new(name, file.contents)])?;
    outln!("wrote {}", written[0].display())?;
    Ok(())
}
