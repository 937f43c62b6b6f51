//! The tutor's screen as text: the app drawn by `crate::ui::draw` into ratatui's test
//! backend at a given size, read back cell by cell (colours and styles dropped).

use crate::app::App;
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use ratatui::buffer::{Buffer, CellWidth};

/// Draws the app at `width`x`height` and returns the screen as lines of text, trailing
/// spaces removed.
pub fn render(app: &App, width: u16, height: u16) -> String {
    let backend = TestBackend::new(width, height);
    let mut terminal = match Terminal::new(backend) {
        Ok(t) => t,
        Err(never) => match never {},
    };
    if let Err(never) = terminal.draw(|frame| crate::ui::draw(app, frame)) {
        match never {}
    }
    buffer_text(terminal.backend().buffer())
}

/// A buffer's symbols, one line per row; a wide character hides the cells it covers.
pub fn buffer_text(buffer: &Buffer) -> String {
    let width = usize::from(buffer.area.width).max(1);
    let mut out = String::with_capacity(buffer.content.len() + usize::from(buffer.area.height));
    for row in buffer.content.chunks(width) {
        let mut line = String::with_capacity(width);
        let mut hidden: usize = 0;
        for cell in row {
            if hidden == 0 {
                line.push_str(cell.symbol());
            }
            hidden = hidden.max(usize::from(cell.cell_width())).saturating_sub(1);
        }
        out.push_str(line.trim_end());
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use ratatui::buffer::Buffer;

    #[test]
    fn reads_cells_back_as_lines_without_trailing_spaces() {
        let buffer = Buffer::with_lines(["ab  ", "日本"]);
        assert_eq!(buffer_text(&buffer), "ab\n日本\n");
    }
}
