//! The table itself: every key binding of the tutor, with its help line and key-bar
//! entries. See the parent module for how it is read.

use super::binding::{BarEntry, Binding, Context, KeyBar};
use crate::app::action::Action;
use crate::app::key::Key;

const fn bind(
    context: Context,
    keys: &'static [(Key, Action)],
    help: (&'static str, &'static str),
) -> Binding {
    Binding {
        context,
        keys,
        help: Some(help),
        bars: &[],
    }
}

/// Keys that are not listed in the `?` overlay.
const fn unlisted(context: Context, keys: &'static [(Key, Action)]) -> Binding {
    Binding {
        context,
        keys,
        help: None,
        bars: &[],
    }
}

impl Binding {
    const fn shown(mut self, bars: &'static [BarEntry]) -> Binding {
        self.bars = bars;
        self
    }
}

const fn bar(bar: KeyBar, slot: u8, keys: &'static str, what: &'static str) -> BarEntry {
    BarEntry {
        bar,
        slot,
        keys,
        ascii_keys: None,
        what,
    }
}

use Action as A;
use Context as C;
use Key as K;
use KeyBar as B;

/// The challenge window's own keys, whether or not it takes typing: the lesson's other
/// challenges.
const CHALLENGE_STEPS: &[(Key, Action)] = &[(K::Left, A::StepChallenge(-1)), (K::Right, A::StepChallenge(1))];

/// The keys that scroll a popup which is longer than the screen.
const SCROLL_KEYS: &[(Key, Action)] = &[
    (K::Up, A::OverlayScroll(-1)),
    (K::Down, A::OverlayScroll(1)),
    (K::PageUp, A::OverlayScroll(-5)),
    (K::PageDown, A::OverlayScroll(5)),
];

/// Every binding. The `?` overlay lists the listed ones section by section, in this order.
pub static BINDINGS: &[Binding] = &[
    bind(
        C::Everywhere,
        &[(K::Char('?'), A::ToggleHelp)],
        ("?", "this help (↑↓ scroll, other keys close)"),
    )
    .shown(&[
        bar(B::Menu, 2, "?", "help"),
        bar(B::Text, 9, "?", "help"),
        bar(B::Panel, 5, "?", "help"),
        bar(B::Play, 2, "?", "help"),
        bar(B::CompareForm, 5, "?", "help"),
        bar(B::CompareRuns, 5, "?", "help"),
    ]),
    bind(
        C::Everywhere,
        &[(K::Esc, A::Back), (K::Char('q'), A::Back)],
        ("Esc / q", "back (the menu: quit)"),
    )
    .shown(&[
        bar(B::Menu, 3, "q", "quit"),
        bar(B::Text, 10, "q", "back"),
        bar(B::Play, 3, "Esc", "stop playing"),
        bar(B::CompareForm, 4, "Esc", "back to the page"),
        bar(B::CompareRuns, 0, "Esc", "cancel / back"),
    ]),
    bind(
        C::Always,
        &[(K::Ctrl('c'), A::Quit)],
        ("Ctrl-C", "quit from anywhere"),
    ),
    bind(
        C::Menu,
        &[
            (K::Up, A::MenuUp),
            (K::Char('k'), A::MenuUp),
            (K::Down, A::MenuDown),
            (K::Char('j'), A::MenuDown),
        ],
        ("↑↓ / j k", "choose a lesson"),
    )
    .shown(&[BarEntry {
        ascii_keys: Some("up/down"),
        ..bar(B::Menu, 0, "↑↓", "choose")
    }]),
    bind(
        C::Menu,
        &[
            (K::Enter, A::OpenSelected),
            (K::Right, A::OpenSelected),
            (K::Char('l'), A::OpenSelected),
        ],
        ("Enter", "open it"),
    )
    .shown(&[bar(B::Menu, 1, "Enter", "open")]),
    bind(
        C::Lesson,
        &[
            (K::Left, A::PrevPage),
            (K::Char('h'), A::PrevPage),
            (K::Right, A::NextPage),
            (K::Char('l'), A::NextPage),
            (K::PageUp, A::PrevPage),
            (K::PageDown, A::NextPage),
        ],
        ("← → / h l", "previous / next page (also PgUp PgDn)"),
    )
    .shown(&[bar(B::Text, 1, "←→", "page")]),
    bind(
        C::Lesson,
        &[(K::Home, A::FirstPage)],
        ("Home", "back to page 1 (a lesson reopens at your furthest page)"),
    ),
    bind(
        C::Lesson,
        &[
            (K::Up, A::ScrollUp),
            (K::Char('k'), A::ScrollUp),
            (K::Down, A::ScrollDown),
            (K::Char('j'), A::ScrollDown),
        ],
        ("↑ ↓ / j k", "scroll the page"),
    ),
    bind(
        C::Lesson,
        &[(K::Char(' '), A::ToggleRun)],
        ("Space", "run / pause training"),
    )
    .shown(&[
        bar(B::Text, 0, "Space", "run/pause"),
        bar(B::Panel, 4, "Space", "run/pause"),
    ]),
    bind(
        C::Lesson,
        &[(K::Char('n'), A::StepOnce)],
        ("n", "one step (one sweep) and the update microscope"),
    )
    .shown(&[bar(B::Text, 2, "n", "step")]),
    bind(
        C::Lesson,
        &[
            (K::Char('+'), A::Faster),
            (K::Char('='), A::Faster),
            (K::Char('-'), A::Slower),
            (K::Char('_'), A::Slower),
        ],
        ("+ / -", "faster / slower"),
    )
    .shown(&[bar(B::Text, 7, "+/-", "speed")]),
    bind(
        C::Lesson,
        &[(K::Char('f'), A::FullSpeed)],
        ("f", "full speed (again: back to 30/s)"),
    ),
    bind(
        C::Lesson,
        &[(K::Char('x'), A::OpenCompare)],
        ("x", "compare settings over many seeds"),
    )
    .shown(&[bar(B::Text, 6, "x", "compare")]),
    bind(
        C::Lesson,
        &[(K::Tab, A::ToggleFocus), (K::BackTab, A::ToggleFocus)],
        ("Tab", "focus the hyperparameters"),
    )
    .shown(&[bar(B::Text, 5, "Tab", "params")]),
    bind(
        C::Lesson,
        &[(K::Char('r'), A::ResetAgent)],
        ("r", "reset the agent"),
    ),
    bind(
        C::Lesson,
        &[(K::Char('p'), A::EnterPlay)],
        ("p", "play the environment yourself"),
    )
    .shown(&[bar(B::Text, 3, "p", "play")]),
    bind(
        C::Lesson,
        &[(K::Char('g'), A::Evaluate)],
        ("g", "greedy evaluation (last page: grades the challenge)"),
    )
    .shown(&[bar(B::Text, 8, "g", "eval")]),
    bind(
        C::Lesson,
        &[(K::Char('c'), A::OpenChallenge)],
        ("c", "the challenge"),
    )
    .shown(&[bar(B::Text, 4, "c", "challenge")]),
    bind(
        C::Lesson,
        &[(K::Char('H'), A::Hint)],
        ("H", "a hint (again: the next one)"),
    ),
    bind(
        C::Lesson,
        &[(K::Char('v'), A::ToggleTruth)],
        ("v", "tabular pages: learned values against the exact ones (Q*)"),
    ),
    bind(
        C::Lesson,
        &[
            (K::Char('m'), A::StepFilter(1)),
            (K::Char('M'), A::StepFilter(-1)),
        ],
        ("m M", "pixels pages: the next (previous) filter's activation map"),
    ),
    bind(
        C::Panel,
        &[
            (K::Up, A::ParamUp),
            (K::Char('k'), A::ParamUp),
            (K::Down, A::ParamDown),
            (K::Char('j'), A::ParamDown),
        ],
        ("↑ ↓ / j k", "choose one"),
    )
    .shown(&[bar(B::Panel, 0, "↑ ↓", "choose")]),
    bind(
        C::Panel,
        &[
            (K::Left, A::Nudge(-1)),
            (K::Char('h'), A::Nudge(-1)),
            (K::Right, A::Nudge(1)),
            (K::Char('l'), A::Nudge(1)),
        ],
        ("← → / h l", "nudge it"),
    )
    .shown(&[bar(B::Panel, 1, "← →", "nudge")]),
    bind(
        C::Panel,
        &[(K::Enter, A::StartEdit)],
        ("Enter", "type a value, Enter applies, Esc cancels"),
    )
    .shown(&[bar(B::Panel, 2, "Enter", "type")]),
    bind(
        C::Panel,
        &[
            (K::Tab, A::ToggleFocus),
            (K::BackTab, A::ToggleFocus),
            (K::Esc, A::Back),
        ],
        ("Tab / Esc", "back to the page"),
    )
    .shown(&[bar(B::Panel, 3, "Tab", "back")]),
    unlisted(
        C::Editing,
        &[
            (K::Enter, A::Submit),
            (K::Backspace, A::InputBackspace),
            (K::Esc, A::Cancel),
        ],
    )
    .shown(&[
        bar(B::Editing, 0, "Enter", "apply"),
        bar(B::Editing, 1, "Esc", "cancel"),
    ]),
    unlisted(C::Answer, SCROLL_KEYS),
    // `H` is never part of a number or an option, so it asks for a hint even while
    // typing (the wrong-answer message says "Press H for a hint").
    unlisted(
        C::Answer,
        &[
            (K::Enter, A::Submit),
            (K::Backspace, A::InputBackspace),
            (K::Esc, A::CloseOverlay),
            (K::Char('H'), A::Hint),
        ],
    ),
    // Both challenge windows (typing or not): the lesson's other challenges.
    unlisted(C::Answer, CHALLENGE_STEPS),
    unlisted(C::Challenge, CHALLENGE_STEPS),
    unlisted(
        C::HelpOverlay,
        &[
            (K::Up, A::HelpScroll(-1)),
            (K::Char('k'), A::HelpScroll(-1)),
            (K::Down, A::HelpScroll(1)),
            (K::Char('j'), A::HelpScroll(1)),
            (K::PageUp, A::HelpScroll(-10)),
            (K::PageDown, A::HelpScroll(10)),
        ],
    ),
    bind(
        C::Microscope,
        &[(K::Char('n'), A::StepOnce)],
        ("n", "another step"),
    ),
    bind(
        C::Cursor,
        &[
            (K::Left, A::MoveCursor(-1, 0)),
            (K::Char('h'), A::MoveCursor(-1, 0)),
            (K::Right, A::MoveCursor(1, 0)),
            (K::Char('l'), A::MoveCursor(1, 0)),
            (K::Up, A::MoveCursor(0, -1)),
            (K::Char('k'), A::MoveCursor(0, -1)),
            (K::Down, A::MoveCursor(0, 1)),
            (K::Char('j'), A::MoveCursor(0, 1)),
        ],
        ("arrows", "planner: choose the cell to explain"),
    ),
    bind(
        C::Microscope,
        &[
            (K::PageUp, A::OverlayScroll(-5)),
            (K::PageDown, A::OverlayScroll(5)),
        ],
        ("PgUp PgDn", "scroll the microscope (↑↓ too off planner pages)"),
    ),
    unlisted(C::Scrolling, SCROLL_KEYS),
    bind(C::Microscope, &[(K::Esc, A::CloseOverlay)], ("Esc", "close")),
    unlisted(C::Microscope, &[(K::Char(' '), A::ToggleRun)]),
    unlisted(
        C::Challenge,
        &[
            (K::Enter, A::Grade),
            (K::Char('e'), A::Grade),
            (K::Char('H'), A::Hint),
            (K::Char(' '), A::ToggleRun),
        ],
    ),
    unlisted(C::Hints, &[(K::Char('H'), A::Hint)]),
    unlisted(C::Hints, SCROLL_KEYS),
    unlisted(C::Challenge, SCROLL_KEYS),
    unlisted(
        C::TooSmall,
        &[
            (K::Char('q'), A::Quit),
            (K::Esc, A::Quit),
            (K::Char('?'), A::ToggleHelp),
        ],
    ),
    bind(
        C::CompareForm,
        &[
            (K::Up, A::CompareRow(-1)),
            (K::Char('k'), A::CompareRow(-1)),
            (K::Down, A::CompareRow(1)),
            (K::Char('j'), A::CompareRow(1)),
        ],
        ("↑ ↓ / j k", "choose a row"),
    )
    .shown(&[bar(B::CompareForm, 0, "↑↓", "row")]),
    bind(
        C::CompareForm,
        &[
            (K::Left, A::CompareChange(-1)),
            (K::Char('h'), A::CompareChange(-1)),
            (K::Right, A::CompareChange(1)),
            (K::Char('l'), A::CompareChange(1)),
        ],
        ("← → / h l", "change it (seeds −1 / +1)"),
    )
    .shown(&[bar(B::CompareForm, 1, "←→", "change")]),
    bind(
        C::CompareForm,
        &[(K::Enter, A::CompareEdit)],
        ("Enter", "type the values or the seeds"),
    )
    .shown(&[bar(B::CompareForm, 2, "Enter", "type")]),
    bind(
        C::CompareForm,
        &[(K::Char('s'), A::CompareStart)],
        ("s", "start the runs (on all cores)"),
    )
    .shown(&[bar(B::CompareForm, 3, "s", "start")]),
    bind(
        C::CompareRuns,
        &[(K::Char(' '), A::ComparePause)],
        ("Space", "pause / go on"),
    )
    .shown(&[bar(B::CompareRuns, 1, "Space", "pause")]),
    bind(
        C::CompareRuns,
        &[(K::Char('b'), A::CompareBand)],
        ("b", "band: quartiles or min–max"),
    )
    .shown(&[bar(B::CompareRuns, 2, "b", "band")]),
    bind(
        C::CompareRuns,
        &[(K::Char('m'), A::CompareMeasure)],
        ("m", "chart: return or the env's measure"),
    ),
    bind(
        C::CompareRuns,
        &[(K::Char('e'), A::CompareAgain)],
        ("e", "choose again (cancels the runs)"),
    )
    .shown(&[bar(B::CompareRuns, 3, "e", "edit")]),
    bind(
        C::CompareRuns,
        &[
            (K::Up, A::CompareScroll(-1)),
            (K::Char('k'), A::CompareScroll(-1)),
            (K::Down, A::CompareScroll(1)),
            (K::Char('j'), A::CompareScroll(1)),
        ],
        ("↑ ↓ / j k", "scroll the table"),
    )
    .shown(&[bar(B::CompareRuns, 4, "↑↓", "scroll")]),
    bind(
        C::Play,
        &[],
        ("arrows / hjkl", "move (other actions: keys play mode lists)"),
    ),
    bind(
        C::Play,
        &[
            (K::Char('0'), A::PlayAction(0)),
            (K::Char('1'), A::PlayAction(1)),
            (K::Char('2'), A::PlayAction(2)),
            (K::Char('3'), A::PlayAction(3)),
            (K::Char('4'), A::PlayAction(4)),
            (K::Char('5'), A::PlayAction(5)),
            (K::Char('6'), A::PlayAction(6)),
            (K::Char('7'), A::PlayAction(7)),
            (K::Char('8'), A::PlayAction(8)),
            (K::Char('9'), A::PlayAction(9)),
        ],
        ("0-9", "take action by number"),
    ),
    bind(
        C::Play,
        &[(K::Char('c'), A::PlayCompare)],
        ("c", "compare with a random agent"),
    )
    .shown(&[bar(B::Play, 0, "c", "compare with random")]),
    bind(C::Play, &[(K::Char('r'), A::PlayRestart)], ("r", "a new episode")).shown(&[bar(
        B::Play,
        1,
        "r",
        "new episode",
    )]),
    bind(
        C::Play,
        &[(K::Esc, A::Back), (K::Char('q'), A::Back)],
        ("Esc / q", "stop playing"),
    ),
];
