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
use shapeplan_core::ModelError;
use shapeplan_results::entry::build;
pub use shapeplan_results::{Dims, Entry, SystemChoice};

/// The registry's visit of a [`SystemChoice`]: builds the chosen system and runs generic code
/// on it. A trait (not an inherent method) because the choice is a `shapeplan-results` type,
/// below the systems; bring it into scope with `use shapeplan_problem::Visit`.
pub trait Visit {
    /// Builds the system (preset, overrides) and runs `visitor` on it.
    fn visit<V: SystemVisitor>(&self, visitor: V) -> Result<V::Output, ModelError>;
}

/// The registry's visit of an [`Entry`] with a preset and overrides (as [`Visit`] does for a
/// choice); `use shapeplan_problem::VisitEntry`.
pub trait VisitEntry {
    /// Builds the system from `preset` (default: its own) and `overrides`, and runs `visitor`
    /// on it. Errors are the system's own: unknown preset or parameter, a value out of range.
    fn visit<V: SystemVisitor>(
        &self,
        preset: Option<&str>,
        overrides: &[(String, f64)],
        visitor: V,
    ) -> Result<V::Output, ModelError>;
}

impl Visit for SystemChoice {
    fn visit<V: SystemVisitor>(&self, visitor: V) -> Result<V::Output, ModelError> {
        self.entry
            .visit(self.preset.as_deref(), &self.overrides, visitor)
    }
}

macro_rules! registry {
    ($($konst:ident => $ty:ty, $about:literal;)*) => {
        $(
            #[doc = concat!("`", stringify!($ty), "`: ", $about, ".")]
            pub const $konst: &Entry = &Entry::of::<$ty, _, _, _>(stringify!($konst), $about);
        )*

        /// Every system, in display order.
        pub const SYSTEMS: &[&Entry] = &[$($konst),*];

        impl VisitEntry for Entry {
            fn visit<V: SystemVisitor>(
                &self,
                preset: Option<&str>,
                overrides: &[(String, f64)],
                visitor: V,
            ) -> Result<V::Output, ModelError> {
                $(if self == $konst {
                    let sys: $ty = build(preset, overrides)?;
                    return Ok(visitor.visit(&sys));
                })*
                // An entry built outside this registry ([`Entry::of`] is public).
                Err(ModelError::UnknownSystem {
                    name: self.name.to_string(),
                    allowed: names().join(", "),
                })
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
    shapeplan_results::entry::find(SYSTEMS, name)
}

/// Every system's name, in display order.
pub fn names() -> Vec<&'static str> {
    SYSTEMS.iter().map(|e| e.name).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use shapeplan_core::ParameterSet;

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
