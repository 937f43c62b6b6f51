//! The comparison view (`x` on a training page): choose what varies — one of the page's
//! hyperparameters at 2 to 4 values, or the agent — and the seeds, then watch every arm
//! train on the same seeds in the background ([`crate::train::compare::live`]), the
//! chart and table filling in as runs finish. Pause, cancel, and return to the page.
//!
//! The states: choosing (no runs yet) → running (paused or not) → ended (every run done,
//! or cancelled). `Esc` cancels a running comparison and closes an ended or unstarted one.

use super::params::{PanelRow, RowKind};
use crate::lesson::ComparePreset;
use crate::lesson::compare::DEFAULT_SEEDS;
use crate::plain::{count, format_number};
use crate::rl::params::ParamKind;
use crate::train::SessionConfig;
use crate::train::compare::live::{LiveCompare, Where};
use crate::train::compare::{Budget, EVAL_EPISODES, MAX_ARMS, MAX_SEEDS, Plan, Varied};
use crate::train::snapshot::CompareProgress;

/// What may vary: one of the page's hyperparameters (its panel row), or the agent.
#[derive(Clone, Debug, PartialEq)]
pub enum VaryOption {
    Param(PanelRow),
    Agent,
}

impl VaryOption {
    pub fn name(&self) -> &str {
        match self {
            VaryOption::Param(row) => &row.name,
            VaryOption::Agent => "agent",
        }
    }
}

/// The rows of the choosing form.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FormRow {
    Vary,
    Values,
    Seeds,
}

pub const FORM_ROWS: [FormRow; 3] = [FormRow::Vary, FormRow::Values, FormRow::Seeds];

/// The band drawn around each arm's mean.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BandKind {
    /// The middle half of the seeds (first to third quartile).
    Quartiles,
    /// Every seed (lowest to highest).
    MinMax,
}

impl BandKind {
    pub fn label(self) -> &'static str {
        match self {
            BandKind::Quartiles => "inter-quartile range",
            BandKind::MinMax => "min–max over seeds",
        }
    }
}

/// The comparison view's state.
pub struct CompareView {
    /// The page's run, with the student's edits: every arm starts from it.
    base: SessionConfig,
    pub options: Vec<VaryOption>,
    pub option: usize,
    /// The values (or agents), comma-separated (`;` between values that are lists).
    pub values: String,
    pub seeds: u64,
    pub first_seed: u64,
    /// `None`: each agent's own budget, as `rltutor run`.
    pub budget: Option<Budget>,
    pub row: usize,
    /// The text typed for the selected row, while typing.
    pub editing: Option<String>,
    /// Why the comparison could not start, or what just happened.
    pub message: Option<String>,
    pub band: BandKind,
    /// Whether the chart draws the environment's per-episode measure (MaxBias's `left`,
    /// Bandit-10's `optimal`) instead of the return, where there is one.
    pub show_measure: bool,
    /// How far the table is scrolled.
    pub scroll: u16,
    /// The runs, once started.
    live: Option<LiveCompare>,
    pub progress: Option<CompareProgress>,
    place: Where,
}

impl CompareView {
    /// The view on a page: the preset if the page has one, else its first hyperparameter.
    pub fn new(base: SessionConfig, rows: &[PanelRow], preset: Option<&ComparePreset>, place: Where) -> Self {
        let mut options: Vec<VaryOption> = rows
            .iter()
            .filter(|r| matches!(r.kind, RowKind::Param(_)))
            .cloned()
            .map(VaryOption::Param)
            .collect();
        options.push(VaryOption::Agent);
        let mut view = Self {
            base,
            options,
            option: 0,
            values: String::new(),
            seeds: DEFAULT_SEEDS,
            first_seed: 0,
            budget: None,
            row: 0,
            editing: None,
            message: None,
            band: BandKind::Quartiles,
            show_measure: false,
            scroll: 0,
            live: None,
            progress: None,
            place,
        };
        view.values = view.suggested();
        if let Some(p) = preset {
            view.apply_preset(p);
        }
        view
    }

    fn apply_preset(&mut self, preset: &ComparePreset) {
        self.seeds = preset.seeds.unwrap_or(DEFAULT_SEEDS);
        self.first_seed = preset.first_seed.unwrap_or(0);
        self.budget = preset.budget();
        match preset.varied() {
            Ok(Varied::Param { name, values }) => {
                if let Some(i) = self.options.iter().position(|o| o.name() == name) {
                    self.option = i;
                } else if let Some(row) = self.base_row(&name) {
                    // A preset may vary a hyperparameter the panel does not show.
                    self.options.insert(0, VaryOption::Param(row));
                    self.option = 0;
                }
                self.values = join(&values);
            }
            Ok(Varied::Agent { agents }) => {
                self.option = self.options.len() - 1;
                self.values = agents.join(", ");
            }
            _ => {}
        }
    }

    /// A panel row for a hyperparameter of the page's agent the panel does not list.
    fn base_row(&self, name: &str) -> Option<PanelRow> {
        let session = crate::train::Session::new(self.base.clone()).ok()?;
        let spec = session.param_specs().into_iter().find(|s| s.name == name)?;
        let value = session.param_values().into_iter().find(|(n, _)| *n == name)?.1;
        Some(PanelRow {
            name: name.to_string(),
            value: value.to_string(),
            kind: RowKind::Param(spec),
            min: None,
            max: None,
        })
    }

    pub fn base(&self) -> &SessionConfig {
        &self.base
    }

    /// What the values row offers for the chosen option before the student types.
    fn suggested(&self) -> String {
        match &self.options[self.option] {
            VaryOption::Param(row) => join(&suggested_values(row)),
            VaryOption::Agent => suggested_agents(&self.base).join(", "),
        }
    }

    pub fn stage(&self) -> Stage {
        match &self.progress {
            None => Stage::Choosing,
            Some(p) if p.finished || p.cancelled || p.failure.is_some() => Stage::Ended,
            Some(p) if p.paused => Stage::Paused,
            Some(_) => Stage::Running,
        }
    }

    /// The plan under way (or ended).
    pub fn plan(&self) -> Option<&Plan> {
        self.live.as_ref().map(LiveCompare::plan)
    }

    /// The plan the form describes.
    pub fn planned(&self) -> Result<Plan, String> {
        let items = split_values(&self.values);
        let varied = match &self.options[self.option] {
            VaryOption::Param(row) => Varied::Param {
                name: row.name.clone(),
                values: items,
            },
            VaryOption::Agent => Varied::Agent { agents: items },
        };
        let seeds = (self.first_seed..self.first_seed.saturating_add(self.seeds)).collect();
        Plan::from_base(&self.base, varied, seeds, self.budget, EVAL_EPISODES)
    }

    /// One frame: inline runs train one; the newest progress is taken.
    pub fn tick(&mut self) -> bool {
        let Some(live) = self.live.as_mut() else {
            return false;
        };
        live.tick();
        self.take_latest()
    }

    /// The newest progress, if there is a new one.
    fn take_latest(&mut self) -> bool {
        match self.live.as_ref().and_then(LiveCompare::latest) {
            Some(progress) => {
                self.progress = Some(progress);
                true
            }
            None => false,
        }
    }

    // ---- what the keys do ---------------------------------------------------------

    pub fn move_row(&mut self, by: i32) {
        let last = FORM_ROWS.len() as i32 - 1;
        self.row = (self.row as i32 + by).clamp(0, last) as usize;
    }

    /// ←/→: the next option, or one seed more or less.
    pub fn change(&mut self, by: i32) {
        match FORM_ROWS[self.row] {
            FormRow::Vary => {
                let n = self.options.len() as i32;
                self.option = (self.option as i32 + by).rem_euclid(n) as usize;
                self.values = self.suggested();
                self.message = None;
            }
            FormRow::Seeds => {
                self.seeds = (self.seeds as i64 + i64::from(by)).clamp(1, MAX_SEEDS as i64) as u64;
            }
            FormRow::Values => {}
        }
    }

    /// Enter: type the selected row's text (the option row cycles with ←/→ instead).
    pub fn start_edit(&mut self) {
        self.editing = match FORM_ROWS[self.row] {
            FormRow::Vary => None,
            FormRow::Values => Some(self.values.clone()),
            FormRow::Seeds => Some(self.seeds.to_string()),
        };
    }

    pub fn input(&mut self, c: char) {
        if let Some(text) = self.editing.as_mut() {
            text.push(c);
        }
    }

    pub fn backspace(&mut self) {
        if let Some(text) = self.editing.as_mut() {
            text.pop();
        }
    }

    pub fn cancel_edit(&mut self) {
        self.editing = None;
    }

    /// Enter while typing: the text becomes the row's value (seeds are checked now).
    pub fn submit(&mut self) {
        let Some(text) = self.editing.take() else {
            return;
        };
        match FORM_ROWS[self.row] {
            FormRow::Values => self.values = text.trim().to_string(),
            FormRow::Seeds => match text.trim().parse::<u64>() {
                Ok(n) if (1..=MAX_SEEDS).contains(&n) => {
                    self.seeds = n;
                    self.message = None;
                }
                _ => {
                    self.message = Some(format!(
                        "seeds must be a whole number from 1 to {MAX_SEEDS}, got `{}`",
                        text.trim()
                    ))
                }
            },
            FormRow::Vary => {}
        }
    }

    /// `s`: the runs start on the background threads; a plan that cannot be made says why.
    pub fn start(&mut self) {
        match self.planned() {
            Ok(plan) => {
                self.message = None;
                self.scroll = 0;
                let live = LiveCompare::start(plan, self.place);
                self.progress = live.latest();
                self.live = Some(live);
            }
            Err(e) => self.message = Some(e),
        }
    }

    /// Space: pause or go on.
    pub fn toggle_pause(&mut self) {
        if let Some(live) = &self.live
            && matches!(self.stage(), Stage::Running | Stage::Paused)
        {
            live.set_paused(self.stage() == Stage::Running);
            self.take_latest();
        }
    }

    /// Esc while running: the runs stop; the runs done so far stay on screen.
    pub fn cancel(&mut self) {
        if let Some(live) = &self.live {
            live.cancel();
            self.take_latest();
            if let Some(p) = &self.progress {
                self.message = Some(format!(
                    "cancelled after {} of {} runs; Esc returns to the page, e chooses again",
                    p.done, p.total
                ));
            }
        }
    }

    /// `e`: back to the choices (a comparison under way is cancelled).
    pub fn choose_again(&mut self) {
        self.live = None;
        self.progress = None;
        self.message = None;
        self.scroll = 0;
    }

    pub fn toggle_band(&mut self) {
        self.band = match self.band {
            BandKind::Quartiles => BandKind::MinMax,
            BandKind::MinMax => BandKind::Quartiles,
        };
    }

    pub fn toggle_measure(&mut self) {
        self.show_measure = !self.show_measure;
    }

    /// The progress line: `12 of 20 runs · running`.
    pub fn progress_line(&self) -> String {
        let Some(p) = &self.progress else {
            return String::new();
        };
        let state = if let Some(why) = &p.failure {
            format!("stopped: {why}")
        } else if p.finished {
            "done".to_string()
        } else if p.cancelled {
            "cancelled".to_string()
        } else if p.paused {
            "paused (Space goes on)".to_string()
        } else {
            "running (Space pauses, Esc cancels)".to_string()
        };
        format!("{} of {} · {state}", p.done, count(p.total as u64, "run"),)
    }

    /// The budget each run trains, in words.
    pub fn budget_words(&self) -> String {
        match self.budget {
            None => "each agent's own, as `rltutor run`".to_string(),
            Some(Budget::Episodes(n)) => count(n as u64, "episode"),
            Some(Budget::Steps(n)) => count(n, "step"),
        }
    }
}

/// Where a comparison stands.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    Choosing,
    Running,
    Paused,
    Ended,
}

/// Values as the form writes them: `;` between them when one is a list.
fn join(values: &[String]) -> String {
    if values.iter().any(|v| v.contains(',')) {
        values.join("; ")
    } else {
        values.join(", ")
    }
}

/// The form's text as values: split on `;` when there is one (values that are lists).
fn split_values(text: &str) -> Vec<String> {
    let sep = if text.contains(';') { ';' } else { ',' };
    text.split(sep)
        .map(|v| v.trim().to_string())
        .filter(|v| !v.is_empty())
        .collect()
}

/// Sensible values to compare for a hyperparameter: every choice, both switches, the
/// lesson's range ends around the current value, or a step down and up from it.
fn suggested_values(row: &PanelRow) -> Vec<String> {
    let RowKind::Param(spec) = &row.kind else {
        return vec![row.value.clone()];
    };
    let current: Option<f64> = row.value.parse().ok();
    let mut values: Vec<String> = match (&spec.kind, row.min, row.max, current) {
        (ParamKind::Choice(words), ..) => words.iter().take(MAX_ARMS).map(|w| w.to_string()).collect(),
        (ParamKind::Bool, ..) => vec!["false".into(), "true".into()],
        (ParamKind::Float { .. } | ParamKind::Int { .. }, Some(lo), Some(hi), Some(x)) => {
            let whole = matches!(spec.kind, ParamKind::Int { .. });
            let text = |v: f64| {
                if whole {
                    format!("{}", v.round() as i64)
                } else {
                    format_number(v)
                }
            };
            vec![text(lo), text(x), text(hi)]
        }
        (
            ParamKind::Float {
                min,
                max,
                log_scale: true,
            },
            _,
            _,
            Some(x),
        ) if x > 0.0 => {
            vec![
                format_number((x / 10.0).max(*min)),
                row.value.clone(),
                format_number((x * 10.0).min(*max)),
            ]
        }
        (ParamKind::Float { .. } | ParamKind::Int { .. }, ..) => {
            [row.nudged(-1), Some(row.value.clone()), row.nudged(1)]
                .into_iter()
                .flatten()
                .collect()
        }
        _ => vec![row.value.clone()],
    };
    values.dedup();
    values
}

/// The page's agent and those that learn the same kind of problem (tables or networks),
/// each checked to run on the page's environment: at most [`MAX_ARMS`], at most three
/// offered.
fn suggested_agents(base: &SessionConfig) -> Vec<String> {
    let family = crate::rl::agents::family_of(&base.agent);
    let mut agents = vec![base.agent.clone()];
    for other in family.iter().filter(|a| **a != base.agent) {
        let config = SessionConfig {
            agent: other.to_string(),
            settings: Vec::new(),
            ..base.clone()
        };
        if agents.len() < 3 && crate::train::Session::new(config).is_ok() {
            agents.push(other.to_string());
        }
    }
    agents
}
