//! The systems shapeplan knows: one line per system, the only place outside the system crates
//! that names one.
//!
//! Each [`Entry`] carries what a front end lists (name, description, dimensions, presets,
//! parameter specs, all read from the system crate's own constants) and builds its system from
//! a preset and parameter overrides for a [`SystemVisitor`] ([`Entry::visit`]). Adding a
//! system: its folder under `systems/` (a workspace member by the `systems/*` glob), one
//! dependency line in this crate's `Cargo.toml`, and one line in the `registry!` list below
//! (docs/adding-a-system.md).

use crate::visitor::SystemVisitor;
use shapeplan_core::{ModelError, ParamSpec, ParameterSet, ShapeAcceleratedSystem, build_params};

/// Dimensions of a system: `n = n_x + n_s`, `n_s = n_sa + n_su`, `n_su = n_x`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Dims {
    /// Number of coordinates `n`.
    pub n: usize,
    /// Position variables `n_x`.
    pub nx: usize,
    /// Shape variables `n_s`.
    pub ns: usize,
    /// Actuated shape variables `n_sa`.
    pub nsa: usize,
}

/// One registered system.
#[derive(Debug)]
pub struct Entry {
    id: Id,
    /// Machine name (`ParameterSet::SYSTEM` of the system crate), e.g. `ballbot-arms`.
    pub name: &'static str,
    /// One-line description.
    pub about: &'static str,
    /// Dimensions.
    pub dims: Dims,
    /// Preset names.
    pub presets: &'static [&'static str],
    /// Preset used when none is named.
    pub default_preset: &'static str,
    /// Parameter specs, in display order.
    pub params: &'static [ParamSpec],
}

impl PartialEq for Entry {
    fn eq(&self, other: &Self) -> bool {
        self.id == other.id
    }
}

impl Eq for Entry {}

/// A system's constants, read at compile time from its crate (the const generic dimensions are
/// inferred from its one `ShapeAcceleratedSystem` impl).
const fn describe<S, const NX: usize, const NS: usize, const N: usize>(
    id: Id,
    about: &'static str,
) -> Entry
where
    S: ShapeAcceleratedSystem<NX, NS, N>,
{
    Entry {
        id,
        name: <S::Params as ParameterSet>::SYSTEM,
        about,
        dims: Dims {
            n: N,
            nx: NX,
            ns: NS,
            nsa: NS - NX,
        },
        presets: <S::Params as ParameterSet>::PRESETS,
        default_preset: <S::Params as ParameterSet>::DEFAULT_PRESET,
        params: <S::Params as ParameterSet>::SPECS,
    }
}

/// Builds a system from a preset (default: its own) and `name = value` overrides, checked.
fn build<S, const NX: usize, const NS: usize, const N: usize>(
    preset: Option<&str>,
    overrides: &[(String, f64)],
) -> Result<S, ModelError>
where
    S: ShapeAcceleratedSystem<NX, NS, N>,
{
    S::from_params(build_params::<S::Params>(preset, overrides)?)
}

macro_rules! registry {
    ($($konst:ident => $ty:ty, $about:literal;)*) => {
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        #[allow(clippy::upper_case_acronyms, non_camel_case_types)]
        enum Id {
            $($konst,)*
        }

        $(
            #[doc = concat!("`", stringify!($ty), "`: ", $about, ".")]
            pub const $konst: &Entry = &describe::<$ty, _, _, _>(Id::$konst, $about);
        )*

        /// Every system, in display order.
        pub const SYSTEMS: &[&Entry] = &[$($konst),*];

        impl Entry {
            /// Builds the system from `preset` (default: its own) and `overrides`, and runs
            /// `visitor` on it. Errors are the system's own: unknown preset or parameter, a
            /// value out of range.
            pub fn visit<V: SystemVisitor>(
                &self,
                preset: Option<&str>,
                overrides: &[(String, f64)],
                visitor: V,
            ) -> Result<V::Output, ModelError> {
                match self.id {
                    $(Id::$konst => {
                        let sys: $ty = build(preset, overrides)?;
                        Ok(visitor.visit(&sys))
                    })*
                }
            }
        }
    };
}

registry! {
    CART_POLE => shapeplan_cart_pole::CartPole, "planar cart-pole, q = [x, phi]";
    PLANAR_BALLBOT => shapeplan_planar_ballbot::PlanarBallbot, "planar ballbot, q = [theta, phi]";
    BALLBOT => shapeplan_ballbot::Ballbot, "3D ballbot without arms, q = [theta_x, theta_y, phi_x, phi_y]";
    BALLBOT_ARMS => shapeplan_ballbot_arms::BallbotArms, "3D ballbot with two 2-DOF arms, q = [theta, alpha_l, alpha_r, phi]";
    TWO_WHEELED => shapeplan_two_wheeled::TwoWheeled, "planar two-wheeled balancing robot (Segway-like), q = [theta, phi]";
}

/// The system `shapeplan plan` uses when none is named: the 3D ballbot of Table II.
pub const DEFAULT: &Entry = BALLBOT;

/// The entry called `name`.
pub fn find(name: &str) -> Result<&'static Entry, ModelError> {
    SYSTEMS
        .iter()
        .copied()
        .find(|e| e.name == name)
        .ok_or_else(|| ModelError::UnknownSystem {
            name: name.to_string(),
            allowed: names().join(", "),
        })
}

/// Every system's name, in display order.
pub fn names() -> Vec<&'static str> {
    SYSTEMS.iter().map(|e| e.name).collect()
}

impl Entry {
    /// Whether `name` is one of this system's parameters.
    pub fn has_parameter(&self, name: &str) -> bool {
        self.params.iter().any(|p| p.name == name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Derived from the registry itself (no list of names to edit when a system is added):
    /// each name is the system crate's `ParameterSet::SYSTEM`, found by `find`, and unique.
    #[test]
    fn names_come_from_the_system_crates_and_are_unique() {
        let names = names();
        assert_eq!(names.len(), SYSTEMS.len());
        assert!(names.contains(&<shapeplan_cart_pole::Params as ParameterSet>::SYSTEM));
        assert_eq!(
            BALLBOT_ARMS.name,
            <shapeplan_ballbot_arms::Params as ParameterSet>::SYSTEM
        );
        for (i, e) in SYSTEMS.iter().enumerate() {
            assert_eq!(find(e.name).unwrap(), *e);
            assert!(SYSTEMS[..i].iter().all(|o| o.name != e.name));
            assert!(e.presets.contains(&e.default_preset), "{}", e.name);
            assert_eq!(e.dims.n, e.dims.nx + e.dims.ns);
        }
        assert_eq!(BALLBOT_ARMS.dims.ns, 6);
        let err = find("ballbat").unwrap_err().to_string();
        assert!(err.contains("ballbat"), "{err}");
        assert!(
            names.iter().all(|n| err.contains(n)),
            "lists every system: {err}"
        );
    }
}
