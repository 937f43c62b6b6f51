//! The tutor's state and its one `update`. Keys become [`Action`]s (see [`keymap`]);
//! [`update`] applies them; the UI (`crate::ui`) only reads the [`App`]. Nothing here
//! knows the terminal, so the tests and the script mode drive exactly what a student sees.

pub mod fmt;
pub mod key;
pub mod keymap;
pub mod params;
pub mod play;

pub use crate::lesson::Goal;
pub use fmt::format_number;
pub use key::Key;

use crate::lesson::progress::{LessonProgress, Progress, ProgressStore};
use crate::lesson::{Lesson, Setup};
use crate::train::SessionConfig;
use crate::train::drivers::{InlineTrainer, ThreadTrainer, Trainer};
use crate::train::planner_run::PlannerConfig;
use crate::train::runner::{Command, RunSpec};
use crate::train::snapshot::{Snapshot, Speed, Status};
use params::PanelRow;
use play::PlayState;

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

/// Everything a key can do.
#[derive(Clone, Debug, PartialEq)]
pub enum Action {
    Quit,
    Back,
    ToggleHelp,
    CloseOverlay,
    MenuUp,
    MenuDown,
    OpenSelected,
    NextPage,
    PrevPage,
    ScrollUp,
    ScrollDown,
    ToggleRun,
    /// One step (or sweep) and the microscope.
    StepOnce,
    Faster,
    Slower,
    FullSpeed,
    ToggleFocus,
    ParamUp,
    ParamDown,
    /// ←/→ on the selected hyperparameter.
    Nudge(i32),
    StartEdit,
    /// Typing into the value being edited or the challenge's answer.
    Input(char),
    InputBackspace,
    Submit,
    Cancel,
    ResetAgent,
    EnterPlay,
    /// The student takes this action in play mode.
    PlayAction(usize),
    PlayRestart,
    PlayCompare,
    Evaluate,
    OpenChallenge,
    Grade,
    Hint,
    /// Move the microscope's cell cursor (planner pages): dx, dy.
    MoveCursor(i32, i32),
    /// Scroll the help overlay by this many lines.
    HelpScroll(i32),
}

/// The challenge's state on the lesson screen.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ChallengeState {
    pub hints_shown: usize,
    pub answer: String,
    pub typing: bool,
    /// The evaluation number whose result grades the challenge.
    pub pending: Option<u64>,
    pub passed: bool,
    pub message: Option<String>,
    /// For policy goals: which parts have held at some point.
    pub parts_held: Vec<bool>,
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
}

/// Saved progress as the app uses it: read for the menu's marks, written (atomically, by
/// the store) after every change. Without a store (tests, scripts) it lives in memory.
pub struct ProgressLink {
    progress: Progress,
    store: Option<ProgressStore>,
    /// The last save's failure, shown to the student.
    pub save_error: Option<String>,
}

impl ProgressLink {
    pub fn in_memory() -> Self {
        Self {
            progress: Progress::default(),
            store: None,
            save_error: None,
        }
    }

    pub fn with_store(store: ProgressStore, progress: Progress) -> Self {
        Self {
            progress,
            store: Some(store),
            save_error: None,
        }
    }

    pub fn get(&self, lesson: &str) -> LessonProgress {
        self.progress.get(lesson)
    }

    pub fn progress(&self) -> &Progress {
        &self.progress
    }

    fn change(&mut self, f: impl FnOnce(&mut Progress)) {
        let before = self.progress.clone();
        f(&mut self.progress);
        if self.progress == before {
            return;
        }
        if let Some(store) = &self.store {
            self.save_error = store
                .save(&self.progress)
                .err()
                .map(|e| format!("could not save your progress to {}: {e}", store.path().display()));
        }
    }

    pub fn page_seen(&mut self, lesson: &str, page: usize) {
        self.change(|p| p.mark_page_seen(lesson, page));
    }

    pub fn lesson_done(&mut self, lesson: &str) {
        self.change(|p| p.mark_done(lesson));
    }

    pub fn challenge_passed(&mut self, lesson: &str, score: f64) {
        self.change(|p| p.mark_challenge_passed(lesson, score));
    }

    pub fn score(&mut self, lesson: &str, score: f64) {
        self.change(|p| p.record_score(lesson, score));
    }

    pub fn hints_revealed(&mut self, lesson: &str, count: usize) {
        self.change(|p| p.reveal_hints(lesson, count));
    }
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
    driver: Driver,
}

/// What a lesson setup runs.
pub fn run_spec(setup: &Setup) -> RunSpec {
    let env_args = setup.env_arg_pairs();
    match (&setup.planner, &setup.agent) {
        (Some(planner), _) => RunSpec::Planner(PlannerConfig {
            env_id: setup.env.clone(),
            env_args,
            method: planner.method.clone(),
            gamma: planner.gamma,
            theta: planner.theta.unwrap_or(1e-10),
            policy: planner.policy.clone(),
            seed: setup.seed,
        }),
        (None, agent) => RunSpec::Agent(SessionConfig {
            env_id: setup.env.clone(),
            env_args,
            agent: agent.as_ref().map_or("random".to_string(), |a| a.kind.clone()),
            settings: agent.as_ref().map(|a| a.setting_pairs()).unwrap_or_default(),
            seed: setup.seed,
        }),
    }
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
}

impl App {
    pub fn new(lessons: Vec<Lesson>, driver: Driver, progress: ProgressLink) -> Self {
        let color = std::env::var_os("NO_COLOR").is_none_or(|v| v.is_empty());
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
            driver,
        }
    }

    /// Opens a lesson by id; an unknown id is refused with the ids that exist.
    pub fn open_lesson_id(&mut self, id: &str) -> Result<(), String> {
        match self.lessons.iter().position(|l| l.id == id) {
            Some(i) => {
                self.menu_selected = i;
                self.open_lesson(i);
                Ok(())
            }
            None => Err(format!(
                "unknown lesson `{id}`; lessons are: {}",
                self.lessons
                    .iter()
                    .map(|l| l.id.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            )),
        }
    }

    pub fn open_lesson(&mut self, index: usize) {
        let Some(lesson) = self.lessons.get(index).cloned() else {
            return;
        };
        let spec = run_spec(lesson.setup_at(0));
        let mut trainer = make_trainer(self.driver, spec.clone());
        let snapshot = trainer.latest().unwrap_or_default();
        let parts = match lesson.challenge.as_ref().map(|c| &c.goal) {
            Some(Goal::Policy { parts }) => parts.len(),
            _ => 0,
        };
        let saved = self.progress.get(&lesson.id);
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
            challenge: ChallengeState {
                parts_held: vec![false; parts],
                passed: saved.challenge_passed,
                hints_shown: saved.hints_revealed,
                ..ChallengeState::default()
            },
            pending_eval: None,
            cursor: 0,
            message: None,
        });
        self.screen = Screen::Lesson;
        self.overlay = None;
        self.play = None;
        self.after_snapshot();
    }

    /// `rltutor play ENV`: play mode on its own.
    pub fn open_play(&mut self, env_id: &str, env_args: &[(String, String)]) -> Result<(), String> {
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
        let mut fresh = lesson.poll();
        if let Some(why) = lesson.trainer.failure() {
            lesson.snapshot.status = Status::Failed(format!(
                "training stopped by a bug: {why}. Press q and open the lesson again; please report this"
            ));
            fresh = true;
        }
        if fresh {
            self.after_snapshot();
        }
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
        if let (Some(wanted), Some(report)) = (lesson.pending_eval, lesson.snapshot.eval.as_ref())
            && report.number == wanted
        {
            let r = &report.result;
            lesson.message = Some(format!(
                "greedy evaluation, {} episodes: mean return {} ± {}, success {:.0}%",
                r.episodes,
                format_number(r.mean_return),
                format_number(r.std_return),
                r.success_rate * 100.0
            ));
            lesson.pending_eval = None;
        }
        let Some(challenge) = lesson.lesson.challenge.clone() else {
            return;
        };
        match &challenge.goal {
            Goal::Evaluate {
                metric,
                threshold,
                max_train_episodes,
                ..
            } => {
                if let (Some(wanted), Some(report)) =
                    (lesson.challenge.pending, lesson.snapshot.eval.as_ref())
                    && report.number == wanted
                {
                    lesson.challenge.pending = None;
                    let r = &report.result;
                    let score = match metric.as_str() {
                        "success_rate" => r.success_rate,
                        "mean_minus_std" => r.mean_return - r.std_return,
                        _ => r.mean_return,
                    };
                    let over_budget = max_train_episodes.is_some_and(|max| report.trained_episodes > max);
                    let shown = format_number(score);
                    self.progress.score(&lesson.lesson.id, score);
                    if over_budget {
                        lesson.challenge.message = Some(format!(
                            "{metric} = {shown}, but the agent trained {} episodes, more than the budget of {}: press r and train again",
                            report.trained_episodes,
                            max_train_episodes.unwrap_or(0)
                        ));
                    } else if score >= *threshold {
                        lesson.challenge.message = Some(format!(
                            "passed! {metric} = {shown} ≥ {threshold}. {}",
                            challenge.solution
                        ));
                        lesson.message = Some(format!(
                            "challenge passed! {metric} = {shown} ≥ {threshold} (c shows the solution)"
                        ));
                        if !lesson.challenge.passed {
                            lesson.challenge.passed = true;
                            self.progress.challenge_passed(&lesson.lesson.id, score);
                        }
                    } else {
                        lesson.challenge.message = Some(format!(
                            "not yet: {metric} = {shown}, the goal is ≥ {threshold}. Train more or change a setting."
                        ));
                        lesson.message = lesson.challenge.message.clone();
                    }
                }
            }
            Goal::Policy { parts } => {
                if let Some(planner) = lesson.snapshot.planner.as_ref()
                    && planner.done
                {
                    for (i, part) in parts.iter().enumerate() {
                        if planner.greedy.get(part.state) == Some(&part.action)
                            && let Some(held) = lesson.challenge.parts_held.get_mut(i)
                        {
                            *held = true;
                        }
                    }
                    if !lesson.challenge.passed
                        && !lesson.challenge.parts_held.is_empty()
                        && lesson.challenge.parts_held.iter().all(|h| *h)
                    {
                        lesson.challenge.passed = true;
                        lesson.challenge.message = Some(format!("passed! {}", challenge.solution));
                        self.progress.challenge_passed(&lesson.lesson.id, 1.0);
                    }
                }
            }
            Goal::Answer { .. } => {}
        }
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
        let spec = run_spec(lesson.setup());
        if spec != before {
            lesson.spec = spec.clone();
            lesson.selected_param = 0;
            lesson.editing = None;
            lesson.send(Command::Rebuild(spec));
            lesson.send(Command::SetSpeed(lesson.speed));
        }
        let id = lesson.lesson.id.clone();
        self.progress.page_seen(&id, page);
        if page == last {
            self.progress.lesson_done(&id);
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

    fn select_param(&mut self, delta: i32) {
        if let Some(lesson) = self.lesson.as_mut() {
            let n = lesson.panel_rows().len();
            if n > 0 {
                lesson.selected_param = (lesson.selected_param as i32 + delta).rem_euclid(n as i32) as usize;
            }
            lesson.param_error = None;
            lesson.param_note = None;
            lesson.editing = None;
        }
    }

    fn nudge_param(&mut self, direction: i32) {
        let Some(lesson) = self.lesson.as_ref() else {
            return;
        };
        let rows = lesson.panel_rows();
        let Some(row) = rows.get(lesson.selected_param) else {
            return;
        };
        match row.nudged(direction) {
            Some(value) if value != row.value => self.apply_param(row, &value),
            Some(_) => {}
            None => {
                if let Some(lesson) = self.lesson.as_mut() {
                    lesson.param_error = Some(format!("{}: press Enter and type a value", row.name));
                }
            }
        }
    }

    /// Validates and applies a value to a panel row.
    fn apply_param(&mut self, row: &PanelRow, text: &str) {
        let Some(lesson) = self.lesson.as_mut() else {
            return;
        };
        let value = match row.validate(text) {
            Ok(v) => v,
            Err(why) => {
                lesson.param_error = Some(why);
                return;
            }
        };
        lesson.param_error = None;
        if let Some(arg) = row.name.strip_prefix("env.") {
            // An environment argument: check it by making the environment, then rebuild.
            let mut args: Vec<(String, String)> = lesson.spec.env_args().to_vec();
            args.retain(|(k, _)| k != arg);
            args.push((arg.to_string(), value.clone()));
            if let Err(e) = crate::rl::envs::make(lesson.spec.env_id(), &args) {
                lesson.param_error = Some(e.to_string());
                return;
            }
            match &mut lesson.spec {
                RunSpec::Agent(c) => c.env_args = args,
                RunSpec::Planner(p) => p.env_args = args,
            }
            let spec = lesson.spec.clone();
            lesson.send(Command::Rebuild(spec));
            lesson.send(Command::SetSpeed(lesson.speed));
            lesson.message = Some(format!("{} = {value}: the environment was rebuilt", row.name));
        } else {
            // Keep the spec in step, so a reset or a page change keeps the edit.
            match &mut lesson.spec {
                RunSpec::Agent(c) => {
                    c.settings.retain(|(k, _)| *k != row.name);
                    c.settings.push((row.name.clone(), value.clone()));
                }
                RunSpec::Planner(p) => {
                    let x: f64 = value.parse().unwrap_or(p.gamma);
                    if row.name == "gamma" {
                        p.gamma = x;
                    } else if row.name == "theta" {
                        p.theta = x;
                    }
                }
            }
            lesson.send(Command::SetParam {
                name: row.name.clone(),
                value,
            });
        }
        self.after_snapshot();
    }

    fn start_edit(&mut self) {
        if let Some(lesson) = self.lesson.as_mut() {
            let rows = lesson.panel_rows();
            if let Some(row) = rows.get(lesson.selected_param) {
                lesson.editing = Some(row.value.clone());
                lesson.param_error = None;
            }
        }
    }

    fn submit(&mut self) {
        if self.overlay == Some(Overlay::Challenge) {
            self.submit_answer();
            return;
        }
        let Some(lesson) = self.lesson.as_mut() else {
            return;
        };
        let Some(text) = lesson.editing.take() else {
            return;
        };
        let rows = lesson.panel_rows();
        if let Some(row) = rows.get(lesson.selected_param) {
            let row = row.clone();
            self.apply_param(&row, &text);
            // A refused value stays in the box to be corrected.
            if let Some(lesson) = self.lesson.as_mut()
                && lesson.param_error.is_some()
            {
                lesson.editing = Some(text);
            }
        }
    }

    fn input(&mut self, c: char) {
        let Some(lesson) = self.lesson.as_mut() else {
            return;
        };
        if self.overlay == Some(Overlay::Challenge) {
            if lesson.challenge.answer.len() < 24 {
                lesson.challenge.answer.push(c);
            }
        } else if let Some(text) = lesson.editing.as_mut()
            && text.len() < 40
        {
            text.push(c);
        }
    }

    fn backspace(&mut self) {
        let Some(lesson) = self.lesson.as_mut() else {
            return;
        };
        if self.overlay == Some(Overlay::Challenge) {
            lesson.challenge.answer.pop();
        } else if let Some(text) = lesson.editing.as_mut() {
            text.pop();
        }
    }

    fn submit_answer(&mut self) {
        let Some(lesson) = self.lesson.as_mut() else {
            return;
        };
        let Some(challenge) = lesson.lesson.challenge.clone() else {
            return;
        };
        match challenge.goal {
            Goal::Answer { answer, tolerance } => {
                let typed = lesson.challenge.answer.trim().to_string();
                match typed.parse::<f64>() {
                    Ok(x) if (x - answer).abs() <= tolerance => {
                        lesson.challenge.message = Some(format!("passed! {}", challenge.solution));
                        if !lesson.challenge.passed {
                            lesson.challenge.passed = true;
                            self.progress.challenge_passed(&lesson.lesson.id, x);
                        }
                    }
                    Ok(x) => {
                        lesson.challenge.message =
                            Some(format!("{} is not it yet. Press H for a hint.", format_number(x)))
                    }
                    Err(_) => {
                        lesson.challenge.message =
                            Some(format!("`{typed}` is not a number: type one, e.g. 0.5"));
                    }
                }
            }
            Goal::Evaluate { .. } => self.grade(),
            Goal::Policy { .. } => {}
        }
    }

    fn grade(&mut self) {
        let Some(lesson) = self.lesson.as_mut() else {
            return;
        };
        if let Some(Goal::Evaluate { eval_episodes, .. }) = lesson.lesson.challenge.as_ref().map(|c| &c.goal)
        {
            let episodes = eval_episodes.unwrap_or(100);
            lesson.challenge.pending = Some(lesson.snapshot.evaluations + 1);
            lesson.challenge.message = Some(format!("grading: {episodes} greedy episodes on fixed seeds…"));
            lesson.send(Command::Evaluate { episodes });
            self.after_snapshot();
        }
    }

    fn evaluate(&mut self) {
        // On the last page (the challenge's setup) with an evaluation goal, `g` grades it.
        let grades = self.lesson.as_ref().is_some_and(|l| {
            matches!(
                l.lesson.challenge.as_ref().map(|c| &c.goal),
                Some(Goal::Evaluate { .. })
            ) && l.page + 1 == l.lesson.pages.len()
        });
        if grades {
            self.grade();
            return;
        }
        if let Some(lesson) = self.lesson.as_mut() {
            if lesson.is_planner() {
                lesson.message = Some("a planner has no agent to evaluate: press n to sweep".to_string());
                return;
            }
            lesson.pending_eval = Some(lesson.snapshot.evaluations + 1);
            lesson.message = Some("evaluating greedily…".to_string());
            lesson.send(Command::Evaluate { episodes: 100 });
            self.after_snapshot();
        }
    }

    fn hint(&mut self) {
        if let Some(lesson) = self.lesson.as_mut() {
            let n = lesson.lesson.challenge.as_ref().map_or(0, |c| c.hints.len());
            if self.overlay == Some(Overlay::Hints) || lesson.challenge.hints_shown == 0 {
                lesson.challenge.hints_shown = (lesson.challenge.hints_shown + 1).min(n);
                let (id, shown) = (lesson.lesson.id.clone(), lesson.challenge.hints_shown);
                self.progress.hints_revealed(&id, shown);
            }
            self.overlay = Some(Overlay::Hints);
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
                Err(e) => lesson.message = Some(e),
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
            let spec = lesson.spec.clone();
            lesson.send(Command::Rebuild(spec));
            lesson.send(Command::SetSpeed(lesson.speed));
        }
        self.after_snapshot();
    }

    /// Sets a hyperparameter by name through the panel's validation (scripts' `set`);
    /// refuses a name the lesson does not let the student edit, or a bad value.
    pub fn set_param_by_name(&mut self, name: &str, value: &str) -> Result<(), String> {
        let Some(lesson) = self.lesson.as_ref() else {
            return Err("no lesson is open".to_string());
        };
        let rows = lesson.panel_rows();
        let Some(row) = rows.iter().find(|r| r.name == name).cloned() else {
            let names: Vec<&str> = rows.iter().map(|r| r.name.as_str()).collect();
            return Err(format!(
                "`{name}` cannot be edited here{}; editable: {}",
                crate::rl::params::did_you_mean(name, &names),
                if names.is_empty() {
                    "nothing".to_string()
                } else {
                    names.join(", ")
                }
            ));
        };
        self.apply_param(&row, value);
        match self.lesson.as_mut().and_then(|l| l.param_error.take()) {
            Some(why) => Err(why),
            None => Ok(()),
        }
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

    /// The lesson page's text with `{placeholders}` replaced by live numbers.
    pub fn page_text(&self) -> String {
        let Some(lesson) = self.lesson.as_ref() else {
            return String::new();
        };
        let text = &lesson.lesson.pages[lesson.page].text;
        fill_placeholders(text, &lesson.snapshot, lesson.spec.env_args())
    }
}

/// Fills `{placeholders}` with live numbers: metrics, settings, `env.NAME` arguments.
pub fn fill_placeholders(text: &str, snapshot: &Snapshot, env_args: &[(String, String)]) -> String {
    crate::lesson::text::render(text, |name| {
        if let Some(arg) = name.strip_prefix("env.") {
            return env_args.iter().find(|(k, _)| k == arg).map(|(_, v)| v.clone());
        }
        snapshot
            .metric(name)
            .map(format_number)
            .or_else(|| snapshot.param(name).map(|v| v.to_string()))
    })
}

/// Applies an action to the app: the one place state changes.
pub fn update(app: &mut App, action: Action) {
    match action {
        Action::Quit => app.quit = true,
        Action::Back => app.back(),
        Action::ToggleHelp => {
            app.help_scroll = 0;
            app.overlay = if app.overlay == Some(Overlay::Help) {
                None
            } else {
                Some(Overlay::Help)
            }
        }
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
        Action::ToggleFocus => {
            if let Some(l) = app.lesson.as_mut() {
                l.focus = match l.focus {
                    Focus::Text => Focus::Params,
                    Focus::Params => Focus::Text,
                };
                l.editing = None;
                l.param_error = None;
            }
        }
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
        Action::PlayCompare => {
            if let Some(p) = app.play.as_mut() {
                p.compare_with_random();
                // The trained agent drives the same start, greedily.
                let reset_seed = p.episode_seed;
                if let Some(lesson) = app.lesson.as_mut()
                    && !lesson.is_planner()
                {
                    lesson.send(Command::Demo { reset_seed });
                }
            }
        }
        Action::Evaluate => app.evaluate(),
        Action::OpenChallenge => {
            if app.lesson.as_ref().is_some_and(|l| l.lesson.challenge.is_some()) {
                app.overlay = Some(Overlay::Challenge);
            } else if let Some(l) = app.lesson.as_mut() {
                l.message = Some("this lesson has no challenge".to_string());
            }
        }
        Action::Grade => app.grade(),
        Action::Hint => app.hint(),
        Action::MoveCursor(dx, dy) => app.move_cursor(dx, dy),
        Action::HelpScroll(by) => {
            let lines: usize = keymap::help_sections()
                .iter()
                .map(|(_, keys)| keys.len() + 2)
                .sum();
            app.help_scroll = (i32::from(app.help_scroll) + by).clamp(0, lines as i32) as u16;
        }
    }
}
