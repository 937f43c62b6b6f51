//! The README's screenshot is what `rltutor script assets/screenshot.script` prints, so it
//! never shows a screen (or a number) the tutor does not draw.

#[test]
fn the_readme_screenshot_is_what_its_script_prints() {
    let root = env!("CARGO_MANIFEST_DIR");
    let out = crate::support::command()
        .args(["script", "assets/screenshot.script", "--size", "100x30"])
        .current_dir(root)
        .output()
        .expect("run the binary");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let printed = String::from_utf8(out.stdout).expect("utf-8");
    let screen: Vec<&str> = printed.lines().filter(|l| !l.starts_with("--- ")).collect();
    let readme = std::fs::read_to_string(format!("{root}/README.md")).expect("README.md");
    assert!(
        readme.contains(&screen.join("\n")),
        "README.md's screenshot differs from the script's screen; regenerate it with\n\
         cargo run --release -- script assets/screenshot.script --size 100x30\n{}",
        screen.join("\n")
    );
}
