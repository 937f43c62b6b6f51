//! The convolution layer and the convolutional Q-network against known answers: a
//! hand-computed convolution, the im2col layout against a direct loop, finite-difference
//! gradient checks in f64 of the layer (weights, biases and input) and of the whole
//! network (with the f32 pass against the f64 reference), and MinAtar's network's size.

use crate::support::{assert_gradients, central_differences, close};
use nalgebra::DMatrix;
use rand::RngExt;
use rltutor_engine::rl::nn::Loss;
use rltutor_engine::rl::nn::conv::{Conv2d, ConvNet, flatten};
use rltutor_engine::rl::seeding;

fn random(rng: &mut seeding::Rng, rows: usize, cols: usize) -> DMatrix<f64> {
    DMatrix::from_fn(rows, cols, |_, _| rng.random_range(-1.0..1.0))
}

/// The convolution written as its definition: out[y][x][f] = b[f] + Σ w[f][ky][kx][c]·in[y+ky][x+kx][c].
fn direct(conv: &Conv2d<f64>, x: &DMatrix<f64>) -> DMatrix<f64> {
    let (oh, ow) = conv.out_size();
    let (k, ch, f) = (conv.kernel, conv.in_channels, conv.filters());
    let mut y = DMatrix::zeros(conv.out_len(), x.ncols());
    for b in 0..x.ncols() {
        for oy in 0..oh {
            for ox in 0..ow {
                for filter in 0..f {
                    let mut sum = conv.bias[filter];
                    for ky in 0..k {
                        for kx in 0..k {
                            for c in 0..ch {
                                let pixel = ((oy + ky) * conv.width + ox + kx) * ch + c;
                                sum += conv.weight[(filter, (ky * k + kx) * ch + c)] * x[(pixel, b)];
                            }
                        }
                    }
                    y[((oy * ow + ox) * f + filter, b)] = sum;
                }
            }
        }
    }
    y
}

fn conv_forward(conv: &Conv2d<f64>, x: &DMatrix<f64>) -> DMatrix<f64> {
    let mut cols = conv.cols_buffer(x.ncols());
    let mut y = DMatrix::zeros(conv.out_len(), x.ncols());
    conv.forward(x, &mut cols, &mut y);
    y
}

#[test]
fn a_convolution_by_hand() {
    // A 3×3 one-channel image 1..9, one 2×2 filter [[1, 0], [0, -1]] and bias 0.5: each
    // output is top-left − bottom-right + 0.5 = −4 + 0.5.
    let mut conv = Conv2d::<f64>::zeros((3, 3, 1), 1, 2);
    conv.weight = DMatrix::from_row_slice(1, 4, &[1.0, 0.0, 0.0, -1.0]);
    conv.bias[0] = 0.5;
    let x = DMatrix::from_column_slice(9, 1, &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]);
    assert_eq!(conv_forward(&conv, &x).as_slice(), &[-3.5, -3.5, -3.5, -3.5]);
    // A filter reading only the second channel of a 2-channel image picks that channel out.
    let mut pick = Conv2d::<f64>::zeros((2, 2, 2), 1, 1);
    pick.weight = DMatrix::from_row_slice(1, 2, &[0.0, 1.0]);
    let x = DMatrix::from_column_slice(8, 1, &[1.0, 10.0, 2.0, 20.0, 3.0, 30.0, 4.0, 40.0]);
    assert_eq!(conv_forward(&pick, &x).as_slice(), &[10.0, 20.0, 30.0, 40.0]);
}

#[test]
fn im2col_and_gemm_equal_the_definition() {
    let mut rng = seeding::stream(1, "conv data");
    for (image, filters, kernel) in [
        ((5, 4, 2), 3, 3),
        ((10, 10, 4), 16, 3),
        ((3, 6, 1), 2, 1),
        ((4, 4, 3), 5, 4),
    ] {
        let conv = Conv2d::<f64>::new(image, filters, kernel, &mut seeding::stream(2, "init"));
        let x = random(&mut rng, conv.in_len(), 5);
        let (ours, want) = (conv_forward(&conv, &x), direct(&conv, &x));
        for (a, b) in ours.iter().zip(want.iter()) {
            assert!(close(*a, *b, 1e-13), "{image:?} {filters} {kernel}: {a} vs {b}");
        }
    }
}

#[test]
fn flatten_changes_the_shape_not_the_values() {
    let mut m = DMatrix::from_fn(3, 4, |r, c| (r + 10 * c) as f64);
    let before = m.as_slice().to_vec();
    flatten(&mut m, 6, 2);
    assert_eq!(m.shape(), (6, 2));
    assert_eq!(m.as_slice(), &before[..]);
}

/// The layer alone, on L = Σ c·y for random c: ∂W, ∂b and ∂x against central differences.
#[test]
fn finite_difference_check_of_the_conv_layer() {
    let h = 1e-6;
    let mut rng = seeding::stream(3, "conv fd");
    let mut conv = Conv2d::<f64>::new((5, 4, 2), 3, 3, &mut seeding::stream(4, "init"));
    let batch = 3;
    let x = random(&mut rng, conv.in_len(), batch);
    let c = random(&mut rng, conv.out_len(), batch);
    let loss = |conv: &Conv2d<f64>, x: &DMatrix<f64>| conv_forward(conv, x).dot(&c);

    let mut cols = conv.cols_buffer(batch);
    let mut y = DMatrix::zeros(conv.out_len(), batch);
    conv.forward(&x, &mut cols, &mut y);
    let mut dy = c.clone();
    let mut dcols = conv.cols_buffer(batch);
    let mut dx = DMatrix::zeros(conv.in_len(), batch);
    conv.backward(&cols, &mut dy, Some((&mut dcols, &mut dx)));
    assert_eq!(dy, c, "backward restores dy's shape and values");

    let numeric = central_differences(conv.weight.as_slice(), h, |w| {
        let mut probe = conv.clone();
        probe.weight.as_mut_slice().copy_from_slice(w);
        loss(&probe, &x)
    });
    assert_gradients("weight", conv.grad_weight.as_slice(), &numeric, 1e-7);
    let numeric = central_differences(conv.bias.as_slice(), h, |b| {
        let mut probe = conv.clone();
        probe.bias.as_mut_slice().copy_from_slice(b);
        loss(&probe, &x)
    });
    assert_gradients("bias", conv.grad_bias.as_slice(), &numeric, 1e-7);
    let numeric = central_differences(x.as_slice(), h, |v| {
        loss(&conv, &DMatrix::from_column_slice(x.nrows(), x.ncols(), v))
    });
    assert_gradients("input", dx.as_slice(), &numeric, 1e-7);
}

fn net_loss(net: &ConvNet<f64>, x: &DMatrix<f64>, y: &[f64]) -> f64 {
    let mut ws = net.workspace(x.ncols());
    ws.input.copy_from(x);
    net.forward(&mut ws);
    let mut grad = vec![0.0; y.len()];
    Loss::Huber.mean_with_grad(ws.output().as_slice(), y, &mut grad)
}

fn net_grads<T: rltutor_engine::rl::nn::Real>(net: &mut ConvNet<T>, x: &DMatrix<f64>, y: &[f64]) -> Vec<f64> {
    let mut ws = net.workspace(x.ncols());
    for (d, &s) in ws.input.iter_mut().zip(x.iter()) {
        *d = T::of_f64(s);
    }
    net.forward(&mut ws);
    let y: Vec<T> = y.iter().map(|&v| T::of_f64(v)).collect();
    let mut grad = vec![T::zero(); y.len()];
    Loss::Huber.mean_with_grad(ws.output().as_slice(), &y, &mut grad);
    ws.grad_output.as_mut_slice().copy_from_slice(&grad);
    net.backward(&mut ws);
    let mut out = Vec::new();
    net.for_each_param(|_, _, g| out.extend(g.iter().map(|v| v.as_f64())));
    out
}

/// Conv → ReLU → flatten → 7 → ReLU → 3 with the Huber loss: every parameter's gradient
/// against central differences in f64, and the f32 pass against the f64 one.
#[test]
fn finite_difference_check_of_the_conv_network() {
    let h = 1e-6;
    let mut rng = seeding::stream(5, "net fd");
    let mut net = ConvNet::<f64>::new((6, 5, 3), 4, 3, &[7], 3, &mut seeding::stream(6, "init"));
    let batch = 4;
    // Inputs of 0/1 like MinAtar's, plus noise so that no pre-activation sits at a kink.
    let x = DMatrix::from_fn(net.conv.in_len(), batch, |_, _| {
        f64::from(u8::from(rng.random::<bool>())) + rng.random_range(-0.1..0.1)
    });
    let y: Vec<f64> = (0..3 * batch).map(|_| rng.random_range(-3.0..3.0)).collect();
    let analytic = net_grads(&mut net, &x, &y);
    let mut probe = net.clone();
    let numeric = central_differences(&net.flat_params(), h, |p| {
        probe.set_flat_params(p).unwrap();
        net_loss(&probe, &x, &y)
    });
    assert_gradients("parameter", &analytic, &numeric, 1e-6);
    let nonzero = analytic.iter().filter(|a| a.abs() > 1e-9).count();
    // More than half the gradients are alive (ReLU silences some): the check would pass
    // trivially on a dead network.
    assert!(nonzero * 2 > analytic.len(), "{nonzero} of {}", analytic.len());

    let single = net_grads(&mut net.cast::<f32>(), &x, &y);
    let scale = analytic.iter().fold(0.0f64, |m, g| m.max(g.abs()));
    for (a, s) in analytic.iter().zip(&single) {
        assert!((a - s).abs() <= 1e-4 * scale, "f32 {s} vs f64 {a}");
    }
}

/// MinAtar's DQN network on Breakout: 16 filters of 3×3 over 10×10×4 give 8×8×16 = 1024
/// features, then 128 and 3 outputs; 592 + 131 200 + 387 parameters, as the PyTorch model.
#[test]
fn minatars_network_has_its_size() {
    let net = ConvNet::<f32>::new((10, 10, 4), 16, 3, &[128], 3, &mut seeding::stream(0, "init"));
    assert_eq!(net.conv.out_size(), (8, 8));
    assert_eq!(net.conv.out_len(), 1024);
    assert_eq!(
        net.n_params(),
        (16 * 4 * 9 + 16) + (1024 * 128 + 128) + (128 * 3 + 3)
    );
    assert_eq!(net.forward_macs(), 64 * 16 * 36 + 1024 * 128 + 128 * 3);
    let mut ws = net.workspace(2);
    net.forward(&mut ws);
    assert_eq!(ws.output().shape(), (3, 2));
    assert_eq!(ws.feature_maps().shape(), (1024, 2));
}
