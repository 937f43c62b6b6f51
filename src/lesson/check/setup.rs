//! A setup's checks: its environment and arguments, its agent and settings, its planner,
//! and what the student may edit.

use super::super::Problem;
use super::super::locate::FieldPath;
use super::super::model::{AgentSetup, Editable, PlannerSetup, Setup};
use crate::rl::agents::{self, EnvInfo, MakeAgentError};
use crate::rl::envs;
use crate::rl::params::{self, ParamKind, ParamSpec};
use crate::rl::planning;

/// The planner methods a setup may name (the planner's own list).
pub const PLANNER_METHODS: &[&str] = planning::Method::NAMES;
/// The policies policy evaluation can evaluate.
pub const EVALUATED_POLICIES: &[&str] = planning::Policy::NAMES;

/// What a valid setup's environment and agent turned out to be.
pub(super) struct Facts {
    pub(super) env_args: Vec<&'static str>,
    pub(super) params: Vec<ParamSpec>,
    pub(super) n_states: Option<usize>,
    pub(super) n_actions: usize,
    pub(super) has_agent: bool,
    pub(super) has_planner: bool,
    /// The agent could not be made (already reported): its settings are unknown, so names
    /// that might be its hyperparameters are not reported again.
    pub(super) agent_failed: bool,
    /// The most an episode can return (see [`max_return`]), when it is bounded.
    pub(super) max_return: Option<f64>,
}

pub(super) fn check_setup(setup: &Setup, path: &FieldPath, problems: &mut Vec<Problem>) -> Option<Facts> {
    let env_args = setup.env_arg_pairs();
    for (name, value) in &setup.env_args {
        if super::super::value_text(value).is_none() {
            problems.push(Problem::new(
                path.key("env_args").key(name),
                "must be a number, a word, true/false or a list".to_string(),
            ));
        }
    }
    let env = match envs::make(&setup.env, &env_args) {
        Ok(env) => env,
        Err(e) => {
            let field = match &e {
                crate::rl::env::EnvError::UnknownArg { key, .. }
                | crate::rl::env::EnvError::BadArg { key, .. } => path.key("env_args").key(key),
                _ => path.key("env"),
            };
            problems.push(Problem::new(field, e.to_string()));
            return None;
        }
    };
    let entry_args: Vec<&'static str> = envs::entries()
        .iter()
        .find(|e| {
            e.id.eq_ignore_ascii_case(&setup.env)
                || e.aliases.iter().any(|a| a.eq_ignore_ascii_case(&setup.env))
        })
        .map(|e| e.args().iter().map(|a| a.name).collect())
        .unwrap_or_default();
    let info = EnvInfo::of(env.as_ref());
    let mut facts = Facts {
        env_args: entry_args,
        params: Vec::new(),
        n_states: info.observation_space.n_states(),
        n_actions: info.n_actions,
        has_agent: setup.agent.is_some(),
        has_planner: setup.planner.is_some(),
        agent_failed: false,
        max_return: max_return(env.as_ref(), info.max_abs_reward),
    };

    if setup.agent.is_some() && setup.planner.is_some() {
        problems.push(Problem::new(
            path.key("planner"),
            "a setup has an agent that trains or a planner that sweeps, not both".to_string(),
        ));
    }

    if let Some(agent) = &setup.agent {
        check_agent(agent, &info, path, &mut facts, problems);
    }
    if let Some(planner) = &setup.planner {
        check_planner(planner, setup, env.tabular().is_some(), path, problems);
        if let Some(model) = env.tabular()
            && never_converges(model, planner)
        {
            problems.push(Problem::new(
                path.key("planner").key("gamma"),
                format!(
                    "with gamma = 1 the states of `{}` can collect positive reward forever (a positive living reward, say), so the values grow without bound and the planner never converges: use gamma < 1 or rewards that are ≤ 0 until the episode ends",
                    setup.env
                ),
            ));
        }
    }
    check_editable(setup, path, &facts, problems);
    Some(facts)
}

/// The agent's kind and each of its settings; its hyperparameters go into `facts` (all of
/// them, even when some settings are wrong, so that editable names can still be checked).
fn check_agent(
    agent: &AgentSetup,
    info: &EnvInfo,
    path: &FieldPath,
    facts: &mut Facts,
    problems: &mut Vec<Problem>,
) {
    let apath = path.key("agent");
    for (name, value) in &agent.settings {
        if super::super::value_text(value).is_none() {
            problems.push(Problem::new(
                apath.key("settings").key(name),
                "must be a number, a word, true/false or a list".to_string(),
            ));
        }
    }
    let settings = agent.setting_pairs();
    match agents::make(&agent.kind, info, &settings, 0) {
        Ok(made) => facts.params = made.param_specs(),
        Err(err) => match agents::make(&agent.kind, info, &[], 0) {
            // The kind is fine: find every bad setting, one at a time.
            Ok(bare) => {
                let specs = bare.param_specs();
                let before = problems.len();
                for (name, value) in &settings {
                    let checked = params::find(bare.kind(), &specs, name).and_then(|spec| spec.parse(value));
                    if let Err(e) = checked {
                        problems.push(Problem::new(apath.key("settings").key(name), e.to_string()));
                    }
                }
                if problems.len() == before {
                    problems.push(Problem::new(apath.key("settings"), err.to_string()));
                }
                facts.params = specs;
            }
            Err(_) => {
                let field = match &err {
                    MakeAgentError::Param(params::ParamError::Unknown { name, .. })
                    | MakeAgentError::Param(params::ParamError::Invalid { name, .. }) => {
                        apath.key("settings").key(name)
                    }
                    _ => apath.key("kind"),
                };
                problems.push(Problem::new(field, err.to_string()));
                facts.agent_failed = true;
            }
        },
    }
    if let Some(name) = &agent.load {
        check_player(name, agent, info, &apath, problems);
    }
}

/// A `load`ed player: one of the built-in ones, of the setup's agent kind, for its
/// environment.
fn check_player(
    name: &str,
    agent: &AgentSetup,
    info: &EnvInfo,
    apath: &FieldPath,
    problems: &mut Vec<Problem>,
) {
    let field = apath.key("load");
    let Some(player) = agents::players::find(name) else {
        problems.push(Problem::new(
            field,
            format!(
                "no built-in player `{name}`{}; players: {}",
                params::did_you_mean(
                    name,
                    &agents::players::PLAYERS
                        .iter()
                        .map(|p| p.name)
                        .collect::<Vec<_>>()
                ),
                agents::players::names()
            ),
        ));
        return;
    };
    let why = if player.kind != agent.kind {
        Some(format!(
            "`{name}` is a `{}` agent, but the setup's agent is `{}`",
            player.kind, agent.kind
        ))
    } else {
        player.load(info).err()
    };
    if let Some(why) = why {
        problems.push(Problem::new(field, why));
    }
}

/// The planner's method, γ, θ and policy, and that the environment has a table to plan on.
fn check_planner(
    planner: &PlannerSetup,
    setup: &Setup,
    has_table: bool,
    path: &FieldPath,
    problems: &mut Vec<Problem>,
) {
    let ppath = path.key("planner");
    if planning::Method::parse(&planner.method).is_none() {
        problems.push(Problem::new(
            ppath.key("method"),
            format!(
                "unknown planner method `{}`{}; methods are: {}",
                planner.method,
                params::did_you_mean(&planner.method, PLANNER_METHODS),
                PLANNER_METHODS.join(", ")
            ),
        ));
    }
    if !(0.0..=1.0).contains(&planner.gamma) {
        problems.push(Problem::new(
            ppath.key("gamma"),
            format!("gamma must be a number in [0, 1], got `{}`", planner.gamma),
        ));
    }
    if let Some(theta) = planner.theta
        && !(theta.is_finite() && theta > 0.0)
    {
        problems.push(Problem::new(
            ppath.key("theta"),
            format!("theta must be a positive number (e.g. 1e-10), got `{theta}`"),
        ));
    }
    if let Some(policy) = &planner.policy {
        if planning::Method::parse(&planner.method) != Some(planning::Method::PolicyEvaluation) {
            problems.push(Problem::new(
                ppath.key("policy"),
                format!(
                    "`policy` is only for method = \"policy-evaluation\", not `{}`",
                    planner.method
                ),
            ));
        } else if planning::Policy::parse(policy).is_none() {
            problems.push(Problem::new(
                ppath.key("policy"),
                format!(
                    "unknown policy `{policy}`; accepted: {}",
                    EVALUATED_POLICIES.join(", ")
                ),
            ));
        }
    }
    if !has_table {
        problems.push(Problem::new(
            path.key("env"),
            format!(
                "a planner needs a transition table, and `{}` has none; use an agent instead",
                setup.env
            ),
        ));
    }
}

/// The most one episode can return. For a transition table, the best return the luckiest
/// outcomes allow within the step limit (so FrozenLake's is 1, not 100 × 1); without a step
/// limit, the same if it stops growing (a reward that can repeat forever has no bound).
/// For other environments, the step limit × the largest |reward|.
fn max_return(env: &dyn crate::rl::env::Env, max_abs_reward: Option<f64>) -> Option<f64> {
    let steps = env.max_episode_steps();
    let Some(model) = env.tabular() else {
        return steps.zip(max_abs_reward).map(|(n, r)| n as f64 * r);
    };
    let n = model.n_states();
    // best[s]: the largest return from s in k steps, over actions and possible outcomes.
    let mut best = vec![0.0_f64; n];
    let rounds = steps.unwrap_or(n + 1);
    for round in 0..rounds {
        let next: Vec<f64> = (0..n)
            .map(|s| {
                (0..model.n_actions())
                    .flat_map(|a| model.outcomes(s, a))
                    .filter(|t| t.prob > 0.0)
                    .map(|t| t.reward + if t.terminated { 0.0 } else { best[t.next] })
                    .fold(f64::NEG_INFINITY, f64::max)
            })
            .collect();
        let settled = next == best;
        best = next;
        if settled {
            break;
        }
        if steps.is_none() && round + 1 == rounds {
            return None; // still growing after every state could have been visited
        }
    }
    model
        .initial_distribution()
        .iter()
        .map(|&(s, _)| best[s])
        .fold(None, |m: Option<f64>, v| Some(m.map_or(v, |m| m.max(v))))
}

/// Whether a planner with gamma = 1 on this table never converges: some states keep
/// positive reward coming forever, so the values grow about linearly with the sweeps.
/// Detected by sweeping: after `SWEEPS` sweeps the values still change and exceed a
/// quarter of what `SWEEPS` steps of the largest reward could add.
fn never_converges(model: &crate::rl::tabular::TabularModel, planner: &PlannerSetup) -> bool {
    const SWEEPS: usize = 4000;
    let (Some(method), true) = (planning::Method::parse(&planner.method), planner.gamma >= 1.0) else {
        return false;
    };
    let policy = planner
        .policy
        .as_deref()
        .and_then(planning::Policy::parse)
        .unwrap_or(planning::Policy::Uniform);
    let largest = (0..model.n_states())
        .flat_map(|s| (0..model.n_actions()).flat_map(move |a| model.outcomes(s, a)))
        .map(|t| t.reward.abs())
        .fold(0.0_f64, f64::max);
    let theta = planner.theta.unwrap_or(1e-10);
    let mut p = planning::Planner::new(method, 1.0, theta, policy);
    let mut report = None;
    for _ in 0..SWEEPS {
        let r = p.sweep(model);
        if r.delta < theta {
            return false;
        }
        report = Some(r);
    }
    report.is_some_and(|r| {
        let top = r.values.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        top > SWEEPS as f64 / 4.0 * largest
    })
}

fn check_editable(setup: &Setup, path: &FieldPath, facts: &Facts, problems: &mut Vec<Problem>) {
    for (i, editable) in setup.editable.iter().enumerate() {
        let epath = path.key("editable").index(i);
        let name = editable.name.as_str();
        if setup.editable[..i].iter().any(|e| e.name == name) {
            problems.push(Problem::new(
                epath.key("name"),
                format!("`{name}` is listed twice"),
            ));
        }
        let (min, max) = (editable.min, editable.max);
        for (key, bound) in [("min", min), ("max", max)] {
            if let Some(x) = bound
                && !x.is_finite()
            {
                problems.push(Problem::new(
                    epath.key(key),
                    format!("must be a finite number, got `{x}`"),
                ));
            }
        }
        if let (Some(lo), Some(hi)) = (min, max)
            && lo > hi
        {
            problems.push(Problem::new(
                epath.key("min"),
                format!("min ({lo}) is above max ({hi})"),
            ));
        }

        if let Some((lo, hi)) = editable_range(setup, editable, &epath, facts, problems) {
            for (key, bound) in [("min", min), ("max", max)] {
                if let Some(x) = bound
                    && !(lo..=hi).contains(&x)
                {
                    problems.push(Problem::new(
                        epath.key(key),
                        format!("{key} of `{name}` must be in [{lo}, {hi}], got `{x}`"),
                    ));
                }
            }
        }
    }
}

/// What an editable name refers to — an environment argument, a hyperparameter, γ or θ —
/// and the range it allows, if it has one. A name that refers to nothing is reported here.
fn editable_range(
    setup: &Setup,
    editable: &Editable,
    epath: &FieldPath,
    facts: &Facts,
    problems: &mut Vec<Problem>,
) -> Option<(f64, f64)> {
    let name = editable.name.as_str();
    let (min, max) = (editable.min, editable.max);
    if let Some(arg) = name.strip_prefix("env.") {
        if !facts.env_args.contains(&arg) {
            problems.push(Problem::new(
                epath.key("name"),
                format!(
                    "`{}` has no argument `{arg}`{}; its arguments are: {}",
                    setup.env,
                    params::did_you_mean(arg, &facts.env_args),
                    facts.env_args.join(", ")
                ),
            ));
            return None;
        }
        // The environment itself says which values it takes: make it with each bound.
        for (key, bound) in [("min", min), ("max", max)] {
            if let Some(x) = bound {
                let mut args = setup.env_arg_pairs();
                args.retain(|(k, _)| k != arg);
                args.push((arg.to_string(), x.to_string()));
                if let Err(e) = envs::make(&setup.env, &args) {
                    problems.push(Problem::new(epath.key(key), e.to_string()));
                }
            }
        }
        None
    } else if let Some(spec) = facts.params.iter().find(|s| s.name == name) {
        match spec.kind {
            ParamKind::Float { min, max, .. } => Some((min, max)),
            ParamKind::Int { min, max } => Some((min as f64, max as f64)),
            _ => {
                if min.is_some() || max.is_some() {
                    problems.push(Problem::new(
                        epath.key("min"),
                        format!("`{name}` is {}, so it takes no min/max", spec.accepted()),
                    ));
                }
                None
            }
        }
    } else if facts.has_planner && name == "gamma" {
        Some((0.0, 1.0))
    } else if facts.has_planner && name == "theta" {
        Some((f64::MIN_POSITIVE, 1.0))
    } else if facts.agent_failed {
        // The agent is already reported: its settings are unknown, so is this name.
        None
    } else {
        let mut names: Vec<&str> = facts.params.iter().map(|s| s.name).collect();
        if facts.has_planner {
            names.extend(["gamma", "theta"]);
        }
        let env_names: Vec<String> = facts.env_args.iter().map(|a| format!("env.{a}")).collect();
        names.extend(env_names.iter().map(String::as_str));
        let what = if facts.has_agent || facts.has_planner {
            ""
        } else {
            " (this setup has neither an agent nor a planner)"
        };
        problems.push(Problem::new(
            epath.key("name"),
            format!(
                "`{name}` is not a setting of this setup{}{what}; editable here: {}",
                params::did_you_mean(name, &names),
                if names.is_empty() {
                    "nothing".to_string()
                } else {
                    names.join(", ")
                }
            ),
        ));
        None
    }
}
