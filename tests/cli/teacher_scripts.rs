//! Scripts for teachers (issue 19): `expect refused set`, `expect metric` on the agent's
//! own numbers (`Q(s,a)`, `episode_length`), `--seeds` with its k/n, and `script DIR`.

use crate::support::{assert_exit, assert_ok, fixtures, refused, rltutor_in, run_script_in, text};
use std::path::Path;

fn run_script(dir: &Path, body: &str, extra: &[&str]) -> std::process::Output {
    let course = fixtures::path("teachers/course").display().to_string();
    run_script_in(dir, Some(&course), "t.script", body, extra)
}

#[test]
fn refusals_can_be_expected() {
    let temp = crate::support::temp_dir();
    let ok = "lesson lake-course\nexpect refused set alpha 2\nexpect refused set gamma 0.5\nexpect refused set epsilon_decay 0.5\nexpect metric alpha == 0.1\n";
    let out = run_script(temp.path(), ok, &[]);
    assert_ok(&out);
    let out = run_script(
        temp.path(),
        "lesson lake-course\nexpect refused set alpha 0.5\n",
        &[],
    );
    assert_exit(
        &out,
        1,
        &["t.script:2: expected the panel to refuse `alpha 0.5`, and it accepted it"],
    );
    let out = run_script(temp.path(), "expect refused set alpha 2\n", &[]);
    assert_eq!(out.status.code(), Some(2), "no lesson open: not a refusal");
    let out = run_script(temp.path(), "lesson lake-course\nexpect refused alpha 2\n", &[]);
    refused(&out, &["expect refused set PARAM VALUE"]);
}

#[test]
fn the_agents_own_numbers_can_be_expected() {
    let temp = crate::support::temp_dir();
    // On a 40-column screen the Q-table is cut, but Q(s,a) still reads it: state 14's
    // right (2) leads to the goal.
    let body = "size 40x20\nlesson lake-course\nset alpha 0.9\nset epsilon_decay 0.95\ntrain 300 episodes\nexpect metric Q(14,2) > 0.5\n";
    let out = run_script(temp.path(), body, &[]);
    assert_ok(&out);
    // A metric name that is not one is refused before anything runs.
    let out = run_script(temp.path(), "lesson lake-course\nexpect metric Q(x,1) > 0\n", &[]);
    assert_eq!(out.status.code(), Some(2));
    let body = "lesson lake-course\nset alpha 0.9\nset epsilon_decay 0.95\ntrain 300 episodes\nexpect metric episode_length == 6\n";
    let out = run_script(temp.path(), body, &[]);
    assert_ok(&out);
}

#[test]
fn seeds_run_the_script_on_each_and_count_the_passes() {
    let temp = crate::support::temp_dir();
    let out = run_script(
        temp.path(),
        "lesson lake-course\nexpect metric seed >= 3\n",
        &["--seeds", "2-5"],
    );
    let shown = text(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{shown}");
    assert!(
        shown.contains("FAIL  ") && shown.contains("(seed 2): ") && shown.contains("ok    "),
        "{shown}"
    );
    assert!(shown.trim_end().ends_with("3/4 passed (4 seeds)"), "{shown}");
    let out = run_script(
        temp.path(),
        "lesson lake-course\nexpect metric seed >= 3\n",
        &["--seeds", "3,9"],
    );
    assert!(out.status.success(), "{}", text(&out.stdout));
    let out = run_script(temp.path(), "menu\n", &["--seeds", "5-2"]);
    refused(&out, &["--seeds `5-2`"]);
}

#[test]
fn a_folder_of_scripts_runs_with_a_summary() {
    let temp = crate::support::temp_dir();
    let dir = crate::support::new_folder(temp.path(), "scripts");
    std::fs::write(
        dir.join("a.script"),
        "lesson lake-course\nexpect screen \"Train it\"\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("b.script"),
        "lesson lake-course\nexpect screen \"Not there\"\n",
    )
    .unwrap();
    std::fs::write(dir.join("notes.txt"), "not a script").unwrap();
    let course = fixtures::path("teachers/course").display().to_string();
    let out = rltutor_in(
        temp.path(),
        &["--lessons-dir", &course, "script", dir.to_str().unwrap()],
    );
    let shown = text(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{shown}");
    assert!(shown.contains("ok    ") && shown.contains("a.script"), "{shown}");
    assert!(
        shown.contains("FAIL  ") && shown.contains("b.script:2: expected the screen to show"),
        "{shown}"
    );
    assert!(shown.trim_end().ends_with("1/2 passed"), "{shown}");
    std::fs::remove_file(dir.join("b.script")).unwrap();
    let out = rltutor_in(
        temp.path(),
        &["--lessons-dir", &course, "script", dir.to_str().unwrap()],
    );
    assert!(out.status.success(), "{}", text(&out.stdout));
}
