//! The lesson's key bar at 80 columns (issue 17's screen work): the keys a student needs
//! first (run, page, step, play, challenge, params) stay, and `? more` says the rest are in
//! the help, which lists every key a bar leaves out. Wider screens show the whole bar.
//! All of it comes from the one key table.

use crate::ui_screen::{app, screen};
use rltutor::app::keymap::{BINDINGS, KeyBar, key_bar};

fn last_row(shown: &str) -> String {
    shown.lines().last().unwrap_or("").to_string()
}

#[test]
fn the_80_column_key_bar_keeps_the_needed_keys_and_says_more() {
    let mut app = app();
    app.open_lesson_id("frozen-lake").unwrap();
    let bar = last_row(&screen(&app, 80, 24));
    for needed in [
        "Space run/pause",
        "←→ page",
        "n step",
        "p play",
        "c challenge",
        "Tab params",
        "? more",
    ] {
        assert!(bar.contains(needed), "`{needed}` in the bar: {bar}");
    }
    // Everything the bar leaves out is in the `?` help.
    for binding in BINDINGS {
        for entry in binding.bars.iter().filter(|e| e.bar == KeyBar::Text) {
            if !bar.contains(&format!("{} {}", entry.keys, entry.what)) {
                assert!(
                    binding.help.is_some(),
                    "{entry:?} is left out and not in the help"
                );
            }
        }
    }
    // At 200 columns: the whole bar, in the table's order, and no "more".
    let wide = last_row(&screen(&app, 200, 60));
    let mut at = 0;
    for (keys, what) in key_bar(KeyBar::Text, false) {
        let label = format!("{keys} {what}");
        let found = wide[at..]
            .find(&label)
            .unwrap_or_else(|| panic!("`{label}` after column {at}: {wide}"));
        at += found + label.len();
    }
    assert!(!wide.contains("? more"), "{wide}");
}
