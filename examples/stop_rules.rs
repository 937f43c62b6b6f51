//! Measures stopping rules for "solved" on one training run per seed: how often each would
//! stop training on a network that then fails the final evaluation (a false stop).
//!
//! ```text
//! cargo run --release --example stop_rules -- dqn --seeds 20 --first-seed 0
//! cargo run --release --example stop_rules -- ppo --seeds 20 --first-seed 100
//! ```
//!
//! Each seed trains CartPole-v1 for the agent's default budget with stopping off, so the
//! session's own checks (`train::solved`: 10 then 100 greedy episodes on fresh seeds every
//! `solved_check_every` steps) run at the same points for every rule. At each check the
//! rules are decided side by side on the same network; when a rule would first stop, that
//! network is graded as `rltutor run` grades: 100 greedy episodes on the evaluation seeds,
//! solved when the mean is ≥ 475. Evaluations do not disturb training, so one run per seed
//! answers every rule. The rules:
//!
//! - `same_seeds` (the rule before issue 12): 10, then 100 episodes on the SAME first check
//!   seeds every time, mean ≥ 475;
//! - `fresh_once`: one fresh full check (each check its own seeds) with mean ≥ 475;
//! - `fresh_margin`: a fresh full check with mean ≥ 490;
//! - `fresh_twice_same`: a fresh pass, then 100 more fresh episodes of the same network pass;
//! - `fresh_in_row`: two consecutive fresh checks with mean ≥ 475;
//! - `fresh_margin_in_row`: two consecutive checks pass the session's test — mean less
//!   `STANDARD_ERRORS` standard errors ≥ 475 (`train::solved::passes`) — the session's rule.
//!
//! It also grades the checkpoint: the best network the checks kept, against the last one.

use rltutor::train::solved::{FULL_EPISODES, QUICK_EPISODES};
use rltutor::train::{Session, SessionConfig, evaluate_from, evaluate_on};

const RULES: [&str; 6] = [
    "same_seeds",
    "fresh_once",
    "fresh_margin",
    "fresh_twice_same",
    "fresh_in_row",
    "fresh_margin_in_row",
];

/// Graded as `rltutor run` grades: the greedy evaluation's mean reaches this.
const THRESHOLD: f64 = 475.0;

/// What the seeds add up to: per rule, how often it stopped and how often falsely; and how
/// often the kept best network and the last one were solved.
#[derive(Default)]
struct Tally {
    stops: [u32; RULES.len()],
    false_stops: [u32; RULES.len()],
    best_solved: u32,
    last_solved: u32,
}

/// Where each rule would first stop: the check's episode and the evaluation mean there.
type FirstStops = [Option<(usize, f64)>; RULES.len()];

fn main() {
    let (kind, seeds, first_seed) = parse_args();
    let mut tally = Tally::default();
    for seed in first_seed..first_seed + seeds {
        println!("{}", run_seed(&kind, seed, &mut tally));
    }
    println!("{}", summary(&kind, first_seed, seeds, &tally));
}

/// `AGENT [--seeds N] [--first-seed N]`.
fn parse_args() -> (String, u64, u64) {
    let mut args = std::env::args().skip(1);
    let kind = args.next().unwrap_or_else(|| "dqn".to_string());
    let (mut seeds, mut first_seed) = (10u64, 0u64);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--seeds" => seeds = args.next().and_then(|s| s.parse().ok()).expect("--seeds N"),
            "--first-seed" => first_seed = args.next().and_then(|s| s.parse().ok()).expect("--first-seed N"),
            other => panic!("unknown argument {other}"),
        }
    }
    (kind, seeds, first_seed)
}

/// Trains one seed, adds it to the tally, and returns its JSON line.
fn run_seed(kind: &str, seed: u64, tally: &mut Tally) -> String {
    let mut session = Session::new(SessionConfig {
        load: None,
        env_id: "CartPole-v1".to_string(),
        env_args: Vec::new(),
        agent: kind.to_string(),
        settings: vec![("stop_when_solved".to_string(), "false".to_string())],
        seed,
    })
    .unwrap_or_else(|e| panic!("{e}"));
    let first_stop = first_stops(&mut session, kind, seed);
    let last_eval = session.evaluate(100).mean_return;
    let best = session.solved_check().best().map(|b| b.check);
    session.restore_best();
    let best_eval = session.evaluate(100).mean_return;
    tally.best_solved += u32::from(best_eval >= THRESHOLD);
    tally.last_solved += u32::from(last_eval >= THRESHOLD);
    let mut line = format!("{{\"agent\":\"{kind}\",\"seed\":{seed}");
    for (i, rule) in RULES.iter().enumerate() {
        match first_stop[i] {
            Some((episode, eval)) => {
                tally.stops[i] += 1;
                tally.false_stops[i] += u32::from(eval < THRESHOLD);
                line.push_str(&format!(
                    ",\"{rule}\":{{\"episode\":{episode},\"eval\":{eval:.1}}}"
                ));
            }
            None => line.push_str(&format!(",\"{rule}\":null")),
        }
    }
    line.push_str(&format!(
        ",\"best\":{{\"episode\":{},\"check_mean\":{:.1},\"eval\":{best_eval:.1}}},\"last_eval\":{last_eval:.1}}}",
        best.map_or(0, |b| b.episode),
        best.map_or(f64::NAN, |b| b.mean()),
    ));
    line
}

/// Trains the agent's default budget, deciding every rule at each of the session's checks.
fn first_stops(session: &mut Session, kind: &str, seed: u64) -> FirstStops {
    let budget = match session.default_budget() {
        rltutor::rl::agents::TrainingBudget::Steps(n) => n,
        rltutor::rl::agents::TrainingBudget::Episodes(_) => panic!("{kind} has an episode budget"),
    };
    let mut first_stop: FirstStops = [None; RULES.len()];
    let (mut plain_in_row, mut passes_in_row) = (0, 0);
    let mut extra = 0u64;
    while session.metrics().total_steps < budget {
        let Ok(event) = session.step() else { break };
        let Some(check) = event.check else { continue };
        // A plain pass: the full check's mean reaches the threshold, no margin.
        let plain = check.full_mean.is_some_and(|m| m >= THRESHOLD);
        plain_in_row = if plain { plain_in_row + 1 } else { 0 };
        passes_in_row = if check.passed { passes_in_row + 1 } else { 0 };
        let env = session.env().clone_box();
        let agent = session.agent_mut();
        let old_quick = evaluate_on(env.as_ref(), agent, seed, "check", QUICK_EPISODES).mean_return;
        let old = old_quick >= THRESHOLD
            && evaluate_on(env.as_ref(), agent, seed, "check", FULL_EPISODES).mean_return >= THRESHOLD;
        let twice = plain && {
            extra += 1;
            evaluate_from(
                env.as_ref(),
                agent,
                seed,
                "check-again",
                extra * 1000,
                FULL_EPISODES,
            )
            .mean_return
                >= THRESHOLD
        };
        let verdicts = [
            old,
            plain,
            check.full_mean.is_some_and(|m| m >= 490.0),
            twice,
            plain_in_row >= 2,
            passes_in_row >= 2,
        ];
        for (i, &stop) in verdicts.iter().enumerate() {
            if stop && first_stop[i].is_none() {
                first_stop[i] = Some((check.episode, session.evaluate(100).mean_return));
            }
        }
    }
    first_stop
}

/// The summary line over the seeds.
fn summary(kind: &str, first_seed: u64, seeds: u64, tally: &Tally) -> String {
    let mut summary = format!(
        "{{\"summary\":true,\"agent\":\"{kind}\",\"seeds\":\"{first_seed}..{}\"",
        first_seed + seeds
    );
    for (i, rule) in RULES.iter().enumerate() {
        summary.push_str(&format!(
            ",\"{rule}\":{{\"stops\":{},\"false_stops\":{}}}",
            tally.stops[i], tally.false_stops[i]
        ));
    }
    summary.push_str(&format!(
        ",\"best_kept_solved\":{},\"last_solved\":{}}}",
        tally.best_solved, tally.last_solved
    ));
    summary
}
