//! Algorithm 1, steps 1–5: the desired trajectory sampled in `q_x` units, the constrained shapes
//! and their accelerations (Eq. 34), the net accelerations (Eq. 35), the free rows of `K` and the
//! initial gain `K⁰_qx` (Eqs. 19/24), refusing an initial plan outside the linear region.

use crate::limits::excursions;
use crate::{NetSign, PlanError, Prepared, Request};
use nalgebra::{SMatrix, SVector, Vector2};
use num_dual::Dual2;
use shapeplan_core::ShapeAcceleratedSystem;
use shapeplan_trajectory::Trajectory;

fn world_vec<const NX: usize>(v: &Vector2<f64>) -> SVector<f64, NX> {
    SVector::from_fn(|i, _| v[i])
}

/// Prepares the per-sample data (Algorithm 1 steps 1–5) and the initial gain, refusing an
/// initial plan outside the linear region.
pub fn prepare<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
    desired: &Trajectory,
    req: &Request,
) -> Result<(Prepared<NX, NS>, SMatrix<f64, NS, NX>), PlanError>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let samples = desired.sample(req.dt())?;
    if NX == 1 {
        let max_y = samples
            .jets
            .iter()
            .map(|j| j.d[0].y.abs())
            .fold(0.0, f64::max);
        if max_y > 0.0 {
            return Err(PlanError::NotPlanar {
                system: sys.name().into(),
                max_y,
            });
        }
    }
    // Constraints: valid indices, once each; whole sets stay free.
    let sets = sys.shape_sets();
    let ratios = req.contributions().ratios_for(sets)?;
    let mut constrained = [false; NS];
    for c in req.constraints() {
        if c.shape >= NS {
            return Err(PlanError::Constraint {
                shape: c.shape,
                reason: format!("there are only {NS} shape variables"),
            });
        }
        if constrained[c.shape] {
            return Err(PlanError::Constraint {
                shape: c.shape,
                reason: "constrained twice".into(),
            });
        }
        constrained[c.shape] = true;
    }
    let set_constrained: Vec<bool> = sets
        .iter()
        .map(|s| s.indices.iter().any(|&i| constrained[i]))
        .collect();
    if set_constrained.iter().all(|&b| b) {
        return Err(PlanError::AllSetsConstrained);
    }
    for (k, set) in sets.iter().enumerate() {
        if set_constrained[k] && ratios[k] > 0.0 {
            return Err(PlanError::ConstrainedSetContributes {
                set: set.name.into(),
            });
        }
    }
    let free: Vec<usize> = sets
        .iter()
        .zip(&ratios)
        .filter(|(_, c)| **c > 0.0)
        .flat_map(|(s, _)| s.indices.iter().copied())
        .collect();
    let k0 = sys.k0_qx(req.contributions())?;

    let m = samples.len();
    let to_qx = |v: &Vector2<f64>| sys.position_at_rest(&world_vec::<NX>(v));
    let scale = SVector::<f64, NX>::from_fn(|c, _| {
        let mut e = SVector::<f64, NX>::zeros();
        e[c] = 1.0;
        sys.world_position(&e, &SVector::zeros())[c]
    });
    let mut prep = Prepared {
        dt: req.dt(),
        net: Vec::with_capacity(m),
        constrained: Vec::with_capacity(m),
        acc_desired: Vec::with_capacity(m),
        pos_desired: Vec::with_capacity(m),
        vel0: to_qx(&samples.jets[0].d[1]),
        scale,
        free,
        objective: req.objective(),
    };
    let sign = match req.net_sign() {
        NetSign::Eq35 => -1.0,
        NetSign::AsPrintedInAlgorithm1 => 1.0,
    };
    let constraints = req.constraints();
    for (i, &t) in samples.t.iter().enumerate() {
        let jet = &samples.jets[i];
        let d: [SVector<f64, NX>; 5] = std::array::from_fn(|k| to_qx(&jet.d[k]));
        // Constrained shapes and q̈_ac = Γ(q_ac, q̇_ac, q̈_ac) (Eq. 34) with its first two time
        // derivatives, by a second-order jet in time through Γ.
        let mut cq: [[f64; 5]; NS] = [[0.0; 5]; NS];
        for c in constraints {
            let pj = c.profile.eval(t);
            cq[c.shape] = std::array::from_fn(|k| pj.d[k].x);
        }
        let ac = if constraints.is_empty() {
            [SVector::<f64, NX>::zeros(); 3]
        } else {
            let jet_of = |o: usize| {
                SVector::<Dual2<f64, f64>, NS>::from_fn(|r, _| {
                    Dual2::new(cq[r][o], cq[r][o + 1], cq[r][o + 2])
                })
            };
            let g = sys
                .gamma(&jet_of(0), &jet_of(1), &jet_of(2))
                .map_err(|_| PlanError::Singular)?;
            [g.map(|x| x.re), g.map(|x| x.v1), g.map(|x| x.v2)]
        };
        prep.net.push([
            d[2] + ac[0] * sign,
            d[3] + ac[1] * sign,
            d[4] + ac[2] * sign,
        ]);
        prep.constrained
            .push(std::array::from_fn(|o| SVector::from_fn(|r, _| cq[r][o])));
        prep.acc_desired.push(d[2]);
        prep.pos_desired.push(d[0]);
    }
    // Linear region (Sec. IV-E): the initial plan's angles, on every unconstrained shape.
    let mut peak = [0.0_f64; NS];
    for i in 0..m {
        let q = prep.shapes(&k0, i)[0];
        for r in 0..NS {
            peak[r] = peak[r].max(q[r].abs());
        }
    }
    if !req.allow_nonlinear()
        && let Some(first) = excursions(sys, &req.limits(), &peak, |i| !constrained[i])
            .into_iter()
            .next()
    {
        return Err(first.into_error());
    }
    Ok((prep, k0))
}
