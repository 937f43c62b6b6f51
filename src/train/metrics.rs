//! Per-episode records, moving averages and evaluation results.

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
}

/// Everything a run has recorded so far.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Metrics {
    pub episodes: Vec<EpisodeRecord>,
    pub total_steps: u64,
}

impl Metrics {
    pub fn push(&mut self, record: EpisodeRecord) {
        self.episodes.push(record);
    }

    /// The mean return of the last `window` episodes (fewer at the start), `None` before any.
    pub fn moving_average(&self, window: usize) -> Option<f64> {
        let n = self.episodes.len().min(window);
        (n > 0).then(|| {
            self.episodes[self.episodes.len() - n..]
                .iter()
                .map(|e| e.ret)
                .sum::<f64>()
                / n as f64
        })
    }

    /// The mean return of the `window` episodes up to and including the `n`-th (1-based;
    /// fewer at the start), `None` for `n = 0` or beyond the episodes recorded.
    pub fn moving_average_at(&self, n: usize, window: usize) -> Option<f64> {
        if n == 0 || n > self.episodes.len() || window == 0 {
            return None;
        }
        let from = n.saturating_sub(window);
        let slice = &self.episodes[from..n];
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
}
