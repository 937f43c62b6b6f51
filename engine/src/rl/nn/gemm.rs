//! Matrix products into preallocated nalgebra matrices, with either operand transposed by
//! strides (no copies).
//!
//! Every product gives the numbers `matrixmultiply` gives, bit for bit: the tests and the
//! lessons pin trained networks and their returns. Two paths are faster at this crate's
//! sizes (batches of 1 to 128, layers of 2 to 256): a matrix times one vector (choosing an
//! action) sums columns in registers, and on x86-64 with AVX-512 the f32 products run in
//! [`super::gemm_fma`], which does matrixmultiply's arithmetic without its packing.

use super::kernel::Product;
use super::real::Real;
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
        let (rs, cs) = (1, r);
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
        // costs more than the product, so sum the columns of `a` directly.
        gemv(a.as_slice(), m, b.as_slice(), c.as_mut_slice(), beta);
        return;
    }
    let p = Product {
        m,
        k,
        n,
        a: a.as_slice(),
        rsa,
        csa,
        b: b.as_slice(),
        rsb,
        csb,
    };
    if beta == T::zero() && T::FMA_GEMM.is_some_and(|gemm| gemm(&p, c.as_mut_slice())) {
        return;
    }
    let s = |x: usize| x as isize;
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
            s(rsa),
            s(csa),
            b.as_ptr(),
            s(rsb),
            s(csb),
            beta,
            c.as_mut_ptr(),
            1,
            s(m),
        );
    }
}

/// `y ← A·x + β·y` for a column-major `A` of `m` rows: every `y[i]` is `β·y[i]` (or 0)
/// plus `A[i, k]·x[k]` for k in order, each product rounded and then added (the order the
/// earlier column-by-column loop had, so the numbers are the same).
fn gemv<T: Real>(a: &[T], m: usize, x: &[T], y: &mut [T], beta: T) {
    with_simd(|| gemv_rows(a, m, x, y, beta));
}

/// Runs `f` compiled for the widest vectors the CPU has — AVX-512 or AVX2 (four or two
/// times the lanes of x86-64's SSE2 baseline) — else as it is. Rust never contracts
/// `a * b + c` into a fused multiply-add, so the numbers are the same either way. `f` and
/// what it calls with `#[inline(always)]` are compiled into the wide copy.
#[inline(always)]
pub(crate) fn with_simd<R>(f: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    {
        #[target_feature(enable = "avx512f")]
        unsafe fn avx512<R>(f: impl FnOnce() -> R) -> R {
            f()
        }
        #[target_feature(enable = "avx2")]
        unsafe fn avx2<R>(f: impl FnOnce() -> R) -> R {
            f()
        }
        // SAFETY: each copy runs only where its feature is present.
        if is_x86_feature_detected!("avx512f") {
            return unsafe { avx512(f) };
        }
        if is_x86_feature_detected!("avx2") {
            return unsafe { avx2(f) };
        }
    }
    f()
}

#[inline(always)]
fn gemv_rows<T: Real>(a: &[T], m: usize, x: &[T], y: &mut [T], beta: T) {
    assert_eq!(a.len(), m * x.len(), "gemv: A has the wrong length");
    assert_eq!(y.len(), m, "gemv: y has the wrong length");
    // Blocks of 64 rows, then of 16, then one row at a time: a fixed-size block of sums
    // lives in vector registers across the k's.
    let (wide, rest) = y.split_at_mut(m / 64 * 64);
    let (narrow, rest) = rest.split_at_mut(rest.len() / 16 * 16);
    let mut r0 = 0;
    for chunk in wide.chunks_exact_mut(64) {
        gemv_block::<T, 64>(a, m, x, chunk, r0, beta);
        r0 += 64;
    }
    for chunk in narrow.chunks_exact_mut(16) {
        gemv_block::<T, 16>(a, m, x, chunk, r0, beta);
        r0 += 16;
    }
    for (r, v) in rest.iter_mut().enumerate() {
        let mut sum = if beta == T::zero() { T::zero() } else { *v * beta };
        for (kk, &xk) in x.iter().enumerate() {
            sum += a[kk * m + r0 + r] * xk;
        }
        *v = sum;
    }
}

/// Rows `r0..r0+R` of `y ← A·x + β·y`.
#[inline(always)]
fn gemv_block<T: Real, const R: usize>(a: &[T], m: usize, x: &[T], y: &mut [T], r0: usize, beta: T) {
    let mut acc = [T::zero(); R];
    if beta != T::zero() {
        for (s, &v) in acc.iter_mut().zip(y.iter()) {
            *s = v * beta;
        }
    }
    for (kk, &xk) in x.iter().enumerate() {
        let column = &a[kk * m + r0..kk * m + r0 + R];
        for (s, &w) in acc.iter_mut().zip(column) {
            *s += w * xk;
        }
    }
    y.copy_from_slice(&acc);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rl::seeding;
    use rand::RngExt;

    fn random(rows: usize, cols: usize, rng: &mut crate::rl::seeding::Rng) -> DMatrix<f32> {
        DMatrix::from_fn(rows, cols, |_, _| rng.random_range(-1.0..1.0))
    }

    /// matrixmultiply's own answer, the reference every path must equal bit for bit.
    fn reference(a: &DMatrix<f32>, ta: bool, b: &DMatrix<f32>, tb: bool) -> DMatrix<f32> {
        let a = if ta { a.transpose() } else { a.clone() };
        let b = if tb { b.transpose() } else { b.clone() };
        let (m, k, n) = (a.nrows(), a.ncols(), b.ncols());
        let mut c = DMatrix::zeros(m, n);
        // SAFETY: dense column-major matrices of these shapes.
        unsafe {
            matrixmultiply::sgemm(
                m,
                k,
                n,
                1.0,
                a.as_ptr(),
                1,
                m as isize,
                b.as_ptr(),
                1,
                k as isize,
                0.0,
                c.as_mut_ptr(),
                1,
                m as isize,
            );
        }
        c
    }

    #[test]
    fn every_product_is_matrixmultiplys_bit_for_bit() {
        let mut rng = seeding::stream(7, "gemm");
        // The shapes of the Q-networks (4-80-80-2, batches 64 and 128), odd sizes for the
        // fringes, several tiles of rows, and k beyond matrixmultiply's block of 256 (the convolution's gradient).
        let shapes = [
            (80, 4, 64),
            (80, 80, 64),
            (2, 80, 64),
            (80, 80, 128),
            (80, 64, 80),
            (2, 64, 80),
            (4, 80, 64),
            (13, 7, 5),
            (1, 3, 2),
            (100, 30, 7),
            (161, 5, 3),
            (256, 4, 33),
            (17, 600, 9),
            (16, 36, 2048),
        ];
        for (m, k, n) in shapes {
            for (ta, tb) in [(false, false), (false, true), (true, false), (true, true)] {
                let a = if ta {
                    random(k, m, &mut rng)
                } else {
                    random(m, k, &mut rng)
                };
                let b = if tb {
                    random(n, k, &mut rng)
                } else {
                    random(k, n, &mut rng)
                };
                let mut c = DMatrix::from_element(m, n, f32::NAN);
                matmul(&mut c, &a, ta, &b, tb, 0.0);
                let want = reference(&a, ta, &b, tb);
                let same = c.iter().zip(want.iter()).all(|(x, y)| x.to_bits() == y.to_bits());
                assert!(
                    same,
                    "{m}x{k}x{n} transposed ({ta}, {tb}) differs from matrixmultiply"
                );
            }
        }
    }

    #[test]
    fn a_matrix_times_a_vector_rounds_each_product_then_adds_in_order() {
        let mut rng = seeding::stream(8, "gemv");
        for m in [1, 2, 15, 16, 17, 63, 64, 65, 80, 100, 150] {
            let a = random(m, 80, &mut rng);
            let x = random(80, 1, &mut rng);
            for beta in [0.0, 0.5] {
                let y0 = random(m, 1, &mut rng);
                let mut want = if beta == 0.0 {
                    DMatrix::zeros(m, 1)
                } else {
                    &y0 * beta
                };
                for (kk, &xk) in x.iter().enumerate() {
                    for i in 0..m {
                        want[i] += a[(i, kk)] * xk;
                    }
                }
                let mut y = y0.clone();
                matmul(&mut y, &a, false, &x, false, beta);
                let same = y.iter().zip(want.iter()).all(|(p, q)| p.to_bits() == q.to_bits());
                assert!(same, "m = {m}, beta = {beta}");
            }
        }
    }
}
