//! Sharding: the K-th of N disjoint, contiguous parts of a study's trials.

use crate::error::StudyError;
use std::ops::Range;

/// Part `k` (1-based) of `n` of a study's trials.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// Which part, `1..=n`.
    pub k: usize,
    /// How many parts, ≥ 1.
    pub n: usize,
}

impl Shard {
    /// The whole study as one part.
    pub const WHOLE: Shard = Shard { k: 1, n: 1 };

    /// Part `k` of `n`, checked.
    pub fn new(k: usize, n: usize) -> Result<Self, StudyError> {
        if n == 0 {
            return Err(StudyError::field("shard", "N must be at least 1, got 0"));
        }
        if k == 0 || k > n {
            return Err(StudyError::field(
                "shard",
                format!("K must be in 1..={n}, got {k}"),
            ));
        }
        Ok(Self { k, n })
    }

    /// From `K/N` (1-based: `--shard 1/4` … `--shard 4/4`).
    pub fn parse(text: &str) -> Result<Self, StudyError> {
        let bad = || {
            StudyError::field(
                "shard",
                format!("expected K/N with whole numbers 1 ≤ K ≤ N, got `{text}`"),
            )
        };
        let (k, n) = text.split_once('/').ok_or_else(bad)?;
        let k: usize = k.trim().parse().map_err(|_| bad())?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        Self::new(k, n)
    }

    /// This part's trial indices out of `trials`: `[⌊(k−1)T/n⌋, ⌊kT/n⌋)`, so the parts are
    /// disjoint, cover every trial, and differ in size by at most one.
    pub fn range(&self, trials: usize) -> Range<usize> {
        let at = |j: usize| ((j as u128 * trials as u128) / self.n as u128) as usize;
        at(self.k - 1)..at(self.k)
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.k, self.n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parts_are_disjoint_and_cover_every_trial() {
        for trials in [1, 7, 10, 1001] {
            for n in 1..=6 {
                let mut next = 0;
                for k in 1..=n {
                    let r = Shard::new(k, n).unwrap().range(trials);
                    assert_eq!(r.start, next, "{k}/{n} of {trials}");
                    assert!(r.len() <= trials.div_ceil(n));
                    next = r.end;
                }
                assert_eq!(next, trials);
            }
        }
    }

    #[test]
    fn malformed_shards_name_the_field() {
        for bad in ["0/4", "5/4", "a/4", "1/b", "1/0", "14", "-1/4", ""] {
            let e = Shard::parse(bad).unwrap_err().to_string();
            assert!(e.starts_with("shard: "), "{bad}: {e}");
        }
        assert_eq!(Shard::parse("2/4").unwrap(), Shard { k: 2, n: 4 });
    }
}
