//! The environments against Gymnasium's own output (tests/fixtures/gymnasium, recorded with
//! gymnasium 1.4.0): transition tables entry for entry, ansi renderings byte for byte, and
//! CartPole trajectories bit for bit, through the real binary and through the library.

use crate::support::fixtures::gymnasium as fixture;
use crate::support::stdout_of as rltutor;

use rltutor::rl::env::{Env, Obs};
use rltutor::rl::envs::cartpole::CartPole;
use serde_json::Value;

fn f64_of(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// Compares `{"n_states","n_actions","P"}` printed by `env table` with a fixture's P.
fn assert_same_table(ours: &Value, n_states: usize, n_actions: usize, want: &Value, what: &str) {
    assert_eq!(ours["n_states"], n_states, "{what}");
    assert_eq!(ours["n_actions"], n_actions, "{what}");
    let (ours, want) = (ours["P"].as_array().unwrap(), want.as_array().unwrap());
    assert_eq!(ours.len(), want.len(), "{what}: number of states");
    let mut entries = 0;
    for (s, (ours_s, want_s)) in ours.iter().zip(want).enumerate() {
        let (ours_s, want_s) = (ours_s.as_array().unwrap(), want_s.as_array().unwrap());
        assert_eq!(ours_s.len(), want_s.len(), "{what}: actions of state {s}");
        for (a, (ours_a, want_a)) in ours_s.iter().zip(want_s).enumerate() {
            let (ours_a, want_a) = (ours_a.as_array().unwrap(), want_a.as_array().unwrap());
            assert_eq!(ours_a.len(), want_a.len(), "{what}: P[{s}][{a}] length");
            for (i, (o, w)) in ours_a.iter().zip(want_a).enumerate() {
                let here = format!("{what}: P[{s}][{a}][{i}] = {o} vs Gymnasium's {w}");
                assert_eq!(f64_of(&o[0]).to_bits(), f64_of(&w[0]).to_bits(), "{here}");
                assert_eq!(o[1].as_u64(), w[1].as_u64(), "{here}");
                assert_eq!(f64_of(&o[2]), f64_of(&w[2]), "{here}");
                assert_eq!(o[3].as_bool(), w[3].as_bool(), "{here}");
                entries += 1;
            }
        }
    }
    assert!(entries >= n_states * n_actions);
}

#[test]
fn taxi_table_is_gymnasiums() {
    let want = fixture("taxi_v3_P.json");
    let ours: Value = serde_json::from_str(&rltutor(&["env", "table", "Taxi-v3", "--json"])).unwrap();
    assert_same_table(&ours, 500, 6, &want["P"], "Taxi-v3");
}

#[test]
fn frozenlake_tables_are_gymnasiums() {
    let want = fixture("frozenlake_P.json");
    for (key, map, slippery) in [
        ("4x4_slippery", "4x4", "true"),
        ("4x4_deterministic", "4x4", "false"),
        ("8x8_slippery", "8x8", "true"),
        ("8x8_deterministic", "8x8", "false"),
    ] {
        let table = &want["tables"][key];
        let map_arg = format!("map_name={map}");
        let slip_arg = format!("is_slippery={slippery}");
        let out = rltutor(&[
            "env",
            "table",
            "FrozenLake-v1",
            "--env-arg",
            &map_arg,
            "--env-arg",
            &slip_arg,
            "--json",
        ]);
        let ours: Value = serde_json::from_str(&out).unwrap();
        let n = table["nS"].as_u64().unwrap() as usize;
        assert_same_table(&ours, n, 4, &table["P"], key);
    }
    // The 8x8 registration is the same slippery table.
    let ours: Value =
        serde_json::from_str(&rltutor(&["env", "table", "FrozenLake8x8-v1", "--json"])).unwrap();
    assert_same_table(
        &ours,
        64,
        4,
        &want["tables"]["8x8_slippery"]["P"],
        "FrozenLake8x8-v1",
    );
}

/// Renders one fixture entry (state and last action) with and without `--plain`.
fn assert_renders(env_args: &[&str], entry: &Value, what: &str) {
    let state = entry["state"].to_string();
    let mut args = vec!["env", "render"];
    args.extend_from_slice(env_args);
    args.extend_from_slice(&["--state", &state]);
    let last = entry["lastaction"].as_u64().map(|a| a.to_string());
    if let Some(a) = &last {
        args.extend_from_slice(&["--last-action", a]);
    }
    let coloured = [&args[..], &["--color", "always"]].concat();
    assert_eq!(
        rltutor(&coloured),
        entry["ansi"].as_str().unwrap(),
        "{what}, entry {}",
        entry["index"]
    );
    // Without colour: Gymnasium's stripped text, then one line saying what colour marked.
    args.push("--plain");
    let plain = rltutor(&args);
    let words = plain
        .strip_prefix(entry["plain"].as_str().unwrap())
        .unwrap_or_else(|| panic!("{what} plain, entry {}: {plain}", entry["index"]));
    assert!(
        (words.starts_with("taxi at row") || words.starts_with("agent at row")) && words.lines().count() == 1,
        "{what} plain, entry {}: {words:?}",
        entry["index"]
    );
}

#[test]
fn taxi_ansi_is_gymnasiums() {
    let want = fixture("taxi_v3_ansi.json");
    let entries = want["entries"].as_array().unwrap();
    assert!(entries.len() >= 16);
    for entry in entries {
        assert_renders(&["Taxi-v3"], entry, "Taxi-v3");
    }
}

#[test]
fn frozenlake_ansi_is_gymnasiums() {
    let want = fixture("frozenlake_ansi.json");
    for map in ["4x4", "8x8"] {
        let map_arg = format!("map_name={map}");
        let entries = want["maps"][map]["entries"].as_array().unwrap();
        assert!(!entries.is_empty());
        for entry in entries {
            assert_renders(
                &[
                    "FrozenLake-v1",
                    "--env-arg",
                    &map_arg,
                    "--env-arg",
                    "is_slippery=false",
                ],
                entry,
                map,
            );
        }
    }
}

/// The recorded step through the library: the rendered text after stepping equals the
/// text Gymnasium rendered after the same step (state, then the step's action).
#[test]
fn taxi_steps_reproduce_the_rendered_transitions() {
    let want = fixture("taxi_v3_ansi.json");
    let mut env = rltutor::rl::envs::make("Taxi-v3", &[]).unwrap();
    for entry in want["entries"].as_array().unwrap() {
        if entry["how"] != "step" {
            continue;
        }
        env.reset(Some(0));
        env.set_state(Obs::Discrete(entry["prev_state"].as_u64().unwrap() as usize))
            .unwrap();
        let step = env.step(entry["action"].as_u64().unwrap() as usize).unwrap();
        assert_eq!(step.obs, Obs::Discrete(entry["state"].as_u64().unwrap() as usize));
        assert_eq!(step.reward, f64_of(&entry["reward"]));
        assert_eq!(step.terminated, entry["terminated"].as_bool().unwrap());
        assert_eq!(env.ansi(), entry["ansi"].as_str().unwrap());
    }
}

fn state_of(v: &Value) -> [f64; 4] {
    let a: Vec<f64> = v.as_array().unwrap().iter().map(f64_of).collect();
    [a[0], a[1], a[2], a[3]]
}

fn bits(state: &[f64]) -> Vec<u64> {
    state.iter().map(|x| x.to_bits()).collect()
}

fn trajectories() -> Vec<Value> {
    let want = fixture("cartpole_v1_traj.json");
    let trajectories = want["trajectories"].as_array().unwrap().clone();
    assert!(trajectories.len() >= 20);
    trajectories
}

/// `env trace CartPole-v1 --state ... --actions ... --json` from each recorded start,
/// compared bit for bit up to the first terminated or truncated step.
#[test]
fn cartpole_traces_match_gymnasium_bit_for_bit() {
    for traj in trajectories() {
        let index = &traj["index"];
        let start = state_of(&traj["initial_state"]);
        let state_arg = start.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(",");
        let actions = traj["actions"].as_array().unwrap();
        let actions_arg = actions
            .iter()
            .map(|a| a.to_string())
            .collect::<Vec<_>>()
            .join(",");
        let out = rltutor(&[
            "env",
            "trace",
            "CartPole-v1",
            "--state",
            &state_arg,
            "--actions",
            &actions_arg,
            "--json",
        ]);
        let lines: Vec<Value> = out.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
        assert_eq!(
            bits(&state_of(&lines[0]["obs"])),
            bits(&start),
            "trajectory {index}: start"
        );
        let first_end = (0..actions.len())
            .find(|&k| traj["terminated"][k] == true || traj["truncated"][k] == true)
            .expect("every recorded trajectory ends");
        assert_eq!(
            lines.len(),
            first_end + 2,
            "trajectory {index}: the trace stops at the first end"
        );
        for (k, line) in lines[1..].iter().enumerate() {
            let here = format!("trajectory {index}, step {}", k + 1);
            assert_eq!(line["t"], k + 1, "{here}");
            assert_eq!(line["action"], actions[k], "{here}");
            assert_eq!(
                bits(&state_of(&line["obs"])),
                bits(&state_of(&traj["obs_f64"][k])),
                "{here}"
            );
            assert_eq!(f64_of(&line["reward"]), f64_of(&traj["rewards"][k]), "{here}");
            assert_eq!(line["terminated"], traj["terminated"][k], "{here}");
            assert_eq!(line["truncated"], traj["truncated"][k], "{here}");
        }
    }
}

/// Teacher forcing: every recorded step recomputed from the recorded state before it
/// (including the steps Gymnasium took after the pole fell), and the raw environment's
/// rewards and `terminated` flags over the whole recording (Gymnasium keeps stepping the
/// physics after termination; rewards are 0 while it stays down).
#[test]
fn cartpole_every_recorded_step_from_its_recorded_state() {
    let mut checked = 0;
    for traj in trajectories() {
        let index = &traj["index"];
        let actions = traj["actions"].as_array().unwrap();
        let mut previous = state_of(&traj["initial_state"]);
        for k in 0..actions.len() {
            let want = state_of(&traj["obs_f64"][k]);
            // The hex bit patterns agree with the decimal values.
            let want_bits: Vec<u64> = traj["obs_f64_bits"][k]
                .as_array()
                .unwrap()
                .iter()
                .map(|h| u64::from_str_radix(h.as_str().unwrap(), 16).unwrap())
                .collect();
            assert_eq!(bits(&want), want_bits);
            let action = actions[k].as_u64().unwrap() as usize;
            let got = CartPole::dynamics(previous, action);
            assert_eq!(bits(&got), bits(&want), "trajectory {index}, step {}", k + 1);
            assert_eq!(CartPole::out_of_bounds(&got), traj["terminated"][k] == true);
            previous = want;
            checked += 1;
        }

        let mut raw = CartPole::v1();
        raw.set_state(Obs::vector(&state_of(&traj["initial_state"])))
            .unwrap();
        for k in 0..actions.len() {
            let step = raw.step(actions[k].as_u64().unwrap() as usize).unwrap();
            let here = format!("raw trajectory {index}, step {}", k + 1);
            assert_eq!(
                bits(step.obs.as_vector().unwrap()),
                bits(&state_of(&traj["obs_f64"][k])),
                "{here}"
            );
            assert_eq!(step.reward, f64_of(&traj["rewards"][k]), "{here}");
            assert_eq!(step.terminated, traj["terminated"][k] == true, "{here}");
        }
    }
    assert!(checked > 1500, "{checked}");
}

/// The wrapped environment refuses to step past the end, and marks step 500 truncated.
#[test]
fn cartpole_time_limit_and_end_guard() {
    for traj in trajectories() {
        let mut env = rltutor::rl::envs::make("CartPole-v1", &[]).unwrap();
        env.reset(Some(1));
        env.set_state(Obs::vector(&state_of(&traj["initial_state"])))
            .unwrap();
        let mut ended_at = None;
        for (k, a) in traj["actions"].as_array().unwrap().iter().enumerate() {
            match env.step(a.as_u64().unwrap() as usize) {
                Ok(step) => {
                    assert!(ended_at.is_none());
                    assert_eq!(step.truncated, traj["truncated"][k] == true);
                    if step.done() {
                        ended_at = Some(k);
                        assert_eq!(
                            env.is_success(&step),
                            step.truncated && !step.terminated,
                            "success = lasting to the limit"
                        );
                    }
                }
                Err(e) => {
                    assert!(ended_at.is_some(), "{e}");
                    assert_eq!(e, rltutor::rl::env::EnvError::EpisodeOver);
                }
            }
        }
        assert!(ended_at.is_some());
    }
}

#[test]
fn cartpole_observation_bounds_are_gymnasiums() {
    let want = fixture("cartpole_v1_traj.json");
    let env = CartPole::v1();
    let rltutor::rl::env::ObservationSpace::Box { high, .. } = env.observation_space() else {
        panic!("CartPole has a box")
    };
    let want_high = &want["observation_space"]["high"];
    for i in [0, 2] {
        // Gymnasium stores the bounds as f32.
        assert_eq!(high[i] as f32 as f64, f64_of(&want_high[i]));
    }
    assert!(high[1].is_infinite() && high[3].is_infinite());
}
