//! Saved progress: per lesson the furthest page seen, whether it is done, whether its
//! challenge is passed (with the best score and the hints revealed).
//!
//! It lives in `$XDG_DATA_HOME/rltutor/progress.json` (the platform's data folder
//! elsewhere) as versioned JSON. Every save writes a temporary file in the same folder and
//! renames it over the old one, so a crash mid-write leaves the old file whole. A file that
//! cannot be read is never deleted: it is moved aside to `progress.json.damaged-<unix time>`
//! and the tutor starts fresh, saying where the old file went.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::io;
use std::path::{Path, PathBuf};
use std::time::{SystemTime, UNIX_EPOCH};

/// The format version this build writes and reads.
pub const PROGRESS_VERSION: u32 = 1;

/// Why a progress file was refused.
#[derive(Debug, thiserror::Error)]
pub enum ProgressFileError {
    #[error("not UTF-8 text")]
    NotUtf8,
    #[error("not valid JSON ({0})")]
    NotJson(serde_json::Error),
    #[error("format version {0}, but this rltutor reads version {PROGRESS_VERSION}")]
    OtherVersion(u64),
    #[error("no `version` number: not an rltutor progress file")]
    NoVersion,
    #[error("not an rltutor progress file ({0})")]
    NotProgress(serde_json::Error),
    #[error("lesson `{0}` has a best score that is not a number")]
    ScoreNotANumber(String),
}

/// One lesson's progress.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LessonProgress {
    /// The furthest page seen (0-based), `None` before the lesson was opened.
    #[serde(default)]
    pub furthest_page: Option<usize>,
    #[serde(default)]
    pub done: bool,
    #[serde(default)]
    pub challenge_passed: bool,
    /// The best graded score of the challenge (its metric's value), passed or not.
    #[serde(default)]
    pub best_score: Option<f64>,
    /// How many of the challenge's hints have been shown.
    #[serde(default)]
    pub hints_revealed: usize,
}

/// Everything saved, keyed by lesson id.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Progress {
    pub version: u32,
    #[serde(default)]
    pub lessons: BTreeMap<String, LessonProgress>,
}

impl Default for Progress {
    fn default() -> Self {
        Self {
            version: PROGRESS_VERSION,
            lessons: BTreeMap::new(),
        }
    }
}

impl Progress {
    /// A lesson's progress (all unset for a lesson never opened).
    pub fn get(&self, id: &str) -> LessonProgress {
        self.lessons.get(id).copied().unwrap_or_default()
    }

    fn entry(&mut self, id: &str) -> &mut LessonProgress {
        self.lessons.entry(id.to_string()).or_default()
    }

    /// Records that page `page` (0-based) was shown; the furthest page only grows.
    pub fn mark_page_seen(&mut self, id: &str, page: usize) {
        let e = self.entry(id);
        e.furthest_page = Some(e.furthest_page.map_or(page, |p| p.max(page)));
    }

    pub fn mark_done(&mut self, id: &str) {
        self.entry(id).done = true;
    }

    /// Records a passing grade; the best score only improves.
    pub fn mark_challenge_passed(&mut self, id: &str, score: f64) {
        self.record_score(id, score);
        self.entry(id).challenge_passed = true;
    }

    /// Records a graded attempt (passed or not); the best score only improves.
    pub fn record_score(&mut self, id: &str, score: f64) {
        if score.is_finite() {
            let e = self.entry(id);
            e.best_score = Some(e.best_score.map_or(score, |b| b.max(score)));
        }
    }

    /// Records that `count` hints are showing; the count only grows.
    pub fn reveal_hints(&mut self, id: &str, count: usize) {
        let e = self.entry(id);
        e.hints_revealed = e.hints_revealed.max(count);
    }

    /// Forgets one lesson's progress, or everything with `None`. Returns whether anything
    /// was there to forget.
    pub fn reset(&mut self, id: Option<&str>) -> bool {
        match id {
            Some(id) => self.lessons.remove(id).is_some(),
            None => {
                let had = !self.lessons.is_empty();
                self.lessons.clear();
                had
            }
        }
    }

    /// Reads progress JSON, refusing anything malformed or from another format version.
    pub fn from_json(text: &str) -> Result<Self, ProgressFileError> {
        let value: serde_json::Value = serde_json::from_str(text).map_err(ProgressFileError::NotJson)?;
        match value.get("version").and_then(serde_json::Value::as_u64) {
            Some(v) if v == u64::from(PROGRESS_VERSION) => {}
            Some(v) => return Err(ProgressFileError::OtherVersion(v)),
            None => return Err(ProgressFileError::NoVersion),
        }
        let progress: Progress = serde_json::from_value(value).map_err(ProgressFileError::NotProgress)?;
        if let Some((id, _)) = progress
            .lessons
            .iter()
            .find(|(_, p)| p.best_score.is_some_and(|s| !s.is_finite()))
        {
            return Err(ProgressFileError::ScoreNotANumber(id.clone()));
        }
        Ok(progress)
    }

    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("progress serializes") + "\n"
    }
}

/// Where progress is saved.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ProgressStore {
    path: PathBuf,
}

/// The default progress file: `$XDG_DATA_HOME/rltutor/progress.json` on Linux.
pub fn default_path() -> io::Result<PathBuf> {
    directories::ProjectDirs::from("", "", "rltutor")
        .map(|dirs| dirs.data_dir().join("progress.json"))
        .ok_or_else(|| {
            io::Error::new(
                io::ErrorKind::NotFound,
                "no home folder found, so there is nowhere to save progress (set HOME or XDG_DATA_HOME)",
            )
        })
}

impl ProgressStore {
    /// The store at the default path, with its progress loaded and, if the file was
    /// damaged, a notice saying where it was moved.
    pub fn open_default() -> io::Result<(ProgressStore, Progress, Option<String>)> {
        let store = ProgressStore::at(default_path()?);
        let (progress, notice) = store.load()?;
        Ok((store, progress, notice))
    }

    /// A store at any path (tests, `progress export`).
    pub fn at(path: impl Into<PathBuf>) -> Self {
        Self { path: path.into() }
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Loads the saved progress: fresh if there is no file; fresh plus a notice if the file
    /// is damaged, after moving it aside (it is never deleted).
    pub fn load(&self) -> io::Result<(Progress, Option<String>)> {
        let bytes = match std::fs::read(&self.path) {
            Ok(bytes) => bytes,
            Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok((Progress::default(), None)),
            Err(e) => return Err(e),
        };
        let parsed = String::from_utf8(bytes)
            .map_err(|_| ProgressFileError::NotUtf8)
            .and_then(|text| Progress::from_json(&text));
        match parsed {
            Ok(progress) => Ok((progress, None)),
            Err(why) => {
                let aside = self.move_aside()?;
                let notice = format!(
                    "your saved progress in {} could not be read ({why}); it was moved to {} and the tutor starts fresh",
                    self.path.display(),
                    aside.display()
                );
                Ok((Progress::default(), Some(notice)))
            }
        }
    }

    /// Renames the file to `progress.json.damaged-<unix time>` (with `-2`, `-3`, ... if that
    /// name is taken) and returns the new path.
    fn move_aside(&self) -> io::Result<PathBuf> {
        let secs = SystemTime::now()
            .duration_since(UNIX_EPOCH)
            .map_or(0, |d| d.as_secs());
        let name = self
            .path
            .file_name()
            .map_or_else(|| "progress.json".into(), |n| n.to_string_lossy().into_owned());
        let mut aside = self.path.with_file_name(format!("{name}.damaged-{secs}"));
        let mut n = 2;
        while aside.exists() {
            aside = self.path.with_file_name(format!("{name}.damaged-{secs}-{n}"));
            n += 1;
        }
        std::fs::rename(&self.path, &aside)?;
        Ok(aside)
    }

    /// Saves atomically (see [`crate::files::write_atomically`]), making the folder first.
    pub fn save(&self, progress: &Progress) -> io::Result<()> {
        if let Some(dir) = self.path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir)?;
        }
        crate::files::write_atomically(&self.path, progress.to_json().as_bytes())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn marks_only_move_forward() {
        let mut p = Progress::default();
        p.mark_page_seen("taxi", 3);
        p.mark_page_seen("taxi", 1);
        p.mark_challenge_passed("taxi", 7.8);
        p.record_score("taxi", 7.1);
        p.reveal_hints("taxi", 2);
        p.reveal_hints("taxi", 1);
        let t = p.get("taxi");
        assert_eq!(t.furthest_page, Some(3));
        assert_eq!(t.best_score, Some(7.8));
        assert_eq!(t.hints_revealed, 2);
        assert!(t.challenge_passed && !t.done);
        assert_eq!(p.get("mdp"), LessonProgress::default());
    }

    #[test]
    fn save_then_load_round_trips_and_leaves_no_temp_files() {
        let temp = tempfile::tempdir().unwrap();
        let dir = temp.path();
        let store = ProgressStore::at(dir.join("sub").join("progress.json"));
        let mut p = Progress::default();
        p.mark_page_seen("mdp", 2);
        p.mark_done("mdp");
        store.save(&p).unwrap();
        p.mark_page_seen("bellman", 0);
        store.save(&p).unwrap();
        let (loaded, notice) = store.load().unwrap();
        assert_eq!(loaded, p);
        assert_eq!(notice, None);
        let names: Vec<String> = std::fs::read_dir(dir.join("sub"))
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names, vec!["progress.json".to_string()]);
    }

    #[test]
    fn a_damaged_file_is_moved_aside_not_deleted() {
        let temp = tempfile::tempdir().unwrap();
        let dir = temp.path();
        let path = dir.join("progress.json");
        std::fs::write(&path, "{\"version\": 1, \"lessons\": {\"taxi\": ").unwrap();
        let (progress, notice) = ProgressStore::at(&path).load().unwrap();
        assert_eq!(progress, Progress::default());
        let notice = notice.expect("a notice");
        assert!(
            notice.contains("moved to") && notice.contains("progress.json.damaged-"),
            "{notice}"
        );
        assert!(!path.exists());
        let aside: Vec<_> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        assert_eq!(aside.len(), 1);
        assert_eq!(
            std::fs::read_to_string(&aside[0]).unwrap(),
            "{\"version\": 1, \"lessons\": {\"taxi\": "
        );
    }

    #[test]
    fn other_versions_and_strangers_are_refused() {
        assert!(
            Progress::from_json("{\"version\": 2, \"lessons\": {}}")
                .unwrap_err()
                .to_string()
                .contains("version 2")
        );
        assert!(Progress::from_json("{\"lessons\": {}}").is_err());
        assert!(Progress::from_json("{\"version\": 1, \"lesons\": {}}").is_err());
        assert!(Progress::from_json("[1, 2]").is_err());
        assert!(Progress::from_json("{\"version\": 1}").is_ok());
    }
}
