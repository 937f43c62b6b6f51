//! The one way rltutor writes a file the user keeps (saved progress, `progress export`,
//! `run --save`, `run --csv`): a temporary file in the same folder, flushed to disk, then
//! renamed over the old one, so a reader — or a crash mid-write — sees the old content or
//! the new, never half of either. A symlink is written through (its target is replaced, the
//! link stays); a device or pipe (`/dev/stdout`, `/dev/null`) is written to directly, never
//! replaced by a regular file, and its real error (`/dev/full`: no space) is reported.
//!
//! And the one way it reads a file the user gives it (a script, a saved agent, progress):
//! [`read_text_limited`], which stops at a size no such file reaches, so `/dev/zero` or a
//! mistaken 4 GB file is refused instead of filling the memory.

use std::io::{self, Read, Write};
use std::path::{Path, PathBuf};

/// The most a script, a progress file and a lesson-sized text may hold: 16 MiB. A real one
/// is a few kilobytes.
pub const MAX_TEXT_BYTES: u64 = 16 << 20;

/// The most a saved agent may hold: 256 MiB (the largest network the settings' ranges allow
/// in reasonable memory saves to well under that).
pub const MAX_SAVE_BYTES: u64 = 256 << 20;

/// `16 MiB`, for messages.
pub fn mib(bytes: u64) -> String {
    format!("{} MiB", bytes >> 20)
}

/// Reads `path` as UTF-8 text, refusing it once it passes `limit` bytes (without reading
/// further: a device like `/dev/zero` never ends).
pub fn read_text_limited(path: &Path, limit: u64) -> io::Result<String> {
    let file = std::fs::File::open(path)?;
    if file.metadata()?.is_dir() {
        return Err(io::Error::new(
            io::ErrorKind::IsADirectory,
            "it is a folder, not a file",
        ));
    }
    let mut bytes = Vec::new();
    file.take(limit + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(io::Error::new(
            io::ErrorKind::InvalidData,
            format!(
                "it is larger than {}, the most rltutor reads from such a file",
                mib(limit)
            ),
        ));
    }
    String::from_utf8(bytes).map_err(|e| {
        io::Error::new(
            io::ErrorKind::InvalidData,
            format!(
                "it is not UTF-8 text (bad byte at offset {})",
                e.utf8_error().valid_up_to()
            ),
        )
    })
}

/// Where a write to `path` lands: a symlink's final target (the link itself is kept).
pub fn resolve(path: &Path) -> io::Result<PathBuf> {
    through_links(path)
}

fn through_links(path: &Path) -> io::Result<PathBuf> {
    let mut path = path.to_path_buf();
    // A loop of links ends in the OS's own error when the target is opened; 40 is its limit.
    for _ in 0..40 {
        match std::fs::symlink_metadata(&path) {
            Ok(meta) if meta.file_type().is_symlink() => {
                let target = std::fs::read_link(&path)?;
                path = match path.parent() {
                    Some(dir) if target.is_relative() => dir.join(target),
                    _ => target,
                };
            }
            _ => return Ok(path),
        }
    }
    Err(io::Error::other("too many levels of symbolic links"))
}

/// Checks, before any work is spent, that `path` can be written: not a folder, its folder
/// exists, and a file can be created there (or it is an existing device or file that opens
/// for writing). Nothing is left behind.
pub fn check_writable(path: &Path) -> io::Result<()> {
    let target = through_links(path)?;
    match std::fs::metadata(&target) {
        Ok(meta) if meta.is_dir() => {
            return Err(io::Error::new(io::ErrorKind::IsADirectory, "it is a folder"));
        }
        Ok(meta) if !meta.is_file() => {
            std::fs::OpenOptions::new().write(true).open(&target)?;
            return Ok(());
        }
        _ => {}
    }
    let dir = folder_of(&target);
    match std::fs::metadata(dir) {
        Ok(meta) if !meta.is_dir() => {
            return Err(io::Error::new(
                io::ErrorKind::NotADirectory,
                format!("`{}` is not a folder", dir.display()),
            ));
        }
        Err(e) if e.kind() == io::ErrorKind::NotFound => {
            return Err(io::Error::new(
                io::ErrorKind::NotFound,
                format!("the folder `{}` does not exist", dir.display()),
            ));
        }
        _ => {}
    }
    temp_builder().tempfile_in(dir).map_err(without_temp_name)?;
    Ok(())
}

fn folder_of(path: &Path) -> &Path {
    match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent,
        _ => Path::new("."),
    }
}

fn temp_builder() -> tempfile::Builder<'static, 'static> {
    let mut builder = tempfile::Builder::new();
    builder.prefix(".rltutor-");
    // tempfile's default is 0600; a file the user keeps gets the usual mode (0666 less the
    // umask), as `File::create` would give it.
    #[cfg(unix)]
    builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
    builder
}

/// Writes `bytes` to `path` atomically (through symlinks; devices directly). The folder
/// must exist.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let mut file = AtomicFile::create(path)?;
    file.write_all(bytes)?;
    file.commit()
}

/// A file written piece by piece (a `--csv` of millions of rows, streamed rather than held
/// in memory) that appears at its path only on [`AtomicFile::commit`]: until then it is a
/// temporary file with a unique name in the same folder, removed if the writer is dropped.
/// A device or pipe is written to directly.
pub struct AtomicFile {
    target: PathBuf,
    sink: Sink,
}

enum Sink {
    Temp(io::BufWriter<tempfile::NamedTempFile>),
    Device(std::fs::File),
}

impl AtomicFile {
    /// Starts writing `path` (through symlinks). The folder must exist.
    pub fn create(path: &Path) -> io::Result<Self> {
        let target = through_links(path)?;
        if let Ok(meta) = std::fs::metadata(&target)
            && !meta.is_file()
            && !meta.is_dir()
        {
            // A device or a pipe: renaming over it would replace it with a regular file.
            let device = std::fs::OpenOptions::new().write(true).open(&target)?;
            return Ok(Self {
                target,
                sink: Sink::Device(device),
            });
        }
        let temp = temp_builder()
            .tempfile_in(folder_of(&target))
            .map_err(without_temp_name)?;
        Ok(Self {
            target,
            sink: Sink::Temp(io::BufWriter::new(temp)),
        })
    }

    /// Flushes to disk and puts the file in place of the old one.
    pub fn commit(self) -> io::Result<()> {
        match self.sink {
            Sink::Device(mut device) => device.flush(),
            Sink::Temp(buffered) => {
                let temp = buffered.into_inner().map_err(io::IntoInnerError::into_error)?;
                temp.as_file().sync_all()?;
                temp.persist(&self.target).map_err(|e| e.error)?;
                Ok(())
            }
        }
    }
}

impl Write for AtomicFile {
    fn write(&mut self, bytes: &[u8]) -> io::Result<usize> {
        match &mut self.sink {
            Sink::Temp(w) => w.write(bytes),
            Sink::Device(w) => w.write(bytes),
        }
    }

    fn flush(&mut self) -> io::Result<()> {
        match &mut self.sink {
            Sink::Temp(w) => w.flush(),
            Sink::Device(w) => w.flush(),
        }
    }
}

/// tempfile's errors end with the random name of its temporary file; the user asked for
/// `path`, and a message must read the same on every run.
fn without_temp_name(e: io::Error) -> io::Error {
    let text = e.to_string();
    match text.rsplit_once(" at path ") {
        Some((cause, _)) => io::Error::new(e.kind(), cause.to_string()),
        None => e,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// How many files and folders `dir` holds.
    fn entries(dir: &Path) -> usize {
        std::fs::read_dir(dir).unwrap().count()
    }

    #[cfg(unix)]
    #[test]
    fn a_symlink_is_written_through_and_kept() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("real.json");
        let link = dir.path().join("link.json");
        std::fs::write(&target, "old").unwrap();
        std::os::unix::fs::symlink("real.json", &link).unwrap();
        write_atomically(&link, b"new").unwrap();
        assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "new");
    }

    #[cfg(unix)]
    #[test]
    fn a_device_is_written_to_not_replaced_and_its_error_is_the_real_one() {
        write_atomically(Path::new("/dev/null"), b"x").unwrap();
        assert!(!std::fs::metadata("/dev/null").unwrap().is_file());
        if Path::new("/dev/full").exists() {
            let e = write_atomically(Path::new("/dev/full"), b"x").unwrap_err();
            assert_eq!(e.kind(), io::ErrorKind::StorageFull, "{e}");
        }
    }

    #[test]
    fn reading_stops_at_the_limit() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("big");
        std::fs::write(&path, vec![b'a'; 2000]).unwrap();
        assert_eq!(read_text_limited(&path, 2000).unwrap().len(), 2000);
        let e = read_text_limited(&path, 1999).unwrap_err();
        assert!(e.to_string().contains("larger than"), "{e}");
        #[cfg(unix)]
        assert!(read_text_limited(Path::new("/dev/zero"), 1 << 20).is_err());
    }

    #[test]
    fn a_folder_or_a_missing_folder_is_refused_before_any_work() {
        let dir = tempfile::tempdir().unwrap();
        let e = check_writable(dir.path()).unwrap_err();
        assert!(e.to_string().contains("folder"), "{e}");
        let e = check_writable(&dir.path().join("no/out.json")).unwrap_err();
        assert!(e.to_string().contains("does not exist"), "{e}");
        check_writable(&dir.path().join("out.json")).unwrap();
        assert_eq!(entries(dir.path()), 0, "nothing left behind");
    }

    #[test]
    fn replaces_the_file_and_leaves_nothing_else() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.json");
        write_atomically(&path, b"old").unwrap();
        write_atomically(&path, b"new").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "new");
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from("out.json")]);
    }

    #[test]
    fn a_streamed_file_appears_only_when_committed() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("rows.csv");
        std::fs::write(&path, "old").unwrap();
        let mut file = AtomicFile::create(&path).unwrap();
        file.write_all(b"a,b\n1,2\n").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "old");
        file.commit().unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "a,b\n1,2\n");
        let dropped = AtomicFile::create(&path).unwrap();
        drop(dropped);
        assert_eq!(
            entries(dir.path()),
            1,
            "a dropped writer leaves no temporary file"
        );
    }

    #[test]
    fn a_missing_folder_is_reported_without_the_temporary_name() {
        let dir = tempfile::tempdir().unwrap();
        let e = write_atomically(&dir.path().join("no/such/out.json"), b"x").unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::NotFound);
        assert!(!e.to_string().contains(".rltutor-"), "{e}");
    }

    #[cfg(unix)]
    #[test]
    fn the_file_is_readable_by_others_as_file_create_makes_it() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let (ours, theirs) = (dir.path().join("a"), dir.path().join("b"));
        write_atomically(&ours, b"x").unwrap();
        std::fs::File::create(&theirs).unwrap();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode();
        assert_eq!(mode(&ours), mode(&theirs));
    }
}
