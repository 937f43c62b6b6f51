//! `rltutor run` with the neural agents' defaults solves CartPole: it stops once a greedy
//! check on seeds of its own says solved, and the final evaluation (on other seeds) agrees.

use crate::support::words;

fn summary(args: &[&str]) -> serde_json::Value {
    let out = crate::support::command()
        .args(args)
        .arg("--json")
        .output()
        .expect("run the binary");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).expect("utf-8");
    serde_json::from_str(text.lines().last().expect("a summary line")).expect("json")
}

#[test]
fn dqn_defaults_solve_cartpole_v1_within_50k_steps() {
    let s = summary(&["run", "--env", "CartPole-v1", "--agent", "dqn", "--seed", "1"]);
    assert_eq!(s["solved"], true, "{s}");
    assert!(s["eval"]["mean_return"].as_f64().unwrap() >= 475.0, "{s}");
    assert!(s["env_steps"].as_u64().unwrap() <= 50_000, "{s}");
    assert_eq!(s["stopped_when_solved"], true, "{s}");
}

#[test]
fn reinforce_defaults_solve_cartpole_v1_within_1000_episodes() {
    let s = summary(&words("run --env CartPole-v1 --agent reinforce --seed 0"));
    assert_eq!(s["solved"], true, "{s}");
    assert!(s["episodes"].as_u64().unwrap() <= 1_000, "{s}");
}

#[test]
fn no_early_stop_trains_the_whole_budget() {
    let s = summary(&words(
        "run --env CartPole-v1 --agent reinforce --seed 0 --episodes 40 --no-early-stop --eval-episodes 1",
    ));
    assert_eq!(s["episodes"], 40, "{s}");
    assert!(
        s.get("stopped_when_solved").is_none() || s["stopped_when_solved"] == false,
        "{s}"
    );
}
