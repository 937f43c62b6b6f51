//! The supervised baseline: random games, the good ones kept, a classifier trained on
//! them. It beats random play by far, and stays short of solving CartPole.

use rltutor_engine::rl::agents::{self, EnvInfo};
use rltutor_engine::rl::envs;
use rltutor_engine::train::{Session, SessionConfig};

fn session(kind: &str, settings: &[(&str, &str)]) -> Session {
    Session::new(SessionConfig {
        load: None,
        env_id: "CartPole-v1".to_string(),
        env_args: Vec::new(),
        agent: kind.to_string(),
        settings: settings
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect(),
        seed: 0,
    })
    .unwrap()
}

#[test]
fn imitation_learns_from_lucky_random_games_and_beats_random_play() {
    let mut s = session("imitation", &[("games", "2000")]);
    s.run_episodes(1999).unwrap();
    assert!(
        s.agent().explain_last_update().is_none(),
        "nothing learned before the last game"
    );
    s.run_episodes(1).unwrap();
    let e = s
        .agent()
        .explain_last_update()
        .expect("trained after the last random game");
    let term = |sym: &str| e.terms.iter().find(|t| t.symbol == sym).map(|t| t.value).unwrap();
    assert_eq!(term("games"), 2000.0);
    assert!(term("kept") > 0.0 && term("kept") < 2000.0);
    assert!(term("mean kept return") >= 50.0);
    assert!(term("L_last") < term("L_first"), "the cross-entropy falls");

    let imitation = s.evaluate(100).mean_return;
    let mut random = session("random", &[]);
    let random_score = random.evaluate(100).mean_return;
    assert!(
        imitation > 2.0 * random_score,
        "imitation {imitation}, random {random_score}"
    );
    assert!(
        imitation < 475.0,
        "the baseline is not expected to solve CartPole: {imitation}"
    );

    // A saved classifier plays exactly like the original.
    let env = envs::make("CartPole-v1", &[]).unwrap();
    let text = serde_json::to_string(&s.agent().save()).unwrap();
    let mut loaded = agents::load(&serde_json::from_str(&text).unwrap(), &EnvInfo::of(env.as_ref())).unwrap();
    let a = rltutor_engine::train::evaluate(env.as_ref(), s.agent_mut(), 1, 10);
    let b = rltutor_engine::train::evaluate(env.as_ref(), loaded.as_mut(), 1, 10);
    assert_eq!(a.returns, b.returns);
}

#[test]
fn an_unreachable_threshold_keeps_nothing_and_says_so() {
    let mut s = session("imitation", &[("games", "20"), ("score_threshold", "1000")]);
    s.run_episodes(20).unwrap();
    let e = s.agent().explain_last_update().unwrap();
    assert!(e.notes.iter().any(|n| n.contains("lower score_threshold")));
}
