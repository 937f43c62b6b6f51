//! The tutor's ground-truth view: a tabular agent's Q against value iteration's Q* on the
//! environment's own table (train::ground_truth).

use rltutor_engine::train::ground_truth::{self, GroundTruth};

/// Trains Q-learning on slippery FrozenLake with uniform exploration (ε = 1, off-policy:
/// every state-action pair keeps being tried, the condition of Watkins & Dayan's
/// convergence proof, Sutton & Barto 2nd ed. §6.5) and a decaying α.
fn trained_frozen_lake(episodes: usize, seed: u64) -> rltutor_engine::train::Session {
    let mut session = crate::support::session(
        "FrozenLake-v1",
        "q-learning",
        &[
            ("gamma", "0.9"),
            ("epsilon", "1"),
            ("epsilon_schedule", "constant"),
            ("alpha", "0.2"),
            ("alpha_schedule", "linear"),
            ("alpha_min", "0.005"),
            ("decay_episodes", "20000"),
            ("stop_when_solved", "false"),
        ],
        seed,
    );
    session.track_ground_truth();
    session
        .run_episodes(episodes)
        .expect("tabular learning does not diverge");
    session
}

#[test]
fn q_learning_s_error_against_q_star_goes_from_large_to_small() {
    // Seeds 0-2 were never tuned on: the settings are the textbook's conditions.
    for seed in 0..3 {
        let session = trained_frozen_lake(30_000, seed);
        let truth: &GroundTruth = session.ground_truth().expect("a tabular agent on a table");
        let (first_episode, first) = truth.series[0];
        let (last_episode, last) = *truth.series.last().expect("points");
        assert_eq!(first_episode, 0, "the first point is the untrained table");
        assert!(
            last_episode >= 29_000,
            "the series spans the run: last at {last_episode}"
        );
        // All-zero Q against Q*: the RMS of Q* itself over the states an agent acts in.
        assert!(first > 0.2, "seed {seed}: the zero table's error is {first}");
        // Measured: 0.218 → 0.017, 0.013, 0.022 (seeds 0, 1, 2); what remains is α_min's
        // noise (each update moves Q by α_min·(target − Q) with a random target).
        assert!(
            last < 0.03,
            "seed {seed}: after 30,000 episodes the error is {last}"
        );
        assert!(last < first / 7.0, "seed {seed}: {first} → {last}");
    }
}

#[test]
fn the_view_lays_frozen_lake_out_as_its_map_and_taxi_as_its_squares() {
    let mut session = trained_frozen_lake(2_000, 7);
    let snapshot = {
        let obs = session.obs();
        let view = session.agent_mut().inspect(&obs);
        let frame = session.env().frame();
        session
            .ground_truth()
            .expect("truth")
            .view(view.q_table.as_ref().expect("a table"), &frame)
    };
    assert_eq!((snapshot.nrow, snapshot.ncol, snapshot.cells.len()), (4, 4, 16));
    assert!(snapshot.rms.is_some() && snapshot.unavailable.is_none());
    // The holes and the goal are never acted in; their Q and Q* are both 0.
    let goal = &snapshot.cells[15];
    assert!(!goal.acted_in && goal.error == 0.0);
    assert!(snapshot.cells[0].visits > 2_000, "every episode starts at S");

    let mut taxi = crate::support::session("Taxi-v3", "q-learning", &[], 0);
    taxi.track_ground_truth();
    taxi.run_episodes(3).unwrap();
    let obs = taxi.obs();
    let q = taxi.agent_mut().inspect(&obs).q_table.expect("a table");
    let frame = taxi.env().frame();
    let view = taxi.ground_truth().expect("truth").view(&q, &frame);
    assert_eq!((view.nrow, view.ncol, view.cells.len()), (5, 5, 25));
    assert!(view.caption.as_deref().is_some_and(|c| c.contains("passenger")));
    // Gymnasium's encoding ((row·5 + col)·5 + passenger)·4 + destination.
    let rltutor_engine::rl::env::Frame::Taxi(t) = frame else {
        panic!("a taxi frame")
    };
    let here = (t.taxi_row * 5 + t.taxi_col) * 5 + t.passenger;
    assert_eq!(
        view.cells[t.taxi_row * 5 + t.taxi_col].state,
        here * 4 + t.destination
    );
}

#[test]
fn q_star_at_gamma_one_on_a_cycle_is_refused_not_looped() {
    // GridWorld-4x3 with a living reward of +1 and γ = 1: the values grow without bound.
    let env = rltutor_engine::rl::envs::make("GridWorld-4x3", &[("living_reward".into(), "1".into())])
        .expect("grid");
    let why = ground_truth::q_star(env.tabular().expect("a table"), 1.0).expect_err("no Q*");
    assert!(why.contains("γ = 1") || why.contains("converge"), "{why}");
}
