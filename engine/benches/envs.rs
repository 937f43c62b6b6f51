//! Raw environment stepping, one core: random actions, resets included in the timed loop
//! (as `/work/shared/peers/bench_env.py` measures Gymnasium). Targets: CartPole ≥ 30 M
//! steps/s, Taxi and FrozenLake ≥ 50 M steps/s.
//!
//! `cargo bench --bench envs` (add `-- --quick` for a shorter run). Two paths per env:
//! `made` is what `rl::envs::make` returns (a boxed, time-limited `dyn Env`, as the trainer
//! uses it); `typed` is the same `TimeLimit<E>` without the box, statically dispatched.
//!
//! On a shared machine wall time counts the moments other processes hold the core.
//! `RLTUTOR_BENCH_CPU_TIME=1 cargo bench --bench envs` measures this thread's on-CPU time
//! instead (`benches/support/cpu_time.rs`), which stays meaningful under load.

#[path = "support/cpu_time.rs"]
mod cpu_time;

use cpu_time::ThreadCpuTime;
use criterion::measurement::Measurement;
use criterion::{Criterion, Throughput};
use rand::{RngExt, SeedableRng};
use rltutor_engine::rl::env::{Env, TimeLimit};
use rltutor_engine::rl::envs::{self, cartpole::CartPole, frozen_lake, taxi::Taxi};
use rltutor_engine::rl::seeding::Rng;
use std::hint::black_box;

const STEPS: u64 = 100_000;

/// Steps `env` `STEPS` times with uniform random actions, resetting when an episode ends.
/// Returns the sum of rewards so that nothing is optimised away.
#[inline(always)]
fn run<E: Env + ?Sized>(env: &mut E, actions: &mut Rng) -> f64 {
    let n = env.n_actions() as u32;
    let mut total = 0.0;
    for _ in 0..STEPS {
        let action = actions.random_range(0..n) as usize;
        let step = env.step(action).expect("a valid action in a running episode");
        total += step.reward;
        if step.terminated || step.truncated {
            env.reset(None);
        }
    }
    total
}

fn bench_env<E: Env + Clone + 'static, M: Measurement>(
    c: &mut Criterion<M>,
    name: &str,
    typed: TimeLimit<E>,
    made: Box<dyn Env>,
) {
    let mut group = c.benchmark_group(name);
    group.throughput(Throughput::Elements(STEPS));
    let mut env = typed;
    env.reset(Some(0));
    let mut actions = Rng::seed_from_u64(1);
    group.bench_function("typed", |b| b.iter(|| black_box(run(&mut env, &mut actions))));
    let mut env = made;
    env.reset(Some(0));
    let mut actions = Rng::seed_from_u64(1);
    group.bench_function("made", |b| b.iter(|| black_box(run(env.as_mut(), &mut actions))));
    group.finish();
}

fn envs_bench<M: Measurement>(c: &mut Criterion<M>) {
    bench_env(
        c,
        "CartPole-v1",
        TimeLimit::new(CartPole::v1(), Some(500)),
        envs::make("CartPole-v1", &[]).unwrap(),
    );
    bench_env(
        c,
        "Taxi-v3",
        TimeLimit::new(Taxi::new(), Some(200)),
        envs::make("Taxi-v3", &[]).unwrap(),
    );
    // Gymnasium's FrozenLake-v1 registration: slippery, 100 steps.
    let lake = |map: &str| {
        let rows = frozen_lake::named_map(map).unwrap();
        TimeLimit::new(
            frozen_lake::FrozenLake::new("FrozenLake-v1", &rows, true),
            Some(100),
        )
    };
    bench_env(
        c,
        "FrozenLake-v1-8x8",
        lake("8x8"),
        envs::make("FrozenLake-v1", &[("map_name".into(), "8x8".into())]).unwrap(),
    );
    bench_env(
        c,
        "FrozenLake-v1",
        lake("4x4"),
        envs::make("FrozenLake-v1", &[]).unwrap(),
    );
}

fn main() {
    if cpu_time::wanted() {
        let mut c = Criterion::default()
            .with_measurement(ThreadCpuTime)
            .configure_from_args();
        envs_bench(&mut c);
        c.final_summary();
    } else {
        let mut c = Criterion::default().configure_from_args();
        envs_bench(&mut c);
        c.final_summary();
    }
}
