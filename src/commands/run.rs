//! `rltutor run (--lesson L | --env E --agent A) [--episodes N | --steps N] ...`: trains an
//! agent headless, then evaluates it greedily on evaluation seeds of its own.
//!
//! With `--json`, one line per finished episode
//! `{"type":"episode","episode":n,"return":…,"length":…,"success":…,"mean_abs_td_error":…,
//! "moving_average_100":…, …what the agent reports (epsilon, alpha, loss…)}` and a final
//! `{"type":"summary","episodes":…,"env_steps":…,"wall_s":…,"eval":{"episodes":…,
//! "mean_return":…,"std_return":…,"success_rate":…},"solved":…}`. `solved` is whether the
//! greedy evaluation's mean return reached the environment's reward threshold (`null`
//! without a threshold or an evaluation). Without `--json`: a progress bar on a terminal
//! and a short summary.
//!
//! Without `--episodes`/`--steps` the agent's default budget for the environment is used
//! (q-learning/sarsa: Taxi 3,000 episodes, FrozenLake 4x4 30,000, FrozenLake 8x8 60,000,
//! CartPole 300, others 1,000), else 500 episodes.

use crate::cli::RunArgs;
use crate::cli::parse_pairs;
use crate::error::Failure;
use crate::rl::agents::{self, Agent, EnvInfo, TrainingBudget};
use crate::rl::envs;
use crate::rl::params::ParamSpec;
use crate::train::{EpisodeRecord, EvalResult, Metrics, Session, SessionConfig};
use std::io::{IsTerminal, Write};
use std::path::Path;
use std::time::Instant;

/// The moving-average window of the per-episode lines (Gymnasium's "solved" window).
const WINDOW: usize = 100;

/// A JSON number (or `null` when not finite).
fn num(x: f64) -> String {
    serde_json::Value::from(x).to_string()
}

fn opt_num(x: Option<f64>) -> String {
    x.map_or_else(|| "null".to_string(), num)
}

fn parse_count(flag: &str, text: &str) -> Result<u64, Failure> {
    text.trim()
        .parse::<u64>()
        .map_err(|_| Failure::bad(format!("{flag} must be a whole number ≥ 0, got `{text}`")))
}

/// One finished episode as a JSON line.
pub fn episode_line(record: &EpisodeRecord, moving_average: f64) -> String {
    let mut line = format!(
        "{{\"type\":\"episode\",\"episode\":{},\"return\":{},\"length\":{},\"success\":{},\"mean_abs_td_error\":{},\"moving_average_100\":{}",
        record.episode,
        num(record.ret),
        record.length,
        record.success,
        opt_num(record.mean_abs_td_error),
        num(moving_average)
    );
    if let Some(loss) = record.mean_loss {
        line.push_str(&format!(",\"loss\":{}", num(loss)));
    }
    // The agent's own numbers, unless they would repeat a key already written.
    const WRITTEN: &[&str] = &[
        "type",
        "episode",
        "return",
        "length",
        "success",
        "mean_abs_td_error",
        "moving_average_100",
        "loss",
    ];
    for (key, value) in record.report.iter().filter(|(k, _)| !WRITTEN.contains(k)) {
        line.push_str(&format!(",{}:{}", serde_json::Value::from(*key), num(*value)));
    }
    line.push('}');
    line
}

fn eval_json(eval: Option<&EvalResult>) -> String {
    match eval {
        None => "null".to_string(),
        Some(e) => format!(
            "{{\"episodes\":{},\"mean_return\":{},\"std_return\":{},\"success_rate\":{},\"mean_length\":{}}}",
            e.episodes,
            num(e.mean_return),
            num(e.std_return),
            num(e.success_rate),
            num(e.mean_length)
        ),
    }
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

/// Reads a file written by `--save`.
fn read_saved(path: &Path) -> Result<serde_json::Value, Failure> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| Failure::bad(format!("cannot read --load file `{}`: {e}", path.display())))?;
    serde_json::from_str(&text).map_err(|e| {
        Failure::bad(format!(
            "--load file `{}` is damaged: it is not valid JSON ({e}); load a file written by `rltutor run --save`",
            path.display()
        ))
    })
}

fn write_file(path: &Path, what: &str, text: &str) -> Result<(), Failure> {
    crate::files::write_atomically(path, text.as_bytes())
        .map_err(|e| Failure::bad(format!("cannot write {what} file `{}`: {e}", path.display())))
}

struct Out {
    lock: std::io::BufWriter<std::io::StdoutLock<'static>>,
    closed: bool,
}

impl Out {
    fn new() -> Self {
        Self {
            lock: std::io::BufWriter::new(std::io::stdout().lock()),
            closed: false,
        }
    }

    /// Writes a line; a closed pipe (`| head`) just stops the output.
    fn line(&mut self, text: &str) {
        if !self.closed && writeln!(self.lock, "{text}").is_err() {
            self.closed = true;
        }
    }

    fn flush(&mut self) {
        if !self.closed && self.lock.flush().is_err() {
            self.closed = true;
        }
    }
}

/// What a lesson contributes to a run: its environment, agent and settings, seed and
/// challenge budget.
struct LessonRun {
    env: String,
    env_args: Vec<(String, String)>,
    agent: String,
    settings: Vec<(String, String)>,
    seed: u64,
    episodes: Option<usize>,
}

fn lesson_run(id: &str, lessons_dir: Option<&Path>) -> Result<LessonRun, Failure> {
    use crate::lesson::{self, model::Goal};
    let lessons = lesson::load_all(lessons_dir).map_err(|e| Failure::bad(e.to_string()))?;
    let found = lesson::find(&lessons, id).map_err(|e| Failure::bad(e.to_string()))?;
    // The setup its challenge is graded in, else the last page's that trains an agent.
    let setup = std::iter::once(found.challenge_setup())
        .chain((0..found.pages.len()).rev().map(|i| found.setup_at(i)))
        .chain(std::iter::once(&found.setup))
        .find(|s| s.agent.is_some())
        .ok_or_else(|| {
            Failure::bad(format!(
                "lesson `{id}` trains no agent (its pages plan with a planner): try `rltutor solve {}`",
                found.setup.env
            ))
        })?;
    let agent = setup.agent.as_ref().expect("found by having one");
    let episodes = match found.challenge.as_ref().map(|c| &c.goal) {
        Some(Goal::Evaluate {
            max_train_episodes: Some(n),
            ..
        }) => Some(*n),
        _ => None,
    };
    Ok(LessonRun {
        env: setup.env.clone(),
        env_args: setup.env_arg_pairs(),
        agent: agent.kind.clone(),
        settings: agent.setting_pairs(),
        seed: setup.seed,
        episodes,
    })
}

/// `rltutor run`. With `--lesson`, the lesson's challenge setup is trained (its env, env
/// args, agent and settings; `--env-arg`/`--set` add to them), for the challenge's
/// training budget unless `--episodes`/`--steps` say otherwise, with the lesson's seed
/// unless `--seed` gives a nonzero one.
pub fn run(mut args: RunArgs, lessons_dir: Option<&Path>) -> Result<(), Failure> {
    let mut lesson_budget = None;
    let mut lesson_settings = Vec::new();
    if let Some(id) = args.lesson.clone() {
        let lesson = lesson_run(&id, lessons_dir)?;
        if args.load.is_some() {
            return Err(Failure::bad(
                "--lesson and --load cannot be combined: a lesson starts a fresh agent",
            ));
        }
        args.env = Some(lesson.env);
        args.agent = Some(lesson.agent);
        args.env_args.env_arg = lesson
            .env_args
            .iter()
            .map(|(k, v)| format!("{k}={v}"))
            .chain(args.env_args.env_arg)
            .collect();
        lesson_settings = lesson.settings;
        if args.seed == 0 {
            args.seed = lesson.seed;
        }
        lesson_budget = lesson.episodes.map(TrainingBudget::Episodes);
    }
    let wants_help = args
        .settings
        .iter()
        .any(|s| s.trim().eq_ignore_ascii_case("help"));
    let settings_text: Vec<String> = args
        .settings
        .iter()
        .filter(|s| !s.trim().eq_ignore_ascii_case("help"))
        .cloned()
        .collect();
    let mut settings = lesson_settings;
    settings.extend(parse_pairs("--set", &settings_text)?);
    let env_args = args.env_args.pairs()?;
    let budget = match (&args.episodes, &args.steps) {
        (Some(n), _) => Some(TrainingBudget::Episodes(parse_count("--episodes", n)? as usize)),
        (None, Some(n)) => Some(TrainingBudget::Steps(parse_count("--steps", n)?)),
        (None, None) => lesson_budget,
    };
    let saved = args.load.as_deref().map(read_saved).transpose()?;
    let load_path = args
        .load
        .as_deref()
        .map(|p| p.display().to_string())
        .unwrap_or_default();

    // The environment: --env, or the one the loaded agent was trained on.
    let (env_id, env_args) = match (&args.env, &saved) {
        (Some(env), _) => (env.clone(), env_args),
        (None, Some(json)) => {
            let id = json["run"]["env"].as_str().or(json["env"]["id"].as_str()).ok_or_else(|| {
                Failure::bad(format!(
                    "--load file `{load_path}` does not say which environment it was trained on; add --env ENV"
                ))
            })?;
            let saved_args: Vec<(String, String)> = json["run"]["env_args"]
                .as_array()
                .map(|pairs| {
                    pairs
                        .iter()
                        .filter_map(|p| Some((p[0].as_str()?.to_string(), p[1].as_str()?.to_string())))
                        .collect()
                })
                .unwrap_or_default();
            (
                id.to_string(),
                if env_args.is_empty() { saved_args } else { env_args },
            )
        }
        (None, None) if wants_help => {
            let kind = args.agent.as_deref().unwrap_or("q-learning");
            return print_help_without_env(kind);
        }
        (None, None) => {
            return Err(Failure::bad(
                "say what to train: --env ENV --agent AGENT (or --lesson LESSON, or --load FILE); `rltutor env list` lists the environments",
            ));
        }
    };
    let env = envs::make(&env_id, &env_args)?;
    let info = EnvInfo::of(env.as_ref());

    let agent: Box<dyn Agent> = match &saved {
        Some(json) => {
            let mut agent = agents::load(json, &info)
                .map_err(|why| Failure::bad(format!("cannot load `{load_path}` for `{}`: {why}", info.id)))?;
            if let Some(kind) = &args.agent
                && !kind.eq_ignore_ascii_case(agent.kind())
            {
                return Err(Failure::bad(format!(
                    "--agent {kind} does not match the loaded file, which holds a `{}` agent",
                    agent.kind()
                )));
            }
            for (name, value) in &settings {
                agent
                    .set_param(name, value)
                    .map_err(|e| Failure::bad(e.to_string()))?;
            }
            agent
        }
        None => {
            let kind = args.agent.as_deref().ok_or_else(|| {
                Failure::bad(format!(
                    "--agent is needed with --env: agents are: {}",
                    agents::AGENT_KINDS.join(", ")
                ))
            })?;
            agents::make(kind, &info, &settings, args.seed).map_err(|e| Failure::bad(e.to_string()))?
        }
    };
    if wants_help {
        print!(
            "{}",
            params_help(agent.kind(), Some(&info.id), &agent.param_specs())
        );
        return Ok(());
    }

    let config = SessionConfig {
        env_id: env_id.clone(),
        env_args: env_args.clone(),
        agent: agent.kind().to_string(),
        settings,
        seed: args.seed,
    };
    let mut session = Session::with_agent(config, agent)?;
    if args.csv.is_some() {
        session.keep_all_episodes();
    }
    let budget = budget.unwrap_or_else(|| session.default_budget());
    let check_every = (!args.no_early_stop)
        .then(|| session.agent().solved_check_every())
        .flatten();
    let report = train(&mut session, budget, check_every, args.json, args.eval_episodes);

    if let Some(path) = &args.csv {
        write_file(path, "--csv", &csv(session.metrics()))?;
    }
    if let Some(path) = &args.save
        && session.diverged().is_none()
    {
        let mut saved = session.agent().save();
        saved["run"] = serde_json::json!({
            "env": env_id,
            "env_args": env_args.iter().map(|(k, v)| [k, v]).collect::<Vec<_>>(),
            "seed": args.seed,
            "episodes": session.metrics().episode_count(),
            "env_steps": session.metrics().total_steps,
        });
        let text = serde_json::to_string_pretty(&saved).expect("agent state is plain JSON") + "\n";
        write_file(path, "--save", &text)?;
    }
    match session.diverged() {
        Some(d) => Err(Failure::Failed(format!("training {d}"))),
        None => {
            if !args.json && report.is_some() {
                print!("{}", report.unwrap_or_default());
            }
            Ok(())
        }
    }
}

fn print_help_without_env(kind: &str) -> Result<(), Failure> {
    let info = EnvInfo {
        id: String::new(),
        observation_space: crate::rl::env::ObservationSpace::Discrete(1),
        n_actions: 2,
        max_abs_reward: Some(1.0),
    };
    let agent = agents::make(kind, &info, &[], 0).map_err(|e| {
        Failure::bad(format!(
            "{e}; add --env ENV to list the hyperparameters of `{kind}` there"
        ))
    })?;
    print!("{}", params_help(agent.kind(), None, &agent.param_specs()));
    Ok(())
}

/// Trains for the budget, printing episode lines (`--json`) or a progress bar (terminal),
/// then evaluates and prints the summary line. Returns the human summary (without `--json`).
fn train(
    session: &mut Session,
    budget: TrainingBudget,
    check_every: Option<u64>,
    json: bool,
    eval_episodes: usize,
) -> Option<String> {
    let start = Instant::now();
    let mut out = Out::new();
    let total = match budget {
        TrainingBudget::Episodes(n) => n as u64,
        TrainingBudget::Steps(n) => n,
    };
    let bar = (!json && std::io::stdout().is_terminal() && total > 0).then(|| {
        let bar = indicatif::ProgressBar::new(total);
        let unit = match budget {
            TrainingBudget::Episodes(_) => "episodes",
            TrainingBudget::Steps(_) => "steps",
        };
        let style = indicatif::ProgressStyle::with_template(&format!(
            "{{wide_bar}} {{pos}}/{{len}} {unit}  {{msg}}  {{elapsed}}"
        ))
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
        bar.set_style(style);
        bar
    });
    let mut steps_done = 0u64;
    let mut episodes_done = 0u64;
    let mut last_check = 0u64;
    let mut stopped_solved = false;
    let finished = |steps: u64, episodes: u64| match budget {
        TrainingBudget::Episodes(n) => episodes >= n as u64,
        TrainingBudget::Steps(n) => steps >= n,
    };
    while !finished(steps_done, episodes_done) {
        let event = match session.step() {
            Ok(event) => event,
            Err(_) => break,
        };
        steps_done += 1;
        if event.episode_end.is_some() {
            episodes_done += 1;
            if let Some(every) = check_every
                && steps_done - last_check >= every
            {
                last_check = steps_done;
                stopped_solved = session.check_solved() == Some(true);
            }
            let metrics = session.metrics();
            let record = metrics.last().expect("an episode just ended");
            let average = metrics.moving_average(WINDOW).unwrap_or(record.ret);
            if json {
                out.line(&episode_line(record, average));
            }
            if let Some(bar) = &bar {
                if matches!(budget, TrainingBudget::Episodes(_)) {
                    bar.set_position(episodes_done);
                }
                if episodes_done.is_multiple_of(10) {
                    bar.set_message(format!("mean({WINDOW}) {average:.2}"));
                }
            }
        }
        if let (Some(bar), TrainingBudget::Steps(_)) = (&bar, budget)
            && steps_done.is_multiple_of(1000)
        {
            bar.set_position(steps_done);
        }
        if stopped_solved {
            break;
        }
    }
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    let train_wall = start.elapsed().as_secs_f64();
    let diverged = session.diverged().cloned();
    let eval = (diverged.is_none() && eval_episodes > 0).then(|| session.evaluate(eval_episodes));
    let wall = start.elapsed().as_secs_f64();
    let threshold = session.env().reward_threshold();
    let solved = match (&eval, threshold) {
        (Some(e), Some(t)) => Some(e.mean_return >= t),
        _ => None,
    };
    let metrics = session.metrics();
    if json {
        let mut line = format!(
            "{{\"type\":\"summary\",\"episodes\":{},\"env_steps\":{},\"wall_s\":{},\"eval\":{},\"solved\":{},\"env\":{},\"agent\":{},\"seed\":{},\"mean_return_100\":{}",
            metrics.episode_count(),
            metrics.total_steps,
            num(wall),
            eval_json(eval.as_ref()),
            solved.map_or("null".to_string(), |s| s.to_string()),
            serde_json::Value::from(session.env().id()),
            serde_json::Value::from(session.agent().kind()),
            session.config().seed,
            opt_num(metrics.mean_return_100()),
        );
        if check_every.is_some() {
            line.push_str(&format!(",\"stopped_when_solved\":{stopped_solved}"));
        }
        if let Some(d) = &diverged {
            line.push_str(&format!(
                ",\"diverged\":{}",
                serde_json::Value::from(d.to_string())
            ));
        }
        line.push('}');
        out.line(&line);
        out.flush();
        return None;
    }
    out.flush();
    let mut text = format!(
        "Trained {} on {} for {} episodes ({} steps) in {:.2} s.\n",
        session.agent().kind(),
        session.env().id(),
        metrics.episode_count(),
        metrics.total_steps,
        train_wall
    );
    if stopped_solved {
        text.push_str(
            "Stopped early: a greedy check on seeds of its own reached the threshold (--no-early-stop trains the whole budget).\n",
        );
    }
    if let Some(avg) = metrics.mean_return_100() {
        text.push_str(&format!(
            "Mean return of the last {} training episodes: {avg:.3}\n",
            metrics.episode_count().min(WINDOW)
        ));
    }
    if let Some(e) = &eval {
        text.push_str(&format!(
            "Greedy evaluation over {} episodes: mean return {:.3} ± {:.3}, success {:.1}%\n",
            e.episodes,
            e.mean_return,
            e.std_return,
            100.0 * e.success_rate
        ));
    }
    if let (Some(s), Some(t)) = (solved, threshold) {
        text.push_str(&format!(
            "Solved (greedy mean ≥ {t}): {}\n",
            if s { "yes" } else { "no" }
        ));
    }
    if diverged.is_some() {
        eprint!("{text}");
        return None;
    }
    Some(text)
}
