//! The evaluator's own step cap when an environment has no time limit (issue 17, fault 20):
//! the cut is a time limit, so a CartPole episode that outlasts it is a success — success
//! and "solved" (the mean return against the threshold) can never disagree.

use rltutor_engine::rl::agents::{Agent, AgentView, Diverged, Experience, Learned, ParamEffect};
use rltutor_engine::rl::env::Obs;
use rltutor_engine::rl::params::{ParamError, ParamSpec, ParamValue};
use rltutor_engine::rl::seeding::Rng;

/// A linear controller that balances CartPole far beyond any cap: push right when
/// 0.1·x + 0.5·ẋ + 10·θ + θ̇ > 0.
#[derive(Clone)]
struct Balancer;

impl Agent for Balancer {
    fn kind(&self) -> &'static str {
        "balancer"
    }
    fn act(&mut self, obs: &Obs) -> usize {
        let Obs::Vector(v) = obs else {
            panic!("CartPole gives vectors")
        };
        let s = v.as_slice();
        usize::from(0.1 * s[0] + 0.5 * s[1] + 10.0 * s[2] + s[3] > 0.0)
    }
    fn greedy_action(&mut self, obs: &Obs, _rng: &mut Rng) -> usize {
        self.act(obs)
    }
    fn observe(&mut self, _: &Experience) -> Result<Learned, Diverged> {
        Ok(Learned::default())
    }
    fn param_specs(&self) -> Vec<ParamSpec> {
        Vec::new()
    }
    fn param_values(&self) -> Vec<(&'static str, ParamValue)> {
        Vec::new()
    }
    fn set_param(&mut self, name: &str, _: &str) -> Result<ParamEffect, ParamError> {
        rltutor_engine::rl::params::find("balancer", &[], name).map(|_| ParamEffect::Live)
    }
    fn inspect(&mut self, _: &Obs) -> AgentView {
        AgentView::default()
    }
    fn save(&self) -> serde_json::Value {
        serde_json::Value::Null
    }
}

#[test]
fn an_episode_cut_by_the_evaluator_is_judged_as_a_time_limit() {
    let args = crate::support::pairs(&[("max_episode_steps", "none")]);
    let env = rltutor_engine::rl::envs::make("CartPole-v1", &args).unwrap();
    assert_eq!(env.max_episode_steps(), None);
    let e = rltutor_engine::train::evaluate_on(env.as_ref(), &mut Balancer, 0, "eval", 3);
    assert_eq!(e.mean_length, rltutor_engine::train::EVAL_STEP_CAP as f64);
    assert!(e.mean_return >= env.reward_threshold().unwrap());
    assert_eq!(e.success_rate, 1.0, "it lasted to the evaluator's limit");

    // With the registered limit, the same policy succeeds by the same rule.
    let env = rltutor_engine::rl::envs::make("CartPole-v1", &[]).unwrap();
    let e = rltutor_engine::train::evaluate_on(env.as_ref(), &mut Balancer, 0, "eval", 3);
    assert_eq!((e.mean_length, e.success_rate), (500.0, 1.0));
}
