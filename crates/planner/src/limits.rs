//! Limits on the planned shapes: the linear region of Sec. IV-E, per kind of shape set, and the
//! lean at which the body touches the floor. One check serves both uses: [`prepare`](crate::prepare)
//! refuses an initial plan outside the linear region, and a finished [`Plan`](crate::Plan)
//! carries every excursion as a warning with `feasible = false`.

use crate::PlanError;
use shapeplan_core::{ShapeAcceleratedSystem, ShapeSet};

/// Linear-region limits (Sec. IV-E), per kind of shape set, and the floor-contact lean. Set on a
/// [`Request`](crate::Request) with [`with_limits`](crate::Request::with_limits), which checks
/// that every limit is finite and > 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearLimits {
    /// Largest body (unactuated set) angle of the initial plan, degrees. Default 10 (≈ 2 m/s² on
    /// the ballbot).
    pub body_deg: f64,
    /// Largest arm (actuated set) angle of the initial plan, degrees. Default 55 (≈ 0.082 m/s²
    /// with 1 kg arms).
    pub arm_deg: f64,
    /// A plan whose body leans beyond this is infeasible (the body touches the floor), degrees.
    /// Default 30.
    pub floor_contact_deg: f64,
}

impl Default for LinearLimits {
    fn default() -> Self {
        Self {
            body_deg: 10.0,
            arm_deg: 55.0,
            floor_contact_deg: 30.0,
        }
    }
}

impl LinearLimits {
    /// Every limit finite and > 0, else the error names it as `limits.<field>`.
    pub(crate) fn check(&self) -> Result<(), PlanError> {
        crate::request::positive("limits.body_deg", self.body_deg)?;
        crate::request::positive("limits.arm_deg", self.arm_deg)?;
        crate::request::positive("limits.floor_contact_deg", self.floor_contact_deg)?;
        Ok(())
    }

    /// Every shape's linear-region bound, degrees, in shape order: [`Self::arm_deg`] for the
    /// shapes of actuated sets, [`Self::body_deg`] otherwise (what plans, collocations and
    /// simulations report each shape's peak against).
    pub fn shape_bounds_deg<Sys, const NX: usize, const NS: usize, const N: usize>(
        &self,
        sys: &Sys,
    ) -> Vec<f64>
    where
        Sys: ShapeAcceleratedSystem<NX, NS, N>,
    {
        let mut out = vec![self.body_deg; NS];
        for set in sys.shape_sets() {
            for &i in set.indices.iter().filter(|&&i| i < NS) {
                out[i] = self.bound_deg(set);
            }
        }
        out
    }

    /// The linear-region bound of a shape set, degrees: arms for actuated sets, body otherwise.
    fn bound_deg(&self, set: &ShapeSet) -> f64 {
        if set.actuated {
            self.arm_deg
        } else {
            self.body_deg
        }
    }
}

/// A shape whose peak leaves its set's linear region.
pub(crate) struct Excursion {
    set: &'static str,
    shape: &'static str,
    peak_deg: f64,
    bound_deg: f64,
}

impl Excursion {
    /// The refusal of an initial plan.
    pub(crate) fn into_error(self) -> PlanError {
        PlanError::OutsideLinearRegion {
            set: self.set.into(),
            shape: self.shape.into(),
            peak_deg: self.peak_deg,
            bound_deg: self.bound_deg,
        }
    }

    /// The warning on a finished plan.
    fn warning(&self) -> String {
        format!(
            "{} peaks at {:.1}°, outside the linear region of {}° (set `{}`): Γ's linearisation no longer holds",
            self.shape, self.peak_deg, self.bound_deg, self.set
        )
    }
}

/// The shapes among `checked` whose peak |q_s| (`peak`, rad, one per shape) exceeds their set's
/// linear-region bound, in the order of the sets and of their indices.
pub(crate) fn excursions<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
    limits: &LinearLimits,
    peak: &[f64],
    checked: impl Fn(usize) -> bool,
) -> Vec<Excursion>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let names = sys.coordinates();
    let mut out = Vec::new();
    for set in sys.shape_sets() {
        let bound = limits.bound_deg(set);
        for &i in set.indices.iter().filter(|&&i| checked(i)) {
            if peak[i].to_degrees() > bound {
                out.push(Excursion {
                    set: set.name,
                    shape: names[NX + i].name,
                    peak_deg: peak[i].to_degrees(),
                    bound_deg: bound,
                });
            }
        }
    }
    out
}

/// Whether a finished plan is executable, and why not: a body (unactuated) shape beyond the
/// floor-contact lean, or (unless `allow_nonlinear`) a free shape outside its linear region.
/// `peak` is the plan's peak |q_s| per shape, rad.
pub(crate) fn feasibility<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
    limits: &LinearLimits,
    allow_nonlinear: bool,
    peak: &[f64],
    free: &[usize],
) -> (bool, Vec<String>)
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let mut warnings = Vec::new();
    for set in sys.shape_sets().iter().filter(|s| !s.actuated) {
        for &i in set.indices {
            if peak[i].to_degrees() > limits.floor_contact_deg {
                warnings.push(format!(
                    "{} peaks at {:.1}°, beyond the floor-contact lean of {}°",
                    sys.coordinates()[NX + i].name,
                    peak[i].to_degrees(),
                    limits.floor_contact_deg
                ));
            }
        }
    }
    if !allow_nonlinear {
        let outside = excursions(sys, limits, peak, |i| free.contains(&i));
        warnings.extend(outside.iter().map(Excursion::warning));
    }
    (warnings.is_empty(), warnings)
}
