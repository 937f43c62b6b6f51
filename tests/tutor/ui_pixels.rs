//! The pixels lesson's screens: one convolution filter's activation map beside the board
//! (live from the snapshot, `m`/`M` step through the 16 filters), and Breakout's legend
//! whole at 80x24.

use crate::support::screen::assert_at_80x24;
use crate::ui_snapshots::{opened, press, screen};
use rltutor::app::App;
use rltutor::train::runner::{Budget, Command};

/// The pixels lesson on its DQN page (the fourth), trained for 300 steps.
fn dqn_page() -> App {
    let mut app = opened("pixels");
    press(&mut app, &["right", "right", "right"]);
    app.command(Command::Train(Budget::Steps(300)));
    app
}

/// The map drawn under the box titled `title`: the glyphs of its rows below the scale line.
fn drawn_map(app: &App, title: &str, w: u16, h: u16, cell: usize) -> Vec<Vec<char>> {
    let text = screen(app, w, h);
    let rows: Vec<Vec<char>> = text.lines().map(|l| l.chars().collect()).collect();
    let (y, x) = rows
        .iter()
        .enumerate()
        .find_map(|(y, r)| {
            let line: String = r.iter().collect();
            line.find(title).map(|byte| (y, line[..byte].chars().count()))
        })
        .unwrap_or_else(|| panic!("no {title:?} on\n{text}"));
    // The box's left border is the `╭` before the title; the map starts after the scale
    // line, one blank cell in when the cells are two characters wide.
    let left = rows[y][..x].iter().rposition(|&c| c == '╭').unwrap() + 1 + (cell - 1) * 2;
    (0..8)
        .map(|r| (0..8).map(|c| rows[y + 2 + r][left + c * cell]).collect())
        .collect()
}

fn fires(glyph: char) -> bool {
    "░▒▓█".contains(glyph)
}

#[test]
fn the_filter_map_is_the_snapshots_and_m_steps_through_the_filters() {
    let mut app = dqn_page();
    for (filter, title, w, h, cell) in [(0, " f1/16 ", 80, 24, 1), (1, " Filter 2 of 16 ", 160, 48, 2)] {
        if filter == 1 {
            press(&mut app, &["m"]);
        }
        let maps = app
            .lesson
            .as_ref()
            .unwrap()
            .snapshot
            .filter_maps
            .clone()
            .expect("a DQN on a board has filter maps");
        assert_eq!((maps.filters, maps.rows, maps.cols), (16, 8, 8));
        let map = maps.map(filter).unwrap();
        assert!(
            map.iter().any(|&v| v > 0.0),
            "filter {filter} fires somewhere on this board"
        );
        let drawn = drawn_map(&app, title, w, h, cell);
        for r in 0..8 {
            for c in 0..8 {
                assert_eq!(
                    fires(drawn[r][c]),
                    map[r * 8 + c] > 0.0,
                    "filter {filter} at ({r},{c}): {drawn:?}"
                );
            }
        }
    }
    press(&mut app, &["M", "M"]);
    assert!(
        screen(&app, 80, 24).contains(" f16/16 "),
        "M steps back past the first filter to the last"
    );
}

#[test]
fn the_map_follows_training() {
    let mut app = dqn_page();
    let before = app.lesson.as_ref().unwrap().snapshot.filter_maps.clone();
    app.command(Command::Train(Budget::Steps(5500)));
    let after = app.lesson.as_ref().unwrap().snapshot.filter_maps.clone();
    assert_ne!(before, after, "new boards and learned filters give new maps");
}

#[test]
fn pages_without_a_convolution_have_no_map_and_say_so() {
    let mut app = opened("pixels");
    press(&mut app, &["right", "right", "m"]);
    assert_at_80x24(&app, &["no filter map on this page"], &["f1/16"]);
}

#[test]
fn breakouts_legend_is_whole_at_80x24() {
    let mut app = opened("pixels");
    press(&mut app, &["right"]);
    assert_at_80x24(&app, &["o ball  . trail", "== paddle [] brick"], &[]);
}

#[test]
fn snapshots_of_the_dqn_page() {
    let app = dqn_page();
    for (w, h) in [(80, 24), (160, 48)] {
        insta::assert_snapshot!(format!("pixels_dqn_{w}x{h}"), screen(&app, w, h));
    }
}

/// The shipped player's page: before any episode ends, the status line's ε is the one the
/// loaded player acts with (0, as its panel says), not where the schedule would start (1).
#[test]
fn the_players_status_line_says_the_epsilon_it_plays_with() {
    let mut app = opened("pixels");
    press(&mut app, &["right", "right", "right", "right"]);
    let text = screen(&app, 80, 24);
    assert!(text.contains("Page 5/6"), "{text}");
    let status = text
        .lines()
        .find(|l| l.contains("paused"))
        .expect("a status line");
    assert!(status.contains("· ε 0 ·"), "{status}");
    assert!(text.contains("ε 0 · loss"), "the panel agrees:\n{text}");
}
