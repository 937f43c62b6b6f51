//! `rltutor progress verify FILE…` (and `class report --verify`): every recorded pass is
//! re-run headless — the graded run replayed and evaluated, the settings re-graded on the
//! goal's seeds, the typed number, chosen option, predictions and policy checked again —
//! and must give the recorded result. The tutor is deterministic, so a genuine pass always
//! reproduces; an edited, forged or impossible one does not, and an export from before
//! pass records is "unverifiable (old format)", never a pass.

use crate::app::grading::{grade_seeds, score};
use crate::app::predict::Question;
use crate::lesson::passes::{Asked, Evidence, PassRecord, PlannerState, Prediction, content_hash};
use crate::lesson::progress::{PROGRESS_VERSION, Progress};
use crate::lesson::{Editable, Goal, Lesson, PolicyPart, Setup};
use crate::train::history::RunHistory;
use crate::train::planner_run::{self, PlannerConfig};
use crate::train::runner::RunSpec;
use crate::train::{Session, SessionConfig};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

/// What checking one passed challenge found.
#[derive(Clone, Debug, PartialEq)]
pub enum Verdict {
    /// It reproduces; what the re-run gave.
    Verified(String),
    /// It does not: why.
    Failed(String),
    /// It cannot be checked (an old export, a pass without a record): why.
    Unverifiable(String),
}

/// One passed challenge of one student's export.
#[derive(Clone, Debug)]
pub struct Check {
    pub lesson: String,
    /// 0-based; `None` for a finding about the lesson as a whole (an impossible page).
    pub challenge: Option<usize>,
    pub verdict: Verdict,
}

impl Check {
    /// "taxi challenge 1" (or "taxi").
    pub fn what(&self) -> String {
        match self.challenge {
            Some(i) => format!("{} challenge {}", self.lesson, i + 1),
            None => self.lesson.clone(),
        }
    }
}

/// A check still to run: the record and its lesson.
struct Job {
    index: usize,
    lesson: Lesson,
    record: PassRecord,
}

/// The checks of one export's text (its passes in lesson, then challenge order); `Err` when
/// it is not a progress file at all.
pub fn checks_of(
    text: &str,
    lessons: &[Lesson],
    threads: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<Check>, String> {
    let progress_file = Progress::from_json(text).map_err(|e| e.to_string())?;
    let old = serde_json::from_str::<serde_json::Value>(text)
        .ok()
        .and_then(|v| v.get("version").and_then(|v| v.as_u64()))
        .is_some_and(|v| v < u64::from(PROGRESS_VERSION));
    let mut checks = Vec::new();
    let mut jobs = Vec::new();
    for (id, saved) in &progress_file.lessons {
        let passed: Vec<usize> = (0..saved.challenges.len())
            .filter(|&i| saved.challenge(i).passed)
            .collect();
        let mut check = |challenge, verdict| {
            checks.push(Check {
                lesson: id.clone(),
                challenge,
                verdict,
            })
        };
        if passed.is_empty() && saved.furthest_page.is_none() {
            continue;
        }
        let Some(lesson) = lessons.iter().find(|l| &l.id == id) else {
            if !passed.is_empty() {
                check(
                    None,
                    Verdict::Failed(format!("no lesson `{id}` is loaded (give --lessons-dir)")),
                );
            }
            continue;
        };
        if let Some(page) = saved.furthest_page.filter(|&p| p >= lesson.pages.len()) {
            check(
                None,
                Verdict::Failed(format!(
                    "page {} of {}: a page the lesson does not have",
                    page + 1,
                    lesson.pages.len()
                )),
            );
        }
        for i in passed {
            let record = saved.passes.iter().find(|r| r.challenge == i);
            match record {
                _ if i >= lesson.challenges.len() => check(
                    Some(i),
                    Verdict::Failed(format!("the lesson has {} challenge(s)", lesson.challenges.len())),
                ),
                _ if old => check(Some(i), Verdict::Unverifiable("old format".to_string())),
                None => check(
                    Some(i),
                    Verdict::Unverifiable("no record of how it was passed".to_string()),
                ),
                Some(record) => match stale(lesson, record) {
                    Some(why) => check(Some(i), Verdict::Failed(why)),
                    None => jobs.push(Job {
                        index: 0,
                        lesson: lesson.clone(),
                        record: record.clone(),
                    }),
                },
            }
        }
    }
    // The re-runs after the quick findings, in the order of the file.
    let first = checks.len();
    for (i, job) in jobs.iter_mut().enumerate() {
        job.index = first + i;
        checks.push(Check {
            lesson: job.lesson.id.clone(),
            challenge: Some(job.record.challenge),
            verdict: Verdict::Unverifiable("not re-run".to_string()),
        });
    }
    for (index, verdict) in run_jobs(jobs, threads, progress) {
        checks[index].verdict = verdict;
    }
    checks.sort_by(|a, b| (&a.lesson, a.challenge).cmp(&(&b.lesson, b.challenge)));
    Ok(checks)
}

/// Why a record is not of this lesson as loaded (its version or text changed), if it is not.
fn stale(lesson: &Lesson, record: &PassRecord) -> Option<String> {
    if record.lesson_version != lesson.version {
        let name = |v: &Option<String>| v.as_deref().map_or("none".to_string(), |v| format!("`{v}`"));
        return Some(format!(
            "recorded for lesson version {}, but the lesson is version {}",
            name(&record.lesson_version),
            name(&lesson.version)
        ));
    }
    let hash = content_hash(lesson);
    (record.lesson_hash != hash).then(|| {
        format!(
            "recorded for another text of the lesson (content hash {}, the lesson's is {hash})",
            record.lesson_hash
        )
    })
}

/// Runs the jobs on `threads` threads, reporting (done, total) as each finishes.
fn run_jobs(
    jobs: Vec<Job>,
    threads: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Vec<(usize, Verdict)> {
    let next = AtomicUsize::new(0);
    let results = Mutex::new(Vec::new());
    let total = jobs.len();
    std::thread::scope(|scope| {
        for _ in 0..threads.clamp(1, total.max(1)) {
            scope.spawn(|| {
                while let Some(job) = jobs.get(next.fetch_add(1, Ordering::SeqCst)) {
                    let verdict = match rerun(&job.lesson, &job.record) {
                        Ok(gave) => Verdict::Verified(gave),
                        Err(why) => Verdict::Failed(why),
                    };
                    let mut results = results.lock().expect("no worker panics holding it");
                    results.push((job.index, verdict));
                    progress(results.len(), total);
                }
            });
        }
    });
    results.into_inner().expect("no worker panics holding it")
}

/// Re-runs one pass; `Ok` with what the re-run gave when it reproduces the record.
fn rerun(lesson: &Lesson, record: &PassRecord) -> Result<String, String> {
    let challenge = lesson.challenge(record.challenge).ok_or("no such challenge")?;
    let page = record.page;
    if page >= lesson.pages.len() {
        return Err(format!(
            "passed on page {}, which the lesson does not have",
            page + 1
        ));
    }
    let setup = lesson.setup_at(page);
    let on_last_page = || {
        (page + 1 == lesson.pages.len()).then_some(()).ok_or_else(|| {
            format!(
                "graded on page {}, but this challenge is graded on the last page",
                page + 1
            )
        })
    };
    let same = |gave: f64| same_result(record.result, gave);
    match (&challenge.goal, &record.evidence) {
        (goal, Evidence::Seeds { env_args, settings }) if goal.seed_grading().is_some() => {
            on_last_page()?;
            let g = goal.seed_grading().expect("checked in the guard");
            let config = agent_config(setup, env_args, settings, None)?;
            let results = grade_seeds(&config, &g);
            let passed = results.iter().filter(|r| r.passed).count();
            if passed < g.required {
                return Err(format!(
                    "the re-run passes {passed} of {} seeds, fewer than the {} needed",
                    g.seeds, g.required
                ));
            }
            same(passed as f64).map(|n| format!("{n} of {} seeds", g.seeds))
        }
        (
            Goal::Evaluate {
                metric,
                threshold,
                eval_episodes,
                max_train_episodes,
                seeds: None,
                ..
            },
            Evidence::Trained { run },
        ) => {
            on_last_page()?;
            if let Some(max) = max_train_episodes.filter(|&max| run.episodes > max) {
                return Err(format!(
                    "trained {} episodes, more than the budget of {max}",
                    run.episodes
                ));
            }
            let gave = evaluated(setup, run, metric, eval_episodes.unwrap_or(100))?;
            if gave < *threshold {
                return Err(format!(
                    "the re-run gives {metric} = {}, below the goal of {threshold}",
                    crate::plain::format_number(gave)
                ));
            }
            same(gave).map(|s| format!("{metric} = {s}"))
        }
        (Goal::Answer { answer, tolerance }, Evidence::Answer { value }) => {
            if (value - answer).abs() > *tolerance {
                return Err(format!(
                    "{} is not the answer",
                    crate::plain::format_number(*value)
                ));
            }
            same(*value).map(|v| format!("answered {v}"))
        }
        (Goal::Choose { options }, Evidence::Choice { option }) => {
            match option.checked_sub(1).and_then(|i| options.get(i)) {
                Some(o) if o.correct => same(1.0).map(|_| format!("chose option {option}")),
                Some(_) => Err(format!("option {option} is not a right one")),
                None => Err(format!("there is no option {option}")),
            }
        }
        (
            Goal::Predict {
                term,
                count,
                tolerance,
            },
            Evidence::Predictions { answers },
        ) => {
            check_predictions(setup, term, count.unwrap_or(1), *tolerance, answers)?;
            same(answers.len() as f64).map(|n| format!("{n} predictions right"))
        }
        (Goal::Policy { parts }, Evidence::Policy { parts: states }) => {
            check_policy(setup, parts, states)?;
            same(1.0).map(|_| format!("{} parts held", parts.len()))
        }
        _ => Err("the record is not of this challenge's kind of goal".to_string()),
    }
}

/// `Ok` with the number as printed when the re-run gave what was recorded.
fn same_result(recorded: f64, gave: f64) -> Result<String, String> {
    if (gave - recorded).abs() <= 1e-9 * gave.abs().max(1.0) {
        Ok(crate::plain::format_number(gave))
    } else {
        Err(format!(
            "recorded {}, but the re-run gives {}",
            crate::plain::format_number(recorded),
            crate::plain::format_number(gave)
        ))
    }
}

/// Each recorded prediction against what the update really makes on the asked state.
fn check_predictions(
    setup: &Setup,
    term: &str,
    count: usize,
    tolerance: f64,
    answers: &[Prediction],
) -> Result<(), String> {
    if answers.len() < count {
        return Err(format!("{} predictions recorded, {count} needed", answers.len()));
    }
    for (n, a) in answers.iter().enumerate() {
        let real = predicted(setup, &a.asked, term)?;
        if (a.typed - real).abs() > tolerance {
            return Err(format!(
                "prediction {}: typed {}, but the update makes {}",
                n + 1,
                crate::plain::format_number(a.typed),
                crate::plain::format_number(real)
            ));
        }
    }
    Ok(())
}

/// Each policy part against the planner replayed with the recorded settings.
fn check_policy(setup: &Setup, parts: &[PolicyPart], states: &[PlannerState]) -> Result<(), String> {
    if parts.len() != states.len() {
        return Err(format!(
            "{} parts recorded, the goal has {}",
            states.len(),
            parts.len()
        ));
    }
    for (part, state) in parts.iter().zip(states) {
        let view = replay_planner(setup, state)?;
        if view.greedy.get(part.state) != Some(&part.action) {
            return Err(format!(
                "with the recorded settings the policy does not {}",
                part.description
            ));
        }
    }
    Ok(())
}

/// The graded run replayed, then evaluated as the challenge grades it.
fn evaluated(setup: &Setup, run: &RunHistory, metric: &str, episodes: usize) -> Result<f64, String> {
    let mut session = replay(setup, run)?;
    Ok(score(metric, &session.evaluate(episodes)))
}

/// The number a prediction was about, from the replayed run (its last update's `term`) or
/// planner (the next backup of its cell).
fn predicted(setup: &Setup, asked: &Asked, term: &str) -> Result<f64, String> {
    match asked {
        Asked::Agent { run } => {
            let session = replay(setup, run)?;
            let e = session
                .agent()
                .explain_last_update()
                .ok_or("the replayed run made no update")?;
            Ok(Question::from_update(&e, term)
                .ok_or(format!("that update has no `{term}`"))?
                .value)
        }
        Asked::Planner { planner } => {
            let view = replay_planner(setup, planner)?;
            Ok(view
                .backup
                .ok_or("the replayed planner has no backup to show")?
                .new_value)
        }
    }
}

/// The agent run a history starts as, checked against what the page lets a student change.
fn replay(setup: &Setup, run: &RunHistory) -> Result<Session, String> {
    let config = agent_config(setup, &run.env_args, &run.settings, Some(run.seed))?;
    for e in &run.edits {
        allowed(&setup.editable, &e.name, &e.value)?;
    }
    if run.load != config.load {
        return Err(format!(
            "the run's agent started as {}, but the page's starts as {}",
            run.load.as_deref().unwrap_or("a fresh agent"),
            config.load.as_deref().unwrap_or("a fresh agent")
        ));
    }
    Session::replay(&config.env_id, &config.agent, run)
}

/// The page's agent config with `env_args` and `settings`, each difference from the page's
/// own an editable setting within its range; the seed, when given, the page's.
fn agent_config(
    setup: &Setup,
    env_args: &[(String, String)],
    settings: &[(String, String)],
    seed: Option<u64>,
) -> Result<SessionConfig, String> {
    let RunSpec::Agent(page) = setup.run_spec() else {
        return Err("the page runs a planner, not an agent".to_string());
    };
    if let Some(seed) = seed.filter(|&s| s != page.seed) {
        return Err(format!(
            "run with seed {seed}, but the page's seed is {} and cannot be changed",
            page.seed
        ));
    }
    differences_allowed(setup, &page.settings, settings, "")?;
    differences_allowed(setup, &page.env_args, env_args, "env.")?;
    Ok(SessionConfig {
        env_args: env_args.to_vec(),
        settings: settings.to_vec(),
        ..page
    })
}

/// Every pair of `given` is the page's own or an allowed edit, and every one of the page's
/// names is given (a setting dropped would run the agent's default instead).
fn differences_allowed(
    setup: &Setup,
    page: &[(String, String)],
    given: &[(String, String)],
    prefix: &str,
) -> Result<(), String> {
    for (k, v) in given {
        if !page.iter().any(|(pk, pv)| pk == k && pv == v) {
            allowed(&setup.editable, &format!("{prefix}{k}"), v)?;
        }
    }
    match page.iter().find(|(k, _)| !given.iter().any(|(g, _)| g == k)) {
        Some((k, _)) => Err(format!("the record leaves out the page's `{prefix}{k}`")),
        None => Ok(()),
    }
}

/// `name = value` is a setting the page lets a student edit, within its range.
fn allowed(editable: &[Editable], name: &str, value: &str) -> Result<(), String> {
    let Some(e) = editable.iter().find(|e| e.name == name) else {
        return Err(format!(
            "`{name} = {value}`: `{name}` cannot be edited on that page"
        ));
    };
    if e.min.is_some() || e.max.is_some() {
        let x: f64 = value
            .parse()
            .map_err(|_| format!("`{name} = {value}`: not a number"))?;
        if e.min.is_some_and(|m| x < m) || e.max.is_some_and(|m| x > m) {
            return Err(format!("`{name} = {value}` is outside the range the page allows"));
        }
    }
    Ok(())
}

/// The planner a record's state describes, checked against the page, after its sweeps.
fn replay_planner(
    setup: &Setup,
    state: &PlannerState,
) -> Result<crate::train::snapshot::PlannerView, String> {
    let RunSpec::Planner(page) = setup.run_spec() else {
        return Err("the page runs an agent, not a planner".to_string());
    };
    for (name, now, was) in [
        ("gamma", state.gamma, page.gamma),
        ("theta", state.theta, page.theta),
    ] {
        if now != was {
            allowed(&setup.editable, name, &now.to_string())?;
        }
    }
    differences_allowed(setup, &page.env_args, &state.env_args, "env.")?;
    let config = PlannerConfig {
        env_args: state.env_args.clone(),
        gamma: state.gamma,
        theta: state.theta,
        ..page
    };
    planner_run::replay(config, state.sweeps, state.state).map_err(|e| e.to_string())
}

/// Threads for re-running passes: `--threads`, else the machine's cores.
pub fn threads(given: Option<usize>) -> usize {
    given.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
}

/// "re-running passes: 3 of 12…" on stderr while a terminal watches (nothing otherwise).
pub fn show_progress(done: usize, total: usize) {
    use std::io::{IsTerminal, Write};
    let mut err = std::io::stderr();
    if err.is_terminal() {
        let end = if done == total { "\n" } else { "" };
        let _ = write!(err, "\rre-running passes: {done} of {total}…{end}");
        let _ = err.flush();
    }
}

/// [`show_progress`] for one of many files: "re-running passes of a.json (2 of 30): 3 of 5…".
pub fn show_progress_of(name: &str, file: usize, files: usize, done: usize, total: usize) {
    use std::io::{IsTerminal, Write};
    let mut err = std::io::stderr();
    if err.is_terminal() {
        let end = if done == total && file == files { "\n" } else { "" };
        let _ = write!(
            err,
            "\r\x1b[Kre-running passes of {} (file {file} of {files}): {done} of {total}…{end}",
            crate::plain::printable(name)
        );
        let _ = err.flush();
    }
}

/// `progress verify FILE…`: each file's passes, one line each, then the totals; exit 1
/// naming every lesson whose pass does not reproduce or cannot be checked.
pub fn verify_files(
    files: &[std::path::PathBuf],
    lessons: &[Lesson],
    threads: usize,
) -> Result<(), crate::error::Failure> {
    use crate::error::Failure;
    let (mut verified, mut bad) = (0, Vec::new());
    for file in files {
        let name = file.display().to_string();
        let text = crate::files::read_text_limited(file, crate::files::MAX_TEXT_BYTES)
            .map_err(|e| Failure::bad(format!("cannot read `{name}`: {e}")))?;
        let checks = checks_of(&text, lessons, threads, &show_progress)
            .map_err(|why| Failure::bad(format!("`{name}` is not a progress export: {why}")))?;
        if checks.is_empty() {
            println!("{name}: no passes to verify");
        }
        for c in &checks {
            let line = match &c.verdict {
                Verdict::Verified(gave) => {
                    verified += 1;
                    format!("verified ({gave})")
                }
                Verdict::Failed(why) => format!("does not reproduce: {why}"),
                Verdict::Unverifiable(why) => format!("unverifiable ({why})"),
            };
            if !matches!(c.verdict, Verdict::Verified(_)) {
                bad.push(format!("{name}: {}", c.what()));
            }
            println!("{name}: {}: {line}", crate::plain::printable(&c.what()));
        }
    }
    println!("{verified} pass(es) verified, {} not.", bad.len());
    Failure::unless_none_failed(&bad, |n| format!("{n} pass(es) do not verify"))
}
