//! One trial's disturbances, drawn from the study's ranges by a generator seeded from
//! `(seed, trial index)` alone: a trial's result does not depend on which other trials run,
//! in what order, on how many threads or in which shard.

use crate::study::{Ranges, Study};
use shapeplan_results::StudyProblem;
use shapeplan_sim::{Mismatch, Noise, PlantFriction, PlantOptions, Push, Rng};

/// SplitMix64's finaliser: a bijective 64-bit mix (the generator's own output function).
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The seed of trial `index` of a study seeded `seed`: the two mixed, so neighbouring trials
/// (and neighbouring study seeds) start far apart in SplitMix64's sequence.
pub fn trial_seed(seed: u64, index: usize) -> u64 {
    mix(mix(seed) ^ mix((index as u64).wrapping_add(0x9E37_79B9_7F4A_7C15)))
}

/// What a trial's plant has that the model does not.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Draw {
    /// The trial's index in the study.
    pub trial: usize,
    /// Relative body mass, CoM height and inertia errors.
    pub mismatch: Mismatch,
    /// Push magnitude, N.
    pub push_n: f64,
    /// Push direction in the world `x, y` plane, degrees (on one position coordinate: 0 or
    /// 180).
    pub push_dir_deg: f64,
    /// Push start, s.
    pub push_start: f64,
    /// Initial position offset, m (`x, y`; `y` unused on planar systems).
    pub offset: [f64; 2],
    /// Seed of the trial's sensor noise.
    pub noise_seed: u64,
}

impl Draw {
    /// Trial `trial`'s draw for a system with `nx` position coordinates and a desired motion
    /// of `duration` s. The draws happen in a fixed order, whatever the ranges (a zero range
    /// still consumes its draw), so changing one range does not reshuffle the others.
    pub fn new<P: StudyProblem>(study: &Study<P>, trial: usize, nx: usize, duration: f64) -> Self {
        Self::of(study.seed, &study.ranges, trial, nx, duration)
    }

    /// [`Draw::new`] from the parts it depends on: the study's seed and ranges, the trial's
    /// index, the system's position count and the desired motion's duration (what a shard's
    /// manifest records, so `montecarlo merge` redraws every row and compares).
    pub fn of(seed: u64, r: &Ranges, trial: usize, nx: usize, duration: f64) -> Self {
        let seed = trial_seed(seed, trial);
        let mut g = Rng::new(seed);
        let mut sym = |bound: f64| bound * (2.0 * g.uniform() - 1.0);
        let mismatch = Mismatch {
            mass: sym(r.mismatch),
            com_height: sym(r.mismatch),
            inertia: sym(r.mismatch),
        };
        // `uniform` is in (0, 1]: `1 − u` is in [0, 1).
        let push_n = r.push_max * (1.0 - g.uniform());
        let dir = 360.0 * (1.0 - g.uniform());
        let push_dir_deg = if nx == 1 {
            if dir < 180.0 { 0.0 } else { 180.0 }
        } else {
            dir
        };
        let push_start = duration * (1.0 - g.uniform());
        let mut sym = |bound: f64| bound * (2.0 * g.uniform() - 1.0);
        let offset = [sym(r.offset), if nx == 1 { 0.0 } else { sym(r.offset) }];
        Self {
            trial,
            mismatch,
            push_n,
            push_dir_deg,
            push_start,
            offset,
            noise_seed: mix(seed ^ 0xD1B5_4A32_D192_ED03),
        }
    }

    /// The plant options of the trial under `ranges`.
    pub fn plant(&self, ranges: &Ranges) -> PlantOptions {
        let (s, c) = self.push_dir_deg.to_radians().sin_cos();
        PlantOptions {
            friction: if ranges.friction {
                PlantFriction::Own
            } else {
                PlantFriction::Off
            },
            push: (ranges.push_max > 0.0).then_some(Push {
                force: [self.push_n * c, self.push_n * s],
                start: self.push_start,
                duration: ranges.push_duration,
            }),
            noise: (ranges.noise_angle_deg > 0.0 || ranges.noise_rate_deg_s > 0.0).then_some(
                Noise {
                    seed: self.noise_seed,
                    angle_std: ranges.noise_angle_deg.to_radians(),
                    rate_std: ranges.noise_rate_deg_s.to_radians(),
                },
            ),
            initial_offset: self.offset,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use shapeplan_problem::Problem;

    #[test]
    fn a_draw_depends_on_the_seed_and_index_only_and_stays_in_range() {
        let study = Study::new(Problem::default(), 100, 7).unwrap();
        let a = Draw::new(&study, 42, 2, 5.0);
        assert_eq!(a, Draw::new(&study, 42, 2, 5.0));
        assert_ne!(a, Draw::new(&study, 43, 2, 5.0));
        assert_ne!(
            a,
            Draw::new(&Study::new(Problem::default(), 100, 8).unwrap(), 42, 2, 5.0)
        );
        let r = &study.ranges;
        for i in 0..500 {
            let d = Draw::new(&study, i, 2, 5.0);
            for m in [d.mismatch.mass, d.mismatch.com_height, d.mismatch.inertia] {
                assert!(m.abs() <= r.mismatch);
            }
            assert!((0.0..r.push_max).contains(&d.push_n));
            assert!((0.0..5.0).contains(&d.push_start));
            assert!(d.offset.iter().all(|o| o.abs() <= r.offset));
        }
        // On one position coordinate the push is along it, either way.
        let dirs: Vec<f64> = (0..50)
            .map(|i| Draw::new(&study, i, 1, 5.0).push_dir_deg)
            .collect();
        assert!(dirs.contains(&0.0) && dirs.contains(&180.0));
        assert!(dirs.iter().all(|d| *d == 0.0 || *d == 180.0));
    }
}
