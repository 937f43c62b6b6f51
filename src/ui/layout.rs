//! Screen sizes: the smallest screen the tutor draws on, when a large one gives views room
//! of their own, and centring a popup.

use ratatui::layout::Rect;

/// The smallest screen the tutor draws on.
pub const MIN_WIDTH: u16 = 80;
pub const MIN_HEIGHT: u16 = 24;

/// Whether the screen has room to show the microscope below the page text instead of over
/// the views.
pub(super) fn microscope_docked(area: Rect) -> bool {
    area.width >= 150 && area.height >= 40
}

/// Whether the screen is large enough to give views room of their own beside the others
/// (the docked microscope, the ground-truth view beside the environment).
pub(super) fn large(area: Rect) -> bool {
    microscope_docked(area)
}

/// A centred rectangle of at most `w`x`h` inside `area`.
pub(super) fn centered(area: Rect, w: u16, h: u16) -> Rect {
    let w = w.min(area.width);
    let h = h.min(area.height);
    Rect {
        x: area.x + (area.width - w) / 2,
        y: area.y + (area.height - h) / 2,
        width: w,
        height: h,
    }
}
