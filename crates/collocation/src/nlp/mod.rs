//! The transcribed nonlinear program: variable layout, objective, constraints and the exact
//! sparse constraint Jacobian, per collocation point on fixed-size blocks.
//!
//! Variables: point `k` holds `z_k = [q_k (n), q̇_k (n), u_k (n_s)]`, `w = 2n + n_s` numbers,
//! at offset `k w`. Equality rows: the initial state (`2n`), the defects of every interval
//! (`2n` each), and with rest at the end `q̇ = 0` (`n`), `q_s = 0` (`n_s`), `p = p^d(T)` (`n_x`).
//! Bounds (lean, torque) are simple variable bounds.
//!
//! This file holds the problem and its layout; `objective`, `constraints` (values and dense
//! blocks), `jacobian` (structure and block values) and `bounds` the rest, one concept each.

mod bounds;
mod constraints;
mod jacobian;
mod objective;

pub(crate) use bounds::{Bounded, project};

use crate::dynamics::Lin;
use crate::settings::{CollocationSettings, Transcription};
use nalgebra::{SMatrix, SVector};
use shapeplan_core::ShapeAcceleratedSystem;

/// The transcribed problem with its per-point scratch (allocated once).
pub(crate) struct Transcribed<'s, Sys, const NX: usize, const NS: usize, const N: usize> {
    pub sys: &'s Sys,
    /// Actuation map `B` (n × n_s).
    pub b: SMatrix<f64, N, NS>,
    /// World position map `p = S q` (n_x × n).
    pub s: SMatrix<f64, NX, N>,
    pub points: usize,
    pub h: f64,
    pub t: Vec<f64>,
    /// Desired world positions at the points.
    pub pd: Vec<SVector<f64, NX>>,
    /// Initial state `[q(0), q̇(0)]`.
    pub q0: SVector<f64, N>,
    pub transcription: Transcription,
    pub epsilon: f64,
    pub rest: bool,
    pub bounded: Vec<Bounded>,
    lin: Vec<Lin<N, NS>>,
    mid: Vec<Lin<N, NS>>,
    acc: Vec<SVector<f64, N>>,
}

/// Local columns of an interval's block: `[z_k, z_{k+1}]`.
pub(crate) const fn block_cols<const N: usize, const NS: usize>() -> usize {
    2 * (2 * N + NS)
}

impl<'s, Sys, const NX: usize, const NS: usize, const N: usize> Transcribed<'s, Sys, NX, NS, N>
where
    Sys: ShapeAcceleratedSystem<NX, NS, N>,
{
    /// Sets the problem up; `pd` holds the desired world positions at the `points` points.
    pub fn new(
        sys: &'s Sys,
        duration: f64,
        pd: Vec<SVector<f64, NX>>,
        st: &CollocationSettings,
    ) -> Self {
        let points = st.points();
        let h = duration / (points - 1) as f64;
        let bd = sys.actuation_map();
        let b = SMatrix::<f64, N, NS>::from_fn(|r, c| bd[(r, c)]);
        let s = SMatrix::<f64, NX, N>::from_fn(|r, c| {
            let (mut qx, mut qs) = (SVector::<f64, NX>::zeros(), SVector::<f64, NS>::zeros());
            if c < NX {
                qx[c] = 1.0;
            } else {
                qs[c - NX] = 1.0;
            }
            sys.world_position(&qx, &qs)[r]
        });
        let mut q0 = SVector::<f64, N>::zeros();
        let x0 = sys.position_at_rest(&pd[0]);
        for i in 0..NX {
            q0[i] = x0[i];
        }
        Self {
            sys,
            b,
            s,
            points,
            h,
            t: (0..points).map(|k| k as f64 * h).collect(),
            pd,
            q0,
            transcription: st.transcription(),
            epsilon: st.epsilon(),
            rest: st.rest_at_end(),
            bounded: bounds::bounds(sys, points, st),
            lin: vec![Lin::default(); points],
            mid: vec![Lin::default(); points - 1],
            acc: vec![SVector::zeros(); 2 * points - 1],
        }
    }

    /// Numbers per point, `2n + n_s`.
    pub const fn w(&self) -> usize {
        2 * N + NS
    }

    /// Number of variables.
    pub fn n_var(&self) -> usize {
        self.points * self.w()
    }

    /// Row where the defects start.
    const fn defect_row0(&self) -> usize {
        2 * N
    }

    /// Row where the end-rest rows start.
    fn rest_row0(&self) -> usize {
        2 * N + (self.points - 1) * 2 * N
    }

    /// The time an equality row belongs to: 0 for the initial-state rows, the interval's
    /// midpoint `(t_k + t_{k+1})/2` for interval `k`'s defects, `T` for the end-rest rows.
    /// Reported with every iteration so a user can see *where* a solve is still infeasible.
    pub fn row_time(&self, row: usize) -> f64 {
        if row < self.defect_row0() {
            0.0
        } else if row < self.rest_row0() {
            let k = (row - self.defect_row0()) / (2 * N);
            (self.t[k] + self.t[k + 1]) / 2.0
        } else {
            self.t[self.points - 1]
        }
    }

    /// Number of equality rows.
    pub fn n_eq(&self) -> usize {
        self.rest_row0() + if self.rest { N + NS + NX } else { 0 }
    }

    /// An elimination order for the QP's KKT system (unknowns: the variables `0..n_var`,
    /// then one multiplier per equality row, `n_var + row`), point by point: `z_k`, then the
    /// rows that couple it to the next point (the initial state after `z_0`, interval `k`'s
    /// defects after `z_k`, the end-rest rows after the last point). The matrix is then
    /// banded, so its LDLᵀ has no fill outside the band and needs no ordering heuristic.
    pub fn kkt_order(&self) -> Vec<usize> {
        let (nv, w) = (self.n_var(), self.w());
        let mut order = Vec::with_capacity(nv + self.n_eq());
        for k in 0..self.points {
            order.extend(k * w..(k + 1) * w);
            if k == 0 {
                order.extend((0..self.defect_row0()).map(|r| nv + r));
            }
            if k + 1 < self.points {
                let r0 = self.defect_row0() + k * 2 * N;
                order.extend((r0..r0 + 2 * N).map(|r| nv + r));
            }
        }
        order.extend((self.rest_row0()..self.n_eq()).map(|r| nv + r));
        order
    }

    pub fn q(&self, x: &[f64], k: usize) -> SVector<f64, N> {
        SVector::from_column_slice(&x[k * self.w()..k * self.w() + N])
    }
    pub fn v(&self, x: &[f64], k: usize) -> SVector<f64, N> {
        SVector::from_column_slice(&x[k * self.w() + N..k * self.w() + 2 * N])
    }
    pub fn u(&self, x: &[f64], k: usize) -> SVector<f64, NS> {
        SVector::from_column_slice(&x[k * self.w() + 2 * N..(k + 1) * self.w()])
    }
}
