//! Claims beyond a training run: `across` (a claim must hold at both ends of an editable
//! range), the measures read from the environment, and `calc`, the page's own arithmetic.

use crate::lesson_verify::{failure_line, fixtures};
use rltutor::lesson::calc;

/// `lessons verify ID` on the fixtures in `tests/fixtures/lessons/across`.
fn verify(id: &str) -> (Option<i32>, String, String) {
    let dir = fixtures("across");
    let out = crate::lesson_verify::verify(&["--lessons-dir", dir.to_str().unwrap(), id]);
    (
        out.status.code(),
        crate::support::text(&out.stdout),
        crate::support::text(&out.stderr),
    )
}

#[test]
fn a_claim_false_at_one_end_of_its_range_fails_naming_that_end() {
    let (code, stdout, stderr) = verify("across");
    assert_eq!(code, Some(1), "{stdout}\n{stderr}");
    let line = failure_line(&stdout, "across.toml:");
    // Both ends ran: γ = 0.5 fails (the start is worth little when the +1 is far), γ = 1
    // holds (0.7053, Russell & Norvig's value of the start).
    assert!(
        line.contains("across.toml:31: claim \"the start is worth more than 0.5\": expected V(8) ≥ 0.5 at both ends of gamma's range, measured "),
        "{line}"
    );
    assert!(
        line.contains("(gamma=0.5)") && line.contains("0.7053 (gamma=1)"),
        "{line}"
    );
    assert!(line.ends_with("1 of 2 runs hold"), "{line}");
    // The formula claim holds at both ends and is not reported.
    assert!(!stdout.contains("at most 1\""), "{stdout}");
    assert!(stdout.contains("across           1/2 claims hold"), "{stdout}");
}

#[test]
fn facts_and_arithmetic_are_measured_without_training() {
    let (code, stdout, stderr) = verify("facts");
    assert_eq!(code, Some(0), "{stdout}\n{stderr}");
    assert!(stdout.contains("facts            7/7 claims hold"), "{stdout}");
}

#[test]
fn calc_reads_like_the_page() {
    let none = |_: &str| None;
    let gamma = |n: &str| (n == "gamma").then_some(0.99);
    let cases: &[(&str, f64)] = &[
        ("25 · 5 · 4", 500.0),
        ("((3*5 + 1)*5 + 2)*4 + 0", 328.0),
        ("1 − 2^2", -3.0),
        ("-2^2", -4.0),
        ("2^3^2", 512.0),
        ("1e-3 * 2", 0.002),
        ("max(0.1, 1 - log10((200 + 1)/25))", 0.1),
        ("2 * sqrt(0.74 * 0.26 / 1000)", 0.027_741_67),
    ];
    for (expr, want) in cases {
        let got = calc::eval(expr, &none).unwrap_or_else(|e| panic!("{expr}: {e}"));
        assert!((got - want).abs() < 1e-6, "{expr} = {got}, expected {want}");
    }
    let v = calc::eval("(1 - gamma^300)/(1 - gamma)", &gamma).unwrap();
    assert!((v - 95.096).abs() < 1e-3, "{v}");
    for (expr, message) in [
        ("gamma + 1", "`gamma` is not a numeric setting of this page"),
        ("(1 + 2", "a `(` is not closed"),
        ("2 $ 3", "`$` cannot appear in `2 $ 3`"),
        ("root(4)", "unknown function `root`"),
        ("1 2", "unexpected `2` in `1 2`"),
    ] {
        let err = calc::eval(expr, &none).expect_err(expr);
        assert!(err.contains(message), "{expr}: {err}");
    }
}

#[test]
fn check_refuses_a_bad_calc_and_words_that_quote_an_editable_value_unchecked() {
    let dir = crate::support::temp_dir();
    std::fs::write(
        dir.path().join("bad-calc.toml"),
        r#"id = "bad-calc"
title = "t"
summary = "s"
order = 1

[setup]
env = "DiceGame"
editable = [{ name = "gamma", min = 0.0, max = 1.0 }]

[setup.planner]
method = "value-iteration"
gamma = 1.0

[[page]]
title = "p"
text = "At γ = {gamma} the game is worth 9."

[[page.claim]]
says = "x"
measure = "calc(1 - gama)"
equals = 0

[[page.claim]]
says = "At γ = {gamma} the game is worth 9"
measure = "V(0)"
equals = 9
"#,
    )
    .unwrap();
    crate::lesson_verify::check_refuses(
        dir.path(),
        &[
            "bad-calc.toml:20: page[1].claim[1].measure: `gama` is not a numeric setting of this page",
            "bad-calc.toml:24: page[1].claim[2].says: quotes {gamma}, which the student may edit: add `across = \"gamma\"`",
        ],
    );
}
