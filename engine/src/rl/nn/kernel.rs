//! What the matrix kernels share: the operands of one product and the kernels' function
//! types, below both the float types that name their kernels ([`super::real`]) and the
//! products that call them ([`super::gemm`], [`super::gemm_fma`]).

/// The operands of `C ← A·B`: `A` is `m × k` with element `(i, k)` at `a[i·rsa + k·csa]`,
/// `B` is `k × n` with element `(k, j)` at `b[k·rsb + j·csb]`.
pub struct Product<'a, T> {
    pub m: usize,
    pub k: usize,
    pub n: usize,
    pub a: &'a [T],
    pub rsa: usize,
    pub csa: usize,
    pub b: &'a [T],
    pub rsb: usize,
    pub csb: usize,
}

/// `c ← A·B` (dense column-major `c`), or false when the kernel cannot run here.
pub type FmaGemm<T> = fn(&Product<'_, T>, &mut [T]) -> bool;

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
