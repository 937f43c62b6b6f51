//! The tutor's state: the [`App`] and the open lesson's [`LessonState`], with the
//! methods that need nothing but them. What the keys do to them is in the files beside
//! this one; they all read these two.

use super::challenge_state::ChallengeState;
use super::compare::CompareView;
use super::driver::Driver;
use super::params::{self, PanelRow};
use super::play::PlayState;
use super::progress_link::ProgressLink;
use super::screen::{Focus, Overlay, Screen};
use super::scroll_limit::ScrollLimit;
use crate::lesson::{Lesson, Setup};
use crate::plain::format_number;
use crate::train::drivers::Trainer;
use crate::train::runner::{Command, RunSpec};
use crate::train::snapshot::{Snapshot, Speed};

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
    pub(super) worker_message: Option<String>,
    pub spec: RunSpec,
    pub(super) trainer: Box<dyn Trainer>,
    pub snapshot: Snapshot,
    pub speed: Speed,
    pub challenge: ChallengeState,
    /// A greedy evaluation asked for with `g`.
    pub pending_eval: Option<u64>,
    /// The state the microscope explains in planner pages.
    pub cursor: usize,
    pub message: Option<String>,
    /// The planner was stopped at the sweep cap (said once, until the run restarts).
    pub(super) said_unbounded: bool,
    /// The comparison view, while it is open (`x`).
    pub compare: Option<CompareView>,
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
    /// The last frame was large enough for views side by side (`ui::layout::large`).
    pub large_screen: std::cell::Cell<bool>,
    /// The ground-truth view: shown or hidden by `v`; until then, shown on large screens
    /// only (on small ones it takes the environment's place).
    pub truth_view: Option<bool>,
    /// The page text as last filled in, and what it was filled from ([`App::page_text`]).
    pub(super) page_cache: std::cell::RefCell<Option<(PageKey, std::rc::Rc<str>)>>,
    /// How many times a page's placeholders were filled (a test counts them).
    pub page_fills: std::cell::Cell<u64>,
    pub(super) driver: Driver,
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
    pub(super) fn poll(&mut self) -> bool {
        match self.trainer.latest() {
            Some(snapshot) => {
                self.snapshot = snapshot;
                true
            }
            None => false,
        }
    }

    pub(super) fn send(&mut self, command: Command) {
        self.trainer.send(command);
        self.poll();
    }

    /// Starts the run afresh from `spec`, at the speed the student set.
    pub(super) fn rebuild(&mut self, spec: RunSpec) {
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
}

/// What a filled page depends on.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct PageKey {
    pub(super) lesson: String,
    pub(super) page: usize,
    pub(super) version: u64,
    pub(super) env_args: Vec<(String, String)>,
}
