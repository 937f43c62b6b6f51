//! The hyperparameter panel's editor: choosing a row, nudging or typing a value, and
//! applying it to the run (live, or by restarting the agent or rebuilding the environment).

use super::params::PanelRow;
use super::{App, AppError, Overlay};
use crate::train::runner::{Command, RunSpec};

impl App {
    pub(super) fn select_param(&mut self, delta: i32) {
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

    pub(super) fn nudge_param(&mut self, direction: i32) {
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
    pub(super) fn apply_param(&mut self, row: &PanelRow, text: &str) {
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
            lesson.rebuild(lesson.spec.clone());
            lesson.message = Some(format!("{} = {value}: the environment was rebuilt", row.name));
        } else {
            // Settings that would need gigabytes are refused with the figure, as `rltutor
            // run` refuses them, before the agent is rebuilt with them.
            let memory_note = match memory_check(&lesson.spec, &row.name, &value) {
                Ok(note) => note,
                Err(why) => {
                    lesson.param_error = Some(why);
                    return;
                }
            };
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
            self.after_snapshot();
            if let (Some(note), Some(lesson)) = (memory_note, self.lesson.as_mut()) {
                lesson.message = Some(note);
            }
            return;
        }
        self.after_snapshot();
    }

    pub(super) fn start_edit(&mut self) {
        if let Some(lesson) = self.lesson.as_mut() {
            let rows = lesson.panel_rows();
            if let Some(row) = rows.get(lesson.selected_param) {
                lesson.editing = Some(row.value.clone());
                lesson.param_error = None;
            }
        }
    }

    pub(super) fn submit(&mut self) {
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

    pub(super) fn input(&mut self, c: char) {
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

    pub(super) fn backspace(&mut self) {
        let Some(lesson) = self.lesson.as_mut() else {
            return;
        };
        if self.overlay == Some(Overlay::Challenge) {
            lesson.challenge.answer.pop();
        } else if let Some(text) = lesson.editing.as_mut() {
            text.pop();
        }
    }

    /// Sets a hyperparameter by name through the panel's validation (scripts' `set`);
    /// refuses a name the lesson does not let the student edit, or a bad value.
    pub fn set_param_by_name(&mut self, name: &str, value: &str) -> Result<(), AppError> {
        let Some(lesson) = self.lesson.as_ref() else {
            return Err(AppError::NoLesson);
        };
        let rows = lesson.panel_rows();
        let Some(row) = rows.iter().find(|r| r.name == name).cloned() else {
            let names: Vec<&str> = rows.iter().map(|r| r.name.as_str()).collect();
            return Err(AppError::NotEditable {
                name: name.to_string(),
                suggestion: crate::rl::params::did_you_mean(name, &names),
                editable: if names.is_empty() {
                    "nothing".to_string()
                } else {
                    names.join(", ")
                },
            });
        };
        self.apply_param(&row, value);
        match self.lesson.as_mut().and_then(|l| l.param_error.take()) {
            Some(why) => Err(AppError::Refused(why)),
            None => Ok(()),
        }
    }
}

/// The memory estimate of the run with `name = value` ([`crate::train::memory::check`]):
/// refused when the settings need more than a run may take, a note when the data the agent
/// keeps could grow past it. Planners and environments that cannot be made have none.
fn memory_check(spec: &RunSpec, name: &str, value: &str) -> Result<Option<String>, String> {
    let RunSpec::Agent(config) = spec else {
        return Ok(None);
    };
    let Ok(env) = crate::rl::envs::make(&config.env_id, &config.env_args) else {
        return Ok(None);
    };
    let mut settings = config.settings.clone();
    settings.retain(|(k, _)| k != name);
    settings.push((name.to_string(), value.to_string()));
    let info = crate::rl::agents::EnvInfo::of(env.as_ref());
    crate::train::memory::check(&config.agent, &info, &settings, env.max_episode_steps())
}
