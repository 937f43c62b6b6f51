//! The scripted headless mode through the real binary: a walk through the taxi lesson
//! passes (exit 0) and prints its snapshot, a failed expectation exits 1 naming the line
//! and the numbers, a malformed line exits 2 naming the line and the commands.

fn script(name: &str, extra: &[&str]) -> std::process::Output {
    let path = format!("{}/tests/fixtures/scripts/{name}", env!("CARGO_MANIFEST_DIR"));
    crate::support::command()
        .arg("script")
        .arg(&path)
        .args(extra)
        .output()
        .expect("run rltutor")
}

#[test]
fn the_taxi_walk_passes_and_prints_its_snapshot() {
    let out = script("taxi.script", &[]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "stdout:\n{stdout}\nstderr:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("--- snapshot microscope ---") && stdout.contains("Update microscope"),
        "{stdout}"
    );
    assert!(stdout.contains("\"eval_mean_return\":"), "{stdout}");
    // Virtual time: the same script prints the same thing.
    let again = script("taxi.script", &[]);
    assert_eq!(out.stdout, again.stdout);
}

/// Runs script `name`: it exits with `code`, and its error output names every `needle`.
fn exits_with(name: &str, code: i32, needles: &[&str]) {
    let out = script(name, &[]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(code), "{name}: {stderr}");
    for needle in needles {
        assert!(stderr.contains(needle), "{name}: no {needle:?} in {stderr}");
    }
}

/// Runs script `name`, which passes.
fn passes(name: &str) {
    let out = script(name, &[]);
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    assert!(out.status.success(), "{name}: {stdout}{stderr}");
}

#[test]
fn a_failed_expectation_exits_1_with_the_line_and_numbers() {
    exits_with(
        "failing.script",
        1,
        &["failing.script:3", "episodes >= 1000", "is 5"],
    );
}

#[test]
fn a_malformed_line_exits_2_listing_the_commands() {
    exits_with(
        "malformed.script",
        2,
        &["malformed.script:2", "laps", "expect metric"],
    );
    let out = script("taxi.script", &["--size", "80by24"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn a_panel_edit_survives_turning_to_a_page_with_the_same_setup() {
    passes("edits_survive_page_turns.script");
}

#[test]
fn a_planner_edit_starts_the_planner_again() {
    passes("planner_edit_restarts.script");
}
