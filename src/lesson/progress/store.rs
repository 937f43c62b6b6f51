//! Where progress is saved: the file, read at startup (size-limited), written atomically
//! under a lock after every change, merged with what another tutor wrote meanwhile.

use super::{Progress, ProgressFileError, merged};
use std::io;
use std::path::{Path, PathBuf};
use std::time::{SystemTime, UNIX_EPOCH};

/// The most a progress file may hold: 4 MiB. A lesson's record is a few marks and one
/// pass record per challenge (the settings and live edits of a run: well under a kilobyte),
/// so the whole course saves to tens of kilobytes and 4 MiB holds a hundred such courses.
/// A larger file is not one rltutor wrote, and reading and rewriting it at every change
/// would stall each page turn (issue 17, fault 24): it is moved aside whole, with a notice.
pub const MAX_PROGRESS_BYTES: u64 = 4 << 20;

/// Where progress is saved.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ProgressStore {
    path: PathBuf,
}

/// The file as it was last read or written, to tell whether anyone wrote it since: every
/// save renames a new file into place, so anyone's save changes the inode (and the size
/// and time with it).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FileStamp {
    inode: u64,
    len: u64,
    modified: Option<SystemTime>,
}

/// Saved progress as it was loaded.
#[derive(Debug)]
pub struct Loaded {
    pub progress: Progress,
    /// Where a file that could not be read was moved, for the student.
    pub notice: Option<String>,
    /// The file as read (`None`: there was none): a save that finds it so need not read it.
    pub stamp: Option<FileStamp>,
}

/// What a save did.
#[derive(Debug)]
pub struct Saved {
    /// What was written: ours, merged with what the file held if someone else wrote it.
    pub progress: Progress,
    pub stamp: Option<FileStamp>,
    /// Whether the file was read first (it had changed since the stamp the caller knew).
    pub read: bool,
    /// A file that was not progress was found there and moved aside: the notice.
    pub notice: Option<String>,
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

/// `48.6 MiB`, for messages.
fn size(bytes: u64) -> String {
    format!("{:.1} MiB", bytes as f64 / f64::from(1 << 20))
}

impl ProgressStore {
    /// The store at the default path, with its progress loaded and, if the file was
    /// damaged, a notice saying where it was moved.
    pub fn open_default() -> io::Result<(ProgressStore, Loaded)> {
        let store = ProgressStore::at(default_path()?);
        let loaded = store.load_stamped()?;
        Ok((store, loaded))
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
        self.load_stamped().map(|l| (l.progress, l.notice))
    }

    /// [`ProgressStore::load`], with the file's stamp (taken before reading: a file written
    /// meanwhile is read again at the next save).
    pub fn load_stamped(&self) -> io::Result<Loaded> {
        let stamp = self.stamp()?;
        let (progress, notice) = match self.read()? {
            None => (Progress::default(), None),
            Some(Ok(progress)) => (progress, None),
            Some(Err(why)) => (Progress::default(), Some(self.set_aside(&why)?)),
        };
        Ok(Loaded {
            progress,
            notice,
            stamp,
        })
    }

    /// The file as it is now (`None`: there is none).
    fn stamp(&self) -> io::Result<Option<FileStamp>> {
        match std::fs::metadata(&self.path) {
            Ok(meta) => Ok(Some(FileStamp {
                #[cfg(unix)]
                inode: std::os::unix::fs::MetadataExt::ino(&meta),
                #[cfg(not(unix))]
                inode: 0,
                len: meta.len(),
                modified: meta.modified().ok(),
            })),
            Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(None),
            Err(e) => Err(e),
        }
    }

    /// A file that is not progress moved aside (never deleted), and the notice saying where.
    fn set_aside(&self, why: &ProgressFileError) -> io::Result<String> {
        let aside = self.move_aside("damaged").map_err(|e| {
            let folder = crate::files::resolve(&self.path)
                .ok()
                .and_then(|p| p.parent().map(Path::to_path_buf))
                .unwrap_or_default();
            io::Error::new(
                e.kind(),
                format!(
                    "{} could not be read ({why}) and could not be moved aside in {} ({e}); the file was left as it is. Make that folder writable, or move the file away yourself, and start again",
                    self.path.display(),
                    folder.display()
                ),
            )
        })?;
        Ok(format!(
            "your saved progress in {} could not be read ({why}); it was moved to {} and the tutor starts fresh",
            self.path.display(),
            aside.display()
        ))
    }

    /// The file as progress: `None` when there is no file, the refusal when it is not one
    /// rltutor wrote (too large, not UTF-8, not progress JSON), an error when it cannot be read.
    fn read(&self) -> io::Result<Option<Result<Progress, ProgressFileError>>> {
        if let Ok(meta) = std::fs::metadata(&self.path)
            && meta.is_file()
            && meta.len() > MAX_PROGRESS_BYTES
        {
            return Ok(Some(Err(ProgressFileError::Unreadable(format!(
                "it is {} ({} bytes), larger than the {} a progress file may be",
                size(meta.len()),
                meta.len(),
                crate::files::mib(MAX_PROGRESS_BYTES)
            )))));
        }
        match crate::files::read_text_limited(&self.path, MAX_PROGRESS_BYTES) {
            Ok(text) => Ok(Some(Progress::from_json(&text))),
            Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(None),
            Err(e) if e.kind() == io::ErrorKind::InvalidData => {
                Ok(Some(Err(ProgressFileError::Unreadable(e.to_string()))))
            }
            Err(e) => Err(e),
        }
    }

    /// Moves the file (a symlink's target, so the link stays) to
    /// `progress.json.<label>-<unix time>` beside it (with `-2`, `-3`, ... if that name is
    /// taken) and returns the new path. It is never deleted.
    fn move_aside(&self, label: &str) -> io::Result<PathBuf> {
        let secs = SystemTime::now()
            .duration_since(UNIX_EPOCH)
            .map_or(0, |d| d.as_secs());
        let target = crate::files::resolve(&self.path)?;
        let name = target
            .file_name()
            .map_or_else(|| "progress.json".into(), |n| n.to_string_lossy().into_owned());
        let mut aside = target.with_file_name(format!("{name}.{label}-{secs}"));
        let mut n = 2;
        while aside.exists() {
            aside = target.with_file_name(format!("{name}.{label}-{secs}-{n}"));
            n += 1;
        }
        std::fs::rename(&target, &aside)?;
        Ok(aside)
    }

    /// Saves `progress` merged with what the file holds now (see [`merged`]), atomically and
    /// under a lock, so two tutors on one data folder both keep what they recorded. Returns
    /// what was written.
    pub fn save(&self, progress: &Progress) -> io::Result<Progress> {
        self.save_known(progress, None).map(|saved| saved.progress)
    }

    /// [`ProgressStore::save`] for a caller that holds what it last loaded or saved (its
    /// `known` stamp, and that progress within `progress`): while no one else has written
    /// the file, it is written without being read again. A file found there that is not
    /// progress is moved aside, never written over.
    pub fn save_known(&self, progress: &Progress, known: Option<FileStamp>) -> io::Result<Saved> {
        let _lock = self.lock()?;
        let now = self.stamp()?;
        let mut saved = Saved {
            progress: progress.clone(),
            stamp: None,
            read: false,
            notice: None,
        };
        if now.is_some() && now != known {
            saved.read = true;
            match self.read()? {
                Some(Ok(on_disk)) => saved.progress = merged(on_disk, progress),
                Some(Err(why)) => saved.notice = Some(self.set_aside(&why)?),
                None => {}
            }
        }
        crate::files::write_atomically(&self.path, saved.progress.to_json().as_bytes())?;
        saved.stamp = self.stamp()?;
        Ok(saved)
    }

    /// Writes `progress` over whatever is saved (reset, import, export): no merge.
    pub fn replace(&self, progress: &Progress) -> io::Result<()> {
        let _lock = self.lock()?;
        crate::files::write_atomically(&self.path, progress.to_json().as_bytes())
    }

    /// Keeps the saved file as `progress.json.replaced-<time>` before a `replace` (import), and
    /// returns its path; `None` when there was nothing saved.
    pub fn keep_replaced(&self) -> io::Result<Option<PathBuf>> {
        match std::fs::metadata(&self.path) {
            Ok(_) => self.move_aside("replaced").map(Some),
            Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(None),
            Err(e) => Err(e),
        }
    }

    /// An exclusive lock on the folder the file is in (the file itself is replaced by each
    /// save, so it cannot carry the lock; a lock file would be one more file in the folder),
    /// making the folder first. Unix's `flock` locks a folder as it locks a file.
    fn lock(&self) -> io::Result<std::fs::File> {
        let target = crate::files::resolve(&self.path)?;
        let dir = match target.parent() {
            Some(dir) if !dir.as_os_str().is_empty() => dir.to_path_buf(),
            _ => PathBuf::from("."),
        };
        std::fs::create_dir_all(&dir).map_err(|e| {
            io::Error::new(
                e.kind(),
                format!("its folder {} cannot be made ({e})", dir.display()),
            )
        })?;
        let lock = std::fs::File::open(&dir)?;
        lock.lock()?;
        Ok(lock)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
    fn two_writers_both_keep_what_they_recorded() {
        let temp = tempfile::tempdir().unwrap();
        let path = temp.path().join("progress.json");
        let (a, b) = (ProgressStore::at(&path), ProgressStore::at(&path));
        let (mut pa, _) = a.load().unwrap();
        let (mut pb, _) = b.load().unwrap();
        pa.mark_page_seen("taxi", 4);
        a.save(&pa).unwrap();
        pb.mark_challenge_passed("mdp", 1, 1.5);
        pb.mark_page_seen("taxi", 1);
        b.save(&pb).unwrap();
        let (on_disk, _) = a.load().unwrap();
        assert_eq!(on_disk.get("taxi").furthest_page, Some(4));
        assert!(on_disk.get("mdp").challenge(1).passed);
        assert!(!on_disk.get("mdp").challenge(0).passed);
        assert_eq!(on_disk.get("mdp").challenge(1).best_score, Some(1.5));
    }

    #[cfg(unix)]
    #[test]
    fn a_symlinked_progress_file_stays_a_link() {
        let temp = tempfile::tempdir().unwrap();
        let real = temp.path().join("elsewhere.json");
        let link = temp.path().join("progress.json");
        std::os::unix::fs::symlink(&real, &link).unwrap();
        let store = ProgressStore::at(&link);
        let mut p = Progress::default();
        p.mark_done("taxi");
        store.save(&p).unwrap();
        assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
        assert!(
            Progress::from_json(&std::fs::read_to_string(&real).unwrap())
                .unwrap()
                .get("taxi")
                .done
        );
        let kept = store.keep_replaced().unwrap().expect("a copy");
        assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
        assert!(
            kept.to_string_lossy().contains("elsewhere.json.replaced-"),
            "beside the target: {kept:?}"
        );
    }
}
