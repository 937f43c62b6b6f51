//! DQN from "pixels" on MinAtar Breakout: the convolutional Q-network and MinAtar's baseline
//! settings chosen by the observation kind, saving and loading the conv network, and the
//! shipped player in assets/.

use rltutor_engine::rl::agents::dqn::DqnAgent;
use rltutor_engine::rl::agents::dqn_net::QNet;
use rltutor_engine::rl::agents::{self, EnvInfo};
use rltutor_engine::rl::envs;
use rltutor_engine::train::{Session, SessionConfig, evaluate};

const BREAKOUT: &str = "MinAtar/Breakout-v1";

fn breakout_info() -> EnvInfo {
    EnvInfo::of(envs::make(BREAKOUT, &[]).unwrap().as_ref())
}

/// A board gets MinAtar's network and settings; CartPole's four numbers keep the MLP and
/// the CartPole defaults.
#[test]
fn dqn_on_a_board_uses_minatar_baseline_and_a_conv_network() {
    let agent = DqnAgent::new(&breakout_info(), 0);
    let cfg = agent.config();
    assert_eq!(
        (cfg.batch_size, cfg.buffer_size, cfg.target_update, cfg.train_freq),
        (32, 100_000, 1000, 1)
    );
    assert_eq!((cfg.epsilon_min, cfg.exploration_steps), (0.1, 100_000));
    assert_eq!((cfg.learning_rate, cfg.hidden.clone()), (0.00025, vec![128]));
    assert!(!cfg.double_dqn, "MinAtar's baseline is plain DQN");
    let conv = agent
        .network()
        .conv()
        .expect("a convolutional network on a board");
    assert_eq!((conv.conv.filters(), conv.conv.kernel), (16, 3));
    // 10×10×4 → 8·8·16 = 1024 → 128 → 3, as MinAtar's `QNetwork`.
    assert_eq!(agent.network().sizes(), vec![400, 1024, 128, 3]);

    let cartpole = EnvInfo::of(envs::make("CartPole-v1", &[]).unwrap().as_ref());
    let mlp = DqnAgent::new(&cartpole, 0);
    assert!(matches!(mlp.network(), QNet::Mlp(_)));
    // A vector observation keeps the CartPole defaults (Double DQN on an 80,80 MLP).
    assert_eq!(mlp.config().hidden, vec![80, 80]);
    assert!(mlp.config().double_dqn);
}

/// A trained conv agent saved and loaded gives the same Q-values on every board it met and
/// keeps its optimizer's state; the 100k-transition replay of boards is not written.
#[test]
fn a_conv_dqn_saves_and_loads_exactly_without_its_replay() {
    let mut session = Session::new(SessionConfig {
        load: None,
        env_id: BREAKOUT.to_string(),
        env_args: vec![("sticky".to_string(), "0".to_string())],
        agent: "dqn".to_string(),
        settings: vec![
            ("learning_starts".to_string(), "100".to_string()),
            ("buffer_size".to_string(), "1000".to_string()),
        ],
        seed: 4,
    })
    .unwrap();
    session.run_steps(300).unwrap();
    let saved = session.agent().save();
    assert!(saved["replay"].is_null(), "a board agent's save holds no replay");
    assert!(saved["q"]["params_f32"].is_string());
    let text = serde_json::to_string(&saved).unwrap();
    let mut loaded = agents::load(&serde_json::from_str(&text).unwrap(), &breakout_info()).unwrap();
    assert_eq!(loaded.save(), saved);

    let mut env = envs::make(BREAKOUT, &[("sticky".to_string(), "0".to_string())]).unwrap();
    let obs = env.reset(Some(5));
    let mut original = agents::load(&saved, &breakout_info()).unwrap();
    let (a, b) = (
        evaluate(env.as_ref(), original.as_mut(), 9, 3),
        evaluate(env.as_ref(), loaded.as_mut(), 9, 3),
    );
    assert_eq!(a.returns, b.returns);
    assert_eq!(original.inspect(&obs).q_values, loaded.inspect(&obs).q_values);
}

/// The shipped player (`assets/breakout-dqn.json`, made by
/// `cargo run --release --example breakout_dqn -- --seeds 102 --frames 150000 --every 25000
/// --eval 50 --player assets/breakout-dqn.json`, see BENCHMARKS.md) loads and plays well
/// above a random agent on the same 40 episodes with MinAtar's sticky actions.
#[test]
fn the_shipped_breakout_player_loads_and_scores_well_above_random() {
    // The workspace's assets folder, beside the engine's manifest.
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/breakout-dqn.json");
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    assert!(
        std::fs::metadata(path).unwrap().len() < 400_000,
        "the player file stays small"
    );
    let env = envs::make(BREAKOUT, &[]).unwrap();
    let info = EnvInfo::of(env.as_ref());
    let mut player = agents::load(&json, &info).unwrap();
    let mut random = agents::make("random", &info, &[], 0).unwrap();
    let episodes = 40;
    let (mean, random_mean) = (
        evaluate(env.as_ref(), player.as_mut(), 1, episodes).mean_return,
        evaluate(env.as_ref(), random.as_mut(), 1, episodes).mean_return,
    );
    // A random paddle breaks about half a brick per episode (0.34–0.58 over 50 episodes on
    // three seeds, BENCHMARKS.md); the threshold is PLAYER_MIN, several times that.
    assert!(random_mean < 1.0, "random agent: {random_mean}");
    assert!(
        mean >= PLAYER_MIN,
        "shipped player: mean return {mean} < {PLAYER_MIN} (random {random_mean})"
    );
}

/// The least greedy mean return the shipped player must reach over the test's 40 episodes.
const PLAYER_MIN: f64 = 4.0;

/// A filter's activation map is ReLU(b + Σ w·x) over the 3×3×4 patch at each of the 8×8
/// positions, computed here by hand from the weights; an MLP has none.
#[test]
fn a_filter_activation_map_is_its_relu_response_at_every_position() {
    let mut agent = DqnAgent::new(&breakout_info(), 2);
    let mut env = envs::make(BREAKOUT, &[]).unwrap();
    let obs = env.reset(Some(3));
    let x = obs.as_binary().unwrap().to_f64();
    let conv = agent.network().conv().unwrap().conv.clone();
    for filter in [0, 15] {
        let map = agent.filter_activation(&obs, filter).unwrap();
        assert_eq!(map.len(), 64);
        for (p, &got) in map.iter().enumerate() {
            let (oy, ox) = (p / 8, p % 8);
            let mut z = f64::from(conv.bias[filter]);
            for (ky, kx, c) in
                (0..3).flat_map(|ky| (0..3).flat_map(move |kx| (0..4).map(move |c| (ky, kx, c))))
            {
                let w = f64::from(conv.weight[(filter, (ky * 3 + kx) * 4 + c)]);
                z += w * x[((oy + ky) * 10 + ox + kx) * 4 + c];
            }
            assert!(
                (f64::from(got) - z.max(0.0)).abs() < 1e-5,
                "position {p}: {got} vs {z}"
            );
        }
    }
    assert_eq!(agent.filter_activation(&obs, 16), None);
    let cartpole = EnvInfo::of(envs::make("CartPole-v1", &[]).unwrap().as_ref());
    let mut env = envs::make("CartPole-v1", &[]).unwrap();
    let obs = env.reset(Some(0));
    assert_eq!(DqnAgent::new(&cartpole, 0).filter_activation(&obs, 0), None);
}

/// A run that started from the built-in player records it, so replaying its history (what
/// `progress verify` does) starts from the player too and ends in the same agent.
#[test]
fn a_run_from_the_built_in_player_replays_from_it() {
    let config = SessionConfig {
        load: Some("breakout-dqn".to_string()),
        env_id: BREAKOUT.to_string(),
        env_args: Vec::new(),
        agent: "dqn".to_string(),
        settings: vec![("learning_starts".to_string(), "200".to_string())],
        seed: 1,
    };
    let mut session = Session::new(config).unwrap();
    assert_eq!(session.agent().save()["counters"]["env_steps"], 150_000);
    session.run_steps(300).unwrap();
    let history = session.history();
    assert_eq!(history.load.as_deref(), Some("breakout-dqn"));
    let replayed = Session::replay(BREAKOUT, "dqn", &history).unwrap();
    assert_eq!(replayed.agent().save(), session.agent().save());
    let unknown = SessionConfig {
        load: Some("breakout-dqm".to_string()),
        ..session.config().clone()
    };
    let err = Session::new(unknown).err().unwrap().to_string();
    assert!(
        err.contains("no built-in player `breakout-dqm`; players: breakout-dqn"),
        "{err}"
    );
}
