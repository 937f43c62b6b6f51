//! PyTorch's default initialisation of `nn.Linear`: weights from
//! `kaiming_uniform_(a = √5)`, biases uniform in `±1/√fan_in`.

use super::Real;
use crate::rl::seeding::Rng;
use rand::RngExt;

/// The bound of `kaiming_uniform_(w, a)` with leaky-ReLU gain: `gain·√(3/fan_in)`,
/// `gain = √(2/(1+a²))`. With PyTorch's `a = √5` this is exactly `1/√fan_in`.
pub fn kaiming_uniform_bound(fan_in: usize, a: f64) -> f64 {
    let gain = (2.0 / (1.0 + a * a)).sqrt();
    gain * (3.0 / fan_in as f64).sqrt()
}

/// The bound PyTorch uses for a linear layer's bias: `1/√fan_in`.
pub fn bias_bound(fan_in: usize) -> f64 {
    1.0 / (fan_in as f64).sqrt()
}

/// A draw uniform in `[-bound, bound)`, made in f64 and rounded to `T`.
pub fn uniform<T: Real>(rng: &mut Rng, bound: f64) -> T {
    T::of_f64(rng.random_range(-bound..bound))
}
