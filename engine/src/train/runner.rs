//! The [`Runner`]: it owns what is being trained (a [`Session`], or a planner sweeping a
//! tabular model), turns [`Command`]s into work and describes itself as a [`Snapshot`].
//! Both drivers ([`super::drivers`]) run one, so a script sees exactly what the tutor shows.

use super::planner_run::{PlanError, PlannerConfig, PlannerRun};
use super::snapshot::{
    DemoEpisode, EvalReport, HISTORY, ParamMark, ParamRow, QBound, Snapshot, Speed, Status,
};
use crate::rl::agents::{AgentView, ParamEffect};
use crate::train::{Session, SessionConfig, SessionError};
use std::time::{Duration, Instant};

/// Why a run's setup could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BuildError {
    #[error(transparent)]
    Session(#[from] SessionError),
    #[error(transparent)]
    Planner(#[from] PlanError),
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
    /// A challenge's training budget in episodes: training pauses there and `Run` and
    /// `Train` never go past it (`None` lifts it).
    Cap(Option<usize>),
    /// Steps until the agent makes an update it can explain (at most `max_steps`), then
    /// paused: what a `predict` challenge asks about.
    StepToUpdate {
        max_steps: u64,
    },
    Quit,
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
    /// The challenge's budget in episodes ([`Command::Cap`]).
    cap: Option<usize>,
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
            cap: None,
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
            Err(why) => {
                self.status = Status::Failed(why.to_string());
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
            Command::Run if self.at_cap() => self.say_cap(),
            Command::Run => {
                if let Some(episode) = self.session().filter(|s| s.stopped_solved()).map(solved_episode) {
                    self.status = Status::Solved(episode);
                    self.message = Some(format!(
                        "solved at episode {episode}: learning paused (set stop_when_solved = false to train on)"
                    ));
                } else if matches!(
                    self.status,
                    Status::Paused | Status::Converged | Status::Solved(_)
                ) && !matches!(self.work, Work::Nothing)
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
            Command::Cap(cap) => self.cap = cap,
            Command::StepToUpdate { max_steps } => self.step_to_update(max_steps),
            Command::Quit => self.status = Status::Paused,
        }
    }

    fn at_cap(&self) -> bool {
        self.cap.is_some_and(|cap| self.episodes() >= cap)
    }

    fn say_cap(&mut self) {
        if self.status == Status::Running {
            self.status = Status::Paused;
        }
        self.message = Some(format!(
            "budget reached: {} episodes — press g to grade or r to start again",
            self.cap.unwrap_or(0)
        ));
    }

    fn step_to_update(&mut self, max_steps: u64) {
        if self.status == Status::Running {
            self.status = Status::Paused;
        }
        let Work::Agent(session) = &mut self.work else {
            return;
        };
        let before = session.agent().explain_last_update();
        for _ in 0..max_steps {
            if let Err(d) = session.step() {
                self.status = Status::Diverged(d.to_string());
                return;
            }
            let now = session.agent().explain_last_update();
            if now.is_some() && now != before {
                return;
            }
        }
    }

    fn set_param(&mut self, name: &str, value: &str) {
        let episode = self.episodes();
        let result = match &mut self.work {
            Work::Agent(session) => session.set_param(name, value).map_err(|e| e.to_string()),
            Work::Planner(planner) => planner
                .set_param(name, value)
                .map(|()| ParamEffect::Live)
                .map_err(|e| e.to_string()),
            Work::Nothing => Err("nothing is running".to_string()),
        };
        match result {
            Ok(ParamEffect::Live) => {
                // A planner starts again from V = 0 with the new setting (not live: the
                // sweeps so far are gone), so it is not converged any more.
                let planner = matches!(self.work, Work::Planner(_));
                if planner && self.status == Status::Converged {
                    self.status = Status::Paused;
                }
                self.marks.push(ParamMark {
                    episode,
                    label: format!("{name}={value}"),
                });
                self.message = Some(if planner {
                    format!("{name} = {value}: the planner starts again from V = 0")
                } else {
                    format!("{name} = {value}: applied live")
                });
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
                history: Some(session.history()),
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
        let cap = self.cap;
        match &mut self.work {
            // Under a budget, step by step so that training stops on the very episode.
            Work::Agent(session) if cap.is_some() => {
                let cap = cap.unwrap_or(usize::MAX);
                for _ in 0..n {
                    if session.metrics().episode_count() >= cap {
                        break;
                    }
                    if let Err(d) = session.step() {
                        self.status = Status::Diverged(d.to_string());
                        break;
                    }
                }
                if self.at_cap() {
                    self.say_cap();
                }
            }
            Work::Agent(session) => {
                if let Err(d) = session.run_steps(n) {
                    self.status = Status::Diverged(d.to_string());
                } else if session.stopped_solved() {
                    self.status = Status::Solved(solved_episode(session));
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
                let done = session.metrics().episode_count();
                let n = self.cap.map_or(n, |cap| n.min(cap.saturating_sub(done)));
                if let Err(d) = session.run_episodes(n) {
                    self.status = Status::Diverged(d.to_string());
                } else if session.stopped_solved() {
                    self.status = Status::Solved(solved_episode(session));
                }
            }
            (Budget::Episodes(_), _) => {}
        }
        if self.at_cap() {
            self.say_cap();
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

/// The episode at which a stopped session was found solved.
fn solved_episode(session: &Session) -> usize {
    session
        .solved_check()
        .solved()
        .map_or(session.metrics().episode_count(), |c| c.episode)
}

fn build(spec: &RunSpec) -> Result<Work, BuildError> {
    Ok(match spec {
        RunSpec::Agent(config) => {
            let mut session = Session::new(config.clone())?;
            session.track_ground_truth();
            Work::Agent(Box::new(session))
        }
        RunSpec::Planner(config) => Work::Planner(Box::new(PlannerRun::new(config.clone())?)),
    })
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
    snap.run = Some(session.history());
    snap.episodes = metrics.episode_count();
    snap.total_steps = metrics.total_steps;
    snap.episode_step = session.episode_length();
    snap.episode_return = session.episode_return();
    snap.last_reward = session.last_step().map(|s| s.reward);
    snap.last_action = env.frame().last_action();
    let tail = &metrics.recent()[metrics.recent().len().saturating_sub(HISTORY)..];
    snap.history_start = tail.first().map_or(1, |e| e.episode);
    snap.returns = tail.iter().map(|e| e.ret).collect();
    snap.lengths = tail.iter().map(|e| e.length as f64).collect();
    snap.losses = tail.iter().filter_map(|e| e.mean_loss).collect();
    snap.mean_return_100 = metrics.mean_return_100();
    let last100 = &metrics.recent()[metrics.recent().len().saturating_sub(100)..];
    snap.success_rate_100 = (!last100.is_empty())
        .then(|| last100.iter().filter(|e| e.success).count() as f64 / last100.len() as f64);
    snap.params = session
        .param_specs()
        .into_iter()
        .zip(session.param_values())
        .map(|(spec, (_, value))| ParamRow { spec, value })
        .collect();
    let gamma = snap.param("gamma").and_then(|v| v.as_f64());
    snap.q_bound = gamma
        .filter(|g| *g < 1.0)
        .zip(crate::rl::agents::EnvInfo::of(env).max_abs_reward)
        .map(|(gamma, r_max)| QBound { r_max, gamma });
    let check = session.solved_check();
    snap.solved_at = check.solved().map(|c| c.episode);
    snap.best_check = check.best().map(|b| (b.check.episode, b.check.mean()));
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
            let obs = session.obs();
            snap.filter_maps = session.agent_mut().filter_maps(&obs);
            if let (Some(truth), Some(q), Some(frame)) = (
                session.ground_truth(),
                snap.view.q_table.as_ref(),
                snap.frame.as_ref(),
            ) {
                snap.truth = Some(truth.view(q, frame));
            }
            let live = snap
                .view
                .scalars
                .iter()
                .find(|(k, _)| *k == "epsilon")
                .map(|(_, v)| *v);
            // Before the first episode ends there is no reported ε, and the setting is only
            // where the schedule starts: a loaded agent is further along (the shipped
            // Breakout player acts at ε 0 while its setting says 1), so the agent's own
            // value is the one in force.
            if snap.episodes == 0 || snap.epsilon.is_none() {
                snap.epsilon = live.or(snap.epsilon);
            }
        }
        snap
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_setup_that_cannot_be_built_says_why() {
        let runner = Runner::new(RunSpec::Agent(SessionConfig {
            load: None,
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
