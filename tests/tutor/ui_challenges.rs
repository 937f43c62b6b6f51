//! Challenges in the live tutor (the thread driver): a `fix` grades its seeds on a thread
//! of its own with a progress line, the budget pauses training at `max_train_episodes`,
//! and a wrong prediction shows the real update beside the student's number.

use rltutor::app::{App, Driver, Goal, Key, ProgressLink};
use std::time::{Duration, Instant};

fn live_app() -> App {
    App::new(
        rltutor::lesson::builtin(),
        Driver::Thread,
        ProgressLink::in_memory(),
    )
}

fn press(app: &mut App, keys: &[Key]) {
    for k in keys {
        app.handle_key(*k);
    }
}

fn type_text(app: &mut App, text: &str) {
    for c in text.chars() {
        app.handle_key(Key::Char(c));
    }
}

/// Ticks the app until `done` holds (or panics after a minute: a loaded machine is slow).
fn until(app: &mut App, what: &str, done: impl Fn(&App) -> bool) {
    let start = Instant::now();
    while !done(app) {
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "timed out waiting for {what}"
        );
        app.tick();
        std::thread::sleep(Duration::from_millis(10));
    }
}

fn last_page(app: &mut App, id: &str) {
    app.open_lesson_id(id).unwrap();
    let pages = app.lesson.as_ref().unwrap().lesson.pages.len();
    for _ in 1..pages {
        press(app, &[Key::PageDown]);
    }
}

#[test]
fn a_fix_is_graded_on_its_seeds_in_the_background() {
    let mut app = live_app();
    last_page(&mut app, "taxi");
    until(&mut app, "the panel", |a| {
        a.lesson
            .as_ref()
            .unwrap()
            .panel_rows()
            .iter()
            .any(|r| r.name == "gamma")
    });
    app.set_param_by_name("gamma", "0.99").unwrap();
    press(&mut app, &[Key::Char('c'), Key::Enter]);
    let message = app.lesson.as_ref().unwrap().challenge.message.clone().unwrap();
    assert!(message.starts_with("grading: "), "{message}");
    until(&mut app, "the grading", |a| {
        a.lesson.as_ref().unwrap().challenge.grading.is_none()
    });
    let lesson = app.lesson.as_ref().unwrap();
    assert!(lesson.challenge.passed, "{:?}", lesson.challenge.message);
    assert_eq!(lesson.challenge.seed_lines.len(), 5);
    assert!(app.progress.get("taxi").challenge(0).passed);
}

#[test]
fn training_pauses_at_the_budget_and_f_does_not_pass_it() {
    let mut app = live_app();
    last_page(&mut app, "taxi");
    let budget = app
        .lesson
        .as_ref()
        .unwrap()
        .current_challenge()
        .unwrap()
        .goal
        .budget()
        .unwrap();
    press(&mut app, &[Key::Char('f'), Key::Char(' ')]);
    until(&mut app, "the budget", |a| {
        a.lesson.as_ref().unwrap().snapshot.episodes >= budget
            && !a.lesson.as_ref().unwrap().snapshot.is_running()
    });
    let lesson = app.lesson.as_ref().unwrap();
    assert_eq!(lesson.snapshot.episodes, budget, "not one episode past it");
    assert_eq!(
        lesson.message.as_deref(),
        Some(format!("budget reached: {budget} episodes — press g to grade or r to start again").as_str())
    );
    // Space again: still paused at the budget.
    press(&mut app, &[Key::Char(' ')]);
    std::thread::sleep(Duration::from_millis(200));
    app.tick();
    assert_eq!(app.lesson.as_ref().unwrap().snapshot.episodes, budget);
}

#[test]
fn a_wrong_prediction_shows_the_real_update() {
    let mut app = live_app();
    last_page(&mut app, "cartpole-dqn");
    assert!(matches!(
        app.lesson.as_ref().unwrap().current_challenge().map(|c| &c.goal),
        Some(Goal::Predict { .. })
    ));
    press(&mut app, &[Key::Char('c'), Key::Enter]);
    until(&mut app, "the update", |a| {
        a.lesson.as_ref().unwrap().challenge.question.is_some()
    });
    type_text(&mut app, "1234");
    press(&mut app, &[Key::Enter]);
    let state = &app.lesson.as_ref().unwrap().challenge;
    let q = state.question.as_ref().unwrap();
    assert_eq!(q.typed.map(|t| t.1), Some(false));
    let message = state.message.clone().unwrap();
    assert!(message.contains("you said 1234"), "{message}");
    assert_eq!(state.streak, 0);
    // The real number, typed, is right.
    let real = rltutor::app::format_number(q.value);
    press(&mut app, &[Key::Enter]);
    until(&mut app, "the next update", |a| {
        a.lesson
            .as_ref()
            .unwrap()
            .challenge
            .question
            .as_ref()
            .is_some_and(|q| q.typed.is_none())
    });
    let next = app
        .lesson
        .as_ref()
        .unwrap()
        .challenge
        .question
        .as_ref()
        .unwrap()
        .value;
    type_text(&mut app, &rltutor::app::format_number(next));
    press(&mut app, &[Key::Enter]);
    assert_eq!(app.lesson.as_ref().unwrap().challenge.streak, 1, "{real}");
}
