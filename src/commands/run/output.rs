//! What `rltutor run` prints and writes: the `--json` lines (serde structs, so a field is
//! named once), the human summary, the `--csv` table, `--set help`.

use crate::rl::params::ParamSpec;
use crate::train::{EpisodeRecord, EvalResult, Metrics};
use serde::Serialize;
use serde::ser::SerializeMap;
use std::io::Write;

/// The moving-average window of the per-episode lines (Gymnasium's "solved" window).
pub const WINDOW: usize = 100;

/// One finished episode, as a `--json` line. Numbers that are not finite print as `null`.
#[derive(Serialize)]
pub struct EpisodeLine<'a> {
    #[serde(rename = "type")]
    kind: &'static str,
    episode: usize,
    #[serde(rename = "return")]
    ret: f64,
    length: usize,
    success: bool,
    mean_abs_td_error: Option<f64>,
    moving_average_100: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    loss: Option<f64>,
    /// The agent's own numbers (epsilon, alpha, ...) after the common ones.
    #[serde(flatten)]
    agent: AgentNumbers<'a>,
}

impl<'a> EpisodeLine<'a> {
    /// The keys written before the agent's own; an agent number with one of these names
    /// is left out rather than written twice.
    const COMMON_KEYS: &'static [&'static str] = &[
        "type",
        "episode",
        "return",
        "length",
        "success",
        "mean_abs_td_error",
        "moving_average_100",
        "loss",
    ];

    pub fn new(record: &'a EpisodeRecord, moving_average: f64) -> Self {
        Self {
            kind: "episode",
            episode: record.episode,
            ret: record.ret,
            length: record.length,
            success: record.success,
            mean_abs_td_error: record.mean_abs_td_error,
            moving_average_100: moving_average,
            loss: record.mean_loss,
            agent: AgentNumbers(&record.report),
        }
    }
}

/// An agent's report as JSON object entries, in the agent's order.
struct AgentNumbers<'a>(&'a [(&'static str, f64)]);

impl Serialize for AgentNumbers<'_> {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(None)?;
        for (key, value) in self
            .0
            .iter()
            .filter(|(k, _)| !EpisodeLine::COMMON_KEYS.contains(k))
        {
            map.serialize_entry(key, value)?;
        }
        map.end()
    }
}

/// The greedy evaluation in the summary line.
#[derive(Serialize)]
pub struct EvalSummary {
    episodes: usize,
    mean_return: f64,
    std_return: f64,
    success_rate: f64,
    mean_length: f64,
}

impl From<&EvalResult> for EvalSummary {
    fn from(e: &EvalResult) -> Self {
        Self {
            episodes: e.episodes,
            mean_return: e.mean_return,
            std_return: e.std_return,
            success_rate: e.success_rate,
            mean_length: e.mean_length,
        }
    }
}

/// A check of the solved rule: where it ran and what it measured.
#[derive(Serialize)]
pub struct CheckAt {
    pub episode: usize,
    pub env_steps: u64,
    /// The check's greedy mean return (100 fresh episodes; 10 when the quick look fell short).
    pub check_mean: f64,
    pub check_episodes: usize,
}

impl From<&crate::train::CheckResult> for CheckAt {
    fn from(c: &crate::train::CheckResult) -> Self {
        Self {
            episode: c.episode,
            env_steps: c.env_steps,
            check_mean: c.mean(),
            check_episodes: if c.full_mean.is_some() {
                crate::train::solved::FULL_EPISODES
            } else {
                crate::train::solved::QUICK_EPISODES
            },
        }
    }
}

/// The network training ended with, when it is not the one kept.
#[derive(Serialize)]
pub struct LastNetwork {
    pub episode: usize,
    pub eval: Option<EvalSummary>,
}

/// The last `--json` line.
#[derive(Serialize)]
pub struct SummaryLine<'a> {
    #[serde(rename = "type")]
    pub kind: &'static str,
    pub episodes: usize,
    pub env_steps: u64,
    pub wall_s: f64,
    pub eval: Option<EvalSummary>,
    /// Whether the greedy evaluation reached the environment's reward threshold.
    pub solved: Option<bool>,
    pub env: &'a str,
    pub agent: &'a str,
    pub seed: u64,
    pub mean_return_100: Option<f64>,
    /// Only for agents that check for "solved" while training.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stopped_when_solved: Option<bool>,
    /// Where training stopped solved (`null` when it did not stop); only with checks.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stopped_at: Option<Option<CheckAt>>,
    /// The best greedy network the checks found: the one evaluated and saved.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub best: Option<CheckAt>,
    /// The last network's evaluation, when the best one kept is another.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub last: Option<LastNetwork>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub diverged: Option<String>,
}

/// A line as JSON text.
pub fn json_line(line: &impl Serialize) -> String {
    serde_json::to_string(line).expect("output lines are plain numbers and strings")
}

/// The per-episode metrics as CSV.
pub fn csv(metrics: &Metrics) -> String {
    let keys: Vec<&str> = metrics
        .recent()
        .first()
        .map(|r| r.report.iter().map(|(k, _)| *k).collect())
        .unwrap_or_default();
    let mut out =
        String::from("episode,return,length,success,mean_abs_td_error,mean_loss,moving_average_100");
    for k in &keys {
        out.push(',');
        out.push_str(k);
    }
    out.push('\n');
    let opt = |x: Option<f64>| x.map(|v| v.to_string()).unwrap_or_default();
    for r in metrics.recent() {
        out.push_str(&format!(
            "{},{},{},{},{},{},{}",
            r.episode,
            r.ret,
            r.length,
            r.success,
            opt(r.mean_abs_td_error),
            opt(r.mean_loss),
            opt(metrics.moving_average_at(r.episode, WINDOW))
        ));
        for k in &keys {
            out.push(',');
            out.push_str(&opt(r.report.iter().find(|(key, _)| key == k).map(|(_, v)| *v)));
        }
        out.push('\n');
    }
    out
}

/// `--set help`: the agent's hyperparameters with defaults, ranges and meaning.
pub fn params_help(kind: &str, env_id: Option<&str>, specs: &[ParamSpec]) -> String {
    let mut out = match env_id {
        Some(env) => format!("Hyperparameters of `{kind}` on `{env}` (set with --set NAME=VALUE):\n"),
        None => format!(
            "Hyperparameters of `{kind}` (set with --set NAME=VALUE; defaults depend on the environment, add --env ENV to see its own):\n"
        ),
    };
    if specs.is_empty() {
        out.push_str("  (none)\n");
    }
    for spec in specs {
        out.push_str(&format!(
            "  {:<17} default {:<12} {}{}\n      {}\n",
            spec.name,
            spec.default.to_string(),
            spec.accepted(),
            if spec.live { "" } else { " (restarts the agent)" },
            spec.doc
        ));
    }
    out
}

/// Buffered stdout where a closed pipe (`| head`) just stops the output.
pub struct Out {
    lock: std::io::BufWriter<std::io::StdoutLock<'static>>,
    closed: bool,
}

impl Out {
    pub fn new() -> Self {
        Self {
            lock: std::io::BufWriter::new(std::io::stdout().lock()),
            closed: false,
        }
    }

    pub fn line(&mut self, text: &str) {
        if !self.closed && writeln!(self.lock, "{text}").is_err() {
            self.closed = true;
        }
    }

    pub fn flush(&mut self) {
        if !self.closed && self.lock.flush().is_err() {
            self.closed = true;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(report: Vec<(&'static str, f64)>) -> EpisodeRecord {
        EpisodeRecord {
            episode: 3,
            ret: 1.5,
            length: 7,
            success: true,
            mean_abs_td_error: None,
            mean_loss: Some(0.25),
            report,
        }
    }

    /// The list of keys an agent may not repeat is the list the struct writes.
    #[test]
    fn common_keys_are_the_fields_written() {
        let record = record(Vec::new());
        let value = serde_json::to_value(EpisodeLine::new(&record, 1.0)).unwrap();
        let keys: Vec<&str> = value.as_object().unwrap().keys().map(String::as_str).collect();
        let mut expected = EpisodeLine::COMMON_KEYS.to_vec();
        expected.sort_unstable();
        assert_eq!(keys, expected);
    }

    #[test]
    fn episode_lines_keep_the_order_and_drop_repeated_keys() {
        let record = record(vec![("epsilon", 0.5), ("loss", 9.0), ("alpha", f64::NAN)]);
        assert_eq!(
            json_line(&EpisodeLine::new(&record, 1.0)),
            "{\"type\":\"episode\",\"episode\":3,\"return\":1.5,\"length\":7,\"success\":true,\"mean_abs_td_error\":null,\"moving_average_100\":1.0,\"loss\":0.25,\"epsilon\":0.5,\"alpha\":null}"
        );
    }
}
