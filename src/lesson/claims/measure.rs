//! One run of a claim, built and measured; and the measures that need no run.

use super::{Fact, Measure, calc_expr};
use crate::lesson::calc;
use crate::lesson::model::Claim;
use crate::rl::env::{Env, Step};
use crate::rl::planning::{Method, Planner, Policy};
use crate::rl::seeding;
use crate::rl::tabular::TabularModel;
use crate::train::Session;
use crate::train::planner_run::PlannerConfig;
use crate::train::runner::RunSpec;

/// What a run is made of, built (so that a claim's mistakes show before it runs).
// Built once per claim and consumed at once: the size difference costs nothing.
#[allow(clippy::large_enum_variant)]
pub(super) enum Built {
    Agent(Session),
    Planner(Box<dyn Env>, Planner, PlannerConfig),
}

pub(super) fn build(spec: &RunSpec) -> Result<Built, String> {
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
pub(super) type Measured = Result<Option<f64>, String>;

/// Runs one job and measures.
pub(super) fn measure_one(spec: &RunSpec, claim: &Claim, measure: Measure) -> Measured {
    let eval_episodes = claim.eval_episodes.unwrap_or(100);
    let built = build(spec)?;
    if let Some(measured) = without_run(&built, claim, measure) {
        return measured;
    }
    match built {
        Built::Agent(session) => measure_agent(session, claim, measure, eval_episodes),
        Built::Planner(env, planner, config) => {
            measure_planner(env.as_ref(), planner, &config, claim, measure, eval_episodes)
        }
    }
}

/// Trains an agent for the claim's budget (or until solved, for `episodes_to_solve`) and
/// measures.
fn measure_agent(mut session: Session, claim: &Claim, measure: Measure, eval_episodes: usize) -> Measured {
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
        if measure == Measure::EpisodesToSolve && event.episode_end.is_some() && session.stopped_solved() {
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
        Measure::Estimate(s) => {
            let values = session
                .agent_mut()
                .inspect(&crate::rl::env::Obs::Discrete(s))
                .state_values;
            values.and_then(|v| v.get(s).copied())
        }
        Measure::MeanReturnLast(n) | Measure::MetricLast(n) => {
            let records = session.metrics().recent();
            let last = &records[records.len().saturating_sub(n)..];
            let values: Option<Vec<f64>> = last
                .iter()
                .map(|r| match measure {
                    Measure::MetricLast(_) => r.metric.map(|m| m.value),
                    _ => Some(r.ret),
                })
                .collect();
            values
                .filter(|v| !v.is_empty())
                .map(|v| v.iter().sum::<f64>() / v.len() as f64)
        }
        Measure::Report(name) => session
            .metrics()
            .last()
            .and_then(|r| r.report.iter().find(|(k, _)| *k == name).map(|(_, v)| *v)),
        _ => unreachable!("checked: a planner's measure on an agent"),
    })
}

/// Runs a planner for the claim's sweeps (or until converged) and measures.
fn measure_planner(
    env: &dyn Env,
    mut planner: Planner,
    config: &PlannerConfig,
    claim: &Claim,
    measure: Measure,
    eval_episodes: usize,
) -> Measured {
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
            let (mean, success) = play_policy(env, &report.policy, config.seed, eval_episodes);
            if measure == Measure::EvalMeanReturn {
                mean
            } else {
                success
            }
        }
        _ => unreachable!("checked: an agent's measure on a planner"),
    }))
}

/// The measures read from the environment's table, its registration, the session or the
/// page's settings, with no training: `None` for the ones that need a run.
pub(super) fn without_run(built: &Built, claim: &Claim, measure: Measure) -> Option<Measured> {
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
        Measure::Fact(Fact::CheckMargin) => Ok(Some(crate::train::solved::STANDARD_ERRORS)),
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
