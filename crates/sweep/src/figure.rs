//! The sweep's figure: tracking error and lean against the varied setting.

use crate::axis::{Setting, Value};
use crate::row::PointRow;
use crate::sweep::Sweep;
use shapeplan_planner::LinearLimits;
use shapeplan_plot::{Chart, Figure, HLine, LegendPosition, Series, Style};

impl Sweep {
    /// The sweep figure (`sweep.svg`): world RMSE and peak lean against the first numeric
    /// setting, one line per value of the other setting. `None` when no setting is numeric or
    /// no point planned.
    pub fn figure(&self, rows: &[PointRow]) -> Option<Figure> {
        let (axes, grid) = (&self.axes, &self.grid);
        // The x axis is the first numeric setting; the other (if any) gives the lines.
        let xa = axes.iter().position(|a| a.setting != Setting::System)?;
        let la = (0..axes.len()).find(|&i| i != xa);
        let nlines = la.map_or(1, |l| axes[l].values.len());
        let mut rmse = Vec::new();
        let mut lean = Vec::new();
        for line in 0..nlines {
            let (mut xs, mut r, mut l) = (Vec::new(), Vec::new(), Vec::new());
            for (g, row) in grid.iter().zip(rows) {
                if la.is_some_and(|la| g[la] != line) {
                    continue;
                }
                if let (Value::Number(x), Some(e), Some(p)) =
                    (&axes[xa].values[g[xa]], row.rmse_world, row.peak_lean_deg)
                {
                    xs.push(*x);
                    r.push(e * 100.0);
                    l.push(p);
                }
            }
            if xs.is_empty() {
                continue;
            }
            let name = match la {
                Some(la) if axes[la].setting == Setting::System => {
                    axes[la].values[line].to_string()
                }
                Some(la) => format!("{} = {}", axes[la].setting.name(), axes[la].values[line]),
                None => rows[0].system.clone(),
            };
            rmse.push(Series::new(&name, &xs, &r));
            lean.push(Series::new(&name, &xs, &l));
        }
        if rmse.is_empty() {
            return None;
        }
        let failed = rows.iter().filter(|r| r.rmse_world.is_none()).count();
        let note = if failed > 0 {
            format!(
                " ({failed} of {} grid points not planned: see sweep.csv)",
                rows.len()
            )
        } else {
            String::new()
        };
        let x_label = axes[xa].setting.axis_label();
        let limits = LinearLimits::default();
        let style = Style {
            markers: true,
            ..Style::default()
        };
        Some(Figure {
            panels: vec![
                (
                    Chart {
                        title: format!(
                            "Position tracking error vs {}{note}",
                            axes[xa].setting.name()
                        ),
                        x_label: x_label.clone(),
                        y_label: "world position RMSE (cm)".into(),
                        series: rmse,
                    },
                    style.clone(),
                ),
                (
                    Chart {
                        title: format!("Peak body lean vs {}", axes[xa].setting.name()),
                        x_label,
                        y_label: "peak body lean (deg)".into(),
                        series: lean,
                    },
                    Style {
                        hlines: vec![HLine {
                            name: format!("linear region {}° (body)", limits.body_deg),
                            y: limits.body_deg,
                            symmetric: false,
                        }],
                        legend: LegendPosition::UpperRight,
                        ..style
                    },
                ),
            ],
        })
    }
}
