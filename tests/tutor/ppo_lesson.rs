//! The actor-critic lesson's last page: PPO with the lesson's (default) settings and seed stops learning
//! within about 100 training episodes, and its greedy policy then holds the pole.

use rltutor::lesson;
use rltutor::train::Session;

#[test]
fn the_actor_critic_last_page_stops_learning_in_about_100_episodes() {
    let lessons = lesson::builtin();
    let l = lesson::find(&lessons, "actor-critic").unwrap();
    assert_eq!(l.order, 12, "the last lesson of the course");
    let setup = l.challenge_setup();
    let agent = setup.agent.as_ref().unwrap();
    assert_eq!(agent.kind, "ppo");
    // The page's claim (stop_return 475): a greedy mean return of at least 475 over 100
    // evaluation episodes once learning has stopped.
    let (threshold, eval_episodes, max_train_episodes) = (475.0, Some(100), Some(1000));
    let mut session = Session::new(setup.fresh_agent_session(setup.seed).unwrap()).unwrap();
    let episodes = 150;
    assert!(episodes <= max_train_episodes.unwrap());
    session.run_episodes(episodes).unwrap();
    let stopped_at = session.solved_check().solved().expect("learning stopped").episode;
    assert!(session.stopped_solved());
    assert!(
        (50..=150).contains(&stopped_at),
        "learning stopped after {stopped_at} episodes"
    );
    let result = session.evaluate(eval_episodes.unwrap_or(100));
    assert!(
        result.mean_return >= threshold,
        "{} < {threshold}",
        result.mean_return
    );
}
