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

/// The README's tables of environments and agents are the registries': one row per
/// registered id with its `env list` summary, one per agent with its table summary. The
/// lesson-file examples in the README and docs/lessons.md name every agent id.
#[test]
fn the_readme_lists_every_environment_and_agent() {
    let root = env!("CARGO_MANIFEST_DIR");
    let read = |file: &str| std::fs::read_to_string(format!("{root}/{file}")).expect(file);
    let readme = read("README.md");
    let rows = |text: &str| -> usize { text.lines().filter(|l| l.starts_with("| `")).count() };
    for entry in rltutor::rl::envs::entries() {
        let row = format!("| `{}` | {} |", entry.id, entry.summary);
        assert!(readme.contains(&row), "README.md has no row\n{row}");
    }
    for agent in rltutor::rl::agents::AGENTS {
        let row = format!("| `{}` | {} |", agent.id, agent.summary);
        assert!(readme.contains(&row), "README.md has no row\n{row}");
    }
    let listed = rltutor::rl::envs::entries().len() + rltutor::rl::agents::AGENTS.len();
    let tables = readme
        .split("| environment | what it is |")
        .nth(1)
        .expect("the environments table");
    let tables = &tables[..tables
        .find("Every agent's defaults")
        .expect("the text after the tables")];
    assert_eq!(
        rows(tables),
        listed,
        "the tables list ids the registries do not have"
    );
    let ids = rltutor::rl::agents::AGENT_KINDS.join(", ");
    for file in ["README.md", "docs/lessons.md"] {
        let text = read(file).replace("\n# ", " ");
        assert!(
            text.contains(&format!("# Any agent: {ids}.")),
            "{file}: the `kind` comment must list: {ids}"
        );
    }
}
