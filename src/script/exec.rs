//! Runs a parsed script against the real [`App`]: keys go through the same keymap and
//! `update` as in the terminal, training runs on the inline trainer in virtual time, and
//! the screen is `crate::ui::draw` rendered into a test backend.

use super::command::{Amount, Line, Op, ScriptCommand};
use super::metrics;
use super::screen;
use crate::app::{App, Driver, Focus, Key, ProgressLink, Screen};
use crate::lesson::Lesson;
use crate::train::runner::{Budget, Command as TrainerCommand, RunSpec};
use std::io::Write;
use std::path::PathBuf;

pub use super::metrics::METRICS;

/// A number as JSON: whole numbers without a fraction (`500`, not `500.0`), `null` when
/// not finite.
fn json_number(x: f64) -> String {
    if x.is_finite() && x.fract() == 0.0 && x.abs() < 9.0e15 {
        format!("{}", x as i64)
    } else {
        serde_json::Value::from(x).to_string()
    }
}

/// Why a line stopped the script.
#[derive(Debug, Clone, PartialEq)]
pub enum Stop {
    /// The line asks for something impossible (exit 2).
    Bad(String),
    /// An `expect` did not hold (exit 1); the message has the expected and actual values
    /// and the screen.
    Failed(String),
}

/// A script run: the app, the virtual screen, where output goes.
pub struct Executor<'a> {
    pub app: App,
    pub width: u16,
    pub height: u16,
    out: &'a mut dyn Write,
    out_dir: Option<PathBuf>,
    /// The line at which the tutor quit (Esc on the menu, Ctrl-C).
    quit_at: Option<usize>,
    /// The output was closed (`| head`): the script runs on, its checks still count.
    out_closed: bool,
}

impl<'a> Executor<'a> {
    /// An app at the menu, training inline, progress kept in memory (a script never reads
    /// or writes the student's saved progress, so it runs the same on every machine).
    pub fn new(lessons: Vec<Lesson>, size: (u16, u16), out: &'a mut dyn Write) -> Self {
        Self {
            app: App::new(lessons, Driver::Inline, ProgressLink::in_memory()),
            width: size.0,
            height: size.1,
            out,
            out_dir: None,
            quit_at: None,
            out_closed: false,
        }
    }

    /// Writes snapshots to `DIR/NAME.txt` instead of printing them.
    pub fn with_out_dir(mut self, dir: Option<PathBuf>) -> Self {
        self.out_dir = dir;
        self
    }

    /// The screen as it is now.
    pub fn screen(&self) -> String {
        screen::render(&self.app, self.width, self.height)
    }

    /// Runs every line; the first that stops the script is returned with its line number.
    pub fn run(&mut self, lines: &[Line]) -> Result<(), (usize, Stop)> {
        for line in lines {
            self.execute(line).map_err(|stop| (line.number, stop))?;
        }
        let _ = self.out.flush();
        Ok(())
    }

    /// Runs one line.
    pub fn execute(&mut self, line: &Line) -> Result<(), Stop> {
        if let Some(at) = self.quit_at {
            return Err(Stop::Bad(format!(
                "the tutor quit at line {at}, so `{}` cannot run; remove the lines after the quit",
                line.text
            )));
        }
        match &line.command {
            ScriptCommand::Size { width, height } => {
                self.width = *width;
                self.height = *height;
            }
            ScriptCommand::Menu => self.open_menu(),
            ScriptCommand::Lesson(id) => self
                .app
                .open_lesson_id(id)
                .map_err(|e| Stop::Bad(e.to_string()))?,
            ScriptCommand::Keys(keys) => self.press(keys.iter().copied()),
            ScriptCommand::Type(text) => self.press(text.chars().map(Key::Char)),
            ScriptCommand::Seed(seed) => self.set_seed(*seed)?,
            ScriptCommand::Set { name, value } => self.set_param(name, value)?,
            ScriptCommand::Train(amount) => self.train(*amount)?,
            ScriptCommand::Sweep(n) => self.sweep(*n)?,
            ScriptCommand::Wait(frames) => {
                for _ in 0..*frames {
                    self.app.tick();
                }
            }
            ScriptCommand::Eval(n) => self.evaluate(*n)?,
            ScriptCommand::ExpectScreen { text, present } => self.expect_screen(text, *present)?,
            ScriptCommand::ExpectMetric { name, op, value } => self.expect_metric(name, *op, *value)?,
            ScriptCommand::Snapshot(name) => self.snapshot(name)?,
            ScriptCommand::ExpectRefused { name, value } => self.expect_refused(name, value)?,
            ScriptCommand::SaveProgress(path) => self.save_progress(path)?,
            ScriptCommand::PrintMetrics => {
                let json = self.metrics_json();
                self.write(&format!("{json}\n"));
            }
        }
        if self.app.quit {
            self.quit_at = Some(line.number);
        }
        Ok(())
    }

    /// Presses keys in order, up to the one that quits the tutor.
    fn press(&mut self, keys: impl Iterator<Item = Key>) {
        for key in keys {
            if self.app.quit {
                break;
            }
            self.app.handle_key(key);
        }
    }

    fn write(&mut self, text: &str) {
        if !self.out_closed && self.out.write_all(text.as_bytes()).is_err() {
            self.out_closed = true;
        }
    }

    fn open_menu(&mut self) {
        // What Esc does from a lesson, in one step: the lesson (and its trainer) is dropped.
        self.app.overlay = None;
        self.app.play = None;
        self.app.lesson = None;
        self.app.screen = Screen::Menu;
    }

    fn need_lesson(&self, command: &str) -> Result<&crate::app::LessonState, Stop> {
        self.app.lesson.as_ref().ok_or_else(|| {
            Stop::Bad(format!(
                "`{command}` needs an open lesson: open one first with `lesson ID` (the lessons: {})",
                self.lesson_ids()
            ))
        })
    }

    fn lesson_ids(&self) -> String {
        self.app
            .lessons
            .iter()
            .map(|l| l.id.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// The run starts again with this seed (as a fresh agent would with `r`).
    fn set_seed(&mut self, seed: u64) -> Result<(), Stop> {
        self.need_lesson("seed")?;
        self.app.set_seed(seed);
        Ok(())
    }

    /// Sets a value the way a student does: Tab to the panel, ↓ to the row, Enter, erase,
    /// type, Enter, and Tab back. A refused value stops the script with the panel's reason.
    pub(super) fn set_param(&mut self, name: &str, value: &str) -> Result<(), Stop> {
        let lesson = self.need_lesson("set")?;
        if self.app.overlay.is_some() || self.app.play.is_some() {
            return Err(Stop::Bad(
                "`set` works on the lesson screen: close the overlay or leave play mode first (`key esc`)"
                    .to_string(),
            ));
        }
        let rows = lesson.panel_rows();
        let Some(index) = rows.iter().position(|r| r.name == name) else {
            let names: Vec<&str> = rows.iter().map(|r| r.name.as_str()).collect();
            return Err(Stop::Bad(format!(
                "`{name}` is not in this page's hyperparameter panel; it has: {}{}",
                if names.is_empty() {
                    "nothing".to_string()
                } else {
                    names.join(", ")
                },
                crate::rl::params::did_you_mean(name, &names)
            )));
        };
        let focus_was = lesson.focus;
        if lesson.editing.is_some() {
            self.app.handle_key(Key::Esc);
        }
        if self.focus() == Some(Focus::Text) {
            self.app.handle_key(Key::Tab);
        }
        for _ in 0..rows.len() {
            if self
                .app
                .lesson
                .as_ref()
                .is_some_and(|l| l.selected_param == index)
            {
                break;
            }
            self.app.handle_key(Key::Down);
        }
        self.app.handle_key(Key::Enter);
        let typed = self
            .app
            .lesson
            .as_ref()
            .and_then(|l| l.editing.as_ref())
            .map_or(0, |t| t.chars().count());
        for _ in 0..typed {
            self.app.handle_key(Key::Backspace);
        }
        for c in value.chars() {
            self.app.handle_key(Key::Char(c));
        }
        self.app.handle_key(Key::Enter);
        let refused = self.app.lesson.as_ref().and_then(|l| l.param_error.clone());
        if let Some(why) = refused {
            self.app.handle_key(Key::Esc);
            return Err(Stop::Bad(format!("the panel refused `{name} {value}`: {why}")));
        }
        if focus_was == Focus::Text && self.focus() == Some(Focus::Params) {
            self.app.handle_key(Key::Tab);
        }
        Ok(())
    }

    fn focus(&self) -> Option<Focus> {
        self.app.lesson.as_ref().map(|l| l.focus)
    }

    fn train(&mut self, amount: Amount) -> Result<(), Stop> {
        let lesson = self.need_lesson("train")?;
        if let RunSpec::Planner(p) = &lesson.spec {
            return Err(Stop::Bad(format!(
                "this page runs a planner ({}), which sweeps rather than trains: use `sweep N`",
                p.method
            )));
        }
        let budget = match amount {
            Amount::Steps(n) => Budget::Steps(n),
            Amount::Episodes(n) => Budget::Episodes(n),
        };
        self.app.command(TrainerCommand::Train(budget));
        Ok(())
    }

    fn sweep(&mut self, n: usize) -> Result<(), Stop> {
        let lesson = self.need_lesson("sweep")?;
        if !lesson.is_planner() {
            return Err(Stop::Bad(
                "this page trains an agent, it has no planner to sweep: use `train N steps|episodes`"
                    .to_string(),
            ));
        }
        self.app.command(TrainerCommand::Train(Budget::Sweeps(n)));
        Ok(())
    }

    /// A greedy evaluation whose result the lesson screen reports, as after `g`.
    fn evaluate(&mut self, episodes: usize) -> Result<(), Stop> {
        let lesson = self.need_lesson("eval")?;
        if lesson.is_planner() {
            return Err(Stop::Bad(
                "this page runs a planner: there is no agent to evaluate (use `sweep N`)".to_string(),
            ));
        }
        self.app.evaluate_episodes(episodes);
        Ok(())
    }

    pub(super) fn failed(&self, what: String) -> Stop {
        Stop::Failed(format!(
            "{what}\nthe screen ({}x{}):\n{}",
            self.width,
            self.height,
            self.screen()
        ))
    }

    fn expect_screen(&self, text: &str, present: bool) -> Result<(), Stop> {
        let screen = self.screen();
        if screen.contains(text) == present {
            return Ok(());
        }
        let what = if present {
            format!(
                "expected the screen to show {text:?}, and it does not (text wraps and is cut at a panel's width: match a shorter piece)"
            )
        } else {
            format!("expected the screen not to show {text:?}, and it does")
        };
        Err(self.failed(what))
    }

    /// A metric's value now, if it has one: the lesson's `page` (1-based) and
    /// `challenge_passed` (1 or 0), else what the training snapshot knows by that name.
    pub fn metric(&self, name: &str) -> Option<f64> {
        let lesson = self.app.lesson.as_ref()?;
        match name {
            "page" => Some(lesson.page as f64 + 1.0),
            "challenge_passed" => Some(f64::from(u8::from(lesson.challenge.passed))),
            _ => lesson
                .snapshot
                .metric(name)
                .or_else(|| metrics::metric(&lesson.snapshot, name)),
        }
    }

    fn expect_metric(&self, name: &str, op: Op, wanted: f64) -> Result<(), Stop> {
        let Some(actual) = self.metric(name) else {
            let why = if self.app.lesson.is_none() {
                "no lesson is open".to_string()
            } else {
                format!(
                    "it has no value on this page now (the metrics: {}, the hyperparameters by name, V(s) on planner pages)",
                    METRICS.join(", ")
                )
            };
            return Err(self.failed(format!(
                "expected metric {name} {} {wanted}, but {why}",
                op.symbol()
            )));
        };
        if op.holds(actual, wanted) {
            return Ok(());
        }
        Err(self.failed(format!(
            "expected metric {name} {} {wanted}, but {name} is {actual}",
            op.symbol()
        )))
    }

    fn snapshot(&mut self, name: &str) -> Result<(), Stop> {
        let screen = self.screen();
        match &self.out_dir {
            Some(dir) => {
                let path = dir.join(format!("{name}.txt"));
                std::fs::create_dir_all(dir)
                    .and_then(|()| std::fs::write(&path, &screen))
                    .map_err(|e| Stop::Bad(format!("cannot write the snapshot `{}`: {e}", path.display())))
            }
            None => {
                let text = format!("--- snapshot {name} ---\n{screen}--- end snapshot {name} ---\n");
                self.write(&text);
                Ok(())
            }
        }
    }

    /// The metrics as one JSON object: where the tutor is, then [`METRICS`].
    pub fn metrics_json(&self) -> String {
        let lesson = self.app.lesson.as_ref();
        let string = |s: Option<&str>| serde_json::Value::from(s).to_string();
        let mut out = format!(
            "{{\"lesson\":{},\"page\":{},\"status\":{}",
            string(lesson.map(|l| l.lesson.id.as_str())),
            lesson.map_or("null".to_string(), |l| (l.page + 1).to_string()),
            string(lesson.map(|l| l.snapshot.status.label())),
        );
        for name in METRICS {
            let value = self.metric(name).map_or_else(|| "null".to_string(), json_number);
            out.push_str(&format!(",\"{name}\":{value}"));
        }
        out.push('}');
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::script::parse::parse;

    /// What a test script left behind.
    struct Outcome {
        result: Result<(), (usize, Stop)>,
        out: String,
        steps: Option<f64>,
        focus: Option<Focus>,
    }

    fn run(text: &str) -> Outcome {
        let mut out = Vec::new();
        let mut ex = Executor::new(crate::lesson::builtin(), (100, 30), &mut out);
        let result = ex.run(&parse(text).expect("a script"));
        let steps = ex.metric("steps");
        let focus = ex.focus();
        drop(ex);
        Outcome {
            result,
            out: String::from_utf8(out).expect("utf-8"),
            steps,
            focus,
        }
    }

    const TAXI_Q: &str = "lesson taxi\nkey pagedown\nkey pagedown\nkey pagedown\nkey pagedown\n";

    #[test]
    fn set_goes_through_the_panel_and_puts_the_focus_back() {
        let Outcome {
            result, out, focus, ..
        } = run(&format!("{TAXI_Q}set gamma 0.9\nprint metrics\n"));
        assert_eq!(result, Ok(()));
        assert_eq!(focus, Some(Focus::Text));
        let mut out2 = Vec::new();
        let mut ex = Executor::new(crate::lesson::builtin(), (100, 30), &mut out2);
        ex.run(&parse(&format!("{TAXI_Q}set gamma 0.9\n")).unwrap())
            .unwrap();
        assert_eq!(ex.metric("gamma"), Some(0.9));
        assert!(out.contains("\"lesson\":\"taxi\",\"page\":5"), "{out}");
    }

    #[test]
    fn a_refused_value_stops_with_the_panels_reason() {
        match run(&format!("{TAXI_Q}set gamma 0.2\n")).result {
            Err((6, Stop::Bad(why))) => assert!(why.contains("`0.2`") && why.contains("[0.5, 1]"), "{why}"),
            other => panic!("expected a refusal on line 6, got {other:?}"),
        }
    }

    #[test]
    fn the_seed_decides_the_numbers() {
        let steps = |seed: u64| run(&format!("{TAXI_Q}seed {seed}\ntrain 50 episodes\n")).steps;
        assert_eq!(steps(1), steps(1));
        assert_ne!(steps(1), steps(2));
    }

    #[test]
    fn virtual_time_trains_only_while_running() {
        let paused = run("lesson taxi\nwait 30 frames\n").steps;
        assert_eq!(paused, Some(0.0));
        let running = run("lesson taxi\nkey space\nwait 30 frames\n").steps;
        let full = run("lesson taxi\nkey space\nkey f\nwait 2 frames\n").steps;
        assert!(running.is_some_and(|s| (25.0..=30.0).contains(&s)), "{running:?}");
        // Full speed: a fixed number of steps per virtual frame, far more than 30/s.
        let full_again = run("lesson taxi\nkey space\nkey f\nwait 2 frames\n").steps;
        assert_eq!(full, full_again);
        assert!(full > running.map(|r| r * 10.0), "{full:?} {running:?}");
    }
}
