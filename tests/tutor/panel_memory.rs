//! Issue 17, fault 5: settings inside their ranges can need gigabytes (DQN with eight
//! 4096-unit layers and batch 4096). `rltutor run` refuses them with the figure; the
//! tutor's panel refuses them the same way, before the agent is rebuilt with them.

use rltutor::app::{App, AppError};

const LESSON: &str = include_str!("../fixtures/tutor/giant-dqn.toml");

fn app() -> App {
    crate::support::app_with_lesson("giant.toml", LESSON)
}

#[test]
fn the_panel_refuses_settings_that_need_gigabytes_with_the_figure() {
    let mut app = app();
    app.set_param_by_name("batch_size", "4096")
        .expect("a large batch alone fits");
    let refused = app.set_param_by_name("hidden", "4096,4096,4096,4096,4096,4096,4096,4096");
    let Err(AppError::Refused(why)) = refused else {
        panic!("not refused: {refused:?}")
    };
    assert!(
        why.contains("GB of memory") && why.contains("lower hidden"),
        "{why}"
    );
    // The agent was not rebuilt with them: the run keeps its old hidden sizes.
    let lesson = app.lesson.as_ref().unwrap();
    let hidden = lesson
        .snapshot
        .param("hidden")
        .map(|v| v.to_string())
        .unwrap_or_default();
    assert!(!hidden.contains("4096"), "{hidden}");
    // A size that fits is taken.
    app.set_param_by_name("hidden", "64,64")
        .expect("small layers fit");
}
