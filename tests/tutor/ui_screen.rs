//! The screen at every size: at 80x24 nothing is cut without a "more" mark and every text
//! can be scrolled to its last line (pages, solutions, hints, the microscope); larger
//! screens draw the environment larger; and the tutor's screen bugs of issue 17 stay fixed.

use ratatui::Terminal;
use ratatui::backend::TestBackend;
use rltutor::app::{App, Driver, Key, ProgressLink};
use rltutor::train::runner::{Budget, Command};

use crate::support::screen::assert_at_80x24;
use crate::support::screen::rows;
pub(crate) use crate::support::screen::{press, screen};

pub(crate) fn app() -> App {
    crate::support::screen::app_with(rltutor::lesson::builtin())
}

/// Presses `key` until the screen stops changing (the end of a scroll), drawing between
/// presses as the terminal would (the drawing tells the app how far a text goes).
fn scroll_to_end(app: &mut App, key: &str, w: u16, h: u16) -> String {
    let mut last = screen(app, w, h);
    for _ in 0..400 {
        press(app, &[key]);
        let now = screen(app, w, h);
        if now == last {
            return now;
        }
        last = now;
    }
    panic!("`{key}` kept changing the screen:\n{last}");
}

/// The last few words of a text, as a student would look for them on screen.
fn tail_words(text: &str, n: usize) -> String {
    let words: Vec<&str> = text.split_whitespace().collect();
    words[words.len().saturating_sub(n)..].join(" ")
}

/// Whether `words` appear in order on the screen, allowing line breaks and borders
/// between them (wrapped text).
fn shows_in_order(screen: &str, words: &str) -> bool {
    let flat: String = screen
        .lines()
        .flat_map(|l| l.split('│'))
        .collect::<Vec<_>>()
        .join(" ");
    let mut rest = flat.as_str();
    for w in words.split_whitespace() {
        match rest.find(w) {
            Some(at) => rest = &rest[at + w.len()..],
            None => return false,
        }
    }
    true
}

/// Asserts that at 80x24 `what` either shows its `end` or marks that it goes on, and that
/// scrolling down reaches that end; the scrolled screen.
fn assert_readable_to_end(app: &mut App, end: &str, what: &str) -> String {
    let first = screen(app, 80, 24);
    assert!(
        shows_in_order(&first, end) || first.contains("more (↓)"),
        "{what} is cut without a mark:\n{first}"
    );
    let scrolled = scroll_to_end(app, "down", 80, 24);
    assert!(
        shows_in_order(&scrolled, end),
        "{what}: scrolled to the end, `{end}` is not on screen:\n{scrolled}"
    );
    scrolled
}

/// Turns the open lesson's pages to the first one `wanted` picks (it must have one).
pub(crate) fn turn_to_page(app: &mut App, wanted: impl Fn(&rltutor::lesson::Page) -> bool) {
    let lesson = &app.lesson.as_ref().expect("a lesson is open").lesson;
    let page = lesson.pages.iter().position(wanted).expect("a page that matches");
    for _ in 0..page {
        app.handle_key(Key::Right);
    }
}

/// A fresh tutor with the built-in lesson `id` open.
pub(crate) fn opened(id: &str) -> App {
    let mut app = app();
    app.open_lesson_id(id).unwrap();
    app
}

/// Every built-in lesson opened in a fresh tutor: its id, the tutor, its number of pages.
fn every_lesson_opened() -> impl Iterator<Item = (String, App, usize)> {
    rltutor::lesson::builtin().into_iter().map(|l| {
        let app = opened(&l.id);
        (l.id, app, l.pages.len())
    })
}

#[test]
fn at_80x24_every_last_page_scrolls_to_its_last_words() {
    for (id, mut app, n) in every_lesson_opened() {
        for _ in 1..n {
            press(&mut app, &["right"]);
        }
        let text = app.page_text();
        // The page ends with the challenge prompt when there is one.
        let end = if !app.lesson.as_ref().unwrap().lesson.challenges.is_empty() {
            "Press c for the challenge.".to_string()
        } else {
            tail_words(&text, 3)
        };
        assert_readable_to_end(&mut app, &end, &format!("{id}: the last page"));
    }
}

#[test]
fn at_80x24_every_solution_and_every_hint_can_be_read_to_the_end() {
    for (id, mut app, _) in every_lesson_opened() {
        let Some(challenge) = app.lesson.as_ref().unwrap().current_challenge().cloned() else {
            continue;
        };
        // The solution as the popup shows it once the challenge is passed.
        {
            let lesson = app.lesson.as_mut().unwrap();
            lesson.challenge.passed = true;
            lesson.challenge.message = Some(format!("passed! {}", challenge.solution));
        }
        press(&mut app, &["c"]);
        let end = tail_words(&challenge.solution, 3);
        let scrolled = assert_readable_to_end(&mut app, &end, &format!("{id}: the solution"));
        assert!(scrolled.contains("Esc close"), "{id}: the solution:\n{scrolled}");
        // Every hint revealed (H reveals them one by one), scrolled to the last one's end.
        press(&mut app, &["esc"]);
        app.lesson.as_mut().unwrap().challenge.hints_shown = challenge.hints.len();
        press(&mut app, &["H"]);
        assert_eq!(app.overlay, Some(rltutor::app::Overlay::Hints), "{id}");
        let scrolled = scroll_to_end(&mut app, "down", 80, 24);
        let end = tail_words(challenge.hints.last().unwrap(), 3);
        assert!(
            shows_in_order(&scrolled, &end) && scrolled.contains("other key closes"),
            "{id}: the last hint's end `{end}` is not reachable:\n{scrolled}"
        );
    }
}

#[test]
fn at_80x24_every_microscope_shows_its_last_line() {
    for (id, mut app, n) in every_lesson_opened() {
        for page in 0..n {
            press(&mut app, &["home"]);
            for _ in 0..page {
                press(&mut app, &["right"]);
            }
            app.command(Command::Train(Budget::Steps(300)));
            press(&mut app, &["n"]);
            let first = screen(&app, 80, 24);
            assert!(
                first.contains("Esc close") || first.contains("more ("),
                "{id} page {}: the microscope is cut without a mark:\n{first}",
                page + 1
            );
            let end = scroll_to_end(&mut app, "pagedown", 80, 24);
            assert!(
                end.contains("n another step · Esc close"),
                "{id} page {}: the microscope's last line is not reachable:\n{end}",
                page + 1
            );
            press(&mut app, &["esc"]);
        }
    }
}

/// The width and height of the bordered box whose top border carries `title`.
fn box_size(rows: &[String], title: &str) -> Option<(usize, usize)> {
    let border = format!("╭{}", title.trim_end());
    let (y, row) = rows.iter().enumerate().find(|(_, r)| r.contains(&border))?;
    let chars: Vec<char> = row.chars().collect();
    let at = row[..row.find(&border)?].chars().count();
    let left = at;
    let right = (at..chars.len()).find(|&x| chars[x] == '╮')?;
    let height = rows[y + 1..]
        .iter()
        .take_while(|r| r.chars().nth(left) == Some('│'))
        .count()
        + 2;
    Some((right - left + 1, height))
}

#[test]
fn at_200x60_the_environment_is_drawn_larger_than_at_80x24() {
    for (id, env) in [
        ("taxi", " Taxi-v3 "),
        ("frozen-lake", " FrozenLake-v1 "),
        ("cartpole-dqn", " CartPole-v1 "),
    ] {
        let mut app = app();
        app.open_lesson_id(id).unwrap();
        let small = box_size(&rows(&app, 80, 24), env).expect("the environment at 80x24");
        let big = rows(&app, 200, 60);
        let large = box_size(&big, env)
            .unwrap_or_else(|| panic!("{id}: the environment at 200x60:\n{}", big.join("\n")));
        assert!(
            large.0 > small.0 && large.1 > small.1,
            "{id}: {small:?} at 80x24, {large:?} at 200x60"
        );
    }
}

#[test]
fn the_too_small_screen_takes_only_quit_and_help() {
    let mut app = opened("taxi");
    let text = screen(&app, 30, 8);
    assert!(text.contains("enlarge"), "{text}");
    press(&mut app, &["space", "n", "right", "tab"]);
    app.tick();
    let lesson = app.lesson.as_ref().unwrap();
    assert!(!lesson.snapshot.is_running(), "Space started training unseen");
    assert_eq!(lesson.page, 0, "a page turned unseen");
    assert!(app.overlay.is_none(), "the microscope opened unseen");
    press(&mut app, &["?"]);
    assert_eq!(app.overlay, Some(rltutor::app::Overlay::Help));
    press(&mut app, &["?", "q"]);
    assert!(app.quit, "q quits on the enlarge screen");
    // Large again: keys act again.
    let mut app2 = opened("taxi");
    let _ = screen(&app2, 30, 8);
    let _ = screen(&app2, 80, 24);
    press(&mut app2, &["right"]);
    assert_eq!(app2.lesson.as_ref().unwrap().page, 1);
}

#[test]
fn a_reopened_lesson_resumes_at_the_furthest_page_and_home_goes_back() {
    let mut app = opened("taxi");
    press(&mut app, &["right", "right", "right"]);
    press(&mut app, &["q"]);
    app.open_lesson_id("taxi").unwrap();
    let lesson = app.lesson.as_ref().unwrap();
    assert_eq!(lesson.page, 3);
    let message = lesson.message.clone().unwrap_or_default();
    assert!(
        message.contains("page 4") && message.contains("Home"),
        "{message}"
    );
    press(&mut app, &["home"]);
    assert_eq!(app.lesson.as_ref().unwrap().page, 0);
}

#[test]
fn r_says_what_it_resets_and_keeps_the_edits() {
    let mut app = opened("frozen-lake");
    app.command(Command::Train(Budget::Episodes(30)));
    // alpha nudged up one step, then reset.
    press(&mut app, &["tab", "right", "tab", "r"]);
    let lesson = app.lesson.as_ref().unwrap();
    assert_eq!(lesson.snapshot.episodes, 0, "a fresh agent");
    let alpha = lesson.snapshot.param("alpha").and_then(|v| v.as_f64());
    assert_eq!(alpha, Some(0.12), "the edit is kept");
    let message = lesson.message.clone().unwrap_or_default();
    assert!(
        message.contains("fresh agent") && message.contains("alpha = 0.12"),
        "{message}"
    );
}

#[test]
fn a_page_turn_drops_old_messages_and_says_when_it_leaves_a_run() {
    let mut app = opened("taxi");
    app.command(Command::Train(Budget::Episodes(3)));
    app.lesson.as_mut().unwrap().message = Some("an old message".into());
    // Page 5 runs Q-learning instead of the random driver.
    press(&mut app, &["right", "right", "right", "right"]);
    let message = app.lesson.as_ref().unwrap().message.clone().unwrap_or_default();
    assert!(!message.contains("old message"), "{message}");
    assert!(
        message.contains("3 episodes") && message.contains("left"),
        "{message}"
    );
    // A page with the same setup keeps the run and says nothing.
    app.command(Command::Train(Budget::Episodes(1)));
    press(&mut app, &["right"]);
    let lesson = app.lesson.as_ref().unwrap();
    if lesson.snapshot.episodes > 0 {
        assert!(lesson.message.is_none(), "{:?}", lesson.message);
    }
}

#[test]
fn hyperparameter_rows_below_the_panel_are_marked_and_follow_the_selection() {
    let mut app = opened("cartpole-dqn");
    // The page that says "Try loss = mse", whose `loss` row is below the panel's fold.
    turn_to_page(&mut app, |p| p.text.contains("loss = mse"));
    let n = app.lesson.as_ref().unwrap().panel_rows().len();
    assert!(n > 2, "{n} rows");
    assert_at_80x24(&app, &["more (Tab)"], &[]);
    press(&mut app, &["tab"]);
    for _ in 1..n {
        press(&mut app, &["down"]);
    }
    let rows = app.lesson.as_ref().unwrap().panel_rows();
    let last = &rows[n - 1].name;
    let text = screen(&app, 80, 24);
    assert!(
        text.contains(last.as_str()),
        "the selected last row `{last}`:\n{text}"
    );
    assert!(text.contains("↑ "), "rows above are marked:\n{text}");
}

#[test]
fn a_refused_value_is_shown_whole_in_the_panel() {
    let mut app = opened("frozen-lake");
    press(&mut app, &["tab", "enter"]);
    for _ in 0..8 {
        press(&mut app, &["backspace"]);
    }
    press(&mut app, &["-", "5", "enter"]);
    let error = app.lesson.as_ref().unwrap().param_error.clone().expect("refused");
    let text = screen(&app, 80, 24);
    assert!(
        shows_in_order(&text, &tail_words(&error, 3)),
        "the end of `{error}` is cut:\n{text}"
    );
}

#[test]
fn wide_characters_in_lesson_text_keep_the_borders_in_place() {
    let mut app = app();
    app.lessons[0].pages[0].text =
        "Emoji 🙂🙂 and a family 👨‍👩‍👧 and a flag 🇫🇷 and CJK 強化学習 in a line that wraps twice over.".into();
    let id = app.lessons[0].id.clone();
    app.open_lesson_id(&id).unwrap();
    let mut terminal = Terminal::new(TestBackend::new(80, 24)).unwrap();
    terminal.draw(|f| rltutor::ui::draw(&app, f)).unwrap();
    let buffer = terminal.backend().buffer().clone();
    // The text panel's right border: the same column on every row of the body.
    let border_x = (0..80)
        .find(|&x| buffer[(x, 1)].symbol() == "╮")
        .expect("the page's top-right corner");
    for y in 2..20 {
        assert_eq!(
            buffer[(border_x, y)].symbol(),
            "│",
            "row {y} moved the border:\n{}",
            screen(&app, 80, 24)
        );
    }
}

#[test]
fn the_chart_labels_episodes_with_every_digit() {
    let mut app = opened("taxi");
    app.command(Command::Train(Budget::Episodes(120)));
    let text = screen(&app, 160, 48);
    // The chart's x axis from its first to its last episode, in full.
    assert!(text.contains(" 120") || text.contains("120 "), "{text}");
    assert!(!text.contains("e2 "), "{text}");
}

/// The main screens at the large sizes (the 80x24 and 120x40 ones are in ui_snapshots).
#[test]
fn main_screens_at_160x48_and_200x60() {
    let sizes = [(160, 48), (200, 60)];
    let snap = |name: &str, app: &App| {
        for (w, h) in sizes {
            insta::assert_snapshot!(format!("{name}_{w}x{h}"), screen(app, w, h));
        }
    };
    let mut app = app();
    app.progress.lesson_done("frozen-lake");
    app.progress.challenge_passed("frozen-lake", 0, 0.72);
    app.progress.challenge_passed("frozen-lake", 1, 1.0);
    press(&mut app, &["down", "down"]);
    snap("menu", &app);

    app.open_lesson_id("taxi").unwrap();
    press(&mut app, &["right", "right", "right", "right"]);
    app.command(Command::Train(Budget::Episodes(200)));
    snap("taxi_q_learning", &app);
    press(&mut app, &["n"]);
    snap("taxi_microscope", &app);

    let mut app = opened("frozen-lake");
    app.command(Command::Train(Budget::Episodes(300)));
    press(&mut app, &["tab"]);
    snap("frozen_lake", &app);

    let mut app = opened("cartpole-dqn");
    turn_to_page(&mut app, |p| p.text.contains("loss = mse"));
    app.command(Command::Train(Budget::Steps(600)));
    snap("cartpole_dqn", &app);
}

/// The panel shows the schedule in force: a decay setting is "unused" while its schedule is
/// constant, and a decaying α or ε shows the value in force beside its start value.
#[test]
fn the_panel_shows_the_schedule_in_force() {
    let mut app = opened("frozen-lake");
    let n = app.lesson.as_ref().unwrap().lesson.pages.len();
    let mut checked = 0;
    for page in 0..n {
        press(&mut app, &["home"]);
        for _ in 0..page {
            press(&mut app, &["right"]);
        }
        app.command(Command::Train(Budget::Episodes(20)));
        let lesson = app.lesson.as_ref().unwrap();
        let rows = lesson.panel_rows();
        let schedule = lesson.snapshot.param("epsilon_schedule").map(|v| v.to_string());
        let text = screen(&app, 160, 48);
        let row_line = |name: &str| {
            text.lines()
                .find(|l| l.contains(&format!(" {name} ")) && l.contains("live"))
                .unwrap_or("")
                .to_string()
        };
        if rows.iter().any(|r| r.name == "epsilon_decay") && schedule.as_deref() == Some("constant") {
            assert!(
                row_line("epsilon_decay").contains("unused"),
                "page {}:\n{text}",
                page + 1
            );
            checked += 1;
        }
        if rows.iter().any(|r| r.name == "epsilon") && schedule.as_deref().is_some_and(|s| s != "constant") {
            assert!(row_line("epsilon").contains("now "), "page {}:\n{text}", page + 1);
            checked += 1;
        }
    }
    assert!(checked > 0, "no frozen-lake page has a schedule to show");
}

/// GridWorld-4x3 with γ = 1 and a living reward of +1 never converges: the tutor stops at
/// `rltutor solve`'s cap and says why, with the full sweep count. A million sweeps take
/// about 30 s in a debug build: run with `cargo test --test tutor -- --ignored`.
#[test]
#[ignore = "a million sweeps, about 30 s"]
fn an_unbounded_planner_stops_and_says_so() {
    let mut lessons = crate::support::fixtures::lessons();
    let grid = lessons
        .iter_mut()
        .find(|l| l.id == "test-grid")
        .expect("the grid lesson");
    grid.setup
        .env_args
        .insert("living_reward".into(), toml::Value::Float(1.0));
    grid.setup.planner.as_mut().unwrap().gamma = 1.0;
    let mut app = App::new(lessons, Driver::Inline, ProgressLink::in_memory());
    app.open_lesson_id("test-grid").unwrap();
    let cap = rltutor::rl::planning::MAX_SWEEPS;
    app.command(Command::Train(Budget::Sweeps(cap)));
    let lesson = app.lesson.as_ref().unwrap();
    let message = lesson.message.clone().unwrap_or_default();
    assert!(
        message.contains(&format!("{cap} sweeps")) && message.contains("without bound"),
        "{message}"
    );
    let text = screen(&app, 80, 24);
    assert!(text.contains(&format!("sweep {cap}")), "the full count:\n{text}");
}
