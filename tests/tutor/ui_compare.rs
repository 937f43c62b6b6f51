//! The comparison view (`x`): its states (choosing, running, paused, ended, cancelled),
//! its keys, a page's preset, and its screen at 80x24 and 160x48. Inline, so runs train one
//! per tick and every number is the same on every machine.

use crate::ui_screen::{app, press, screen};
use rltutor::app::compare::{Stage, VaryOption};
use rltutor::app::{App, Key};

/// The Taxi lesson at the page with the α comparison preset.
fn taxi_alpha() -> App {
    let mut app = app();
    app.open_lesson_id("taxi").unwrap();
    let page = app
        .lesson
        .as_ref()
        .unwrap()
        .lesson
        .pages
        .iter()
        .position(|p| p.compare.is_some());
    for _ in 0..page.expect("taxi has a page with [page.compare]") {
        press(&mut app, &["right"]);
    }
    app
}

fn stage(app: &App) -> Option<Stage> {
    app.compare_view().map(|v| v.stage())
}

/// Ticks until the comparison ends (or `max` ticks pass).
/// The taxi page's comparison of alpha values started with `seeds` seeds.
fn started_with_seeds(seeds: &str) -> App {
    let mut app = taxi_alpha();
    press(&mut app, &["x"]);
    type_row(&mut app, 2, seeds);
    press(&mut app, &["s"]);
    app
}

fn run_to_end(app: &mut App, max: usize) {
    for _ in 0..max {
        if stage(app) == Some(Stage::Ended) {
            return;
        }
        app.tick();
    }
    panic!("the comparison did not end in {max} ticks");
}

/// Types `text` into the form's row `row` (0 what varies, 1 values, 2 seeds).
fn type_row(app: &mut App, row: usize, text: &str) {
    press(app, &["up", "up", "up"]);
    for _ in 0..row {
        press(app, &["down"]);
    }
    press(app, &["enter"]);
    for _ in 0..20 {
        press(app, &["backspace"]);
    }
    for c in text.chars() {
        app.handle_key(Key::Char(c));
    }
    press(app, &["enter"]);
}

#[test]
fn x_opens_the_pages_preset_and_esc_returns_to_the_page() {
    let mut app = taxi_alpha();
    press(&mut app, &["x"]);
    let view = app.compare_view().expect("x opens the view");
    assert_eq!(view.stage(), Stage::Choosing);
    assert_eq!(view.options[view.option].name(), "alpha");
    assert_eq!(view.values, "0.01, 0.1, 0.5");
    assert_eq!(view.seeds, 10);
    let plan = view.planned().unwrap();
    assert_eq!(plan.total_runs(), 30);
    assert_eq!(plan.seeds, (0..10).collect::<Vec<u64>>());
    assert_eq!(plan.arms[2].label, "alpha=0.5");
    // Every arm is the page's run with the value last.
    assert_eq!(
        plan.arms[2].settings.last().unwrap(),
        &("alpha".to_string(), "0.5".to_string())
    );
    press(&mut app, &["esc"]);
    assert!(app.compare_view().is_none());
    assert!(app.lesson.is_some(), "Esc closes the view, not the lesson");
}

#[test]
fn the_form_changes_what_varies_and_refuses_a_bad_value_in_words() {
    let mut app = app();
    app.open_lesson_id("taxi").unwrap();
    // A page without a preset: its first editable hyperparameter, with values offered.
    for _ in 0..4 {
        press(&mut app, &["right"]);
    }
    press(&mut app, &["x"]);
    let view = app.compare_view().unwrap();
    assert_eq!(view.options[view.option].name(), "alpha");
    assert_eq!(
        view.values, "0.01, 0.1, 1",
        "the lesson's range ends and the value now"
    );
    // ← wraps to the agent: the page's agent and its kin.
    press(&mut app, &["left"]);
    let view = app.compare_view().unwrap();
    assert_eq!(view.options[view.option], VaryOption::Agent);
    assert_eq!(view.values, "q-learning, sarsa, random");
    press(&mut app, &["right"]);
    type_row(&mut app, 1, "0.1, 7");
    press(&mut app, &["s"]);
    let view = app.compare_view().unwrap();
    assert_eq!(view.stage(), Stage::Choosing, "nothing starts");
    let message = view.message.as_deref().unwrap();
    assert!(message.contains("alpha") && message.contains("`7`"), "{message}");
    assert!(screen(&app, 80, 24).contains("cannot start"));
    type_row(&mut app, 2, "0");
    assert!(
        app.compare_view()
            .unwrap()
            .message
            .as_deref()
            .unwrap()
            .contains("from 1 to")
    );
    assert_eq!(
        app.compare_view().unwrap().seeds,
        10,
        "a refused seed count is not taken"
    );
}

#[test]
fn runs_stream_in_pause_and_cancel_keep_what_was_done() {
    let mut app = started_with_seeds("3");
    assert_eq!(stage(&app), Some(Stage::Running));
    app.tick();
    app.tick();
    let progress = app.compare_view().unwrap().progress.clone().unwrap();
    assert_eq!((progress.done, progress.total), (2, 9));
    assert!(screen(&app, 80, 24).contains("2 of 9 runs · running"));
    // Space pauses: ticks train nothing.
    press(&mut app, &["space"]);
    assert_eq!(stage(&app), Some(Stage::Paused));
    for _ in 0..3 {
        app.tick();
    }
    assert_eq!(app.compare_view().unwrap().progress.as_ref().unwrap().done, 2);
    press(&mut app, &["space"]);
    app.tick();
    assert_eq!(app.compare_view().unwrap().progress.as_ref().unwrap().done, 3);
    // Esc cancels: the runs done stay on screen, nothing more trains.
    press(&mut app, &["esc"]);
    assert_eq!(stage(&app), Some(Stage::Ended));
    app.tick();
    let view = app.compare_view().unwrap();
    let progress = view.progress.as_ref().unwrap();
    assert!(progress.cancelled && !progress.finished);
    assert_eq!(progress.done, 3);
    assert!(
        view.message
            .as_deref()
            .unwrap()
            .contains("cancelled after 3 of 9 runs")
    );
    // e: back to the choices, with them kept.
    press(&mut app, &["e"]);
    assert_eq!(stage(&app), Some(Stage::Choosing));
    assert_eq!(app.compare_view().unwrap().seeds, 3);
    press(&mut app, &["esc"]);
    assert!(app.compare_view().is_none());
}

#[test]
fn an_ended_comparison_is_the_engines_summary_and_esc_returns() {
    let mut app = started_with_seeds("2");
    run_to_end(&mut app, 20);
    let view = app.compare_view().unwrap();
    let summary = view.progress.as_ref().unwrap().summary.clone().unwrap();
    // The same plan run by the engine gives the same numbers.
    let plan = view.plan().unwrap().clone();
    let all: Vec<usize> = (0..plan.total_runs()).collect();
    let runs = rltutor::train::compare::train_runs(&plan, &all, 2, &Default::default())
        .unwrap()
        .unwrap();
    assert_eq!(
        summary,
        rltutor::train::compare::summary::Summary::of(&plan, &runs)
    );
    let text = screen(&app, 80, 24);
    assert!(text.contains("6 of 6 runs · done"), "{text}");
    for label in ["A alpha=0.01", "B alpha=0.1", "C alpha=0.5"] {
        assert!(text.contains(label), "{label} in\n{text}");
    }
    press(&mut app, &["esc"]);
    assert!(app.compare_view().is_none());
    assert!(screen(&app, 80, 24).contains("Page 6/"));
}

#[test]
fn a_planner_page_says_why_it_has_no_comparison() {
    let mut app = app();
    app.open_lesson_id("bellman").unwrap();
    press(&mut app, &["x"]);
    assert!(app.compare_view().is_none());
    let message = app.lesson.as_ref().unwrap().message.clone().unwrap();
    assert!(message.contains("planner"), "{message}");
}

#[test]
fn the_view_at_80x24_and_160x48() {
    let mut app = taxi_alpha();
    press(&mut app, &["x"]);
    insta::assert_snapshot!("compare_form_80x24", screen(&app, 80, 24));
    type_row(&mut app, 2, "3");
    press(&mut app, &["s"]);
    run_to_end(&mut app, 20);
    let small = screen(&app, 80, 24);
    let large = screen(&app, 160, 48);
    insta::assert_snapshot!("compare_ended_80x24", small);
    insta::assert_snapshot!("compare_ended_160x48", large);
    // The large screen has the room for the steps column and a taller chart.
    assert!(large.contains("steps to solve") && !small.contains("steps to solve"));
    let chart_rows = |s: &str| {
        s.lines()
            .filter(|l| l.contains('A') && l.starts_with('│'))
            .count()
    };
    assert!(chart_rows(&large) > chart_rows(&small));
}
