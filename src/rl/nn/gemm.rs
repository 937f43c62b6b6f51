//! Matrix products into preallocated nalgebra matrices, with either operand transposed by
//! strides (no copies).

use super::Real;
use nalgebra::DMatrix;

/// `c ← a'·b' + β·c` where `a'` is `a` or `aᵀ` (`transpose_a`), `b'` likewise. Panics when
/// the shapes do not fit (a bug in the caller, never a user's mistake).
pub fn matmul<T: Real>(
    c: &mut DMatrix<T>,
    a: &DMatrix<T>,
    transpose_a: bool,
    b: &DMatrix<T>,
    transpose_b: bool,
    beta: T,
) {
    // Column-major storage: element (i, j) is at i + j·nrows, so the strides are (1, nrows);
    // a transposed view swaps them.
    let view = |x: &DMatrix<T>, t: bool| {
        let (r, c) = x.shape();
        let (rs, cs) = (1isize, r as isize);
        if t { (c, r, cs, rs) } else { (r, c, rs, cs) }
    };
    let (m, k, rsa, csa) = view(a, transpose_a);
    let (k2, n, rsb, csb) = view(b, transpose_b);
    assert_eq!(k, k2, "matmul: inner dimensions differ");
    assert_eq!(c.shape(), (m, n), "matmul: output has the wrong shape");
    if m == 0 || n == 0 {
        return;
    }
    if n == 1 && !transpose_a && !transpose_b {
        // A matrix times one vector (choosing an action): the packing matrixmultiply does
        // costs more than the product, so sum the columns of `a` directly (vectorises).
        let x = b.as_slice();
        let y = c.as_mut_slice();
        if beta == T::zero() {
            y.fill(T::zero());
        } else {
            y.iter_mut().for_each(|v| *v *= beta);
        }
        for (column, &xk) in a.as_slice().chunks_exact(m).zip(x) {
            for (v, &w) in y.iter_mut().zip(column) {
                *v += w * xk;
            }
        }
        return;
    }
    let rsc = 1isize;
    let csc = m as isize;
    // SAFETY: the shapes and strides above describe exactly the storage of `a`, `b` and
    // `c` (dense column-major nalgebra matrices); `c` is borrowed mutably, so it cannot
    // alias `a` or `b`.
    unsafe {
        (T::GEMM)(
            m,
            k,
            n,
            T::one(),
            a.as_ptr(),
            rsa,
            csa,
            b.as_ptr(),
            rsb,
            csb,
            beta,
            c.as_mut_ptr(),
            rsc,
            csc,
        );
    }
}
