//! [`update`]: the one place an [`Action`] changes the app.

use super::{Action, App, Focus, Overlay, keymap};
use crate::train::runner::Command;
use crate::train::snapshot::Speed;

/// Applies an action to the app: the one place state changes.
pub fn update(app: &mut App, action: Action) {
    match action {
        Action::Quit => app.quit = true,
        Action::Back => app.back(),
        Action::ToggleHelp => app.toggle_help(),
        Action::CloseOverlay => app.overlay = None,
        Action::MenuUp => app.menu_selected = app.menu_selected.saturating_sub(1),
        Action::MenuDown => {
            app.menu_selected = (app.menu_selected + 1).min(app.lessons.len().saturating_sub(1));
        }
        Action::OpenSelected => app.open_lesson(app.menu_selected),
        Action::NextPage => {
            if let Some(page) = app.lesson.as_ref().map(|l| l.page + 1) {
                app.go_to_page(page);
            }
        }
        Action::PrevPage => {
            if let Some(page) = app.lesson.as_ref().map(|l| l.page.saturating_sub(1)) {
                app.go_to_page(page);
            }
        }
        Action::ScrollUp => {
            if let Some(l) = app.lesson.as_mut() {
                l.scroll = l.scroll.saturating_sub(1);
            }
        }
        Action::ScrollDown => {
            if let Some(l) = app.lesson.as_mut() {
                l.scroll = (l.scroll + 1).min(200);
            }
        }
        Action::ToggleRun => app.toggle_run(),
        Action::StepOnce => app.step_once(),
        Action::Faster => app.set_speed(Speed::faster),
        Action::Slower => app.set_speed(Speed::slower),
        Action::FullSpeed => app.set_speed(|s| {
            if s == Speed::Full {
                Speed::PerSecond(30)
            } else {
                Speed::Full
            }
        }),
        Action::ToggleFocus => app.toggle_focus(),
        Action::ParamUp => app.select_param(-1),
        Action::ParamDown => app.select_param(1),
        Action::Nudge(direction) => app.nudge_param(direction),
        Action::StartEdit => app.start_edit(),
        Action::Input(c) => app.input(c),
        Action::InputBackspace => app.backspace(),
        Action::Submit => app.submit(),
        Action::Cancel => {
            if let Some(l) = app.lesson.as_mut() {
                l.editing = None;
                l.param_error = None;
                l.challenge.typing = false;
            }
        }
        Action::ResetAgent => {
            if let Some(l) = app.lesson.as_mut() {
                l.send(Command::Reset);
            }
            app.after_snapshot();
        }
        Action::EnterPlay => app.enter_play(),
        Action::PlayAction(a) => {
            if let Some(p) = app.play.as_mut() {
                p.act(a);
            }
        }
        Action::PlayRestart => {
            if let Some(p) = app.play.as_mut() {
                p.restart();
            }
        }
        Action::PlayCompare => app.play_compare(),
        Action::Evaluate => app.evaluate(),
        Action::OpenChallenge => app.open_challenge(),
        Action::Grade => app.grade(),
        Action::Hint => app.hint(),
        Action::MoveCursor(dx, dy) => app.move_cursor(dx, dy),
        Action::HelpScroll(by) => app.scroll_help(by),
        Action::StepChallenge(by) => app.step_challenge(by),
        Action::ChallengeScroll(by) => app.scroll_challenge(by),
    }
}

impl App {
    fn toggle_help(&mut self) {
        self.help_scroll = 0;
        self.overlay = if self.overlay == Some(Overlay::Help) {
            None
        } else {
            Some(Overlay::Help)
        }
    }

    fn scroll_help(&mut self, by: i32) {
        let lines: usize = keymap::help_sections()
            .iter()
            .map(|(_, keys)| keys.len() + 2)
            .sum();
        self.help_scroll = (i32::from(self.help_scroll) + by).clamp(0, lines as i32) as u16;
    }

    fn toggle_focus(&mut self) {
        if let Some(l) = self.lesson.as_mut() {
            l.focus = match l.focus {
                Focus::Text => Focus::Params,
                Focus::Params => Focus::Text,
            };
            l.editing = None;
            l.param_error = None;
        }
    }

    fn play_compare(&mut self) {
        if let Some(p) = self.play.as_mut() {
            p.compare_with_random();
            // The trained agent drives the same start, greedily.
            let reset_seed = p.episode_seed;
            if let Some(lesson) = self.lesson.as_mut()
                && !lesson.is_planner()
            {
                lesson.send(Command::Demo { reset_seed });
            }
        }
    }

    fn open_challenge(&mut self) {
        if self
            .lesson
            .as_ref()
            .is_some_and(|l| !l.lesson.challenges.is_empty())
        {
            self.overlay = Some(Overlay::Challenge);
        } else if let Some(l) = self.lesson.as_mut() {
            l.message = Some("this lesson has no challenge".to_string());
        }
    }
}
