//! Faults from the fault hunt (issue 17), through the real binary, one test per class:
//! a closed stdout ends every command quietly; every count is capped with the cap named;
//! every file read is size-limited; files are written through symlinks, devices are written
//! to (never replaced) with their real error, and an unwritable `--save` is refused before
//! any training; `progress import` confirms and keeps what it replaces. Bad input is exit 2
//! with a message naming the value and what is accepted, never a panic (101).

use crate::support::words;
use crate::support::{assert_ok, assert_shows, edited_lesson_dir, refused, rltutor_in, run_script_in, text};
use std::path::Path;
use std::process::Stdio;

/// Every plain-output command whose reader has gone ends quietly: exit 0, nothing on
/// stderr. The pipe's read end is closed before the command starts, so its first write
/// fails (no race with a fast reader).
#[cfg(unix)]
#[test]
fn a_closed_stdout_ends_every_command_quietly() {
    let data_dir = crate::support::temp_dir();
    let commands: &[&[&str]] = &[
        &["lessons"],
        &["lessons", "--json"],
        &["lessons", "check"],
        &["progress"],
        &["env", "list"],
        &words("solve GridWorld-4x4 --method value-iteration --gamma 0.9"),
        &["run", "--env", "Taxi-v3", "--agent", "random", "--episodes", "2"],
        &words("run --env Taxi-v3 --agent random --episodes 2 --json"),
        &words("run --env Taxi-v3 --agent q-learning --set help"),
    ];
    for args in commands {
        let (reader, writer) = std::io::pipe().expect("a pipe");
        drop(reader);
        let out = crate::support::command_in(data_dir.path())
            .args(*args)
            .stdin(Stdio::null())
            .stdout(writer)
            .stderr(Stdio::piped())
            .output()
            .expect("the binary runs");
        assert_eq!(out.status.code(), Some(0), "{args:?}: {}", text(&out.stderr));
        assert_eq!(text(&out.stderr), "", "{args:?}");
    }
}

#[test]
fn counts_are_capped_and_signed_numbers_name_their_flag() {
    let data = crate::support::temp_dir();
    let run = ["run", "--env", "Taxi-v3", "--agent", "random", "--episodes", "1"];
    for n in ["18446744073709551615", "1000000000000", "100001", "-1"] {
        let out = rltutor_in(data.path(), &[&run[..], &["--eval-episodes", n]].concat());
        refused(&out, &["--eval-episodes", n, "100000"]);
    }
    let out = rltutor_in(data.path(), &[&run[..], &["--seed", "-1"]].concat());
    refused(&out, &["--seed", "-1", "18446744073709551615"]);
    let out = rltutor_in(
        data.path(),
        &words("solve DiceGame --method value-iteration --gamma -1"),
    );
    refused(&out, &["-1"]);
    assert!(
        !text(&out.stderr).contains("unexpected argument"),
        "{}",
        text(&out.stderr)
    );

    let body = "lesson taxi\ntrain 18446744073709551615 episodes\n";
    let out = run_script_in(data.path(), None, "huge.script", body, &[]);
    refused(&out, &["huge.script:2:", "at most 1000000"]);
}

/// /dev/zero never ends: every command that reads a file the user names stops at its limit.
#[cfg(unix)]
#[test]
fn input_files_are_size_limited() {
    let data = crate::support::temp_dir();
    let out = rltutor_in(data.path(), &["run", "--load", "/dev/zero", "--episodes", "0"]);
    refused(&out, &["--load", "/dev/zero", "not a regular file"]);
    let out = rltutor_in(data.path(), &["progress", "import", "/dev/zero", "--yes"]);
    refused(&out, &["/dev/zero", "larger than 16 MiB"]);
    let out = rltutor_in(data.path(), &["script", "/dev/zero"]);
    refused(&out, &["/dev/zero", "larger than 16 MiB"]);
    let out = run_script_in(data.path(), None, "big.script", vec![b'#'; (16 << 20) + 1], &[]);
    refused(&out, &["big.script", "larger than 16 MiB"]);
}

#[test]
fn a_script_may_start_with_a_byte_order_mark() {
    let data = crate::support::temp_dir();
    let body = "\u{feff}lesson mdp\nexpect screen \"Page 1/\"\n";
    let out = run_script_in(data.path(), None, "bom.script", body, &[]);
    assert_ok(&out);
}

/// `--save` to a folder, to a missing folder: refused at once (no training spent), and
/// nothing left behind; onto a device: written to, never replaced; /dev/full's real error.
#[test]
fn output_paths_are_checked_before_training() {
    let data = crate::support::temp_dir();
    let dir = crate::support::new_folder(data.path(), "out");
    // A budget that would take minutes: the refusal must come first.
    let run = [
        "run",
        "--env",
        "CartPole-v1",
        "--agent",
        "dqn",
        "--steps",
        "100000000",
    ];
    for (path, why) in [
        (dir.to_str().unwrap().to_string(), "folder"),
        (
            dir.join("no/such/agent.json").to_str().unwrap().to_string(),
            "does not exist",
        ),
    ] {
        for flag in ["--save", "--csv"] {
            let start = std::time::Instant::now();
            let out = rltutor_in(data.path(), &[&run[..], &[flag, &path]].concat());
            refused(&out, &[flag, &path, why]);
            assert!(start.elapsed().as_secs() < 60, "refused before training");
        }
    }
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0, "nothing left behind");
}

#[cfg(unix)]
#[test]
fn devices_are_written_to_and_their_errors_are_the_real_ones() {
    let data = crate::support::temp_dir();
    let out = rltutor_in(data.path(), &["progress", "export", "/dev/null"]);
    assert_ok(&out);
    assert!(!std::fs::metadata("/dev/null").unwrap().is_file());
    if Path::new("/dev/full").exists() {
        let out = rltutor_in(data.path(), &["progress", "export", "/dev/full"]);
        refused(&out, &["/dev/full", "No space left on device"]);
        let run = ["run", "--env", "Taxi-v3", "--agent", "random", "--episodes", "1"];
        let out = rltutor_in(data.path(), &[&run[..], &["--save", "/dev/full"]].concat());
        assert_ne!(out.status.code(), Some(0), "{}", text(&out.stderr));
        assert_shows(&out.stderr, &["No space left on device"]);
    }
}

#[cfg(unix)]
#[test]
fn a_symlinked_progress_file_is_written_through() {
    let data = crate::support::temp_dir();
    let folder = data.path().join("rltutor");
    std::fs::create_dir_all(&folder).unwrap();
    let real = data.path().join("synced-progress.json");
    std::fs::write(
        &real,
        "{\"version\": 1, \"lessons\": {\"taxi\": {\"done\": true}}}\n",
    )
    .unwrap();
    std::os::unix::fs::symlink(&real, folder.join("progress.json")).unwrap();
    let out = rltutor_in(data.path(), &["progress", "reset", "taxi", "--yes"]);
    assert_ok(&out);
    let link = std::fs::symlink_metadata(folder.join("progress.json")).unwrap();
    assert!(link.file_type().is_symlink(), "the link is kept");
    assert!(
        !std::fs::read_to_string(&real).unwrap().contains("taxi"),
        "its target was written"
    );
}

#[test]
fn import_confirms_and_keeps_what_it_replaces() {
    let data = crate::support::temp_dir();
    let folder = data.path().join("rltutor");
    std::fs::create_dir_all(&folder).unwrap();
    let saved = "{\"version\": 1, \"lessons\": {\"taxi\": {\"done\": true}}}\n";
    std::fs::write(folder.join("progress.json"), saved).unwrap();
    let empty = data.path().join("empty.json");
    std::fs::write(&empty, "{\"version\": 1}").unwrap();

    let out = rltutor_in(data.path(), &["progress", "import", empty.to_str().unwrap()]);
    refused(&out, &["--yes", "replace"]);
    assert_eq!(
        std::fs::read_to_string(folder.join("progress.json")).unwrap(),
        saved
    );

    let out = rltutor_in(
        data.path(),
        &["progress", "import", empty.to_str().unwrap(), "--yes"],
    );
    assert_ok(&out);
    let kept: Vec<_> = std::fs::read_dir(&folder)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.to_string_lossy().contains("progress.json.replaced-"))
        .collect();
    assert_eq!(kept.len(), 1, "the replaced file is kept aside");
    assert_eq!(std::fs::read_to_string(&kept[0]).unwrap(), saved);
    assert!(text(&out.stdout).contains(&kept[0].display().to_string()));
}

/// A lesson whose id and title hold escape sequences: `lessons` and `progress` show them
/// escaped, never raw (no ESC byte reaches the terminal).
#[test]
fn control_characters_never_reach_the_terminal_raw() {
    let data = crate::support::temp_dir();
    let dir = edited_lesson_dir(data.path(), "02-mdp.toml", "mdp.toml", |good| {
        let title_line = good
            .lines()
            .find(|l| l.starts_with("title"))
            .expect("a title line");
        good.replacen(title_line, "title = \"Evil\\u001b]0;owned\\u0007\\u001b[2J\"", 1)
    });
    let dir_arg = dir.to_str().unwrap();
    for args in [
        &["--lessons-dir", dir_arg, "lessons"][..],
        &["--lessons-dir", dir_arg, "progress"],
    ] {
        let out = rltutor_in(data.path(), args);
        assert!(out.status.success(), "{args:?}: {}", text(&out.stderr));
        assert!(
            !out.stdout.contains(&0x1b) && !out.stdout.contains(&0x07),
            "{args:?}"
        );
    }
    let out = rltutor_in(data.path(), &["--lessons-dir", dir_arg, "lessons"]);
    assert_shows(&out.stdout, &["Evil\\u{1b}]0;owned\\u{7}\\u{1b}[2J"]);
    let out = rltutor_in(data.path(), &["learn", "no\u{1b}[2Jsuch"]);
    refused(&out, &["no\\u{1b}[2Jsuch"]);
    assert!(!out.stderr.contains(&0x1b));
}

/// `run --lesson mdp` points to `solve`; the command it suggests must work as printed.
#[test]
fn the_suggested_solve_command_runs() {
    let data = crate::support::temp_dir();
    let out = rltutor_in(data.path(), &["run", "--lesson", "mdp"]);
    refused(&out, &["rltutor solve DiceGame --method"]);
    let err = text(&out.stderr);
    let command = err
        .split("try `")
        .nth(1)
        .and_then(|r| r.split('`').next())
        .expect("a command");
    let args: Vec<&str> = command.split_whitespace().skip(1).collect();
    let out = rltutor_in(data.path(), &args);
    assert!(out.status.success(), "`{command}`: {}", text(&out.stderr));
}

#[test]
fn a_version_that_is_not_whole_is_named() {
    let data = crate::support::temp_dir();
    let file = data.path().join("v.json");
    std::fs::write(&file, "{\"version\": 1.0, \"lessons\": {}}").unwrap();
    let out = rltutor_in(data.path(), &["progress", "import", file.to_str().unwrap()]);
    refused(&out, &["`version` is 1.0", "whole number"]);
}
