//! Course controls (issue 19): `RLTUTOR_LESSONS_DIR` as well as `--lessons-dir`, `--only`
//! and `RLTUTOR_ONLY`, a broken lesson file skipped with a notice while the rest runs, and
//! lesson versions (a pass of another version is asked again; unversioned progress stays).

use crate::support::{
    assert_ok, assert_shows, command_in, fixtures, listed, refused, rltutor_in, run_script_in, text,
};
use std::path::Path;

fn course() -> std::path::PathBuf {
    fixtures::path("teachers/course")
}

fn ids(out: &std::process::Output) -> Vec<String> {
    assert_ok(out);
    let list: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    list.as_array()
        .unwrap()
        .iter()
        .map(|l| l["id"].as_str().unwrap().to_string())
        .collect()
}

fn with_env(data: &Path, vars: &[(&str, &str)], args: &[&str]) -> std::process::Output {
    let mut command = command_in(data);
    for (k, v) in vars {
        command.env(k, v);
    }
    command.args(args).output().unwrap()
}

/// The ids `rltutor FLAGS... lessons --json` lists with the environment variables `vars`.
fn listed_lessons(data: &Path, vars: &[(&str, &str)], flags: &[&str]) -> Vec<String> {
    ids(&with_env(data, vars, &[flags, &["lessons", "--json"]].concat()))
}

#[test]
fn the_lessons_folder_comes_from_the_flag_or_the_environment() {
    let temp = crate::support::temp_dir();
    let dir = course().display().to_string();
    let by_flag = listed_lessons(temp.path(), &[], &["--lessons-dir", &dir]);
    let by_env = listed_lessons(temp.path(), &[("RLTUTOR_LESSONS_DIR", &dir)], &[]);
    assert!(by_flag.contains(&"lake-course".to_string()), "{by_flag:?}");
    assert_eq!(by_flag, by_env);
    // The flag wins over the variable.
    let other = fixtures::path("lessons/good").display().to_string();
    let both = listed_lessons(
        temp.path(),
        &[("RLTUTOR_LESSONS_DIR", &other)],
        &["--lessons-dir", &dir],
    );
    assert_eq!(both, by_flag);
}

#[test]
fn only_shows_the_course_lessons() {
    let temp = crate::support::temp_dir();
    let dir = course().display().to_string();
    let only = listed_lessons(
        temp.path(),
        &[],
        &["--lessons-dir", &dir, "--only", "lake-course,taxi"],
    );
    assert_eq!(only, ["taxi", "lake-course"]);
    let by_env = listed_lessons(
        temp.path(),
        &[("RLTUTOR_LESSONS_DIR", &dir), ("RLTUTOR_ONLY", "lake-course")],
        &[],
    );
    assert_eq!(by_env, ["lake-course"]);
    // A lesson outside the course cannot be opened, and a mistyped id is named.
    let out = rltutor_in(
        temp.path(),
        &["--only", "taxi", "run", "--lesson", "mdp", "--episodes", "1"],
    );
    refused(&out, &["unknown lesson `mdp`"]);
    let out = rltutor_in(temp.path(), &["--only", "taxy", "lessons"]);
    refused(&out, &["unknown lesson `taxy` (did you mean `taxi`?)"]);
}

/// `lessons verify` keeps to the course too: with `--only`, only those lessons' claims run
/// (it verified every lesson, minutes of neural training, before).
#[test]
fn verify_runs_only_the_course_lessons() {
    let temp = crate::support::temp_dir();
    let out = rltutor_in(temp.path(), &["--only", "mdp", "lessons", "verify", "--quick"]);
    let shown = text(&out.stdout);
    assert!(out.status.success(), "{shown}{}", text(&out.stderr));
    let verified: Vec<&str> = shown
        .lines()
        .filter(|l| l.contains("claims hold") && l.contains('/'))
        .filter_map(|l| l.split_whitespace().next())
        .collect();
    assert_eq!(verified, ["mdp"], "{shown}");
    let out = rltutor_in(temp.path(), &["--only", "taxy", "lessons", "verify"]);
    refused(&out, &["unknown lesson `taxy` (did you mean `taxi`?)"]);
}

#[test]
fn a_broken_file_is_skipped_with_a_notice_and_the_rest_runs() {
    let temp = crate::support::temp_dir();
    let dir = crate::support::new_folder(temp.path(), "course");
    std::fs::copy(course().join("lake-course.toml"), dir.join("lake-course.toml")).unwrap();
    std::fs::write(dir.join("broken.toml"), "id = \"broken\"\ntitle = \"unclosed\n").unwrap();
    let dir = dir.display().to_string();
    let out = rltutor_in(temp.path(), &["--lessons-dir", &dir, "lessons", "--json"]);
    let stderr = text(&out.stderr);
    let listed_ids = ids(&out);
    assert!(listed_ids.contains(&"lake-course".to_string()) && !listed_ids.contains(&"broken".to_string()));
    assert!(
        stderr.contains("skipped the lesson file") && stderr.contains("broken.toml:2"),
        "{stderr}"
    );
    // A script over the course still runs.
    let body = "lesson lake-course\nexpect screen \"Train it\"\n";
    let out = run_script_in(temp.path(), Some(&dir), "s.script", body, &[]);
    assert_ok(&out);
    // `lessons check` reports the problem (exit 2) and says the tutor skips the file.
    let out = rltutor_in(temp.path(), &["lessons", "check", &dir]);
    assert_eq!(out.status.code(), Some(2));
    assert_shows(&out.stdout, &["1 lesson OK; the tutor skips"]);
    assert_shows(&out.stdout, &["broken.toml"]);
    assert_shows(&out.stderr, &["broken.toml:2"]);
}

#[test]
fn a_new_lesson_version_asks_again_and_unversioned_progress_stays() {
    let temp = crate::support::temp_dir();
    let data = temp.path();
    let alice = fixtures::path("teachers/exports/alice.json")
        .display()
        .to_string();
    let out = rltutor_in(data, &["progress", "import", "--yes", &alice]);
    assert_ok(&out);
    let passed = |dir: &str| -> bool {
        let out = rltutor_in(data, &["--lessons-dir", dir, "lessons", "--json"]);
        assert_ok(&out);
        let list: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        listed(&list, "lake-course")["progress"]["challenges"][0]["passed"]
            .as_bool()
            .unwrap()
    };
    assert!(passed(&course().display().to_string()));
    // Version 2 of the lesson: the pass of version 1 is asked again.
    let v2 = data.join("v2");
    std::fs::create_dir(&v2).unwrap();
    let text_v1 = std::fs::read_to_string(course().join("lake-course.toml")).unwrap();
    std::fs::write(
        v2.join("lake-course.toml"),
        text_v1.replace("version = \"1\"", "version = \"2\""),
    )
    .unwrap();
    assert!(!passed(&v2.display().to_string()));
    // Without a version in the lesson and none in the progress, a pass stays passed.
    let unversioned = data.join("unversioned");
    std::fs::create_dir(&unversioned).unwrap();
    std::fs::write(
        unversioned.join("lake-course.toml"),
        text_v1.replace("version = \"1\"\n", ""),
    )
    .unwrap();
    let old = r#"{"version": 2, "lessons": {"lake-course": {"furthest_page": 1, "challenges": [{"passed": true, "best_score": 1.0}]}}}"#;
    let old_file = data.join("old.json");
    std::fs::write(&old_file, old).unwrap();
    let out = rltutor_in(data, &["progress", "import", "--yes", old_file.to_str().unwrap()]);
    assert_ok(&out);
    assert!(passed(&unversioned.display().to_string()));
    assert!(
        !passed(&course().display().to_string()),
        "a versioned lesson does not take an unversioned pass"
    );
}

#[test]
fn lessons_check_notes_a_lesson_that_replaces_a_builtin_one() {
    let temp = crate::support::temp_dir();
    let over = fixtures::path("lessons/override").display().to_string();
    let out = rltutor_in(temp.path(), &["lessons", "check", &over]);
    assert_ok(&out);
    assert_shows(
        &out.stdout,
        &["note: lesson `taxi` replaces the built-in lesson with that id"],
    );
}
