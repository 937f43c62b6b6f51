//! A fully connected layer `y = W·x + b`, batched: `x` is `fan_in × batch`, `y` is
//! `fan_out × batch`.

use super::gemm::matmul;
use super::{Real, init};
use crate::rl::seeding::Rng;
use nalgebra::{DMatrix, DVector};

#[derive(Clone, Debug, PartialEq)]
pub struct Linear<T: Real> {
    /// `fan_out × fan_in`.
    pub weight: DMatrix<T>,
    /// `fan_out`.
    pub bias: DVector<T>,
    /// ∂loss/∂W of the last backward pass.
    pub grad_weight: DMatrix<T>,
    /// ∂loss/∂b of the last backward pass.
    pub grad_bias: DVector<T>,
}

impl<T: Real> Linear<T> {
    /// A layer initialised as PyTorch's `nn.Linear` (see [`init`]), drawing the weights
    /// row by row, then the biases.
    pub fn new(fan_in: usize, fan_out: usize, rng: &mut Rng) -> Self {
        let w_bound = init::kaiming_uniform_bound(fan_in, 5f64.sqrt());
        let b_bound = init::bias_bound(fan_in);
        let mut layer = Self::zeros(fan_in, fan_out);
        for r in 0..fan_out {
            for c in 0..fan_in {
                layer.weight[(r, c)] = init::uniform(rng, w_bound);
            }
        }
        for r in 0..fan_out {
            layer.bias[r] = init::uniform(rng, b_bound);
        }
        layer
    }

    /// A layer of zeros.
    pub fn zeros(fan_in: usize, fan_out: usize) -> Self {
        Self {
            weight: DMatrix::zeros(fan_out, fan_in),
            bias: DVector::zeros(fan_out),
            grad_weight: DMatrix::zeros(fan_out, fan_in),
            grad_bias: DVector::zeros(fan_out),
        }
    }

    pub fn fan_in(&self) -> usize {
        self.weight.ncols()
    }

    pub fn fan_out(&self) -> usize {
        self.weight.nrows()
    }

    /// `y = W·x + b` for every column of `x`, into `y` (`fan_out × batch`).
    #[inline(always)]
    pub fn forward(&self, x: &DMatrix<T>, y: &mut DMatrix<T>) {
        matmul(y, &self.weight, false, x, false, T::zero());
        let bias = self.bias.as_slice();
        for column in y.as_mut_slice().chunks_exact_mut(bias.len()) {
            for (v, &b) in column.iter_mut().zip(bias) {
                *v += b;
            }
        }
    }

    /// From `x` (the forward pass's input) and `dy = ∂loss/∂y` (`fan_out × batch`):
    /// `∂W = dy·xᵀ`, `∂b = Σ_columns dy`, and, when asked, `dx = Wᵀ·dy`.
    #[inline(always)]
    pub fn backward(&mut self, x: &DMatrix<T>, dy: &DMatrix<T>, dx: Option<&mut DMatrix<T>>) {
        matmul(&mut self.grad_weight, dy, false, x, true, T::zero());
        let grad_bias = self.grad_bias.as_mut_slice();
        grad_bias.fill(T::zero());
        for column in dy.as_slice().chunks_exact(grad_bias.len()) {
            for (g, &d) in grad_bias.iter_mut().zip(column) {
                *g += d;
            }
        }
        if let Some(dx) = dx {
            matmul(dx, &self.weight, true, dy, false, T::zero());
        }
    }

    /// The same layer in another float type.
    pub fn cast<U: Real>(&self) -> Linear<U> {
        let c = |x: &T| U::of_f64(x.as_f64());
        Linear {
            weight: self.weight.map(|x| c(&x)),
            bias: self.bias.map(|x| c(&x)),
            grad_weight: self.grad_weight.map(|x| c(&x)),
            grad_bias: self.grad_bias.map(|x| c(&x)),
        }
    }
}
