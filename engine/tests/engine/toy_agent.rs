//! Adding an agent is one file and one table row (CONTRIBUTING.md, "Adding an agent"):
//! this file is that file for a toy agent, written outside the crate with the agent kit
//! alone, and `TABLE` is the built-in table plus its one row. Making it by id, `--set`
//! with the range checks and messages every agent has, saving and loading through the
//! table, and training in a loop all work with nothing else written.

use crate::support::play_episodes;
use rand::RngExt;
use rltutor_engine::rl::agents::kit::{load_configured, load_fresh, make_configured, save_header};
use rltutor_engine::rl::agents::{
    self, AGENTS, Agent, AgentKind, AgentView, Diverged, EnvInfo, Experience, Fits, Learned, ParamEffect,
};
use rltutor_engine::rl::env::{Env, Obs};
use rltutor_engine::rl::envs;
use rltutor_engine::rl::params::float;
use rltutor_engine::rl::seeding::{self, Rng, rng_from_json, rng_to_json};

rltutor_engine::hyperparams! {
    /// The toy's one hyperparameter.
    pub struct ToyConfig;
    defaults: fn for_env(env);
    specs: d;
    bias: f64 = 0.5, float(0.0, 1.0), true, "the chance of choosing the last action";
}

/// Chooses the last action with probability `bias`, else the first; learns nothing but
/// counts its steps.
#[derive(Clone)]
struct ToyAgent {
    cfg: ToyConfig,
    seed: u64,
    info: EnvInfo,
    rng: Rng,
    steps: u64,
}

impl ToyAgent {
    fn new(env: &EnvInfo, seed: u64) -> Self {
        Self::with_config(env, ToyConfig::for_env(env), seed)
    }

    fn with_config(env: &EnvInfo, cfg: ToyConfig, seed: u64) -> Self {
        Self {
            cfg,
            seed,
            info: env.clone(),
            rng: seeding::stream(seed, "explore"),
            steps: 0,
        }
    }

    fn env_info(&self) -> EnvInfo {
        self.info.clone()
    }

    fn apply_live_params(&mut self) {}

    fn load(json: &serde_json::Value, env: &EnvInfo) -> Result<Self, String> {
        let mut agent: Self = load_fresh(json, env)?;
        agent.rng = rng_from_json(&json["rng"])?;
        agent.steps = json["steps"].as_u64().ok_or("`steps` must be a whole number")?;
        Ok(agent)
    }
}

rltutor_engine::configured!(ToyAgent, ToyConfig, "toy");

impl Agent for ToyAgent {
    rltutor_engine::configured_agent!();

    fn act(&mut self, _obs: &Obs) -> usize {
        if self.rng.random::<f64>() < self.cfg.bias {
            self.info.n_actions - 1
        } else {
            0
        }
    }

    fn greedy_action(&mut self, _obs: &Obs, _rng: &mut Rng) -> usize {
        usize::from(self.cfg.bias >= 0.5) * (self.info.n_actions - 1)
    }

    fn observe(&mut self, _e: &Experience) -> Result<Learned, Diverged> {
        self.steps += 1;
        Ok(Learned::default())
    }

    fn inspect(&mut self, _obs: &Obs) -> AgentView {
        AgentView::default()
    }

    fn save(&self) -> serde_json::Value {
        let mut json = save_header(self);
        json["seed"] = self.seed.into();
        json["rng"] = rng_to_json(&self.rng);
        json["steps"] = self.steps.into();
        json
    }
}

/// The built-in table and the toy's one row.
fn table() -> Vec<AgentKind> {
    let mut table = AGENTS.to_vec();
    table.push(AgentKind {
        id: "toy",
        summary: "a toy that leans one way",
        short: None,
        families: &[],
        legal_actions: false,
        fits: Fits::Any,
        tuned: &[],
        make: make_configured::<ToyAgent>,
        load: load_configured::<ToyAgent>,
    });
    table
}

fn cartpole() -> (Box<dyn Env>, EnvInfo) {
    let env = envs::make("CartPole-v1", &[]).unwrap();
    let info = EnvInfo::of(env.as_ref());
    (env, info)
}

#[test]
fn a_toy_agent_is_one_file_and_one_row() {
    let table = table();
    let (mut env, info) = cartpole();
    let settings = vec![("bias".to_string(), "0.9".to_string())];
    let mut toy = agents::make_from(&table, "toy", &info, &settings, 7).unwrap();
    assert_eq!(toy.kind(), "toy");
    // `--set help` and the panel read the declaration: name, default, range, doc.
    let spec = &toy.param_specs()[0];
    assert_eq!((spec.name, spec.live), ("bias", true));
    assert_eq!(spec.default.to_string(), "0.5");
    assert_eq!(toy.param_values()[0].1.to_string(), "0.9");
    // Bad values get the message every agent gives.
    let err = toy.set_param("bias", "2").unwrap_err().to_string();
    assert_eq!(err, "bias must be a number in [0, 1], got `2`");
    let err = toy.set_param("bais", "0.2").unwrap_err().to_string();
    assert!(
        err.contains("did you mean `bias`") && err.contains("agent `toy`"),
        "{err}"
    );
    assert_eq!(toy.set_param("bias", "0.8"), Ok(ParamEffect::Live));
    let before = play_episodes(toy.as_mut(), env.as_mut(), 3);
    assert!(
        before.iter().filter(|&&a| a == 1).count() * 2 > before.len(),
        "it leans as set"
    );
    // Saved and loaded through the table, it continues exactly.
    let saved = toy.save();
    assert_eq!(saved["kind"], "toy");
    assert_eq!(saved["params"]["bias"], 0.8);
    let mut loaded = agents::load_from(&table, &saved, &info).unwrap();
    assert_eq!(
        play_episodes(toy.as_mut(), env.as_mut(), 2),
        play_episodes(loaded.as_mut(), env.as_mut(), 2)
    );
    assert_eq!(toy.save(), loaded.save());
    // The built-in rows still work from the same table.
    assert_eq!(
        agents::make_from(&table, "dqn", &info, &[], 0).unwrap().kind(),
        "dqn"
    );
    assert!(agents::make_from(&table, "toys", &info, &[], 0).is_err());
}
