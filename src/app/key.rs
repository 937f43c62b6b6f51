//! The app's own key type. The terminal driver (`tui.rs`) converts crossterm events into
//! [`Key`]s and the script mode converts names such as `space` or `ctrl-c`, so the app
//! never sees a terminal type.

use std::fmt;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Key {
    Char(char),
    Ctrl(char),
    Enter,
    Esc,
    Tab,
    BackTab,
    Backspace,
    Delete,
    Up,
    Down,
    Left,
    Right,
    PageUp,
    PageDown,
    Home,
    End,
}

/// The key names the script mode accepts, besides single characters.
pub const KEY_NAMES: &[&str] = &[
    "space",
    "enter",
    "esc",
    "tab",
    "backtab",
    "backspace",
    "delete",
    "up",
    "down",
    "left",
    "right",
    "pageup",
    "pagedown",
    "home",
    "end",
    "ctrl-X",
];

impl Key {
    /// Parses a key name as scripts write it: `space`, `enter`, `ctrl-c`, `a`, `?`, `+`.
    pub fn parse(name: &str) -> Result<Key, String> {
        let lower = name.to_ascii_lowercase();
        let key = match lower.as_str() {
            "space" => Key::Char(' '),
            "enter" | "return" => Key::Enter,
            "esc" | "escape" => Key::Esc,
            "tab" => Key::Tab,
            "backtab" | "shift-tab" => Key::BackTab,
            "backspace" => Key::Backspace,
            "delete" | "del" => Key::Delete,
            "up" => Key::Up,
            "down" => Key::Down,
            "left" => Key::Left,
            "right" => Key::Right,
            "pageup" | "pgup" => Key::PageUp,
            "pagedown" | "pgdn" => Key::PageDown,
            "home" => Key::Home,
            "end" => Key::End,
            _ => {
                let mut chars = name.chars();
                match (chars.next(), chars.next()) {
                    (Some(c), None) => Key::Char(c),
                    _ => match lower.strip_prefix("ctrl-").or_else(|| lower.strip_prefix("c-")) {
                        Some(rest) if rest.chars().count() == 1 => {
                            Key::Ctrl(rest.chars().next().expect("one char"))
                        }
                        _ => {
                            return Err(format!(
                                "unknown key `{name}`: a key is one character or one of {}",
                                KEY_NAMES.join(", ")
                            ));
                        }
                    },
                }
            }
        };
        Ok(key)
    }
}

impl fmt::Display for Key {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Key::Char(' ') => write!(f, "space"),
            Key::Char(c) => write!(f, "{c}"),
            Key::Ctrl(c) => write!(f, "ctrl-{c}"),
            Key::Enter => write!(f, "enter"),
            Key::Esc => write!(f, "esc"),
            Key::Tab => write!(f, "tab"),
            Key::BackTab => write!(f, "backtab"),
            Key::Backspace => write!(f, "backspace"),
            Key::Delete => write!(f, "delete"),
            Key::Up => write!(f, "up"),
            Key::Down => write!(f, "down"),
            Key::Left => write!(f, "left"),
            Key::Right => write!(f, "right"),
            Key::PageUp => write!(f, "pageup"),
            Key::PageDown => write!(f, "pagedown"),
            Key::Home => write!(f, "home"),
            Key::End => write!(f, "end"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_names_and_round_trips() {
        assert_eq!(Key::parse("space"), Ok(Key::Char(' ')));
        assert_eq!(Key::parse("ctrl-c"), Ok(Key::Ctrl('c')));
        assert_eq!(Key::parse("?"), Ok(Key::Char('?')));
        assert_eq!(Key::parse("H"), Ok(Key::Char('H')));
        for k in [
            Key::Enter,
            Key::Ctrl('c'),
            Key::Char('n'),
            Key::PageDown,
            Key::Char(' '),
        ] {
            assert_eq!(Key::parse(&k.to_string()), Ok(k));
        }
        let err = Key::parse("spce").unwrap_err();
        assert!(err.contains("spce") && err.contains("space"), "{err}");
    }
}
