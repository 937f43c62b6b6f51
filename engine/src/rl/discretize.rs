//! Bucketing a continuous observation into a state index, so that a tabular agent can run
//! on CartPole. This is the scheme of the classic bucketed CartPole Q-learner:
//! per dimension, `ratio = (x − low) / (high − low)`, bucket `round((buckets − 1) · ratio)`
//! clamped to `0..buckets` (Python's `round`: ties to even), and the buckets of all
//! dimensions combined into one index, the first dimension varying slowest. A dimension
//! with one bucket is ignored; with `n` buckets the two outer buckets are half as wide as
//! the inner ones and also catch everything beyond the bounds.

/// Default buckets for CartPole: `x` and `x_dot` ignored, `theta` 6, `theta_dot` 12.
pub const CARTPOLE_BUCKETS: [usize; 4] = [1, 1, 6, 12];

/// Default bounds for CartPole `(low, high)` per dimension: x ±2.4, x_dot ±0.5,
/// theta ±12° (the termination angle), theta_dot ±50°/s.
pub fn cartpole_bounds() -> Vec<(f64, f64)> {
    let theta = 12.0 * 2.0 * std::f64::consts::PI / 360.0;
    let theta_dot = 50.0 * 2.0 * std::f64::consts::PI / 360.0;
    vec![(-2.4, 2.4), (-0.5, 0.5), (-theta, theta), (-theta_dot, theta_dot)]
}

/// Maps a vector observation to one of `n_states()` indices.
#[derive(Clone, Debug, PartialEq)]
pub struct Discretizer {
    buckets: Vec<usize>,
    bounds: Vec<(f64, f64)>,
}

impl Discretizer {
    /// `buckets[i] ≥ 1` buckets between `bounds[i].0 < bounds[i].1`.
    pub fn new(buckets: Vec<usize>, bounds: Vec<(f64, f64)>) -> Result<Self, String> {
        if buckets.len() != bounds.len() {
            return Err(format!(
                "{} bucket counts but {} bounds: give one of each per observation dimension",
                buckets.len(),
                bounds.len()
            ));
        }
        if let Some(i) = buckets.iter().position(|&b| b == 0) {
            return Err(format!("dimension {i} has 0 buckets: each needs at least 1"));
        }
        if let Some(i) = bounds
            .iter()
            .position(|(lo, hi)| !(lo < hi && lo.is_finite() && hi.is_finite()))
        {
            return Err(format!(
                "dimension {i} has bounds {} .. {}: the low bound must be below the high one, both finite",
                bounds[i].0, bounds[i].1
            ));
        }
        let states = buckets.iter().try_fold(1usize, |acc, &b| acc.checked_mul(b));
        if states.is_none_or(|n| n > 10_000_000) {
            return Err(format!(
                "{} buckets make too many states for a table (at most 10,000,000)",
                buckets
                    .iter()
                    .map(|b| b.to_string())
                    .collect::<Vec<_>>()
                    .join("×")
            ));
        }
        Ok(Self { buckets, bounds })
    }

    /// Parses `--set bounds=...`: either one number per dimension (symmetric, `±b`) or a
    /// `low,high` pair per dimension.
    pub fn parse_bounds(values: &[f64], dims: usize) -> Result<Vec<(f64, f64)>, String> {
        if values.len() == dims {
            Ok(values.iter().map(|&b| (-b.abs(), b.abs())).collect())
        } else if values.len() == 2 * dims {
            Ok(values.chunks(2).map(|c| (c[0], c[1])).collect())
        } else {
            Err(format!(
                "{dims} numbers (±bound per dimension) or {} (low,high per dimension)",
                2 * dims
            ))
        }
    }

    pub fn buckets(&self) -> &[usize] {
        &self.buckets
    }

    pub fn bounds(&self) -> &[(f64, f64)] {
        &self.bounds
    }

    pub fn n_states(&self) -> usize {
        self.buckets.iter().product()
    }

    /// The bucket of each dimension.
    pub fn bucket_of(&self, dim: usize, x: f64) -> usize {
        let n = self.buckets[dim];
        if n == 1 {
            return 0;
        }
        let (low, high) = self.bounds[dim];
        let ratio = (x - low) / (high - low);
        let bucket = ((n - 1) as f64 * ratio).round_ties_even();
        if bucket.is_nan() {
            0
        } else {
            bucket.clamp(0.0, (n - 1) as f64) as usize
        }
    }

    /// The state index of an observation (dimensions beyond the configured ones are ignored).
    pub fn index(&self, obs: &[f64]) -> usize {
        self.buckets.iter().enumerate().fold(0, |index, (dim, &n)| {
            index * n + self.bucket_of(dim, obs.get(dim).copied().unwrap_or(0.0))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn buckets_round_to_the_nearest_and_clamp() {
        let d = Discretizer::new(vec![1, 5], vec![(-1.0, 1.0), (-1.0, 1.0)]).unwrap();
        assert_eq!(d.n_states(), 5);
        assert_eq!(d.index(&[100.0, -1.0]), 0);
        assert_eq!(d.index(&[0.0, -0.74]), 1); // 4 · 0.13 = 0.52 → 1
        assert_eq!(d.index(&[0.0, 0.0]), 2);
        assert_eq!(d.index(&[0.0, 5.0]), 4);
        assert_eq!(d.index(&[0.0, -5.0]), 0);
    }

    #[test]
    fn dimensions_combine_first_slowest() {
        let d = Discretizer::new(vec![2, 3], vec![(0.0, 1.0), (0.0, 1.0)]).unwrap();
        assert_eq!(d.index(&[1.0, 0.0]), 3);
        assert_eq!(d.index(&[1.0, 1.0]), 5);
        assert_eq!(d.index(&[0.0, 0.5]), 1);
    }

    #[test]
    fn refuses_bad_shapes() {
        assert!(Discretizer::new(vec![1, 2], vec![(0.0, 1.0)]).is_err());
        assert!(Discretizer::new(vec![0], vec![(0.0, 1.0)]).is_err());
        assert!(Discretizer::new(vec![3], vec![(1.0, 0.0)]).is_err());
        assert_eq!(
            Discretizer::parse_bounds(&[1.0, 2.0], 2).unwrap(),
            vec![(-1.0, 1.0), (-2.0, 2.0)]
        );
        assert!(Discretizer::parse_bounds(&[1.0, 2.0, 3.0], 2).is_err());
    }

    #[test]
    fn default_cartpole_shape() {
        let d = Discretizer::new(CARTPOLE_BUCKETS.to_vec(), cartpole_bounds()).unwrap();
        assert_eq!(d.n_states(), 72);
        assert_eq!(d.index(&[0.0, 0.0, 0.0, 0.0]), d.index(&[2.0, -0.4, 0.0, 0.0]));
    }
}
