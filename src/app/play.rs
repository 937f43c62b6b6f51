//! Play mode: the student is the agent. Each key is an action; the reward and the state
//! are shown; "compare" runs a random agent on the same episode start for a side-by-side.

use super::{AppError, Key, keymap};
use crate::rl::agents::{self, EnvInfo};
use crate::rl::env::{Env, Frame, Obs};
use crate::rl::envs;
use crate::rl::envs::taxi::IN_TAXI;
use crate::rl::seeding;

/// A reward at or below this counts as a penalty (Taxi's illegal pick-up or drop-off).
pub const PENALTY: f64 = -10.0;

/// How one episode went.
#[derive(Clone, Debug, PartialEq)]
pub struct EpisodeSummary {
    pub steps: usize,
    pub penalties: usize,
    pub ret: f64,
    pub success: bool,
    /// Cut off by the step limit (or by the cap for environments without one).
    pub cut_off: bool,
}

pub struct PlayState {
    pub env_id: String,
    env_args: Vec<(String, String)>,
    env: Box<dyn Env>,
    pub obs: Obs,
    /// The seed this episode started from (the random agent starts from the same one).
    pub episode_seed: u64,
    pub episode: u64,
    base_seed: u64,
    pub steps: usize,
    pub penalties: usize,
    pub total: f64,
    pub last_reward: Option<f64>,
    pub last_action: Option<usize>,
    pub done: Option<EpisodeSummary>,
    /// The random agent's episode from the same start, once asked for.
    pub random: Option<EpisodeSummary>,
    pub message: Option<String>,
}

impl PlayState {
    pub fn new(env_id: &str, env_args: &[(String, String)], seed: u64) -> Result<Self, AppError> {
        let env = envs::make(env_id, env_args)?;
        let obs = env.state();
        let mut play = Self {
            env_id: env.id().to_string(),
            env_args: env_args.to_vec(),
            env,
            obs,
            episode_seed: 0,
            episode: 0,
            base_seed: seeding::derive_seed(seed, "play"),
            steps: 0,
            penalties: 0,
            total: 0.0,
            last_reward: None,
            last_action: None,
            done: None,
            random: None,
            message: None,
        };
        play.restart();
        Ok(play)
    }

    /// A new episode from the next seed.
    pub fn restart(&mut self) {
        self.episode_seed = self.base_seed.wrapping_add(self.episode);
        self.episode += 1;
        self.obs = self.env.reset(Some(self.episode_seed));
        self.steps = 0;
        self.penalties = 0;
        self.total = 0.0;
        self.last_reward = None;
        self.last_action = None;
        self.done = None;
        self.random = None;
        self.message = None;
    }

    pub fn frame(&self) -> Frame {
        self.env.frame()
    }

    pub fn action_names(&self) -> &'static [&'static str] {
        self.env.action_names()
    }

    pub fn n_actions(&self) -> usize {
        self.env.n_actions()
    }

    /// The action a key takes in this environment, from its action names (see
    /// [`keymap::play_keys`]), or Taxi's Enter.
    pub fn action_for(&self, key: Key) -> Option<usize> {
        if key == Key::Enter {
            return self.enter_action();
        }
        keymap::play_keys(self.action_names())
            .into_iter()
            .find(|k| k.keys.contains(&key))
            .map(|k| k.action)
    }

    /// The keys of each action as the play screen lists them: (keys, action).
    pub fn keys(&self) -> Vec<(String, usize)> {
        let enter = self.enter_choices();
        keymap::play_keys(self.action_names())
            .into_iter()
            .map(|k| {
                let label = k.label();
                if enter.contains(&k.action) {
                    (format!("{label}/Enter"), k.action)
                } else {
                    (label, k.action)
                }
            })
            .collect()
    }

    /// A smart key beside the table's: in Taxi, Enter picks up while the passenger waits
    /// and drops off once aboard.
    fn enter_action(&self) -> Option<usize> {
        let Frame::Taxi(taxi) = self.frame() else {
            return None;
        };
        let wanted = if taxi.passenger == IN_TAXI {
            DROPOFF
        } else {
            PICKUP
        };
        self.action_names().iter().position(|name| *name == wanted)
    }

    /// The actions Enter can take here.
    fn enter_choices(&self) -> Vec<usize> {
        if !matches!(self.frame(), Frame::Taxi(_)) {
            return Vec::new();
        }
        let names = self.action_names();
        [PICKUP, DROPOFF]
            .iter()
            .filter_map(|wanted| names.iter().position(|name| name == wanted))
            .collect()
    }

    /// Takes an action as the student.
    pub fn act(&mut self, action: usize) {
        if self.done.is_some() {
            self.message = Some("the episode is over: press r for a new one".to_string());
            return;
        }
        match self.env.step(action) {
            Ok(step) => {
                self.steps += 1;
                self.total += step.reward;
                self.penalties += usize::from(step.reward <= PENALTY);
                self.last_reward = Some(step.reward);
                self.last_action = Some(action);
                self.obs = step.obs;
                self.message = None;
                if step.done() {
                    self.done = Some(EpisodeSummary {
                        steps: self.steps,
                        penalties: self.penalties,
                        ret: self.total,
                        success: self.env.is_success(&step),
                        cut_off: step.truncated && !step.terminated,
                    });
                }
            }
            Err(e) => self.message = Some(e.to_string()),
        }
    }

    /// Runs a random agent for one episode from this episode's start.
    pub fn compare_with_random(&mut self) {
        match run_random_episode(&self.env_id, &self.env_args, self.episode_seed) {
            Ok(summary) => self.random = Some(summary),
            Err(e) => self.message = Some(e.to_string()),
        }
    }
}

/// One episode of the random agent from a reset with `reset_seed`.
pub fn run_random_episode(
    env_id: &str,
    env_args: &[(String, String)],
    reset_seed: u64,
) -> Result<EpisodeSummary, AppError> {
    let mut env = envs::make(env_id, env_args)?;
    let mut agent = agents::make("random", &EnvInfo::of(env.as_ref()), &[], reset_seed)?;
    let mut obs = env.reset(Some(reset_seed));
    let mut summary = EpisodeSummary {
        steps: 0,
        penalties: 0,
        ret: 0.0,
        success: false,
        cut_off: false,
    };
    // Environments without a time limit could run for ever under a random policy.
    const CAP: usize = 10_000;
    loop {
        let action = agent.act(&obs);
        let step = env.step(action)?;
        summary.steps += 1;
        summary.ret += step.reward;
        summary.penalties += usize::from(step.reward <= PENALTY);
        obs = step.obs;
        if step.done() {
            summary.success = env.is_success(&step);
            summary.cut_off = step.truncated && !step.terminated;
            return Ok(summary);
        }
        if summary.steps >= CAP {
            summary.cut_off = true;
            return Ok(summary);
        }
    }
}

/// The names of the actions Taxi's Enter chooses between.
const PICKUP: &str = "Pickup";
const DROPOFF: &str = "Dropoff";
