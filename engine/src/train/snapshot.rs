//! What the UI draws of the training, as plain data: the [`Snapshot`] a runner describes
//! itself with, and the small types inside it. The UI reads training only through this
//! module, so the engine types a view draws are re-exported here.

use crate::rl::params::{ParamSpec, ParamValue};
use crate::train::EvalResult;

pub use crate::rl::agents::{AgentView, Explanation, FilterMaps};
pub use crate::rl::env::{
    BlackjackFrame, CartPoleFrame, Cell, DiceFrame, Frame, GridFrame, MinAtarFrame, Obs, TaxiFrame,
    TextFrame, WalkFrame,
};
pub use crate::rl::planning::BackupExplanation;
pub use crate::train::compare::live::Progress as CompareProgress;
pub use crate::train::compare::summary::{ArmSummary, Band, Curves, MeanStd, Spread, Summary};
pub use crate::train::compare::{Arm, Budget as CompareBudget, Plan, Varied};
pub use crate::train::ground_truth::{TruthCell, TruthView};

/// Episodes of history a snapshot carries for the charts (a rolling window).
pub const HISTORY: usize = 600;

/// The speeds `+`/`-` step through, in environment steps (or sweeps) per second.
pub const SPEEDS: &[u32] = &[1, 2, 5, 10, 30, 100, 300, 1000, 3000, 10_000];

/// How fast training runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Speed {
    /// This many steps (or planner sweeps) per second.
    PerSecond(u32),
    /// As fast as the machine goes, one snapshot per frame.
    Full,
}

impl Speed {
    pub fn faster(self) -> Speed {
        match self {
            Speed::Full => Speed::Full,
            Speed::PerSecond(s) => match SPEEDS.iter().find(|&&x| x > s) {
                Some(&x) => Speed::PerSecond(x),
                None => Speed::Full,
            },
        }
    }

    pub fn slower(self) -> Speed {
        match self {
            Speed::Full => Speed::PerSecond(*SPEEDS.last().expect("speeds")),
            Speed::PerSecond(s) => Speed::PerSecond(
                SPEEDS
                    .iter()
                    .rev()
                    .find(|&&x| x < s)
                    .copied()
                    .unwrap_or(SPEEDS[0]),
            ),
        }
    }

    pub fn label(self) -> String {
        match self {
            Speed::Full => "full".to_string(),
            Speed::PerSecond(s) => format!("{s}/s"),
        }
    }
}

/// Whether training runs.
#[derive(Clone, Debug, PartialEq, Default)]
pub enum Status {
    #[default]
    Paused,
    Running,
    /// The planner's values stopped changing (delta < θ).
    Converged,
    /// The numbers blew up; the message says what to lower.
    Diverged(String),
    /// The solved check found the agent solved at this episode: learning is paused and
    /// the best network kept is the agent now (`stop_when_solved = false` trains on).
    Solved(usize),
    /// The setup could not be built; the message says why.
    Failed(String),
}

impl Status {
    pub fn label(&self) -> &'static str {
        match self {
            Status::Paused => "paused",
            Status::Running => "running",
            Status::Converged => "converged",
            Status::Diverged(_) => "diverged",
            Status::Solved(_) => "solved",
            Status::Failed(_) => "error",
        }
    }
}

/// The bound on |Q| a Q-value view shows beside the values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QBound {
    /// The largest |reward| the environment gives.
    pub r_max: f64,
    pub gamma: f64,
}

impl QBound {
    /// r_max/(1−γ).
    pub fn bound(&self) -> f64 {
        self.r_max / (1.0 - self.gamma)
    }
}

/// One hyperparameter with its current value.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamRow {
    pub spec: ParamSpec,
    pub value: ParamValue,
}

/// Where a hyperparameter was changed, for the chart's marker.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamMark {
    /// The number of episodes finished when the change was made.
    pub episode: usize,
    pub label: String,
}

/// What a planner shows: values, the greedy policy (every tied best action), the last
/// sweep's largest change, and the backup of the focused state.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PlannerView {
    pub method: String,
    pub gamma: f64,
    pub theta: f64,
    pub sweeps: usize,
    pub delta: Option<f64>,
    pub values: Vec<f64>,
    /// For each state, the greedy actions (more than one where they tie).
    pub policy: Vec<Vec<usize>>,
    /// States whose value changed in the last sweep.
    pub changed: Vec<usize>,
    /// The greedy (or, in policy iteration, the current) action per state, ties to the
    /// smallest action: what policy goals check.
    pub greedy: Vec<usize>,
    /// The planner has converged.
    pub done: bool,
    /// The focused state and its backup, with the numbers.
    pub focus: usize,
    pub backup: Option<BackupExplanation>,
}

/// A greedy evaluation's outcome, numbered so the UI can tell a new one from an old one.
#[derive(Clone, Debug, PartialEq)]
pub struct EvalReport {
    pub number: u64,
    pub result: EvalResult,
    /// Episodes trained when it ran.
    pub trained_episodes: usize,
    /// The run it evaluated, to replay it (agents only).
    pub history: Option<crate::train::history::RunHistory>,
}

/// One greedy episode of the trained agent (play mode's comparison).
#[derive(Clone, Debug, PartialEq)]
pub struct DemoEpisode {
    pub reset_seed: u64,
    pub steps: usize,
    /// Steps with a reward at or below −10 (Taxi's illegal pick-ups and drop-offs).
    pub penalties: usize,
    pub ret: f64,
    pub success: bool,
    pub cut_off: bool,
}

/// Everything the UI draws of the training, as plain data.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Snapshot {
    pub env_id: String,
    pub agent_kind: Option<String>,
    pub seed: u64,
    pub frame: Option<Frame>,
    pub obs: Option<Obs>,
    pub action_names: Vec<&'static str>,
    pub n_states: Option<usize>,
    pub reward_threshold: Option<f64>,
    pub max_episode_steps: Option<usize>,
    pub view: AgentView,
    /// The most any Q-value can be worth: every reward is at most r_max in size, so
    /// |Q| ≤ r_max·(1 + γ + γ² + …) = r_max/(1−γ) (Sutton & Barto 2nd ed. §3.3). `None`
    /// without a γ < 1 or a known r_max.
    pub q_bound: Option<QBound>,
    pub explanation: Option<Explanation>,
    /// What each convolution filter responds to on the current board (a Q-network that
    /// reads an image: DQN on MinAtar).
    pub filter_maps: Option<FilterMaps>,
    /// The agent's run so far, to replay it (what a `predict` pass records).
    pub run: Option<crate::train::history::RunHistory>,
    pub planner: Option<PlannerView>,
    /// Finished episodes.
    pub episodes: usize,
    pub total_steps: u64,
    /// Steps and return of the episode under way.
    pub episode_step: usize,
    pub episode_return: f64,
    pub last_action: Option<usize>,
    pub last_reward: Option<f64>,
    /// The episode number of `returns[0]` (1-based).
    pub history_start: usize,
    pub returns: Vec<f64>,
    pub lengths: Vec<f64>,
    pub losses: Vec<f64>,
    pub mean_return_100: Option<f64>,
    pub success_rate_100: Option<f64>,
    pub epsilon: Option<f64>,
    pub params: Vec<ParamRow>,
    pub marks: Vec<ParamMark>,
    /// The episode at which the solved check found the agent solved (the chart marks it).
    pub solved_at: Option<usize>,
    /// The best greedy network the checks kept: the episode and its check's mean return.
    pub best_check: Option<(usize, f64)>,
    pub status: Status,
    pub speed: Option<Speed>,
    /// The outcome of the last command worth telling (a restart, a refused value).
    pub message: Option<String>,
    pub eval: Option<EvalReport>,
    pub evaluations: u64,
    pub demo: Option<DemoEpisode>,
    /// A tabular agent's values against the exact ones (environments with a table).
    pub truth: Option<TruthView>,
    /// Counts every change, so a driver can tell a new snapshot from the last one.
    pub version: u64,
}

impl Snapshot {
    /// The value of a hyperparameter by name.
    pub fn param(&self, name: &str) -> Option<&ParamValue> {
        self.params.iter().find(|p| p.spec.name == name).map(|p| &p.value)
    }

    /// A number the lesson text or a script can ask for by name, if it exists now.
    pub fn metric(&self, name: &str) -> Option<f64> {
        let planner = self.planner.as_ref();
        match name {
            "episodes" => Some(self.episodes as f64),
            "steps" | "total_steps" => Some(self.total_steps as f64),
            "episode_step" => Some(self.episode_step as f64),
            "episode_return" => Some(self.episode_return),
            "mean_return_100" | "mean_return" => self.mean_return_100,
            "success_rate" | "success_rate_100" => self.success_rate_100,
            "last_return" => self.returns.last().copied(),
            "last_length" => self.lengths.last().copied(),
            "loss" => self.losses.last().copied(),
            "epsilon" => self
                .epsilon
                .or_else(|| self.param("epsilon").and_then(|v| v.as_f64())),
            "seed" => Some(self.seed as f64),
            "delta" => planner.and_then(|p| p.delta),
            "sweeps" => planner.map(|p| p.sweeps as f64),
            "gamma" if planner.is_some() => planner.map(|p| p.gamma),
            "theta" if planner.is_some() => planner.map(|p| p.theta),
            "eval_mean_return" => self.eval.as_ref().map(|e| e.result.mean_return),
            "eval_success_rate" => self.eval.as_ref().map(|e| e.result.success_rate),
            "solved_at" => self.solved_at.map(|e| e as f64),
            "best_check_episode" => self.best_check.map(|(e, _)| e as f64),
            "best_check_mean" => self.best_check.map(|(_, m)| m),
            "q_error_rms" => self.truth.as_ref().and_then(|t| t.rms),
            _ => {
                if let Some(v) = self.param(name).and_then(|v| v.as_f64()) {
                    return Some(v);
                }
                if let Some(rest) = name.strip_prefix("V(").and_then(|r| r.strip_suffix(')')) {
                    let s: usize = rest.trim().parse().ok()?;
                    return planner.and_then(|p| p.values.get(s).copied());
                }
                self.view
                    .scalars
                    .iter()
                    .find(|(k, _)| *k == name)
                    .map(|(_, v)| *v)
            }
        }
    }

    pub fn is_running(&self) -> bool {
        self.status == Status::Running
    }
}
#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn speeds_step_up_to_full_and_back() {
        let mut s = Speed::PerSecond(1);
        for _ in 0..SPEEDS.len() {
            s = s.faster();
        }
        assert_eq!(s, Speed::Full);
        assert_eq!(s.slower(), Speed::PerSecond(10_000));
        assert_eq!(Speed::PerSecond(1).slower(), Speed::PerSecond(1));
    }
}
