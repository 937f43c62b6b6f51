//! Value iteration on FrozenLake 8x8 (slippery, Gymnasium's table from tests/fixtures) at
//! γ = 0.99 to theta 1e-10 (662 sweeps). Target: ≤ 5 ms. Run: `cargo bench --bench planning`.

use criterion::{Criterion, criterion_group, criterion_main};
use rltutor_engine::rl::planning::{Method, Planner, Policy};
use std::hint::black_box;

#[path = "../tests/support/fixtures.rs"]
mod fixtures;

fn value_iteration(c: &mut Criterion) {
    let model = fixtures::frozenlake("8x8_slippery");
    c.bench_function("value_iteration_frozenlake8x8_gamma0.99_theta1e-10", |b| {
        b.iter(|| {
            let mut planner = Planner::new(Method::ValueIteration, 0.99, 1e-10, Policy::Uniform);
            let report = planner.run(black_box(&model), 100_000).unwrap();
            assert_eq!(report.sweep, 662);
            black_box(report)
        })
    });
}

criterion_group!(benches, value_iteration);
criterion_main!(benches);
