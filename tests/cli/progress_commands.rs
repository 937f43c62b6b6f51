//! Saved progress through the binary: a damaged file is moved aside and reported, export
//! and import round-trip, a damaged import is refused without touching the saved file,
//! reset asks (or refuses without a terminal). Each test has its own XDG_DATA_HOME.

use crate::support::{assert_ok, assert_shows, listed, refused, rltutor_in as rltutor, text};
use rltutor::lesson::progress::{Progress, ProgressStore};
use std::path::{Path, PathBuf};

fn progress_file(data: &Path) -> PathBuf {
    data.join("rltutor").join("progress.json")
}

fn files_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

fn some_progress() -> Progress {
    let mut p = Progress::default();
    p.mark_page_seen("taxi", 4);
    p.mark_done("frozen-lake");
    p.mark_challenge_passed("frozen-lake", 0, 0.74);
    p.reveal_hints("frozen-lake", 0, 2);
    p
}

/// A data folder holding [`some_progress`], and the saved file's text.
fn saved_progress() -> (tempfile::TempDir, String) {
    let data_dir = crate::support::temp_dir();
    let file = progress_file(data_dir.path());
    ProgressStore::at(file.clone()).save(&some_progress()).unwrap();
    let saved = std::fs::read_to_string(file).unwrap();
    (data_dir, saved)
}

#[test]
fn a_damaged_file_is_moved_aside_reported_and_the_commands_start_fresh() {
    let data_dir = crate::support::temp_dir();
    let data = data_dir.path();
    let file = progress_file(data);
    std::fs::create_dir_all(file.parent().unwrap()).unwrap();
    let damaged = "{\"version\": 1, \"lessons\": {\"taxi\": {\"done\": tru";
    std::fs::write(&file, damaged).unwrap();

    let out = rltutor(data, &["progress"]);
    assert_ok(&out);
    let err = text(&out.stderr);
    assert!(
        err.contains("could not be read") && err.contains("progress.json.damaged-"),
        "{err}"
    );
    assert_shows(&out.stdout, &["taxi             new"]);

    // Kept, never deleted, under the name the notice gave.
    let names = files_in(file.parent().unwrap());
    assert_eq!(names.len(), 1, "{names:?}");
    assert!(names[0].starts_with("progress.json.damaged-"));
    assert!(err.contains(&names[0]), "{err}");
    assert_eq!(
        std::fs::read_to_string(file.with_file_name(&names[0])).unwrap(),
        damaged
    );

    // The next run finds nothing wrong.
    let out = rltutor(data, &["lessons"]);
    assert!(out.status.success());
    assert!(text(&out.stderr).is_empty(), "{}", text(&out.stderr));
}

#[test]
fn progress_survives_save_and_reopen_and_is_shown() {
    let data_dir = crate::support::temp_dir();
    let data = data_dir.path();
    let store = ProgressStore::at(progress_file(data));
    store.save(&some_progress()).unwrap();
    let (reopened, notice) = ProgressStore::at(progress_file(data)).load().unwrap();
    assert_eq!(reopened, some_progress());
    assert_eq!(notice, None);

    let out = rltutor(data, &["progress"]);
    assert_ok(&out);
    let shown = text(&out.stdout);
    assert!(shown.contains("frozen-lake      done, 1 of 2 passed"), "{shown}");
    assert!(
        shown.contains("best 0.74") && shown.contains("hints 2/3"),
        "{shown}"
    );
    assert!(shown.contains("taxi             page 5/"), "{shown}");

    let out = rltutor(data, &["lessons", "--json"]);
    let list: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let lake = listed(&list, "frozen-lake");
    // One of its two challenges passed: not all of them.
    assert_eq!(lake["progress"]["challenge_passed"], false);
    assert_eq!(lake["progress"]["challenges"][0]["passed"], true);
    assert_eq!(lake["progress"]["challenges"][0]["best_score"], 0.74);
}

#[test]
fn export_then_import_round_trips_and_leaves_no_temp_files() {
    let (data_dir, saved) = saved_progress();
    let data = data_dir.path();
    let exported = data.join("exported.json");

    let out = rltutor(data, &["progress", "export", exported.to_str().unwrap()]);
    assert_ok(&out);
    let out = rltutor(data, &["progress", "reset", "--yes"]);
    assert_ok(&out);
    let (after_reset, _) = ProgressStore::at(progress_file(data)).load().unwrap();
    assert_eq!(after_reset, Progress::default());

    let out = rltutor(data, &["progress", "import", exported.to_str().unwrap()]);
    assert_ok(&out);
    assert_eq!(std::fs::read_to_string(progress_file(data)).unwrap(), saved);
    assert_eq!(files_in(&data.join("rltutor")), vec!["progress.json".to_string()]);
}

#[test]
fn a_damaged_import_is_refused_and_changes_nothing() {
    let (data_dir, saved) = saved_progress();
    let data = data_dir.path();
    for (name, content) in [
        ("truncated.json", "{\"version\": 1, \"lessons\": {"),
        (
            "stranger.json",
            "{\"version\": 1, \"lessons\": {\"taxi\": {\"finished\": true}}}",
        ),
        ("future.json", "{\"version\": 7, \"lessons\": {}}"),
    ] {
        let bad = data.join(name);
        std::fs::write(&bad, content).unwrap();
        let out = rltutor(data, &["progress", "import", bad.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(2), "{name}");
        let err = text(&out.stderr);
        assert!(err.contains("refusing to import") && err.contains(name), "{err}");
        assert_eq!(
            std::fs::read_to_string(progress_file(data)).unwrap(),
            saved,
            "{name}"
        );
    }
    let out = rltutor(data, &["progress", "import", "/no/such/file.json"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn reset_without_a_terminal_needs_yes_and_checks_the_id() {
    let (data_dir, saved) = saved_progress();
    let data = data_dir.path();

    let out = rltutor(data, &["progress", "reset"]);
    refused(&out, &["--yes"]);
    assert_eq!(std::fs::read_to_string(progress_file(data)).unwrap(), saved);

    let out = rltutor(data, &["progress", "reset", "taxy", "--yes"]);
    refused(&out, &["did you mean `taxi`?"]);

    let out = rltutor(data, &["progress", "reset", "taxi", "--yes"]);
    assert_ok(&out);
    let (left, _) = ProgressStore::at(progress_file(data)).load().unwrap();
    assert_eq!(left.get("taxi").furthest_page, None);
    assert!(left.get("frozen-lake").challenge(0).passed);
}
