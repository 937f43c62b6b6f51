//! What a row of the key table is: a [`Binding`] of keys to actions in a [`Context`], with
//! its help line and its [`KeyBar`] entries.

use crate::app::action::Action;
use crate::app::key::Key;

/// Where a binding acts. A key is looked up in the contexts active at the moment, in the
/// order [`active_contexts`](super::active_contexts) gives; the first context that binds
/// it wins.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Context {
    /// Even while typing (Ctrl-C).
    Always,
    /// Every screen, unless an overlay or a typing box takes the key first.
    Everywhere,
    Menu,
    /// The lesson screen, whichever pane has the focus.
    Lesson,
    /// The lesson screen with the hyperparameters focused (looked up before `Lesson`).
    Panel,
    /// Typing a hyperparameter's value: printable keys are typed.
    Editing,
    /// Typing the challenge's answer: printable keys are typed.
    Answer,
    /// The `?` overlay itself.
    HelpOverlay,
    Microscope,
    /// The microscope on a planner page: the cell it explains.
    Cursor,
    Challenge,
    Hints,
    /// A popup that can scroll with the arrows (the microscope off planner pages).
    Scrolling,
    /// The terminal is too small to draw on: only quit and help act.
    TooSmall,
    /// Play mode (the environment's own action keys come first, see
    /// [`play_keys`](super::play_keys)).
    Play,
    /// The comparison view, choosing what to compare.
    CompareForm,
    /// The comparison view, its runs under way or ended.
    CompareRuns,
}

impl Context {
    /// The `?` overlay's section for this context's keys.
    pub fn section(self) -> &'static str {
        match self {
            Context::Always | Context::Everywhere => "Everywhere",
            Context::Menu => "Menu",
            Context::Lesson => "Lesson",
            Context::Panel | Context::Editing => "Hyperparameters (after Tab)",
            Context::Microscope | Context::Cursor => "Microscope",
            Context::Play => "Play",
            Context::HelpOverlay => "Help",
            Context::Answer | Context::Challenge => "Challenge",
            Context::Hints => "Hints",
            Context::Scrolling => "Microscope",
            Context::TooSmall => "Everywhere",
            Context::CompareForm | Context::CompareRuns => "Comparison (x on a training page)",
        }
    }

    /// What a key no binding of the moment takes does: an overlay closes on it.
    pub(super) fn otherwise(self) -> Option<Action> {
        match self {
            Context::HelpOverlay | Context::Microscope | Context::Challenge | Context::Hints => {
                Some(Action::CloseOverlay)
            }
            _ => None,
        }
    }
}

/// The key bars at the bottom of the screens.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KeyBar {
    Menu,
    /// The lesson screen with the page focused.
    Text,
    /// The lesson screen with the hyperparameters focused.
    Panel,
    /// While a value is typed.
    Editing,
    Play,
    CompareForm,
    CompareRuns,
}

/// One entry of a key bar.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BarEntry {
    pub bar: KeyBar,
    /// Its place in the bar: the most used keys come first, and the bar drops entries
    /// from the end when the screen is narrow.
    pub slot: u8,
    /// The keys as the bar writes them.
    pub keys: &'static str,
    /// The keys in `--ascii` mode, where the theme's own spelling would not read well.
    pub ascii_keys: Option<&'static str>,
    pub what: &'static str,
}

/// Some keys, what each does in a context, and how the help and the key bars show them.
#[derive(Clone, Debug, PartialEq)]
pub struct Binding {
    pub context: Context,
    pub keys: &'static [(Key, Action)],
    /// The `?` overlay's line: the keys as written and what they do. `None` for keys the
    /// overlays and typing boxes name on their own.
    pub help: Option<(&'static str, &'static str)>,
    pub bars: &'static [BarEntry],
}
