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

impl Role {
    /// The role of coordinate `i` of `q` for a system with `n_x = nx` position and `n_s = ns`
    /// shape variables: `q = [q_x (n_x), q_sa (n_s − n_x), q_su (n_x)]`, since `n_su = n_x`.
    pub const fn of(i: usize, nx: usize, ns: usize) -> Role {
        if i < nx {
            Role::Position
        } else if i < ns {
            // q_x and q_sa together are the first n_x + (n_s − n_x) = n_s coordinates.
            Role::ActuatedShape
        } else {
            Role::UnactuatedShape
        }
    }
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

/// The coordinates of a system with `n_x = NX` position variables from their `(name, unit)` in
/// the order of `q`; each role follows from the index ([`Role::of`]).
pub fn with_roles<const NX: usize, const N: usize>(
    names: [(&'static str, &'static str); N],
) -> [Coordinate; N] {
    const { assert!(2 * NX <= N, "n_su = n_x, so n >= 2 n_x") };
    let mut i = 0;
    names.map(|(name, unit)| {
        let role = Role::of(i, NX, N - NX);
        i += 1;
        Coordinate { name, unit, role }
    })
}

/// A shape set (Sec. III-B): `n_x` shape variables that can independently accelerate every
/// position variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ShapeSet {
    /// Name used for contributions, e.g. `body`, `left-arm`, `right-arm`.
    pub name: &'static str,
    /// Indices into the shape vector `q_s` (not into `q`).
    pub indices: &'static [usize],
    /// Whether the set is actuated (arms) or not (the body). Must agree with where the indices
    /// sit: `q_s = [q_sa, q_su]`, so an actuated set's indices are below `n_s − n_x` and the
    /// body's at or above (checked by the conformance kit).
    pub actuated: bool,
}

/// `0, 1, …, 15`: storage that shape sets can borrow index ranges from with a `'static`
/// lifetime (a system has at most [`crate::MAX_BODIES`] bodies, and fewer shapes).
const INDICES: [usize; 16] = [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15];

/// The one unactuated set `body` over `q_su` (the last `n_x` shape indices): the shape sets of
/// every system without actuated shapes (`n_s = n_x`), and the default of
/// [`crate::ShapeAcceleratedSystem::shape_sets`].
pub const fn body_set<const NX: usize, const NS: usize>() -> &'static [ShapeSet] {
    const {
        assert!(NX <= NS && NS <= INDICES.len(), "n_x <= n_s <= 16");
        &[ShapeSet {
            name: "body",
            indices: INDICES.split_at(NS).0.split_at(NS - NX).1,
            actuated: false,
        }]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roles_follow_the_partition() {
        // The ballbot with arms: q = [θx, θy, α_lx, α_ly, α_rx, α_ry, φx, φy].
        let roles: Vec<Role> = (0..8).map(|i| Role::of(i, 2, 6)).collect();
        use Role::*;
        let want = [
            Position,
            Position,
            ActuatedShape,
            ActuatedShape,
            ActuatedShape,
            ActuatedShape,
            UnactuatedShape,
            UnactuatedShape,
        ];
        assert_eq!(roles, want);
        let c = with_roles::<1, 2>([("x", "m"), ("phi", "rad")]);
        assert_eq!(
            c[1],
            Coordinate {
                name: "phi",
                unit: "rad",
                role: UnactuatedShape
            }
        );
        assert_eq!(c[0].role, Position);
    }

    #[test]
    fn the_body_set_is_q_su() {
        assert_eq!(body_set::<2, 6>()[0].indices, &[4, 5]);
        assert_eq!(body_set::<1, 1>()[0].indices, &[0]);
        assert!(!body_set::<2, 2>()[0].actuated);
    }
}
