//! Helpers shared by the three test binaries (`engine`, `cli`, `tutor`): running the real
//! binary, reading its JSON lines, building a training session, and temporary folders that
//! are removed when the test ends.
#![allow(dead_code)] // each binary uses a different subset

#[path = "../../engine/tests/support/mod.rs"]
mod engine;
pub mod fixtures;
pub mod screen;

pub use engine::*;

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

/// A temporary folder, removed when the returned guard is dropped.
pub fn temp_dir() -> tempfile::TempDir {
    tempfile::Builder::new()
        .prefix("rltutor-test-")
        .tempdir()
        .expect("a temporary folder")
}

/// The start of a script that opens lesson `id` and turns to its last page (where the
/// challenge is), `pages` pages in all.
pub fn script_to_last_page(id: &str, pages: usize) -> String {
    format!(
        "lesson {id}\n{}expect screen \"Page {pages}/{pages}\"\n",
        "key pagedown\n".repeat(pages - 1)
    )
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
