//! Reading lesson files: a file's text into a checked [`Lesson`] with every problem at
//! its line, a folder's files, and finding a lesson by id.

use super::check::{self, validate};
use super::locate::{self, FieldPath};
use super::model::Lesson;
use super::passes;
use super::problem::{LessonError, Problem};
use std::path::{Path, PathBuf};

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
pub(super) fn deserialize(file_name: &str, text: &str) -> (Option<Lesson>, Vec<Problem>, Vec<FieldPath>) {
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

pub(super) fn sort(lessons: &mut [Lesson]) {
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

#[cfg(test)]
mod tests {
    use super::*;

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
