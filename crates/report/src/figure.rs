//! Pieces shared by the figures of plans and collocation solutions.

use crate::File;
use crate::ReportError;
use crate::table::column;
use shapeplan_plot::{Figure, LineStyle, Series};

/// Desired (dashed) against actual (solid) world position per axis, one colour per axis: the
/// series and their styles.
pub(crate) fn desired_vs_actual(
    t: &[f64],
    desired: &nalgebra::DMatrix<f64>,
    actual: &nalgebra::DMatrix<f64>,
    actual_name: &str,
) -> (Vec<Series>, Vec<LineStyle>) {
    let axes = ["x", "y"];
    let (mut series, mut lines) = (Vec::new(), Vec::new());
    for (a, axis) in axes.iter().enumerate().take(actual.ncols()) {
        series.push(Series::new(
            &format!("{axis} desired"),
            t,
            &column(desired, a),
        ));
        series.push(Series::new(
            &format!("{axis} {actual_name}"),
            t,
            &column(actual, a),
        ));
        lines.push(LineStyle {
            colour: a,
            dashed: true,
        });
        lines.push(LineStyle {
            colour: a,
            dashed: false,
        });
    }
    (series, lines)
}

/// A figure as an SVG file called `name`.
pub(crate) fn svg(name: &str, fig: Figure) -> Result<File, ReportError> {
    Ok(File::new(name, fig.to_svg()?))
}
