//! Issue 12: every Q-value view shows the bound r_max/(1−γ) beside the values and flags a
//! value beyond it. A table started above the bound (initial_q) must be flagged; one within
//! it must not.

use crate::ui_snapshots::screen;
use rltutor::app::App;

/// FrozenLake's rewards are 0 and 1, so at γ = 0.99 no return exceeds 1/(1 − 0.99) = 100.
const LESSON: &str = include_str!("../fixtures/tutor/q-bound.toml");

fn app() -> App {
    let mut app = crate::support::app_with_lesson("test-q-bound.toml", LESSON);
    app.color = false;
    app
}

#[test]
fn ui_q_values_beyond_r_max_over_one_minus_gamma_are_flagged_and_within_it_are_not() {
    let mut app = app();
    // At 80x24 the panel is too narrow for "beyond": the shorter wording keeps the whole
    // flag on its row.
    for (w, h, flag) in [
        (80, 24, "! |Q| 150 > r_max/(1−γ) = 100"),
        (160, 48, "! |Q| 150 beyond r_max/(1−γ) = 100"),
    ] {
        let text = screen(&app, w, h);
        assert!(
            text.contains(flag),
            "{w}x{h}: a table at 150 is beyond the bound 100:\n{text}"
        );
    }
    // The same table restarted at 50, within the bound: the bound is shown, no flag.
    app.set_param_by_name("initial_q", "50").unwrap();
    for (w, h) in [(80, 24), (160, 48)] {
        let text = screen(&app, w, h);
        assert!(
            text.contains("|Q| ≤ r_max/(1−γ) = 100") && !text.contains("! |Q|"),
            "{w}x{h}: a table at 50 is within the bound 100:\n{text}"
        );
    }
}
