//! # shapeplan-conformance
//!
//! The checks every [`ShapeAcceleratedSystem`] must pass, as a kit a new system gets for
//! free: one line, `shapeplan_conformance::conformance_tests!(MySystem::default());`, in the
//! system crate's tests expands to one `#[test]` per check.
//!
//! - `M` symmetric positive definite at random shapes;
//! - forward dynamics (the trait's provided method over the system's `mass_and_bias`:
//!   generated closed-form equations of motion where a system has them) equal to the AD
//!   engine's and solving the independent Lagrangian derivation's Eq. 2, value for value, and
//!   its linearisation (the collocation's Jacobian) equal to AD of the engine's;
//! - `M`, `C q̇`, `G` unchanged when `q_x`, `q̇_x` change (the shape-accelerated property), and
//!   `G` zero in the `q_x` rows (Eq. 5);
//! - the engine's equations of motion equal an independent energy-based derivation
//!   ([`lagrange`]);
//! - Theorem 1: with `q̈_x = Γ(q_s, q̇_s, q̈_s)` the unactuated rows vanish (checked on the
//!   independent derivation);
//! - Eq. 6 blocks ([`UnactuatedRows`](shapeplan_core::UnactuatedRows)) consistent with `M` and Γ;
//! - a system's own Γ (a closed-form fast path) equal to the derived one, with its derivatives;
//! - the Jacobian pass (`gamma_directional`, a closed-form override if any) equal to AD of the
//!   derived Γ, value and every column;
//! - the coordinates' roles and the shape sets agree with the partition `q = [q_x, q_sa, q_su]`
//!   (every shape in one set of `n_x`, a set actuated exactly when it lies in `q_sa`, the
//!   unactuated one named `body`);
//! - `world_position` equal to the first body's horizontal position (the ground reference),
//!   linear, and inverted by `position_at_rest` (itself linear);
//! - the friction the system declares valid, on coordinates in m or rad (its units);
//! - `lean_body` a body with mass and an orientation that turns with `q_su` and not with `q_x`;
//! - K⁰_qs (automatic differentiation) equal to central finite differences of Γ';
//! - Theorem 2: K⁰_qs square and invertible when `n_s = n_x`, else rank `n_x`; K⁰_qs·K⁰_qx = I
//!   for random valid contributions; K⁰_qx's output minimises ‖W⁻¹ q_s‖ among all solutions;
//! - passive energy conservation over 2 s (RK4, 2 kHz), relative drift < 1e-6.
//!
//! Random cases come from proptest with a deterministic generator, so CI is reproducible and
//! a failure prints the (shrunk) case.
//!
//! ```
//! use nalgebra::{SVector, Vector3, Matrix3};
//! use shapeplan_core::*;
//! shapeplan_core::parameters! {
//!     /// Parameters.
//!     pub struct P for "pendulum-cart" {
//!         m_p: "kg", "pole mass", Positive, BodyMass;
//!         l_p: "m", "pivot to pole CoM", Positive, BodyComHeight;
//!     }
//!     presets { default "default" => P { m_p: 1.0, l_p: 0.5 } }
//! }
//! shapeplan_core::system_struct! {
//!     /// A pendulum on a cart.
//!     pub struct CartPole(P);
//! }
//! impl Mechanism<2> for CartPole {
//!     fn gravity(&self) -> f64 { 9.81 }
//!     fn for_each_body<S: Scalar, F: FnMut(Body<S>)>(&self, q: &SVector<S, 2>, mut visit: F) {
//!         let cart = Vector3::new(q[0], S::zero(), S::zero());
//!         visit(Body::Point { mass: 1.0, position: cart });
//!         let r = rot_y(q[1]);
//!         let l = lit(self.params.l_p);
//!         visit(Body::Rigid { mass: self.params.m_p, inertia: Matrix3::from_diagonal_element(0.01),
//!             position: cart + r * Vector3::new(S::zero(), S::zero(), l), rotation: r });
//!     }
//! }
//! impl ShapeAcceleratedSystem<1, 1, 2> for CartPole {
//!     type Params = P;
//!     const COORDINATES: [(&'static str, &'static str); 2] = [("x", "m"), ("phi", "rad")];
//!     fn params(&self) -> &P { &self.params }
//!     fn from_params(p: P) -> Result<Self, ModelError> { Self::new(p) }
//! }
//! let settings = shapeplan_conformance::KitSettings { cases: 8, ..Default::default() };
//! for (name, outcome) in shapeplan_conformance::check_all(&CartPole::default(), &settings) {
//!     assert!(outcome.is_ok(), "{name}: {outcome:?}");
//! }
//! ```

#![warn(missing_docs)]

pub mod lagrange;

use nalgebra::{DMatrix, SMatrix, SVector};
use num_dual::Dual64;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestRng, TestRunner};
use shapeplan_core::{
    Body, Contributions, Role, ShapeAcceleratedSystem, derived_gamma, engine, lift,
};

/// Ranges and sizes of the checks.
#[derive(Clone, Debug)]
pub struct KitSettings {
    /// Random cases per property. Default 64.
    pub cases: u32,
    /// Shape angles are drawn from ±this, rad. Default 0.35 (20°).
    pub shape_range: f64,
    /// Velocities from ±this, rad/s. Default 1.
    pub rate_range: f64,
    /// Accelerations from ±this, rad/s². Default 2.
    pub accel_range: f64,
    /// Relative tolerance for agreement of two exact derivations. Default 1e-9.
    pub tolerance: f64,
    /// Passive-motion duration for the energy check, s. Default 2.
    pub energy_duration: f64,
    /// RK4 step for the energy check, s. Default 5e-4 (2 kHz).
    pub energy_dt: f64,
    /// Initial states for the energy check. Default 4.
    pub energy_cases: u32,
    /// Largest relative energy drift accepted. Default 1e-6.
    pub energy_drift: f64,
}

impl Default for KitSettings {
    fn default() -> Self {
        Self {
            cases: 64,
            shape_range: 0.35,
            rate_range: 1.0,
            accel_range: 2.0,
            tolerance: 1e-9,
            energy_duration: 2.0,
            energy_dt: 5e-4,
            energy_cases: 4,
            energy_drift: 1e-6,
        }
    }
}

/// Outcome of one check: `Err` carries a readable account of the failing case.
pub type CheckResult = Result<(), String>;

fn runner(cases: u32) -> TestRunner {
    TestRunner::new_with_rng(
        Config {
            cases,
            failure_persistence: None,
            ..Config::default()
        },
        TestRng::deterministic_rng(RngAlgorithm::ChaCha),
    )
}

fn vector<const K: usize>(range: f64) -> impl Strategy<Value = SVector<f64, K>> {
    proptest::collection::vec(-range..range, K).prop_map(|v| SVector::from_column_slice(&v))
}

fn run<T: std::fmt::Debug>(
    cases: u32,
    strategy: impl Strategy<Value = T>,
    test: impl Fn(T) -> Result<(), TestCaseError>,
) -> CheckResult {
    runner(cases)
        .run(&strategy, test)
        .map_err(|e| e.to_string())
}

/// Relative error `|a − b| / |b|` (for comparing against a closed form `b`).
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

fn close(a: f64, b: f64, scale: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * scale.max(1.0)
}

fn max_abs<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> f64 {
    m.iter().fold(0.0, |a, x| a.max(x.abs()))
}

/// `M(q)` symmetric and positive definite at random configurations (random `q_x` too).
pub fn check_mass_matrix<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
    s: &KitSettings,
) -> CheckResult
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    run(s.cases, vector::<N>(s.shape_range), |q| {
        let m = sys.mass_matrix(&q);
        let scale = max_abs(&m);
        prop_assert!(
            max_abs(&(m - m.transpose())) <= s.tolerance * scale,
            "M not symmetric at q = {q:?}: {m}"
        );
        let eig = DMatrix::from_column_slice(N, N, m.as_slice()).symmetric_eigen();
        let min = eig.eigenvalues.min();
        prop_assert!(
            min > 1e-12 * scale,
            "M not positive definite at q = {q:?}: eigenvalues {:?}",
            eig.eigenvalues
        );
        Ok(())
    })
}

/// `M`, `C q̇`, `G` do not change with `q_x`, `q̇_x`; `G` is zero in the `q_x` rows (Eq. 5).
pub fn check_position_independence<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
    s: &KitSettings,
) -> CheckResult
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let strat = (
        vector::<N>(s.shape_range),
        vector::<N>(s.rate_range),
        vector::<NX>(50.0),
        vector::<NX>(5.0),
    );
    run(s.cases, strat, |(q, qd, dx, dxd)| {
        let mut q2 = q;
        let mut qd2 = qd;
        for i in 0..NX {
            q2[i] += dx[i];
            qd2[i] += dxd[i];
        }
        let (m1, m2) = (sys.mass_matrix(&q), sys.mass_matrix(&q2));
        let (c1, c2) = (sys.coriolis(&q, &qd), sys.coriolis(&q2, &qd2));
        let (g1, g2) = (sys.gravity_forces(&q), sys.gravity_forces(&q2));
        let scale = max_abs(&m1) + max_abs(&c1) + max_abs(&g1);
        prop_assert!(
            max_abs(&(m1 - m2)) <= s.tolerance * scale,
            "M depends on q_x: {m1} vs {m2}"
        );
        prop_assert!(
            max_abs(&(c1 - c2)) <= s.tolerance * scale,
            "C q̇ depends on q_x or q̇_x: {c1} vs {c2}"
        );
        prop_assert!(
            max_abs(&(g1 - g2)) <= s.tolerance * scale,
            "G depends on q_x: {g1} vs {g2}"
        );
        for i in 0..NX {
            prop_assert!(
                g1[i].abs() <= s.tolerance * scale,
                "G[{i}] = {} ≠ 0 (a q_x row, Eq. 5)",
                g1[i]
            );
        }
        Ok(())
    })
}

/// The engine's `M q̈ + C q̇ + G` equals the energy-based derivation of [`lagrange`].
pub fn check_against_lagrange<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
    s: &KitSettings,
) -> CheckResult
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let strat = (
        vector::<N>(s.shape_range),
        vector::<N>(s.rate_range),
        vector::<N>(s.accel_range),
    );
    run(s.cases, strat, |(q, qd, qdd)| {
        let ours = sys.residual(&q, &qd, &qdd);
        let reference = lagrange::residual(sys, &q, &qd, &qdd);
        let scale = max_abs(&reference) + max_abs(&sys.mass_matrix(&q));
        for i in 0..N {
            prop_assert!(
                close(ours[i], reference[i], scale, s.tolerance),
                "row {i}: engine {} vs Lagrange {} at q = {q:?}, q̇ = {qd:?}, q̈ = {qdd:?}",
                ours[i],
                reference[i]
            );
        }
        Ok(())
    })
}

/// Theorem 1: the unactuated rows of the full equations of motion (independent derivation)
/// vanish when `q̈_x = Γ(q_s, q̇_s, q̈_s)`.
pub fn check_theorem1<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
    s: &KitSettings,
) -> CheckResult
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let strat = (
        vector::<NS>(s.shape_range),
        vector::<NS>(s.rate_range),
        vector::<NS>(s.accel_range),
        vector::<NX>(10.0),
    );
    run(s.cases, strat, |(qs, qsd, qsdd, qx)| {
        let g = sys
            .gamma(&qs, &qsd, &qsdd)
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
        let mut q: SVector<f64, N> = lift::<f64, NX, NS, N>(&qs);
        let mut qd: SVector<f64, N> = lift::<f64, NX, NS, N>(&qsd);
        let mut qdd: SVector<f64, N> = lift::<f64, NX, NS, N>(&qsdd);
        for i in 0..NX {
            q[i] = qx[i];
            qd[i] = -qx[i] * 0.3;
            qdd[i] = g[i];
        }
        let r = lagrange::residual(sys, &q, &qd, &qdd);
        let scale = max_abs(&sys.mass_matrix(&q)) * (1.0 + max_abs(&qdd))
            + max_abs(&sys.gravity_forces(&q));
        for i in N - NX..N {
            prop_assert!(
                r[i].abs() <= s.tolerance * scale,
                "unactuated row {i} = {} ≠ 0 with q̈_x = Γ = {g:?} at q_s = {qs:?}",
                r[i]
            );
        }
        Ok(())
    })
}

/// The system's Γ (a closed-form fast path, if it has one) equals [`derived_gamma`], in value
/// and in its derivative along a random direction (so AD through the fast path is right too).
pub fn check_gamma_fast_path<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
    s: &KitSettings,
) -> CheckResult
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let strat = (
        vector::<NS>(s.shape_range),
        vector::<NS>(s.rate_range),
        vector::<NS>(s.accel_range),
        vector::<NS>(1.0),
        vector::<NS>(1.0),
        vector::<NS>(1.0),
    );
    run(s.cases, strat, |(qs, qsd, qsdd, d0, d1, d2)| {
        let fast = sys
            .gamma(&qs, &qsd, &qsdd)
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
        let slow =
            derived_gamma(sys, &qs, &qsd, &qsdd).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let scale = max_abs(&slow).max(1.0);
        prop_assert!(
            max_abs(&(fast - slow)) <= s.tolerance * scale,
            "Γ {fast:?} vs derived {slow:?}"
        );
        let dual = |v: &SVector<f64, NS>, d: &SVector<f64, NS>| -> SVector<Dual64, NS> {
            SVector::from_fn(|i, _| Dual64::new(v[i], d[i]))
        };
        let (a, b, c) = (dual(&qs, &d0), dual(&qsd, &d1), dual(&qsdd, &d2));
        let fd = sys
            .gamma(&a, &b, &c)
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
        let sd = derived_gamma(sys, &a, &b, &c).map_err(|e| TestCaseError::fail(e.to_string()))?;
        for i in 0..NX {
            prop_assert!(
                close(fd[i].eps, sd[i].eps, scale, s.tolerance),
                "dΓ[{i}] {} vs derived {}",
                fd[i].eps,
                sd[i].eps
            );
        }
        Ok(())
    })
}

/// The system's Jacobian pass, [`ShapeAcceleratedSystem::gamma_directional`] (a closed-form
/// override, if it has one), equals forward-mode AD (`Dual64`) of [`derived_gamma`]: Γ's value,
/// and every one of the 3·n_s columns of `∂Γ/∂(q_s, q̇_s, q̈_s)`, asked for one at a time and
/// all in one call, and the derivative along random dense directions (several per call, as the
/// planner hands them). Relative tolerance [`KitSettings::tolerance`] (absolute below 1).
pub fn check_gamma_jacobian<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
    s: &KitSettings,
) -> CheckResult
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let strat = (
        vector::<NS>(s.shape_range),
        vector::<NS>(s.rate_range),
        vector::<NS>(s.accel_range),
        proptest::collection::vec(
            (vector::<NS>(1.0), vector::<NS>(1.0), vector::<NS>(1.0)),
            1..4,
        ),
    );
    run(s.cases, strat, |(qs, qsd, qsdd, dense)| {
        let fail = |e: shapeplan_core::ModelError| TestCaseError::fail(e.to_string());
        let x = [qs, qsd, qsdd];
        // AD of the derived Γ along `d`: (value, derivative).
        let ad = |d: &[SVector<f64, NS>; 3]| {
            let seed = |v: &SVector<f64, NS>, t: &SVector<f64, NS>| -> SVector<Dual64, NS> {
                SVector::from_fn(|i, _| Dual64::new(v[i], t[i]))
            };
            derived_gamma(
                sys,
                &seed(&qs, &d[0]),
                &seed(&qsd, &d[1]),
                &seed(&qsdd, &d[2]),
            )
            .map(|g| (g.map(|v| v.re), g.map(|v| v.eps)))
        };
        let value = derived_gamma(sys, &qs, &qsd, &qsdd).map_err(fail)?;
        let vscale = max_abs(&value).max(1.0);
        let compare = |what: &str,
                       got: &SVector<f64, NX>,
                       want: &SVector<f64, NX>,
                       scale: f64|
         -> Result<(), TestCaseError> {
            for i in 0..NX {
                prop_assert!(
                    close(got[i], want[i], scale, s.tolerance),
                    "{what}[{i}]: gamma_directional {} vs AD of derived_gamma {} at \
                     x = {x:?}",
                    got[i],
                    want[i]
                );
            }
            Ok(())
        };
        // No direction: the value alone.
        let v0 = sys.gamma_directional(&x, &[], &mut []).map_err(fail)?;
        compare("Γ (no direction)", &v0, &value, vscale)?;
        // Each column alone, then all of them in one call.
        let units: Vec<[SVector<f64, NS>; 3]> = (0..3 * NS)
            .map(|c| std::array::from_fn(|o| SVector::from_fn(|r, _| f64::from(o * NS + r == c))))
            .collect();
        let mut wants = Vec::with_capacity(units.len());
        for (c, u) in units.iter().enumerate() {
            let (_, want) = ad(u).map_err(fail)?;
            let mut out = [SVector::zeros()];
            let v = sys
                .gamma_directional(&x, std::slice::from_ref(u), &mut out)
                .map_err(fail)?;
            let what = ["∂Γ/∂q_s", "∂Γ/∂q̇_s", "∂Γ/∂q̈_s"][c / NS];
            let scale = max_abs(&want).max(1.0);
            compare(&format!("Γ (with column {c})"), &v, &value, vscale)?;
            compare(&format!("{what} column {}", c % NS), &out[0], &want, scale)?;
            wants.push(want);
        }
        let mut all = vec![SVector::zeros(); units.len()];
        let v = sys.gamma_directional(&x, &units, &mut all).map_err(fail)?;
        compare("Γ (all columns)", &v, &value, vscale)?;
        for (c, (got, want)) in all.iter().zip(&wants).enumerate() {
            let scale = max_abs(want).max(1.0);
            compare(&format!("column {c} (all in one call)"), got, want, scale)?;
        }
        // Random dense directions, several per call.
        let dirs: Vec<[SVector<f64, NS>; 3]> = dense.iter().map(|(a, b, c)| [*a, *b, *c]).collect();
        let mut out = vec![SVector::zeros(); dirs.len()];
        let v = sys.gamma_directional(&x, &dirs, &mut out).map_err(fail)?;
        compare("Γ (dense directions)", &v, &value, vscale)?;
        for (k, (got, d)) in out.iter().zip(&dirs).enumerate() {
            let (_, want) = ad(d).map_err(fail)?;
            let scale = max_abs(&want).max(1.0);
            compare(&format!("dense direction {k}"), got, &want, scale)?;
        }
        Ok(())
    })
}

/// `world_position` is the horizontal position of the first body (the ground reference: the
/// cart, the ball) at any `(q_x, q_s)`, and linear in `(q_x, q_s)`; `position_at_rest` is linear
/// and inverts it at `q_s = 0` (both ways). The two are fast paths that callers evaluate per
/// sample and apply to derivatives (a linear map), so each property matters.
pub fn check_world_position<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
    s: &KitSettings,
) -> CheckResult
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let point = || (vector::<NX>(20.0), vector::<NS>(s.shape_range));
    let strat = (
        point(),
        point(),
        vector::<NX>(5.0),
        vector::<NX>(5.0),
        vector::<2>(3.0),
    );
    run(s.cases, strat, |((qx, qs), (qx2, qs2), p, p2, ab)| {
        let mut q = lift::<f64, NX, NS, N>(&qs);
        for i in 0..NX {
            q[i] = qx[i];
        }
        let mut first = None;
        sys.for_each_body(&q, |b| {
            if first.is_none() {
                first = Some(*b.position());
            }
        });
        let first = first.ok_or_else(|| TestCaseError::fail("no bodies"))?;
        let w = sys.world_position(&qx, &qs);
        for i in 0..NX {
            prop_assert!(
                (w[i] - first[i]).abs() < 1e-12 * (1.0 + first[i].abs()),
                "world[{i}] {} vs first body {}",
                w[i],
                first[i]
            );
        }
        let (a, b) = (ab[0], ab[1]);
        let zero = sys.world_position(&SVector::zeros(), &SVector::zeros());
        prop_assert!(zero.amax() == 0.0, "world_position(0, 0) = {zero:?}, not 0");
        let w2 = sys.world_position(&qx2, &qs2);
        let mixed = sys.world_position(&(qx * a + qx2 * b), &(qs * a + qs2 * b));
        let scale = 1.0 + (w * a).amax() + (w2 * b).amax();
        prop_assert!(
            (mixed - (w * a + w2 * b)).amax() < 1e-12 * scale,
            "world_position is not linear: {mixed:?} vs {:?}",
            w * a + w2 * b
        );
        let back = sys.world_position(&sys.position_at_rest(&p), &SVector::zeros());
        prop_assert!(
            (back - p).amax() < 1e-12 * (1.0 + p.amax()),
            "position_at_rest does not invert world_position: {back:?} vs {p:?}"
        );
        let again = sys.position_at_rest(&sys.world_position(&qx, &SVector::zeros()));
        prop_assert!(
            (again - qx).amax() < 1e-12 * (1.0 + qx.amax()),
            "position_at_rest(world_position(q_x, 0)) = {again:?}, not q_x = {qx:?}"
        );
        let (r, r2) = (sys.position_at_rest(&p), sys.position_at_rest(&p2));
        let mixed = sys.position_at_rest(&(p * a + p2 * b));
        prop_assert!(
            (mixed - (r * a + r2 * b)).amax() < 1e-12 * (1.0 + (r * a).amax() + (r2 * b).amax()),
            "position_at_rest is not linear: {mixed:?} vs {:?}",
            r * a + r2 * b
        );
        Ok(())
    })
}

/// The coordinates and shape sets agree with the partition `q = [q_x (n_x), q_sa (n_s − n_x),
/// q_su (n_x)]`: each coordinate's role is the one its index has ([`Role::of`]), names are
/// unique; every shape index is in exactly one set, each set has `n_x` indices all in `q_sa`
/// (then it is `actuated`) or all in `q_su` (then it is not), and the unactuated set is `body`
/// (the name the default contributions give).
pub fn check_structure<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
) -> CheckResult
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let coords = sys.coordinates();
    for (i, c) in coords.iter().enumerate() {
        let want = Role::of(i, NX, NS);
        if c.role != want {
            return Err(format!(
                "coordinate {i} `{}` has role {:?}, but q = [q_x ({NX}), q_sa ({}), q_su ({NX})] \
                 makes it {want:?}",
                c.name,
                c.role,
                NS - NX
            ));
        }
        if c.name.is_empty() || coords[..i].iter().any(|o| o.name == c.name) {
            return Err(format!(
                "coordinate {i}: name `{}` empty or repeated",
                c.name
            ));
        }
    }
    let nsa = NS - NX;
    let mut owner: [Option<&str>; NS] = [None; NS];
    let sets = sys.shape_sets();
    for (k, set) in sets.iter().enumerate() {
        if sets[..k].iter().any(|o| o.name == set.name) {
            return Err(format!("shape set `{}` appears twice", set.name));
        }
        if set.indices.len() != NX {
            return Err(format!(
                "shape set `{}` has {} shapes; a shape set has n_x = {NX} (Sec. III-B)",
                set.name,
                set.indices.len()
            ));
        }
        for &j in set.indices {
            if j >= NS {
                return Err(format!(
                    "shape set `{}`: index {j} is outside q_s (n_s = {NS})",
                    set.name
                ));
            }
            if let Some(other) = owner[j] {
                return Err(format!("shape {j} is in both `{other}` and `{}`", set.name));
            }
            owner[j] = Some(set.name);
            if (j < nsa) != set.actuated {
                return Err(format!(
                    "shape set `{}` says actuated = {}, but shape {j} is in {} (q_s = [q_sa \
                     (0..{nsa}), q_su ({nsa}..{NS})])",
                    set.name,
                    set.actuated,
                    if j < nsa { "q_sa" } else { "q_su" }
                ));
            }
        }
        if !set.actuated && set.name != "body" {
            return Err(format!(
                "the unactuated shape set is `{}`; call it `body`, the set the default \
                 contributions (body = 1) name",
                set.name
            ));
        }
    }
    if let Some(j) = (0..NS).find(|&j| owner[j].is_none()) {
        return Err(format!("shape {j} is in no shape set"));
    }
    Ok(())
}

/// `lean_body` names a body that exists in the visit order, has mass (pushes act at its centre
/// of mass), and is the one that leans: a rigid body whose orientation turns with each
/// unactuated shape and not with the position variables (the wheels of a two-wheeled robot
/// turn with both, the body only with its pitch).
pub fn check_lean_body<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
) -> CheckResult
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let k = sys.lean_body();
    let nth = |q: &SVector<f64, N>| {
        let (mut count, mut found) = (0, None);
        sys.for_each_body(q, |b| {
            if count == k {
                found = Some(b);
            }
            count += 1;
        });
        (count, found)
    };
    let q0 = SVector::<f64, N>::zeros();
    let rotation = |q: &SVector<f64, N>| match nth(q).1 {
        Some(Body::Rigid { rotation, .. }) => Some(rotation),
        _ => None,
    };
    let (count, body) = nth(&q0);
    let body = body.ok_or_else(|| {
        format!("lean_body = {k}, but the mechanism visits {count} bodies (0..{count})")
    })?;
    if body.mass().is_nan() || body.mass() <= 0.0 {
        return Err(format!(
            "lean_body = {k} has mass {}; pushes act at its centre of mass",
            body.mass()
        ));
    }
    let r0 = rotation(&q0).ok_or_else(|| {
        format!("lean_body = {k} is not a Body::Rigid, so it has no orientation to lean")
    })?;
    // 0.1 rad moves every entry a rotation depends on by far more than rounding.
    let turned = |i: usize| {
        let mut q = q0;
        q[i] = 0.1;
        rotation(&q).is_some_and(|r| (r - r0).amax() > 1e-6)
    };
    for i in N - NX..N {
        if !turned(i) {
            return Err(format!(
                "lean_body = {k} does not turn with the unactuated shape q[{i}] = `{}`",
                sys.coordinates()[i].name
            ));
        }
    }
    for i in 0..NX {
        if turned(i) {
            return Err(format!(
                "lean_body = {k} turns with the position variable q[{i}] = `{}`: a wheel or \
                 ball, not the body that leans",
                sys.coordinates()[i].name
            ));
        }
    }
    Ok(())
}

/// The visual geometry ([`ShapeAcceleratedSystem::appearance`]) draws the system: every body
/// with mass has a shape, every shape names a body that exists and has finite sizes > 0, the
/// floor is finite, the ground reference (the shapes on bodies at the first body's position)
/// stands on it at `q = 0`, and the
/// lean body's shape reaches above its centre of mass (a viewer draws the body's top).
pub fn check_appearance<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
) -> CheckResult
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    use shapeplan_core::visual::{bodies_at, rotation_of};
    let look = sys.appearance();
    let rest = bodies_at(sys, &SVector::<f64, N>::zeros());
    if !look.floor_z.is_finite() {
        return Err(format!(
            "appearance: floor_z = {} is not finite",
            look.floor_z
        ));
    }
    for (k, v) in look.visuals.iter().enumerate() {
        if v.body >= rest.len() {
            return Err(format!(
                "appearance: visual {k} is on body {}, but the mechanism visits {} bodies",
                v.body,
                rest.len()
            ));
        }
        if let Some(x) = v
            .shape
            .sizes()
            .iter()
            .find(|x| !(x.is_finite() && **x > 0.0))
        {
            return Err(format!(
                "appearance: visual {k} ({:?}) has a size {x}",
                v.shape
            ));
        }
    }
    for (i, b) in rest.iter().enumerate() {
        if b.mass() > 0.0 && !look.visuals.iter().any(|v| v.body == i) {
            return Err(format!(
                "appearance: body {i} has mass {} but no shape",
                b.mass()
            ));
        }
    }
    let on = |i: usize| look.visuals.iter().filter(move |v| v.body == i);
    // The bodies at the ground reference (a cart and its wheels, a ball) stand on the floor.
    let reference = *rest[0].position();
    let lowest = look
        .visuals
        .iter()
        .filter(|v| (rest[v.body].position() - reference).norm() < 1e-9)
        .map(|v| {
            let b = &rest[v.body];
            v.shape.lowest(b.position(), &rotation_of(b))
        })
        .fold(f64::INFINITY, f64::min);
    if (lowest - look.floor_z).abs() > 1e-6 {
        return Err(format!(
            "appearance: the ground reference's lowest point is at z = {lowest}, the floor at {}",
            look.floor_z
        ));
    }
    let k = sys.lean_body();
    let body = rest
        .get(k)
        .ok_or_else(|| format!("lean_body = {k} does not exist"))?;
    let top = on(k)
        .flat_map(|v| v.shape.world_points(body.position(), &rotation_of(body)))
        .map(|p| p.z)
        .fold(f64::NEG_INFINITY, f64::max);
    if top <= body.position().z {
        return Err(format!(
            "appearance: the lean body's shapes reach z = {top}, not above its centre of mass at {}",
            body.position().z
        ));
    }
    Ok(())
}

/// The Eq. 6 blocks agree with `M`, `C q̇`, `G` and with Γ.
pub fn check_unactuated_rows<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
    s: &KitSettings,
) -> CheckResult
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let strat = (
        vector::<NS>(s.shape_range),
        vector::<NS>(s.rate_range),
        vector::<NS>(s.accel_range),
    );
    run(s.cases, strat, |(qs, qsd, qsdd)| {
        let rows = sys.unactuated_rows(&qs, &qsd);
        let q = lift::<f64, NX, NS, N>(&qs);
        let qd = lift::<f64, NX, NS, N>(&qsd);
        let m = sys.mass_matrix(&q);
        let c = sys.coriolis(&q, &qd);
        let g = sys.gravity_forces(&q);
        let scale = max_abs(&m) + max_abs(&c) + max_abs(&g);
        let su = N - NX;
        for r in 0..NX {
            for k in 0..NX {
                prop_assert!(close(
                    rows.m_sux[(r, k)],
                    m[(su + r, k)],
                    scale,
                    s.tolerance
                ));
            }
            for k in 0..NS {
                prop_assert!(close(
                    rows.m_sus[(r, k)],
                    m[(su + r, NX + k)],
                    scale,
                    s.tolerance
                ));
            }
            prop_assert!(close(rows.c_su[r], c[su + r], scale, s.tolerance));
            prop_assert!(close(rows.g_su[r], g[su + r], scale, s.tolerance));
        }
        let gamma = sys
            .gamma(&qs, &qsd, &qsdd)
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
        let phi = rows.m_sux * gamma + rows.m_sus * qsdd + rows.c_su + rows.g_su;
        prop_assert!(
            max_abs(&phi) <= s.tolerance * scale * (1.0 + max_abs(&gamma)),
            "Φ = {phi:?} ≠ 0 (Eq. 7)"
        );
        Ok(())
    })
}

/// K⁰_qs by automatic differentiation equals central finite differences of Γ' at the origin.
pub fn check_k0_qs<Sys, const NX: usize, const NS: usize, const N: usize>(sys: &Sys) -> CheckResult
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let k0 = sys.k0_qs().map_err(|e| e.to_string())?;
    let h = 1e-6;
    let scale = max_abs(&k0);
    for j in 0..NS {
        let mut e = SVector::<f64, NS>::zeros();
        e[j] = h;
        let gp = sys.gamma_static(&e).map_err(|e| e.to_string())?;
        let gm = sys.gamma_static(&-e).map_err(|e| e.to_string())?;
        let fd = (gp - gm) / (2.0 * h);
        for i in 0..NX {
            if (fd[i] - k0[(i, j)]).abs() > 1e-6 * scale {
                return Err(format!(
                    "K0_qs[{i},{j}] = {} by AD but {} by finite differences",
                    k0[(i, j)],
                    fd[i]
                ));
            }
        }
    }
    Ok(())
}

/// Theorem 2 and the weighted pseudo-inverse (Eqs. 19, 24).
pub fn check_theorem2<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
    s: &KitSettings,
) -> CheckResult
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let k0 = sys.k0_qs().map_err(|e| e.to_string())?;
    let k0d = DMatrix::from_column_slice(NX, NS, k0.as_slice());
    let sv = k0d.clone().svd(false, false).singular_values;
    let rank = sv.iter().filter(|&&x| x > 1e-10 * sv.max()).count();
    if rank != NX {
        return Err(format!("K0_qs has rank {rank}, expected n_x = {NX}: {k0}"));
    }
    if NS == NX && k0d.clone().try_inverse().is_none() {
        return Err(format!("square K0_qs is not invertible: {k0}"));
    }
    let sets = sys.shape_sets();
    let strat = (
        proptest::collection::vec(0.05..1.0f64, sets.len()),
        vector::<NX>(2.0),
        vector::<NS>(1.0),
    );
    run(s.cases, strat, |(raw, a, z)| {
        let total: f64 = raw.iter().sum();
        let c = Contributions::new(sets.iter().zip(&raw).map(|(set, r)| (set.name, r / total)));
        let k = sys
            .k0_qx(&c)
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
        let id = k0 * k;
        prop_assert!(
            max_abs(&(id - SMatrix::<f64, NX, NX>::identity())) <= 1e-10,
            "K0_qs K0_qx = {id} ≠ I for contributions {c:?}"
        );
        // Minimum weighted norm: any other solution q* + n, K0 n = 0, has a larger ‖W⁻¹ q‖.
        let w = sys
            .weight_matrix(&c)
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
        let winv = w
            .try_inverse()
            .ok_or_else(|| TestCaseError::fail("W singular"))?;
        let qstar = k * a;
        let pinv = DMatrix::from_column_slice(NX, NS, k0.as_slice())
            .pseudo_inverse(1e-12)
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
        let proj = DMatrix::identity(NS, NS) - &pinv * &k0d;
        let n = SVector::<f64, NS>::from_column_slice(
            (proj * DMatrix::from_column_slice(NS, 1, z.as_slice())).as_slice(),
        );
        prop_assert!(
            max_abs(&(k0 * n)) <= 1e-10,
            "null-space vector not in the null space"
        );
        let best = (winv * qstar).norm();
        let other = (winv * (qstar + n)).norm();
        prop_assert!(
            other >= best * (1.0 - 1e-12),
            "‖W⁻¹(q*+n)‖ = {other} < ‖W⁻¹q*‖ = {best}"
        );
        Ok(())
    })
}

/// Passive motion (no input) from random leaning states conserves `T + V` (independent
/// energy functions) to [`KitSettings::energy_drift`] under RK4 on the engine's dynamics.
pub fn check_energy<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
    s: &KitSettings,
) -> CheckResult
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let strat = (vector::<N>(s.shape_range), vector::<N>(0.5));
    run(s.energy_cases, strat, |(q0, qd0)| {
        let drift = energy_drift(sys, &q0, &qd0, s.energy_duration, s.energy_dt)
            .map_err(TestCaseError::fail)?;
        prop_assert!(
            drift < s.energy_drift,
            "relative energy drift {drift:e} from q0 = {q0:?}"
        );
        Ok(())
    })
}

/// Passive forward dynamics `q̈ = −M⁻¹ (C q̇ + G)`: the system's
/// [`forward_dynamics`](ShapeAcceleratedSystem::forward_dynamics) with no force.
pub fn passive_acceleration<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
) -> Result<SVector<f64, N>, String>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    sys.forward_dynamics(q, qd, &SVector::zeros())
        .map_err(|e| e.to_string())
}

/// Forward dynamics by the AD engine alone, whatever the system overrides: `M` and the bias
/// from [`engine::mass_and_residual`], solved by the core's Cholesky. The reference the
/// system's [`forward_dynamics`](ShapeAcceleratedSystem::forward_dynamics) is compared with.
pub fn engine_forward_dynamics<Sys, S, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
    q: &SVector<S, N>,
    qd: &SVector<S, N>,
    tau: &SVector<S, N>,
) -> Result<SVector<S, N>, String>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
    S: shapeplan_core::Scalar,
{
    let (m, b) = engine::mass_and_residual(sys, q, qd, &SVector::zeros());
    shapeplan_core::dynamics::solve_forward(q, &m, &b, tau).map_err(|e| e.to_string())
}

/// The system's forward dynamics (the trait's provided method over its
/// [`mass_and_bias`](ShapeAcceleratedSystem::mass_and_bias): generated equations of motion
/// where it has them, AD otherwise) equal, value for value to [`KitSettings::tolerance`]
/// (relative to the largest entry, absolute below 1), at random states `(q, q̇)` and random
/// generalised forces `τ`:
/// - `M` and `C q̇ + G` from `mass_and_bias` equal the AD engine's
///   ([`engine::mass_and_residual`]), and `mass_matrix` and `residual` agree with them;
/// - `q̈ = forward_dynamics(q, q̇, τ)` equals [`engine_forward_dynamics`] (the engine);
/// - the independent Lagrangian derivation ([`lagrange::residual`]) at that `q̈` gives back
///   `τ` (so `q̈` solves Eq. 2 as derived from energy).
pub fn check_forward_dynamics<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
    s: &KitSettings,
) -> CheckResult
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let strat = (
        vector::<N>(s.shape_range),
        vector::<N>(s.rate_range),
        vector::<N>(20.0),
        vector::<N>(s.accel_range),
    );
    run(s.cases, strat, |(q, qd, tau, qdd)| {
        let (m, b) = sys.mass_and_bias(&q, &qd);
        let (m_ad, b_ad) = engine::mass_and_residual(sys, &q, &qd, &SVector::zeros());
        let scale = max_abs(&m_ad) + max_abs(&b_ad);
        prop_assert!(
            max_abs(&(m - m_ad)) <= s.tolerance * scale.max(1.0),
            "mass_and_bias M vs the engine's at q = {q:?}: {m} vs {m_ad}"
        );
        prop_assert!(
            max_abs(&(b - b_ad)) <= s.tolerance * scale.max(1.0),
            "mass_and_bias C q̇ + G vs the engine's at q = {q:?}, q̇ = {qd:?}: {b:?} vs {b_ad:?}"
        );
        prop_assert!(
            max_abs(&(sys.mass_matrix(&q) - m)) <= s.tolerance * scale.max(1.0),
            "mass_matrix disagrees with mass_and_bias at q = {q:?}"
        );
        let r = sys.residual(&q, &qd, &qdd);
        prop_assert!(
            max_abs(&(r - (m * qdd + b))) <= s.tolerance * (scale * (1.0 + max_abs(&qdd))).max(1.0),
            "residual {r:?} vs M q̈ + C q̇ + G {:?} at q = {q:?}",
            m * qdd + b
        );
        let ours = sys
            .forward_dynamics(&q, &qd, &tau)
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
        let reference = engine_forward_dynamics(sys, &q, &qd, &tau).map_err(TestCaseError::fail)?;
        let ascale = max_abs(&reference).max(1.0);
        prop_assert!(
            max_abs(&(ours - reference)) <= s.tolerance * ascale,
            "forward_dynamics {ours:?} vs the engine's {reference:?} at q = {q:?}, q̇ = {qd:?}, \
             τ = {tau:?}"
        );
        let back = lagrange::residual(sys, &q, &qd, &ours);
        let fscale = max_abs(&tau) + scale * (1.0 + max_abs(&ours));
        prop_assert!(
            max_abs(&(back - tau)) <= s.tolerance * fscale.max(1.0),
            "Lagrange's M q̈ + C q̇ + G at q̈ = forward_dynamics is {back:?}, not τ = {tau:?}"
        );
        Ok(())
    })
}

/// [`forward_dynamics_linearized`](ShapeAcceleratedSystem::forward_dynamics_linearized) (the
/// collocation's Jacobian) equals forward-mode AD (`Dual64`) of the engine's forward dynamics
/// ([`engine_forward_dynamics`]) along random directions `(δq, δq̇, δτ)`:
/// `∂q̈/∂q δq + ∂q̈/∂q̇ δq̇ + M⁻¹ δτ`, and its `q̈` the system's `forward_dynamics`; relative
/// tolerance [`KitSettings::tolerance`] (absolute below 1). `Dual64` through the system's own
/// `forward_dynamics` (generated code where it has it) must agree too.
pub fn check_forward_dynamics_jacobian<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
    s: &KitSettings,
) -> CheckResult
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let strat = (
        (
            vector::<N>(s.shape_range),
            vector::<N>(s.rate_range),
            vector::<N>(20.0),
        ),
        (vector::<N>(1.0), vector::<N>(1.0), vector::<N>(1.0)),
    );
    run(s.cases, strat, |((q, qd, tau), (dq, dqd, dtau))| {
        let lin = sys
            .forward_dynamics_linearized(&q, &qd, &tau)
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
        let value = sys
            .forward_dynamics(&q, &qd, &tau)
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert!(
            max_abs(&(lin.qdd - value)) <= s.tolerance * max_abs(&value).max(1.0),
            "linearised q̈ {:?} vs forward_dynamics {value:?}",
            lin.qdd
        );
        let ours = lin.d_q * dq + lin.d_qd * dqd + lin.mass.solve(&dtau);
        let dual = |v: &SVector<f64, N>, d: &SVector<f64, N>| -> SVector<Dual64, N> {
            SVector::from_fn(|i, _| Dual64::new(v[i], d[i]))
        };
        let (a, b, c) = (dual(&q, &dq), dual(&qd, &dqd), dual(&tau, &dtau));
        let want = engine_forward_dynamics(sys, &a, &b, &c)
            .map_err(TestCaseError::fail)?
            .map(|x| x.eps);
        let own = sys
            .forward_dynamics(&a, &b, &c)
            .map_err(|e| TestCaseError::fail(e.to_string()))?
            .map(|x| x.eps);
        let scale = max_abs(&want).max(1.0);
        prop_assert!(
            max_abs(&(ours - want)) <= s.tolerance * scale,
            "∂q̈ along ({dq:?}, {dqd:?}, {dtau:?}): linearised {ours:?} vs AD of the engine \
             {want:?} at q = {q:?}"
        );
        prop_assert!(
            max_abs(&(own - want)) <= s.tolerance * scale,
            "∂q̈ by Dual64 through forward_dynamics {own:?} vs AD of the engine {want:?}"
        );
        Ok(())
    })
}

/// Largest `|E(t) − E(0)| / max(|E(0)|, max T)` over a passive RK4 run of `duration` s.
pub fn energy_drift<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
    q0: &SVector<f64, N>,
    qd0: &SVector<f64, N>,
    duration: f64,
    dt: f64,
) -> Result<f64, String>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let f = |q: &SVector<f64, N>, v: &SVector<f64, N>| passive_acceleration(sys, q, v);
    let (mut q, mut v) = (*q0, *qd0);
    let e0 = lagrange::energy(sys, &q, &v);
    let mut worst: f64 = 0.0;
    let mut t_max: f64 = lagrange::kinetic_energy(sys, &q, &v);
    let steps = (duration / dt).round() as usize;
    for _ in 0..steps {
        let a1 = f(&q, &v)?;
        let (q2, v2) = (q + v * (dt / 2.0), v + a1 * (dt / 2.0));
        let a2 = f(&q2, &v2)?;
        let (q3, v3) = (q + v2 * (dt / 2.0), v + a2 * (dt / 2.0));
        let a3 = f(&q3, &v3)?;
        let (q4, v4) = (q + v3 * dt, v + a3 * dt);
        let a4 = f(&q4, &v4)?;
        q += (v + v2 * 2.0 + v3 * 2.0 + v4) * (dt / 6.0);
        v += (a1 + a2 * 2.0 + a3 * 2.0 + a4) * (dt / 6.0);
        worst = worst.max((lagrange::energy(sys, &q, &v) - e0).abs());
        t_max = t_max.max(lagrange::kinetic_energy(sys, &q, &v));
    }
    Ok(worst / e0.abs().max(t_max).max(f64::MIN_POSITIVE))
}

/// Every friction the system declares ([`ShapeAcceleratedSystem::friction`]) has valid values
/// (`c`, `b` ≥ 0 and finite, `ε` > 0) and sits on a coordinate measured in m or rad, so that
/// its units are known ([`shapeplan_core::FrictionUnits::of`]: N or N·m, ...).
pub fn check_friction<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
) -> CheckResult
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let coords = sys.coordinates();
    for (i, f) in sys.friction().iter().enumerate() {
        let Some(f) = f else { continue };
        f.validate()
            .map_err(|e| format!("friction on q[{i}] = `{}`: {e}", coords[i].name))?;
        if shapeplan_core::FrictionUnits::of(coords[i].unit).is_none() {
            return Err(format!(
                "friction on q[{i}] = `{}`, measured in `{}`: friction is declared on \
                 coordinates in m or rad only (its units follow from the coordinate's)",
                coords[i].name, coords[i].unit
            ));
        }
    }
    Ok(())
}

/// Runs every check; `(name, outcome)` in a fixed order.
pub fn check_all<Sys, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
    s: &KitSettings,
) -> Vec<(&'static str, CheckResult)>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    vec![
        ("mass_matrix", check_mass_matrix(sys, s)),
        ("forward_dynamics", check_forward_dynamics(sys, s)),
        (
            "forward_dynamics_jacobian",
            check_forward_dynamics_jacobian(sys, s),
        ),
        ("position_independence", check_position_independence(sys, s)),
        ("against_lagrange", check_against_lagrange(sys, s)),
        ("theorem1", check_theorem1(sys, s)),
        ("unactuated_rows", check_unactuated_rows(sys, s)),
        ("gamma_fast_path", check_gamma_fast_path(sys, s)),
        ("gamma_jacobian", check_gamma_jacobian(sys, s)),
        ("world_position", check_world_position(sys, s)),
        ("structure", check_structure(sys)),
        ("lean_body", check_lean_body(sys)),
        ("friction", check_friction(sys)),
        ("appearance", check_appearance(sys)),
        ("k0_qs", check_k0_qs(sys)),
        ("theorem2", check_theorem2(sys, s)),
        ("energy", check_energy(sys, s)),
    ]
}

/// Panics with the failure text (for `#[test]` functions).
pub fn assert_ok(name: &str, outcome: CheckResult) {
    if let Err(e) = outcome {
        panic!("conformance check `{name}` failed: {e}");
    }
}

/// Expands to a module `conformance` with one `#[test]` per check, for the system built by
/// `$make` (an expression, evaluated in each test).
#[macro_export]
macro_rules! conformance_tests {
    ($make:expr) => {
        mod conformance {
            #[allow(unused_imports)]
            use super::*;
            fn settings() -> $crate::KitSettings {
                $crate::KitSettings::default()
            }
            #[test]
            fn mass_matrix_symmetric_positive_definite() {
                $crate::assert_ok(
                    "mass_matrix",
                    $crate::check_mass_matrix(&$make, &settings()),
                );
            }
            #[test]
            fn forward_dynamics_equals_the_engine_and_lagrange() {
                $crate::assert_ok(
                    "forward_dynamics",
                    $crate::check_forward_dynamics(&$make, &settings()),
                );
            }
            #[test]
            fn forward_dynamics_jacobian_equals_ad() {
                $crate::assert_ok(
                    "forward_dynamics_jacobian",
                    $crate::check_forward_dynamics_jacobian(&$make, &settings()),
                );
            }
            #[test]
            fn dynamics_independent_of_position() {
                $crate::assert_ok(
                    "position_independence",
                    $crate::check_position_independence(&$make, &settings()),
                );
            }
            #[test]
            fn engine_matches_energy_based_lagrangian() {
                $crate::assert_ok(
                    "against_lagrange",
                    $crate::check_against_lagrange(&$make, &settings()),
                );
            }
            #[test]
            fn theorem1_unactuated_rows_vanish_under_gamma() {
                $crate::assert_ok("theorem1", $crate::check_theorem1(&$make, &settings()));
            }
            #[test]
            fn unactuated_row_blocks_consistent() {
                $crate::assert_ok(
                    "unactuated_rows",
                    $crate::check_unactuated_rows(&$make, &settings()),
                );
            }
            #[test]
            fn gamma_equals_the_derived_one() {
                $crate::assert_ok(
                    "gamma_fast_path",
                    $crate::check_gamma_fast_path(&$make, &settings()),
                );
            }
            #[test]
            fn gamma_jacobian_equals_ad() {
                $crate::assert_ok(
                    "gamma_jacobian",
                    $crate::check_gamma_jacobian(&$make, &settings()),
                );
            }
            #[test]
            fn world_position_is_the_first_body() {
                $crate::assert_ok(
                    "world_position",
                    $crate::check_world_position(&$make, &settings()),
                );
            }
            #[test]
            fn coordinates_and_shape_sets_follow_the_partition() {
                $crate::assert_ok("structure", $crate::check_structure(&$make));
            }
            #[test]
            fn lean_body_is_the_massive_leaning_body() {
                $crate::assert_ok("lean_body", $crate::check_lean_body(&$make));
            }
            #[test]
            fn friction_declared_in_known_units() {
                $crate::assert_ok("friction", $crate::check_friction(&$make));
            }
            #[test]
            fn appearance_draws_every_body_on_the_floor() {
                $crate::assert_ok("appearance", $crate::check_appearance(&$make));
            }
            #[test]
            fn k0_qs_matches_finite_differences() {
                $crate::assert_ok("k0_qs", $crate::check_k0_qs(&$make));
            }
            #[test]
            fn theorem2_weighted_pseudo_inverse() {
                $crate::assert_ok("theorem2", $crate::check_theorem2(&$make, &settings()));
            }
            #[test]
            fn passive_energy_conserved() {
                $crate::assert_ok("energy", $crate::check_energy(&$make, &settings()));
            }
        }
    };
}
