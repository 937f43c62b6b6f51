//! Colours and glyphs. Colours are chosen to read on light and dark backgrounds (no fixed
//! foreground on the default background other than the terminal's own), and every meaning
//! colour carries is also carried by a glyph or a number. `NO_COLOR` drops colour;
//! `--ascii` drops non-ASCII glyphs.

use ratatui::style::{Color, Modifier, Style};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Theme {
    pub color: bool,
    pub ascii: bool,
}

impl Theme {
    fn fg(&self, color: Color) -> Style {
        if self.color {
            Style::new().fg(color)
        } else {
            Style::new()
        }
    }

    pub fn plain(&self) -> Style {
        Style::new()
    }

    pub fn title(&self) -> Style {
        self.fg(Color::Cyan).add_modifier(Modifier::BOLD)
    }

    pub fn accent(&self) -> Style {
        self.fg(Color::Magenta).add_modifier(Modifier::BOLD)
    }

    pub fn dim(&self) -> Style {
        if self.color {
            Style::new().add_modifier(Modifier::DIM)
        } else {
            Style::new()
        }
    }

    pub fn key(&self) -> Style {
        self.fg(Color::Cyan).add_modifier(Modifier::BOLD)
    }

    pub fn good(&self) -> Style {
        self.fg(Color::Green).add_modifier(Modifier::BOLD)
    }

    pub fn bad(&self) -> Style {
        self.fg(Color::Red).add_modifier(Modifier::BOLD)
    }

    /// Yellow text is unreadable on light backgrounds, so warnings are magenta (and bold).
    pub fn warn(&self) -> Style {
        self.fg(Color::Magenta).add_modifier(Modifier::BOLD)
    }

    pub fn selected(&self) -> Style {
        Style::new().add_modifier(Modifier::REVERSED | Modifier::BOLD)
    }

    pub fn focused_border(&self) -> Style {
        self.fg(Color::Cyan).add_modifier(Modifier::BOLD)
    }

    /// A cell's background on a value ramp (0 = worst, 1 = best), with a foreground that
    /// contrasts with it whatever the terminal's own colours.
    pub fn ramp(&self, t: f64) -> Style {
        if !self.color {
            return Style::new();
        }
        let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { 0.5 };
        // From a dark red through grey-brown to a dark green: both ends carry white text.
        const RAMP: [u8; 7] = [52, 88, 94, 58, 22, 28, 34];
        let i = (t * (RAMP.len() - 1) as f64).round() as usize;
        Style::new().bg(Color::Indexed(RAMP[i])).fg(Color::Indexed(255))
    }

    pub fn agent(&self) -> Style {
        if self.color {
            Style::new()
                .bg(Color::Yellow)
                .fg(Color::Black)
                .add_modifier(Modifier::BOLD)
        } else {
            Style::new().add_modifier(Modifier::REVERSED | Modifier::BOLD)
        }
    }

    pub fn taxi_full(&self) -> Style {
        if self.color {
            Style::new()
                .bg(Color::Green)
                .fg(Color::Black)
                .add_modifier(Modifier::BOLD)
        } else {
            Style::new().add_modifier(Modifier::REVERSED | Modifier::BOLD)
        }
    }

    pub fn passenger(&self) -> Style {
        self.fg(Color::Blue).add_modifier(Modifier::BOLD)
    }

    pub fn destination(&self) -> Style {
        self.fg(Color::Magenta).add_modifier(Modifier::BOLD)
    }

    pub fn hole(&self) -> Style {
        self.fg(Color::Blue)
    }

    pub fn highlight_written(&self) -> Style {
        Style::new().add_modifier(Modifier::BOLD | Modifier::UNDERLINED)
    }

    // ---- glyphs ---------------------------------------------------------------------

    pub fn arrow(&self, action: usize) -> &'static str {
        match (self.ascii, action) {
            (false, 0) => "←",
            (false, 1) => "↓",
            (false, 2) => "→",
            (false, 3) => "↑",
            (true, 0) => "<",
            (true, 1) => "v",
            (true, 2) => ">",
            (true, 3) => "^",
            _ => "?",
        }
    }

    pub fn border(&self) -> ratatui::symbols::border::Set<'static> {
        if self.ascii {
            ratatui::symbols::border::Set {
                top_left: "+",
                top_right: "+",
                bottom_left: "+",
                bottom_right: "+",
                vertical_left: "|",
                vertical_right: "|",
                horizontal_top: "-",
                horizontal_bottom: "-",
            }
        } else {
            ratatui::symbols::border::ROUNDED
        }
    }

    /// Replaces the non-ASCII characters lesson text uses with ASCII spellings.
    pub fn text(&self, text: &str) -> String {
        if !self.ascii {
            return text.to_string();
        }
        let mut out = String::with_capacity(text.len());
        for c in text.chars() {
            match c {
                'α' => out.push_str("alpha"),
                'β' => out.push_str("beta"),
                'γ' => out.push_str("gamma"),
                'δ' => out.push_str("delta"),
                'ε' => out.push_str("eps"),
                'θ' => out.push_str("theta"),
                'π' => out.push_str("pi"),
                'Σ' | '∑' => out.push_str("sum"),
                '←' => out.push_str("<-"),
                '→' => out.push_str("->"),
                '↑' => out.push('^'),
                '↓' => out.push('v'),
                '·' | '×' => out.push('*'),
                '−' | '–' | '—' => out.push('-'),
                '≥' => out.push_str(">="),
                '≤' => out.push_str("<="),
                '≈' => out.push('~'),
                '±' => out.push_str("+/-"),
                '…' => out.push_str("..."),
                '’' | '‘' => out.push('\''),
                '“' | '”' => out.push('"'),
                '✓' => out.push('v'),
                '★' => out.push('*'),
                '•' => out.push('*'),
                '′' | '\u{307}' => out.push('\''),
                'ẋ' => out.push_str("x'"),
                '°' => out.push_str("deg"),
                c if c.is_ascii() => out.push(c),
                _ => out.push('?'),
            }
        }
        out
    }
}

/// The marks the screens draw, one a line: the mark and the ASCII stand-in `--ascii` draws.
macro_rules! marks {
    ($($name:ident: $unicode:literal, $ascii:literal;)*) => {
        impl Theme {
            $(
                pub fn $name(&self) -> &'static str {
                    if self.ascii { $ascii } else { $unicode }
                }
            )*
        }
    };
}

marks! {
    done_mark: "✓", "v";
    star_mark: "★", "*";
    dot: "·", ".";
    bar_full: "█", "#";
    pointer: "›", ">";
    bullet: "•", "*";
    running: "▶", ">";
    paused: "⏸", "||";
}
