//! Lesson files: the built-in ones are valid and fit the screen; `rltutor lessons check`
//! reports every mistake as FILE:LINE: field; `--lessons-dir` adds and overrides lessons.

use crate::support::{assert_ok, assert_shows, listed, refused, rltutor_in as rltutor, text};
use rltutor::lesson;
use std::path::PathBuf;

fn fixtures(name: &str) -> PathBuf {
    crate::support::fixtures::path("lessons").join(name)
}

#[test]
fn every_builtin_lesson_parses_and_validates() {
    for (name, source) in lesson::builtin_files() {
        if let Err(problems) = lesson::parse(name, source) {
            let shown: Vec<String> = problems.iter().map(|p| p.to_string()).collect();
            panic!("{name} is invalid:\n{}", shown.join("\n"));
        }
    }
    let data_dir = crate::support::temp_dir();
    let data = data_dir.path();
    let out = rltutor(data, &["lessons", "check"]);
    assert_ok(&out);
    let n = lesson::builtin_files().len();
    assert_eq!(text(&out.stdout).trim(), format!("{n} lessons OK"));
}

#[test]
fn builtin_lessons_follow_the_course_conventions() {
    let lessons = lesson::builtin();
    for l in &lessons {
        let last = l.pages.last().expect("a page");
        assert_eq!(last.title, "What you learned", "{}: the last page", l.id);
        assert!(!l.challenges.is_empty(), "{} has a challenge", l.id);
        for challenge in &l.challenges {
            assert_eq!(
                challenge.hints.len(),
                3,
                "{}: a nudge, a concrete hint, the answer",
                l.id
            );
        }
        for (i, page) in l.pages.iter().enumerate() {
            // A page must fit the text pane at 80x24: ~70 columns, about 10 lines.
            let lines: Vec<&str> = page.text.lines().collect();
            assert!(
                lines.len() <= 11,
                "{} page {}: {} lines",
                l.id,
                i + 1,
                lines.len()
            );
            for line in lines {
                assert!(
                    line.chars().count() <= 70,
                    "{} page {} has a line over 70 columns: {line:?}",
                    l.id,
                    i + 1
                );
            }
        }
    }
}

#[test]
fn lessons_check_reports_file_line_and_field_of_every_mistake() {
    let data_dir = crate::support::temp_dir();
    let data = data_dir.path();
    let out = rltutor(data, &["lessons", "check", fixtures("bad").to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stdout));
    let err = text(&out.stderr);
    let dir = fixtures("bad").display().to_string();
    let expect = [
        // A typo'd key, with the key it should be.
        format!("{dir}/typo.toml:8: setup.sed: unknown key `sed` (did you mean `seed`?)"),
        // A typo'd hyperparameter, reported too although the key above already failed.
        format!(
            "{dir}/typo.toml:12: setup.agent.settings.alpah: unknown hyperparameter `alpah` (did you mean `alpha`?)"
        ),
        // A wrong type.
        format!("{dir}/wrong-type.toml:4: order: invalid type: string \"third\", expected a whole number"),
        // Out of range: a setting, an editable bound, a placeholder.
        format!("{dir}/out-of-range.toml:12: setup.agent.settings.alpha: alpha must be a number in"),
        format!(
            "{dir}/out-of-range.toml:8: setup.editable[1].max: max of `gamma` must be in [0, 1], got `2`"
        ),
        format!("{dir}/out-of-range.toml:16: page[1].text: unknown placeholder `{{nonsense}}`"),
    ];
    for line in expect {
        assert!(err.contains(&line), "missing {line:?} in:\n{err}");
    }
}

#[test]
fn a_teachers_lesson_appears_in_the_list_and_can_override_a_builtin() {
    let data_dir = crate::support::temp_dir();
    let data = data_dir.path();
    let good = fixtures("good");
    let out = rltutor(data, &["lessons", "check", good.to_str().unwrap()]);
    assert_ok(&out);
    assert_eq!(text(&out.stdout).trim(), "1 lesson OK");

    let out = rltutor(
        data,
        &["--lessons-dir", good.to_str().unwrap(), "lessons", "--json"],
    );
    assert_ok(&out);
    let list: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let ids: Vec<&str> = list
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l["id"].as_str().unwrap())
        .collect();
    assert!(ids.contains(&"my-walk") && ids.contains(&"taxi"), "{ids:?}");
    let mine = listed(&list, "my-walk");
    assert_eq!(mine["env"], "FrozenLake-v1");
    assert_eq!(mine["agent"], "q-learning");
    assert_eq!(mine["progress"]["done"], false);
    // Sorted by order: my-walk (50) comes after the built-in ones below 50.
    let orders: Vec<u64> = list
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l["order"].as_u64().unwrap())
        .collect();
    assert!(orders.windows(2).all(|w| w[0] <= w[1]), "{orders:?}");

    let over = fixtures("override");
    let out = rltutor(
        data,
        &["--lessons-dir", over.to_str().unwrap(), "lessons", "--json"],
    );
    let list: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let taxis: Vec<&serde_json::Value> = list
        .as_array()
        .unwrap()
        .iter()
        .filter(|l| l["id"] == "taxi")
        .collect();
    assert_eq!(taxis.len(), 1);
    assert_eq!(taxis[0]["title"], "My own taxi lesson");
}

#[test]
fn a_bad_lessons_dir_is_skipped_with_a_notice_and_a_missing_one_refused() {
    let data_dir = crate::support::temp_dir();
    let data = data_dir.path();
    let bad = fixtures("bad");
    // Each broken file is skipped, saying so; the built-in lessons still list.
    let out = rltutor(data, &["--lessons-dir", bad.to_str().unwrap(), "lessons"]);
    assert_eq!(out.status.code(), Some(0));
    assert!(text(&out.stdout).contains("taxi"));
    assert_shows(&out.stderr, &["typo.toml:8: setup.sed"]);
    let out = rltutor(data, &["--lessons-dir", "/no/such/folder", "lessons"]);
    refused(&out, &["/no/such/folder"]);
}

#[test]
fn find_suggests_the_nearest_id() {
    let lessons = lesson::builtin();
    let err = lesson::find(&lessons, "frozenlake").unwrap_err().to_string();
    assert!(err.contains("did you mean `frozen-lake`?"), "{err}");
}
