//! Thousands of random keys at random sizes (some below 80x24) on every screen: the tutor
//! must never panic, whatever the student presses.

use rand::RngExt;
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use rltutor::app::{App, Driver, Key, ProgressLink, Screen};

const KEYS: &[Key] = &[
    Key::Enter,
    Key::Esc,
    Key::Tab,
    Key::BackTab,
    Key::Backspace,
    Key::Delete,
    Key::Up,
    Key::Down,
    Key::Left,
    Key::Right,
    Key::PageUp,
    Key::PageDown,
    Key::Home,
    Key::End,
    Key::Ctrl('c'),
];
const CHARS: &str = " nfgcHprqd?+-=hjklsx0123456789.e-abz";

fn lessons() -> Vec<rltutor::lesson::Lesson> {
    crate::support::fixtures::lessons()
}

fn random_key(rng: &mut rltutor::rl::seeding::Rng) -> Key {
    if rng.random_range(0..3) == 0 {
        KEYS[rng.random_range(0..KEYS.len())]
    } else {
        let chars: Vec<char> = CHARS.chars().collect();
        Key::Char(chars[rng.random_range(0..chars.len())])
    }
}

#[test]
fn random_keys_at_random_sizes_never_panic() {
    let lessons = lessons();
    let mut rng = rltutor::rl::seeding::stream(7, "ui-random-keys");
    let mut terminal = Terminal::new(TestBackend::new(80, 24)).unwrap();
    let mut visited_lessons = std::collections::BTreeSet::new();
    for round in 0..(lessons.len() * 2) {
        let mut app = App::new(lessons.clone(), Driver::Inline, ProgressLink::in_memory());
        app.ascii = round % 2 == 1;
        app.color = round % 3 != 0;
        // Every lesson in turn, plus the menu and play mode on their own.
        match round % (lessons.len() + 2) {
            i if i < lessons.len() => app.open_lesson(i),
            i if i == lessons.len() => app.open_play("Taxi-v3", &[]).unwrap(),
            _ => {}
        }
        for _ in 0..600 {
            if rng.random_range(0..40) == 0 {
                let (w, h) = (rng.random_range(1..170), rng.random_range(1..55));
                terminal.backend_mut().resize(w, h);
                terminal.resize(ratatui::layout::Rect::new(0, 0, w, h)).unwrap();
            }
            let key = random_key(&mut rng);
            app.handle_key(key);
            if app.quit {
                // Quitting is fine; start over on the menu.
                app.quit = false;
                if app.screen == Screen::Play && app.lesson.is_none() {
                    app.play = None;
                    app.screen = Screen::Menu;
                }
            }
            if let Some(l) = &app.lesson {
                visited_lessons.insert(l.lesson.id.clone());
            }
            app.tick();
            let frame = terminal.draw(|f| rltutor::ui::draw(&app, f)).unwrap();
            if app.ascii {
                let area = frame.area;
                for y in 0..area.height {
                    for x in 0..area.width {
                        let symbol = frame.buffer[(x, y)].symbol();
                        assert!(
                            symbol.is_ascii(),
                            "--ascii drew {symbol:?} at {x},{y} on {:?}",
                            app.screen
                        );
                    }
                }
            }
        }
    }
    assert_eq!(visited_lessons.len(), lessons.len(), "every lesson was visited");
}
