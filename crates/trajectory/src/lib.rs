//! # shapeplan-trajectory
//!
//! Desired position trajectories in the world frame (metres), with analytic derivatives up to
//! the 4th order, as the shape trajectory planner needs `q̈`, `q⃛` and `q⁗` (Sec. IV-E: desired
//! trajectories should be C⁴).
//!
//! - [`Segment::Nonic`]: rest-to-rest point-to-point motion along any direction,
//!   `x(t) = x0 + (x1 − x0) s(t/T)`, `s(τ) = 126τ⁵ − 420τ⁶ + 540τ⁷ − 315τ⁸ + 70τ⁹`;
//! - [`Segment::Bezier`]: a Bézier curve of degree `n ≥ 10` (Eq. 37), and the paper's degree-43
//!   curve with `t_f = 10 s` ([`Trajectory::bezier43`]);
//! - [`Segment::Hold`]: holding still;
//! - [`Trajectory::sequence`]: segments joined with C⁴ continuity (checked; the error names the
//!   join), with an optional time offset (the start point is held before it).
//!
//! ```
//! use nalgebra::Vector2;
//! use shapeplan_trajectory::Trajectory;
//!
//! // Table II: 2 m along x in 5 s.
//! let line = Trajectory::line(Vector2::zeros(), Vector2::new(2.0, 0.0), 5.0).unwrap();
//! let s = line.sample(0.01).unwrap();
//! assert_eq!(s.len(), 501);
//! let mid = line.eval(2.5);
//! assert!((mid.d[0].x - 1.0).abs() < 1e-12);            // halfway at half time
//! assert!(mid.d[2].x.abs() < 1e-12);                     // zero acceleration at the midpoint
//! assert!((s.jets[500].d[0].x - 2.0).abs() < 1e-12);    // arrives, at rest
//! ```

#![warn(missing_docs)]

use nalgebra::Vector2;
use thiserror::Error;

/// Highest derivative order carried (snap).
pub const ORDER: usize = 4;

/// Default sampling step, s.
pub const DEFAULT_DT: f64 = 0.01;

/// Position and its first four time derivatives at one instant: `d[k]` is the k-th derivative
/// (m, m/s, m/s², m/s³, m/s⁴).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jet {
    /// `d[0]` position … `d[4]` snap.
    pub d: [Vector2<f64>; ORDER + 1],
}

impl Jet {
    /// At rest at `p`.
    pub fn at_rest(p: Vector2<f64>) -> Self {
        let mut d = [Vector2::zeros(); ORDER + 1];
        d[0] = p;
        Self { d }
    }
}

/// What can be wrong with a trajectory.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TrajectoryError {
    /// A duration or step that must be positive is not.
    #[error("{field}: {value} s, must be > 0")]
    NonPositive {
        /// Which input.
        field: String,
        /// The value given.
        value: f64,
    },
    /// A number is NaN or infinite.
    #[error("{field}: value {value} is not finite")]
    NonFinite {
        /// Which input.
        field: String,
        /// The value given.
        value: f64,
    },
    /// A Bézier curve of too low a degree (not C⁴ rest-to-rest-capable per Sec. IV-E).
    #[error("bezier: degree {degree} < 10 (Sec. IV-E asks for n >= 10)")]
    DegreeTooLow {
        /// Degree given (number of points − 1).
        degree: usize,
    },
    /// Two segments do not join with C⁴ continuity.
    #[error(
        "join {join} (between segments {join} and {next}) is not C4: derivative of order {order} jumps by {gap:e}"
    )]
    NotC4 {
        /// Index of the segment before the join.
        join: usize,
        /// Index of the segment after it.
        next: usize,
        /// Lowest derivative order that jumps.
        order: usize,
        /// Size of the jump.
        gap: f64,
    },
    /// The sampling step does not divide the duration.
    #[error("dt = {dt} s does not divide the duration {duration} s")]
    DtNotDividing {
        /// The step.
        dt: f64,
        /// The duration.
        duration: f64,
    },
    /// A sequence with no segments.
    #[error("a trajectory needs at least one segment")]
    Empty,
}

fn positive(field: &str, v: f64) -> Result<(), TrajectoryError> {
    finite(field, v)?;
    if v <= 0.0 {
        return Err(TrajectoryError::NonPositive {
            field: field.into(),
            value: v,
        });
    }
    Ok(())
}

fn finite(field: &str, v: f64) -> Result<(), TrajectoryError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(TrajectoryError::NonFinite {
            field: field.into(),
            value: v,
        })
    }
}

fn finite_point(field: &str, p: &Vector2<f64>) -> Result<(), TrajectoryError> {
    finite(&format!("{field}.x"), p.x)?;
    finite(&format!("{field}.y"), p.y)
}

/// Coefficients of the nonic `s(τ)`, lowest power first.
const NONIC: [f64; 10] = [0.0, 0.0, 0.0, 0.0, 0.0, 126.0, -420.0, 540.0, -315.0, 70.0];

/// `NONIC_D[k][p]`: the coefficient of `τ^(p−k)` in `d^k s / dτ^k`, `NONIC[p] · p!/(p−k)!`
/// (exact integers, so evaluating from this table gives the same bits as differentiating the
/// series at every call did).
const NONIC_D: [[f64; 10]; ORDER + 1] = {
    let mut table = [[0.0; 10]; ORDER + 1];
    let mut k = 0;
    while k <= ORDER {
        let mut p = k;
        while p < 10 {
            let mut falling = 1.0;
            let mut j = 0;
            while j < k {
                falling *= (p - j) as f64;
                j += 1;
            }
            table[k][p] = NONIC[p] * falling;
            p += 1;
        }
        k += 1;
    }
    table
};

/// `d^k s / dτ^k` at `tau` for the nonic.
fn nonic_derivative(k: usize, tau: f64) -> f64 {
    // Horner on the k-times differentiated power series.
    let mut acc = 0.0;
    for p in (k..NONIC.len()).rev() {
        acc = acc * tau + NONIC_D[k][p];
    }
    acc
}

/// `T^k` for k = 0..=4 as `f64::powi` computes it at run time (by squaring: `T³ = T·T²`,
/// `T⁴ = (T²)²`), without a call per power.
fn powers(t: f64) -> [f64; ORDER + 1] {
    let t2 = t * t;
    [1.0, t, t2, t * t2, t2 * t2]
}

/// One piece of a trajectory.
#[derive(Clone, Debug, PartialEq)]
pub enum Segment {
    /// Rest-to-rest nonic from `from` to `to` in `duration` s.
    Nonic {
        /// Start, m.
        from: Vector2<f64>,
        /// End, m.
        to: Vector2<f64>,
        /// Duration, s.
        duration: f64,
    },
    /// Bézier curve (Eq. 37) through control points `points[0..=n]` in `duration` s.
    Bezier {
        /// Control points, m (degree n = len − 1).
        points: Vec<Vector2<f64>>,
        /// Duration `t_f`, s.
        duration: f64,
        /// Forward differences `Δ^k p` for k = 0..=4, scaled by `n!/(n−k)!` (cached).
        #[doc(hidden)]
        diffs: Vec<Vec<Vector2<f64>>>,
    },
    /// Standing still at `at` for `duration` s.
    Hold {
        /// Where, m.
        at: Vector2<f64>,
        /// Duration, s.
        duration: f64,
    },
}

impl Segment {
    /// A nonic segment (validated).
    pub fn nonic(
        from: Vector2<f64>,
        to: Vector2<f64>,
        duration: f64,
    ) -> Result<Self, TrajectoryError> {
        finite_point("from", &from)?;
        finite_point("to", &to)?;
        positive("duration", duration)?;
        Ok(Segment::Nonic { from, to, duration })
    }

    /// A Bézier segment of degree `points.len() − 1 ≥ 10` (validated).
    pub fn bezier(points: Vec<Vector2<f64>>, duration: f64) -> Result<Self, TrajectoryError> {
        positive("duration", duration)?;
        let degree = points.len().saturating_sub(1);
        if points.len() < 11 {
            return Err(TrajectoryError::DegreeTooLow { degree });
        }
        for (i, p) in points.iter().enumerate() {
            finite_point(&format!("points[{i}]"), p)?;
        }
        let mut diffs = vec![points.clone()];
        for k in 1..=ORDER {
            let prev = &diffs[k - 1];
            let scale = (degree + 1 - k) as f64;
            diffs.push(prev.windows(2).map(|w| (w[1] - w[0]) * scale).collect());
        }
        Ok(Segment::Bezier {
            points,
            duration,
            diffs,
        })
    }

    /// A hold (validated).
    pub fn hold(at: Vector2<f64>, duration: f64) -> Result<Self, TrajectoryError> {
        finite_point("at", &at)?;
        positive("duration", duration)?;
        Ok(Segment::Hold { at, duration })
    }

    /// Duration in s.
    pub fn duration(&self) -> f64 {
        match self {
            Segment::Nonic { duration, .. }
            | Segment::Bezier { duration, .. }
            | Segment::Hold { duration, .. } => *duration,
        }
    }

    /// The jet at local time `t ∈ [0, duration]` (clamped to the segment).
    pub fn eval(&self, t: f64) -> Jet {
        let big_t = self.duration();
        let tau = (t / big_t).clamp(0.0, 1.0);
        let mut d = [Vector2::zeros(); ORDER + 1];
        let t_k = powers(big_t);
        match self {
            Segment::Nonic { from, to, .. } => {
                let delta = to - from;
                for (k, dk) in d.iter_mut().enumerate() {
                    *dk = delta * (nonic_derivative(k, tau) / t_k[k]);
                }
                d[0] += from;
            }
            Segment::Bezier { diffs, .. } => {
                for (k, dk) in d.iter_mut().enumerate() {
                    *dk = de_casteljau(&diffs[k], tau) / t_k[k];
                }
            }
            Segment::Hold { at, .. } => d[0] = *at,
        }
        Jet { d }
    }

    /// The position at local time `t ∈ [0, duration]` (clamped): `self.eval(t).d[0]` bit for
    /// bit (the same arithmetic; the derivatives, most of a Bézier's work, not computed), for
    /// callers that need only where the path is (a navigation's screens).
    pub fn position(&self, t: f64) -> Vector2<f64> {
        let tau = (t / self.duration()).clamp(0.0, 1.0);
        match self {
            Segment::Nonic { from, to, .. } => (to - from) * nonic_derivative(0, tau) + from,
            Segment::Bezier { diffs, .. } => de_casteljau(&diffs[0], tau),
            Segment::Hold { at, .. } => *at,
        }
    }
}

/// Evaluates the Bézier curve with control points `p` at `tau` (numerically stable).
fn de_casteljau(p: &[Vector2<f64>], tau: f64) -> Vector2<f64> {
    // Small fixed work buffer on the stack for degrees up to 63, else the heap (rare).
    let mut buf = [Vector2::zeros(); 64];
    let mut heap;
    let w: &mut [Vector2<f64>] = if p.len() <= buf.len() {
        buf[..p.len()].copy_from_slice(p);
        &mut buf[..p.len()]
    } else {
        heap = p.to_vec();
        &mut heap
    };
    for level in (1..w.len()).rev() {
        for i in 0..level {
            w[i] = w[i] * (1.0 - tau) + w[i + 1] * tau;
        }
    }
    w[0]
}

/// A desired position trajectory: segments joined with C⁴ continuity, optionally offset in time.
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    segments: Vec<Segment>,
    /// Segment start times (without the offset).
    starts: Vec<f64>,
    offset: f64,
}

/// A trajectory sampled on a uniform grid.
#[derive(Clone, Debug, PartialEq)]
pub struct Samples {
    /// The step, s.
    pub dt: f64,
    /// Sample times `k dt`, k = 0..=T/dt.
    pub t: Vec<f64>,
    /// The jets at those times.
    pub jets: Vec<Jet>,
}

impl Samples {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }
    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }
}

impl Trajectory {
    /// Segments joined end to end; every join must be C⁴ (values and derivatives up to the 4th
    /// order agree within 1e-9 relative to their size).
    pub fn sequence(segments: Vec<Segment>) -> Result<Self, TrajectoryError> {
        if segments.is_empty() {
            return Err(TrajectoryError::Empty);
        }
        for (k, pair) in segments.windows(2).enumerate() {
            let (a, b) = (pair[0].eval(pair[0].duration()), pair[1].eval(0.0));
            for order in 0..=ORDER {
                let gap = (a.d[order] - b.d[order]).norm();
                let scale = a.d[order].norm().max(b.d[order].norm()).max(1.0);
                if gap > 1e-9 * scale {
                    return Err(TrajectoryError::NotC4 {
                        join: k,
                        next: k + 1,
                        order,
                        gap,
                    });
                }
            }
        }
        let mut starts = Vec::with_capacity(segments.len());
        let mut t = 0.0;
        for s in &segments {
            starts.push(t);
            t += s.duration();
        }
        Ok(Self {
            segments,
            starts,
            offset: 0.0,
        })
    }

    /// Rest-to-rest nonic straight line from `from` to `to` in `duration` s.
    pub fn line(
        from: Vector2<f64>,
        to: Vector2<f64>,
        duration: f64,
    ) -> Result<Self, TrajectoryError> {
        Self::sequence(vec![Segment::nonic(from, to, duration)?])
    }

    /// A Bézier curve of degree `n = points.len() − 1 ≥ 10` (Eq. 37).
    pub fn bezier(points: Vec<Vector2<f64>>, duration: f64) -> Result<Self, TrajectoryError> {
        Self::sequence(vec![Segment::bezier(points, duration)?])
    }

    /// The degree-43 Bézier curve of Sec. V-A (Eq. 37), `t_f = 10 s`: `p_i = [0, 0]` for
    /// i = 0..=19, `[0, 1]` for 20..=23, `[−1, 1]` for 24..=43 (x forward, y left, metres). Eq. 37
    /// prints its sum from i = 1; with `p_0 = 0` the i = 0 term vanishes anyway.
    pub fn bezier43() -> Self {
        let points = (0..=43)
            .map(|i| match i {
                0..=19 => Vector2::new(0.0, 0.0),
                20..=23 => Vector2::new(0.0, 1.0),
                _ => Vector2::new(-1.0, 1.0),
            })
            .collect();
        Self::bezier(points, 10.0).expect("the built-in curve is valid")
    }

    /// Standing still at `at` for `duration` s.
    pub fn hold(at: Vector2<f64>, duration: f64) -> Result<Self, TrajectoryError> {
        Self::sequence(vec![Segment::hold(at, duration)?])
    }

    /// Delays the motion by `offset` s (≥ 0), holding the start point before it.
    pub fn with_offset(mut self, offset: f64) -> Result<Self, TrajectoryError> {
        finite("offset", offset)?;
        if offset < 0.0 {
            return Err(TrajectoryError::NonPositive {
                field: "offset".into(),
                value: offset,
            });
        }
        self.offset = offset;
        Ok(self)
    }

    /// Total duration including the offset, s.
    pub fn duration(&self) -> f64 {
        self.offset
            + self.starts.last().copied().unwrap_or(0.0)
            + self.segments.last().map_or(0.0, Segment::duration)
    }

    /// The segments.
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// The jet at time `t` (clamped to `[0, duration]`; before the offset, at rest at the start).
    pub fn eval(&self, t: f64) -> Jet {
        let local = t - self.offset;
        if local <= 0.0 {
            let start = self.segments[0].eval(0.0);
            return if self.offset > 0.0 {
                Jet::at_rest(start.d[0])
            } else {
                start
            };
        }
        let k = self
            .starts
            .partition_point(|&s| s <= local)
            .saturating_sub(1);
        self.segments[k].eval(local - self.starts[k])
    }

    /// The position at time `t`: `self.eval(t).d[0]` bit for bit ([`Segment::position`]).
    pub fn position(&self, t: f64) -> Vector2<f64> {
        let local = t - self.offset;
        if local <= 0.0 {
            return self.segments[0].position(0.0);
        }
        let k = self
            .starts
            .partition_point(|&s| s <= local)
            .saturating_sub(1);
        self.segments[k].position(local - self.starts[k])
    }

    /// Samples `k dt` for k = 0..=T/dt. `dt` must be positive and divide the duration (to 1e-9).
    pub fn sample(&self, dt: f64) -> Result<Samples, TrajectoryError> {
        positive("dt", dt)?;
        let total = self.duration();
        let steps = (total / dt).round();
        if steps < 1.0 || (steps * dt - total).abs() > 1e-9 * total.max(1.0) {
            return Err(TrajectoryError::DtNotDividing {
                dt,
                duration: total,
            });
        }
        let n = steps as usize + 1;
        let t: Vec<f64> = (0..n).map(|k| k as f64 * dt).collect();
        let jets: Vec<Jet> = t.iter().map(|&tk| self.eval(tk)).collect();
        for (k, j) in jets.iter().enumerate() {
            for (o, d) in j.d.iter().enumerate() {
                if !(d.x.is_finite() && d.y.is_finite()) {
                    return Err(TrajectoryError::NonFinite {
                        field: format!("sample {k}, derivative {o}"),
                        value: if d.x.is_finite() { d.y } else { d.x },
                    });
                }
            }
        }
        Ok(Samples { dt, t, jets })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn fd_check(traj: &Trajectory, t: f64, h: f64, tol: f64) {
        // Each derivative equals the central difference of the one below it.
        let (a, b) = (traj.eval(t - h), traj.eval(t + h));
        let mid = traj.eval(t);
        for k in 1..=ORDER {
            let fd = (b.d[k - 1] - a.d[k - 1]) / (2.0 * h);
            let scale = mid.d[k].norm().max(1.0);
            assert!(
                (fd - mid.d[k]).norm() < tol * scale,
                "t = {t}, order {k}: analytic {} vs fd {}",
                mid.d[k],
                fd
            );
        }
    }

    /// `position` is `eval(t).d[0]` bit for bit (a navigation's screens call it in place of
    /// `eval`, and their outcomes must not move): every kind of segment, a sequence, an
    /// offset, before the start and past the end.
    #[test]
    fn position_is_the_jet_s_position_bit_for_bit() {
        let v = |x: f64, y: f64| Vector2::new(x, y);
        let bezier: Vec<_> = (0..12)
            .map(|i| v((i as f64 * 0.37).sin() * 2.0, (i as f64 * 0.91).cos()))
            .collect();
        let segments = [
            Segment::nonic(v(0.1, -0.2), v(2.3, 1.7), 3.17).unwrap(),
            Segment::bezier(bezier.clone(), 2.71).unwrap(),
            Segment::hold(v(0.4, 0.5), 1.3).unwrap(),
        ];
        let mut trajectories = vec![
            Trajectory::sequence(vec![
                Segment::nonic(v(0.0, 0.0), v(1.0, 0.5), 2.0).unwrap(),
                Segment::hold(v(1.0, 0.5), 0.7).unwrap(),
                Segment::nonic(v(1.0, 0.5), v(-0.3, 2.2), 3.3).unwrap(),
            ])
            .unwrap(),
            Trajectory::bezier(bezier, 4.4).unwrap(),
            Trajectory::bezier43(),
        ];
        trajectories.push(trajectories[0].clone().with_offset(0.9).unwrap());
        let same = |a: Vector2<f64>, b: Vector2<f64>, at: &str| {
            assert_eq!(
                (a[0].to_bits(), a[1].to_bits()),
                (b[0].to_bits(), b[1].to_bits()),
                "{at}"
            );
        };
        for i in -50..=1100 {
            let t = i as f64 * 0.00731;
            for (k, seg) in segments.iter().enumerate() {
                same(
                    seg.position(t),
                    seg.eval(t).d[0],
                    &format!("segment {k} at {t}"),
                );
            }
            for (k, traj) in trajectories.iter().enumerate() {
                same(
                    traj.position(t),
                    traj.eval(t).d[0],
                    &format!("trajectory {k} at {t}"),
                );
            }
        }
    }

    /// The tables that replaced the per-call differentiation and `powi` give the same bits
    /// (the planner's golden outputs depend on them).
    #[test]
    fn nonic_tables_give_the_same_bits() {
        for k in 0..=ORDER {
            for p in k..NONIC.len() {
                let falling: f64 = (0..k).map(|j| (p - j) as f64).product();
                assert_eq!(NONIC_D[k][p].to_bits(), (NONIC[p] * falling).to_bits());
            }
        }
        // `black_box`: at run time, as the durations are (the compiler would fold constants
        // with the host's `pow` instead of `powi`'s squaring).
        let mut t = 0.013_f64;
        while t < 400.0 {
            let got = powers(std::hint::black_box(t));
            for (k, g) in got.iter().enumerate() {
                let want = std::hint::black_box(t).powi(std::hint::black_box(k as i32));
                assert_eq!(g.to_bits(), want.to_bits(), "{t}^{k}");
            }
            t = t * 1.37 + 0.0011;
        }
    }

    #[test]
    fn nonic_is_rest_to_rest_and_matches_finite_differences() {
        let line = Trajectory::line(Vector2::new(1.0, -1.0), Vector2::new(2.0, 1.0), 5.0).unwrap();
        for t in [0.0, 5.0] {
            let j = line.eval(t);
            for k in 1..=ORDER {
                assert!(j.d[k].norm() < 1e-12, "order {k} at t = {t}: {}", j.d[k]);
            }
        }
        assert!((line.eval(5.0).d[0] - Vector2::new(2.0, 1.0)).norm() < 1e-12);
        for t in [0.3, 1.7, 2.5, 4.1] {
            fd_check(&line, t, 1e-5, 1e-6);
        }
        // s(τ) = 126τ⁵ − … at τ = 1/2 is 1/2; s'(1/2) = 315/128 (peak velocity factor).
        assert!((nonic_derivative(0, 0.5) - 0.5).abs() < 1e-15);
        assert!((nonic_derivative(1, 0.5) - 315.0 / 128.0).abs() < 1e-12);
    }

    #[test]
    fn bezier43_matches_eq37_and_derivatives() {
        let b = Trajectory::bezier43();
        assert_eq!(b.duration(), 10.0);
        // Eq. 37 by the Bernstein sum directly.
        let n = 43usize;
        let binom =
            |n: usize, k: usize| (0..k).fold(1.0, |a, j| a * (n - j) as f64 / (j + 1) as f64);
        for t in [0.0f64, 2.0, 5.0, 7.3, 10.0] {
            let t1 = t / 10.0;
            let mut want = Vector2::zeros();
            for i in 0..=n {
                let p = match i {
                    0..=19 => Vector2::new(0.0, 0.0),
                    20..=23 => Vector2::new(0.0, 1.0),
                    _ => Vector2::new(-1.0, 1.0),
                };
                want += p * (binom(n, i) * (1.0 - t1).powi((n - i) as i32) * t1.powi(i as i32));
            }
            assert!((b.eval(t).d[0] - want).norm() < 1e-12, "t = {t}");
        }
        for t in [1.0, 4.4, 6.0, 9.0] {
            fd_check(&b, t, 1e-5, 1e-5);
        }
        let end = b.eval(10.0);
        assert!((end.d[0] - Vector2::new(-1.0, 1.0)).norm() < 1e-12 && end.d[1].norm() < 1e-12);
    }

    #[test]
    fn sequences_check_c4() {
        let a = Segment::nonic(Vector2::zeros(), Vector2::new(1.0, 0.0), 2.0).unwrap();
        let h = Segment::hold(Vector2::new(1.0, 0.0), 1.0).unwrap();
        let back = Segment::nonic(Vector2::new(1.0, 0.0), Vector2::zeros(), 2.0).unwrap();
        let seq = Trajectory::sequence(vec![a.clone(), h, back]).unwrap();
        assert_eq!(seq.duration(), 5.0);
        assert!((seq.eval(2.5).d[0].x - 1.0).abs() < 1e-15);
        assert!((seq.eval(4.0).d[0].x - 0.5).abs() < 1e-12);
        let gap = Segment::hold(Vector2::new(1.5, 0.0), 1.0).unwrap();
        let e = Trajectory::sequence(vec![a.clone(), gap]).unwrap_err();
        assert!(
            matches!(
                e,
                TrajectoryError::NotC4 {
                    join: 0,
                    next: 1,
                    order: 0,
                    ..
                }
            ),
            "{e}"
        );
        // A Bézier that leaves with non-zero velocity does not join a hold.
        let pts: Vec<_> = (0..=10).map(|i| Vector2::new(i as f64, 0.0)).collect();
        let moving = Segment::bezier(pts, 1.0).unwrap();
        let e = Trajectory::sequence(vec![Segment::hold(Vector2::zeros(), 1.0).unwrap(), moving])
            .unwrap_err();
        assert!(matches!(e, TrajectoryError::NotC4 { order: 1, .. }), "{e}");
        assert_eq!(
            e.to_string().split(':').next().unwrap(),
            "join 0 (between segments 0 and 1) is not C4"
        );
    }

    #[test]
    fn offset_holds_the_start() {
        let line = Trajectory::line(Vector2::zeros(), Vector2::new(1.0, 0.0), 2.0)
            .unwrap()
            .with_offset(1.0)
            .unwrap();
        assert_eq!(line.duration(), 3.0);
        assert_eq!(line.eval(0.5).d[0], Vector2::zeros());
        assert!((line.eval(2.0).d[0].x - 0.5).abs() < 1e-12);
        assert!(line.clone().with_offset(-1.0).is_err());
    }

    #[test]
    fn bad_input_is_typed() {
        assert!(matches!(
            Segment::nonic(Vector2::zeros(), Vector2::zeros(), 0.0),
            Err(TrajectoryError::NonPositive { .. })
        ));
        assert!(matches!(
            Segment::nonic(Vector2::zeros(), Vector2::zeros(), -1.0),
            Err(TrajectoryError::NonPositive { .. })
        ));
        assert!(matches!(
            Segment::nonic(Vector2::new(f64::NAN, 0.0), Vector2::zeros(), 1.0),
            Err(TrajectoryError::NonFinite { .. })
        ));
        assert!(matches!(
            Segment::bezier(vec![Vector2::zeros(); 10], 1.0),
            Err(TrajectoryError::DegreeTooLow { degree: 9 })
        ));
        let line = Trajectory::line(Vector2::zeros(), Vector2::new(1.0, 0.0), 5.0).unwrap();
        assert!(matches!(
            line.sample(0.03),
            Err(TrajectoryError::DtNotDividing { .. })
        ));
        assert!(matches!(
            line.sample(0.0),
            Err(TrajectoryError::NonPositive { .. })
        ));
        assert!(matches!(
            Trajectory::sequence(vec![]),
            Err(TrajectoryError::Empty)
        ));
    }

    proptest! {
        #[test]
        fn nonic_any_direction(x0 in -3.0..3.0f64, y0 in -3.0..3.0f64, x1 in -3.0..3.0f64, y1 in -3.0..3.0f64, t in 0.5..10.0f64, f in 0.05..0.95f64) {
            let line = Trajectory::line(Vector2::new(x0, y0), Vector2::new(x1, y1), t).unwrap();
            let p = line.eval(f * t).d[0];
            // Stays on the segment.
            let dir = Vector2::new(x1 - x0, y1 - y0);
            let rel = p - Vector2::new(x0, y0);
            prop_assert!((rel.x * dir.y - rel.y * dir.x).abs() < 1e-9);
        }
    }
}
