//! A system's physical scale ([`Scale`], [`SystemChoice::scale`](crate::SystemChoice::scale)): in `shapeplan-results`,
//! re-exported at its former path.

pub use shapeplan_results::scale::*;
