//! Progress per challenge through the binary: a version 1 file (one challenge record per
//! lesson) loads as challenge 1's record, `rltutor progress` shows each challenge of a
//! lesson with several, and `progress export` writes version 2.

use crate::support::{assert_ok, command, temp_dir, text};
use std::path::Path;

fn rltutor(data: &Path, args: &[&str]) -> std::process::Output {
    command()
        .args(args)
        .env("XDG_DATA_HOME", data)
        .env("HOME", data)
        .stdin(std::process::Stdio::null())
        .output()
        .expect("the binary runs")
}

#[test]
fn an_old_progress_file_migrates_to_challenge_one() {
    let dir = temp_dir();
    let data = dir.path();
    let file = data.join("rltutor").join("progress.json");
    std::fs::create_dir_all(file.parent().unwrap()).unwrap();
    std::fs::write(
        &file,
        r#"{"version": 1, "lessons": {"taxi": {"furthest_page": 7, "done": true, "challenge_passed": true, "best_score": 5, "hints_revealed": 2}}}"#,
    )
    .unwrap();
    let out = rltutor(data, &["progress"]);
    assert_ok(&out);
    let shown = text(&out.stdout);
    let taxi: Vec<&str> = shown
        .lines()
        .skip_while(|l| !l.starts_with("taxi"))
        .take(3)
        .collect();
    assert!(taxi[0].contains("done, 1 of 2 passed"), "{shown}");
    assert_eq!(taxi[1].trim(), "challenge 1: passed best 5 hints 2/3", "{shown}");
    assert_eq!(taxi[2].trim(), "challenge 2: not passed", "{shown}");
    // Nothing was moved aside: the old file was read, not refused.
    assert!(
        !text(&out.stderr).contains("could not be read"),
        "{}",
        text(&out.stderr)
    );

    let export = data.join("out.json");
    let out = rltutor(data, &["progress", "export", export.to_str().unwrap()]);
    assert_ok(&out);
    let written: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&export).unwrap()).unwrap();
    assert_eq!(written["version"], rltutor::lesson::progress::PROGRESS_VERSION);
    assert_eq!(written["lessons"]["taxi"]["challenges"][0]["passed"], true);
    assert_eq!(written["lessons"]["taxi"]["challenges"][0]["hints_revealed"], 2);
    assert!(written["lessons"]["taxi"].get("challenge_passed").is_none());
}
