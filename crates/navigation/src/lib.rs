//! Navigation on a map (issue 25; docs/navigation.md): the map a robot moves on, read from the
//! ROS map_server format ([`ros`]) or a scenario's `[map]` table of shapes ([`shapes`]), as one
//! occupancy [`Grid`] of obstacle heights, and its clearance ([`field`], [`Map`]); the robot's
//! footprint from its body description ([`mod@footprint`]); the route ([`mod@search`]), the desired
//! trajectory along it ([`smooth`]) and the fastest timing whose planned footprint clears the
//! map ([`mod@navigate`]).
//!
//! No file I/O of its own: a map's files are read through [`shapeplan_problem::input`].

pub mod error;
pub mod field;
pub mod file;
pub mod footprint;
pub mod grid;
pub mod map;
pub mod navigate;
pub mod ros;
pub mod search;
pub mod shapes;
pub mod smooth;

pub use error::{ErrorKind, MapError};
pub use field::Field;
pub use file::{NavFile, load};
pub use footprint::{Capsule, footprint, footprint_into};
pub use grid::{FULL_HEIGHT, Grid};
pub use map::Map;
pub use navigate::{NavError, Navigated, Navigation, Try, Verdict, navigate, try_timing};
pub use search::{Route, search};
pub use shapes::MapSpec;

#[cfg(test)]
mod route_tests;
#[cfg(test)]
mod tests;
