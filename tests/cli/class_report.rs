//! `rltutor class report` over the example exports of tests/fixtures/teachers/exports
//! (see the README there for how they were made): the table, the totals and the CSV, and
//! with `--verify` which passes reproduce.

use crate::support::{assert_ok, fixtures, refused, rltutor_in, text};

fn report(data: &std::path::Path, extra: &[&str]) -> std::process::Output {
    let course = fixtures::path("teachers/course");
    let exports = fixtures::path("teachers/exports");
    let mut args = vec![
        "--lessons-dir",
        course.to_str().unwrap(),
        "class",
        "report",
        exports.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    rltutor_in(data, &args)
}

#[test]
fn the_report_has_a_row_per_student_and_totals() {
    let temp = crate::support::temp_dir();
    let out = report(temp.path(), &[]);
    let shown = text(&out.stdout);
    assert_ok(&out);
    let lines: Vec<&str> = shown.lines().collect();
    assert!(
        lines[0].starts_with("student")
            && lines[0].contains("lake-course#1")
            && lines[0].contains("lake-course#2"),
        "{shown}"
    );
    let row = |name: &str| {
        lines
            .iter()
            .find(|l| l.starts_with(name))
            .copied()
            .unwrap_or_else(|| panic!("{name}: {shown}"))
    };
    assert!(
        row("alice").contains("pass 1 p2/2") && row("alice").ends_with("2/2"),
        "{shown}"
    );
    assert!(
        row("bob").contains("pass 1 h1 p2/2") && row("bob").ends_with("1/2"),
        "{shown}"
    );
    // Without --verify the forged file counts as passed: the report says to verify.
    assert!(row("mallory").contains("pass 1.5 p99/2"), "{shown}");
    assert!(row("total").contains("3/4"), "{shown}");
    assert!(shown.contains("add --verify"), "{shown}");
}

#[test]
fn verify_marks_forged_passes_and_the_csv_has_every_field() {
    let temp = crate::support::temp_dir();
    let csv = temp.path().join("class.csv");
    let out = report(
        temp.path(),
        &["--verify", "--threads", "2", "--csv", csv.to_str().unwrap()],
    );
    let shown = text(&out.stdout);
    assert_ok(&out);
    let row = |name: &str| {
        shown
            .lines()
            .find(|l| l.starts_with(name))
            .unwrap_or_else(|| panic!("{name}: {shown}"))
            .to_string()
    };
    assert!(row("alice").contains("pass verified 1"), "{shown}");
    assert!(row("mallory").contains("pass FAILED 1.5"), "{shown}");
    assert!(row("mallory").ends_with("1/2"), "{shown}");
    assert!(
        row("total").contains("2/4"),
        "only verified passes count: {shown}"
    );
    let csv = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(
        lines[0],
        "student,file,lake-course furthest_page,lake-course#1 passed,lake-course#1 verified,lake-course#1 best_score,lake-course#1 hints,lake-course#2 passed,lake-course#2 verified,lake-course#2 best_score,lake-course#2 hints,error"
    );
    assert_eq!(lines.len(), 5, "{csv}");
    let bob = lines.iter().find(|l| l.starts_with("bob,")).unwrap();
    assert!(bob.ends_with(",2,true,verified,1,1,false,,,0,"), "{bob}");
    let mallory = lines.iter().find(|l| l.starts_with("mallory,")).unwrap();
    assert!(mallory.contains(",99,true,FAILED,1.5,0,"), "{mallory}");
}

#[test]
fn a_missing_path_is_bad_input() {
    let temp = crate::support::temp_dir();
    let out = rltutor_in(temp.path(), &["class", "report", "/no/such/exports"]);
    refused(&out, &["/no/such/exports"]);
}
