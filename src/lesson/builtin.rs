//! The lessons embedded in the binary.

use super::load::{deserialize, sort};
use super::model::Lesson;
use super::passes;
use super::problem::invalid_message;

/// One built-in lesson: its file's name as `lessons check` prints it, and its text,
/// embedded at build time.
macro_rules! lesson_file {
    ($stem:literal) => {
        (
            concat!("lessons/", $stem, ".toml"),
            include_str!(concat!("../../lessons/", $stem, ".toml")),
        )
    };
}

/// The built-in lesson files, in course order: one row per file of `lessons/`, named
/// `NN-id` (`NN` is the lesson's `order`, `id` its `id`). Adding a lesson is one file in
/// `lessons/` and one row here; `tests/cli/lesson_list.rs` checks that the rows and the
/// files are the same, once each, in the order of their numbers.
const BUILTIN: &[(&str, &str)] = &[
    lesson_file!("01-bandits"),
    lesson_file!("02-mdp"),
    lesson_file!("03-bellman"),
    lesson_file!("04-monte-carlo"),
    lesson_file!("05-td-vs-mc"),
    lesson_file!("06-frozen-lake"),
    lesson_file!("07-cliff-walking"),
    lesson_file!("08-taxi"),
    lesson_file!("09-cartpole-dqn"),
    lesson_file!("10-pixels"),
    lesson_file!("11-policy-gradient"),
    lesson_file!("12-actor-critic"),
];

/// The lessons embedded in the binary, in course order.
pub fn builtin() -> Vec<Lesson> {
    let mut lessons: Vec<Lesson> = BUILTIN
        .iter()
        .map(|(name, text)| match deserialize(name, text) {
            (Some(lesson), problems, _) if problems.is_empty() => Lesson {
                content_hash: passes::text_hash(text),
                ..lesson
            },
            (_, problems, _) => panic!(
                "built-in lesson {name} is invalid: {}",
                invalid_message(&problems)
            ),
        })
        .collect();
    sort(&mut lessons);
    lessons
}

/// The built-in lesson files' names and texts (for `rltutor lessons check` with no folder).
pub fn builtin_files() -> &'static [(&'static str, &'static str)] {
    BUILTIN
}

impl Lesson {
    /// The name of the file a built-in lesson comes from (`lessons/08-taxi.toml`).
    pub fn builtin_file(&self) -> Option<&'static str> {
        BUILTIN
            .iter()
            .find(|(_, text)| toml::from_str::<Lesson>(text).is_ok_and(|l| l.id == self.id))
            .map(|(name, _)| *name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lesson::find;

    #[test]
    fn builtin_lessons_deserialize_in_order() {
        let lessons = builtin();
        assert_eq!(lessons.len(), BUILTIN.len());
        let orders: Vec<u32> = lessons.iter().map(|l| l.order).collect();
        let mut sorted = orders.clone();
        sorted.sort();
        assert_eq!(orders, sorted);
    }

    #[test]
    fn unknown_lesson_suggests_the_nearest() {
        let lessons = builtin();
        let err = find(&lessons, "taxy").unwrap_err().to_string();
        assert!(
            err.contains("unknown lesson `taxy` (did you mean `taxi`?)"),
            "{err}"
        );
        assert!(err.contains("frozen-lake"), "{err}");
    }
}
