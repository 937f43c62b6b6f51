//! Optimizers that apply a network's gradients ([`Params`]: an [`Mlp`] or a
//! [`ConvNet`](super::conv::ConvNet)): plain SGD and Adam (as PyTorch's), both with optional
//! clipping of the global gradient norm (as `clip_grad_norm_`).

use super::gemm::with_simd;
use super::{Mlp, Real};

/// What [`Params::visit_params`] calls: tensor index, parameters, their gradient.
pub type ParamVisitor<'a, T> = dyn FnMut(usize, &mut [T], &[T]) + 'a;

/// A network's parameter tensors with their gradients, in a fixed order.
pub trait Params<T: Real> {
    /// Visits every parameter tensor `k` with its gradient.
    fn visit_params(&mut self, f: &mut ParamVisitor<'_, T>);
    /// The length of every parameter tensor, in visiting order.
    fn param_lengths(&self) -> Vec<usize>;
}

impl<T: Real> Params<T> for Mlp<T> {
    fn visit_params(&mut self, f: &mut ParamVisitor<'_, T>) {
        self.for_each_param(f);
    }

    fn param_lengths(&self) -> Vec<usize> {
        Mlp::param_lengths(self)
    }
}

impl<T: Real> Params<T> for super::conv::ConvNet<T> {
    fn visit_params(&mut self, f: &mut ParamVisitor<'_, T>) {
        self.for_each_param(f);
    }

    fn param_lengths(&self) -> Vec<usize> {
        let conv = [self.conv.weight.len(), self.conv.bias.len()];
        let head = self.head.iter().flat_map(|l| [l.weight.len(), l.bias.len()]);
        conv.into_iter().chain(head).collect()
    }
}

/// Something that turns gradients into a parameter update.
pub trait Optimizer<T: Real> {
    /// Applies the network's current gradients once.
    fn step(&mut self, net: &mut dyn Params<T>);
    fn learning_rate(&self) -> T;
    fn set_learning_rate(&mut self, lr: T);
}

/// The factor `clip_grad_norm_` scales gradients by: `max_norm / (‖g‖ + 1e-6)` when the
/// global norm exceeds `max_norm`, else 1.
pub fn clip_factor<T: Real>(net: &mut dyn Params<T>, max_norm: Option<T>) -> T {
    let Some(max_norm) = max_norm else {
        return T::one();
    };
    let mut sum_sq = T::zero();
    net.visit_params(&mut |_, _, g| {
        for &x in g {
            sum_sq += x * x;
        }
    });
    let norm = sum_sq.sqrt();
    let coef = max_norm / (norm + T::of_f64(1e-6));
    if coef < T::one() { coef } else { T::one() }
}

/// The global L2 norm of the network's gradients.
pub fn grad_norm<T: Real>(net: &mut dyn Params<T>) -> T {
    let mut sum_sq = T::zero();
    net.visit_params(&mut |_, _, g| {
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
    fn step(&mut self, net: &mut dyn Params<T>) {
        let scale = clip_factor(net, self.max_grad_norm) * self.lr;
        net.visit_params(&mut |_, p, g| {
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
    pub fn new(net: &dyn Params<T>, lr: T, max_grad_norm: Option<T>) -> Self {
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
    fn step(&mut self, net: &mut dyn Params<T>) {
        let clip = clip_factor(net, self.max_grad_norm);
        self.t += 1;
        let t = self.t as i32;
        let bias1 = T::one() - self.beta1.powi(t);
        let inv_bias2_sqrt = T::one() / (T::one() - self.beta2.powi(t)).sqrt();
        let c = AdamConstants {
            clip,
            step_size: self.lr / bias1,
            inv_bias2_sqrt,
            b1: self.beta1,
            b2: self.beta2,
            eps: self.eps,
        };
        let (ms, vs) = (&mut self.m, &mut self.v);
        net.visit_params(&mut |k, params, grads| {
            with_simd(|| adam_update(&c, params, grads, &mut ms[k], &mut vs[k]))
        });
    }

    fn learning_rate(&self) -> T {
        self.lr
    }

    fn set_learning_rate(&mut self, lr: T) {
        self.lr = lr;
    }
}

struct AdamConstants<T> {
    clip: T,
    step_size: T,
    inv_bias2_sqrt: T,
    b1: T,
    b2: T,
    eps: T,
}

/// One Adam update of a parameter tensor, written branch-free over equal-length slices so
/// that it vectorises.
#[inline(always)]
fn adam_update<T: Real>(c: &AdamConstants<T>, params: &mut [T], grads: &[T], m: &mut [T], v: &mut [T]) {
    let n = params.len();
    let (grads, m, v) = (&grads[..n], &mut m[..n], &mut v[..n]);
    let (one_b1, one_b2) = (T::one() - c.b1, T::one() - c.b2);
    for i in 0..n {
        let g = grads[i] * c.clip;
        // Flush tiny values: a dead ReLU's exact-zero gradients would otherwise let the
        // moments decay into subnormal floats, which are many times slower.
        let g = if g.abs() < T::TINY_GRAD { T::zero() } else { g };
        let mi = c.b1 * m[i] + one_b1 * g;
        let mi = if mi.abs() < T::TINY_MOMENT { T::zero() } else { mi };
        let vi = c.b2 * v[i] + one_b2 * g * g;
        let vi = if vi < T::TINY_MOMENT { T::zero() } else { vi };
        m[i] = mi;
        v[i] = vi;
        params[i] -= c.step_size * mi / (vi.sqrt() * c.inv_bias2_sqrt + c.eps);
    }
}
