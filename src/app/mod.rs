//! The tutor's state and its one `update`. Keys become [`Action`]s (see [`keymap`]);
//! [`update`] applies them; the UI (`crate::ui`) only reads the [`App`]. Nothing here
//! knows the terminal, so the tests and the script mode drive exactly what a student sees.

mod action;
mod challenge;
pub mod compare;
mod editor;
pub mod grading;
pub mod key;
pub mod keymap;
mod page_text;
pub mod params;
pub mod play;
pub mod predict;
mod progress_link;
mod records;
mod update;

pub use crate::lesson::Goal;
pub use crate::plain::{count, format_number};
pub use action::Action;
pub use challenge::ChallengeState;
pub use key::Key;
use page_text::PageKey;
pub use page_text::fill_placeholders;
pub use progress_link::ProgressLink;
pub use update::update;

use crate::lesson::{Lesson, Setup};
use crate::rl::agents::MakeAgentError;
use crate::rl::env::EnvError;
use crate::train::drivers::{InlineTrainer, ThreadTrainer, Trainer};
use crate::train::runner::{Command, RunSpec};
use crate::train::snapshot::{Snapshot, Speed, Status};
use params::PanelRow;
use play::PlayState;

/// Why the app refused a request from its caller (the command line, a script).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AppError {
    #[error("unknown lesson `{id}`; lessons are: {known}")]
    UnknownLesson { id: String, known: String },
    #[error("no lesson is open")]
    NoLesson,
    #[error("`{name}` cannot be edited here{suggestion}; editable: {editable}")]
    NotEditable {
        name: String,
        /// Empty, or ` (did you mean `X`?)`.
        suggestion: String,
        editable: String,
    },
    /// The panel refused the value; its reason.
    #[error("{0}")]
    Refused(String),
    #[error(transparent)]
    Env(#[from] EnvError),
    #[error(transparent)]
    Agent(#[from] MakeAgentError),
}

/// How far a scrolling text can go, as the screen last drew it: only the screen knows the
/// width the text wraps to. Until it is drawn (scripts, tests that never draw) any scroll
/// up to [`ScrollLimit::UNDRAWN`] is kept.
#[derive(Debug, Default)]
pub struct ScrollLimit(std::cell::Cell<Option<u16>>);

impl ScrollLimit {
    pub const UNDRAWN: u16 = 200;

    pub fn set(&self, max: u16) {
        self.0.set(Some(max));
    }

    /// `wanted`, no further than the text goes.
    pub fn clamp(&self, wanted: u16) -> u16 {
        wanted.min(self.0.get().unwrap_or(Self::UNDRAWN))
    }
}

/// Which driver runs training.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Driver {
    /// A worker thread in real time (the terminal tutor).
    Thread,
    /// The caller's thread in virtual time (scripts, tests).
    Inline,
}

fn make_trainer(driver: Driver, spec: RunSpec) -> Box<dyn Trainer> {
    match driver {
        Driver::Thread => Box::new(ThreadTrainer::spawn(spec)),
        Driver::Inline => Box::new(InlineTrainer::new(spec)),
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Screen {
    Menu,
    Lesson,
    /// `rltutor play ENV`: play mode without a lesson.
    Play,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Overlay {
    Help,
    /// The last update (or planner backup) with its numbers.
    Microscope,
    Challenge,
    Hints,
}

/// Where the lesson screen's keys go.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Focus {
    Text,
    Params,
}

pub struct LessonState {
    pub lesson: Lesson,
    pub page: usize,
    pub scroll: u16,
    pub focus: Focus,
    pub selected_param: usize,
    /// The text typed for the selected value, while editing.
    pub editing: Option<String>,
    /// A refused value's reason, shown in place.
    pub param_error: Option<String>,
    /// What the last accepted edit did ("applied live", "the agent restarted").
    pub param_note: Option<String>,
    /// The trainer's last message, to tell a new one from a repeated one.
    worker_message: Option<String>,
    pub spec: RunSpec,
    trainer: Box<dyn Trainer>,
    pub snapshot: Snapshot,
    pub speed: Speed,
    pub challenge: ChallengeState,
    /// A greedy evaluation asked for with `g`.
    pub pending_eval: Option<u64>,
    /// The state the microscope explains in planner pages.
    pub cursor: usize,
    pub message: Option<String>,
    /// The planner was stopped at the sweep cap (said once, until the run restarts).
    said_unbounded: bool,
    /// The comparison view, while it is open (`x`).
    pub compare: Option<compare::CompareView>,
    /// The convolution filter whose activation map is drawn (`m`), on pixels pages.
    pub filter: usize,
}

pub struct App {
    pub lessons: Vec<Lesson>,
    pub screen: Screen,
    pub overlay: Option<Overlay>,
    pub menu_selected: usize,
    pub lesson: Option<LessonState>,
    pub play: Option<PlayState>,
    pub ascii: bool,
    pub color: bool,
    pub quit: bool,
    /// Shown on the menu (e.g. "your progress file was damaged; it was moved to ...").
    pub notice: Option<String>,
    pub progress: ProgressLink,
    /// How far the help overlay is scrolled.
    pub help_scroll: u16,
    /// How far the open microscope, challenge or hints popup is scrolled.
    pub overlay_scroll: u16,
    /// How far the page text and the popup can scroll, as last drawn.
    pub page_limit: ScrollLimit,
    pub overlay_limit: ScrollLimit,
    /// The terminal was smaller than the tutor draws on at the last frame: keys other than
    /// quit and help wait (a key must not act on a screen nobody can see).
    pub too_small: std::cell::Cell<bool>,
    /// The last frame was large enough for views side by side (`ui::large`).
    pub large_screen: std::cell::Cell<bool>,
    /// The ground-truth view: shown or hidden by `v`; until then, shown on large screens
    /// only (on small ones it takes the environment's place).
    pub truth_view: Option<bool>,
    /// The page text as last filled in, and what it was filled from ([`App::page_text`]).
    page_cache: std::cell::RefCell<Option<(PageKey, std::rc::Rc<str>)>>,
    /// How many times a page's placeholders were filled (a test counts them).
    pub page_fills: std::cell::Cell<u64>,
    driver: Driver,
}

/// What a lesson setup runs (the lesson model owns the conversion; `lessons verify` uses it too).
pub fn run_spec(setup: &Setup) -> RunSpec {
    setup.run_spec()
}

impl LessonState {
    pub fn setup(&self) -> &Setup {
        self.lesson.setup_at(self.page)
    }

    pub fn is_planner(&self) -> bool {
        matches!(self.spec, RunSpec::Planner(_))
    }

    /// The hyperparameter panel's rows.
    pub fn panel_rows(&self) -> Vec<PanelRow> {
        params::rows(&self.snapshot, &self.setup().editable, self.spec.env_args())
    }

    /// The settings that differ from the page's own, as ` (alpha = 0.5, …)`; empty when
    /// there are none.
    pub fn spec_edits(&self) -> String {
        let page = run_spec(self.setup());
        let edits: Vec<String> = match (&self.spec, &page) {
            (RunSpec::Agent(now), RunSpec::Agent(was)) => now
                .settings
                .iter()
                .filter(|kv| !was.settings.contains(kv))
                .map(|(k, v)| format!("{k} = {v}"))
                .chain(
                    now.env_args
                        .iter()
                        .filter(|kv| !was.env_args.contains(kv))
                        .map(|(k, v)| format!("env.{k} = {v}")),
                )
                .collect(),
            (RunSpec::Planner(now), RunSpec::Planner(was)) => [
                (now.gamma != was.gamma).then(|| format!("gamma = {}", format_number(now.gamma))),
                (now.theta != was.theta).then(|| format!("theta = {}", format_number(now.theta))),
            ]
            .into_iter()
            .flatten()
            .collect(),
            _ => Vec::new(),
        };
        if edits.is_empty() {
            String::new()
        } else {
            format!(" ({})", edits.join(", "))
        }
    }

    /// Pulls the newest snapshot from the trainer, if there is one.
    fn poll(&mut self) -> bool {
        match self.trainer.latest() {
            Some(snapshot) => {
                self.snapshot = snapshot;
                true
            }
            None => false,
        }
    }

    fn send(&mut self, command: Command) {
        self.trainer.send(command);
        self.poll();
    }

    /// Starts the run afresh from `spec`, at the speed the student set.
    fn rebuild(&mut self, spec: RunSpec) {
        self.send(Command::Rebuild(spec));
        self.send(Command::SetSpeed(self.speed));
    }
}

impl App {
    pub fn new(lessons: Vec<Lesson>, driver: Driver, progress: ProgressLink) -> Self {
        let color = !crate::plain::no_color();
        Self {
            lessons,
            screen: Screen::Menu,
            overlay: None,
            menu_selected: 0,
            lesson: None,
            play: None,
            ascii: false,
            color,
            quit: false,
            notice: None,
            progress,
            help_scroll: 0,
            overlay_scroll: 0,
            page_limit: ScrollLimit::default(),
            overlay_limit: ScrollLimit::default(),
            too_small: std::cell::Cell::new(false),
            large_screen: std::cell::Cell::new(false),
            truth_view: None,
            page_cache: std::cell::RefCell::new(None),
            page_fills: std::cell::Cell::new(0),
            driver,
        }
    }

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
    fn after_snapshot(&mut self) {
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

    fn back(&mut self) {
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

    fn go_to_page(&mut self, page: usize) {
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

    fn toggle_run(&mut self) {
        if let Some(lesson) = self.lesson.as_mut() {
            let command = if lesson.snapshot.is_running() {
                Command::Pause
            } else {
                Command::Run
            };
            lesson.send(command);
        }
    }

    fn step_once(&mut self) {
        if let Some(lesson) = self.lesson.as_mut() {
            lesson.send(Command::StepOnce);
            self.overlay = Some(Overlay::Microscope);
            self.after_snapshot();
        }
    }

    fn set_speed(&mut self, change: impl Fn(Speed) -> Speed) {
        if let Some(lesson) = self.lesson.as_mut() {
            lesson.speed = change(lesson.speed);
            let speed = lesson.speed;
            lesson.send(Command::SetSpeed(speed));
        }
    }

    fn enter_play(&mut self) {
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

    fn move_cursor(&mut self, dx: i32, dy: i32) {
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

    fn toggle_truth(&mut self) {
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
