//! Softmax and log-softmax of a vector of logits, with their gradients, and the
//! policy-gradient loss of a softmax policy.

use super::Real;

/// `p_i = exp(z_i − max z) / Σ_j exp(z_j − max z)` (shifted by the max so it never overflows).
pub fn softmax<T: Real>(logits: &[T], out: &mut [T]) {
    let max = logits.iter().copied().fold(
        T::min_value().unwrap_or(-T::one()),
        |a, b| if b > a { b } else { a },
    );
    let mut sum = T::zero();
    for (o, &z) in out.iter_mut().zip(logits) {
        *o = (z - max).exp();
        sum += *o;
    }
    for o in out.iter_mut() {
        *o /= sum;
    }
}

/// `log p_i = z_i − max z − log Σ_j exp(z_j − max z)`.
pub fn log_softmax<T: Real>(logits: &[T], out: &mut [T]) {
    let max = logits.iter().copied().fold(
        T::min_value().unwrap_or(-T::one()),
        |a, b| if b > a { b } else { a },
    );
    let sum: T = logits.iter().fold(T::zero(), |s, &z| s + (z - max).exp());
    let log_sum = sum.ln();
    for (o, &z) in out.iter_mut().zip(logits) {
        *o = z - max - log_sum;
    }
}

/// Back through softmax: given `p = softmax(z)` and `g = ∂L/∂p`, `∂L/∂z_i = p_i·(g_i − Σ_j p_j g_j)`.
pub fn softmax_backward<T: Real>(probs: &[T], grad_probs: &[T], grad_logits: &mut [T]) {
    let dot = probs
        .iter()
        .zip(grad_probs)
        .fold(T::zero(), |s, (&p, &g)| s + p * g);
    for ((d, &p), &g) in grad_logits.iter_mut().zip(probs).zip(grad_probs) {
        *d = p * (g - dot);
    }
}

/// Back through log-softmax: given `p = softmax(z)` and `g = ∂L/∂log p`,
/// `∂L/∂z_i = g_i − p_i·Σ_j g_j`.
pub fn log_softmax_backward<T: Real>(probs: &[T], grad_log_probs: &[T], grad_logits: &mut [T]) {
    let sum = grad_log_probs.iter().fold(T::zero(), |s, &g| s + g);
    for ((d, &p), &g) in grad_logits.iter_mut().zip(probs).zip(grad_log_probs) {
        *d = g - p * sum;
    }
}

/// REINFORCE's loss for one step, `L = −w·log π(a|s)` with `π = softmax(z)` and `w` the
/// (normalised) return: returns `L` and writes `∂L/∂z = −w·(onehot(a) − π)` into `grad_logits`.
/// `probs` receives π.
pub fn policy_gradient_loss<T: Real>(
    logits: &[T],
    action: usize,
    weight: T,
    probs: &mut [T],
    grad_logits: &mut [T],
) -> T {
    softmax(logits, probs);
    let max = logits
        .iter()
        .copied()
        .fold(logits[0], |a, b| if b > a { b } else { a });
    let log_sum = logits.iter().fold(T::zero(), |s, &z| s + (z - max).exp()).ln();
    let log_prob = logits[action] - max - log_sum;
    for (i, (d, &p)) in grad_logits.iter_mut().zip(probs.iter()).enumerate() {
        let onehot = if i == action { T::one() } else { T::zero() };
        *d = -weight * (onehot - p);
    }
    -weight * log_prob
}
