//! The example lesson in docs/lessons.md is a valid lesson file, and the doc lists the
//! six built-in lessons.

const DOC: &str = include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/lessons.md"));

fn toml_blocks(markdown: &str) -> Vec<&str> {
    markdown
        .split("```toml\n")
        .skip(1)
        .map(|rest| &rest[..rest.find("```").expect("a closed code block")])
        .collect()
}

#[test]
fn the_example_lesson_parses_and_validates() {
    let blocks = toml_blocks(DOC);
    assert_eq!(blocks.len(), 1, "one complete example lesson");
    match rltutor::lesson::parse("docs/lessons.md", blocks[0]) {
        Ok(lesson) => {
            assert!(!lesson.challenges.is_empty());
            assert!(lesson.pages.len() >= 2);
        }
        Err(problems) => {
            let shown: Vec<String> = problems.iter().map(|p| p.to_string()).collect();
            panic!("the doc's example is invalid:\n{}", shown.join("\n"));
        }
    }
}

#[test]
fn the_doc_lists_every_builtin_lesson() {
    for lesson in rltutor::lesson::builtin() {
        assert!(
            DOC.contains(&format!("`{}`", lesson.id)),
            "docs/lessons.md misses `{}`",
            lesson.id
        );
    }
}

/// The goal blocks (```` ```toml goal ````) in docs/lessons.md: each, in place of the
/// example lesson's challenge, is accepted by `lessons check` and passed by a script.
#[test]
fn every_goal_kind_in_the_docs_is_checked_and_passes() {
    let lesson = toml_blocks(DOC)[0];
    let base = &lesson[..lesson.find("\n[challenge]").expect("the example has a challenge")];
    let goals: Vec<&str> = DOC
        .split("```toml goal\n")
        .skip(1)
        .map(|rest| &rest[..rest.find("```").expect("a closed code block")])
        .collect();
    let mut kinds = Vec::new();
    for goal in goals {
        let text = format!("{base}\n{goal}");
        let parsed = match rltutor::lesson::parse("docs/lessons.md", &text) {
            Ok(l) => l,
            Err(problems) => {
                let shown: Vec<String> = problems.iter().map(|p| p.to_string()).collect();
                panic!("a goal example is invalid:\n{goal}\n{}", shown.join("\n"));
            }
        };
        let kind = goal
            .lines()
            .find_map(|l| l.strip_prefix("kind = \""))
            .and_then(|k| k.split('"').next())
            .expect("a kind");
        kinds.push(kind.to_string());
        // The answers the examples' solutions give.
        let typed = match kind {
            "predict" => "type 0\nkey enter\n",
            "choose" => "type 1\nkey enter\nexpect screen \"not 1:\"\ntype 2\nkey enter\n",
            "answer" => "type 0.45\nkey enter\n",
            _ => "key enter\n",
        };
        let pages = parsed.pages.len();
        let script = format!(
            "lesson firm-ice\n{}expect screen \"Page {pages}/{pages}\"\nkey c\n{}{typed}expect screen \"passed!\"\n",
            "key pagedown\n".repeat(pages - 1),
            if kind == "predict" { "key enter\n" } else { "" },
        );
        let dir = tempfile::tempdir().expect("a temporary folder");
        std::fs::write(dir.path().join("firm-ice.toml"), &text).expect("write the lesson");
        let check = std::process::Command::new(env!("CARGO_BIN_EXE_rltutor"))
            .args(["lessons", "check"])
            .arg(dir.path())
            .output()
            .expect("run rltutor");
        assert!(
            check.status.success(),
            "{kind}: {}",
            String::from_utf8_lossy(&check.stdout)
        );
        let path = dir.path().join("goal.script");
        std::fs::write(&path, &script).expect("write the script");
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_rltutor"))
            .arg("--lessons-dir")
            .arg(dir.path())
            .arg("script")
            .arg(&path)
            .env("XDG_DATA_HOME", dir.path().join("data"))
            .output()
            .expect("run rltutor");
        assert!(
            out.status.success(),
            "{kind}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    for kind in ["evaluate", "fix", "predict", "choose", "answer"] {
        assert!(
            kinds.iter().any(|k| k == kind),
            "docs/lessons.md has no `{kind}` example"
        );
    }
}
