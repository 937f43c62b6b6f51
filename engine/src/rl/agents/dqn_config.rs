//! DQN's hyperparameters, and its defaults per kind of observation: on vectors
//! [`DqnConfig::vector_defaults`] (tuned on CartPole, see `dqn.rs`), on images MinAtar's DQN
//! baseline ([`MINATAR_BASELINE`]). Both `dqn.rs` and `dqn_net.rs` read them.

use super::EnvInfo;
use super::kind::{EnvMatch, Tuned, tuned_config};
use crate::rl::nn::{Activation, Loss};
use crate::rl::params::{ParamKind, choice_param_type, float, hidden_sizes, hyperparams, int, log_float};

/// How ε falls from `epsilon` to `epsilon_min`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EpsilonSchedule {
    /// Linearly over the first `exploration_steps` env steps (SB3's `exploration_fraction`
    /// times the run's length), then flat.
    Linear,
    /// `ε ← max(epsilon_min, ε·epsilon_decay)` after every env step.
    Exponential,
}

impl EpsilonSchedule {
    pub const NAMES: &'static [&'static str] = &["linear", "exponential"];

    pub fn name(self) -> &'static str {
        match self {
            Self::Linear => "linear",
            Self::Exponential => "exponential",
        }
    }

    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "linear" => Some(Self::Linear),
            "exponential" => Some(Self::Exponential),
            _ => None,
        }
    }
}

choice_param_type!(EpsilonSchedule);

hyperparams! {
    /// DQN's hyperparameters.
    pub struct DqnConfig;
    defaults: fn vector_defaults(env);
    specs: d;
    learning_rate: f64 = 2.3e-3, log_float(1e-6, 10.0), true,
        "Adam's step size; large values (≥ 0.1) make the Q-values diverge";
    gamma: f64 = 0.99, float(0.0, 0.9999), true, "discount factor γ of future rewards";
    batch_size: usize = 64, int(1, 4096), true, "transitions per gradient step, sampled from the replay buffer";
    buffer_size: usize = 100_000, int(1, 10_000_000), false, "how many recent transitions the replay buffer keeps";
    learning_starts: u64 = 1000, int(0, 10_000_000), true, "env steps of pure collection before the first gradient step";
    train_freq: u64 = 256, int(1, 100_000), true, "train every this many env steps";
    gradient_steps: usize = 128, int(1, 100_000), true, "gradient steps each time it trains";
    target_update: u64 = 10, int(1, 1_000_000), true, "env steps between target-network updates";
    tau: f64 = 1.0, float(0.0, 1.0), true,
        "target update weight: 1 copies the online network, < 1 blends it in (soft update)";
    loss: Loss = Loss::Huber, ParamKind::Choice(Loss::NAMES), true, "huber (gentle on large TD errors) or mse";
    epsilon: f64 = 1.0, float(0.0, 1.0), true, "exploration rate ε at the start";
    epsilon_min: f64 = 0.04, float(0.0, 1.0), true, "exploration rate ε once the schedule has run";
    epsilon_schedule: EpsilonSchedule = EpsilonSchedule::Linear, ParamKind::Choice(EpsilonSchedule::NAMES), true,
        "linear over exploration_steps, or exponential by epsilon_decay per step";
    exploration_steps: u64 = 5000, int(1, 100_000_000), true,
        "env steps over which ε falls linearly (SB3's exploration_fraction × total steps)";
    epsilon_decay: f64 = 0.9995, float(0.0, 1.0), true, "ε's factor per env step with the exponential schedule";
    hidden: Vec<usize> = vec![80, 80], hidden_sizes(), false,
        "hidden layer sizes of the Q-network, e.g. 64,64 (changing it restarts)";
    activation: Activation = Activation::Relu, ParamKind::Choice(Activation::NAMES), false,
        "non-linearity of the hidden layers (changing it restarts)";
    double_dqn: bool = true, ParamKind::Bool, true,
        "Double DQN: the online network picks a′, the target network values it";
    max_grad_norm: f64 = 10.0, float(0.0, 1e6), true, "clip the gradient's global norm to this (0: no clipping)";
    scale_obs: bool = false, ParamKind::Bool, false,
        "divide each observation component by its finite bound (changing it restarts)";
}

/// The settings of MinAtar's `examples/dqn.py` (Young & Tian, 2019): replay of 100k,
/// batch 32, learning after 5000 frames, one gradient step per frame, target network
/// copied every 1000 frames, ε from 1 to 0.1 over 100k frames, γ 0.99, Huber
/// (`smooth_l1_loss`), one hidden layer of 128, no gradient clipping, step size 0.00025.
/// (dqn.py's ε falls over the 100k frames after the first 5000 random ones; here over
/// the first 100k, as every DQN schedule in this crate.)
///
/// One difference: MinAtar steps with centred RMSProp (α 0.95, ε 0.01, no momentum: its
/// `GRAD_MOMENTUM` is defined but never passed to the optimiser); this library's
/// optimizer is Adam (PyTorch's defaults), at the same step size. Adam is RMSProp's
/// second-moment scaling plus momentum and bias correction; it is what the later MinAtar
/// studies use (e.g. Obando-Ceron & Castro, 2021, "Revisiting Rainbow"), and one optimizer
/// keeps every agent's save file and live settings alike.
pub const MINATAR_BASELINE: &[(&str, &str)] = &[
    ("learning_rate", "0.00025"),
    ("batch_size", "32"),
    ("buffer_size", "100000"),
    ("learning_starts", "5000"),
    ("train_freq", "1"),
    ("gradient_steps", "1"),
    ("target_update", "1000"),
    ("tau", "1"),
    ("loss", "huber"),
    ("epsilon", "1"),
    ("epsilon_min", "0.1"),
    ("exploration_steps", "100000"),
    ("gamma", "0.99"),
    ("hidden", "128"),
    ("activation", "relu"),
    ("max_grad_norm", "0"),
    // MinAtar's baseline is plain DQN (the CartPole defaults use Double DQN).
    ("double_dqn", "false"),
];

/// DQN's defaults per environment: MinAtar's baseline on images.
pub const TUNED: &[Tuned] = &[Tuned {
    env: EnvMatch::Images,
    settings: MINATAR_BASELINE,
    episodes: None,
}];

impl DqnConfig {
    /// The defaults for an environment: the vector ones with [`TUNED`]'s row for it applied.
    pub fn for_env(env: &EnvInfo) -> Self {
        tuned_config(Self::vector_defaults(env), TUNED, env)
    }
}
