use super::*;

fn info(n_states: usize, n_actions: usize) -> EnvInfo {
    EnvInfo {
        id: "Test-v0".to_string(),
        observation_space: ObservationSpace::Discrete(n_states),
        n_actions,
        max_abs_reward: Some(1.0),
        image: None,
        legal_actions: None,
    }
}

fn step(s: usize, a: usize, r: f64, s2: usize, terminated: bool) -> Experience {
    Experience {
        obs: Obs::Discrete(s),
        action: a,
        reward: r,
        next_obs: Obs::Discrete(s2),
        terminated,
        truncated: false,
    }
}

#[test]
fn q_learning_update_has_its_numbers() {
    let mut agent = TabularQ::new(Rule::QLearning, &info(3, 2), 1).unwrap();
    agent.set_param("alpha", "0.5").unwrap();
    agent.set_param("gamma", "0.9").unwrap();
    agent.q[2 * 2 + 1] = 2.0; // Q(2,1) = 2
    let learned = agent.observe(&step(0, 1, 1.0, 2, false)).unwrap();
    // target 1 + 0.9·2 = 2.8; δ = 2.8; Q(0,1) = 1.4
    assert!((learned.td_error.unwrap() - 2.8).abs() < 1e-12);
    assert!((agent.q[1] - 1.4).abs() < 1e-12);
    let e = agent.explain_last_update().unwrap();
    assert_eq!(e.cell_written, Some((0, 1)));
    assert_eq!(e.cells_read, vec![(0, 1), (2, 0), (2, 1)]);
    assert_eq!(e.substituted, "1.4 ← 0 + 0.5·[1 + 0.9·2 − 0]");
    assert!(e.formula.contains("max_a'"));
}

#[test]
fn terminated_steps_do_not_bootstrap() {
    let mut agent = TabularQ::new(Rule::QLearning, &info(2, 2), 1).unwrap();
    agent.set_param("alpha", "1").unwrap();
    agent.q[2] = 100.0;
    agent.observe(&step(0, 0, 1.0, 1, true)).unwrap();
    assert_eq!(agent.q[0], 1.0);
    let e = agent.explain_last_update().unwrap();
    assert_eq!(e.cells_read, vec![(0, 0)]);
    assert!(e.notes[0].contains("terminal"));
}

#[test]
fn sarsa_learns_from_the_action_it_then_takes() {
    let mut agent = TabularQ::new(Rule::Sarsa, &info(3, 2), 4).unwrap();
    agent.set_param("alpha", "1").unwrap();
    agent.set_param("gamma", "1").unwrap();
    agent.set_param("epsilon", "1").unwrap();
    agent.set_param("epsilon_schedule", "constant").unwrap();
    agent.q[2 * 2] = 5.0;
    agent.q[2 * 2 + 1] = -5.0;
    agent.observe(&step(0, 0, 0.0, 2, false)).unwrap();
    let u = agent.last.unwrap();
    let a_next = u.next_action.unwrap();
    assert_eq!(agent.q[0], agent.q[2 * 2 + a_next]);
    assert_eq!(agent.act(&Obs::Discrete(2)), a_next);
}

#[test]
fn all_zero_greedy_ties_are_broken_at_random() {
    let mut agent = TabularQ::new(Rule::QLearning, &info(1, 4), 9).unwrap();
    agent.set_param("epsilon", "0").unwrap();
    agent.set_param("epsilon_schedule", "constant").unwrap();
    let mut seen = [false; 4];
    for _ in 0..200 {
        seen[agent.act(&Obs::Discrete(0))] = true;
    }
    assert_eq!(seen, [true; 4]);
    agent.q[2] = 1.0;
    assert!((0..50).all(|_| agent.act(&Obs::Discrete(0)) == 2));
    assert_eq!(agent.action_probabilities(0), vec![0.0, 0.0, 1.0, 0.0]);
}

#[test]
fn epsilon_greedy_probabilities_share_the_greedy_mass() {
    let mut agent = TabularQ::new(Rule::QLearning, &info(1, 4), 9).unwrap();
    agent.set_param("epsilon", "0.4").unwrap();
    agent.set_param("epsilon_schedule", "constant").unwrap();
    agent.q[1] = 1.0;
    agent.q[3] = 1.0;
    let p = agent.action_probabilities(0);
    assert_eq!(p, vec![0.1, 0.4, 0.1, 0.4]);
}

#[test]
fn bad_values_name_the_value_and_the_range() {
    let mut agent = TabularQ::new(Rule::QLearning, &info(2, 2), 1).unwrap();
    let e = agent.set_param("gamma", "1.5").unwrap_err();
    assert_eq!(e.to_string(), "gamma must be a number in [0, 1], got `1.5`");
    let e = agent.set_param("gama", "0.5").unwrap_err().to_string();
    assert!(e.contains("did you mean `gamma`"), "{e}");
}

#[test]
fn saved_agents_continue_exactly() {
    let mut agent = TabularQ::new(Rule::Sarsa, &info(4, 3), 7).unwrap();
    for i in 0..50 {
        let s = i % 4;
        let a = agent.act(&Obs::Discrete(s));
        agent
            .observe(&step(s, a, (i % 3) as f64 - 1.0, (s + 1) % 4, i % 7 == 0))
            .unwrap();
        if i % 7 == 0 {
            agent.end_episode();
        }
    }
    let saved = agent.save();
    let text = serde_json::to_string(&saved).unwrap();
    let mut loaded = TabularQ::load(Rule::Sarsa, &serde_json::from_str(&text).unwrap(), &info(4, 3)).unwrap();
    assert_eq!(loaded.q, agent.q);
    for i in 0..100 {
        let s = i % 4;
        let (a, b) = (agent.act(&Obs::Discrete(s)), loaded.act(&Obs::Discrete(s)));
        assert_eq!(a, b);
        let e = step(s, a, 1.0, (s + 3) % 4, i % 5 == 0);
        assert_eq!(agent.observe(&e), loaded.observe(&e));
    }
    assert_eq!(agent.save(), loaded.save());
}

#[test]
fn continuous_observations_are_bucketed() {
    let env = EnvInfo {
        id: "CartPole-v0".to_string(),
        observation_space: ObservationSpace::Box {
            low: vec![-4.8, f64::NEG_INFINITY, -0.42, f64::NEG_INFINITY],
            high: vec![4.8, f64::INFINITY, 0.42, f64::INFINITY],
        },
        n_actions: 2,
        max_abs_reward: Some(1.0),
        image: None,
        legal_actions: None,
    };
    let mut agent = TabularQ::new(Rule::QLearning, &env, 0).unwrap();
    assert_eq!(agent.n_states(), 72);
    agent.set_param("buckets", "1,1,3,3").unwrap();
    assert_eq!(agent.n_states(), 9);
    assert!(agent.set_param("bounds", "1,2,3").is_err());
    assert_eq!(agent.state_of(&Obs::vector(&[0.0, 0.0, 0.0, 0.0])), 4);
}
