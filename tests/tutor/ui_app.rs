//! The app's behaviour without a screen: edits, pages, progress, challenges.

use rltutor::app::{App, Driver, Focus, Key, ProgressLink};
use rltutor::train::runner::{Budget, Command, RunSpec};

fn app() -> App {
    App::new(
        crate::support::fixtures::lessons(),
        Driver::Inline,
        ProgressLink::in_memory(),
    )
}

fn press(app: &mut App, keys: &[Key]) {
    for k in keys {
        app.handle_key(*k);
    }
}

#[test]
fn a_nudged_rate_applies_live_and_is_marked_on_the_chart() {
    let mut app = app();
    app.open_lesson_id("frozen-lake").unwrap();
    app.command(Command::Train(Budget::Episodes(50)));
    press(&mut app, &[Key::Tab, Key::Right]);
    let lesson = app.lesson.as_ref().unwrap();
    assert_eq!(lesson.focus, Focus::Params);
    assert_eq!(
        lesson.snapshot.param("alpha").and_then(|v| v.as_f64()),
        Some(0.12)
    );
    assert_eq!(
        lesson.snapshot.episodes, 50,
        "a live edit keeps training where it is"
    );
    assert_eq!(lesson.snapshot.marks.len(), 1);
    assert!(lesson.snapshot.marks[0].label.contains("alpha=0.12"));
}

#[test]
fn an_environment_argument_rebuilds_the_environment() {
    let mut app = app();
    app.open_lesson_id("frozen-lake").unwrap();
    press(&mut app, &[Key::Tab, Key::Down, Key::Down, Key::Down]);
    assert_eq!(
        app.lesson.as_ref().unwrap().panel_rows()[3].name,
        "env.is_slippery"
    );
    press(&mut app, &[Key::Right]);
    let lesson = app.lesson.as_ref().unwrap();
    assert!(
        lesson
            .spec
            .env_args()
            .contains(&("is_slippery".to_string(), "true".to_string()))
    );
    assert!(lesson.message.as_deref().unwrap_or("").contains("rebuilt"));
}

#[test]
fn a_typed_value_out_of_range_is_refused_in_place() {
    let mut app = app();
    app.open_lesson_id("frozen-lake").unwrap();
    press(&mut app, &[Key::Tab, Key::Down, Key::Enter]);
    for _ in 0..6 {
        press(&mut app, &[Key::Backspace]);
    }
    press(
        &mut app,
        &[Key::Char('0'), Key::Char('.'), Key::Char('2'), Key::Enter],
    );
    let lesson = app.lesson.as_ref().unwrap();
    let error = lesson.param_error.as_deref().expect("refused");
    assert!(
        error.contains("gamma") && error.contains("`0.2`") && error.contains("[0.5, 1]"),
        "{error}"
    );
    assert_eq!(
        lesson.editing.as_deref(),
        Some("0.2"),
        "the value stays to be corrected"
    );
    assert_eq!(
        lesson.snapshot.param("gamma").and_then(|v| v.as_f64()),
        Some(0.99)
    );
}

#[test]
fn pages_switch_setups_and_progress_is_recorded() {
    let mut app = app();
    app.open_lesson_id("frozen-lake").unwrap();
    let n = app.lesson.as_ref().unwrap().lesson.pages.len();
    let mut saw_planner = false;
    for _ in 0..n {
        press(&mut app, &[Key::PageDown]);
        saw_planner |= matches!(app.lesson.as_ref().unwrap().spec, RunSpec::Planner(_));
    }
    assert!(saw_planner, "the planner page runs a planner");
    let progress = app.progress.get("frozen-lake");
    assert_eq!(progress.furthest_page, Some(n - 1));
    assert!(progress.done);
    press(&mut app, &[Key::Esc]);
    assert!(app.lesson.is_none(), "Esc goes back to the menu");
}

#[test]
fn a_policy_goal_passes_once_the_planner_converges_to_it() {
    let mut app = app();
    app.open_lesson_id("test-policy").unwrap();
    app.command(Command::Train(Budget::Sweeps(200)));
    assert!(
        !app.lesson.as_ref().unwrap().challenge.passed,
        "the default living reward goes around"
    );
    app.set_param_by_name("env.living_reward", "-2").unwrap();
    app.command(Command::Train(Budget::Sweeps(200)));
    let lesson = app.lesson.as_ref().unwrap();
    assert!(
        lesson.challenge.passed,
        "{:?}",
        lesson.snapshot.planner.as_ref().map(|p| &p.greedy)
    );
    assert!(app.progress.get("test-policy").challenge(0).passed);
}

#[test]
fn an_unknown_lesson_lists_the_lessons() {
    let mut app = app();
    let err = app.open_lesson_id("taxi-driver").unwrap_err().to_string();
    assert!(
        err.contains("taxi-driver") && err.contains("frozen-lake") && err.contains("taxi"),
        "{err}"
    );
}
