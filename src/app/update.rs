//! [`update`]: the one place an [`Action`] changes the app.

use super::{Action, App, Focus, Overlay, keymap};
use crate::train::runner::Command;
use crate::train::snapshot::Speed;

/// Applies an action to the app: the one place state changes.
pub fn update(app: &mut App, action: Action) {
    let overlay = app.overlay;
    apply(app, action);
    app.show_save_news();
    // A popup opens at its top.
    if app.overlay != overlay {
        app.overlay_scroll = 0;
    }
}

fn apply(app: &mut App, action: Action) {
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
        Action::FirstPage => app.go_to_page(0),
        Action::ScrollUp => app.scroll_page(-1),
        Action::ScrollDown => app.scroll_page(1),
        Action::OverlayScroll(by) => {
            let wanted = (i32::from(app.overlay_scroll) + by).clamp(0, i32::from(u16::MAX));
            app.overlay_scroll = app.overlay_limit.clamp(wanted as u16);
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
        typed @ (Action::Input(_) | Action::InputBackspace | Action::Submit | Action::Cancel)
            if app.compare_typing() =>
        {
            compare_action(app, typed);
        }
        Action::Input(c) => app.input(c),
        Action::InputBackspace => app.backspace(),
        Action::Submit => app.submit(),
        Action::Cancel => app.cancel_typing(),
        Action::ResetAgent => app.reset_agent(),
        Action::ToggleTruth => app.toggle_truth(),
        Action::StepFilter(step) => {
            if let Some(l) = app.lesson.as_mut() {
                let filters = l.snapshot.filter_maps.as_ref().map_or(0, |m| m.filters);
                if filters == 0 {
                    l.message = Some("no filter map on this page: it shows a convolutional Q-network's filters (DQN on MinAtar)".to_string());
                } else {
                    l.filter = (l.filter as i64 + i64::from(step)).rem_euclid(filters as i64) as usize;
                }
            }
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
        Action::StepChallenge(by) => {
            app.overlay_scroll = 0;
            app.step_challenge(by);
        }
        Action::OpenCompare => app.open_compare(),
        compare @ (Action::CompareRow(_)
        | Action::CompareChange(_)
        | Action::CompareEdit
        | Action::CompareStart
        | Action::ComparePause
        | Action::CompareBand
        | Action::CompareMeasure
        | Action::CompareAgain
        | Action::CompareScroll(_)) => compare_action(app, compare),
    }
}

/// An action on the open comparison view (its form, its runs, the value typed into it).
fn compare_action(app: &mut App, action: Action) {
    let Some(view) = app.compare_mut() else {
        return;
    };
    match action {
        Action::Input(c) => view.input(c),
        Action::InputBackspace => view.backspace(),
        Action::Submit => view.submit(),
        Action::Cancel => view.cancel_edit(),
        Action::CompareRow(by) => view.move_row(by),
        Action::CompareChange(by) => view.change(by),
        Action::CompareEdit => view.start_edit(),
        Action::CompareStart => view.start(),
        Action::ComparePause => view.toggle_pause(),
        Action::CompareBand => view.toggle_band(),
        Action::CompareMeasure => view.toggle_measure(),
        Action::CompareAgain => view.choose_again(),
        Action::CompareScroll(by) => {
            view.scroll = (i32::from(view.scroll) + by).clamp(0, i32::from(u16::MAX)) as u16;
        }
        _ => {}
    }
}

impl App {
    /// Whether keys are typed into the comparison form.
    fn compare_typing(&self) -> bool {
        self.compare_view().is_some_and(|v| v.editing.is_some())
    }

    /// The page text one line up (-1) or down (+1), no further than it goes.
    fn scroll_page(&mut self, by: i32) {
        if let Some(l) = self.lesson.as_mut() {
            l.scroll = if by < 0 {
                l.scroll.saturating_sub(1)
            } else {
                self.page_limit.clamp(l.scroll.saturating_add(1))
            };
        }
    }

    /// Esc while a value or an answer is typed: the typing ends, the text is dropped.
    fn cancel_typing(&mut self) {
        if let Some(l) = self.lesson.as_mut() {
            l.editing = None;
            l.param_error = None;
            l.challenge.typing = false;
        }
    }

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

    /// `r`: a fresh agent (or V = 0 again) with the student's settings kept, and a status
    /// message that says so.
    fn reset_agent(&mut self) {
        if let Some(l) = self.lesson.as_mut() {
            if l.is_planner() {
                l.send(Command::Reset);
            } else {
                // The spec holds the student's edits (the panel keeps it in step).
                let spec = l.spec.clone();
                let running = l.snapshot.is_running();
                l.rebuild(spec);
                if running {
                    l.send(Command::Run);
                }
            }
            self.after_snapshot();
        }
        if let Some(l) = self.lesson.as_mut() {
            let edits = l.spec_edits();
            l.message = Some(if l.is_planner() {
                format!("reset: V = 0 again, sweeps from 0; settings kept{edits}")
            } else {
                format!("reset: a fresh agent, episodes and charts cleared; settings kept{edits}")
            });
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
