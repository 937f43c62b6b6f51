//! The `K=V` arguments an environment is made with: what one argument is ([`EnvArg`]) and
//! the checked arguments of one make call ([`Args`]), which every environment's
//! constructor reads. The table of registrations ([`super::registry`]) builds on this;
//! nothing here knows any environment.

use crate::rl::env::{Env, EnvError, SuccessRule, TimeLimit};
use crate::rl::params::did_you_mean;
use std::borrow::Cow;
use std::ops::RangeBounds;

/// An argument an environment accepts as `K=V`.
#[derive(Clone, Debug, PartialEq)]
pub struct EnvArg {
    pub name: &'static str,
    /// The accepted values and what they do, as `env list` shows it.
    pub meaning: &'static str,
    /// The value when the argument is not given, as it would be written.
    pub default: Cow<'static, str>,
}

impl EnvArg {
    pub const fn new(name: &'static str, meaning: &'static str, default: &'static str) -> Self {
        Self {
            name,
            meaning,
            default: Cow::Borrowed(default),
        }
    }
}

const MAX_STEPS_ARG: &str = "max_episode_steps";

/// Every accepted argument in `env list` order: the environment's own, then
/// `max_episode_steps` with the registered limit as its default.
pub(super) fn accepted(own_args: &[EnvArg], max_episode_steps: Option<usize>) -> Vec<EnvArg> {
    let limit = EnvArg {
        name: MAX_STEPS_ARG,
        meaning: "a whole number >= 1, or `none`: cut episodes off after this many steps",
        default: match max_episode_steps {
            Some(n) => Cow::Owned(n.to_string()),
            None => Cow::Borrowed("none"),
        },
    };
    own_args.iter().cloned().chain([limit]).collect()
}

/// What a registration says of an environment besides its arguments: what [`Args`] needs
/// to name it and to hand it out in its time limit.
#[derive(Clone, Copy, Debug)]
pub(super) struct Registration {
    pub id: &'static str,
    /// The time limit (`None`: unlimited), unless `max_episode_steps=` overrides it.
    pub max_episode_steps: Option<usize>,
    pub reward_threshold: Option<f64>,
    pub success: SuccessRule,
}

/// The `K=V` arguments of one `make` call, checked against the registration's accepted
/// names; an argument not given reads as its registered default.
pub struct Args<'a> {
    registration: Registration,
    accepted: Vec<EnvArg>,
    pairs: &'a [(String, String)],
}

impl<'a> Args<'a> {
    /// Checks `pairs` against the environment's own arguments and `max_episode_steps`:
    /// each name known, each given once.
    pub(super) fn new(
        registration: Registration,
        own_args: &[EnvArg],
        pairs: &'a [(String, String)],
    ) -> Result<Self, EnvError> {
        let accepted = accepted(own_args, registration.max_episode_steps);
        let names: Vec<&str> = accepted.iter().map(|a| a.name).collect();
        for (i, (key, value)) in pairs.iter().enumerate() {
            if !names.contains(&key.as_str()) {
                return Err(EnvError::UnknownArg {
                    env: registration.id.to_string(),
                    key: key.clone(),
                    suggestion: did_you_mean(key, &names),
                    accepted: names.join(", "),
                });
            }
            if pairs[..i].iter().any(|(k, _)| k == key) {
                return Err(EnvError::BadArg {
                    key: key.clone(),
                    value: value.clone(),
                    expected: "each argument given once".into(),
                });
            }
        }
        Ok(Self {
            registration,
            accepted,
            pairs,
        })
    }

    /// The id of the entry being made.
    pub fn id(&self) -> &'static str {
        self.registration.id
    }

    /// The value given on the command line, if any.
    pub fn given(&self, key: &str) -> Option<&'a str> {
        self.pairs.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
    }

    /// The value given, or else the registered default. Panics on a name the entry does
    /// not register: that is a bug in its constructor.
    pub fn text(&self, key: &str) -> &str {
        self.given(key).unwrap_or_else(|| {
            let arg = self.accepted.iter().find(|a| a.name == key);
            arg.unwrap_or_else(|| panic!("{} registers no argument {key}", self.registration.id))
                .default
                .as_ref()
        })
    }

    fn bad(key: &str, value: &str, expected: &str) -> EnvError {
        EnvError::BadArg {
            key: key.to_string(),
            value: value.to_string(),
            expected: expected.to_string(),
        }
    }

    /// `true` or `false`, in any case.
    pub fn bool(&self, key: &str) -> Result<bool, EnvError> {
        match self.text(key) {
            v if v.eq_ignore_ascii_case("true") => Ok(true),
            v if v.eq_ignore_ascii_case("false") => Ok(false),
            v => Err(Self::bad(key, v, "true or false")),
        }
    }

    /// A finite number in `range`; `expected` says which in the error.
    pub fn float(&self, key: &str, range: impl RangeBounds<f64>, expected: &str) -> Result<f64, EnvError> {
        let v = self.text(key);
        match v.parse::<f64>() {
            Ok(x) if x.is_finite() && range.contains(&x) => Ok(x),
            _ => Err(Self::bad(key, v, expected)),
        }
    }

    /// The time limit: the registered one, or the `max_episode_steps` given.
    pub fn max_episode_steps(&self) -> Result<Option<usize>, EnvError> {
        match self.given(MAX_STEPS_ARG) {
            None => Ok(self.registration.max_episode_steps),
            Some(v) if v.eq_ignore_ascii_case("none") => Ok(None),
            Some(v) => match v.parse::<usize>() {
                Ok(n) if n >= 1 => Ok(Some(n)),
                _ => Err(Self::bad(MAX_STEPS_ARG, v, "a whole number >= 1, or `none`")),
            },
        }
    }

    /// The environment as the registry hands it out: in its time limit, with the
    /// registration's reward threshold and success rule.
    pub fn limited<E: Env + Clone + 'static>(&self, env: E) -> Result<Box<dyn Env>, EnvError> {
        let limited = TimeLimit::new(env, self.max_episode_steps()?)
            .registered(self.registration.reward_threshold, self.registration.success);
        Ok(Box::new(limited))
    }
}
