//! The per-episode measure an environment reports (`Env::episode_metric`): recorded with
//! each episode, written by `run --json`, kept by `compare` per run and summarised as curves
//! like the return.

use rltutor_engine::train::compare::summary::Summary;
use rltutor_engine::train::compare::{Arm, Budget, Control, Plan, Varied, train_runs};
use rltutor_engine::train::{Session, SessionConfig};

fn bandit_plan(seeds: u64, episodes: usize) -> Plan {
    Plan {
        env: "Bandit-10".to_string(),
        env_args: Vec::new(),
        arms: vec![Arm {
            label: "q-learning".to_string(),
            agent: "q-learning".to_string(),
            settings: Vec::new(),
        }],
        varied: Varied::Agent {
            agents: vec!["q-learning".to_string()],
        },
        seeds: (0..seeds).collect(),
        budget: Some(Budget::Episodes(episodes)),
        eval_episodes: 0,
    }
}

#[test]
fn every_episode_records_the_environments_measure() {
    let mut session = Session::new(SessionConfig {
        load: None,
        env_id: "Bandit-10".into(),
        env_args: Vec::new(),
        agent: "q-learning".into(),
        settings: Vec::new(),
        seed: 4,
    })
    .unwrap();
    session.keep_all_episodes();
    session.run_episodes(50).unwrap();
    let records = session.metrics().recent();
    assert_eq!(records.len(), 50);
    for r in records {
        let m = r.metric.expect("the bandit measures every pull");
        assert_eq!(m.name, "optimal");
        assert!(m.value == 0.0 || m.value == 1.0, "{}", m.value);
    }
    // A learner on a 10-armed bandit pulls a best arm sometimes and not always.
    let optimal: f64 = records.iter().map(|r| r.metric.unwrap().value).sum();
    assert!(optimal > 0.0 && optimal < 50.0, "{optimal}");
    // Environments without a measure record none.
    let mut taxi = Session::new(SessionConfig {
        load: None,
        env_id: "Taxi-v3".into(),
        env_args: Vec::new(),
        agent: "q-learning".into(),
        settings: Vec::new(),
        seed: 4,
    })
    .unwrap();
    taxi.run_episodes(2).unwrap();
    assert!(taxi.metrics().recent().iter().all(|r| r.metric.is_none()));
}

#[test]
fn compare_keeps_each_runs_measure_and_summarises_it_as_curves() {
    let plan = bandit_plan(6, 40);
    let runs = train_runs(&plan, &(0..6).collect::<Vec<_>>(), 2, &Control::default())
        .unwrap()
        .unwrap();
    for run in &runs {
        let series = run.metric.as_ref().expect("a measure per run");
        assert_eq!(series.name, "optimal");
        assert_eq!(series.values.len(), 40);
    }
    let summary = Summary::of(&plan, &runs);
    let metric = summary.metric.expect("curves of the measure");
    assert_eq!(metric.name, "optimal");
    let band = &metric.curves.arms[0];
    assert_eq!(band.mean.len(), metric.curves.x.len());
    // The curve at the last x is the runs' mean over the last window of episodes.
    let window = metric.curves.window;
    let expected: f64 = runs
        .iter()
        .map(|r| {
            let v = &r.metric.as_ref().unwrap().values;
            v[v.len() - window..].iter().sum::<f64>() / window as f64
        })
        .sum::<f64>()
        / runs.len() as f64;
    assert!((band.mean.last().unwrap() - expected).abs() < 1e-12);
    assert!(band.mean.iter().all(|m| (0.0..=1.0).contains(m)));
    // Same plan, same measure.
    let again = train_runs(&plan, &(0..6).collect::<Vec<_>>(), 1, &Control::default())
        .unwrap()
        .unwrap();
    assert_eq!(runs, again);
    // A plan on an environment with no measure has no such curves.
    let mut taxi = bandit_plan(1, 2);
    taxi.env = "Taxi-v3".into();
    let runs = train_runs(&taxi, &[0], 1, &Control::default()).unwrap().unwrap();
    assert!(runs[0].metric.is_none() && Summary::of(&taxi, &runs).metric.is_none());
}
