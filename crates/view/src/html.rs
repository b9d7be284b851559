//! The page: the scene's points as delta-encoded integer channels in one inline JSON block,
//! and the viewer's script inline, so the file opens by double-click with no network.

use crate::error::ViewError;
use crate::motion::{Kind, Motion};
use crate::scene::{Part, Scene};
use nalgebra::DMatrix;
use serde_json::{Value, json};
use shapeplan_core::{Role, Shape};
use std::fmt::Write as _;

/// Quantisation of the channels: positions to 0.1 mm, angles to 1e-5 rad (≈ 0.0006°), inputs
/// to 1e-3 N·m, time to 1 µs — far below a pixel or a readout's last digit, and small enough
/// that a 10 s simulation at 500 Hz stays well under 2 MB (docs/animation.md).
pub const POSITION: f64 = 1e-4;
/// Angle quantum, rad.
pub const ANGLE: f64 = 1e-5;
/// Input quantum, N·m or N.
pub const TORQUE: f64 = 1e-3;
/// Time quantum, s.
pub const TIME: f64 = 1e-6;

/// `values` as integers of `scale`, each the difference from the previous one (the first from
/// zero), comma-separated: smooth signals need one or two digits a sample.
pub fn encode(values: impl IntoIterator<Item = f64>, scale: f64) -> String {
    let mut out = String::new();
    let mut prev = 0i64;
    for (i, v) in values.into_iter().enumerate() {
        // `check` keeps |v / scale| within MAX_QUANTA; saturating arithmetic keeps a value it
        // was not asked about from wrapping.
        let q = (v / scale).round() as i64;
        if i > 0 {
            out.push(',');
        }
        let _ = write!(out, "{}", q.saturating_sub(prev));
        prev = q;
    }
    out
}

/// Every value finite, else the error names the field and the sample.
fn finite(field: &str, m: &DMatrix<f64>) -> Result<(), ViewError> {
    for k in 0..m.nrows() {
        for i in 0..m.ncols() {
            if !m[(k, i)].is_finite() {
                return Err(ViewError::Motion {
                    field: format!("{field}[{k}][{i}]"),
                    reason: format!("{} is not finite", m[(k, i)]),
                });
            }
        }
    }
    Ok(())
}

/// Checks a motion before drawing it: times finite and increasing, every signal finite.
pub fn check(m: &Motion) -> Result<(), ViewError> {
    if m.t.is_empty() {
        return Err(ViewError::Motion {
            field: "t".into(),
            reason: "no samples".into(),
        });
    }
    if let Some(k) = m.t.iter().position(|x| !x.is_finite()) {
        return Err(ViewError::Motion {
            field: format!("t[{k}]"),
            reason: "not finite".into(),
        });
    }
    // Finite, so `<=` is the negation of `>`.
    for (k, w) in m.t.windows(2).enumerate() {
        if w[1] <= w[0] {
            return Err(ViewError::Motion {
                field: format!("t[{}]", k + 1),
                reason: format!("{} does not follow {} (times must increase)", w[1], w[0]),
            });
        }
    }
    finite("q", &m.q)?;
    finite("world_desired", &m.world_desired)?;
    finite("world_planned", &m.world_planned)?;
    for (f, x) in [
        ("world_actual", &m.world_actual),
        ("compensation", &m.compensation),
        ("torque", &m.torque),
    ] {
        if let Some(x) = x {
            finite(f, x)?;
        }
    }
    // The page's channels are integers of their quantum, summed by the viewer in doubles:
    // every value must be within MAX_QUANTA quanta (exact in a double, no wrapped or saturated
    // integer), and the times must stay apart after quantising (else two samples collapse).
    within(
        "t",
        &DMatrix::from_column_slice(m.t.len(), 1, &m.t),
        TIME,
        "s",
    )?;
    for (k, w) in m.t.windows(2).enumerate() {
        if (w[1] / TIME).round() <= (w[0] / TIME).round() {
            return Err(ViewError::Motion {
                field: format!("t[{}]", k + 1),
                reason: format!(
                    "{} s is within the page's time step ({TIME} s) of the sample before it",
                    shapeplan_results::fmt::number(w[1])
                ),
            });
        }
    }
    within("q", &m.q, POSITION.min(ANGLE), "m or rad")?;
    within("world_desired", &m.world_desired, POSITION, "m")?;
    within("world_planned", &m.world_planned, POSITION, "m")?;
    if let Some(x) = &m.world_actual {
        within("world_actual", x, POSITION, "m")?;
    }
    if let Some(x) = &m.compensation {
        within("compensation", x, ANGLE, "rad")?;
    }
    if let Some(x) = &m.torque {
        within("torque", x, TORQUE, "N·m")?;
    }
    let doc = shapeplan_report::doc::MapDoc {
        bounds: [[0.0; 2]; 2],
        line: false,
        obstacles: m.obstacles.clone(),
        resolution: 1.0,
    };
    crate::read::obstacles_of("(motion)", doc)?;
    Ok(())
}

/// The largest channel value, in quanta: 2^51, so that every value and every difference of
/// two is an exact integer in the viewer's doubles (and in the writer's `i64`).
pub const MAX_QUANTA: f64 = (1u64 << 51) as f64;

/// Every value of `x` within [`MAX_QUANTA`] quanta of `scale`, else an error naming the field,
/// the sample, the value and the range.
fn within(field: &str, x: &DMatrix<f64>, scale: f64, unit: &str) -> Result<(), ViewError> {
    let bound = MAX_QUANTA * scale;
    for k in 0..x.nrows() {
        for i in 0..x.ncols() {
            if x[(k, i)].abs() > bound {
                return Err(ViewError::Motion {
                    field: format!("{field}[{k}][{i}]"),
                    reason: format!(
                        "{} is beyond the page's range of ±{} {unit}",
                        shapeplan_results::fmt::number(x[(k, i)]),
                        shapeplan_results::fmt::number(bound)
                    ),
                });
            }
        }
    }
    Ok(())
}

fn columns(m: &DMatrix<f64>, scale: f64) -> Vec<String> {
    (0..m.ncols())
        .map(|i| encode(m.column(i).iter().copied(), scale))
        .collect()
}

/// The page's data block.
pub fn data(m: &Motion, scene: &Scene) -> Value {
    let shapes: Vec<Value> = scene
        .drawn
        .iter()
        .map(|d| {
            let (kind, r, hl, top) = match d.shape {
                Shape::Sphere { radius } => ("sphere", radius, 0.0, 0),
                Shape::Cylinder {
                    radius,
                    half_length,
                } => ("cylinder", radius, half_length, 0),
                Shape::Box { .. } => ("box", 0.0, 0.0, 0),
                Shape::Link { from, to, radius } => {
                    ("link", radius, 0.0, usize::from(to[2] > from[2]))
                }
            };
            let npts = d.points.first().map_or(0, Vec::len);
            let pts: Vec<Vec<String>> = (0..npts)
                .map(|p| {
                    (0..3)
                        .map(|a| encode(d.points.iter().map(|f| f[p][a]), POSITION))
                        .collect()
                })
                .collect();
            let part = match d.part {
                Part::Ground => "ground",
                Part::Lean => "lean",
                Part::Other => "other",
            };
            json!({"kind": kind, "part": part, "r": r, "hl": hl, "top": top, "pts": pts})
        })
        .collect();
    let coords: Vec<Value> = scene
        .readouts
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let scale = if r.unit == "rad" { ANGLE } else { POSITION };
            json!({
                "name": r.name, "unit": r.unit,
                "role": match r.role { Role::Position => "position", Role::ActuatedShape => "actuated", Role::UnactuatedShape => "unactuated" },
                "bound": r.bound_deg, "floor": r.floor_deg,
                "q": encode(m.q.column(i).iter().copied(), scale),
            })
        })
        .collect();
    let named = |names: Vec<&str>, x: &DMatrix<f64>, scale: f64| -> Vec<Value> {
        names
            .iter()
            .zip(columns(x, scale))
            .map(|(n, q)| json!({"name": n, "q": q}))
            .collect()
    };
    let shape_names: Vec<&str> = scene.readouts[scene.nx..].iter().map(|r| r.name).collect();
    json!({
        "title": m.title,
        "system": scene.system,
        "kind": match m.kind { Kind::Plan => "plan", Kind::Simulation => "simulation" },
        "nx": scene.nx,
        "floor": scene.floor_z,
        "scale": {"position": POSITION, "angle": ANGLE, "torque": TORQUE, "time": TIME},
        "t": encode(m.t.iter().copied(), TIME),
        "shapes": shapes,
        "paths": {
            "desired": columns(&m.world_desired, POSITION),
            "planned": columns(&m.world_planned, POSITION),
            "actual": m.world_actual.as_ref().map(|w| columns(w, POSITION)),
        },
        "coords": coords,
        "comp": m.compensation.as_ref().map(|c| named(shape_names.clone(), c, ANGLE)),
        "torque": m.torque.as_ref().map(|u| named(scene.inputs.clone(), u, TORQUE)),
        "obstacles": m.obstacles.iter().map(|o| json!({"min": o.min, "max": o.max, "height": o.height})).collect::<Vec<_>>(),
    })
}

/// How many samples a page of [`page`] holds (its time channel's length), `None` if `page` is
/// not one.
pub fn samples_in(page: &str) -> Option<usize> {
    let t = page.split("\"t\":\"").nth(1)?.split('"').next()?;
    Some(if t.is_empty() {
        0
    } else {
        t.split(',').count()
    })
}

/// Escapes what would end the inline block or the title early.
fn escape_html(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// The whole page.
pub fn page(m: &Motion, scene: &Scene) -> String {
    // `<` inside JSON strings becomes \u003c so no `</script>` can close the block.
    let data = data(m, scene).to_string().replace('<', "\\u003c");
    include_str!("viewer.html")
        .replace("__TITLE__", &escape_html(&m.title))
        .replace("__SCRIPT__", include_str!("viewer.js"))
        .replace("__DATA__", &data)
}
