//! The [`ShapeAcceleratedSystem`] trait: the paper's quantities for any system.

use crate::contributions::{self, Contributions};
use crate::coordinates::{self, Coordinate, ShapeSet};
use crate::engine::{self, Mechanism};
use crate::error::ModelError;
use crate::params::ParameterSet;
use crate::scalar::{Scalar, re};
use nalgebra::{Const, DMatrix, SMatrix, SVector, U1};
use num_dual::DualVec;

/// The unactuated rows of the equations of motion (Eq. 6) at `(q_s, q̇_s)`:
/// `M_sux q̈_x + M_sus q̈_s + c_su + G_su = 0`.
#[derive(Clone, Copy, Debug)]
pub struct UnactuatedRows<S, const NX: usize, const NS: usize> {
    /// `M_sux` (n_x × n_x), invertible near the origin for shape-accelerated systems (Eq. 8).
    pub m_sux: SMatrix<S, NX, NX>,
    /// `[M_susa  M_susu]` (n_x × n_s): columns follow `q_s = [q_sa, q_su]`.
    pub m_sus: SMatrix<S, NX, NS>,
    /// Velocity terms `C_susa q̇_sa + C_susu q̇_su`.
    pub c_su: SVector<S, NX>,
    /// Gravity terms `G_su`.
    pub g_su: SVector<S, NX>,
}

/// `q = [0, q_s]`: the shape with the position variables at zero (the dynamics do not depend
/// on `q_x`, Sec. III-B).
#[inline]
pub fn lift<S: Scalar, const NX: usize, const NS: usize, const N: usize>(
    qs: &SVector<S, NS>,
) -> SVector<S, N> {
    join::<S, NX, NS, N>(&SVector::zeros(), qs)
}

/// Builds `q = [q_x, q_s]`.
#[inline]
pub fn join<S: Scalar, const NX: usize, const NS: usize, const N: usize>(
    qx: &SVector<S, NX>,
    qs: &SVector<S, NS>,
) -> SVector<S, N> {
    const { assert!(NX + NS == N, "n_x + n_s must equal n") };
    SVector::from_fn(|i, _| if i < NX { qx[i] } else { qs[i - NX] })
}

/// Γ (Eq. 9) derived from the body descriptions: `−M_sux⁻¹ (M_sus q̈_s + c_su + G_su)` at
/// `q = [0, q_s]`, with only the `q_x` and `q_su` Jacobian directions computed.
pub fn derived_gamma<Sys, S, const NX: usize, const NS: usize, const N: usize>(
    sys: &Sys,
    qs: &SVector<S, NS>,
    qsd: &SVector<S, NS>,
    qsdd: &SVector<S, NS>,
) -> Result<SVector<S, NX>, ModelError>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N> + ?Sized,
    S: Scalar,
{
    // With q̈_x = 0 the unactuated rows are M_sus q̈_s + c_su + G_su; Eq. 9 solves for q̈_x.
    let (m_sux, r_su) = engine::unactuated_block::<Sys, S, NX, N>(
        sys,
        &lift::<S, NX, NS, N>(qs),
        &lift::<S, NX, NS, N>(qsd),
        &lift::<S, NX, NS, N>(qsdd),
    );
    engine::solve(&m_sux, &(-r_su)).ok_or_else(|| singular(qs))
}

/// The error for a singular `M_sux` at `qs`.
pub fn singular<S: Scalar, const NS: usize>(qs: &SVector<S, NS>) -> ModelError {
    ModelError::SingularMsux {
        at: qs.iter().map(|x| re(*x)).collect(),
    }
}

/// A shape-accelerated balancing system (Sec. III-B) with `n_x = NX` position variables,
/// `n_s = NS` shape variables and `n = N = NX + NS` coordinates ordered `q = [q_x, q_sa, q_su]`,
/// with `n_su = n_x`. Systems are `Sync` (they are parameter sets), so the planner may split
/// its samples across threads.
///
/// Implementors describe their bodies once ([`Mechanism`]); every quantity of the paper is
/// derived from that description by the provided methods. All physics methods are generic
/// over the [`Scalar`], so they run on `f64` and give exact derivatives on dual numbers.
pub trait ShapeAcceleratedSystem<const NX: usize, const NS: usize, const N: usize>:
    Mechanism<N> + Sync
{
    /// The system's parameter set.
    type Params: ParameterSet;

    /// `(name, unit)` of each coordinate in the order of `q = [q_x, q_sa, q_su]`, e.g.
    /// `[("theta", "rad"), ("phi", "rad")]`. Roles follow from the position ([`Self::coordinates`]).
    const COORDINATES: [(&'static str, &'static str); N];

    /// Machine name, e.g. `ballbot-arms`: [`ParameterSet::SYSTEM`] of [`Self::Params`], so it is
    /// written once.
    fn name(&self) -> &'static str {
        <Self::Params as ParameterSet>::SYSTEM
    }

    /// The coordinates in the order of `q`: [`Self::COORDINATES`] with the role each index has in
    /// `q = [q_x (n_x), q_sa (n_s − n_x), q_su (n_x)]` ([`coordinates::with_roles`]).
    fn coordinates(&self) -> [Coordinate; N] {
        coordinates::with_roles::<NX, N>(Self::COORDINATES)
    }

    /// The shape sets; together they cover every shape variable once, and a set is actuated
    /// exactly when its indices are in `q_sa` (both checked by the conformance kit). Default:
    /// the one unactuated set `body` over `q_su` ([`coordinates::body_set`]), which is all of
    /// `q_s` when there are no actuated shapes; systems with actuated shapes (arms) override it.
    fn shape_sets(&self) -> &'static [ShapeSet] {
        coordinates::body_set::<NX, NS>()
    }

    /// The actuated shapes (indices into `q_s`, each below `n_s − n_x`) that are **arms**:
    /// each tracks its planned angle with its own computed-torque controller, carries its
    /// share of the compensation through the slower arm loop, and is locked in the balancing
    /// design (docs/simulation.md, "Controller design"). Every other actuated shape (a hip, a
    /// torso: a link that matters to balance) is part of the balancing design, its torque an
    /// input of the same LQR as the ball's or wheels'. Default: none (a system without arms).
    fn arm_shapes(&self) -> &'static [usize] {
        &[]
    }

    /// The parameters in use.
    fn params(&self) -> &Self::Params;

    /// The system with `params` (validated): how generic code builds a variant of a system,
    /// e.g. the simulator's plant with mismatched parameters.
    fn from_params(params: Self::Params) -> Result<Self, ModelError>
    where
        Self: Sized;

    /// Index, in the order [`Mechanism::for_each_body`] visits them, of the body whose lean the
    /// unactuated shapes `q_su` measure (the ballbot's body, the cart-pole's pole). External
    /// pushes act at its centre of mass. Default 1 (the body after the ground reference). The
    /// conformance kit checks that it exists, has mass, and is a rigid body that turns with
    /// every `q_su` and with no `q_x`; its parameters are the ones marked
    /// [`ParamKind::BodyMass`](crate::ParamKind), `BodyComHeight` and `BodyInertia`.
    fn lean_body(&self) -> usize {
        1
    }

    /// Friction the real robot has, per coordinate in the order of `q` (`None`: none there),
    /// in that coordinate's units ([`FrictionUnits::of`](crate::FrictionUnits::of): N and
    /// N·s/m on a length, N·m and N·m·s/rad on an angle), acting as a generalised force on
    /// that coordinate. The simulator's plant applies it when friction is on; the planner and
    /// the controllers never see it. Default: none. The ballbots declare the CMU ballbot's
    /// ball-drive friction on `θ`; values and sources of every system are in docs/model.md.
    /// The conformance kit checks each declared entry (valid values, a coordinate in m or rad).
    fn friction(&self) -> [Option<crate::Friction>; N] {
        [None; N]
    }

    /// How the system looks (visual geometry for viewers such as `shapeplan animate`): simple
    /// shapes on its bodies and the floor's height. Default: derived from the body description
    /// ([`derive_appearance`](crate::visual::derive_appearance)): a ball is a sphere, a cart a
    /// box, a wheel a cylinder, every other body with mass a rod through its pivot and centre of
    /// mass. The conformance kit checks it (every body with mass drawn, sizes finite and > 0,
    /// the ground reference on the floor).
    fn appearance(&self) -> crate::visual::Appearance {
        crate::visual::derive_appearance(self)
    }

    /// World-frame position (m) of the robot's ground reference at `(q_x, q_s)`: the ball's
    /// contact point for a ballbot (`x_w = r_w(θx + φy)`, `y_w = r_w(θy − φx)`, Fig. 3), the
    /// cart for a cart-pole. Default: `q_x` itself. Must be linear in `(q_x, q_s)` and equal the
    /// horizontal position of the first body visited (checked by the conformance kit).
    fn world_position(&self, qx: &SVector<f64, NX>, qs: &SVector<f64, NS>) -> SVector<f64, NX> {
        let _ = qs;
        *qx
    }

    /// The `q_x` that puts the robot at world position `p` with `q_s = 0`, the inverse of
    /// [`Self::world_position`] at rest (ballbots: `θ = x_w / r_w`). Default: `p`. Linear, so it
    /// also maps derivatives of a desired world trajectory to `q_x` derivatives (exact at rest,
    /// where `φ = 0`).
    fn position_at_rest(&self, p: &SVector<f64, NX>) -> SVector<f64, NX> {
        *p
    }

    /// `M(q)` and the bias `C(q, q̇) q̇ + G(q)` of Eq. 2 (`M q̈ + C q̇ + G = B u`): what forward
    /// dynamics needs, in one call.
    ///
    /// The default is the AD engine ([`engine::mass_and_residual`] at `q̈ = 0`: one time-jet
    /// pass and one Jacobian pass of the body description). A system may override it with
    /// closed-form equations of motion (every system here has them: generated by sympy from
    /// the same body description, `src/eom.rs`), generic over the scalar so that derivatives still
    /// come from AD; it should then override [`Self::mass_matrix`] and [`Self::residual`] with
    /// the same closed form. The conformance kit checks all three against the engine and
    /// against its independent Lagrangian derivation.
    fn mass_and_bias<S: Scalar>(
        &self,
        q: &SVector<S, N>,
        qd: &SVector<S, N>,
    ) -> (SMatrix<S, N, N>, SVector<S, N>) {
        engine::mass_and_residual(self, q, qd, &SVector::zeros())
    }

    /// Forward dynamics, Eq. 2 solved for `q̈`: `q̈ = M(q)⁻¹ (τ − C(q, q̇) q̇ − G(q))`, with `τ`
    /// the generalised force on every coordinate: the inputs `B u` (on `q_x` and `q_sa`, see
    /// [`Self::actuation_map`]) plus whatever else acts (friction, pushes). `M` and the bias
    /// come from [`Self::mass_and_bias`] (so a system's closed form where it has one, AD
    /// otherwise); `M` is factored by [`Cholesky`](crate::dynamics::Cholesky). Fixed-size, no
    /// allocation; generic over the scalar. An error ([`ModelError::SingularMass`]) when `M` is
    /// not positive definite or a force or `q̈` is not finite: the state left the model's
    /// domain. Used by the simulator's plant, the collocation baseline and the conformance kit.
    fn forward_dynamics<S: Scalar>(
        &self,
        q: &SVector<S, N>,
        qd: &SVector<S, N>,
        tau: &SVector<S, N>,
    ) -> Result<SVector<S, N>, ModelError> {
        let (m, b) = self.mass_and_bias(q, qd);
        crate::dynamics::solve_forward(q, &m, &b, tau)
    }

    /// [`Self::forward_dynamics`] on `f64` with its exact Jacobians `∂q̈/∂q`, `∂q̈/∂q̇` and the
    /// factored `M` (`∂q̈/∂τ = M⁻¹`): the collocation baseline's per-point linearisation. The
    /// default ([`dynamics::linearized`](crate::dynamics::linearized)) differentiates
    /// [`Self::residual`] by two forward-mode passes (the implicit-function identity), so a
    /// system's closed-form residual gives the derivatives too.
    fn forward_dynamics_linearized(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        tau: &SVector<f64, N>,
    ) -> Result<crate::dynamics::Linearized<N>, ModelError> {
        crate::dynamics::linearized(self, q, qd, tau)
    }

    /// Mass/inertia matrix `M(q)` (Eqs. 2, 3). Depends on `q_s` only.
    fn mass_matrix<S: Scalar>(&self, q: &SVector<S, N>) -> SMatrix<S, N, N> {
        engine::mass_matrix(self, q)
    }

    /// Velocity terms `C(q, q̇) q̇` (Eq. 4).
    fn coriolis<S: Scalar>(&self, q: &SVector<S, N>, qd: &SVector<S, N>) -> SVector<S, N> {
        let z = SVector::zeros();
        engine::residual(self, q, qd, &z) - engine::residual(self, q, &z, &z)
    }

    /// Gravity terms `G(q)` (Eq. 5).
    fn gravity_forces<S: Scalar>(&self, q: &SVector<S, N>) -> SVector<S, N> {
        let z = SVector::zeros();
        engine::residual(self, q, &z, &z)
    }

    /// Left-hand side of Eq. 2: `M q̈ + C q̇ + G`, equal to the generalised forces `B τ`.
    fn residual<S: Scalar>(
        &self,
        q: &SVector<S, N>,
        qd: &SVector<S, N>,
        qdd: &SVector<S, N>,
    ) -> SVector<S, N> {
        engine::residual(self, q, qd, qdd)
    }

    /// Actuation map `B` (n × (n − n_x)), `Mq̈ + Cq̇ + G = B u`: inputs act one-to-one on
    /// `q_x` and `q_sa` (Eq. 2; for the ballbot, Sec. III-C: the ball torques act on θ only,
    /// which is what its choice of θ achieves) and not at all on `q_su`.
    fn actuation_map(&self) -> DMatrix<f64> {
        DMatrix::from_fn(N, N - NX, |r, c| if r == c { 1.0 } else { 0.0 })
    }

    /// The unactuated rows (Eq. 6) at `q = [0, q_s]`, `q̇ = [0, q̇_s]`.
    fn unactuated_rows<S: Scalar>(
        &self,
        qs: &SVector<S, NS>,
        qsd: &SVector<S, NS>,
    ) -> UnactuatedRows<S, NX, NS> {
        let q = lift::<S, NX, NS, N>(qs);
        let qd = lift::<S, NX, NS, N>(qsd);
        let zn = SVector::zeros();
        let (m, h) = engine::mass_and_residual(self, &q, &qd, &zn);
        let g = engine::residual(self, &q, &zn, &zn);
        let su = N - NX;
        UnactuatedRows {
            m_sux: m.fixed_view::<NX, NX>(su, 0).into_owned(),
            m_sus: m.fixed_view::<NX, NS>(su, NX).into_owned(),
            c_su: (h - g).fixed_rows::<NX>(su).into_owned(),
            g_su: g.fixed_rows::<NX>(su).into_owned(),
        }
    }

    /// Γ(q_s, q̇_s, q̈_s) of Eq. 9: the position acceleration `q̈_x` for which the unactuated
    /// rows (Eq. 6) vanish.
    ///
    /// The default is [`derived_gamma`], from the body descriptions by AD. A system may override
    /// it with a closed form as a fast path (generic over the scalar, so derivatives still come
    /// from AD); the conformance kit then checks it against [`derived_gamma`].
    fn gamma<S: Scalar>(
        &self,
        qs: &SVector<S, NS>,
        qsd: &SVector<S, NS>,
        qsdd: &SVector<S, NS>,
    ) -> Result<SVector<S, NX>, ModelError> {
        derived_gamma(self, qs, qsd, qsdd)
    }

    /// Γ (Eq. 9) at `x = [q_s, q̇_s, q̈_s]` and its directional derivatives: `out[i]` becomes
    /// `∂Γ/∂x · directions[i]` for each `directions[i] = [δq_s, δq̇_s, δq̈_s]` (`out` as long
    /// as `directions`). This is the planner's Jacobian pass (Algorithm 1, once per sample and
    /// Levenberg–Marquardt iteration, one direction per active gain entry), on `f64` only.
    ///
    /// The default, [`gamma_directional_ad`](crate::gamma_directional_ad), runs one `Dual64`
    /// pass of [`Self::gamma`] per direction (exact, forward-mode AD; with no direction, one
    /// `f64` pass). A system with a closed-form Γ may override it with a closed-form
    /// [`GammaJacobian`](crate::GammaJacobian) computed once per call and applied to every
    /// direction ([`GammaJacobian::along_each`](crate::GammaJacobian::along_each)), as
    /// ballbot-arms does; the conformance kit checks any override against AD of
    /// [`derived_gamma`], value and every column.
    fn gamma_directional(
        &self,
        x: &[SVector<f64, NS>; 3],
        directions: &[[SVector<f64, NS>; 3]],
        out: &mut [SVector<f64, NX>],
    ) -> Result<SVector<f64, NX>, ModelError> {
        crate::jacobian::gamma_directional_ad(self, x, directions, out)
    }

    /// Γ'(q_s) = −M_sux⁻¹ G_su of Eq. 15: the acceleration a constant shape holds.
    fn gamma_static<S: Scalar>(&self, qs: &SVector<S, NS>) -> Result<SVector<S, NX>, ModelError> {
        let z = SVector::zeros();
        self.gamma(qs, &z, &z)
    }

    /// K⁰_qs of Eq. 16: the exact Jacobian of Γ' at `q_s = 0`, by forward-mode automatic
    /// differentiation.
    fn k0_qs(&self) -> Result<SMatrix<f64, NX, NS>, ModelError> {
        let qs: SVector<DualVec<f64, f64, Const<NS>>, NS> =
            SVector::from_fn(|i, _| DualVec::<f64, f64, Const<NS>>::from_re(0.0).derivative(i));
        let g = self.gamma_static(&qs)?;
        Ok(SMatrix::from_fn(|r, c| {
            g[r].eps.unwrap_generic(Const::<NS>, U1)[c]
        }))
    }

    /// The weight matrix `W` of Eqs. 25–30 built from contribution ratios (see
    /// [`contributions::weight_matrix`]).
    fn weight_matrix(&self, c: &Contributions) -> Result<SMatrix<f64, NS, NS>, ModelError> {
        let k0 = self.k0_qs()?;
        let w = contributions::weight_matrix(
            &DMatrix::from_column_slice(NX, NS, k0.as_slice()),
            self.shape_sets(),
            c,
        )?;
        Ok(SMatrix::from_column_slice(w.as_slice()))
    }

    /// K⁰_qx: Eq. 19 (`(K⁰_qs)⁻¹`) when `n_s = n_x`, else the weighted pseudo-inverse
    /// `W (K⁰_qs W)^#` of Eq. 24 with `W` from the contribution ratios.
    fn k0_qx(&self, c: &Contributions) -> Result<SMatrix<f64, NS, NX>, ModelError> {
        let k0 = self.k0_qs()?;
        let k0d = DMatrix::from_column_slice(NX, NS, k0.as_slice());
        let w = contributions::weight_matrix(&k0d, self.shape_sets(), c)?;
        let k = contributions::weighted_pseudo_inverse(&k0d, &w)?;
        Ok(SMatrix::from_column_slice(k.as_slice()))
    }
}
