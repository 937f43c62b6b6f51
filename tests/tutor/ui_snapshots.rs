//! Snapshot tests of the tutor's screens. The App is built from the built-in lessons (and a
//! few test lessons for the other environments), driven with keys and the inline
//! (virtual-time) trainer, and drawn into a TestBackend at 80x24 and 120x40. No clock or
//! frame rate is on screen, so the same inputs give the same text.

use crate::support::words;
use rltutor::app::App;
use rltutor::train::runner::{Budget, Command};

const SIZES: [(u16, u16); 2] = [(80, 24), (120, 40)];

/// The built-in lessons plus test lessons (tests/fixtures/lessons) for the environments the
/// built-in ones do not cover yet.
fn lessons() -> Vec<rltutor::lesson::Lesson> {
    crate::support::fixtures::lessons()
}

fn app() -> App {
    crate::support::screen::app_with(lessons())
}

/// The screen as text, one line per row.
pub(crate) fn screen(app: &App, w: u16, h: u16) -> String {
    crate::support::screen::rows(app, w, h)
        .iter()
        .map(|row| format!("{}\n", row.trim_end()))
        .collect()
}

/// The app with lesson `id` open.
pub(crate) fn opened(id: &str) -> App {
    let mut app = app();
    app.open_lesson_id(id).unwrap();
    app
}

/// The taxi lesson on its Q-learning page (the fifth), trained for `episodes` episodes.
fn taxi_q_learning(episodes: usize) -> App {
    let mut app = opened("taxi");
    press(&mut app, &["right", "right", "right", "right"]);
    app.command(Command::Train(Budget::Episodes(episodes)));
    app
}

pub(crate) use crate::support::screen::press;

fn snap_both(name: &str, app: &App) {
    for (w, h) in SIZES {
        insta::assert_snapshot!(format!("{name}_{w}x{h}"), screen(app, w, h));
    }
}

#[test]
fn menu() {
    let mut app = app();
    app.progress.lesson_done("frozen-lake");
    app.progress.challenge_passed("frozen-lake", 0, 0.72);
    app.progress.challenge_passed("frozen-lake", 1, 1.0);
    press(&mut app, &["down"]);
    snap_both("menu", &app);
}

#[test]
fn menu_ascii_with_a_notice() {
    let mut app = app();
    app.ascii = true;
    app.notice = Some("your progress file was damaged; it was moved to progress.json.damaged-1".into());
    insta::assert_snapshot!("menu_ascii_80x24", screen(&app, 80, 24));
}

#[test]
fn help_overlay() {
    let mut app = opened("taxi");
    press(&mut app, &["?"]);
    snap_both("help", &app);
    press(&mut app, &["pagedown"]);
    insta::assert_snapshot!("help_scrolled_80x24", screen(&app, 80, 24));
}

#[test]
fn taxi_q_learning_with_microscope() {
    let mut app = taxi_q_learning(200);
    snap_both("taxi_q_learning", &app);
    press(&mut app, &["n"]);
    snap_both("taxi_microscope", &app);
}

#[test]
fn frozen_lake_q_table_and_params() {
    let mut app = opened("frozen-lake");
    app.command(Command::Train(Budget::Episodes(300)));
    insta::assert_snapshot!("frozen_lake_four_q_values_160x48", screen(&app, 160, 48));
    press(&mut app, &["tab", "right"]);
    snap_both("frozen_lake_q_table", &app);
    app.ascii = true;
    insta::assert_snapshot!("frozen_lake_q_table_ascii_80x24", screen(&app, 80, 24));
    app.ascii = false;
    // A value outside the lesson's range is refused in place, with the reason.
    press(
        &mut app,
        &words("enter backspace backspace backspace backspace 5 enter"),
    );
    let text = screen(&app, 120, 40);
    assert!(text.contains("`5`"), "{text}");
}

#[test]
fn frozen_lake_planner_page() {
    let mut app = opened("frozen-lake");
    crate::ui_screen::turn_to_page(&mut app, |p| p.title == "Against the planner");
    app.command(Command::Train(Budget::Sweeps(5)));
    snap_both("frozen_lake_planner", &app);
    press(&mut app, &["n", "right", "right"]);
    snap_both("frozen_lake_planner_microscope", &app);
}

#[test]
fn cartpole_random() {
    let mut app = opened("test-cartpole");
    app.command(Command::Train(Budget::Steps(205)));
    snap_both("cartpole_random", &app);
    app.ascii = true;
    insta::assert_snapshot!("cartpole_random_ascii_80x24", screen(&app, 80, 24));
}

#[test]
fn dice_planner_and_answer_challenge() {
    let mut app = opened("test-dice");
    app.command(Command::Train(Budget::Sweeps(3)));
    snap_both("dice_planner", &app);
    press(&mut app, &["c", "0", ".", "6", "enter"]);
    snap_both("dice_challenge_passed", &app);
    assert!(app.progress.get("test-dice").challenge(0).passed);
}

#[test]
fn taxi_play_mode_and_compare() {
    let mut app = taxi_q_learning(2000);
    press(&mut app, &["p", "down", "down", "left", "p", "c"]);
    snap_both("taxi_play", &app);
}

#[test]
fn too_small_asks_to_enlarge() {
    let app = app();
    let text = screen(&app, 60, 20);
    assert!(text.contains("enlarge"), "{text}");
    let _ = screen(&app, 1, 1);
    let _ = screen(&app, 0, 0);
}

#[test]
fn cartpole_dqn_with_microscope() {
    let mut app = opened("test-dqn");
    app.command(Command::Train(Budget::Steps(1500)));
    snap_both("cartpole_dqn", &app);
    press(&mut app, &["n"]);
    snap_both("cartpole_dqn_microscope", &app);
    // `hidden` restarts the agent, and the panel says so.
    press(&mut app, &["esc", "tab", "down", "down"]);
    let text = screen(&app, 120, 40);
    assert!(text.contains("hidden") && text.contains("restarts"), "{text}");
}

/// Screens after training alone: the random driver on Taxi, value iteration on the 4x3
/// grid, REINFORCE on CartPole.
#[test]
fn trained_screens() {
    for (name, id, budget) in [
        ("taxi_random", "taxi", Budget::Steps(137)),
        ("gridworld_planner", "test-grid", Budget::Sweeps(30)),
        ("cartpole_reinforce", "test-reinforce", Budget::Episodes(20)),
    ] {
        let mut app = opened(id);
        app.command(Command::Train(budget));
        snap_both(name, &app);
    }
}
