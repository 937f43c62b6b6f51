//! [`ScrollLimit`]: how far a scrolling text can go, as the screen last drew it.

/// How far a scrolling text can go, as the screen last drew it: only the screen knows the
/// width the text wraps to. Until it is drawn (scripts, tests that never draw) any scroll
/// up to [`ScrollLimit::UNDRAWN`] is kept.
#[derive(Debug, Default)]
pub struct ScrollLimit(std::cell::Cell<Option<u16>>);

impl ScrollLimit {
    pub const UNDRAWN: u16 = 200;

    pub fn set(&self, max: u16) {
        self.0.set(Some(max));
    }

    /// `wanted`, no further than the text goes.
    pub fn clamp(&self, wanted: u16) -> u16 {
        wanted.min(self.0.get().unwrap_or(Self::UNDRAWN))
    }
}
