//! A small neural-network library on nalgebra: linear layers, multi-layer perceptrons,
//! losses, softmax, optimizers and PyTorch-style initialisation.
//!
//! Everything is generic over the float type ([`Real`]: `f32` for training, `f64` as the
//! reference the gradient checks compare against). Batches are matrices with one column per
//! sample (`features × batch`, column-major), so a layer is one `gemm`. Forward and backward
//! passes write into preallocated buffers ([`Workspace`]): a training step allocates nothing.

pub mod actor_critic;
pub mod init;
pub mod linear;
pub mod loss;
pub mod mlp;
pub mod optim;
pub mod persist;
pub mod softmax;

pub use linear::Linear;
pub use loss::Loss;
pub use mlp::{Activation, Mlp, Workspace};
pub use optim::{Adam, Optimizer, Sgd};

/// The float types the library works in: `f32` (fast) and `f64` (the reference).
pub trait Real: nalgebra::RealField + Copy + 'static {
    fn of_f64(x: f64) -> Self;
    fn as_f64(self) -> f64;
    /// Gradients smaller than this are flushed to zero (so Adam's moments do not decay into
    /// slow subnormal floats when a ReLU is dead).
    const TINY_GRAD: Self;
    /// Adam moments smaller than this are flushed to zero.
    const TINY_MOMENT: Self;
}

impl Real for f32 {
    fn of_f64(x: f64) -> Self {
        x as f32
    }
    fn as_f64(self) -> f64 {
        f64::from(self)
    }
    const TINY_GRAD: Self = 1e-15;
    const TINY_MOMENT: Self = 1e-30;
}

impl Real for f64 {
    fn of_f64(x: f64) -> Self {
        x
    }
    fn as_f64(self) -> f64 {
        self
    }
    const TINY_GRAD: Self = 1e-15;
    const TINY_MOMENT: Self = 1e-30;
}
