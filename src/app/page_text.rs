//! A lesson page's text with its `{placeholders}` filled, once per change.

use super::state::{App, PageKey};
use crate::plain::format_number;
use crate::train::snapshot::Snapshot;

impl App {
    /// The lesson page's text with `{placeholders}` replaced by live numbers. Filled once
    /// per change (of page, snapshot or environment arguments), not once per frame: a long
    /// page would otherwise be filled again at every frame and every scroll.
    pub fn page_text(&self) -> std::rc::Rc<str> {
        let Some(lesson) = self.lesson.as_ref() else {
            return std::rc::Rc::from("");
        };
        let key = PageKey {
            lesson: lesson.lesson.id.clone(),
            page: lesson.page,
            version: lesson.snapshot.version,
            env_args: lesson.spec.env_args().to_vec(),
        };
        let mut cache = self.page_cache.borrow_mut();
        if let Some((cached, text)) = cache.as_ref()
            && *cached == key
        {
            return text.clone();
        }
        let text = &lesson.lesson.pages[lesson.page].text;
        let filled: std::rc::Rc<str> =
            fill_placeholders(text, &lesson.snapshot, lesson.spec.env_args()).into();
        self.page_fills.set(self.page_fills.get() + 1);
        *cache = Some((key, filled.clone()));
        filled
    }
}

/// Fills `{placeholders}` with live numbers: metrics, settings, `env.NAME` arguments.
pub fn fill_placeholders(text: &str, snapshot: &Snapshot, env_args: &[(String, String)]) -> String {
    crate::lesson::text::render(text, |name| {
        if let Some(arg) = name.strip_prefix("env.") {
            return env_args.iter().find(|(k, _)| k == arg).map(|(_, v)| v.clone());
        }
        snapshot
            .metric(name)
            .map(format_number)
            .or_else(|| snapshot.param(name).map(|v| v.to_string()))
    })
}
