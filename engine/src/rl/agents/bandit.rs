//! The bandit methods of Sutton & Barto (2nd ed., 2018), chapter 2, as one agent with a
//! `method` setting. It ignores the observation: every pull faces the same arms.
//!
//! ```text
//! epsilon-greedy (§2.2, §2.4):  A = argmax_a Q(a) with probability 1 − ε, else a random arm
//!                               Q(A) ← Q(A) + step·[R − Q(A)],  step = 1/N(A) (sample averages) or α
//! optimistic initial values (§2.6): the same with Q₁(a) = `initial` (Figure 2.3: 5, ε = 0, α = 0.1)
//! ucb (§2.7, eq. 2.10):          A = argmax_a [Q(a) + c·√(ln t / N(a))], an untried arm first
//! gradient (§2.8, eq. 2.12):     π(a) = softmax(H)(a), A ~ π
//!                                H(A) ← H(A) + α·(R − R̄)·(1 − π(A)),  H(a) ← H(a) − α·(R − R̄)·π(a) for a ≠ A
//!                                R̄ = the mean of the rewards before this one (R̄₁ = R₁), or 0 without baseline
//! ```
//!
//! The gradient bandit's update is stochastic gradient ascent on the expected reward:
//! `∂ log π(A)/∂H(a) = 1[a = A] − π(a)`, the same ∇log π the policy-gradient agents use.

use super::common::terms;
use super::kit::{configured, configured_agent, load_fresh, save_header};
use super::{Agent, AgentView, Diverged, EnvInfo, Experience, Explanation, Learned, TrainingBudget};
use crate::rl::env::Obs;
use crate::rl::params::{ParamKind, float, hyperparams};
use crate::rl::seeding::{self, Rng, rng_from_json, rng_to_json};
use rand::RngExt;
use serde_json::{Value, json};

crate::rl::params::named_choices! {
    /// How the agent chooses and learns.
    pub enum Method {
        EpsilonGreedy = "epsilon-greedy" | "greedy",
        Ucb = "ucb",
        Gradient = "gradient",
    }
}

hyperparams! {
    /// The bandit agent's hyperparameters (Sutton & Barto's chapter 2 names them all).
    pub struct BanditConfig;
    defaults: fn for_env(env);
    specs: d;
    method: Method = Method::EpsilonGreedy, ParamKind::Choice(Method::NAMES), false,
        "epsilon-greedy (with ε, which may be 0: greedy), ucb (with c) or gradient (preferences and a softmax, with α and baseline); changing it restarts";
    epsilon: f64 = 0.1, float(0.0, 1.0), true, "epsilon-greedy: the chance of pulling a random arm";
    sample_average: bool = true, ParamKind::Bool, true,
        "epsilon-greedy and ucb: step 1/N(a) (sample averages); false: the constant step alpha";
    alpha: f64 = 0.1, float(0.0, 1.0), true,
        "the constant step size α (with sample_average=false), and the gradient bandit's step size";
    initial: f64 = 0.0, float(-100.0, 100.0), false,
        "Q₁(a), every estimate's start: above every q* is optimistic (Figure 2.3 uses 5); changing it restarts";
    c: f64 = 2.0, float(0.0, 100.0), true, "ucb: the exploration degree c in Q(a) + c·√(ln t / N(a))";
    baseline: bool = true, ParamKind::Bool, true, "gradient: subtract the mean reward R̄ from each reward";
}

/// Pulls `run` makes when given no budget: Figure 2.2's 1,000 steps.
pub const DEFAULT_PULLS: usize = 1000;

/// What the last update did, for the microscope.
#[derive(Clone, Debug, PartialEq)]
struct LastPull {
    action: usize,
    reward: f64,
    /// Q(A) or H(A) before and after.
    old: f64,
    new: f64,
    step: f64,
    /// Gradient: the baseline used and π(A) before the update.
    baseline: f64,
    prob: f64,
}

#[derive(Clone)]
pub struct BanditAgent {
    cfg: BanditConfig,
    seed: u64,
    info: EnvInfo,
    /// Action-value estimates Q(a) (ε-greedy, UCB) or preferences H(a) (gradient).
    values: Vec<f64>,
    /// Pulls of each arm, N(a).
    counts: Vec<u64>,
    /// Pulls so far, t − 1.
    pulls: u64,
    /// The mean of the rewards so far (the gradient bandit's baseline).
    mean_reward: f64,
    rng: Rng,
    last: Option<LastPull>,
}

impl BanditAgent {
    pub fn new(env: &EnvInfo, seed: u64) -> Self {
        Self::with_config(env, BanditConfig::for_env(env), seed)
    }

    pub fn with_config(env: &EnvInfo, cfg: BanditConfig, seed: u64) -> Self {
        let start = if cfg.method == Method::Gradient {
            0.0
        } else {
            cfg.initial
        };
        Self {
            values: vec![start; env.n_actions],
            counts: vec![0; env.n_actions],
            pulls: 0,
            mean_reward: 0.0,
            rng: seeding::stream(seed, "explore"),
            last: None,
            info: env.clone(),
            seed,
            cfg,
        }
    }

    fn env_info(&self) -> EnvInfo {
        self.info.clone()
    }

    fn apply_live_params(&mut self) {}

    /// The gradient bandit's policy, softmax(H).
    pub fn softmax(&self) -> Vec<f64> {
        let top = self.values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let exp: Vec<f64> = self.values.iter().map(|h| (h - top).exp()).collect();
        let sum: f64 = exp.iter().sum();
        exp.iter().map(|e| e / sum).collect()
    }

    /// UCB's score of arm `a` at pull `t` (infinite for an untried arm).
    fn ucb_score(&self, a: usize, t: f64) -> f64 {
        match self.counts[a] {
            0 => f64::INFINITY,
            n => self.values[a] + self.cfg.c * (t.ln() / n as f64).sqrt(),
        }
    }

    /// An arm with the largest `score`, exact ties broken uniformly from `rng`.
    fn argmax(n: usize, score: impl Fn(usize) -> f64, rng: &mut Rng) -> usize {
        let scores: Vec<f64> = (0..n).map(score).collect();
        let best = scores.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let ties: Vec<usize> = (0..n).filter(|&a| scores[a] == best).collect();
        ties[rng.random_range(0..ties.len())]
    }

    /// An index drawn from `probs`.
    fn sample(probs: &[f64], rng: &mut Rng) -> usize {
        let u: f64 = rng.random();
        let mut cumulative = 0.0;
        for (a, p) in probs.iter().enumerate() {
            cumulative += p;
            if u < cumulative {
                return a;
            }
        }
        probs.len() - 1
    }

    /// The ε-greedy policy's probabilities (ties share the greedy mass).
    fn epsilon_greedy_probs(&self) -> Vec<f64> {
        let n = self.values.len();
        let best = self.values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let n_best = self.values.iter().filter(|&&v| v == best).count() as f64;
        let eps = self.cfg.epsilon;
        (0..n)
            .map(|a| {
                eps / n as f64
                    + if self.values[a] == best {
                        (1.0 - eps) / n_best
                    } else {
                        0.0
                    }
            })
            .collect()
    }

    fn load(json: &Value, env: &EnvInfo) -> Result<Self, String> {
        let mut agent: Self = load_fresh(json, env)?;
        let floats = |key: &str| -> Result<Vec<f64>, String> {
            let list = json[key].as_array().filter(|l| l.len() == env.n_actions);
            let list = list.ok_or(format!("`{key}` must be a list of {} numbers", env.n_actions))?;
            list.iter()
                .map(|v| v.as_f64().filter(|x| x.is_finite()))
                .collect::<Option<Vec<f64>>>()
                .ok_or(format!("`{key}` holds something that is not a finite number"))
        };
        agent.values = floats("values")?;
        agent.counts = floats("counts")?.iter().map(|&n| n as u64).collect();
        agent.pulls = json["pulls"].as_u64().ok_or("`pulls` must be a whole number")?;
        agent.mean_reward = json["mean_reward"]
            .as_f64()
            .ok_or("`mean_reward` must be a number")?;
        agent.rng = rng_from_json(&json["rng"])?;
        Ok(agent)
    }
}

configured!(BanditAgent, BanditConfig, "bandit");

impl Agent for BanditAgent {
    configured_agent!();

    fn act(&mut self, _obs: &Obs) -> usize {
        let n = self.values.len();
        match self.cfg.method {
            Method::EpsilonGreedy if self.rng.random::<f64>() < self.cfg.epsilon => {
                self.rng.random_range(0..n)
            }
            Method::EpsilonGreedy => Self::argmax(n, |a| self.values[a], &mut self.rng),
            Method::Ucb => {
                let t = (self.pulls + 1) as f64;
                let scores: Vec<f64> = (0..n).map(|a| self.ucb_score(a, t)).collect();
                Self::argmax(n, |a| scores[a], &mut self.rng)
            }
            Method::Gradient => Self::sample(&self.softmax(), &mut self.rng),
        }
    }

    /// The arm with the best estimate (the most preferred, for the gradient bandit).
    fn greedy_action(&mut self, _obs: &Obs, rng: &mut Rng) -> usize {
        Self::argmax(self.values.len(), |a| self.values[a], rng)
    }

    fn observe(&mut self, e: &Experience) -> Result<Learned, Diverged> {
        let (a, r) = (e.action, e.reward);
        self.pulls += 1;
        self.counts[a] += 1;
        let old = self.values[a];
        let mut last = LastPull {
            action: a,
            reward: r,
            old,
            new: old,
            step: self.cfg.alpha,
            baseline: 0.0,
            prob: 0.0,
        };
        match self.cfg.method {
            Method::EpsilonGreedy | Method::Ucb => {
                if self.cfg.sample_average {
                    last.step = 1.0 / self.counts[a] as f64;
                }
                self.values[a] += last.step * (r - old);
            }
            Method::Gradient => {
                // R̄ is the mean of the rewards before this one; R̄₁ = R₁.
                last.baseline = match (self.cfg.baseline, self.pulls) {
                    (false, _) => 0.0,
                    (true, 1) => r,
                    (true, _) => self.mean_reward,
                };
                let pi = self.softmax();
                last.prob = pi[a];
                let advantage = r - last.baseline;
                for (b, h) in self.values.iter_mut().enumerate() {
                    let grad_log_pi = f64::from(u8::from(b == a)) - pi[b];
                    *h += self.cfg.alpha * advantage * grad_log_pi;
                }
            }
        }
        self.mean_reward += (r - self.mean_reward) / self.pulls as f64;
        last.new = self.values[a];
        let td = r - if self.cfg.method == Method::Gradient {
            last.baseline
        } else {
            old
        };
        if !last.new.is_finite() {
            return Err(Diverged {
                step: self.pulls,
                what: format!("an estimate became {}", last.new),
                advice: "alpha".into(),
            });
        }
        self.last = Some(last);
        Ok(Learned {
            td_error: Some(td),
            loss: None,
        })
    }

    fn inspect(&mut self, _obs: &Obs) -> AgentView {
        let probabilities = match self.cfg.method {
            Method::EpsilonGreedy => Some(self.epsilon_greedy_probs()),
            Method::Gradient => Some(self.softmax()),
            Method::Ucb => None,
        };
        let mut scalars = vec![("pulls", self.pulls as f64), ("mean reward", self.mean_reward)];
        match self.cfg.method {
            Method::EpsilonGreedy => scalars.push(("epsilon", self.cfg.epsilon)),
            Method::Ucb => scalars.push(("c", self.cfg.c)),
            Method::Gradient => scalars.push(("alpha", self.cfg.alpha)),
        }
        AgentView {
            q_values: Some(self.values.clone()),
            probabilities,
            q_table: Some(self.values.clone()),
            scalars,
            state_values: None,
        }
    }

    fn explain_last_update(&self) -> Option<Explanation> {
        let u = self.last.as_ref()?;
        let f = |x: f64| {
            format!("{x:.4}")
                .trim_end_matches('0')
                .trim_end_matches('.')
                .to_string()
        };
        // Both rules move the pulled arm's number by its step times an error: "new ← old + step·".
        let moved = format!("{} ← {} + {}·", f(u.new), f(u.old), f(u.step));
        let (formula, rows, substituted, notes) = match self.cfg.method {
            Method::Gradient => (
                "H(A) ← H(A) + α·(R − R̄)·(1 − π(A)),  H(a) ← H(a) − α·(R − R̄)·π(a) for a ≠ A",
                terms(&[
                    ("A", "the arm pulled", u.action as f64),
                    ("H(A)", "its old preference", u.old),
                    ("α", "the step size", u.step),
                    ("R", "the reward", u.reward),
                    ("R̄", "the baseline: the mean reward before", u.baseline),
                    ("π(A)", "the chance it had of being pulled", u.prob),
                    ("1 − π(A)", "∂ log π(A) / ∂H(A)", 1.0 - u.prob),
                    ("H(A)'", "its new preference", u.new),
                ]),
                format!("{moved}({} − {})·(1 − {})", f(u.reward), f(u.baseline), f(u.prob)),
                vec!["every other arm's preference moves the other way, by α·(R − R̄)·π(a)".to_string()],
            ),
            _ => (
                "Q(A) ← Q(A) + step·[R − Q(A)]",
                terms(&[
                    ("A", "the arm pulled", u.action as f64),
                    ("Q(A)", "the old estimate", u.old),
                    ("step", "1/N(A) for sample averages, else α", u.step),
                    ("R", "the reward", u.reward),
                    ("R − Q(A)", "the error", u.reward - u.old),
                    ("Q(A)'", "the new estimate", u.new),
                ]),
                format!("{moved}[{} − {}]", f(u.reward), f(u.old)),
                Vec::new(),
            ),
        };
        Some(Explanation {
            formula: formula.to_string(),
            terms: rows,
            substituted,
            cells_read: vec![(0, u.action)],
            cell_written: Some((0, u.action)),
            notes,
        })
    }

    fn default_budget(&self) -> Option<TrainingBudget> {
        Some(TrainingBudget::Episodes(DEFAULT_PULLS))
    }

    fn save(&self) -> Value {
        let mut json = save_header(self);
        json["seed"] = self.seed.into();
        json["values"] = json!(self.values);
        json["counts"] = json!(self.counts);
        json["pulls"] = self.pulls.into();
        json["mean_reward"] = self.mean_reward.into();
        json["rng"] = rng_to_json(&self.rng);
        json
    }
}
