//! A pass saved with its record (see [`crate::lesson::passes`]), so a teacher can re-run it;
//! and what saving did, told where the student is.

use super::{App, LessonState, Overlay};
use crate::lesson::passes::{Evidence, PassRecord, PlannerState};
use crate::train::runner::RunSpec;

impl LessonState {
    /// The planner page as it stands, its microscope on `state` (`None` on an agent page).
    pub(super) fn planner_state(&self, state: usize) -> Option<PlannerState> {
        let RunSpec::Planner(config) = &self.spec else {
            return None;
        };
        Some(PlannerState {
            env_args: config.env_args.clone(),
            gamma: config.gamma,
            theta: config.theta,
            sweeps: self.snapshot.planner.as_ref().map_or(0, |p| p.sweeps),
            state,
        })
    }
}

impl App {
    /// Challenge `index` of the open lesson passed with `score`, saved with what was graded
    /// (`None`: nothing to re-run it from, so the pass cannot be verified).
    pub(super) fn record_pass(&mut self, index: usize, score: f64, evidence: Option<Evidence>) {
        let Some(lesson) = self.lesson.as_ref() else {
            return;
        };
        let id = lesson.lesson.id.clone();
        match evidence {
            Some(evidence) => {
                let record = PassRecord::new(&lesson.lesson, index, lesson.page, score, evidence);
                self.progress.pass_recorded(&id, record, score);
            }
            None => self.progress.challenge_passed(&id, index, score),
        }
    }

    /// What saving did since the last action or frame (a failure, the recovery, a file
    /// moved aside), told where the student is: the lesson's status line, the challenge's
    /// result while its window is open, and the menu's notice.
    pub(super) fn show_save_news(&mut self) {
        let Some(news) = self.progress.take_news() else {
            return;
        };
        if let Some(lesson) = self.lesson.as_mut() {
            lesson.message = Some(news.clone());
            if self.overlay == Some(Overlay::Challenge) {
                let result = lesson.challenge.message.take();
                lesson.challenge.message =
                    Some(result.map_or_else(|| news.clone(), |r| format!("{r}\n\n{news}")));
            }
        }
        self.notice = Some(news);
    }
}
