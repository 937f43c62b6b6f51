//! The scripted headless mode: `rltutor script FILE` drives the real App, update and UI
//! with the inline trainer in virtual time (training advances only by commands), so a
//! script gives the same screens and numbers every time.
//!
//! One command per line; `#` starts a comment:
//!
//! ```text
//! size 100x30                 the screen size
//! menu                        back to the lesson menu
//! lesson taxi                 open a lesson
//! key space                   press keys (names as `rltutor::app::Key::parse` reads them)
//! type 0.5                    type text, one key per character
//! seed 3                      the run's seed (rebuilds the agent)
//! set alpha 0.5               a hyperparameter, through the panel's validation
//! train 500 episodes          or `train 10000 steps`
//! sweep 10                    planner sweeps
//! tick 30                     frames of virtual time (training runs if it is running)
//! eval 100                    greedy evaluation
//! expect screen "TD error"    the screen shows the text (`expect no screen` for absence)
//! expect metric mean_return_100 >= 7
//! snapshot NAME               print the screen (or write DIR/NAME.txt with --out)
//! print metrics
//! ```

use crate::app::{App, Driver, Key, ProgressLink};
use crate::commands::Failure;
use crate::train::worker::{Budget, Command};
use std::path::{Path, PathBuf};

/// The commands a script may use, as the error message lists them.
pub const COMMANDS: &[&str] = &[
    "size WxH",
    "menu",
    "lesson ID",
    "key K...",
    "type TEXT",
    "seed S",
    "set PARAM VALUE",
    "train N steps|episodes",
    "sweep N",
    "tick N",
    "eval N",
    "expect screen \"TEXT\"",
    "expect no screen \"TEXT\"",
    "expect metric NAME OP VALUE (OP: >= <= > < == !=)",
    "snapshot NAME",
    "print metrics",
];

#[derive(Clone, Debug, PartialEq)]
pub enum Op {
    Ge,
    Le,
    Gt,
    Lt,
    Eq,
    Ne,
}

impl Op {
    fn parse(s: &str) -> Option<Op> {
        Some(match s {
            ">=" => Op::Ge,
            "<=" => Op::Le,
            ">" => Op::Gt,
            "<" => Op::Lt,
            "==" | "=" => Op::Eq,
            "!=" => Op::Ne,
            _ => return None,
        })
    }

    fn holds(&self, a: f64, b: f64) -> bool {
        match self {
            Op::Ge => a >= b,
            Op::Le => a <= b,
            Op::Gt => a > b,
            Op::Lt => a < b,
            Op::Eq => (a - b).abs() <= 1e-9 * b.abs().max(1.0),
            Op::Ne => (a - b).abs() > 1e-9 * b.abs().max(1.0),
        }
    }

    fn text(&self) -> &'static str {
        match self {
            Op::Ge => ">=",
            Op::Le => "<=",
            Op::Gt => ">",
            Op::Lt => "<",
            Op::Eq => "==",
            Op::Ne => "!=",
        }
    }
}

/// One line of a script.
#[derive(Clone, Debug, PartialEq)]
pub enum Step {
    Size(u16, u16),
    Menu,
    Lesson(String),
    Keys(Vec<Key>),
    Type(String),
    Seed(u64),
    Set(String, String),
    Train(Budget),
    Sweep(usize),
    Tick(usize),
    Eval(usize),
    ExpectScreen { text: String, present: bool },
    ExpectMetric { name: String, op: Op, value: f64 },
    Snapshot(String),
    PrintMetrics,
}

/// Parses `WxH` (at least 1x1, at most 1000x1000).
pub fn parse_size(text: &str) -> Result<(u16, u16), String> {
    let bad = || format!("bad size `{text}`: expected WxH, e.g. 100x30");
    let (w, h) = text.split_once(['x', 'X']).ok_or_else(bad)?;
    let w: u16 = w.trim().parse().map_err(|_| bad())?;
    let h: u16 = h.trim().parse().map_err(|_| bad())?;
    if w == 0 || h == 0 || w > 1000 || h > 1000 {
        return Err(bad());
    }
    Ok((w, h))
}

/// The text between the first and the last double quote.
fn quoted(rest: &str) -> Result<String, String> {
    let rest = rest.trim();
    if rest.len() >= 2 && rest.starts_with('"') && rest.ends_with('"') {
        Ok(rest[1..rest.len() - 1].replace("\\\"", "\""))
    } else {
        Err(format!("expected text in double quotes, got `{rest}`"))
    }
}

fn number<T: std::str::FromStr>(text: &str, what: &str) -> Result<T, String> {
    text.trim()
        .parse()
        .map_err(|_| format!("bad {what} `{text}`: expected a whole number"))
}

/// Parses one line (already without its comment); `None` for a blank line.
pub fn parse_line(line: &str) -> Result<Option<Step>, String> {
    let line = line.trim();
    if line.is_empty() || line.starts_with('#') {
        return Ok(None);
    }
    let (word, rest) = line.split_once(char::is_whitespace).unwrap_or((line, ""));
    let rest = rest.trim();
    let args: Vec<&str> = rest.split_whitespace().collect();
    let step = match (word, args.as_slice()) {
        ("size", [size]) => {
            let (w, h) = parse_size(size)?;
            Step::Size(w, h)
        }
        ("menu", []) => Step::Menu,
        ("lesson", [id]) => Step::Lesson(id.to_string()),
        ("key", keys) if !keys.is_empty() => {
            Step::Keys(keys.iter().map(|k| Key::parse(k)).collect::<Result<_, _>>()?)
        }
        ("type", _) if !rest.is_empty() => Step::Type(rest.to_string()),
        ("seed", [s]) => Step::Seed(number(s, "seed")?),
        ("set", [name, value]) => Step::Set(name.to_string(), value.to_string()),
        ("train", [n, unit]) => match *unit {
            "steps" | "step" => Step::Train(Budget::Steps(number(n, "step count")?)),
            "episodes" | "episode" => Step::Train(Budget::Episodes(number(n, "episode count")?)),
            other => return Err(format!("bad unit `{other}`: expected steps or episodes")),
        },
        ("sweep", [n]) => Step::Sweep(number(n, "sweep count")?),
        ("tick", [n]) => Step::Tick(number(n, "frame count")?),
        ("eval", [n]) => Step::Eval(number(n, "episode count")?),
        ("expect", [kind, ..]) => match *kind {
            "screen" => Step::ExpectScreen {
                text: quoted(rest.trim_start_matches("screen"))?,
                present: true,
            },
            "no" if args.get(1) == Some(&"screen") => Step::ExpectScreen {
                text: quoted(
                    rest.trim_start_matches("no")
                        .trim_start()
                        .trim_start_matches("screen"),
                )?,
                present: false,
            },
            "metric" => match args.as_slice() {
                [_, name, op, value] => Step::ExpectMetric {
                    name: name.to_string(),
                    op: Op::parse(op)
                        .ok_or_else(|| format!("bad comparison `{op}`: expected >= <= > < == !="))?,
                    value: value
                        .parse()
                        .map_err(|_| format!("bad number `{value}` in expect metric"))?,
                },
                _ => return Err("expected `expect metric NAME OP VALUE`".to_string()),
            },
            _ => {
                return Err(format!(
                    "bad expectation `{kind}`: expected screen, no screen or metric"
                ));
            }
        },
        ("snapshot", [name]) if name.chars().all(|c| c.is_alphanumeric() || "-_.".contains(c)) => {
            Step::Snapshot(name.to_string())
        }
        ("print", ["metrics"]) => Step::PrintMetrics,
        _ => return Err(format!("cannot read `{line}`")),
    };
    Ok(Some(step))
}

/// Parses a whole script, refusing it at its first malformed line.
pub fn parse(file: &str, text: &str) -> Result<Vec<(usize, Step)>, Failure> {
    let mut steps = Vec::new();
    for (i, line) in text.lines().enumerate() {
        match parse_line(line) {
            Ok(Some(step)) => steps.push((i + 1, step)),
            Ok(None) => {}
            Err(why) => {
                return Err(Failure::bad(format!(
                    "{file}:{}: {why}. A script line is one of: {}",
                    i + 1,
                    COMMANDS.join("; ")
                )));
            }
        }
    }
    Ok(steps)
}

/// The metrics `print metrics` shows and `expect metric` knows best.
const METRICS: &[&str] = &[
    "episodes",
    "steps",
    "mean_return_100",
    "success_rate",
    "last_return",
    "last_length",
    "epsilon",
    "loss",
    "eval_mean_return",
    "eval_success_rate",
    "sweeps",
    "delta",
    "challenge_passed",
];

/// Runs a script; the output (snapshots, metrics) goes to `out`.
pub struct Script {
    app: App,
    size: (u16, u16),
    file: String,
    out_dir: Option<PathBuf>,
    pub output: String,
}

impl Script {
    pub fn new(
        lessons: Vec<crate::lesson::Lesson>,
        file: &str,
        size: (u16, u16),
        out_dir: Option<&Path>,
    ) -> Self {
        let mut app = App::new(lessons, Driver::Inline, ProgressLink::in_memory());
        app.color = false;
        Self {
            app,
            size,
            file: file.to_string(),
            out_dir: out_dir.map(Path::to_path_buf),
            output: String::new(),
        }
    }

    pub fn app(&self) -> &App {
        &self.app
    }

    pub fn screen(&self) -> String {
        crate::ui::render_text(&self.app, self.size.0, self.size.1)
    }

    fn at(&self, line: usize) -> String {
        format!("{}:{line}", self.file)
    }

    fn lesson_needed(&self, line: usize, what: &str) -> Result<(), Failure> {
        if self.app.lesson.is_none() {
            return Err(Failure::bad(format!(
                "{}: `{what}` needs a lesson open (`lesson ID` first)",
                self.at(line)
            )));
        }
        Ok(())
    }

    fn metric(&self, name: &str) -> Option<f64> {
        let lesson = self.app.lesson.as_ref()?;
        match name {
            "challenge_passed" => Some(f64::from(u8::from(lesson.challenge.passed))),
            "page" => Some(lesson.page as f64 + 1.0),
            _ => lesson.snapshot.metric(name),
        }
    }

    /// Runs one step.
    pub fn run_step(&mut self, line: usize, step: &Step) -> Result<(), Failure> {
        match step {
            Step::Size(w, h) => self.size = (*w, *h),
            Step::Menu => {
                self.app.lesson = None;
                self.app.play = None;
                self.app.overlay = None;
                self.app.screen = crate::app::Screen::Menu;
            }
            Step::Lesson(id) => self
                .app
                .open_lesson_id(id)
                .map_err(|why| Failure::bad(format!("{}: {why}", self.at(line))))?,
            Step::Keys(keys) => {
                for key in keys {
                    self.app.handle_key(*key);
                }
            }
            Step::Type(text) => {
                for c in text.chars() {
                    self.app.handle_key(Key::Char(c));
                }
            }
            Step::Seed(seed) => {
                self.lesson_needed(line, "seed")?;
                self.app.set_seed(*seed);
            }
            Step::Set(name, value) => {
                self.lesson_needed(line, "set")?;
                self.app
                    .set_param_by_name(name, value)
                    .map_err(|why| Failure::bad(format!("{}: {why}", self.at(line))))?;
            }
            Step::Train(budget) => {
                self.lesson_needed(line, "train")?;
                self.app.command(Command::Train(*budget));
            }
            Step::Sweep(n) => {
                self.lesson_needed(line, "sweep")?;
                self.app.command(Command::Train(Budget::Sweeps(*n)));
            }
            Step::Tick(n) => {
                for _ in 0..*n {
                    self.app.tick();
                }
            }
            Step::Eval(n) => {
                self.lesson_needed(line, "eval")?;
                self.app.evaluate_episodes(*n);
            }
            Step::ExpectScreen { text, present } => {
                let screen = self.screen();
                if screen.contains(text.as_str()) != *present {
                    return Err(Failure::Failed(format!(
                        "{}: expected the screen {} \"{text}\"; it {}. The screen:\n{screen}",
                        self.at(line),
                        if *present { "to show" } else { "not to show" },
                        if *present { "does not" } else { "does" }
                    )));
                }
            }
            Step::ExpectMetric { name, op, value } => {
                let actual = self.metric(name);
                let ok = actual.is_some_and(|a| op.holds(a, *value));
                if !ok {
                    return Err(Failure::Failed(format!(
                        "{}: expected {name} {} {value}, but {name} is {}. The screen:\n{}",
                        self.at(line),
                        op.text(),
                        actual.map_or("not available yet".to_string(), |a| a.to_string()),
                        self.screen()
                    )));
                }
            }
            Step::Snapshot(name) => {
                let screen = self.screen();
                match &self.out_dir {
                    Some(dir) => {
                        let path = dir.join(format!("{name}.txt"));
                        std::fs::create_dir_all(dir)
                            .and_then(|()| std::fs::write(&path, &screen))
                            .map_err(|e| {
                                Failure::bad(format!(
                                    "{}: cannot write {}: {e}",
                                    self.at(line),
                                    path.display()
                                ))
                            })?;
                    }
                    None => {
                        self.output
                            .push_str(&format!("--- snapshot {name} ---\n{screen}"));
                    }
                }
            }
            Step::PrintMetrics => {
                for name in METRICS {
                    if let Some(v) = self.metric(name) {
                        self.output.push_str(&format!("{name} {v}\n"));
                    }
                }
            }
        }
        Ok(())
    }
}

/// `rltutor script FILE [--size WxH] [--out DIR]`.
pub fn run(args: &crate::cli::ScriptArgs, lessons_dir: Option<&Path>) -> Result<(), Failure> {
    let file = args.file.display().to_string();
    let text = std::fs::read_to_string(&args.file)
        .map_err(|e| Failure::bad(format!("cannot read the script {file}: {e}")))?;
    let size = match &args.size {
        Some(s) => parse_size(s).map_err(Failure::bad)?,
        None => (100, 30),
    };
    let steps = parse(&file, &text)?;
    let lessons = crate::lesson::load_all(lessons_dir)?;
    let mut script = Script::new(lessons, &file, size, args.out.as_deref());
    for (line, step) in &steps {
        let result = script.run_step(*line, step);
        print!("{}", std::mem::take(&mut script.output));
        result?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_every_command() {
        let text = "size 80x24\nmenu\nlesson taxi\nkey space n ctrl-c\ntype 0.5\nseed 3\nset alpha 0.5\n\
                    train 10 episodes\ntrain 5 steps\nsweep 2\ntick 3\neval 10\n# a comment\n\n\
                    expect screen \"TD error\"\nexpect no screen \"diverged\"\nexpect metric episodes >= 10\n\
                    snapshot after-training\nprint metrics\n";
        let steps = parse("t.script", text).unwrap();
        assert_eq!(steps.len(), 17);
        assert_eq!(
            steps[3].1,
            Step::Keys(vec![Key::Char(' '), Key::Char('n'), Key::Ctrl('c')])
        );
        assert_eq!(
            steps[13].1,
            Step::ExpectScreen {
                text: "diverged".into(),
                present: false
            }
        );
    }

    #[test]
    fn a_malformed_line_names_the_file_and_line_and_the_commands() {
        let err = parse("walk.script", "menu\ntrain 10 laps\n").unwrap_err();
        let text = err.to_string();
        assert!(
            text.contains("walk.script:2") && text.contains("laps") && text.contains("sweep N"),
            "{text}"
        );
        assert!(matches!(err, Failure::BadInput(_)));
    }
}
