//! A small neural-network library on nalgebra: linear layers, multi-layer perceptrons,
//! losses, softmax, optimizers and PyTorch-style initialisation.
//!
//! Everything is generic over the float type ([`Real`]: `f32` for training, `f64` as the
//! reference the gradient checks compare against). Batches are matrices with one column per
//! sample (`features × batch`, column-major), so a layer is one `gemm`. Forward and backward
//! passes write into preallocated buffers ([`Workspace`]): a training step allocates nothing.
//!
//! The products go through [`gemm::matmul`] to matrixmultiply (the kernel nalgebra itself
//! uses), or on CPUs with AVX-512 to [`gemm_fma`], which gives matrixmultiply's numbers bit
//! for bit without packing its operands (1.4× faster DQN training on CartPole): nalgebra
//! only calls matrixmultiply when every dimension is > 5 and otherwise falls back to
//! column-by-column `gemv`, which was 3× slower on the 2-output layer of a CartPole
//! Q-network; and transposes become strides, so no transposed copies (and none of nalgebra
//! issue #1616's out-of-bounds writes with strided transposed views) are involved.

pub mod actor_critic;
pub mod conv;
pub mod gemm;
#[cfg(target_arch = "x86_64")]
pub mod gemm_fma;
pub mod init;
pub mod kernel;
pub mod linear;
pub mod loss;
pub mod mlp;
pub mod optim;
pub mod persist;
pub mod real;
pub mod softmax;

pub use kernel::{FmaGemm, Gemm};
pub use linear::Linear;
pub use loss::Loss;
pub use mlp::{Activation, Mlp, Workspace};
pub use optim::{Adam, Optimizer, Params, Sgd};
pub use real::Real;
