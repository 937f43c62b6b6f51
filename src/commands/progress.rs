//! `rltutor progress` shows the saved progress; `progress reset [ID]`, `progress export FILE`
//! and `progress import FILE` change or copy it.

use super::lessons::progress_mark;
use crate::cli::{ProgressArgs, ProgressCommand};
use crate::error::Failure;
use crate::lesson::progress::{Progress, ProgressStore};
use crate::lesson::{self, Lesson};
use crate::plain::{pad, printable, width};
use std::io::{BufRead, IsTerminal, Write};
use std::path::Path;

pub fn run(args: &ProgressArgs, course: &crate::lesson::course::Course) -> Result<(), Failure> {
    // Verifying reads only the files given: the saved progress is not opened.
    if let Some(ProgressCommand::Verify { files, threads }) = &args.command {
        let lessons = course.lessons()?;
        return super::verify::verify_files(files, &lessons, super::verify::threads(*threads));
    }
    let (store, loaded) = ProgressStore::open_default()
        .map_err(|e| Failure::bad(format!("cannot open the saved progress: {e}")))?;
    let progress = loaded.progress;
    if let Some(notice) = loaded.notice {
        eprintln!("rltutor: {}", printable(&notice));
    }
    match &args.command {
        None => {
            show(&store, &progress, &course.lessons()?);
            Ok(())
        }
        Some(ProgressCommand::Reset { lesson, yes }) => {
            let lessons = course.lessons()?;
            reset(&store, progress, &lessons, lesson.as_deref(), *yes)
        }
        Some(ProgressCommand::Export { file }) => {
            crate::files::write_atomically(file, progress.to_json().as_bytes())
                .map_err(|e| Failure::bad(format!("cannot write `{}`: {e}", file.display())))?;
            println!("Progress written to {}", file.display());
            Ok(())
        }
        Some(ProgressCommand::Import { file, yes, merge }) => import(&store, &progress, file, *yes, *merge),
        Some(ProgressCommand::Verify { .. }) => Ok(()),
    }
}

fn show(store: &ProgressStore, progress: &Progress, lessons: &[Lesson]) {
    println!("Progress saved in {}", store.path().display());
    let unloaded = progress
        .lessons
        .keys()
        .filter(|id| !lessons.iter().any(|l| &&l.id == id));
    let id_width = lessons
        .iter()
        .map(|l| &l.id)
        .chain(unloaded)
        .map(|id| width(&printable(id)))
        .max()
        .unwrap_or(0)
        .max(16);
    let marks: Vec<String> = lessons
        .iter()
        .map(|l| progress_mark(l, &progress.for_lesson(l)))
        .collect();
    let mark_width = marks.iter().map(|m| width(m)).max().unwrap_or(0);
    for (l, mark) in lessons.iter().zip(&marks) {
        let p = progress.for_lesson(l);
        let mut line = format!("{} {}", pad(&printable(&l.id), id_width), pad(mark, mark_width));
        let several = l.challenges.len() > 1;
        for (i, challenge) in l.challenges.iter().enumerate() {
            let c = p.challenge(i);
            // Several challenges: one indented line each, so each record is read on its own.
            if several {
                println!("{}", printable(line.trim_end()));
                line = format!(
                    "  challenge {}: {}",
                    i + 1,
                    if c.passed { "passed" } else { "not passed" }
                );
            }
            if let Some(best) = c.best_score {
                line.push_str(&format!(" best {best}"));
            }
            if c.hints_revealed > 0 {
                line.push_str(&format!(" hints {}/{}", c.hints_revealed, challenge.hints.len()));
            }
        }
        println!("{}", printable(line.trim_end()));
    }
    for id in progress.lessons.keys() {
        if !lessons.iter().any(|l| &l.id == id) {
            println!("{} (no such lesson loaded; kept)", pad(&printable(id), id_width));
        }
    }
}

fn reset(
    store: &ProgressStore,
    mut progress: Progress,
    lessons: &[Lesson],
    id: Option<&str>,
    yes: bool,
) -> Result<(), Failure> {
    if let Some(id) = id
        && !progress.lessons.contains_key(id)
    {
        // An id with nothing saved is fine if the lesson exists; a typo is not.
        lesson::find(lessons, id)?;
    }
    let what = match id {
        Some(id) => format!("the progress of lesson `{id}`"),
        None => "all saved progress".to_string(),
    };
    if !yes && !confirmed(&format!("Forget {what}?"), &format!("forget {what}"), "reset")? {
        println!("Nothing reset.");
        return Ok(());
    }
    progress.reset(id);
    store
        .replace(&progress)
        .map_err(|e| Failure::bad(format!("cannot save `{}`: {e}", store.path().display())))?;
    println!("Forgot {what}.");
    Ok(())
}

/// Asks `question [y/N]` on a terminal; refuses (naming `--yes`) when stdin is not one.
fn confirmed(question: &str, doing: &str, command: &str) -> Result<bool, Failure> {
    if !std::io::stdin().is_terminal() {
        return Err(Failure::bad(format!(
            "refusing to {doing} without confirmation: stdin is not a terminal; add --yes to {command} anyway"
        )));
    }
    eprint!("{question} [y/N] ");
    let _ = std::io::stderr().flush();
    let mut answer = String::new();
    std::io::stdin()
        .lock()
        .read_line(&mut answer)
        .map_err(|e| Failure::bad(format!("cannot read the answer: {e}")))?;
    Ok(matches!(answer.trim().to_ascii_lowercase().as_str(), "y" | "yes"))
}

/// Replaces the saved progress with a file's, after confirmation when something is saved
/// (or `--yes`); with `merge`, adds the file's to it (nothing is lost, so nothing is asked).
/// Either way the file before is kept aside as `progress.json.replaced-<time>`.
fn import(
    store: &ProgressStore,
    saved: &Progress,
    file: &Path,
    yes: bool,
    merge: bool,
) -> Result<(), Failure> {
    let text = crate::files::read_text_limited(file, crate::files::MAX_TEXT_BYTES)
        .map_err(|e| Failure::bad(format!("cannot read `{}`: {e}", file.display())))?;
    let imported = Progress::from_json(&text).map_err(|why| {
        Failure::bad(format!(
            "refusing to import `{}`: {why}; your saved progress is unchanged (import files written by `rltutor progress export`)",
            file.display()
        ))
    })?;
    let count = |p: &Progress| {
        let n = p.lessons.len();
        format!("{n} lesson{}", if n == 1 { "" } else { "s" })
    };
    if !saved.lessons.is_empty()
        && !merge
        && !yes
        && !confirmed(
            &format!(
                "Replace the saved progress of {} with the {} in {}?",
                count(saved),
                count(&imported),
                file.display()
            ),
            "replace the saved progress",
            "import",
        )?
    {
        println!("Nothing imported.");
        return Ok(());
    }
    let cannot_save =
        |e: std::io::Error| Failure::bad(format!("cannot save `{}`: {e}", store.path().display()));
    // Nothing saved, nothing to keep.
    let kept = if saved.lessons.is_empty() {
        None
    } else {
        store.keep_replaced().map_err(cannot_save)?
    };
    let result = if merge {
        crate::lesson::progress::merged(saved.clone(), &imported)
    } else {
        imported.clone()
    };
    store.replace(&result).map_err(cannot_save)?;
    println!(
        "{} the progress of {} from {}{}.",
        if merge { "Merged" } else { "Imported" },
        count(&imported),
        file.display(),
        if merge {
            format!(" into the saved progress ({} in all)", count(&result))
        } else {
            String::new()
        }
    );
    if let Some(kept) = kept {
        println!("The progress it replaces is kept in {}.", kept.display());
    }
    Ok(())
}
