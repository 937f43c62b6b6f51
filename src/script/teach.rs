//! Script commands for teachers: `expect refused set PARAM VALUE` (a setting or value the
//! lesson must not let a student use), `save progress FILE` (the run's progress, with its
//! pass records, as `progress export` writes it: a reference pass to verify), and the
//! agent's numbers `expect metric` reads whatever the screen's width: `Q(s,a)` from the
//! Q-table and `episode_length` (the last finished episode's). Also `rltutor script DIR`
//! and `--seeds`: many scripts, or one over many seeds, with a k/n summary.

use super::command::ScriptCommand;
use super::exec::{Executor, Stop};
use super::parse::{LineError, parse_set};
use crate::cli::ScriptArgs;
use crate::error::Failure;
use crate::lesson::Lesson;
use crate::lesson::course::Course;
use crate::train::snapshot::Snapshot;
use std::path::Path;

/// `Q(s,a)` as two numbers.
fn q_cell(name: &str) -> Option<(usize, usize)> {
    let inner = name.strip_prefix("Q(")?.strip_suffix(')')?;
    let (s, a) = inner.split_once(',')?;
    Some((s.trim().parse().ok()?, a.trim().parse().ok()?))
}

/// Whether `name` is one of this file's metrics.
pub(super) fn is_metric(name: &str) -> bool {
    name == "episode_length" || q_cell(name).is_some()
}

/// This file's metrics on the snapshot: `Q(s,a)` of a tabular agent, `episode_length`.
pub(super) fn metric(snapshot: &Snapshot, name: &str) -> Option<f64> {
    if name == "episode_length" {
        return snapshot.lengths.last().copied();
    }
    let (s, a) = q_cell(name)?;
    let n_actions = snapshot.action_names.len();
    if a >= n_actions {
        return None;
    }
    snapshot.view.q_table.as_ref()?.get(s * n_actions + a).copied()
}

pub(super) fn parse_refused(args: &str) -> Result<ScriptCommand, LineError> {
    let usage = LineError::Usage {
        usage: "expect refused set PARAM VALUE",
        hint: ", e.g. `expect refused set alpha 2`",
    };
    let Some(rest) = args.strip_prefix("set ") else {
        return Err(usage);
    };
    match parse_set(rest.trim()) {
        Ok(ScriptCommand::Set { name, value }) => Ok(ScriptCommand::ExpectRefused { name, value }),
        Ok(_) | Err(LineError::Usage { .. }) => Err(usage),
        Err(other) => Err(other),
    }
}

pub(super) fn parse_save(rest: &str) -> Result<ScriptCommand, LineError> {
    let usage = LineError::Usage {
        usage: "save progress FILE",
        hint: ", e.g. `save progress pass.json`",
    };
    match rest.strip_prefix("progress ").map(str::trim) {
        Some(file) if !file.is_empty() => Ok(ScriptCommand::SaveProgress(file.into())),
        _ => Err(usage),
    }
}

impl Executor<'_> {
    /// The panel must refuse `name value` (not editable here, or out of range); an accepted
    /// value is a failed expectation and is left applied, as it would be for a student.
    pub(super) fn expect_refused(&mut self, name: &str, value: &str) -> Result<(), Stop> {
        // Only the panel's refusal counts: not a missing lesson or an overlay in the way.
        if self.app.lesson.is_none() || self.app.overlay.is_some() || self.app.play.is_some() {
            return Err(Stop::Bad(
                "`expect refused set` works on a lesson screen with no overlay open (`lesson ID`, `key esc`)"
                    .to_string(),
            ));
        }
        match self.set_param(name, value) {
            Err(Stop::Bad(_)) => Ok(()),
            Err(failed) => Err(failed),
            Ok(()) => Err(self.failed(format!(
                "expected the panel to refuse `{name} {value}`, and it accepted it"
            ))),
        }
    }

    pub(super) fn save_progress(&mut self, path: &Path) -> Result<(), Stop> {
        let json = self.app.progress.progress().to_json();
        crate::files::write_atomically(path, json.as_bytes())
            .map_err(|e| Stop::Bad(format!("cannot write `{}`: {e}", path.display())))
    }
}

/// The most seeds `--seeds` runs.
const MAX_SEEDS: u64 = 1000;

/// `--seeds 0-9` (inclusive) or `--seeds 1,4,7`.
fn parse_seeds(text: &str) -> Result<Vec<u64>, Failure> {
    let bad = || {
        Failure::bad(format!(
            "--seeds `{text}`: expected a range A-B (e.g. 0-9) or a list A,B,… of whole numbers, at most {MAX_SEEDS} seeds"
        ))
    };
    let number = |t: &str| t.trim().parse::<u64>().map_err(|_| bad());
    let seeds: Vec<u64> = match text.split_once('-') {
        Some((a, b)) => {
            let (a, b) = (number(a)?, number(b)?);
            if b < a || b - a >= MAX_SEEDS {
                return Err(bad());
            }
            (a..=b).collect()
        }
        None => text.split(',').map(number).collect::<Result<_, _>>()?,
    };
    if seeds.is_empty() || seeds.len() as u64 > MAX_SEEDS {
        return Err(bad());
    }
    Ok(seeds)
}

/// The lessons with every setup's seed set to `seed`.
fn with_seed(lessons: &[Lesson], seed: u64) -> Vec<Lesson> {
    let mut lessons = lessons.to_vec();
    for l in &mut lessons {
        l.setup.seed = seed;
        for page in &mut l.pages {
            if let Some(setup) = page.setup.as_mut() {
                setup.seed = seed;
            }
        }
    }
    lessons
}

/// `rltutor script DIR` and `--seeds`: every script (of the folder, or the one given) on
/// every seed (or the lessons' own), one line each, then the summary; exit 1 if any fails.
/// The scripts' snapshots and metrics are not printed (`--out DIR` still writes snapshots).
pub(super) fn run_many(args: &ScriptArgs, ascii: bool, course: &Course) -> Result<(), Failure> {
    let size = match &args.size {
        Some(text) => super::parse::parse_size(text).map_err(|why| Failure::bad(format!("--size: {why}")))?,
        None => super::DEFAULT_SIZE,
    };
    let files = if args.file.is_dir() {
        let files = crate::lesson::lesson_files_with(&args.file, "script")
            .map_err(|e| Failure::bad(e.to_string()))?;
        if files.is_empty() {
            return Err(Failure::bad(format!(
                "no scripts (*.script) in `{}`",
                args.file.display()
            )));
        }
        files
    } else {
        vec![args.file.clone()]
    };
    let seeds: Vec<Option<u64>> = match &args.seeds {
        Some(text) => parse_seeds(text)?.into_iter().map(Some).collect(),
        None => vec![None],
    };
    let lessons = course.lessons()?;
    let (mut passed, mut failed) = (0, Vec::new());
    for file in &files {
        let name = file.display().to_string();
        let text = crate::files::read_text_limited(file, crate::files::MAX_TEXT_BYTES)
            .map_err(|e| Failure::bad(format!("cannot read the script `{name}`: {e}")));
        for seed in &seeds {
            let run_lessons = seed.map_or_else(|| lessons.clone(), |s| with_seed(&lessons, s));
            let outcome = text.as_ref().map_err(|e| e.to_string()).and_then(|text| {
                super::run_text(
                    &name,
                    text,
                    run_lessons,
                    size,
                    ascii,
                    args.out.clone(),
                    &mut std::io::sink(),
                )
                .map_err(|e| e.to_string())
            });
            let what = match seed {
                Some(s) => format!("{name} (seed {s})"),
                None => name.clone(),
            };
            match outcome {
                Ok(()) => {
                    passed += 1;
                    println!("ok    {}", crate::plain::printable(&what));
                }
                Err(why) => {
                    let first = why.lines().next().unwrap_or_default().to_string();
                    println!(
                        "FAIL  {}: {}",
                        crate::plain::printable(&what),
                        crate::plain::printable(&first)
                    );
                    failed.push(what);
                }
            }
        }
    }
    let total = passed + failed.len();
    println!(
        "{passed}/{total} passed{}",
        if seeds.len() > 1 {
            format!(" ({} seeds)", seeds.len())
        } else {
            String::new()
        }
    );
    Failure::unless_none_failed(&failed, |n| format!("{n} of {total} failed"))
}
