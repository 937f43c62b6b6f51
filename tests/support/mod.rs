//! Helpers shared by the three test binaries (`engine`, `cli`, `tutor`): running the real
//! binary, reading its JSON lines, building a training session, and temporary folders that
//! are removed when the test ends.
#![allow(dead_code)] // each binary uses a different subset

pub mod fixtures;
pub mod screen;

use rltutor::train::{Session, SessionConfig};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A `Command` for the `rltutor` binary under test.
pub fn command() -> Command {
    Command::new(env!("CARGO_BIN_EXE_rltutor"))
}

/// A `Command` for the binary with `data` as its data folder and home, so that nothing it
/// saves or reads touches the user's.
pub fn command_in(data: &Path) -> Command {
    let mut command = command();
    command.env("XDG_DATA_HOME", data).env("HOME", data);
    command
}

/// Runs `rltutor ARGS` with `data` as its data folder and home.
pub fn rltutor_in(data: &Path, args: &[&str]) -> Output {
    command_in(data)
        .args(args)
        .output()
        .expect("the rltutor binary runs")
}

/// Runs `rltutor ARGS` and returns what it printed and its exit status.
pub fn rltutor(args: &[&str]) -> Output {
    command().args(args).output().expect("the rltutor binary runs")
}

/// Runs `rltutor ARGS`, which must succeed, and returns its standard output.
pub fn stdout_of(args: &[&str]) -> String {
    let out = rltutor(args);
    assert!(
        out.status.success(),
        "rltutor {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("UTF-8 output")
}

/// The JSON lines a successful run printed.
pub fn lines(out: &Output) -> Vec<serde_json::Value> {
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: {l}")))
        .collect()
}

/// The element of a JSON list whose `id` is `id` (`lessons --json`, `env list --json`).
pub fn listed<'a>(list: &'a serde_json::Value, id: &str) -> &'a serde_json::Value {
    let items = list.as_array().expect("a JSON list");
    items
        .iter()
        .find(|item| item["id"] == id)
        .unwrap_or_else(|| panic!("no `{id}` in {list}"))
}

/// A JSON value as a Rust one (`Vec<f64>` of a list of numbers), or a panic naming it.
pub fn of_json<T: serde::de::DeserializeOwned>(value: &serde_json::Value) -> T {
    serde_json::from_value(value.clone()).unwrap_or_else(|e| panic!("{e}: {value}"))
}

/// Standard output or error as text.
pub fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// A new empty folder `name` in `parent`.
pub fn new_folder(parent: &Path, name: &str) -> PathBuf {
    let dir = parent.join(name);
    std::fs::create_dir(&dir).unwrap();
    dir
}

/// Runs `rltutor run --load SAVE --episodes 0 --eval-episodes 1 EXTRA...` (the saved agent
/// loaded and evaluated once, untrained) with `data` as its data folder.
pub fn run_loaded(data: &Path, save: &Path, extra: &[&str]) -> Output {
    let load = [
        "run",
        "--load",
        save.to_str().unwrap(),
        "--episodes",
        "0",
        "--eval-episodes",
        "1",
    ];
    rltutor_in(data, &[&load[..], extra].concat())
}

/// Writes `body` to the script file `data/NAME` and runs `rltutor [--lessons-dir DIR] script
/// FILE [EXTRA...]` with `data` as its data folder.
pub fn run_script_in(
    data: &Path,
    lessons_dir: Option<&str>,
    name: &str,
    body: impl AsRef<[u8]>,
    extra: &[&str],
) -> Output {
    let file = data.join(name);
    std::fs::write(&file, body).unwrap();
    let mut args = match lessons_dir {
        Some(dir) => vec!["--lessons-dir", dir],
        None => Vec::new(),
    };
    args.extend(["script", file.to_str().unwrap()]);
    args.extend_from_slice(extra);
    rltutor_in(data, &args)
}

/// A folder `lessons` in `data` holding one lesson file, `name`: the built-in lesson file
/// `lessons/BUILTIN` as `edit` changes it. The folder is what `--lessons-dir` takes.
pub fn edited_lesson_dir(
    data: &Path,
    builtin: &str,
    name: &str,
    edit: impl FnOnce(&str) -> String,
) -> PathBuf {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("lessons")
        .join(builtin);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let dir = new_folder(data, "lessons");
    std::fs::write(dir.join(name), edit(&text)).unwrap();
    dir
}

/// Asserts that a command succeeded, printing its stderr if not.
#[track_caller]
pub fn assert_ok(out: &Output) {
    assert!(out.status.success(), "{}", text(&out.stderr));
}

/// Asserts that a command ended with exit `code` and a message on stderr that contains
/// every one of `names`.
#[track_caller]
pub fn assert_exit(out: &Output, code: i32, names: &[&str]) {
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(code), "exit {code} expected: {err}");
    for name in names {
        assert!(err.contains(name), "`{name}` is named: {err}");
    }
}

/// Asserts that a command refused its input: exit 2, no panic, and a message on stderr that
/// contains every one of `names`.
#[track_caller]
pub fn refused(out: &Output, names: &[&str]) {
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "exit 2 expected: {err}");
    assert!(!err.contains("panicked"), "{err}");
    for name in names {
        assert!(err.contains(name), "`{name}` is named: {err}");
    }
}

/// Asserts that `shown` (a command's stdout or stderr) contains every one of `needles`,
/// printing it whole if not.
#[track_caller]
pub fn assert_shows(shown: &[u8], needles: &[&str]) {
    let shown = text(shown);
    for needle in needles {
        assert!(shown.contains(needle), "`{needle}` is not shown in:\n{shown}");
    }
}

/// Asserts that `error`'s message names every one of `needles`.
#[track_caller]
pub fn assert_mentions(error: impl ToString, needles: &[&str]) {
    let text = error.to_string();
    for needle in needles {
        assert!(text.contains(needle), "`{needle}` is not named in: {text}");
    }
}

/// The session's agent saved (as JSON text) and loaded again on a fresh `env`; checked to
/// evaluate like the original (`episodes` greedy episodes seeded `eval_seed`) and then, fed
/// the session's next `steps` experiences, to act like it. Returns the loaded agent, for
/// the caller to compare what it kept.
pub fn assert_reloads_exactly(
    s: &mut Session,
    env: &str,
    (eval_seed, episodes): (u64, usize),
    steps: usize,
) -> Box<dyn rltutor::rl::agents::Agent> {
    let text = serde_json::to_string(&s.agent().save()).unwrap();
    let env = rltutor::rl::envs::make(env, &[]).unwrap();
    let info = rltutor::rl::agents::EnvInfo::of(env.as_ref());
    let mut loaded = rltutor::rl::agents::load(&serde_json::from_str(&text).unwrap(), &info).unwrap();
    let a = rltutor::train::evaluate(env.as_ref(), s.agent_mut(), eval_seed, episodes);
    let b = rltutor::train::evaluate(env.as_ref(), loaded.as_mut(), eval_seed, episodes);
    assert_eq!(a.returns, b.returns);
    for _ in 0..steps {
        let e = s.step().unwrap().experience;
        assert_eq!(loaded.act(&e.obs), e.action);
        loaded.observe(&e).unwrap();
    }
    loaded
}

/// `(name, value)` pairs as the owned strings a `SessionConfig` takes.
pub fn pairs(items: &[(&str, &str)]) -> Vec<(String, String)> {
    items
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect()
}

/// A training session of `agent` on `env` with `settings`, seeded with `seed`.
pub fn session(env: &str, agent: &str, settings: &[(&str, &str)], seed: u64) -> Session {
    Session::new(SessionConfig {
        load: None,
        env_id: env.to_string(),
        env_args: Vec::new(),
        agent: agent.to_string(),
        settings: pairs(settings),
        seed,
    })
    .unwrap_or_else(|e| panic!("{agent} on {env}: {e}"))
}

/// Whether the session has stopped learning: its solved check found the agent solved.
pub fn learning_stopped(s: &Session) -> bool {
    s.stopped_solved()
}

/// A temporary folder, removed when the returned guard is dropped.
pub fn temp_dir() -> tempfile::TempDir {
    tempfile::Builder::new()
        .prefix("rltutor-test-")
        .tempdir()
        .expect("a temporary folder")
}

/// The info of a one-dimensional test environment ("a line"): observations in [−1, 1],
/// two actions, rewards of at most 1.
pub fn line_info() -> rltutor::rl::agents::EnvInfo {
    rltutor::rl::agents::EnvInfo {
        id: "test-line".to_string(),
        observation_space: rltutor::rl::env::ObservationSpace::Box {
            low: vec![-1.0],
            high: vec![1.0],
        },
        n_actions: 2,
        max_abs_reward: Some(1.0),
        image: None,
        legal_actions: None,
    }
}

/// Sets each `(name, value)` on `agent`, panicking with the error if one is refused.
pub fn set_all(agent: &mut dyn rltutor::rl::agents::Agent, settings: &[(&str, &str)]) {
    for (name, value) in settings {
        agent
            .set_param(name, value)
            .unwrap_or_else(|e| panic!("{name} = {value}: {e}"));
    }
}

/// Asserts that an agent's hyperparameters agree with themselves: its values are listed in
/// the order of its specs, every spec has a doc line, and every default parses back to itself.
#[track_caller]
pub fn assert_specs_agree(agent: &dyn rltutor::rl::agents::Agent) {
    let specs = agent.param_specs();
    let names: Vec<&str> = specs.iter().map(|s| s.name).collect();
    let values: Vec<&str> = agent.param_values().iter().map(|(n, _)| *n).collect();
    assert_eq!(names, values);
    for spec in &specs {
        assert!(!spec.doc.is_empty(), "{} has no doc line", spec.name);
        assert_eq!(
            spec.parse(&spec.default.to_string()).as_ref(),
            Ok(&spec.default),
            "{}",
            spec.name
        );
    }
}

/// The names in the last episode's report (`entropy`, `loss`, ...).
pub fn last_report_names(s: &Session) -> Vec<&'static str> {
    s.metrics()
        .recent()
        .last()
        .expect("an episode has ended")
        .report
        .iter()
        .map(|r| r.0)
        .collect()
}
/// The start of a script that opens lesson `id` and turns to its last page (where the
/// challenge is), `pages` pages in all.
pub fn script_to_last_page(id: &str, pages: usize) -> String {
    format!(
        "lesson {id}\n{}expect screen \"Page {pages}/{pages}\"\n",
        "key pagedown\n".repeat(pages - 1)
    )
}

/// The words of a command line, split at white space: `rltutor(&words("env list --json"))`
/// keeps a command on one line (for arguments that contain no spaces).
pub fn words(line: &str) -> Vec<&str> {
    line.split_whitespace().collect()
}

/// Whether `a` and `b` agree to `tol`, relative to their size (absolute near zero).
pub fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + a.abs().max(b.abs()))
}

/// Central differences with step `h`: `(f(p + h·e_i) − f(p − h·e_i)) / 2h` for every `i`.
pub fn central_differences(p: &[f64], h: f64, mut f: impl FnMut(&[f64]) -> f64) -> Vec<f64> {
    let mut probe = p.to_vec();
    (0..p.len())
        .map(|i| {
            probe[i] = p[i] + h;
            let up = f(&probe);
            probe[i] = p[i] - h;
            let down = f(&probe);
            probe[i] = p[i];
            (up - down) / (2.0 * h)
        })
        .collect()
}

/// Every analytic gradient [`close`] to its numeric one; `what` names them in a failure.
pub fn assert_gradients(what: &str, analytic: &[f64], numeric: &[f64], tol: f64) {
    assert_eq!(
        analytic.len(),
        numeric.len(),
        "{what}: as many gradients as parameters"
    );
    for (i, (a, n)) in analytic.iter().zip(numeric).enumerate() {
        assert!(close(*a, *n, tol), "{what} {i}: analytic {a}, numeric {n}");
    }
}

/// Plays `episodes` episodes of `agent` learning on `env` (episode `i` reset with seed
/// `9 + i`), calling `end_episode` after each; returns every action taken.
pub fn play_episodes(
    agent: &mut dyn rltutor::rl::agents::Agent,
    env: &mut dyn rltutor::rl::env::Env,
    episodes: usize,
) -> Vec<usize> {
    let mut actions = Vec::new();
    for episode in 0..episodes {
        let mut obs = env.reset(Some(9 + episode as u64));
        loop {
            let action = agent.act(&obs);
            actions.push(action);
            let step = env.step(action).unwrap();
            let experience = rltutor::rl::agents::Experience {
                obs,
                action,
                reward: step.reward,
                next_obs: step.obs,
                terminated: step.terminated,
                truncated: step.truncated,
            };
            agent.observe(&experience).unwrap();
            obs = step.obs;
            if step.terminated || step.truncated {
                agent.end_episode();
                break;
            }
        }
    }
    actions
}

/// The tutor with one lesson, parsed from `toml` (its file name in messages `file`), open on
/// its first page: trained inline, progress kept in memory.
pub fn app_with_lesson(file: &str, toml: &str) -> rltutor::app::App {
    let lesson = rltutor::lesson::parse(file, toml).expect("the test lesson parses");
    let id = lesson.id.clone();
    let mut app = rltutor::app::App::new(
        vec![lesson],
        rltutor::app::Driver::Inline,
        rltutor::app::ProgressLink::in_memory(),
    );
    app.open_lesson_id(&id).unwrap();
    app
}
