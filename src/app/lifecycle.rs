//! What the [`App`] does over its life: opening a lesson or play mode, a key, a frame of
//! time, the trainer's news; and the actions' logic that [`update`](super::update) calls
//! (pages, running, play, the cursor, the ground-truth view).

use super::challenge_state::ChallengeState;
use super::driver::make_trainer;
use super::error::AppError;
use super::key::Key;
use super::play::PlayState;
use super::screen::{Focus, Overlay, Screen};
use super::state::{App, LessonState, run_spec};
use super::update::update;
use super::{compare, keymap};
use crate::plain::{count, format_number};
use crate::train::runner::{Command, RunSpec};
use crate::train::snapshot::{Speed, Status};

impl App {
    /// Opens a lesson by id; an unknown id is refused with the ids that exist.
    pub fn open_lesson_id(&mut self, id: &str) -> Result<(), AppError> {
        match self.lessons.iter().position(|l| l.id == id) {
            Some(i) => {
                self.menu_selected = i;
                self.open_lesson(i);
                Ok(())
            }
            None => Err(AppError::UnknownLesson {
                id: id.to_string(),
                known: self
                    .lessons
                    .iter()
                    .map(|l| l.id.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            }),
        }
    }

    pub fn open_lesson(&mut self, index: usize) {
        let Some(lesson) = self.lessons.get(index).cloned() else {
            return;
        };
        let spec = run_spec(lesson.setup_at(0));
        // A new trainer counts its snapshots from 0 again: a page filled for the last one
        // must not be taken for this one's.
        self.page_cache.replace(None);
        let mut trainer = make_trainer(self.driver, spec.clone());
        let snapshot = trainer.latest().unwrap_or_default();
        let saved = self.progress.for_lesson(&lesson);
        let current = ChallengeState::first_open(&lesson.challenges, &saved);
        let challenge = ChallengeState::new(current, lesson.challenge(current), saved.challenge(current));
        self.progress.page_seen(&lesson.id, 0);
        self.lesson = Some(LessonState {
            lesson,
            page: 0,
            scroll: 0,
            focus: Focus::Text,
            selected_param: 0,
            editing: None,
            param_error: None,
            param_note: None,
            worker_message: snapshot.message.clone(),
            spec,
            trainer,
            snapshot,
            speed: Speed::PerSecond(30),
            challenge,
            pending_eval: None,
            cursor: 0,
            message: None,
            said_unbounded: false,
            compare: None,
            filter: 0,
        });
        self.screen = Screen::Lesson;
        self.overlay = None;
        self.play = None;
        self.sync_budget();
        self.after_snapshot();
        // Back where the student left off, and saying so.
        if let Some(page) = saved.furthest_page.filter(|&p| p > 0) {
            self.go_to_page(page);
            if let Some(lesson) = self.lesson.as_mut()
                && lesson.page > 0
            {
                lesson.message = Some(format!(
                    "resumed at page {}, the furthest you read; Home goes back to page 1",
                    lesson.page + 1
                ));
            }
        }
    }

    /// `rltutor play ENV`: play mode on its own.
    pub fn open_play(&mut self, env_id: &str, env_args: &[(String, String)]) -> Result<(), AppError> {
        self.play = Some(PlayState::new(env_id, env_args, 0)?);
        self.screen = Screen::Play;
        Ok(())
    }

    /// Handles one key.
    pub fn handle_key(&mut self, key: Key) {
        if let Some(action) = keymap::action_for(self, key) {
            update(self, action);
        }
    }

    /// One frame of time: the inline driver trains a frame's worth; both pick up the
    /// newest snapshot. Returns whether anything new arrived.
    pub fn tick(&mut self) -> bool {
        let Some(lesson) = self.lesson.as_mut() else {
            return false;
        };
        lesson.trainer.tick();
        let compared = lesson.compare.as_mut().is_some_and(compare::CompareView::tick);
        let mut fresh = lesson.poll() || compared;
        if let Some(why) = lesson.trainer.failure() {
            lesson.snapshot.status = Status::Failed(format!(
                "training stopped by a bug: {why}. Press q and open the lesson again; please report this"
            ));
            fresh = true;
        }
        if fresh {
            self.after_snapshot();
        }
        self.poll_grading();
        self.show_save_news();
        fresh
    }

    /// Sends a command to the trainer directly (the script mode's `train`, `sweep`, `eval`).
    pub fn command(&mut self, command: Command) {
        if let Some(lesson) = self.lesson.as_mut() {
            lesson.send(command);
            self.after_snapshot();
        }
    }

    /// Grading and evaluation results that arrived with a snapshot.
    pub(super) fn after_snapshot(&mut self) {
        let Some(lesson) = self.lesson.as_mut() else {
            return;
        };
        // A new message from the trainer (not the same one arriving with every snapshot).
        if lesson.snapshot.message != lesson.worker_message {
            lesson.worker_message = lesson.snapshot.message.clone();
            if let Some(text) = lesson.worker_message.clone() {
                if lesson.focus == Focus::Params {
                    lesson.param_note = Some(text.clone());
                }
                lesson.message = Some(text);
            }
        }
        // A planner that never converges (γ = 1 with a positive reward cycle: the values
        // grow without bound) stops where `rltutor solve` stops, and says why.
        let sweeps = lesson.snapshot.planner.as_ref().map_or(0, |p| p.sweeps);
        if sweeps < crate::rl::planning::MAX_SWEEPS {
            lesson.said_unbounded = false;
        } else if !matches!(lesson.snapshot.status, Status::Converged | Status::Failed(_))
            && !lesson.said_unbounded
        {
            lesson.send(Command::Pause);
            lesson.said_unbounded = true;
            lesson.message = Some(format!(
                "stopped after {sweeps} sweeps without converging (as `rltutor solve` does): with γ = 1 and a reward that can be collected forever the values grow without bound; try γ < 1"
            ));
        }
        if let (Some(wanted), Some(report)) = (lesson.pending_eval, lesson.snapshot.eval.as_ref())
            && report.number == wanted
        {
            let r = &report.result;
            lesson.message = Some(format!(
                "greedy evaluation, {}: mean return {} ± {}, success {:.0}%",
                count(r.episodes as u64, "episode"),
                format_number(r.mean_return),
                format_number(r.std_return),
                r.success_rate * 100.0
            ));
            lesson.pending_eval = None;
        }
        self.grade_from_snapshot();
    }

    // ---- the actions' logic -------------------------------------------------------

    pub(super) fn back(&mut self) {
        if self.overlay.is_some() {
            self.overlay = None;
            return;
        }
        match self.screen {
            Screen::Menu => self.quit = true,
            Screen::Play => self.quit = true,
            Screen::Lesson => {
                if self.play.is_some() {
                    self.play = None;
                } else if self.compare_view().is_some() {
                    self.compare_back();
                } else if let Some(lesson) = self.lesson.as_mut()
                    && lesson.focus == Focus::Params
                {
                    lesson.focus = Focus::Text;
                    lesson.editing = None;
                } else {
                    // Dropping the lesson ends its worker.
                    self.lesson = None;
                    self.screen = Screen::Menu;
                }
            }
        }
    }

    pub(super) fn go_to_page(&mut self, page: usize) {
        let Some(lesson) = self.lesson.as_mut() else {
            return;
        };
        let last = lesson.lesson.pages.len().saturating_sub(1);
        let page = page.min(last);
        if page == lesson.page {
            return;
        }
        // Rebuild only when the new page asks for another setup than the page before: a
        // page that keeps the setup keeps the run, with the student's edits and training.
        let before = run_spec(lesson.setup());
        lesson.page = page;
        lesson.scroll = 0;
        // A message belongs to the page it was made on.
        lesson.message = None;
        lesson.param_error = None;
        lesson.param_note = None;
        let spec = run_spec(lesson.setup());
        // Said, not silent: a new setup leaves the trained run behind.
        let sweeps = lesson.snapshot.planner.as_ref().map_or(0, |p| p.sweeps);
        let left = (spec != before && (lesson.snapshot.total_steps > 0 || sweeps > 0)).then(|| {
            let trained = if lesson.is_planner() {
                count(sweeps as u64, "sweep")
            } else {
                count(lesson.snapshot.episodes as u64, "episode")
            };
            format!("this page runs a new setup from scratch; the run before ({trained}) was left")
        });
        if spec != before {
            lesson.spec = spec.clone();
            lesson.selected_param = 0;
            lesson.editing = None;
            lesson.rebuild(spec);
        }
        lesson.message = left;
        let id = lesson.lesson.id.clone();
        self.sync_budget();
        if page == last {
            self.progress.last_page_seen(&id, page);
        } else {
            self.progress.page_seen(&id, page);
        }
        self.after_snapshot();
    }

    pub(super) fn toggle_run(&mut self) {
        if let Some(lesson) = self.lesson.as_mut() {
            let command = if lesson.snapshot.is_running() {
                Command::Pause
            } else {
                Command::Run
            };
            lesson.send(command);
        }
    }

    pub(super) fn step_once(&mut self) {
        if let Some(lesson) = self.lesson.as_mut() {
            lesson.send(Command::StepOnce);
            self.overlay = Some(Overlay::Microscope);
            self.after_snapshot();
        }
    }

    pub(super) fn set_speed(&mut self, change: impl Fn(Speed) -> Speed) {
        if let Some(lesson) = self.lesson.as_mut() {
            lesson.speed = change(lesson.speed);
            let speed = lesson.speed;
            lesson.send(Command::SetSpeed(speed));
        }
    }

    pub(super) fn enter_play(&mut self) {
        if let Some(lesson) = self.lesson.as_mut() {
            let seed = lesson.spec.seed();
            match PlayState::new(lesson.spec.env_id(), lesson.spec.env_args(), seed) {
                Ok(play) => {
                    lesson.send(Command::Pause);
                    self.play = Some(play);
                    self.overlay = None;
                }
                Err(e) => lesson.message = Some(e.to_string()),
            }
        }
    }

    pub(super) fn move_cursor(&mut self, dx: i32, dy: i32) {
        let Some(lesson) = self.lesson.as_mut() else {
            return;
        };
        let Some(n) = lesson.snapshot.n_states else {
            return;
        };
        let ncol = match &lesson.snapshot.frame {
            Some(crate::rl::env::Frame::Grid(g)) => g.ncol,
            _ => n,
        };
        let (row, col) = ((lesson.cursor / ncol) as i32, (lesson.cursor % ncol) as i32);
        let nrow = n.div_ceil(ncol) as i32;
        let row = (row + dy).clamp(0, nrow - 1);
        let col = (col + dx).clamp(0, ncol as i32 - 1);
        lesson.cursor = ((row * ncol as i32 + col) as usize).min(n - 1);
        let state = lesson.cursor;
        lesson.send(Command::FocusState(state));
    }

    /// A new seed for the run (scripts' `seed S`): the agent and environment restart with it.
    pub fn set_seed(&mut self, seed: u64) {
        if let Some(lesson) = self.lesson.as_mut() {
            match &mut lesson.spec {
                RunSpec::Agent(c) => c.seed = seed,
                RunSpec::Planner(p) => p.seed = seed,
            }
            lesson.rebuild(lesson.spec.clone());
        }
        self.after_snapshot();
    }

    /// A greedy evaluation of `episodes` episodes, reported in the status line.
    pub fn evaluate_episodes(&mut self, episodes: usize) {
        if let Some(lesson) = self.lesson.as_mut() {
            lesson.pending_eval = Some(lesson.snapshot.evaluations + 1);
            lesson.send(Command::Evaluate { episodes });
        }
        self.after_snapshot();
    }

    /// The seed the run uses, for the status line.
    pub fn seed(&self) -> Option<u64> {
        self.lesson.as_ref().map(|l| l.spec.seed())
    }

    /// Whether the ground-truth view is shown (when the page has one).
    pub fn truth_shown(&self) -> bool {
        self.truth_view.unwrap_or(self.large_screen.get())
    }

    pub(super) fn toggle_truth(&mut self) {
        let Some(lesson) = self.lesson.as_mut() else {
            return;
        };
        if lesson.snapshot.truth.is_none() {
            lesson.message = Some(
                "no ground-truth view on this page: it compares a table-learning agent with value iteration on the environment's table".to_string(),
            );
            return;
        }
        self.truth_view = Some(!self.truth_shown());
    }
}
