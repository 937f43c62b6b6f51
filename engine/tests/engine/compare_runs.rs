//! The comparison engine (`train::compare`): common seeds, shards that cover every run
//! once, the per-arm summary and the banded curves on one grid.

use rltutor_engine::train::compare::summary::{CURVE_POINTS, MIN_WINDOW, Summary};
use rltutor_engine::train::compare::{
    Arm, Budget, Control, Graded, Plan, RunResult, StopAt, Varied, merge, shard, train_run, train_runs,
};

fn plan(arms: usize, seeds: u64) -> Plan {
    let values: Vec<String> = (0..arms).map(|i| format!("0.{}", i + 1)).collect();
    Plan {
        env: "Taxi-v3".to_string(),
        env_args: Vec::new(),
        arms: values
            .iter()
            .map(|v| Arm {
                label: format!("alpha={v}"),
                agent: "q-learning".to_string(),
                settings: vec![("alpha".to_string(), v.clone())],
            })
            .collect(),
        varied: Varied::Param {
            name: "alpha".to_string(),
            values,
        },
        seeds: (100..100 + seeds).collect(),
        budget: Some(Budget::Episodes(30)),
        eval_episodes: 5,
    }
}

/// A made-up run of `arm` with these training returns.
fn run(plan: &Plan, index: usize, returns: Vec<f64>, stopped: Option<usize>, greedy: f64) -> RunResult {
    let (arm, seed) = plan.run_at(index);
    RunResult {
        index,
        arm,
        seed,
        episodes: returns.len(),
        env_steps: 10 * returns.len() as u64,
        stopped_at: stopped.map(|e| StopAt {
            episode: e,
            env_steps: 10 * e as u64,
        }),
        eval: Some(Graded {
            mean_return: greedy,
            std_return: 0.0,
            success_rate: 1.0,
        }),
        solved: Some(greedy >= 7.5),
        diverged: None,
        returns,
        metric: None,
    }
}

#[test]
fn every_arm_trains_on_the_same_seeds() {
    let p = plan(3, 4);
    for seed_i in 0..4 {
        let seeds: Vec<u64> = (0..3).map(|a| p.run_at(seed_i * 3 + a).1).collect();
        assert_eq!(seeds, vec![100 + seed_i as u64; 3]);
        let arms: Vec<usize> = (0..3).map(|a| p.run_at(seed_i * 3 + a).0).collect();
        assert_eq!(arms, vec![0, 1, 2]);
    }
}

#[test]
fn shards_cover_every_run_once() {
    for total in [1, 7, 20] {
        for n in 1..=total.min(6) {
            let mut all: Vec<usize> = (1..=n).flat_map(|i| shard(total, i, n)).collect();
            all.sort_unstable();
            assert_eq!(all, (0..total).collect::<Vec<_>>(), "{total} runs in {n} shards");
        }
    }
}

#[test]
fn runs_do_not_depend_on_threads_or_order() {
    let p = plan(2, 3);
    let all: Vec<usize> = (0..p.total_runs()).collect();
    let one = train_runs(&p, &all, 1, &Control::default())
        .expect("valid")
        .expect("not cancelled");
    let three = train_runs(&p, &all, 3, &Control::default())
        .expect("valid")
        .expect("not cancelled");
    assert_eq!(one, three);
    let alone = train_run(&p, 4, &Control::default())
        .expect("valid")
        .expect("not cancelled");
    assert_eq!(alone, one[4]);
    assert_eq!(merge(&p, three.into_iter().rev().collect()), Ok(one));
}

#[test]
fn a_cancelled_comparison_stops() {
    let p = plan(2, 3);
    let control = Control::default();
    control.cancel.store(true, std::sync::atomic::Ordering::SeqCst);
    let all: Vec<usize> = (0..p.total_runs()).collect();
    assert_eq!(train_runs(&p, &all, 2, &control), Ok(None));
}

#[test]
fn the_summary_counts_solved_and_the_stops_spread() {
    let p = plan(2, 4);
    let runs: Vec<RunResult> = (0..8)
        .map(|i| {
            let stop = (i % 2 == 0).then_some(10 + 10 * i);
            run(
                &p,
                i,
                vec![1.0; 10 + 10 * i],
                stop,
                if i == 6 { 0.0 } else { 8.0 },
            )
        })
        .collect();
    let s = Summary::of(&p, &runs);
    let a = &s.arms[0];
    // Arm 0 is runs 0, 2, 4, 6: stopped at 10, 30, 50, 70; run 6 not solved.
    assert_eq!((a.runs, a.solved, a.stopped), (4, Some(3), 4));
    let e = a.episodes_to_stop.expect("stops");
    assert_eq!((e.median, e.q1, e.q3), (40.0, 25.0, 55.0));
    let g = a.greedy.expect("evaluated");
    assert_eq!((g.mean, g.n), (6.0, 4));
    let b = &s.arms[1];
    assert_eq!((b.stopped, b.episodes_to_stop), (0, None));
    assert_eq!(b.solved, Some(4));
}

#[test]
fn curves_share_one_grid_and_a_finished_run_counts_with_its_greedy_score() {
    let p = plan(2, 2);
    // Arm 0: a short run that stops at 20 episodes on 5.0 (greedy 8.0), a long one on 1.0.
    // Arm 1: two runs of 1000 episodes, rising from 0 to 999.
    let rising: Vec<f64> = (0..1000).map(f64::from).collect();
    let runs = vec![
        run(&p, 0, vec![5.0; 20], Some(20), 8.0),
        run(&p, 1, rising.clone(), None, 8.0),
        run(&p, 2, vec![1.0; 1000], None, 8.0),
        run(&p, 3, rising, None, 8.0),
    ];
    let curves = Summary::of(&p, &runs).curves.expect("episodes were trained");
    assert_eq!(curves.x.len(), CURVE_POINTS);
    assert_eq!(curves.x.last(), Some(&1000));
    assert!(curves.x.windows(2).all(|w| w[0] < w[1]));
    assert_eq!(curves.window, (1000usize.div_ceil(CURVE_POINTS)).max(MIN_WINDOW));
    assert!(curves.carried);
    let arm0 = &curves.arms[0];
    // Up to its end the short run counts with its training returns (5.0), after it with its
    // greedy evaluation (8.0); the long one is 1.0 throughout.
    let at_20 = curves.x.iter().position(|&x| x == 20).expect("20 is on the grid");
    assert_eq!((arm0.min[at_20], arm0.max[at_20]), (1.0, 5.0));
    let end = curves.x.len() - 1;
    assert_eq!((arm0.min[end], arm0.max[end], arm0.mean[end]), (1.0, 8.0, 4.5));
    assert_eq!((arm0.q1[end], arm0.q3[end]), (2.75, 6.25));
    // Arm 1 at episode 1000: the mean of the last `window` returns, 1000 − window ..= 999.
    let w = curves.window;
    assert_eq!(curves.arms[1].mean[end], ((1000 - w) + 999) as f64 / 2.0);
}

#[test]
fn merge_names_what_is_missing_or_repeated() {
    let p = plan(2, 2);
    let runs: Vec<RunResult> = (0..4).map(|i| run(&p, i, vec![1.0], None, 8.0)).collect();
    let missing = merge(&p, runs[..3].to_vec()).unwrap_err();
    assert!(
        missing.contains("1 of the plan's 4 runs are missing (runs 3)"),
        "{missing}"
    );
    let mut twice = runs.clone();
    twice.push(runs[1].clone());
    assert!(merge(&p, twice).unwrap_err().contains("more than once: 1"));
    let mut wrong = runs;
    wrong[2].seed = 7;
    assert!(merge(&p, wrong).unwrap_err().contains("seed 7"));
}

fn base() -> rltutor_engine::train::SessionConfig {
    rltutor_engine::train::SessionConfig {
        load: None,
        env_id: "Taxi-v3".to_string(),
        env_args: Vec::new(),
        agent: "q-learning".to_string(),
        settings: vec![("alpha".to_string(), "0.2".to_string())],
        seed: 7,
    }
}

#[test]
fn a_plan_from_a_pages_run_keeps_its_settings_and_names_bad_values() {
    let param = |values: &[&str]| Varied::Param {
        name: "alpha".to_string(),
        values: values.iter().map(|v| v.to_string()).collect(),
    };
    let p = Plan::from_base(&base(), param(&["0.1", "0.5"]), vec![0, 1], None, 5).unwrap();
    assert_eq!(p.arms[1].label, "alpha=0.5");
    assert_eq!(
        p.arms[1].settings,
        [("alpha".into(), "0.2".into()), ("alpha".into(), "0.5".into())]
    );
    assert_eq!(p.total_runs(), 4);
    // Another agent trains its own defaults; the page's agent keeps the page's settings.
    let agents = Varied::Agent {
        agents: vec!["q-learning".into(), "sarsa".into()],
    };
    let p = Plan::from_base(&base(), agents, vec![0], None, 5).unwrap();
    assert_eq!(p.arms[0].settings, base().settings);
    assert!(p.arms[1].settings.is_empty());
    let refused = |varied: Varied| Plan::from_base(&base(), varied, vec![0], None, 5).unwrap_err();
    assert!(refused(param(&["0.1", "0.10"])).contains("the same value"));
    assert!(refused(param(&["0.1", "7"])).contains("`7`"));
    assert!(refused(param(&["0.1"])).contains("1 arm given"));
    let unknown = refused(Varied::Param {
        name: "alpah".into(),
        values: vec!["1".into(), "2".into()],
    });
    assert!(
        unknown.contains("unknown hyperparameter `alpah`") && unknown.contains("alpha"),
        "{unknown}"
    );
    let agent = refused(Varied::Agent {
        agents: vec!["q-learning".into(), "qlearning".into()],
    });
    assert!(agent.contains("qlearning"), "{agent}");
}

#[test]
fn a_live_comparison_pauses_cancels_and_ends_with_the_engines_numbers() {
    use rltutor_engine::train::compare::live::{LiveCompare, Where};
    let p = plan(2, 2);
    let mut live = LiveCompare::start(p.clone(), Where::Inline);
    assert_eq!(live.latest().unwrap().done, 0);
    live.tick();
    assert_eq!(live.latest().unwrap().done, 1);
    live.set_paused(true);
    live.tick();
    let paused = live.latest().unwrap();
    assert!(paused.paused && paused.done == 1);
    live.set_paused(false);
    for _ in 0..5 {
        live.tick();
    }
    let end = live.latest().unwrap();
    assert!(end.finished && end.done == 4);
    let all: Vec<usize> = (0..4).collect();
    let runs = train_runs(&p, &all, 1, &Control::default()).unwrap().unwrap();
    assert_eq!(end.summary, Some(Summary::of(&p, &runs)));
    // On threads, the same numbers; a cancel ends it with the runs done kept.
    let threaded = LiveCompare::start(p.clone(), Where::Threads(2));
    let end = (0..2000)
        .find_map(|_| {
            std::thread::sleep(std::time::Duration::from_millis(5));
            threaded.latest().filter(|p| p.finished)
        })
        .expect("four short runs end");
    assert_eq!(end.summary, Some(Summary::of(&p, &runs)));
    let mut long = plan(2, 50);
    long.budget = Some(Budget::Episodes(2000));
    let cancelled = LiveCompare::start(long, Where::Threads(2));
    cancelled.cancel();
    let seen = cancelled.latest().unwrap();
    assert!(seen.cancelled && !seen.finished);
}
