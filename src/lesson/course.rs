//! Which lessons a run shows: the built-in ones plus a teacher's folder (`--lessons-dir`
//! or `RLTUTOR_LESSONS_DIR`), narrowed to a course's ids (`--only` or `RLTUTOR_ONLY`).
//! A broken file in the folder is skipped with a notice naming it and its first problem;
//! the rest of the course still runs (`rltutor lessons check` lists every problem).

use super::builtin::builtin;
use super::load::{check_path, find, sort};
use super::model::Lesson;
use super::problem::{LessonError, Problem};
use std::path::{Path, PathBuf};

/// The environment variable naming the teacher's lessons folder.
pub const LESSONS_DIR_VAR: &str = "RLTUTOR_LESSONS_DIR";
/// The environment variable listing the course's lesson ids (comma-separated).
pub const ONLY_VAR: &str = "RLTUTOR_ONLY";

/// Where the lessons come from and which are shown.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Course {
    pub dir: Option<PathBuf>,
    /// The ids to show (empty: all).
    pub only: Vec<String>,
}

/// The lessons loaded, and a notice per lesson file skipped for its problems.
#[derive(Clone, Debug)]
pub struct Loaded {
    pub lessons: Vec<Lesson>,
    pub skipped: Vec<String>,
}

impl Course {
    /// From the command line's flags, each falling back on its environment variable
    /// (an empty variable counts as unset).
    pub fn from_flags(dir: Option<PathBuf>, only: Option<&str>) -> Self {
        let var = |name| std::env::var(name).ok().filter(|v: &String| !v.trim().is_empty());
        let only = only
            .map(str::to_string)
            .or_else(|| var(ONLY_VAR))
            .unwrap_or_default();
        Self {
            dir: dir.or_else(|| var(LESSONS_DIR_VAR).map(PathBuf::from)),
            only: only
                .split(',')
                .map(|id| id.trim().to_string())
                .filter(|id| !id.is_empty())
                .collect(),
        }
    }

    pub fn dir(&self) -> Option<&Path> {
        self.dir.as_deref()
    }

    /// The built-in lessons plus the folder's (the same id replaces a built-in one), sorted
    /// by `order`, then id; broken files skipped; only the course's ids if it names some
    /// (an id that is not a lesson is refused, naming the lessons).
    pub fn load(&self) -> Result<Loaded, LessonError> {
        let mut lessons = builtin();
        let mut skipped = Vec::new();
        if let Some(dir) = self.dir() {
            let (extra, problems) = check_path(dir)?;
            skipped = skipped_notices(&problems);
            for lesson in extra {
                lessons.retain(|l| l.id != lesson.id);
                lessons.push(lesson);
            }
        }
        sort(&mut lessons);
        if !self.only.is_empty() {
            for id in &self.only {
                find(&lessons, id)?;
            }
            lessons.retain(|l| self.only.contains(&l.id));
        }
        Ok(Loaded { lessons, skipped })
    }

    /// [`Course::load`] for a headless command: the skipped files' notices go to stderr.
    pub fn lessons(&self) -> Result<Vec<Lesson>, LessonError> {
        let loaded = self.load()?;
        for notice in &loaded.skipped {
            eprintln!("rltutor: {}", crate::plain::printable(notice));
        }
        Ok(loaded.lessons)
    }
}

/// The built-in lessons plus those of `extra_dir`, broken files skipped with a notice on
/// stderr (see [`Course`], which also narrows to a course's ids).
pub fn load_all(extra_dir: Option<&Path>) -> Result<Vec<Lesson>, LessonError> {
    Course {
        dir: extra_dir.map(Path::to_path_buf),
        only: Vec::new(),
    }
    .lessons()
}

/// One line per file with problems: "skipped FILE (2 problems; the first: ...)".
fn skipped_notices(problems: &[Problem]) -> Vec<String> {
    let mut files: Vec<&str> = Vec::new();
    for p in problems {
        if !files.contains(&p.file.as_str()) {
            files.push(&p.file);
        }
    }
    files
        .into_iter()
        .map(|file| {
            let of_file: Vec<&Problem> = problems.iter().filter(|p| p.file == file).collect();
            let n = of_file.len();
            format!(
                "skipped the lesson file {file} ({n} problem{}; the first: {}); the other lessons load — run `rltutor lessons check` to see them all",
                if n == 1 { "" } else { "s" },
                of_file[0]
            )
        })
        .collect()
}
