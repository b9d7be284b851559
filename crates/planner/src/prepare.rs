//! Algorithm 1, steps 1–5: the desired trajectory sampled in `q_x` units, the constrained shapes
//! and their accelerations (Eq. 34), the net accelerations (Eq. 35), the free rows of `K` and the
//! initial gain `K⁰_qx` (Eqs. 19/24), refusing an initial plan outside the linear region.

use crate::limits::excursions;
use crate::start::{acceleration_weight, blend_weight, rate_weight, responsive_weights};
use crate::{BlendKind, Correction, NetSign, PlanError, Prepared, Request, Start};
use nalgebra::{DVector, SMatrix, SVector, Vector2};
use num_dual::{Dual2, Dual64};
use shapeplan_core::ShapeAcceleratedSystem;
use shapeplan_trajectory::{Samples, Trajectory};

fn world_vec<const NX: usize>(v: &Vector2<f64>) -> SVector<f64, NX> {
    SVector::from_fn(|i, _| v[i])
}

/// The moving start's prior on `K` (see [`prepare`]), m.
pub const PRIOR_M: f64 = 0.01;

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
    let samples = match req.start() {
        None => desired.sample(req.dt())?,
        Some(start) => moving_samples(desired, req.dt(), start)?,
    };
    if let Some(start) = req.start() {
        for (field, v) in [("start.q", start.q()), ("start.qd", start.qd())] {
            if v.len() != N {
                return Err(PlanError::setting(
                    field,
                    format!("{} values given, the system has {N} coordinates", v.len()),
                ));
            }
        }
        if let Some(qdd) = start.shape_acceleration()
            && qdd.len() != NS
        {
            return Err(PlanError::setting(
                "start.shape_acceleration",
                format!("{} values given, the system has {NS} shapes", qdd.len()),
            ));
        }
    }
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
        pos0: to_qx(&samples.jets[0].d[0]),
        vel0: to_qx(&samples.jets[0].d[1]),
        scale,
        free,
        objective: req.objective(),
        prior: None,
        shape_penalty: None,
        correction: None,
    };
    // The correction by the lean body (the unactuated set) alone, where it shares the motion
    // with other sets: its rows' factor 1/r, the other rows 0.
    let body_factor = match req.start().map(Start::correction) {
        Some(Correction::Body) => sets
            .iter()
            .zip(&ratios)
            .find(|(s, _)| !s.actuated)
            .filter(|(_, r)| **r > 0.0 && **r < 1.0)
            .map(|(s, r)| {
                SVector::<f64, NS>::from_fn(
                    |i, _| {
                        if s.indices.contains(&i) { 1.0 / r } else { 0.0 }
                    },
                )
            }),
        _ => None,
    };
    // With it, the desired motion's own net signal (no errors), beside the one with them.
    let mut net_plain = Vec::with_capacity(if body_factor.is_some() { m } else { 0 });
    let sign = match req.net_sign() {
        NetSign::Eq35 => -1.0,
        NetSign::AsPrintedInAlgorithm1 => 1.0,
    };
    let constraints = req.constraints();
    // Moving start: the desired motion's position and velocity errors at the start, blended
    // out (docs/replanning.md).
    let tb = req.start().map_or(1.0, |s| s.blend().min(s.horizon()));
    let kind = req.start().map_or(BlendKind::Smooth, Start::kind);
    let t_start = req.start().map_or(0.0, Start::time);
    let errors = match req.start() {
        None => None,
        Some(s) => Some(match s.errors() {
            // Given errors (a replan continuing the current plan's correction).
            Some((g0, g1)) => {
                for v in [g0, g1] {
                    if v.len() != NX {
                        return Err(PlanError::setting(
                            "start.errors",
                            format!("{} values given, the system has {NX} positions", v.len()),
                        ));
                    }
                }
                (
                    SVector::<f64, NX>::from_fn(|i, _| g0[i]),
                    SVector::<f64, NX>::from_fn(|i, _| g1[i]),
                )
            }
            None => {
                let (d0, d1) = (to_qx(&samples.jets[0].d[0]), to_qx(&samples.jets[0].d[1]));
                let e0 = SVector::<f64, NX>::from_fn(|i, _| s.q()[i] - d0[i]);
                let e1 = SVector::<f64, NX>::from_fn(|i, _| s.qd()[i] - d1[i]);
                (e0, e1)
            }
        }),
    };
    for (i, &t) in samples.t.iter().enumerate() {
        let jet = &samples.jets[i];
        let mut d: [SVector<f64, NX>; 5] = std::array::from_fn(|k| to_qx(&jet.d[k]));
        let plain = [d[2], d[3], d[4]];
        match (&errors, kind) {
            (Some((e0, e1)), BlendKind::Smooth) => {
                // (e₀ + e₁ t) w(t) and its derivatives (Leibniz: f'' = 0).
                let w = blend_weight(t, tb);
                let f = e0 + e1 * t;
                d[0] += f * w[0];
                for k in 1..5 {
                    d[k] += f * w[k] + e1 * (k as f64 * w[k - 1]);
                }
            }
            (Some((e0, e1)), BlendKind::Responsive { .. }) => {
                // e₀ a(t) + e₁ b(t): curves back towards the desired motion from t = 0 on.
                let (a, b) = responsive_weights(t, tb);
                for k in 0..5 {
                    d[k] += e0 * a[k] + e1 * b[k];
                }
            }
            (None, _) => {}
        }
        // Constrained shapes and q̈_ac = Γ(q_ac, q̇_ac, q̈_ac) (Eq. 34) with its first two time
        // derivatives, by a second-order jet in time through Γ.
        // On a moving start the profiles are evaluated from the start's time on, as the first
        // plan evaluated them from 0 (Sec. IV-C: a replan keeps the constrained shapes on
        // their profiles, issue 23 item 1; evaluated from 0 they restarted at every replan).
        let mut cq: [[f64; 5]; NS] = [[0.0; 5]; NS];
        for c in constraints {
            let pj = c.profile.eval(t_start + t);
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
        if body_factor.is_some() {
            net_plain.push(std::array::from_fn(|o| plain[o] + ac[o] * sign));
        }
        prep.constrained
            .push(std::array::from_fn(|o| SVector::from_fn(|r, _| cq[r][o])));
        prep.acc_desired.push(d[2]);
        prep.pos_desired.push(d[0]);
        if i == 0 {
            // The measured position and velocity on a moving start (unchanged at rest); with
            // given errors the blended desired motion need not start there.
            match req.start() {
                Some(s) if s.errors().is_some() => {
                    prep.pos0 = SVector::from_fn(|c, _| s.q()[c]);
                    prep.vel0 = SVector::from_fn(|c, _| s.qd()[c]);
                }
                _ => {
                    prep.pos0 = d[0];
                    prep.vel0 = d[1];
                }
            }
        }
    }
    if let Some(start) = req.start() {
        if let Some(factor) = body_factor {
            // n_d: the same blend with no shape offsets, on the desired motion's own signal.
            let mut desired_only = Prepared {
                net: net_plain,
                ..prep.clone()
            };
            blend_shapes::<Sys, NX, NS, N>(sys, &mut desired_only, start, tb, false)?;
            blend_shapes::<Sys, NX, NS, N>(sys, &mut prep, start, tb, true)?;
            let corr = prep
                .net
                .iter()
                .zip(&desired_only.net)
                .map(|(n, d)| std::array::from_fn(|o| n[o] - d[o]))
                .collect();
            prep.net = desired_only.net;
            prep.correction = Some((corr, factor));
        } else {
            blend_shapes::<Sys, NX, NS, N>(sys, &mut prep, start, tb, true)?;
        }
        // From a measured state the motion is never exactly along a line, so directions of K
        // that a rest-to-rest plan cannot see (e.g. K·(1, −1) on a diagonal) become weakly
        // observable and LM drives them to huge gains that fit measurement noise. A prior
        // towards K⁰: changing a gain by 100 % of the largest K⁰ entry costs as much as
        // PRIOR_M of position error at every sample (docs/replanning.md).
        let p0 = prep.params_from(&k0);
        let scale = p0.amax().max(f64::MIN_POSITIVE);
        let w = PRIOR_M * (prep.net.len() as f64).sqrt() / scale;
        prep.prior = Some((p0.clone(), DVector::from_element(p0.len(), w)));
        prep.shape_penalty = shape_penalty::<NS>(start, &prep.free, m)?;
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

/// The penalty rows of [`Start::with_shape_reference`]: the free shapes with a positive weight,
/// over the reference's samples (at most the plan's `m`); `None` without a reference or where
/// no shape is penalised (so the plan is the one without it, bit for bit).
fn shape_penalty<const NS: usize>(
    start: &Start,
    free: &[usize],
    m: usize,
) -> Result<Option<crate::ShapePenalty<NS>>, PlanError> {
    let Some(r) = start.shape_reference() else {
        return Ok(None);
    };
    if r.weights.len() != NS {
        return Err(PlanError::setting(
            "start.shape_reference.weights",
            format!(
                "{} values given, the system has {NS} shapes",
                r.weights.len()
            ),
        ));
    }
    if let Some(bad) = r.samples.iter().find(|s| s.len() != NS) {
        return Err(PlanError::setting(
            "start.shape_reference",
            format!(
                "a sample has {} values, the system has {NS} shapes",
                bad.len()
            ),
        ));
    }
    let shapes: Vec<usize> = free
        .iter()
        .copied()
        .filter(|&f| r.weights[f] > 0.0)
        .collect();
    if shapes.is_empty() || r.samples.is_empty() {
        return Ok(None);
    }
    Ok(Some(crate::ShapePenalty {
        weights: shapes.iter().map(|&f| r.weights[f]).collect(),
        shapes,
        reference: r
            .samples
            .iter()
            .take(m)
            .map(|s| SVector::from_fn(|i, _| s[i]))
            .collect(),
    }))
}

/// The desired motion from `start.time()` on, `round(horizon/dt) + 1` samples at `dt` (past the
/// motion's end: at rest at its end).
fn moving_samples(desired: &Trajectory, dt: f64, start: &Start) -> Result<Samples, PlanError> {
    let dt = crate::request::positive("dt", dt)?;
    let steps = (start.horizon() / dt).round();
    if steps < 1.0 {
        return Err(PlanError::setting(
            "start.horizon",
            format!("{} s is shorter than one step of {dt} s", start.horizon()),
        ));
    }
    let t: Vec<f64> = (0..=steps as usize).map(|k| k as f64 * dt).collect();
    let jets = t
        .iter()
        .map(|&tk| desired.eval(start.time() + tk))
        .collect();
    Ok(Samples { dt, t, jets })
}

/// Makes every planned shape start at the measured shape and rate, whatever `K`, and
/// pre-compensates what the blend itself would add to the motion (docs/replanning.md,
/// "Planning from a moving start"): with `Δ = w δ₀ + v δ₁` the blended shape offset and `A`,
/// `C` the linearisation `Γ ≈ A q_s + C q̈_s` at rest, the gain multiplies
/// `n = g − w g(0) − v ġ(0) + u₁ γ₁ + u₂ γ₂`, `g = q̈_net − A Δ − C Δ̈`, with `γ` chosen so the
/// leftover `−w g(0) − v ġ(0) + u₁ γ₁ + u₂ γ₂` changes neither velocity nor position.
///
/// [`BlendKind::Responsive`]: `w`, `v` are the responsive pair over `T_s`, `g = q̈_net − A Δ`
/// (inverting `C Δ̈`, the non-minimum-phase coupling, over a short `T_s` asks for more lean
/// than the linear region allows), and the bumps (from the smooth blend over `T_b`) also
/// cancel the velocity and position change of the `C Δ̈` left in.
fn blend_shapes<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
    prep: &mut Prepared<NX, NS>,
    start: &Start,
    tb: f64,
    offsets: bool,
) -> Result<(), PlanError>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    // `offsets = false`: the blend of a plan with no shape offsets (the desired motion's part
    // of a correction by the body, `Correction::Body`).
    let on = if offsets { 1.0 } else { 0.0 };
    let (c0, c1, c2) = (
        prep.constrained[0][0],
        prep.constrained[0][1],
        prep.constrained[0][2],
    );
    let d0 = SVector::<f64, NS>::from_fn(|r, _| start.q()[NX + r] - c0[r]) * on;
    let d1 = SVector::<f64, NS>::from_fn(|r, _| start.qd()[NX + r] - c1[r]) * on;
    let (a, c) = linearisation::<Sys, NX, NS, N>(sys)?;
    let (ts, responsive) = match start.kind() {
        BlendKind::Smooth => (tb, false),
        BlendKind::Responsive { shape_blend } => (shape_blend.min(tb), true),
    };
    // With a given initial shape acceleration (a replan continuing the current plan's,
    // docs/replanning.md, "A hand-over without jumps"): a third weight `c₂ = t²/2 (1 − s)⁵`
    // (`c₂(0) = ċ₂(0) = 0`, `c̈₂(0) = 1`) carries the difference `δ₂` between that
    // acceleration and the one the pair alone starts with: the fixed part `c + Δ` starts at
    // the given accelerations, and the plan at them plus `K n̈(0)` (below).
    let pair0 = if responsive {
        responsive_weights(0.0, ts)
    } else {
        let w = blend_weight(0.0, tb);
        (w, rate_weight(0.0, &w))
    };
    let d2 = match start.shape_acceleration() {
        Some(qdd) => {
            SVector::<f64, NS>::from_fn(|r, _| {
                qdd[r] - c2[r] - pair0.0[2] * d0[r] - pair0.1[2] * d1[r]
            }) * on
        }
        None => SVector::zeros(),
    };
    let third = start.shape_acceleration().is_some();
    // Responsive: `C Δ̈` is left in the motion (`c_left`) and only its velocity and position
    // change are cancelled, by the bumps; smooth: it is inverted in `g` (`c_in_g`).
    let (c_in_g, c_left) = if responsive {
        (SMatrix::zeros(), c)
    } else {
        (c, SMatrix::zeros())
    };
    let m = prep.net.len();
    // g = q̈_net − A Δ − C Δ̈ and its first two derivatives, per sample; the weights of the
    // shape offsets (w, v, c₂), of the bumps (the smooth blend over T_b) and the coupling left
    // in.
    let mut weights = Vec::with_capacity(m);
    for i in 0..m {
        let t = i as f64 * prep.dt;
        let smooth = blend_weight(t, tb);
        let (w, v) = if responsive {
            responsive_weights(t, ts)
        } else {
            (smooth, rate_weight(t, &smooth))
        };
        let x = if third {
            acceleration_weight(t, ts)
        } else {
            [0.0; 5]
        };
        // (Without a given acceleration, exactly the pair's sum, as before it existed.)
        let delta: [SVector<f64, NS>; 5] = std::array::from_fn(|k| {
            let pair = d0 * w[k] + d1 * v[k];
            if third { pair + d2 * x[k] } else { pair }
        });
        for o in 0..3 {
            prep.net[i][o] -= a * delta[o] + c_in_g * delta[o + 2];
            prep.constrained[i][o] += delta[o];
        }
        weights.push((t, w, v, x, smooth, c_left * delta[2]));
    }
    // `n` loses `c₂ g̈(0)` only: `n̈(0) = −ẅ(0) g(0) − v̈(0) ġ(0)` stays, the responsive pair's
    // feedback through `K` on top of the given accelerations (removing it too, so that the
    // plan starts exactly at them, swings the ballbot again: docs/replanning.md).
    let (g0, g1, g2) = (prep.net[0][0], prep.net[0][1], prep.net[0][2]);
    // The leftover's bumps u₁ = w(1 − w), u₂ = t u₁ (zero value and rate at t = 0), from the
    // smooth blend.
    let bumps = |t: f64, w: &[f64; 5]| {
        let u = [
            w[0] * (1.0 - w[0]),
            w[1] * (1.0 - 2.0 * w[0]),
            w[2] * (1.0 - 2.0 * w[0]) - 2.0 * w[1] * w[1],
        ];
        let tu = [t * u[0], u[0] + t * u[1], 2.0 * u[1] + t * u[2]];
        (u, tu)
    };
    // ∫ and ∫ t · of the leftover's parts (trapezoid on the samples): the velocity and the
    // position change they cause after the blend.
    let mut ints = [[0.0_f64; 2]; 5]; // rows: w, v, c₂, u₁, u₂; columns: ∫·, ∫t·
    let mut left = [SVector::<f64, NX>::zeros(); 2]; // ∫ and ∫ t · of the coupling left in
    for (i, (t, w, v, x, smooth, coupling)) in weights.iter().enumerate() {
        let h = if i == 0 || i == m - 1 { 0.5 } else { 1.0 } * prep.dt;
        let (u, tu) = bumps(*t, smooth);
        for (row, f) in [w[0], v[0], x[0], u[0], tu[0]].into_iter().enumerate() {
            ints[row][0] += h * f;
            ints[row][1] += h * t * f;
        }
        left[0] += coupling * h;
        left[1] += coupling * (h * t);
    }
    let det = ints[3][0] * ints[4][1] - ints[4][0] * ints[3][1];
    let (gam1, gam2) = if det.is_finite() && det.abs() > 1e-300 {
        // Solve [∫u₁ ∫u₂; ∫t u₁ ∫t u₂] [γ₁; γ₂] = [∫w g0 + ∫v g1 + ∫c₂ g2 − ∫L; the same with
        // t], L the coupling left in (zero on the smooth blend).
        let (mut rhs0, mut rhs1) = (
            g0 * ints[0][0] + g1 * ints[1][0],
            g0 * ints[0][1] + g1 * ints[1][1],
        );
        if third {
            rhs0 += g2 * ints[2][0];
            rhs1 += g2 * ints[2][1];
        }
        let (rhs0, rhs1) = (rhs0 - left[0], rhs1 - left[1]);
        let gam1 = (rhs0 * ints[4][1] - rhs1 * ints[4][0]) / det;
        let gam2 = (rhs1 * ints[3][0] - rhs0 * ints[3][1]) / det;
        (gam1, gam2)
    } else {
        (SVector::zeros(), SVector::zeros())
    };
    for (i, (t, w, v, x, smooth, _)) in weights.iter().enumerate() {
        let (u, tu) = bumps(*t, smooth);
        for o in 0..3 {
            let pair = g0 * w[o] + g1 * v[o];
            let leftover = if third { pair + g2 * x[o] } else { pair };
            prep.net[i][o] += gam1 * u[o] + gam2 * tu[o] - leftover;
        }
    }
    Ok(())
}

/// `A = ∂Γ/∂q_s` and `C = ∂Γ/∂q̈_s` at rest, by forward-mode AD.
fn linearisation<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
) -> Result<(SMatrix<f64, NX, NS>, SMatrix<f64, NX, NS>), PlanError>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let mut a = SMatrix::<f64, NX, NS>::zeros();
    let mut c = SMatrix::<f64, NX, NS>::zeros();
    let zero = SVector::<Dual64, NS>::zeros();
    for r in 0..NS {
        let e =
            SVector::<Dual64, NS>::from_fn(|k, _| Dual64::new(0.0, if k == r { 1.0 } else { 0.0 }));
        let ga = sys
            .gamma(&e, &zero, &zero)
            .map_err(|_| PlanError::Singular)?;
        let gc = sys
            .gamma(&zero, &zero, &e)
            .map_err(|_| PlanError::Singular)?;
        for x in 0..NX {
            a[(x, r)] = ga[x].eps;
            c[(x, r)] = gc[x].eps;
        }
    }
    Ok((a, c))
}
