//! Every built-in challenge can be passed the way its hints and solution say, graded as
//! the tutor grades: the challenge setup (its env, agent, settings and seed), greedy
//! evaluation on the evaluation seeds, the lesson's own thresholds.

use rltutor::lesson::{self, Goal, Lesson};
use rltutor::rl::envs;
use rltutor::rl::planning::{Method, Planner, Policy};
use rltutor::train::{EvalResult, Session, SessionConfig};

fn lesson(id: &str) -> Lesson {
    let lessons = lesson::builtin();
    lesson::find(&lessons, id).unwrap().clone()
}

/// Trains the lesson's challenge setup for `episodes` and evaluates it as the grader does.
fn train_and_grade(l: &Lesson, episodes: usize) -> (EvalResult, String, f64) {
    let setup = l.challenge_setup();
    let agent = setup.agent.as_ref().expect("the challenge trains an agent");
    let mut session = Session::new(SessionConfig {
        env_id: setup.env.clone(),
        env_args: setup.env_arg_pairs(),
        agent: agent.kind.clone(),
        settings: agent.setting_pairs(),
        seed: setup.seed,
    })
    .unwrap();
    let Some(Goal::Evaluate {
        metric,
        threshold,
        eval_episodes,
        max_train_episodes,
    }) = l.challenge.as_ref().map(|c| c.goal.clone())
    else {
        panic!("{} has an evaluate challenge", l.id);
    };
    assert!(
        episodes <= max_train_episodes.unwrap_or(usize::MAX),
        "within the budget"
    );
    session.run_episodes(episodes).unwrap();
    (session.evaluate(eval_episodes.unwrap_or(100)), metric, threshold)
}

fn score(result: &EvalResult, metric: &str) -> f64 {
    match metric {
        "mean_return" => result.mean_return,
        "success_rate" => result.success_rate,
        "mean_minus_std" => result.mean_return - result.std_return,
        other => panic!("unknown metric {other}"),
    }
}

/// The greedy policy of value iteration on the lesson's setup with some env args changed.
fn planned_policy(l: &Lesson, gamma: f64, env_args: &[(&str, &str)]) -> Vec<usize> {
    let setup = l.challenge_setup();
    let mut args = setup.env_arg_pairs();
    for (k, v) in env_args {
        args.retain(|(key, _)| key != k);
        args.push((k.to_string(), v.to_string()));
    }
    let env = envs::make(&setup.env, &args).unwrap();
    let mut planner = Planner::new(Method::ValueIteration, gamma, 1e-10, Policy::Uniform);
    planner.run(env.tabular().unwrap(), 1_000_000).unwrap().policy
}

#[test]
fn mdp_quitting_becomes_right_at_the_answer() {
    let l = lesson("mdp");
    let Some(Goal::Answer { answer, tolerance }) = l.challenge.as_ref().map(|c| c.goal.clone()) else {
        panic!("an answer challenge");
    };
    let (stay, quit) = (0, 1);
    let policy_at = |gamma: f64| planned_policy(&l, gamma, &[])[0];
    assert_eq!(policy_at(answer + 2.0 * tolerance), stay);
    assert_eq!(policy_at(answer - 2.0 * tolerance), quit);
    assert_eq!(policy_at(1.0), stay);
}

#[test]
fn bellman_both_parts_hold_under_the_hinted_living_rewards() {
    let l = lesson("bellman");
    let Some(Goal::Policy { parts }) = l.challenge.as_ref().map(|c| c.goal.clone()) else {
        panic!("a policy challenge");
    };
    assert_eq!(parts.len(), 2);
    let safe = planned_policy(&l, 1.0, &[("living_reward", "-0.04")]);
    assert_eq!(safe[parts[0].state], parts[0].action, "{safe:?}");
    let dive = planned_policy(&l, 1.0, &[("living_reward", "-2")]);
    assert_eq!(dive[parts[1].state], parts[1].action, "{dive:?}");
    // Neither part holds by accident under the other setting.
    assert_ne!(dive[parts[0].state], parts[0].action);
    assert_ne!(safe[parts[1].state], parts[1].action);
}

#[test]
fn frozen_lake_and_taxi_pass_with_their_settings_within_the_budget() {
    for (id, episodes) in [("frozen-lake", 10_000), ("taxi", 5_000)] {
        let l = lesson(id);
        let (result, metric, threshold) = train_and_grade(&l, episodes);
        let got = score(&result, &metric);
        assert!(got >= threshold, "{id}: {metric} {got} < {threshold}");
    }
}

#[test]
fn cartpole_dqn_passes_where_the_hint_says() {
    let l = lesson("cartpole-dqn");
    let (result, metric, threshold) = train_and_grade(&l, 260);
    let got = score(&result, &metric);
    assert!(got >= threshold, "{metric} {got} < {threshold}");
}

#[test]
fn policy_gradient_passes_where_the_hint_says() {
    let l = lesson("policy-gradient");
    let (result, metric, threshold) = train_and_grade(&l, 200);
    let got = score(&result, &metric);
    assert!(got >= threshold, "{metric} {got} < {threshold}");
}
