//! `rltutor class report FILES…|DIR [--csv FILE] [--verify]`: the students' exported
//! progress side by side — one row per file, one column per lesson challenge (passed, and
//! with `--verify` whether the pass reproduces; the best score; hints used) and per lesson
//! the furthest page — with a totals row. `--verify` re-runs every pass (see
//! [`super::verify`]) on all cores.

use super::compare::table::field;
use super::verify::{self, Check, Verdict};
use crate::cli::ClassReportArgs;
use crate::error::Failure;
use crate::lesson::course::Course;
use crate::lesson::progress::{LessonProgress, Progress};
use crate::lesson::{Lesson, lesson_files_with};
use crate::plain::{pad, printable, width};
use std::path::{Path, PathBuf};

/// One student's file, read (or why it could not be).
struct Student {
    name: String,
    progress: Result<Progress, String>,
    /// With `--verify`: what re-running each pass found.
    checks: Vec<Check>,
}

/// One column: a lesson's challenge.
struct Column<'a> {
    lesson: &'a Lesson,
    challenge: usize,
}

impl Column<'_> {
    fn title(&self) -> String {
        format!("{}#{}", self.lesson.id, self.challenge + 1)
    }
}

pub fn run(args: &ClassReportArgs, course: &Course) -> Result<(), Failure> {
    let lessons = course.lessons()?;
    let files = student_files(&args.files)?;
    let threads = verify::threads(args.threads);
    let total = files.len();
    let mut students = Vec::new();
    for (i, file) in files.iter().enumerate() {
        let name = file.display().to_string();
        let text =
            crate::files::read_text_limited(file, crate::files::MAX_TEXT_BYTES).map_err(|e| e.to_string());
        let progress = text
            .clone()
            .and_then(|t| Progress::from_json(&t).map_err(|e| e.to_string()));
        let checks = match (&text, &progress, args.verify) {
            (Ok(text), Ok(_), true) => {
                let show = |done, all| verify::show_progress_of(&name, i + 1, total, done, all);
                verify::checks_of(text, &lessons, threads, &show).unwrap_or_default()
            }
            _ => Vec::new(),
        };
        students.push(Student {
            name,
            progress,
            checks,
        });
    }
    let columns: Vec<Column> = lessons
        .iter()
        .flat_map(|lesson| (0..lesson.challenges.len()).map(move |challenge| Column { lesson, challenge }))
        .filter(|c| {
            students.iter().any(|s| {
                s.progress
                    .as_ref()
                    .is_ok_and(|p| p.lessons.contains_key(&c.lesson.id))
            })
        })
        .collect();
    print!("{}", table(&students, &columns, args.verify));
    if let Some(path) = &args.csv {
        crate::files::write_atomically(path, csv(&students, &columns, args.verify).as_bytes())
            .map_err(|e| Failure::bad(format!("cannot write `{}`: {e}", path.display())))?;
        println!("CSV written to {}", path.display());
    }
    Ok(())
}

/// The files given, a folder standing for its `*.json` files (sorted by name).
fn student_files(given: &[PathBuf]) -> Result<Vec<PathBuf>, Failure> {
    let mut files = Vec::new();
    for path in given {
        if path.is_dir() {
            let found = lesson_files_with(path, "json").map_err(|e| Failure::bad(e.to_string()))?;
            if found.is_empty() {
                return Err(Failure::bad(format!(
                    "no exported progress files (*.json) in `{}`",
                    path.display()
                )));
            }
            files.extend(found);
        } else if path.is_file() {
            files.push(path.clone());
        } else {
            return Err(Failure::bad(format!(
                "`{}` is neither a progress file nor a folder of them",
                path.display()
            )));
        }
    }
    Ok(files)
}

/// A student's progress in a lesson, as it counts for the lesson's version.
fn saved(s: &Student, lesson: &Lesson) -> Option<LessonProgress> {
    let p = s.progress.as_ref().ok()?;
    p.lessons.contains_key(&lesson.id).then(|| p.for_lesson(lesson))
}

/// What a pass's re-run found: "verified", "FAILED" or "unverified".
fn verdict(s: &Student, c: &Column) -> &'static str {
    match s
        .checks
        .iter()
        .find(|k| k.lesson == c.lesson.id && k.challenge == Some(c.challenge))
        .map(|k| &k.verdict)
    {
        Some(Verdict::Verified(_)) => "verified",
        Some(Verdict::Failed(_)) => "FAILED",
        _ => "unverified",
    }
}

/// One cell: `pass`/`-` (and the verdict), the best score, `h2` for hints, and on a
/// lesson's first challenge the furthest page `p3/6`.
fn cell(s: &Student, c: &Column, verified: bool) -> String {
    let Some(p) = saved(s, c.lesson) else {
        return "·".to_string();
    };
    let ch = p.challenge(c.challenge);
    let mut parts = vec![if ch.passed { "pass" } else { "-" }.to_string()];
    if ch.passed && verified {
        parts.push(verdict(s, c).to_string());
    }
    if let Some(best) = ch.best_score {
        parts.push(crate::plain::format_number(best));
    }
    if ch.hints_revealed > 0 {
        parts.push(format!("h{}", ch.hints_revealed));
    }
    if c.challenge == 0
        && let Some(page) = p.furthest_page
    {
        parts.push(format!("p{}/{}", page + 1, c.lesson.pages.len()));
    }
    parts.join(" ")
}

/// The table: a header, one row per student, the totals; columns as wide as their widest.
fn table(students: &[Student], columns: &[Column], verified: bool) -> String {
    let mut rows: Vec<Vec<String>> = vec![
        std::iter::once("student".to_string())
            .chain(columns.iter().map(Column::title))
            .chain(["passed".to_string()])
            .collect(),
    ];
    for s in students {
        let mut row = vec![student_name(&s.name)];
        match &s.progress {
            Ok(_) => {
                row.extend(columns.iter().map(|c| cell(s, c, verified)));
                row.push(passed_count(s, columns, verified));
            }
            Err(why) => row.push(format!("unreadable: {why}")),
        }
        rows.push(row);
    }
    let mut totals = vec!["total".to_string()];
    for c in columns {
        let passed = students.iter().filter(|s| passed(s, c, verified)).count();
        totals.push(format!("{passed}/{}", students.len()));
    }
    rows.push(totals);
    let widths: Vec<usize> = (0..rows[0].len())
        .map(|i| {
            rows.iter()
                .filter(|r| r.len() > 1)
                .filter_map(|r| r.get(i))
                .map(|t| width(&printable(t)))
                .max()
                .unwrap_or(0)
        })
        .collect();
    let mut out = String::new();
    for row in &rows {
        let line: Vec<String> = row
            .iter()
            .enumerate()
            .map(|(i, t)| pad(&printable(t), widths.get(i).copied().unwrap_or(0)))
            .collect();
        out.push_str(line.join("  ").trim_end());
        out.push('\n');
    }
    let note = if verified {
        "pass = passed; verified/FAILED/unverified = what re-running it found; "
    } else {
        "pass = passed (add --verify to re-run each pass); "
    };
    out.push_str(&format!(
        "{note}a number is the best score, hN the hints shown, pN/M the furthest page; · not opened\n"
    ));
    out
}

/// A passed challenge, and with `--verify` only a verified one.
fn passed(s: &Student, c: &Column, verified: bool) -> bool {
    saved(s, c.lesson).is_some_and(|p| p.challenge(c.challenge).passed)
        && (!verified || verdict(s, c) == "verified")
}

fn passed_count(s: &Student, columns: &[Column], verified: bool) -> String {
    let n = columns.iter().filter(|c| passed(s, c, verified)).count();
    format!("{n}/{}", columns.len())
}

/// The file's name without its folder and `.json`.
fn student_name(path: &str) -> String {
    let p = Path::new(path);
    p.file_stem()
        .map_or_else(|| path.to_string(), |s| s.to_string_lossy().into_owned())
}

/// `--csv`: a row per student; per challenge its passed, verified, best and hints, per
/// lesson its furthest page (1-based); empty where there is nothing.
fn csv(students: &[Student], columns: &[Column], verified: bool) -> String {
    let mut header = vec!["student".to_string(), "file".to_string()];
    for c in columns {
        let t = c.title();
        if c.challenge == 0 {
            header.push(format!("{} furthest_page", c.lesson.id));
        }
        header.extend(["passed", "verified", "best_score", "hints"].map(|f| format!("{t} {f}")));
    }
    header.push("error".to_string());
    let mut out = header.iter().map(|h| field(h)).collect::<Vec<_>>().join(",") + "\n";
    for s in students {
        let mut row = vec![student_name(&s.name), s.name.clone()];
        for c in columns {
            let p = saved(s, c.lesson);
            let ch = p.as_ref().map(|p| p.challenge(c.challenge)).unwrap_or_default();
            if c.challenge == 0 {
                row.push(
                    p.as_ref()
                        .and_then(|p| p.furthest_page)
                        .map_or_else(String::new, |n| (n + 1).to_string()),
                );
            }
            row.push(ch.passed.to_string());
            row.push(if verified && ch.passed {
                verdict(s, c).to_string()
            } else {
                String::new()
            });
            row.push(ch.best_score.map_or_else(String::new, |b| b.to_string()));
            row.push(ch.hints_revealed.to_string());
        }
        row.push(s.progress.as_ref().err().cloned().unwrap_or_default());
        out.push_str(&row.iter().map(|f| field(f)).collect::<Vec<_>>().join(","));
        out.push('\n');
    }
    out
}
