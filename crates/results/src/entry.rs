//! One registered system as the crates below the registry see it: what a front end lists
//! (name, description, dimensions, presets, parameter specs) and the few system-independent
//! operations a reader needs of the built system ([`SystemChoice::info`],
//! [`SystemChoice::inspect`], [`SystemChoice::scale`], [`SystemChoice::place`]), each a
//! function pointer the registry fills in with the system's own type.
//!
//! The registry (`shapeplan_problem::registry`) builds every [`Entry`] with [`Entry::of`]; the
//! generic visit (`shapeplan_problem::Visit`) stays in the registry, the one crate that depends
//! on every system. So this crate, and every crate that needs only the entries and the
//! results (the report, the view, the study), names no system and is not rebuilt when one
//! changes.

use crate::choice::{SystemChoice, SystemInfo, info_of};
use crate::error::ProblemError;
use crate::inspect::{Inspection, ShapeState, inspect_on};
use crate::placement::Placement;
use crate::scale::Scale;
use nalgebra::DMatrix;
use shapeplan_core::{
    Contributions, ModelError, ParamSpec, ParameterSet, ShapeAcceleratedSystem, build_params,
};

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

/// A preset name (`None`: the system's own) and `name = value` overrides.
type Preset<'a> = (Option<&'a str>, &'a [(String, f64)]);

/// The operations on the built system, instantiated by [`Entry::of`] for the entry's type.
#[derive(Clone, Copy)]
struct Ops {
    info: fn(Preset<'_>) -> Result<SystemInfo, ModelError>,
    scale: fn(Preset<'_>) -> Result<Scale, ModelError>,
    inspect:
        fn(&SystemChoice, &Contributions, Option<&ShapeState>) -> Result<Inspection, ProblemError>,
    place: fn(Preset<'_>, &DMatrix<f64>) -> Result<Placement, ModelError>,
}

/// One registered system.
pub struct Entry {
    /// The registry's constant for it (`BALLBOT_ARMS`): its identity.
    id: &'static str,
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
    ops: Ops,
}

/// As the registry's former derived form, `Entry { id: BALLBOT, name: "ballbot", .. }`: a
/// study's description (its manifest's `settings`) holds the problem's `Debug` text.
impl std::fmt::Debug for Entry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Entry")
            .field("id", &format_args!("{}", self.id))
            .field("name", &self.name)
            .field("about", &self.about)
            .field("dims", &self.dims)
            .field("presets", &self.presets)
            .field("default_preset", &self.default_preset)
            .field("params", &self.params)
            .finish()
    }
}

impl PartialEq for Entry {
    fn eq(&self, other: &Self) -> bool {
        self.id == other.id
    }
}

impl Eq for Entry {}

/// Builds a system from a preset (default: its own) and `name = value` overrides, checked.
pub fn build<S, const NX: usize, const NS: usize, const N: usize>(
    preset: Option<&str>,
    overrides: &[(String, f64)],
) -> Result<S, ModelError>
where
    S: ShapeAcceleratedSystem<NX, NS, N>,
{
    S::from_params(build_params::<S::Params>(preset, overrides)?)
}

fn info_on<S, const NX: usize, const NS: usize, const N: usize>(
    (preset, overrides): Preset<'_>,
) -> Result<SystemInfo, ModelError>
where
    S: ShapeAcceleratedSystem<NX, NS, N>,
{
    Ok(info_of(
        &build::<S, NX, NS, N>(preset, overrides)?,
        String::new(),
    ))
}

fn scale_on<S, const NX: usize, const NS: usize, const N: usize>(
    (preset, overrides): Preset<'_>,
) -> Result<Scale, ModelError>
where
    S: ShapeAcceleratedSystem<NX, NS, N>,
{
    Ok(Scale::of(&build::<S, NX, NS, N>(preset, overrides)?))
}

fn place_on<S, const NX: usize, const NS: usize, const N: usize>(
    (preset, overrides): Preset<'_>,
    q: &DMatrix<f64>,
) -> Result<Placement, ModelError>
where
    S: ShapeAcceleratedSystem<NX, NS, N>,
{
    Placement::of(&build::<S, NX, NS, N>(preset, overrides)?, q)
}

impl Entry {
    /// The entry of system type `S` (the const generic dimensions are inferred from its one
    /// `ShapeAcceleratedSystem` impl: `Entry::of::<Ballbot, _, _, _>`), its constants read at
    /// compile time from its crate. `id` is the registry's constant's name, `about` its
    /// one-line description.
    pub const fn of<S, const NX: usize, const NS: usize, const N: usize>(
        id: &'static str,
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
            ops: Ops {
                info: info_on::<S, NX, NS, N>,
                scale: scale_on::<S, NX, NS, N>,
                inspect: inspect_on::<S, NX, NS, N>,
                place: place_on::<S, NX, NS, N>,
            },
        }
    }

    /// The registry's constant for this entry (`BALLBOT_ARMS`), its identity.
    pub fn id(&self) -> &'static str {
        self.id
    }

    /// Whether `name` is one of this system's parameters.
    pub fn has_parameter(&self, name: &str) -> bool {
        self.params.iter().any(|p| p.name == name)
    }
}

/// The entry called `name` among `systems` (the registry's list,
/// `shapeplan_problem::registry::SYSTEMS`, which a reader below the registry is given); an
/// unknown name is an error listing every name.
pub fn find(systems: &[&'static Entry], name: &str) -> Result<&'static Entry, ModelError> {
    systems
        .iter()
        .copied()
        .find(|e| e.name == name)
        .ok_or_else(|| ModelError::UnknownSystem {
            name: name.to_string(),
            allowed: systems
                .iter()
                .map(|e| e.name)
                .collect::<Vec<_>>()
                .join(", "),
        })
}

impl SystemChoice {
    /// What a front end shows of the built system (names, roles, parameter values). Also
    /// checks that the system can be built (preset and overrides valid).
    pub fn info(&self) -> Result<SystemInfo, ModelError> {
        let mut info = (self.entry.ops.info)((self.preset.as_deref(), &self.overrides))?;
        info.preset = self.preset_name().to_string();
        Ok(info)
    }

    /// The chosen system's physical scale ([`Scale::of`]); fails as building the system does.
    pub fn scale(&self) -> Result<Scale, ModelError> {
        (self.entry.ops.scale)((self.preset.as_deref(), &self.overrides))
    }

    /// K⁰_qs, K⁰_qx for `contributions` and, given a `state`, Γ and Γ'. Wrong lengths,
    /// non-finite numbers, contributions that do not fit the system and a non-finite Γ are
    /// errors naming the field.
    pub fn inspect(
        &self,
        contributions: &Contributions,
        state: Option<&ShapeState>,
    ) -> Result<Inspection, ProblemError> {
        (self.entry.ops.inspect)(self, contributions, state)
    }

    /// The system's appearance placed at every row of `q` (samples × `n`, checked against the
    /// system's `n`): what the animated view draws ([`Placement::of`]).
    pub fn place(&self, q: &DMatrix<f64>) -> Result<Placement, ModelError> {
        (self.entry.ops.place)((self.preset.as_deref(), &self.overrides), q)
    }
}
