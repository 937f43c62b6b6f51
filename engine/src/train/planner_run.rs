//! A planner page's run: a dynamic-programming method sweeping a tabular environment's
//! model one sweep at a time, with the view the UI draws of it.

use super::snapshot::{ParamRow, PlannerView, Snapshot};
use crate::rl::env::{Env, EnvError};
use crate::rl::params::{ParamError, ParamSpec, ParamValue};
use crate::rl::planning::{self, Method, Planner, Policy};
use crate::rl::tabular::TabularModel;

/// Why a planner could not be made or changed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    #[error(transparent)]
    Env(#[from] EnvError),
    #[error("`{0}` has no transition table to plan on")]
    NoTable(String),
    #[error("unknown planning method `{0}`; methods are: {methods}", methods = Method::NAMES.join(", "))]
    UnknownMethod(String),
    #[error("unknown policy `{0}`; policies are: {policies}", policies = Policy::NAMES.join(", "))]
    UnknownPolicy(String),
    /// The policy does not fit the model (its own message).
    #[error("{0}")]
    PolicyMismatch(String),
    #[error("unknown planner setting `{0}`; the settings are: gamma, theta")]
    UnknownSetting(String),
    #[error(transparent)]
    Param(#[from] ParamError),
}

/// What a planner page runs: a dynamic-programming method on a tabular environment.
#[derive(Clone, Debug, PartialEq)]
pub struct PlannerConfig {
    pub env_id: String,
    pub env_args: Vec<(String, String)>,
    /// `policy-evaluation`, `policy-iteration` or `value-iteration`.
    pub method: String,
    pub gamma: f64,
    pub theta: f64,
    /// For policy evaluation: the policy (`uniform`).
    pub policy: Option<String>,
    pub seed: u64,
}

/// A planner on a tabular environment, driven one sweep per call.
pub struct PlannerRun {
    config: PlannerConfig,
    env: Box<dyn Env>,
    planner: Planner,
    view: PlannerView,
}

impl PlannerRun {
    pub fn new(config: PlannerConfig) -> Result<Self, PlanError> {
        let env = crate::rl::envs::make(&config.env_id, &config.env_args)?;
        let Some(model) = env.tabular() else {
            return Err(PlanError::NoTable(config.env_id.clone()));
        };
        let planner = make_planner(&config, model)?;
        let mut run = Self {
            view: PlannerView {
                method: config.method.clone(),
                gamma: config.gamma,
                theta: config.theta,
                values: vec![0.0; model.n_states()],
                ..PlannerView::default()
            },
            config,
            env,
            planner,
        };
        run.refresh();
        Ok(run)
    }

    fn model(&self) -> &TabularModel {
        self.env.tabular().expect("checked in new")
    }

    /// A new γ or θ starts the planner again from `V = 0` with it.
    pub(super) fn set_param(&mut self, name: &str, value: &str) -> Result<(), PlanError> {
        let spec = planner_specs()
            .into_iter()
            .find(|s| s.name == name)
            .ok_or_else(|| PlanError::UnknownSetting(name.to_string()))?;
        let x = spec.parse(value)?.as_f64().expect("a number");
        let mut config = self.config.clone();
        match name {
            "gamma" => config.gamma = x,
            _ => config.theta = x,
        }
        let focus = self.view.focus;
        *self = PlannerRun::new(config)?;
        self.focus(focus);
        Ok(())
    }

    pub(super) fn reset(&mut self) {
        let focus = self.view.focus;
        if let Ok(fresh) = PlannerRun::new(self.config.clone()) {
            *self = fresh;
            self.focus(focus);
        }
    }

    pub(super) fn focus(&mut self, state: usize) {
        self.view.focus = state.min(self.view.values.len().saturating_sub(1));
        self.refresh();
    }

    /// One sweep; returns whether the planner is done.
    pub(super) fn sweep(&mut self) -> bool {
        let model = self.env.tabular().expect("checked in new");
        let report = self.planner.sweep(model);
        self.view.sweeps = report.sweep;
        self.view.delta = Some(report.delta);
        self.view.values = report.values;
        self.view.changed = report.changed;
        self.view.greedy = report.policy;
        self.refresh();
        report.done
    }

    fn refresh(&mut self) {
        let model = self.model();
        let gamma = self.config.gamma;
        let values = &self.view.values;
        let ties: Vec<Vec<usize>> = (0..model.n_states())
            .map(|s| {
                let q = planning::q_values(model, s, gamma, values);
                let best = q.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                (0..q.len())
                    .filter(|&a| q[a] >= best - planning::TIE_TOLERANCE)
                    .collect()
            })
            .collect();
        let greedy = if self.view.greedy.len() == model.n_states() {
            self.view.greedy.clone()
        } else {
            planning::greedy_policy(model, gamma, values)
        };
        let backup = self.planner.explain(model, self.view.focus);
        // Policy iteration shows its own (deterministic) policy; the others the greedy one.
        self.view.policy = if self.planner.method() == Method::PolicyIteration && self.view.sweeps > 0 {
            greedy.iter().map(|&a| vec![a]).collect()
        } else {
            ties
        };
        self.view.greedy = greedy;
        self.view.backup = Some(backup);
        self.view.done = self.planner.done();
    }

    pub(super) fn fill(&self, snap: &mut Snapshot) {
        snap.frame = Some(self.env.frame());
        snap.obs = Some(self.env.state());
        snap.action_names = self.env.action_names().to_vec();
        snap.n_states = self.env.observation_space().n_states();
        snap.planner = Some(self.view.clone());
        snap.params = planner_specs()
            .into_iter()
            .map(|spec| {
                let value = ParamValue::Float(if spec.name == "gamma" {
                    self.config.gamma
                } else {
                    self.config.theta
                });
                ParamRow { spec, value }
            })
            .collect();
    }
}

/// The planner `config` after `sweeps` sweeps (fewer if it is done first), its microscope on
/// `focus`: what a planner page showed then. `progress verify` replays a pass with it.
pub fn replay(config: PlannerConfig, sweeps: usize, focus: usize) -> Result<PlannerView, PlanError> {
    let sweeps = sweeps.min(crate::rl::planning::MAX_SWEEPS);
    let mut run = PlannerRun::new(config)?;
    run.focus(focus);
    while run.view.sweeps < sweeps && !run.view.done {
        run.sweep();
    }
    Ok(run.view)
}

fn make_planner(config: &PlannerConfig, model: &TabularModel) -> Result<Planner, PlanError> {
    let method =
        Method::parse(&config.method).ok_or_else(|| PlanError::UnknownMethod(config.method.clone()))?;
    let policy = match config.policy.as_deref() {
        None => Policy::Uniform,
        Some(name) => Policy::parse(name).ok_or_else(|| PlanError::UnknownPolicy(name.to_string()))?,
    };
    policy.check(model).map_err(PlanError::PolicyMismatch)?;
    Ok(Planner::new(method, config.gamma, config.theta, policy))
}

/// The planner's settings as hyperparameter specs, so the panel edits them like any other.
pub fn planner_specs() -> Vec<ParamSpec> {
    use crate::rl::params::ParamKind;
    vec![
        ParamSpec {
            name: "gamma",
            doc: "discount factor: how much a reward one step later is worth",
            kind: ParamKind::Float {
                min: 0.0,
                max: 1.0,
                log_scale: false,
            },
            default: ParamValue::Float(0.9),
            live: true,
        },
        ParamSpec {
            name: "theta",
            doc: "stop sweeping once the largest change is below this",
            kind: ParamKind::Float {
                min: 1e-12,
                max: 1.0,
                log_scale: true,
            },
            default: ParamValue::Float(1e-10),
            live: true,
        },
    ]
}
