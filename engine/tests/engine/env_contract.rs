//! One checker for every registered environment, in the spirit of Gymnasium's `check_env`:
//! each row of `registry::ENTRIES` is made and held to the environment API's contract —
//! observations inside the observation space, episodes that end and then refuse to step,
//! the same run under the same seed (and another under another, where anything is random),
//! the time limit, text renders, and bad input refused with an error rather than a panic.
//! A new environment is checked here as soon as it has its row, without a test of its own.

use crate::support::pairs;
use rand::{RngExt, SeedableRng};
use rltutor_engine::rl::env::{
    BinaryObs, Env, EnvError, Frame, Obs, ObservationSpace, Step, legal_now, strip_ansi,
};
use rltutor_engine::rl::envs::registry::{ENTRIES, EnvEntry};
use rltutor_engine::rl::seeding::Rng;
use std::panic::{AssertUnwindSafe, catch_unwind};

/// Steps of each run: a few hundred, through several episodes of most environments.
const STEPS: usize = 300;

/// Values no argument accepts: not a number, a boolean, a name or a map.
const BAD_VALUES: &[&str] = &["%", "NaN", "1e999", ""];

/// Fails the check it is in with a message, unless `cond` holds.
macro_rules! ensure {
    ($cond:expr, $($why:tt)+) => {
        if !$cond {
            return Err(format!($($why)+));
        }
    };
}

type Outcome = Result<(), String>;

/// One promise, checked on one entry.
type Check = fn(&EnvEntry) -> Outcome;

/// The checks, each run on every entry.
const CHECKS: &[(&str, Check)] = &[
    ("spaces", runs_stay_in_their_spaces),
    ("determinism", the_same_seed_gives_the_same_run),
    ("seeds", the_seed_reaches_what_is_random),
    ("copies", a_copy_runs_on_like_the_original),
    ("time limit", max_episode_steps_truncates),
    ("render", renders_are_text),
    ("bad actions", bad_actions_are_refused),
    ("bad arguments", bad_arguments_are_refused),
    ("bad states", bad_states_are_refused),
];

#[test]
fn every_registered_environment_keeps_the_environment_contract() {
    assert!(
        ENTRIES.len() >= 16,
        "the registry lists {} environments",
        ENTRIES.len()
    );
    let mut failures = Vec::new();
    for entry in ENTRIES {
        for (name, check) in CHECKS {
            let outcome = catch_unwind(AssertUnwindSafe(|| check(entry)))
                .unwrap_or_else(|panic| Err(format!("panicked: {}", panic_text(panic.as_ref()))));
            if let Err(why) = outcome {
                failures.push(format!("{}: {name}: {why}", entry.id));
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} broken promises:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

fn panic_text(panic: &(dyn std::any::Any + Send)) -> String {
    match (panic.downcast_ref::<&str>(), panic.downcast_ref::<String>()) {
        (Some(s), _) => s.to_string(),
        (_, Some(s)) => s.clone(),
        _ => "(no message)".to_string(),
    }
}

fn make(entry: &EnvEntry, args: &[(&str, &str)]) -> Result<Box<dyn Env>, String> {
    entry
        .make(&pairs(args))
        .map_err(|e| format!("make with {args:?} failed: {e}"))
}

/// What a run saw: each reset's observation, each step, each render.
#[derive(Debug, PartialEq)]
enum Event {
    Reset(Obs),
    Step(usize, Step),
    Render(String),
}

/// `steps` steps of uniformly random legal actions drawn from `policy`, starting with
/// `reset(Some(seed))` and resetting without a seed (the stream running on) after each
/// episode; `each` looks at the environment after every reset and step.
fn run(
    env: &mut dyn Env,
    seed: Option<u64>,
    policy: &mut Rng,
    steps: usize,
    mut each: impl FnMut(&dyn Env, &Event) -> Outcome,
) -> Result<Vec<Event>, String> {
    let mut events = Vec::new();
    let mut note = |env: &dyn Env, event: Event, events: &mut Vec<Event>| -> Outcome {
        each(env, &event)?;
        events.push(event);
        Ok(())
    };
    if let Some(seed) = seed {
        let obs = env.reset(Some(seed));
        note(env, Event::Reset(obs), &mut events)?;
    }
    for _ in 0..steps {
        let action = policy.random_range(0..legal_now(env));
        let step = env
            .step(action)
            .map_err(|e| format!("legal action {action} refused: {e}"))?;
        note(env, Event::Step(action, step), &mut events)?;
        events.push(Event::Render(env.ansi()));
        if step.done() {
            let obs = env.reset(None);
            note(env, Event::Reset(obs), &mut events)?;
        }
    }
    Ok(events)
}

fn policy(seed: u64) -> Rng {
    Rng::seed_from_u64(seed)
}

fn in_space(space: &ObservationSpace, obs: &Obs) -> Outcome {
    let values: Vec<f64> = match (space, obs) {
        (ObservationSpace::Discrete(n), Obs::Discrete(s)) => {
            ensure!(s < n, "state {s} outside Discrete({n})");
            return Ok(());
        }
        (ObservationSpace::Box { .. }, Obs::Vector(v)) => v.as_slice().to_vec(),
        (ObservationSpace::Box { .. }, Obs::Binary(b)) => b.to_f64(),
        _ => return Err(format!("{obs:?} is not an observation of {space:?}")),
    };
    let ObservationSpace::Box { low, high } = space else {
        unreachable!("matched above")
    };
    ensure!(
        values.len() == low.len(),
        "{} values in a box of {}",
        values.len(),
        low.len()
    );
    for (i, x) in values.iter().enumerate() {
        ensure!(
            low[i] <= *x && *x <= high[i],
            "value {i} is {x}, outside [{}, {}]",
            low[i],
            high[i]
        );
    }
    Ok(())
}

/// The spaces and counts are well formed, every observation of a long run lies in the
/// observation space and is the environment's `state()`, rewards are finite, and an
/// episode that has ended refuses to step until a reset.
fn runs_stay_in_their_spaces(entry: &EnvEntry) -> Outcome {
    let mut env = make(entry, &[])?;
    let space = env.observation_space();
    ensure!(env.n_actions() > 0, "no actions");
    ensure!(
        env.action_names().len() == env.n_actions() && env.action_names().iter().all(|n| !n.is_empty()),
        "action names {:?} for {} actions",
        env.action_names(),
        env.n_actions()
    );
    if let ObservationSpace::Box { low, high } = &space {
        ensure!(
            !low.is_empty() && low.len() == high.len() && low.iter().zip(high).all(|(l, h)| l <= h),
            "a malformed box {space:?}"
        );
    }
    if let Some((rows, cols, channels)) = env.image_shape() {
        ensure!(
            rows * cols * channels == space.dim(),
            "image {rows}x{cols}x{channels} in {space:?}"
        );
    }
    if let Some(model) = env.tabular() {
        ensure!(
            model.n_actions() == env.n_actions(),
            "the table has {} actions",
            model.n_actions()
        );
        ensure!(
            space.n_states() == Some(model.n_states()),
            "the table has {} states",
            model.n_states()
        );
    }
    if let Some(counts) = env.legal_actions() {
        ensure!(
            Some(counts.len()) == space.n_states()
                && counts.iter().all(|&c| (1..=env.n_actions()).contains(&c)),
            "legal action counts {counts:?}"
        );
    }
    let mut episodes = 0;
    run(env.as_mut(), Some(7), &mut policy(1), STEPS, |env, event| {
        let obs = match event {
            Event::Reset(obs) => obs,
            Event::Step(_, step) => &step.obs,
            Event::Render(_) => return Ok(()),
        };
        in_space(&space, obs)?;
        ensure!(
            env.state() == *obs,
            "state() is {:?}, the observation {obs:?}",
            env.state()
        );
        let Event::Step(_, step) = event else {
            return Ok(());
        };
        ensure!(step.reward.is_finite(), "reward {}", step.reward);
        if step.done() {
            episodes += 1;
            // What training reads at an episode's end, whatever the learner keeps.
            env.is_success(step);
            env.episode_metric(&mut |_| None);
            env.episode_metric(&mut |_| Some(Vec::new()));
            let mut copy = env.clone_box();
            ensure!(
                copy.step(0) == Err(EnvError::EpisodeOver),
                "a step after the episode's end was not refused"
            );
        }
        Ok(())
    })?;
    // Episodes without a time limit may outlast the run; the time limit check ends some.
    ensure!(
        episodes > 0 || entry.max_episode_steps.is_none(),
        "no episode ended in {STEPS} steps"
    );
    Ok(())
}

/// Two environments reset with the same seed and fed the same actions see the same run,
/// renders included; and, as Gymnasium checks, a seeded reset starts where a fresh
/// environment's would, whatever ran before. (Only the start: the bandit keeps the problem
/// its first seeded reset drew, as it documents.)
fn the_same_seed_gives_the_same_run(entry: &EnvEntry) -> Outcome {
    for seed in [0, 11] {
        let mut first = make(entry, &[])?;
        let mut second = make(entry, &[])?;
        let a = run(first.as_mut(), Some(seed), &mut policy(2), STEPS, |_, _| Ok(()))?;
        let b = run(second.as_mut(), Some(seed), &mut policy(2), STEPS, |_, _| Ok(()))?;
        if let Some(i) = (0..a.len().min(b.len())).find(|&i| a[i] != b[i]) {
            return Err(format!("seed {seed}, event {i}: {:?} vs {:?}", a[i], b[i]));
        }
        ensure!(
            a.len() == b.len(),
            "seed {seed}: {} events vs {}",
            a.len(),
            b.len()
        );
        let again = second.reset(Some(seed));
        ensure!(
            a[0] == Event::Reset(again),
            "seed {seed}: reset to {again:?} after a run, {:?} fresh",
            a[0]
        );
    }
    Ok(())
}

/// Whether nothing in the environment is random: its table has one start state and one
/// outcome for every action (CliffWalking, the random walk).
fn deterministic(env: &dyn Env) -> bool {
    env.tabular().is_some_and(|m| {
        m.initial_distribution().len() == 1
            && (0..m.n_states()).all(|s| (0..m.n_actions()).all(|a| m.outcomes(s, a).len() == 1))
    })
}

/// Another seed gives another stream (Gymnasium's check), and another run where anything is
/// random; where nothing is, the seed does not matter.
fn the_seed_reaches_what_is_random(entry: &EnvEntry) -> Outcome {
    let mut env = make(entry, &[])?;
    let mut other = make(entry, &[])?;
    env.reset(Some(1));
    other.reset(Some(2));
    if let (Some(a), Some(b)) = (env.rng(), other.rng()) {
        ensure!(a != b, "seeds 1 and 2 leave the same stream");
    }
    let trace = |env: &mut dyn Env, seed| run(env, Some(seed), &mut policy(3), STEPS, |_, _| Ok(()));
    let base = trace(env.as_mut(), 0)?;
    let mut others = Vec::new();
    for seed in 1..=3 {
        others.push(trace(env.as_mut(), seed)?);
    }
    if deterministic(env.as_ref()) {
        ensure!(
            others.iter().all(|o| *o == base),
            "nothing is random, yet the seed changes the run"
        );
    } else {
        ensure!(
            others.iter().any(|o| *o != base),
            "seeds 0 to 3 give the same {STEPS}-step run"
        );
    }
    Ok(())
}

/// A copy made mid-run (as evaluation makes one) runs on exactly like the original.
fn a_copy_runs_on_like_the_original(entry: &EnvEntry) -> Outcome {
    let mut env = make(entry, &[])?;
    run(env.as_mut(), Some(5), &mut policy(4), 20, |_, _| Ok(()))?;
    let mut copy = env.clone_box();
    let a = run(env.as_mut(), None, &mut policy(6), STEPS, |_, _| Ok(()))?;
    let b = run(copy.as_mut(), None, &mut policy(6), STEPS, |_, _| Ok(()))?;
    ensure!(a == b, "the copy's run differs");
    Ok(())
}

/// The registered limit is the one the environment reports (an environment without one
/// says so); with `max_episode_steps=3` every episode ends by its third step, truncated
/// there unless it terminated before, and then refuses to step.
fn max_episode_steps_truncates(entry: &EnvEntry) -> Outcome {
    let registered = make(entry, &[])?.max_episode_steps();
    ensure!(
        registered == entry.max_episode_steps,
        "made with a limit of {registered:?}, registered with {:?}",
        entry.max_episode_steps
    );
    let unlimited = make(entry, &[("max_episode_steps", "none")])?.max_episode_steps();
    ensure!(unlimited.is_none(), "max_episode_steps=none gives {unlimited:?}");
    let mut env = make(entry, &[("max_episode_steps", "3")])?;
    ensure!(
        env.max_episode_steps() == Some(3),
        "limit {:?}",
        env.max_episode_steps()
    );
    let mut policy = policy(8);
    for seed in 0..20 {
        env.reset(Some(seed));
        for t in 1..=3 {
            let step = env
                .step(policy.random_range(0..legal_now(env.as_ref())))
                .map_err(|e| e.to_string())?;
            if t < 3 {
                ensure!(!step.truncated, "truncated at step {t} of 3");
                if step.terminated {
                    break;
                }
            } else {
                ensure!(step.truncated, "not truncated at step 3: {step:?}");
            }
        }
        ensure!(
            env.step(0) == Err(EnvError::EpisodeOver),
            "seed {seed}: stepped on after the episode's end"
        );
    }
    Ok(())
}

/// The text a frame carries, where it carries any.
fn frame_text(frame: &Frame) -> Vec<String> {
    match frame {
        Frame::Text(t) => t.lines.clone(),
        Frame::Taxi(t) => t.map.clone(),
        Frame::Walk(w) => w.names.clone(),
        _ => Vec::new(),
    }
}

/// The ANSI render is non-empty text whose plain form has no escape left, the frame's own
/// text is plain, and both show no last action after a reset.
fn renders_are_text(entry: &EnvEntry) -> Outcome {
    let mut env = make(entry, &[])?;
    env.reset(Some(0));
    ensure!(
        env.frame().last_action().is_none(),
        "a last action right after a reset"
    );
    run(env.as_mut(), None, &mut policy(10), 30, |env, _| {
        let ansi = env.ansi();
        ensure!(!ansi.trim().is_empty(), "an empty render");
        ensure!(
            !strip_ansi(&ansi).contains('\x1b'),
            "an escape left in the plain render {ansi:?}"
        );
        ensure!(ansi == env.ansi(), "rendering twice gives two texts");
        let text = frame_text(&env.frame());
        ensure!(
            !text.iter().any(|l| l.contains('\x1b')),
            "an escape in the frame's text {text:?}"
        );
        Ok(())
    })?;
    Ok(())
}

/// An action out of range, or not legal where the state limits them, is an error, and the
/// environment steps on afterwards as if it had not been tried.
fn bad_actions_are_refused(entry: &EnvEntry) -> Outcome {
    let mut env = make(entry, &[])?;
    let mut untried = make(entry, &[])?;
    env.reset(Some(4));
    untried.reset(Some(4));
    let n = env.n_actions();
    for action in [n, n + 1, usize::MAX] {
        match env.step(action) {
            Err(EnvError::InvalidAction { action: a, n: m, .. }) if a == action && m == n => {}
            other => return Err(format!("action {action} of {n} gave {other:?}")),
        }
    }
    let legal = legal_now(env.as_ref());
    if legal < n {
        ensure!(
            matches!(env.step(legal), Err(EnvError::IllegalAction { .. })),
            "illegal action {legal} was not refused"
        );
    }
    let a = run(env.as_mut(), None, &mut policy(5), 50, |_, _| Ok(()))?;
    let b = run(untried.as_mut(), None, &mut policy(5), 50, |_, _| Ok(()))?;
    ensure!(a == b, "a refused action changed the run");
    Ok(())
}

/// An unknown argument, one given twice, and values no argument accepts are errors that
/// name the argument; each declared default, written out, is accepted.
fn bad_arguments_are_refused(entry: &EnvEntry) -> Outcome {
    match entry.make(&pairs(&[("no_such_argument", "1")])) {
        Err(EnvError::UnknownArg { key, .. }) if key == "no_such_argument" => {}
        other => {
            return Err(format!(
                "an unknown argument gave {:?}",
                other.map(|e| e.id().to_string())
            ));
        }
    }
    let twice = entry.make(&pairs(&[("max_episode_steps", "5"), ("max_episode_steps", "5")]));
    ensure!(
        matches!(twice, Err(EnvError::BadArg { .. })),
        "an argument given twice was accepted"
    );
    for arg in entry.args() {
        // `none` is how `env list` shows an argument with no default value: not a value to
        // write out (FrozenLake's `desc` refuses it).
        if arg.default != "none" || arg.name == "max_episode_steps" {
            make(entry, &[(arg.name, arg.default.as_ref())])
                .map_err(|e| format!("the default `{}={}` written out: {e}", arg.name, arg.default))?;
        }
        for value in BAD_VALUES.iter().chain(if arg.name == "max_episode_steps" {
            &["0"][..]
        } else {
            &[]
        }) {
            match entry.make(&pairs(&[(arg.name, value)])) {
                Err(EnvError::BadArg { key, .. }) if key == arg.name => {}
                Err(other) => return Err(format!("`{}={value}` gave another error: {other}", arg.name)),
                Ok(_) => return Err(format!("`{}={value}` was accepted", arg.name)),
            }
        }
    }
    Ok(())
}

/// States that are not the environment's, as text or as observations, are errors.
fn bad_states_are_refused(entry: &EnvEntry) -> Outcome {
    let mut env = make(entry, &[])?;
    env.reset(Some(0));
    for text in ["%", "", "-1", "1e999"] {
        ensure!(env.parse_state(text).is_err(), "the state `{text}` was parsed");
    }
    let space = env.observation_space();
    let foreign = match &space {
        ObservationSpace::Discrete(n) => {
            vec![Obs::Discrete(*n), Obs::Discrete(usize::MAX), Obs::vector(&[0.0])]
        }
        ObservationSpace::Box { low, .. } => vec![
            Obs::Discrete(0),
            Obs::vector(&vec![0.0; low.len().min(8) - 1]),
            Obs::Binary(BinaryObs::from_fn(low.len() + 1, |_| false)),
        ],
    };
    for obs in foreign {
        ensure!(
            env.set_state(obs).is_err(),
            "set_state accepted {obs:?} for {space:?}"
        );
    }
    Ok(())
}
