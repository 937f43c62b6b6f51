//! Lessons as data: the file model, loading and validation, and saved progress.
//!
//! The built-in lessons are `lessons/NN-id.toml`, embedded in the binary; `--lessons-dir DIR`
//! adds a teacher's own (the same id replaces a built-in one). A file with a mistake is
//! refused with every problem reported as `FILE:LINE: field: what is wrong`.

pub mod calc;
mod check;
pub mod claims;
pub mod compare;
pub mod course;
pub mod locate;
pub mod model;
pub mod passes;
pub mod progress;
pub mod text;

pub use check::validate;
pub use locate::FieldPath;
pub use model::{
    AgentSetup, Challenge, ChoiceOption, Claim, ComparePreset, Editable, Goal, Lesson, PLANNER_TERM, Page,
    PlannerSetup, PolicyPart, SeedGrading, Setup,
};
pub use text::{PLACEHOLDERS, placeholders, render};

use crate::train::SessionConfig;
use crate::train::planner_run::PlannerConfig;
use crate::train::runner::RunSpec;
use std::fmt;
use std::path::{Path, PathBuf};

/// The built-in lesson files, in course order.
const BUILTIN: &[(&str, &str)] = &[
    (
        "lessons/01-bandits.toml",
        include_str!("../../lessons/01-bandits.toml"),
    ),
    ("lessons/02-mdp.toml", include_str!("../../lessons/02-mdp.toml")),
    (
        "lessons/03-bellman.toml",
        include_str!("../../lessons/03-bellman.toml"),
    ),
    (
        "lessons/04-monte-carlo.toml",
        include_str!("../../lessons/04-monte-carlo.toml"),
    ),
    (
        "lessons/05-td-vs-mc.toml",
        include_str!("../../lessons/05-td-vs-mc.toml"),
    ),
    (
        "lessons/06-frozen-lake.toml",
        include_str!("../../lessons/06-frozen-lake.toml"),
    ),
    (
        "lessons/07-cliff-walking.toml",
        include_str!("../../lessons/07-cliff-walking.toml"),
    ),
    ("lessons/08-taxi.toml", include_str!("../../lessons/08-taxi.toml")),
    (
        "lessons/09-cartpole-dqn.toml",
        include_str!("../../lessons/09-cartpole-dqn.toml"),
    ),
    (
        "lessons/10-pixels.toml",
        include_str!("../../lessons/10-pixels.toml"),
    ),
    (
        "lessons/11-policy-gradient.toml",
        include_str!("../../lessons/11-policy-gradient.toml"),
    ),
    (
        "lessons/12-actor-critic.toml",
        include_str!("../../lessons/12-actor-critic.toml"),
    ),
];

/// One mistake in a lesson file.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// The file, as given to [`parse`] (empty for a lesson checked without its text).
    pub file: String,
    /// 1-based line, when the field could be found in the text.
    pub line: Option<usize>,
    /// Where in the lesson, e.g. `page[3].setup.agent.settings.alpha`.
    pub field: FieldPath,
    pub message: String,
}

impl Problem {
    pub fn new(field: FieldPath, message: impl Into<String>) -> Self {
        Self {
            file: String::new(),
            line: None,
            field,
            message: message.into(),
        }
    }
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.file.is_empty(), self.line) {
            (false, Some(line)) => write!(f, "{}:{line}: ", self.file)?,
            (false, None) => write!(f, "{}: ", self.file)?,
            (true, Some(line)) => write!(f, "line {line}: ")?,
            (true, None) => {}
        }
        write!(f, "{}: {}", self.field, self.message)
    }
}

/// Why lessons could not be loaded or found. The message is the one paragraph shown with
/// exit code 2.
#[derive(Debug, thiserror::Error)]
pub enum LessonError {
    #[error("unknown lesson `{id}`{suggestion}; the lessons are: {known}")]
    Unknown {
        id: String,
        suggestion: String,
        known: String,
    },
    #[error("{}", invalid_message(.0))]
    Invalid(Vec<Problem>),
    #[error("cannot read lessons from `{}`: {source}", .path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
}

fn invalid_message(problems: &[Problem]) -> String {
    let n = problems.len();
    let mut out = format!(
        "{n} problem{} in lesson files (fix {} and run `rltutor lessons check`):",
        if n == 1 { "" } else { "s" },
        if n == 1 { "it" } else { "them" }
    );
    for p in problems {
        out.push_str("\n  ");
        out.push_str(&p.to_string());
    }
    out
}

/// Reads a lesson file's text: deserializes it and checks it, reporting every problem with
/// its line. `file_name` is only used in the messages.
pub fn parse(file_name: &str, text: &str) -> Result<Lesson, Vec<Problem>> {
    let (mut lesson, mut problems, stand_ins) = deserialize(file_name, text);
    if let Some(lesson) = lesson.as_mut() {
        lesson.content_hash = passes::text_hash(text);
    }
    if let Some(lesson) = &lesson {
        // A wrong value was checked as a stand-in ("", 0, false) or removed: what the
        // checks say about the stand-in or the gap is not news.
        let checked = validate(lesson)
            .into_iter()
            .filter(|p| !stand_ins.iter().any(|s| p.field.0.starts_with(&s.0)));
        problems.extend(with_lines(file_name, text, checked.collect()));
    }
    match lesson {
        Some(lesson) if problems.is_empty() => Ok(lesson),
        _ => {
            problems.sort_by_key(|p| p.line.unwrap_or(0));
            Err(problems)
        }
    }
}

/// Deserializes a lesson file without the semantic checks, reporting every mistake at
/// once: serde stops at the first unknown key or wrong type, so each unknown key is found
/// by walking the file, and each wrong type by putting a stand-in of the expected type in
/// its place (or, when the type is not a plain one, removing the field) and trying again.
/// The lesson with those changes is returned too when what is left is well-formed, so
/// that the semantic checks can still run on it, with the fields given stand-ins.
fn deserialize(file_name: &str, text: &str) -> (Option<Lesson>, Vec<Problem>, Vec<FieldPath>) {
    /// A file cannot hold more wrong types than this many tries find; each try re-parses.
    const MAX_TYPE_ERRORS: usize = 50;
    let locator = locate::Locator::new(text);
    let unknown = check::keys::unknown_keys(text);
    let mut problems: Vec<Problem> = unknown
        .iter()
        .map(|p| p.clone().at_file(file_name, &locator))
        .collect();
    let mut removed: Vec<FieldPath> = unknown.iter().map(|p| p.field.clone()).collect();
    // Spans refer to the text with fields removed, so a field found there is looked up
    // again in the original for its line.
    let mut source = if removed.is_empty() {
        None
    } else {
        check::keys::without_keys(text, removed.iter())
    };
    let mut stand_ins: Vec<FieldPath> = Vec::new();
    for _ in 0..MAX_TYPE_ERRORS {
        let current = source.as_deref().unwrap_or(text);
        let e = match toml::from_str::<Lesson>(current) {
            Ok(lesson) => return (Some(lesson), problems, stand_ins),
            Err(e) => e,
        };
        let offset = e.span().map(|s| s.start);
        // A field missing from the top of the file is the file's, not its first key's.
        let field = match offset {
            Some(0) if e.message().starts_with("missing field") => FieldPath::root(),
            _ => offset
                .map(|o| locate::Locator::new(current).path_at(o))
                .unwrap_or_default(),
        };
        let line = if source.is_some() {
            locator.line(&field)
        } else {
            offset.map(|o| locate::line_of(text, o))
        };
        let message = check::keys::explain_toml_error(e.message());
        // "missing field `x`" after removing a wrong `x` repeats that mistake.
        let repeats = removed.iter().any(|r| {
            r.0.split_last().is_some_and(|(last, parent)| {
                parent == field.0.as_slice()
                    && matches!(last, locate::Seg::Key(k) if message.contains(&format!("`{k}`")))
            })
        });
        if !repeats && !problems.iter().any(|p| p.field == field) {
            problems.push(Problem {
                file: file_name.to_string(),
                line,
                field: field.clone(),
                message: message.clone(),
            });
        }
        // A value of the wrong plain type: a stand-in of the right one, in place (so the
        // file keeps its order and its lines), and on to the next mistake.
        if let (Some(span), Some(stand_in)) = (e.span(), check::keys::stand_in(e.message()))
            && !stand_ins.contains(&field)
            && current.get(span.clone()).is_some_and(|v| !v.contains('\n'))
        {
            let mut next = current.to_string();
            next.replace_range(span, stand_in);
            if toml::from_str::<toml::Table>(&next).is_ok() {
                source = Some(next);
                stand_ins.push(field);
                continue;
            }
        }
        // Otherwise remove the field. A field missing because it was removed: remove the
        // table that needs it too. No field to remove, or a file that is not TOML, ends
        // the search.
        // (A missing field is reported at the table that misses it.)
        let target = field;
        let removable = matches!(target.0.last(), Some(locate::Seg::Key(_)))
            && (repeats || !message.starts_with("missing field"))
            && !removed.contains(&target);
        if !removable {
            break;
        }
        removed.push(target.clone());
        stand_ins.push(target);
        match check::keys::without_keys(current, removed.last().into_iter()) {
            Some(next) => source = Some(next),
            None => break,
        }
    }
    (None, problems, stand_ins)
}

fn with_lines(file_name: &str, text: &str, problems: Vec<Problem>) -> Vec<Problem> {
    let locator = locate::Locator::new(text);
    problems
        .into_iter()
        .map(|p| p.at_file(file_name, &locator))
        .collect()
}

impl Problem {
    /// Names the file and finds the line of the field (or, for a placeholder, of the
    /// placeholder itself).
    fn at_file(mut self, file_name: &str, locator: &locate::Locator<'_>) -> Self {
        self.file = file_name.to_string();
        if self.line.is_none() {
            self.line = match self.message.split('`').nth(1) {
                Some(quoted) if self.message.starts_with("unknown placeholder") => {
                    locator.line_of_text_in(&self.field, quoted)
                }
                _ => locator.line(&self.field),
            };
        }
        self
    }
}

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

fn sort(lessons: &mut [Lesson]) {
    lessons.sort_by(|a, b| a.order.cmp(&b.order).then_with(|| a.id.cmp(&b.id)));
}

/// The `.toml` files of a folder, sorted by name; a single file is returned as itself.
pub fn lesson_files(path: &Path) -> Result<Vec<PathBuf>, LessonError> {
    lesson_files_with(path, "toml")
}

/// The files of a folder whose names end in `.EXT`, sorted by name; a single file is
/// returned as itself.
pub fn lesson_files_with(path: &Path, ext: &str) -> Result<Vec<PathBuf>, LessonError> {
    let io = |source| LessonError::Io {
        path: path.to_path_buf(),
        source,
    };
    if path.is_file() {
        return Ok(vec![path.to_path_buf()]);
    }
    let mut files = Vec::new();
    for entry in std::fs::read_dir(path).map_err(io)? {
        let p = entry.map_err(io)?.path();
        if p.is_file() && p.extension().is_some_and(|e| e == ext) {
            files.push(p);
        }
    }
    files.sort();
    Ok(files)
}

/// Reads and checks every lesson file of `path` (a folder or one file). Returns the
/// lessons that are valid and every problem found, duplicate ids included.
pub fn check_path(path: &Path) -> Result<(Vec<Lesson>, Vec<Problem>), LessonError> {
    let mut lessons: Vec<(String, Lesson)> = Vec::new();
    let mut problems = Vec::new();
    for file in lesson_files(path)? {
        let name = file.display().to_string();
        let text = match std::fs::read_to_string(&file) {
            Ok(text) => text,
            Err(e) if e.kind() == std::io::ErrorKind::InvalidData => {
                let mut p = Problem::new(FieldPath::root(), "not UTF-8 text: save the file as UTF-8");
                p.file = name;
                problems.push(p);
                continue;
            }
            Err(source) => {
                return Err(LessonError::Io {
                    path: file.clone(),
                    source,
                });
            }
        };
        match parse(&name, &text) {
            Ok(lesson) => {
                if let Some((other, _)) = lessons.iter().find(|(_, l)| l.id == lesson.id) {
                    let mut p = Problem::new(
                        FieldPath::root().key("id"),
                        format!(
                            "the id `{}` is already used by {other}; ids must be unique",
                            lesson.id
                        ),
                    );
                    p.file = name.clone();
                    p.line = locate::Locator::new(&text).line(&p.field);
                    problems.push(p);
                } else {
                    lessons.push((name, lesson));
                }
            }
            Err(mut found) => problems.append(&mut found),
        }
    }
    Ok((lessons.into_iter().map(|(_, l)| l).collect(), problems))
}

/// The built-in lessons plus those of `extra_dir`, broken files skipped with a notice on
/// stderr (see [`course::Course`], which also narrows to a course's ids).
pub fn load_all(extra_dir: Option<&Path>) -> Result<Vec<Lesson>, LessonError> {
    course::Course {
        dir: extra_dir.map(Path::to_path_buf),
        only: Vec::new(),
    }
    .lessons()
}

/// The lesson with this id, or an error listing the ids with the nearest one suggested.
pub fn find<'a>(lessons: &'a [Lesson], id: &str) -> Result<&'a Lesson, LessonError> {
    lessons.iter().find(|l| l.id == id).ok_or_else(|| {
        let ids: Vec<&str> = lessons.iter().map(|l| l.id.as_str()).collect();
        LessonError::Unknown {
            id: id.to_string(),
            suggestion: crate::rl::params::did_you_mean(id, &ids),
            known: ids.join(", "),
        }
    })
}

/// A toml value as the command line would write it (`0.1`, `true`, `64,64`), for
/// `envs::make` and `agents::make`. `None` for tables and dates.
pub fn value_text(value: &toml::Value) -> Option<String> {
    match value {
        toml::Value::String(s) => Some(s.clone()),
        toml::Value::Integer(i) => Some(i.to_string()),
        toml::Value::Float(x) => Some(x.to_string()),
        toml::Value::Boolean(b) => Some(b.to_string()),
        toml::Value::Array(items) => items
            .iter()
            .map(|v| match v {
                toml::Value::Array(_) | toml::Value::Table(_) => None,
                other => value_text(other),
            })
            .collect::<Option<Vec<_>>>()
            .map(|v| v.join(",")),
        toml::Value::Table(_) | toml::Value::Datetime(_) => None,
    }
}

fn pairs(map: &std::collections::BTreeMap<String, toml::Value>) -> Vec<(String, String)> {
    map.iter()
        .filter_map(|(k, v)| value_text(v).map(|t| (k.clone(), t)))
        .collect()
}

impl Setup {
    /// The environment arguments as `K=V` pairs for [`crate::rl::envs::make`].
    pub fn env_arg_pairs(&self) -> Vec<(String, String)> {
        pairs(&self.env_args)
    }

    /// A fresh training session of this setup's agent seeded with `seed` (no save file is
    /// loaded): what grading and the checks train. `None` when the setup names no agent.
    pub fn fresh_agent_session(&self, seed: u64) -> Option<SessionConfig> {
        let agent = self.agent.as_ref()?;
        Some(SessionConfig {
            load: None,
            env_id: self.env.clone(),
            env_args: self.env_arg_pairs(),
            agent: agent.kind.clone(),
            settings: agent.setting_pairs(),
            seed,
        })
    }

    /// What this setup runs: its planner, else its agent (`random` when it names none).
    pub fn run_spec(&self) -> RunSpec {
        let env_args = self.env_arg_pairs();
        match (&self.planner, &self.agent) {
            (Some(planner), _) => RunSpec::Planner(PlannerConfig {
                env_id: self.env.clone(),
                env_args,
                method: planner.method.clone(),
                gamma: planner.gamma,
                theta: planner.theta.unwrap_or(1e-10),
                policy: planner.policy.clone(),
                seed: self.seed,
            }),
            (None, agent) => RunSpec::Agent(SessionConfig {
                load: agent.as_ref().and_then(|a| a.load.clone()),
                env_id: self.env.clone(),
                env_args,
                agent: agent.as_ref().map_or("random".to_string(), |a| a.kind.clone()),
                settings: agent.as_ref().map(|a| a.setting_pairs()).unwrap_or_default(),
                seed: self.seed,
            }),
        }
    }
}

impl AgentSetup {
    /// The settings as `name=value` pairs for [`crate::rl::agents::make`].
    pub fn setting_pairs(&self) -> Vec<(String, String)> {
        pairs(&self.settings)
    }
}

impl Lesson {
    /// The setup in force on page `index` (0-based): the nearest page at or before it that
    /// has one, else the lesson's own.
    pub fn setup_at(&self, index: usize) -> &Setup {
        self.pages
            .iter()
            .take(index + 1)
            .rev()
            .find_map(|p| p.setup.as_ref())
            .unwrap_or(&self.setup)
    }

    /// The challenge at `index` (0-based), if the lesson has that many.
    pub fn challenge(&self, index: usize) -> Option<&Challenge> {
        self.challenges.get(index)
    }

    /// The first training budget of its challenges (what `run --lesson` trains for).
    pub fn challenge_budget(&self) -> Option<usize> {
        self.challenges.iter().find_map(|c| c.goal.budget())
    }

    /// The setup a challenge is graded in: that of the last page.
    pub fn challenge_setup(&self) -> &Setup {
        self.setup_at(self.pages.len().saturating_sub(1))
    }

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

    /// The problems `parse` reports for `x.toml` holding `text`, as printed.
    fn problems_of(text: &str) -> Vec<String> {
        let problems = parse("x.toml", text).unwrap_err();
        problems.iter().map(|p| p.to_string()).collect()
    }

    #[test]
    fn a_typo_is_reported_with_line_and_field() {
        let text = "id = \"x\"\ntitle = \"t\"\nsummary = \"s\"\norder = 1\n\n[setup]\nenv = \"Taxi-v3\"\nsed = 3\n\n[[page]]\ntitle = \"p\"\ntext = \"t\"\n";
        let shown = problems_of(text);
        assert!(
            shown
                .iter()
                .any(|s| s.starts_with("x.toml:8: setup.sed: unknown key")
                    && s.contains("did you mean `seed`")),
            "{shown:?}"
        );
    }

    #[test]
    fn a_wrong_type_is_reported_with_line_and_field() {
        let text = "id = \"x\"\ntitle = \"t\"\nsummary = \"s\"\norder = \"first\"\n\n[setup]\nenv = \"Taxi-v3\"\n\n[[page]]\ntitle = \"p\"\ntext = \"t\"\n";
        let shown = problems_of(text);
        assert!(
            shown.iter().any(|s| s.starts_with("x.toml:4: order:")),
            "{shown:?}"
        );
    }
}
