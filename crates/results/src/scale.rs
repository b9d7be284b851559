//! A system's physical scale, from its body description: its mass and weight, the height of its
//! centre of mass above the pivot at the upright rest state, and the rate at which its lean
//! grows when nothing balances it (the unstable eigenvalue of its linearised, undriven
//! dynamics at that state), with the pendulum length that rate gives. What a study's defaults
//! scale with (docs/montecarlo.md, "Defaults that scale with the robot"), so a LEGO-sized robot
//! is not pushed as a 50 kg one is.

use nalgebra::{DMatrix, SVector, Vector3};
use shapeplan_core::{Mechanism, ShapeAcceleratedSystem};

/// A system's physical scale at its upright rest state (`q = 0`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scale {
    /// Total mass of every body, kg.
    pub mass_kg: f64,
    /// Gravity, m/s².
    pub gravity: f64,
    /// Height of the whole robot's centre of mass above the pivot (the world frame's `z = 0`:
    /// the ball's centre, the wheels' axle, the cart), m; positive for a balancing robot.
    /// Informative only: a heavy cart or ball at the pivot lowers it while the body that
    /// balances is unchanged, so the study's defaults do not read it (they read
    /// [`Scale::unstable_rate`]).
    pub com_height_m: f64,
    /// `λ`, 1/s: the largest growth rate of the linearised dynamics at the upright rest state
    /// with nothing balancing the robot: no force on its position coordinates (the cart, the
    /// ball, the wheels roll freely), its actuated shapes (arms) held where they are, its lean
    /// free. `M_F ẍ_F + K_F x_F = 0` on those free coordinates `F`, with `M` the mass matrix
    /// and `K = ∂G/∂q` the gravity term's Jacobian at `q = 0`; `λ²` is the largest eigenvalue
    /// of `−M_F⁻¹ K_F`. 0 when there is none (nothing falls). A cart-pole's is
    /// `√(g (m_c + m_p) m_p ℓ / ((m_c + m_p)(m_p ℓ² + I_p) − m_p² ℓ²))`.
    pub unstable_rate: f64,
    /// The push, N, at the lean body's centre of mass that holds the robot at a lean of 1 rad
    /// in the linearised statics at rest (`K_uu φ = J_uᵀ F` on the unactuated rows `u`, the
    /// arms held): the lean a steady push `F` asks is `F / W` rad. The lean body's weight on
    /// a cart-pole (`m_p g`: the cart's mass does not help the pole), `m_b g ℓ_b / (r_w + ℓ_b)`
    /// on a planar ballbot; along the direction that leans most. 0 when it cannot be computed.
    pub balancing_weight_n: f64,
}

impl Scale {
    /// The scale of a built system.
    pub fn of<S, const NX: usize, const NS: usize, const N: usize>(sys: &S) -> Self
    where
        S: ShapeAcceleratedSystem<NX, NS, N>,
    {
        let (mut m, mut mz) = (0.0, 0.0);
        Mechanism::<N>::for_each_body::<f64, _>(sys, &SVector::zeros(), |b| {
            m += b.mass();
            mz += b.mass() * b.position()[2];
        });
        let (unstable_rate, balancing_weight_n) =
            linearised::<S, NX, NS, N>(sys).unwrap_or((0.0, 0.0));
        Self {
            mass_kg: m,
            gravity: sys.gravity(),
            com_height_m: if m > 0.0 { mz / m } else { 0.0 },
            unstable_rate,
            balancing_weight_n,
        }
    }

    /// The weight `m g`, N.
    pub fn weight_n(&self) -> f64 {
        self.mass_kg * self.gravity
    }

    /// The pendulum rate, rad/s: [`Scale::unstable_rate`], the rate at which the robot's lean
    /// grows when nothing balances it. For a point mass on a massless pole over a fixed pivot,
    /// `√(g / ℓ)`.
    pub fn pendulum_rate(&self) -> f64 {
        self.unstable_rate
    }

    /// The pendulum length `g / λ²`, m, of the pendulum rate [`Scale::unstable_rate`] `λ`: the
    /// length of the simple pendulum that falls as fast as the robot does (the pole's length
    /// under a cart much heavier than it; shorter under a lighter cart, which the falling pole
    /// pushes away). 0 when nothing falls.
    pub fn pendulum_length_m(&self) -> f64 {
        if self.unstable_rate > 0.0 {
            self.gravity / (self.unstable_rate * self.unstable_rate)
        } else {
            0.0
        }
    }
}

/// `(λ, W)` of [`Scale`] from the system's `M` and `∂G/∂q` at `q = 0`; `None` when the
/// linearisation fails or a matrix cannot be factored.
fn linearised<S, const NX: usize, const NS: usize, const N: usize>(sys: &S) -> Option<(f64, f64)>
where
    S: ShapeAcceleratedSystem<NX, NS, N>,
{
    let q = SVector::<f64, N>::zeros();
    let (m, bias) = sys.mass_and_bias(&q, &q);
    // With the static forces held (τ = G(0), so q̈ = 0), ∂q̈/∂q = −M⁻¹ ∂G/∂q.
    let lin = sys.forward_dynamics_linearized(&q, &q, &bias).ok()?;
    let k = -(m * lin.d_q);
    let k = (k + k.transpose()) * 0.5; // ∂G/∂q is a potential's Hessian: symmetric.
    // q = [q_x (NX), q_sa (NS − NX), q_su (NX)]: the positions and the lean free, arms held.
    let free: Vec<usize> = (0..NX).chain(N - NX..N).collect();
    let n = free.len();
    let mf = DMatrix::from_fn(n, n, |i, j| m[(free[i], free[j])]);
    let kf = DMatrix::from_fn(n, n, |i, j| k[(free[i], free[j])]);
    let l = mf.cholesky()?.l();
    let li = l.try_inverse()?;
    // −L⁻¹ K L⁻ᵀ is symmetric and has the eigenvalues λ² of −M⁻¹ K.
    let a = -(&li * kf * li.transpose());
    let a = (&a + a.transpose()) * 0.5;
    let top = a
        .symmetric_eigenvalues()
        .iter()
        .copied()
        .fold(0.0, f64::max);
    let rate = if top.is_finite() && top > 0.0 {
        top.sqrt()
    } else {
        0.0
    };
    // The statics on the unactuated rows: K_uu φ = J_uᵀ F.
    let u: Vec<usize> = (N - NX..N).collect();
    let kuu = DMatrix::from_fn(NX, NX, |i, j| k[(u[i], u[j])]);
    let kuu_inv = kuu.try_inverse()?;
    let j = shapeplan_sim::dynamics::body_jacobian::<S, NX, NS, N>(sys, &q, sys.lean_body())?;
    let mut most: f64 = 0.0;
    for dir in [Vector3::x(), Vector3::y()] {
        let f = j.transpose() * dir;
        let fu = DMatrix::from_fn(NX, 1, |i, _| f[u[i]]);
        most = most.max((&kuu_inv * fu).norm());
    }
    let weight = if most.is_finite() && most > 0.0 {
        1.0 / most
    } else {
        0.0
    };
    Some((rate, weight))
}
