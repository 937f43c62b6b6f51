//! Hyperparameter specifications: every agent lists its hyperparameters with a doc line,
//! a default, the accepted range and whether a live edit is safe. The command line
//! (`--set K=V`), the tutor's panel and lesson files all go through [`ParamSpec::parse`].

use std::fmt;

/// The kind of value a hyperparameter takes, with its accepted range.
#[derive(Clone, Debug, PartialEq)]
pub enum ParamKind {
    /// A real number in `[min, max]`. `log_scale` makes the tutor's ←/→ nudge multiplicative.
    Float {
        min: f64,
        max: f64,
        log_scale: bool,
    },
    /// A whole number in `[min, max]`.
    Int {
        min: i64,
        max: i64,
    },
    Bool,
    /// One of a fixed set of words.
    Choice(&'static [&'static str]),
    /// A comma-separated list of whole numbers, each in `[min, max]` (e.g. `hidden=64,64`).
    IntList {
        min: i64,
        max: i64,
        min_len: usize,
        max_len: usize,
    },
    /// A comma-separated list of real numbers (e.g. bucket bounds).
    FloatList {
        min_len: usize,
        max_len: usize,
    },
}

/// A hyperparameter's value.
#[derive(Clone, Debug, PartialEq)]
pub enum ParamValue {
    Float(f64),
    Int(i64),
    Bool(bool),
    Choice(String),
    IntList(Vec<i64>),
    FloatList(Vec<f64>),
}

impl ParamValue {
    /// The value as a number, for floats, ints and bools; `None` otherwise.
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            ParamValue::Float(x) => Some(*x),
            ParamValue::Int(i) => Some(*i as f64),
            ParamValue::Bool(b) => Some(f64::from(u8::from(*b))),
            _ => None,
        }
    }

    pub fn to_json(&self) -> serde_json::Value {
        match self {
            ParamValue::Float(x) => serde_json::json!(x),
            ParamValue::Int(i) => serde_json::json!(i),
            ParamValue::Bool(b) => serde_json::json!(b),
            ParamValue::Choice(s) => serde_json::json!(s),
            ParamValue::IntList(v) => serde_json::json!(v),
            ParamValue::FloatList(v) => serde_json::json!(v),
        }
    }
}

impl fmt::Display for ParamValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let join = |items: Vec<String>| items.join(",");
        match self {
            ParamValue::Float(x) => write!(f, "{x}"),
            ParamValue::Int(i) => write!(f, "{i}"),
            ParamValue::Bool(b) => write!(f, "{b}"),
            ParamValue::Choice(s) => write!(f, "{s}"),
            ParamValue::IntList(v) => write!(f, "{}", join(v.iter().map(|x| x.to_string()).collect())),
            ParamValue::FloatList(v) => write!(f, "{}", join(v.iter().map(|x| x.to_string()).collect())),
        }
    }
}

/// One hyperparameter of an agent.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamSpec {
    /// snake_case, shared across agents where the meaning is the same (`alpha`, `gamma`).
    pub name: &'static str,
    /// One line: what it does.
    pub doc: &'static str,
    pub kind: ParamKind,
    pub default: ParamValue,
    /// Whether changing it while the agent trains is safe (otherwise the agent restarts).
    pub live: bool,
}

/// A hyperparameter that could not be set; the message names the value and what is accepted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ParamError {
    #[error(
        "unknown hyperparameter `{name}`{suggestion} for agent `{agent}`; its hyperparameters are: {accepted}"
    )]
    Unknown {
        agent: String,
        name: String,
        suggestion: String,
        accepted: String,
    },
    #[error("{name} must be {expected}, got `{value}`")]
    Invalid {
        name: String,
        value: String,
        expected: String,
    },
}

impl ParamSpec {
    /// What values are accepted, in words ("in [0, 1]", "one of: linear, exponential").
    pub fn accepted(&self) -> String {
        match &self.kind {
            ParamKind::Float { min, max, .. } => format!("a number in [{min}, {max}]"),
            ParamKind::Int { min, max } => format!("a whole number in [{min}, {max}]"),
            ParamKind::Bool => "true or false".to_string(),
            ParamKind::Choice(words) => format!("one of: {}", words.join(", ")),
            ParamKind::IntList {
                min,
                max,
                min_len,
                max_len,
            } => format!("{min_len} to {max_len} comma-separated whole numbers, each in [{min}, {max}]"),
            ParamKind::FloatList { min_len, max_len } => {
                format!("{min_len} to {max_len} comma-separated numbers")
            }
        }
    }

    /// Parses and validates a value as written on the command line or in the panel.
    pub fn parse(&self, text: &str) -> Result<ParamValue, ParamError> {
        let invalid = || ParamError::Invalid {
            name: self.name.to_string(),
            value: text.to_string(),
            expected: self.accepted(),
        };
        let text = text.trim();
        match &self.kind {
            ParamKind::Float { min, max, .. } => {
                let x: f64 = text.parse().map_err(|_| invalid())?;
                if x.is_finite() && x >= *min && x <= *max {
                    Ok(ParamValue::Float(x))
                } else {
                    Err(invalid())
                }
            }
            ParamKind::Int { min, max } => {
                let i: i64 = text.parse().map_err(|_| invalid())?;
                if i >= *min && i <= *max {
                    Ok(ParamValue::Int(i))
                } else {
                    Err(invalid())
                }
            }
            ParamKind::Bool => match text.to_ascii_lowercase().as_str() {
                "true" | "yes" | "on" | "1" => Ok(ParamValue::Bool(true)),
                "false" | "no" | "off" | "0" => Ok(ParamValue::Bool(false)),
                _ => Err(invalid()),
            },
            ParamKind::Choice(words) => words
                .iter()
                .find(|w| w.eq_ignore_ascii_case(text))
                .map(|w| ParamValue::Choice(w.to_string()))
                .ok_or_else(invalid),
            ParamKind::IntList {
                min,
                max,
                min_len,
                max_len,
            } => {
                let items: Result<Vec<i64>, _> = text.split(',').map(|s| s.trim().parse::<i64>()).collect();
                let items = items.map_err(|_| invalid())?;
                if items.len() < *min_len
                    || items.len() > *max_len
                    || items.iter().any(|i| i < min || i > max)
                {
                    return Err(invalid());
                }
                Ok(ParamValue::IntList(items))
            }
            ParamKind::FloatList { min_len, max_len } => {
                let items: Result<Vec<f64>, _> = text.split(',').map(|s| s.trim().parse::<f64>()).collect();
                let items = items.map_err(|_| invalid())?;
                if items.len() < *min_len || items.len() > *max_len || items.iter().any(|x| !x.is_finite()) {
                    return Err(invalid());
                }
                Ok(ParamValue::FloatList(items))
            }
        }
    }
}

/// Finds a spec by name, or says which names exist and which one was probably meant.
pub fn find<'a>(agent: &str, specs: &'a [ParamSpec], name: &str) -> Result<&'a ParamSpec, ParamError> {
    specs.iter().find(|s| s.name == name).ok_or_else(|| {
        let names: Vec<&str> = specs.iter().map(|s| s.name).collect();
        ParamError::Unknown {
            agent: agent.to_string(),
            name: name.to_string(),
            suggestion: did_you_mean(name, &names),
            accepted: if names.is_empty() {
                // "its hyperparameters are: " followed by nothing reads as a cut message.
                format!("none (`{agent}` takes no hyperparameters)")
            } else {
                names.join(", ")
            },
        }
    })
}

/// ` (did you mean `X`?)` for the nearest candidate within a small edit distance, else "".
pub fn did_you_mean(word: &str, candidates: &[&str]) -> String {
    let word_l = word.to_ascii_lowercase();
    candidates
        .iter()
        .map(|c| (strsim::levenshtein(&word_l, &c.to_ascii_lowercase()), *c))
        .filter(|(d, c)| *d <= (c.len() / 3).max(2))
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| format!(" (did you mean `{c}`?)"))
        .unwrap_or_default()
}

/// `[min, max]`, nudged additively in the tutor's panel.
pub fn float(min: f64, max: f64) -> ParamKind {
    ParamKind::Float {
        min,
        max,
        log_scale: false,
    }
}

/// `[min, max]`, nudged multiplicatively (learning rates and other scales).
pub fn log_float(min: f64, max: f64) -> ParamKind {
    ParamKind::Float {
        min,
        max,
        log_scale: true,
    }
}

pub fn int(min: i64, max: i64) -> ParamKind {
    ParamKind::Int { min, max }
}

/// Hidden layer sizes of a network: 1 to 8 layers of 1 to 4096 units.
pub fn hidden_sizes() -> ParamKind {
    ParamKind::IntList {
        min: 1,
        max: 4096,
        min_len: 1,
        max_len: 8,
    }
}

/// A hyperparameter's Rust type, seen as a [`ParamValue`].
pub trait ParamType: Sized {
    fn to_param(&self) -> ParamValue;
    /// `None` when `value` is of another kind than this type holds.
    fn from_param(value: &ParamValue) -> Option<Self>;
}

impl ParamType for f64 {
    fn to_param(&self) -> ParamValue {
        ParamValue::Float(*self)
    }
    fn from_param(value: &ParamValue) -> Option<Self> {
        match value {
            ParamValue::Float(x) => Some(*x),
            _ => None,
        }
    }
}

impl ParamType for bool {
    fn to_param(&self) -> ParamValue {
        ParamValue::Bool(*self)
    }
    fn from_param(value: &ParamValue) -> Option<Self> {
        match value {
            ParamValue::Bool(b) => Some(*b),
            _ => None,
        }
    }
}

impl ParamType for Vec<f64> {
    fn to_param(&self) -> ParamValue {
        ParamValue::FloatList(self.clone())
    }
    fn from_param(value: &ParamValue) -> Option<Self> {
        match value {
            ParamValue::FloatList(v) => Some(v.clone()),
            _ => None,
        }
    }
}

/// Whole-number types; the spec's range keeps values within them.
macro_rules! int_param_type {
    ($($t:ty),*) => {$(
        impl ParamType for $t {
            fn to_param(&self) -> ParamValue {
                ParamValue::Int(*self as i64)
            }
            fn from_param(value: &ParamValue) -> Option<Self> {
                match value {
                    ParamValue::Int(i) => Some(*i as $t),
                    _ => None,
                }
            }
        }
        impl ParamType for Vec<$t> {
            fn to_param(&self) -> ParamValue {
                ParamValue::IntList(self.iter().map(|&x| x as i64).collect())
            }
            fn from_param(value: &ParamValue) -> Option<Self> {
                match value {
                    ParamValue::IntList(v) => Some(v.iter().map(|&x| x as $t).collect()),
                    _ => None,
                }
            }
        }
    )*};
}
int_param_type!(i64, u64, usize);

/// A [`ParamType`] for an enum of named choices with `name()` and `from_name()`.
macro_rules! choice_param_type {
    ($t:ty) => {
        impl $crate::rl::params::ParamType for $t {
            fn to_param(&self) -> $crate::rl::params::ParamValue {
                $crate::rl::params::ParamValue::Choice(self.name().to_string())
            }
            fn from_param(value: &$crate::rl::params::ParamValue) -> Option<Self> {
                match value {
                    $crate::rl::params::ParamValue::Choice(name) => Self::from_name(name),
                    _ => None,
                }
            }
        }
    };
}
pub(crate) use choice_param_type;

/// An enum of named choices (a hyperparameter of kind `Choice`), each variant with its name
/// and any older names it also accepts: `NAMES` (the names, in order), `from_name` (any
/// case), `name`, `Display` and its [`ParamType`].
macro_rules! named_choices {
    (
        $(#[$meta:meta])*
        $vis:vis enum $name:ident {
            $( $(#[$vmeta:meta])* $variant:ident = $text:literal $(| $alias:literal)* ),+ $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        $vis enum $name {
            $( $(#[$vmeta])* $variant ),+
        }

        impl $name {
            pub const NAMES: &'static [&'static str] = &[$($text),+];

            pub fn from_name(name: &str) -> Option<Self> {
                match name.to_ascii_lowercase().as_str() {
                    $( $text $(| $alias)* => Some(Self::$variant), )+
                    _ => None,
                }
            }

            pub fn name(self) -> &'static str {
                match self {
                    $( Self::$variant => $text, )+
                }
            }
        }

        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }

        $crate::rl::params::choice_param_type!($name);
    };
}
pub(crate) use named_choices;

/// A set of hyperparameters, declared once by [`hyperparams!`].
pub trait Hyperparams {
    /// Every hyperparameter's spec, in the declared order, with `self`'s values as defaults.
    fn specs(&self) -> Vec<ParamSpec>;
    /// Every hyperparameter's value, in the declared order.
    fn values(&self) -> Vec<(&'static str, ParamValue)>;
    /// Stores a value parsed by the spec named `name`.
    fn assign(&mut self, name: &str, value: &ParamValue);
}

/// Declares an agent's hyperparameters, one line each:
/// `name: Type = default, kind, live?, "doc";` where `live` is `true` when a change may
/// take effect while the agent trains and `false` when it needs the agent rebuilt.
/// It generates the struct, a constructor of the defaults (whose expressions may read the
/// environment, named in the header), and [`Hyperparams`]: the specs `--set help`, the
/// tutor's panel and lesson files read, the values a save file keeps, and the setter.
/// Kind expressions may read the defaults through the name given after `specs`.
/// Exported (as `rltutor::hyperparams!`) so that an agent written outside the crate — a
/// test's toy agent — declares its hyperparameters the same way. A macro because it
/// declares a struct's fields, which no generic can.
#[macro_export]
macro_rules! hyperparams {
    (
        $(#[$meta:meta])*
        pub struct $name:ident;
        defaults: fn $ctor:ident($env:ident);
        specs: $d:ident;
        $( $field:ident: $ty:ty = $default:expr, $kind:expr, $live:expr, $doc:literal; )*
    ) => {
        $(#[$meta])*
        #[derive(Clone, Debug, PartialEq)]
        pub struct $name {
            $( #[doc = $doc] pub $field: $ty, )*
        }

        impl $name {
            /// The defaults for an environment.
            #[allow(unused_variables)]
            pub fn $ctor($env: &$crate::rl::agents::EnvInfo) -> Self {
                Self { $( $field: $default, )* }
            }
        }

        impl $crate::rl::params::Hyperparams for $name {
            fn specs(&self) -> Vec<$crate::rl::params::ParamSpec> {
                let $d = self;
                vec![$(
                    $crate::rl::params::ParamSpec {
                        name: stringify!($field),
                        doc: $doc,
                        kind: $kind,
                        default: $crate::rl::params::ParamType::to_param(&$d.$field),
                        live: $live,
                    },
                )*]
            }

            fn values(&self) -> Vec<(&'static str, $crate::rl::params::ParamValue)> {
                vec![$( (stringify!($field), $crate::rl::params::ParamType::to_param(&self.$field)), )*]
            }

            fn assign(&mut self, name: &str, value: &$crate::rl::params::ParamValue) {
                match name {
                    $( stringify!($field) => {
                        self.$field = $crate::rl::params::ParamType::from_param(value).unwrap_or_else(|| {
                            panic!("hyperparameter `{name}` is declared with a kind its type cannot hold: {value:?}")
                        });
                    } )*
                    _ => panic!("`{name}` is not a hyperparameter of {}", stringify!($name)),
                }
            }
        }
    };
}
pub use crate::hyperparams;

/// Parses `text` for the hyperparameter `name` of `agent` (looked up in `specs`) and stores
/// it in `config`. Returns whether the change is live (`false`: the agent must be rebuilt).
pub fn set_in(
    agent: &str,
    config: &mut impl Hyperparams,
    specs: &[ParamSpec],
    name: &str,
    text: &str,
) -> Result<bool, ParamError> {
    let spec = find(agent, specs, name)?;
    let value = spec.parse(text)?;
    config.assign(spec.name, &value);
    Ok(spec.live)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gamma() -> ParamSpec {
        ParamSpec {
            name: "gamma",
            doc: "discount factor",
            kind: ParamKind::Float {
                min: 0.0,
                max: 1.0,
                log_scale: false,
            },
            default: ParamValue::Float(0.99),
            live: true,
        }
    }

    #[test]
    fn out_of_range_names_the_range() {
        let err = gamma().parse("1.5").unwrap_err();
        assert_eq!(err.to_string(), "gamma must be a number in [0, 1], got `1.5`");
        assert_eq!(gamma().parse("0.5"), Ok(ParamValue::Float(0.5)));
    }

    #[test]
    fn suggests_the_nearest_name() {
        assert_eq!(
            did_you_mean("gama", &["alpha", "gamma"]),
            " (did you mean `gamma`?)"
        );
        assert_eq!(did_you_mean("zzzzzz", &["alpha", "gamma"]), "");
    }
}
