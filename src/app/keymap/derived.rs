//! What is read from the table besides a key's action: the `?` overlay's sections, the key
//! bars, and play mode's keys.

use super::binding::{BarEntry, Context as C, KeyBar};
use super::bindings::BINDINGS;
use crate::app::key::Key;

/// The `?` overlay's sections, in the table's order: (title, [(keys, what they do)]).
pub fn help_sections() -> Vec<(&'static str, Vec<(&'static str, &'static str)>)> {
    let mut sections: Vec<(&'static str, Vec<(&'static str, &'static str)>)> = Vec::new();
    for binding in BINDINGS {
        let Some(line) = binding.help else {
            continue;
        };
        let title = binding.context.section();
        match sections.iter_mut().find(|(t, _)| *t == title) {
            Some((_, lines)) => lines.push(line),
            None => sections.push((title, vec![line])),
        }
    }
    sections
}

/// A key bar's entries in order: (keys, what).
pub fn key_bar(which: KeyBar, ascii: bool) -> Vec<(&'static str, &'static str)> {
    let mut entries: Vec<&BarEntry> = BINDINGS
        .iter()
        .flat_map(|b| b.bars.iter())
        .filter(|e| e.bar == which)
        .collect();
    entries.sort_by_key(|e| e.slot);
    entries
        .into_iter()
        .map(|e| {
            let keys = match e.ascii_keys {
                Some(keys) if ascii => keys,
                _ => e.keys,
            };
            (keys, e.what)
        })
        .collect()
}

/// One action's keys in play mode.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PlayKey {
    pub keys: Vec<Key>,
    pub action: usize,
}

impl PlayKey {
    /// The keys as the play screen writes them: `↓/j`, `p`.
    pub fn label(&self) -> String {
        self.keys
            .iter()
            .map(|k| match k {
                Key::Left => "←".to_string(),
                Key::Right => "→".to_string(),
                Key::Up => "↑".to_string(),
                Key::Down => "↓".to_string(),
                other => other.to_string(),
            })
            .collect::<Vec<_>>()
            .join("/")
    }
}

/// An arrow and its vi letter for an action named as a direction.
fn direction_keys(name: &str) -> Option<[Key; 2]> {
    match name.to_ascii_lowercase().as_str() {
        "left" | "west" => Some([Key::Left, Key::Char('h')]),
        "right" | "east" => Some([Key::Right, Key::Char('l')]),
        "up" | "north" => Some([Key::Up, Key::Char('k')]),
        "down" | "south" => Some([Key::Down, Key::Char('j')]),
        _ => None,
    }
}

/// Play mode's keys for an environment's actions: a direction (Left/Right/Up/Down,
/// West/East/North/South) takes its arrow and vi letter; any other action the first
/// letter of its name that no other key of play mode has. Digits work besides (see
/// [`BINDINGS`]); an action left without a letter has only its digit.
pub fn play_keys(action_names: &[&str]) -> Vec<PlayKey> {
    let mut taken: Vec<Key> = BINDINGS
        .iter()
        .filter(|b| matches!(b.context, C::Play | C::Everywhere | C::Always))
        .flat_map(|b| b.keys.iter().map(|(k, _)| *k))
        .chain("hjkl".chars().map(Key::Char))
        .collect();
    action_names
        .iter()
        .enumerate()
        .filter_map(|(action, name)| {
            let keys = match direction_keys(name) {
                Some(keys) => keys.to_vec(),
                None => {
                    let letter = name
                        .chars()
                        .filter(|c| c.is_ascii_alphabetic())
                        .map(|c| Key::Char(c.to_ascii_lowercase()))
                        .find(|k| !taken.contains(k))?;
                    vec![letter]
                }
            };
            taken.extend(keys.iter().copied());
            Some(PlayKey { keys, action })
        })
        .collect()
}
