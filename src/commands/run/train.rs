//! Training headless and evaluating: the `rltutor run` command itself, and the budget
//! flags `compare` and `sweep` read too.

use super::output;
use super::output::{CheckAt, EpisodeLine, EvalSummary, LastNetwork, Out, SummaryLine, WINDOW, json_line};
use super::setup;
use crate::cli::{RunArgs, parse_pairs};
use crate::error::Failure;
use crate::plain::count;
use crate::rl::agents::{EnvInfo, TrainingBudget};
use crate::rl::envs;
use crate::train::solved::split_settings;
use crate::train::{EvalResult, Session, SessionConfig};
use std::io::IsTerminal;
use std::path::Path;
use std::time::Instant;

fn parse_count(flag: &str, text: &str) -> Result<u64, Failure> {
    text.trim()
        .parse::<u64>()
        .map_err(|_| Failure::bad(format!("{flag} must be a whole number ≥ 0, got `{text}`")))
}

/// `--episodes N` or `--steps N` (clap keeps them apart); `None` when neither is given.
/// `rltutor compare` and `sweep` read their budget with this too.
pub fn parse_budget(episodes: Option<&str>, steps: Option<&str>) -> Result<Option<TrainingBudget>, Failure> {
    Ok(match (episodes, steps) {
        (Some(n), _) => Some(TrainingBudget::Episodes(parse_count("--episodes", n)? as usize)),
        (None, Some(n)) => Some(TrainingBudget::Steps(parse_count("--steps", n)?)),
        (None, None) => None,
    })
}

/// `--set help` among the settings.
fn is_help(setting: &str) -> bool {
    setting.trim().eq_ignore_ascii_case("help")
}

/// `rltutor run`. With `--lesson`, the lesson's challenge setup is trained (its env, env
/// args, agent and settings; `--env-arg`/`--set` add to them), for the challenge's
/// training budget unless `--episodes`/`--steps` say otherwise, with the lesson's seed
/// unless `--seed` gives one (0 included).
pub fn run(mut args: RunArgs, course: &crate::lesson::course::Course) -> Result<(), Failure> {
    let from_lesson = match args.lesson.clone() {
        Some(id) => setup::apply_lesson(&mut args, &id, course)?,
        None => setup::FromLesson::default(),
    };
    let wants_help = args.settings.iter().any(|s| is_help(s));
    let given: Vec<String> = args.settings.iter().filter(|s| !is_help(s)).cloned().collect();
    let mut settings = from_lesson.settings;
    settings.extend(parse_pairs("--set", &given)?);
    let env_args = args.env_args.pairs()?;
    let budget = parse_budget(args.episodes.as_deref(), args.steps.as_deref())?.or(from_lesson.budget);
    let seed = args.seed.unwrap_or(0);
    let saved = args.load.as_deref().map(setup::Saved::read).transpose()?;
    let env = match setup::chosen_env(args.env.as_deref(), env_args, saved.as_ref())? {
        Some(chosen) => chosen,
        None if wants_help => {
            print!(
                "{}",
                setup::help_without_env(args.agent.as_deref().unwrap_or("q-learning"))?
            );
            return Ok(());
        }
        None => {
            return Err(Failure::bad(
                "say what to train: --env ENV --agent AGENT (or --lesson LESSON, or --load FILE); `rltutor env list` lists the environments",
            ));
        }
    };
    let made = envs::make(&env.id, &env.args)?;
    let info = EnvInfo::of(made.as_ref());
    let (agent_settings, _) = split_settings(&settings).map_err(|e| Failure::bad(e.to_string()))?;
    if saved.is_none()
        && let Some(kind) = args.agent.as_deref()
        && let Some(note) =
            crate::train::memory::check(kind, &info, &agent_settings, made.max_episode_steps())
                .map_err(Failure::bad)?
    {
        eprintln!("note: {note}");
    }
    let agent = setup::agent(
        saved.as_ref(),
        from_lesson.player.as_deref(),
        args.agent.as_deref(),
        &info,
        &agent_settings,
        seed,
    )?;

    let config = SessionConfig {
        load: from_lesson.player.clone(),
        env_id: env.id,
        env_args: env.args,
        agent: agent.kind().to_string(),
        settings,
        seed,
    };
    let mut session = Session::with_agent(config, agent)?;
    if wants_help {
        // The session's own stop_when_solved is listed with the agent's hyperparameters.
        print!(
            "{}",
            output::params_help(session.agent().kind(), Some(&info.id), &session.param_specs())
        );
        return Ok(());
    }
    if args.no_early_stop {
        session.set_stop_when_solved(false);
    }
    if let Some(saved) = &saved {
        let note = session
            .resume(&saved.json["run"])
            .map_err(|why| Failure::bad(format!("cannot continue `{}`: {why}", saved.path)))?;
        if let Some(note) = note {
            eprintln!("note: {note}");
        }
    }
    let budget = budget.unwrap_or_else(|| session.default_budget());
    let report = train_with_csv(&args, &mut session, budget)?;
    write_files(&args, &session)?;
    match session.diverged() {
        Some(d) => Err(Failure::Failed(format!("training {d}"))),
        None => {
            if let Some(text) = report {
                print!("{text}");
            }
            Ok(())
        }
    }
}

/// Trains for `budget` and evaluates, writing the `--csv` rows as training goes; the report
/// to print. An interrupted run leaves no `--csv` file.
fn train_with_csv(
    args: &RunArgs,
    session: &mut Session,
    budget: TrainingBudget,
) -> Result<Option<String>, Failure> {
    let mut csv = args
        .csv
        .as_deref()
        .map(|path| output::CsvStream::create(path).map_err(|e| cannot_write(path, "--csv", &e)))
        .transpose()?;
    let report = train_and_evaluate(session, budget, args.json, csv.as_mut(), args.eval_episodes);
    if let Some(signal) = csv.as_ref().and_then(output::CsvStream::interrupted) {
        // Dropping the stream removes its temporary file.
        drop(csv);
        return Err(Failure::Failed(format!(
            "stopped by {signal}: nothing was written (the --csv file appears only when training ends)"
        )));
    }
    if let (Some(csv), Some(path)) = (csv, &args.csv) {
        csv.finish().map_err(|e| cannot_write(path, "--csv", &e))?;
    }
    Ok(report)
}

fn cannot_write(path: &Path, flag: &str, e: &std::io::Error) -> Failure {
    Failure::bad(format!("cannot write {flag} file `{}`: {e}", path.display()))
}

/// `--save`, unless training diverged (the `--csv` rows are written as training goes).
fn write_files(args: &RunArgs, session: &Session) -> Result<(), Failure> {
    if let Some(path) = &args.save
        && session.diverged().is_none()
    {
        let config = session.config();
        let mut saved = session.agent().save();
        saved["run"] = serde_json::json!({
            "env": config.env_id,
            "env_args": config.env_args.iter().map(|(k, v)| [k, v]).collect::<Vec<_>>(),
            "seed": config.seed,
            "episodes": session.metrics().episode_count(),
            "env_steps": session.metrics().total_steps,
        });
        if let (Some(run), serde_json::Value::Object(state)) =
            (saved["run"].as_object_mut(), session.run_state())
        {
            run.extend(state);
        }
        let text = serde_json::to_string_pretty(&saved).expect("agent state is plain JSON") + "\n";
        crate::files::write_atomically(path, text.as_bytes())
            .map_err(|e| cannot_write(path, "--save", &e))?;
    }
    Ok(())
}

/// Trains `session` as `rltutor run` does without `--json` or a terminal: for `budget`
/// (the agent's default when `None`), stopping when the session's solved check passes
/// (unless `stop_when_solved` is off). Returns whether it stopped solved. (For `examples/seeds.rs`, which
/// measures the defaults on many seeds through this same path.)
pub fn train_headless(session: &mut Session, budget: Option<TrainingBudget>) -> bool {
    let budget = budget.unwrap_or_else(|| session.default_budget());
    train(session, budget, None, None, Instant::now()).stopped_solved
}

/// How training went, before the evaluation.
struct Trained {
    /// The session's solved check stopped training.
    stopped_solved: bool,
    /// The episode count when training ended, and the evaluation of that last network when
    /// the best one kept is another (budget spent, best found earlier).
    last: Option<(usize, Option<EvalResult>)>,
    wall_s: f64,
}

/// Trains for the budget, printing episode lines (`--json`) or a progress bar (terminal),
/// then puts the best network the checks kept in place, evaluates it and prints the summary
/// line. Returns the human summary (without `--json`, unless training diverged: then it has
/// gone to stderr).
fn train_and_evaluate(
    session: &mut Session,
    budget: TrainingBudget,
    json: bool,
    csv: Option<&mut output::CsvStream>,
    eval_episodes: usize,
) -> Option<String> {
    let start = Instant::now();
    let mut out = Out::new();
    let mut csv = csv;
    let mut trained = train(
        session,
        budget,
        json.then_some(&mut out),
        csv.as_deref_mut(),
        start,
    );
    if interrupted(&csv) {
        return None;
    }
    let evaluating = session.diverged().is_none() && eval_episodes > 0;
    if session.graded_on_best() {
        // Graded on the best network found, not on whatever the last update left; the last
        // one is evaluated too, so the two can be compared.
        let last_eval = evaluating.then(|| session.evaluate(eval_episodes));
        trained.last = Some((session.metrics().episode_count(), last_eval));
        session.restore_best();
    }
    let eval = evaluating.then(|| session.evaluate(eval_episodes));
    let solved = eval
        .as_ref()
        .zip(session.env().reward_threshold())
        .map(|(e, threshold)| e.mean_return >= threshold);
    let checks = session.solved_check().every().is_some();
    if json {
        let metrics = session.metrics();
        out.line(&json_line(&SummaryLine {
            kind: "summary",
            episodes: metrics.episode_count(),
            env_steps: metrics.total_steps,
            wall_s: start.elapsed().as_secs_f64(),
            eval: eval.as_ref().map(EvalSummary::from),
            solved,
            env: session.env().id(),
            agent: session.agent().kind(),
            seed: session.config().seed,
            mean_return_100: metrics.mean_return_100(),
            stopped_when_solved: checks.then_some(trained.stopped_solved),
            stopped_at: checks.then(|| {
                session
                    .solved_check()
                    .solved()
                    .filter(|_| trained.stopped_solved)
                    .map(CheckAt::from)
            }),
            best: session.solved_check().best().map(|b| CheckAt::from(&b.check)),
            last: trained.last.as_ref().map(|(episode, eval)| LastNetwork {
                episode: *episode,
                eval: eval.as_ref().map(EvalSummary::from),
            }),
            diverged: session.diverged().map(ToString::to_string),
        }));
        out.flush();
        return None;
    }
    out.flush();
    let text = human_summary(session, &trained, eval.as_ref(), solved);
    if session.diverged().is_some() {
        eprint!("{text}");
        return None;
    }
    Some(text)
}

/// A signal asked the run to stop (only a run with an open `--csv` stream listens).
fn interrupted(csv: &Option<&mut output::CsvStream>) -> bool {
    csv.as_ref().is_some_and(|c| c.interrupted().is_some())
}

/// Steps the session until the budget is spent, training diverges, or the session's solved
/// check stops it (the same check the tutor and scripts run: [`crate::train::solved`]).
fn train(
    session: &mut Session,
    budget: TrainingBudget,
    mut json: Option<&mut Out>,
    mut csv: Option<&mut output::CsvStream>,
    start: Instant,
) -> Trained {
    let bar = progress_bar(budget, json.is_none());
    let (mut steps, mut episodes) = (0u64, 0u64);
    let finished = |steps: u64, episodes: u64| match budget {
        TrainingBudget::Episodes(n) => episodes >= n as u64,
        TrainingBudget::Steps(n) => steps >= n,
    };
    while !finished(steps, episodes) && !session.stopped_solved() && !interrupted(&csv) {
        let Ok(event) = session.step() else { break };
        steps += 1;
        if event.episode_end.is_some() {
            episodes += 1;
            let metrics = session.metrics();
            let record = metrics.last().expect("an episode just ended");
            let average = metrics.moving_average(WINDOW).unwrap_or(record.ret);
            if let Some(out) = json.as_deref_mut() {
                out.line(&json_line(&EpisodeLine::new(record, average)));
            }
            if let Some(csv) = csv.as_deref_mut() {
                csv.row(record, average);
            }
            if let Some(bar) = &bar {
                if matches!(budget, TrainingBudget::Episodes(_)) {
                    bar.set_position(episodes);
                }
                if episodes.is_multiple_of(10) {
                    bar.set_message(format!("mean({WINDOW}) {average:.2}"));
                }
            }
        }
        if let (Some(bar), TrainingBudget::Steps(_)) = (&bar, budget)
            && steps.is_multiple_of(1000)
        {
            bar.set_position(steps);
        }
    }
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    Trained {
        stopped_solved: session.stopped_solved(),
        last: None,
        wall_s: start.elapsed().as_secs_f64(),
    }
}

/// A progress bar when a person is watching (not `--json`, stdout a terminal).
fn progress_bar(budget: TrainingBudget, human: bool) -> Option<indicatif::ProgressBar> {
    let (total, unit) = match budget {
        TrainingBudget::Episodes(n) => (n as u64, "episodes"),
        TrainingBudget::Steps(n) => (n, "steps"),
    };
    (human && std::io::stdout().is_terminal() && total > 0).then(|| {
        let bar = indicatif::ProgressBar::new(total);
        let style = indicatif::ProgressStyle::with_template(&format!(
            "{{wide_bar}} {{pos}}/{{len}} {unit}  {{msg}}  {{elapsed}}"
        ))
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
        bar.set_style(style);
        bar
    })
}

/// The few lines printed without `--json`.
fn human_summary(
    session: &Session,
    trained: &Trained,
    eval: Option<&EvalResult>,
    solved: Option<bool>,
) -> String {
    let metrics = session.metrics();
    let mut text = format!(
        "Trained {} on {} with seed {} for {} ({}) in {:.2} s.\n",
        session.agent().kind(),
        session.env().id(),
        session.config().seed,
        count(metrics.episode_count(), "episode"),
        count(metrics.total_steps, "step"),
        trained.wall_s
    );
    let check = session.solved_check();
    match (check.solved(), check.best()) {
        (Some(solved), _) if trained.stopped_solved => text.push_str(&format!(
            "Stopped solved at episode {} ({}): greedy checks on fresh episodes cleared the threshold by {} standard errors {} times in a row (--no-early-stop trains the whole budget).\n",
            solved.episode,
            count(solved.env_steps, "step"),
            crate::train::solved::STANDARD_ERRORS,
            crate::train::solved::PASSES_IN_ROW
        )),
        (_, Some(best)) => text.push_str(&format!(
            "Kept the best network, from episode {} (greedy check mean {:.3} over {}).\n",
            best.check.episode,
            best.check.mean(),
            count(CheckAt::from(&best.check).check_episodes, "episode")
        )),
        _ => {}
    }
    if let Some((episode, Some(e))) = &trained.last {
        text.push_str(&format!(
            "The last network (episode {episode}) evaluates {:.3} ± {:.3}.\n",
            e.mean_return, e.std_return
        ));
    }
    if let Some(avg) = metrics.mean_return_100() {
        text.push_str(&format!(
            "Mean return of the last {}: {avg:.3}\n",
            count(metrics.episode_count().min(WINDOW), "training episode")
        ));
    }
    if let Some(e) = eval {
        text.push_str(&format!(
            "Greedy evaluation over {}: mean return {:.3} ± {:.3}, success {:.1}%\n",
            count(e.episodes, "episode"),
            e.mean_return,
            e.std_return,
            100.0 * e.success_rate
        ));
    }
    if let (Some(s), Some(t)) = (solved, session.env().reward_threshold()) {
        text.push_str(&format!(
            "Solved (greedy mean ≥ {t}): {}\n",
            if s { "yes" } else { "no" }
        ));
    }
    text
}
