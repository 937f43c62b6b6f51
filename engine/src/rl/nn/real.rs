//! The float types the library works in, each with the matrix kernel its products use.

use super::kernel::{FmaGemm, Gemm};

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
const SGEMM_FMA: Option<FmaGemm<f32>> = Some(super::gemm_fma::sgemm);
#[cfg(not(target_arch = "x86_64"))]
const SGEMM_FMA: Option<FmaGemm<f32>> = None;

impl_real!(f32, matrixmultiply::sgemm, SGEMM_FMA, of_f64: |x| x as f32, as_f64: f64::from);
// f64 is the reference of the gradient checks, not a training type: matrixmultiply alone.
impl_real!(f64, matrixmultiply::dgemm, None, of_f64: |x| x, as_f64: std::convert::identity);
