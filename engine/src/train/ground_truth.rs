//! The learned values against the exact ones. For a tabular agent on an environment with a
//! transition table, value iteration on that table (`rl::planning`, at the agent's γ) gives
//! Q*; this module keeps Q*, how often each state was visited, and the RMS error
//! √(mean (Q − Q*)²) at episode ends, and lays the per-state error out as a grid for the
//! tutor's ground-truth view. Q-learning's Q converges to Q* (Sutton & Barto 2nd ed. §6.5);
//! SARSA's to the values of its ε-greedy policy (§6.4), which the view shows as a gap that
//! stays.

use crate::rl::env::{Frame, Obs};
use crate::rl::planning::{self, Method, Planner, Policy};
use crate::rl::tabular::TabularModel;

/// The RMS series keeps at most this many points: when full, every other point goes and
/// points are taken half as often, so the series always spans the whole run (from the
/// untrained table on).
pub const SERIES_POINTS: usize = 256;

/// Values this close count as one (the greedy action is optimal when its Q* is this close
/// to V*).
const OPTIMAL_TOLERANCE: f64 = 1e-6;

/// The sweep cap for Q*: far more than any course problem needs at γ < 1; at γ = 1 a
/// problem that does not converge within it has no Q* to show.
const TRUTH_SWEEPS: usize = 100_000;

/// Q* of a model at `gamma`, row-major `n_states × n_actions`.
pub fn q_star(model: &TabularModel, gamma: f64) -> Result<Vec<f64>, String> {
    let mut planner = Planner::new(Method::ValueIteration, gamma, 1e-10, Policy::Uniform);
    let report = planner.run(model, TRUTH_SWEEPS).map_err(|e| e.to_string())?;
    Ok((0..model.n_states())
        .flat_map(|s| planning::q_values(model, s, gamma, &report.values))
        .collect())
}

/// The states an agent acts in: the start states and everything reachable from them
/// without ending the episode (a state entered only by an ending step is never acted in,
/// so its Q stays 0 whatever its Q* is; Taxi's "delivered" states are such).
pub fn acting_states(model: &TabularModel) -> Vec<bool> {
    let mut seen = vec![false; model.n_states()];
    let mut stack: Vec<usize> = model.initial_distribution().iter().map(|&(s, _)| s).collect();
    for &s in &stack {
        seen[s] = true;
    }
    while let Some(s) = stack.pop() {
        for a in 0..model.n_actions() {
            for t in model.outcomes(s, a) {
                if t.prob > 0.0 && !t.terminated && !seen[t.next] {
                    seen[t.next] = true;
                    stack.push(t.next);
                }
            }
        }
    }
    seen
}

/// `max_a |Q(s,a) − Q*(s,a)|` for every state.
pub fn state_errors(q: &[f64], q_star: &[f64], n_actions: usize) -> Vec<f64> {
    q.chunks(n_actions.max(1))
        .zip(q_star.chunks(n_actions.max(1)))
        .map(|(q, qs)| q.iter().zip(qs).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max))
        .collect()
}

/// √(mean (Q − Q*)²) over every legal action of the states an agent acts in (`legal[s]`:
/// how many actions state `s` allows, the first ones; MaxBias's A allows 2 of B's 10, and
/// counting A's 8 illegal cells, always 0 off, would shrink the mean).
pub fn rms_error(q: &[f64], q_star: &[f64], n_actions: usize, acting: &[bool], legal: &[usize]) -> f64 {
    let (mut sum, mut n) = (0.0, 0usize);
    for (s, (q, qs)) in q.chunks(n_actions).zip(q_star.chunks(n_actions)).enumerate() {
        if acting.get(s).copied().unwrap_or(true) {
            let k = legal.get(s).copied().unwrap_or(q.len()).min(q.len());
            sum += q[..k].iter().zip(qs).map(|(a, b)| (a - b) * (a - b)).sum::<f64>();
            n += k;
        }
    }
    if n == 0 { 0.0 } else { (sum / n as f64).sqrt() }
}

/// A session's ground truth: Q* at the γ it was computed for, visit counts, the RMS series.
#[derive(Clone, Debug)]
pub struct GroundTruth {
    pub gamma: f64,
    /// Q*, or why there is none (value iteration did not converge).
    pub q_star: Result<Vec<f64>, String>,
    pub n_actions: usize,
    pub acting: Vec<bool>,
    /// How many actions each state allows (all of them but on MaxBias).
    pub legal: Vec<usize>,
    /// Times each state was acted in.
    pub visits: Vec<u64>,
    /// `(episodes finished, RMS error)`, one point every `stride` episodes.
    pub series: Vec<(usize, f64)>,
    stride: usize,
}

impl GroundTruth {
    pub fn new(model: &TabularModel, gamma: f64) -> Self {
        Self {
            gamma,
            q_star: q_star(model, gamma),
            n_actions: model.n_actions(),
            acting: acting_states(model),
            legal: (0..model.n_states()).map(|s| model.legal(s)).collect(),
            visits: vec![0; model.n_states()],
            series: Vec::new(),
            stride: 1,
        }
    }

    /// Counts a step taken in `obs`.
    pub fn visit(&mut self, obs: &Obs) {
        if let Some(v) = obs.as_discrete().and_then(|s| self.visits.get_mut(s)) {
            *v += 1;
        }
    }

    /// Records the RMS error of `q` after `episode` episodes (every `stride`-th episode).
    pub fn record(&mut self, episode: usize, q: &[f64]) {
        let Ok(q_star) = &self.q_star else {
            return;
        };
        if q.len() != q_star.len() || !episode.is_multiple_of(self.stride) {
            return;
        }
        self.series.push((
            episode,
            rms_error(q, q_star, self.n_actions, &self.acting, &self.legal),
        ));
        if self.series.len() >= SERIES_POINTS {
            // The even points stay (the first, the untrained table, among them): they are
            // the ones a stride twice as long would have taken.
            let kept: Vec<(usize, f64)> = self.series.iter().copied().step_by(2).collect();
            self.series = kept;
            self.stride *= 2;
        }
    }

    /// The view of `q` (the agent's table now) for a screen: the grid of errors, visits and
    /// greedy arrows laid out like `frame`.
    pub fn view(&self, q: &[f64], frame: &Frame) -> TruthView {
        let layout = Layout::of(frame, self.visits.len());
        let mut view = TruthView {
            gamma: self.gamma,
            nrow: layout.nrow,
            ncol: layout.ncol,
            caption: layout.caption.clone(),
            series: self.series.clone(),
            ..TruthView::default()
        };
        let q_star = match &self.q_star {
            Ok(q_star) if q_star.len() == q.len() => q_star,
            Ok(_) => {
                view.unavailable = Some("the agent's table does not match the environment's".into());
                return view;
            }
            Err(why) => {
                view.unavailable = Some(format!("no exact values at γ = {}: {why}", self.gamma));
                return view;
            }
        };
        let n_actions = self.n_actions;
        let errors = state_errors(q, q_star, n_actions);
        view.rms = Some(rms_error(q, q_star, n_actions, &self.acting, &self.legal));
        for state in &layout.states {
            let row = &q[state * n_actions..(state + 1) * n_actions];
            let best_star = q_star[state * n_actions..(state + 1) * n_actions]
                .iter()
                .copied()
                .fold(f64::NEG_INFINITY, f64::max);
            let greedy = argmax_all(row);
            let optimal = greedy
                .iter()
                .all(|&a| q_star[state * n_actions + a] >= best_star - OPTIMAL_TOLERANCE);
            view.cells.push(TruthCell {
                state: *state,
                error: errors[*state],
                visits: self.visits[*state],
                greedy,
                optimal,
                acted_in: self.acting[*state],
            });
        }
        view
    }
}

/// Every action within [`planning::TIE_TOLERANCE`] of the best.
fn argmax_all(q: &[f64]) -> Vec<usize> {
    let best = q.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (0..q.len())
        .filter(|&a| q[a] >= best - planning::TIE_TOLERANCE)
        .collect()
}

/// Which state each cell of the view shows.
struct Layout {
    nrow: usize,
    ncol: usize,
    states: Vec<usize>,
    caption: Option<String>,
}

impl Layout {
    fn of(frame: &Frame, n_states: usize) -> Layout {
        match frame {
            Frame::Grid(g) if g.nrow * g.ncol == n_states => Layout {
                nrow: g.nrow,
                ncol: g.ncol,
                states: (0..n_states).collect(),
                caption: None,
            },
            // Taxi's 500 states are 25 taxi squares × 5 passenger places × 4 destinations
            // (Gymnasium's encoding): the view shows the 25 squares for the passenger and
            // destination of now.
            Frame::Taxi(t) if n_states == 500 => {
                let names = ["R", "G", "Y", "B", "the taxi"];
                let at = names[t.passenger.min(4)];
                let to = names[t.destination.min(3)];
                Layout {
                    nrow: 5,
                    ncol: 5,
                    states: (0..25)
                        .map(|square| (square * 5 + t.passenger.min(4)) * 4 + t.destination.min(3))
                        .collect(),
                    caption: Some(format!("taxi squares, passenger at {at}, to {to}")),
                }
            }
            _ => {
                let ncol = (n_states as f64).sqrt().ceil().max(1.0) as usize;
                Layout {
                    nrow: n_states.div_ceil(ncol),
                    ncol,
                    states: (0..n_states).collect(),
                    caption: Some("states in order, row by row".to_string()),
                }
            }
        }
    }
}

/// One cell of the ground-truth view.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TruthCell {
    pub state: usize,
    /// `max_a |Q(s,a) − Q*(s,a)|`.
    pub error: f64,
    pub visits: u64,
    /// The learned greedy actions (every tied one).
    pub greedy: Vec<usize>,
    /// Every learned greedy action is optimal under Q*.
    pub optimal: bool,
    /// An agent can act in this state (not entered only by ending an episode).
    pub acted_in: bool,
}

/// What the ground-truth view draws, as plain data.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TruthView {
    pub gamma: f64,
    pub nrow: usize,
    pub ncol: usize,
    /// Row-major, `nrow × ncol` cells at most (the last row of a list may be short).
    pub cells: Vec<TruthCell>,
    /// What the cells are, when they are not the environment's own grid.
    pub caption: Option<String>,
    /// √(mean (Q − Q*)²) now.
    pub rms: Option<f64>,
    pub series: Vec<(usize, f64)>,
    /// Why there is nothing to compare with.
    pub unavailable: Option<String>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_series_halves_and_keeps_spanning_the_run() {
        let model = crate::rl::envs::make("FrozenLake-v1", &[])
            .expect("frozen lake")
            .tabular()
            .expect("a table")
            .clone();
        let mut truth = GroundTruth::new(&model, 0.9);
        let q = vec![0.0; 64];
        for episode in 1..=10 * SERIES_POINTS {
            truth.record(episode, &q);
        }
        assert!(truth.series.len() < SERIES_POINTS);
        assert!(truth.series.len() >= SERIES_POINTS / 4);
        let last = truth.series.last().expect("points").0;
        assert!(last > 9 * SERIES_POINTS, "the last point is at episode {last}");
        assert!(truth.series.windows(2).all(|w| w[0].0 < w[1].0));
    }

    #[test]
    fn states_entered_only_by_ending_are_not_acted_in() {
        let model = crate::rl::envs::make("FrozenLake-v1", &[])
            .expect("frozen lake")
            .tabular()
            .expect("a table")
            .clone();
        let acting = acting_states(&model);
        // The 4x4 map's holes (5, 7, 11, 12) and goal (15) end the episode.
        for s in [5, 7, 11, 12, 15] {
            assert!(!acting[s], "state {s}");
        }
        assert!(acting[0] && acting[14]);
    }
    /// MaxBias's A allows 2 of the 10 actions: an error of 1 on every legal cell is an RMS
    /// of exactly 1, not less for A's 8 cells that cannot be wrong.
    #[test]
    fn the_rms_counts_only_legal_actions() {
        let model = crate::rl::envs::make("MaxBias", &[])
            .expect("max bias")
            .tabular()
            .expect("a table")
            .clone();
        let truth = GroundTruth::new(&model, 1.0);
        let q_star = truth.q_star.clone().expect("Q*");
        let k = truth.n_actions;
        let q: Vec<f64> = q_star
            .iter()
            .enumerate()
            .map(|(i, &v)| if i % k < truth.legal[i / k] { v + 1.0 } else { v })
            .collect();
        let rms = rms_error(&q, &q_star, k, &truth.acting, &truth.legal);
        assert!((rms - 1.0).abs() < 1e-12, "{rms}");
    }
}
