//! Lesson text for wrapping panes: a lesson file's hard-wrapped lines joined back into
//! their paragraphs.

use super::Theme;
use ratatui::text::Line;

/// Text from a lesson file as lines for a wrapping paragraph: hard-wrapped lines are
/// joined into their paragraphs (a `Line` does not break at a newline, it would glue the
/// words together).
pub(super) fn paragraphs(text: &str, th: &Theme) -> Vec<Line<'static>> {
    reflow(&th.text(text)).into_iter().map(Line::raw).collect()
}

fn is_bullet(line: &str) -> bool {
    let t = line.trim_start();
    t.starts_with("• ") || t.starts_with("- ") || t.starts_with("* ")
}

/// Joins a page's hard-wrapped lines into paragraphs (blank lines separate them) so the
/// pane wraps them to its own width; indented lines (formulas, tables) stay as written.
pub(super) fn reflow(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut paragraph: Vec<&str> = Vec::new();
    let flush = |paragraph: &mut Vec<&str>, out: &mut Vec<String>| {
        if !paragraph.is_empty() {
            out.push(paragraph.join(" "));
            paragraph.clear();
        }
    };
    for line in text.lines() {
        if line.trim().is_empty() {
            flush(&mut paragraph, &mut out);
            out.push(String::new());
        } else if (line.starts_with(' ') || line.starts_with('\t'))
            && paragraph.first().is_some_and(|first| is_bullet(first))
        {
            // An indented continuation of a bulleted item joins it.
            paragraph.push(line.trim());
        } else if line.starts_with(' ') || line.starts_with('\t') {
            flush(&mut paragraph, &mut out);
            out.push(line.to_string());
        } else if is_bullet(line) {
            flush(&mut paragraph, &mut out);
            paragraph.push(line.trim_end());
        } else {
            paragraph.push(line.trim_end());
        }
    }
    flush(&mut paragraph, &mut out);
    out
}

#[cfg(test)]
mod tests {
    use super::reflow;

    #[test]
    fn reflows_paragraphs_and_keeps_indented_lines() {
        let text = "one\ntwo\n\n  Q(s,a) ← r\nthree\n• a\n  b\n• c";
        assert_eq!(
            reflow(text),
            vec!["one two", "", "  Q(s,a) ← r", "three", "• a b", "• c"]
        );
    }
}
