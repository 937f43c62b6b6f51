//! The neural-network library against known answers: hand-computed forward and backward
//! values, finite-difference gradient checks in f64 (and the f32 passes against the f64
//! reference), one Adam step by hand, and a small regression learnt to a low loss.

use crate::support::{assert_gradients, central_differences, close};
use nalgebra::DMatrix;
use rand::RngExt;
use rltutor_engine::rl::nn::softmax::{
    log_softmax, log_softmax_backward, policy_gradient_loss, softmax, softmax_backward,
};
use rltutor_engine::rl::nn::{Activation, Adam, Linear, Loss, Mlp, Optimizer, Sgd, Workspace, init};
use rltutor_engine::rl::seeding;

#[test]
fn linear_forward_and_backward_known_values() {
    let mut layer = Linear::<f64>::zeros(2, 2);
    layer.weight = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 3.0, 4.0]);
    layer.bias[0] = 0.5;
    layer.bias[1] = -1.0;
    let x = DMatrix::from_column_slice(2, 1, &[1.0, 1.0]);
    let mut y = DMatrix::zeros(2, 1);
    layer.forward(&x, &mut y);
    assert_eq!(y.as_slice(), &[3.5, 6.0]);

    let dy = DMatrix::from_column_slice(2, 1, &[1.0, 2.0]);
    let mut dx = DMatrix::zeros(2, 1);
    layer.backward(&x, &dy, Some(&mut dx));
    // ∂W = dy·xᵀ, ∂b = dy, dx = Wᵀ·dy.
    assert_eq!(
        layer.grad_weight,
        DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 2.0, 2.0])
    );
    assert_eq!(layer.grad_bias.as_slice(), &[1.0, 2.0]);
    assert_eq!(dx.as_slice(), &[7.0, 10.0]);
}

#[test]
fn mlp_forward_known_values_with_relu_and_tanh() {
    for (activation, hidden) in [
        (Activation::Relu, [2.0, 0.0]),
        (Activation::Tanh, [2f64.tanh(), (-1f64).tanh()]),
    ] {
        let mut net = Mlp::<f64>::new(&[1, 2, 1], activation, &mut seeding::stream(0, "init"));
        net.layers[0].weight = DMatrix::from_column_slice(2, 1, &[2.0, -1.0]);
        net.layers[0].bias.fill(0.0);
        net.layers[1].weight = DMatrix::from_row_slice(1, 2, &[1.0, 3.0]);
        net.layers[1].bias[0] = 0.25;
        let mut ws = net.workspace(1);
        ws.input_mut()[0] = 1.0;
        net.forward(&mut ws);
        let expected = hidden[0] + 3.0 * hidden[1] + 0.25;
        assert!(close(ws.output()[0], expected, 1e-15), "{activation:?}");
    }
}

/// The mean loss of `net` on `(x, y)`, computed by a fresh forward pass.
fn loss_of(net: &Mlp<f64>, x: &DMatrix<f64>, y: &[f64], loss: Loss) -> f64 {
    let mut ws = net.workspace(x.ncols());
    ws.input_mut().copy_from(x);
    net.forward(&mut ws);
    let mut grad = vec![0.0; y.len()];
    loss.mean_with_grad(ws.output().as_slice(), y, &mut grad)
}

/// Analytic gradients (forward, loss, backward) of every parameter, flattened.
fn analytic_grads<T: rltutor_engine::rl::nn::Real>(
    net: &mut Mlp<T>,
    ws: &mut Workspace<T>,
    y: &[T],
    loss: Loss,
) -> Vec<f64> {
    net.forward(ws);
    let mut grad = vec![T::zero(); y.len()];
    loss.mean_with_grad(ws.output().as_slice(), y, &mut grad);
    ws.grad_output.as_mut_slice().copy_from_slice(&grad);
    net.backward(ws);
    let mut out = Vec::new();
    net.for_each_param(|_, _, g| out.extend(g.iter().map(|x| x.as_f64())));
    out
}

/// Central differences of the loss with respect to every parameter.
fn numeric_grads(net: &Mlp<f64>, x: &DMatrix<f64>, y: &[f64], loss: Loss) -> Vec<f64> {
    let mut probe = net.clone();
    central_differences(&net.flat_params(), 1e-6, |p| {
        probe.set_flat_params(p).unwrap();
        loss_of(&probe, x, y, loss)
    })
}

fn random_batch(rng: &mut seeding::Rng, rows: usize, cols: usize, scale: f64) -> DMatrix<f64> {
    DMatrix::from_fn(rows, cols, |_, _| rng.random_range(-scale..scale))
}

#[test]
fn finite_difference_check_of_every_layer_and_loss() {
    // Small sizes (≤ 5, nalgebra's gemv fallback) and large ones (matrixmultiply).
    for sizes in [vec![3, 5, 4, 2], vec![4, 7, 9, 6], vec![2, 1]] {
        for activation in [Activation::Relu, Activation::Tanh] {
            for loss in [Loss::Mse, Loss::Huber] {
                let mut rng = seeding::stream(7, "data");
                let mut net = Mlp::<f64>::new(&sizes, activation, &mut seeding::stream(3, "init"));
                let batch = 8;
                let x = random_batch(&mut rng, sizes[0], batch, 2.0);
                // Targets spread so that Huber sees errors both below and above 1.
                let y: Vec<f64> = (0..sizes[sizes.len() - 1] * batch)
                    .map(|_| rng.random_range(-3.0..3.0))
                    .collect();
                let mut ws = net.workspace(batch);
                ws.input_mut().copy_from(&x);
                let analytic = analytic_grads(&mut net, &mut ws, &y, loss);
                let numeric = numeric_grads(&net, &x, &y, loss);
                let what = format!("{sizes:?} {activation:?} {loss:?}: parameter");
                assert_gradients(&what, &analytic, &numeric, 1e-6);

                // The f32 pass against the f64 reference.
                let mut net32 = net.cast::<f32>();
                let mut ws32 = net32.workspace(batch);
                for (d, s) in ws32.input_mut().iter_mut().zip(x.iter()) {
                    *d = *s as f32;
                }
                let y32: Vec<f32> = y.iter().map(|&v| v as f32).collect();
                let single = analytic_grads(&mut net32, &mut ws32, &y32, loss);
                let scale = analytic.iter().fold(0.0f64, |m, g| m.max(g.abs()));
                for (a, s) in analytic.iter().zip(&single) {
                    assert!((a - s).abs() <= 1e-4 * scale.max(1e-3), "f32 {s} vs f64 {a}");
                }
            }
        }
    }
}

#[test]
fn losses_known_values() {
    assert_eq!(Loss::Huber.value(0.5), 0.125);
    assert_eq!(Loss::Huber.value(-2.0), 1.5);
    assert_eq!(Loss::Huber.derivative(0.5), 0.5);
    assert_eq!(Loss::Huber.derivative(-2.0), -1.0);
    assert_eq!(Loss::Mse.value(-2.0), 4.0);
    assert_eq!(Loss::Mse.derivative(-2.0), -4.0);
    let mut grad = [0.0; 2];
    let mean = Loss::Huber.mean_with_grad(&[1.0, 3.0], &[0.5, 0.0], &mut grad);
    assert_eq!(mean, (0.125 + 2.5) / 2.0);
    assert_eq!(grad, [0.25, 0.5]);
}

#[test]
fn softmax_known_values_and_gradients() {
    let mut p = [0.0; 2];
    softmax(&[0.0, 3f64.ln()], &mut p);
    assert!(close(p[0], 0.25, 1e-15) && close(p[1], 0.75, 1e-15));
    // Large logits do not overflow.
    softmax(&[1000.0, 1000.0], &mut p);
    assert_eq!(p, [0.5, 0.5]);
    let mut lp = [0.0; 3];
    log_softmax(&[1.0, 2.0, 3.0], &mut lp);
    let lse = (1f64.exp() + 2f64.exp() + 3f64.exp()).ln();
    assert!(close(lp[2], 3.0 - lse, 1e-14));

    // Finite differences of L = Σ c_i·softmax(z)_i and L = Σ c_i·log_softmax(z)_i.
    let z = [0.3, -1.2, 0.8, 0.1];
    let c = [0.7, -0.4, 1.5, 0.2];
    let h = 1e-6;
    let eval = |z: &[f64], log: bool| {
        let mut out = [0.0; 4];
        if log {
            log_softmax(z, &mut out);
        } else {
            softmax(z, &mut out);
        }
        out.iter().zip(&c).map(|(o, c)| o * c).sum::<f64>()
    };
    for log in [false, true] {
        let mut probs = [0.0; 4];
        softmax(&z, &mut probs);
        let mut grad = [0.0; 4];
        if log {
            log_softmax_backward(&probs, &c, &mut grad);
        } else {
            softmax_backward(&probs, &c, &mut grad);
        }
        let numeric = central_differences(&z, h, |z| eval(z, log));
        assert_gradients(&format!("log={log} logit"), &grad, &numeric, 1e-7);
    }
}

#[test]
fn policy_gradient_matches_finite_differences_through_a_network() {
    // L = Σ_t −w_t·log π(a_t|s_t) for a softmax policy MLP, against central differences.
    let sizes = [4, 6, 3];
    let mut net = Mlp::<f64>::new(&sizes, Activation::Tanh, &mut seeding::stream(11, "init"));
    let mut rng = seeding::stream(5, "data");
    let batch = 5;
    let x = random_batch(&mut rng, 4, batch, 1.0);
    let actions = [0usize, 2, 1, 2, 0];
    let weights = [1.3, -0.7, 0.4, 2.0, -1.1];
    let total_loss = |net: &Mlp<f64>| {
        let mut ws = net.workspace(batch);
        ws.input_mut().copy_from(&x);
        net.forward(&mut ws);
        let (mut probs, mut grad) = ([0.0; 3], [0.0; 3]);
        (0..batch)
            .map(|t| {
                let logits: Vec<f64> = ws.output().column(t).iter().copied().collect();
                policy_gradient_loss(&logits, actions[t], weights[t], &mut probs, &mut grad)
            })
            .sum::<f64>()
    };
    let mut ws = net.workspace(batch);
    ws.input_mut().copy_from(&x);
    net.forward(&mut ws);
    let (mut probs, mut grad) = ([0.0; 3], [0.0; 3]);
    for t in 0..batch {
        let logits: Vec<f64> = ws.output().column(t).iter().copied().collect();
        policy_gradient_loss(&logits, actions[t], weights[t], &mut probs, &mut grad);
        // The known form: ∂L/∂z = −w·(onehot(a) − π).
        for (i, g) in grad.iter().enumerate() {
            let onehot = if i == actions[t] { 1.0 } else { 0.0 };
            assert!(close(*g, -weights[t] * (onehot - probs[i]), 1e-15));
        }
        ws.grad_output.column_mut(t).copy_from_slice(&grad);
    }
    net.backward(&mut ws);
    let mut analytic = Vec::new();
    net.for_each_param(|_, _, g| analytic.extend_from_slice(g));
    let mut probe = net.clone();
    let numeric = central_differences(&net.flat_params(), 1e-6, |p| {
        probe.set_flat_params(p).unwrap();
        total_loss(&probe)
    });
    assert_gradients("parameter", &analytic, &numeric, 1e-6);
}

#[test]
fn adam_steps_match_hand_computed_numbers() {
    let mut net = Mlp::<f64>::new(&[1, 1], Activation::Relu, &mut seeding::stream(0, "init"));
    net.layers[0].weight[(0, 0)] = 1.0;
    net.layers[0].bias[0] = 0.0;
    let mut adam = Adam::new(&net, 0.1, None);
    // Step 1, g_w = 0.5: m = 0.05, v = 0.00025, m̂ = 0.5, v̂ = 0.25, Δ = 0.1·0.5/(0.5 + 1e-8).
    // g_b = −2: m̂ = −2, v̂ = 4, Δ = 0.1·(−2)/(2 + 1e-8).
    net.layers[0].grad_weight[(0, 0)] = 0.5;
    net.layers[0].grad_bias[0] = -2.0;
    adam.step(&mut net);
    assert!(close(
        net.layers[0].weight[(0, 0)],
        1.0 - 0.1 * 0.5 / (0.5 + 1e-8),
        1e-14
    ));
    assert!(close(net.layers[0].bias[0], 0.1 * 2.0 / (2.0 + 1e-8), 1e-14));
    assert!(close(adam.m[0][0], 0.05, 1e-14) && close(adam.v[0][0], 0.00025, 1e-14));
    // Step 2, same gradient: m = 0.095, v = 0.00049975; m̂ = 0.095/0.19 = 0.5,
    // v̂ = 0.00049975/0.001999 = 0.25: another 0.1 (less ε).
    adam.step(&mut net);
    assert!(close(adam.m[0][0], 0.095, 1e-14) && close(adam.v[0][0], 0.000_499_75, 1e-12));
    assert!(close(net.layers[0].weight[(0, 0)], 0.8, 1e-7));
    assert_eq!(adam.t, 2);
}

#[test]
fn adam_flushes_tiny_moments_to_zero() {
    let mut net = Mlp::<f32>::new(&[1, 1], Activation::Relu, &mut seeding::stream(0, "init"));
    let mut adam = Adam::new(&net, 1e-3, None);
    net.layers[0].grad_weight[(0, 0)] = 1e-3;
    adam.step(&mut net);
    net.layers[0].grad_weight[(0, 0)] = 0.0;
    for _ in 0..20_000 {
        adam.step(&mut net);
    }
    // Without the flush v would sit in f32's subnormal range (0 < v < 1.2e-38).
    assert!(adam.v[0][0] == 0.0 || adam.v[0][0] >= f32::MIN_POSITIVE);
    assert!(adam.m[0][0] == 0.0 || adam.m[0][0].abs() >= f32::MIN_POSITIVE);
}

#[test]
fn gradient_norm_clipping_scales_like_clip_grad_norm() {
    let mut net = Mlp::<f64>::new(&[2, 1], Activation::Relu, &mut seeding::stream(0, "init"));
    let before = net.flat_params();
    net.layers[0].grad_weight[(0, 0)] = 3.0;
    net.layers[0].grad_weight[(0, 1)] = 4.0;
    net.layers[0].grad_bias[0] = 0.0;
    let mut sgd = Sgd {
        lr: 1.0,
        max_grad_norm: Some(1.0),
    };
    sgd.step(&mut net);
    let after = net.flat_params();
    let factor = 1.0 / (5.0 + 1e-6);
    assert!(close(before[0] - after[0], 3.0 * factor, 1e-12));
    assert!(close(before[1] - after[1], 4.0 * factor, 1e-12));
    assert_eq!(before[2], after[2]);
}

#[test]
fn initialisation_is_pytorch_uniform_and_seeded() {
    assert!(close(
        init::kaiming_uniform_bound(64, 5f64.sqrt()),
        1.0 / 8.0,
        1e-15
    ));
    let net = Mlp::<f32>::new(&[64, 256, 2], Activation::Relu, &mut seeding::stream(9, "init"));
    let same = Mlp::<f32>::new(&[64, 256, 2], Activation::Relu, &mut seeding::stream(9, "init"));
    let other = Mlp::<f32>::new(&[64, 256, 2], Activation::Relu, &mut seeding::stream(10, "init"));
    assert_eq!(net, same);
    assert_ne!(net.flat_params(), other.flat_params());
    for (layer, fan_in) in net.layers.iter().zip([64.0f32, 256.0]) {
        let bound = 1.0 / fan_in.sqrt();
        let max = layer.weight.iter().fold(0.0f32, |m, w| m.max(w.abs()));
        assert!(max <= bound && max > 0.95 * bound, "max |w| {max}, bound {bound}");
        assert!(layer.bias.iter().all(|b| b.abs() <= bound));
        // Uniform on ±bound has variance bound²/3.
        let var = layer.weight.iter().map(|w| w * w).sum::<f32>() / layer.weight.len() as f32;
        assert!((var / (bound * bound / 3.0) - 1.0).abs() < 0.1, "variance {var}");
    }
}

#[test]
fn a_small_regression_is_learnt_to_a_low_loss() {
    // y = sin(x) on [−π, π] with a 1-32-32-1 tanh network and Adam.
    let mut net = Mlp::<f32>::new(&[1, 32, 32, 1], Activation::Tanh, &mut seeding::stream(1, "init"));
    let mut adam = Adam::new(&net, 1e-2, None);
    let mut ws = net.workspace(64);
    let mut rng = seeding::stream(2, "data");
    let mut targets = vec![0.0f32; 64];
    let mut grad = vec![0.0f32; 64];
    let mut last = f32::INFINITY;
    for step in 0..3000 {
        for (x, y) in ws.input_mut().iter_mut().zip(targets.iter_mut()) {
            *x = rng.random_range(-std::f32::consts::PI..std::f32::consts::PI);
            *y = x.sin();
        }
        net.forward(&mut ws);
        let loss = Loss::Mse.mean_with_grad(ws.output().as_slice(), &targets, &mut grad);
        ws.grad_output.as_mut_slice().copy_from_slice(&grad);
        net.backward(&mut ws);
        adam.step(&mut net);
        if step == 0 {
            assert!(loss > 0.1, "the untrained network should be poor: {loss}");
        }
        last = loss;
    }
    assert!(last < 2e-3, "final loss {last}");
}
