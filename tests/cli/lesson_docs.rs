//! The example lesson in docs/lessons.md is a valid lesson file, and the doc lists the
//! six built-in lessons.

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
            assert!(lesson.challenge.is_some());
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
        let lesson = format!("{base}\n{goal}");
        let parsed = match rltutor::lesson::parse("docs/lessons.md", &lesson) {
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
        let script = crate::support::script_to_last_page("firm-ice", pages)
            + &format!(
                "key c\n{}{typed}expect screen \"passed!\"\n",
                if kind == "predict" { "key enter\n" } else { "" },
            );
        let dir = tempfile::tempdir().expect("a temporary folder");
        std::fs::write(dir.path().join("firm-ice.toml"), &lesson).expect("write the lesson");
        let folder = dir.path().to_str().expect("a UTF-8 path");
        let check = crate::support::rltutor(&["lessons", "check", folder]);
        assert!(check.status.success(), "{kind}: {}", text(&check.stdout));
        let path = dir.path().join("goal.script");
        std::fs::write(&path, &script).expect("write the script");
        let path = path.to_str().expect("a UTF-8 path");
        let args = ["--lessons-dir", folder, "script", path];
        let out = crate::support::rltutor_in(&dir.path().join("data"), &args);
        assert!(out.status.success(), "{kind}: {}", text(&out.stderr));
    }
    for kind in ["evaluate", "fix", "predict", "choose", "answer"] {
        assert!(
            kinds.iter().any(|k| k == kind),
            "docs/lessons.md has no `{kind}` example"
        );
    }
}
