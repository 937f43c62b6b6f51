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
