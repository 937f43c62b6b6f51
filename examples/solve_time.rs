//! Times DQN or REINFORCE to "solved" on CartPole over several seeds.
//!
//! ```text
//! cargo run --release --example solve_time -- dqn            # CartPole-v1, seeds 0..5
//! cargo run --release --example solve_time -- reinforce
//! cargo run --release --example solve_time -- dqn --v0 --seeds 3 --set hidden=32,32
//! cargo run --release --example solve_time -- reinforce --running-reward   # PyTorch example's criterion
//! ```
//!
//! Solved = the greedy mean return over 100 evaluation episodes (own seeds) reaches the
//! env's threshold (475 for v1, 195 for v0), checked every `--check-every` env steps.
//! Budgets: DQN 50,000 env steps, REINFORCE 1,000 episodes. Prints one JSON line per seed
//! and a summary with the median wall time. With `--running-reward` solved means instead the
//! training running reward (0.05·return + 0.95·R from 10, as PyTorch's REINFORCE example)
//! passing the threshold.

#[path = "support/driver.rs"]
mod driver;

use rltutor::train::SessionConfig;

fn main() {
    let mut args = std::env::args().skip(1);
    let kind = args.next().unwrap_or_else(|| "dqn".to_string());
    let (mut seeds, mut v0, mut settings, mut check_every) = (5u64, false, Vec::new(), None);
    let mut first_seed = 0u64;
    let mut criterion = driver::Criterion::Greedy;
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--v0" => v0 = true,
            "--running-reward" => criterion = driver::Criterion::RunningReward,
            "--seeds" => seeds = args.next().and_then(|s| s.parse().ok()).expect("--seeds N"),
            "--first-seed" => first_seed = args.next().and_then(|s| s.parse().ok()).expect("--first-seed N"),
            "--check-every" => check_every = args.next().and_then(|s| s.parse().ok()),
            "--set" => {
                let kv = args.next().expect("--set K=V");
                let (k, v) = kv.split_once('=').expect("--set K=V");
                settings.push((k.to_string(), v.to_string()));
            }
            other => panic!("unknown argument {other}"),
        }
    }
    let limits = if kind == "dqn" {
        driver::Limits {
            max_steps: 50_000,
            max_episodes: usize::MAX,
            check_every: check_every.unwrap_or(1000),
        }
    } else {
        driver::Limits {
            max_steps: u64::MAX,
            max_episodes: 1000,
            check_every: check_every.unwrap_or(2000),
        }
    };
    let mut walls = Vec::new();
    let mut solved = 0;
    for seed in first_seed..first_seed + seeds {
        let config = SessionConfig {
            load: None,
            env_id: if v0 { "CartPole-v0" } else { "CartPole-v1" }.to_string(),
            env_args: Vec::new(),
            agent: kind.clone(),
            settings: settings.clone(),
            seed,
        };
        let outcome = driver::train_until_solved(config, &limits, criterion);
        match outcome {
            Ok(o) => {
                println!(
                    "{{\"agent\":\"{kind}\",\"seed\":{seed},\"solved_at_step\":{},\"solved_at_episode\":{},\"env_steps\":{},\"episodes\":{},\"last_eval\":{},\"wall_s\":{:.3},\"eval_wall_s\":{:.3}}}",
                    o.solved_at.map_or("null".into(), |s| s.0.to_string()),
                    o.solved_at.map_or("null".into(), |s| s.1.to_string()),
                    o.env_steps,
                    o.episodes,
                    o.best_eval.map_or("null".into(), |e| format!("{e:.1}")),
                    o.wall.as_secs_f64(),
                    o.eval_wall.as_secs_f64()
                );
                if o.solved_at.is_some() {
                    solved += 1;
                    walls.push(o.wall.as_secs_f64());
                }
            }
            Err(d) => println!("{{\"agent\":\"{kind}\",\"seed\":{seed},\"diverged\":\"{d}\"}}"),
        }
    }
    walls.sort_by(f64::total_cmp);
    let median = walls.get(walls.len() / 2).copied();
    println!(
        "{{\"summary\":true,\"agent\":\"{kind}\",\"solved\":{solved},\"seeds\":{seeds},\"median_wall_s_of_solved\":{}}}",
        median.map_or("null".into(), |m| format!("{m:.3}"))
    );
}
