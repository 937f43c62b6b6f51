//! The example lesson in docs/lessons.md is a valid lesson file, and the doc points at the
//! README's table of the built-in lessons.

use crate::support::text;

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

/// The lessons are listed once, in the README (`readme::the_readme_lists_every_lesson_and_its_challenge_kinds`
/// checks that table); the doc points there.
#[test]
fn the_doc_points_at_the_readme_for_the_lessons() {
    assert!(
        DOC.contains("[README](../README.md#the-lessons)"),
        "docs/lessons.md must link the README's lessons table"
    );
}

/// A goal's `kind` as a lesson file writes it (serde's tag, so that no list is copied).
fn goal_kind(goal: &rltutor::lesson::Goal) -> String {
    let value = toml::Value::try_from(goal).expect("a goal serializes");
    value["kind"].as_str().expect("a kind").to_string()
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
        let lesson = format!("{base}\n{goal}");
        let parsed = match rltutor::lesson::parse("docs/lessons.md", &lesson) {
            Ok(l) => l,
            Err(problems) => {
                let shown: Vec<String> = problems.iter().map(|p| p.to_string()).collect();
                panic!("a goal example is invalid:\n{goal}\n{}", shown.join("\n"));
            }
        };
        // The answers the examples' solutions give, challenge after challenge; Enter after
        // a pass moves on to the next.
        let mut typed = String::new();
        for (i, challenge) in parsed.challenges.iter().enumerate() {
            let kind = goal_kind(&challenge.goal);
            typed.push_str(match kind.as_str() {
                "predict" => "key enter\ntype 0\nkey enter\n",
                "choose" => "type 1\nkey enter\nexpect screen \"not 1:\"\ntype 2\nkey enter\n",
                "answer" => "type 0.45\nkey enter\n",
                // The planner converges, and its policy is checked as it does.
                "policy" => "key esc\nkey space\nwait 120 frames\nkey c\n",
                _ => "key enter\n",
            });
            kinds.push(kind);
            typed.push_str("expect screen \"passed!\"\nexpect metric challenge_passed == 1\n");
            if i + 1 < parsed.challenges.len() {
                typed.push_str(&format!(
                    "key enter\nexpect screen \"Challenge {} of {}\"\n",
                    i + 2,
                    parsed.challenges.len()
                ));
            }
        }
        let pages = parsed.pages.len();
        let script = crate::support::script_to_last_page("firm-ice", pages) + "key c\n" + &typed;
        let dir = tempfile::tempdir().expect("a temporary folder");
        std::fs::write(dir.path().join("firm-ice.toml"), &lesson).expect("write the lesson");
        let folder = dir.path().to_str().expect("a UTF-8 path");
        let check = crate::support::rltutor(&["lessons", "check", folder]);
        assert!(check.status.success(), "{goal}: {}", text(&check.stdout));
        let path = dir.path().join("goal.script");
        std::fs::write(&path, &script).expect("write the script");
        let path = path.to_str().expect("a UTF-8 path");
        let args = ["--lessons-dir", folder, "script", path];
        let out = crate::support::rltutor_in(&dir.path().join("data"), &args);
        assert!(out.status.success(), "{goal}: {}", text(&out.stderr));
    }
    for kind in ["evaluate", "fix", "predict", "choose", "answer", "policy"] {
        assert!(
            kinds.iter().any(|k| k == kind),
            "docs/lessons.md has no `{kind}` example"
        );
    }
}

/// README's "Write your own lesson" example is the docs' (so the tests above cover it).
#[test]
fn the_readme_example_is_the_docs_example() {
    let readme = include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md"));
    assert_eq!(toml_blocks(readme), toml_blocks(DOC)[..1]);
}
