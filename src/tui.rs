//! The terminal, set up and restored here and nowhere else: raw mode and the alternate
//! screen on start; on exit, on Ctrl-C and on a panic (ratatui's hook) raw mode off, the
//! alternate screen left, the cursor shown. The loop draws from the latest snapshot at up
//! to ~30 frames a second, only when something changed, and never waits on training.

use crate::app::{App, Key};
use crate::error::Failure;
use crate::train::drivers::FRAME;
use ratatui::crossterm::cursor::Show;
use ratatui::crossterm::event::{self, Event, KeyCode, KeyEvent, KeyEventKind, KeyModifiers};
use ratatui::crossterm::execute;
use ratatui::crossterm::terminal::{
    EnterAlternateScreen, LeaveAlternateScreen, disable_raw_mode, enable_raw_mode,
};
use std::io::IsTerminal;
use std::time::Instant;

/// Raw mode and the alternate screen, with a panic hook that restores the terminal before
/// a panic of the UI prints. The training thread's panics are caught there and shown on
/// screen (the terminal stays the tutor's).
fn init() -> std::io::Result<ratatui::DefaultTerminal> {
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        if std::thread::current().name() == Some(crate::train::drivers::THREAD_NAME) {
            return;
        }
        restore();
        previous(info);
    }));
    enable_raw_mode()?;
    execute!(std::io::stdout(), EnterAlternateScreen)?;
    ratatui::Terminal::new(ratatui::backend::CrosstermBackend::new(std::io::stdout()))
}

/// Raw mode off, the alternate screen left, the cursor shown. Safe to call more than once.
pub fn restore() {
    let _ = disable_raw_mode();
    let _ = execute!(std::io::stdout(), LeaveAlternateScreen, Show);
}

/// Converts a crossterm key to the app's own key type.
pub fn convert_key(key: KeyEvent) -> Option<Key> {
    if key.kind == KeyEventKind::Release {
        return None;
    }
    let ctrl = key.modifiers.contains(KeyModifiers::CONTROL);
    Some(match key.code {
        KeyCode::Char(c) if ctrl => Key::Ctrl(c.to_ascii_lowercase()),
        KeyCode::Char(c) => Key::Char(c),
        KeyCode::Enter => Key::Enter,
        KeyCode::Esc => Key::Esc,
        KeyCode::Tab => Key::Tab,
        KeyCode::BackTab => Key::BackTab,
        KeyCode::Backspace => Key::Backspace,
        KeyCode::Delete => Key::Delete,
        KeyCode::Up => Key::Up,
        KeyCode::Down => Key::Down,
        KeyCode::Left => Key::Left,
        KeyCode::Right => Key::Right,
        KeyCode::PageUp => Key::PageUp,
        KeyCode::PageDown => Key::PageDown,
        KeyCode::Home => Key::Home,
        KeyCode::End => Key::End,
        _ => return None,
    })
}

/// Refuses to start without a terminal on both ends, pointing to the headless modes.
pub fn require_terminal() -> Result<(), Failure> {
    if std::io::stdin().is_terminal() && std::io::stdout().is_terminal() {
        Ok(())
    } else {
        Err(Failure::bad(
            "the tutor needs a terminal on stdin and stdout, and this is not one; \
             to train headless use `rltutor run --lesson ID` (or `--env ENV --agent AGENT`), \
             to drive the tutor from a file use `rltutor script FILE`",
        ))
    }
}

/// Where the tutor opens.
#[derive(Clone, Debug, PartialEq)]
pub enum Start {
    Menu,
    Lesson(String),
    Play {
        env: String,
        env_args: Vec<(String, String)>,
    },
}

/// Loads the lessons and the saved progress and builds the app, checking the start
/// (an unknown lesson or environment is refused before the terminal is touched).
pub fn build_app(lessons: Vec<crate::lesson::Lesson>, ascii: bool, start: &Start) -> Result<App, Failure> {
    let (progress, notice) = match crate::lesson::progress::ProgressStore::open_default() {
        Ok((store, progress, notice)) => (crate::app::ProgressLink::with_store(store, progress), notice),
        Err(e) => (
            crate::app::ProgressLink::in_memory(),
            Some(format!(
                "could not open your progress file ({e}); progress will not be saved this time"
            )),
        ),
    };
    let mut app = App::new(lessons, crate::app::Driver::Thread, progress);
    app.ascii = ascii;
    app.notice = notice;
    match start {
        Start::Menu => {}
        Start::Lesson(id) => {
            if let Err(why) = app.open_lesson_id(id) {
                return Err(Failure::bad(why.to_string()));
            }
        }
        Start::Play { env, env_args } => app
            .open_play(env, env_args)
            .map_err(|e| Failure::bad(e.to_string()))?,
    }
    Ok(app)
}

/// Runs the tutor in the terminal until the student quits.
pub fn run(mut app: App) -> Result<(), Failure> {
    require_terminal()?;
    let mut terminal = init().map_err(|e| {
        restore();
        Failure::Failed(format!("could not set up the terminal: {e}"))
    })?;
    let result = event_loop(&mut terminal, &mut app);
    restore();
    result.map_err(|e| Failure::Failed(format!("terminal error: {e}")))
}

fn event_loop(terminal: &mut ratatui::DefaultTerminal, app: &mut App) -> std::io::Result<()> {
    let mut dirty = true;
    // Frames tick at a fixed rate whether or not anything is drawn, so that waiting for
    // the next one sleeps in `poll` (a paused tutor uses next to no CPU).
    let mut next_frame = Instant::now();
    loop {
        let now = Instant::now();
        if now >= next_frame {
            next_frame = now + FRAME;
            if app.tick() {
                dirty = true;
            }
            if let Some(why) = app.progress.save_error.take() {
                app.notice = Some(why);
                dirty = true;
            }
        }
        if dirty {
            terminal.draw(|frame| crate::ui::draw(app, frame))?;
            dirty = false;
        }
        if app.quit {
            return Ok(());
        }
        let timeout = next_frame.saturating_duration_since(Instant::now());
        if event::poll(timeout)? {
            // Take every event that is waiting, then draw once.
            loop {
                match event::read()? {
                    Event::Key(key) => {
                        if let Some(key) = convert_key(key) {
                            app.handle_key(key);
                        }
                    }
                    Event::Resize(_, _) => terminal.autoresize()?,
                    _ => {}
                }
                dirty = true;
                if app.quit || !event::poll(std::time::Duration::ZERO)? {
                    break;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn converts_ctrl_c_and_plain_keys() {
        let ev = |code, mods| KeyEvent::new(code, mods);
        assert_eq!(
            convert_key(ev(KeyCode::Char('c'), KeyModifiers::CONTROL)),
            Some(Key::Ctrl('c'))
        );
        assert_eq!(
            convert_key(ev(KeyCode::Char('H'), KeyModifiers::SHIFT)),
            Some(Key::Char('H'))
        );
        assert_eq!(
            convert_key(ev(KeyCode::PageDown, KeyModifiers::NONE)),
            Some(Key::PageDown)
        );
    }
}
