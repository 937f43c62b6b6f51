//! `rltutor lessons verify`: every claim of the built-in lessons holds (the quick ones here;
//! the slow, neural ones with `--ignored`), and a false claim fails naming its line.

use std::path::{Path, PathBuf};

pub(crate) fn fixtures(name: &str) -> PathBuf {
    crate::support::fixtures::path("lessons").join(name)
}

pub(crate) fn verify(args: &[&str]) -> std::process::Output {
    let data = crate::support::temp_dir();
    crate::support::rltutor_in(data.path(), &[&["lessons", "verify"], args].concat())
}

/// The one line of `stdout` that reports a failed claim of `file`.
pub(crate) fn failure_line<'s>(stdout: &'s str, file: &str) -> &'s str {
    stdout
        .lines()
        .find(|l| l.contains(file))
        .unwrap_or_else(|| panic!("no failure line for {file} in {stdout}"))
}

#[test]
fn a_false_claim_fails_naming_its_line() {
    let dir = fixtures("claims");
    let out = verify(&["--lessons-dir", dir.to_str().unwrap(), "false-claim"]);
    let stdout = crate::support::text(&out.stdout);
    let stderr = crate::support::text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stdout}\n{stderr}");
    let line = failure_line(&stdout, "false-claim.toml:");
    assert!(
        line.ends_with("false-claim.toml:28: claim \"the far corner is worth −10\": expected V(3) -10 ± 0.5, measured -22"),
        "{line}"
    );
    // The true claim beside it holds and is not reported.
    assert!(!stdout.contains("426 sweeps\""), "{stdout}");
    assert!(stdout.contains("false-claim      1/2 claims hold"), "{stdout}");
    assert!(stderr.contains("1 of 2 claims hold; 1 failed"), "{stderr}");
}

#[test]
fn a_claim_with_a_mistake_is_refused_by_check() {
    check_refuses(
        &fixtures("bad-claims"),
        &[
            "bad-claim.toml:21: page[1].claim[1].measure: unknown measure `sweep` (did you mean `sweeps`?)",
            "bad-claim.toml:27: page[1].claim[2].min: min (5) is above max (1)",
            "bad-claim.toml:32: page[1].claim[3].measure: `mean_return_100` is an agent's measure; this claim runs a planner",
            "bad-claim.toml:37: page[1].claim[4].across: `across = \"alpha\"` is not an editable setting of this page",
        ],
    );
}

/// `lessons check DIR` exits 2 and reports every one of `expected`.
pub(crate) fn check_refuses(dir: &Path, expected: &[&str]) {
    let data = crate::support::temp_dir();
    let out = crate::support::command()
        .args(["lessons", "check", dir.to_str().unwrap()])
        .env("HOME", data.path())
        .output()
        .expect("runs");
    let stderr = crate::support::text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    for expected in expected {
        assert!(stderr.contains(expected), "expected {expected:?} in\n{stderr}");
    }
}

#[test]
fn the_builtin_lessons_claims_hold() {
    let out = verify(&["--quick"]);
    let stdout = crate::support::text(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}\n{}",
        crate::support::text(&out.stderr)
    );
    assert!(stdout.contains("claims hold"), "{stdout}");
}

/// The slow claims too (neural training): `cargo test --release -- --ignored`.
#[test]
#[ignore = "trains neural agents on many seeds: minutes; run with --ignored in release"]
fn every_builtin_claim_holds() {
    let out = verify(&[]);
    assert!(
        out.status.success(),
        "{}\n{}",
        crate::support::text(&out.stdout),
        crate::support::text(&out.stderr)
    );
}
