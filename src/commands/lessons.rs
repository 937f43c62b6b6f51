//! `rltutor lessons [--json]` lists the lessons with their progress;
//! `rltutor lessons check [DIR|FILE]` validates lesson files;
//! `rltutor lessons verify [ID]` runs the claims their pages make.

use crate::cli::{LessonsArgs, LessonsCommand};
use crate::error::Failure;
use crate::lesson::progress::{LessonProgress, Progress, ProgressStore};
use crate::lesson::{self, Lesson, LessonError, Problem, claims};
use crate::plain::{pad, printable, width};
use std::path::Path;

pub fn run(args: &LessonsArgs, course: &crate::lesson::course::Course) -> Result<(), Failure> {
    match &args.command {
        Some(LessonsCommand::Check { dir }) => check(dir.as_deref().or(course.dir())),
        Some(LessonsCommand::Verify { id, quick, jobs }) => verify(course, id.as_deref(), *quick, *jobs),
        None => list(course, args.json),
    }
}

/// Saved progress for display: fresh when there is nowhere to read it from. A damaged file's
/// notice goes to stderr (the file has been moved aside by then).
pub(crate) fn saved_progress() -> Progress {
    match ProgressStore::open_default() {
        Ok((_, loaded)) => {
            if let Some(notice) = loaded.notice {
                eprintln!("rltutor: {}", printable(&notice));
            }
            loaded.progress
        }
        Err(e) => {
            eprintln!("rltutor: saved progress not available: {e}");
            Progress::default()
        }
    }
}

/// Every distinct value of `f` over the lesson's setups, in order of appearance.
fn distinct(lesson: &Lesson, f: impl Fn(&lesson::Setup) -> Option<String>) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    let setups = std::iter::once(&lesson.setup).chain(lesson.pages.iter().filter_map(|p| p.setup.as_ref()));
    for value in setups.filter_map(f) {
        if !out.contains(&value) {
            out.push(value);
        }
    }
    out
}

fn envs_of(lesson: &Lesson) -> Vec<String> {
    distinct(lesson, |s| Some(s.env.clone()))
}

/// Agents by kind and planners by method: what does the work in the lesson.
fn agents_of(lesson: &Lesson) -> Vec<String> {
    distinct(lesson, |s| {
        s.agent
            .as_ref()
            .map(|a| a.kind.clone())
            .or_else(|| s.planner.as_ref().map(|p| p.method.clone()))
    })
}

/// A short progress mark: `new`, `page 3/9`, `done`, `done, passed`.
pub(crate) fn progress_mark(lesson: &Lesson, p: &LessonProgress) -> String {
    let mut parts = Vec::new();
    if p.done {
        parts.push("done".to_string());
    } else if let Some(page) = p.furthest_page {
        parts.push(format!(
            "page {}/{}",
            (page + 1).min(lesson.pages.len()),
            lesson.pages.len()
        ));
    }
    match lesson.challenges.len() {
        0 => {}
        n if p.all_passed(n) => parts.push("passed".to_string()),
        n if n > 1 && p.passed_count(n) > 0 => parts.push(format!("{} of {n} passed", p.passed_count(n))),
        _ => {}
    }
    if parts.is_empty() {
        "new".to_string()
    } else {
        parts.join(", ")
    }
}

fn list(course: &crate::lesson::course::Course, json: bool) -> Result<(), Failure> {
    let lessons = course.lessons()?;
    let progress = saved_progress();
    if json {
        let items: Vec<serde_json::Value> = lessons
            .iter()
            .map(|l| {
                let p = progress.for_lesson(l);
                serde_json::json!({
                    "id": l.id,
                    "title": l.title,
                    "summary": l.summary,
                    "order": l.order,
                    "env": l.setup.env,
                    "envs": envs_of(l),
                    "agent": l.challenge_setup().agent.as_ref().map(|a| a.kind.clone()),
                    "agents": agents_of(l),
                    "pages": l.pages.len(),
                    "challenge": !l.challenges.is_empty(),
                    "challenges": l.challenges.len(),
                    "progress": {
                        "furthest_page": p.furthest_page,
                        "done": p.done,
                        "challenge_passed": p.all_passed(l.challenges.len()),
                        "challenges": (0..l.challenges.len()).map(|i| {
                            let c = p.challenge(i);
                            serde_json::json!({
                                "passed": c.passed,
                                "best_score": c.best_score,
                                "hints_revealed": c.hints_revealed,
                            })
                        }).collect::<Vec<_>>(),
                    },
                })
            })
            .collect();
        println!("{}", serde_json::Value::Array(items));
        return Ok(());
    }
    // Columns as wide as their longest entry (in display columns, after escaping), so a
    // long id or title does not push the rest of its line out of line.
    let id_width = lessons
        .iter()
        .map(|l| width(&printable(&l.id)))
        .max()
        .unwrap_or(0)
        .max(16);
    let title_width = lessons
        .iter()
        .map(|l| width(&printable(&l.title)))
        .max()
        .unwrap_or(0);
    let indent = " ".repeat(id_width);
    for l in &lessons {
        let mark = progress_mark(l, &progress.for_lesson(l));
        println!(
            "{} {} {mark}",
            pad(&printable(&l.id), id_width),
            pad(&printable(&l.title), title_width)
        );
        let what = format!("{} · {}", envs_of(l).join(", "), agents_of(l).join(", "));
        for line in wrap(&what, 62) {
            println!("{indent} {}", printable(&line));
        }
        for line in wrap(&l.summary, 60) {
            println!("{indent} {}", printable(&line));
        }
        println!();
    }
    println!("Open one with `rltutor learn ID`.");
    Ok(())
}

/// Greedy word wrap.
fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        if !line.is_empty() && line.chars().count() + 1 + word.chars().count() > width {
            lines.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

fn check(path: Option<&Path>) -> Result<(), Failure> {
    let (count, problems) = match path {
        Some(path) => {
            let (lessons, problems) = lesson::check_path(path)?;
            let builtin = lesson::builtin();
            for l in lessons.iter().filter(|l| builtin.iter().any(|b| b.id == l.id)) {
                println!(
                    "note: lesson `{}` replaces the built-in lesson with that id (give it another id to keep both)",
                    printable(&l.id)
                );
            }
            (lessons.len(), problems)
        }
        None => check_builtin(),
    };
    if !problems.is_empty() {
        let mut files: Vec<&str> = problems.iter().map(|p| p.file.as_str()).collect();
        files.dedup();
        println!(
            "{count} lesson{} OK; the tutor skips {} until fixed and runs the others",
            if count == 1 { "" } else { "s" },
            printable(&files.join(", "))
        );
        return Err(LessonError::Invalid(problems).into());
    }
    if count == 0 {
        return Err(Failure::bad(format!(
            "no lesson files (*.toml) in `{}`",
            path.map_or_else(String::new, |p| p.display().to_string())
        )));
    }
    println!("{count} lesson{} OK", if count == 1 { "" } else { "s" });
    Ok(())
}

/// The built-in lessons, each checked in full, and their ids unique.
fn check_builtin() -> (usize, Vec<Problem>) {
    let mut problems = Vec::new();
    let mut ids: Vec<String> = Vec::new();
    for (name, text) in lesson::builtin_files() {
        match lesson::parse(name, text) {
            Ok(l) if ids.contains(&l.id) => problems.push(Problem {
                file: name.to_string(),
                line: None,
                field: lesson::FieldPath::root().key("id"),
                message: format!("the id `{}` is used twice", l.id),
            }),
            Ok(l) => ids.push(l.id),
            Err(mut found) => problems.append(&mut found),
        }
    }
    (ids.len(), problems)
}

/// Every lesson file in play, as (file name, text, lesson): the built-in ones, then those of
/// `lessons_dir`, a lesson there replacing the built-in one with its id.
fn lesson_sources(lessons_dir: Option<&Path>) -> Result<Vec<(String, String, Lesson)>, Failure> {
    let mut out: Vec<(String, String, Lesson)> = Vec::new();
    for (name, text) in lesson::builtin_files() {
        let lesson = lesson::parse(name, text).map_err(LessonError::Invalid)?;
        out.push((name.to_string(), text.to_string(), lesson));
    }
    if let Some(dir) = lessons_dir {
        let (_, problems) = lesson::check_path(dir)?;
        if !problems.is_empty() {
            return Err(LessonError::Invalid(problems).into());
        }
        for file in lesson::lesson_files(dir)? {
            let name = file.display().to_string();
            let text = std::fs::read_to_string(&file).map_err(|source| LessonError::Io {
                path: file.clone(),
                source,
            })?;
            let lesson = lesson::parse(&name, &text).map_err(LessonError::Invalid)?;
            out.retain(|(_, _, l)| l.id != lesson.id);
            out.push((name, text, lesson));
        }
    }
    out.sort_by(|a, b| a.2.order.cmp(&b.2.order).then_with(|| a.2.id.cmp(&b.2.id)));
    Ok(out)
}

/// Runs every claim (of one lesson, with `id`) and prints each that does not hold, then a
/// count per lesson and a summary line. Exit 1 when any claim fails.
fn verify(
    course: &crate::lesson::course::Course,
    id: Option<&str>,
    quick: bool,
    jobs: Option<usize>,
) -> Result<(), Failure> {
    let mut sources = lesson_sources(course.dir())?;
    let lessons: Vec<Lesson> = sources.iter().map(|(_, _, l)| l.clone()).collect();
    for wanted in id.iter().copied().chain(course.only.iter().map(String::as_str)) {
        lesson::find(&lessons, wanted)?;
    }
    // The course's `--only` (or $RLTUTOR_ONLY) holds here as everywhere else.
    if !course.only.is_empty() {
        sources.retain(|(_, _, l)| course.only.contains(&l.id));
    }
    let (mut tasks, mut ids) = (Vec::new(), Vec::new());
    // Per lesson: its id, claims run, claims that hold, slow claims skipped.
    let mut per_lesson: Vec<(String, usize, usize, usize)> = Vec::new();
    for (file, text, l) in sources.iter().filter(|(_, _, l)| id.is_none_or(|id| l.id == id)) {
        let locator = lesson::locate::Locator::new(text);
        per_lesson.push((l.id.clone(), 0, 0, 0));
        for (p, c, claim) in claims::of(l) {
            if quick && claim.slow {
                per_lesson.last_mut().expect("pushed above").3 += 1;
                continue;
            }
            let field = lesson::FieldPath::root()
                .key("page")
                .index(p)
                .key("claim")
                .index(c)
                .key("says");
            ids.push(l.id.clone());
            tasks.push(claims::Task {
                file: file.clone(),
                line: locator.line(&field),
                setup: l.setup_at(p),
                compare: l.pages[p].compare.as_ref(),
                claim,
            });
        }
    }
    let threads = jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let verdicts = claims::verify(&tasks, threads);
    for (lesson_id, verdict) in ids.iter().zip(&verdicts) {
        if !verdict.passed {
            println!("{verdict}");
        }
        if let Some(entry) = per_lesson.iter_mut().find(|(l, ..)| l == lesson_id) {
            entry.1 += 1;
            entry.2 += usize::from(verdict.passed);
        }
    }
    let skipped: usize = per_lesson.iter().map(|(.., s)| s).sum();
    let id_width = per_lesson
        .iter()
        .map(|(l, ..)| width(&printable(l)))
        .max()
        .unwrap_or(0)
        .max(16);
    for (lesson_id, n, ok, slow) in &per_lesson {
        let note = if *slow > 0 {
            format!(" ({slow} slow skipped)")
        } else {
            String::new()
        };
        println!(
            "{} {ok}/{n} claims hold{note}",
            pad(&printable(lesson_id), id_width)
        );
    }
    let failed = verdicts.iter().filter(|v| !v.passed).count();
    let skipped_note = if skipped > 0 {
        format!(
            " ({skipped} slow claim{} skipped: run without --quick)",
            if skipped == 1 { "" } else { "s" }
        )
    } else {
        String::new()
    };
    let summary = format!(
        "{} of {} claims hold{skipped_note}",
        verdicts.len() - failed,
        verdicts.len()
    );
    if failed > 0 {
        return Err(Failure::Failed(format!("{summary}; {failed} failed")));
    }
    println!("{summary}");
    Ok(())
}
