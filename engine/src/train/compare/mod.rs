//! Many training runs of one environment, to compare settings over seeds: a [`Plan`] of
//! arms (one hyperparameter's values, several agents, or a grid of two hyperparameters)
//! × seeds, every arm on the same seeds (common random numbers: arm A and arm B meet the
//! same environment resets and initial streams, so a difference between them is the
//! setting's, not the seeds'). `rltutor compare` and `rltutor sweep` run plans with this.
//!
//! Each run is exactly `rltutor run --env E --agent A --seed S --set …`: a fresh
//! [`Session`], trained for the budget (the agent's default unless the plan names one)
//! with the session's one solved stop, graded on the best network the checks kept when the
//! budget ran out ([`Session::graded_on_best`]), then evaluated greedily on the run's
//! evaluation seeds. Same plan, same numbers, whatever the threads or the shard split:
//! runs share nothing, and results are put back in run order.

pub mod live;
pub mod summary;

use super::{Session, SessionConfig, SessionError};
use crate::rl::agents::TrainingBudget;
use serde::{Deserialize, Serialize};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// The most runs (arms × seeds) one plan may have: the per-episode curves of every run are
/// kept in memory until the summary (a FrozenLake run's default budget is 30,000 episodes).
pub const MAX_RUNS: usize = 2000;
/// The most seeds per arm.
pub const MAX_SEEDS: u64 = 1000;
/// An arm per value: 2 to this many values (or agents).
pub const MAX_ARMS: usize = 4;

/// One setting compared: its label and what it trains.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Arm {
    /// `loss=mse`, `a2c`, `alpha=0.1 epsilon=0.3`.
    pub label: String,
    pub agent: String,
    /// Hyperparameters `name=value`, applied in order (the varied one last, so it wins).
    pub settings: Vec<(String, String)>,
}

/// What varies between the arms, for titles, tables and the sweep's rows × columns.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Varied {
    /// One hyperparameter, one arm per value.
    Param { name: String, values: Vec<String> },
    /// The agent, one arm per agent.
    Agent { agents: Vec<String> },
    /// Two hyperparameters: arm `r * columns.len() + c` has row value `r`, column value `c`.
    Grid {
        rows: String,
        row_values: Vec<String>,
        columns: String,
        column_values: Vec<String>,
    },
}

/// A training length, as `--episodes`/`--steps` give it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Budget {
    Episodes(usize),
    Steps(u64),
}

impl From<TrainingBudget> for Budget {
    fn from(b: TrainingBudget) -> Self {
        match b {
            TrainingBudget::Episodes(n) => Budget::Episodes(n),
            TrainingBudget::Steps(n) => Budget::Steps(n),
        }
    }
}

impl From<Budget> for TrainingBudget {
    fn from(b: Budget) -> Self {
        match b {
            Budget::Episodes(n) => TrainingBudget::Episodes(n),
            Budget::Steps(n) => TrainingBudget::Steps(n),
        }
    }
}

/// Everything a comparison trains. Same plan, same results.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    pub env: String,
    pub env_args: Vec<(String, String)>,
    pub varied: Varied,
    pub arms: Vec<Arm>,
    /// Every arm trains on each of these seeds.
    pub seeds: Vec<u64>,
    /// `None`: each arm's agent trains its default budget for the environment.
    pub budget: Option<Budget>,
    /// Greedy evaluation episodes after training (`run --eval-episodes`).
    pub eval_episodes: usize,
}

impl Plan {
    /// Runs in all: arms × seeds.
    pub fn total_runs(&self) -> usize {
        self.arms.len() * self.seeds.len()
    }

    /// Run `index`'s arm and seed. Runs are numbered seed by seed (all arms of the first
    /// seed, then of the next), so any slice of them covers the arms evenly.
    pub fn run_at(&self, index: usize) -> (usize, u64) {
        let arms = self.arms.len();
        (index % arms, self.seeds[index / arms])
    }

    /// The session run `index` trains, as `rltutor run` would make it.
    pub fn config(&self, index: usize) -> SessionConfig {
        let (arm, seed) = self.run_at(index);
        SessionConfig {
            load: None,
            env_id: self.env.clone(),
            env_args: self.env_args.clone(),
            agent: self.arms[arm].agent.clone(),
            settings: self.arms[arm].settings.clone(),
            seed,
        }
    }

    /// Makes every arm's session once (on the first seed), so that a bad environment,
    /// agent or value is reported, naming the arm, before anything trains.
    pub fn check(&self) -> Result<(), String> {
        for (arm, a) in self.arms.iter().enumerate() {
            Session::new(self.config(arm)).map_err(|e| format!("arm `{}`: {e}", a.label))?;
        }
        Ok(())
    }
}

/// Greedy evaluation episodes after each run unless a plan says otherwise (`run`'s default).
pub const EVAL_EPISODES: usize = 100;

impl Plan {
    /// A comparison of one hyperparameter's values or of agents, built on one run's
    /// config (the tutor's page with the student's edits, a lesson's preset): an arm of a
    /// value is `base` with `name=value` last; an arm of an agent keeps `base`'s settings
    /// when it is `base`'s agent and trains its own defaults otherwise (another agent may
    /// not have those hyperparameters). Refused, in words naming the value, when an arm
    /// cannot be made, two values are one value, or there are too few or too many arms,
    /// seeds or runs.
    pub fn from_base(
        base: &SessionConfig,
        varied: Varied,
        seeds: Vec<u64>,
        budget: Option<Budget>,
        eval_episodes: usize,
    ) -> Result<Plan, String> {
        let arms: Vec<Arm> = match &varied {
            Varied::Param { name, values } => {
                distinct_values(base, name, values)?;
                values
                    .iter()
                    .map(|v| {
                        let mut settings = base.settings.clone();
                        settings.push((name.clone(), v.clone()));
                        Arm {
                            label: format!("{name}={v}"),
                            agent: base.agent.clone(),
                            settings,
                        }
                    })
                    .collect()
            }
            Varied::Agent { agents } => {
                if let Some((i, a)) = agents
                    .iter()
                    .enumerate()
                    .find(|(i, a)| agents[..*i].iter().any(|b| b.eq_ignore_ascii_case(a)))
                {
                    return Err(format!(
                        "agent `{a}` is given twice (as agent {}); compare different agents",
                        i + 1
                    ));
                }
                agents
                    .iter()
                    .map(|a| Arm {
                        label: a.clone(),
                        agent: a.clone(),
                        settings: if *a == base.agent {
                            base.settings.clone()
                        } else {
                            Vec::new()
                        },
                    })
                    .collect()
            }
            Varied::Grid { .. } => return Err("a grid of two hyperparameters is `rltutor sweep`'s".into()),
        };
        if !(2..=MAX_ARMS).contains(&arms.len()) {
            let s = if arms.len() == 1 { "" } else { "s" };
            return Err(format!("{} arm{s} given; compare 2 to {MAX_ARMS}", arms.len()));
        }
        if !(1..=MAX_SEEDS as usize).contains(&seeds.len()) {
            return Err(format!("{} seeds given; give 1 to {MAX_SEEDS}", seeds.len()));
        }
        let plan = Plan {
            env: base.env_id.clone(),
            env_args: base.env_args.clone(),
            varied,
            arms,
            seeds,
            budget,
            eval_episodes,
        };
        if plan.total_runs() > MAX_RUNS {
            return Err(format!(
                "{} runs; a comparison has at most {MAX_RUNS}: give fewer seeds",
                plan.total_runs()
            ));
        }
        plan.check()?;
        Ok(plan)
    }
}

/// Refuses an unknown hyperparameter (naming those there are), a value it does not take,
/// and two values that are one value (`0.1` and `0.10`: two arms would train the same runs).
fn distinct_values(base: &SessionConfig, name: &str, values: &[String]) -> Result<(), String> {
    let session = Session::new(base.clone()).map_err(|e| e.to_string())?;
    let specs = session.param_specs();
    let spec = crate::rl::params::find(&base.agent, &specs, name).map_err(|e| e.to_string())?;
    let parsed = values
        .iter()
        .map(|v| spec.parse(v).map_err(|e| e.to_string()))
        .collect::<Result<Vec<_>, _>>()?;
    for (i, a) in parsed.iter().enumerate() {
        if let Some(j) = parsed[..i].iter().position(|b| b == a) {
            return Err(format!(
                "{name}: `{}` and `{}` are the same value; give different ones",
                values[j], values[i]
            ));
        }
    }
    Ok(())
}

/// `--shard I/N`: the runs shard `i` (1-based) of `n` trains — every `n`-th run from run
/// `i - 1`. Deterministic, and the `n` shards together are every run exactly once.
pub fn shard(total: usize, i: usize, n: usize) -> Vec<usize> {
    (i.saturating_sub(1)..total).step_by(n.max(1)).collect()
}

/// Where the solved check stopped a run.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StopAt {
    pub episode: usize,
    pub env_steps: u64,
}

/// The greedy evaluation a run ended with (`run`'s summary `eval`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Graded {
    pub mean_return: f64,
    pub std_return: f64,
    pub success_rate: f64,
}

/// What one run found.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunResult {
    pub index: usize,
    pub arm: usize,
    pub seed: u64,
    /// Training episodes and environment steps when training ended.
    pub episodes: usize,
    pub env_steps: u64,
    /// Set when the solved check stopped training.
    pub stopped_at: Option<StopAt>,
    /// `None` when training diverged or no evaluation episodes were asked for.
    pub eval: Option<Graded>,
    /// Whether the evaluation's mean reached the environment's threshold (`run`'s
    /// `solved`); `None` without a threshold or an evaluation.
    pub solved: Option<bool>,
    pub diverged: Option<String>,
    /// The return of every training episode, in order.
    pub returns: Vec<f64>,
    /// The environment's per-episode measure (`optimal`, `left`, ...: see
    /// [`crate::rl::env::Env::episode_metric`]), every training episode's in order; `None`
    /// when the environment has none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub metric: Option<MetricSeries>,
}

/// A run's per-episode measure: its name and one value per training episode.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MetricSeries {
    pub name: String,
    pub values: Vec<f64>,
}

impl MetricSeries {
    /// The measure of the episodes recorded, `None` when the environment reports none.
    pub fn of(records: &[super::EpisodeRecord]) -> Option<Self> {
        let name = records.first()?.metric?.name;
        let values = records
            .iter()
            .map(|r| r.metric.map_or(f64::NAN, |m| m.value))
            .collect();
        Some(Self {
            name: name.to_string(),
            values,
        })
    }
}

/// What [`train_runs`] reports while it works, and how it is told to stop.
#[derive(Default)]
pub struct Control {
    /// Runs finished so far.
    pub done: AtomicUsize,
    /// Set to stop: runs under way end at their next episode, and none start.
    pub cancel: AtomicBool,
    /// Set to pause: runs under way wait at their next episode (or step slice), and none
    /// start, until it is cleared (or the runs are cancelled).
    pub pause: AtomicBool,
}

/// How often a paused run looks whether it may go on.
const PAUSE_LOOK: std::time::Duration = std::time::Duration::from_millis(20);

impl Control {
    fn cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }

    /// Waits while paused; whether the runs were cancelled (then stop at once).
    fn go_on(&self) -> bool {
        while self.pause.load(Ordering::Relaxed) && !self.cancelled() {
            std::thread::sleep(PAUSE_LOOK);
        }
        !self.cancelled()
    }
}

/// Steps per call between looks at [`Control::cancel`] under a step budget.
const STEPS_PER_LOOK: u64 = 4096;

/// Trains run `index` of `plan` to its end. `None` when `control` cancelled it.
pub fn train_run(plan: &Plan, index: usize, control: &Control) -> Result<Option<RunResult>, SessionError> {
    let (arm, seed) = plan.run_at(index);
    let mut session = Session::new(plan.config(index))?;
    session.keep_all_episodes();
    let budget = plan
        .budget
        .map(TrainingBudget::from)
        .unwrap_or_else(|| session.default_budget());
    // `run`'s loop in slices (Session::run_* stop at the solved check and on divergence, as
    // it does), so that a cancel is seen within an episode or a few thousand steps.
    match budget {
        TrainingBudget::Episodes(n) => {
            for _ in 0..n {
                if !control.go_on() {
                    return Ok(None);
                }
                if session.run_episodes(1).is_err() || session.stopped_solved() {
                    break;
                }
            }
        }
        TrainingBudget::Steps(n) => {
            let mut left = n;
            while left > 0 {
                if !control.go_on() {
                    return Ok(None);
                }
                let slice = left.min(STEPS_PER_LOOK);
                if session.run_steps(slice).is_err() || session.stopped_solved() {
                    break;
                }
                left -= slice;
            }
        }
    }
    if session.graded_on_best() {
        session.restore_best();
    }
    let diverged = session.diverged().map(ToString::to_string);
    let eval = (diverged.is_none() && plan.eval_episodes > 0).then(|| session.evaluate(plan.eval_episodes));
    let solved = eval
        .as_ref()
        .zip(session.env().reward_threshold())
        .map(|(e, threshold)| e.mean_return >= threshold);
    let stopped_at = session
        .solved_check()
        .solved()
        .filter(|_| session.stopped_solved())
        .map(|c| StopAt {
            episode: c.episode,
            env_steps: c.env_steps,
        });
    let metrics = session.metrics();
    Ok(Some(RunResult {
        index,
        arm,
        seed,
        episodes: metrics.episode_count(),
        env_steps: metrics.total_steps,
        stopped_at,
        eval: eval.map(|e| Graded {
            mean_return: e.mean_return,
            std_return: e.std_return,
            success_rate: e.success_rate,
        }),
        solved,
        diverged,
        returns: metrics.recent().iter().map(|r| r.ret).collect(),
        metric: MetricSeries::of(metrics.recent()),
    }))
}

/// Trains the runs `indices` of `plan` on `threads` threads, each taking the next run not
/// yet started. Returns them in run order (whatever order they finished in); `None` when
/// cancelled.
pub fn train_runs(
    plan: &Plan,
    indices: &[usize],
    threads: usize,
    control: &Control,
) -> Result<Option<Vec<RunResult>>, SessionError> {
    let next = AtomicUsize::new(0);
    let results = Mutex::new(Vec::with_capacity(indices.len()));
    let failure = Mutex::new(None);
    std::thread::scope(|scope| {
        for _ in 0..threads.clamp(1, indices.len().max(1)) {
            scope.spawn(|| {
                while let Some(&index) = indices.get(next.fetch_add(1, Ordering::SeqCst)) {
                    if !control.go_on() {
                        break;
                    }
                    match train_run(plan, index, control) {
                        Ok(Some(run)) => {
                            results.lock().expect("no thread panics holding it").push(run);
                            control.done.fetch_add(1, Ordering::SeqCst);
                        }
                        Ok(None) => break,
                        Err(e) => {
                            *failure.lock().expect("no thread panics holding it") = Some(e);
                            control.cancel.store(true, Ordering::SeqCst);
                            break;
                        }
                    }
                }
            });
        }
    });
    if let Some(e) = failure.into_inner().expect("no thread panicked holding it") {
        return Err(e);
    }
    if control.cancelled() {
        return Ok(None);
    }
    let mut runs = results.into_inner().expect("no thread panicked holding it");
    runs.sort_by_key(|r| r.index);
    Ok(Some(runs))
}

/// Puts shards' runs together: each of the plan's runs exactly once, in run order. The
/// error names the runs missing or given twice.
pub fn merge(plan: &Plan, mut runs: Vec<RunResult>) -> Result<Vec<RunResult>, String> {
    runs.sort_by_key(|r| r.index);
    let total = plan.total_runs();
    let mut seen = vec![0usize; total];
    for run in &runs {
        let Some(count) = seen.get_mut(run.index) else {
            return Err(format!("run {} is beyond the plan's {total} runs", run.index));
        };
        *count += 1;
        if (run.arm, run.seed) != plan.run_at(run.index) {
            return Err(format!(
                "run {} says arm {} seed {}, but the plan trains arm {} seed {} there",
                run.index,
                run.arm,
                run.seed,
                plan.run_at(run.index).0,
                plan.run_at(run.index).1
            ));
        }
    }
    let list = |want: fn(usize) -> bool| -> Vec<String> {
        seen.iter()
            .enumerate()
            .filter(|(_, n)| want(**n))
            .map(|(i, _)| i.to_string())
            .take(10)
            .collect()
    };
    let twice = list(|n| n > 1);
    if !twice.is_empty() {
        return Err(format!("runs given more than once: {}", twice.join(", ")));
    }
    let missing = list(|n| n == 0);
    if !missing.is_empty() {
        let count = seen.iter().filter(|n| **n == 0).count();
        return Err(format!(
            "{count} of the plan's {total} runs are missing (runs {}{}): merge every shard's file",
            missing.join(", "),
            if count > missing.len() { ", …" } else { "" }
        ));
    }
    Ok(runs)
}
