//! Finding where a field sits in a lesson file, so that every problem can be reported as
//! `FILE:LINE: field: what is wrong`. The file is parsed a second time into toml's spanned
//! document tree (`DeTable`), which keeps the byte range of every key and value.

use std::fmt;
use toml::Spanned;
use toml::de::{DeTable, DeValue};

/// One step of a path into a lesson file: a key, or an element of an array.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Seg {
    Key(String),
    Index(usize),
}

/// A path to a field, e.g. `page[3].setup.agent.settings.alpha`.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct FieldPath(pub Vec<Seg>);

impl FieldPath {
    pub fn root() -> Self {
        Self(Vec::new())
    }

    /// This path with one more key.
    pub fn key(&self, key: &str) -> Self {
        let mut segs = self.0.clone();
        segs.push(Seg::Key(key.to_string()));
        Self(segs)
    }

    /// This path with one more array index (0-based; shown 1-based).
    pub fn index(&self, index: usize) -> Self {
        let mut segs = self.0.clone();
        segs.push(Seg::Index(index));
        Self(segs)
    }
}

impl fmt::Display for FieldPath {
    /// Array elements are numbered from 1, as a teacher counts pages.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0.is_empty() {
            return write!(f, "(file)");
        }
        for (i, seg) in self.0.iter().enumerate() {
            match seg {
                Seg::Key(k) if i == 0 => write!(f, "{k}")?,
                Seg::Key(k) => write!(f, ".{k}")?,
                Seg::Index(n) => write!(f, "[{}]", n + 1)?,
            }
        }
        Ok(())
    }
}

/// The 1-based line of a byte offset.
pub fn line_of(text: &str, offset: usize) -> usize {
    let offset = offset.min(text.len());
    text.as_bytes()[..offset].iter().filter(|&&b| b == b'\n').count() + 1
}

/// A lesson file's spanned tree, for looking up where fields are.
pub struct Locator<'t> {
    text: &'t str,
    root: Option<Spanned<DeTable<'t>>>,
}

impl<'t> Locator<'t> {
    pub fn new(text: &'t str) -> Self {
        Self {
            text,
            root: DeTable::parse(text).ok(),
        }
    }

    /// The line of the deepest part of `path` present in the file: the value itself if it
    /// is there, otherwise the table that should hold it.
    pub fn line(&self, path: &FieldPath) -> Option<usize> {
        self.span(path).map(|span| line_of(self.text, span.start))
    }

    /// The line where `needle` first occurs inside the value at `path` (e.g. a placeholder
    /// inside a page's text), falling back to the value's own line.
    pub fn line_of_text_in(&self, path: &FieldPath, needle: &str) -> Option<usize> {
        let span = self.span(path)?;
        let raw = self.text.get(span.clone())?;
        match raw.find(needle) {
            Some(at) => Some(line_of(self.text, span.start + at)),
            None => Some(line_of(self.text, span.start)),
        }
    }

    fn span(&self, path: &FieldPath) -> Option<std::ops::Range<usize>> {
        let root = self.root.as_ref()?;
        let mut best = None;
        let mut table: Option<&DeTable<'_>> = Some(root.get_ref());
        let mut value: Option<&Spanned<DeValue<'_>>> = None;
        for seg in &path.0 {
            let next = match seg {
                Seg::Key(k) => {
                    let t = match (table, value) {
                        (Some(t), None) => Some(t),
                        // A lone `[[challenge]]` is named like a `[challenge]` table.
                        (_, Some(v)) => match v.get_ref().as_array() {
                            Some(items) if items.len() == 1 => items[0].get_ref().as_table(),
                            _ => v.get_ref().as_table(),
                        },
                        _ => None,
                    };
                    t.and_then(|t| t.iter().find(|(key, _)| key.get_ref() == k))
                        .map(|(key, v)| {
                            // Point at the key for tables (the header line), at the value otherwise.
                            if v.get_ref().is_table() || v.get_ref().is_array() {
                                (key.span(), v)
                            } else {
                                (v.span(), v)
                            }
                        })
                }
                Seg::Index(n) => value
                    .and_then(|v| v.get_ref().as_array())
                    .and_then(|a| a.get(*n))
                    .map(|v| (v.span(), v)),
            };
            match next {
                Some((span, v)) => {
                    best = Some(span);
                    table = None;
                    value = Some(v);
                }
                None => break,
            }
        }
        best.or(Some(0..0))
    }

    /// The path of the innermost key or element whose span holds `offset` (for toml's own
    /// errors, which carry a span but not a field name).
    pub fn path_at(&self, offset: usize) -> FieldPath {
        let mut path = FieldPath::root();
        let Some(root) = self.root.as_ref() else {
            return path;
        };
        walk_table(root.get_ref(), offset, &mut path);
        path
    }
}

fn contains(span: &std::ops::Range<usize>, offset: usize) -> bool {
    span.start <= offset && offset < span.end.max(span.start + 1)
}

/// Depth-first search for the key or value whose span holds `offset`. Table spans cover
/// only their header, so every child is searched, not just those of a containing parent.
fn walk_table(table: &DeTable<'_>, offset: usize, path: &mut FieldPath) -> bool {
    for (key, value) in table.iter() {
        path.0.push(Seg::Key(key.get_ref().to_string()));
        if contains(&key.span(), offset) || walk_value(value, offset, path) {
            return true;
        }
        path.0.pop();
    }
    false
}

fn walk_value(value: &Spanned<DeValue<'_>>, offset: usize, path: &mut FieldPath) -> bool {
    let found_below = match value.get_ref() {
        DeValue::Table(t) => walk_table(t, offset, path),
        DeValue::Array(items) => items.iter().enumerate().any(|(i, item)| {
            path.0.push(Seg::Index(i));
            let found = walk_value(item, offset, path);
            if !found {
                path.0.pop();
            }
            found
        }),
        _ => false,
    };
    found_below || contains(&value.span(), offset)
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "id = \"x\"\n\n[setup]\nenv = \"Taxi-v3\"\n\n[[page]]\ntitle = \"a\"\n\n[[page]]\ntitle = \"b\"\ntext = \"hello {alpha}\"\n";

    #[test]
    fn finds_lines_of_nested_fields() {
        let loc = Locator::new(TEXT);
        assert_eq!(loc.line(&FieldPath::root().key("id")), Some(1));
        assert_eq!(loc.line(&FieldPath::root().key("setup").key("env")), Some(4));
        let page2 = FieldPath::root().key("page").index(1);
        assert_eq!(loc.line(&page2.key("title")), Some(10));
        // A missing field points at the table that should hold it.
        assert_eq!(loc.line(&page2.key("summary")), Some(9));
        assert_eq!(loc.line_of_text_in(&page2.key("text"), "{alpha}"), Some(11));
    }

    #[test]
    fn names_the_field_at_an_offset() {
        let loc = Locator::new(TEXT);
        let offset = TEXT.find("\"b\"").unwrap();
        assert_eq!(loc.path_at(offset).to_string(), "page[2].title");
    }
}
