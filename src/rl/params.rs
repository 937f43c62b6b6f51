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
            accepted: names.join(", "),
        }
    })
}

/// ` (did you mean `X`?)` for the nearest candidate within a small edit distance, else "".
pub fn did_you_mean(word: &str, candidates: &[&str]) -> String {
    let word_l = word.to_ascii_lowercase();
    candidates
        .iter()
        .map(|c| (edit_distance(&word_l, &c.to_ascii_lowercase()), *c))
        .filter(|(d, c)| *d <= (c.len() / 3).max(2))
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| format!(" (did you mean `{c}`?)"))
        .unwrap_or_default()
}

/// Levenshtein distance.
pub fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            let cost = usize::from(ca != *cb);
            cur[j + 1] = (prev[j] + cost).min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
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
