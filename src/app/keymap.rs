//! Keys to actions, by screen and focus. The `?` overlay lists the same bindings from
//! [`HELP`], so what is shown is what works.

use super::{Action, App, Focus, Key, Overlay, Screen};

/// The help overlay's sections: (title, [(keys, what they do)]).
pub const HELP: &[(&str, &[(&str, &str)])] = &[
    (
        "Everywhere",
        &[
            ("?", "this help (↑↓ scroll, other keys close)"),
            ("Esc / q", "back (the menu: quit)"),
            ("Ctrl-C", "quit from anywhere"),
        ],
    ),
    ("Menu", &[("↑↓ / j k", "choose a lesson"), ("Enter", "open it")]),
    (
        "Lesson",
        &[
            ("← → / h l", "previous / next page (also PgUp PgDn)"),
            ("↑ ↓ / j k", "scroll the page"),
            ("Space", "run / pause training"),
            ("n", "one step (one sweep) and the update microscope"),
            ("+ / -", "faster / slower"),
            ("f", "full speed (again: back to 30/s)"),
            ("Tab", "focus the hyperparameters"),
            ("r", "reset the agent"),
            ("p", "play the environment yourself"),
            ("g", "greedy evaluation (last page: grades the challenge)"),
            ("c", "the challenge"),
            ("H", "a hint (again: the next one)"),
        ],
    ),
    (
        "Hyperparameters (after Tab)",
        &[
            ("↑ ↓ / j k", "choose one"),
            ("← → / h l", "nudge it"),
            ("Enter", "type a value, Enter applies, Esc cancels"),
            ("Tab / Esc", "back to the page"),
        ],
    ),
    (
        "Microscope",
        &[
            ("n", "another step"),
            ("arrows", "planner: choose the cell to explain"),
            ("Esc", "close"),
        ],
    ),
    (
        "Play",
        &[
            (
                "arrows / hjkl",
                "move (Taxi: p pick up, d drop off; dice: s stay, x quit)",
            ),
            ("0-9", "take action by number"),
            ("c", "compare with a random agent"),
            ("r", "a new episode"),
            ("Esc / q", "stop playing"),
        ],
    ),
];

/// The action a key means right now, if any.
pub fn action_for(app: &App, key: Key) -> Option<Action> {
    if key == Key::Ctrl('c') {
        return Some(Action::Quit);
    }
    // Typing a value or an answer takes every printable key.
    if let Some(lesson) = app.lesson.as_ref() {
        let typing_answer = app.overlay == Some(Overlay::Challenge)
            && matches!(
                lesson.lesson.challenge.as_ref().map(|c| &c.goal),
                Some(crate::lesson::Goal::Answer { .. })
            );
        if (lesson.editing.is_some() && app.overlay.is_none() && app.play.is_none()) || typing_answer {
            return match key {
                Key::Char(c) if !c.is_control() => Some(Action::Input(c)),
                Key::Backspace => Some(Action::InputBackspace),
                Key::Enter => Some(Action::Submit),
                Key::Esc if typing_answer => Some(Action::CloseOverlay),
                Key::Esc => Some(Action::Cancel),
                Key::Char('?') => Some(Action::ToggleHelp),
                _ => None,
            };
        }
    }
    match app.overlay {
        Some(Overlay::Help) => {
            return Some(match key {
                Key::Up | Key::Char('k') => Action::HelpScroll(-1),
                Key::Down | Key::Char('j') => Action::HelpScroll(1),
                Key::PageUp => Action::HelpScroll(-10),
                Key::PageDown => Action::HelpScroll(10),
                _ => Action::CloseOverlay,
            });
        }
        Some(Overlay::Microscope) => {
            let planner = app.lesson.as_ref().is_some_and(|l| l.is_planner());
            return match key {
                Key::Char('n') => Some(Action::StepOnce),
                Key::Char('?') => Some(Action::ToggleHelp),
                Key::Left | Key::Char('h') if planner => Some(Action::MoveCursor(-1, 0)),
                Key::Right | Key::Char('l') if planner => Some(Action::MoveCursor(1, 0)),
                Key::Up | Key::Char('k') if planner => Some(Action::MoveCursor(0, -1)),
                Key::Down | Key::Char('j') if planner => Some(Action::MoveCursor(0, 1)),
                Key::Char(' ') => Some(Action::ToggleRun),
                _ => Some(Action::CloseOverlay),
            };
        }
        Some(Overlay::Challenge) => {
            return match key {
                Key::Enter | Key::Char('e') => Some(Action::Grade),
                Key::Char('H') => Some(Action::Hint),
                Key::Char('?') => Some(Action::ToggleHelp),
                Key::Char(' ') => Some(Action::ToggleRun),
                _ => Some(Action::CloseOverlay),
            };
        }
        Some(Overlay::Hints) => {
            return match key {
                Key::Char('H') => Some(Action::Hint),
                _ => Some(Action::CloseOverlay),
            };
        }
        None => {}
    }
    if app.play.is_some() {
        return play_action(app, key);
    }
    match app.screen {
        Screen::Menu => match key {
            Key::Up | Key::Char('k') => Some(Action::MenuUp),
            Key::Down | Key::Char('j') => Some(Action::MenuDown),
            Key::Enter | Key::Right | Key::Char('l') => Some(Action::OpenSelected),
            Key::Esc | Key::Char('q') => Some(Action::Back),
            Key::Char('?') => Some(Action::ToggleHelp),
            _ => None,
        },
        Screen::Play => None,
        Screen::Lesson => {
            let focus = app.lesson.as_ref().map_or(Focus::Text, |l| l.focus);
            let common = match key {
                Key::Char(' ') => Some(Action::ToggleRun),
                Key::Char('n') => Some(Action::StepOnce),
                Key::Char('+') | Key::Char('=') => Some(Action::Faster),
                Key::Char('-') | Key::Char('_') => Some(Action::Slower),
                Key::Char('f') => Some(Action::FullSpeed),
                Key::Tab | Key::BackTab => Some(Action::ToggleFocus),
                Key::Char('r') => Some(Action::ResetAgent),
                Key::Char('p') => Some(Action::EnterPlay),
                Key::Char('g') => Some(Action::Evaluate),
                Key::Char('c') => Some(Action::OpenChallenge),
                Key::Char('H') => Some(Action::Hint),
                Key::Char('?') => Some(Action::ToggleHelp),
                Key::Esc | Key::Char('q') => Some(Action::Back),
                Key::PageDown => Some(Action::NextPage),
                Key::PageUp => Some(Action::PrevPage),
                _ => None,
            };
            if common.is_some() {
                return common;
            }
            match focus {
                Focus::Text => match key {
                    Key::Right | Key::Char('l') => Some(Action::NextPage),
                    Key::Left | Key::Char('h') => Some(Action::PrevPage),
                    Key::Down | Key::Char('j') => Some(Action::ScrollDown),
                    Key::Up | Key::Char('k') => Some(Action::ScrollUp),
                    _ => None,
                },
                Focus::Params => match key {
                    Key::Up | Key::Char('k') => Some(Action::ParamUp),
                    Key::Down | Key::Char('j') => Some(Action::ParamDown),
                    Key::Left | Key::Char('h') => Some(Action::Nudge(-1)),
                    Key::Right | Key::Char('l') => Some(Action::Nudge(1)),
                    Key::Enter => Some(Action::StartEdit),
                    _ => None,
                },
            }
        }
    }
}

fn play_action(app: &App, key: Key) -> Option<Action> {
    let play = app.play.as_ref()?;
    let id = play.env_id.to_ascii_lowercase();
    let n = play.n_actions();
    let by_env = if id.starts_with("taxi") {
        match key {
            Key::Down | Key::Char('j') => Some(0),
            Key::Up | Key::Char('k') => Some(1),
            Key::Right | Key::Char('l') => Some(2),
            Key::Left | Key::Char('h') => Some(3),
            Key::Char('p') => Some(4),
            Key::Char('d') => Some(5),
            // Enter picks up while the passenger waits, drops off once aboard.
            Key::Enter => Some(if taxi_carrying(play) { 5 } else { 4 }),
            _ => None,
        }
    } else if id.starts_with("cartpole") {
        match key {
            Key::Left | Key::Char('h') => Some(0),
            Key::Right | Key::Char('l') => Some(1),
            _ => None,
        }
    } else if id.starts_with("dice") {
        match key {
            Key::Char('s') => Some(0),
            Key::Char('x') => Some(1),
            _ => None,
        }
    } else if n == 4 {
        match key {
            Key::Left | Key::Char('h') => Some(0),
            Key::Down | Key::Char('j') => Some(1),
            Key::Right | Key::Char('l') => Some(2),
            Key::Up | Key::Char('k') => Some(3),
            _ => None,
        }
    } else {
        None
    };
    if let Some(a) = by_env {
        return Some(Action::PlayAction(a));
    }
    match key {
        Key::Char(c) if c.is_ascii_digit() && (c as usize - '0' as usize) < n => {
            Some(Action::PlayAction(c as usize - '0' as usize))
        }
        Key::Char('c') => Some(Action::PlayCompare),
        Key::Char('r') => Some(Action::PlayRestart),
        Key::Char('?') => Some(Action::ToggleHelp),
        Key::Esc | Key::Char('q') => Some(Action::Back),
        _ => None,
    }
}

fn taxi_carrying(play: &super::play::PlayState) -> bool {
    matches!(play.frame(), crate::rl::env::Frame::Taxi(t) if t.passenger == 4)
}
