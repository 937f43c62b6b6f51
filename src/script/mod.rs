//! The scripted headless mode: `rltutor script FILE [--size WxH] [--out DIR]` drives the
//! real tutor — the same [`App`](crate::app::App), keymap, `update` and `ui::draw` a student
//! sees — from a file of commands, with training on the inline trainer in virtual time.
//! Nothing on screen depends on the clock, so a script prints the same bytes every run.
//!
//! The language (see `docs/scripts.md`): one command per line, blank lines and `#`
//! comments ignored; [`command::COMMANDS`] lists them. Exit codes: 2 for a line that is not
//! a command or asks for something impossible (naming `FILE:LINE`), 1 for an `expect` that
//! does not hold (naming `FILE:LINE`, the expected and actual values, and the screen).

pub mod command;
pub mod exec;
mod metrics;
pub mod parse;
pub mod screen;
mod teach;

use crate::cli::ScriptArgs;
use crate::error::Failure;
use crate::lesson::Lesson;
pub use exec::{Executor, Stop};

/// The screen size when neither `--size` nor a `size` line says otherwise.
pub const DEFAULT_SIZE: (u16, u16) = (100, 30);

/// `rltutor script FILE`.
pub fn run(args: &ScriptArgs, ascii: bool, course: &crate::lesson::course::Course) -> Result<(), Failure> {
    if args.file.is_dir() || args.seeds.is_some() {
        return teach::run_many(args, ascii, course);
    }
    let size = match &args.size {
        Some(text) => parse::parse_size(text).map_err(|why| Failure::bad(format!("--size: {why}")))?,
        None => DEFAULT_SIZE,
    };
    let name = args.file.display().to_string();
    let text = crate::files::read_text_limited(&args.file, crate::files::MAX_TEXT_BYTES)
        .map_err(|e| Failure::bad(format!("cannot read the script `{name}`: {e}")))?;
    let lessons = course.lessons()?;
    let mut stdout = std::io::stdout().lock();
    run_text(&name, &text, lessons, size, ascii, args.out.clone(), &mut stdout)
}

/// Parses and runs a script's text, writing snapshots and metrics to `out`.
pub fn run_text(
    name: &str,
    text: &str,
    lessons: Vec<Lesson>,
    size: (u16, u16),
    ascii: bool,
    out_dir: Option<std::path::PathBuf>,
    out: &mut dyn std::io::Write,
) -> Result<(), Failure> {
    let lines = check(name, text, &lessons)?;
    let mut executor = Executor::new(lessons, size, out).with_out_dir(out_dir);
    executor.app.ascii = ascii;
    executor.run(&lines).map_err(|(line, stop)| match stop {
        Stop::Bad(why) => Failure::bad(format!("{name}:{line}: {why}")),
        Stop::Failed(why) => Failure::Failed(format!("{name}:{line}: {why}")),
    })
}

/// Parses a script and checks what can be checked before it runs (lesson ids, metric names).
pub fn check(name: &str, text: &str, lessons: &[Lesson]) -> Result<Vec<command::Line>, Failure> {
    let lines = parse::parse(text).map_err(|e| {
        Failure::bad(format!(
            "{name}:{}: {}. The commands are: {}",
            e.line,
            e.error,
            command::COMMANDS.join(", ")
        ))
    })?;
    for line in &lines {
        if let command::ScriptCommand::ExpectMetric { name: metric, .. } = &line.command
            && let Some(why) = metrics::unknown(metric)
        {
            return Err(Failure::bad(format!("{name}:{}: {why}", line.number)));
        }
        if let command::ScriptCommand::Lesson(id) = &line.command
            && !lessons.iter().any(|l| &l.id == id)
        {
            let ids: Vec<&str> = lessons.iter().map(|l| l.id.as_str()).collect();
            return Err(Failure::bad(format!(
                "{name}:{}: unknown lesson `{id}`{}; the lessons are: {}",
                line.number,
                crate::rl::params::did_you_mean(id, &ids),
                ids.join(", ")
            )));
        }
    }
    Ok(lines)
}
