//! What `shapeplan systems --json` and `shapeplan inspect --json` print, for every front end
//! (the CLI, Python's `systems()` and `System.inspect()`).

use crate::table::rows;
use serde_json::{Map, Value, json};
use shapeplan_core::Contributions;
use shapeplan_results::{Entry, Inspection, ShapeState, SystemInfo};

/// One system of `systems --json`: name, dimensions, coordinates, shape sets, presets and
/// parameter names; `info` is the entry built with its default preset.
pub fn system_json(e: &Entry, info: &SystemInfo) -> Value {
    let d = e.dims;
    json!({
        "name": e.name,
        "about": e.about,
        "n": d.n, "n_x": d.nx, "n_s": d.ns, "n_sa": d.nsa,
        "coordinates": info.coordinates.iter().map(|c| json!({
            "name": c.name, "unit": c.unit, "role": format!("{:?}", c.role),
        })).collect::<Vec<_>>(),
        "shape_sets": info.shape_sets.iter().map(|s| json!({
            "name": s.name, "indices": s.indices, "actuated": s.actuated,
        })).collect::<Vec<_>>(),
        "presets": e.presets,
        "default_preset": e.default_preset,
        "parameters": e.params.iter().map(|p| p.name).collect::<Vec<_>>(),
    })
}

/// `inspect --json`: the system, its parameters, the contributions, K⁰_qs and K⁰_qx
/// (row-major) and, given a state, the state with Γ and Γ'.
pub fn inspection_json(
    r: &Inspection,
    contributions: &Contributions,
    state: Option<&ShapeState>,
) -> Value {
    let sys = &r.system;
    let mut obj = json!({
        "system": sys.name,
        "preset": sys.preset,
        "parameters": sys.parameters.iter().map(|(k, v)| (k.to_string(), json!(v))).collect::<Map<_, _>>(),
        "position": sys.positions(),
        "shape": sys.shapes(),
        "contributions": contributions.pairs().iter().map(|(k, v)| (k.clone(), json!(v))).collect::<Map<_, _>>(),
        "k0_qs": rows(&r.k0_qs),
        "k0_qx": rows(&r.k0_qx),
    });
    if let (Some(st), Some(gamma), Some(gamma_static)) = (state, &r.gamma, &r.gamma_static) {
        obj["qs"] = json!(st.qs);
        obj["qs_dot"] = json!(st.qs_dot);
        obj["qs_ddot"] = json!(st.qs_ddot);
        obj["gamma"] = json!(gamma.as_slice());
        obj["gamma_static"] = json!(gamma_static.as_slice());
    }
    obj
}
