//! A lesson's several challenges: graded one after another, "Challenge 2 of 2" on screen,
//! Enter after a pass moves on, ← goes back, progress kept per challenge, and reopening
//! starts at the first one not passed. Also: `H` while typing an answer asks for a hint
//! (issue 17, bug 1), and the challenge window never cuts its last line at 80x24.

use crate::support::screen::{app_with, assert_at_80x24, press, screen};
use rltutor::app::{App, Key, Overlay};

/// A lesson with two cheap challenges: a choice, then a number.
const TWO: &str = include_str!("../fixtures/tutor/two.toml");

fn two() -> App {
    app_with(vec![
        rltutor::lesson::parse("two.toml", TWO).expect("the test lesson is valid"),
    ])
}

fn typed(app: &mut App, text: &str) {
    for c in text.chars() {
        app.handle_key(Key::Char(c));
    }
}

fn current(app: &App) -> (usize, bool) {
    let c = &app.lesson.as_ref().unwrap().challenge;
    (c.index, c.passed)
}

#[test]
fn challenges_are_graded_one_after_another_and_kept_apart() {
    let mut app = two();
    app.open_lesson_id("two").unwrap();
    press(&mut app, &["c"]);
    assert!(screen(&app, 80, 24).contains("Challenge 1 of 2"));
    typed(&mut app, "2");
    press(&mut app, &["enter"]);
    assert_eq!(current(&app), (0, true));
    assert!(screen(&app, 80, 24).contains("Enter: challenge 2 of 2."));
    // Enter after the pass moves on.
    press(&mut app, &["enter"]);
    assert_eq!(current(&app), (1, false));
    assert!(screen(&app, 80, 24).contains("Challenge 2 of 2"));
    // The hints are the second challenge's own.
    press(&mut app, &["H"]);
    assert_eq!(app.overlay, Some(Overlay::Hints));
    assert!(screen(&app, 80, 24).contains("Half."));
    press(&mut app, &["esc", "c"]);
    // ← goes back to the first, still passed; → returns.
    press(&mut app, &["left"]);
    assert_eq!(current(&app), (0, true));
    press(&mut app, &["right"]);
    assert_eq!(current(&app), (1, false));
    let p = app.progress.get("two");
    assert!(p.challenge(0).passed && !p.challenge(1).passed);
    assert_eq!(
        (p.challenge(0).hints_revealed, p.challenge(1).hints_revealed),
        (0, 1)
    );
    // Reopened, the lesson starts at the first challenge not passed.
    press(&mut app, &["esc", "esc"]);
    app.open_lesson_id("two").unwrap();
    assert_eq!(current(&app), (1, false));
    press(&mut app, &["c"]);
    typed(&mut app, "0.5");
    press(&mut app, &["enter"]);
    assert_eq!(current(&app), (1, true));
    assert!(app.progress.get("two").all_passed(2));
    // The last one passed: Enter stays (there is no next).
    press(&mut app, &["enter"]);
    assert_eq!(current(&app), (1, true));
}

#[test]
fn h_while_typing_an_answer_asks_for_a_hint() {
    let mut app = two();
    app.open_lesson_id("two").unwrap();
    press(&mut app, &["c", "right"]);
    typed(&mut app, "0.4");
    press(&mut app, &["enter"]);
    assert_at_80x24(&app, &["Press H for a hint"], &[]);
    press(&mut app, &["backspace", "backspace", "backspace"]);
    typed(&mut app, "0.");
    press(&mut app, &["H"]);
    let lesson = app.lesson.as_ref().unwrap();
    assert_eq!(lesson.challenge.answer, "0.", "H is not typed");
    assert_eq!(lesson.challenge.hints_shown, 1);
    assert_eq!(app.overlay, Some(Overlay::Hints));
}

/// At 80x24 the challenge window of every built-in challenge keeps its key line, the
/// frozen-lake fix's verdicts fit, and a longer text scrolls with a mark.
#[test]
fn the_challenge_window_scrolls_instead_of_cutting() {
    let mut app = app_with(rltutor::lesson::builtin());
    for id in app.lessons.iter().map(|l| l.id.clone()).collect::<Vec<_>>() {
        app.open_lesson_id(&id).unwrap();
        let pages = app.lesson.as_ref().unwrap().lesson.pages.len();
        for _ in 1..pages {
            press(&mut app, &["pagedown"]);
        }
        press(&mut app, &["c"]);
        let n = app.lesson.as_ref().unwrap().lesson.challenges.len();
        for i in 0..n {
            let shown = screen(&app, 80, 24);
            assert!(shown.contains("Esc close"), "{id} challenge {}:\n{shown}", i + 1);
            press(&mut app, &["right"]);
        }
        press(&mut app, &["esc", "esc"]);
    }
    app.open_lesson_id("frozen-lake").unwrap();
    for _ in 1..9 {
        press(&mut app, &["pagedown"]);
    }
    press(&mut app, &["c", "enter"]);
    let shown = screen(&app, 80, 24);
    assert!(
        shown.contains("grade again.") && shown.contains("Esc close"),
        "{shown}"
    );
    // Passed, the verdict and the solution do not fit: the end shows, and says so.
    press(&mut app, &["esc"]);
    app.set_param_by_name("epsilon", "0.1").unwrap();
    app.set_param_by_name("epsilon_decay", "1").unwrap();
    press(&mut app, &["c", "enter"]);
    let shown = screen(&app, 80, 24);
    assert!(
        shown.contains("Enter: challenge 2 of 2.") && shown.contains("Esc close"),
        "{shown}"
    );

    // A description longer than the screen: the window shows its start with how much is
    // below; ↓ scrolls to the options and the box, the keys stay on the border.
    let long = TWO.replace(
        "description = \"Which is a number?\"",
        &format!(
            "description = \"\"\"\nFirst line.\n{}Which is a number?\"\"\"",
            "More words.\n\n".repeat(15)
        ),
    );
    let mut app = app_with(vec![rltutor::lesson::parse("two.toml", &long).unwrap()]);
    app.open_lesson_id("two").unwrap();
    press(&mut app, &["c"]);
    assert_at_80x24(
        &app,
        &["First line.", "more (↓)", "Esc close"],
        &["Your choice: _"],
    );
    for _ in 0..40 {
        press(&mut app, &["down"]);
    }
    assert_at_80x24(
        &app,
        &["Your choice: _", "more (↑)", "Esc close"],
        &["First line."],
    );
}
