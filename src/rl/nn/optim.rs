//! Optimizers that apply an [`Mlp`]'s gradients: plain SGD and Adam (as PyTorch's), both
//! with optional clipping of the global gradient norm (as `clip_grad_norm_`).

use super::{Mlp, Real};

/// Something that turns gradients into a parameter update.
pub trait Optimizer<T: Real> {
    /// Applies the network's current gradients once.
    fn step(&mut self, net: &mut Mlp<T>);
    fn learning_rate(&self) -> T;
    fn set_learning_rate(&mut self, lr: T);
}

/// The factor `clip_grad_norm_` scales gradients by: `max_norm / (‖g‖ + 1e-6)` when the
/// global norm exceeds `max_norm`, else 1.
pub fn clip_factor<T: Real>(net: &mut Mlp<T>, max_norm: Option<T>) -> T {
    let Some(max_norm) = max_norm else {
        return T::one();
    };
    let mut sum_sq = T::zero();
    net.for_each_param(|_, _, g| {
        for &x in g {
            sum_sq += x * x;
        }
    });
    let norm = sum_sq.sqrt();
    let coef = max_norm / (norm + T::of_f64(1e-6));
    if coef < T::one() { coef } else { T::one() }
}

/// The global L2 norm of the network's gradients.
pub fn grad_norm<T: Real>(net: &mut Mlp<T>) -> T {
    let mut sum_sq = T::zero();
    net.for_each_param(|_, _, g| {
        for &x in g {
            sum_sq += x * x;
        }
    });
    sum_sq.sqrt()
}

/// `θ ← θ − lr·g`.
#[derive(Clone, Debug, PartialEq)]
pub struct Sgd<T: Real> {
    pub lr: T,
    pub max_grad_norm: Option<T>,
}

impl<T: Real> Optimizer<T> for Sgd<T> {
    fn step(&mut self, net: &mut Mlp<T>) {
        let scale = clip_factor(net, self.max_grad_norm) * self.lr;
        net.for_each_param(|_, p, g| {
            for (p, &g) in p.iter_mut().zip(g) {
                *p -= scale * g;
            }
        });
    }

    fn learning_rate(&self) -> T {
        self.lr
    }

    fn set_learning_rate(&mut self, lr: T) {
        self.lr = lr;
    }
}

/// Adam (Kingma & Ba), computed as PyTorch does:
/// `m ← β₁m + (1−β₁)g`, `v ← β₂v + (1−β₂)g²`,
/// `θ ← θ − (lr/(1−β₁ᵗ))·m / (√v/√(1−β₂ᵗ) + ε)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Adam<T: Real> {
    pub lr: T,
    pub beta1: T,
    pub beta2: T,
    pub eps: T,
    pub max_grad_norm: Option<T>,
    /// Steps taken so far.
    pub t: u64,
    /// First moments, one vector per parameter tensor.
    pub m: Vec<Vec<T>>,
    /// Second moments.
    pub v: Vec<Vec<T>>,
}

impl<T: Real> Adam<T> {
    /// Adam with PyTorch's defaults (β = (0.9, 0.999), ε = 1e-8) for a network.
    pub fn new(net: &Mlp<T>, lr: T, max_grad_norm: Option<T>) -> Self {
        let lengths = net.param_lengths();
        Self {
            lr,
            beta1: T::of_f64(0.9),
            beta2: T::of_f64(0.999),
            eps: T::of_f64(1e-8),
            max_grad_norm,
            t: 0,
            m: lengths.iter().map(|&n| vec![T::zero(); n]).collect(),
            v: lengths.iter().map(|&n| vec![T::zero(); n]).collect(),
        }
    }
}

impl<T: Real> Optimizer<T> for Adam<T> {
    fn step(&mut self, net: &mut Mlp<T>) {
        let clip = clip_factor(net, self.max_grad_norm);
        self.t += 1;
        let t = self.t as i32;
        let bias1 = T::one() - self.beta1.powi(t);
        let bias2_sqrt = (T::one() - self.beta2.powi(t)).sqrt();
        let step_size = self.lr / bias1;
        let (b1, b2, eps) = (self.beta1, self.beta2, self.eps);
        let (one_b1, one_b2) = (T::one() - b1, T::one() - b2);
        let (ms, vs) = (&mut self.m, &mut self.v);
        net.for_each_param(|k, params, grads| {
            for ((p, &g), (m, v)) in params
                .iter_mut()
                .zip(grads)
                .zip(ms[k].iter_mut().zip(vs[k].iter_mut()))
            {
                let mut g = g * clip;
                // Flush tiny values: a dead ReLU's exact-zero gradients would otherwise let
                // the moments decay into subnormal floats, which are many times slower.
                if g.abs() < T::TINY_GRAD {
                    g = T::zero();
                }
                *m = b1 * *m + one_b1 * g;
                *v = b2 * *v + one_b2 * g * g;
                if m.abs() < T::TINY_MOMENT {
                    *m = T::zero();
                }
                if *v < T::TINY_MOMENT {
                    *v = T::zero();
                }
                *p -= step_size * *m / (v.sqrt() / bias2_sqrt + eps);
            }
        });
    }

    fn learning_rate(&self) -> T {
        self.lr
    }

    fn set_learning_rate(&mut self, lr: T) {
        self.lr = lr;
    }
}
