//! Which tabular agent it is: the target its update uses.

/// Which target the update uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rule {
    /// Off-policy: the best next action's value.
    QLearning,
    /// On-policy: the value of the next action actually taken.
    Sarsa,
    /// The next state's value under the ε-greedy policy: SARSA's target without the
    /// variance of sampling a'.
    ExpectedSarsa,
    /// Two tables, each updated toward the other's value of its own best next action, so
    /// that one noisy maximum does not bias both the choice and its value.
    DoubleQ,
}

impl Rule {
    pub fn kind(self) -> &'static str {
        match self {
            Rule::QLearning => "q-learning",
            Rule::Sarsa => "sarsa",
            Rule::ExpectedSarsa => "expected-sarsa",
            Rule::DoubleQ => "double-q-learning",
        }
    }
}
