//! What a key does at the moment: the contexts the app's state makes active, looked up in
//! the table in order.

use super::binding::Context;
use super::bindings::BINDINGS;
use crate::app::compare::Stage;
use crate::app::{Action, App, Focus, Key, Overlay, Screen};

use Action as A;
use Context as C;

/// The contexts whose bindings a key is looked up in right now, first match first, and
/// what a key none of them binds does.
pub fn active_contexts(app: &App) -> (Vec<Context>, Option<Action>) {
    let lesson = app.lesson.as_ref();
    let typing_answer = app.overlay == Some(Overlay::Challenge)
        && matches!(
            lesson.and_then(|l| l.current_challenge()).map(|c| &c.goal),
            Some(
                crate::app::Goal::Answer { .. }
                    | crate::app::Goal::Predict { .. }
                    | crate::app::Goal::Choose { .. }
            )
        );
    let compare = lesson.and_then(|l| l.compare.as_ref());
    let editing = lesson.is_some_and(|l| l.editing.is_some() || compare.is_some_and(|c| c.editing.is_some()))
        && app.overlay.is_none()
        && app.play.is_none();
    let overlay = match app.overlay {
        _ if typing_answer => Some(vec![C::Answer]),
        Some(Overlay::Help) => Some(vec![C::HelpOverlay]),
        Some(Overlay::Microscope) if lesson.is_some_and(|l| l.is_planner()) => {
            Some(vec![C::Microscope, C::Cursor, C::Everywhere])
        }
        Some(Overlay::Microscope) => Some(vec![C::Microscope, C::Scrolling, C::Everywhere]),
        Some(Overlay::Challenge) => Some(vec![C::Challenge, C::Everywhere]),
        Some(Overlay::Hints) => Some(vec![C::Hints]),
        None if editing => Some(vec![C::Editing]),
        None => None,
    };
    let contexts = match overlay {
        _ if app.too_small.get() => vec![C::TooSmall],
        Some(contexts) => contexts,
        None if app.play.is_some() => vec![C::Play, C::Everywhere],
        None => match app.screen {
            Screen::Menu => vec![C::Menu, C::Everywhere],
            Screen::Play => vec![],
            Screen::Lesson if compare.is_some_and(|c| c.stage() == Stage::Choosing) => {
                vec![C::CompareForm, C::Everywhere]
            }
            Screen::Lesson if compare.is_some() => vec![C::CompareRuns, C::Everywhere],
            Screen::Lesson => match lesson.map_or(Focus::Text, |l| l.focus) {
                Focus::Params => vec![C::Panel, C::Lesson, C::Everywhere],
                Focus::Text => vec![C::Lesson, C::Everywhere],
            },
        },
    };
    let otherwise = contexts.first().and_then(|c| c.otherwise());
    let mut all = vec![C::Always];
    all.extend(contexts);
    (all, otherwise)
}

/// The action a key means right now, if any.
pub fn action_for(app: &App, key: Key) -> Option<Action> {
    let (contexts, otherwise) = active_contexts(app);
    if contexts.contains(&C::Play)
        && let Some(action) = app.play.as_ref().and_then(|play| play.action_for(key))
    {
        return Some(Action::PlayAction(action));
    }
    let n_actions = app.play.as_ref().map_or(0, |p| p.n_actions());
    let bound = contexts.iter().find_map(|&context| {
        BINDINGS
            .iter()
            .filter(|b| b.context == context)
            .flat_map(|b| b.keys.iter())
            .find(|(k, action)| *k == key && !matches!(action, A::PlayAction(a) if *a >= n_actions))
            .map(|(_, action)| action.clone())
    });
    if bound.is_some() {
        return bound;
    }
    // A typing box takes every other printable key.
    if contexts.iter().any(|c| matches!(c, C::Editing | C::Answer))
        && let Key::Char(c) = key
        && !c.is_control()
    {
        return Some(Action::Input(c));
    }
    otherwise
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::keymap::{BINDINGS, KeyBar, help_sections, key_bar, play_keys};
    use crate::app::{Driver, ProgressLink};
    use Key as K;

    fn app() -> App {
        App::new(
            crate::lesson::builtin(),
            Driver::Inline,
            ProgressLink::in_memory(),
        )
    }

    fn lesson(id: &str) -> App {
        let mut app = app();
        app.open_lesson_id(id).expect("a built-in lesson");
        app
    }

    /// An app in a state where `context` is active (and looked up first after `Always`).
    fn app_in(context: Context) -> App {
        let press = |mut app: App, keys: &[Key]| {
            for k in keys {
                app.handle_key(*k);
            }
            app
        };
        let app = match context {
            C::Always | C::Everywhere | C::Menu => app(),
            C::Lesson => lesson("frozen-lake"),
            C::Panel => press(lesson("frozen-lake"), &[K::Tab]),
            C::Editing => press(lesson("frozen-lake"), &[K::Tab, K::Enter]),
            C::Answer => press(lesson("mdp"), &[K::Char('c')]),
            C::HelpOverlay => press(app(), &[K::Char('?')]),
            C::Microscope => press(lesson("frozen-lake"), &[K::Char('n')]),
            C::Cursor => press(lesson("bellman"), &[K::Char('n')]),
            C::Challenge => press(lesson("frozen-lake"), &[K::Char('c')]),
            C::Hints => press(lesson("frozen-lake"), &[K::Char('H')]),
            C::Play => press(lesson("taxi"), &[K::Char('p')]),
            C::Scrolling => press(lesson("taxi"), &[K::Char('n')]),
            C::CompareForm => press(lesson("taxi"), &[K::Char('x')]),
            C::CompareRuns => press(lesson("taxi"), &[K::Char('x'), K::Char('s')]),
            C::TooSmall => {
                let app = lesson("taxi");
                app.too_small.set(true);
                app
            }
        };
        assert!(
            active_contexts(&app).0.contains(&context),
            "{context:?} is not active in its test state"
        );
        app
    }

    #[test]
    fn every_key_in_the_table_does_what_the_table_says() {
        for binding in BINDINGS {
            let app = app_in(binding.context);
            let n_actions = app.play.as_ref().map_or(0, |p| p.n_actions());
            for (key, action) in binding.keys {
                // A digit acts only for an action the environment has (checked below).
                if matches!(action, A::PlayAction(a) if *a >= n_actions) {
                    continue;
                }
                assert_eq!(
                    action_for(&app, *key).as_ref(),
                    Some(action),
                    "{key} in {:?} ({:?})",
                    binding.context,
                    binding.help
                );
            }
        }
    }

    #[test]
    fn every_key_bar_entry_names_keys_that_act_on_its_screen() {
        let screens = [
            (KeyBar::Menu, app_in(C::Menu)),
            (KeyBar::Text, app_in(C::Lesson)),
            (KeyBar::Panel, app_in(C::Panel)),
            (KeyBar::Editing, app_in(C::Editing)),
            (KeyBar::Play, app_in(C::Play)),
            (KeyBar::CompareForm, app_in(C::CompareForm)),
            (KeyBar::CompareRuns, app_in(C::CompareRuns)),
        ];
        for binding in BINDINGS {
            for entry in binding.bars {
                let (_, app) = screens
                    .iter()
                    .find(|(bar, _)| *bar == entry.bar)
                    .expect("a screen");
                let (contexts, _) = active_contexts(app);
                assert!(
                    contexts.contains(&binding.context),
                    "{entry:?} is shown where it does not act"
                );
                for (key, action) in binding.keys {
                    assert_eq!(action_for(app, *key).as_ref(), Some(action), "{entry:?}");
                }
            }
        }
        for (bar, _) in &screens {
            let entries = key_bar(*bar, false);
            let slots: Vec<u8> = BINDINGS
                .iter()
                .flat_map(|b| b.bars.iter())
                .filter(|e| e.bar == *bar)
                .map(|e| e.slot)
                .collect();
            assert_eq!(entries.len(), slots.len());
            let mut unique = slots.clone();
            unique.sort_unstable();
            unique.dedup();
            assert_eq!(unique.len(), slots.len(), "two entries share a slot in {bar:?}");
        }
    }

    #[test]
    fn the_help_lists_every_section_once_in_the_tables_order() {
        let titles: Vec<&str> = help_sections().iter().map(|(t, _)| *t).collect();
        assert_eq!(
            titles,
            [
                "Everywhere",
                "Menu",
                "Lesson",
                "Hyperparameters (after Tab)",
                "Microscope",
                "Comparison (x on a training page)",
                "Play"
            ]
        );
    }

    #[test]
    fn play_keys_come_from_the_action_names() {
        let labels = |names: &[&str]| -> Vec<(String, usize)> {
            play_keys(names).iter().map(|k| (k.label(), k.action)).collect()
        };
        assert_eq!(
            labels(&["South", "North", "East", "West", "Pickup", "Dropoff"]),
            [
                ("↓/j".to_string(), 0),
                ("↑/k".to_string(), 1),
                ("→/l".to_string(), 2),
                ("←/h".to_string(), 3),
                ("p".to_string(), 4),
                ("d".to_string(), 5),
            ]
        );
        // `q` is taken (it stops playing), so quit takes its next letter.
        assert_eq!(
            labels(&["stay", "quit"]),
            [("s".to_string(), 0), ("u".to_string(), 1)]
        );
        // A name with no free letter keeps only its digit.
        assert_eq!(labels(&["cr", "Jump"]), [("u".to_string(), 1)]);
    }

    #[test]
    fn digits_act_only_for_actions_that_exist() {
        let app = app_in(C::Play);
        assert_eq!(action_for(&app, K::Char('5')), Some(A::PlayAction(5)));
        assert_eq!(action_for(&app, K::Char('6')), None);
    }

    #[test]
    fn a_typing_box_takes_printable_keys_but_not_ctrl_c() {
        let app = app_in(C::Editing);
        assert_eq!(action_for(&app, K::Char('q')), Some(A::Input('q')));
        assert_eq!(action_for(&app, K::Char('?')), Some(A::Input('?')));
        assert_eq!(action_for(&app, K::Ctrl('c')), Some(A::Quit));
    }
}
