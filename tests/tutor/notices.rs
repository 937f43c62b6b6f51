//! Issue 17, faults 22 and 24: saving progress, as the student meets it.
//! - A save that fails is told where it happens (the lesson's status line, the challenge's
//!   result), not only at the menu, and nothing recorded is lost: it is kept, saved with
//!   the next change, and the recovery is said too.
//! - Page turns never read the progress file again (it is read at startup, and again only
//!   when another writer changed it) and write only when a mark changed; a file over the
//!   size limit is moved aside whole at startup, with its size and the limit named.

use crate::support::screen::assert_at_80x24;
use crate::ui_screen::screen;
use rltutor::app::{App, Driver, Key, Overlay, ProgressLink};
use rltutor::lesson::progress::{MAX_PROGRESS_BYTES, Progress, ProgressStore};
use std::path::Path;

/// A lesson of three pages and one number challenge.
const LESSON: &str = include_str!("../fixtures/tutor/saving.toml");

fn app_saving_to(path: &Path) -> App {
    let store = ProgressStore::at(path);
    let loaded = store.load_stamped().expect("the progress file loads");
    let lessons = vec![rltutor::lesson::parse("saving.toml", LESSON).expect("the test lesson is valid")];
    let mut app = App::new(lessons, Driver::Inline, ProgressLink::with_store(store, loaded));
    app.color = false;
    app
}

fn press(app: &mut App, keys: &[&str]) {
    for k in keys {
        app.handle_key(Key::parse(k).unwrap());
    }
}

fn on_disk(path: &Path) -> Progress {
    Progress::from_json(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn a_failed_save_is_said_on_the_page_and_nothing_is_lost() {
    let temp = tempfile::tempdir().unwrap();
    let blocker = temp.path().join("data");
    let path = blocker.join("progress.json");
    let mut app = app_saving_to(&path);
    // Then a regular file where the data folder should be: no save can succeed (even as
    // root, for whom a read-only folder is writable).
    std::fs::write(&blocker, "not a folder").unwrap();
    app.open_lesson_id("saving").unwrap();
    press(&mut app, &["c", "0", ".", "5", "enter"]);
    let lesson = app.lesson.as_ref().unwrap();
    assert!(lesson.challenge.passed, "the answer passes");
    assert_eq!(app.overlay, Some(Overlay::Challenge));
    // On the challenge's result, on this screen, at 80x24, with the whole path.
    let shown = screen(&app, 80, 24);
    assert!(shown.contains("could not save your progress"), "{shown}");
    assert!(
        shown.contains(&path.display().to_string()),
        "the whole path: {shown}"
    );
    assert!(shown.contains("kept while the tutor is open"), "{shown}");
    // The page itself says it too, once the window is closed.
    press(&mut app, &["esc"]);
    let page = screen(&app, 80, 24);
    assert!(page.contains("could not save your progress"), "{page}");
    assert!(page.contains(&path.display().to_string()), "{page}");
    assert!(app.progress.unsaved());
    // Kept in memory.
    assert!(app.progress.get("saving").challenge(0).passed);

    // The folder can be made again: the next change saves everything, and says so.
    std::fs::remove_file(&blocker).unwrap();
    press(&mut app, &["right"]);
    assert!(!app.progress.unsaved());
    let saved = on_disk(&path).get("saving");
    assert!(
        saved.challenge(0).passed,
        "the pass made while saving failed is on disk"
    );
    assert_eq!(saved.furthest_page, Some(1));
    assert_at_80x24(&app, &["saved again"], &[]);
    // The menu has the latest word as well.
    press(&mut app, &["esc"]);
    assert!(app.notice.as_deref().unwrap_or("").contains("saved again"));
}

#[test]
fn page_turns_read_nothing_and_write_only_new_marks() {
    let temp = tempfile::tempdir().unwrap();
    let path = temp.path().join("progress.json");
    // A large progress file (just under the limit: many lessons' records).
    let mut big = Progress::default();
    let mut n = 0;
    while big.to_json().len() < 3 << 20 {
        for _ in 0..1000 {
            big.mark_page_seen(&format!("lesson-{n}"), n % 7);
            n += 1;
        }
    }
    std::fs::write(&path, big.to_json()).unwrap();
    let mut app = app_saving_to(&path);
    app.open_lesson_id("saving").unwrap();
    let writes_after_open = app.progress.file_writes;
    assert_eq!(writes_after_open, 1, "opening marks page 1 seen");
    // Two new pages (the last also marks the lesson done), then back and forth over pages
    // already seen: those change no mark.
    press(&mut app, &["right", "right"]);
    assert_eq!(app.progress.file_writes, writes_after_open + 2);
    let stamp = std::fs::metadata(&path).unwrap().modified().unwrap();
    for _ in 0..10 {
        press(&mut app, &["left", "left", "right", "right"]);
    }
    assert_eq!(
        app.progress.file_writes,
        writes_after_open + 2,
        "seen pages write nothing"
    );
    assert_eq!(std::fs::metadata(&path).unwrap().modified().unwrap(), stamp);
    assert_eq!(
        app.progress.file_reads, 0,
        "a page turn never reads the file again"
    );
    let saved = on_disk(&path);
    assert!(saved.get("saving").done);
    assert_eq!(
        saved.lessons.len(),
        big.lessons.len() + 1,
        "nothing of the big file is lost"
    );

    // Another tutor writes: the next save reads the file once and keeps both.
    let other = ProgressStore::at(&path);
    let mut theirs = other.load().unwrap().0;
    theirs.mark_done("elsewhere");
    other.save(&theirs).unwrap();
    press(&mut app, &["c", "0", ".", "5", "enter"]);
    assert_eq!(app.progress.file_reads, 1);
    let saved = on_disk(&path);
    assert!(saved.get("elsewhere").done && saved.get("saving").challenge(0).passed);
}

#[test]
fn an_oversized_progress_file_is_moved_aside_whole_with_its_size_and_the_limit() {
    let temp = tempfile::tempdir().unwrap();
    let path = temp.path().join("progress.json");
    // 51 MB of valid progress JSON (padded with spaces), as the fault hunt made.
    let head = "{\"version\": 3, \"lessons\": {\"taxi\": {\"done\": true}}";
    let mut text = String::with_capacity(51_000_000);
    text.push_str(head);
    text.push_str(&" ".repeat(51_000_000 - head.len() - 2));
    text.push_str("}\n");
    assert_eq!(text.len(), 51_000_000);
    std::fs::write(&path, &text).unwrap();
    const { assert!(51_000_000 > MAX_PROGRESS_BYTES) };
    let loaded = ProgressStore::at(&path).load_stamped().unwrap();
    let notice = loaded.notice.expect("a notice");
    assert!(
        notice.contains("48.6 MiB (51000000 bytes)") && notice.contains("larger than the 4 MiB"),
        "the size and the limit: {notice}"
    );
    assert_eq!(loaded.progress, Progress::default(), "the tutor starts fresh");
    // Kept whole, beside, under the name the notice gives.
    let aside: Vec<_> = std::fs::read_dir(temp.path())
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(aside.len(), 1);
    assert!(notice.contains(&aside[0].display().to_string()), "{notice}");
    assert!(
        std::fs::read_to_string(&aside[0]).unwrap() == text,
        "byte for byte"
    );
    // The tutor shows it on the menu, and its page turns are as cheap as ever.
    let mut app = app_saving_to(&path);
    app.notice = Some(notice);
    assert!(screen(&app, 200, 60).contains("48.6 MiB"));
    app.open_lesson_id("saving").unwrap();
    press(&mut app, &["right", "left", "right"]);
    assert_eq!((app.progress.file_reads, app.progress.file_writes), (0, 2));
}

#[test]
fn a_file_that_is_not_progress_found_at_a_save_is_moved_aside_not_written_over() {
    let temp = tempfile::tempdir().unwrap();
    let path = temp.path().join("progress.json");
    let mut app = app_saving_to(&path);
    app.open_lesson_id("saving").unwrap();
    // Something else writes the path meanwhile.
    std::fs::write(&path, "my notes, not progress").unwrap();
    press(&mut app, &["right"]);
    let kept: Vec<_> = std::fs::read_dir(temp.path())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p != &path)
        .collect();
    assert_eq!(kept.len(), 1, "{kept:?}");
    assert_eq!(
        std::fs::read_to_string(&kept[0]).unwrap(),
        "my notes, not progress"
    );
    assert_eq!(on_disk(&path).get("saving").furthest_page, Some(1));
    assert_at_80x24(&app, &["moved to"], &[]);
}
