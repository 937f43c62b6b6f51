//! The comparison view in the app: opening it on a page (`x`), reaching it, and leaving it.

use super::compare::{CompareView, Stage};
use super::driver::Driver;
use super::state::App;
use crate::train::compare::live::Where;

impl App {
    /// `x`: the comparison view on this page (the page's own training pauses: the runs
    /// want every core).
    pub(super) fn open_compare(&mut self) {
        let place = match self.driver {
            Driver::Thread => Where::Threads(std::thread::available_parallelism().map_or(1, |n| n.get())),
            Driver::Inline => Where::Inline,
        };
        let Some(lesson) = self.lesson.as_mut() else {
            return;
        };
        let crate::train::runner::RunSpec::Agent(base) = lesson.spec.clone() else {
            lesson.message =
                Some("a comparison trains agents over many seeds; this page runs a planner".into());
            return;
        };
        if lesson.snapshot.is_running() {
            lesson.send(crate::train::runner::Command::Pause);
            lesson.message = Some("training paused for the comparison; Space goes on".into());
        }
        let rows = lesson.panel_rows();
        let preset = lesson.lesson.pages[lesson.page].compare.as_ref();
        lesson.compare = Some(CompareView::new(base, &rows, preset, place));
        self.overlay = None;
    }

    pub fn compare_view(&self) -> Option<&CompareView> {
        self.lesson.as_ref()?.compare.as_ref()
    }

    pub(super) fn compare_mut(&mut self) -> Option<&mut CompareView> {
        self.lesson.as_mut()?.compare.as_mut()
    }

    /// Esc in the view: cancel the runs under way, else back to the page.
    pub(super) fn compare_back(&mut self) {
        let Some(lesson) = self.lesson.as_mut() else {
            return;
        };
        match lesson.compare.as_ref().map(CompareView::stage) {
            Some(Stage::Running | Stage::Paused) => {
                if let Some(view) = lesson.compare.as_mut() {
                    view.cancel();
                }
            }
            Some(_) => lesson.compare = None,
            None => {}
        }
    }
}
