//! Training for the tutor: a [`Runner`] owns what is being trained (a [`Session`], or a
//! planner sweeping a tabular model) and turns [`Command`]s into work; it describes itself
//! as a plain-data [`Snapshot`] the UI draws.
//!
//! Two drivers implement [`Trainer`]: [`ThreadTrainer`] runs the runner on a worker thread
//! (one control channel in, one latest-wins snapshot slot out), and [`InlineTrainer`] runs
//! the same commands synchronously in virtual time for the scripted headless mode.

use crate::rl::agents::{AgentView, Explanation, ParamEffect};
use crate::rl::env::{Frame, Obs};
use crate::rl::params::{ParamSpec, ParamValue};
use crate::rl::planning::{self, BackupExplanation, Method, Planner, Policy};
use crate::train::{EvalResult, Session, SessionConfig, SessionError};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError, Sender, TryRecvError};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// The frame interval the worker trains in between snapshots (about 30 per second).
pub const FRAME: Duration = Duration::from_millis(33);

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

/// What a planner page runs: a dynamic-programming method on a tabular environment.
#[derive(Clone, Debug, PartialEq)]
pub struct PlannerConfig {
    pub env_id: String,
    pub env_args: Vec<(String, String)>,
    /// `policy-evaluation`, `policy-iteration` or `value-iteration`.
    pub method: String,
    pub gamma: f64,
    pub theta: f64,
    /// For policy evaluation: the policy (`uniform`).
    pub policy: Option<String>,
    pub seed: u64,
}

/// What a runner is made from.
#[derive(Clone, Debug, PartialEq)]
pub enum RunSpec {
    Agent(SessionConfig),
    Planner(PlannerConfig),
}

impl RunSpec {
    pub fn env_id(&self) -> &str {
        match self {
            RunSpec::Agent(c) => &c.env_id,
            RunSpec::Planner(p) => &p.env_id,
        }
    }

    pub fn env_args(&self) -> &[(String, String)] {
        match self {
            RunSpec::Agent(c) => &c.env_args,
            RunSpec::Planner(p) => &p.env_args,
        }
    }

    pub fn seed(&self) -> u64 {
        match self {
            RunSpec::Agent(c) => c.seed,
            RunSpec::Planner(p) => p.seed,
        }
    }
}

/// A training budget for [`Command::Train`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Budget {
    Steps(u64),
    Episodes(usize),
    /// Planner sweeps.
    Sweeps(usize),
}

/// What the UI asks of the runner.
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    Run,
    Pause,
    /// One step (or one sweep), then paused.
    StepOnce,
    SetSpeed(Speed),
    /// A validated hyperparameter edit (the UI checked it against the spec).
    SetParam {
        name: String,
        value: String,
    },
    /// A fresh agent (or fresh planner values), cleared metrics.
    Reset,
    /// Replace what is trained (a page with another setup, an environment argument edited).
    Rebuild(RunSpec),
    /// Greedy evaluation on the evaluation seeds; the result arrives in `Snapshot::eval`.
    Evaluate {
        episodes: usize,
    },
    /// Train synchronously for a budget (scripts), then paused.
    Train(Budget),
    /// In a planner: the cell whose backup the microscope explains.
    FocusState(usize),
    /// One greedy episode of the trained agent on a copy of the environment reset with
    /// this seed (play mode's comparison); the result arrives in `Snapshot::demo`.
    Demo {
        reset_seed: u64,
    },
    Quit,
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
            Status::Failed(_) => "error",
        }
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
    pub explanation: Option<Explanation>,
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
    pub status: Status,
    pub speed: Option<Speed>,
    /// The outcome of the last command worth telling (a restart, a refused value).
    pub message: Option<String>,
    pub eval: Option<EvalReport>,
    pub evaluations: u64,
    pub demo: Option<DemoEpisode>,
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

/// What is being trained.
enum Work {
    Agent(Box<Session>),
    Planner(Box<PlannerRun>),
    /// The setup could not be built (the message is in the status).
    Nothing,
}

/// Owns the training and applies commands to it. Both drivers use it, so a script sees
/// exactly what the tutor shows.
pub struct Runner {
    spec: RunSpec,
    work: Work,
    status: Status,
    speed: Speed,
    marks: Vec<ParamMark>,
    message: Option<String>,
    eval: Option<EvalReport>,
    evaluations: u64,
    demo: Option<DemoEpisode>,
    version: u64,
}

impl Runner {
    /// Builds the runner; a setup that cannot be built gives a runner whose status says why.
    pub fn new(spec: RunSpec) -> Self {
        let mut runner = Self {
            spec: spec.clone(),
            work: Work::Nothing,
            status: Status::Paused,
            speed: Speed::PerSecond(30),
            marks: Vec::new(),
            message: None,
            eval: None,
            evaluations: 0,
            demo: None,
            version: 0,
        };
        runner.rebuild(spec);
        runner
    }

    fn rebuild(&mut self, spec: RunSpec) {
        self.spec = spec.clone();
        self.marks.clear();
        self.eval = None;
        self.status = Status::Paused;
        self.work = match build(&spec) {
            Ok(work) => work,
            Err(message) => {
                self.status = Status::Failed(message);
                Work::Nothing
            }
        };
    }

    pub fn spec(&self) -> &RunSpec {
        &self.spec
    }

    pub fn session(&self) -> Option<&Session> {
        match &self.work {
            Work::Agent(s) => Some(s),
            _ => None,
        }
    }

    pub fn is_running(&self) -> bool {
        self.status == Status::Running
    }

    pub fn speed(&self) -> Speed {
        self.speed
    }

    /// Applies one command.
    pub fn apply(&mut self, command: Command) {
        self.version += 1;
        match command {
            Command::Run => {
                if matches!(self.status, Status::Paused | Status::Converged)
                    && !matches!(self.work, Work::Nothing)
                {
                    self.status = Status::Running;
                }
            }
            Command::Pause => {
                if self.status == Status::Running {
                    self.status = Status::Paused;
                }
            }
            Command::StepOnce => {
                if self.status == Status::Running {
                    self.status = Status::Paused;
                }
                self.train_steps(1);
            }
            Command::SetSpeed(speed) => self.speed = speed,
            Command::SetParam { name, value } => self.set_param(&name, &value),
            Command::Reset if matches!(self.work, Work::Planner(_)) => {
                if let Work::Planner(p) = &mut self.work {
                    p.reset();
                }
                self.status = Status::Paused;
                self.message = Some("reset: V = 0 again".to_string());
            }
            Command::Reset => {
                let spec = self.spec.clone();
                let speed = self.speed;
                let keep_running = self.status == Status::Running;
                self.rebuild(spec);
                self.speed = speed;
                if keep_running && !matches!(self.work, Work::Nothing) {
                    self.status = Status::Running;
                }
                self.message = Some("reset: a fresh agent, metrics cleared".to_string());
            }
            Command::Rebuild(spec) => {
                self.rebuild(spec);
                self.message = None;
            }
            Command::Evaluate { episodes } => self.evaluate(episodes),
            Command::Train(budget) => self.train_budget(budget),
            Command::Demo { reset_seed } => {
                if let Work::Agent(session) = &mut self.work {
                    self.demo = Some(demo_episode(session, reset_seed));
                }
            }
            Command::FocusState(state) => {
                if let Work::Planner(p) = &mut self.work {
                    p.focus(state);
                }
            }
            Command::Quit => self.status = Status::Paused,
        }
    }

    fn set_param(&mut self, name: &str, value: &str) {
        let episode = self.episodes();
        let result = match &mut self.work {
            Work::Agent(session) => session.set_param(name, value).map_err(|e| e.to_string()),
            Work::Planner(planner) => planner.set_param(name, value).map(|()| ParamEffect::Live),
            Work::Nothing => Err("nothing is running".to_string()),
        };
        match result {
            Ok(ParamEffect::Live) => {
                // A planner starts again from V = 0 with the new setting: not converged.
                if matches!(self.work, Work::Planner(_)) && self.status == Status::Converged {
                    self.status = Status::Paused;
                }
                self.marks.push(ParamMark {
                    episode,
                    label: format!("{name}={value}"),
                });
                self.message = Some(format!("{name} = {value}: applied live"));
            }
            Ok(ParamEffect::Restart) => {
                self.marks.clear();
                self.message = Some(format!("{name} = {value}: the agent restarted"));
            }
            Err(why) => self.message = Some(why),
        }
    }

    fn evaluate(&mut self, episodes: usize) {
        let trained_episodes = self.episodes();
        if let Work::Agent(session) = &mut self.work {
            let result = session.evaluate(episodes.max(1));
            self.evaluations += 1;
            self.eval = Some(EvalReport {
                number: self.evaluations,
                result,
                trained_episodes,
            });
        }
    }

    fn episodes(&self) -> usize {
        match &self.work {
            Work::Agent(s) => s.metrics().episode_count(),
            _ => 0,
        }
    }

    /// Runs `n` steps (or sweeps); stops early on divergence or convergence.
    pub fn train_steps(&mut self, n: u64) {
        if n == 0 {
            return;
        }
        self.version += 1;
        match &mut self.work {
            Work::Agent(session) => {
                if let Err(d) = session.run_steps(n) {
                    self.status = Status::Diverged(d.to_string());
                }
            }
            Work::Planner(planner) => {
                for _ in 0..n {
                    if planner.sweep() {
                        self.status = Status::Converged;
                        break;
                    }
                }
            }
            Work::Nothing => {}
        }
    }

    fn train_budget(&mut self, budget: Budget) {
        match (budget, &mut self.work) {
            (Budget::Steps(n), _) => self.train_steps(n),
            (Budget::Sweeps(n), _) => self.train_steps(n as u64),
            (Budget::Episodes(n), Work::Agent(session)) => {
                if let Err(d) = session.run_episodes(n) {
                    self.status = Status::Diverged(d.to_string());
                }
            }
            (Budget::Episodes(_), _) => {}
        }
        if self.status == Status::Running {
            self.status = Status::Paused;
        }
    }

    /// Trains for about `budget` of wall time (full speed), checking the clock in batches.
    pub fn train_for(&mut self, budget: Duration) {
        let start = Instant::now();
        let batch = match &self.work {
            Work::Planner(_) => 1,
            _ => 256,
        };
        while self.status == Status::Running && start.elapsed() < budget {
            self.train_steps(batch);
        }
    }

    /// Everything the UI draws, as plain data.
    pub fn snapshot(&self) -> Snapshot {
        let mut snap = Snapshot {
            env_id: self.spec.env_id().to_string(),
            seed: self.spec.seed(),
            status: self.status.clone(),
            speed: Some(self.speed),
            marks: self.marks.clone(),
            message: self.message.clone(),
            eval: self.eval.clone(),
            evaluations: self.evaluations,
            demo: self.demo.clone(),
            version: self.version,
            ..Snapshot::default()
        };
        match &self.work {
            Work::Agent(session) => fill_from_session(&mut snap, session),
            Work::Planner(planner) => planner.fill(&mut snap),
            Work::Nothing => {}
        }
        snap
    }
}

/// One greedy episode on a copy of the session's environment (training is not disturbed).
fn demo_episode(session: &mut Session, reset_seed: u64) -> DemoEpisode {
    let mut env = session.env().clone_box();
    let mut ties = crate::rl::seeding::stream(reset_seed, "demo-ties");
    let mut obs = env.reset(Some(reset_seed));
    let mut demo = DemoEpisode {
        reset_seed,
        steps: 0,
        penalties: 0,
        ret: 0.0,
        success: false,
        cut_off: false,
    };
    loop {
        let action = session.agent_mut().greedy_action(&obs, &mut ties);
        let Ok(step) = env.step(action) else {
            return demo;
        };
        demo.steps += 1;
        demo.ret += step.reward;
        demo.penalties += usize::from(step.reward <= -10.0);
        obs = step.obs;
        if step.done() {
            demo.success = env.is_success(&step);
            demo.cut_off = step.truncated && !step.terminated;
            return demo;
        }
        // Without a time limit a greedy policy can loop for ever.
        if demo.steps >= 10_000 {
            demo.cut_off = true;
            return demo;
        }
    }
}

fn build(spec: &RunSpec) -> Result<Work, String> {
    match spec {
        RunSpec::Agent(config) => Session::new(config.clone())
            .map(|s| Work::Agent(Box::new(s)))
            .map_err(|e: SessionError| e.to_string()),
        RunSpec::Planner(config) => PlannerRun::new(config.clone()).map(|p| Work::Planner(Box::new(p))),
    }
}

fn fill_from_session(snap: &mut Snapshot, session: &Session) {
    let env = session.env();
    let metrics = session.metrics();
    let agent = session.agent();
    snap.agent_kind = Some(agent.kind().to_string());
    snap.frame = Some(env.frame());
    snap.obs = Some(session.obs());
    snap.action_names = env.action_names().to_vec();
    snap.n_states = env.observation_space().n_states();
    snap.reward_threshold = env.reward_threshold();
    snap.max_episode_steps = env.max_episode_steps();
    snap.explanation = agent.explain_last_update();
    snap.episodes = metrics.episode_count();
    snap.total_steps = metrics.total_steps;
    snap.episode_step = session.episode_length();
    snap.episode_return = session.episode_return();
    snap.last_reward = session.last_step().map(|s| s.reward);
    snap.last_action = match env.frame() {
        Frame::Grid(g) => g.last_action,
        Frame::Taxi(t) => t.last_action,
        Frame::CartPole(c) => c.last_action,
        Frame::Dice(d) => d.last_action,
    };
    let tail = &metrics.recent()[metrics.recent().len().saturating_sub(HISTORY)..];
    snap.history_start = tail.first().map_or(1, |e| e.episode);
    snap.returns = tail.iter().map(|e| e.ret).collect();
    snap.lengths = tail.iter().map(|e| e.length as f64).collect();
    snap.losses = tail.iter().filter_map(|e| e.mean_loss).collect();
    snap.mean_return_100 = metrics.mean_return_100();
    let last100 = &metrics.recent()[metrics.recent().len().saturating_sub(100)..];
    snap.success_rate_100 = (!last100.is_empty())
        .then(|| last100.iter().filter(|e| e.success).count() as f64 / last100.len() as f64);
    snap.params = agent
        .param_specs()
        .into_iter()
        .zip(agent.param_values())
        .map(|(spec, (_, value))| ParamRow { spec, value })
        .collect();
    snap.epsilon = metrics
        .last()
        .and_then(|e| e.report.iter().find(|(k, _)| *k == "epsilon").map(|(_, v)| *v))
        .or_else(|| snap.param("epsilon").and_then(|v| v.as_f64()));
    if let Some(d) = session.diverged() {
        snap.status = Status::Diverged(d.to_string());
    }
}

/// Inspecting needs `&mut` (agents may cache); the view is taken on a copy-free path by
/// the caller that owns the session mutably.
fn inspect(session: &mut Session) -> AgentView {
    let obs = session.obs();
    let mut view = session.agent_mut().inspect(&obs);
    if let Some(eps) = session
        .agent()
        .param_values()
        .iter()
        .find(|(k, _)| *k == "epsilon")
        .and_then(|(_, v)| v.as_f64())
        && !view.scalars.iter().any(|(k, _)| *k == "epsilon")
    {
        view.scalars.push(("epsilon", eps));
    }
    view
}

impl Runner {
    /// The snapshot including the agent's view of the current state (needs `&mut`).
    pub fn snapshot_mut(&mut self) -> Snapshot {
        let mut snap = self.snapshot();
        if let Work::Agent(session) = &mut self.work {
            snap.view = inspect(session);
            if snap.epsilon.is_none() {
                snap.epsilon = snap
                    .view
                    .scalars
                    .iter()
                    .find(|(k, _)| *k == "epsilon")
                    .map(|(_, v)| *v);
            }
        }
        snap
    }
}

/// A planner on a tabular environment, driven one sweep per call.
pub struct PlannerRun {
    config: PlannerConfig,
    env: Box<dyn crate::rl::env::Env>,
    planner: Planner,
    view: PlannerView,
}

impl PlannerRun {
    pub fn new(config: PlannerConfig) -> Result<Self, String> {
        let env = crate::rl::envs::make(&config.env_id, &config.env_args).map_err(|e| e.to_string())?;
        let Some(model) = env.tabular() else {
            return Err(format!("`{}` has no transition table to plan on", config.env_id));
        };
        let planner = make_planner(&config, model)?;
        let mut run = Self {
            view: PlannerView {
                method: config.method.clone(),
                gamma: config.gamma,
                theta: config.theta,
                values: vec![0.0; model.n_states()],
                ..PlannerView::default()
            },
            config,
            env,
            planner,
        };
        run.refresh();
        Ok(run)
    }

    fn model(&self) -> &crate::rl::tabular::TabularModel {
        self.env.tabular().expect("checked in new")
    }

    /// A new γ or θ starts the planner again from `V = 0` with it.
    fn set_param(&mut self, name: &str, value: &str) -> Result<(), String> {
        let spec = planner_specs()
            .into_iter()
            .find(|s| s.name == name)
            .ok_or_else(|| format!("unknown planner setting `{name}`; the settings are: gamma, theta"))?;
        let x = spec
            .parse(value)
            .map_err(|e| e.to_string())?
            .as_f64()
            .expect("a number");
        let mut config = self.config.clone();
        match name {
            "gamma" => config.gamma = x,
            _ => config.theta = x,
        }
        let focus = self.view.focus;
        *self = PlannerRun::new(config)?;
        self.focus(focus);
        Ok(())
    }

    fn reset(&mut self) {
        let focus = self.view.focus;
        if let Ok(fresh) = PlannerRun::new(self.config.clone()) {
            *self = fresh;
            self.focus(focus);
        }
    }

    fn focus(&mut self, state: usize) {
        self.view.focus = state.min(self.view.values.len().saturating_sub(1));
        self.refresh();
    }

    /// One sweep; returns whether the planner is done.
    fn sweep(&mut self) -> bool {
        let model = self.env.tabular().expect("checked in new");
        let report = self.planner.sweep(model);
        self.view.sweeps = report.sweep;
        self.view.delta = Some(report.delta);
        self.view.values = report.values;
        self.view.changed = report.changed;
        self.view.greedy = report.policy;
        self.refresh();
        report.done
    }

    fn refresh(&mut self) {
        let model = self.model();
        let gamma = self.config.gamma;
        let values = &self.view.values;
        let ties: Vec<Vec<usize>> = (0..model.n_states())
            .map(|s| {
                let q = planning::q_values(model, s, gamma, values);
                let best = q.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                (0..q.len())
                    .filter(|&a| q[a] >= best - planning::TIE_TOLERANCE)
                    .collect()
            })
            .collect();
        let greedy = if self.view.greedy.len() == model.n_states() {
            self.view.greedy.clone()
        } else {
            planning::greedy_policy(model, gamma, values)
        };
        let backup = self.planner.explain(model, self.view.focus);
        // Policy iteration shows its own (deterministic) policy; the others the greedy one.
        self.view.policy = if self.planner.method() == Method::PolicyIteration && self.view.sweeps > 0 {
            greedy.iter().map(|&a| vec![a]).collect()
        } else {
            ties
        };
        self.view.greedy = greedy;
        self.view.backup = Some(backup);
        self.view.done = self.planner.done();
    }

    fn fill(&self, snap: &mut Snapshot) {
        snap.frame = Some(self.env.frame());
        snap.obs = Some(self.env.state());
        snap.action_names = self.env.action_names().to_vec();
        snap.n_states = self.env.observation_space().n_states();
        snap.planner = Some(self.view.clone());
        snap.params = planner_specs()
            .into_iter()
            .map(|spec| {
                let value = ParamValue::Float(if spec.name == "gamma" {
                    self.config.gamma
                } else {
                    self.config.theta
                });
                ParamRow { spec, value }
            })
            .collect();
    }
}

fn make_planner(config: &PlannerConfig, model: &crate::rl::tabular::TabularModel) -> Result<Planner, String> {
    let method = Method::parse(&config.method).ok_or_else(|| {
        format!(
            "unknown planning method `{}`; methods are: {}",
            config.method,
            Method::NAMES.join(", ")
        )
    })?;
    let policy = match config.policy.as_deref() {
        None => Policy::Uniform,
        Some(name) => Policy::parse(name).ok_or_else(|| {
            format!(
                "unknown policy `{name}`; policies are: {}",
                Policy::NAMES.join(", ")
            )
        })?,
    };
    policy.check(model)?;
    Ok(Planner::new(method, config.gamma, config.theta, policy))
}

/// The planner's settings as hyperparameter specs, so the panel edits them like any other.
pub fn planner_specs() -> Vec<ParamSpec> {
    use crate::rl::params::ParamKind;
    vec![
        ParamSpec {
            name: "gamma",
            doc: "discount factor: how much a reward one step later is worth",
            kind: ParamKind::Float {
                min: 0.0,
                max: 1.0,
                log_scale: false,
            },
            default: ParamValue::Float(0.9),
            live: true,
        },
        ParamSpec {
            name: "theta",
            doc: "stop sweeping once the largest change is below this",
            kind: ParamKind::Float {
                min: 1e-12,
                max: 1.0,
                log_scale: true,
            },
            default: ParamValue::Float(1e-10),
            live: true,
        },
    ]
}

/// How the App drives training, whichever driver runs it.
pub trait Trainer {
    fn send(&mut self, command: Command);
    /// The newest snapshot, if there is one the caller has not had yet.
    fn latest(&mut self) -> Option<Snapshot>;
    /// The training stopped because of a bug (a panic in the engine): why, once.
    fn failure(&mut self) -> Option<String> {
        None
    }
    /// Virtual time: advance one frame (the inline driver trains a frame's worth when
    /// running; the thread driver ignores it, its worker keeps real time).
    fn tick(&mut self) {}
}

/// A one-value slot: the newest value replaces the one not yet taken.
struct Slot<T> {
    value: Mutex<Option<T>>,
}

/// The worker's end of the snapshot slot.
struct SlotSender<T> {
    slot: Arc<Slot<T>>,
}

impl<T> SlotSender<T> {
    /// Fails once the receiver is gone (the UI has quit).
    fn send(&self, value: T) -> Result<(), T> {
        if Arc::strong_count(&self.slot) < 2 {
            return Err(value);
        }
        *self.slot.value.lock().unwrap_or_else(|e| e.into_inner()) = Some(value);
        Ok(())
    }
}

/// The worker thread's name (the terminal's panic hook tells its panics from the UI's).
pub const THREAD_NAME: &str = "rltutor-trainer";

/// Training on a worker thread.
pub struct ThreadTrainer {
    commands: Sender<Command>,
    slot: Arc<Slot<Snapshot>>,
    handle: Option<JoinHandle<()>>,
    /// Set if the worker panicked (a bug): its message, reported once.
    failure: Arc<Mutex<Option<String>>>,
}

impl ThreadTrainer {
    pub fn spawn(spec: RunSpec) -> Self {
        let (commands, rx) = mpsc::channel();
        let slot = Arc::new(Slot {
            value: Mutex::new(None),
        });
        let out = SlotSender {
            slot: Arc::clone(&slot),
        };
        let failure = Arc::new(Mutex::new(None));
        let failed = Arc::clone(&failure);
        let handle = std::thread::Builder::new()
            .name(THREAD_NAME.to_string())
            .spawn(move || {
                // A panic here is a bug in the engine; the UI says so instead of dying.
                let run = std::panic::AssertUnwindSafe(|| worker_loop(Runner::new(spec), rx, out));
                if let Err(payload) = std::panic::catch_unwind(run) {
                    let message = payload
                        .downcast_ref::<&str>()
                        .map(|s| s.to_string())
                        .or_else(|| payload.downcast_ref::<String>().cloned())
                        .unwrap_or_else(|| "unknown panic".to_string());
                    *failed.lock().unwrap_or_else(|e| e.into_inner()) = Some(message);
                }
            })
            .expect("spawn the training thread");
        Self {
            commands,
            slot,
            handle: Some(handle),
            failure,
        }
    }
}

impl Trainer for ThreadTrainer {
    fn send(&mut self, command: Command) {
        // A send fails only if the worker has ended; the UI then keeps the last snapshot.
        let _ = self.commands.send(command);
    }

    fn latest(&mut self) -> Option<Snapshot> {
        self.slot.value.lock().unwrap_or_else(|e| e.into_inner()).take()
    }

    fn failure(&mut self) -> Option<String> {
        self.failure.lock().unwrap_or_else(|e| e.into_inner()).take()
    }
}

impl Drop for ThreadTrainer {
    fn drop(&mut self) {
        let _ = self.commands.send(Command::Quit);
        if let Some(handle) = self.handle.take() {
            let _ = handle.join();
        }
    }
}

fn worker_loop(mut runner: Runner, rx: Receiver<Command>, out: SlotSender<Snapshot>) {
    let mut dirty = true;
    let mut last_tick = Instant::now();
    let mut owed = 0.0_f64;
    loop {
        loop {
            match rx.try_recv() {
                Ok(Command::Quit) | Err(TryRecvError::Disconnected) => return,
                Ok(command) => {
                    runner.apply(command);
                    dirty = true;
                }
                Err(TryRecvError::Empty) => break,
            }
        }
        if dirty {
            if out.send(runner.snapshot_mut()).is_err() {
                return;
            }
            dirty = false;
        }
        if !runner.is_running() {
            // Paused: sleep until the next command, using no CPU.
            match rx.recv() {
                Ok(Command::Quit) | Err(_) => return,
                Ok(command) => {
                    runner.apply(command);
                    dirty = true;
                    last_tick = Instant::now();
                    owed = 0.0;
                }
            }
            continue;
        }
        let frame_start = Instant::now();
        match runner.speed() {
            Speed::Full => {
                runner.train_for(FRAME);
                dirty = true;
            }
            Speed::PerSecond(rate) => {
                owed += frame_start.duration_since(last_tick).as_secs_f64() * f64::from(rate);
                // Never owe more than a second's worth (after a stall).
                owed = owed.min(f64::from(rate));
                let due = owed.floor();
                owed -= due;
                if due > 0.0 {
                    runner.train_steps(due as u64);
                    dirty = true;
                }
                last_tick = frame_start;
                let rest = FRAME.saturating_sub(frame_start.elapsed());
                match rx.recv_timeout(rest) {
                    Ok(Command::Quit) | Err(RecvTimeoutError::Disconnected) => return,
                    Ok(command) => {
                        runner.apply(command);
                        dirty = true;
                    }
                    Err(RecvTimeoutError::Timeout) => {}
                }
            }
        }
    }
}

/// Training in the caller's thread, in virtual time: commands run at once and a frame
/// passes only when [`Trainer::tick`] is called. Scripts use it, so the same script gives
/// the same screens every time.
pub struct InlineTrainer {
    runner: Runner,
    fresh: bool,
    owed: f64,
}

impl InlineTrainer {
    pub fn new(spec: RunSpec) -> Self {
        Self {
            runner: Runner::new(spec),
            fresh: true,
            owed: 0.0,
        }
    }

    pub fn runner(&self) -> &Runner {
        &self.runner
    }
}

impl Trainer for InlineTrainer {
    fn send(&mut self, command: Command) {
        self.runner.apply(command);
        self.fresh = true;
    }

    fn latest(&mut self) -> Option<Snapshot> {
        if !self.fresh {
            return None;
        }
        self.fresh = false;
        Some(self.runner.snapshot_mut())
    }

    fn tick(&mut self) {
        if !self.runner.is_running() {
            return;
        }
        let steps = match self.runner.speed() {
            // Virtual full speed: a fixed number of steps per frame, so it repeats.
            Speed::Full => 1000,
            Speed::PerSecond(rate) => {
                self.owed += f64::from(rate) * FRAME.as_secs_f64();
                let due = self.owed.floor();
                self.owed -= due;
                due as u64
            }
        };
        if steps > 0 {
            self.runner.train_steps(steps);
            self.fresh = true;
        }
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

    #[test]
    fn slot_keeps_only_the_latest_and_fails_without_a_receiver() {
        let slot = Arc::new(Slot {
            value: Mutex::new(None),
        });
        let tx = SlotSender {
            slot: Arc::clone(&slot),
        };
        tx.send(1).unwrap();
        tx.send(2).unwrap();
        assert_eq!(slot.value.lock().unwrap().take(), Some(2));
        drop(slot);
        assert_eq!(tx.send(3), Err(3));
    }

    fn taxi(agent: &str) -> RunSpec {
        RunSpec::Agent(SessionConfig {
            env_id: "Taxi-v3".into(),
            env_args: vec![],
            agent: agent.into(),
            settings: vec![],
            seed: 1,
        })
    }

    #[test]
    fn the_worker_trains_in_the_background_and_pauses() {
        let mut trainer = ThreadTrainer::spawn(taxi("random"));
        trainer.send(Command::SetSpeed(Speed::Full));
        trainer.send(Command::Run);
        let start = Instant::now();
        let mut latest = Snapshot::default();
        while latest.total_steps < 1000 {
            assert!(start.elapsed() < Duration::from_secs(10), "no training progress");
            if let Some(s) = trainer.latest() {
                latest = s;
            }
            std::thread::sleep(Duration::from_millis(5));
        }
        trainer.send(Command::Pause);
        // Once paused, the steps stop changing.
        let mut paused = None;
        while paused.is_none() {
            assert!(start.elapsed() < Duration::from_secs(10), "never paused");
            if let Some(s) = trainer.latest().filter(|s| s.status == Status::Paused) {
                paused = Some(s.total_steps);
            }
            std::thread::sleep(Duration::from_millis(5));
        }
        std::thread::sleep(Duration::from_millis(100));
        let after = trainer.latest().map_or(paused, |s| Some(s.total_steps));
        assert_eq!(after, paused);
        drop(trainer); // joins the worker
    }

    #[test]
    fn the_inline_trainer_repeats_exactly() {
        let run = || {
            let mut t = InlineTrainer::new(taxi("q-learning"));
            t.send(Command::SetParam {
                name: "alpha".into(),
                value: "0.5".into(),
            });
            t.send(Command::Train(Budget::Episodes(20)));
            t.send(Command::SetSpeed(Speed::PerSecond(300)));
            t.send(Command::Run);
            for _ in 0..10 {
                t.tick();
            }
            t.latest().expect("a snapshot")
        };
        let (a, b) = (run(), run());
        assert_eq!(a, b);
        assert!(a.episodes >= 20 && a.total_steps > 0);
        assert_eq!(a.marks.len(), 1, "the edit is marked on the chart");
    }

    #[test]
    fn a_setup_that_cannot_be_built_says_why() {
        let runner = Runner::new(RunSpec::Agent(SessionConfig {
            env_id: "NoSuchEnv-v0".into(),
            env_args: vec![],
            agent: "random".into(),
            settings: vec![],
            seed: 0,
        }));
        match runner.snapshot().status {
            Status::Failed(why) => assert!(why.contains("NoSuchEnv-v0"), "{why}"),
            other => panic!("expected a failure, got {other:?}"),
        }
    }
}
