//! The screen: a pure function of the [`App`]. `draw` picks the screen and the overlay;
//! each view draws its own region.

use super::layout::{MIN_HEIGHT, MIN_WIDTH, large, microscope_docked};
use super::{Theme, challenge, compare, lesson, menu, overlays, play};
use crate::app::{App, Overlay, Screen};
use ratatui::Frame;
use ratatui::layout::{Alignment, Constraint, Layout, Rect};
use ratatui::text::Line;
use ratatui::widgets::{Paragraph, Wrap};

pub fn theme(app: &App) -> Theme {
    Theme {
        color: app.color,
        ascii: app.ascii,
    }
}

/// Draws the whole screen.
pub fn draw(app: &App, frame: &mut Frame) {
    let area = frame.area();
    let th = theme(app);
    let too_small = area.width < MIN_WIDTH || area.height < MIN_HEIGHT;
    app.too_small.set(too_small);
    app.large_screen.set(large(area));
    if too_small {
        render_too_small(frame, area, &th);
    } else {
        draw_screen(app, frame, area, &th);
    }
    if th.ascii {
        asciify(frame.buffer_mut());
    }
}

/// The screen and its overlay, on a terminal large enough for them.
fn draw_screen(app: &App, frame: &mut Frame, area: Rect, th: &Theme) {
    let th = *th;
    if app.play.is_some() {
        play::render(frame, area, app, &th);
    } else {
        match app.screen {
            Screen::Menu => menu::render(frame, area, app, &th),
            Screen::Lesson => match app.compare_view() {
                Some(view) => compare::render(frame, area, app, view, &th),
                None => lesson::render(frame, area, app, &th),
            },
            Screen::Play => {}
        }
    }
    match app.overlay {
        Some(Overlay::Help) => overlays::render_help(frame, area, app.help_scroll, &th),
        // Docked beside the page on large screens (drawn by the lesson screen).
        Some(Overlay::Microscope) if microscope_docked(area) && app.play.is_none() => {}
        Some(Overlay::Microscope) => overlays::render_microscope(frame, area, app, &th),
        Some(Overlay::Challenge) => challenge::render_challenge(frame, area, app, &th),
        Some(Overlay::Hints) => challenge::render_hints(frame, area, app, &th),
        None => {}
    }
}

/// The last word of `--ascii`: any glyph that is still not ASCII (a symbol in lesson text,
/// a widget's own border) becomes its nearest ASCII character. Most text is spelled out in
/// ASCII before it is drawn ([`Theme::text`]); this catches the rest, one cell at a time.
fn asciify(buffer: &mut ratatui::buffer::Buffer) {
    let area = buffer.area;
    for y in area.top()..area.bottom() {
        for x in area.left()..area.right() {
            let cell = &mut buffer[(x, y)];
            if cell.symbol().is_ascii() {
                continue;
            }
            let c = cell.symbol().chars().next().unwrap_or(' ');
            let replacement = match c {
                '─' | '━' | '═' | '−' | '–' | '—' | '╌' => '-',
                '│' | '┃' | '║' | '╎' => '|',
                '┌' | '┐' | '└' | '┘' | '╭' | '╮' | '╰' | '╯' | '├' | '┤' | '┬' | '┴' | '┼' => {
                    '+'
                }
                '·' | '•' | '…' | '×' => '.',
                '←' | '≤' | '‹' => '<',
                '→' | '≥' | '›' => '>',
                '↑' => '^',
                '↓' => 'v',
                '✓' => 'v',
                '★' => '*',
                '█' | '▇' | '▆' | '▅' => '#',
                '▄' | '▃' => '=',
                '▂' | '▁' => '.',
                '°' => 'o',
                '±' => '~',
                'α' => 'a',
                'β' => 'b',
                'γ' => 'g',
                'δ' | 'Δ' => 'd',
                'ε' => 'e',
                'θ' => 't',
                'π' => 'p',
                'Σ' | '∑' => 'S',
                '’' | '‘' | '′' => '\'',
                '“' | '”' => '"',
                '\u{2800}' => ' ',
                c if ('\u{2801}'..='\u{28ff}').contains(&c) => '.',
                _ => '?',
            };
            cell.set_char(replacement);
        }
    }
}

fn render_too_small(frame: &mut Frame, area: Rect, th: &Theme) {
    let text = vec![
        Line::styled("Please enlarge the terminal", th.warn()),
        Line::raw(format!("to at least {MIN_WIDTH}x{MIN_HEIGHT}")),
        Line::raw(format!("(now {}x{})", area.width, area.height)),
        Line::raw("q quits · other keys wait"),
    ];
    let top = area.height.saturating_sub(text.len() as u16) / 2;
    let [_, middle] = Layout::vertical([Constraint::Length(top), Constraint::Min(0)]).areas(area);
    frame.render_widget(
        Paragraph::new(text)
            .alignment(Alignment::Center)
            .wrap(Wrap { trim: true }),
        middle,
    );
}
