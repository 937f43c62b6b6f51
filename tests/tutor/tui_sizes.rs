//! Issue 17's acceptance in a real terminal (tmux): at 80x24 every lesson's last page, its
//! challenge popup and its microscope show their last line or a "more" mark, and the page
//! scrolls to its last line; at 200x60 the environment is drawn larger than at 80x24.
//!
//! Like `tui_tmux`, skipped with a notice only when tmux is missing outside CI.

use crate::tui_tmux::{LESSONS, Tmux, bin, check_terminal_is_clean, skip_without_tmux};

/// The number of pages a lesson screen's title names (`Page 3/9`).
fn pages(screen: &str) -> Option<usize> {
    let at = screen.find("Page 1/")? + "Page 1/".len();
    let digits: String = screen[at..].chars().take_while(|c| c.is_ascii_digit()).collect();
    digits.parse().ok()
}

/// The width and height of the box whose top border starts with `╭ title`.
fn box_size(screen: &str, title: &str) -> Option<(usize, usize)> {
    let rows: Vec<Vec<char>> = screen.lines().map(|l| l.chars().collect()).collect();
    let border = format!("╭ {title}");
    let (y, row) = screen.lines().enumerate().find(|(_, r)| r.contains(&border))?;
    let left = row[..row.find(&border)?].chars().count();
    let right = (left..rows[y].len()).find(|&x| rows[y][x] == '╮')?;
    let height = rows[y + 1..]
        .iter()
        .take_while(|r| r.get(left) == Some(&'│'))
        .count()
        + 2;
    Some((right - left + 1, height))
}

fn send_many(tmux: &Tmux, key: &str, n: usize) {
    let out = tmux.run(&["send-keys", "-t", "t", "-N", &n.to_string(), key]);
    assert!(out.status.success(), "send-keys -N {n} {key}");
}

fn last_pages_popups_and_microscopes_at_80x24() {
    let tmux = Tmux::start("sizes-80", 80, 24);
    for (id, env) in LESSONS {
        tmux.keys(&["clear", "Enter"]);
        tmux.type_text(&format!("{} learn {id}", bin()));
        tmux.keys(&["Enter"]);
        let first = tmux.wait_for(&format!("`learn {id}`"), |s| {
            s.contains("Page 1/") && s.contains(env)
        });
        let n = pages(&first).expect("the page count");
        send_many(&tmux, "Right", n - 1);
        let last = format!("Page {n}/{n}");
        let screen = tmux.wait_for(&format!("{id}: the last page"), |s| s.contains(&last));
        let end = "Press c for the challenge.";
        assert!(
            screen.contains(end) || screen.contains("more (↓)"),
            "{id}: the last page is cut without a mark:\n{screen}"
        );
        send_many(&tmux, "Down", 80);
        tmux.wait_for(&format!("{id}: the last page scrolled to its end"), |s| {
            s.contains(end)
        });

        tmux.keys(&["c"]);
        let popup = tmux.wait_for(&format!("{id}: the challenge"), |s| s.contains("Challenge"));
        assert!(
            popup.contains("Esc close") || popup.contains("more (↓)"),
            "{id}: the challenge is cut without a mark:\n{popup}"
        );
        send_many(&tmux, "Down", 40);
        tmux.wait_for(&format!("{id}: the challenge's last line"), |s| {
            s.contains("Esc close")
        });
        tmux.keys(&["Escape"]);

        tmux.keys(&["n"]);
        let micro = tmux.wait_for(&format!("{id}: the microscope"), |s| {
            s.contains("Update microscope")
        });
        assert!(
            micro.contains("Esc close") || micro.contains("more ("),
            "{id}: the microscope is cut without a mark:\n{micro}"
        );
        send_many(&tmux, "PageDown", 20);
        tmux.wait_for(&format!("{id}: the microscope's last line"), |s| {
            s.contains("n another step · Esc close")
        });
        tmux.keys(&["Escape", "C-c"]);
        check_terminal_is_clean(&tmux);
    }
}

fn the_environment_grows_at_200x60() {
    for (id, env) in [("taxi", "Taxi-v3"), ("cartpole-dqn", "CartPole-v1")] {
        let mut sizes = Vec::new();
        for (w, h) in [(80, 24), (200, 60)] {
            let tmux = Tmux::start(&format!("sizes-{id}-{w}"), w, h);
            tmux.type_text(&format!("{} learn {id}", bin()));
            tmux.keys(&["Enter"]);
            let screen = tmux.wait_for(&format!("`learn {id}` at {w}x{h}"), |s| {
                s.contains("Page 1/") && box_size(s, env).is_some()
            });
            sizes.push(box_size(&screen, env).unwrap());
            tmux.keys(&["C-c"]);
            check_terminal_is_clean(&tmux);
        }
        assert!(
            sizes[1].0 > sizes[0].0 && sizes[1].1 > sizes[0].1,
            "{id}: the environment is {:?} at 80x24 and {:?} at 200x60",
            sizes[0],
            sizes[1]
        );
    }
}

#[test]
fn every_text_reaches_its_end_at_80x24_and_the_room_is_used_at_200x60() {
    if skip_without_tmux("screen-size terminal test") {
        return;
    }
    last_pages_popups_and_microscopes_at_80x24();
    the_environment_grows_at_200x60();
}
