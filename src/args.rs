//! The problem's command-line flags (shared by `plan`, `sweep` and `collocate`) and how they
//! override a scenario file: the file is read into the typed [`Problem`] (its errors point
//! into the file), then each flag given replaces the field it names.

use anyhow::{Context, Result, bail};
use shapeplan_core::{Contributions, ModelError, check_finite};
use shapeplan_planner::{Method, Objective};
use shapeplan_problem::{ConstraintSpec, Problem, ShapeProfile, TrajectorySpec, registry};
use shapeplan_scenario::Scenario;
use std::path::PathBuf;

/// What to plan: system, parameters, trajectory, planner settings (everything of
/// `shapeplan plan` but its outputs).
#[derive(clap::Args, Default, Clone)]
pub struct ProblemArgs {
    /// Read the options from a TOML scenario file (schema: docs/scenarios.md).
    #[arg(long)]
    pub(crate) scenario: Option<PathBuf>,
    /// System name (see `shapeplan systems`). Default `ballbot`.
    #[arg(long)]
    pub(crate) system: Option<String>,
    /// Parameter preset (default: the system's own).
    #[arg(long)]
    pub(crate) preset: Option<String>,
    /// Override a parameter, e.g. `--set m_b=60`. Repeatable.
    #[arg(long = "set", value_name = "NAME=VALUE", allow_hyphen_values = true)]
    pub(crate) sets: Vec<String>,
    /// Desired trajectory: `line` (nonic, rest to rest; default), `bezier43` (Eq. 37, 10 s) or
    /// `hold`.
    #[arg(long)]
    pub(crate) trajectory: Option<String>,
    /// Start of the line (or the hold position), `X[,Y]` in metres. Default 0.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) from: Option<String>,
    /// End of the line, `X[,Y]` in metres. Default 2.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) to: Option<String>,
    /// Duration of the line or hold, s. Default 5.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) duration: Option<f64>,
    /// Sampling step, s (must divide the duration). Default 0.01.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) dt: Option<f64>,
    /// `position` (Σ‖q_x^p − q_x^d‖², default) or `acceleration` (Eq. 33).
    #[arg(long)]
    pub(crate) objective: Option<String>,
    /// `lm` (Levenberg–Marquardt, default), `nelder-mead`, or `k0` (no optimisation).
    #[arg(long)]
    pub(crate) method: Option<String>,
    /// Contribution ratios, e.g. `body=0.5,left-arm=0.25,right-arm=0.25` (default body=1).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) contributions: Option<String>,
    /// Hold a shape to a profile: `SHAPE=hold:DEG`, `SHAPE=ramp:DEG:START:RISE` (nonic from 0 to
    /// DEG starting at START s over RISE s, then held) or `SHAPE=pulse:DEG:START:RISE:HOLD:FALL`
    /// (there and back). Repeatable.
    #[arg(
        long = "constrain",
        value_name = "SHAPE=PROFILE",
        allow_hyphen_values = true
    )]
    pub(crate) constrain: Vec<String>,
    /// Plan even if the initial plan leaves the linear region (Sec. IV-E).
    #[arg(long)]
    pub(crate) allow_nonlinear: bool,
    /// Iteration limit. Default 100.
    #[arg(long)]
    pub(crate) max_iters: Option<u64>,
}

/// Comma-separated numbers, each finite; errors name `field[i]`.
pub(crate) fn parse_vector(field: &str, text: &str) -> Result<Vec<f64>, ModelError> {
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

/// `name=value` of `--set`.
pub(crate) fn parse_set(text: &str) -> Result<(String, f64), ModelError> {
    let (name, value) = text.split_once('=').ok_or_else(|| ModelError::Parse {
        field: "--set".into(),
        reason: format!("`{text}` is not of the form name=value"),
    })?;
    let v: f64 = value.trim().parse().map_err(|_| ModelError::Parse {
        field: format!("--set {}", name.trim()),
        reason: format!("`{}` is not a number", value.trim()),
    })?;
    Ok((name.trim().to_string(), v))
}

/// A point `X` or `X,Y` (metres) of a flag.
pub(crate) fn parse_xy(field: &str, text: &str) -> Result<[f64; 2]> {
    let v = parse_vector(field, text)?;
    match v[..] {
        [x] => Ok([x, 0.0]),
        [x, y] => Ok([x, y]),
        _ => bail!("{field}: expected X or X,Y, got {} values", v.len()),
    }
}

impl ProblemArgs {
    /// The options of a scenario file alone (no flags).
    pub fn from_file(path: &std::path::Path) -> Self {
        ProblemArgs {
            scenario: Some(path.to_path_buf()),
            ..ProblemArgs::default()
        }
    }

    /// Whether a trajectory flag is given (they replace the file's whole trajectory).
    fn gives_trajectory(&self) -> bool {
        self.trajectory.is_some()
            || self.from.is_some()
            || self.to.is_some()
            || self.duration.is_some()
    }

    /// The trajectory the flags describe (defaults: Table II's line).
    fn trajectory_spec(&self) -> Result<TrajectorySpec> {
        let from = match &self.from {
            Some(t) => parse_xy("--from", t)?,
            None => [0.0, 0.0],
        };
        let duration = self.duration.unwrap_or(5.0);
        let kind = self.trajectory.as_deref().unwrap_or("line");
        // A flag the chosen trajectory has no use for is an error, not ignored: `bezier43`
        // is the paper's fixed curve (10 s), a hold has no end point.
        let unused: &[(&str, bool)] = match kind {
            "bezier43" => &[
                ("--from", self.from.is_some()),
                ("--to", self.to.is_some()),
                ("--duration", self.duration.is_some()),
            ],
            "hold" => &[("--to", self.to.is_some())],
            _ => &[],
        };
        if let Some((flag, _)) = unused.iter().find(|(_, given)| *given) {
            bail!("{flag}: does not apply to --trajectory {kind}");
        }
        Ok(match kind {
            "line" => TrajectorySpec::Line {
                from: Some(from.to_vec()),
                to: match &self.to {
                    Some(t) => parse_xy("--to", t)?.to_vec(),
                    None => vec![2.0, 0.0],
                },
                duration,
                offset: None,
            },
            "bezier43" => TrajectorySpec::Bezier43 { offset: None },
            "hold" => TrajectorySpec::Hold {
                at: Some(from.to_vec()),
                duration,
                offset: None,
            },
            other => bail!("--trajectory: unknown `{other}`; allowed: line, bezier43, hold"),
        })
    }

    /// The problem: the scenario file (if any) read and checked, then every flag given laid
    /// over it; the result is checked as the run will check it (system, trajectory,
    /// constraints, planner settings).
    pub fn problem(&self) -> Result<Problem> {
        let mut p = match &self.scenario {
            Some(path) => Scenario::read(path)?.problem()?,
            None => Problem::default(),
        };
        if let Some(name) = &self.system {
            p.system.entry = registry::find(name)?;
        }
        if let Some(preset) = &self.preset {
            p.system.preset = Some(preset.clone());
        }
        for s in &self.sets {
            p.system.overrides.push(parse_set(s)?);
        }
        let info = p.system.info()?;
        if self.gives_trajectory() {
            p.trajectory = self.trajectory_spec()?;
        }
        let duration = p.desired()?.duration();
        // The request checks each setting as it is set (builders), so take it out and put
        // the updated one back.
        let mut planner = std::mem::take(&mut p.planner);
        if let Some(o) = &self.objective {
            planner = planner.with_objective(match o.as_str() {
                "position" => Objective::Position,
                "acceleration" => Objective::Acceleration,
                o => bail!("--objective: unknown `{o}`; allowed: position, acceleration"),
            });
        }
        if let Some(m) = &self.method {
            planner = planner.with_method(match m.as_str() {
                "lm" => Method::LevenbergMarquardt,
                "nelder-mead" => Method::NelderMead,
                "k0" => Method::InitialGuess,
                m => bail!("--method: unknown `{m}`; allowed: lm, nelder-mead, k0"),
            });
        }
        if let Some(c) = &self.contributions {
            planner = planner.with_contributions(Contributions::parse(c)?);
        }
        if self.allow_nonlinear {
            planner = planner.with_allow_nonlinear(true);
        }
        let shapes = info.shapes();
        for c in &self.constrain {
            let (name, prof) = c
                .split_once('=')
                .with_context(|| format!("--constrain `{c}`: expected SHAPE=PROFILE"))?;
            let shape = name.trim();
            if !shapes.contains(&shape) {
                bail!(
                    "--constrain: unknown shape `{shape}`; allowed: {}",
                    shapes.join(", ")
                );
            }
            let profile = ShapeProfile::parse(prof)
                .and_then(|p| p.trajectory(duration).map(|_| p))
                .map_err(|e| anyhow::anyhow!("--constrain {c}: {e}"))?;
            p.constraints.push(ConstraintSpec {
                shape: shape.to_string(),
                profile,
            });
        }
        // The numeric settings last, as the planner checks them after the constraints.
        if let Some(dt) = self.dt {
            planner = planner.with_dt(dt)?;
        }
        if let Some(n) = self.max_iters {
            planner = planner.with_max_iters(n)?;
        }
        p.planner = planner;
        p.request_for(&shapes, duration)?;
        Ok(p)
    }
}

/// Applies `--limit NAME=N` flags to the process's resource caps
/// ([`shapeplan_problem::limits`]).
pub(crate) fn set_limits(flags: &[String]) -> Result<()> {
    let mut limits = shapeplan_problem::limits::current();
    for f in flags {
        let (name, value) = f
            .split_once('=')
            .with_context(|| format!("--limit `{f}`: expected NAME=N"))?;
        let value: u64 = value.trim().parse().map_err(|_| {
            anyhow::anyhow!(
                "--limit {}: `{}` is not a whole number",
                name.trim(),
                value.trim()
            )
        })?;
        limits.set(name.trim(), value)?;
    }
    shapeplan_problem::limits::set(limits);
    Ok(())
}
