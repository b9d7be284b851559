//! Navigation on a map (issue 25; docs/navigation.md): the map a robot moves on, read from the
//! ROS map_server format ([`ros`]) or a scenario's `[map]` table of shapes ([`shapes`]), as one
//! occupancy [`Grid`] of obstacle heights, and its clearance ([`field`], [`Map`]); the robot's
//! footprint from its body description ([`mod@footprint`]); the route ([`mod@search`]), the desired
//! trajectory along it ([`smooth`]) and the fastest timing whose planned footprint clears the
//! map ([`mod@navigate`]); its output files ([`files`]) for every front end, the figure and the
//! obstacles the animated view draws ([`figure`]). A system that moves along a line navigates
//! a line map ([`mod@line`]); a task visits waypoints or goes round a surveillance loop
//! ([`task`]); moving obstacles ([`mod@movers`]) and the closed-loop run among them,
//! replanning ([`mod@drive`]: waits, a route round the movers' swept region ([`reroute`]),
//! steps aside and swerves; which collisions are unavoidable, [`avoidable`]).
//!
//! No file I/O of its own: a map's files are read through [`shapeplan_problem::input`].
//!
//! A wall across a 6 m × 4 m room: the straight line from the start to the goal crosses it,
//! the route goes around it and keeps its clearance (here 0.3 m) on every leg.
//!
//! ```
//! use shapeplan_navigation::{Map, file, search};
//! let text = r#"
//! [map]
//! bounds = [[0.0, 0.0], [6.0, 4.0]]
//! resolution = 0.05
//! boxes = [{ min = [2.8, 0.0], max = [3.2, 3.0] }]
//! [navigation]
//! start = [1.0, 1.0]
//! goal = [5.0, 1.0]
//! "#;
//! let nav = file::parse(text, "room.toml")?;
//! let map = Map::new(nav.map.build(
//!     "room.toml",
//!     std::path::Path::new("."),
//!     &shapeplan_problem::Limits::default(),
//! )?, "room.toml")?;
//! let route = search(&map, nav.navigation.start, nav.navigation.goal, 0.3, "room.toml")?;
//! assert!(route.points.len() > 2, "around the wall, not through it");
//! assert!(route.clearance(&map) >= 0.3);
//! # Ok::<(), shapeplan_navigation::MapError>(())
//! ```

pub mod avoidable;
pub mod crossings;
pub mod drive;
pub mod drive_files;
pub mod error;
pub mod field;
pub mod figure;
pub mod file;
pub mod files;
pub mod footprint;
pub mod grid;
pub mod line;
pub mod map;
pub mod movers;
pub mod navigate;
pub mod reroute;
pub mod ros;
pub mod scenario;
pub mod search;
pub mod shapes;
pub mod smooth;
pub mod task;

pub use drive::{Avoidance, Driven, drive, drive_navigated, replan_at};
pub use error::{ErrorKind, MapError};
pub use field::Field;
pub use file::{NavFile, load, problem};
pub use footprint::{Capsule, footprint, footprint_into};
pub use grid::{FULL_HEIGHT, Grid};
pub use line::LineSpec;
pub use map::Map;
pub use movers::{Mover, MoverSpec, movers};
pub use navigate::{
    NavError, Navigated, Navigation, Parts, Repair, Reroute, Touch, Try, Verdict, navigate,
    navigate_parts, try_timing,
};
pub use search::{Route, Tighten, search, search_tightened};
pub use shapes::MapSpec;
pub use task::Task;

#[cfg(test)]
mod drive_tests;
#[cfg(test)]
mod figure_tests;
#[cfg(test)]
mod lean_tests;
#[cfg(test)]
mod line_tests;
#[cfg(test)]
mod repair_tests;
#[cfg(test)]
mod route_tests;
#[cfg(test)]
mod task_tests;
#[cfg(test)]
mod tests;
