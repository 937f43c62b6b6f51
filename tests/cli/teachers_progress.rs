//! Verifiable passes (issue 19): a pass made by a real run of the tutor re-runs to the same
//! result; a forged score, edited settings, another lesson version, an impossible page or a
//! seed the page does not use do not verify, and the message names the lesson; an export
//! from before pass records is "unverifiable (old format)". Also `progress import --merge`.

use crate::support::{assert_ok, assert_shows, fixtures, refused, rltutor_in, text};
use serde_json::Value;
use std::path::{Path, PathBuf};

fn course() -> String {
    fixtures::path("teachers/course").display().to_string()
}

/// A genuine export, made now by running alice's script (the same commands a student types).
fn genuine_export(dir: &Path) -> PathBuf {
    let script = std::fs::read_to_string(fixtures::path("teachers/scripts/alice.script")).unwrap();
    let out_file = dir.join("alice.json");
    let script = script.replace(
        "save progress tests/fixtures/teachers/exports/alice.json",
        &format!("save progress {}", out_file.display()),
    );
    let script_file = dir.join("alice.script");
    std::fs::write(&script_file, script).unwrap();
    let out = rltutor_in(
        dir,
        &[
            "--lessons-dir",
            &course(),
            "script",
            script_file.to_str().unwrap(),
        ],
    );
    assert_ok(&out);
    out_file
}

fn verify(data: &Path, file: &Path) -> std::process::Output {
    rltutor_in(
        data,
        &[
            "--lessons-dir",
            &course(),
            "progress",
            "verify",
            file.to_str().unwrap(),
        ],
    )
}

/// `file` with `edit` applied to its JSON, written beside it as `name`.
fn forged(file: &Path, name: &str, edit: impl FnOnce(&mut Value)) -> PathBuf {
    let mut json: Value = serde_json::from_str(&std::fs::read_to_string(file).unwrap()).unwrap();
    edit(&mut json);
    let path = file.with_file_name(name);
    std::fs::write(&path, serde_json::to_string_pretty(&json).unwrap()).unwrap();
    path
}

fn first_pass(json: &mut Value) -> &mut Value {
    &mut json["lessons"]["lake-course"]["passes"][0]
}

#[test]
fn a_genuine_pass_verifies_and_forged_ones_do_not() {
    let temp = crate::support::temp_dir();
    let dir = temp.path();
    let genuine = genuine_export(dir);
    let out = verify(dir, &genuine);
    let shown = text(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{shown}{}", text(&out.stderr));
    assert!(
        shown.contains("lake-course challenge 1: verified (success_rate = 1)"),
        "{shown}"
    );
    assert!(
        shown.contains("lake-course challenge 2: verified (answered 6)"),
        "{shown}"
    );
    // The record holds what the issue asks for: versions, seed, settings, edits with their
    // step, the training length and the result.
    let json: Value = serde_json::from_str(&std::fs::read_to_string(&genuine).unwrap()).unwrap();
    let pass = &json["lessons"]["lake-course"]["passes"][0];
    assert_eq!(pass["lesson_version"], "1");
    assert_eq!(pass["tool_version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(pass["evidence"]["run"]["seed"], 0);
    assert_eq!(pass["evidence"]["run"]["episodes"], 400);
    let edits = pass["evidence"]["run"]["edits"].as_array().unwrap();
    assert_eq!(edits.len(), 3, "{edits:?}");
    assert_eq!(
        (edits[2]["name"].as_str(), edits[2]["episode"].as_u64()),
        (Some("alpha"), Some(150))
    );
    assert!(edits[2]["step"].as_u64().unwrap() > 150);

    type Forgery = (&'static str, fn(&mut Value), &'static str);
    let forgeries: [Forgery; 6] = [
        (
            "score.json",
            |j| first_pass(j)["result"] = 1.5.into(),
            "recorded 1.5, but the re-run gives 1",
        ),
        (
            "settings.json",
            // The page's own settings, untouched: they do not pass in 400 episodes.
            |j| first_pass(j)["evidence"]["run"]["edits"] = serde_json::json!([]),
            "does not reproduce",
        ),
        (
            "range.json",
            |j| first_pass(j)["evidence"]["run"]["edits"][2]["value"] = "3".into(),
            "outside the range the page allows",
        ),
        (
            "version.json",
            |j| first_pass(j)["lesson_version"] = "0".into(),
            "recorded for lesson version `0`, but the lesson is version `1`",
        ),
        (
            "seed.json",
            |j| first_pass(j)["evidence"]["run"]["seed"] = 7.into(),
            "run with seed 7, but the page's seed is 0",
        ),
        (
            "budget.json",
            |j| first_pass(j)["evidence"]["run"]["steps"] = 100_000.into(),
            "does not reproduce",
        ),
    ];
    for (name, edit, why) in forgeries {
        let file = forged(&genuine, name, edit);
        let out = verify(dir, &file);
        let (stdout, stderr) = (text(&out.stdout), text(&out.stderr));
        assert_eq!(out.status.code(), Some(1), "{name}: {stdout}");
        assert!(
            stdout.contains("lake-course challenge 1: does not reproduce") && stdout.contains(why),
            "{name}: {stdout}"
        );
        assert!(stderr.contains("lake-course challenge 1"), "{name}: {stderr}");
        // The untouched second pass still verifies.
        assert!(
            stdout.contains("lake-course challenge 2: verified"),
            "{name}: {stdout}"
        );
    }
}

#[test]
fn impossible_and_old_exports_are_never_passes() {
    let temp = crate::support::temp_dir();
    let exports = fixtures::path("teachers/exports");
    for (export, says) in [
        (
            "mallory.json",
            [
                "lake-course: does not reproduce: page 99 of 2",
                "recorded 1.5, but the re-run gives 1",
            ],
        ),
        (
            "carol.json",
            [
                "lake-course challenge 1: unverifiable (old format)",
                "0 pass(es) verified, 2 not.",
            ],
        ),
    ] {
        let out = verify(temp.path(), &exports.join(export));
        assert_eq!(out.status.code(), Some(1), "{export}: {}", text(&out.stdout));
        assert_shows(&out.stdout, &says);
    }
    // A pass of a lesson that is not loaded cannot be checked either.
    let out = rltutor_in(
        temp.path(),
        &["progress", "verify", exports.join("alice.json").to_str().unwrap()],
    );
    assert_eq!(out.status.code(), Some(1));
    assert_shows(&out.stdout, &["no lesson `lake-course` is loaded"]);
    // Not a progress file: bad input.
    let bogus = temp.path().join("bogus.json");
    std::fs::write(&bogus, "[1, 2]").unwrap();
    let out = verify(temp.path(), &bogus);
    refused(&out, &["is not a progress export"]);
}

#[test]
fn import_merge_keeps_both_sides_and_the_file_before() {
    let temp = crate::support::temp_dir();
    let data = temp.path();
    let exports = fixtures::path("teachers/exports");
    let import = |file: &str, merge: bool| {
        let path = exports.join(file).display().to_string();
        let course = course();
        let mut args = vec!["--lessons-dir", &course, "progress", "import", "--yes", &path];
        if merge {
            args.push("--merge");
        }
        rltutor_in(data, &args)
    };
    let out = import("bob.json", false);
    assert_ok(&out);
    let out = import("alice.json", true);
    let shown = text(&out.stdout);
    assert_ok(&out);
    assert!(shown.contains("Merged the progress of 1 lesson"), "{shown}");
    assert!(
        shown.contains("kept in"),
        "the file before is kept aside: {shown}"
    );
    let saved = data.join("rltutor").join("progress.json");
    let json: Value = serde_json::from_str(&std::fs::read_to_string(&saved).unwrap()).unwrap();
    let lake = &json["lessons"]["lake-course"];
    // bob's hint and alice's second pass, both kept; one record per challenge.
    assert_eq!(lake["challenges"][0]["hints_revealed"], 1);
    assert_eq!(lake["challenges"][1]["passed"], true);
    assert_eq!(lake["passes"].as_array().unwrap().len(), 2);
    let kept = std::fs::read_dir(data.join("rltutor"))
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .file_name()
                .to_string_lossy()
                .contains(".replaced-")
        })
        .count();
    assert_eq!(kept, 1);
    // The merged file's passes still verify.
    let out = verify(data, &saved);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stdout));
}
