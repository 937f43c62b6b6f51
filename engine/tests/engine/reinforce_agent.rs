//! REINFORCE: learning only at an episode's end, the explanation's numbers, validation,
//! save/load, and learning tests on CartPole-v1.

use crate::driver;
use crate::support::{assert_mentions, assert_specs_agree, line_info, set_all};

use rltutor_engine::rl::agents::reinforce::ReinforceAgent;
use rltutor_engine::rl::agents::{self, Agent, EnvInfo, Experience, ParamEffect};
use rltutor_engine::rl::env::Obs;
use rltutor_engine::rl::envs;
use rltutor_engine::train::{Session, SessionConfig, evaluate};

fn session(settings: &[(&str, &str)], seed: u64) -> Session {
    crate::support::session("CartPole-v1", "reinforce", settings, seed)
}

fn step(obs: f64, action: usize, reward: f64, done: bool) -> Experience {
    Experience {
        obs: Obs::vector(&[obs]),
        action,
        reward,
        next_obs: Obs::vector(&[obs]),
        terminated: done,
        truncated: false,
    }
}

fn term(e: &rltutor_engine::rl::agents::Explanation, symbol: &str) -> f64 {
    e.terms.iter().find(|t| t.symbol == symbol).unwrap().value
}

#[test]
fn learning_waits_for_the_episode_end_and_explains_its_numbers() {
    let mut agent = ReinforceAgent::new(&line_info(), 0);
    agent.set_param("normalize_returns", "false").unwrap();
    agent.set_param("baseline", "false").unwrap();
    agent.set_param("gamma", "0.5").unwrap();
    let obs = Obs::vector(&[0.3]);
    let before = agent.inspect(&obs).probabilities.unwrap();
    assert_eq!(agent.observe(&step(0.3, 1, 1.0, false)).unwrap().loss, None);
    assert_eq!(agent.observe(&step(0.1, 0, 0.0, false)).unwrap().loss, None);
    assert!(agent.explain_last_update().is_none());
    assert_eq!(
        agent.inspect(&obs).probabilities.unwrap(),
        before,
        "no learning mid-episode"
    );
    assert!(agent.observe(&step(-0.2, 1, 2.0, true)).unwrap().loss.is_some());

    // G_0 = 1 + 0.5·0 + 0.25·2 = 1.5; the step's scale is G_0 itself (no baseline).
    let e = agent.explain_last_update().unwrap();
    assert!((term(&e, "Ĝ_t") - 1.5).abs() < 1e-12);
    assert!((term(&e, "scale") - 1.5).abs() < 1e-12);
    let p1 = before[1];
    assert!(
        (term(&e, "log π(a|s)") - p1.ln()).abs() < 1e-5,
        "log π {} vs {}",
        term(&e, "log π(a|s)"),
        p1.ln()
    );
    assert!((term(&e, "loss_t") + 1.5 * p1.ln()).abs() < 1e-5);
    assert!(e.formula.contains("∇_θ log π"), "{}", e.formula);
    // A positive return makes the taken action (1 in s_0) more likely.
    let after = agent.inspect(&obs).probabilities.unwrap();
    assert!(after[1] > before[1], "{before:?} → {after:?}");
    assert!((after.iter().sum::<f64>() - 1.0).abs() < 1e-6);
}

fn truncated(obs: f64, action: usize, reward: f64, last: bool) -> Experience {
    Experience {
        truncated: last,
        ..step(obs, action, reward, false)
    }
}

/// Raw returns (neither normalised nor less a baseline) at γ = 0.5.
const RAW_RETURNS_HORIZON_2: &[(&str, &str)] = &[
    ("normalize_returns", "false"),
    ("baseline", "false"),
    ("gamma", "0.5"),
];

/// A time limit is not a failure: without a bootstrap, the steps within ⌈1/(1−γ)⌉ of a
/// truncated end get no weight; with a baseline on raw returns, V(s_T) stands in for the
/// cut-off rewards.
#[test]
fn a_time_limit_is_not_scored_as_a_failure() {
    // γ = 0.5: horizon 2, so of 3 steps only the first is weighted, by its raw return.
    let mut agent = ReinforceAgent::new(&line_info(), 0);
    set_all(&mut agent, RAW_RETURNS_HORIZON_2);
    for t in 0..3 {
        agent.observe(&truncated(0.1 * t as f64, 0, 1.0, t == 2)).unwrap();
    }
    let e = agent.explain_last_update().unwrap();
    assert!((term(&e, "Ĝ_t") - 1.75).abs() < 1e-12, "{e:?}");
    assert!(e.notes.iter().any(|n| n.contains("time limit")), "{:?}", e.notes);
    // The same episode ended by failure: every step counts, G_0 the same 1.75.
    let mut failed = ReinforceAgent::new(&line_info(), 0);
    set_all(&mut failed, RAW_RETURNS_HORIZON_2);
    for t in 0..3 {
        failed.observe(&step(0.1 * t as f64, 0, 1.0, t == 2)).unwrap();
    }
    let f = failed.explain_last_update().unwrap();
    assert!(!f.notes.iter().any(|n| n.contains("time limit")), "{:?}", f.notes);
    assert_ne!(
        agent.inspect(&Obs::vector(&[0.2])).probabilities,
        failed.inspect(&Obs::vector(&[0.2])).probabilities,
        "the truncated episode's last steps were not learned from"
    );

    // With the baseline on raw returns the bootstrap is V(s_T): G_0 = 1 + .5 + .25 + .125·V.
    let mut boot = ReinforceAgent::new(&line_info(), 0);
    set_all(&mut boot, &[("normalize_returns", "false"), ("gamma", "0.5")]);
    for t in 0..3 {
        boot.observe(&truncated(0.1 * t as f64, 0, 1.0, t == 2)).unwrap();
    }
    let b = boot.explain_last_update().unwrap();
    let v_end = term(&b, "V(s_T)");
    assert!((term(&b, "Ĝ_t") - (1.75 + 0.125 * v_end)).abs() < 1e-6, "{b:?}");
}

#[test]
fn normalised_returns_and_the_baseline_show_in_the_explanation() {
    let mut agent = ReinforceAgent::new(&line_info(), 1);
    assert_eq!(agent.set_param("baseline", "true"), Ok(ParamEffect::Live));
    for t in 0..4 {
        agent.observe(&step(0.1 * t as f64, t % 2, 1.0, t == 3)).unwrap();
    }
    let e = agent.explain_last_update().unwrap();
    // Returns 1 + .99 + .99² + .99³ … normalised: the first is the largest, above 0.
    assert!(term(&e, "Ĝ_t") > 0.0);
    let v = term(&e, "V(s_t)");
    assert!((term(&e, "scale") - (term(&e, "Ĝ_t") - v)).abs() < 1e-6);
    assert!(e.formula.contains("V(s_t)"));
    let report = agent.episode_report();
    let names: Vec<&str> = report.iter().map(|(n, _)| *n).collect();
    assert_eq!(names, ["entropy", "loss"]);
}

#[test]
fn hyperparameters_are_validated() {
    let mut agent = ReinforceAgent::new(&line_info(), 0);
    assert_specs_agree(&agent);
    assert_mentions(agent.set_param("gamma", "1.5").unwrap_err(), &["[0, 1]"]);
    assert_mentions(
        agent.set_param("hiden", "4").unwrap_err(),
        &["did you mean `hidden`"],
    );
    assert_eq!(agent.set_param("hidden", "16,16"), Ok(ParamEffect::Restart));
    assert_eq!(agent.policy().sizes(), vec![1, 16, 16, 2]);
}

#[test]
fn a_saved_agent_loads_and_evaluates_exactly_like_the_original() {
    let mut s = session(&[], 5);
    s.run_episodes(30).unwrap();
    let saved = s.agent().save();
    assert_eq!(saved["kind"], "reinforce");
    let text = serde_json::to_string(&saved).unwrap();
    let env = envs::make("CartPole-v1", &[]).unwrap();
    let mut loaded = agents::load(&serde_json::from_str(&text).unwrap(), &EnvInfo::of(env.as_ref())).unwrap();
    assert_eq!(loaded.param_values(), s.agent().param_values());
    assert_eq!(
        s.evaluate(10).returns,
        evaluate(env.as_ref(), loaded.as_mut(), 5, 10).returns
    );
    let obs = s.obs();
    let a: Vec<usize> = (0..50).map(|_| s.agent_mut().act(&obs)).collect();
    let b: Vec<usize> = (0..50).map(|_| loaded.act(&obs)).collect();
    assert_eq!(a, b);
}

fn solves(settings: &[(&str, &str)], seed: u64) -> driver::Outcome {
    let config = SessionConfig {
        load: None,
        env_id: "CartPole-v1".to_string(),
        env_args: Vec::new(),
        agent: "reinforce".to_string(),
        settings: settings
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect(),
        seed,
    };
    let limits = driver::Limits {
        max_steps: u64::MAX,
        max_episodes: 1000,
        check_every: 2000,
    };
    driver::train_until_solved(config, &limits, driver::Criterion::Greedy).unwrap()
}

#[test]
fn reinforce_solves_cartpole_v1_with_its_defaults() {
    for seed in [2, 4] {
        let outcome = solves(&[], seed);
        assert!(outcome.solved_at.is_some(), "seed {seed}: {outcome:?}");
    }
}

#[test]
fn reinforce_with_a_baseline_solves_cartpole_v1() {
    let outcome = solves(&[("baseline", "true")], 0);
    assert!(outcome.solved_at.is_some(), "{outcome:?}");
}
