//! Small numeric helpers the whole workspace shares, written once: the cumulative trapezoidal
//! integral (how the planner integrates accelerations into velocities, so every consumer of a
//! plan rebuilds `q̇_x` the same way) and the nearest-rank quantile (replan times, Monte Carlo
//! summaries, Table II medians).

/// The cumulative trapezoidal integral of `f` sampled at `n` points: `out[0] = v0`,
/// `out[k] = out[k − 1] + h_k / 2 · (f(k − 1) + f(k))` with step `h_k = step(k)` (the time
/// between samples `k − 1` and `k`). `f` and `step` are called per sample, so a column of a
/// matrix or a uniform step need no copy. The arithmetic is exactly the rule the planner
/// integrates velocities with (`v ← v + dt/2 (a_prev + a)`), term for term.
pub fn cumulative_trapezoid(
    n: usize,
    v0: f64,
    mut step: impl FnMut(usize) -> f64,
    mut f: impl FnMut(usize) -> f64,
) -> Vec<f64> {
    let mut out = Vec::with_capacity(n);
    if n == 0 {
        return out;
    }
    let mut v = v0;
    let mut prev = f(0);
    out.push(v);
    for k in 1..n {
        let cur = f(k);
        v += step(k) / 2.0 * (prev + cur);
        out.push(v);
        prev = cur;
    }
    out
}

/// The `p`-quantile (`p` in 0..=1) of `sorted` (ascending) by nearest rank: the value at index
/// `round(p (n − 1))`; `None` if there are none. `p = 0.5` of an even count is the upper
/// median (index `n/2`), `p = 1` the maximum.
pub fn quantile(sorted: &[f64], p: f64) -> Option<f64> {
    let n = sorted.len();
    (n > 0).then(|| sorted[((p * (n - 1) as f64).round() as usize).min(n - 1)])
}

/// [`quantile`] of `values` in any order (sorted by `f64::total_cmp` first, on a copy).
pub fn quantile_of(values: &[f64], p: f64) -> Option<f64> {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    quantile(&v, p)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trapezoid_is_exact_for_linear_integrands() {
        // ∫₀ᵗ (1 + 2s) ds = t + t², on a uniform and on a non-uniform grid.
        let t = [0.0, 0.1, 0.25, 0.5, 1.0];
        let v = cumulative_trapezoid(t.len(), 0.0, |k| t[k] - t[k - 1], |k| 1.0 + 2.0 * t[k]);
        for (k, x) in v.iter().enumerate() {
            assert!((x - (t[k] + t[k] * t[k])).abs() < 1e-15, "{v:?}");
        }
        let u = cumulative_trapezoid(3, 2.0, |_| 0.5, |k| k as f64);
        assert_eq!(u, vec![2.0, 2.25, 3.0]);
        assert!(cumulative_trapezoid(0, 1.0, |_| 1.0, |_| 1.0).is_empty());
        assert_eq!(cumulative_trapezoid(1, 1.5, |_| 1.0, |_| 9.0), vec![1.5]);
    }

    #[test]
    fn nearest_rank_quantiles() {
        let v = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(quantile(&v, 0.5), Some(3.0));
        assert_eq!(quantile(&v, 0.95), Some(5.0));
        assert_eq!(quantile(&v, 0.0), Some(1.0));
        assert_eq!(quantile(&v, 1.0), Some(5.0));
        assert_eq!(quantile(&[], 0.5), None);
        // Even counts: the upper median, as `v[n / 2]`.
        for n in 1..10 {
            let v: Vec<f64> = (0..n).map(f64::from).collect();
            assert_eq!(quantile(&v, 0.5), Some(v[v.len() / 2]), "n = {n}");
        }
        assert_eq!(quantile_of(&[3.0, 1.0, 2.0], 0.5), Some(2.0));
    }
}
