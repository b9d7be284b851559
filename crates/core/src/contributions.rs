//! Contribution ratios, the weight matrix `W` (Eqs. 25–30) and the weighted pseudo-inverse of
//! Eq. 24, generalised to any system's shape sets.

use crate::coordinates::ShapeSet;
use crate::error::ModelError;
use nalgebra::DMatrix;

/// Tolerance on `Σ c = 1`.
pub const SUM_TOLERANCE: f64 = 1e-9;

/// Relative singular-value threshold below which `K⁰_qs W` counts as rank-deficient.
pub const RANK_TOLERANCE: f64 = 1e-10;

/// Contribution ratios per shape set (`c_φ`, `c_αl`, `c_αr` of Eqs. 28–30), by set name.
///
/// Sets not named contribute 0. Ratios must be finite, `>= 0` and sum to 1; this is checked
/// against a system's shape sets when used.
#[derive(Clone, Debug, PartialEq)]
pub struct Contributions {
    ratios: Vec<(String, f64)>,
}

impl Default for Contributions {
    /// Pure body motion: `body = 1`.
    fn default() -> Self {
        Self::body_only()
    }
}

impl Contributions {
    /// Pure body motion, `c_φ = 1` (the paper's default for the ballbot).
    pub fn body_only() -> Self {
        Self {
            ratios: vec![("body".to_string(), 1.0)],
        }
    }

    /// From `(set name, ratio)` pairs. Validation happens against a system's sets.
    pub fn new<I, K>(pairs: I) -> Self
    where
        I: IntoIterator<Item = (K, f64)>,
        K: Into<String>,
    {
        Self {
            ratios: pairs.into_iter().map(|(k, v)| (k.into(), v)).collect(),
        }
    }

    /// Parses `body=0.5,left-arm=0.25,right-arm=0.25`.
    pub fn parse(text: &str) -> Result<Self, ModelError> {
        let mut ratios = Vec::new();
        for item in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            let (name, value) = item.split_once('=').ok_or_else(|| ModelError::Parse {
                field: "contributions".into(),
                reason: format!("`{item}` is not of the form set=ratio"),
            })?;
            let v: f64 = value.trim().parse().map_err(|_| ModelError::Parse {
                field: format!("contributions.{}", name.trim()),
                reason: format!("`{}` is not a number", value.trim()),
            })?;
            ratios.push((name.trim().to_string(), v));
        }
        if ratios.is_empty() {
            return Err(ModelError::Parse {
                field: "contributions".into(),
                reason: "no set=ratio pairs given".into(),
            });
        }
        Ok(Self { ratios })
    }

    /// The pairs as given.
    pub fn pairs(&self) -> &[(String, f64)] {
        &self.ratios
    }

    /// The validated ratio of each of `sets`, in their order.
    pub fn ratios_for(&self, sets: &[ShapeSet]) -> Result<Vec<f64>, ModelError> {
        let mut out = vec![0.0; sets.len()];
        let mut seen = vec![false; sets.len()];
        for (name, value) in &self.ratios {
            let k = sets.iter().position(|s| s.name == name).ok_or_else(|| {
                ModelError::UnknownShapeSet {
                    name: name.clone(),
                    allowed: sets.iter().map(|s| s.name).collect::<Vec<_>>().join(", "),
                }
            })?;
            if seen[k] {
                return Err(ModelError::DuplicateShapeSet { name: name.clone() });
            }
            seen[k] = true;
            if !value.is_finite() {
                return Err(ModelError::NonFinite {
                    field: format!("contributions.{name}"),
                    value: *value,
                });
            }
            if *value < 0.0 {
                return Err(ModelError::NegativeContribution {
                    set: name.clone(),
                    value: *value,
                });
            }
            out[k] = *value;
        }
        let sum: f64 = out.iter().sum();
        if (sum - 1.0).abs() > SUM_TOLERANCE {
            return Err(ModelError::ContributionSum { sum });
        }
        Ok(out)
    }
}

/// The gain of a shape set in `K⁰_qs`: `g_k = ‖K⁰_qs[:, S_k]‖_F / √n_x`.
///
/// For the ballbot with arms each set's columns are `χ_k/χ3` times a rotation, so `g_k` is
/// `χ1/χ3` for an arm and `χ2/χ3` for the body: exactly the factors in Eqs. 28–30.
pub fn set_gain(k0_qs: &DMatrix<f64>, set: &ShapeSet) -> f64 {
    let nx = k0_qs.nrows();
    let ss: f64 = set
        .indices
        .iter()
        .map(|&j| k0_qs.column(j).norm_squared())
        .sum();
    (ss / nx as f64).sqrt()
}

/// `W` of Eqs. 25–30, generalised: block-diagonal with `W_k = (√c_k / g_k) I` on the shape
/// variables of set `k`, where `g_k` is [`set_gain`]. Dividing by the gain makes the ratios
/// mean shares of acceleration, not of angle, whatever the sets' physical effectiveness.
pub fn weight_matrix(
    k0_qs: &DMatrix<f64>,
    sets: &[ShapeSet],
    c: &Contributions,
) -> Result<DMatrix<f64>, ModelError> {
    let ratios = c.ratios_for(sets)?;
    let ns = k0_qs.ncols();
    let mut w = DMatrix::zeros(ns, ns);
    for (set, &ck) in sets.iter().zip(&ratios) {
        if ck == 0.0 {
            continue;
        }
        let g = set_gain(k0_qs, set);
        if g.is_nan() || g <= 0.0 {
            return Err(ModelError::RankDeficient {
                rank: 0,
                needed: k0_qs.nrows(),
                reason: format!(
                    "shape set `{}` has no effect on q_x at the origin",
                    set.name
                ),
            });
        }
        for &j in set.indices {
            w[(j, j)] = ck.sqrt() / g;
        }
    }
    Ok(w)
}

/// `K⁰_qx = W (K⁰_qs W)^#` (Eq. 24), or `(K⁰_qs)⁻¹` (Eq. 19) when `K⁰_qs` is square and `W`
/// a positive multiple of `I` (then the two agree).
pub fn weighted_pseudo_inverse(
    k0_qs: &DMatrix<f64>,
    w: &DMatrix<f64>,
) -> Result<DMatrix<f64>, ModelError> {
    let nx = k0_qs.nrows();
    let kw = k0_qs * w;
    let svd = kw.clone().svd(true, true);
    let smax = svd.singular_values.max();
    let rank = svd
        .singular_values
        .iter()
        .filter(|&&s| s > RANK_TOLERANCE * smax.max(f64::MIN_POSITIVE))
        .count();
    if rank < nx || smax.is_nan() || smax <= 0.0 {
        let weighted: Vec<usize> = (0..w.ncols()).filter(|&j| w[(j, j)] != 0.0).collect();
        return Err(ModelError::RankDeficient {
            rank,
            needed: nx,
            reason: format!("shape variables with weight: {weighted:?}"),
        });
    }
    if k0_qs.is_square() {
        // Eq. 19. W is then diagonal and nonzero, so W (K W)⁻¹ = K⁻¹.
        return k0_qs
            .clone()
            .try_inverse()
            .ok_or(ModelError::RankDeficient {
                rank,
                needed: nx,
                reason: "K0_qs is singular".into(),
            });
    }
    let pinv =
        svd.pseudo_inverse(RANK_TOLERANCE * smax)
            .map_err(|e| ModelError::RankDeficient {
                rank,
                needed: nx,
                reason: e.to_string(),
            })?;
    Ok(w * pinv)
}

#[cfg(test)]
mod tests {
    use super::*;

    const SETS: &[ShapeSet] = &[
        ShapeSet {
            name: "arm",
            indices: &[0],
            actuated: true,
        },
        ShapeSet {
            name: "body",
            indices: &[1],
            actuated: false,
        },
    ];

    #[test]
    fn parse_and_validate() {
        let c = Contributions::parse(" body = 0.75 , arm=0.25 ").unwrap();
        assert_eq!(c.ratios_for(SETS).unwrap(), vec![0.25, 0.75]);
        assert!(matches!(
            Contributions::parse(""),
            Err(ModelError::Parse { .. })
        ));
        assert!(matches!(
            Contributions::parse("body"),
            Err(ModelError::Parse { .. })
        ));
        let e = Contributions::parse("body=x").unwrap_err();
        assert_eq!(e.to_string(), "contributions.body: `x` is not a number");
        let e = Contributions::new([("body", 0.7)])
            .ratios_for(SETS)
            .unwrap_err();
        assert!(matches!(e, ModelError::ContributionSum { sum } if (sum - 0.7).abs() < 1e-15));
        let e = Contributions::new([("body", f64::INFINITY)])
            .ratios_for(SETS)
            .unwrap_err();
        assert_eq!(e.to_string(), "contributions.body: value inf is not finite");
    }

    #[test]
    fn rank_deficient_weights_are_refused() {
        // A set with no effect on q_x (zero column) cannot carry the whole motion.
        let k0 = DMatrix::from_row_slice(1, 2, &[0.0, 3.0]);
        let e = weight_matrix(&k0, SETS, &Contributions::new([("arm", 1.0)])).unwrap_err();
        assert!(matches!(e, ModelError::RankDeficient { .. }), "{e}");
        // With the effective set it is fine, and equals 1/3 on the body.
        let w = weight_matrix(&k0, SETS, &Contributions::body_only()).unwrap();
        let k = weighted_pseudo_inverse(&k0, &w).unwrap();
        assert!((k[(1, 0)] - 1.0 / 3.0).abs() < 1e-15 && k[(0, 0)] == 0.0);
        // Two sets reaching the same single direction of a 2-D position space: rank 1 < 2.
        let k0 = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 0.0, 0.0]);
        let sets: &[ShapeSet] = &[ShapeSet {
            name: "body",
            indices: &[0, 1],
            actuated: false,
        }];
        let w = weight_matrix(&k0, sets, &Contributions::body_only()).unwrap();
        let e = weighted_pseudo_inverse(&k0, &w).unwrap_err();
        assert!(
            matches!(
                e,
                ModelError::RankDeficient {
                    rank: 1,
                    needed: 2,
                    ..
                }
            ),
            "{e}"
        );
    }
}
