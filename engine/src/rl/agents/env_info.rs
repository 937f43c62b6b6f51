//! What an agent is told about the environment it is made for.

/// Everything an agent needs to know about the environment to be built.
#[derive(Clone, Debug, PartialEq)]
pub struct EnvInfo {
    pub id: String,
    pub observation_space: crate::rl::env::ObservationSpace,
    pub n_actions: usize,
    /// The largest |reward| the environment gives, for divergence checks (None: unknown).
    pub max_abs_reward: Option<f64>,
    /// `(rows, columns, channels)` when observations are images ([`Env::image_shape`](crate::rl::env::Env::image_shape)).
    pub image: Option<(usize, usize, usize)>,
    /// How many actions each state allows when the states differ
    /// ([`Env::legal_actions`](crate::rl::env::Env::legal_actions)); `None`: all of them.
    pub legal_actions: Option<Vec<usize>>,
}

impl EnvInfo {
    /// What an agent keeps of its environment to rebuild itself: the spaces, no id.
    pub fn spaces(
        observation_space: &crate::rl::env::ObservationSpace,
        n_actions: usize,
        max_abs_reward: Option<f64>,
    ) -> Self {
        Self {
            id: String::new(),
            observation_space: observation_space.clone(),
            n_actions,
            max_abs_reward,
            image: None,
            legal_actions: None,
        }
    }

    /// The same, with observations that are images of `image` (rows, columns, channels).
    pub fn with_image(self, image: Option<(usize, usize, usize)>) -> Self {
        Self { image, ..self }
    }

    /// How many actions `state` allows (they are `0..legal_in(state)`).
    pub fn legal_in(&self, state: usize) -> usize {
        self.legal_actions
            .as_ref()
            .and_then(|k| k.get(state).copied())
            .unwrap_or(self.n_actions)
    }

    pub fn of(env: &dyn crate::rl::env::Env) -> Self {
        let max_abs_reward = env.tabular().map(|m| {
            (0..m.n_states())
                .flat_map(|s| (0..m.n_actions()).map(move |a| (s, a)))
                .flat_map(|(s, a)| m.outcomes(s, a).iter().map(|t| t.reward.abs()))
                .fold(0.0, f64::max)
        });
        Self {
            id: env.id().to_string(),
            observation_space: env.observation_space(),
            n_actions: env.n_actions(),
            max_abs_reward: max_abs_reward.or(Some(1.0)),
            image: env.image_shape(),
            legal_actions: env.legal_actions().map(<[usize]>::to_vec),
        }
    }
}
