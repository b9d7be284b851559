//! Named physical parameters with validation (used by `--set name=value`).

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

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Clone, Debug)]
    struct P {
        m: f64,
        i: f64,
    }
    impl ParameterSet for P {
        const SYSTEM: &'static str = "toy";
        const SPECS: &'static [ParamSpec] = &[
            ParamSpec {
                name: "m",
                unit: "kg",
                doc: "mass",
                constraint: Constraint::Positive,
            },
            ParamSpec {
                name: "I",
                unit: "kg m^2",
                doc: "inertia",
                constraint: Constraint::NonNegative,
            },
        ];
        const PRESETS: &'static [&'static str] = &["a"];
        const DEFAULT_PRESET: &'static str = "a";
        fn preset(name: &str) -> Result<Self, ModelError> {
            match name {
                "a" => Ok(P { m: 1.0, i: 0.0 }),
                _ => Err(Self::unknown_preset(name)),
            }
        }
        fn slot(&mut self, name: &str) -> Option<&mut f64> {
            match name {
                "m" => Some(&mut self.m),
                "I" => Some(&mut self.i),
                _ => None,
            }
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
            P::preset("b").unwrap_err().to_string(),
            "unknown preset `b` for toy; allowed: a"
        );
    }
}
