//! The hyperparameter panel's rows: what the student may edit, the current values, the
//! accepted ranges (narrowed by the lesson), and how ←/→ nudges a value.

use super::format_number;
use crate::lesson::Editable;
use crate::rl::params::{ParamKind, ParamSpec, ParamValue};
use crate::train::snapshot::Snapshot;
use crate::train::solved::STOP_WHEN_SOLVED;

/// What a row edits.
#[derive(Clone, Debug, PartialEq)]
pub enum RowKind {
    /// An agent hyperparameter or a planner setting (gamma, theta).
    Param(ParamSpec),
    /// An environment argument (`env.NAME`): changing it rebuilds the environment.
    EnvArg,
}

/// One row of the panel.
#[derive(Clone, Debug, PartialEq)]
pub struct PanelRow {
    /// As the lesson names it: `alpha`, `gamma`, `env.is_slippery`.
    pub name: String,
    pub value: String,
    pub kind: RowKind,
    /// The lesson's narrower range, if it gives one.
    pub min: Option<f64>,
    pub max: Option<f64>,
}

impl PanelRow {
    /// Whether an edit applies while training continues (otherwise the agent or the
    /// environment is rebuilt).
    pub fn live(&self) -> bool {
        match &self.kind {
            RowKind::Param(spec) => spec.live,
            RowKind::EnvArg => false,
        }
    }

    pub fn doc(&self) -> String {
        match &self.kind {
            RowKind::Param(spec) => spec.doc.to_string(),
            RowKind::EnvArg => "an environment argument: changing it rebuilds the environment".to_string(),
        }
    }

    /// The accepted values in words, with the lesson's range where it narrows the spec's.
    pub fn accepted(&self) -> String {
        match (&self.kind, self.min, self.max) {
            (RowKind::Param(spec), _, _) if matches!(spec.kind, ParamKind::Bool) => {
                "true or false".to_string()
            }
            (RowKind::Param(spec), None, None) => spec.accepted(),
            (RowKind::Param(spec), lo, hi) => {
                let (smin, smax) = spec_range(spec).unwrap_or((f64::NEG_INFINITY, f64::INFINITY));
                format!(
                    "a number in [{}, {}] in this lesson",
                    lo.unwrap_or(smin),
                    hi.unwrap_or(smax)
                )
            }
            (RowKind::EnvArg, _, _) => "a value the environment accepts (`rltutor env list`)".to_string(),
        }
    }

    /// Validates a typed value; the error names the value and what is accepted.
    /// One rule for every refusal: the message names the value and the range in force (the
    /// lesson's where it narrows the spec's). An accepted value comes back as the tutor
    /// writes it (`+0.5` is `0.5`, `HUBER` is `huber`); a switch is `true` or `false`.
    pub fn validate(&self, text: &str) -> Result<String, String> {
        let text = text.trim();
        let refuse = || format!("{} must be {}, got `{text}`", self.name, self.accepted());
        match &self.kind {
            RowKind::Param(spec) => {
                if matches!(spec.kind, ParamKind::Bool) && text != "true" && text != "false" {
                    return Err(refuse());
                }
                let value = spec.parse(text).map_err(|_| refuse())?;
                if let Some(x) = value.as_f64() {
                    let out_low = self.min.is_some_and(|m| x < m);
                    let out_high = self.max.is_some_and(|m| x > m);
                    if out_low || out_high {
                        return Err(refuse());
                    }
                }
                Ok(value_text(&value))
            }
            RowKind::EnvArg => {
                if text.is_empty() {
                    Err(format!("{} needs a value", self.name))
                } else {
                    Ok(text.to_string())
                }
            }
        }
    }

    /// The value ←/→ moves to (`direction` −1 or +1), or `None` where nudging makes no
    /// sense (lists: type them).
    pub fn nudged(&self, direction: i32) -> Option<String> {
        let up = direction > 0;
        match &self.kind {
            RowKind::EnvArg => match self.value.as_str() {
                "true" => Some("false".to_string()),
                "false" => Some("true".to_string()),
                _ => None,
            },
            RowKind::Param(spec) => match &spec.kind {
                ParamKind::Float { min, max, log_scale } => {
                    let x: f64 = self.value.parse().ok()?;
                    let lo = self.min.unwrap_or(*min).max(*min);
                    let hi = self.max.unwrap_or(*max).min(*max);
                    let next = if *log_scale && x > 0.0 {
                        let factor = 10f64.powf(0.1);
                        if up { x * factor } else { x / factor }
                    } else {
                        let step = nice_step((hi - lo) / 50.0);
                        let snapped = (x / step).round() * step;
                        if up { snapped + step } else { snapped - step }
                    };
                    Some(format_number(next.clamp(lo, hi)))
                }
                ParamKind::Int { min, max } => {
                    let x: i64 = self.value.parse().ok()?;
                    let lo = self.min.map_or(*min, |m| m.ceil() as i64).max(*min);
                    let hi = self.max.map_or(*max, |m| m.floor() as i64).min(*max);
                    // Wide ranges (buffer sizes, update periods) double and halve.
                    let next = if hi - lo > 1000 {
                        if up { x.saturating_mul(2) } else { x / 2 }
                    } else if up {
                        x + 1
                    } else {
                        x - 1
                    };
                    Some(next.clamp(lo, hi).to_string())
                }
                ParamKind::Bool => Some(if self.value == "true" { "false" } else { "true" }.to_string()),
                ParamKind::Choice(words) => {
                    let i = words.iter().position(|w| *w == self.value).unwrap_or(0) as i32;
                    let n = words.len() as i32;
                    Some(words[((i + direction).rem_euclid(n)) as usize].to_string())
                }
                ParamKind::IntList { .. } | ParamKind::FloatList { .. } => None,
            },
        }
    }
}

fn spec_range(spec: &ParamSpec) -> Option<(f64, f64)> {
    match spec.kind {
        ParamKind::Float { min, max, .. } => Some((min, max)),
        ParamKind::Int { min, max } => Some((min as f64, max as f64)),
        _ => None,
    }
}

/// 1, 2 or 5 times a power of ten, at least `raw`.
fn nice_step(raw: f64) -> f64 {
    if !raw.is_finite() || raw <= 0.0 {
        return 0.01;
    }
    let power = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * power)
        .find(|s| *s >= raw * 0.999)
        .unwrap_or(10.0 * power)
}

/// The panel's rows for a snapshot, restricted to what the lesson lets the student edit
/// (everything the agent or planner has, when the lesson does not say).
pub fn rows(snapshot: &Snapshot, editable: &[Editable], env_args: &[(String, String)]) -> Vec<PanelRow> {
    let from_spec = |name: &str, min, max| {
        snapshot
            .params
            .iter()
            .find(|p| p.spec.name == name)
            .map(|p| PanelRow {
                name: name.to_string(),
                value: value_text(&p.value),
                kind: RowKind::Param(p.spec.clone()),
                min,
                max,
            })
    };
    if editable.is_empty() {
        return snapshot
            .params
            .iter()
            .filter_map(|p| from_spec(p.spec.name, None, None))
            .collect();
    }
    let mut rows: Vec<PanelRow> = editable
        .iter()
        .filter_map(|e| {
            if let Some(arg) = e.name.strip_prefix("env.") {
                let value = env_args
                    .iter()
                    .find(|(k, _)| k == arg)
                    .map(|(_, v)| v.clone())
                    .or_else(|| env_default(&snapshot.env_id, arg))
                    .unwrap_or_default();
                Some(PanelRow {
                    name: e.name.clone(),
                    value,
                    kind: RowKind::EnvArg,
                    min: e.min,
                    max: e.max,
                })
            } else {
                from_spec(&e.name, e.min, e.max)
            }
        })
        .collect();
    // The session's own switch is every lesson's, whatever it lists for the agent.
    if !editable.iter().any(|e| e.name == STOP_WHEN_SOLVED)
        && let Some(row) = from_spec(STOP_WHEN_SOLVED, None, None)
    {
        rows.push(row);
    }
    rows
}

fn env_default(env_id: &str, arg: &str) -> Option<String> {
    crate::rl::envs::entries()
        .iter()
        .find(|e| e.id.eq_ignore_ascii_case(env_id))
        .and_then(|e| e.args().into_iter().find(|a| a.name == arg))
        .map(|a| a.default.into_owned())
}

fn value_text(value: &ParamValue) -> String {
    match value {
        ParamValue::Float(x) => format_number(*x),
        other => other.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_range_rule_and_the_parsed_value() {
        let row = alpha_row("0.1", Some(0.01), None, false);
        for bad in ["-5", "nan", "0", "2"] {
            let why = row.validate(bad).unwrap_err();
            assert!(
                why.contains("[0.01, 1] in this lesson") && why.contains(&format!("`{bad}`")),
                "{why}"
            );
        }
        assert_eq!(row.validate("+0.5"), Ok("0.5".to_string()));
        let switch = PanelRow {
            name: "double".into(),
            value: "false".into(),
            kind: RowKind::Param(ParamSpec {
                name: "double",
                doc: "a switch",
                kind: ParamKind::Bool,
                default: ParamValue::Bool(false),
                live: false,
            }),
            min: None,
            max: None,
        };
        assert_eq!(switch.validate("true"), Ok("true".to_string()));
        for bad in ["yes", "1", "TRUE"] {
            let why = switch.validate(bad).unwrap_err();
            assert!(why.contains("true or false"), "{why}");
        }
    }

    fn alpha_row(value: &str, min: Option<f64>, max: Option<f64>, log_scale: bool) -> PanelRow {
        PanelRow {
            name: "alpha".into(),
            value: value.into(),
            kind: RowKind::Param(ParamSpec {
                name: "alpha",
                doc: "learning rate",
                kind: ParamKind::Float {
                    min: 0.0,
                    max: 1.0,
                    log_scale,
                },
                default: ParamValue::Float(0.1),
                live: true,
            }),
            min,
            max,
        }
    }

    #[test]
    fn nudges_linear_and_log_scale_values_within_the_range() {
        assert_eq!(
            alpha_row("0.5", None, None, false).nudged(1).as_deref(),
            Some("0.52")
        );
        assert_eq!(alpha_row("1", None, None, false).nudged(1).as_deref(), Some("1"));
        assert_eq!(
            alpha_row("0.1", None, None, true).nudged(1).as_deref(),
            Some("0.1259")
        );
        assert_eq!(
            alpha_row("0.1", None, None, true).nudged(-1).as_deref(),
            Some("0.07943")
        );
        assert_eq!(
            alpha_row("0.3", Some(0.1), Some(0.3), false).nudged(1).as_deref(),
            Some("0.3")
        );
    }

    #[test]
    fn refuses_values_outside_the_lessons_range_with_the_reason() {
        let row = alpha_row("0.1", Some(0.01), Some(0.5), false);
        assert_eq!(row.validate("0.2"), Ok("0.2".to_string()));
        let err = row.validate("0.9").unwrap_err();
        assert!(err.contains("`0.9`") && err.contains("[0.01, 0.5]"), "{err}");
        let err = row.validate("abc").unwrap_err();
        assert!(err.contains("`abc`"), "{err}");
    }
}
