//! Saved progress: per lesson the furthest page seen, whether it is done, and for each of
//! its challenges whether it is passed, the best score and the hints revealed.
//!
//! It lives in `$XDG_DATA_HOME/rltutor/progress.json` (the platform's data folder
//! elsewhere) as versioned JSON. Every save writes a temporary file in the same folder and
//! renames it over the old one, so a crash mid-write leaves the old file whole. A file that
//! cannot be read is never deleted: it is moved aside to `progress.json.damaged-<unix time>`
//! and the tutor starts fresh, saying where the old file went. Version 1 files (one
//! challenge record per lesson, from before lessons had several) are read and migrated:
//! their record becomes the lesson's challenge 1. Version 2 files (no pass records, no
//! lesson versions) are read as they are; their passes cannot be re-checked
//! (`progress verify` says "unverifiable (old format)").
//!
//! A lesson with a `version` keeps its progress per version: passes recorded for another
//! version (or none) count as not passed (see [`LessonProgress::for_version`]).

use super::passes::PassRecord;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

mod store;
pub use store::{FileStamp, Loaded, MAX_PROGRESS_BYTES, ProgressStore, Saved, default_path};

/// The format version this build writes.
pub const PROGRESS_VERSION: u32 = 3;

/// The format version before pass records, read as it is.
const PROGRESS_VERSION_NO_RECORDS: u64 = 2;

/// The older version this build still reads (and migrates).
const PROGRESS_VERSION_ONE_CHALLENGE: u64 = 1;

/// Why a progress file was refused.
#[derive(Debug, thiserror::Error)]
pub enum ProgressFileError {
    /// Too large or not UTF-8 (the size-limited reader's reason).
    #[error("{0}")]
    Unreadable(String),
    #[error("not valid JSON ({0})")]
    NotJson(serde_json::Error),
    #[error("format version {0}, but this rltutor reads versions 1 to {PROGRESS_VERSION}")]
    OtherVersion(u64),
    #[error("`version` is {0}, but it is a whole number (this rltutor writes {PROGRESS_VERSION})")]
    VersionNotWhole(String),
    #[error("no `version` number: not an rltutor progress file")]
    NoVersion,
    #[error("not an rltutor progress file ({0})")]
    NotProgress(serde_json::Error),
    #[error("lesson `{0}` has a best score that is not a number")]
    ScoreNotANumber(String),
}

/// One challenge's progress.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChallengeProgress {
    #[serde(default)]
    pub passed: bool,
    /// The best graded score (its metric's value), passed or not.
    #[serde(default)]
    pub best_score: Option<f64>,
    /// How many of its hints have been shown.
    #[serde(default)]
    pub hints_revealed: usize,
}

/// One lesson's progress.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LessonProgress {
    /// The furthest page seen (0-based), `None` before the lesson was opened.
    #[serde(default)]
    pub furthest_page: Option<usize>,
    #[serde(default)]
    pub done: bool,
    /// Challenge `i` (0-based, in the lesson's order) at index `i`; missing ones are unset.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub challenges: Vec<ChallengeProgress>,
    /// The lesson `version` the challenges were passed in (`None`: an unversioned lesson).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub version: Option<String>,
    /// What each pass recorded, for `progress verify` (one per challenge passed).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub passes: Vec<PassRecord>,
}

impl LessonProgress {
    /// Challenge `index`'s progress (all unset if never tried).
    pub fn challenge(&self, index: usize) -> ChallengeProgress {
        self.challenges.get(index).copied().unwrap_or_default()
    }

    /// How many of the first `n` challenges are passed.
    pub fn passed_count(&self, n: usize) -> usize {
        self.challenges.iter().take(n).filter(|c| c.passed).count()
    }

    /// Whether a lesson with `n` challenges has them all passed (false for none).
    pub fn all_passed(&self, n: usize) -> bool {
        n > 0 && self.passed_count(n) == n
    }

    /// This progress as it counts for a lesson of `version`: passes made in another
    /// version (a versioned lesson's progress from before it had one included) are asked
    /// again, so passed flags, best scores and records go; pages and hints stay.
    pub fn for_version(&self, version: Option<&str>) -> LessonProgress {
        if self.version.as_deref() == version {
            return self.clone();
        }
        LessonProgress {
            furthest_page: self.furthest_page,
            done: self.done,
            challenges: self
                .challenges
                .iter()
                .map(|c| ChallengeProgress {
                    hints_revealed: c.hints_revealed,
                    ..ChallengeProgress::default()
                })
                .collect(),
            version: version.map(str::to_string),
            passes: Vec::new(),
        }
    }

    fn challenge_mut(&mut self, index: usize) -> &mut ChallengeProgress {
        if self.challenges.len() <= index {
            self.challenges.resize(index + 1, ChallengeProgress::default());
        }
        &mut self.challenges[index]
    }
}

/// A version 1 lesson record: one challenge, its fields beside the page marks.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LessonProgressV1 {
    #[serde(default)]
    furthest_page: Option<usize>,
    #[serde(default)]
    done: bool,
    #[serde(default)]
    challenge_passed: bool,
    #[serde(default)]
    best_score: Option<f64>,
    #[serde(default)]
    hints_revealed: usize,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ProgressV1 {
    #[serde(rename = "version")]
    _version: u32,
    #[serde(default)]
    lessons: BTreeMap<String, LessonProgressV1>,
}

impl From<LessonProgressV1> for LessonProgress {
    /// The one challenge record becomes challenge 1's (nothing recorded: no record).
    fn from(old: LessonProgressV1) -> Self {
        let first = ChallengeProgress {
            passed: old.challenge_passed,
            best_score: old.best_score,
            hints_revealed: old.hints_revealed,
        };
        Self {
            furthest_page: old.furthest_page,
            done: old.done,
            version: None,
            passes: Vec::new(),
            challenges: if first == ChallengeProgress::default() {
                Vec::new()
            } else {
                vec![first]
            },
        }
    }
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
        self.lessons.get(id).cloned().unwrap_or_default()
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

    /// Records a passing grade of challenge `index`; the best score only improves.
    pub fn mark_challenge_passed(&mut self, id: &str, index: usize, score: f64) {
        self.record_score(id, index, score);
        self.entry(id).challenge_mut(index).passed = true;
    }

    /// The progress of `lesson` as it counts for its version (see [`LessonProgress::for_version`]).
    pub fn for_lesson(&self, lesson: &super::Lesson) -> LessonProgress {
        self.get(&lesson.id).for_version(lesson.version.as_deref())
    }

    /// Records a pass with what it recorded; a pass in another lesson version than the one
    /// saved starts that version's record afresh.
    pub fn record_pass(&mut self, id: &str, record: PassRecord, score: f64) {
        let e = self.entry(id);
        if e.version != record.lesson_version {
            *e = e.for_version(record.lesson_version.as_deref());
        }
        let index = record.challenge;
        e.passes.retain(|r| r.challenge != index);
        e.passes.push(record);
        self.mark_challenge_passed(id, index, score);
    }

    /// Records a graded attempt (passed or not); the best score only improves.
    pub fn record_score(&mut self, id: &str, index: usize, score: f64) {
        if score.is_finite() {
            let c = self.entry(id).challenge_mut(index);
            c.best_score = Some(c.best_score.map_or(score, |b| b.max(score)));
        }
    }

    /// Records that `count` hints of challenge `index` are showing; the count only grows.
    pub fn reveal_hints(&mut self, id: &str, index: usize, count: usize) {
        let c = self.entry(id).challenge_mut(index);
        c.hints_revealed = c.hints_revealed.max(count);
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

    /// Reads progress JSON, refusing anything malformed or from an unknown format version;
    /// a version 1 file is migrated (see the module's notes).
    pub fn from_json(text: &str) -> Result<Self, ProgressFileError> {
        let value: serde_json::Value = serde_json::from_str(text).map_err(ProgressFileError::NotJson)?;
        let progress = match value.get("version") {
            Some(v)
                if v.as_u64() == Some(u64::from(PROGRESS_VERSION))
                    || v.as_u64() == Some(PROGRESS_VERSION_NO_RECORDS) =>
            {
                serde_json::from_value::<Progress>(value).map_err(ProgressFileError::NotProgress)?
            }
            Some(v) if v.as_u64() == Some(PROGRESS_VERSION_ONE_CHALLENGE) => {
                let old: ProgressV1 =
                    serde_json::from_value(value).map_err(ProgressFileError::NotProgress)?;
                Progress {
                    version: PROGRESS_VERSION,
                    lessons: old.lessons.into_iter().map(|(id, p)| (id, p.into())).collect(),
                }
            }
            Some(v) => match v.as_u64() {
                Some(other) => return Err(ProgressFileError::OtherVersion(other)),
                None => return Err(ProgressFileError::VersionNotWhole(v.to_string())),
            },
            None => return Err(ProgressFileError::NoVersion),
        };
        if let Some((id, _)) = progress.lessons.iter().find(|(_, p)| {
            p.challenges
                .iter()
                .any(|c| c.best_score.is_some_and(|s| !s.is_finite()))
        }) {
            return Err(ProgressFileError::ScoreNotANumber(id.clone()));
        }
        Ok(progress)
    }

    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("progress serializes") + "\n"
    }
}

/// Two records of the same lessons as one: every mark keeps its furthest value (pages seen,
/// done, and per challenge passed, the best score, the hints shown), so nothing either side
/// recorded is lost. The patterns name every field, so a new field does not compile until
/// it is merged here.
pub fn merged(mut on_disk: Progress, ours: &Progress) -> Progress {
    for (id, mine) in &ours.lessons {
        let theirs = on_disk.lessons.entry(id.clone()).or_default();
        let LessonProgress {
            furthest_page,
            done,
            challenges,
            version,
            passes,
        } = mine;
        // Passes of another lesson version do not mix: ours are the newer.
        if theirs.version != *version {
            *theirs = theirs.for_version(version.as_deref());
        }
        for record in passes {
            if !theirs.passes.iter().any(|r| r.challenge == record.challenge) {
                theirs.passes.push(record.clone());
            }
        }
        theirs.furthest_page = theirs.furthest_page.max(*furthest_page);
        theirs.done |= done;
        for (i, c) in challenges.iter().enumerate() {
            let ChallengeProgress {
                passed,
                best_score,
                hints_revealed,
            } = *c;
            let t = theirs.challenge_mut(i);
            t.passed |= passed;
            t.best_score = match (t.best_score, best_score) {
                (Some(a), Some(b)) => Some(a.max(b)),
                (a, b) => a.or(b),
            };
            t.hints_revealed = t.hints_revealed.max(hints_revealed);
        }
    }
    on_disk
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn marks_only_move_forward() {
        let mut p = Progress::default();
        p.mark_page_seen("taxi", 3);
        p.mark_page_seen("taxi", 1);
        p.mark_challenge_passed("taxi", 0, 7.8);
        p.record_score("taxi", 0, 7.1);
        p.reveal_hints("taxi", 0, 2);
        p.reveal_hints("taxi", 0, 1);
        p.reveal_hints("taxi", 2, 1);
        let t = p.get("taxi");
        assert_eq!(t.furthest_page, Some(3));
        assert_eq!(t.challenge(0).best_score, Some(7.8));
        assert_eq!(t.challenge(0).hints_revealed, 2);
        assert!(t.challenge(0).passed && !t.done);
        // Each challenge on its own: the third's hint leaves the second unset.
        assert_eq!(t.challenge(1), ChallengeProgress::default());
        assert_eq!(t.challenge(2).hints_revealed, 1);
        assert!(!t.all_passed(3) && t.passed_count(3) == 1);
        assert_eq!(p.get("mdp"), LessonProgress::default());
    }

    /// A version 1 file (one challenge record per lesson) loads: its record is challenge 1's,
    /// the page marks stay, and saving writes version 3, which loads back the same.
    #[test]
    fn a_version_one_file_migrates_to_challenge_one() {
        let old = r#"{"version": 1, "lessons": {
            "taxi": {"furthest_page": 4, "done": true, "challenge_passed": true, "best_score": 0.95, "hints_revealed": 2},
            "mdp": {"furthest_page": 1},
            "bellman": {"hints_revealed": 1}
        }}"#;
        let p = Progress::from_json(old).unwrap();
        assert_eq!(p.version, PROGRESS_VERSION);
        let taxi = p.get("taxi");
        assert_eq!((taxi.furthest_page, taxi.done), (Some(4), true));
        assert_eq!(
            taxi.challenges,
            vec![ChallengeProgress {
                passed: true,
                best_score: Some(0.95),
                hints_revealed: 2
            }]
        );
        assert!(taxi.all_passed(1) && !taxi.all_passed(2));
        assert!(p.get("mdp").challenges.is_empty());
        assert_eq!(p.get("bellman").challenge(0).hints_revealed, 1);
        let json = p.to_json();
        assert!(
            json.contains("\"version\": 3") && !json.contains("challenge_passed"),
            "{json}"
        );
        assert_eq!(Progress::from_json(&json).unwrap(), p);
        // A damaged version 1 record is refused as before, not half-migrated.
        assert!(Progress::from_json(r#"{"version": 1, "lessons": {"t": {"best_score": "x"}}}"#).is_err());
    }

    #[test]
    fn other_versions_and_strangers_are_refused() {
        assert!(
            Progress::from_json("{\"version\": 4, \"lessons\": {}}")
                .unwrap_err()
                .to_string()
                .contains("version 4")
        );
        assert!(Progress::from_json("{\"lessons\": {}}").is_err());
        let e = Progress::from_json("{\"version\": 1.0}").unwrap_err().to_string();
        assert!(
            e.contains("`version` is 1.0") && e.contains("whole number"),
            "{e}"
        );
        assert!(Progress::from_json("{\"version\": 1, \"lesons\": {}}").is_err());
        assert!(Progress::from_json("[1, 2]").is_err());
        assert!(Progress::from_json("{\"version\": 1}").is_ok());
        assert!(Progress::from_json("{\"version\": 2}").is_ok());
        // A version 2 file has no lesson-level challenge fields.
        assert!(
            Progress::from_json("{\"version\": 2, \"lessons\": {\"t\": {\"challenge_passed\": true}}}")
                .is_err()
        );
    }
}
