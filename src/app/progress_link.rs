//! The app's link to saved progress.

use crate::lesson::Lesson;
use crate::lesson::passes::PassRecord;
use crate::lesson::progress::{FileStamp, LessonProgress, Loaded, Progress, ProgressStore};

/// Saved progress as the app uses it: read for the menu's marks, written (atomically, by
/// the store) after every change. Without a store (tests, scripts) it lives in memory.
///
/// A save that fails loses nothing: the progress stays here, the next change saves all of
/// it, and [`ProgressLink::take_news`] has the failure (and later the recovery) for the
/// screen the student is on. The file is read at startup and again only when another
/// writer has changed it, so a page turn writes a small file and reads none.
pub struct ProgressLink {
    progress: Progress,
    store: Option<ProgressStore>,
    /// The file as this tutor last read or wrote it.
    known: Option<FileStamp>,
    /// Why the last save failed, while a change is not on disk.
    failure: Option<String>,
    /// What the student must be told about saving, until the app shows it.
    news: Option<String>,
    /// How many times the file was read after startup, and written (a test counts them).
    pub file_reads: u64,
    pub file_writes: u64,
}

impl ProgressLink {
    pub fn in_memory() -> Self {
        Self::new(None, Progress::default(), None)
    }

    pub fn with_store(store: ProgressStore, loaded: Loaded) -> Self {
        Self::new(Some(store), loaded.progress, loaded.stamp)
    }

    fn new(store: Option<ProgressStore>, progress: Progress, known: Option<FileStamp>) -> Self {
        Self {
            progress,
            store,
            known,
            failure: None,
            news: None,
            file_reads: 0,
            file_writes: 0,
        }
    }

    pub fn get(&self, lesson: &str) -> LessonProgress {
        self.progress.get(lesson)
    }

    /// A lesson's progress as it counts for its version.
    pub fn for_lesson(&self, lesson: &Lesson) -> LessonProgress {
        self.progress.for_lesson(lesson)
    }

    pub fn progress(&self) -> &Progress {
        &self.progress
    }

    fn change(&mut self, f: impl FnOnce(&mut Progress)) {
        let before = self.progress.clone();
        f(&mut self.progress);
        if self.progress != before || self.unsaved() {
            self.save();
        }
    }

    /// Saves everything held (after a change, or to retry a failed save).
    pub fn save(&mut self) {
        let Some(store) = &self.store else {
            return;
        };
        match store.save_known(&self.progress, self.known) {
            Ok(saved) => {
                self.file_reads += u64::from(saved.read);
                self.file_writes += 1;
                // What another tutor recorded meanwhile is ours too now.
                self.progress = saved.progress;
                self.known = saved.stamp;
                let recovered = self.failure.take().map(|_| {
                    format!(
                        "your progress is saved again to {}, with everything recorded meanwhile",
                        store.path().display()
                    )
                });
                self.news = saved.notice.or(recovered);
            }
            Err(e) => {
                let why = format!("could not save your progress to {}: {e}", store.path().display());
                self.known = None;
                self.news = Some(format!(
                    "{why}. It is kept while the tutor is open and saved again at your next change"
                ));
                self.failure = Some(why);
            }
        }
    }

    /// Whether some progress is not on disk (the last save failed).
    pub fn unsaved(&self) -> bool {
        self.failure.is_some()
    }

    /// Why the last save failed, while some progress is not on disk.
    pub fn failure(&self) -> Option<&str> {
        self.failure.as_deref()
    }

    /// What to tell the student about saving since the last call (a failure, a recovery, a
    /// file moved aside).
    pub fn take_news(&mut self) -> Option<String> {
        self.news.take()
    }

    pub fn page_seen(&mut self, lesson: &str, page: usize) {
        self.change(|p| p.mark_page_seen(lesson, page));
    }

    /// The lesson's last page seen: the page and the lesson done, in one save.
    pub fn last_page_seen(&mut self, lesson: &str, page: usize) {
        self.change(|p| {
            p.mark_page_seen(lesson, page);
            p.mark_done(lesson);
        });
    }

    pub fn lesson_done(&mut self, lesson: &str) {
        self.change(|p| p.mark_done(lesson));
    }

    /// Challenge `index` (0-based) of `lesson` passed with `score`, without a record of
    /// how (a pass that cannot be re-checked).
    pub fn challenge_passed(&mut self, lesson: &str, index: usize, score: f64) {
        self.change(|p| p.mark_challenge_passed(lesson, index, score));
    }

    /// A challenge passed with `score`, and the record that lets it be re-checked.
    pub fn pass_recorded(&mut self, lesson: &str, record: PassRecord, score: f64) {
        self.change(|p| p.record_pass(lesson, record, score));
    }

    pub fn score(&mut self, lesson: &str, index: usize, score: f64) {
        self.change(|p| p.record_score(lesson, index, score));
    }

    pub fn hints_revealed(&mut self, lesson: &str, index: usize, count: usize) {
        self.change(|p| p.reveal_hints(lesson, index, count));
    }
}
