//! Prints what the tutor's update microscope shows for A2C, PPO or the imitation
//! baseline after some training, and what `inspect` shows for the current state.
//!
//! ```text
//! cargo run --release --example ac_explain -- a2c 2000          # agent, env steps
//! cargo run --release --example ac_explain -- ppo 5000 --set clip_range=0.1
//! cargo run --release --example ac_explain -- imitation 30000 --set games=1000
//! ```

use rltutor::train::{Session, SessionConfig};

fn main() {
    let mut args = std::env::args().skip(1);
    let kind = args.next().unwrap_or_else(|| "a2c".to_string());
    let steps: u64 = args.next().and_then(|s| s.parse().ok()).unwrap_or(2000);
    let mut settings = Vec::new();
    while let Some(arg) = args.next() {
        assert_eq!(arg, "--set", "unknown argument {arg}");
        let kv = args.next().expect("--set K=V");
        let (k, v) = kv.split_once('=').expect("--set K=V");
        settings.push((k.to_string(), v.to_string()));
    }
    let mut session = Session::new(SessionConfig {
        load: None,
        env_id: "CartPole-v1".to_string(),
        env_args: Vec::new(),
        agent: kind,
        settings,
        seed: 0,
    })
    .unwrap_or_else(|e| panic!("{e}"));
    session.run_steps(steps).unwrap_or_else(|d| panic!("{d}"));
    let obs = session.obs();
    let view = session.agent_mut().inspect(&obs);
    println!("inspect: π = {:?}", view.probabilities.unwrap_or_default());
    for (name, value) in view.scalars {
        println!("  {name} = {value:.4}");
    }
    match session.agent().explain_last_update() {
        None => println!("no update yet"),
        Some(e) => {
            println!("\n{}\n{}", e.formula, e.substituted);
            for t in &e.terms {
                println!("  {:<20} {:>12.5}  {}", t.symbol, t.value, t.meaning);
            }
            for n in &e.notes {
                println!("  · {n}");
            }
        }
    }
    if let Some(last) = session.metrics().last() {
        println!("\nlast episode: return {} {:?}", last.ret, last.report);
    }
}
