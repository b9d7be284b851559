//! The desired path at the collocation points, checked: finite, and for a system with one
//! position variable, along x only.

use crate::error::CollocationError;
use nalgebra::SVector;
use shapeplan_core::{ShapeAcceleratedSystem, check_finite};
use shapeplan_trajectory::Trajectory;

/// `p^d(t_k)` at `points` equally spaced times on `[0, T]` (both ends included).
pub(crate) fn sample<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
    desired: &Trajectory,
    points: usize,
) -> Result<Vec<SVector<f64, NX>>, CollocationError>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let duration = desired.duration();
    let at: Vec<_> = (0..points)
        .map(|k| desired.eval(duration * k as f64 / (points - 1) as f64).d[0])
        .collect();
    let pd: Vec<SVector<f64, NX>> = at.iter().map(|p| SVector::from_fn(|i, _| p[i])).collect();
    for (k, p) in pd.iter().enumerate() {
        check_finite(&format!("desired position at point {k}"), p.as_slice())?;
    }
    if NX == 1 {
        let max_y = at.iter().map(|p| p.y.abs()).fold(0.0, f64::max);
        if max_y > 0.0 {
            return Err(CollocationError::NotPlanar {
                system: sys.name().into(),
                max_y,
            });
        }
    }
    Ok(pd)
}
