//! Claims: what a page says about an outcome, written beside it as `[[page.claim]]`, and
//! checked by running it. `rltutor lessons check` validates a claim (its measure, bounds,
//! seeds, settings) without running it; `rltutor lessons verify` runs every claim and reports
//! each one that does not hold as `FILE:LINE: claim: expected …, measured …`.
//!
//! A claim runs the setup in force on its page (with `set` applied, or `planner` instead),
//! once per seed and, with `across`, once at each end of an editable range. Runs are
//! independent and deterministic, so they are spread over the machine's cores.

use super::calc;
use super::locate::FieldPath;
use super::model::{Claim, Lesson, Setup};
use super::{Problem, value_text};
use crate::rl::env::{Env, Step};
use crate::rl::planning::{Method, Planner, Policy};
use crate::rl::seeding;
use crate::rl::tabular::TabularModel;
use crate::train::Session;
use crate::train::planner_run::PlannerConfig;
use crate::train::runner::RunSpec;

/// What a claim can measure. `V(S)` and `action(S)` name a state; `reward(S,A)` is the
/// environment's expected reward for action A in state S, read from its table (no run).
pub const MEASURES: &[(&str, &str)] = &[
    (
        "sweeps",
        "planner: sweeps run (until converged unless `sweeps` is given)",
    ),
    ("delta", "planner: the largest change of the last sweep"),
    (
        "changed",
        "planner: how many states' greedy actions the last sweep changed",
    ),
    ("V(S)", "planner: the value of state S"),
    ("action(S)", "planner: the greedy action in state S (its index)"),
    (
        "eval_mean_return",
        "greedy evaluation's mean return (the agent after training, or the planner's policy)",
    ),
    ("eval_success_rate", "greedy evaluation's success rate"),
    (
        "mean_return_100",
        "agent: mean return of the last 100 training episodes",
    ),
    ("mean_return", "agent: mean return of all the training episodes"),
    (
        "mean_return_over(T)",
        "agent: mean return of the training episodes that returned at least T",
    ),
    (
        "episodes_to_solve",
        "agent: the first episode after which the greedy check says solved (`never` if not within `episodes`)",
    ),
    ("epsilon", "agent: ε at the end of the budget"),
    ("alpha", "agent: α at the end of the budget"),
    (
        "kept_games",
        "imitation: how many random games passed the score filter",
    ),
    (
        "reward(S,A)",
        "the expected reward of action A in state S, from the environment's table",
    ),
    (
        "prob(S,A,S2)",
        "the probability that action A in state S leads to state S2, from the environment's table",
    ),
    ("n_states", "the environment's number of states (tabular)"),
    ("n_actions", "the environment's number of actions"),
    (
        "time_limit",
        "the step at which the environment cuts an episode off",
    ),
    (
        "reward_threshold",
        "the mean return at which the environment counts as solved",
    ),
    ("check_every", "agent: env steps between the greedy solved checks"),
    (
        "clip_fraction",
        "PPO: the share of ratios outside [1 − ε, 1 + ε] in the last update",
    ),
    (
        "approx_kl",
        "PPO: the approximate KL between old and new policy in the last update",
    ),
    (
        "calc(EXPR)",
        "arithmetic the page works out: numbers, + - * / ^, sqrt ln log10 exp abs min max, and the page's settings by name",
    ),
];

/// A measure, parsed.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Measure {
    Sweeps,
    Delta,
    Changed,
    Value(usize),
    Action(usize),
    EvalMeanReturn,
    EvalSuccessRate,
    MeanReturn100,
    MeanReturn,
    MeanReturnOver(f64),
    EpisodesToSolve,
    Report(&'static str),
    Reward(usize, usize),
    Prob(usize, usize, usize),
    /// A fact of the environment (or the session) read without a run.
    Fact(Fact),
    /// `calc(EXPR)`: the expression is the claim's measure text, evaluated by [`calc`].
    Calc,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Fact {
    States,
    Actions,
    TimeLimit,
    RewardThreshold,
    CheckEvery,
}

impl Measure {
    fn parse(name: &str) -> Option<Self> {
        let arg = |prefix: &str| -> Option<Vec<usize>> {
            let inner = name.strip_prefix(prefix)?.strip_prefix('(')?.strip_suffix(')')?;
            inner.split(',').map(|n| n.trim().parse().ok()).collect()
        };
        Some(match name {
            "sweeps" => Measure::Sweeps,
            "delta" => Measure::Delta,
            "changed" => Measure::Changed,
            "eval_mean_return" => Measure::EvalMeanReturn,
            "eval_success_rate" => Measure::EvalSuccessRate,
            "mean_return_100" => Measure::MeanReturn100,
            "mean_return" => Measure::MeanReturn,
            "episodes_to_solve" => Measure::EpisodesToSolve,
            "epsilon" => Measure::Report("epsilon"),
            "alpha" => Measure::Report("alpha"),
            "kept_games" => Measure::Report("kept_games"),
            "clip_fraction" => Measure::Report("clip_fraction"),
            "approx_kl" => Measure::Report("approx_kl"),
            "n_states" => Measure::Fact(Fact::States),
            "n_actions" => Measure::Fact(Fact::Actions),
            "time_limit" => Measure::Fact(Fact::TimeLimit),
            "reward_threshold" => Measure::Fact(Fact::RewardThreshold),
            "check_every" => Measure::Fact(Fact::CheckEvery),
            _ if calc_expr(name).is_some() => Measure::Calc,
            _ if name.starts_with("mean_return_over(") && name.ends_with(')') => Measure::MeanReturnOver(
                name["mean_return_over(".len()..name.len() - 1]
                    .trim()
                    .parse()
                    .ok()?,
            ),
            _ => match (arg("V"), arg("action"), arg("reward"), arg("prob")) {
                (Some(v), ..) if v.len() == 1 => Measure::Value(v[0]),
                (_, Some(v), ..) if v.len() == 1 => Measure::Action(v[0]),
                (_, _, Some(v), _) if v.len() == 2 => Measure::Reward(v[0], v[1]),
                (.., Some(v)) if v.len() == 3 => Measure::Prob(v[0], v[1], v[2]),
                _ => return None,
            },
        })
    }

    /// Whether it needs a planner (`Some(true)`), an agent (`Some(false)`), or either.
    fn needs_planner(self) -> Option<bool> {
        match self {
            Measure::Sweeps | Measure::Delta | Measure::Changed | Measure::Value(_) | Measure::Action(_) => {
                Some(true)
            }
            Measure::MeanReturn100
            | Measure::MeanReturn
            | Measure::MeanReturnOver(_)
            | Measure::EpisodesToSolve
            | Measure::Report(_)
            | Measure::Fact(Fact::CheckEvery) => Some(false),
            Measure::EvalMeanReturn
            | Measure::EvalSuccessRate
            | Measure::Reward(..)
            | Measure::Prob(..)
            | Measure::Fact(_)
            | Measure::Calc => None,
        }
    }
}

/// The expression of a `calc(EXPR)` measure.
fn calc_expr(measure: &str) -> Option<&str> {
    measure.strip_prefix("calc(")?.strip_suffix(')')
}

/// One run of a claim: the spec to run, the seed, and the end of the `across` range it is
/// at (if any).
#[derive(Clone, Debug)]
struct Job {
    spec: RunSpec,
    label: String,
}

/// The runs a claim stands for, or why it cannot be run. `setup` is the one in force on
/// the claim's page.
fn jobs(setup: &Setup, claim: &Claim) -> Result<Vec<Job>, String> {
    let base = with_overrides(setup, claim, &claim.set)?;
    let ends: Vec<(String, Option<toml::Value>)> = match &claim.across {
        None => vec![(String::new(), None)],
        Some(name) => {
            let editable =
                setup.editable.iter().find(|e| &e.name == name).ok_or_else(|| {
                    format!("`across = \"{name}\"` is not an editable setting of this page")
                })?;
            let (Some(min), Some(max)) = (editable.min, editable.max) else {
                return Err(format!(
                    "`across = \"{name}\"` needs the editable range to have both min and max"
                ));
            };
            [min, max]
                .into_iter()
                .map(|x| (format!("{name}={x}"), Some(toml::Value::Float(x))))
                .collect()
        }
    };
    let first = claim.seed.unwrap_or(setup.seed);
    let count = claim.seeds.unwrap_or(1).max(1);
    let mut out = Vec::new();
    for (end_label, value) in &ends {
        let spec = match (value, &claim.across) {
            (Some(v), Some(name)) => {
                let mut set = claim.set.clone();
                set.insert(name.clone(), integral(v, setup, name));
                with_overrides(setup, claim, &set)?
            }
            _ => base.clone(),
        };
        for seed in first..first + count {
            let mut spec = spec.clone();
            match &mut spec {
                RunSpec::Agent(c) => c.seed = seed,
                RunSpec::Planner(c) => c.seed = seed,
            }
            let label = match (end_label.is_empty(), count) {
                (true, 1) => String::new(),
                (true, _) => format!("seed {seed}"),
                (false, 1) => end_label.clone(),
                (false, _) => format!("{end_label} seed {seed}"),
            };
            out.push(Job { spec, label });
        }
    }
    Ok(out)
}

/// An `across` end for an integer setting is written as an integer (`n_steps=5`, not `5.0`).
fn integral(value: &toml::Value, setup: &Setup, name: &str) -> toml::Value {
    let whole = setup
        .agent
        .as_ref()
        .and_then(|a| a.settings.get(name))
        .is_some_and(toml::Value::is_integer)
        || value
            .as_float()
            .is_some_and(|x| x.fract() == 0.0 && !matches!(name, "gamma" | "theta"));
    match value.as_float() {
        Some(x) if whole && !name.starts_with("env.") => toml::Value::Integer(x as i64),
        _ => value.clone(),
    }
}

/// The page's setup with the claim's planner and settings applied.
fn with_overrides(
    setup: &Setup,
    claim: &Claim,
    set: &std::collections::BTreeMap<String, toml::Value>,
) -> Result<RunSpec, String> {
    let mut setup = setup.clone();
    if let Some(planner) = &claim.planner {
        setup.planner = Some(planner.clone());
        setup.agent = None;
    }
    if let Some(kind) = &claim.agent {
        setup.planner = None;
        setup.agent = Some(super::model::AgentSetup {
            kind: kind.clone(),
            settings: Default::default(),
        });
    }
    let mut spec = setup.run_spec();
    for (name, value) in set {
        let text = value_text(value).ok_or_else(|| format!("set.{name}: not a plain value"))?;
        if let Some(arg) = name.strip_prefix("env.") {
            let args = match &mut spec {
                RunSpec::Agent(c) => &mut c.env_args,
                RunSpec::Planner(c) => &mut c.env_args,
            };
            args.retain(|(k, _)| k != arg);
            args.push((arg.to_string(), text));
            continue;
        }
        match &mut spec {
            RunSpec::Agent(c) => c.settings.push((name.clone(), text)),
            RunSpec::Planner(c) => {
                let x = value
                    .as_float()
                    .or_else(|| value.as_integer().map(|i| i as f64))
                    .ok_or_else(|| format!("set.{name}: expected a number"))?;
                match name.as_str() {
                    "gamma" => c.gamma = x,
                    "theta" => c.theta = x,
                    _ => return Err(format!("set.{name}: a planner's settings are gamma and theta")),
                }
            }
        }
    }
    Ok(spec)
}

/// Checks a claim without running it: its measure, bounds and seeds, and that its runs can
/// be built (which checks every setting in `set`). Problems are pushed with `path`'s fields.
pub fn check(setup: &Setup, claim: &Claim, path: &FieldPath, problems: &mut Vec<Problem>) {
    let mut push = |key: &str, message: String| problems.push(Problem::new(path.key(key), message));
    if claim.says.trim().is_empty() {
        push("says", "must quote the words on the page this claim backs".into());
    }
    // Words that quote a value the student may edit must hold wherever it is set.
    for name in super::placeholders(&claim.says) {
        let ranged = setup
            .editable
            .iter()
            .any(|e| e.name == name && e.min.is_some() && e.max.is_some());
        if ranged && claim.across.as_deref() != Some(name) && !claim.set.contains_key(name) {
            push(
                "says",
                format!(
                    "quotes {{{name}}}, which the student may edit: add `across = \"{name}\"` \
                     (checked at both ends of its range) or fix it in `set`"
                ),
            );
        }
    }
    let Some(measure) = Measure::parse(&claim.measure) else {
        let names: Vec<&str> = MEASURES.iter().map(|(n, _)| *n).collect();
        push(
            "measure",
            format!(
                "unknown measure `{}`{}; the measures are: {}",
                claim.measure,
                crate::rl::params::did_you_mean(&claim.measure, &names),
                names.join(", ")
            ),
        );
        return;
    };
    match (claim.equals, claim.min, claim.max) {
        (None, None, None) => push("measure", "a claim needs `min`, `max` or `equals`".into()),
        (Some(_), Some(_), _) | (Some(_), _, Some(_)) => push(
            "equals",
            "give either `equals` (with `tolerance`) or `min`/`max`, not both".into(),
        ),
        (None, Some(lo), Some(hi)) if lo > hi => push("min", format!("min ({lo}) is above max ({hi})")),
        _ => {}
    }
    if claim.tolerance.is_some_and(|t| t.is_nan() || t < 0.0) {
        push("tolerance", "must be a number ≥ 0".into());
    }
    if claim.tolerance.is_some() && claim.equals.is_none() {
        push("tolerance", "only goes with `equals`".into());
    }
    let seeds = claim.seeds.unwrap_or(1);
    if seeds == 0 {
        push("seeds", "must be at least 1".into());
    }
    if let Some(k) = claim.at_least
        && (k == 0 || k > seeds)
    {
        push(
            "at_least",
            format!("must be between 1 and seeds = {seeds}, got {k}"),
        );
    }
    if claim.agent.is_some() && claim.planner.is_some() {
        push("agent", "give `agent` or `planner`, not both".into());
    }
    if claim.episodes.is_some() && claim.steps.is_some() {
        push("steps", "give `episodes` or `steps`, not both".into());
    }
    if measure == Measure::EpisodesToSolve && claim.episodes.is_none() {
        push(
            "episodes",
            "`episodes_to_solve` needs `episodes`, the budget it searches".into(),
        );
    }
    let spec = match jobs(setup, claim) {
        Ok(jobs) => jobs[0].spec.clone(),
        Err(e) => {
            push(if claim.across.is_some() { "across" } else { "set" }, e);
            return;
        }
    };
    let planner = matches!(spec, RunSpec::Planner(_));
    match (measure.needs_planner(), planner) {
        (Some(true), false) => push(
            "measure",
            format!(
                "`{}` is a planner's measure; this page runs an agent (add `planner = {{ … }}`)",
                claim.measure
            ),
        ),
        (Some(false), true) => push(
            "measure",
            format!(
                "`{}` is an agent's measure; this claim runs a planner",
                claim.measure
            ),
        ),
        _ => {}
    }
    if planner && (claim.episodes.is_some() || claim.steps.is_some()) {
        push("episodes", "a planner runs sweeps, not episodes or steps".into());
    }
    if !planner && claim.sweeps.is_some() {
        push(
            "sweeps",
            "an agent trains for `episodes` or `steps`, not sweeps".into(),
        );
    }
    match build(&spec) {
        Err(e) => push("set", e),
        // What needs no run is measured now: a bad state, name or expression shows here.
        Ok(built) => {
            if let Some(Err(e)) = without_run(&built, claim, measure) {
                push("measure", e);
            }
        }
    }
}

/// What a run is made of, built (so that a claim's mistakes show before it runs).
// Built once per claim and consumed at once: the size difference costs nothing.
#[allow(clippy::large_enum_variant)]
enum Built {
    Agent(Session),
    Planner(Box<dyn Env>, Planner, PlannerConfig),
}

fn build(spec: &RunSpec) -> Result<Built, String> {
    match spec {
        RunSpec::Agent(config) => Session::new(config.clone())
            .map(Built::Agent)
            .map_err(|e| e.to_string()),
        RunSpec::Planner(config) => {
            let env = crate::rl::envs::make(&config.env_id, &config.env_args).map_err(|e| e.to_string())?;
            let model = env
                .tabular()
                .ok_or_else(|| format!("`{}` has no transition table to plan on", config.env_id))?;
            let method = Method::parse(&config.method)
                .ok_or_else(|| format!("unknown planning method `{}`", config.method))?;
            let policy = match config.policy.as_deref() {
                None => Policy::Uniform,
                Some(p) => Policy::parse(p).ok_or_else(|| format!("unknown policy `{p}`"))?,
            };
            policy.check(model)?;
            if !(0.0..=1.0).contains(&config.gamma) {
                return Err(format!("gamma must be in [0, 1], got {}", config.gamma));
            }
            let planner = Planner::new(method, config.gamma, config.theta, policy);
            Ok(Built::Planner(env, planner, config.clone()))
        }
    }
}

/// Sweeps a planner runs at most when a claim says "until converged".
const MAX_SWEEPS: usize = 100_000;

/// What one run measured: `Ok(None)` is "never" (e.g. not solved within the budget).
type Measured = Result<Option<f64>, String>;

/// Runs one job and measures.
fn measure_one(spec: &RunSpec, claim: &Claim, measure: Measure) -> Measured {
    let eval_episodes = claim.eval_episodes.unwrap_or(100);
    let built = build(spec)?;
    if let Some(measured) = without_run(&built, claim, measure) {
        return measured;
    }
    match built {
        Built::Agent(mut session) => {
            session.keep_all_episodes();
            let mut solved_at = None;
            let budget_done = |s: &Session, steps: u64| match (claim.episodes, claim.steps) {
                (Some(n), _) => s.metrics().episode_count() >= n,
                (_, Some(n)) => steps >= n,
                _ => true,
            };
            let mut steps = 0;
            while !budget_done(&session, steps) {
                let event = session.step().map_err(|d| format!("training diverged: {d}"))?;
                steps += 1;
                if measure == Measure::EpisodesToSolve
                    && event.episode_end.is_some()
                    && session.stopped_solved()
                {
                    solved_at = Some(session.metrics().episode_count());
                    break;
                }
            }
            Ok(match measure {
                Measure::EpisodesToSolve => solved_at.map(|n| n as f64),
                Measure::EvalMeanReturn => Some(session.evaluate(eval_episodes).mean_return),
                Measure::EvalSuccessRate => Some(session.evaluate(eval_episodes).success_rate),
                Measure::MeanReturn100 => session.metrics().mean_return_100(),
                Measure::MeanReturn | Measure::MeanReturnOver(_) => {
                    let floor = match measure {
                        Measure::MeanReturnOver(t) => t,
                        _ => f64::NEG_INFINITY,
                    };
                    let kept: Vec<f64> = session
                        .metrics()
                        .recent()
                        .iter()
                        .map(|e| e.ret)
                        .filter(|r| *r >= floor)
                        .collect();
                    (!kept.is_empty()).then(|| kept.iter().sum::<f64>() / kept.len() as f64)
                }
                Measure::Report(name) => session
                    .metrics()
                    .last()
                    .and_then(|r| r.report.iter().find(|(k, _)| *k == name).map(|(_, v)| *v)),
                _ => unreachable!("checked: a planner's measure on an agent"),
            })
        }
        Built::Planner(env, mut planner, config) => {
            let model = env.tabular().expect("checked in build");
            let report = match claim.sweeps {
                Some(n) => {
                    let mut last = None;
                    for _ in 0..n {
                        last = Some(planner.sweep(model));
                    }
                    last.ok_or("`sweeps` must be at least 1")?
                }
                None => planner.run(model, MAX_SWEEPS).map_err(|e| e.to_string())?,
            };
            let n = model.n_states();
            let state = |s: usize| {
                (s < n)
                    .then_some(s)
                    .ok_or_else(|| format!("state {s} is out of range: the environment has states 0..{n}"))
            };
            Ok(Some(match measure {
                Measure::Sweeps => report.sweep as f64,
                Measure::Delta => report.delta,
                Measure::Changed => report.changed.len() as f64,
                Measure::Value(s) => report.values[state(s)?],
                Measure::Action(s) => report.policy[state(s)?] as f64,
                Measure::EvalMeanReturn | Measure::EvalSuccessRate => {
                    let (mean, success) =
                        play_policy(env.as_ref(), &report.policy, config.seed, eval_episodes);
                    if measure == Measure::EvalMeanReturn {
                        mean
                    } else {
                        success
                    }
                }
                _ => unreachable!("checked: an agent's measure on a planner"),
            }))
        }
    }
}

/// The measures read from the environment's table, its registration, the session or the
/// page's settings, with no training: `None` for the ones that need a run.
fn without_run(built: &Built, claim: &Claim, measure: Measure) -> Option<Measured> {
    let env = match built {
        Built::Agent(session) => session.env(),
        Built::Planner(env, ..) => env.as_ref(),
    };
    let table = |name: &str| {
        env.tabular()
            .ok_or_else(|| format!("`{}` has no table to read {name} from", env.id()))
    };
    let count = |n: usize| Ok(Some(n as f64));
    Some(match measure {
        Measure::Reward(s, a) => table("rewards").and_then(|m| expected_reward(m, s, a)).map(Some),
        Measure::Prob(s, a, next) => table("probabilities")
            .and_then(|m| probability(m, s, a, next))
            .map(Some),
        Measure::Fact(Fact::States) => table("states").and_then(|m| count(m.n_states())),
        Measure::Fact(Fact::Actions) => count(env.n_actions()),
        // `never` for an environment without a limit or a threshold.
        Measure::Fact(Fact::TimeLimit) => Ok(env.max_episode_steps().map(|n| n as f64)),
        Measure::Fact(Fact::RewardThreshold) => Ok(env.reward_threshold()),
        Measure::Fact(Fact::CheckEvery) => match built {
            Built::Agent(session) => Ok(session.solved_check().every().map(|n| n as f64)),
            Built::Planner(..) => Err("a planner runs no solved checks".into()),
        },
        Measure::Calc => {
            let expr = calc_expr(&claim.measure).expect("parsed as calc");
            calc::eval(expr, &CalcScope(built)).map(Some)
        }
        _ => return None,
    })
}

/// What a `calc` expression can name: the run's settings, and the environment's table as
/// `reward(S,A)` and `prob(S,A,S2)`.
struct CalcScope<'b>(&'b Built);

impl calc::Scope for CalcScope<'_> {
    fn value(&self, name: &str) -> Option<f64> {
        setting(self.0, name)
    }

    fn call(&self, function: &str, args: &[f64]) -> Option<Result<f64, String>> {
        if !matches!(function, "reward" | "prob") {
            return None;
        }
        let env = match self.0 {
            Built::Agent(session) => session.env(),
            Built::Planner(env, ..) => env.as_ref(),
        };
        let index = |x: &f64| (*x >= 0.0 && x.fract() == 0.0).then_some(*x as usize);
        let ix: Option<Vec<usize>> = args.iter().map(index).collect();
        let model = match env.tabular() {
            Some(m) => m,
            None => return Some(Err(format!("`{}` has no table for `{function}`", env.id()))),
        };
        Some(match (function, ix.as_deref()) {
            ("reward", Some(&[s, a])) => expected_reward(model, s, a),
            ("prob", Some(&[s, a, next])) => probability(model, s, a, next),
            _ => Err(format!(
                "`{function}` takes whole-number states and actions: reward(S,A), prob(S,A,S2)"
            )),
        })
    }
}

/// The expected reward of `action` in `state`, from the table.
fn expected_reward(model: &TabularModel, state: usize, action: usize) -> Result<f64, String> {
    outcomes(model, state, action, "reward")?;
    Ok(model.expected_reward(state, action))
}

/// The probability that `action` in `state` leads to `next`, from the table.
fn probability(model: &TabularModel, state: usize, action: usize, next: usize) -> Result<f64, String> {
    if next >= model.n_states() {
        return Err(format!(
            "state {next} is out of range: states 0..{}",
            model.n_states()
        ));
    }
    let outcomes = outcomes(model, state, action, "prob")?;
    Ok(outcomes.iter().filter(|t| t.next == next).map(|t| t.prob).sum())
}

/// The outcomes of `action` in `state`, or why that pair is out of the table's range.
fn outcomes<'m>(
    model: &'m TabularModel,
    state: usize,
    action: usize,
    what: &str,
) -> Result<&'m [crate::rl::tabular::Transition], String> {
    if state >= model.n_states() || action >= model.n_actions() {
        return Err(format!(
            "{what}({state},{action}) is out of range: states 0..{}, actions 0..{}",
            model.n_states(),
            model.n_actions()
        ));
    }
    Ok(model.outcomes(state, action))
}

/// The value of one of the run's settings, for `calc`: an agent's hyperparameter (its
/// default unless the page or the claim sets it), a planner's `gamma` or `theta`, or
/// `env.NAME` (the page's argument, else the registration's default).
fn setting(built: &Built, name: &str) -> Option<f64> {
    let (env_id, env_args) = match built {
        Built::Agent(session) => (&session.config().env_id, &session.config().env_args),
        Built::Planner(_, _, config) => (&config.env_id, &config.env_args),
    };
    if let Some(arg) = name.strip_prefix("env.") {
        let given = env_args.iter().find(|(k, _)| k == arg).map(|(_, v)| v.clone());
        let default = || {
            crate::rl::envs::find(env_id)
                .ok()?
                .args()
                .into_iter()
                .find(|a| a.name == arg)
                .map(|a| a.default.into_owned())
        };
        return given.or_else(default)?.parse().ok();
    }
    match built {
        Built::Agent(session) => session
            .param_values()
            .into_iter()
            .find(|(n, _)| *n == name)
            .and_then(|(_, v)| v.as_f64()),
        Built::Planner(_, _, config) => match name {
            "gamma" => Some(config.gamma),
            "theta" => Some(config.theta),
            _ => None,
        },
    }
}

/// Plays a planner's greedy policy for `n` episodes on the evaluation seeds (as a session's
/// greedy evaluation does): the mean return and the success rate.
fn play_policy(env: &dyn Env, policy: &[usize], seed: u64, n: usize) -> (f64, f64) {
    let mut env = env.clone_box();
    let base = seeding::derive_seed(seed, "eval");
    let (mut total, mut successes) = (0.0, 0usize);
    for i in 0..n {
        let mut obs = env.reset(Some(base.wrapping_add(i as u64)));
        loop {
            let s = obs.as_discrete().expect("a tabular environment");
            let step: Step = env.step(policy[s]).expect("a greedy action is in range");
            total += step.reward;
            if step.terminated || step.truncated {
                successes += usize::from(env.is_success(&step));
                break;
            }
            obs = step.obs;
        }
    }
    (total / n.max(1) as f64, successes as f64 / n.max(1) as f64)
}

/// The result of verifying one claim.
#[derive(Clone, Debug)]
pub struct Verdict {
    pub file: String,
    pub line: Option<usize>,
    pub says: String,
    pub passed: bool,
    /// `expected …, measured …`.
    pub detail: String,
}

impl std::fmt::Display for Verdict {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.line {
            Some(line) => write!(f, "{}:{line}: claim", self.file)?,
            None => write!(f, "{}: claim", self.file)?,
        }
        write!(f, " \"{}\": {}", self.says, self.detail)
    }
}

/// The claims of a lesson: (page index, claim index, claim).
pub fn of(lesson: &Lesson) -> Vec<(usize, usize, &Claim)> {
    lesson
        .pages
        .iter()
        .enumerate()
        .flat_map(|(p, page)| {
            page.claims
                .iter()
                .enumerate()
                .map(move |(c, claim)| (p, c, claim))
        })
        .collect()
}

fn expectation(claim: &Claim) -> String {
    let k = match (claim.at_least, claim.seeds.unwrap_or(1)) {
        (_, 1) => String::new(),
        (Some(k), n) if k < n => format!(" on at least {k} of {n} seeds"),
        (_, n) => format!(" on all {n} seeds"),
    };
    let bound = match (claim.equals, claim.min, claim.max) {
        (Some(x), ..) => format!("{x} ± {}", claim.tolerance.unwrap_or(0.0)),
        (None, Some(lo), Some(hi)) => format!("between {lo} and {hi}"),
        (None, Some(lo), None) => format!("≥ {lo}"),
        (None, None, Some(hi)) => format!("≤ {hi}"),
        (None, None, None) => "a bound".into(),
    };
    let across = claim
        .across
        .as_ref()
        .map(|a| format!(" at both ends of {a}'s range"))
        .unwrap_or_default();
    format!("{} {bound}{k}{across}", claim.measure)
}

fn holds(claim: &Claim, x: Option<f64>) -> bool {
    let Some(x) = x else { return false };
    match (claim.equals, claim.min, claim.max) {
        (Some(e), ..) => (x - e).abs() <= claim.tolerance.unwrap_or(0.0) + 1e-12,
        (None, lo, hi) => lo.is_none_or(|lo| x >= lo) && hi.is_none_or(|hi| x <= hi),
    }
}

fn shown(x: Option<f64>) -> String {
    match x {
        None => "never".into(),
        Some(x) if x.fract() == 0.0 && x.abs() < 1e15 => format!("{x:.0}"),
        Some(x) if x.abs() < 1e-3 => format!("{x:.3e}"),
        Some(x) => format!("{}", (x * 1e4).round() / 1e4),
    }
}

/// A claim to verify: where it is written, and what it runs.
pub struct Task<'a> {
    pub file: String,
    pub line: Option<usize>,
    pub setup: &'a Setup,
    pub claim: &'a Claim,
}

/// Runs every task's claim on `threads` threads; the verdicts come back in the tasks' order.
pub fn verify(tasks: &[Task<'_>], threads: usize) -> Vec<Verdict> {
    // Every (task, job) pair is one unit of work, so a claim over 20 seeds uses both cores.
    let mut units: Vec<(usize, Job)> = Vec::new();
    let mut failed: Vec<Option<String>> = vec![None; tasks.len()];
    for (i, task) in tasks.iter().enumerate() {
        match jobs(task.setup, task.claim) {
            Ok(js) => units.extend(js.into_iter().map(|j| (i, j))),
            Err(e) => failed[i] = Some(e),
        }
    }
    let results: Vec<std::sync::Mutex<Option<Measured>>> =
        units.iter().map(|_| std::sync::Mutex::new(None)).collect();
    let next = std::sync::atomic::AtomicUsize::new(0);
    std::thread::scope(|scope| {
        for _ in 0..threads.max(1) {
            scope.spawn(|| {
                loop {
                    let u = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    let Some((task, job)) = units.get(u) else { break };
                    let claim = tasks[*task].claim;
                    let measure = Measure::parse(&claim.measure).expect("checked by lessons check");
                    *results[u].lock().expect("no panic holds it") =
                        Some(measure_one(&job.spec, claim, measure));
                }
            });
        }
    });
    tasks
        .iter()
        .enumerate()
        .map(|(i, task)| {
            let claim = task.claim;
            let mine: Vec<(&Job, Measured)> = units
                .iter()
                .zip(&results)
                .filter(|((t, _), _)| *t == i)
                .map(|((_, j), r)| (j, r.lock().expect("done").take().expect("every unit ran")))
                .collect();
            let (passed, detail) = if let Some(e) = &failed[i] {
                (false, format!("cannot run: {e}"))
            } else if let Some((_, Err(e))) = mine.iter().find(|(_, r)| r.is_err()) {
                (
                    false,
                    format!("expected {}, but the run failed: {e}", expectation(claim)),
                )
            } else {
                let values: Vec<(&Job, Option<f64>)> = mine
                    .iter()
                    .map(|(j, r)| (*j, *r.as_ref().expect("checked")))
                    .collect();
                let ends = if claim.across.is_some() { 2 } else { 1 };
                let per_end = values.len() / ends;
                let need = claim.at_least.unwrap_or(per_end as u64) as usize;
                let passed = values
                    .chunks(per_end)
                    .all(|chunk| chunk.iter().filter(|(_, x)| holds(claim, *x)).count() >= need);
                let measured: Vec<String> = values
                    .iter()
                    .map(|(j, x)| {
                        if j.label.is_empty() {
                            shown(*x)
                        } else {
                            format!("{} ({})", shown(*x), j.label)
                        }
                    })
                    .collect();
                let ok = values.iter().filter(|(_, x)| holds(claim, *x)).count();
                let tally = if values.len() > 1 {
                    format!("; {ok} of {} runs hold", values.len())
                } else {
                    String::new()
                };
                (
                    passed,
                    format!(
                        "expected {}, measured {}{tally}",
                        expectation(claim),
                        measured.join(", ")
                    ),
                )
            };
            Verdict {
                file: task.file.clone(),
                line: task.line,
                says: claim.says.clone(),
                passed,
                detail,
            }
        })
        .collect()
}
