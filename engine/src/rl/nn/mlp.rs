//! A multi-layer perceptron: linear layers with an activation between them and a linear
//! output, with batched forward and backward passes into a preallocated [`Workspace`].

use super::gemm::with_simd;
use super::{Linear, Real};
use crate::rl::seeding::Rng;
use nalgebra::DMatrix;

crate::rl::params::named_choices! {
    /// The non-linearity after every hidden layer (the output layer is linear).
    pub enum Activation {
        Relu = "relu",
        Tanh = "tanh",
    }
}

impl Activation {
    #[inline(always)]
    fn apply<T: Real>(self, z: T) -> T {
        match self {
            Activation::Relu => {
                if z > T::zero() {
                    z
                } else {
                    T::zero()
                }
            }
            Activation::Tanh => z.tanh(),
        }
    }

    /// The derivative at pre-activation `z`, given the activation's output `a`.
    #[inline(always)]
    fn derivative<T: Real>(self, z: T, a: T) -> T {
        match self {
            Activation::Relu => {
                if z > T::zero() {
                    T::one()
                } else {
                    T::zero()
                }
            }
            Activation::Tanh => T::one() - a * a,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Mlp<T: Real> {
    pub layers: Vec<Linear<T>>,
    pub activation: Activation,
}

impl<T: Real> Mlp<T> {
    /// `sizes` = `[inputs, hidden…, outputs]`; layers initialised as PyTorch's, in order.
    pub fn new(sizes: &[usize], activation: Activation, rng: &mut Rng) -> Self {
        assert!(sizes.len() >= 2, "an MLP needs an input and an output size");
        let layers = sizes.windows(2).map(|w| Linear::new(w[0], w[1], rng)).collect();
        Self { layers, activation }
    }

    /// `[inputs, hidden…, outputs]`.
    pub fn sizes(&self) -> Vec<usize> {
        let mut sizes = vec![self.layers[0].fan_in()];
        sizes.extend(self.layers.iter().map(Linear::fan_out));
        sizes
    }

    pub fn n_inputs(&self) -> usize {
        self.layers[0].fan_in()
    }

    pub fn n_outputs(&self) -> usize {
        self.layers[self.layers.len() - 1].fan_out()
    }

    /// Buffers for batches of `batch` samples.
    pub fn workspace(&self, batch: usize) -> Workspace<T> {
        Workspace::new(&self.sizes(), batch)
    }

    /// The forward pass of `ws.input` (`inputs × batch`); the result is `ws.output()`.
    pub fn forward(&self, ws: &mut Workspace<T>) {
        with_simd(|| self.forward_passes(ws));
    }

    /// [`Mlp::forward`]'s body, compiled into its wide-vector copy (the bias and activation loops).
    #[inline(always)]
    fn forward_passes(&self, ws: &mut Workspace<T>) {
        let last = self.layers.len() - 1;
        for (l, layer) in self.layers.iter().enumerate() {
            let (before, after) = ws.post.split_at_mut(l + 1);
            let input = &before[l];
            layer.forward(input, &mut ws.pre[l]);
            if l < last {
                for (a, &z) in after[0].as_mut_slice().iter_mut().zip(ws.pre[l].as_slice()) {
                    *a = self.activation.apply(z);
                }
            }
        }
    }

    /// The backward pass of the last `forward` on this workspace, from
    /// `ws.grad_output` = ∂loss/∂output (`outputs × batch`). Sets every layer's gradients.
    pub fn backward(&mut self, ws: &mut Workspace<T>) {
        with_simd(|| self.backward_passes(ws));
    }

    /// [`Mlp::backward`]'s body, compiled into its wide-vector copy.
    #[inline(always)]
    fn backward_passes(&mut self, ws: &mut Workspace<T>) {
        let last = self.layers.len() - 1;
        ws.grad_pre[last].copy_from(&ws.grad_output);
        for l in (0..=last).rev() {
            let layer = &mut self.layers[l];
            if l == 0 {
                layer.backward(&ws.post[0], &ws.grad_pre[0], None);
            } else {
                let (below, above) = ws.grad_pre.split_at_mut(l);
                // ∂loss/∂(input of layer l) lands in grad_post, then through the activation.
                layer.backward(&ws.post[l], &above[0], Some(&mut ws.grad_post[l]));
                let act = self.activation;
                for ((g, &da), (&z, &a)) in below[l - 1]
                    .as_mut_slice()
                    .iter_mut()
                    .zip(ws.grad_post[l].as_slice())
                    .zip(ws.pre[l - 1].as_slice().iter().zip(ws.post[l].as_slice()))
                {
                    *g = da * act.derivative(z, a);
                }
            }
        }
    }

    /// Visits every parameter tensor with its gradient, in a fixed order (layer by layer,
    /// weight then bias).
    pub fn for_each_param(&mut self, mut f: impl FnMut(usize, &mut [T], &[T])) {
        for (l, layer) in self.layers.iter_mut().enumerate() {
            f(2 * l, layer.weight.as_mut_slice(), layer.grad_weight.as_slice());
            f(2 * l + 1, layer.bias.as_mut_slice(), layer.grad_bias.as_slice());
        }
    }

    /// The number of parameter tensors (two per layer).
    pub fn n_param_tensors(&self) -> usize {
        2 * self.layers.len()
    }

    /// The length of every parameter tensor, in `for_each_param` order.
    pub fn param_lengths(&self) -> Vec<usize> {
        self.layers
            .iter()
            .flat_map(|l| [l.weight.len(), l.bias.len()])
            .collect()
    }

    /// Whether every weight and bias is a finite number.
    pub fn is_finite(&self) -> bool {
        self.layers
            .iter()
            .all(|l| l.weight.iter().chain(l.bias.iter()).all(|x| x.is_finite()))
    }

    /// Copies the parameters of `other` (same shape): a hard target-network update.
    pub fn copy_params_from(&mut self, other: &Mlp<T>) {
        for (mine, theirs) in self.layers.iter_mut().zip(&other.layers) {
            mine.weight.copy_from(&theirs.weight);
            mine.bias.copy_from(&theirs.bias);
        }
    }

    /// `θ ← τ·θ_other + (1−τ)·θ`: a soft (Polyak) target-network update.
    pub fn blend_params_from(&mut self, other: &Mlp<T>, tau: T) {
        let keep = T::one() - tau;
        for (mine, theirs) in self.layers.iter_mut().zip(&other.layers) {
            for (a, &b) in mine.weight.iter_mut().zip(theirs.weight.iter()) {
                *a = tau * b + keep * *a;
            }
            for (a, &b) in mine.bias.iter_mut().zip(theirs.bias.iter()) {
                *a = tau * b + keep * *a;
            }
        }
    }

    /// The same network in another float type.
    pub fn cast<U: Real>(&self) -> Mlp<U> {
        Mlp {
            layers: self.layers.iter().map(Linear::cast).collect(),
            activation: self.activation,
        }
    }

    /// All weights and biases, flattened in `for_each_param` order (column-major weights).
    pub fn flat_params(&self) -> Vec<T> {
        self.layers
            .iter()
            .flat_map(|l| l.weight.iter().chain(l.bias.iter()).copied())
            .collect()
    }

    /// Sets all weights and biases from [`Mlp::flat_params`]'s layout.
    pub fn set_flat_params(&mut self, flat: &[T]) -> Result<(), String> {
        let total: usize = self.param_lengths().iter().sum();
        if flat.len() != total {
            return Err(format!(
                "expected {total} parameters for sizes {:?}, got {}",
                self.sizes(),
                flat.len()
            ));
        }
        let mut rest = flat;
        for layer in &mut self.layers {
            let (w, tail) = rest.split_at(layer.weight.len());
            layer.weight.as_mut_slice().copy_from_slice(w);
            let (b, tail) = tail.split_at(layer.bias.len());
            layer.bias.as_mut_slice().copy_from_slice(b);
            rest = tail;
        }
        Ok(())
    }
}

/// The buffers of forward and backward passes for one batch size.
#[derive(Clone, Debug)]
pub struct Workspace<T: Real> {
    batch: usize,
    /// `post[0]` is the input; `post[l]` the activation after hidden layer `l`.
    post: Vec<DMatrix<T>>,
    /// `pre[l]` = layer `l`'s output before the activation; the last one is the network's output.
    pre: Vec<DMatrix<T>>,
    /// ∂loss/∂pre[l].
    grad_pre: Vec<DMatrix<T>>,
    /// ∂loss/∂post[l] (index 0, the input's gradient, is not computed).
    grad_post: Vec<DMatrix<T>>,
    /// ∂loss/∂output, set by the caller before `backward`.
    pub grad_output: DMatrix<T>,
}

impl<T: Real> Workspace<T> {
    pub fn new(sizes: &[usize], batch: usize) -> Self {
        let n = sizes.len() - 1;
        let m = |r: usize, c: usize| DMatrix::zeros(r, c);
        Self {
            batch,
            post: (0..n).map(|l| m(sizes[l], batch)).collect(),
            pre: (0..n).map(|l| m(sizes[l + 1], batch)).collect(),
            grad_pre: (0..n).map(|l| m(sizes[l + 1], batch)).collect(),
            grad_post: (0..n).map(|l| m(sizes[l], batch)).collect(),
            grad_output: m(sizes[n], batch),
        }
    }

    pub fn batch(&self) -> usize {
        self.batch
    }

    /// The input batch (`inputs × batch`), to be filled before `forward`.
    pub fn input_mut(&mut self) -> &mut DMatrix<T> {
        &mut self.post[0]
    }

    pub fn input(&self) -> &DMatrix<T> {
        &self.post[0]
    }

    /// The network's output of the last `forward` (`outputs × batch`).
    pub fn output(&self) -> &DMatrix<T> {
        &self.pre[self.pre.len() - 1]
    }
}
