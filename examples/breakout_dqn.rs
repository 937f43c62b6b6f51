//! DQN from "pixels" on MinAtar Breakout: the greedy return against frames trained, per seed,
//! beside a random agent's, through the same `Session` as `rltutor run`.
//!
//! ```text
//! cargo run --release --example breakout_dqn -- --seeds 100,101,102 --frames 300000 --every 25000 --eval 50
//! cargo run --release --example breakout_dqn -- --seeds 102 --frames 150000 --every 25000 --eval 50 --player assets/breakout-dqn.json
//! cargo run --release --example breakout_dqn -- --seeds 100,101,102 --frames 50000 --every 25000 --eval 50 --env-arg trail=false
//! ```
//!
//! Each seed trains `dqn` with its defaults on `MinAtar/Breakout-v1` (MinAtar's DQN baseline;
//! sticky actions 0.1 unless `--env-arg sticky=P`) and, every `--every` frames, plays
//! `--eval` greedy episodes on the evaluation seeds (`Session::evaluate`, as `run`'s
//! summary). A line per checkpoint: `seed frames mean_return std cpu_seconds`. A random
//! agent's greedy mean on the same episodes comes first. `--player FILE` writes the last
//! seed's final agent as a player file (`dqn_net::player_file`: the online network in
//! bfloat16) and prints its evaluation after the rounding.

use rltutor::rl::agents::{self, EnvInfo, dqn_net};
use rltutor::rl::envs;
use rltutor::train::{Session, SessionConfig, evaluate};
use std::time::Instant;

const ENV: &str = "MinAtar/Breakout-v1";

struct Args {
    seeds: Vec<u64>,
    frames: u64,
    every: u64,
    eval: usize,
    env_args: Vec<(String, String)>,
    settings: Vec<(String, String)>,
    player: Option<String>,
}

fn fail(why: &str) -> ! {
    eprintln!("breakout_dqn: {why}");
    std::process::exit(2)
}

fn pair(text: &str, flag: &str) -> (String, String) {
    let (k, v) = text
        .split_once('=')
        .unwrap_or_else(|| fail(&format!("{flag} takes NAME=VALUE, got `{text}`")));
    (k.to_string(), v.to_string())
}

fn number<T: std::str::FromStr>(flag: &str, text: &str) -> T {
    text.parse()
        .unwrap_or_else(|_| fail(&format!("{flag} takes a whole number, got `{text}`")))
}

fn parse() -> Args {
    let mut args = Args {
        seeds: vec![100, 101, 102],
        frames: 300_000,
        every: 25_000,
        eval: 50,
        env_args: Vec::new(),
        settings: Vec::new(),
        player: None,
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let value = it
            .next()
            .unwrap_or_else(|| fail(&format!("{flag} needs a value")));
        match flag.as_str() {
            "--seeds" => args.seeds = value.split(',').map(|s| number(&flag, s)).collect(),
            "--frames" => args.frames = number(&flag, &value),
            "--every" => args.every = number::<u64>(&flag, &value).max(1),
            "--eval" => args.eval = number(&flag, &value),
            "--env-arg" => args.env_args.push(pair(&value, &flag)),
            "--set" => args.settings.push(pair(&value, &flag)),
            "--player" => args.player = Some(value),
            _ => fail(&format!(
                "unknown flag `{flag}`; flags: --seeds A,B,C --frames N --every N --eval N --env-arg K=V --set K=V --player FILE"
            )),
        }
    }
    args
}

fn cpu_seconds() -> f64 {
    // utime + stime of this process, from /proc (clock ticks of 1/100 s on Linux).
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let after = stat.rsplit_once(')').map_or("", |(_, rest)| rest);
    let fields: Vec<&str> = after.split_whitespace().collect();
    let tick = |i: usize| fields.get(i).and_then(|f| f.parse::<f64>().ok()).unwrap_or(0.0);
    (tick(11) + tick(12)) / 100.0
}

fn main() {
    let args = parse();
    let env = envs::make(ENV, &args.env_args).unwrap_or_else(|e| fail(&e.to_string()));
    for &seed in &args.seeds {
        let mut random = agents::make("random", &EnvInfo::of(env.as_ref()), &[], seed).unwrap();
        let r = evaluate(env.as_ref(), random.as_mut(), seed, args.eval);
        println!(
            "random seed {seed}: greedy mean {:.3} ± {:.3} over {} episodes",
            r.mean_return, r.std_return, args.eval
        );
    }
    println!("seed frames mean_return std cpu_seconds");
    let mut last = None;
    let last_seed = *args.seeds.last().unwrap_or_else(|| fail("--seeds is empty"));
    for &seed in &args.seeds {
        let config = SessionConfig {
            load: None,
            env_id: ENV.to_string(),
            env_args: args.env_args.clone(),
            agent: "dqn".to_string(),
            settings: args.settings.clone(),
            seed,
        };
        let mut session = Session::new(config).unwrap_or_else(|e| fail(&e.to_string()));
        let (start, wall) = (cpu_seconds(), Instant::now());
        let mut frames = 0;
        while frames < args.frames {
            let n = args.every.min(args.frames - frames);
            if let Err(e) = session.run_steps(n) {
                fail(&format!("seed {seed} diverged: {e:?}"));
            }
            frames += n;
            let r = session.evaluate(args.eval);
            println!(
                "{seed} {frames} {:.3} {:.3} {:.1}",
                r.mean_return,
                r.std_return,
                cpu_seconds() - start
            );
        }
        eprintln!(
            "seed {seed}: {frames} frames in {:.0} s wall",
            wall.elapsed().as_secs_f64()
        );
        last = Some(session);
    }
    if let (Some(path), Some(session)) = (args.player, last) {
        let player =
            dqn_net::player_file(&session.agent().save(), ENV, &args.env_args).unwrap_or_else(|e| fail(&e));
        std::fs::write(&path, serde_json::to_string(&player).unwrap() + "\n")
            .unwrap_or_else(|e| fail(&format!("cannot write `{path}`: {e}")));
        let mut loaded = agents::load(&player, &EnvInfo::of(env.as_ref())).unwrap_or_else(|e| fail(&e));
        let r = evaluate(env.as_ref(), loaded.as_mut(), last_seed, args.eval);
        println!(
            "player file {path}: greedy mean {:.3} ± {:.3} over {} episodes",
            r.mean_return, r.std_return, args.eval
        );
    }
}
