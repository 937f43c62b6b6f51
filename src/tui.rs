//! The terminal, set up and restored here and nowhere else: raw mode and the alternate
//! screen on start; on exit, on Ctrl-C, on SIGTERM/SIGHUP/SIGINT/SIGQUIT and on a panic
//! (ratatui's hook) raw mode off, the alternate screen left, the cursor shown. Ctrl-Z (and
//! SIGTSTP) suspends with the terminal restored; `fg` (SIGCONT, also after a SIGSTOP from
//! outside) re-enters raw mode and redraws. The loop draws from the latest snapshot at up
//! to ~30 frames a second, only when something changed, and never waits on training.
//! Progress needs nothing at a signal: it is saved after every change.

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
        Ok((store, loaded)) => {
            let notice = loaded.notice.clone();
            (crate::app::ProgressLink::with_store(store, loaded), notice)
        }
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

/// Runs the tutor in the terminal until the student quits (or a signal ends it).
pub fn run(mut app: App) -> Result<(), Failure> {
    require_terminal()?;
    // Handlers first: a SIGTERM between entering raw mode and the loop must still restore.
    let signals = signals::Signals::register()
        .map_err(|e| Failure::Failed(format!("could not set up the signal handlers: {e}")))?;
    let mut terminal = init().map_err(|e| {
        restore();
        Failure::Failed(format!("could not set up the terminal: {e}"))
    })?;
    let result = event_loop(&mut terminal, &mut app, &signals);
    restore();
    // A failed save is tried once more; if it still fails, the student hears it here.
    if app.progress.unsaved() {
        app.progress.save();
        if let Some(why) = app.progress.failure() {
            eprintln!(
                "rltutor: {}; what you did since the last save could not be kept",
                crate::plain::printable(why)
            );
        }
    }
    match result {
        Ok(None) => Ok(()),
        Ok(Some(signal)) => Err(Failure::Failed(format!(
            "stopped by {signal} (progress is saved after every change)"
        ))),
        Err(e) => Err(Failure::Failed(format!("terminal error: {e}"))),
    }
}

/// Raw mode and the alternate screen again after a suspension, and a full redraw (the shell
/// drew over the screen meanwhile, and ratatui's buffer no longer matches it).
fn resume(terminal: &mut ratatui::DefaultTerminal) -> std::io::Result<()> {
    // crossterm remembers that it turned raw mode on and would do nothing now; after a
    // SIGSTOP from outside the shell has put its own modes back, so forget and redo it.
    let _ = disable_raw_mode();
    enable_raw_mode()?;
    execute!(std::io::stdout(), EnterAlternateScreen)?;
    terminal.clear()
}

/// Ctrl-Z: the terminal back to the shell, the process stopped until `fg`, then resumed.
fn suspend(terminal: &mut ratatui::DefaultTerminal, signals: &signals::Signals) -> std::io::Result<()> {
    restore();
    signals::stop_self()?;
    // Our own SIGCONT is handled here, not again by the loop.
    signals.take_continued();
    resume(terminal)
}

/// Runs until the student quits (`Ok(None)`) or a terminating signal arrives (its name).
fn event_loop(
    terminal: &mut ratatui::DefaultTerminal,
    app: &mut App,
    signals: &signals::Signals,
) -> std::io::Result<Option<&'static str>> {
    let mut dirty = true;
    // Frames tick at a fixed rate whether or not anything is drawn, so that waiting for
    // the next one sleeps in `poll` (a paused tutor uses next to no CPU).
    let mut next_frame = Instant::now();
    loop {
        if let Some(signal) = signals.terminating() {
            return Ok(Some(signal));
        }
        if signals.take_stop_request() {
            suspend(terminal, signals)?;
            dirty = true;
        }
        if signals.take_continued() {
            // Stopped from outside (SIGSTOP) and continued: the shell may have reset the
            // terminal's modes and drawn over the screen.
            resume(terminal)?;
            dirty = true;
        }
        let now = Instant::now();
        if now >= next_frame {
            next_frame = now + FRAME;
            if app.tick() {
                dirty = true;
            }
        }
        if dirty {
            terminal.draw(|frame| crate::ui::draw(app, frame))?;
            dirty = false;
        }
        if app.quit {
            return Ok(None);
        }
        let timeout = next_frame.saturating_duration_since(Instant::now());
        if event::poll(timeout)? {
            // Take every event that is waiting, then draw once.
            loop {
                match event::read()? {
                    Event::Key(key) => match convert_key(key) {
                        // Raw mode turns off the terminal's own Ctrl-Z, so it arrives as a key.
                        Some(Key::Ctrl('z')) => suspend(terminal, signals)?,
                        Some(key) => app.handle_key(key),
                        None => {}
                    },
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

/// The signals the tutor acts on. Handlers only set flags (nothing else is safe inside a
/// signal handler); the loop reads them once a frame. A second terminating signal while the
/// first is still unhandled takes the default action, so a stuck tutor can still be ended.
#[cfg(unix)]
mod signals {
    use signal_hook::consts::{SIGCONT, SIGHUP, SIGINT, SIGQUIT, SIGTERM, SIGTSTP};
    use signal_hook::flag;
    use std::sync::Arc;
    use std::sync::atomic::{AtomicBool, Ordering};

    const TERMINATING: [(i32, &str); 4] = [
        (SIGTERM, "SIGTERM"),
        (SIGHUP, "SIGHUP"),
        (SIGINT, "SIGINT"),
        (SIGQUIT, "SIGQUIT"),
    ];

    pub struct Signals {
        terminating: Vec<(Arc<AtomicBool>, &'static str)>,
        stop: Arc<AtomicBool>,
        cont: Arc<AtomicBool>,
        ids: Vec<signal_hook::SigId>,
    }

    impl Signals {
        pub fn register() -> std::io::Result<Self> {
            let mut ids = Vec::new();
            let mut terminating = Vec::new();
            for (signal, name) in TERMINATING {
                let raised = Arc::new(AtomicBool::new(false));
                ids.push(flag::register_conditional_default(signal, Arc::clone(&raised))?);
                ids.push(flag::register(signal, Arc::clone(&raised))?);
                terminating.push((raised, name));
            }
            let stop = Arc::new(AtomicBool::new(false));
            let cont = Arc::new(AtomicBool::new(false));
            ids.push(flag::register(SIGTSTP, Arc::clone(&stop))?);
            ids.push(flag::register(SIGCONT, Arc::clone(&cont))?);
            Ok(Self {
                terminating,
                stop,
                cont,
                ids,
            })
        }

        pub fn terminating(&self) -> Option<&'static str> {
            self.terminating
                .iter()
                .find(|(raised, _)| raised.load(Ordering::Relaxed))
                .map(|(_, name)| *name)
        }

        pub fn take_stop_request(&self) -> bool {
            self.stop.swap(false, Ordering::Relaxed)
        }

        pub fn take_continued(&self) -> bool {
            self.cont.swap(false, Ordering::Relaxed)
        }
    }

    impl Drop for Signals {
        fn drop(&mut self) {
            for id in self.ids.drain(..) {
                signal_hook::low_level::unregister(id);
            }
        }
    }

    /// Stops the process as the terminal's own Ctrl-Z would; returns once continued.
    pub fn stop_self() -> std::io::Result<()> {
        signal_hook::low_level::raise(signal_hook::consts::SIGSTOP)
    }
}

/// Elsewhere the tutor has no signals to act on.
#[cfg(not(unix))]
mod signals {
    pub struct Signals;

    impl Signals {
        pub fn register() -> std::io::Result<Self> {
            Ok(Self)
        }
        pub fn terminating(&self) -> Option<&'static str> {
            None
        }
        pub fn take_stop_request(&self) -> bool {
            false
        }
        pub fn take_continued(&self) -> bool {
            false
        }
    }

    pub fn stop_self() -> std::io::Result<()> {
        Ok(())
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
