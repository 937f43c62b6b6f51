//! Prediction: estimating `V^π` of a fixed policy from its episodes.
//!
//! ```text
//! Monte Carlo (§5.1), at the end of each episode, for t = T−1 … 0:
//!     G ← γ·G + R_{t+1}
//!     first-visit: only if S_t is not among S_0 … S_{t−1}
//!     N(S_t) ← N(S_t) + 1;  V(S_t) ← V(S_t) + α_t·[G − V(S_t)]
//! TD(0) (§6.1), after every step:
//!     V(S) ← V(S) + α·[R + γ·V(S') − V(S)]          (V(terminal) = 0)
//! ```
//!
//! `α_t` is `1/N(S_t)` (the sample average of the returns, the book's "Returns(S_t)") when
//! `alpha` is 0, else the constant `alpha` (Example 6.2's constant-α MC).

use super::explain::{ValueUpdate, mc_explanation, td_explanation, waiting};
use super::{
    EpisodeLearner, Policy, Visit, Visits, check_estimate, first_visits, is_walk, state_of, step_size,
};
use crate::rl::agents::kit::{Configured, load_fresh, save_header, saved_field, set_configured};
use crate::rl::agents::{
    Agent, AgentView, Diverged, EnvInfo, EnvMatch, Experience, Explanation, Learned, ParamEffect,
    TrainingBudget, Tuned, tuned_config, tuned_episodes,
};
use crate::rl::env::Obs;
use crate::rl::params::{self, Hyperparams, ParamError, ParamKind, ParamSpec, ParamValue, float};
use crate::rl::seeding::{self, Rng, rng_from_json, rng_to_json};

/// The prediction agents' defaults per environment. Blackjack: Example 5.1's policy
/// (stick on 20 or 21) and 10,000 episodes (Figure 5.1's 500,000 would be minutes in the
/// tutor; 10,000 is its left column). The random walk: every estimate starting at 0.5,
/// halfway between the walk's two ends, and Example 6.2's 100 episodes. Elsewhere the
/// random policy from 0, for 1,000 episodes.
pub const PREDICTION_TUNED: &[Tuned] = &[
    Tuned {
        env: EnvMatch::Id("Blackjack-v1"),
        settings: &[("policy", "stick20")],
        episodes: Some(10_000),
    },
    Tuned {
        env: EnvMatch::Id("RandomWalk-5"),
        settings: &[("initial_v", "0.5")],
        episodes: Some(100),
    },
];

crate::hyperparams! {
    /// Monte Carlo prediction's settings.
    pub struct McPredictionConfig;
    defaults: fn generic(env);
    specs: d;
    visits: Visits = Visits::First, ParamKind::Choice(Visits::NAMES), true,
        "first: average the return after the first visit of a state in each episode (§5.1); every: after every visit";
    alpha: f64 = 0.0, float(0.0, 1.0), true,
        "step size α: 0 averages the returns (1/N(s)); a constant α weights recent episodes more (Example 6.2's constant-α MC)";
    gamma: f64 = 1.0, float(0.0, 1.0), true, "discount factor γ (the book's episodic tasks use 1)";
    initial_v: f64 = 0.0, float(-1e6, 1e6), false,
        "the value every V(s) starts at (RandomWalk 0.5 as in Example 6.2, otherwise 0)";
    policy: Policy = Policy::Random, ParamKind::Choice(Policy::NAMES), false,
        "the policy followed and evaluated: random (uniform) or stick20 (Blackjack: stick on 20 or 21, Example 5.1)";
}

crate::hyperparams! {
    /// TD(0) prediction's settings.
    pub struct Td0Config;
    defaults: fn generic(env);
    specs: d;
    alpha: f64 = 0.1, float(0.0, 1.0), true, "step size α of every update (Example 6.2 shows 0.05, 0.1, 0.15)";
    gamma: f64 = 1.0, float(0.0, 1.0), true, "discount factor γ (the book's episodic tasks use 1)";
    initial_v: f64 = 0.0, float(-1e6, 1e6), false,
        "the value every V(s) starts at (RandomWalk 0.5 as in Example 6.2, otherwise 0)";
    policy: Policy = Policy::Random, ParamKind::Choice(Policy::NAMES), false,
        "the policy followed and evaluated: random (uniform) or stick20 (Blackjack: stick on 20 or 21, Example 5.1)";
}

impl McPredictionConfig {
    /// The defaults for an environment: the generic ones with [`PREDICTION_TUNED`]'s row.
    pub fn for_env(env: &EnvInfo) -> Self {
        tuned_config(Self::generic(env), PREDICTION_TUNED, env)
    }
}

impl Td0Config {
    /// The defaults for an environment: the generic ones with [`PREDICTION_TUNED`]'s row.
    pub fn for_env(env: &EnvInfo) -> Self {
        tuned_config(Self::generic(env), PREDICTION_TUNED, env)
    }
}

/// What both prediction agents keep: the table of values, visit counts and the policy's
/// stream. (The random walk scores them against its true values: `Env::episode_metric`.)
#[derive(Clone, Debug)]
struct Values {
    info: EnvInfo,
    seed: u64,
    v: Vec<f64>,
    counts: Vec<u64>,
    rng: Rng,
    episodes: u64,
    last: Option<ValueUpdate>,
}

impl Values {
    fn new(env: &EnvInfo, seed: u64, initial_v: f64) -> Self {
        let n = env.observation_space.n_states().unwrap_or(1);
        let mut v = vec![initial_v; n];
        // Terminal states are worth 0 by definition; their estimates are never updated.
        for (s, value) in v.iter_mut().enumerate() {
            if is_walk(env) && (s == 0 || s + 1 == n) {
                *value = 0.0;
            }
        }
        Self {
            info: env.clone(),
            seed,
            v,
            counts: vec![0; n],
            rng: seeding::stream(seed, "explore"),
            episodes: 0,
            last: None,
        }
    }

    fn env_info(&self) -> EnvInfo {
        self.info.clone()
    }

    /// The evaluated policy's action, from the agent's own stream.
    fn act(&mut self, policy: Policy, obs: &Obs) -> usize {
        policy.action(state_of(obs), self.info.n_actions, &mut self.rng)
    }

    fn view(&self, obs: &Obs, scalars: Vec<(&'static str, f64)>) -> AgentView {
        let s = state_of(obs);
        let mut scalars = scalars;
        scalars.push(("V(s)", self.v.get(s).copied().unwrap_or(0.0)));
        AgentView {
            state_values: Some(self.v.clone()),
            scalars,
            ..AgentView::default()
        }
    }

    fn check(&self, value: f64) -> Result<(), Diverged> {
        check_estimate("V", value, &self.counts)
    }

    fn save(&self, agent: &dyn Agent) -> serde_json::Value {
        let mut json = save_header(agent);
        json["seed"] = self.seed.into();
        json["v"] = serde_json::json!(self.v);
        json["counts"] = serde_json::json!(self.counts);
        json["episodes"] = self.episodes.into();
        json["rng"] = rng_to_json(&self.rng);
        json
    }

    fn load(&mut self, json: &serde_json::Value) -> Result<(), String> {
        let v: Vec<f64> = saved_field(json, "agent", "v")?;
        let counts: Vec<u64> = saved_field(json, "agent", "counts")?;
        if v.len() != self.v.len() || counts.len() != self.v.len() || v.iter().any(|x| !x.is_finite()) {
            return Err(format!(
                "its tables need {} finite entries for this environment",
                self.v.len()
            ));
        }
        (self.v, self.counts) = (v, counts);
        self.episodes = saved_field(json, "agent", "episodes")?;
        self.rng = rng_from_json(&json["rng"])?;
        Ok(())
    }
}

/// `set_param` that refuses Blackjack's policy on other environments.
fn set_checked<A: Configured>(
    agent: &mut A,
    info: &EnvInfo,
    name: &str,
    value: &str,
) -> Result<ParamEffect, ParamError> {
    if name == "policy" && Policy::from_name(value) == Some(Policy::Stick20) && !super::is_blackjack(info) {
        return Err(ParamError::Invalid {
            name: name.to_string(),
            value: value.to_string(),
            expected: "random: stick20 is Blackjack's policy".to_string(),
        });
    }
    set_configured(agent, name, value)
}

/// What both prediction agents (a `cfg` with `policy` and a `values: Values`) have alike:
/// `inherent` their constructors and table; `agent` their `Agent` methods but for
/// learning, inspecting, explaining and saving.
macro_rules! prediction_agent {
    (inherent $config:ident) => {
        pub fn new(env: &EnvInfo, seed: u64) -> Self {
            Self::with_config(env, $config::for_env(env), seed)
        }

        fn apply_live_params(&mut self) {}

        pub fn values(&self) -> &[f64] {
            &self.values.v
        }
    };
    (agent) => {
        fn kind(&self) -> &'static str {
            Self::KIND
        }

        fn act(&mut self, obs: &Obs) -> usize {
            self.values.act(self.cfg.policy, obs)
        }

        /// A prediction agent has no greedy policy of its own: it follows the one it evaluates.
        fn greedy_action(&mut self, obs: &Obs, rng: &mut Rng) -> usize {
            self.cfg
                .policy
                .action(state_of(obs), self.values.info.n_actions, rng)
        }

        fn param_specs(&self) -> Vec<ParamSpec> {
            self.defaults().specs()
        }

        fn param_values(&self) -> Vec<(&'static str, ParamValue)> {
            self.cfg.values()
        }

        fn set_param(&mut self, name: &str, value: &str) -> Result<ParamEffect, ParamError> {
            params::find(Self::KIND, &self.param_specs(), name)?;
            let info = self.values.info.clone();
            set_checked(self, &info, name, value)
        }

        fn default_budget(&self) -> Option<TrainingBudget> {
            Some(TrainingBudget::Episodes(tuned_episodes(
                PREDICTION_TUNED,
                &self.values.info,
                1_000,
            )))
        }
    };
}

/// Monte Carlo prediction, first-visit or every-visit.
#[derive(Clone, Debug)]
pub struct McPrediction {
    cfg: McPredictionConfig,
    values: Values,
    episode: Vec<Visit>,
    seen: Vec<bool>,
}

impl McPrediction {
    prediction_agent!(inherent McPredictionConfig);

    pub fn with_config(env: &EnvInfo, cfg: McPredictionConfig, seed: u64) -> Self {
        let values = Values::new(env, seed, cfg.initial_v);
        let seen = vec![false; values.v.len()];
        Self {
            cfg,
            values,
            episode: Vec::new(),
            seen,
        }
    }

    pub fn load(json: &serde_json::Value, env: &EnvInfo) -> Result<Self, String> {
        let mut agent: Self = load_fresh(json, env)?;
        agent.values.load(json)?;
        agent.episode = saved_field(json, "agent", "episode")?;
        Ok(agent)
    }
}

impl EpisodeLearner for McPrediction {
    fn episode_mut(&mut self) -> &mut Vec<Visit> {
        &mut self.episode
    }

    /// The backward pass over a finished episode (module documentation).
    fn learn_from_episode(&mut self) -> Result<(), Diverged> {
        let first = first_visits(self.episode.iter().map(|v| v.state), &mut self.seen);
        let mut g = 0.0;
        let mut updated = 0;
        let mut last = None;
        for (t, visit) in self.episode.iter().enumerate().rev() {
            g = self.cfg.gamma * g + visit.reward;
            if self.cfg.visits == Visits::First && !first[t] {
                continue;
            }
            let s = visit.state;
            self.values.counts[s] += 1;
            let alpha = step_size(self.cfg.alpha, self.values.counts[s]);
            let old = self.values.v[s];
            self.values.v[s] = old + alpha * (g - old);
            self.values.check(self.values.v[s])?;
            updated += 1;
            last = Some(ValueUpdate {
                state: s,
                old,
                new: self.values.v[s],
                alpha,
                target: g,
                reward: visit.reward,
                next_value: None,
                gamma: self.cfg.gamma,
                count: self.values.counts[s],
                steps: self.episode.len(),
                updated,
                terminated: true,
            });
        }
        self.values.last = last;
        Ok(())
    }
}

crate::configured!(McPrediction, McPredictionConfig, "mc-prediction", via values);

impl Agent for McPrediction {
    prediction_agent!(agent);

    fn observe(&mut self, e: &Experience) -> Result<Learned, Diverged> {
        self.observe_step(e)
    }

    fn end_episode(&mut self) {
        self.values.episodes += 1;
        self.episode.clear();
    }

    fn inspect(&mut self, obs: &Obs) -> AgentView {
        self.values
            .view(obs, vec![("episodes", self.values.episodes as f64)])
    }

    fn explain_last_update(&self) -> Option<Explanation> {
        if !self.episode.is_empty() {
            return Some(waiting(self.episode.len(), self.values.last.as_ref()));
        }
        self.values
            .last
            .as_ref()
            .map(|u| mc_explanation(u, self.cfg.visits, self.cfg.alpha))
    }

    fn save(&self) -> serde_json::Value {
        let mut json = self.values.save(self);
        json["episode"] = serde_json::json!(self.episode);
        json
    }
}

/// TD(0) prediction.
#[derive(Clone, Debug)]
pub struct Td0 {
    cfg: Td0Config,
    values: Values,
}

impl Td0 {
    prediction_agent!(inherent Td0Config);

    pub fn with_config(env: &EnvInfo, cfg: Td0Config, seed: u64) -> Self {
        let values = Values::new(env, seed, cfg.initial_v);
        Self { cfg, values }
    }

    pub fn load(json: &serde_json::Value, env: &EnvInfo) -> Result<Self, String> {
        let mut agent: Self = load_fresh(json, env)?;
        agent.values.load(json)?;
        Ok(agent)
    }
}

crate::configured!(Td0, Td0Config, "td0", via values);

impl Agent for Td0 {
    prediction_agent!(agent);

    fn observe(&mut self, e: &Experience) -> Result<Learned, Diverged> {
        let (s, s_next) = (state_of(&e.obs), state_of(&e.next_obs));
        let next_value = if e.terminated { 0.0 } else { self.values.v[s_next] };
        let target = e.reward + self.cfg.gamma * next_value;
        let old = self.values.v[s];
        let td_error = target - old;
        self.values.v[s] = old + self.cfg.alpha * td_error;
        self.values.counts[s] += 1;
        self.values.last = Some(ValueUpdate {
            state: s,
            old,
            new: self.values.v[s],
            alpha: self.cfg.alpha,
            target,
            reward: e.reward,
            next_value: Some((s_next, next_value)),
            gamma: self.cfg.gamma,
            count: self.values.counts[s],
            steps: 1,
            updated: 1,
            terminated: e.terminated,
        });
        self.values.check(self.values.v[s])?;
        Ok(Learned {
            td_error: Some(td_error),
            loss: None,
        })
    }

    fn end_episode(&mut self) {
        self.values.episodes += 1;
    }

    fn inspect(&mut self, obs: &Obs) -> AgentView {
        self.values.view(
            obs,
            vec![
                ("alpha", self.cfg.alpha),
                ("episodes", self.values.episodes as f64),
            ],
        )
    }

    fn explain_last_update(&self) -> Option<Explanation> {
        self.values.last.as_ref().map(td_explanation)
    }

    fn save(&self) -> serde_json::Value {
        self.values.save(self)
    }
}
