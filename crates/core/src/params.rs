//! Named physical parameters with validation (used by `--set name=value`), and the
//! [`parameters!`](crate::parameters) and [`system_struct!`](crate::system_struct) macros that
//! let a system write each parameter once.

use crate::error::ModelError;

/// What values a parameter may take.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Constraint {
    /// Strictly positive (masses, lengths, g).
    Positive,
    /// Zero or positive (inertias, offsets).
    NonNegative,
}

impl Constraint {
    /// `Err(reason)` when `v` violates the constraint.
    pub fn check(self, v: f64) -> Result<(), &'static str> {
        match self {
            Constraint::Positive if v <= 0.0 => Err("must be > 0"),
            Constraint::NonNegative if v < 0.0 => Err("must be >= 0"),
            _ => Ok(()),
        }
    }
}

/// What a parameter describes, so that generic code can perturb the right parameters of any
/// system: the simulator's plant mismatch (relative error of body mass and centre-of-mass
/// height) and Monte Carlo studies (body mass, height and inertias within ±P %).
///
/// The "body" is the one whose lean the unactuated shapes measure (the ballbot's body, the
/// cart-pole's pole, the two-wheeled robot's chassis; see
/// [`ShapeAcceleratedSystem::lean_body`](crate::ShapeAcceleratedSystem::lean_body)).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ParamKind {
    /// The body's mass (`m_b`, the cart-pole's `m_p`).
    BodyMass,
    /// Distance from the body's pivot to its centre of mass (`ℓ_b`, `ℓ_p`).
    BodyComHeight,
    /// A moment of inertia of the body about its centre of mass (`I^b_xx`, `I_p`, …).
    BodyInertia,
    /// Anything else: wheels, balls, arms, motors, gravity.
    Other,
}

/// Description of one parameter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ParamSpec {
    /// Name as used by the CLI, e.g. `m_b`.
    pub name: &'static str,
    /// SI unit.
    pub unit: &'static str,
    /// What it is (Table I wording where it applies).
    pub doc: &'static str,
    /// Allowed values.
    pub constraint: Constraint,
    /// What it describes (for generic perturbations).
    pub kind: ParamKind,
}

/// A system's parameters: a plain struct with named `f64` fields and presets.
pub trait ParameterSet: Clone + std::fmt::Debug + Send + Sync + 'static {
    /// The system these parameters belong to (for messages).
    const SYSTEM: &'static str;
    /// Every parameter, in display order.
    const SPECS: &'static [ParamSpec];
    /// Preset names accepted by [`ParameterSet::preset`].
    const PRESETS: &'static [&'static str];
    /// The preset used when none is named.
    const DEFAULT_PRESET: &'static str;

    /// The parameters of a named preset.
    fn preset(name: &str) -> Result<Self, ModelError>;

    /// Mutable access to a parameter by name (one `match` over the field names).
    fn slot(&mut self, name: &str) -> Option<&mut f64>;

    /// The value of a parameter by name.
    fn get(&self, name: &str) -> Option<f64> {
        // Parameter sets are a handful of f64s: a clone keeps implementors to one name table.
        self.clone().slot(name).map(|v| *v)
    }

    /// The parameters of the default preset.
    fn default_preset() -> Self {
        Self::preset(Self::DEFAULT_PRESET).expect("the default preset exists")
    }

    /// Sets a parameter, refusing unknown names, non-finite values and values physics forbids.
    fn set(&mut self, name: &str, value: f64) -> Result<(), ModelError> {
        let spec = Self::SPECS.iter().find(|s| s.name == name).ok_or_else(|| {
            ModelError::UnknownParameter {
                name: name.to_string(),
                system: Self::SYSTEM.to_string(),
                allowed: Self::SPECS
                    .iter()
                    .map(|s| s.name)
                    .collect::<Vec<_>>()
                    .join(", "),
            }
        })?;
        check_value(spec, value)?;
        *self.slot(name).expect("every spec has a slot") = value;
        Ok(())
    }

    /// Checks every parameter against its spec.
    fn validate(&self) -> Result<(), ModelError> {
        for spec in Self::SPECS {
            check_value(spec, self.get(spec.name).expect("every spec has a value"))?;
        }
        Ok(())
    }

    /// `(name, value)` of every parameter, in display order.
    fn values(&self) -> Vec<(&'static str, f64)> {
        Self::SPECS
            .iter()
            .map(|s| (s.name, self.get(s.name).expect("every spec has a value")))
            .collect()
    }

    /// The error for a preset name that does not exist.
    fn unknown_preset(name: &str) -> ModelError {
        ModelError::UnknownPreset {
            name: name.to_string(),
            system: Self::SYSTEM.to_string(),
            allowed: Self::PRESETS.join(", "),
        }
    }
}

fn check_value(spec: &ParamSpec, value: f64) -> Result<(), ModelError> {
    if !value.is_finite() {
        return Err(ModelError::NonFinite {
            field: spec.name.to_string(),
            value,
        });
    }
    spec.constraint
        .check(value)
        .map_err(|reason| ModelError::InvalidParameter {
            name: spec.name.to_string(),
            value,
            reason: reason.to_string(),
        })
}

/// Builds parameters from a preset (or the default one) and `name=value` overrides, applied
/// in order and checked.
pub fn build_params<P: ParameterSet>(
    preset: Option<&str>,
    overrides: &[(String, f64)],
) -> Result<P, ModelError> {
    let mut p = match preset {
        Some(name) => P::preset(name)?,
        None => P::default_preset(),
    };
    for (name, value) in overrides {
        p.set(name, *value)?;
    }
    p.validate()?;
    Ok(p)
}

/// The spec called `name` in `specs` (another parameter set's, for rows a
/// [`parameters!`](crate::parameters) list shares); a compile-time error if there is none.
#[doc(hidden)]
pub const fn spec_of(specs: &[ParamSpec], name: &str) -> ParamSpec {
    // Byte by byte: `str` equality is not available in const fns.
    const fn same(a: &[u8], b: &[u8]) -> bool {
        if a.len() != b.len() {
            return false;
        }
        let mut k = 0;
        while k < a.len() && a[k] == b[k] {
            k += 1;
        }
        k == a.len()
    }
    let mut i = 0;
    while i < specs.len() {
        if same(specs[i].name.as_bytes(), name.as_bytes()) {
            return specs[i];
        }
        i += 1;
    }
    panic!("a shared parameter row names a parameter the other set does not have")
}

/// The one preset marked `default` in a [`parameters!`](crate::parameters) list; a compile-time
/// error unless there is exactly one.
#[doc(hidden)]
pub const fn only_default(presets: &[(&'static str, bool)]) -> &'static str {
    let (mut i, mut found) = (0, None);
    while i < presets.len() {
        if presets[i].1 {
            assert!(found.is_none(), "more than one preset is marked `default`");
            found = Some(presets[i].0);
        }
        i += 1;
    }
    match found {
        Some(name) => name,
        None => panic!("mark one preset `default`"),
    }
}

/// `true` for a preset marked `default` in [`parameters!`](crate::parameters) (and a compile
/// error for any other word there).
#[doc(hidden)]
#[macro_export]
macro_rules! __preset_is_default {
    () => {
        false
    };
    (default) => {
        true
    };
}

/// A system's parameters written once: one row per parameter gives the struct field (the
/// field is named as the CLI names the parameter, e.g. `I_w`, `Ixx_b`), its doc comment, and
/// the row of [`ParameterSet::SPECS`] that `--set`, `validate` and generic perturbations read;
/// the preset list gives [`ParameterSet::PRESETS`], [`ParameterSet::DEFAULT_PRESET`] (the one
/// marked `default`) and [`ParameterSet::preset`].
///
/// A row is `name: "unit", "description", Constraint, ParamKind;` ([`Constraint`] and
/// [`ParamKind`] variants by name); `///` lines before a row add to the field's doc comment,
/// which starts with the description and unit. Rows another parameter set declares can be
/// shared instead of written again: `..other_crate::Params { r_w, m_w }` first in the body
/// takes those rows (unit, description, constraint, kind) from that set's `SPECS` (a
/// compile-time error if it has no such row); they come first, in the order listed. Presets are
/// `name => value` with any expression of the struct's type (usually a documented `const`).
///
/// ```
/// use shapeplan_core::{ParamKind, ParameterSet};
///
/// shapeplan_core::parameters! {
///     /// A pendulum on a cart.
///     pub struct Params for "pendulum-cart" {
///         m_c: "kg", "cart mass", Positive, Other;
///         /// The pole is the body that leans.
///         m_p: "kg", "pole mass", Positive, BodyMass;
///         I_p: "kg m^2", "pole inertia about its CoM", NonNegative, BodyInertia;
///     }
///     presets {
///         default "light" => Params { m_c: 1.0, m_p: 0.1, I_p: 0.0 },
///         "heavy" => Params { m_c: 1.0, m_p: 1.0, I_p: 0.01 },
///     }
/// }
///
/// assert_eq!(Params::SYSTEM, "pendulum-cart");
/// assert_eq!(Params::DEFAULT_PRESET, "light");
/// let mut p = Params::preset("heavy").unwrap();
/// p.set("I_p", 0.02).unwrap();
/// assert_eq!(p.I_p, 0.02);
/// assert!(p.set("m_p", -1.0).is_err());
/// assert_eq!(Params::SPECS[1].kind, ParamKind::BodyMass);
///
/// // The same pole on a sled: the pole rows are the cart's, the sled's own.
/// shapeplan_core::parameters! {
///     /// A pendulum on a sled.
///     pub struct Sled for "pendulum-sled" {
///         ..Params { m_p, I_p }
///         mu: "1", "friction coefficient", NonNegative, Other;
///     }
///     presets { default "ice" => Sled { m_p: 0.1, I_p: 0.0, mu: 0.02 } }
/// }
/// assert_eq!(Sled::SPECS[0], Params::SPECS[1]);
/// assert_eq!(Sled::SPECS.len(), 3);
/// ```
///
/// Exactly one preset is the default; without one (or with two) the crate does not build:
///
/// ```compile_fail
/// shapeplan_core::parameters! {
///     /// Parameters.
///     pub struct Params for "toy" { m: "kg", "mass", Positive, Other; }
///     presets { "one" => Params { m: 1.0 } }
/// }
/// ```
///
/// Nor does a shared row the other set does not declare:
///
/// ```compile_fail
/// shapeplan_core::parameters! {
///     /// Parameters.
///     pub struct A for "a" { m: "kg", "mass", Positive, Other; }
///     presets { default "one" => A { m: 1.0 } }
/// }
/// shapeplan_core::parameters! {
///     /// Parameters sharing a row.
///     pub struct B for "b" { ..A { l } }
///     presets { default "one" => B { l: 1.0 } }
/// }
/// ```
#[macro_export]
macro_rules! parameters {
    (
        $(#[$meta:meta])*
        $vis:vis struct $name:ident for $system:literal {
            $( ..$source:path { $($shared:ident),+ $(,)? } )?
            $(
                $(#[$field_meta:meta])*
                $field:ident : $unit:literal, $doc:literal, $constraint:ident, $kind:ident;
            )*
        }
        presets {
            $( $($default:ident)? $preset:literal => $value:expr ),+ $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Clone, Debug, PartialEq)]
        // Fields are named as the CLI and the papers name the parameters (`I_w`, `Ixx_b`).
        #[allow(non_snake_case)]
        $vis struct $name {
            $($(
                #[doc = concat!(
                    "`", stringify!($shared), "` as `", stringify!($source), "` declares it."
                )]
                pub $shared: f64,
            )+)?
            $(
                #[doc = concat!($doc, " [", $unit, "].")]
                $(#[$field_meta])*
                pub $field: f64,
            )*
        }

        impl $crate::ParameterSet for $name {
            const SYSTEM: &'static str = $system;
            const SPECS: &'static [$crate::ParamSpec] = &[
                $($(
                    $crate::params::spec_of(
                        <$source as $crate::ParameterSet>::SPECS,
                        stringify!($shared),
                    ),
                )+)?
                $(
                    $crate::ParamSpec {
                        name: stringify!($field),
                        unit: $unit,
                        doc: $doc,
                        constraint: $crate::Constraint::$constraint,
                        kind: $crate::ParamKind::$kind,
                    },
                )*
            ];
            const PRESETS: &'static [&'static str] = &[$($preset),+];
            const DEFAULT_PRESET: &'static str = $crate::params::only_default(&[
                $( ($preset, $crate::__preset_is_default!($($default)?)) ),+
            ]);

            fn preset(name: &str) -> Result<Self, $crate::ModelError> {
                match name {
                    $( $preset => Ok($value), )+
                    _ => Err(<Self as $crate::ParameterSet>::unknown_preset(name)),
                }
            }

            fn slot(&mut self, name: &str) -> Option<&mut f64> {
                match name {
                    $($( stringify!($shared) => Some(&mut self.$shared), )+)?
                    $( stringify!($field) => Some(&mut self.$field), )*
                    _ => None,
                }
            }
        }

        // Evaluated at compile time, so a preset list without exactly one `default`, or a shared
        // row the other set does not have, does not build.
        const _: &str = <$name as $crate::ParameterSet>::DEFAULT_PRESET;
        const _: &[$crate::ParamSpec] = <$name as $crate::ParameterSet>::SPECS;
    };
}

/// A system's struct over its validated parameters, with the constructors every system has:
/// `new(params)` (validates: bad input stops here, since the parameter struct has public
/// fields) and `Default` (the default preset). The system keeps its parameters in the field
/// `params`; its physics goes in ordinary `impl` blocks.
///
/// ```
/// # shapeplan_core::parameters! {
/// #     /// Parameters.
/// #     pub struct Params for "toy" { m: "kg", "mass", Positive, Other; }
/// #     presets { default "one" => Params { m: 1.0 } }
/// # }
/// shapeplan_core::system_struct! {
///     /// A toy system.
///     pub struct Toy(Params);
/// }
/// assert_eq!(Toy::default().params.m, 1.0);
/// assert!(Toy::new(Params { m: 0.0 }).is_err());
/// ```
#[macro_export]
macro_rules! system_struct {
    ($(#[$meta:meta])* $vis:vis struct $name:ident($params:ty);) => {
        $(#[$meta])*
        #[derive(Clone, Debug)]
        $vis struct $name {
            params: $params,
        }

        impl $name {
            #[doc = concat!(
                "A `", stringify!($name), "` with validated parameters (a typed error names ",
                "the first one out of range)."
            )]
            $vis fn new(params: $params) -> Result<Self, $crate::ModelError> {
                $crate::ParameterSet::validate(&params)?;
                Ok(Self { params })
            }
        }

        impl Default for $name {
            /// The default preset of its parameters.
            fn default() -> Self {
                Self {
                    params: <$params as $crate::ParameterSet>::default_preset(),
                }
            }
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    crate::parameters! {
        /// A toy parameter set.
        struct P for "toy" {
            m: "kg", "mass", Positive, BodyMass;
            I: "kg m^2", "inertia", NonNegative, BodyInertia;
        }
        presets {
            default "a" => P { m: 1.0, I: 0.0 },
            "b" => P { m: 2.0, I: 0.5 },
        }
    }

    #[test]
    fn set_validates_and_names_the_field() {
        let mut p = P::default_preset();
        assert_eq!(
            p.set("m", 0.0).unwrap_err().to_string(),
            "parameter `m` = 0: must be > 0"
        );
        assert_eq!(
            p.set("I", -1.0).unwrap_err().to_string(),
            "parameter `I` = -1: must be >= 0"
        );
        assert_eq!(
            p.set("q", 1.0).unwrap_err().to_string(),
            "unknown parameter `q` for toy; allowed: m, I"
        );
        assert_eq!(
            p.set("m", f64::NAN).unwrap_err().to_string(),
            "m: value NaN is not finite"
        );
        p.set("m", 2.5).unwrap();
        assert_eq!(p.get("m"), Some(2.5));
        assert_eq!(p.values(), vec![("m", 2.5), ("I", 0.0)]);
        p.m = -1.0;
        assert!(
            p.validate().is_err(),
            "validate catches fields set directly"
        );
        assert_eq!(
            P::preset("c").unwrap_err().to_string(),
            "unknown preset `c` for toy; allowed: a, b"
        );
        assert_eq!(P::preset("b").unwrap(), P { m: 2.0, I: 0.5 });
        assert_eq!(P::DEFAULT_PRESET, "a");
        let kinds: Vec<_> = P::SPECS.iter().map(|s| (s.name, s.unit, s.kind)).collect();
        assert_eq!(
            kinds,
            [
                ("m", "kg", ParamKind::BodyMass),
                ("I", "kg m^2", ParamKind::BodyInertia)
            ]
        );
    }
}
