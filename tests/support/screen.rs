//! The tutor's screen as text, drawn by the real `ui::draw` on ratatui's test backend, and
//! keys pressed by name: what the `tutor` tests look at and type.

use ratatui::Terminal;
use ratatui::backend::TestBackend;
use rltutor::app::{App, Driver, Key, ProgressLink};

/// The tutor on `lessons` as the screen tests see it: trained inline (in virtual time),
/// progress kept in memory, no colour.
pub fn app_with(lessons: Vec<rltutor::lesson::Lesson>) -> App {
    let mut app = App::new(lessons, Driver::Inline, ProgressLink::in_memory());
    app.color = false;
    app
}

/// The screen's rows as text, `w` cells each.
pub fn rows(app: &App, w: u16, h: u16) -> Vec<String> {
    let mut terminal = Terminal::new(TestBackend::new(w, h)).unwrap();
    terminal.draw(|f| rltutor::ui::draw(app, f)).unwrap();
    let buffer = terminal.backend().buffer().clone();
    (0..h)
        .map(|y| (0..w).map(|x| buffer[(x, y)].symbol()).collect::<String>())
        .collect()
}

/// The screen as one text, its rows joined by newlines.
pub fn screen(app: &App, w: u16, h: u16) -> String {
    rows(app, w, h).join("\n")
}

/// Presses keys given by their script names (`right`, `esc`, `c`).
pub fn press(app: &mut App, keys: &[&str]) {
    for k in keys {
        app.handle_key(Key::parse(k).unwrap());
    }
}

/// Asserts that the screen at 80x24 shows every one of `present` and none of `absent`,
/// printing it whole if not.
#[track_caller]
pub fn assert_at_80x24(app: &App, present: &[&str], absent: &[&str]) {
    let shown = screen(app, 80, 24);
    for text in present {
        assert!(shown.contains(text), "`{text}` is not on the screen:\n{shown}");
    }
    for text in absent {
        assert!(!shown.contains(text), "`{text}` is on the screen:\n{shown}");
    }
}
