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
            text.contains(&format!("Any agent: {ids}.")),
            "{file}: the `kind` comment must list: {ids}"
        );
    }
}

/// The README's lessons table has a row for every built-in lesson, and its sentence on the
/// challenges names, for each kind (predict, fix, choose), exactly the lessons that have one.
#[test]
fn the_readme_lists_every_lesson_and_its_challenge_kinds() {
    let root = env!("CARGO_MANIFEST_DIR");
    let readme = std::fs::read_to_string(format!("{root}/README.md")).expect("README.md");
    let prose = readme.split_whitespace().collect::<Vec<_>>().join(" ");
    let listed = |opening: &str, closing: char| -> Vec<String> {
        let start = prose
            .find(opening)
            .unwrap_or_else(|| panic!("README.md has no `{opening}`"));
        let rest = &prose[start + opening.len()..];
        rest[..rest.find(closing).unwrap()]
            .split(", ")
            .map(|id| id.trim_matches('`').to_string())
            .collect()
    };
    let kinds = [
        ("predict", listed("predict the numbers of the next update (", ')')),
        ("fix", listed("within a training budget (", ')')),
        ("choose", listed("a question that has no number (", ':')),
    ];
    let mut files: Vec<_> = std::fs::read_dir(format!("{root}/lessons"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    for file in files {
        let lesson: toml::Value = toml::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
        let id = lesson["id"].as_str().unwrap();
        assert!(
            readme.contains(&format!("| `{id}` |")),
            "README.md's lessons table has no `{id}`"
        );
        // `[challenge]` (one) or `[[challenge]]` (several).
        let challenges = match lesson.get("challenge") {
            Some(toml::Value::Array(list)) => list.iter().collect(),
            Some(one) => vec![one],
            None => vec![],
        };
        let has: Vec<&str> = challenges
            .iter()
            .filter_map(|c| c["goal"]["kind"].as_str())
            .collect();
        for (kind, ids) in &kinds {
            assert_eq!(
                ids.iter().any(|listed| listed == id),
                has.contains(kind),
                "README.md's `{kind}` list and lesson `{id}`'s challenges ({has:?}) disagree"
            );
        }
    }
}
