//! Text on its way to a terminal as plain output (`lessons`, `progress`, error messages).
//! Lesson titles and ids, file names and values the user typed can hold control characters;
//! written raw, `ESC ]0;…BEL` retitles the window and `ESC[2J` clears the screen. Every such
//! character is shown escaped instead (`\u{1b}`), so what is printed is what the file says.

use std::borrow::Cow;

/// Whether `c` would act on the terminal instead of being shown: control characters other
/// than newline and tab, and the bidirectional overrides that reorder what follows them.
fn acts_on_terminal(c: char) -> bool {
    (c.is_control() && c != '\n' && c != '\t')
        || matches!(c, '\u{200e}' | '\u{200f}' | '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}')
}

/// `text` with every character that would act on the terminal written as `\u{..}`.
pub fn printable(text: &str) -> Cow<'_, str> {
    if !text.chars().any(acts_on_terminal) {
        return Cow::Borrowed(text);
    }
    let mut out = String::with_capacity(text.len() + 8);
    for c in text.chars() {
        if acts_on_terminal(c) {
            out.extend(c.escape_unicode());
        } else {
            out.push(c);
        }
    }
    Cow::Owned(out)
}

/// An error message as printed: [`printable`], with every number longer than 24 digits
/// (serde writes the float `1e300` with all of its 301) in scientific notation, `1e300`.
pub fn message(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(start) = rest.find(|c: char| c.is_ascii_digit()) {
        out.push_str(&rest[..start]);
        let digits = &rest[start..];
        let end = digits
            .find(|c: char| !(c.is_ascii_digit() || c == '.'))
            .unwrap_or(digits.len());
        let number = &digits[..end];
        match number.parse::<f64>() {
            Ok(x) if number.chars().filter(char::is_ascii_digit).count() > 24 => {
                out.push_str(&format!("{x:e}"));
            }
            _ => out.push_str(number),
        }
        rest = &digits[end..];
    }
    out.push_str(rest);
    printable(&out).into_owned()
}

/// A number as the tutor shows it: up to 4 significant decimals, no float noise.
pub fn format_number(x: f64) -> String {
    if x == 0.0 {
        return "0".to_string();
    }
    if x.abs() < 1e-3 || x.abs() >= 1e6 {
        let s = format!("{x:.2e}");
        return s.replace(".00e", "e");
    }
    let digits = (4 - x.abs().log10().floor() as i32 - 1).clamp(0, 6) as usize;
    let s = format!("{x:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// `n` and a noun, singular for one: "1 episode", "2 episodes", "0 sweeps".
pub fn count(n: impl std::fmt::Display, noun: &str) -> String {
    let n = n.to_string();
    if n == "1" {
        format!("1 {noun}")
    } else {
        format!("{n} {noun}s")
    }
}

/// How many terminal columns `text` takes (wide characters count two, combining marks none).
pub fn width(text: &str) -> usize {
    ratatui::text::Span::raw(text).width()
}

/// `text` followed by spaces up to `columns` display columns (nothing added past them).
pub fn pad(text: &str, columns: usize) -> String {
    format!("{text}{}", " ".repeat(columns.saturating_sub(width(text))))
}

/// Whether colour may be written to stdout: it is a terminal, and [`no_color`] is false.
pub fn colour_on_stdout() -> bool {
    use std::io::IsTerminal;
    std::io::stdout().is_terminal() && !no_color()
}

/// Whether the user asked for no colour: `NO_COLOR` set to a non-empty value
/// (https://no-color.org). The one rule for the CLI's output and the tutor's screens.
pub fn no_color() -> bool {
    std::env::var_os("NO_COLOR").is_some_and(|v| !v.is_empty())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_numbers_without_float_noise() {
        assert_eq!(format_number(0.30000000000000004), "0.3");
        assert_eq!(format_number(0.99), "0.99");
        assert_eq!(format_number(1e-10), "1e-10");
        assert_eq!(format_number(-12.5), "-12.5");
        assert_eq!(format_number(1234.5678), "1235");
    }

    #[test]
    fn long_numbers_in_messages_are_shortened() {
        let huge = format!("floating point `1{}.0`, expected", "0".repeat(300));
        assert_eq!(message(&huge), "floating point `1e300`, expected");
        let kept = "seed 18446744073709551615 at 1.5, line 3.";
        assert_eq!(message(kept), kept);
        assert_eq!(message("a\u{1b}b"), "a\\u{1b}b");
    }

    #[test]
    fn counts_and_columns() {
        assert_eq!(count(1, "episode"), "1 episode");
        assert_eq!(count(0usize, "sweep"), "0 sweeps");
        assert_eq!(count(12u64, "step"), "12 steps");
        assert_eq!(pad("γ", 3), "γ  ");
        assert_eq!(pad("日本", 5), "日本 ");
        assert_eq!(pad("toolong", 3), "toolong");
    }

    #[test]
    fn escape_sequences_are_shown_not_obeyed() {
        assert_eq!(
            printable("a\u{1b}]0;owned\u{7}\u{1b}[2Jb"),
            "a\\u{1b}]0;owned\\u{7}\\u{1b}[2Jb"
        );
        assert_eq!(printable("x\ry\u{202e}z"), "x\\u{d}y\\u{202e}z");
        assert!(matches!(
            printable("Taxi: 500 states\n\tγ = 0.9 ✓"),
            Cow::Borrowed(_)
        ));
    }
}
