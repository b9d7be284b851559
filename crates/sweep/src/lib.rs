//! # shapeplan-sweep
//!
//! Sweeps (docs/sweeps.md): a base [`Problem`](shapeplan_problem::Problem) and one or two
//! varied settings (`duration`, `distance`, `body-share`, `system`, or a parameter of the
//! system), each with its grid (`SETTING=A:B:N` or `SETTING=v1,v2,..`, the grammar the command
//! line and scenario files share: [`Axis::parse`]); every grid point planned in parallel into
//! one [`PointRow`], whose columns are one table ([`COLUMNS`]) that makes `sweep.csv`, the JSON rows
//! and the Python package's arrays; and the figure. The CLI (`shapeplan sweep`) and the Python
//! package (`shapeplan.sweep`) both run sweeps through this crate and write the same bytes
//! ([`Sweep::files`]).
//!
//! ```
//! use shapeplan_problem::Problem;
//! use shapeplan_sweep::Sweep;
//!
//! let sweep = Sweep::new(Problem::default(), &["duration=5,6".to_string()]).unwrap();
//! let rows = sweep.run(&|_| {});
//! assert_eq!(rows.len(), 2);
//! assert_eq!(rows[1].duration, Some(6.0));
//! assert!(rows[1].rmse_world < rows[0].rmse_world);
//! assert!(sweep.csv(&rows).starts_with("vary_duration,system,duration_s,"));
//! // A bad spec is refused before anything is planned, naming the setting.
//! let e = Sweep::new(Problem::default(), &["speed=1,2".to_string()]).unwrap_err();
//! assert!(e.to_string().starts_with("vary[0] `speed=1,2`: unknown setting `speed`"));
//! ```

#![warn(missing_docs)]

pub mod axis;
pub mod error;
mod figure;
pub mod row;
pub mod sweep;
#[cfg(test)]
mod tests;

pub use axis::{Axis, Setting, Value};
pub use error::SweepError;
pub use row::{COLUMNS, Column, PointRow};
pub use sweep::Sweep;

use shapeplan_report::File;

impl Sweep {
    /// The sweep's files: `sweep.csv` and, when it has one, `sweep.svg` (write them with
    /// [`shapeplan_report::write_files`], one atomic set).
    pub fn files(&self, rows: &[PointRow]) -> Result<Vec<File>, shapeplan_report::ReportError> {
        let mut files = vec![File::new("sweep.csv", self.csv(rows))];
        if let Some(f) = self.figure(rows) {
            files.push(File::new("sweep.svg", f.to_svg()?));
        }
        Ok(files)
    }
}
