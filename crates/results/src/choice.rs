//! Which system, with which parameters: a registry entry, a preset and overrides; and a built
//! system as front ends list it.

use crate::entry::Entry;
use shapeplan_core::{Coordinate, Role, ShapeAcceleratedSystem, ShapeSet};

/// A system choice: the registry entry, the preset (`None`: the system's own) and parameter
/// overrides applied over it in order. Its operations on the built system are
/// [`SystemChoice::info`], [`SystemChoice::inspect`], [`SystemChoice::scale`],
/// [`SystemChoice::place`] and, for generic code, the registry's visit
/// (`shapeplan_problem::Visit`).
#[derive(Clone, Debug, PartialEq)]
pub struct SystemChoice {
    /// The system.
    pub entry: &'static Entry,
    /// Preset name; `None` takes the entry's default.
    pub preset: Option<String>,
    /// `name = value` overrides, applied in order over the preset.
    pub overrides: Vec<(String, f64)>,
}

impl SystemChoice {
    /// `entry` with its default preset and no overrides.
    pub fn new(entry: &'static Entry) -> Self {
        Self {
            entry,
            preset: None,
            overrides: Vec::new(),
        }
    }

    /// The preset in use (the named one, else the entry's default).
    pub fn preset_name(&self) -> &str {
        self.preset.as_deref().unwrap_or(self.entry.default_preset)
    }
}

/// A built system as front ends list it.
#[derive(Clone, Debug, PartialEq)]
pub struct SystemInfo {
    /// Machine name.
    pub name: &'static str,
    /// The preset it was built from.
    pub preset: String,
    /// The coordinates in the order of `q = [q_x, q_sa, q_su]`.
    pub coordinates: Vec<Coordinate>,
    /// The shape sets.
    pub shape_sets: &'static [ShapeSet],
    /// `(name, value)` of every parameter.
    pub parameters: Vec<(&'static str, f64)>,
}

impl SystemInfo {
    /// Names of the position coordinates `q_x`.
    pub fn positions(&self) -> Vec<&'static str> {
        self.names(|r| r == Role::Position)
    }

    /// Names of the shape coordinates `q_s = [q_sa, q_su]`.
    pub fn shapes(&self) -> Vec<&'static str> {
        self.names(|r| r != Role::Position)
    }

    /// Names of the actuated coordinates `[q_x, q_sa]` (the inputs act on them).
    pub fn inputs(&self) -> Vec<&'static str> {
        self.names(|r| r != Role::UnactuatedShape)
    }

    /// Names of the unactuated shapes `q_su` (the body leans).
    pub fn leans(&self) -> Vec<&'static str> {
        self.names(|r| r == Role::UnactuatedShape)
    }

    fn names(&self, pick: impl Fn(Role) -> bool) -> Vec<&'static str> {
        self.coordinates
            .iter()
            .filter(|c| pick(c.role))
            .map(|c| c.name)
            .collect()
    }
}

/// The info of a built system, with the preset name it came from.
pub fn info_of<S, const NX: usize, const NS: usize, const N: usize>(
    sys: &S,
    preset: String,
) -> SystemInfo
where
    S: ShapeAcceleratedSystem<NX, NS, N>,
{
    use shapeplan_core::ParameterSet;
    SystemInfo {
        name: sys.name(),
        preset,
        coordinates: sys.coordinates().to_vec(),
        shape_sets: sys.shape_sets(),
        parameters: sys.params().values(),
    }
}
