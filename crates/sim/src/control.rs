//! The control architecture of Fig. 4: an outer-loop PD position controller producing
//! compensation shapes `q_s^c` (Eq. 36: `q_s^d = q_s^p + q_s^c`), a balancing controller that
//! tracks the desired body angles by commanding the ball torque, and computed-torque + PID
//! controllers on the arms.
//!
//! ## Gains from the model
//!
//! The balancing and outer-loop gains come from one discrete LQR on the model linearised at
//! the upright rest state, restricted to the ball and body coordinates `[θ, φ]` (arms locked;
//! an actuated shape that is not an arm, a hip or a torso, is in the design with its torque:
//! [`balance_shapes`]): `M_r q̈_r + (∂G_r/∂q_r) q_r = [I; 0] τ_θ`, discretised by zero-order hold at the control
//! period, Bryson weights ([`LqrWeights`]). The LQR law on the deviation from the plan,
//! `τ_θ = τ_θ^p − K_θ e_θ − K_θ̇ ė_θ − K_φ (φ − φ^p) − K_φ̇ (φ̇ − φ̇^p)`, is *exactly* Fig. 4's
//! cascade once written as
//!
//! ```text
//! φ^c = −K_φ⁻¹ (K_θ e_θ + K_θ̇ ė_θ)              (outer-loop PD on the position error)
//! τ_θ = τ_θ^p − K_φ (φ − (φ^p + φ^c)) − K_φ̇ (φ̇ − φ̇^p)   (balancing controller)
//! ```
//!
//! so the cascade inherits the LQR's stability margin on the linear model while keeping the
//! paper's structure (and the compensation is an explicit, saturable, reported signal). For the
//! ballbot the linearisation decouples into the two vertical planes (`θx, φy` and `θy, φx`), so
//! the gain matrices are block-diagonal: one controller per plane. The compensation acceleration
//! `K⁰_qs,φ φ^c` is shared among the shape sets by the plan's contribution ratios through
//! `K⁰_qx` (Eq. 24), so an arms-only plan is compensated by the arms; body-only gives back
//! `φ^c` itself.
//!
//! The arm controllers use the computed-torque method: `τ_α = [M(q) q̈* + C q̇ + G]_α` with
//! `q̈*_α = α̈^p + K_p e + K_d ė + K_i ∫e` (and the planned accelerations for the other
//! coordinates); the PID gains place the error dynamics' three poles at `−ω_a`
//! (`K_d = 3ω_a, K_p = 3ω_a², K_i = ω_a³`).

use crate::SimError;
use crate::plant::{finite, nonneg, positive};
use nalgebra::{DMatrix, SMatrix, SVector};
use num_dual::Dual64;
use shapeplan_core::{Contributions, ShapeAcceleratedSystem};

/// Bryson's-rule weights of the balancing LQR: each state or input is weighted by the inverse
/// square of its largest acceptable excursion. Defaults in the field docs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LqrWeights {
    /// Position error, m. Default 0.05.
    pub position_m: f64,
    /// Body lean error, degrees. Default 1.
    pub lean_deg: f64,
    /// Speed error, m/s. Default 0.5.
    pub speed_m_s: f64,
    /// Lean rate error, deg/s. Default 10.
    pub lean_rate_deg_s: f64,
    /// Ball torque, N·m. Default 20.
    pub torque_nm: f64,
}

impl Default for LqrWeights {
    fn default() -> Self {
        Self {
            position_m: 0.05,
            lean_deg: 1.0,
            speed_m_s: 0.5,
            lean_rate_deg_s: 10.0,
            torque_nm: 20.0,
        }
    }
}

/// Saturation of the compensation shapes `q_s^c`, per kind of shape set, degrees.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CompensationLimits {
    /// Body (unactuated set) compensation limit, degrees. Default 10, the planner's body
    /// linear-region bound (beyond it `K⁰` no longer describes the dynamics).
    pub body_deg: f64,
    /// Arm (actuated set) compensation limit, degrees. Default 20.
    pub arm_deg: f64,
}

impl Default for CompensationLimits {
    fn default() -> Self {
        Self {
            body_deg: 10.0,
            arm_deg: 20.0,
        }
    }
}

/// The default control rate, Hz: 500. Where the designed loops are unstable at it, a run takes
/// the lowest stable rate instead ([`crate::stability::resolve_rate`]).
pub const DEFAULT_CONTROL_HZ: f64 = 500.0;

/// Controller settings. Plain struct with documented defaults; [`ControlSettings::validate`]
/// runs before a simulation.
#[derive(Clone, Debug, PartialEq)]
pub struct ControlSettings {
    /// Control rate, Hz. Default [`DEFAULT_CONTROL_HZ`]. A rate other than the default at
    /// which the designed loops are unstable is refused ([`SimError::Unstable`]); the default
    /// is replaced by the lowest stable rate the model needs
    /// ([`crate::stability::resolve_rate`]).
    pub control_hz: f64,
    /// LQR weights of the balancing/outer-loop design.
    pub weights: LqrWeights,
    /// Arm error-dynamics bandwidth `ω_a`, rad/s. Default 20.
    pub arm_bandwidth: f64,
    /// Bandwidth `ω_o` of the outer position loop's share carried by the arms, rad/s (critically
    /// damped PD on the position error, `a_c = −ω_o² e − 2ω_o ė`). Default 1. Arm accelerations
    /// push the ball the opposite way before the displaced arm mass pulls it the right way (the
    /// `M_sus q̈_s` term of Eq. 9, a non-minimum-phase zero), so the arms' loop must stay well
    /// below the body LQR's bandwidth: with the LQR gains the arms chatter at their limits.
    pub arm_outer_bandwidth: f64,
    /// Cut-off of the first-order low-pass on the arms' compensation, rad/s. Default 2. The
    /// arm motion moves the ball at once, the wrong way (the non-minimum-phase coupling above):
    /// without the filter the loop arm → ball velocity → derivative term → arm has a gain above
    /// one at high frequency and diverges within 0.1 s (measured; docs/simulation.md).
    pub arm_filter: f64,
    /// Compensation saturation.
    pub limits: CompensationLimits,
    /// Outer-loop position feedback on (Fig. 4). Off replays the plan open loop (the shape
    /// controllers still track `q_s^p`). Default true.
    pub outer_loop: bool,
    /// With [`Self::outer_loop`]: the arms' share of the outer loop on (the arms compensate
    /// their share of the position error, [`Self::arm_outer_bandwidth`]). Off: the arms track
    /// their plan only and the body's share stays. Default true; replanning turns it off
    /// unless [`crate::Replan::arm_outer_loop`] (docs/replanning.md, "The arms under
    /// replanning").
    pub arm_outer_loop: bool,
    /// Contribution ratios used to share the compensation among shape sets (normally the
    /// plan's). Default body = 1.
    pub contributions: Contributions,
}

impl Default for ControlSettings {
    fn default() -> Self {
        Self {
            control_hz: DEFAULT_CONTROL_HZ,
            weights: LqrWeights::default(),
            arm_bandwidth: 20.0,
            arm_outer_bandwidth: 1.0,
            arm_filter: 2.0,
            limits: CompensationLimits::default(),
            outer_loop: true,
            arm_outer_loop: true,
            contributions: Contributions::body_only(),
        }
    }
}

impl ControlSettings {
    /// Checks the settings.
    pub fn validate(&self) -> Result<(), SimError> {
        positive("control_hz", self.control_hz)?;
        let w = &self.weights;
        positive("weights.position_m", w.position_m)?;
        positive("weights.lean_deg", w.lean_deg)?;
        positive("weights.speed_m_s", w.speed_m_s)?;
        positive("weights.lean_rate_deg_s", w.lean_rate_deg_s)?;
        positive("weights.torque_nm", w.torque_nm)?;
        positive("arm_bandwidth", self.arm_bandwidth)?;
        positive("arm_outer_bandwidth", self.arm_outer_bandwidth)?;
        positive("arm_filter", self.arm_filter)?;
        nonneg("limits.body_deg", self.limits.body_deg)?;
        nonneg("limits.arm_deg", self.limits.arm_deg)?;
        finite("limits.body_deg", self.limits.body_deg)?;
        finite("limits.arm_deg", self.limits.arm_deg)
    }
}

/// The balancing LQR gain split by state block, `u = −K x` with `u = [τ_x, τ_b]` the inputs on
/// the positions and on the actuated shapes in the balancing design (a hip, a torso:
/// [`balance_shapes`]; none on the ballbots), and `x = [q_x, q_l, q̇_x, q̇_l]` (deviations from
/// the plan) with `q_l = [q_b, q_su]` the shapes of the design. Without such shapes `u = τ_x`,
/// `q_l = φ`, and the blocks are `n_x × n_x`.
#[derive(Clone, Debug, PartialEq)]
pub struct BalanceGains {
    /// On the position error `e_θ` (inputs × `n_x`).
    pub k_theta: DMatrix<f64>,
    /// On the shape error `q_l − q_l^d` (inputs × shapes of the design, square).
    pub k_phi: DMatrix<f64>,
    /// On the position-rate error `ė_θ`.
    pub k_theta_dot: DMatrix<f64>,
    /// On the shape-rate error.
    pub k_phi_dot: DMatrix<f64>,
    /// Indices into `q_s` of the shapes of the design, `q_l = [q_b, q_su]`.
    pub shapes: Vec<usize>,
    /// Spectral radius of the discrete closed loop `A − B K` on the linear model (< 1).
    pub closed_loop_radius: f64,
}

/// Indices into `q_s` of the actuated shapes in the balancing design: those that are not arms
/// ([`ShapeAcceleratedSystem::arm_shapes`]). An arm index that is not an actuated shape is a
/// design error (the system's declaration is wrong).
pub fn balance_shapes<Sys, const NX: usize, const NS: usize, const N: usize>(
    model: &Sys,
) -> Result<Vec<usize>, SimError>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let arms = model.arm_shapes();
    if let Some(bad) = arms.iter().find(|&&i| i >= NS - NX) {
        return Err(SimError::Design {
            reason: format!(
                "arm shape {bad} is not an actuated shape (there are {})",
                NS - NX
            ),
        });
    }
    Ok((0..NS - NX).filter(|i| !arms.contains(i)).collect())
}

/// The model linearised at rest (`q = 0`, `q̇ = 0`), restricted to `q_r = [q_x, q_b, q_su]`
/// (the arms locked, [`balance_shapes`]): `(M_r, ∂G_r/∂q_r)`, both square. `∂G/∂q` is exact
/// (forward-mode AD).
pub fn linearise<Sys, const NX: usize, const NS: usize, const N: usize>(
    model: &Sys,
) -> Result<(DMatrix<f64>, DMatrix<f64>), SimError>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let b = balance_shapes::<Sys, NX, NS, N>(model)?;
    let idx: Vec<usize> = (0..NX)
        .chain(b.iter().map(|i| NX + i))
        .chain(N - NX..N)
        .collect();
    let (m, dg) = linear_model::<Sys, NX, NS, N>(model);
    let r = idx.len();
    Ok((
        DMatrix::from_fn(r, r, |a, b| m[(idx[a], idx[b])]),
        DMatrix::from_fn(r, r, |a, b| dg[(idx[a], idx[b])]),
    ))
}

/// `M(0)` and `∂G/∂q` at rest, every coordinate (`∂G/∂q` by forward-mode AD): the model
/// linearised at the upright rest state, `M q̈ + (∂G/∂q) q = τ` (`C q̇` is of second order).
pub fn linear_model<Sys, const NX: usize, const NS: usize, const N: usize>(
    model: &Sys,
) -> (DMatrix<f64>, DMatrix<f64>)
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let m = model.mass_matrix(&SVector::<f64, N>::zeros());
    let mut dg = DMatrix::zeros(N, N);
    for j in 0..N {
        let q = SVector::<Dual64, N>::from_fn(|i, _| {
            if i == j {
                Dual64::new(0.0, 1.0)
            } else {
                Dual64::from(0.0)
            }
        });
        let g = model.gravity_forces(&q);
        for i in 0..N {
            dg[(i, j)] = g[i].eps;
        }
    }
    (DMatrix::from_fn(N, N, |a, b| m[(a, b)]), dg)
}
/// Discrete-time LQR gain `K = (R + BᵀPB)⁻¹ BᵀPA` with `P` the stabilising solution of the
/// discrete algebraic Riccati equation, by the structure-preserving doubling algorithm
/// (quadratic convergence, no eigen-decomposition).
pub fn dlqr(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<(DMatrix<f64>, DMatrix<f64>), SimError> {
    let n = a.nrows();
    let fail = |why: &str| SimError::Design {
        reason: why.to_string(),
    };
    let r_inv = r
        .clone()
        .try_inverse()
        .ok_or_else(|| fail("R is singular"))?;
    let (mut ak, mut gk, mut hk) = (a.clone(), b * &r_inv * b.transpose(), q.clone());
    let eye = DMatrix::<f64>::identity(n, n);
    let mut converged = false;
    for _ in 0..100 {
        let w = (&eye + &gk * &hk)
            .lu()
            .try_inverse()
            .ok_or_else(|| fail("I + G H singular in the doubling iteration"))?;
        let a_next = &ak * &w * &ak;
        let g_next = &gk + &ak * &w * &gk * ak.transpose();
        let h_next = &hk + ak.transpose() * &hk * &w * &ak;
        let change = (&h_next - &hk).norm();
        let size = h_next.norm();
        (ak, gk, hk) = (a_next, g_next, h_next);
        if change <= 1e-13 * size {
            converged = true;
            break;
        }
    }
    if !converged || !hk.iter().all(|x| x.is_finite()) {
        return Err(fail("the Riccati doubling iteration did not converge"));
    }
    let p = (&hk + hk.transpose()) * 0.5;
    let k = (r + b.transpose() * &p * b)
        .lu()
        .solve(&(b.transpose() * &p * a))
        .ok_or_else(|| fail("R + BᵀPB singular"))?;
    Ok((k, p))
}

/// Designs the balancing/outer-loop gains from the model (see the module doc).
pub fn design_balance<Sys, const NX: usize, const NS: usize, const N: usize>(
    model: &Sys,
    control_dt: f64,
    w: &LqrWeights,
) -> Result<BalanceGains, SimError>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    let shapes: Vec<usize> = balance_shapes::<Sys, NX, NS, N>(model)?
        .into_iter()
        .chain(NS - NX..NS)
        .collect();
    let (m, dg) = linearise::<Sys, NX, NS, N>(model)?;
    // Reduced coordinates [q_x, q_b, q_su]; the inputs act on the first `nu` of them.
    let r2 = m.nrows();
    let nl = r2 - NX;
    let nu = nl;
    let m_inv = m.clone().try_inverse().ok_or_else(|| SimError::Design {
        reason: "reduced mass matrix singular".into(),
    })?;
    // Continuous model, x = [q_r, q̇_r], augmented with the input for the ZOH exponential.
    let n = 2 * r2;
    let mut aug = DMatrix::<f64>::zeros(n + nu, n + nu);
    let minv_dg = &m_inv * &dg;
    for i in 0..r2 {
        aug[(i, r2 + i)] = 1.0;
        for j in 0..r2 {
            aug[(r2 + i, j)] = -minv_dg[(i, j)];
        }
        for u in 0..nu {
            aug[(r2 + i, n + u)] = m_inv[(i, u)];
        }
    }
    let e = (aug * control_dt).exp();
    let ad = e.view((0, 0), (n, n)).into_owned();
    let bd = e.view((0, n), (n, nu)).into_owned();
    // Bryson weights; θ is scaled to metres through position_at_rest (rad per metre). The
    // actuated shapes of the design (a hip) are weighted as the lean is, their torques as the
    // ball's.
    let per_m = model.position_at_rest(&SVector::repeat(1.0));
    let mut qd = DMatrix::<f64>::zeros(n, n);
    for i in 0..NX {
        qd[(i, i)] = (w.position_m * per_m[i]).powi(-2);
        qd[(r2 + i, r2 + i)] = (w.speed_m_s * per_m[i]).powi(-2);
    }
    for i in NX..r2 {
        qd[(i, i)] = w.lean_deg.to_radians().powi(-2);
        qd[(r2 + i, r2 + i)] = w.lean_rate_deg_s.to_radians().powi(-2);
    }
    let rd = DMatrix::<f64>::identity(nu, nu) * w.torque_nm.powi(-2);
    let (k, _) = dlqr(&ad, &bd, &qd, &rd)?;
    let cl = &ad - &bd * &k;
    let radius = cl
        .complex_eigenvalues()
        .iter()
        .fold(0.0_f64, |m, z| m.max(z.norm()));
    let block = |c: usize, w: usize| k.view((0, c), (nu, w)).into_owned();
    Ok(BalanceGains {
        k_theta: block(0, NX),
        k_phi: block(NX, nl),
        k_theta_dot: block(r2, NX),
        k_phi_dot: block(r2 + NX, nl),
        shapes,
        closed_loop_radius: radius,
    })
}

/// The planned (reference) state at one instant: `q^p, q̇^p, q̈^p` for every coordinate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RefState<const N: usize> {
    /// Planned configuration.
    pub q: SVector<f64, N>,
    /// Planned velocity.
    pub qd: SVector<f64, N>,
    /// Planned acceleration.
    pub qdd: SVector<f64, N>,
}

/// One control tick's output.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Command<const NS: usize, const N: usize> {
    /// Generalised input force on every coordinate (zero on the unactuated ones): `B u`.
    pub tau: SVector<f64, N>,
    /// The outer loop's compensation shapes before saturation.
    pub qs_c_raw: SVector<f64, NS>,
    /// The compensation shapes applied (saturated), `q_s^c`.
    pub qs_c: SVector<f64, NS>,
    /// Desired shapes `q_s^d = q_s^p + q_s^c` (Eq. 36).
    pub qs_d: SVector<f64, NS>,
    /// Whether any compensation shape was clipped this tick.
    pub saturated: bool,
}

/// The controllers of Fig. 4, on a model (the controller's, possibly mismatched from the plant).
pub struct Controller<'a, Sys, const NX: usize, const NS: usize, const N: usize> {
    model: &'a Sys,
    gains: BalanceGains,
    /// The LQR's shape blocks laid out on `[q_x, q_sa]` (rows, the inputs) × `q_s` (columns),
    /// zero outside the design (arm rows and columns).
    k_shape: SMatrix<f64, NS, NS>,
    k_shape_dot: SMatrix<f64, NS, NS>,
    /// Whether shape `i` of `q_s` is an arm (its own computed-torque controller).
    arm: [bool; NS],
    comp_theta: SMatrix<f64, NS, NX>,
    comp_theta_dot: SMatrix<f64, NS, NX>,
    limits: SVector<f64, NS>,
    arm_pid: (f64, f64, f64),
    integral: SVector<f64, NS>,
    arm_body: (SMatrix<f64, NS, NX>, SMatrix<f64, NS, NX>),
    arm_filtered: SVector<f64, NS>,
    arm_alpha: f64,
    dt: f64,
    outer_loop: bool,
}

impl<'a, Sys, const NX: usize, const NS: usize, const N: usize> Controller<'a, Sys, NX, NS, N>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    /// Designs the controllers for `model` (validating the settings).
    pub fn new(model: &'a Sys, s: &ControlSettings) -> Result<Self, SimError> {
        s.validate()?;
        let dt = 1.0 / s.control_hz;
        let gains = design_balance::<Sys, NX, NS, N>(model, dt, &s.weights)?;
        let singular = || SimError::Design {
            reason: "K_phi is singular: the lean does not enter the balancing law".into(),
        };
        let k0 = model.k0_qs()?;
        let k0_body = SMatrix::<f64, NX, NX>::from_fn(|r, c| k0[(r, NS - NX + c)]);
        let k0_qx = model.k0_qx(&s.contributions)?;
        let arm_shapes = model.arm_shapes();
        let arm: [bool; NS] = std::array::from_fn(|i| arm_shapes.contains(&i));
        let lean = |i: usize| i >= NS - NX;
        // The lean's share of the compensation comes from the LQR (exactly the LQR law for a
        // body-only plan); the arms' share from the slower critically damped PD.
        let body_rows =
            SMatrix::<f64, NS, NX>::from_fn(|r, c| if lean(r) { k0_qx[(r, c)] } else { 0.0 });
        let arm_rows = SMatrix::<f64, NS, NX>::from_fn(|r, c| {
            if arm[r] && s.arm_outer_loop {
                k0_qx[(r, c)]
            } else {
                0.0
            }
        });
        let share = body_rows * k0_body;
        let (comp_theta, comp_theta_dot) = if gains.shapes.len() == NX {
            // The lean alone in the design (every actuated shape an arm): Fig. 4's cascade.
            let k_phi = SMatrix::<f64, NX, NX>::from_fn(|r, c| gains.k_phi[(r, c)]);
            let k_phi_inv = k_phi.try_inverse().ok_or_else(singular)?;
            let k_theta = SMatrix::<f64, NX, NX>::from_fn(|r, c| gains.k_theta[(r, c)]);
            let k_theta_dot = SMatrix::<f64, NX, NX>::from_fn(|r, c| gains.k_theta_dot[(r, c)]);
            (
                -share * k_phi_inv * k_theta,
                -share * k_phi_inv * k_theta_dot,
            )
        } else {
            // A hip or torso in the design: the same rewriting with the square shape block,
            // `q_l^c = −K_l⁻¹ (K_θ e + K_θ̇ ė)`; the hip takes the LQR's own share, the lean
            // the share the contributions leave it (all of it when the arms take none).
            let k_l_inv = gains.k_phi.clone().try_inverse().ok_or_else(singular)?;
            let nl = gains.shapes.len();
            let mut d = DMatrix::<f64>::zeros(NS, nl);
            for (p, &i) in gains.shapes.iter().enumerate() {
                if lean(i) {
                    for (q, &j) in gains.shapes.iter().enumerate() {
                        if lean(j) {
                            d[(i, q)] = share[(i, j - (NS - NX))];
                        }
                    }
                } else {
                    d[(i, p)] = 1.0;
                }
            }
            let to_s = |m: DMatrix<f64>| SMatrix::<f64, NS, NX>::from_fn(|r, c| m[(r, c)]);
            (
                to_s(-(&d * &k_l_inv) * &gains.k_theta),
                to_s(-(&d * &k_l_inv) * &gains.k_theta_dot),
            )
        };
        let mut k_shape = SMatrix::<f64, NS, NS>::zeros();
        let mut k_shape_dot = SMatrix::<f64, NS, NS>::zeros();
        // Input rows: q_x, then the design's actuated shapes (at q index NX + i).
        let inputs: Vec<usize> = (0..NX)
            .chain(gains.shapes.iter().filter(|&&i| !lean(i)).map(|i| NX + i))
            .collect();
        for (a, &row) in inputs.iter().enumerate() {
            for (b, &col) in gains.shapes.iter().enumerate() {
                k_shape[(row, col)] = gains.k_phi[(a, b)];
                k_shape_dot[(row, col)] = gains.k_phi_dot[(a, b)];
            }
        }
        let wo = s.arm_outer_bandwidth;
        let limits = SVector::<f64, NS>::from_fn(|i, _| {
            if arm[i] {
                s.limits.arm_deg.to_radians()
            } else {
                s.limits.body_deg.to_radians()
            }
        });
        let w = s.arm_bandwidth;
        Ok(Self {
            model,
            comp_theta,
            comp_theta_dot,
            k_shape,
            k_shape_dot,
            arm,
            arm_body: (-arm_rows * (wo * wo), -arm_rows * (2.0 * wo)),
            arm_filtered: SVector::zeros(),
            arm_alpha: 1.0 - (-s.arm_filter * dt).exp(),
            gains,
            limits,
            arm_pid: (3.0 * w * w, 3.0 * w, w * w * w),
            integral: SVector::zeros(),
            dt,
            outer_loop: s.outer_loop,
        })
    }

    /// The balancing gains in use.
    pub fn gains(&self) -> &BalanceGains {
        &self.gains
    }

    /// Whether shape `i` of `q_s` is an arm (tracked by its own computed-torque controller).
    pub fn is_arm(&self, i: usize) -> bool {
        self.arm[i]
    }

    /// The controller's own state: the arms' error integrals and the arms' filtered
    /// compensation (both zero outside the arms).
    pub(crate) fn state(&self) -> (SVector<f64, NS>, SVector<f64, NS>) {
        (self.integral, self.arm_filtered)
    }

    /// Sets the controller's own state ([`Self::state`]).
    pub(crate) fn set_state(&mut self, integral: SVector<f64, NS>, filtered: SVector<f64, NS>) {
        self.integral = integral;
        self.arm_filtered = filtered;
    }

    /// The outer-loop PD gains `(C_θ, C_θ̇)` of the body share: `q_s^c = C_θ e_θ + C_θ̇ ė_θ`
    /// before saturation, and those of the arms' share (before its low-pass filter).
    #[allow(clippy::type_complexity)]
    pub fn outer_gains(
        &self,
    ) -> (
        (SMatrix<f64, NS, NX>, SMatrix<f64, NS, NX>),
        (SMatrix<f64, NS, NX>, SMatrix<f64, NS, NX>),
    ) {
        ((self.comp_theta, self.comp_theta_dot), self.arm_body)
    }

    /// One control tick from the measured state `(q, q̇)` and the plan's state `r`.
    pub fn update(
        &mut self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        r: &RefState<N>,
    ) -> Command<NS, N> {
        let e = SVector::<f64, NX>::from_fn(|i, _| q[i] - r.q[i]);
        let ed = SVector::<f64, NX>::from_fn(|i, _| qd[i] - r.qd[i]);
        let raw = if self.outer_loop {
            let arm = self.arm_body.0 * e + self.arm_body.1 * ed;
            self.arm_filtered += (arm - self.arm_filtered) * self.arm_alpha;
            self.comp_theta * e + self.comp_theta_dot * ed + self.arm_filtered
        } else {
            SVector::zeros()
        };
        let mut saturated = false;
        let qs_c = SVector::<f64, NS>::from_fn(|i, _| {
            let l = self.limits[i];
            if raw[i].abs() > l {
                saturated = true;
                raw[i].signum() * l
            } else {
                raw[i]
            }
        });
        let qs_d = SVector::<f64, NS>::from_fn(|i, _| r.q[NX + i] + qs_c[i]);
        // Feedforward: the input that realises the plan on the model.
        let (mp, hp) = self.model.mass_and_bias(&r.q, &r.qd);
        let ff = mp * r.qdd + hp;
        // Arms: computed torque at the measured state with PID on the arm error.
        let (kp, kd, ki) = self.arm_pid;
        let mut qdd_star = r.qdd;
        for i in 0..NS - NX {
            if !self.arm[i] {
                continue;
            }
            let c = NX + i;
            let err = qs_d[i] - q[c];
            self.integral[i] += err * self.dt;
            qdd_star[c] = r.qdd[c] + kp * err + kd * (r.qd[c] - qd[c]) + ki * self.integral[i];
        }
        let (m, h) = self.model.mass_and_bias(q, qd);
        let arm_tau = m * qdd_star + h;
        // Balancing: the ball (wheel) torque, and a hip's, tracking q_l^d = q_l^p + q_l^c.
        let arm = &self.arm;
        let shape_err =
            SVector::<f64, NS>::from_fn(|i, _| if arm[i] { 0.0 } else { q[NX + i] - qs_d[i] });
        let shape_rate_err = SVector::<f64, NS>::from_fn(|i, _| {
            if arm[i] {
                0.0
            } else {
                qd[NX + i] - r.qd[NX + i]
            }
        });
        let balance = SVector::<f64, NS>::from_fn(|i, _| ff[i])
            - self.k_shape * shape_err
            - self.k_shape_dot * shape_rate_err;
        let tau = SVector::<f64, N>::from_fn(|i, _| {
            if i < NX || (i < N - NX && !arm[i - NX]) {
                balance[i]
            } else if i < N - NX {
                arm_tau[i]
            } else {
                0.0
            }
        });
        Command {
            tau,
            qs_c_raw: raw,
            qs_c,
            qs_d,
            saturated,
        }
    }
}
