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
pub mod linear;
pub mod loss;
pub mod mlp;
pub mod optim;
pub mod persist;
pub mod softmax;

pub use linear::Linear;
pub use loss::Loss;
pub use mlp::{Activation, Mlp, Workspace};
pub use optim::{Adam, Optimizer, Params, Sgd};

/// The float types the library works in: `f32` (fast) and `f64` (the reference).
pub trait Real: nalgebra::RealField + Copy + 'static {
    fn of_f64(x: f64) -> Self;
    fn as_f64(self) -> f64;
    /// Gradients smaller than this are flushed to zero (so Adam's moments do not decay into
    /// slow subnormal floats when a ReLU is dead).
    const TINY_GRAD: Self;
    /// Adam moments smaller than this are flushed to zero.
    const TINY_MOMENT: Self;

    /// `C ← α·A·B + β·C` on raw strided storage: matrixmultiply's `sgemm`/`dgemm`.
    const GEMM: Gemm<Self>;
    /// A faster kernel with `GEMM`'s exact numbers for `β = 0`, where there is one: it
    /// returns false when it cannot run on this CPU.
    const FMA_GEMM: Option<FmaGemm<Self>>;
}

/// `c ← A·B` (dense column-major `c`), or false when the kernel cannot run here.
pub type FmaGemm<T> = fn(&gemm::Product<'_, T>, &mut [T]) -> bool;

/// matrixmultiply's kernel: `(m, k, n, α, a, rsa, csa, b, rsb, csb, β, c, rsc, csc)`.
///
/// # Safety
/// The pointers and strides must describe valid `m×k`, `k×n` and `m×n` matrices, `c`
/// must not alias `a` or `b`.
pub type Gemm<T> = unsafe fn(
    usize,
    usize,
    usize,
    T,
    *const T,
    isize,
    isize,
    *const T,
    isize,
    isize,
    T,
    *mut T,
    isize,
    isize,
);

/// The two impls differ only in the kernel and the conversions.
macro_rules! impl_real {
    ($t:ty, $gemm:path, $fma:expr, of_f64: |$x:ident| $of_f64:expr, as_f64: $as_f64:path) => {
        impl Real for $t {
            const GEMM: Gemm<Self> = $gemm;
            const FMA_GEMM: Option<FmaGemm<Self>> = $fma;
            const TINY_GRAD: Self = 1e-15;
            const TINY_MOMENT: Self = 1e-30;

            fn of_f64($x: f64) -> Self {
                $of_f64
            }

            fn as_f64(self) -> f64 {
                $as_f64(self)
            }
        }
    };
}

#[cfg(target_arch = "x86_64")]
const SGEMM_FMA: Option<FmaGemm<f32>> = Some(gemm_fma::sgemm);
#[cfg(not(target_arch = "x86_64"))]
const SGEMM_FMA: Option<FmaGemm<f32>> = None;

impl_real!(f32, matrixmultiply::sgemm, SGEMM_FMA, of_f64: |x| x as f32, as_f64: f64::from);
// f64 is the reference of the gradient checks, not a training type: matrixmultiply alone.
impl_real!(f64, matrixmultiply::dgemm, None, of_f64: |x| x, as_f64: std::convert::identity);
