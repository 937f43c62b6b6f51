//! The lesson file model (`lessons/NN-id.toml`), parsed with serde. Unknown keys are
//! refused so that a teacher's typo is reported, not ignored.
//!
//! A lesson is a list of pages. Each page shows text and, optionally, a *setup*: the
//! environment, and either an agent that trains or a planner that sweeps. A page without
//! a setup keeps the one before it; the lesson's `setup` is the first page's default.

use crate::train::SessionConfig;
use crate::train::planner_run::PlannerConfig;
use crate::train::runner::RunSpec;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Lesson {
    /// Fixed ids other tools rely on: `mdp`, `bellman`, `frozen-lake`, `taxi`, ...
    pub id: String,
    pub title: String,
    /// One or two sentences for the menu's description pane.
    pub summary: String,
    /// Position in the menu (lessons are sorted by it, then by id).
    pub order: u32,
    /// What the lesson starts with.
    pub setup: Setup,
    #[serde(rename = "page")]
    pub pages: Vec<Page>,
    /// The challenges, graded one after another: `[[challenge]]` tables, or one
    /// `[challenge]` table as lesson files had before there could be several.
    #[serde(
        rename = "challenge",
        default,
        deserialize_with = "one_or_many",
        skip_serializing_if = "Vec::is_empty"
    )]
    pub challenges: Vec<Challenge>,
    /// The lesson's version, e.g. "2": progress is kept per id and version, so a challenge
    /// changed under a new version is asked again (a lesson without one keeps its progress).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub version: Option<String>,
    /// A hash of the file's content, set when it is read (see [`super::passes::content_hash`]).
    #[serde(skip)]
    pub content_hash: String,
}

/// `[challenge]` (one table) or `[[challenge]]` (an array of them) as a list, so that a
/// teacher's file written before lessons had several challenges still loads. A visitor
/// rather than an untagged enum, so that a mistake inside keeps serde's own message.
fn one_or_many<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Vec<Challenge>, D::Error> {
    use serde::de::value::{MapAccessDeserializer, SeqAccessDeserializer};
    struct OneOrMany;
    impl<'de> serde::de::Visitor<'de> for OneOrMany {
        type Value = Vec<Challenge>;
        fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.write_str("a [challenge] table or [[challenge]] tables")
        }
        fn visit_map<A: serde::de::MapAccess<'de>>(self, map: A) -> Result<Self::Value, A::Error> {
            Challenge::deserialize(MapAccessDeserializer::new(map)).map(|c| vec![c])
        }
        fn visit_seq<A: serde::de::SeqAccess<'de>>(self, seq: A) -> Result<Self::Value, A::Error> {
            Vec::deserialize(SeqAccessDeserializer::new(seq))
        }
    }
    d.deserialize_any(OneOrMany)
}

/// What is on screen and running: an environment plus an agent or a planner.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Setup {
    /// An environment id (`rltutor env list`).
    pub env: String,
    /// Environment arguments, e.g. `{ is_slippery = true }`.
    #[serde(default)]
    pub env_args: BTreeMap<String, toml::Value>,
    pub agent: Option<AgentSetup>,
    pub planner: Option<PlannerSetup>,
    /// What the student may change in the hyperparameter panel. Agent hyperparameters by
    /// name (`alpha`), planner settings as `gamma`/`theta`, environment arguments as
    /// `env.NAME` (changing one rebuilds the environment).
    #[serde(default)]
    pub editable: Vec<Editable>,
    /// The run's seed (default 0).
    #[serde(default)]
    pub seed: u64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AgentSetup {
    /// An agent id from [`crate::rl::agents::AGENTS`] (`q-learning`, `dqn`, ...).
    pub kind: String,
    /// Hyperparameters that differ from the agent's defaults.
    #[serde(default)]
    pub settings: BTreeMap<String, toml::Value>,
    /// A built-in trained agent to start from instead of a fresh one
    /// ([`crate::rl::agents::players`], e.g. `breakout-dqn`).
    pub load: Option<String>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlannerSetup {
    /// `policy-evaluation`, `policy-iteration` or `value-iteration`.
    pub method: String,
    pub gamma: f64,
    /// Stop when the largest change of a sweep is below this (default 1e-10).
    pub theta: Option<f64>,
    /// For policy evaluation: the policy (`uniform`).
    pub policy: Option<String>,
}

/// A setting the student may edit, optionally narrowed to a range.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Editable {
    pub name: String,
    pub min: Option<f64>,
    pub max: Option<f64>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Page {
    pub title: String,
    /// Short paragraphs. `{name}` is replaced by the live value of a setting or metric
    /// (`{alpha}`, `{gamma}`, `{epsilon}`, `{episodes}`, `{mean_return_100}`, `{delta}`, ...).
    pub text: String,
    /// Switches what is on screen from this page on.
    pub setup: Option<Setup>,
    /// What the text states about an outcome, each checked by `rltutor lessons verify`
    /// (written `[[page.claim]]` beside the page).
    #[serde(default, rename = "claim", skip_serializing_if = "Vec::is_empty")]
    pub claims: Vec<Claim>,
    /// The comparison `x` opens on this page (`[page.compare]`); a claim with
    /// `measure = "compare"` states what it shows.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub compare: Option<ComparePreset>,
}

/// A comparison over seeds a page offers: one hyperparameter of the page's agent at 2 to 4
/// values (`vary` and `values`), or 2 to 4 agents (`agents`), each arm trained on the same
/// `seeds` seeds from `first_seed`. The page's setup is the base; see [`super::compare`].
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ComparePreset {
    /// A hyperparameter of the page's agent.
    pub vary: Option<String>,
    /// Its values, one arm each.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub values: Vec<toml::Value>,
    /// Or the agents, one arm each: the page's agent with the page's settings, any other
    /// with its own defaults.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub agents: Vec<String>,
    /// Seeds per arm (default 10).
    pub seeds: Option<u64>,
    /// The first seed (default 0).
    pub first_seed: Option<u64>,
    /// Each run's budget in episodes or environment steps (default: the agent's own, as
    /// `rltutor run`).
    pub episodes: Option<usize>,
    pub steps: Option<u64>,
}

/// One statement a page makes about an outcome, and how to check it: run the page's setup
/// (with `set` applied, or a planner instead of its agent) on `seeds` seeds from `seed`,
/// for a budget, measure one number, and compare it with `min`/`max` or `equals`±`tolerance`.
/// At least `at_least` of the seeds (default all) must pass. With `across`, the claim is
/// checked at both ends of that setting's editable range on the page. The grammar is in
/// docs/lessons.md; [`super::claims`] checks and runs it.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Claim {
    /// The words on the page this claim backs, quoted in reports.
    pub says: String,
    /// Settings that differ from the page's setup: agent hyperparameters by name,
    /// `gamma`/`theta` for a planner, `env.NAME` for environment arguments.
    #[serde(default)]
    pub set: BTreeMap<String, toml::Value>,
    /// Run this planner on the page's environment instead of its agent or planner.
    pub planner: Option<PlannerSetup>,
    /// Run this agent (its defaults, then `set`) instead of the page's agent or planner.
    pub agent: Option<String>,
    /// The first seed (default: the setup's seed).
    pub seed: Option<u64>,
    /// How many consecutive seeds from `seed` (default 1).
    pub seeds: Option<u64>,
    /// How many of them must pass (default all).
    pub at_least: Option<u64>,
    /// Training budget in episodes (agents).
    pub episodes: Option<usize>,
    /// Training budget in environment steps (agents).
    pub steps: Option<u64>,
    /// Planner sweeps to run (default: until converged).
    pub sweeps: Option<usize>,
    /// What to measure (see [`super::claims::MEASURES`]).
    pub measure: String,
    /// Greedy evaluation episodes for `eval_*` measures (default 100).
    pub eval_episodes: Option<usize>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub equals: Option<f64>,
    /// With `equals` (default 0).
    pub tolerance: Option<f64>,
    /// An editable setting of the page: the claim must hold at both ends of its range.
    pub across: Option<String>,
    /// `measure = "compare"`: the arm of the page's comparison measured (its value, agent
    /// or label), the statistic (see [`super::claims::STATISTICS`]), and optionally a second
    /// arm whose statistic is subtracted.
    pub arm: Option<String>,
    pub statistic: Option<String>,
    pub versus: Option<String>,
    /// Expensive (neural training): `lessons verify --quick` and `cargo test` skip it.
    #[serde(default)]
    pub slow: bool,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Challenge {
    /// What the student must do, in a sentence or two.
    pub description: String,
    pub goal: Goal,
    /// Tiered hints: a nudge, then a concrete hint, then the answer.
    #[serde(default)]
    pub hints: Vec<String>,
    /// Shown once the challenge is passed.
    pub solution: String,
}

/// How a challenge is graded. Grading uses fixed evaluation seeds and the greedy policy,
/// so a lucky run cannot pass and a student's edit cannot change the grader.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Goal {
    /// Train the agent, then a greedy evaluation must reach `threshold` on `metric`.
    /// With `seeds`, grading trains a fresh agent with the student's settings on each of
    /// the seeds 1..=seeds for exactly `max_train_episodes`, and `required` of them must pass.
    Evaluate {
        /// `mean_return`, `success_rate` or `mean_minus_std`.
        metric: String,
        threshold: f64,
        /// Greedy evaluation episodes (default 100).
        eval_episodes: Option<usize>,
        /// The training budget: the challenge must pass within this many episodes.
        max_train_episodes: Option<usize>,
        /// Grade on this many fresh seeds (1..=seeds) instead of the trained agent.
        seeds: Option<usize>,
        /// How many of the seeds must pass (default: all).
        required: Option<usize>,
    },
    /// The last page starts from a broken setup: change settings so that it learns. Graded
    /// like a many-seed `evaluate`: a fresh agent per seed 1..=seeds, trained for exactly
    /// `max_train_episodes` with the student's settings; `required` of them must pass.
    Fix {
        metric: String,
        threshold: f64,
        eval_episodes: Option<usize>,
        max_train_episodes: usize,
        seeds: usize,
        required: Option<usize>,
    },
    /// Type a number (e.g. the γ at which quitting the dice game becomes right).
    Answer { answer: f64, tolerance: f64 },
    /// Find settings under which the planner's greedy policy does each of `parts`
    /// (each part must hold at some point, not necessarily at the same time).
    Policy { parts: Vec<PolicyPart> },
    /// Before the microscope shows the next update, type the number it will show: graded
    /// against the real update, `count` right in a row.
    Predict {
        /// The microscope's term: an agent's symbol (`Q(s,a)'`, `r + γ·…`, `δ`, `scale`)
        /// or `V(s)'`, the value a planner's next sweep writes for the microscope's cell.
        term: String,
        /// Right answers needed in a row (default 1).
        count: Option<usize>,
        tolerance: f64,
    },
    /// A multiple-choice question (the challenge's description asks it).
    Choose { options: Vec<ChoiceOption> },
}

/// One option of a `choose` goal.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChoiceOption {
    pub text: String,
    #[serde(default)]
    pub correct: bool,
    /// Why this option is right or wrong, shown once it is chosen.
    pub why: String,
}

/// The term a planner's `predict` goal names: the new value of the microscope's cell.
pub const PLANNER_TERM: &str = "V(s)'";

impl Goal {
    /// For graded-on-seeds goals: (metric, threshold, eval episodes, budget, seeds, required).
    pub fn seed_grading(&self) -> Option<SeedGrading<'_>> {
        match self {
            Goal::Evaluate {
                metric,
                threshold,
                eval_episodes,
                max_train_episodes: Some(budget),
                seeds: Some(seeds),
                required,
            }
            | Goal::Fix {
                metric,
                threshold,
                eval_episodes,
                max_train_episodes: budget,
                seeds,
                required,
            } => Some(SeedGrading {
                metric,
                threshold: *threshold,
                eval_episodes: eval_episodes.unwrap_or(100),
                budget: *budget,
                seeds: *seeds,
                required: required.unwrap_or(*seeds),
            }),
            _ => None,
        }
    }

    /// The training budget in episodes that the tutor enforces on the challenge's page.
    pub fn budget(&self) -> Option<usize> {
        match self {
            Goal::Evaluate {
                max_train_episodes, ..
            } => *max_train_episodes,
            Goal::Fix {
                max_train_episodes, ..
            } => Some(*max_train_episodes),
            _ => None,
        }
    }

    /// The number of seeds an `evaluate` or `fix` goal grades on (`None`: the page's seed).
    pub fn seeds(&self) -> Option<usize> {
        match self {
            Goal::Evaluate { seeds, .. } => *seeds,
            Goal::Fix { seeds, .. } => Some(*seeds),
            _ => None,
        }
    }
}

/// How a many-seed challenge is graded.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SeedGrading<'a> {
    pub metric: &'a str,
    pub threshold: f64,
    pub eval_episodes: usize,
    pub budget: usize,
    pub seeds: usize,
    pub required: usize,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PolicyPart {
    pub description: String,
    /// The state whose greedy action is checked.
    pub state: usize,
    /// The action the greedy policy must choose there.
    pub action: usize,
}

/// A toml value as the command line would write it (`0.1`, `true`, `64,64`), for
/// `envs::make` and `agents::make`. `None` for tables and dates.
pub fn value_text(value: &toml::Value) -> Option<String> {
    match value {
        toml::Value::String(s) => Some(s.clone()),
        toml::Value::Integer(i) => Some(i.to_string()),
        toml::Value::Float(x) => Some(x.to_string()),
        toml::Value::Boolean(b) => Some(b.to_string()),
        toml::Value::Array(items) => items
            .iter()
            .map(|v| match v {
                toml::Value::Array(_) | toml::Value::Table(_) => None,
                other => value_text(other),
            })
            .collect::<Option<Vec<_>>>()
            .map(|v| v.join(",")),
        toml::Value::Table(_) | toml::Value::Datetime(_) => None,
    }
}

fn pairs(map: &std::collections::BTreeMap<String, toml::Value>) -> Vec<(String, String)> {
    map.iter()
        .filter_map(|(k, v)| value_text(v).map(|t| (k.clone(), t)))
        .collect()
}

impl Setup {
    /// The environment arguments as `K=V` pairs for [`crate::rl::envs::make`].
    pub fn env_arg_pairs(&self) -> Vec<(String, String)> {
        pairs(&self.env_args)
    }

    /// A fresh training session of this setup's agent seeded with `seed` (no save file is
    /// loaded): what grading and the checks train. `None` when the setup names no agent.
    pub fn fresh_agent_session(&self, seed: u64) -> Option<SessionConfig> {
        let agent = self.agent.as_ref()?;
        Some(SessionConfig {
            load: None,
            env_id: self.env.clone(),
            env_args: self.env_arg_pairs(),
            agent: agent.kind.clone(),
            settings: agent.setting_pairs(),
            seed,
        })
    }

    /// What this setup runs: its planner, else its agent (`random` when it names none).
    pub fn run_spec(&self) -> RunSpec {
        let env_args = self.env_arg_pairs();
        match (&self.planner, &self.agent) {
            (Some(planner), _) => RunSpec::Planner(PlannerConfig {
                env_id: self.env.clone(),
                env_args,
                method: planner.method.clone(),
                gamma: planner.gamma,
                theta: planner.theta.unwrap_or(1e-10),
                policy: planner.policy.clone(),
                seed: self.seed,
            }),
            (None, agent) => RunSpec::Agent(SessionConfig {
                load: agent.as_ref().and_then(|a| a.load.clone()),
                env_id: self.env.clone(),
                env_args,
                agent: agent.as_ref().map_or("random".to_string(), |a| a.kind.clone()),
                settings: agent.as_ref().map(|a| a.setting_pairs()).unwrap_or_default(),
                seed: self.seed,
            }),
        }
    }
}

impl AgentSetup {
    /// The settings as `name=value` pairs for [`crate::rl::agents::make`].
    pub fn setting_pairs(&self) -> Vec<(String, String)> {
        pairs(&self.settings)
    }
}

impl Lesson {
    /// The setup in force on page `index` (0-based): the nearest page at or before it that
    /// has one, else the lesson's own.
    pub fn setup_at(&self, index: usize) -> &Setup {
        self.pages
            .iter()
            .take(index + 1)
            .rev()
            .find_map(|p| p.setup.as_ref())
            .unwrap_or(&self.setup)
    }

    /// The challenge at `index` (0-based), if the lesson has that many.
    pub fn challenge(&self, index: usize) -> Option<&Challenge> {
        self.challenges.get(index)
    }

    /// The first training budget of its challenges (what `run --lesson` trains for).
    pub fn challenge_budget(&self) -> Option<usize> {
        self.challenges.iter().find_map(|c| c.goal.budget())
    }

    /// The setup a challenge is graded in: that of the last page.
    pub fn challenge_setup(&self) -> &Setup {
        self.setup_at(self.pages.len().saturating_sub(1))
    }
}
