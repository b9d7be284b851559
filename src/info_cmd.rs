//! `shapeplan systems` and `shapeplan inspect`: what the registry holds, and one system's
//! matrices (K⁰_qs, K⁰_qx) and, given a state, Γ and Γ'.

use anyhow::{Context, Result};
use clap::ArgMatches;
use nalgebra::DMatrix;
use serde_json::json;
use shapeplan_core::{ModelError, check_finite};
use shapeplan_problem::{ShapeState, SystemChoice, registry};
use shapeplan_scenario::Cmd;

/// Comma-separated numbers, each finite; errors name `field[i]`.
fn parse_vector(field: &str, text: &str) -> Result<Vec<f64>, ModelError> {
    let values = text
        .split(',')
        .map(str::trim)
        .enumerate()
        .map(|(i, t)| {
            t.parse::<f64>().map_err(|_| ModelError::Parse {
                field: format!("{field}[{i}]"),
                reason: format!("`{t}` is not a number"),
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    check_finite(field, &values)?;
    Ok(values)
}

/// Runs `shapeplan systems`.
pub fn systems(json: bool) -> Result<()> {
    let mut out = Vec::new();
    for e in registry::SYSTEMS {
        let info = SystemChoice::new(e)
            .info()
            .with_context(|| format!("building {}", e.name))?;
        let d = e.dims;
        out.push(shapeplan_report::inspect::system_json(e, &info));
        if json {
            continue;
        }
        outln!("{}  ({})", e.name, e.about)?;
        outln!(
            "  n = {}, n_x = {}, n_s = {} (n_sa = {})",
            d.n,
            d.nx,
            d.ns,
            d.nsa
        )?;
        let coords: Vec<String> = info
            .coordinates
            .iter()
            .map(|c| format!("{} [{}]", c.name, c.unit))
            .collect();
        outln!("  coordinates: {}", coords.join(", "))?;
        let sets: Vec<String> = info
            .shape_sets
            .iter()
            .map(|s| {
                format!(
                    "{}{}",
                    s.name,
                    if s.actuated { "" } else { " (unactuated)" }
                )
            })
            .collect();
        outln!("  shape sets:  {}", sets.join(", "))?;
        outln!(
            "  presets:     {} (default {})",
            e.presets.join(", "),
            e.default_preset
        )?;
        outln!(
            "  parameters:  {}",
            e.params
                .iter()
                .map(|p| p.name)
                .collect::<Vec<_>>()
                .join(", ")
        )?;
        outln!()?;
    }
    if json {
        outln!(
            "{}",
            serde_json::to_string_pretty(&json!({ "systems": out }))?
        )?;
    }
    Ok(())
}

fn print_matrix(
    title: &str,
    row_names: &[&str],
    col_names: &[&str],
    m: &DMatrix<f64>,
) -> Result<()> {
    outln!("{title}")?;
    out!("{:>12}", "")?;
    for c in col_names {
        out!("{c:>14}")?;
    }
    outln!()?;
    for (r, name) in m.row_iter().zip(row_names) {
        out!("{name:>12}")?;
        for &v in r.iter() {
            // Print an exact zero as 0, not -0 (AD yields signed zeros).
            let v = if v == 0.0 { 0.0 } else { v };
            out!("{v:>14.6}")?;
        }
        outln!()?;
    }
    outln!()?;
    Ok(())
}

/// Runs `shapeplan inspect`: the system, preset, overrides and contributions are the
/// document's keys (the flags laid onto an empty document, checked by the one converter); the
/// state is the command line's own.
pub fn inspect(m: &ArgMatches) -> Result<()> {
    let problem = crate::cli::scenario(Cmd::Inspect, m)?.problem()?;
    let choice = problem.system;
    let contributions = problem.planner.contributions().clone();
    let ns = choice.entry.dims.ns;
    let text = |flag: &str| m.get_one::<String>(flag);
    let (qs, qs_dot, qs_ddot) = (text("qs"), text("qs-dot"), text("qs-ddot"));
    let state = if qs.is_some() || qs_dot.is_some() || qs_ddot.is_some() {
        let get = |field: &str, v: Option<&String>| -> Result<Vec<f64>> {
            Ok(v.map_or_else(|| Ok(vec![0.0; ns]), |t| parse_vector(field, t))?)
        };
        Some(ShapeState {
            qs: get("qs", qs)?,
            qs_dot: get("qs_dot", qs_dot)?,
            qs_ddot: get("qs_ddot", qs_ddot)?,
        })
    } else {
        None
    };
    let r = choice.inspect(&contributions, state.as_ref())?;
    let sys = &r.system;
    let (position, shape) = (sys.positions(), sys.shapes());
    if crate::cli::json(m) {
        let obj = shapeplan_report::inspect::inspection_json(&r, &contributions, state.as_ref());
        outln!("{}", serde_json::to_string_pretty(&obj)?)?;
        return Ok(());
    }
    outln!("system {} (preset {})", sys.name, sys.preset)?;
    let params: Vec<String> = sys
        .parameters
        .iter()
        .map(|(k, v)| format!("{k} = {v}"))
        .collect();
    outln!("parameters: {}\n", params.join(", "))?;
    print_matrix(
        "K0_qs (Eq. 16): q̈_x = K0_qs q_s",
        &position,
        &shape,
        &r.k0_qs,
    )?;
    let contrib: Vec<String> = contributions
        .pairs()
        .iter()
        .map(|(k, v)| format!("{k}={v}"))
        .collect();
    print_matrix(
        &format!(
            "K0_qx (Eqs. 19/24), contributions {}: q_s = K0_qx q̈_x",
            contrib.join(",")
        ),
        &shape,
        &position,
        &r.k0_qx,
    )?;
    if let (Some(st), Some(gamma), Some(gamma_static)) = (&state, &r.gamma, &r.gamma_static) {
        outln!(
            "at q_s = {:?}, q̇_s = {:?}, q̈_s = {:?}:",
            st.qs,
            st.qs_dot,
            st.qs_ddot
        )?;
        for (i, name) in position.iter().enumerate() {
            outln!(
                "  Γ[{name}] = {:.9} rad/s²   Γ'[{name}] = {:.9} rad/s²",
                gamma[i],
                gamma_static[i]
            )?;
        }
    }
    Ok(())
}
