//! [`Action`]: everything a key can do, as [`super::keymap`] maps keys and [`super::update`]
//! applies them.

/// Everything a key can do.
#[derive(Clone, Debug, PartialEq)]
pub enum Action {
    Quit,
    Back,
    ToggleHelp,
    CloseOverlay,
    MenuUp,
    MenuDown,
    OpenSelected,
    NextPage,
    PrevPage,
    /// Back to the lesson's first page (a reopened lesson resumes at the furthest one).
    FirstPage,
    ScrollUp,
    ScrollDown,
    ToggleRun,
    /// One step (or sweep) and the microscope.
    StepOnce,
    Faster,
    Slower,
    FullSpeed,
    ToggleFocus,
    ParamUp,
    ParamDown,
    /// ←/→ on the selected hyperparameter.
    Nudge(i32),
    StartEdit,
    /// Typing into the value being edited or the challenge's answer.
    Input(char),
    InputBackspace,
    Submit,
    Cancel,
    ResetAgent,
    EnterPlay,
    /// The student takes this action in play mode.
    PlayAction(usize),
    PlayRestart,
    PlayCompare,
    Evaluate,
    OpenChallenge,
    Grade,
    Hint,
    /// Move the microscope's cell cursor (planner pages): dx, dy.
    MoveCursor(i32, i32),
    /// Scroll the help overlay by this many lines.
    HelpScroll(i32),
    /// The challenge window: the previous (-1) or next (+1) of the lesson's challenges.
    StepChallenge(i32),
    /// Scroll the microscope, challenge or hints popup by this many lines.
    OverlayScroll(i32),
    /// Show or hide the ground-truth view (tabular pages: learned Q against Q*).
    ToggleTruth,
    /// The next (+1) or previous (-1) convolution filter's activation map (pixels pages).
    StepFilter(i32),
    /// `x`: the comparison view.
    OpenCompare,
    /// The comparison form: the row above (-1) or below (+1).
    CompareRow(i32),
    /// The comparison form: the selected row's previous (-1) or next (+1) value.
    CompareChange(i32),
    /// The comparison form: type the selected row's value.
    CompareEdit,
    CompareStart,
    ComparePause,
    /// The band: quartiles or min–max.
    CompareBand,
    /// The chart: the training return, or the environment's per-episode measure.
    CompareMeasure,
    /// Back to the comparison's choices.
    CompareAgain,
    /// Scroll the comparison's table by this many lines.
    CompareScroll(i32),
}
