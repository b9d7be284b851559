//! The task's route (docs/navigation.md): from the start to the goal, on a 2D map by the
//! route search ([`mod@crate::search`]) and on a line map the straight segment, checked to
//! cross no wall ([`crate::line`]).

use crate::error::MapError;
use crate::map::Map;
use crate::navigate::Navigation;
use crate::search::{Route, search};

/// The route of `nav` on `map` for a footprint that needs `inflation` (m) of clearance all
/// along it; `file` names the navigation file in errors.
pub fn route(map: &Map, nav: &Navigation, inflation: f64, file: &str) -> Result<Route, MapError> {
    if let Some(line) = map.line() {
        line.check_leg(
            map,
            ("navigation.start", nav.start[0]),
            ("navigation.goal", nav.goal[0]),
            inflation,
            file,
        )?;
    }
    search(map, nav.start, nav.goal, inflation, file)
}
