//! The JSON documents shapeplan writes and reads back, as serde types shared by the writer
//! (this crate) and the readers (`animate`'s `shapeplan_view::read`): `plan.json`
//! ([`PlanDoc`]), a simulation's `summary.json` ([`SimulationSummary`]) and a navigation's
//! `map.json` ([`MapDoc`]). A field the
//! writer adds is a field the reader knows by the same name; the fields are declared in
//! alphabetical order, the order `serde_json` writes a map's keys in, so the documents are
//! byte for byte what they were when they were built as untyped maps.

use serde::{Deserialize, Serialize};

/// `plan.json`: a plan, everything `plan --json` prints.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlanDoc {
    /// Whether the plan is executable (inside the floor-contact lean).
    #[serde(default)]
    pub feasible: bool,
    /// Optimiser iterations.
    #[serde(default)]
    pub iterations: u64,
    /// The objective at the end, J.
    #[serde(default)]
    pub j: f64,
    /// J per iteration (0: at K⁰).
    #[serde(default)]
    pub j_history: Vec<f64>,
    /// The gain K, rows.
    #[serde(default)]
    pub k: Vec<Vec<f64>>,
    /// The initial gain K⁰, rows.
    #[serde(default)]
    pub k0: Vec<Vec<f64>>,
    /// `position` or `acceleration`.
    #[serde(default)]
    pub objective: String,
    /// Peak |q̈_x| per position coordinate.
    #[serde(default)]
    pub peak_acceleration: Vec<f64>,
    /// Peak |q_s| per shape, degrees.
    #[serde(default)]
    pub peak_shape_deg: Vec<f64>,
    /// Each shape's linear-region bound (Sec. IV-E), degrees, what its peak is reported
    /// against; `null` on a constrained shape (it follows its profile).
    #[serde(default)]
    pub shape_bound_deg: Vec<Option<f64>>,
    /// The position coordinates' names.
    #[serde(default)]
    pub position: Vec<String>,
    /// The parameter preset.
    pub preset: Option<String>,
    /// RMSE of `r_w θ` against the desired path, m.
    #[serde(default)]
    pub rmse_theta: f64,
    /// RMSE of the world position against the desired path, m.
    #[serde(default)]
    pub rmse_world: f64,
    /// The sampled trajectories.
    pub samples: PlanSamples,
    /// The shape coordinates' names.
    #[serde(default)]
    pub shape: Vec<String>,
    /// The optimiser's status word.
    #[serde(default)]
    pub status: String,
    /// The status with its reason (and the absurdity of an infeasible plan).
    #[serde(default)]
    pub status_detail: String,
    /// The system's registry name.
    pub system: String,
    /// Planning time, s (differs on every run).
    #[serde(default)]
    pub wall_time_s: f64,
    /// The planner's warnings.
    #[serde(default)]
    pub warnings: Vec<String>,
}

/// `plan.json`'s `samples`: one row per sample time.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlanSamples {
    /// Shapes `q_s`, rad.
    pub qs: Vec<Vec<f64>>,
    /// Shape accelerations.
    #[serde(default)]
    pub qs_ddot: Vec<Vec<f64>>,
    /// Shape rates.
    #[serde(default)]
    pub qs_dot: Vec<Vec<f64>>,
    /// Position coordinates `q_x` as planned.
    pub qx: Vec<Vec<f64>>,
    /// Position accelerations.
    #[serde(default)]
    pub qx_ddot: Vec<Vec<f64>>,
    /// Position coordinates desired.
    #[serde(default)]
    pub qx_desired: Vec<Vec<f64>>,
    /// Sample times, s.
    pub t: Vec<f64>,
    /// World position as planned, m.
    pub world: Vec<Vec<f64>>,
    /// World position desired, m.
    pub world_desired: Vec<Vec<f64>>,
}

/// A simulation's `summary.json` (what `simulate --json` prints), and what `animate` reads
/// of it: the system and its preset.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SimulationSummary {
    /// Distance to the desired goal at the end, m.
    #[serde(default)]
    pub final_error_m: f64,
    /// The input names.
    #[serde(default)]
    pub inputs: Vec<String>,
    /// Largest distance to the plan, m.
    #[serde(default)]
    pub max_error_m: f64,
    /// Largest distance from the start, m.
    #[serde(default)]
    pub max_excursion_m: f64,
    /// Largest body lean, degrees.
    #[serde(default)]
    pub max_lean_deg: f64,
    /// Mean body lean per lean coordinate, degrees.
    #[serde(default)]
    pub mean_lean_deg: Vec<f64>,
    /// `{"status": …}` with `t`, `lean_deg` or `reason` ([`crate::simulation::status_json`]).
    #[serde(default)]
    pub outcome: serde_json::Value,
    /// What the paper reports for the scenario.
    #[serde(default)]
    pub paper: serde_json::Value,
    /// Peak compensation per shape, degrees.
    #[serde(default)]
    pub peak_compensation_deg: Vec<f64>,
    /// Peak planned angle per shape, degrees.
    #[serde(default)]
    pub peak_planned_deg: Vec<f64>,
    /// Peak simulated |q_s| per shape, degrees.
    #[serde(default)]
    pub peak_shape_deg: Vec<f64>,
    /// Each shape's linear-region bound (Sec. IV-E), degrees, what its peaks are reported
    /// against; `null` on a constrained shape (it follows its profile).
    #[serde(default)]
    pub shape_bound_deg: Vec<Option<f64>>,
    /// Peak shape tracking error per shape, degrees.
    #[serde(default)]
    pub peak_shape_error_deg: Vec<f64>,
    /// Peak input magnitude per input, N·m (N for a cart).
    #[serde(default)]
    pub peak_torque_nm: Vec<f64>,
    /// The plan's status and its RMSE against the desired path.
    #[serde(default)]
    pub plan: serde_json::Value,
    /// The parameter preset, where the writer knew it.
    #[serde(default)]
    pub preset: Option<String>,
    /// Replanning's counts and times (only runs that replanned).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub replan: Option<serde_json::Value>,
    /// RMSE of the simulated against the planned world position, m: the plan the controllers
    /// tracked at each tick (under replanning the newest, which follows the run wherever it
    /// goes: see [`Self::vs_desired`] and [`Self::vs_first_plan`]).
    #[serde(default)]
    pub rmse_world_m: f64,
    /// The simulated world position against the desired path: `rmse_m`, `max_m`, `final_m`.
    #[serde(default)]
    pub vs_desired: serde_json::Value,
    /// The simulated world position against the first plan (made from rest before the run),
    /// where the run replanned: `rmse_m`, `max_m`, `final_m`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vs_first_plan: Option<serde_json::Value>,
    /// Control ticks with a clipped compensation.
    #[serde(default)]
    pub saturated_ticks: u64,
    /// The scenario's name.
    #[serde(default)]
    pub scenario: String,
    /// The shape names.
    #[serde(default)]
    pub shapes: Vec<String>,
    /// The system's registry name.
    pub system: String,
    /// Control ticks run.
    #[serde(default)]
    pub ticks: u64,
}

/// `map.json`, written by `navigate --out` beside the plan: the map's bounds and its
/// obstacles as rectangles, which the animated view draws (`shapeplan_view::read`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MapDoc {
    /// Lower-left and upper-right corners of the map, m.
    pub bounds: [[f64; 2]; 2],
    /// Whether the map is a line map (the corridor of a system that moves along x).
    #[serde(default)]
    pub line: bool,
    /// The obstacles.
    #[serde(default)]
    pub obstacles: Vec<ObstacleDoc>,
    /// The grid's cell side, m.
    pub resolution: f64,
}

/// One obstacle rectangle of a [`MapDoc`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ObstacleDoc {
    /// Its height, m; `null`: full height (every part of the robot meets it).
    pub height: Option<f64>,
    /// Upper-right corner, m.
    pub max: [f64; 2],
    /// Lower-left corner, m.
    pub min: [f64; 2],
}
