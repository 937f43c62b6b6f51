//! Measures an agent's defaults on many seeds, through `rltutor run`'s own training path.
//!
//! ```text
//! cargo run --release --example seeds -- --agent reinforce --env CartPole-v1 --first-seed 5000 --seeds 100
//! cargo run --release --example seeds -- --agent q-learning --env Taxi-v3 --seeds 100 --eval 1000 --target 7.7
//! cargo run --release --example seeds -- --agent dqn --env CartPole-v1 --seeds 20 --set hidden=128,128
//! cargo run --release --example seeds -- --agent sarsa --env Taxi-v3 --episodes 5000 --eval 1000 --target 7.7
//! ```
//!
//! Each seed is one `rltutor run --env E --agent A --seed S [--set ...]` without
//! `--episodes`/`--steps`: the agent's default budget (unless `--episodes N`/`--steps N`
//! are given, for trying settings), with its early stop when it has one
//! (`commands::run::train_headless`), then — on the best network the checks kept when the
//! budget ran out, as `run` does — the greedy evaluation `run` reports (`--eval`
//! episodes, 100 unless told). Solved: that evaluation's mean return reaches `--target`
//! (the environment's reward threshold unless told). Seeds run one after another on
//! `--threads` threads (2 unless told); each seed's numbers do not depend on the threads.
//! Prints a line per seed and then: solved k/N, median and max wall, median and max env
//! steps and episodes, and the seeds that failed. With `--optimum`, a seed the agent did not
//! solve is *impossible* when even the optimal policy scores below the target on its
//! evaluation episodes (Taxi's 1,000 start states can be that unlucky), else *failed*; the two
//! are listed apart.

use rltutor::rl::agents::TrainingBudget;
use rltutor::rl::env::{Env, Obs};
use rltutor::rl::planning::{Method, Planner, Policy, greedy_policy};
use rltutor::rl::seeding::derive_seed;
use rltutor::train::{Session, SessionConfig};
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

struct Args {
    agent: String,
    env: String,
    env_args: Vec<(String, String)>,
    settings: Vec<(String, String)>,
    first_seed: u64,
    seeds: u64,
    threads: usize,
    eval: usize,
    target: Option<f64>,
    /// A budget instead of the agent's default (for trying settings; the table uses none).
    budget: Option<TrainingBudget>,
    /// Also grade the optimal policy (value iteration) on each seed's evaluation episodes.
    optimum: bool,
}

fn pair(text: &str, flag: &str) -> (String, String) {
    let (k, v) = text
        .split_once('=')
        .unwrap_or_else(|| fail(&format!("{flag} takes NAME=VALUE, got `{text}`")));
    (k.to_string(), v.to_string())
}

fn fail(why: &str) -> ! {
    eprintln!("seeds: {why}");
    std::process::exit(2)
}

fn parse() -> Args {
    let mut args = Args {
        agent: String::new(),
        env: String::new(),
        env_args: Vec::new(),
        settings: Vec::new(),
        first_seed: 0,
        seeds: 10,
        threads: 2,
        eval: 100,
        target: None,
        budget: None,
        optimum: false,
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let mut value = || {
            it.next()
                .unwrap_or_else(|| fail(&format!("{flag} needs a value")))
        };
        let number = |text: String| -> u64 {
            text.parse()
                .unwrap_or_else(|_| fail(&format!("{flag} takes a whole number, got `{text}`")))
        };
        match flag.as_str() {
            "--agent" => args.agent = value(),
            "--env" => args.env = value(),
            "--env-arg" => args.env_args.push(pair(&value(), "--env-arg")),
            "--set" => args.settings.push(pair(&value(), "--set")),
            "--first-seed" => args.first_seed = number(value()),
            "--seeds" => args.seeds = number(value()),
            "--threads" => args.threads = number(value()).max(1) as usize,
            "--eval" => args.eval = number(value()).max(1) as usize,
            "--episodes" => args.budget = Some(TrainingBudget::Episodes(number(value()) as usize)),
            "--steps" => args.budget = Some(TrainingBudget::Steps(number(value()))),
            "--optimum" => args.optimum = true,
            "--target" => {
                let text = value();
                args.target = Some(
                    text.parse()
                        .unwrap_or_else(|_| fail(&format!("--target takes a number, got `{text}`"))),
                );
            }
            other => fail(&format!(
                "unknown argument `{other}`; accepted: --agent --env --env-arg --set --first-seed --seeds --threads --eval --target --episodes --steps --optimum"
            )),
        }
    }
    if args.agent.is_empty() || args.env.is_empty() {
        fail("--agent A and --env E are needed");
    }
    args
}

/// One seed's run.
struct Outcome {
    seed: u64,
    mean: f64,
    /// The mean return that counts as solved.
    target: f64,
    solved: bool,
    stopped_early: bool,
    env_steps: u64,
    episodes: usize,
    wall_s: f64,
    /// CPU seconds of the thread that ran the seed: what its wall time would be on a core
    /// of its own (the wall time under load measures the other jobs as well).
    cpu_s: f64,
    diverged: bool,
    /// The optimal policy's mean on the same evaluation episodes (`--optimum`).
    optimum: Option<f64>,
}

/// The calling thread's CPU time (user + system) in seconds, from /proc (Linux; 10 ms
/// steps), or 0 where there is no /proc.
fn thread_cpu_s() -> f64 {
    let Ok(stat) = std::fs::read_to_string("/proc/thread-self/stat") else {
        return 0.0;
    };
    // Fields after the command name's closing parenthesis: state is the first, utime the
    // 12th and stime the 13th (proc(5) fields 14 and 15), in clock ticks of 1/100 s.
    let after = stat.rsplit_once(')').map_or("", |(_, rest)| rest);
    let fields: Vec<f64> = after
        .split_whitespace()
        .map(|f| f.parse().unwrap_or(0.0))
        .collect();
    (fields.get(11).unwrap_or(&0.0) + fields.get(12).unwrap_or(&0.0)) / 100.0
}

fn run_seed(args: &Args, seed: u64) -> Outcome {
    let start = Instant::now();
    let cpu_start = thread_cpu_s();
    let config = SessionConfig {
        load: None,
        env_id: args.env.clone(),
        env_args: args.env_args.clone(),
        agent: args.agent.clone(),
        settings: args.settings.clone(),
        seed,
    };
    let mut session = Session::new(config).unwrap_or_else(|e| fail(&e.to_string()));
    let stopped_early = rltutor::commands::run::train_headless(&mut session, args.budget);
    let diverged = session.diverged().is_some();
    if !stopped_early && !diverged {
        // As `rltutor run`: a run that spent its budget is graded on the best network its
        // checks kept (agents without checks keep none, and stay as they are).
        session.restore_best();
    }
    let eval = session.evaluate(args.eval);
    let target = args
        .target
        .or(session.env().reward_threshold())
        .unwrap_or_else(|| fail("the environment has no reward threshold: give --target"));
    Outcome {
        seed,
        mean: eval.mean_return,
        target,
        solved: !diverged && eval.mean_return >= target,
        stopped_early,
        env_steps: session.metrics().total_steps,
        episodes: session.metrics().episode_count(),
        wall_s: start.elapsed().as_secs_f64(),
        cpu_s: thread_cpu_s() - cpu_start,
        diverged,
        optimum: args
            .optimum
            .then(|| optimum_mean(session.env(), seed, args.eval, agent_gamma(&session))),
    }
}

/// The agent's discount factor (0.99 for agents without one).
fn agent_gamma(session: &Session) -> f64 {
    session
        .param_values()
        .into_iter()
        .find(|(name, _)| *name == "gamma")
        .and_then(|(_, value)| value.as_f64())
        .unwrap_or(0.99)
}

/// The mean return of the optimal policy on the episodes `Session::evaluate` grades a seed
/// on (the `eval` stream's seeds): how high a perfect learner could score there. The policy
/// is value iteration's greedy one (γ as the agent's, ties to the smallest action), so a
/// target above this mean cannot be reached on that seed by any policy greedy in γ.
fn optimum_mean(env: &dyn Env, seed: u64, n: usize, gamma: f64) -> f64 {
    let model = env
        .tabular()
        .unwrap_or_else(|| fail("--optimum needs an environment with a transition table"));
    let mut planner = Planner::new(Method::ValueIteration, gamma, 1e-12, Policy::Uniform);
    planner
        .run(model, 100_000)
        .unwrap_or_else(|e| fail(&format!("value iteration: {e}")));
    let policy = greedy_policy(model, gamma, planner.values());
    let mut env = env.clone_box();
    let base = derive_seed(seed, "eval");
    let mut total = 0.0;
    for i in 0..n {
        let mut obs = env.reset(Some(base.wrapping_add(i as u64)));
        loop {
            let Obs::Discrete(state) = obs else {
                fail("--optimum needs discrete states")
            };
            let step = env
                .step(policy[state])
                .expect("the policy's actions are in range");
            total += step.reward;
            obs = step.obs;
            if step.done() {
                break;
            }
        }
    }
    total / n as f64
}

fn median(mut x: Vec<f64>) -> f64 {
    x.sort_by(f64::total_cmp);
    let n = x.len();
    if n % 2 == 1 {
        x[n / 2]
    } else {
        (x[n / 2 - 1] + x[n / 2]) / 2.0
    }
}

fn main() {
    let args = parse();
    let next = AtomicU64::new(args.first_seed);
    let end = args.first_seed + args.seeds;
    let results = Mutex::new(Vec::new());
    std::thread::scope(|scope| {
        for _ in 0..args.threads {
            scope.spawn(|| {
                loop {
                    let seed = next.fetch_add(1, Ordering::SeqCst);
                    if seed >= end {
                        break;
                    }
                    let o = run_seed(&args, seed);
                    println!(
                        "seed {:>6}  mean {:>9.3}  {}  steps {:>7}  episodes {:>6}  wall {:.2} s  cpu {:.2} s{}{}{}",
                        o.seed,
                        o.mean,
                        match (o.solved, o.optimum) {
                            (true, _) => "solved",
                            (false, Some(best)) if best < o.target => "IMPOSSIBLE",
                            (false, _) => "FAILED",
                        },
                        o.env_steps,
                        o.episodes,
                        o.wall_s,
                        o.cpu_s,
                        if o.stopped_early { "  (stopped early)" } else { "" },
                        if o.diverged { "  DIVERGED" } else { "" },
                        o.optimum.map(|m| format!("  optimum {m:.3}")).unwrap_or_default(),
                    );
                    results.lock().expect("no thread panics holding it").push(o);
                }
            });
        }
    });
    let mut results = results.into_inner().expect("no thread panicked holding it");
    results.sort_by_key(|o| o.seed);
    let n = results.len();
    let solved = results.iter().filter(|o| o.solved).count();
    let walls: Vec<f64> = results.iter().map(|o| o.wall_s).collect();
    let cpus: Vec<f64> = results.iter().map(|o| o.cpu_s).collect();
    let steps: Vec<f64> = results.iter().map(|o| o.env_steps as f64).collect();
    let episodes: Vec<f64> = results.iter().map(|o| o.episodes as f64).collect();
    let max = |x: &[f64]| x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let describe = |o: &Outcome| match o.optimum {
        Some(best) => format!("{} ({:.3}; optimum {best:.3})", o.seed, o.mean),
        None => format!("{} ({:.1})", o.seed, o.mean),
    };
    let (impossible, failed): (Vec<&Outcome>, Vec<&Outcome>) = results
        .iter()
        .filter(|o| !o.solved)
        .partition(|o| o.optimum.is_some_and(|best| best < o.target));
    println!(
        "{} on {}, seeds {}..={}{}: solved {solved}/{n}; wall median {:.2} s, max {:.2} s; cpu median {:.2} s, max {:.2} s; env steps median {:.0}, max {:.0}; episodes median {:.0}, max {:.0}",
        args.agent,
        args.env,
        args.first_seed,
        end.saturating_sub(1),
        if args.settings.is_empty() {
            String::new()
        } else {
            format!(
                " ({})",
                args.settings
                    .iter()
                    .map(|(k, v)| format!("{k}={v}"))
                    .collect::<Vec<_>>()
                    .join(" ")
            )
        },
        median(walls.clone()),
        max(&walls),
        median(cpus.clone()),
        max(&cpus),
        median(steps.clone()),
        max(&steps),
        median(episodes.clone()),
        max(&episodes),
    );
    if args.optimum {
        println!(
            "of the {n} seeds: {solved} solved, {} impossible (even the optimal policy scores below the target on their evaluation episodes), {} failed",
            impossible.len(),
            failed.len()
        );
    }
    let list = |outcomes: &[&Outcome]| {
        outcomes
            .iter()
            .map(|o| describe(o))
            .collect::<Vec<_>>()
            .join(", ")
    };
    if !impossible.is_empty() {
        println!("impossible: {}", list(&impossible));
    }
    if !failed.is_empty() {
        println!("failed: {}", list(&failed));
    }
}
