//! The table of agents and the one way in and out of it: [`make`] an agent by id, [`load`]
//! one from its save file. This file imports every agent; no agent imports it.

use super::kind::{AgentKind, Family, Fits};
use super::kit::{load_configured, make_configured};
use super::q_learning::{Rule, TabularQ};
use super::random::RandomAgent;
use super::{
    Agent, EnvInfo, MakeAgentError, SAVE_VERSION, a2c, bandit, dqn, imitation, mc_td, ppo, q_learning,
    reinforce, saved_weights,
};

/// Every agent `run --agent` and lessons accept, in the order they are listed.
pub const AGENTS: &[AgentKind] = &[
    AgentKind {
        id: "random",
        summary: "uniformly random actions; learns nothing",
        short: Some("rand"),
        // The baseline both families are compared with.
        families: &[(Family::Tabular, 3), (Family::Neural, 5)],
        legal_actions: true,
        fits: Fits::Any,
        tuned: &[],
        make: |env, seed| Ok(Box::new(RandomAgent::new(env, seed))),
        load: |json, env| Ok(Box::new(RandomAgent::load(json, env)?)),
    },
    AgentKind {
        id: "q-learning",
        summary: "tabular Q-learning with ε-greedy exploration",
        short: Some("Q"),
        families: &[(Family::Tabular, 1)],
        legal_actions: true,
        fits: Fits::Any,
        tuned: q_learning::OFF_POLICY_TUNED,
        make: |env, seed| Ok(Box::new(TabularQ::new(Rule::QLearning, env, seed)?)),
        load: |json, env| Ok(Box::new(TabularQ::load(Rule::QLearning, json, env)?)),
    },
    AgentKind {
        id: "sarsa",
        summary: "tabular SARSA with ε-greedy exploration",
        short: None,
        families: &[(Family::Tabular, 2)],
        legal_actions: true,
        fits: Fits::Any,
        tuned: q_learning::ON_POLICY_TUNED,
        make: |env, seed| Ok(Box::new(TabularQ::new(Rule::Sarsa, env, seed)?)),
        load: |json, env| Ok(Box::new(TabularQ::load(Rule::Sarsa, json, env)?)),
    },
    // Issue 16 (bandits, cliff walking): Expected SARSA, Double Q-learning, the bandit agent.
    AgentKind {
        id: "expected-sarsa",
        summary: "tabular Expected SARSA: the next state's value under the ε-greedy policy",
        short: None,
        families: &[],
        legal_actions: true,
        fits: Fits::Any,
        tuned: q_learning::ON_POLICY_TUNED,
        make: |env, seed| Ok(Box::new(TabularQ::new(Rule::ExpectedSarsa, env, seed)?)),
        load: |json, env| Ok(Box::new(TabularQ::load(Rule::ExpectedSarsa, json, env)?)),
    },
    AgentKind {
        id: "double-q-learning",
        summary: "tabular Double Q-learning: two tables, each valued by the other (no maximisation bias)",
        short: None,
        families: &[],
        legal_actions: true,
        fits: Fits::Any,
        tuned: q_learning::OFF_POLICY_TUNED,
        make: |env, seed| Ok(Box::new(TabularQ::new(Rule::DoubleQ, env, seed)?)),
        load: |json, env| Ok(Box::new(TabularQ::load(Rule::DoubleQ, json, env)?)),
    },
    AgentKind {
        id: "bandit",
        summary: "the bandit methods of Sutton & Barto ch. 2: ε-greedy, optimistic, UCB, gradient (--set method=…)",
        short: None,
        families: &[],
        legal_actions: false,
        fits: Fits::Any,
        tuned: &[],
        make: make_configured::<bandit::BanditAgent>,
        load: load_configured::<bandit::BanditAgent>,
    },
    // (end of issue 16's bandits block)
    AgentKind {
        id: "dqn",
        summary: "deep Q-learning with a replay buffer and a target network",
        short: None,
        families: &[(Family::Neural, 4)],
        legal_actions: false,
        fits: Fits::Any,
        tuned: dqn::TUNED,
        make: make_configured::<dqn::DqnAgent>,
        load: load_configured::<dqn::DqnAgent>,
    },
    AgentKind {
        id: "reinforce",
        summary: "Monte-Carlo policy gradient, one update per episode",
        short: Some("PG"),
        families: &[(Family::Neural, 1)],
        legal_actions: false,
        fits: Fits::Any,
        tuned: &[],
        make: make_configured::<reinforce::ReinforceAgent>,
        load: load_configured::<reinforce::ReinforceAgent>,
    },
    AgentKind {
        id: "a2c",
        summary: "advantage actor-critic on n-step returns",
        short: None,
        families: &[(Family::Neural, 2)],
        legal_actions: false,
        fits: Fits::Any,
        tuned: &[],
        make: make_configured::<a2c::A2cAgent>,
        load: load_configured::<a2c::A2cAgent>,
    },
    AgentKind {
        id: "ppo",
        summary: "proximal policy optimisation with GAE(λ) and a clipped surrogate",
        short: None,
        families: &[(Family::Neural, 3)],
        legal_actions: false,
        fits: Fits::Any,
        tuned: &[],
        make: make_configured::<ppo::PpoAgent>,
        load: load_configured::<ppo::PpoAgent>,
    },
    AgentKind {
        id: "imitation",
        summary: "a classifier trained on the lucky games of a random player",
        short: None,
        families: &[],
        legal_actions: false,
        fits: Fits::Any,
        tuned: &[],
        make: make_configured::<imitation::ImitationAgent>,
        load: load_configured::<imitation::ImitationAgent>,
    },
    // Issue 16: Monte Carlo and TD (Sutton & Barto chapters 5 and 6), discrete states only.
    AgentKind {
        id: "mc-prediction",
        summary: "Monte Carlo prediction of a fixed policy's V, first-visit or every-visit (S&B §5.1)",
        short: None,
        families: &[],
        legal_actions: false,
        fits: Fits::DiscreteStates,
        tuned: mc_td::PREDICTION_TUNED,
        make: make_configured::<mc_td::prediction::McPrediction>,
        load: load_configured::<mc_td::prediction::McPrediction>,
    },
    AgentKind {
        id: "td0",
        summary: "TD(0) prediction of a fixed policy's V (S&B §6.1)",
        short: None,
        families: &[],
        legal_actions: false,
        fits: Fits::DiscreteStates,
        tuned: mc_td::PREDICTION_TUNED,
        make: make_configured::<mc_td::prediction::Td0>,
        load: load_configured::<mc_td::prediction::Td0>,
    },
    AgentKind {
        id: "mc-es",
        summary: "Monte Carlo control with exploring starts (S&B §5.3)",
        short: None,
        families: &[],
        legal_actions: false,
        fits: Fits::DiscreteStates,
        tuned: mc_td::CONTROL_TUNED,
        make: make_configured::<mc_td::control::McEs>,
        load: load_configured::<mc_td::control::McEs>,
    },
    AgentKind {
        id: "mc-control",
        summary: "on-policy first-visit Monte Carlo control, ε-soft (S&B §5.4)",
        short: None,
        families: &[],
        legal_actions: false,
        fits: Fits::DiscreteStates,
        tuned: mc_td::CONTROL_TUNED,
        make: make_configured::<mc_td::control::McEpsilonSoft>,
        load: load_configured::<mc_td::control::McEpsilonSoft>,
    },
];

/// The ids of [`AGENTS`], in order.
pub const AGENT_KINDS: &[&str] = &{
    let mut ids = [""; AGENTS.len()];
    let mut i = 0;
    while i < AGENTS.len() {
        ids[i] = AGENTS[i].id;
        i += 1;
    }
    ids
};

/// The kind with this id (case-insensitive).
pub fn kind(id: &str) -> Option<&'static AgentKind> {
    AGENTS.iter().find(|k| k.id.eq_ignore_ascii_case(id))
}

/// The name of agent `id` for narrow columns (its own id when it has no shorter one or is
/// not in the table).
pub fn short_name(id: &str) -> &str {
    match AGENTS.iter().find(|k| k.id == id) {
        Some(kind) => kind.short_name(),
        None => id,
    }
}

/// The agents the tutor's comparison view offers with agent `id`, `id` among them: the
/// members of its first family in their places there; none when it has no family.
pub fn family_of(id: &str) -> Vec<&'static str> {
    let Some(&(family, _)) = AGENTS
        .iter()
        .find(|k| k.id == id)
        .and_then(|k| k.families.first())
    else {
        return Vec::new();
    };
    let mut members: Vec<(u8, &'static str)> = AGENTS
        .iter()
        .filter_map(|k| {
            let &(_, place) = k.families.iter().find(|(f, _)| *f == family)?;
            Some((place, k.id))
        })
        .collect();
    members.sort();
    members.into_iter().map(|(_, id)| id).collect()
}

/// Refuses an agent that would take any action anywhere on an environment whose states
/// allow different actions.
fn check_legal_actions(kind: &AgentKind, env: &EnvInfo) -> Result<(), MakeAgentError> {
    if env.legal_actions.is_none() || kind.legal_actions {
        return Ok(());
    }
    let keeping: Vec<&str> = AGENTS.iter().filter(|k| k.legal_actions).map(|k| k.id).collect();
    Err(MakeAgentError::Unsupported {
        kind: kind.id.to_string(),
        env: env.id.clone(),
        why: format!(
            "its states allow different actions, and only {} keep to each state's own",
            keeping.join(", ")
        ),
    })
}

/// Makes an agent by id, applies `settings` (`name=value` pairs, validated), and seeds
/// its streams from `seed`.
pub fn make(
    kind: &str,
    env: &EnvInfo,
    settings: &[(String, String)],
    seed: u64,
) -> Result<Box<dyn Agent>, MakeAgentError> {
    make_from(AGENTS, kind, env, settings, seed)
}

/// [`make`] from another table than [`AGENTS`] (a test's, with a toy agent's row).
pub fn make_from(
    table: &[AgentKind],
    kind: &str,
    env: &EnvInfo,
    settings: &[(String, String)],
    seed: u64,
) -> Result<Box<dyn Agent>, MakeAgentError> {
    let Some(agent_kind) = table.iter().find(|k| k.id.eq_ignore_ascii_case(kind)) else {
        return Err(MakeAgentError::UnknownAgent {
            kind: kind.to_string(),
            suggestion: crate::rl::params::did_you_mean(kind, AGENT_KINDS),
            agents: AGENT_KINDS.join(", "),
        });
    };
    check_legal_actions(agent_kind, env)?;
    agent_kind.fits.check(agent_kind.id, env)?;
    let mut agent = (agent_kind.make)(env, seed)?;
    for (name, value) in settings {
        agent.set_param(name, value)?;
    }
    Ok(agent)
}

/// A version-1 save file in the current form: its random-stream states rewritten.
fn migrate_v1(json: &serde_json::Value) -> Result<serde_json::Value, String> {
    let mut json = json.clone();
    let rng = &mut json["rng"];
    // Tabular and random agents saved one stream as `rng`, neural ones named streams.
    if rng.get("seed").is_some() {
        *rng = crate::rl::seeding::rng_json_from_v1(rng)?;
    } else if let Some(streams) = rng.as_object_mut() {
        for (name, state) in streams.iter_mut() {
            *state = crate::rl::seeding::rng_json_from_v1(state).map_err(|e| format!("`rng.{name}`: {e}"))?;
        }
    }
    json["version"] = SAVE_VERSION.into();
    Ok(json)
}

/// Restores an agent saved with [`Agent::save`] for the environment `env`, dispatching on
/// its `kind`. The loaded agent acts and continues exactly as the saved one would have
/// (tables, counters, hyperparameters and random-stream positions are all restored).
/// The error says what is wrong with the file.
pub fn load(json: &serde_json::Value, env: &EnvInfo) -> Result<Box<dyn Agent>, String> {
    load_from(AGENTS, json, env)
}

/// [`load`] from another table than [`AGENTS`].
pub fn load_from(
    table: &[AgentKind],
    json: &serde_json::Value,
    env: &EnvInfo,
) -> Result<Box<dyn Agent>, String> {
    if json["format"] != "rltutor-agent" {
        return Err("it is not an rltutor agent file (no `\"format\": \"rltutor-agent\"`)".to_string());
    }
    let migrated;
    let json = match json["version"].as_u64() {
        Some(SAVE_VERSION) => json,
        Some(1) => {
            migrated = migrate_v1(json)?;
            &migrated
        }
        _ => {
            return Err(format!(
                "it has format version {}, and this rltutor reads versions 1 and {SAVE_VERSION}",
                json["version"]
            ));
        }
    };
    let kind = json["kind"].as_str().ok_or("it names no agent `kind`")?;
    saved_weights::refuse_unusable(json)?;
    let agent_kind = table.iter().find(|k| k.id == kind).ok_or_else(|| {
        format!(
            "it holds a `{kind}` agent, which this rltutor cannot load; loadable agents: {}",
            AGENT_KINDS.join(", ")
        )
    })?;
    check_legal_actions(agent_kind, env).map_err(|e| e.to_string())?;
    (agent_kind.load)(json, env)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn envs() -> Vec<EnvInfo> {
        ["CartPole-v1", "Taxi-v3"]
            .iter()
            .map(|id| EnvInfo::of(crate::rl::envs::make(id, &[]).unwrap().as_ref()))
            .collect()
    }

    /// Every declared hyperparameter takes its own default back (so its kind fits its
    /// type), and the values come in the specs' order.
    #[test]
    fn every_hyperparameter_takes_its_default() {
        for env in envs() {
            for kind in AGENTS {
                let Ok(mut agent) = make(kind.id, &env, &[], 1) else {
                    continue;
                };
                let specs = agent.param_specs();
                let names: Vec<&str> = agent.param_values().iter().map(|(n, _)| *n).collect();
                assert_eq!(
                    names,
                    specs.iter().map(|s| s.name).collect::<Vec<_>>(),
                    "{}",
                    kind.id
                );
                for spec in &specs {
                    agent
                        .set_param(spec.name, &spec.default.to_string())
                        .unwrap_or_else(|e| panic!("{} {}: {e}", kind.id, spec.name));
                    let value = agent.param_values().into_iter().find(|(n, _)| *n == spec.name);
                    assert_eq!(
                        value.map(|(_, v)| v),
                        Some(spec.default.clone()),
                        "{} {}",
                        kind.id,
                        spec.name
                    );
                }
            }
        }
    }

    #[test]
    fn the_table_names_each_agent_once_and_makes_it() {
        for (i, kind) in AGENTS.iter().enumerate() {
            assert_eq!(AGENT_KINDS[i], kind.id);
            // Each makes on CartPole or, if it needs discrete states, on Taxi.
            let made = envs().iter().find_map(|env| make(kind.id, env, &[], 0).ok());
            assert_eq!(made.map(|a| a.kind()), Some(kind.id));
        }
        let mut ids = AGENT_KINDS.to_vec();
        ids.dedup();
        assert_eq!(ids.len(), AGENTS.len());
    }
}
