//! Per-episode records, moving averages and evaluation results.

use crate::rl::agents::Agent;
use crate::rl::env::{Env, EpisodeMetric};

/// The environment's measure of the episode just ended ([`Env::episode_metric`]); the
/// measures of what has been learned read the agent's state values as it shows them.
pub fn episode_metric(env: &dyn Env, agent: &mut dyn Agent) -> Option<EpisodeMetric> {
    env.episode_metric(&mut |obs| agent.inspect(obs).state_values)
}

/// One finished training episode.
#[derive(Clone, Debug, PartialEq)]
pub struct EpisodeRecord {
    /// 1-based.
    pub episode: usize,
    pub ret: f64,
    pub length: usize,
    pub success: bool,
    pub mean_abs_td_error: Option<f64>,
    pub mean_loss: Option<f64>,
    /// What the agent reports at the episode's end (`epsilon`, ...).
    pub report: Vec<(&'static str, f64)>,
    /// The environment's measure of the episode, if it has one ([`crate::rl::env::Env::episode_metric`]).
    pub metric: Option<EpisodeMetric>,
}

/// How many of the latest episode records a session keeps by default: enough for every
/// chart and moving average, and a bounded memory however long the tutor runs at full
/// speed (a record is about 150 bytes; tens of millions of Taxi episodes would not fit).
pub const KEPT_EPISODES: usize = 10_000;

/// Everything a run has recorded so far: a count of all episodes, and the records of the
/// latest ones (all of them after [`Metrics::keep_all`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Metrics {
    /// The latest records, oldest first; between `keep` and `2 * keep` of them once full
    /// (trimmed in halves so that pushing stays O(1) amortised).
    records: Vec<EpisodeRecord>,
    episode_count: usize,
    keep: Option<usize>,
    pub total_steps: u64,
}

impl Default for Metrics {
    fn default() -> Self {
        Self {
            records: Vec::new(),
            episode_count: 0,
            keep: Some(KEPT_EPISODES),
            total_steps: 0,
        }
    }
}

impl Metrics {
    /// From now on, keep every record (none is dropped any more).
    pub fn keep_all(&mut self) {
        self.keep = None;
    }

    pub fn push(&mut self, record: EpisodeRecord) {
        self.episode_count += 1;
        self.records.push(record);
        if let Some(keep) = self.keep
            && self.records.len() >= 2 * keep
        {
            self.records.drain(..self.records.len() - keep);
        }
    }

    /// How many episodes have finished.
    pub fn episode_count(&self) -> usize {
        self.episode_count
    }

    /// The records kept: the latest [`KEPT_EPISODES`] at least (all, after `keep_all`).
    pub fn recent(&self) -> &[EpisodeRecord] {
        &self.records
    }

    /// The record of the episode that finished last.
    pub fn last(&self) -> Option<&EpisodeRecord> {
        self.records.last()
    }

    /// The mean return of the last `window` episodes (fewer at the start), `None` before any.
    pub fn moving_average(&self, window: usize) -> Option<f64> {
        let n = self.records.len().min(window);
        (n > 0).then(|| {
            self.records[self.records.len() - n..]
                .iter()
                .map(|e| e.ret)
                .sum::<f64>()
                / n as f64
        })
    }

    /// The mean return of the `window` episodes up to and including the `n`-th (1-based;
    /// fewer at the start), `None` for `n = 0`, beyond the episodes recorded, or when that
    /// window is no longer kept.
    pub fn moving_average_at(&self, n: usize, window: usize) -> Option<f64> {
        let first = self.records.first()?.episode;
        if n < first || n > self.episode_count || window == 0 {
            return None;
        }
        let from = n.saturating_sub(window) + 1;
        if from < first && first > 1 {
            return None;
        }
        let slice = &self.records[from.max(first) - first..=n - first];
        Some(slice.iter().map(|e| e.ret).sum::<f64>() / slice.len() as f64)
    }

    /// The mean return over the last 100 episodes, Gymnasium's "solved" measure.
    pub fn mean_return_100(&self) -> Option<f64> {
        self.moving_average(100)
    }
}

/// The outcome of a greedy evaluation.
#[derive(Clone, Debug, PartialEq)]
pub struct EvalResult {
    pub episodes: usize,
    pub mean_return: f64,
    /// Population standard deviation.
    pub std_return: f64,
    pub success_rate: f64,
    pub mean_length: f64,
    pub returns: Vec<f64>,
}

impl EvalResult {
    pub fn from_episodes(returns: Vec<f64>, lengths: Vec<usize>, successes: usize) -> Self {
        let n = returns.len().max(1) as f64;
        let mean = returns.iter().sum::<f64>() / n;
        let var = returns.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / n;
        Self {
            episodes: returns.len(),
            mean_return: mean,
            std_return: var.sqrt(),
            success_rate: successes as f64 / n,
            mean_length: lengths.iter().sum::<usize>() as f64 / n,
            returns,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(episode: usize, ret: f64) -> EpisodeRecord {
        EpisodeRecord {
            episode,
            ret,
            length: 1,
            success: false,
            mean_abs_td_error: None,
            mean_loss: None,
            report: Vec::new(),
            metric: None,
        }
    }

    #[test]
    fn moving_averages_cover_the_window_ending_at_an_episode() {
        let mut m = Metrics::default();
        for i in 1..=5 {
            m.push(record(i, i as f64));
        }
        assert_eq!(m.moving_average_at(0, 3), None);
        assert_eq!(m.moving_average_at(1, 3), Some(1.0));
        assert_eq!(m.moving_average_at(4, 3), Some(3.0));
        assert_eq!(m.moving_average_at(5, 100), Some(3.0));
        assert_eq!(m.moving_average_at(6, 3), None);
        assert_eq!(m.moving_average(2), Some(4.5));
    }

    #[test]
    fn keeps_a_bounded_tail_but_counts_every_episode() {
        let mut m = Metrics::default();
        let n = 3 * KEPT_EPISODES + 7;
        for i in 1..=n {
            m.push(record(i, i as f64));
        }
        assert_eq!(m.episode_count(), n);
        assert!(m.recent().len() >= KEPT_EPISODES && m.recent().len() < 2 * KEPT_EPISODES);
        assert_eq!(m.last().map(|r| r.episode), Some(n));
        assert_eq!(m.moving_average(2), Some(n as f64 - 0.5));
        assert_eq!(m.moving_average_at(n, 3), Some(n as f64 - 1.0));
        assert_eq!(m.moving_average_at(5, 3), None);

        let mut all = Metrics::default();
        all.keep_all();
        for i in 1..=n {
            all.push(record(i, 1.0));
        }
        assert_eq!(all.recent().len(), n);
        assert_eq!(all.moving_average_at(5, 3), Some(1.0));
    }
}
