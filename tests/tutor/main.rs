//! The tutor: the app's state machine, its screens (insta snapshots), scripts, random keys,
//! and a real terminal through tmux.

#[path = "../support/mod.rs"]
mod support;

mod challenge_list;
mod course_notice;
mod key_bar;
mod lesson_challenges;
mod microscope_state;
mod notices;
mod page_fill;
mod panel_memory;
mod ppo_lesson;
mod script_random;
mod tui_compare;
mod tui_signals;
mod tui_sizes;
mod tui_tmux;
mod ui_app;
mod ui_challenges;
mod ui_compare;
mod ui_pixels;
mod ui_q_bound;
mod ui_random_keys;
mod ui_screen;
mod ui_script;
mod ui_snapshots;
mod ui_truth;
