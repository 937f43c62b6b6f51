//! Per-arm summaries of a comparison's runs: solved k/n, when the solved check stopped
//! them (median and inter-quartile range), the final greedy score (mean ± standard
//! deviation over seeds), and each arm's learning curve as a mean with bands over seeds on
//! one x grid shared by every arm.

use super::{Plan, RunResult};
use serde::Serialize;

/// The `q`-quantile of sorted values, interpolating linearly between the two nearest
/// (NumPy's default, "linear"; Hyndman & Fan's type 7). `None` for no values.
pub fn quantile(sorted: &[f64], q: f64) -> Option<f64> {
    let last = sorted.len().checked_sub(1)?;
    let h = q.clamp(0.0, 1.0) * last as f64;
    let (lo, frac) = (h.floor() as usize, h - h.floor());
    let hi = (lo + 1).min(last);
    Some(sorted[lo] + frac * (sorted[hi] - sorted[lo]))
}

/// A median with its inter-quartile range.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Spread {
    pub median: f64,
    pub q1: f64,
    pub q3: f64,
}

impl Spread {
    /// `None` for no values.
    pub fn of(values: impl IntoIterator<Item = f64>) -> Option<Self> {
        let mut v: Vec<f64> = values.into_iter().collect();
        v.sort_by(f64::total_cmp);
        Some(Self {
            median: quantile(&v, 0.5)?,
            q1: quantile(&v, 0.25)?,
            q3: quantile(&v, 0.75)?,
        })
    }
}

/// A mean with the population standard deviation.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct MeanStd {
    pub mean: f64,
    pub std: f64,
    /// How many values.
    pub n: usize,
}

impl MeanStd {
    /// `None` for no values.
    pub fn of(values: &[f64]) -> Option<Self> {
        let n = values.len();
        (n > 0).then(|| {
            let mean = values.iter().sum::<f64>() / n as f64;
            let var = values.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
            Self {
                mean,
                std: var.sqrt(),
                n,
            }
        })
    }
}

/// One arm's numbers.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ArmSummary {
    pub label: String,
    pub runs: usize,
    /// Runs whose greedy evaluation reached the threshold; `None` when none could say
    /// (no threshold, or no evaluation).
    pub solved: Option<usize>,
    /// Runs the solved check stopped, and when (over those runs only).
    pub stopped: usize,
    pub episodes_to_stop: Option<Spread>,
    pub steps_to_stop: Option<Spread>,
    /// Over the runs evaluated: each run's greedy mean return.
    pub greedy: Option<MeanStd>,
    pub diverged: usize,
    /// Over the runs: each run's mean training return over its last [`LAST_EPISODES`]
    /// episodes (what an online learning curve ends at: Figure 6.4's sum of rewards).
    pub last_return: Option<MeanStd>,
    /// Over the runs: each run's mean of the environment's per-episode measure over its
    /// last [`LAST_EPISODES`] episodes (Figure 2.2's % optimal action); `None` without one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub last_metric: Option<MeanStd>,
}

/// The episodes at the end of each run that `last_return` and `last_metric` average.
pub const LAST_EPISODES: usize = 100;

/// The mean of a series' last [`LAST_EPISODES`] values (`None` when empty).
fn tail_mean(values: &[f64]) -> Option<f64> {
    let tail = &values[values.len().saturating_sub(LAST_EPISODES)..];
    (!tail.is_empty()).then(|| tail.iter().sum::<f64>() / tail.len() as f64)
}

impl ArmSummary {
    fn of(label: &str, runs: &[&RunResult]) -> Self {
        let known: Vec<bool> = runs.iter().filter_map(|r| r.solved).collect();
        let stops: Vec<_> = runs.iter().filter_map(|r| r.stopped_at).collect();
        let greedy: Vec<f64> = runs
            .iter()
            .filter_map(|r| r.eval.map(|e| e.mean_return))
            .collect();
        Self {
            label: label.to_string(),
            runs: runs.len(),
            solved: (!known.is_empty()).then(|| known.iter().filter(|s| **s).count()),
            stopped: stops.len(),
            episodes_to_stop: Spread::of(stops.iter().map(|s| s.episode as f64)),
            steps_to_stop: Spread::of(stops.iter().map(|s| s.env_steps as f64)),
            greedy: MeanStd::of(&greedy),
            diverged: runs.iter().filter(|r| r.diverged.is_some()).count(),
            last_return: MeanStd::of(
                &runs
                    .iter()
                    .filter_map(|r| tail_mean(&r.returns))
                    .collect::<Vec<_>>(),
            ),
            last_metric: MeanStd::of(
                &runs
                    .iter()
                    .filter_map(|r| r.metric.as_ref().and_then(|m| tail_mean(&m.values)))
                    .collect::<Vec<_>>(),
            ),
        }
    }
}

/// At most this many points on a curve's x grid.
pub const CURVE_POINTS: usize = 200;
/// The smallest smoothing window, in episodes.
pub const MIN_WINDOW: usize = 10;

/// Learning curves on one grid of training episodes. A run's value at episode `x` is the
/// mean return of its `window` training episodes up to `x`. A run that ended before `x`
/// (stopped solved, or a step budget spent in fewer episodes) counts from then on with its
/// final greedy evaluation — what its kept network scores — so that finishing early neither
/// drops it out of its arm's mean nor leaves it at a training return that still explores
/// (its last value when it was not evaluated).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Curves {
    /// Episodes, increasing, ending at the longest run's count.
    pub x: Vec<usize>,
    pub window: usize,
    /// Whether some run ended before the last x (and counts with its greedy score after).
    pub carried: bool,
    /// One per arm, in arm order.
    pub arms: Vec<Band>,
}

/// An arm's curve: at each x, over its runs, the mean, the extremes and the quartiles.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Band {
    pub mean: Vec<f64>,
    pub min: Vec<f64>,
    pub max: Vec<f64>,
    pub q1: Vec<f64>,
    pub q3: Vec<f64>,
}

/// A run's training returns.
fn returns(run: &RunResult) -> &[f64] {
    &run.returns
}

impl Curves {
    /// The returns' curves. `None` when no run finished an episode.
    fn of(plan: &Plan, runs: &[RunResult]) -> Option<Self> {
        Self::of_series(plan, runs, returns, |r| r.eval.map(|e| e.mean_return))
    }

    /// The curves of one per-episode series of each run; a run that ended early counts on
    /// with `after_end` (its last window's mean where that is `None`). `None` when no run
    /// has a value.
    fn of_series(
        plan: &Plan,
        runs: &[RunResult],
        series: fn(&RunResult) -> &[f64],
        after_end: impl Fn(&RunResult) -> Option<f64>,
    ) -> Option<Self> {
        let longest = runs.iter().map(|r| series(r).len()).max().filter(|n| *n > 0)?;
        let points = longest.min(CURVE_POINTS);
        let x: Vec<usize> = (1..=points).map(|i| (longest * i).div_ceil(points)).collect();
        let window = longest.div_ceil(points).max(MIN_WINDOW);
        let value = |run: &RunResult, at: usize| {
            let values = series(run);
            if let Some(carried) = after_end(run).filter(|_| at > values.len()) {
                return carried;
            }
            let end = at.min(values.len());
            let slice = &values[end.saturating_sub(window)..end];
            slice.iter().sum::<f64>() / slice.len() as f64
        };
        let arms = (0..plan.arms.len())
            .map(|arm| {
                let mine: Vec<&RunResult> = runs
                    .iter()
                    .filter(|r| r.arm == arm && !series(r).is_empty())
                    .collect();
                let mut band = Band {
                    mean: Vec::new(),
                    min: Vec::new(),
                    max: Vec::new(),
                    q1: Vec::new(),
                    q3: Vec::new(),
                };
                for &at in &x {
                    let mut v: Vec<f64> = mine.iter().map(|r| value(r, at)).collect();
                    v.sort_by(f64::total_cmp);
                    let Some(MeanStd { mean, .. }) = MeanStd::of(&v) else {
                        continue;
                    };
                    band.mean.push(mean);
                    band.min.push(v[0]);
                    band.max.push(v[v.len() - 1]);
                    band.q1.push(quantile(&v, 0.25).expect("not empty"));
                    band.q3.push(quantile(&v, 0.75).expect("not empty"));
                }
                band
            })
            .collect();
        Some(Self {
            carried: runs
                .iter()
                .any(|r| !series(r).is_empty() && series(r).len() < longest),
            x,
            window,
            arms,
        })
    }
}

/// The curves of the environment's per-episode measure (% optimal action, % left from A),
/// on the same rule as the returns' but with no greedy score after a run's end: a run that
/// ended early keeps its last window's mean.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MetricCurves {
    /// The measure's name (`optimal`, `left`).
    pub name: String,
    pub curves: Curves,
}

/// A run's per-episode measure (none when its environment has no measure).
fn metric_values(run: &RunResult) -> &[f64] {
    run.metric.as_ref().map_or(&[], |m| &m.values)
}

impl MetricCurves {
    /// `None` when the environment measures nothing.
    fn of(plan: &Plan, runs: &[RunResult]) -> Option<Self> {
        let name = runs.iter().find_map(|r| r.metric.as_ref())?.name.clone();
        Some(Self {
            name,
            curves: Curves::of_series(plan, runs, metric_values, |_| None)?,
        })
    }
}

/// A comparison's summary: one row per arm and the curves.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    pub arms: Vec<ArmSummary>,
    pub curves: Option<Curves>,
    /// The environment's per-episode measure, when it has one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub metric: Option<MetricCurves>,
}

impl Summary {
    /// Summarises `runs` (each of the plan's, in run order, as [`super::merge`] checks).
    pub fn of(plan: &Plan, runs: &[RunResult]) -> Self {
        let arms = plan
            .arms
            .iter()
            .enumerate()
            .map(|(i, arm)| {
                let mine: Vec<&RunResult> = runs.iter().filter(|r| r.arm == i).collect();
                ArmSummary::of(&arm.label, &mine)
            })
            .collect();
        Self {
            arms,
            curves: Curves::of(plan, runs),
            metric: MetricCurves::of(plan, runs),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_interpolate_as_numpy_does() {
        let v = [1.0, 2.0, 3.0, 4.0];
        assert_eq!(quantile(&v, 0.5), Some(2.5));
        assert_eq!(quantile(&v, 0.25), Some(1.75));
        assert_eq!(quantile(&v, 0.75), Some(3.25));
        assert_eq!(quantile(&v, 0.0), Some(1.0));
        assert_eq!(quantile(&v, 1.0), Some(4.0));
        assert_eq!(quantile(&[7.0], 0.25), Some(7.0));
        assert_eq!(quantile(&[], 0.5), None);
    }

    #[test]
    fn mean_and_population_std() {
        let m = MeanStd::of(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]).expect("values");
        assert_eq!((m.mean, m.std, m.n), (5.0, 2.0, 8));
        assert_eq!(MeanStd::of(&[]), None);
    }
}
