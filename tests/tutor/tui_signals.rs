//! Signals in a real terminal (tmux): SIGTERM and SIGHUP end the tutor with the terminal
//! restored and a message naming the signal; Ctrl-Z suspends it with the terminal given
//! back to the shell and `fg` redraws it and takes keys again; a SIGSTOP from outside,
//! then `fg`, does the same. Skipped without tmux exactly as `tui_tmux` is.

use crate::tui_tmux::{Tmux, bin, check_screen_given_back, check_terminal_is_clean, tmux_available};
use std::process::Command;

/// The tutor's process id: the one child of the pane's shell.
fn tutor_pid(tmux: &Tmux) -> String {
    let shell = tmux.display("#{pane_pid}");
    let start = std::time::Instant::now();
    loop {
        let out = Command::new("pgrep")
            .args(["-P", &shell])
            .output()
            .expect("pgrep runs");
        let pids = String::from_utf8_lossy(&out.stdout).trim().to_string();
        if !pids.is_empty() {
            assert!(!pids.contains('\n'), "one child of the shell: {pids}");
            return pids;
        }
        assert!(start.elapsed().as_secs() < 15, "the tutor did not start");
        std::thread::sleep(std::time::Duration::from_millis(100));
    }
}

fn signal(pid: &str, name: &str) {
    let status = Command::new("kill")
        .args([&format!("-{name}"), pid])
        .status()
        .expect("kill runs");
    assert!(status.success(), "kill -{name} {pid}");
}

fn open_menu(tmux: &Tmux) -> String {
    tmux.shell(&format!("{}; echo \"exit=$?\"", bin()));
    tmux.wait_for("the menu", |s| s.contains("About this lesson"));
    tutor_pid(tmux)
}

fn ended_by(tmux: &Tmux, name: &str) {
    let pid = open_menu(tmux);
    signal(&pid, name);
    let screen = tmux.wait_for("the tutor's exit", |s| s.lines().any(|l| l.starts_with("exit=")));
    assert!(
        screen.contains(&format!("rltutor: stopped by SIG{name}")) && screen.contains("\nexit=1"),
        "{screen}"
    );
    check_terminal_is_clean(tmux);
}

/// Suspended, the shell has the terminal; after `fg` the menu is drawn again and answers keys.
/// SIGSTOP cannot be caught, so only the other two can give the terminal back first.
fn suspended_and_back(tmux: &Tmux, suspend: impl Fn(&Tmux, &str), restores: bool) {
    let pid = open_menu(tmux);
    suspend(tmux, &pid);
    tmux.wait_for("the shell's notice", |s| s.contains("Stopped"));
    if restores {
        check_screen_given_back(tmux);
    }
    tmux.shell("fg");
    tmux.wait_for("the menu redrawn", |s| s.contains("About this lesson"));
    tmux.keys(&["Enter"]);
    tmux.wait_for("a lesson opened by a key", |s| s.contains("Page 1/"));
    tmux.keys(&["q"]);
    tmux.wait_for("the menu again", |s| s.contains("About this lesson"));
    tmux.keys(&["q"]);
    check_terminal_is_clean(tmux);
}

/// A paste far larger than one read (10,000 characters into the value box; 5,000 keys on
/// the menu) is all read: Ctrl-C right after it ends the tutor at once.
fn a_burst_of_input_is_all_read(tmux: &Tmux) {
    for (opening, keys) in [("learn bellman", vec!["Tab", "Enter"]), ("", vec![])] {
        tmux.shell(&format!("{} {opening}; echo \"exit=$?\"", bin()));
        tmux.wait_for("the tutor", |s| s.contains("rltutor"));
        tutor_pid(tmux);
        tmux.keys(&keys);
        let burst = if opening.is_empty() {
            "j".repeat(5000)
        } else {
            "9".repeat(10_000)
        };
        let file = tmux.data_dir.path().join("paste.txt");
        std::fs::write(&file, burst).unwrap();
        tmux.run(&["load-buffer", file.to_str().unwrap()]);
        tmux.run(&["paste-buffer", "-t", "t"]);
        tmux.keys(&["C-c"]);
        tmux.wait_for("the tutor ended by Ctrl-C", |s| {
            s.lines().any(|l| l.starts_with("exit=0"))
        });
        check_terminal_is_clean(tmux);
    }
}

#[test]
fn signals_restore_the_terminal_and_suspend_resumes() {
    if !tmux_available() {
        assert!(std::env::var_os("CI").is_none(), "CI must run the terminal tests");
        println!("tmux is not installed: skipping the terminal signal test");
        return;
    }
    let tmux = Tmux::start("signals", 80, 24);
    ended_by(&tmux, "TERM");
    ended_by(&tmux, "HUP");
    suspended_and_back(&tmux, |tmux, _| tmux.keys(&["C-z"]), true);
    suspended_and_back(&tmux, |_, pid| signal(pid, "TSTP"), true);
    suspended_and_back(&tmux, |_, pid| signal(pid, "STOP"), false);
    a_burst_of_input_is_all_read(&tmux);
}
