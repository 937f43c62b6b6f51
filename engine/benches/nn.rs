//! Speed of the neural-network agents' inner loops.
//!
//! `cargo bench --bench nn` — targets: one DQN gradient step with the defaults (batch 64,
//! 4-80-80-2, Double DQN: forward of the target network and twice of the online one, Huber
//! loss, backward, Adam) ≤ 80 µs; choosing an action (batch-1 forward) ≤ 1 µs. One training step of MinAtar's convolutional Q-network
//! (batch 32, 10×10×4 → 16 filters 3×3 → 128 → 3) is reported against its FLOP count
//! (`cargo bench --bench nn -- conv`).

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use rand::RngExt;
use rltutor_engine::rl::agents::dqn::DqnAgent;
use rltutor_engine::rl::agents::{Agent, EnvInfo, Experience};
use rltutor_engine::rl::env::{Obs, ObservationSpace};
use rltutor_engine::rl::nn::conv::ConvNet;
use rltutor_engine::rl::nn::{Activation, Adam, Loss, Mlp, Optimizer};
use rltutor_engine::rl::seeding;
use std::hint::black_box;

fn cartpole_info() -> EnvInfo {
    let high = vec![4.8, f64::INFINITY, 0.418, f64::INFINITY];
    EnvInfo {
        id: "CartPole-v1".to_string(),
        observation_space: ObservationSpace::Box {
            low: high.iter().map(|h| -h).collect(),
            high,
        },
        n_actions: 2,
        max_abs_reward: Some(1.0),
        image: None,
        legal_actions: None,
    }
}

/// A DQN agent (defaults: 80,80 ReLU, batch 64, Double DQN) with 5000 random transitions stored.
fn filled_dqn() -> DqnAgent {
    let mut agent = DqnAgent::new(&cartpole_info(), 0);
    agent.set_param("learning_starts", "1000000").unwrap();
    let mut rng = seeding::stream(0, "bench");
    let mut random_obs = || Obs::vector(&(0..4).map(|_| rng.random_range(-0.2..0.2)).collect::<Vec<f64>>());
    for k in 0..5000 {
        let experience = Experience {
            obs: random_obs(),
            action: k % 2,
            reward: 1.0,
            next_obs: random_obs(),
            terminated: k % 50 == 49,
            truncated: false,
        };
        agent.observe(&experience).unwrap();
    }
    agent
}

fn bench(c: &mut Criterion) {
    let mut agent = filled_dqn();
    c.bench_function("dqn gradient step (defaults: batch 64, 4-80-80-2, double)", |b| {
        b.iter(|| black_box(agent.gradient_step().unwrap()))
    });
    let obs = Obs::vector(&[0.01, -0.02, 0.03, 0.04]);
    let mut ties = seeding::stream(0, "ties");
    c.bench_function("dqn choose action (batch 1)", |b| {
        b.iter(|| black_box(agent.greedy_action(black_box(&obs), &mut ties)))
    });

    // The bare network step without the agent around it: forward, Huber, backward, Adam.
    let mut net = Mlp::<f32>::new(&[4, 64, 64, 2], Activation::Relu, &mut seeding::stream(0, "init"));
    let mut adam = Adam::new(&net, 1e-3, Some(10.0));
    let mut ws = net.workspace(64);
    let mut rng = seeding::stream(1, "data");
    for x in ws.input_mut().iter_mut() {
        *x = rng.random_range(-1.0..1.0);
    }
    let targets = vec![1.0f32; 128];
    let mut grad = vec![0.0f32; 128];
    c.bench_function("mlp train step (batch 64, 4-64-64-2)", |b| {
        b.iter(|| {
            net.forward(&mut ws);
            let loss = Loss::Huber.mean_with_grad(ws.output().as_slice(), &targets, &mut grad);
            ws.grad_output.as_mut_slice().copy_from_slice(&grad);
            net.backward(&mut ws);
            adam.step(&mut net);
            black_box(loss)
        })
    });
}

/// MinAtar's DQN network on Breakout, f32, batch 32 of random 0/1 boards: forward, Huber
/// loss, backward, and a plain gradient step (`θ ← θ − lr·g`, so that the figure is the
/// network's; an optimizer adds a few operations per parameter). The throughput criterion
/// prints is in FLOP/s: 2 per multiply-add of the forward pass, and of the backward pass's
/// weight gradients (as many) and input gradients (every linear layer's; the convolution's
/// input gradient is not needed and not computed).
fn conv_bench(c: &mut Criterion) {
    const BATCH: usize = 32;
    let mut net = ConvNet::<f32>::new((10, 10, 4), 16, 3, &[128], 3, &mut seeding::stream(0, "init"));
    let mut ws = net.workspace(BATCH);
    let mut rng = seeding::stream(1, "boards");
    for x in ws.input.iter_mut() {
        *x = f32::from(u8::from(rng.random_bool(0.1)));
    }
    let forward_macs = net.forward_macs();
    let head_input_macs: usize = net.head.iter().map(|l| l.fan_in() * l.fan_out()).sum();
    let step_flops = 2 * BATCH * (2 * forward_macs + head_input_macs);
    println!(
        "conv Q-network: {} parameters, {forward_macs} multiply-adds per sample forward; one batch-{BATCH} training step = {step_flops} FLOP ({:.2} MFLOP)",
        net.n_params(),
        step_flops as f64 / 1e6
    );
    let targets = vec![0.5f32; 3 * BATCH];
    let mut grad = vec![0.0f32; 3 * BATCH];
    let mut group = c.benchmark_group("conv");
    group.throughput(Throughput::Elements(step_flops as u64));
    group.bench_function(
        "conv q-network train step (batch 32, 10x10x4 -> 16x3x3 -> 128 -> 3)",
        |b| {
            b.iter(|| {
                net.forward(&mut ws);
                let loss = Loss::Huber.mean_with_grad(ws.output().as_slice(), &targets, &mut grad);
                ws.grad_output.as_mut_slice().copy_from_slice(&grad);
                net.backward(&mut ws);
                net.for_each_param(|_, p, g| {
                    for (p, &g) in p.iter_mut().zip(g) {
                        *p -= 1e-4 * g;
                    }
                });
                black_box(loss)
            })
        },
    );
    group.throughput(Throughput::Elements((2 * BATCH * forward_macs) as u64));
    group.bench_function("conv q-network forward (batch 32)", |b| {
        b.iter(|| {
            net.forward(&mut ws);
            black_box(ws.output()[0])
        })
    });
    group.finish();
}

criterion_group!(benches, bench, conv_bench);
criterion_main!(benches);
