//! What `rltutor run` trains: a lesson's setup, a file written by `--save`, or the
//! environment and agent named on the command line.

use crate::cli::RunArgs;
use crate::error::Failure;
use crate::rl::agents::{self, Agent, EnvInfo, TrainingBudget};
use std::path::Path;

/// What a lesson adds to a run after [`apply_lesson`] has filled in its environment, agent
/// and seed: its agent settings and its challenge's training budget.
#[derive(Default)]
pub struct FromLesson {
    pub settings: Vec<(String, String)>,
    pub budget: Option<TrainingBudget>,
    /// The built-in player the setup starts from (its agent's `load`).
    pub player: Option<String>,
}

/// Fills `args` with lesson `id`'s challenge setup (its env, env args, agent, and seed unless
/// `--seed` gives one); `--env-arg`s given on the command line come after the
/// lesson's, so they win.
pub fn apply_lesson(
    args: &mut RunArgs,
    id: &str,
    course: &crate::lesson::course::Course,
) -> Result<FromLesson, Failure> {
    use crate::lesson;
    let lessons = course.lessons()?;
    let found = lesson::find(&lessons, id)?;
    // The setup its challenge is graded in, else the last page's that trains an agent.
    let setup = std::iter::once(found.challenge_setup())
        .chain((0..found.pages.len()).rev().map(|i| found.setup_at(i)))
        .chain(std::iter::once(&found.setup))
        .find(|s| s.agent.is_some())
        .ok_or_else(|| {
            Failure::bad(format!(
                "lesson `{id}` trains no agent (its pages plan with a planner): try `{}`",
                crate::commands::solve::command_for(found)
            ))
        })?;
    if args.load.is_some() {
        return Err(Failure::bad(
            "--lesson and --load cannot be combined: a lesson starts a fresh agent",
        ));
    }
    let agent = setup.agent.as_ref().expect("found by having one");
    args.env = Some(setup.env.clone());
    args.agent = Some(agent.kind.clone());
    let given = std::mem::take(&mut args.env_args.env_arg);
    args.env_args.env_arg = setup
        .env_arg_pairs()
        .iter()
        .map(|(k, v)| format!("{k}={v}"))
        .chain(given)
        .collect();
    // `--seed 0` is a seed like any other: only a missing `--seed` takes the lesson's.
    args.seed.get_or_insert(setup.seed);
    let budget = found.challenge_budget().map(TrainingBudget::Episodes);
    Ok(FromLesson {
        settings: agent.setting_pairs(),
        budget,
        player: agent.load.clone(),
    })
}

/// The largest counter a save file may hold: 2^53, the largest whole number every JSON
/// reader keeps exactly, and more steps than a run could take in centuries.
pub const MAX_COUNT: u64 = 1 << 53;

/// A file written by `--save`, read for `--load`.
pub struct Saved {
    pub json: serde_json::Value,
    pub path: String,
}

impl Saved {
    pub fn read(path: &Path) -> Result<Self, Failure> {
        let text = crate::files::read_text_limited(path, crate::files::MAX_SAVE_BYTES)
            .map_err(|e| Failure::bad(format!("cannot read --load file `{}`: {e}", path.display())))?;
        let json = serde_json::from_str(&text).map_err(|e| {
            Failure::bad(format!(
                "--load file `{}` is damaged: it is not valid JSON ({e}); load a file written by `rltutor run --save`",
                path.display()
            ))
        })?;
        let saved = Self {
            json,
            path: path.display().to_string(),
        };
        saved.check_counters()?;
        Ok(saved)
    }

    /// A run's counters (episodes, steps, updates) only ever grow by one: a value near the
    /// 64-bit maximum is an edited file, and continuing would wrap it to 0 (or stop the
    /// program). Every whole-number counter must stay within [`MAX_COUNT`].
    fn check_counters(&self) -> Result<(), Failure> {
        let json = &self.json;
        let top = ["episode", "steps"].map(|k| (k.to_string(), &json[k]));
        let nested = ["counters", "run"].into_iter().flat_map(|group| {
            json[group]
                .as_object()
                .into_iter()
                .flatten()
                // A seed is any 64-bit number, not a count.
                .filter(|(k, v)| v.is_u64() && k.as_str() != "seed")
                .map(move |(k, v)| (format!("{group}.{k}"), v))
        });
        for (name, value) in top.into_iter().chain(nested) {
            if let Some(n) = value.as_u64()
                && n > MAX_COUNT
            {
                return Err(Failure::bad(format!(
                    "--load file `{}` is damaged: `{name}` is {n}, beyond any run (at most {MAX_COUNT}); load a file written by `rltutor run --save`",
                    self.path
                )));
            }
        }
        Ok(())
    }

    /// The environment the agent was trained on, and its arguments.
    fn env(&self) -> Result<ChosenEnv, Failure> {
        let json = &self.json;
        let id = json["run"]["env"]
            .as_str()
            .or(json["env"]["id"].as_str())
            .ok_or_else(|| {
                Failure::bad(format!(
                    "--load file `{}` does not say which environment it was trained on; add --env ENV",
                    self.path
                ))
            })?;
        let args = json["run"]["env_args"]
            .as_array()
            .map(|pairs| {
                pairs
                    .iter()
                    .filter_map(|p| Some((p[0].as_str()?.to_string(), p[1].as_str()?.to_string())))
                    .collect()
            })
            .unwrap_or_default();
        Ok(ChosenEnv {
            id: id.to_string(),
            args,
        })
    }
}

/// An environment id with its arguments.
pub struct ChosenEnv {
    pub id: String,
    pub args: Vec<(String, String)>,
}

/// The environment to train on: `--env`, else the one the loaded agent was trained on (with
/// its arguments unless `--env-arg` gives others). `None` when neither says.
pub fn chosen_env(
    env: Option<&str>,
    env_args: Vec<(String, String)>,
    saved: Option<&Saved>,
) -> Result<Option<ChosenEnv>, Failure> {
    Ok(match (env, saved) {
        (Some(env), _) => Some(ChosenEnv {
            id: env.to_string(),
            args: env_args,
        }),
        (None, Some(saved)) => {
            let trained_on = saved.env()?;
            Some(ChosenEnv {
                id: trained_on.id,
                args: if env_args.is_empty() {
                    trained_on.args
                } else {
                    env_args
                },
            })
        }
        (None, None) => None,
    })
}

/// The agent: the loaded one with `settings` applied (refusing a different `--agent`), a
/// lesson's built-in `player`, or a fresh `kind`.
pub fn agent(
    saved: Option<&Saved>,
    player: Option<&str>,
    kind: Option<&str>,
    info: &EnvInfo,
    settings: &[(String, String)],
    seed: u64,
) -> Result<Box<dyn Agent>, Failure> {
    if let (None, Some(name), Some(kind)) = (saved, player, kind) {
        return crate::train::load_player(name, kind, info, settings)
            .map_err(|e| Failure::bad(e.to_string()));
    }
    let Some(saved) = saved else {
        let kind = kind.ok_or_else(|| {
            Failure::bad(format!(
                "--agent is needed with --env: agents are: {}",
                agents::AGENT_KINDS.join(", ")
            ))
        })?;
        return agents::make(kind, info, settings, seed).map_err(|e| Failure::bad(e.to_string()));
    };
    let mut agent = agents::load(&saved.json, info).map_err(|why| {
        Failure::bad(format!(
            "cannot load `{}` for `{}`: {why}{}",
            saved.path,
            info.id,
            kind_mismatch(&saved.json, info)
        ))
    })?;
    if let Some(kind) = kind
        && !kind.eq_ignore_ascii_case(agent.kind())
    {
        return Err(Failure::bad(format!(
            "--agent {kind} does not match the loaded file, which holds a `{}` agent",
            agent.kind()
        )));
    }
    for warning in agents::saved_weights::warnings(&saved.json) {
        eprintln!("warning: `{}`: {warning}", saved.path);
    }
    refuse_restarting(agent.as_ref(), settings, &saved.path)?;
    for (name, value) in settings {
        agent
            .set_param(name, value)
            .map_err(|e| Failure::bad(e.to_string()))?;
    }
    Ok(agent)
}

/// When a file that does not load as the agent its `kind` names loads as another, its `kind`
/// was edited: say so (the loader's own complaint, about some field of the other format,
/// does not tell). Empty otherwise.
fn kind_mismatch(json: &serde_json::Value, info: &EnvInfo) -> String {
    let Some(stated) = json["kind"].as_str() else {
        return String::new();
    };
    // The random agent loads from any file (it keeps nothing), so it proves nothing.
    for kind in agents::AGENT_KINDS
        .iter()
        .filter(|k| **k != stated && **k != "random")
    {
        let mut other = json.clone();
        other["kind"] = serde_json::json!(kind);
        if agents::load(&other, info).is_ok() {
            return format!(
                "; its contents are those of a `{kind}` agent, not a `{stated}` one: was its `kind` changed? (set it back to \"{kind}\")"
            );
        }
    }
    String::new()
}

/// Settings that rebuild the agent (its network's sizes, its buffer) would silently throw the
/// loaded one away, and `--save` would then overwrite the trained file with a fresh agent:
/// they are refused by name. Unknown names are left to `set_param`'s message.
fn refuse_restarting(agent: &dyn Agent, settings: &[(String, String)], path: &str) -> Result<(), Failure> {
    let specs = agent.param_specs();
    let restarting: Vec<&str> = settings
        .iter()
        .filter_map(|(name, _)| specs.iter().find(|s| s.name == name.as_str() && !s.live))
        .map(|s| s.name)
        .collect();
    if restarting.is_empty() {
        return Ok(());
    }
    let live: Vec<&str> = specs.iter().filter(|s| s.live).map(|s| s.name).collect();
    Err(Failure::bad(format!(
        "--set {} restarts the agent, which would throw away the one loaded from `{path}`; with --load only the settings that apply live can be changed ({}); to train a fresh agent with {}, leave out --load",
        restarting.join(", "),
        if live.is_empty() {
            "none".to_string()
        } else {
            live.join(", ")
        },
        if restarting.len() == 1 { "it" } else { "them" }
    )))
}

/// `--set help` without an environment: the agent's hyperparameters with their
/// environment-free defaults.
pub fn help_without_env(kind: &str) -> Result<String, Failure> {
    let info = EnvInfo {
        id: String::new(),
        observation_space: crate::rl::env::ObservationSpace::Discrete(1),
        n_actions: 2,
        max_abs_reward: Some(1.0),
        image: None,
        legal_actions: None,
    };
    let agent = agents::make(kind, &info, &[], 0).map_err(|e| {
        Failure::bad(format!(
            "{e}; add --env ENV to list the hyperparameters of `{kind}` there"
        ))
    })?;
    Ok(super::output::params_help(
        agent.kind(),
        None,
        &agent.param_specs(),
    ))
}
