//! A varied setting and its grid: `SETTING=A:B:N` (N values from A to B) or
//! `SETTING=v1,v2,..`, the grammar the command line and scenario files share.

use shapeplan_problem::{Entry, Limits, limits, registry};

/// What a varied setting changes.
#[derive(Clone, Debug, PartialEq)]
pub enum Setting {
    /// The line's (or hold's) duration, s.
    Duration,
    /// The line's length, m, along its direction.
    Distance,
    /// The body's contribution ratio (the rest split evenly over the other shape sets).
    BodyShare,
    /// The system.
    System,
    /// A parameter of the system, by name.
    Parameter(String),
}

impl Setting {
    /// The name as written (`duration`, `body-share`, `m_b`).
    pub fn name(&self) -> &str {
        match self {
            Setting::Duration => "duration",
            Setting::Distance => "distance",
            Setting::BodyShare => "body-share",
            Setting::System => "system",
            Setting::Parameter(p) => p,
        }
    }

    /// The figure's axis label.
    pub fn axis_label(&self) -> String {
        match self {
            Setting::Duration => "duration of the move (s)".into(),
            Setting::Distance => "distance of the move (m)".into(),
            Setting::BodyShare => "body share of the motion (contribution ratio)".into(),
            Setting::System => "system".into(),
            Setting::Parameter(p) => format!("parameter {p}"),
        }
    }
}

/// One value of a setting.
#[derive(Clone, Debug)]
pub enum Value {
    /// A number.
    Number(f64),
    /// A system.
    System(&'static Entry),
}

impl Value {
    /// Whether two grid values are the same point.
    fn same(&self, other: &Value) -> bool {
        match (self, other) {
            (Value::Number(x), Value::Number(y)) => x == y,
            (Value::System(x), Value::System(y)) => x.name == y.name,
            _ => false,
        }
    }
}

impl std::fmt::Display for Value {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Value::Number(v) => write!(f, "{v}"),
            Value::System(e) => f.write_str(e.name),
        }
    }
}

/// A varied setting and its grid.
#[derive(Clone, Debug)]
pub struct Axis {
    /// The setting.
    pub setting: Setting,
    /// Its values, in order.
    pub values: Vec<Value>,
}

/// The systems a list of varied settings plans on: the `system=` list if one is given, else
/// `base`.
pub fn systems_of(
    texts: &[String],
    base: &'static Entry,
) -> Result<Vec<&'static Entry>, (usize, String)> {
    for (i, v) in texts.iter().enumerate() {
        if let Some(list) = v.trim().strip_prefix("system=") {
            return list
                .split(',')
                .map(|s| registry::find(s.trim()))
                .collect::<Result<_, _>>()
                .map_err(|e| (i, e.to_string()));
        }
    }
    Ok(vec![base])
}

/// Numbers of a grid, each finite.
fn numbers(text: &str) -> Result<Vec<f64>, String> {
    text.split(',')
        .map(|t| {
            let t = t.trim();
            t.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| format!("`{t}` is not a finite number"))
        })
        .collect()
}

impl Axis {
    /// Parses `SETTING=GRID`; `systems` are the systems the sweep plans on (a parameter must
    /// be every one's). The grid's size is checked against the sweep-points cap of `limits`
    /// before it is made.
    pub fn parse(text: &str, systems: &[&'static Entry], limits: &Limits) -> Result<Self, String> {
        let (name, grid) = text
            .split_once('=')
            .ok_or("expected SETTING=A:B:N or SETTING=v1,v2,..")?;
        let (name, grid) = (name.trim(), grid.trim());
        let setting = match name {
            "duration" => Setting::Duration,
            "distance" => Setting::Distance,
            "body-share" => Setting::BodyShare,
            "system" => Setting::System,
            p if systems.iter().all(|e| e.has_parameter(p)) => Setting::Parameter(p.to_string()),
            p => {
                let names: Vec<&str> = systems.iter().map(|e| e.name).collect();
                let params: Vec<&str> = systems
                    .iter()
                    .flat_map(|e| e.params.iter().map(|spec| spec.name))
                    .collect();
                return Err(format!(
                    "unknown setting `{p}`; allowed: duration, distance, body-share, system, or a parameter of {} ({})",
                    names.join(", "),
                    params.join(", ")
                ));
            }
        };
        if grid.is_empty() {
            return Err("empty grid".into());
        }
        let values = if setting == Setting::System {
            grid.split(',')
                .map(|s| {
                    registry::find(s.trim())
                        .map(Value::System)
                        .map_err(|e| e.to_string())
                })
                .collect::<Result<Vec<_>, _>>()?
        } else if let [a, b, n] = grid.split(':').collect::<Vec<_>>()[..] {
            let ends = numbers(&format!("{a},{b}"))?;
            let n: usize = n
                .trim()
                .parse()
                .map_err(|_| format!("`{n}` is not a count of grid points"))?;
            // The cap before the grid is allocated (`A:B:18446744073709551615` would overflow).
            let cap = limits.sweep_points;
            limits::check_named("points", n as u64, cap as u64, "sweep-points")
                .map_err(|e| e.to_string().replacen("points: ", "", 1))?;
            match n {
                0 => return Err("empty grid (0 points)".into()),
                1 => vec![Value::Number(ends[0])],
                _ => (0..n)
                    .map(|i| {
                        Value::Number(ends[0] + (ends[1] - ends[0]) * i as f64 / (n - 1) as f64)
                    })
                    .collect(),
            }
        } else if grid.contains(':') {
            return Err(format!("`{grid}`: a range is A:B:N"));
        } else {
            numbers(grid)?.into_iter().map(Value::Number).collect()
        };
        // A value listed twice would plan one point twice and draw it as two: an error.
        for (i, v) in values.iter().enumerate() {
            if values[..i].iter().any(|w| w.same(v)) {
                return Err(format!("`{v}` is given more than once"));
            }
        }
        Ok(Axis { setting, values })
    }
}
