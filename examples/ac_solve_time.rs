//! Times A2C or PPO to "solved" on CartPole-v1 over several seeds, exactly as
//! `rltutor run --env CartPole-v1 --agent KIND --seed S` trains them (same session, same
//! default budget and early stop), side by side with `/work/shared/peers/sb3_ppo.py`.
//!
//! ```text
//! cargo run --release --example ac_solve_time -- ppo                 # seeds 0..5
//! cargo run --release --example ac_solve_time -- a2c --seeds 10 --first-seed 100
//! cargo run --release --example ac_solve_time -- ppo --set n_epochs=5
//! cargo run --release --example ac_solve_time -- ppo --full --set train_steps=100000
//! ```
//!
//! `--full` trains the whole budget with no greedy check (the same work as a fixed-budget
//! peer such as `sb3_ppo.py`, which learns for 100k steps).
//!
//! A run trains, as `rltutor run` does, until the session's solved check (every 2000 env
//! steps, at an episode's end: 10 then 100 greedy episodes on fresh `check` seeds, two
//! passes in a row) stops it, or until its default budget is spent (then the best network
//! a check kept is graded). The greedy evaluation over 100 episodes on the session's
//! evaluation seeds (as `rltutor run` grades) then decides whether it solved CartPole
//! (mean ≥ 475). `train_s` is the wall time up to the stop, checks included — the time to
//! solved when solved. Prints one JSON line per seed, then a summary with the median.

use rltutor::rl::agents::TrainingBudget;
use rltutor::train::{Session, SessionConfig};
use std::time::Instant;

fn main() {
    let mut args = std::env::args().skip(1);
    let kind = args.next().unwrap_or_else(|| "ppo".to_string());
    let (mut seeds, mut first_seed, mut settings, mut full) = (5u64, 0u64, Vec::new(), false);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--full" => full = true,
            "--seeds" => seeds = args.next().and_then(|s| s.parse().ok()).expect("--seeds N"),
            "--first-seed" => first_seed = args.next().and_then(|s| s.parse().ok()).expect("--first-seed N"),
            "--set" => {
                let kv = args.next().expect("--set K=V");
                let (k, v) = kv.split_once('=').expect("--set K=V");
                settings.push((k.to_string(), v.to_string()));
            }
            other => panic!("unknown argument {other}"),
        }
    }
    let mut times = Vec::new();
    let mut solved_count = 0;
    for seed in first_seed..first_seed + seeds {
        let config = SessionConfig {
            load: None,
            env_id: "CartPole-v1".to_string(),
            env_args: Vec::new(),
            agent: kind.clone(),
            settings: settings.clone(),
            seed,
        };
        let mut session = Session::new(config).unwrap_or_else(|e| panic!("{e}"));
        let TrainingBudget::Steps(budget) = session.default_budget() else {
            panic!("{kind} has no step budget");
        };
        // The session's own solved check stops it (as in `rltutor run`); `--full` trains on.
        session.set_stop_when_solved(!full);
        let start = Instant::now();
        let mut diverged = None;
        while session.metrics().total_steps < budget && !session.stopped_solved() {
            if let Err(d) = session.step() {
                diverged = Some(d.to_string());
                break;
            }
        }
        let stopped = if session.stopped_solved() {
            "greedy check"
        } else {
            "budget"
        };
        if !session.stopped_solved() {
            session.restore_best();
        }
        let train_s = start.elapsed().as_secs_f64();
        let eval = session.evaluate(100);
        let solved = diverged.is_none() && eval.mean_return >= 475.0;
        println!(
            "{{\"agent\":\"{kind}\",\"seed\":{seed},\"stopped_by\":\"{stopped}\",\"env_steps\":{},\"episodes\":{},\"train_s\":{train_s:.3},\"eval_mean\":{:.2},\"solved\":{solved}{}}}",
            session.metrics().total_steps,
            session.metrics().episode_count(),
            eval.mean_return,
            diverged.map_or(String::new(), |d| format!(",\"diverged\":{d:?}"))
        );
        if solved {
            solved_count += 1;
            times.push(train_s);
        } else {
            times.push(f64::INFINITY);
        }
    }
    times.sort_by(f64::total_cmp);
    let median = times[times.len() / 2];
    println!(
        "{{\"summary\":true,\"agent\":\"{kind}\",\"solved\":{solved_count},\"seeds\":{seeds},\"median_time_to_solved_s\":{}}}",
        if median.is_finite() {
            format!("{median:.3}")
        } else {
            "null".to_string()
        }
    );
}
