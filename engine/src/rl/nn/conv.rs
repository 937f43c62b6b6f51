//! A 2-D convolution layer (valid padding, stride 1), its flatten, and the small
//! convolutional Q-network of MinAtar's DQN baseline (Young & Tian, 2019: one convolution
//! of 16 3×3 filters with ReLU, a hidden layer of 128 with ReLU, one output per action).
//!
//! ## Layout
//! A sample is an image of `height × width × channels`, flattened row-major with the
//! channel fastest (`(row · width + col) · channels + channel`): MinAtar's `state()` layout,
//! so an observation is a column of the batch as it comes. A batch is a matrix of one such
//! column per sample, as everywhere in this library.
//!
//! ## How it computes
//! im2col: every `k × k × channels` patch the filters see becomes one column of a matrix
//! `cols` (`k·k·channels × positions·batch`, rows ordered `(ky, kx, channel)`), and the
//! whole convolution is one product `W·cols` with the existing gemm (`W` is
//! `filters × k·k·channels`). Column-major, that product's storage is already, sample by
//! sample, `positions × filters` with the filter fastest: the output image in the same
//! layout as the input. [`flatten`] is therefore only a change of shape, never a copy.
//! The backward pass is two more products (`∂W = dY·colsᵀ`, `∂cols = Wᵀ·dY`) and col2im, which
//! adds every patch's gradient back onto the pixels it came from.

use super::gemm::matmul;
use super::{Linear, Real, init};
use crate::rl::seeding::Rng;
use nalgebra::{DMatrix, DVector, Dyn};

/// `m` (any shape, `rows · cols` values) reshaped to `rows × cols` over the same
/// column-major storage: no copy. This is the flatten between a convolution and a linear
/// layer (`filters × positions·batch` → `positions·filters × batch`) and its inverse.
pub fn flatten<T: Real>(m: &mut DMatrix<T>, rows: usize, cols: usize) {
    assert_eq!(
        m.len(),
        rows * cols,
        "flatten: {} values are not {rows} × {cols}",
        m.len()
    );
    let taken = std::mem::replace(m, DMatrix::zeros(0, 0));
    *m = taken.reshape_generic(Dyn(rows), Dyn(cols));
}

/// Runs `f` on `m` seen as `rows × cols`, then restores its shape.
fn as_shape<T: Real, R>(
    m: &mut DMatrix<T>,
    rows: usize,
    cols: usize,
    f: impl FnOnce(&mut DMatrix<T>) -> R,
) -> R {
    let shape = m.shape();
    flatten(m, rows, cols);
    let out = f(m);
    flatten(m, shape.0, shape.1);
    out
}

/// A convolution of `filters` kernels of `kernel × kernel × in_channels`, valid padding,
/// stride 1: the output is `(height − k + 1) × (width − k + 1) × filters`.
#[derive(Clone, Debug, PartialEq)]
pub struct Conv2d<T: Real> {
    pub height: usize,
    pub width: usize,
    pub in_channels: usize,
    pub kernel: usize,
    /// `filters × k·k·in_channels`, columns ordered `(ky, kx, channel)`.
    pub weight: DMatrix<T>,
    /// One per filter.
    pub bias: DVector<T>,
    pub grad_weight: DMatrix<T>,
    pub grad_bias: DVector<T>,
}

impl<T: Real> Conv2d<T> {
    /// Initialised as PyTorch's `nn.Conv2d` (`kaiming_uniform_(a = √5)` and biases in
    /// `±1/√fan_in`, `fan_in = in_channels·k·k`), drawn in PyTorch's weight order
    /// `(filter, channel, ky, kx)`, then the biases.
    pub fn new(
        (height, width, in_channels): (usize, usize, usize),
        filters: usize,
        kernel: usize,
        rng: &mut Rng,
    ) -> Self {
        let mut layer = Self::zeros((height, width, in_channels), filters, kernel);
        let fan_in = in_channels * kernel * kernel;
        let (w_bound, b_bound) = (
            init::kaiming_uniform_bound(fan_in, 5f64.sqrt()),
            init::bias_bound(fan_in),
        );
        for f in 0..filters {
            for c in 0..in_channels {
                for ky in 0..kernel {
                    for kx in 0..kernel {
                        layer.weight[(f, (ky * kernel + kx) * in_channels + c)] = init::uniform(rng, w_bound);
                    }
                }
            }
        }
        for f in 0..filters {
            layer.bias[f] = init::uniform(rng, b_bound);
        }
        layer
    }

    /// A layer of zeros. Panics when the kernel does not fit in the image.
    pub fn zeros((height, width, in_channels): (usize, usize, usize), filters: usize, kernel: usize) -> Self {
        assert!(
            kernel >= 1 && kernel <= height && kernel <= width,
            "a {kernel}×{kernel} kernel does not fit a {height}×{width} image"
        );
        let patch = kernel * kernel * in_channels;
        Self {
            height,
            width,
            in_channels,
            kernel,
            weight: DMatrix::zeros(filters, patch),
            bias: DVector::zeros(filters),
            grad_weight: DMatrix::zeros(filters, patch),
            grad_bias: DVector::zeros(filters),
        }
    }

    pub fn filters(&self) -> usize {
        self.weight.nrows()
    }

    /// `(out_height, out_width)`.
    pub fn out_size(&self) -> (usize, usize) {
        (self.height - self.kernel + 1, self.width - self.kernel + 1)
    }

    /// Output positions per sample.
    pub fn positions(&self) -> usize {
        let (h, w) = self.out_size();
        h * w
    }

    pub fn in_len(&self) -> usize {
        self.height * self.width * self.in_channels
    }

    /// The length of one sample's output, `out_h · out_w · filters`.
    pub fn out_len(&self) -> usize {
        self.positions() * self.filters()
    }

    pub fn patch_len(&self) -> usize {
        self.weight.ncols()
    }

    /// The buffer im2col fills for a batch: `patch_len × positions·batch`.
    pub fn cols_buffer(&self, batch: usize) -> DMatrix<T> {
        DMatrix::zeros(self.patch_len(), self.positions() * batch)
    }

    /// Multiply-adds of one sample's forward pass (`positions · filters · patch_len`).
    pub fn forward_macs(&self) -> usize {
        self.positions() * self.filters() * self.patch_len()
    }

    /// im2col: the patch of every output position of every sample as a column of `cols`.
    pub fn im2col(&self, x: &DMatrix<T>, cols: &mut DMatrix<T>) {
        let (oh, ow) = self.out_size();
        let (k, c, w) = (self.kernel, self.in_channels, self.width);
        assert_eq!(x.nrows(), self.in_len(), "conv input has the wrong length");
        assert_eq!(
            cols.shape(),
            (self.patch_len(), oh * ow * x.ncols()),
            "im2col buffer shape"
        );
        let row_len = k * c;
        for (sample, out) in x
            .as_slice()
            .chunks_exact(self.in_len())
            .zip(cols.as_mut_slice().chunks_exact_mut(self.patch_len() * oh * ow))
        {
            for (p, column) in out.chunks_exact_mut(self.patch_len()).enumerate() {
                let (oy, ox) = (p / ow, p % ow);
                // A patch row (ky) is k·c contiguous input values: one copy per row.
                for (ky, dst) in column.chunks_exact_mut(row_len).enumerate() {
                    let start = ((oy + ky) * w + ox) * c;
                    dst.copy_from_slice(&sample[start..start + row_len]);
                }
            }
        }
    }

    /// col2im: `dx ← Σ` of every patch column of `dcols` onto the pixels it was read from.
    pub fn col2im(&self, dcols: &DMatrix<T>, dx: &mut DMatrix<T>) {
        let (oh, ow) = self.out_size();
        let (k, c, w) = (self.kernel, self.in_channels, self.width);
        let row_len = k * c;
        dx.fill(T::zero());
        for (sample, cols) in dx
            .as_mut_slice()
            .chunks_exact_mut(self.in_len())
            .zip(dcols.as_slice().chunks_exact(self.patch_len() * oh * ow))
        {
            for (p, column) in cols.chunks_exact(self.patch_len()).enumerate() {
                let (oy, ox) = (p / ow, p % ow);
                for (ky, src) in column.chunks_exact(row_len).enumerate() {
                    let start = ((oy + ky) * w + ox) * c;
                    for (d, &s) in sample[start..start + row_len].iter_mut().zip(src) {
                        *d += s;
                    }
                }
            }
        }
    }

    /// The convolution of every sample of `x` (`in_len × batch`) into `y`
    /// (`out_len × batch`), with `cols` ([`Conv2d::cols_buffer`]) as scratch that
    /// [`Conv2d::backward`] reads back.
    pub fn forward(&self, x: &DMatrix<T>, cols: &mut DMatrix<T>, y: &mut DMatrix<T>) {
        let batch = x.ncols();
        assert_eq!(
            y.shape(),
            (self.out_len(), batch),
            "conv output has the wrong shape"
        );
        self.im2col(x, cols);
        let (filters, positions) = (self.filters(), self.positions() * batch);
        as_shape(y, filters, positions, |y| {
            matmul(y, &self.weight, false, cols, false, T::zero());
            let bias = self.bias.as_slice();
            for column in y.as_mut_slice().chunks_exact_mut(filters) {
                for (v, &b) in column.iter_mut().zip(bias) {
                    *v += b;
                }
            }
        });
    }

    /// From `cols` (the forward pass's im2col) and `dy = ∂loss/∂y` (`out_len × batch`):
    /// `∂W = dY·colsᵀ`, `∂b = Σ dY` over positions and samples, and when asked,
    /// `dx` (`in_len × batch`) through `dcols` (a [`Conv2d::cols_buffer`]): `Wᵀ·dY`, then col2im.
    pub fn backward(
        &mut self,
        cols: &DMatrix<T>,
        dy: &mut DMatrix<T>,
        input_grad: Option<(&mut DMatrix<T>, &mut DMatrix<T>)>,
    ) {
        let batch = dy.ncols();
        let (filters, positions) = (self.filters(), self.positions() * batch);
        as_shape(dy, filters, positions, |dy| {
            matmul(&mut self.grad_weight, dy, false, cols, true, T::zero());
            let grad_bias = self.grad_bias.as_mut_slice();
            grad_bias.fill(T::zero());
            for column in dy.as_slice().chunks_exact(filters) {
                for (g, &d) in grad_bias.iter_mut().zip(column) {
                    *g += d;
                }
            }
            if let Some((dcols, dx)) = input_grad {
                matmul(dcols, &self.weight, true, dy, false, T::zero());
                self.col2im(dcols, dx);
            }
        });
    }

    /// The same layer in another float type.
    pub fn cast<U: Real>(&self) -> Conv2d<U> {
        let c = |x: &T| U::of_f64(x.as_f64());
        Conv2d {
            height: self.height,
            width: self.width,
            in_channels: self.in_channels,
            kernel: self.kernel,
            weight: self.weight.map(|x| c(&x)),
            bias: self.bias.map(|x| c(&x)),
            grad_weight: self.grad_weight.map(|x| c(&x)),
            grad_bias: self.grad_bias.map(|x| c(&x)),
        }
    }
}

fn relu<T: Real>(z: T) -> T {
    if z > T::zero() { z } else { T::zero() }
}

/// A convolution with ReLU, flattened, then linear layers with ReLU between them and a
/// linear output: MinAtar's DQN network with `ConvNet::new((10, 10, 4), 16, 3, &[128], 3, …)`.
#[derive(Clone, Debug, PartialEq)]
pub struct ConvNet<T: Real> {
    pub conv: Conv2d<T>,
    /// `conv.out_len() → hidden… → outputs`.
    pub head: Vec<Linear<T>>,
}

/// The buffers of a [`ConvNet`]'s passes for one batch size.
#[derive(Clone, Debug)]
pub struct ConvWorkspace<T: Real> {
    /// `in_len × batch`, filled by the caller.
    pub input: DMatrix<T>,
    cols: DMatrix<T>,
    /// The convolution's output before and after its ReLU (`out_len × batch`).
    conv_pre: DMatrix<T>,
    conv_post: DMatrix<T>,
    /// `pre[l]`: head layer `l`'s output; `post[l]`: after its ReLU (all but the last).
    pre: Vec<DMatrix<T>>,
    post: Vec<DMatrix<T>>,
    grad_pre: Vec<DMatrix<T>>,
    /// ∂loss/∂(input of head layer l).
    grad_in: Vec<DMatrix<T>>,
    /// ∂loss/∂output, set by the caller before `backward`.
    pub grad_output: DMatrix<T>,
}

impl<T: Real> ConvWorkspace<T> {
    /// The network's output of the last `forward` (`outputs × batch`).
    pub fn output(&self) -> &DMatrix<T> {
        &self.pre[self.pre.len() - 1]
    }

    /// The convolution's feature maps after ReLU of the last `forward`, one column per
    /// sample in the input's layout (`(row · out_w + col) · filters + filter`).
    pub fn feature_maps(&self) -> &DMatrix<T> {
        &self.conv_post
    }

    pub fn batch(&self) -> usize {
        self.input.ncols()
    }
}

impl<T: Real> ConvNet<T> {
    /// Layers initialised as PyTorch's, in order (the convolution first).
    pub fn new(
        image: (usize, usize, usize),
        filters: usize,
        kernel: usize,
        hidden: &[usize],
        outputs: usize,
        rng: &mut Rng,
    ) -> Self {
        let conv = Conv2d::new(image, filters, kernel, rng);
        let mut sizes = vec![conv.out_len()];
        sizes.extend_from_slice(hidden);
        sizes.push(outputs);
        let head = sizes.windows(2).map(|w| Linear::new(w[0], w[1], rng)).collect();
        Self { conv, head }
    }

    pub fn n_outputs(&self) -> usize {
        self.head[self.head.len() - 1].fan_out()
    }

    pub fn workspace(&self, batch: usize) -> ConvWorkspace<T> {
        let m = |r: usize| DMatrix::zeros(r, batch);
        let ins: Vec<usize> = self.head.iter().map(Linear::fan_in).collect();
        let outs: Vec<usize> = self.head.iter().map(Linear::fan_out).collect();
        ConvWorkspace {
            input: m(self.conv.in_len()),
            cols: self.conv.cols_buffer(batch),
            conv_pre: m(self.conv.out_len()),
            conv_post: m(self.conv.out_len()),
            pre: outs.iter().map(|&n| m(n)).collect(),
            post: outs[..outs.len() - 1].iter().map(|&n| m(n)).collect(),
            grad_pre: outs.iter().map(|&n| m(n)).collect(),
            grad_in: ins.iter().map(|&n| m(n)).collect(),
            grad_output: m(self.n_outputs()),
        }
    }

    /// Multiply-adds of one sample's forward pass: the convolution's and every linear
    /// layer's (the backward pass costs twice as many, the first layer's input gradient
    /// aside).
    pub fn forward_macs(&self) -> usize {
        self.conv.forward_macs() + self.head.iter().map(|l| l.fan_in() * l.fan_out()).sum::<usize>()
    }

    /// The forward pass of `ws.input`; the result is `ws.output()`.
    pub fn forward(&self, ws: &mut ConvWorkspace<T>) {
        self.conv.forward(&ws.input, &mut ws.cols, &mut ws.conv_pre);
        for (a, &z) in ws.conv_post.as_mut_slice().iter_mut().zip(ws.conv_pre.as_slice()) {
            *a = relu(z);
        }
        let last = self.head.len() - 1;
        for (l, layer) in self.head.iter().enumerate() {
            let input = if l == 0 { &ws.conv_post } else { &ws.post[l - 1] };
            layer.forward(input, &mut ws.pre[l]);
            if l < last {
                for (a, &z) in ws.post[l].as_mut_slice().iter_mut().zip(ws.pre[l].as_slice()) {
                    *a = relu(z);
                }
            }
        }
    }

    /// The backward pass of the last `forward`, from `ws.grad_output`: every layer's
    /// gradients (the input's gradient is not computed).
    pub fn backward(&mut self, ws: &mut ConvWorkspace<T>) {
        let last = self.head.len() - 1;
        ws.grad_pre[last].copy_from(&ws.grad_output);
        for l in (0..=last).rev() {
            let input = if l == 0 { &ws.conv_post } else { &ws.post[l - 1] };
            self.head[l].backward(input, &ws.grad_pre[l], Some(&mut ws.grad_in[l]));
            // Through the ReLU below this layer: into the previous layer's grad_pre, or
            // (for the first) into the convolution's output gradient, kept in grad_in[0].
            let (below_pre, grad) = if l == 0 {
                (&ws.conv_pre, &mut ws.grad_in[0])
            } else {
                let previous = &mut ws.grad_pre[l - 1];
                previous.copy_from(&ws.grad_in[l]);
                (&ws.pre[l - 1], previous)
            };
            for (g, &z) in grad.as_mut_slice().iter_mut().zip(below_pre.as_slice()) {
                if z <= T::zero() {
                    *g = T::zero();
                }
            }
        }
        self.conv.backward(&ws.cols, &mut ws.grad_in[0], None);
    }

    /// Visits every parameter tensor with its gradient in a fixed order: the convolution's
    /// weight and bias, then each linear layer's.
    pub fn for_each_param(&mut self, mut f: impl FnMut(usize, &mut [T], &[T])) {
        f(
            0,
            self.conv.weight.as_mut_slice(),
            self.conv.grad_weight.as_slice(),
        );
        f(1, self.conv.bias.as_mut_slice(), self.conv.grad_bias.as_slice());
        for (l, layer) in self.head.iter_mut().enumerate() {
            f(
                2 + 2 * l,
                layer.weight.as_mut_slice(),
                layer.grad_weight.as_slice(),
            );
            f(3 + 2 * l, layer.bias.as_mut_slice(), layer.grad_bias.as_slice());
        }
    }

    /// All parameters flattened in `for_each_param` order.
    pub fn flat_params(&self) -> Vec<T> {
        let conv = self.conv.weight.iter().chain(self.conv.bias.iter());
        conv.chain(
            self.head
                .iter()
                .flat_map(|l| l.weight.iter().chain(l.bias.iter())),
        )
        .copied()
        .collect()
    }

    pub fn n_params(&self) -> usize {
        self.conv.weight.len()
            + self.conv.bias.len()
            + self
                .head
                .iter()
                .map(|l| l.weight.len() + l.bias.len())
                .sum::<usize>()
    }

    /// Sets all parameters from [`ConvNet::flat_params`]'s layout.
    pub fn set_flat_params(&mut self, flat: &[T]) -> Result<(), String> {
        if flat.len() != self.n_params() {
            return Err(format!(
                "expected {} parameters, got {}",
                self.n_params(),
                flat.len()
            ));
        }
        let mut rest = flat;
        self.for_each_param(|_, p, _| {
            let (mine, tail) = rest.split_at(p.len());
            p.copy_from_slice(mine);
            rest = tail;
        });
        Ok(())
    }

    /// The same network in another float type.
    pub fn cast<U: Real>(&self) -> ConvNet<U> {
        ConvNet {
            conv: self.conv.cast(),
            head: self.head.iter().map(Linear::cast).collect(),
        }
    }
}
