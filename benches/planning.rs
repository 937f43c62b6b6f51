//! Value iteration on FrozenLake 8x8 (slippery, Gymnasium's table from tests/fixtures) at
//! γ = 0.99 to theta 1e-10 (662 sweeps). Target: ≤ 5 ms. Run: `cargo bench --bench planning`.

use criterion::{Criterion, criterion_group, criterion_main};
use rltutor::rl::planning::{Method, Planner, Policy};
use rltutor::rl::tabular::{TabularModel, Transition};
use std::hint::black_box;

fn frozenlake_8x8() -> TabularModel {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/gymnasium/frozenlake_P.json"
    );
    let data: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let p = data["tables"]["8x8_slippery"]["P"].as_array().unwrap();
    let table = p
        .iter()
        .map(|actions| {
            actions
                .as_array()
                .unwrap()
                .iter()
                .map(|entries| {
                    entries
                        .as_array()
                        .unwrap()
                        .iter()
                        .map(|e| Transition {
                            prob: e[0].as_f64().unwrap(),
                            next: e[1].as_u64().unwrap() as usize,
                            reward: e[2].as_f64().unwrap(),
                            terminated: e[3].as_bool().unwrap(),
                        })
                        .collect()
                })
                .collect()
        })
        .collect();
    TabularModel::new(table, vec![(0, 1.0)])
}

fn value_iteration(c: &mut Criterion) {
    let model = frozenlake_8x8();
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
