//! Running scripts: one script's text, checked then run line by line, or `rltutor script
//! DIR` and `--seeds`: many scripts, or one over many seeds, with a k/n summary.

use super::command;
use super::exec::{Executor, Stop};
use super::metrics;
use super::parse;
use crate::cli::ScriptArgs;
use crate::error::Failure;
use crate::lesson::Lesson;
use crate::lesson::course::Course;

/// The screen size when neither `--size` nor a `size` line says otherwise.
pub const DEFAULT_SIZE: (u16, u16) = (100, 30);

/// `rltutor script FILE`.
pub fn run(args: &ScriptArgs, ascii: bool, course: &Course) -> Result<(), Failure> {
    if args.file.is_dir() || args.seeds.is_some() {
        return run_many(args, ascii, course);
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

/// The most seeds `--seeds` runs.
const MAX_SEEDS: u64 = 1000;

/// `--seeds 0-9` (inclusive) or `--seeds 1,4,7`.
fn parse_seeds(text: &str) -> Result<Vec<u64>, Failure> {
    let bad = || {
        Failure::bad(format!(
            "--seeds `{text}`: expected a range A-B (e.g. 0-9) or a list A,B,… of whole numbers, at most {MAX_SEEDS} seeds"
        ))
    };
    let number = |t: &str| t.trim().parse::<u64>().map_err(|_| bad());
    let seeds: Vec<u64> = match text.split_once('-') {
        Some((a, b)) => {
            let (a, b) = (number(a)?, number(b)?);
            if b < a || b - a >= MAX_SEEDS {
                return Err(bad());
            }
            (a..=b).collect()
        }
        None => text.split(',').map(number).collect::<Result<_, _>>()?,
    };
    if seeds.is_empty() || seeds.len() as u64 > MAX_SEEDS {
        return Err(bad());
    }
    Ok(seeds)
}

/// The lessons with every setup's seed set to `seed`.
fn with_seed(lessons: &[Lesson], seed: u64) -> Vec<Lesson> {
    let mut lessons = lessons.to_vec();
    for l in &mut lessons {
        l.setup.seed = seed;
        for page in &mut l.pages {
            if let Some(setup) = page.setup.as_mut() {
                setup.seed = seed;
            }
        }
    }
    lessons
}

/// `rltutor script DIR` and `--seeds`: every script (of the folder, or the one given) on
/// every seed (or the lessons' own), one line each, then the summary; exit 1 if any fails.
/// The scripts' snapshots and metrics are not printed (`--out DIR` still writes snapshots).
fn run_many(args: &ScriptArgs, ascii: bool, course: &Course) -> Result<(), Failure> {
    let size = match &args.size {
        Some(text) => parse::parse_size(text).map_err(|why| Failure::bad(format!("--size: {why}")))?,
        None => DEFAULT_SIZE,
    };
    let files = if args.file.is_dir() {
        let files = crate::lesson::lesson_files_with(&args.file, "script")
            .map_err(|e| Failure::bad(e.to_string()))?;
        if files.is_empty() {
            return Err(Failure::bad(format!(
                "no scripts (*.script) in `{}`",
                args.file.display()
            )));
        }
        files
    } else {
        vec![args.file.clone()]
    };
    let seeds: Vec<Option<u64>> = match &args.seeds {
        Some(text) => parse_seeds(text)?.into_iter().map(Some).collect(),
        None => vec![None],
    };
    let lessons = course.lessons()?;
    let (mut passed, mut failed) = (0, Vec::new());
    for file in &files {
        let name = file.display().to_string();
        let text = crate::files::read_text_limited(file, crate::files::MAX_TEXT_BYTES)
            .map_err(|e| Failure::bad(format!("cannot read the script `{name}`: {e}")));
        for seed in &seeds {
            let run_lessons = seed.map_or_else(|| lessons.clone(), |s| with_seed(&lessons, s));
            let outcome = text.as_ref().map_err(|e| e.to_string()).and_then(|text| {
                run_text(
                    &name,
                    text,
                    run_lessons,
                    size,
                    ascii,
                    args.out.clone(),
                    &mut std::io::sink(),
                )
                .map_err(|e| e.to_string())
            });
            let what = match seed {
                Some(s) => format!("{name} (seed {s})"),
                None => name.clone(),
            };
            match outcome {
                Ok(()) => {
                    passed += 1;
                    println!("ok    {}", crate::plain::printable(&what));
                }
                Err(why) => {
                    let first = why.lines().next().unwrap_or_default().to_string();
                    println!(
                        "FAIL  {}: {}",
                        crate::plain::printable(&what),
                        crate::plain::printable(&first)
                    );
                    failed.push(what);
                }
            }
        }
    }
    let total = passed + failed.len();
    println!(
        "{passed}/{total} passed{}",
        if seeds.len() > 1 {
            format!(" ({} seeds)", seeds.len())
        } else {
            String::new()
        }
    );
    Failure::unless_none_failed(&failed, |n| format!("{n} of {total} failed"))
}
