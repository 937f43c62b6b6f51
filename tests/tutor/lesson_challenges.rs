//! The built-in challenges need understanding: each lesson's is a `predict` or a `fix`
//! (at least four predict, three fix), the numbers the predict hints quote are the real
//! backups, and a fix's broken setup fails on every grading seed. (The lesson scripts in
//! `tests/scripts/` pass each challenge the way its hints say, and a second script per
//! lesson shows the defaults failing.)

use rltutor::lesson::{self, Goal, Lesson};
use rltutor::rl::envs;
use rltutor::rl::planning::{Method, Planner, Policy};
use rltutor::train::Session;

fn lesson(id: &str) -> Lesson {
    let lessons = lesson::builtin();
    lesson::find(&lessons, id).unwrap().clone()
}

/// Every lesson has a predict or a fix among its challenges (a `choose` may follow one);
/// at least four lessons have a predict and three a fix; every challenge has three hints.
#[test]
fn every_lesson_has_a_prediction_or_a_fix() {
    let (mut predict, mut fix) = (0, 0);
    for l in lesson::builtin() {
        let has = |f: fn(&Goal) -> bool| l.challenges.iter().any(|c| f(&c.goal));
        let (p, x) = (
            has(|g| matches!(g, Goal::Predict { .. })),
            has(|g| matches!(g, Goal::Fix { .. })),
        );
        assert!(p || x, "{}: no predict or fix challenge", l.id);
        predict += usize::from(p);
        fix += usize::from(x);
        for c in &l.challenges {
            assert!(
                matches!(
                    c.goal,
                    Goal::Predict { .. } | Goal::Fix { .. } | Goal::Choose { .. }
                ),
                "{}: {:?} does not need understanding",
                l.id,
                c.goal
            );
            assert_eq!(c.hints.len(), 3, "{}: a nudge, the concept, the answer", l.id);
        }
    }
    assert!(
        predict >= 4 && fix >= 3,
        "{predict} lessons with predict, {fix} with fix"
    );
}

/// The backups of state `s` in the first sweeps of value iteration on a lesson's last page.
fn backups(l: &Lesson, gamma: f64, state: usize, n: usize) -> Vec<f64> {
    let setup = l.challenge_setup();
    let env = envs::make(&setup.env, &setup.env_arg_pairs()).unwrap();
    let model = env.tabular().unwrap();
    let mut planner = Planner::new(Method::ValueIteration, gamma, 1e-10, Policy::Uniform);
    (0..n)
        .map(|_| {
            let v = planner.explain(model, state).new_value;
            planner.sweep(model);
            v
        })
        .collect()
}

#[test]
fn the_mdp_hint_quotes_the_real_backups() {
    let got = backups(&lesson("mdp"), 1.0, 0, 3);
    for (g, want) in got.iter().zip([5.0, 6.0 + 1.0 / 3.0, 7.0 + 2.0 / 9.0]) {
        assert!((g - want).abs() < 1e-9, "{got:?}");
    }
}

#[test]
fn the_bellman_script_predicts_the_real_backups() {
    let got = backups(&lesson("bellman"), 1.0, 0, 3);
    for (g, want) in got.iter().zip([-0.04, -0.08, 0.392]) {
        assert!((g - want).abs() < 1e-9, "{got:?}");
    }
}

/// A fix challenge's broken last page, trained and graded as the tutor grades it on each
/// grading seed: none passes.
#[test]
fn every_broken_setup_fails_on_every_grading_seed() {
    for l in lesson::builtin() {
        let Some(g) = l.challenges.iter().find_map(|c| c.goal.seed_grading()) else {
            continue;
        };
        let setup = l.challenge_setup();
        for seed in 1..=g.seeds as u64 {
            let mut session = Session::new(setup.fresh_agent_session(seed).unwrap()).unwrap();
            // A run that diverges (or collapses) fails its seed, as the tutor grades it.
            if session.run_episodes(g.budget).is_err() {
                continue;
            }
            let r = session.evaluate(g.eval_episodes);
            let score = rltutor::app::grading::score(g.metric, &r);
            assert!(
                score < g.threshold,
                "{} seed {seed}: {} = {score}",
                l.id,
                g.metric
            );
        }
    }
}
