//! [`update`]: the one place an [`Action`] changes the app.

use super::compare::CompareView;
use super::{Action, App, Focus, Overlay, keymap};
use crate::train::runner::Command;
use crate::train::snapshot::Speed;

/// Applies an action to the app: the one place state changes.
pub fn update(app: &mut App, action: Action) {
    let overlay = app.overlay;
    apply(app, action);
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
        Action::ScrollUp => {
            if let Some(l) = app.lesson.as_mut() {
                l.scroll = l.scroll.saturating_sub(1);
            }
        }
        Action::ScrollDown => {
            if let Some(l) = app.lesson.as_mut() {
                l.scroll = app.page_limit.clamp(l.scroll.saturating_add(1));
            }
        }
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
        Action::Input(c) if app.compare_typing() => with_view(app, |v| v.input(c)),
        Action::InputBackspace if app.compare_typing() => with_view(app, CompareView::backspace),
        Action::Submit if app.compare_typing() => with_view(app, CompareView::submit),
        Action::Cancel if app.compare_typing() => with_view(app, CompareView::cancel_edit),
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
        Action::ResetAgent => app.reset_agent(),
        Action::ToggleTruth => app.toggle_truth(),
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
        Action::CompareRow(by) => with_view(app, |v| v.move_row(by)),
        Action::CompareChange(by) => with_view(app, |v| v.change(by)),
        Action::CompareEdit => with_view(app, CompareView::start_edit),
        Action::CompareStart => with_view(app, CompareView::start),
        Action::ComparePause => with_view(app, CompareView::toggle_pause),
        Action::CompareBand => with_view(app, CompareView::toggle_band),
        Action::CompareMeasure => with_view(app, CompareView::toggle_measure),
        Action::CompareAgain => with_view(app, CompareView::choose_again),
        Action::CompareScroll(by) => with_view(app, |v| {
            v.scroll = (i32::from(v.scroll) + by).clamp(0, i32::from(u16::MAX)) as u16;
        }),
    }
}

/// Applies `change` to the open comparison view, if there is one.
fn with_view(app: &mut App, change: impl FnOnce(&mut CompareView)) {
    if let Some(view) = app.compare_mut() {
        change(view);
    }
}

impl App {
    /// Whether keys are typed into the comparison form.
    fn compare_typing(&self) -> bool {
        self.compare_view().is_some_and(|v| v.editing.is_some())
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
                l.send(Command::Rebuild(spec));
                l.send(Command::SetSpeed(l.speed));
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
