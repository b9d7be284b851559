//! Which system, with which parameters: [`SystemChoice`] and [`SystemInfo`], now in
//! `shapeplan-results` (below the systems), re-exported at their former path. The generic
//! visit of a choice is the registry's ([`crate::Visit`]).

pub use shapeplan_results::choice::*;
