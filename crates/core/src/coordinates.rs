//! Coordinates and shape sets: where each generalised coordinate sits in the partition
//! `q = [q_x, q_sa, q_su]` (Sec. III-B) and how the shape variables group into sets.
//!
//! Both the trait ([`mod@crate::system`]) and the weight matrix ([`crate::contributions`]) use these
//! types; they live here so that neither module depends on the other.

/// The role of a generalised coordinate in the partition `q = [q_x, q_sa, q_su]` (Sec. III-B).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// A position variable `q_x` (actuated; absent from `M`).
    Position,
    /// An actuated shape variable `q_sa` (e.g. an arm joint).
    ActuatedShape,
    /// An unactuated shape variable `q_su` (e.g. a body lean angle).
    UnactuatedShape,
}

/// A generalised coordinate: its name (as in the paper), unit and role.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Coordinate {
    /// Name, e.g. `theta_x`, `phi_y`, `alpha_lx`.
    pub name: &'static str,
    /// Unit, e.g. `rad`, `m`.
    pub unit: &'static str,
    /// Where the coordinate sits in the partition.
    pub role: Role,
}

/// A shape set (Sec. III-B): `n_x` shape variables that can independently accelerate every
/// position variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ShapeSet {
    /// Name used for contributions, e.g. `body`, `left-arm`, `right-arm`.
    pub name: &'static str,
    /// Indices into the shape vector `q_s` (not into `q`).
    pub indices: &'static [usize],
    /// Whether the set is actuated (arms) or not (the body).
    pub actuated: bool,
}
