//! Faults in the agents (issue 17): a save file that names huge layers is refused before
//! anything that size is allocated, and a REINFORCE policy that collapses onto one action
//! is reported the way a diverging DQN is, instead of training on in silence.

use crate::support::session;
use rltutor_engine::rl::agents::{self, EnvInfo};
use rltutor_engine::rl::envs;

fn cartpole() -> EnvInfo {
    EnvInfo::of(envs::make("CartPole-v1", &[]).unwrap().as_ref())
}

/// A DQN save file whose network sizes are edited to `[4, 100000, 100000, 2]` (about 40 GB
/// of weights) is refused with the sizes, the parameters they need and the parameters the
/// file holds — the check runs before any network of those sizes is built.
#[test]
fn a_save_file_naming_huge_layers_is_refused_before_allocating() {
    let mut saved = agents::make("dqn", &cartpole(), &[], 0).unwrap().save();
    for net in ["q", "q_target"] {
        saved[net]["sizes"] = serde_json::json!([4, 100_000, 100_000, 2]);
    }
    let err = agents::load(&saved, &cartpole()).err().expect("refused");
    assert!(
        // 7042: the parameters of the default 4-80-80-2 network the file holds.
        err.contains("[4, 100000, 100000, 2]") && err.contains("10000800002") && err.contains("7042"),
        "{err}"
    );
    // Sizes whose parameter count overflows are refused the same way.
    saved["q"]["sizes"] = serde_json::json!([4, usize::MAX, 2]);
    let err = agents::load(&saved, &cartpole()).err().expect("refused");
    assert!(err.contains("more than 2^64"), "{err}");
    // And the same for REINFORCE's policy, whose file has the same form.
    let mut saved = agents::make("reinforce", &cartpole(), &[], 0).unwrap().save();
    saved["policy"]["sizes"] = serde_json::json!([4, 100_000, 100_000, 2]);
    let err = agents::load(&saved, &cartpole()).err().expect("refused");
    assert!(err.contains("need 10000800002 parameters"), "{err}");
}

/// REINFORCE at learning rate 10: the first updates saturate the softmax, the policy pushes
/// one way every step (entropy → 0, returns ≈ 9) and can learn no more. Training stops
/// with a divergence that says so and names the learning rate.
#[test]
fn reinforce_at_learning_rate_10_is_reported_as_collapsed() {
    let mut s = session("CartPole-v1", "reinforce", &[("learning_rate", "10")], 0);
    let err = s.run_episodes(300).expect_err("the collapse is reported");
    let text = err.to_string();
    assert!(
        text.contains("the policy collapsed") && text.contains("learning_rate"),
        "{text}"
    );
    assert!(s.diverged().is_some());
    assert!(s.metrics().episode_count() < 300, "it stopped when it collapsed");
    // The defaults do not collapse on the same seed.
    let mut s = session("CartPole-v1", "reinforce", &[], 0);
    s.run_episodes(100).expect("no collapse with the defaults");
}
