//! The ground-truth view (`v`): a tabular agent's greedy actions and its error against
//! value iteration's Q*, beside the environment on large screens and in its place at 80x24.

use crate::support::screen::assert_at_80x24;
use crate::ui_snapshots::{opened, press, screen};
use rltutor::train::runner::{Budget, Command};

#[test]
fn ui_truth_frozen_lake_replaces_the_map_at_80x24_and_sits_beside_it_at_160x48() {
    let mut app = opened("frozen-lake");
    app.command(Command::Train(Budget::Episodes(300)));
    // 80x24: hidden until asked for; `v` puts it in the map's place.
    assert_at_80x24(&app, &[], &["Learned Q vs exact Q*"]);
    press(&mut app, &["v"]);
    let small = screen(&app, 80, 24);
    assert!(
        small.contains("Learned Q vs exact Q*") && small.contains("RMS error"),
        "{small}"
    );
    insta::assert_snapshot!("truth_frozen_lake_80x24", small);
    // 160x48: shown by default beside the map (until `v` hides it).
    app.truth_view = None;
    let large = screen(&app, 160, 48);
    assert!(
        large.contains("Learned Q vs exact Q*") && large.contains("under: visits"),
        "{large}"
    );
    insta::assert_snapshot!("truth_frozen_lake_160x48", large);
    press(&mut app, &["v"]);
    assert!(!screen(&app, 160, 48).contains("Learned Q vs exact Q*"));
}

#[test]
fn ui_truth_taxi_shows_the_squares_of_the_passenger_and_destination_now() {
    let mut app = opened("taxi");
    press(&mut app, &["right", "right", "right", "right"]);
    app.command(Command::Train(Budget::Episodes(200)));
    let large = screen(&app, 160, 48);
    assert!(large.contains("taxi squares, passenger at"), "{large}");
    insta::assert_snapshot!("truth_taxi_160x48", large);
}

#[test]
fn ui_truth_is_refused_in_words_where_there_is_no_table() {
    let mut app = opened("cartpole-dqn");
    press(&mut app, &["v"]);
    assert_at_80x24(&app, &["no ground-truth view on this page"], &[]);
}

/// Issue 17: at 160x48 the text column's empty half explains the symbols the page uses
/// (Sutton & Barto's notation), and only those.
#[test]
fn ui_glossary_lists_the_symbols_of_the_page_at_160x48() {
    let mut app = opened("frozen-lake");
    press(&mut app, &["right", "right", "right"]);
    let large = screen(&app, 160, 48);
    assert!(large.contains("Symbols on this page"), "{large}");
    assert!(
        large.contains("the discount factor") && large.contains("the step size"),
        "{large}"
    );
    assert!(!large.contains("the gradient"), "{large}");
    assert!(!screen(&app, 80, 24).contains("Symbols on this page"));
}
