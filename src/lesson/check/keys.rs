//! The keys of a lesson file: every unknown key reported at once (serde stops at the
//! first), toml's messages put in a teacher's words, and a file with given keys removed.

use super::super::Problem;
use super::super::locate::{FieldPath, Seg};
use super::super::model::{
    AgentSetup, Challenge, ChoiceOption, Claim, ComparePreset, Editable, Goal, Lesson, Page, PlannerSetup,
    PolicyPart, Setup,
};
use crate::rl::params;
use serde::de::DeserializeOwned;
use toml::de::{DeTable, DeValue};

/// The keys each table of a lesson file accepts, in the model's order; `None` for
/// free-form tables (env_args, settings). Which table holds which part of the model is
/// written here; the keys themselves come from the model.
fn allowed_keys(path: &[Seg]) -> Option<Vec<String>> {
    let keys: Vec<&str> = path
        .iter()
        .filter_map(|s| match s {
            Seg::Key(k) => Some(k.as_str()),
            Seg::Index(_) => None,
        })
        .collect();
    Some(match keys.as_slice() {
        [] => fields_of::<Lesson>(None),
        ["setup"] | ["page", "setup"] => fields_of::<Setup>(None),
        [.., "agent"] => fields_of::<AgentSetup>(None),
        [.., "planner"] => fields_of::<PlannerSetup>(None),
        [.., "editable"] => fields_of::<Editable>(None),
        ["page"] => fields_of::<Page>(None),
        ["page", "claim"] => fields_of::<Claim>(None),
        ["page", "compare"] => fields_of::<ComparePreset>(None),
        ["challenge"] => fields_of::<Challenge>(None),
        ["challenge", "goal"] => goal_keys(),
        ["challenge", "goal", "parts"] => fields_of::<PolicyPart>(None),
        ["challenge", "goal", "options"] => fields_of::<ChoiceOption>(None),
        _ => return None,
    })
}

/// A key no lesson has, to make serde list the ones it accepts.
const PROBE: &str = "\u{1}";

/// The fields a model type accepts, as serde lists them when it refuses a stranger (the
/// model is `deny_unknown_fields` throughout), so the lists cannot drift from the model.
/// `tag` is an internally tagged enum's tag and the variant to ask about.
fn fields_of<T: DeserializeOwned>(tag: Option<(&str, &str)>) -> Vec<String> {
    let mut probe = toml::Table::new();
    if let Some((key, variant)) = tag {
        probe.insert(key.to_string(), variant.into());
    }
    probe.insert(PROBE.to_string(), 0.into());
    let refusal = T::deserialize(toml::Value::Table(probe))
        .err()
        .map(|e| e.message().to_string())
        .unwrap_or_default();
    // "unknown field `\u{1}`, expected one of `a`, `b`" (or "unknown variant ...").
    refusal
        .split('`')
        .skip(1)
        .step_by(2)
        .filter(|name| *name != PROBE)
        .map(str::to_string)
        .collect()
}

/// A goal's keys: its tag `kind`, then every field of every kind of goal.
fn goal_keys() -> Vec<String> {
    let mut keys = vec![GOAL_TAG.to_string()];
    for kind in fields_of::<Goal>(Some((GOAL_TAG, PROBE))) {
        for key in fields_of::<Goal>(Some((GOAL_TAG, &kind))) {
            if !keys.contains(&key) {
                keys.push(key);
            }
        }
    }
    keys
}

/// The tag of [`Goal`] (`#[serde(tag = "kind")]`).
const GOAL_TAG: &str = "kind";

/// Every key the lesson format does not know, each with the nearest known key, so that a
/// file with several typos gets them all reported at once (serde stops at the first).
pub fn unknown_keys(text: &str) -> Vec<Problem> {
    let Ok(root) = DeTable::parse(text) else {
        return Vec::new();
    };
    let mut problems = Vec::new();
    walk(root.get_ref(), &FieldPath::root(), &mut problems);
    problems
}

fn walk(table: &DeTable<'_>, path: &FieldPath, problems: &mut Vec<Problem>) {
    let Some(allowed) = allowed_keys(&path.0) else {
        return;
    };
    let allowed: Vec<&str> = allowed.iter().map(String::as_str).collect();
    for (key, value) in table.iter() {
        let key = key.get_ref().as_ref();
        let here = path.key(key);
        if !allowed.contains(&key) {
            problems.push(Problem::new(
                here,
                format!(
                    "unknown key `{key}`{}; accepted here: {}",
                    params::did_you_mean(key, &allowed),
                    allowed.join(", ")
                ),
            ));
            continue;
        }
        match value.get_ref() {
            DeValue::Table(t) => walk(t, &here, problems),
            DeValue::Array(items) => {
                for (i, item) in items.iter().enumerate() {
                    if let DeValue::Table(t) = item.get_ref() {
                        walk(t, &here.index(i), problems);
                    }
                }
            }
            _ => {}
        }
    }
}

/// toml's own error messages, with the nearest accepted word suggested for an unknown
/// variant (`evalute` → `evaluate`).
pub fn explain_toml_error(message: &str) -> String {
    let mut message = message.trim().trim_end_matches('.').to_string();
    // serde names Rust types; a teacher reads words.
    for (rust, words) in [
        ("expected u32", "expected a whole number ≥ 0"),
        ("expected u64", "expected a whole number ≥ 0"),
        ("expected usize", "expected a whole number ≥ 0"),
        ("expected f64", "expected a number"),
        ("expected a sequence", "expected a list [...]"),
        ("expected a map", "expected a table"),
    ] {
        message = message.replace(rust, words);
    }
    let quoted: Vec<&str> = message.split('`').skip(1).step_by(2).collect();
    if message.starts_with("unknown variant") && quoted.len() > 1 {
        let suggestion = params::did_you_mean(quoted[0], &quoted[1..]);
        if !suggestion.is_empty() {
            return format!("{message}{suggestion}");
        }
    }
    // The TOML parser's words for a line it cannot read; what usually causes it.
    if message.starts_with("unexpected key or value") {
        message.push_str(
            ": the line is not TOML — a `key = value` per line, text in \"quotes\" (\"\"\"three\"\"\" for several lines), a closing quote or bracket for each opened one",
        );
    }
    message
}

/// A TOML value of the type serde expected, from its refusal ("invalid type: string
/// \"x\", expected f64"), to stand in for a wrong value so that checking can go on.
/// `None` when the expected type is not a plain one.
pub fn stand_in(refusal: &str) -> Option<&'static str> {
    let expected = refusal.split("expected ").last()?.trim();
    Some(match expected {
        "f64" | "f32" | "a number" => "0.0",
        "u8" | "u16" | "u32" | "u64" | "usize" | "i64" | "an integer" => "0",
        "a string" => "\"\"",
        "a boolean" => "false",
        "a sequence" => "[]",
        _ => return None,
    })
}

/// The file's text with the keys at `paths` removed (re-serialized), or `None` if it does
/// not parse as TOML at all.
pub fn without_keys<'a>(text: &str, paths: impl Iterator<Item = &'a FieldPath>) -> Option<String> {
    let mut root = toml::Value::Table(toml::from_str(text).ok()?);
    for path in paths {
        let Some((Seg::Key(last), parents)) = path.0.split_last() else {
            continue;
        };
        let mut cursor = Some(&mut root);
        for seg in parents {
            cursor = match (cursor, seg) {
                (Some(toml::Value::Table(t)), Seg::Key(k)) => t.get_mut(k),
                (Some(toml::Value::Array(items)), Seg::Index(i)) => items.get_mut(*i),
                _ => None,
            };
        }
        if let Some(toml::Value::Table(t)) = cursor {
            t.remove(last);
        }
    }
    toml::to_string(&root).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_keys_are_the_models() {
        assert_eq!(
            fields_of::<Setup>(None),
            ["env", "env_args", "agent", "planner", "editable", "seed"]
        );
        assert_eq!(fields_of::<Lesson>(None)[5], "page");
        assert_eq!(
            goal_keys(),
            [
                "kind",
                "metric",
                "threshold",
                "eval_episodes",
                "max_train_episodes",
                "seeds",
                "required",
                "answer",
                "tolerance",
                "parts",
                "term",
                "count",
                "options"
            ]
        );
    }

    use super::super::super::model::*;

    /// A setup with every optional field set.
    fn full_setup() -> Setup {
        Setup {
            env: "GridWorld-4x3".into(),
            env_args: [("noise".to_string(), toml::Value::Float(0.1))].into(),
            agent: Some(AgentSetup {
                kind: "q-learning".into(),
                settings: [("alpha".to_string(), toml::Value::Float(0.5))].into(),
                load: None,
            }),
            planner: Some(PlannerSetup {
                method: "policy-evaluation".into(),
                gamma: 0.9,
                theta: Some(1e-6),
                policy: Some("uniform".into()),
            }),
            editable: vec![Editable {
                name: "alpha".into(),
                min: Some(0.1),
                max: Some(0.9),
            }],
            seed: 3,
        }
    }

    /// One goal of each kind, with every optional field set.
    fn every_goal() -> Vec<Goal> {
        vec![
            Goal::Evaluate {
                metric: "mean_return".into(),
                threshold: 1.0,
                eval_episodes: Some(10),
                max_train_episodes: Some(10),
                seeds: Some(3),
                required: Some(2),
            },
            Goal::Fix {
                metric: "mean_return".into(),
                threshold: 1.0,
                eval_episodes: Some(10),
                max_train_episodes: 10,
                seeds: 3,
                required: Some(2),
            },
            Goal::Predict {
                term: "Q(s,a)'".into(),
                count: Some(2),
                tolerance: 0.01,
            },
            Goal::Choose {
                options: vec![ChoiceOption {
                    text: "t".into(),
                    correct: true,
                    why: "w".into(),
                }],
            },
            Goal::Answer {
                answer: 0.6,
                tolerance: 0.01,
            },
            Goal::Policy {
                parts: vec![PolicyPart {
                    description: "d".into(),
                    state: 1,
                    action: 2,
                }],
            },
        ]
    }

    /// A lesson with every optional field set, its challenges aiming at `goal`.
    fn full_lesson(setup: &Setup, goal: Goal) -> Lesson {
        Lesson {
            id: "full".into(),
            title: "t".into(),
            summary: "s".into(),
            order: 1,
            version: Some("1".into()),
            content_hash: String::new(),
            setup: setup.clone(),
            pages: vec![Page {
                title: "p".into(),
                text: "t".into(),
                setup: Some(setup.clone()),
                claims: vec![Claim {
                    says: "s".into(),
                    set: [("alpha".to_string(), toml::Value::Float(0.5))].into(),
                    planner: setup.planner.clone(),
                    agent: Some("q-learning".into()),
                    seed: Some(1),
                    seeds: Some(2),
                    at_least: Some(1),
                    episodes: Some(3),
                    steps: Some(4),
                    sweeps: Some(5),
                    measure: "sweeps".into(),
                    eval_episodes: Some(6),
                    min: Some(0.0),
                    max: Some(1.0),
                    equals: Some(0.5),
                    tolerance: Some(0.1),
                    across: Some("alpha".into()),
                    arm: Some("a".into()),
                    statistic: Some("solved".into()),
                    versus: Some("b".into()),
                    slow: true,
                }],
                compare: Some(ComparePreset {
                    vary: Some("alpha".into()),
                    values: vec![toml::Value::Float(0.1), toml::Value::Float(0.5)],
                    agents: vec!["q-learning".into(), "sarsa".into()],
                    seeds: Some(3),
                    first_seed: Some(4),
                    episodes: Some(5),
                    steps: Some(6),
                }),
            }],
            challenges: vec![
                Challenge {
                    description: "d".into(),
                    goal,
                    hints: vec!["h".into()],
                    solution: "s".into(),
                };
                2
            ],
        }
    }

    /// The key table that finds every typo must know every field of the model: a lesson
    /// with every optional field set, written out, has no unknown keys.
    #[test]
    fn the_key_table_matches_the_model() {
        let setup = full_setup();
        for goal in every_goal() {
            let lesson = full_lesson(&setup, goal);
            let text = toml::to_string(&lesson).unwrap();
            assert_eq!(super::unknown_keys(&text), Vec::new(), "{text}");
            assert_eq!(toml::from_str::<Lesson>(&text).unwrap(), lesson);
        }
    }
}
